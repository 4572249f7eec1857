#include "experiments/pipeline.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <memory>
#include <sstream>

#include <sys/statvfs.h>
#include <unistd.h>

#include <boost/version.hpp>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/version.h>

#include "core/kb/asp.hpp"
#include "core/base/text.hpp"
#include "experiments/progress.hpp"
#include "experiments/run_files.hpp"

namespace aspomdp {

using nlohmann::json;
namespace fs = std::filesystem;

std::atomic<int> stop_signal{0};

void Fnv1a::update(std::string_view text) {
  for (unsigned char c : text) {
    hash_ ^= c;
    hash_ *= 1099511628211ull;
  }
}

std::string Fnv1a::hex() const {
  char out[17];
  std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(hash_));
  return out;
}

std::string fnv1a_hex(std::string_view text) {
  Fnv1a hash;
  hash.update(text);
  return hash.hex();
}

UntilRule parse_until(const std::string& text, int max_trials) {
  const std::string form = "--until " + text + ": expected METRIC:ci95<X (e.g. time:ci95<5)";
  const size_t colon = text.find(":ci95<");
  if (colon == std::string::npos) throw InputError(form);
  UntilRule rule;
  rule.metric = text.substr(0, colon);
  const auto& names = metric_names();
  if (std::find(names.begin(), names.end(), rule.metric) == names.end()) {
    throw InputError("--until: unknown metric \"" + rule.metric + "\"" + did_you_mean(rule.metric, names) +
                     "; known: " + join(names));
  }
  const std::string number = text.substr(colon + 6);
  const auto [end, ec] = std::from_chars(number.data(), number.data() + number.size(), rule.half_width);
  if (ec != std::errc() || end != number.data() + number.size() || !(rule.half_width > 0) || !std::isfinite(rule.half_width)) {
    throw InputError(form + "; X must be a positive number");
  }
  rule.max_trials = max_trials;
  return rule;
}

namespace {

// What must agree for chunks, shards and a resumed run to belong to one result.
json identity_json(const ExperimentConfig& config, const std::vector<std::string>& overrides) {
  return {{"experiment", config.name}, {"document", config.document}, {"settings", config.settings},
          {"overrides", overrides}, {"trials", config.trials}, {"seed", config.seed}};
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  ::gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

// run.json: how this result was made (summary.json stays free of machine and time).
json provenance(const PipelineOptions& options, const std::string& started, double seconds) {
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  json run = {{"argv", options.argv},
              {"threads", options.threads > 0 ? options.threads
                                              : static_cast<int>(tbb::info::default_concurrency())},
              {"ranks", options.cluster ? options.cluster->size() : 1},
              {"started", started},
              {"wall_seconds", seconds},
              {"host", host},
              {"git_revision", git_revision()},
              {"versions", {{"clingo", asp::clingo_version()},
                            {"onetbb", TBB_VERSION_STRING},
                            {"boost", BOOST_LIB_VERSION},
                            {"compiler", __VERSION__}}}};
  if (options.shard) run["shard"] = std::to_string(options.shard->index) + "/" + std::to_string(options.shard->count);
  return run;
}

struct JobRange {
  size_t begin = 0, end = 0;
};

std::vector<JobRange> chunks_of(JobRange range, size_t chunk_jobs) {
  std::vector<JobRange> chunks;
  for (size_t b = range.begin; b < range.end; b += chunk_jobs) chunks.push_back({b, std::min(range.end, b + chunk_jobs)});
  return chunks;
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Calls `line` for every line of `text` (without its newline).
template <class F>
void for_each_line(std::string_view text, F&& line) {
  size_t start = 0;
  while (start < text.size()) {
    const size_t newline = text.find('\n', start);
    const size_t end = newline == std::string_view::npos ? text.size() : newline;
    line(text.substr(start, end - start));
    start = end + 1;
  }
}

// Runs jobs [range) with every thread and returns their trials.csv lines, in job order.
std::string run_chunk(const ExperimentPlan& plan, const ExperimentConfig& config, const std::vector<Column>& columns,
                      JobRange range, Progress& progress) {
  const size_t strategies = config.strategies.size();
  std::vector<ExperimentRow> rows((range.end - range.begin) * strategies);
  tbb::parallel_for(tbb::blocked_range<size_t>(range.begin, range.end, 1), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t job = r.begin(); job != r.end(); ++job) {
      if (const int signal = stop_signal.load()) throw Interrupted(signal, "");
      plan.run_job(job, &rows[(job - range.begin) * strategies]);
      progress.add(1);
    }
  });
  std::string text;
  for (const ExperimentRow& row : rows) {
    text += csv_line(columns, row);
    text += '\n';
  }
  return text;
}

// The on-disk checkpoint of a run or shard: a manifest and one file per finished chunk
// (written whole, then renamed: a file that exists is complete).
class Checkpoint {
 public:
  Checkpoint(fs::path dir, json manifest, size_t chunks) : dir_(std::move(dir)), manifest_(std::move(manifest)), done_(chunks, 0) {}

