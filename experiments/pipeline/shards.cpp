#include "experiments/pipeline/shards.hpp"

#include <unistd.h>

#include <algorithm>

#include "core/base/input_error.hpp"
#include "core/base/text.hpp"
#include "experiments/files.hpp"
#include "experiments/outputs.hpp"
#include "experiments/pipeline/checkpoint.hpp"
#include "experiments/pipeline/pipeline.hpp"
#include "experiments/pipeline/run_identity.hpp"

namespace aspomdp {

using nlohmann::json;
namespace fs = std::filesystem;

std::string shard_name(const ShardSpec& shard) {
  return std::to_string(shard.index) + "-of-" + std::to_string(shard.count);
}

JobRange shard_range(const ShardSpec& shard, size_t jobs) {
  const auto k = static_cast<size_t>(shard.index), n = static_cast<size_t>(shard.count);
  return {jobs * k / n, jobs * (k + 1) / n};
}

void refuse_beside_shards(const fs::path& experiment_dir) {
  const fs::path shards_dir = experiment_dir / "shards";
  std::error_code ec;
  if (!fs::is_directory(shards_dir, ec)) return;
  size_t shards = 0;
  for (const auto& entry : fs::directory_iterator(shards_dir, ec)) {
    const std::string name = entry.path().filename().string();
    shards += !name.empty() && name.front() != '.';
  }
  if (shards == 0) return;
  throw InputError(experiment_dir.string() + ": holds " + std::to_string(shards) +
                   " shard folder(s) of a split run, which this run's result would replace; "
                   "merge them (aspomdp merge " +
                   experiment_dir.string() + "), move them away, or choose another --out");
}

void refuse_other_splits(const fs::path& shards_dir, const ShardSpec& shard) {
  std::error_code ec;
  if (!fs::is_directory(shards_dir, ec)) return;
  const std::string suffix = "-of-" + std::to_string(shard.count);
  for (const auto& entry : fs::directory_iterator(shards_dir, ec)) {
    std::string name = entry.path().filename().string();
    if (name.empty() || name.front() == '.') continue;
    if (const size_t dot = name.find('.'); dot != std::string::npos) name.resize(dot);
    const size_t of = name.find("-of-");
    if (of == std::string::npos || name.substr(of) == suffix) continue;
    throw InputError(shards_dir.string() + ": holds shard " + name + " of a " +
                     name.substr(of + 4) + "-way split, and this is shard " + shard_name(shard) +
                     "; one folder takes one split: finish and merge that one, or move it away");
  }
}

// A finished shard: rows.csv (its rows, in job order) and manifest.json, swapped in whole.
void commit_shard(const fs::path& shards_dir, const ShardSpec& shard, json manifest,
                  const Checkpoint& checkpoint, size_t chunks) {
  std::error_code ec;
  fs::create_directories(shards_dir, ec);
  const fs::path fresh = fresh_folder(shards_dir, shard_name(shard));
  fs::create_directories(fresh, ec);
  if (ec) throw InputError(fresh.string() + ": cannot create the shard's folder: " + ec.message());
  try {
    DurableFile rows(fresh / "rows.csv");
    Fnv1a checksum;
    size_t count = 0;
    for (size_t c = 0; c < chunks; ++c) {
      const std::string text = checkpoint.chunk_rows(c);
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

namespace {

struct Shard {
  fs::path dir;
  json manifest;
  size_t begin = 0, end = 0;
};

// Every field merge reads, of the type it reads: else the manifest is damaged.
void check_shard_manifest(const json& m, const fs::path& path) {
  auto fail = [&](const char* key) {
    throw InputError(path.string() + ": \"" + key +
                     "\" is missing or malformed (damaged); run that shard again");
  };
  if (!m.is_object()) fail("jobs");
  for (const char* key : {"total_jobs", "rows", "trials", "seed"}) {
    if (!m.contains(key) || !m[key].is_number_unsigned()) fail(key);
  }
  for (const char* key : {"identity", "checksum", "config_path", "experiment"}) {
    if (!m.contains(key) || !m[key].is_string()) fail(key);
  }
  const json& jobs = m.value("jobs", json());
  if (!jobs.is_array() || jobs.size() != 2 || !jobs[0].is_number_unsigned() ||
      !jobs[1].is_number_unsigned() || jobs[0].get<size_t>() > jobs[1].get<size_t>())
    fail("jobs");
  const json& overrides = m.value("overrides", json());
  if (!overrides.is_array() ||
      !std::all_of(overrides.begin(), overrides.end(), [](const json& o) { return o.is_string(); }))
    fail("overrides");
}

// The finished shards under shards_dir, by first job, checked to be of one run.
std::vector<Shard> collect_shards(const fs::path& shards_dir) {
  std::vector<Shard> shards;
  std::error_code ec;
  if (fs::is_directory(shards_dir, ec)) {
    for (const auto& entry : fs::directory_iterator(shards_dir)) {
      const std::string name = entry.path().filename().string();
      if (!entry.is_directory() || name.front() == '.' ||
          name.find(".checkpoint") != std::string::npos)
        continue;
      Shard shard{entry.path(),
                  read_manifest(entry.path() / "manifest.json", "run that shard again")};
      check_shard_manifest(shard.manifest, entry.path() / "manifest.json");
      shard.begin = shard.manifest.at("jobs").at(0).get<size_t>();
      shard.end = shard.manifest.at("jobs").at(1).get<size_t>();
      shards.push_back(std::move(shard));
    }
  }
  if (shards.empty())
    throw InputError(shards_dir.string() + ": no shards to merge (run with --shard K/N first)");
  std::sort(shards.begin(), shards.end(),
            [](const Shard& a, const Shard& b) { return a.begin < b.begin; });
  for (const Shard& shard : shards) {
    for (const char* key : {"identity", "git_revision", "total_jobs", "experiment"}) {
      if (shard.manifest.value(key, json()) != shards.front().manifest.value(key, json())) {
        throw InputError(shard.dir.string() + ": its " + key + " differs from " +
                         shards.front().dir.string() + "'s (shards of different runs)");
      }
    }
  }
  return shards;
}

std::string job_span(size_t first, size_t last) {
  return first == last ? "job " + std::to_string(first)
                       : "jobs " + std::to_string(first) + ".." + std::to_string(last);
}

// Every job in exactly one shard.
void check_coverage(const std::vector<Shard>& shards, const fs::path& shards_dir, size_t total) {
  size_t covered = 0;
  for (const Shard& shard : shards) {
    if (shard.begin > covered) {
      throw InputError(shards_dir.string() + ": " + job_span(covered, shard.begin - 1) +
                       " in no shard (a shard is missing before " + shard.dir.filename().string() +
                       ")");
    }
    if (shard.begin < covered) {
      throw InputError(shard.dir.string() + ": overlaps the shard before it (jobs from " +
                       std::to_string(shard.begin) + "); keep shards of one split");
    }
    covered = shard.end;
  }
  if (covered != total) {
    throw InputError(shards_dir.string() + ": " + job_span(covered, total - 1) +
                     " in no shard (a shard is missing at the end)");
  }
}

// The configuration and its input files as the shards ran them.
void check_inputs_unchanged(const ExperimentConfig& config, const DomainConfig& domain,
                            const std::vector<std::string>& overrides, const Shard& first,
                            const fs::path& source) {
  const json inputs = input_files(config, domain);
  if (const std::string changed = changed_input(first.manifest.value("inputs", json()), inputs);
      !changed.empty()) {
    throw InputError(first.dir.string() + ": " + changed +
                     " since the shards ran; put the file back as it was, or run every shard "
                     "again (--force) to merge results of the file as it is now");
  }
  if (run_identity(config, overrides, inputs) != first.manifest.value("identity", json())) {
    throw InputError(source.string() +
                     ": differs from the configuration the shards ran (edited since?)");
  }
}

}  // namespace

PipelineOutcome merge_shards(const fs::path& folder, const fs::path& config_path,
                             const std::vector<std::string>& argv) {
  const RunClock clock;
  const fs::path experiment_dir = named_folder(folder);  // "runs/fig4/" or "." is fig4
  const fs::path shards_dir = experiment_dir / "shards";
  const std::vector<Shard> shards = collect_shards(shards_dir);
  const json& first = shards.front().manifest;
  const size_t total = first.at("total_jobs").get<size_t>();
  check_coverage(shards, shards_dir, total);
  // The configuration as the shards ran it: the file, their --set overrides, trials and seed.
  const fs::path source =
      config_path.empty() ? fs::path(first.at("config_path").get<std::string>()) : config_path;
  ExperimentConfig config = load_experiment(source);
  std::vector<std::string> overrides = first.at("overrides").get<std::vector<std::string>>();
  config.trials = first.at("trials").get<int>();
  config.seed = first.at("seed").get<uint64_t>();
  for (const std::string& s : overrides) apply_override(config, s);
  const DomainConfig domain = load_domain(config.domain_path);
  check_inputs_unchanged(config, domain, overrides, shards.front(), source);
  std::vector<std::string> texts;
  for (const Shard& shard : shards) {
    std::string text = read_file(shard.dir / "rows.csv");
    if (fnv1a_hex(text) != shard.manifest.at("checksum").get<std::string>() ||
        static_cast<size_t>(std::count(text.begin(), text.end(), '\n')) !=
            shard.manifest.at("rows").get<size_t>()) {
      throw InputError((shard.dir / "rows.csv").string() +
                       ": its checksum or row count differs from its manifest (damaged)");
    }
    texts.push_back(std::move(text));
  }
  const fs::path out =
      experiment_dir.parent_path().empty() ? fs::path(".") : experiment_dir.parent_path();
  if (experiment_dir.filename() != config.name) {
    throw InputError(experiment_dir.string() + ": holds shards of experiment \"" + config.name +
                     "\"; name its folder " + config.name);
  }
  const OutputLock lock(out, config.name);
  const ExperimentResult layout = experiment_layout(config, domain);
  PipelineOptions options;
  options.argv = argv;
  PipelineOutcome outcome;
  outcome.trials = config.trials;
  outcome.rows = total * config.strategies.size();
  outcome.points = layout.points.size();
  outcome.seconds = clock.seconds();
  json run = provenance(options, clock);
  run["identity"] = first.at("identity");
  run["inputs"] = first.value("inputs", json());
  run["merged_shards"] = json::array();
  for (const Shard& shard : shards) run["merged_shards"].push_back(shard.dir.filename().string());
  commit_results(
      config, layout,
      [&](const std::function<void(std::string_view)>& line) {
        for (const std::string& text : texts) for_each_line(text, line);
      },
      out, [&run] { return run; }, {});
  outcome.written = experiment_dir;
  return outcome;
}

}  // namespace aspomdp
