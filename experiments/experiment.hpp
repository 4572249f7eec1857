// Paired experiments: a sweep of trial settings x strategies x trials, run in parallel with
// oneTBB, written as CSV (one row per trial x strategy x point) and a JSON summary with
// per-strategy statistics and paired tests between every two strategies.
//
// Trials are values and results are rows: every (point, trial) job is enumerated up front,
// each runs all strategies on the same world (paired), results land in a pre-sized vector,
// and files are written in index order -- byte-identical for any thread count.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/statistics.hpp"
#include "experiments/parameters.hpp"
#include "experiments/strategy.hpp"
#include "experiments/trial_runner.hpp"

namespace aspomdp {

struct StrategyEntry {
  std::string name;                  // label in the outputs
  const Strategy* strategy = nullptr;  // in the registry
  StrategyOptions options;
};

struct SweepAxis {
  std::string parameter;
  std::vector<double> values;
  // Only for the "target_classes" axis, whose values are class names: the class sets, one per
  // point (values then hold their positions 0, 1, ...).
  std::vector<std::vector<std::string>> class_sets;
};
// How a sweep value appears in trials.csv and summary.json: the number, or for the
// "target_classes" axis the class names joined by "|".
std::string axis_value_text(const SweepAxis& axis, double value);

struct ExperimentConfig {
  std::string name;
  std::string source;
  nlohmann::json document;  // echoed into summary.json
  std::filesystem::path domain_path;
  int trials = 100;
  uint64_t seed = 1;
  std::vector<StrategyEntry> strategies;
  nlohmann::json settings = nlohmann::json::object();  // parameter -> value, before the sweep
  std::vector<SweepAxis> sweep;                         // cartesian product, in order
  std::vector<std::string> target_classes;              // the target is drawn among these
                                                        // (a sweep may vary them per point)
};

ExperimentConfig load_experiment(const std::filesystem::path& path);
// The same from a document already read (its "extends" resolved); `source` labels errors and
// `base_dir` resolves the domain's file name.
ExperimentConfig parse_experiment(nlohmann::json document, const std::string& source,
                                  const std::filesystem::path& base_dir);
// --set key=value (a parameter, or trials / seed). Throws InputError with a suggestion.
void apply_override(ExperimentConfig& config, const std::string& assignment);

// Every point of the sweep with its settings; validates values (tau in (0,1), beta > 0, ...).
std::vector<PointSettings> expand_sweep(const ExperimentConfig& config);

struct RunOptions {
  int threads = 0;  // 0: oneTBB's default
  bool progress = true;
};

struct ExperimentRow {
  int point = 0;
  uint64_t trial = 0;
  int strategy = 0;
  TrialRecord record;
};

struct ExperimentResult {
  std::vector<std::string> class_names, room_names;  // of the domain, for the CSV
  std::vector<PointSettings> points;
  std::vector<ExperimentRow> rows;  // point-major, then trial, then strategy
  double seconds = 0;
};

ExperimentResult run_experiment(const ExperimentConfig& config, const RunOptions& options);

// One column of trials.csv (and of any table built from the rows): its name, and its text for
// a row ("" where the row's strategy does not define it).
struct Column {
  std::string name;
  std::function<std::string(const ExperimentRow& row)> text;
};
// The columns in order: identity, one per sweep axis, the truth, the outcome.
std::vector<Column> trial_columns(const ExperimentConfig& config, const ExperimentResult& result);

void write_outputs(const ExperimentConfig& config, const ExperimentResult& result,
                   const std::filesystem::path& directory);
// One paired comparison as summary.json's "pairs" and `aspomdp stats` print it.
nlohmann::json paired_test_json(const nlohmann::json& point, const std::string& a, const std::string& b,
                                const std::string& metric, const PairedTest& test);
// Keeps a second run out of DIRECTORY/<experiment> while this one lives (flock on a lock file
// beside it); a second run is refused with an InputError.
class OutputLock {
 public:
  OutputLock(const std::filesystem::path& directory, const std::string& experiment);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

 private:
  std::filesystem::path path_;
  std::filesystem::path created_;  // the output folder, when this lock created it
  int fd_ = -1;
};

inline constexpr int max_trials = 10'000'000;  // per point

// Creates DIRECTORY/<experiment> and proves it writable, before a long run starts.
void check_output_directory(const ExperimentConfig& config, const std::filesystem::path& directory);

// The git revision this binary was built from; "-dirty" marks uncommitted changes.
const char* git_revision();

// Metrics that summaries and paired tests cover.
const std::vector<std::string>& metric_names();
double metric_value(const TrialRecord& record, const std::string& metric);  // NaN: not defined

std::string format_number(double x);  // shortest round-trip text; "" for NaN

}  // namespace aspomdp