  // Opens or starts the checkpoint; refuses a partial run unless resuming or forcing.
  void open(bool resume, bool force, const std::string& what) {
    std::error_code ec;
    const bool exists = fs::exists(dir_ / "manifest.json", ec);
    if (exists && force) fs::remove_all(dir_, ec);
    if (exists && !force) {
      const size_t done = count_done();
      if (!resume) {
        throw InputError(dir_.string() + ": holds a partial run (" + std::to_string(done) + " of " +
                         std::to_string(done_.size()) + " chunks done); continue it with --resume or discard it with --force");
      }
      check_matches(read_manifest(), what);
      return;
    }
    fs::create_directories(dir_, ec);
    if (ec) throw InputError(dir_.string() + ": cannot create the checkpoint folder: " + ec.message());
    write_durably(dir_ / "manifest.json", manifest_.dump(1) + "\n");
    sync_directory(dir_);
  }

  std::vector<uint8_t>& done() { return done_; }
  fs::path chunk_path(size_t chunk) const { return dir_ / ("chunk-" + std::to_string(chunk) + ".csv"); }

  void write(size_t chunk, const std::string& rows) {
    const fs::path temporary = chunk_path(chunk).string() + ".tmp";
    write_durably(temporary, rows);
    if (::rename(temporary.c_str(), chunk_path(chunk).c_str()) != 0) {
      throw InputError(chunk_path(chunk).string() + ": cannot finish the checkpoint chunk");
    }
    done_[chunk] = 1;
  }

  void remove() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  const fs::path& dir() const { return dir_; }

 private:
  json read_manifest() const {
    try {
      return json::parse(read_file(dir_ / "manifest.json"));
    } catch (const json::exception&) {
      throw InputError((dir_ / "manifest.json").string() + ": damaged; discard the checkpoint with --force");
    }
  }
  void check_matches(const json& found, const std::string& what) const {
    for (const char* key : {"identity", "git_revision", "jobs", "chunk_jobs"}) {
      if (found.value(key, json()) != manifest_[key]) {
        const std::string differs = std::string(key) == "identity" ? "the configuration, seed or settings" :
                                    std::string(key) == "git_revision" ? "the program's revision (" + found.value(key, json()).dump() + " then, " + manifest_[key].dump() + " now)" :
                                    std::string(key);
        throw InputError(dir_.string() + ": cannot resume " + what + ": " + differs +
                         " differ from the checkpoint's; run with --force to start again");
      }
    }
  }
  size_t count_done() {
    size_t n = 0;
    std::error_code ec;
    for (size_t c = 0; c < done_.size(); ++c) {
      done_[c] = fs::exists(chunk_path(c), ec) ? 1 : 0;
      n += done_[c];
    }
    return n;
  }

