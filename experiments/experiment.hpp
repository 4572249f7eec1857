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
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include "core/base/statistics.hpp"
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

// oneTBB limited to `threads` workers while the result lives (0 or less: no limit).
std::unique_ptr<tbb::global_control> thread_limit(int threads);

struct PointDomains;

// The points and the domain's names, for a run's columns, without building any model.
ExperimentResult experiment_layout(const ExperimentConfig& config);

// A run made ready: the sweep expanded, the domain loaded, the scene models built. Any job
// (point, trial) can then be run on any thread, in any order, on any machine: its rows depend
// only on (config, seed, point, trial). run_experiment, the streaming runs of `aspomdp run`,
// shards and MPI ranks all go through run_job.
class ExperimentPlan {
 public:
  explicit ExperimentPlan(const ExperimentConfig& config);  // `config` must outlive the plan
  ~ExperimentPlan();
  ExperimentPlan(const ExperimentPlan&) = delete;
  ExperimentPlan& operator=(const ExperimentPlan&) = delete;

  // Names and points for the output columns (rows empty).
  const ExperimentResult& layout() const { return layout_; }
  const DomainConfig& base_domain() const { return *base_domain_; }
  size_t jobs() const;  // points x trials; job j is point j / trials, trial j % trials
  // The rows of job `job`, one per strategy, into rows[0 .. strategies).
  void run_job(size_t job, ExperimentRow* rows) const;
  void run_trial(size_t point, uint64_t trial, ExperimentRow* rows) const;

 private:
  struct Threads;
  const ExperimentConfig& config_;
  ExperimentResult layout_;
  std::unique_ptr<DomainConfig> base_domain_;
  std::unique_ptr<PointDomains> domains_;
  std::unique_ptr<Threads> threads_;
};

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
