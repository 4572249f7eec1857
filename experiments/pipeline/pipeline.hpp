// How `aspomdp run` executes a plan beyond one process's memory and lifetime. Its steps
// (run_pipeline in pipeline.cpp):
//   1. take the output: the folder checked writable and locked (a shard: its shards/ folder);
//   2. plan the jobs: the (point, trial) jobs of this run or shard, in fixed chunks;
//   3. open the checkpoint (checkpoint.hpp): resumed after a kill, refused if partial;
//   4. run the chunks not done, spread over the ranks of a cluster (cluster.hpp), each chunk's
//      rows to disk as it completes;
//   5. commit: a shard's rows.csv (shards.hpp, joined later by `aspomdp merge`), or the run's
//      trials.csv, summary.json and run.json (outputs.hpp).
// --until (until.hpp) adds trials in batches instead, in one process. Every way gives the
// bytes of a plain run.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "experiments/experiment.hpp"
#include "experiments/pipeline/cluster.hpp"
#include "experiments/pipeline/shards.hpp"
#include "experiments/pipeline/until.hpp"

namespace aspomdp {

struct PipelineOptions {
  std::filesystem::path out = "runs";
  int threads = 0;
  bool progress = true;
  bool resume = false;  // continue the checkpoint of a killed run
  bool force = false;   // discard a checkpoint
  std::optional<ShardSpec> shard;
  std::optional<UntilRule> until;
  size_t chunk_jobs = 64;              // (point, trial) jobs per checkpoint chunk
  bool share_trials = true;            // ExperimentPlan's shared trials (the rows are the same)
  std::vector<std::string> argv;       // for run.json
  std::filesystem::path config_path;   // for a shard's manifest: merge reloads the file
  std::vector<std::string> overrides;  // --set, in order
  Cluster* cluster = nullptr;          // null: one process
  // The signal that stops this run between jobs: the process's (the CLI's handlers set it), or
  // one of the caller's own, so that one of several runs in a process stops alone.
  std::atomic<int>* stop = &stop_signal;
};

struct PipelineOutcome {
  size_t rows = 0;    // written by this run (a shard: its part)
  size_t points = 0;  // of the whole experiment
  size_t jobs_run = 0, jobs_reused = 0;
  int trials = 0;
  double seconds = 0;
  std::filesystem::path written;  // the folder the result went to
  bool wrote = true;              // false on MPI ranks other than 0
  bool already_complete = false;  // --resume of a finished, unchanged run: nothing was run
};

PipelineOutcome run_pipeline(ExperimentConfig& config, const PipelineOptions& options);

}  // namespace aspomdp