  fs::path dir_;
  json manifest_;
  std::vector<uint8_t> done_;
};

// Rank 0 (or the only process): computes its chunks, stores them and the workers' as they
// arrive; the other ranks compute theirs and send them.
void run_chunks(const ExperimentPlan& plan, const ExperimentConfig& config, const std::vector<JobRange>& chunks,
                Checkpoint* checkpoint, std::vector<uint8_t>& done, Cluster* cluster, Progress& progress) {
  const std::vector<Column> columns = trial_columns(config, plan.layout());
  const int rank = cluster ? cluster->rank() : 0, ranks = cluster ? cluster->size() : 1;
  auto store_arrivals = [&](bool wait) {
    size_t chunk = 0;
    std::string rows;
    while (cluster && cluster->receive_chunk(chunk, rows, wait)) {
      checkpoint->write(chunk, rows);
      progress.add(chunks[chunk].end - chunks[chunk].begin);
      wait = false;
    }
  };
  // Chunks still to do go round the ranks; fixed before any arrives, so every rank agrees.
  std::vector<size_t> pending;
  for (size_t c = 0; c < chunks.size(); ++c) {
    if (!done[c]) pending.push_back(c);
  }
  for (size_t i = static_cast<size_t>(rank); i < pending.size(); i += static_cast<size_t>(ranks)) {
    const size_t c = pending[i];
    const std::string rows = run_chunk(plan, config, columns, chunks[c], progress);
    if (rank == 0) {
      checkpoint->write(c, rows);
      store_arrivals(false);
    } else {
      cluster->send_chunk(c, rows);
    }
  }
  if (rank != 0) return cluster->finish_sending();
  while (std::count(done.begin(), done.end(), 0) > 0) {
    if (const int signal = stop_signal.load()) throw Interrupted(signal, "");
    store_arrivals(true);
  }
}

// Rows stream to disk, so memory no longer bounds a run; the disk does. A row takes at least
// 100 bytes of trials.csv (the smoke run's take 102) and is written twice (checkpoint, result).
void refuse_beyond_disk(const ExperimentConfig& config, const fs::path& out, size_t rows) {
  struct statvfs disk {};
  if (::statvfs(out.c_str(), &disk) != 0) return;
  const double free = static_cast<double>(disk.f_bavail) * static_cast<double>(disk.f_frsize);
  const double need = 2.0 * 100.0 * static_cast<double>(rows);
  if (need > free) {
    char text[400];
    std::snprintf(text, sizeof text, ": %zu trial rows need at least %.1f GiB of disk (trials.csv and its checkpoint), more "
                  "than the %.1f GiB free under ", rows, need / 1073741824.0, free / 1073741824.0);
    throw InputError(config.source + text + out.string() + "; use fewer trials or points, or shards on several disks");
  }
}

// --until keeps its rows in memory until the final count is known (about 250 bytes a row).
void refuse_beyond_memory(const ExperimentConfig& config, size_t rows) {
  const double memory = static_cast<double>(::sysconf(_SC_PHYS_PAGES)) * static_cast<double>(::sysconf(_SC_PAGE_SIZE));
  const double need = 250.0 * static_cast<double>(rows);
  if (memory > 0 && need > memory / 2) {
    char text[400];
    std::snprintf(text, sizeof text, ": --until up to %zu trial rows needs about %.1f GiB, more than half this machine's "
                  "memory (%.1f GiB); lower --max-trials", rows, need / 1073741824.0, memory / 1073741824.0);
    throw InputError(config.source + text);
  }
}

std::string shard_name(const ShardSpec& shard) {
  return std::to_string(shard.index) + "-of-" + std::to_string(shard.count);
}

JobRange shard_range(const ShardSpec& shard, size_t jobs) {
  const auto k = static_cast<size_t>(shard.index), n = static_cast<size_t>(shard.count);
  return {jobs * k / n, jobs * (k + 1) / n};
}

// A finished shard: rows.csv (its rows, in job order) and manifest.json, swapped in whole.
void commit_shard(const fs::path& shards_dir, const ShardSpec& shard, json manifest, const Checkpoint& checkpoint,
                  size_t chunks) {
  const fs::path fresh = shards_dir / ("." + shard_name(shard) + ".new-" + std::to_string(::getpid()));
  std::error_code ec;
  fs::remove_all(fresh, ec);
  fs::create_directories(fresh, ec);
  if (ec) throw InputError(fresh.string() + ": cannot create the shard's folder: " + ec.message());
  try {
    DurableFile rows(fresh / "rows.csv");
    Fnv1a checksum;
    size_t count = 0;
    for (size_t c = 0; c < chunks; ++c) {
      const std::string text = read_file(checkpoint.chunk_path(c));
      count += static_cast<size_t>(std::count(text.begin(), text.end(), '\n'));
      checksum.update(text);
      rows.write(text);
    }
    rows.close();
    manifest["rows"] = count;
    manifest["checksum"] = checksum.hex();
    write_durably(fresh / "manifest.json", manifest.dump(1) + "\n");
    sync_directory(fresh);
    swap_in(fresh, shards_dir / shard_name(shard));
  } catch (...) {
    fs::remove_all(fresh, ec);
    throw;
  }
}

PipelineOutcome run_until(ExperimentConfig& config, const PipelineOptions& options);

// The output checked writable and locked, before the run rather than after it.
void take_output(const ExperimentConfig& config, const PipelineOptions& options, const fs::path& shards_dir,
                 std::optional<OutputLock>& lock) {
  if (!options.shard) {
    check_output_directory(config, options.out);
    lock.emplace(options.out, config.name);
    return;
  }
  // Shards may start together: their common folders are made, never removed again.
  std::error_code ec;
  fs::create_directories(shards_dir, ec);
  if (ec) throw InputError(shards_dir.string() + ": cannot create the shards' folder: " + ec.message());
  if (const std::string problem = write_problem(shards_dir); !problem.empty()) {
    throw InputError(shards_dir.string() + ": not writable (" + problem + ")");
  }
  lock.emplace(shards_dir, shard_name(*options.shard));
}

}  // namespace

