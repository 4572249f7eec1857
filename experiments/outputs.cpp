// What a run writes: trials.csv from the column table, summary.json with statistics and
// paired tests. The commit protocol: both files are written into a fresh folder beside the
// target, every write, fsync and close checked; the folder is then swapped in with one atomic
// rename (renameat2 RENAME_EXCHANGE), so a crash at any moment leaves either the complete old
// result or the complete new one, never a new CSV beside an old summary.
#include <cerrno>
#include <cmath>
#include <charconv>
#include <cstring>
#include <fstream>
#include <memory>

#include <fcntl.h>
#include <stdio.h>
#include <sys/file.h>
#include <unistd.h>

#include "core/base/statistics.hpp"
#include "experiments/experiment.hpp"
#include "experiments/run_files.hpp"

#include "aspomdp_revision.hpp"

namespace aspomdp {

using nlohmann::json;

const char* git_revision() { return ASPOMDP_GIT_REVISION; }

namespace {

[[noreturn]] void fail_io(const std::filesystem::path& path, const char* what) {
  throw InputError(path.string() + ": " + what + ": " + std::strerror(errno));
}

}  // namespace

DurableFile::DurableFile(std::filesystem::path path) : path_(std::move(path)) {
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) fail_io(path_, "cannot create");
}

DurableFile::~DurableFile() {
  if (fd_ >= 0) ::close(fd_);
}

void DurableFile::write(std::string_view text) {
  buffer_.append(text);
  if (buffer_.size() >= (1u << 20)) flush();
}

void DurableFile::flush() {
  size_t done = 0;
  while (done < buffer_.size()) {
    const ssize_t n = ::write(fd_, buffer_.data() + done, buffer_.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail_io(path_, "write failed");
    done += static_cast<size_t>(n);
  }
  buffer_.clear();
}

// Makes the whole text durable, or says why not (a full disk, say).
void DurableFile::close() {
  flush();
  if (::fsync(fd_) != 0) fail_io(path_, "fsync failed");
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) fail_io(path_, "close failed");
}

void write_durably(const std::filesystem::path& path, std::string_view text) {
  DurableFile file(path);
  file.write(text);
  file.close();
}

void sync_directory(const std::filesystem::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) fail_io(dir, "cannot open the folder to sync it");
  const int result = ::fsync(fd);
  ::close(fd);
  if (result != 0) fail_io(dir, "fsync of the folder failed");
}

// Puts the complete folder `fresh` where `target` is, in one step when the filesystem can
// exchange two names atomically; the old result is then removed.
void swap_in(const std::filesystem::path& fresh, const std::filesystem::path& target) {
  std::error_code ec;
  if (!std::filesystem::exists(target, ec)) {
    if (::rename(fresh.c_str(), target.c_str()) != 0) fail_io(target, "cannot move the new results into place");
  } else if (::renameat2(AT_FDCWD, fresh.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) != 0) {
    // No atomic exchange here (an old kernel or filesystem): two renames, the old result kept
    // beside until the new one is in place.
    const std::filesystem::path old = fresh.string() + ".old";
    if (::rename(target.c_str(), old.c_str()) != 0) fail_io(target, "cannot move the old results aside");
    if (::rename(fresh.c_str(), target.c_str()) != 0) fail_io(target, "cannot move the new results into place");
    std::filesystem::remove_all(old, ec);
  } else {
    std::filesystem::remove_all(fresh, ec);  // after the exchange, `fresh` holds the old result
  }
  sync_directory(target.parent_path().empty() ? "." : target.parent_path());
}

namespace {

json summary_json(const Summary& s) {
  return {{"n", s.n}, {"mean", s.mean}, {"std", s.std}, {"ci95", {s.ci_low, s.ci_high}}};
}

// A column whose text is a metric (empty where the strategy does not define it).
Column metric_column(const std::string& metric) {
  return {metric, [metric](const ExperimentRow& row) { return format_number(metric_value(row.record, metric)); }};
}

json point_values_json(const ExperimentConfig& config, const PointSettings& point) {
  json values = json::object();
  for (size_t a = 0; a < config.sweep.size(); ++a) {
    const SweepAxis& axis = config.sweep[a];
    if (axis.class_sets.empty()) {
      values[axis.parameter] = point.values[a];
    } else {
      values[axis.parameter] = axis_value_text(axis, point.values[a]);
    }
  }
  return values;
}

}  // namespace

std::string csv_header(const std::vector<Column>& columns) {
  std::string line;
  for (size_t c = 0; c < columns.size(); ++c) line += (c ? "," : "") + columns[c].name;
  return line;
}

