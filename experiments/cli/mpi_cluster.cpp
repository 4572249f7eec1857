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

#include <algorithm>
#include <chrono>
#include <deque>
#include <thread>

namespace aspomdp::cli {

namespace {

// Messages: a worker sends its chunks, then one `done`; rank 0 answers every worker with one
// `release` once it has all it will take, so no message is left unreceived when the ranks
// finalise. A stop (one int: the signal, and the rank it was sent to) goes from a signalled
// worker to rank 0, and from a stopping rank 0 to every worker not yet done.
constexpr int chunk_tag = 1;
constexpr int stop_tag = 2;
constexpr int done_tag = 3;
constexpr int release_tag = 4;
// How long a stopping rank waits for the others: more than a job between two polls takes
// in any shipped configuration; past it, MPI_Abort ends the job.
constexpr auto stop_patience = std::chrono::seconds(10);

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
    done_.assign(static_cast<size_t>(size_), false);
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
    ++sent_;
    // The chunk's index travels in front of its rows, in one message.
    std::string& message = outgoing_.emplace_back(sizeof(unsigned long long), '\0');
    const unsigned long long index = chunk;
    message.replace(0, sizeof index, reinterpret_cast<const char*>(&index), sizeof index);
    message += rows;
    MPI_Isend(message.data(), static_cast<int>(message.size()), MPI_CHAR, 0, chunk_tag,
              MPI_COMM_WORLD, &requests_.emplace_back());
  }
  size_t chunks_sent() const override { return sent_; }

