// Chunks spread over the ranks of a cluster: a chunk is a contiguous range of (point, trial)
// jobs; rank r computes pending chunks r, r + ranks, ...; rank 0 stores its own and the
// workers' as they arrive. The pipeline knows no MPI: experiments/cli/mpi_cluster.cpp
// implements Cluster over it.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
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
  // From a worker to rank 0: one chunk's rows.
  virtual void send_chunk(size_t chunk, const std::string& rows) = 0;
  // Every rank, its chunks done: a worker waits until rank 0 has taken all it sent, rank 0
  // until every worker has finished.
  virtual void finish() = 0;
  // Rank 0: the next chunk from any worker; false when none is waiting and `wait` is false.
  virtual bool receive_chunk(size_t& chunk, std::string& rows, bool wait) = 0;
  virtual size_t chunks_sent() const = 0;

  // A signal to one rank stops them all, each between two jobs. A rank that stops (signalled,
  // or told by another) calls stop_all: rank 0 tells every worker and stores what they still
  // send until each has said it is done; a signalled worker tells rank 0 first, then lets its
  // chunks in flight arrive. A rank the others did not answer within seconds (one in a long
  // trial) is abandoned: only end_all_ranks ends the job then.
  virtual void stop_all(int signal, const std::function<void(size_t, std::string&&)>& store) = 0;
  // Sets stop_signal when another rank has stopped; between jobs, on the main thread.
  virtual void poll_stop() = 0;
  // The rank whose signal stopped the run: this one, or the one another rank was told of.
  virtual int stopped_by() const = 0;
  virtual bool abandoned() const = 0;
  [[noreturn]] virtual void end_all_ranks(int status) = 0;
};

struct JobRange {
  size_t begin = 0, end = 0;
  size_t size() const { return end - begin; }
};
// `range` cut into pieces of `chunk_jobs` jobs (the last may be shorter).
std::vector<JobRange> chunks_of(JobRange range, size_t chunk_jobs);

// Computes the chunks not yet `done`: on rank 0 (or alone) into `checkpoint` as each finishes
// (and the workers' as they arrive), on the other ranks sent to rank 0. `cluster` null: alone.
// A signal in `stop` stops it between two jobs.
void run_chunks(const ExperimentPlan& plan, const ExperimentConfig& config,
                const std::vector<JobRange>& chunks, Checkpoint* checkpoint,
                std::vector<uint8_t>& done, Cluster* cluster, Progress& progress,
                const std::atomic<int>& stop);

}  // namespace aspomdp