std::string csv_line(const std::vector<Column>& columns, const ExperimentRow& row) {
  std::string line;
  for (size_t c = 0; c < columns.size(); ++c) line += (c ? "," : "") + columns[c].text(row);
  return line;
}

SummaryBuilder::SummaryBuilder(const ExperimentConfig& config, const std::vector<Column>& columns, size_t metric)
    : config_(config), metric_(metric), values_(config.strategies.size()) {
  auto column = [&columns](const std::string& name) {
    for (size_t c = 0; c < columns.size(); ++c) {
      if (columns[c].name == name) return c;
    }
    throw std::logic_error("trials.csv has no column " + name);
  };
  point_column_ = column("point");
  strategy_column_ = column("strategy");
  metric_column_ = column(metric_names().at(metric));
  for (size_t s = 0; s < config.strategies.size(); ++s) strategy_index_[config.strategies[s].name] = s;
}

// The cells of a row are its text: metrics are written in shortest round-trip form, so the
// numbers read back are the numbers the trial produced, and a summary built from shards or
// chunks equals one built from the rows in memory.
void SummaryBuilder::add_line(std::string_view line) {
  auto cell = [&line](size_t index) {
    size_t start = 0;
    for (size_t i = 0; i < index; ++i) start = line.find(',', start) + 1;
    return line.substr(start, line.find(',', start) - start);
  };
  const std::string_view point_cell = cell(point_column_);
  long point = -1;
  std::from_chars(point_cell.data(), point_cell.data() + point_cell.size(), point);
  if (point != current_point_) {
    if (current_point_ >= 0) flush_point();
    if (point != current_point_ + 1) throw std::logic_error("trials rows out of point order");
    current_point_ = point;
  }
  const auto strategy = strategy_index_.find(std::string(cell(strategy_column_)));
  if (strategy == strategy_index_.end()) throw std::logic_error("a row of an unknown strategy");
  const std::string_view value_cell = cell(metric_column_);
  double value = std::nan("");
  if (!value_cell.empty()) std::from_chars(value_cell.data(), value_cell.data() + value_cell.size(), value);
  values_[strategy->second].push_back(value);
}

// The point's summary of the metric per strategy, and its paired tests for every two
// strategies when the metric is one that summary.json pairs.
void SummaryBuilder::flush_point() {
  const size_t strategies = config_.strategies.size();
  std::vector<json>& summaries = summaries_.emplace_back();
  for (size_t s = 0; s < strategies; ++s) {
    std::vector<double> v = values_[s];
    std::erase_if(v, [](double x) { return std::isnan(x); });
    summaries.push_back(summary_json(summarize(v)));
  }
  std::vector<json>& pairs = pairs_.emplace_back();
  const auto& paired = paired_metrics();
  const bool pairs_wanted = std::find(paired.begin(), paired.end(), metric_names()[metric_]) != paired.end();
  const json point = point_values_json(config_, points_->at(static_cast<size_t>(current_point_)));
  for (size_t a = 0; a < strategies; ++a) {
    for (size_t b = a + 1; b < strategies; ++b) {
      std::vector<double> x, y;
      for (size_t t = 0; pairs_wanted && t < values_[a].size() && t < values_[b].size(); ++t) {
        if (!std::isnan(values_[a][t]) && !std::isnan(values_[b][t])) {
          x.push_back(values_[a][t]);
          y.push_back(values_[b][t]);
        }
      }
      pairs.push_back(x.empty() ? json() : paired_test_json(point, config_.strategies[a].name, config_.strategies[b].name,
                                                            metric_names()[metric_], paired_test(x, y)));
    }
  }
  for (auto& v : values_) v.clear();
}

void SummaryBuilder::finish(const std::vector<PointSettings>& points) {
  points_ = &points;
  if (current_point_ >= 0) flush_point();
  current_point_ = -1;
  // The next metric's pass must not find this one's rows still held.
  for (auto& v : values_) std::vector<double>().swap(v);
}

const std::vector<std::string>& paired_metrics() {
  static const std::vector<std::string> metrics = {"time", "accuracy", "error_cells"};
  return metrics;
}