PipelineOutcome run_pipeline(ExperimentConfig& config, const PipelineOptions& options) {
  if (options.until) return run_until(config, options);
  const auto start = std::chrono::steady_clock::now();
  const std::string started = utc_now();
  const auto limit = thread_limit(options.threads);
  const bool writer = !options.cluster || options.cluster->rank() == 0;
  const fs::path experiment_dir = options.out / config.name;
  const fs::path shards_dir = experiment_dir / "shards";
  std::optional<OutputLock> lock;
  if (writer) take_output(config, options, shards_dir, lock);
  const ExperimentPlan plan(config);
  const JobRange range = options.shard ? shard_range(*options.shard, plan.jobs()) : JobRange{0, plan.jobs()};
  const std::vector<JobRange> chunks = chunks_of(range, options.chunk_jobs);
  if (writer) refuse_beyond_disk(config, options.out, (range.end - range.begin) * config.strategies.size());
  json manifest = {{"experiment", config.name},
                   {"identity", fnv1a_hex(identity_json(config, options.overrides).dump())},
                   {"git_revision", git_revision()},
                   {"jobs", {range.begin, range.end}},
                   {"total_jobs", plan.jobs()},
                   {"chunk_jobs", options.chunk_jobs},
                   {"config_path", fs::absolute(options.config_path).lexically_normal().string()},
                   {"overrides", options.overrides},
                   {"settings", config.settings},
                   {"trials", config.trials},
                   {"seed", config.seed}};
  if (options.shard) manifest["shard"] = std::to_string(options.shard->index) + "/" + std::to_string(options.shard->count);
  const fs::path checkpoint_dir = options.shard ? shards_dir / (shard_name(*options.shard) + ".checkpoint")
                                                : experiment_dir / "checkpoint";
  Checkpoint checkpoint(checkpoint_dir, manifest, chunks.size());
  if (writer) checkpoint.open(options.resume, options.force, options.shard ? "shard " + shard_name(*options.shard) : "the run");
  std::vector<uint8_t> done = options.cluster ? options.cluster->share_done(checkpoint.done()) : checkpoint.done();
  PipelineOutcome outcome;
  size_t remaining = 0;
  for (size_t c = 0; c < chunks.size(); ++c) (done[c] ? outcome.jobs_reused : remaining) += chunks[c].end - chunks[c].begin;
  outcome.jobs_run = remaining;
  try {
    Progress progress(remaining, options.progress && writer, config.name);
    run_chunks(plan, config, chunks, writer ? &checkpoint : nullptr, writer ? checkpoint.done() : done, options.cluster,
               progress);
  } catch (const Interrupted& stop) {
    const size_t saved = writer ? static_cast<size_t>(std::count(checkpoint.done().begin(), checkpoint.done().end(), 1)) : 0;
    throw Interrupted(stop.signal(), checkpoint_dir.string() + ": " + std::to_string(saved) + " of " +
                                         std::to_string(chunks.size()) +
                                         " chunks saved; run the same command with --resume to continue");
  }
  outcome.trials = config.trials;
  outcome.rows = (range.end - range.begin) * config.strategies.size();
  outcome.wrote = writer;
  if (!writer) return outcome;
  outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  json run = provenance(options, started, outcome.seconds);
  run["jobs_run"] = outcome.jobs_run;
  run["jobs_resumed"] = outcome.jobs_reused;
  if (options.shard) {
    commit_shard(shards_dir, *options.shard, manifest, checkpoint, chunks.size());
    checkpoint.remove();
    outcome.written = shards_dir / shard_name(*options.shard);
    return outcome;
  }
  commit_results(config, plan.layout(), [&](const std::function<void(std::string_view)>& line) {
    for (size_t c = 0; c < chunks.size(); ++c) for_each_line(read_file(checkpoint.chunk_path(c)), line);
  }, options.out, run, {});
  outcome.written = experiment_dir;  // the checkpoint went with the old folder
  return outcome;
}

