// The on-disk checkpoint of a run or shard: a manifest (what the run is: its identity, revision
// and jobs) and one append-only file of finished chunks, `chunks.csv`, each a record
//     #chunk C BYTES FNV1A\n<its trials.csv rows>
// A killed run resumes from the records whose length and checksum hold (a torn last record is
// cut off and its chunk run again); a finished one is committed from them.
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
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace aspomdp {

class Checkpoint {
 public:
  Checkpoint(std::filesystem::path dir, nlohmann::json manifest, size_t chunks);
  ~Checkpoint();
  Checkpoint(const Checkpoint&) = delete;
  Checkpoint& operator=(const Checkpoint&) = delete;

  // Opens or starts the checkpoint; refuses a partial run unless resuming or forcing. `what`
  // names it in errors ("the run", "shard 1-of-3").
  void open(bool resume, bool force, const std::string& what);

  // Which chunks are done or on their way to disk (set by write()).
  std::vector<uint8_t>& done() { return done_; }
  // Queues a chunk's rows for the writer thread. Rethrows an error the writer met.
  void write(size_t chunk, std::string rows);
  // Waits until every queued chunk is written and synced; rethrows a writer's error.
  void flush();
  size_t chunks_on_disk();
  // A chunk's rows as written (after flush()), checked against the record's checksum again:
  // a record changed on disk since is an InputError, never a result.
  std::string chunk_rows(size_t chunk) const;
  // After a resuming open(): the first record found damaged (complete but failing its
  // checksum, or not a record), which with every record after it is run again; "" if none.
  const std::string& damage() const { return damage_; }
  void remove();
  // Whether open() started this checkpoint (rather than finding one to resume).
  bool started_here() const { return started_here_; }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  struct Record {
    uint64_t offset = 0, bytes = 0;  // of the rows, in chunks.csv
    std::string checksum;            // FNV-1a of the rows, as in the header
  };
  void check_matches(const nlohmann::json& found, const std::string& what) const;
  void read_records();  // resume: the good records; the file is cut after the last
  void start_writer();
  void writer_loop();
  void append(size_t chunk, const std::string& rows);
  void sync();

  std::filesystem::path dir_;
  nlohmann::json manifest_;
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

// A manifest.json (a checkpoint's or a shard's); InputError "PATH: damaged; `advice`".
nlohmann::json read_manifest(const std::filesystem::path& path, const std::string& advice);

}  // namespace aspomdp