// summary.json from the rows, one pass a metric: memory holds one metric of one point.
json build_summary(const ExperimentConfig& config, const ExperimentResult& layout, const std::vector<Column>& columns,
                   const LineSource& lines, const std::function<void(std::string_view)>& first_pass_also) {
  const std::vector<std::string>& metrics = metric_names();
  std::vector<std::unique_ptr<SummaryBuilder>> builders;
  for (size_t m = 0; m < metrics.size(); ++m) {
    auto& builder = *builders.emplace_back(std::make_unique<SummaryBuilder>(config, columns, m));
    builder.set_points(layout.points);
    lines([&](std::string_view line) {
      if (m == 0 && first_pass_also) first_pass_also(line);
      builder.add_line(line);
    });
    builder.finish(layout.points);
  }
  json points = json::array(), pairs = json::array();
  const size_t strategies = config.strategies.size();
  for (size_t p = 0; p < layout.points.size(); ++p) {
    json by_strategy = json::object();
    for (size_t s = 0; s < strategies; ++s) {
      json summaries = json::object();
      for (size_t m = 0; m < metrics.size(); ++m) summaries[metrics[m]] = builders[m]->summaries().at(p).at(s);
      by_strategy[config.strategies[s].name] = summaries;
    }
    points.push_back({{"point", point_values_json(config, layout.points[p])}, {"strategies", by_strategy}});
    for (size_t k = 0; k < strategies * (strategies - 1) / 2; ++k) {
      for (const std::string& metric : paired_metrics()) {
        const size_t m = static_cast<size_t>(std::find(metrics.begin(), metrics.end(), metric) - metrics.begin());
        const json& pair = builders[m]->pairs().at(p).at(k);
        if (!pair.is_null()) pairs.push_back(pair);
      }
    }
  }
  return {{"experiment", config.name},
          {"config", config.document},
          {"settings", config.settings},
          {"trials", config.trials},
          {"seed", config.seed},
          {"git_revision", git_revision()},
          {"points", points},
          {"pairs", pairs}};
}

std::vector<Column> trial_columns(const ExperimentConfig& config, const ExperimentResult& result) {
  const std::string seed = std::to_string(config.seed);
  std::vector<Column> columns = {
      {"experiment", [&config](const ExperimentRow&) { return config.name; }},
      {"point", [](const ExperimentRow& row) { return std::to_string(row.point); }},
      {"trial", [](const ExperimentRow& row) { return std::to_string(row.trial); }},
      {"strategy", [&config](const ExperimentRow& row) { return config.strategies[static_cast<size_t>(row.strategy)].name; }},
      {"seed", [seed](const ExperimentRow&) { return seed; }},
  };
  for (size_t a = 0; a < config.sweep.size(); ++a) {
    columns.push_back({config.sweep[a].parameter, [&config, &result, a](const ExperimentRow& row) {
                         return axis_value_text(config.sweep[a], result.points[static_cast<size_t>(row.point)].values[a]);
                       }});
  }
  const std::vector<Column> outcome = {
      {"target_class",
       [&result](const ExperimentRow& row) { return result.class_names[static_cast<size_t>(row.record.world.target_class)]; }},
      {"target_present", [](const ExperimentRow& row) { return std::string(row.record.result.target_present ? "1" : "0"); }},
      {"true_room",
       [&result](const ExperimentRow& row) {
         const int room = row.record.true_room;
         return room >= 0 ? result.room_names[static_cast<size_t>(room)] : std::string();
       }},
      {"true_cell", [](const ExperimentRow& row) { return std::to_string(row.record.result.true_cell); }},
      {"reported_cell", [](const ExperimentRow& row) { return std::to_string(row.record.result.reported_cell); }},
      {"error_cells", [](const ExperimentRow& row) { return format_number(row.record.result.error_cells); }},
      {"accuracy", [](const ExperimentRow& row) { return format_number(row.record.result.accuracy); }},
      metric_column("time"),
      {"terminated_by", [](const ExperimentRow& row) { return std::string(to_string(row.record.result.terminated_by)); }},
      metric_column("scenes"),
      {"events", [](const ExperimentRow& row) { return std::to_string(row.record.result.events); }},
      {"revisions", [](const ExperimentRow& row) { return std::to_string(row.record.result.revisions); }},
      metric_column("found"),
      metric_column("claimed_present"),
      metric_column("top1_correct"),
      metric_column("top2_correct"),
      {"existence_error", [](const ExperimentRow& row) { return format_number(row.record.existence_error); }},
  };
  columns.insert(columns.end(), outcome.begin(), outcome.end());
  return columns;
}

json paired_test_json(const json& point, const std::string& a, const std::string& b,
                      const std::string& metric, const PairedTest& test) {
  return {{"point", point}, {"a", a}, {"b", b}, {"metric", metric}, {"n", test.n},
          {"mean_diff", test.mean_diff}, {"ci95", {test.ci_low, test.ci_high}}, {"t", test.t},
          {"p_t", test.p_t}, {"wilcoxon_w", test.wilcoxon_w}, {"p_wilcoxon", test.p_wilcoxon}};
}

