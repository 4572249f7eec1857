// Paired experiments: a sweep of trial settings x strategies x trials (experiments/config.hpp),
// run in parallel with oneTBB; the rows are written by experiments/outputs.hpp.
//
// Trials are values and results are rows: every (point, trial) job is enumerated up front,
// each runs all strategies on the same world (paired), results land in a pre-sized vector,
// and files are written in index order -- byte-identical for any thread count.
#pragma once

#include <tbb/global_control.h>

#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "experiments/config.hpp"
#include "experiments/metrics.hpp"
#include "experiments/trial_runner.hpp"

namespace aspomdp {

struct RunOptions {
  int threads = 0;  // 0: oneTBB's default
  bool progress = true;
  bool share_answers = true;  // ExperimentPlan's answer cache
  bool share_trials = true;   // ExperimentPlan's shared trials
};

struct AnswerCacheStats {
  uint64_t lookups = 0, hits = 0;  // questions the caches were asked; answered from memory
};

// Thread-seconds so far, summed over the threads: in trials (all strategies of a job), and the
// part of that in clingo.
struct PlanTimes {
  double trials = 0, clingo = 0;
};

// Strategy-trials a plan simulated, and rows it wrote from another point's simulation of the
// same trial (ExperimentPlan's shared trials) instead.
struct TrialCounts {
  uint64_t run = 0, derived = 0;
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
struct TrialSharing;

// The points and the domain's names, for a run's columns, without building any model.
ExperimentResult experiment_layout(const ExperimentConfig& config);
// The same for the config's domain, loaded already.
ExperimentResult experiment_layout(const ExperimentConfig& config, const DomainConfig& domain);

// A run made ready: the sweep expanded, the domain loaded, the scene models built. Any job
// (point, trial) can then be run on any thread, in any order, on any machine: its rows depend
// only on (config, seed, point, trial). run_experiment, the streaming runs of `aspomdp run`,
// shards and MPI ranks all go through run_job.
class ExperimentPlan {
 public:
  // `config` must outlive the plan. `share_answers`: each thread's knowledge bases share their
  // answers across the points (AnswerCache), when two points draw the same worlds.
  // `share_trials`: a strategy's trial is simulated once for the points of a sweep that differ
  // only in what its robot does not read -- the knowledge, for a robot that reads no briefing,
  // and the time limit, for one whose choices do not read the time left (simulated to the
  // longest limit, the shorter ones' rows taken from its state there). Rows are the same
  // either way; sharing starts once expect_jobs() says which jobs will run.
  explicit ExperimentPlan(const ExperimentConfig& config, bool share_answers = true,
                          bool share_trials = true);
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
  // The jobs [begin, end) this process will run, each once: a shared trial is kept until the
  // last of them that needs it has taken its row. Call before running them; without it every
  // row is simulated on its own.
  void expect_jobs(const std::vector<std::pair<size_t, size_t>>& ranges) const;
  // Whether strategies may share trials between points (the sweep has a knowledge or time limit
  // axis): jobs of one trial at different points then best run close together.
  bool shares_trials() const;
  TrialCounts trial_counts() const;
  // The answer caches' questions and answers from memory so far, over all threads.
  // Both read every thread's counters: call them when no job is running.
  AnswerCacheStats answer_cache_stats() const;
  PlanTimes times() const;

 private:
  struct Threads;
  const ExperimentConfig& config_;
  bool share_answers_;
  ExperimentResult layout_;
  std::unique_ptr<DomainConfig> base_domain_;
  std::unique_ptr<PointDomains> domains_;
  std::unique_ptr<Threads> threads_;
  std::unique_ptr<TrialSharing> sharing_;
  void find_shared_trials(TrialContext& probe) const;
  TrialContext& context(size_t point) const;
  std::optional<TrialRecord> shared_record(size_t strategy, size_t point, uint64_t trial) const;
};

}  // namespace aspomdp
