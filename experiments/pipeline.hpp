// How `aspomdp run` executes a plan beyond one process's memory and lifetime: the (point,
// trial) jobs in fixed chunks whose rows go to disk as each completes (a checkpoint), resumed
// after a kill; a contiguous part of the jobs as a shard, merged later; chunks spread over MPI
// ranks; and trials added in deterministic batches until a precision target is met. Every way
// ends in the same commit (run_files.hpp) and gives the bytes of a plain run.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiments/experiment.hpp"

namespace aspomdp {

// Where MPI ranks meet (experiments/cli/mpi_cluster.cpp); the pipeline knows no MPI.
class Cluster {
 public:
  virtual ~Cluster() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  // Rank 0's list of chunks already done (a resumed checkpoint), given to every rank.
  virtual std::vector<uint8_t> share_done(std::vector<uint8_t> done) = 0;
  // From a worker to rank 0: one chunk's rows; finish_sending waits until all have left.
  virtual void send_chunk(size_t chunk, const std::string& rows) = 0;
  virtual void finish_sending() = 0;
  // Rank 0: the next chunk from any worker; false when none is waiting and `wait` is false.
  virtual bool receive_chunk(size_t& chunk, std::string& rows, bool wait) = 0;
};

struct ShardSpec {
  int index = 0;  // K in K/N
  int count = 1;  // N
};

// --until METRIC:ci95<X: batches of the file's trial count until every point's 95 % CI
// half-width of METRIC is below X for every strategy that defines METRIC.
struct UntilRule {
  std::string metric;
  double half_width = 0;
  int max_trials = 0;  // 0: 100 batches
};
UntilRule parse_until(const std::string& text, int max_trials);

struct PipelineOptions {
  std::filesystem::path out = "results";
  int threads = 0;
  bool progress = true;
  bool resume = false;  // continue the checkpoint of a killed run
  bool force = false;   // discard a checkpoint
  std::optional<ShardSpec> shard;
  std::optional<UntilRule> until;
  size_t chunk_jobs = 64;  // (point, trial) jobs per checkpoint chunk
  std::vector<std::string> argv;           // for run.json
  std::filesystem::path config_path;       // for a shard's manifest: merge reloads the file
  std::vector<std::string> overrides;      // --set, in order
  Cluster* cluster = nullptr;              // null: one process
};

struct PipelineOutcome {
  size_t rows = 0;
  size_t jobs_run = 0, jobs_reused = 0;
  int trials = 0;
  double seconds = 0;
  std::filesystem::path written;  // the folder the result went to
  bool wrote = true;              // false on MPI ranks other than 0
};

PipelineOutcome run_pipeline(ExperimentConfig& config, const PipelineOptions& options);

// `aspomdp merge DIR/<experiment>`: the shards under DIR/<experiment>/shards/ checked for one
// configuration and every job exactly once, then committed as a plain run's files.
// `config_path`: where the experiment file is now, when not where the shards recorded it.
PipelineOutcome merge_shards(const std::filesystem::path& experiment_dir, const std::filesystem::path& config_path,
                             const std::vector<std::string>& argv);

// A run stopped by SIGINT or SIGTERM: its finished chunks are on disk.
class Interrupted : public std::runtime_error {
 public:
  Interrupted(int signal, const std::string& message) : std::runtime_error(message), signal_(signal) {}
  int signal() const { return signal_; }

 private:
  int signal_;
};
// Set from a signal handler; every job checks it before it starts.
extern std::atomic<int> stop_signal;

// 64-bit FNV-1a, as 16 hex digits: manifests' checksums and config identities.
class Fnv1a {
 public:
  void update(std::string_view text);
  std::string hex() const;

 private:
  uint64_t hash_ = 14695981039346656037ull;
};
std::string fnv1a_hex(std::string_view text);

}  // namespace aspomdp