namespace {

// Trials are added in batches of the file's count; after each batch every point's CI
// half-width is checked. The rows of trial t do not depend on how many trials there are, so
// the result equals a plain run with the final count.
PipelineOutcome run_until(ExperimentConfig& config, const PipelineOptions& options) {
  if (options.shard || options.cluster || options.resume) {
    throw InputError("--until runs in one process: it cannot be combined with --shard, --mpi or --resume");
  }
  const auto start = std::chrono::steady_clock::now();
  const std::string started = utc_now();
  const auto limit = thread_limit(options.threads);
  check_output_directory(config, options.out);
  const OutputLock lock(options.out, config.name);
  const UntilRule& rule = *options.until;
  const int batch = config.trials;
  const int max = rule.max_trials > 0 ? rule.max_trials : std::min(max_trials, 100 * batch);
  if (max > max_trials) throw InputError("--max-trials " + std::to_string(max) + ": more than " + std::to_string(max_trials));
  if (max < batch) throw InputError("--max-trials " + std::to_string(max) + ": below one batch (" + std::to_string(batch) + " trials)");
  const ExperimentPlan plan(config);
  const size_t points = plan.layout().points.size(), strategies = config.strategies.size();
  refuse_beyond_memory(config, static_cast<size_t>(max) * points * strategies);
  refuse_beyond_disk(config, options.out, static_cast<size_t>(max) * points * strategies / 2);
  const std::vector<Column> columns = trial_columns(config, plan.layout());
  std::vector<std::vector<std::string>> lines(points);                      // [point][trial * strategies + s]
  std::vector<std::vector<std::vector<double>>> values(points, std::vector<std::vector<double>>(strategies));
  int trials = 0;
  std::vector<int> history;
  Progress progress(static_cast<size_t>(max) * points, options.progress, config.name);
  while (true) {
    const int next = std::min(max, trials + batch);
    const size_t width = static_cast<size_t>(next - trials);
    std::vector<ExperimentRow> rows(points * width * strategies);
    tbb::parallel_for(size_t{0}, points * width, [&](size_t job) {
      if (const int signal = stop_signal.load()) throw Interrupted(signal, "--until runs keep no checkpoint; nothing was written");
      plan.run_trial(job / width, static_cast<uint64_t>(trials) + job % width, &rows[job * strategies]);
      progress.add(1);
    });
    for (size_t i = 0; i < rows.size(); ++i) {
      const size_t p = static_cast<size_t>(rows[i].point);
      lines[p].push_back(csv_line(columns, rows[i]));
      values[p][static_cast<size_t>(rows[i].strategy)].push_back(metric_value(rows[i].record, rule.metric));
    }
    trials = next;
    history.push_back(trials);
    bool precise = true;
    for (size_t p = 0; p < points && precise; ++p) {
      for (size_t s = 0; s < strategies && precise; ++s) {
        std::vector<double> v = values[p][s];
        std::erase_if(v, [](double x) { return std::isnan(x); });
        if (v.empty()) continue;  // the strategy does not define the metric
        const Summary summary = summarize(v);
        precise = v.size() >= 2 && (summary.ci_high - summary.ci_low) / 2 < rule.half_width;
      }
    }
    if (precise || trials >= max) break;
  }
  config.trials = trials;
  PipelineOutcome outcome;
  outcome.trials = trials;
  outcome.rows = points * static_cast<size_t>(trials) * strategies;
  outcome.jobs_run = points * static_cast<size_t>(trials);
  outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  json run = provenance(options, started, outcome.seconds);
  run["until"] = {{"metric", rule.metric}, {"ci95_half_width_below", rule.half_width}, {"batch", batch},
                  {"max_trials", max}, {"batches", history}, {"final_trials", trials}};
  commit_results(config, plan.layout(), [&](const std::function<void(std::string_view)>& line) {
    for (const auto& point : lines) {
      for (const std::string& l : point) line(l);
    }
  }, options.out, run, {});
  outcome.written = options.out / config.name;
  return outcome;
}

json read_manifest(const fs::path& path) {
  try {
    return json::parse(read_file(path));
  } catch (const json::exception&) {
    throw InputError(path.string() + ": damaged shard manifest");
  }
}

}  // namespace

