// `aspomdp run --mpi`: the pipeline's Cluster over MPI's C API. Rank 0 shares which chunks a
// resumed checkpoint already holds; every rank computes its share of the rest (oneTBB threads
// inside each rank) and sends each chunk's rows to rank 0 as it completes; rank 0 stores
// them and writes the result. Only the main thread of a rank calls MPI (MPI_THREAD_FUNNELED).
#include <cstdlib>
#include <string>
#include <vector>

#include "experiments/cli/commands.hpp"
#include "experiments/pipeline/pipeline.hpp"

#ifdef ASPOMDP_HAVE_MPI
#include <mpi.h>

#include <chrono>
#include <deque>
#include <thread>

namespace aspomdp::cli {

namespace {

constexpr int chunk_tag = 1;

void finalize_mpi() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized) MPI_Finalize();
}

class MpiCluster final : public Cluster {
 public:
  MpiCluster() {
    int initialized = 0;
    MPI_Initialized(&initialized);
    if (!initialized) {
      int provided = 0;
      MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
      std::atexit(finalize_mpi);
    }
    // An error on one rank must end all of them: errors abort the job with their message.
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  int rank() const override { return rank_; }
  int size() const override { return size_; }

  std::vector<uint8_t> share_done(std::vector<uint8_t> done) override {
    unsigned long long n = done.size();
    MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
    done.resize(n);
    if (n > 0) MPI_Bcast(done.data(), static_cast<int>(n), MPI_UNSIGNED_CHAR, 0, MPI_COMM_WORLD);
    return done;
  }

  // Sent without waiting: rank 0 takes messages only between its own chunks, and a worker
  // must not stand idle until then.
  void send_chunk(size_t chunk, const std::string& rows) override {
    // The chunk's index travels in front of its rows, in one message.
    std::string& message = outgoing_.emplace_back(sizeof(unsigned long long), '\0');
    const unsigned long long index = chunk;
    message.replace(0, sizeof index, reinterpret_cast<const char*>(&index), sizeof index);
    message += rows;
    MPI_Request& request = requests_.emplace_back();
    MPI_Isend(message.data(), static_cast<int>(message.size()), MPI_CHAR, 0, chunk_tag,
              MPI_COMM_WORLD, &request);
  }

  void finish_sending() override {
    MPI_Waitall(static_cast<int>(requests_.size()), requests_.data(), MPI_STATUSES_IGNORE);
    requests_.clear();
    outgoing_.clear();
  }

  bool receive_chunk(size_t& chunk, std::string& rows, bool wait) override {
    MPI_Status status;
    int waiting = 0;
    // Polled rather than blocking, so that a stop signal is seen while waiting.
    while (true) {
      MPI_Iprobe(MPI_ANY_SOURCE, chunk_tag, MPI_COMM_WORLD, &waiting, &status);
      if (waiting || !wait || stop_signal.load() != 0) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    if (!waiting) return false;
    int bytes = 0;
    MPI_Get_count(&status, MPI_CHAR, &bytes);
    std::string message(static_cast<size_t>(bytes), '\0');
    MPI_Recv(message.data(), bytes, MPI_CHAR, status.MPI_SOURCE, chunk_tag, MPI_COMM_WORLD,
             MPI_STATUS_IGNORE);
    unsigned long long index = 0;
    message.copy(reinterpret_cast<char*>(&index), sizeof index);
    chunk = index;
    rows = message.substr(sizeof index);
    return true;
  }

 private:
  int rank_ = 0, size_ = 1;
  std::deque<std::string> outgoing_;  // stable addresses while their sends are in flight
  std::vector<MPI_Request> requests_;
};

}  // namespace

std::unique_ptr<Cluster> connect_mpi() { return std::make_unique<MpiCluster>(); }

void abort_mpi_ranks(int status) {
  int initialized = 0, finalized = 0;
  MPI_Initialized(&initialized);
  MPI_Finalized(&finalized);
  int size = 1;
  if (initialized && !finalized) MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (initialized && !finalized && size > 1) MPI_Abort(MPI_COMM_WORLD, status);
}

}  // namespace aspomdp::cli

#else

namespace aspomdp::cli {

std::unique_ptr<Cluster> connect_mpi() {
  throw InputError(
      "--mpi: this aspomdp was built without MPI (install libopenmpi-dev, e.g. with scripts/setup, "
      "and rebuild)");
}

void abort_mpi_ranks(int) {}

}  // namespace aspomdp::cli

#endif
