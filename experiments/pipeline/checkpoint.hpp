// The on-disk checkpoint of a run or shard: a manifest (what the run is: its identity, revision
// and jobs) and one append-only file of finished chunks, `chunks.csv`, each a record
//     #chunk C FIRST END IDENTITY BYTES FNV1A\n<its trials.csv rows>
// of chunk C, jobs [FIRST, END), of the run whose manifest has IDENTITY; FNV1A is the FNV-1a of
// the header up to it and the rows, so a record cannot be relabelled, moved to another run or
// cut short unnoticed. A killed run resumes from the records that hold: their header, length
// and checksum, and rows that are exactly their jobs' (one per strategy, in order). The first
// that does not is reported, cut off with every record after it, and those chunks run again.
// A finished run is committed from the records, each checked again.
//
// The checkpoint's files are its own: a symbolic link, FIFO or device in their place is refused
// (opened with O_NOFOLLOW after lstat, never blocking), so nothing outside --out is written.
//
// Workers never wait for the disk: records are appended by a writer thread, and made durable
// by one fsync every two seconds (and at the end), not one per chunk. A kill -9 loses nothing
// written (the kernel has it); a power cut loses at most the last two seconds of chunks.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <filesystem>
#include <functional>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "experiments/pipeline/cluster.hpp"

namespace aspomdp {

// Why `rows` are not the rows of `jobs` ("" when they are).
using RowCheck = std::function<std::string(const JobRange& jobs, std::string_view rows)>;

// Bumped whenever the records change: a checkpoint of an older format is refused on resume.
constexpr int kRecordFormat = 2;

class Checkpoint {
 public:
  // `manifest` holds the run's "identity", which every record carries.
  Checkpoint(std::filesystem::path dir, nlohmann::json manifest, std::vector<JobRange> chunks,
             RowCheck check);
  ~Checkpoint();
  Checkpoint(const Checkpoint&) = delete;
  Checkpoint& operator=(const Checkpoint&) = delete;

  // Opens or starts the checkpoint; refuses a partial run unless resuming or forcing, and
  // records without a manifest to tie them to a run unless forcing. `what` names it in errors
  // ("the run", "shard 1-of-3").
  void open(bool resume, bool force, const std::string& what);

  // Which chunks are done or on their way to disk (set by write()).
  std::vector<uint8_t>& done() { return done_; }
  // Queues a chunk's rows for the writer thread. Rethrows an error the writer met.
  void write(size_t chunk, std::string rows);
  // Waits until every queued chunk is written and synced; rethrows a writer's error.
  void flush();
  size_t chunks_on_disk();
  // A chunk's rows as written (after flush()), checked against the record's checksum and its
  // jobs again: a record changed on disk since is an InputError, never a result.
  std::string chunk_rows(size_t chunk) const;
  // After a resuming open(): the first record found damaged (of another run, relabelled,
  // cut short, failing its checksum or holding other rows than its jobs'), which with every
  // record after it is run again; "" if none.
  const std::string& damage() const { return damage_; }
  void remove();
  // Whether open() started this checkpoint (rather than finding one to resume).
  bool started_here() const { return started_here_; }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  struct Record {
    uint64_t offset = 0, bytes = 0;  // of the rows, in chunks.csv
    std::string checksum;            // as in the header
  };
  void check_matches(const nlohmann::json& found, const std::string& what) const;
  void reopen(bool resume, const std::string& what);
  void open_file(bool create);  // chunks.csv, refused unless a regular file of its own
  void read_records();          // resume: the good records; the file is cut after the last
  // Why the record at `at` (its header `header`, `size` bytes in the file) is not a good one
  // ("" when it is, with `record` and `chunk` set); `torn` for a header the file cuts short.
  std::string check_record(const std::string& header, bool torn, uint64_t at, uint64_t size,
                           Record& record, size_t& chunk);
  std::string header_of(size_t chunk, size_t bytes) const;  // up to the checksum
  void start_writer();
  void writer_loop();
  void append(size_t chunk, const std::string& rows);
  void sync();

  std::filesystem::path dir_;
  nlohmann::json manifest_;
  std::string identity_;
  std::vector<JobRange> chunks_;
  RowCheck check_;
  std::vector<uint8_t> done_;
  int fd_ = -1;
  uint64_t end_ = 0;  // the file's length: where the next record goes (writer thread)
  std::mutex mutex_;
  std::condition_variable wake_, drained_;
  std::deque<std::pair<size_t, std::string>> queue_;
  bool busy_ = false, stopping_ = false;
  std::exception_ptr error_;
  std::vector<std::optional<Record>> records_;  // per chunk, on disk (under mutex_)
  std::thread writer_;
  std::string damage_;
  bool started_here_ = false;
};

// Another way of running (`flag`: --until, --shard) is refused beside the checkpoint `dir` of
// a partial plain run, which it would `consequence` ("discard", ...); with `force` the
// checkpoint is discarded instead.
void refuse_beside_checkpoint(const std::filesystem::path& dir, const std::string& flag,
                              const std::string& consequence, bool force);

// A manifest.json (a checkpoint's or a shard's); InputError "PATH: damaged; `advice`".
nlohmann::json read_manifest(const std::filesystem::path& path, const std::string& advice);

}  // namespace aspomdp