namespace {

struct Shard {
  fs::path dir;
  json manifest;
  size_t begin = 0, end = 0;
};

// The finished shards under shards_dir, by first job, checked to be of one run.
std::vector<Shard> collect_shards(const fs::path& shards_dir) {
  std::vector<Shard> shards;
  std::error_code ec;
  if (fs::is_directory(shards_dir, ec)) {
    for (const auto& entry : fs::directory_iterator(shards_dir)) {
      const std::string name = entry.path().filename().string();
      if (!entry.is_directory() || name.front() == '.' || name.find(".checkpoint") != std::string::npos) continue;
      Shard shard{entry.path(), read_manifest(entry.path() / "manifest.json")};
      shard.begin = shard.manifest.at("jobs").at(0).get<size_t>();
      shard.end = shard.manifest.at("jobs").at(1).get<size_t>();
      shards.push_back(std::move(shard));
    }
  }
  if (shards.empty()) throw InputError(shards_dir.string() + ": no shards to merge (run with --shard K/N first)");
  std::sort(shards.begin(), shards.end(), [](const Shard& a, const Shard& b) { return a.begin < b.begin; });
  for (const Shard& shard : shards) {
    for (const char* key : {"identity", "git_revision", "total_jobs", "experiment"}) {
      if (shard.manifest.value(key, json()) != shards.front().manifest.value(key, json())) {
        throw InputError(shard.dir.string() + ": its " + key + " differs from " + shards.front().dir.string() +
                         "'s (shards of different runs)");
      }
    }
  }
  return shards;
}

std::string job_span(size_t first, size_t last) {
  return first == last ? "job " + std::to_string(first) : "jobs " + std::to_string(first) + ".." + std::to_string(last);
}

// Every job in exactly one shard.
void check_coverage(const std::vector<Shard>& shards, const fs::path& shards_dir, size_t total) {
  size_t covered = 0;
  for (const Shard& shard : shards) {
    if (shard.begin > covered) {
      throw InputError(shards_dir.string() + ": " + job_span(covered, shard.begin - 1) +
                       " in no shard (a shard is missing before " + shard.dir.filename().string() + ")");
    }
    if (shard.begin < covered) {
      throw InputError(shard.dir.string() + ": overlaps the shard before it (jobs from " + std::to_string(shard.begin) +
                       "); keep shards of one split");
    }
    covered = shard.end;
  }
  if (covered != total) {
    throw InputError(shards_dir.string() + ": " + job_span(covered, total - 1) + " in no shard (a shard is missing at the end)");
  }
}

}  // namespace