void check_output_directory(const ExperimentConfig& config, const std::filesystem::path& directory) {
  const std::filesystem::path dir = directory / config.name;
  // The folders this check creates, deepest last: it removes them again, so that a run refused
  // later (a missing domain file, say) leaves no empty output folder behind.
  std::vector<std::filesystem::path> created;
  for (std::filesystem::path p = dir; !p.empty() && !std::filesystem::exists(p); p = p.parent_path()) {
    created.insert(created.begin(), p);
    if (p == p.parent_path()) break;
  }
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) throw InputError(dir.string() + ": cannot create the output directory: " + error.message());
  const std::string problem = write_problem(dir);
  for (auto p = created.rbegin(); p != created.rend(); ++p) std::filesystem::remove(*p, error);
  if (!problem.empty()) throw InputError(dir.string() + ": the output directory is not writable (" + problem + ")");
}

std::string write_problem(const std::filesystem::path& dir) {
  // The probe writes bytes and syncs them: a full disk fails here, before the run, not after
  // it. Its name is the process's own, so shards starting together do not share one.
  const std::filesystem::path probe = dir / (".write_test-" + std::to_string(::getpid()));
  std::string problem;
  try {
    write_durably(probe, std::string(4096, '\n'));
  } catch (const InputError& e) {
    problem = e.what();
  }
  std::error_code error;
  std::filesystem::remove(probe, error);
  return problem;
}

void commit_results(const ExperimentConfig& config, const ExperimentResult& layout, const LineSource& lines,
                    const std::filesystem::path& directory, const nlohmann::json& run_info,
                    const std::vector<std::string>& carried) {
  check_output_directory(config, directory);
  const std::filesystem::path dir = directory / config.name;
  const std::filesystem::path fresh = directory / ("." + config.name + ".new-" + std::to_string(::getpid()));
  std::error_code ec;
  std::filesystem::remove_all(fresh, ec);
  if (!std::filesystem::create_directory(fresh, ec)) {
    throw InputError(fresh.string() + ": cannot create the folder for the new results: " + ec.message());
  }
  try {
    const std::vector<Column> columns = trial_columns(config, layout);
    DurableFile csv(fresh / "trials.csv");
    csv.write(csv_header(columns) + "\n");
    const json summary = build_summary(config, layout, columns, lines, [&csv](std::string_view line) {
      csv.write(line);
      csv.write("\n");
    });
    csv.close();
    write_durably(fresh / "summary.json", summary.dump(1) + "\n");
    if (!run_info.is_null()) write_durably(fresh / "run.json", run_info.dump(1) + "\n");
    // Folders of the old result that belong to the new one too (the shards a merge read).
    for (const std::string& name : carried) {
      if (std::filesystem::exists(dir / name, ec) && ::rename((dir / name).c_str(), (fresh / name).c_str()) != 0) {
        fail_io(dir / name, "cannot carry the folder over to the new results");
      }
    }
    sync_directory(fresh);
    swap_in(fresh, dir);
  } catch (...) {
    for (const std::string& name : carried) {
      if (std::filesystem::exists(fresh / name, ec)) ::rename((fresh / name).c_str(), (dir / name).c_str());
    }
    std::filesystem::remove_all(fresh, ec);  // the old result stays as it was
    throw;
  }
}

void write_outputs(const ExperimentConfig& config, const ExperimentResult& result,
                   const std::filesystem::path& directory) {
  const std::vector<Column> columns = trial_columns(config, result);
  commit_results(config, result, [&](const std::function<void(std::string_view)>& line) {
    for (const ExperimentRow& row : result.rows) line(csv_line(columns, row));
  }, directory, nullptr, {});
}

OutputLock::OutputLock(const std::filesystem::path& directory, const std::string& experiment) {
  std::error_code ec;
  if (!std::filesystem::exists(directory, ec)) {
    std::filesystem::create_directories(directory, ec);
    created_ = directory;
  }
  path_ = directory / ("." + experiment + ".lock");
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) fail_io(path_, "cannot create the lock file");
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    fd_ = -1;
    throw InputError((directory / experiment).string() + ": another run is writing these results (" + path_.string() +
                     " is locked); wait for it or choose another --out");
  }
}

OutputLock::~OutputLock() {
  if (fd_ < 0) return;
  std::error_code ec;
  std::filesystem::remove(path_, ec);
  ::close(fd_);
  // A run refused after the lock was taken leaves no empty output folder behind.
  if (!created_.empty()) std::filesystem::remove(created_, ec);  // only removes it if empty
}

}  // namespace aspomdp
