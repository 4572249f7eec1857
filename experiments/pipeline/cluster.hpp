// Chunks spread over the ranks of a cluster: a chunk is a contiguous range of (point, trial)
// jobs; rank r computes pending chunks r, r + ranks, ...; rank 0 stores its own and the
// workers' as they arrive. The pipeline knows no MPI: experiments/cli/mpi_cluster.cpp
// implements Cluster over it.
#pragma once

#include <atomic>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/base/stop.hpp"
#include "experiments/experiment.hpp"

namespace aspomdp {

class Checkpoint;
class Progress;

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

struct JobRange {
  size_t begin = 0, end = 0;
  size_t size() const { return end - begin; }
};
// `range` cut into pieces of `chunk_jobs` jobs (the last may be shorter).
std::vector<JobRange> chunks_of(JobRange range, size_t chunk_jobs);

// Computes the chunks not yet `done`: on rank 0 (or alone) into `checkpoint` as each finishes
// (and the workers' as they arrive), on the other ranks sent to rank 0. `cluster` null: alone.
void run_chunks(const ExperimentPlan& plan, const ExperimentConfig& config,
                const std::vector<JobRange>& chunks, Checkpoint* checkpoint,
                std::vector<uint8_t>& done, Cluster* cluster, Progress& progress);

}  // namespace aspomdp