PipelineOutcome merge_shards(const fs::path& experiment_dir, const fs::path& config_path,
                             const std::vector<std::string>& argv) {
  const auto start = std::chrono::steady_clock::now();
  const std::string started = utc_now();
  const fs::path shards_dir = experiment_dir / "shards";
  const std::vector<Shard> shards = collect_shards(shards_dir);
  const json& first = shards.front().manifest;
  const size_t total = first.at("total_jobs").get<size_t>();
  check_coverage(shards, shards_dir, total);
  // The configuration as the shards ran it: the file, their --set overrides, trials and seed.
  const fs::path source = config_path.empty() ? fs::path(first.at("config_path").get<std::string>()) : config_path;
  ExperimentConfig config = load_experiment(source);
  std::vector<std::string> overrides = first.at("overrides").get<std::vector<std::string>>();
  config.trials = first.at("trials").get<int>();
  config.seed = first.at("seed").get<uint64_t>();
  for (const std::string& s : overrides) apply_override(config, s);
  if (fnv1a_hex(identity_json(config, overrides).dump()) != first.at("identity").get<std::string>()) {
    throw InputError(source.string() + ": differs from the configuration the shards ran (edited since?)");
  }
  std::vector<std::string> texts;
  for (const Shard& shard : shards) {
    std::string text = read_file(shard.dir / "rows.csv");
    if (fnv1a_hex(text) != shard.manifest.at("checksum").get<std::string>() ||
        static_cast<size_t>(std::count(text.begin(), text.end(), '\n')) != shard.manifest.at("rows").get<size_t>()) {
      throw InputError((shard.dir / "rows.csv").string() + ": its checksum or row count differs from its manifest (damaged)");
    }
    texts.push_back(std::move(text));
  }
  const fs::path out = experiment_dir.parent_path().empty() ? fs::path(".") : experiment_dir.parent_path();
  if (experiment_dir.filename() != config.name) {
    throw InputError(experiment_dir.string() + ": holds shards of experiment \"" + config.name + "\"; name its folder " + config.name);
  }
  const OutputLock lock(out, config.name);
  const ExperimentResult layout = experiment_layout(config);
  PipelineOptions options;
  options.argv = argv;
  PipelineOutcome outcome;
  outcome.trials = config.trials;
  outcome.rows = total * config.strategies.size();
  outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  json run = provenance(options, started, outcome.seconds);
  run["merged_shards"] = json::array();
  for (const Shard& shard : shards) run["merged_shards"].push_back(shard.dir.filename().string());
  commit_results(config, layout, [&](const std::function<void(std::string_view)>& line) {
    for (const std::string& text : texts) for_each_line(text, line);
  }, out, run, {"shards"});
  outcome.written = experiment_dir;
  return outcome;
}

}  // namespace aspomdp