  // All chunks are in once finish is called: what rank 0 still receives is the workers' done.
  void finish() override {
    if (rank_ == 0) {
      std::string rows;
      size_t chunk = 0;
      while (workers_done() < size_ - 1) {
        if (!next_message(rows, chunk, false))
          std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
      release_workers();
    } else if (!settle_as_worker(false)) {
      abandoned_ = true;
    }
  }

  bool receive_chunk(size_t& chunk, std::string& rows, bool wait) override {
    return next_message(rows, chunk, wait);
  }

  void poll_stop() override {
    if (rank_ != 0) {
      take_from_rank0();
      return;
    }
    int waiting = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, stop_tag, MPI_COMM_WORLD, &waiting, &status);
    if (!waiting) return;
    int value = 0;
    MPI_Recv(&value, 1, MPI_INT, status.MPI_SOURCE, stop_tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    note_stop(value);
  }

  void stop_all(int signal, const std::function<void(size_t, std::string&&)>& store) override {
    if (stopped_by_ < 0) stopped_by_ = rank_;
    if (rank_ != 0) {
      if (!settled_ && !abandoned_ && !settle_as_worker(true, signal)) abandoned_ = true;
      return;
    }
    for (int w = 1; w < size_; ++w) {
      if (!done_[static_cast<size_t>(w)]) send_int(signal | stopped_by_ << 8, w, stop_tag);
    }
    const auto deadline = std::chrono::steady_clock::now() + stop_patience;
    std::string rows;
    size_t chunk = 0;
    while (workers_done() < size_ - 1 && std::chrono::steady_clock::now() < deadline) {
      if (next_message(rows, chunk, false)) {
        store(chunk, std::move(rows));
      } else {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    }
    if (workers_done() < size_ - 1) {
      abandoned_ = true;
      return;
    }
    release_workers();
  }

  int stopped_by() const override { return stopped_by_ < 0 ? rank_ : stopped_by_; }
  bool abandoned() const override { return abandoned_; }

  [[noreturn]] void end_all_ranks(int status) override {
    MPI_Abort(MPI_COMM_WORLD, status);
    std::_Exit(status);
  }

 private:
  int workers_done() const {
    return static_cast<int>(std::count(done_.begin() + 1, done_.end(), true));
  }

  void send_int(int value, int to, int tag) {
    // Small and eager: it leaves at once; its buffer stays alive in ints_ until the end.
    MPI_Request request;
    MPI_Isend(&ints_.emplace_back(value), 1, MPI_INT, to, tag, MPI_COMM_WORLD, &request);
    MPI_Request_free(&request);
  }

  // Rank 0: takes the workers' messages in the order each sent them (one probe for any tag),
  // until a chunk, which goes to `rows` (true returned). A stop sets stop_signal and ends the
  // call; a done is counted. Polled rather than blocking, so that this rank's own signal is
  // seen while waiting.
  bool next_message(std::string& rows, size_t& chunk, bool wait) {
    while (true) {
      int waiting = 0;
      MPI_Status status;
      MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &waiting, &status);
      if (!waiting) {
        if (!wait || stop_signal.load() != 0) return false;
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        continue;
      }
      if (status.MPI_TAG == chunk_tag) {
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
      int value = 0;
      MPI_Recv(&value, 1, MPI_INT, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
               MPI_STATUS_IGNORE);
      if (status.MPI_TAG == done_tag) done_[static_cast<size_t>(status.MPI_SOURCE)] = true;
      if (status.MPI_TAG == stop_tag) {
        note_stop(value);
        return false;
      }
    }
  }

  void note_stop(int message) {
    if (stopped_by_ < 0) stopped_by_ = message >> 8;
    int expected = 0;
    stop_signal.compare_exchange_strong(expected, message & 0xff);
  }

  void release_workers() {
    for (int w = 1; w < size_; ++w) send_int(0, w, release_tag);
  }

  // A worker: takes one message from rank 0 if one is waiting (a stop or the release); true
  // when it was the release.
  bool take_from_rank0() {
    int waiting = 0;
    MPI_Status status;
    MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &waiting, &status);
    if (!waiting) return false;
    int value = 0;
    MPI_Recv(&value, 1, MPI_INT, 0, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (status.MPI_TAG == stop_tag) {
      told_to_stop_ = true;
      note_stop(value);
    }
    return status.MPI_TAG == release_tag;
  }

  // A worker's end: its chunks in flight delivered, `done` sent, then rank 0's release awaited.
  // A signal of this rank's own (now or before) is passed to rank 0 once. Stopping, the wait is
  // bounded; false when rank 0 did not answer.
  bool settle_as_worker(bool stopping, int signal = 0) {
    auto deadline = std::chrono::steady_clock::now() + stop_patience;
    auto tell_rank0 = [&](int s) {
      if (told_to_stop_ || asked_rank0_) return;
      asked_rank0_ = true;
      send_int(s | rank_ << 8, 0, stop_tag);
    };
    if (stopping) tell_rank0(signal);
    bool released = false;
    for (bool sent = false; !sent;) {
      int complete = 0;
      MPI_Testall(static_cast<int>(requests_.size()), requests_.data(), &complete,
                  MPI_STATUSES_IGNORE);
      sent = complete != 0;
      released = take_from_rank0() || released;
      if (!sent) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      if (stopping && std::chrono::steady_clock::now() > deadline) return false;
    }
    requests_.clear();
    outgoing_.clear();
    send_int(0, 0, done_tag);
    settled_ = true;
    while (!released) {
      if (const int s = stop_signal.load(); s != 0 && !stopping) {
        tell_rank0(s);
        stopping = true;
        deadline = std::chrono::steady_clock::now() + stop_patience;
      }
      released = take_from_rank0();
      if (!released) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      if (stopping && std::chrono::steady_clock::now() > deadline) return false;
    }
    return true;
  }

  int rank_ = 0, size_ = 1;
  size_t sent_ = 0;
  int stopped_by_ = -1;
  bool told_to_stop_ = false, asked_rank0_ = false;
  bool settled_ = false;               // a worker: done sent, released
  bool abandoned_ = false;             // a stopping rank that the others did not answer in time
  std::vector<bool> done_;             // on rank 0: the workers that have sent their last
  std::deque<std::string> outgoing_;   // stable addresses while their sends are in flight
  std::deque<int> ints_;               // the same for the small messages
  std::vector<MPI_Request> requests_;  // the chunks' sends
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
