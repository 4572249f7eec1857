#include "experiments/pipeline/checkpoint.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>

#include "core/base/input_error.hpp"
#include "experiments/files.hpp"
#include "experiments/pipeline/run_identity.hpp"

namespace aspomdp {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

constexpr auto kSyncEvery = std::chrono::seconds(2);
constexpr size_t kLongestHeader = 256;  // "#chunk" and six numbers: far less

// Up to `bytes` bytes at `at` (fewer at the file's end).
std::string read_at(int fd, const fs::path& file, uint64_t at, size_t bytes) {
  std::string text(bytes, '\0');
  size_t done = 0;
  while (done < bytes) {
    const ssize_t n = ::pread(fd, text.data() + done, bytes - done, static_cast<off_t>(at + done));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail_io(file, "cannot read the checkpoint");
    if (n == 0) break;
    done += static_cast<size_t>(n);
  }
  text.resize(done);
  return text;
}

// A checkpoint's file must be the checkpoint's: not a link to something else, nor a FIFO that
// would block the run, nor a device.
void require_own_file(const fs::path& path) {
  const std::string kind = entry_kind(path);
  if (kind.empty() || kind == "a regular file") return;
  throw InputError(path.string() + ": is " + kind +
                   ", not a regular file of the checkpoint's own; remove it, or discard the "
                   "checkpoint with --force");
}

struct Header {
  size_t chunk = 0, first = 0, end = 0, bytes = 0;
  std::string identity, checksum;
};

// The header's fields, if it is one: "#chunk C FIRST END IDENTITY BYTES FNV1A".
std::optional<Header> parse_header(const std::string& line) {
  Header h;
  char identity[17] = {}, checksum[17] = {};
  int used = 0;
  if (std::sscanf(line.c_str(), "#chunk %zu %zu %zu %16s %zu %16s%n", &h.chunk, &h.first, &h.end,
                  identity, &h.bytes, checksum, &used) != 6 ||
      static_cast<size_t>(used) != line.size())
    return std::nullopt;
  h.identity = identity;
  h.checksum = checksum;
  return h;
}

std::string jobs_text(size_t first, size_t end) {
  return "jobs " + std::to_string(first) + ".." + std::to_string(end - 1);
}

}  // namespace

void refuse_beside_checkpoint(const fs::path& dir, const std::string& flag,
                              const std::string& consequence, bool force) {
  if (entry_kind(dir).empty()) return;
  if (force) {
    std::error_code ec;
    fs::remove_all(dir, ec);
    return;
  }
  throw InputError(dir.string() + ": holds the checkpoint of a partial run, which " + flag + " " +
                   consequence + "; continue that run with --resume (without " + flag +
                   "), or discard it with --force");
}

json read_manifest(const fs::path& path, const std::string& advice) {
  try {
    return json::parse(read_file(path));
  } catch (const json::exception&) {
    throw InputError(path.string() + ": damaged; " + advice);
  }
}

Checkpoint::Checkpoint(fs::path dir, json manifest, std::vector<JobRange> chunks, RowCheck check)
    : dir_(std::move(dir)),
      manifest_(std::move(manifest)),
      identity_(manifest_.value("identity", std::string())),
      chunks_(std::move(chunks)),
      check_(std::move(check)),
      done_(chunks_.size(), 0),
      records_(chunks_.size()) {}

Checkpoint::~Checkpoint() {
  if (writer_.joinable()) {
    {
      const std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    writer_.join();
  }
  if (fd_ >= 0) ::close(fd_);
}

void Checkpoint::open(bool resume, bool force, const std::string& what) {
  require_own_folders(dir_.parent_path(), dir_);
  const bool found =
      !entry_kind(dir_ / "manifest.json").empty() || !entry_kind(dir_ / "chunks.csv").empty();
  std::error_code ec;
  if (found && force) fs::remove_all(dir_, ec);
  if (found && !force) {
    reopen(resume, what);
  } else {
    fs::create_directories(dir_, ec);
    if (ec)
      throw InputError(dir_.string() + ": cannot create the checkpoint folder: " + ec.message());
    write_durably(dir_ / "manifest.json", manifest_.dump(1) + "\n");
    started_here_ = true;
  }
  if (fd_ < 0) open_file(true);
  const fs::path file = dir_ / "chunks.csv";
  if (::ftruncate(fd_, static_cast<off_t>(end_)) != 0) fail_io(file, "cannot cut the checkpoint");
  sync_directory(dir_);
  start_writer();
}

// A checkpoint found: read to resume it, or refused. Records without their manifest cannot be
// told from another run's, so they are never used nor overwritten unasked.
void Checkpoint::reopen(bool resume, const std::string& what) {
  const fs::path manifest = dir_ / "manifest.json";
  if (entry_kind(manifest).empty()) {
    throw InputError(dir_.string() +
                     ": holds chunks.csv but no manifest.json, so its records cannot be tied to "
                     "a run; discard the checkpoint with --force");
  }
  require_own_file(manifest);
  const json found = read_manifest(manifest, "discard the checkpoint with --force");
  if (resume) check_matches(found, what);
  if (!entry_kind(dir_ / "chunks.csv").empty()) {
    open_file(false);
    read_records();
  }
  if (!resume) {
    const bool same = found.value("identity", json()) == manifest_["identity"] &&
                      found.value("record_format", json()) == manifest_["record_format"];
    throw InputError(dir_.string() + ": holds a partial run (" +
                     (same ? std::to_string(chunks_on_disk()) + " of " +
                                 std::to_string(done_.size()) + " chunks done"
                           : std::string("of other settings, or of an older aspomdp")) +
                     "); continue it with --resume or discard it with --force");
  }
}

void Checkpoint::open_file(bool create) {
  const fs::path file = dir_ / "chunks.csv";
  require_own_file(file);
  // O_NONBLOCK: a FIFO put there since the check must not stop the run in open().
  fd_ = ::open(file.c_str(), O_RDWR | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK | (create ? O_CREAT : 0),
               0644);
  if (fd_ < 0) fail_io(file, "cannot open the checkpoint");
  struct stat opened {};
  if (::fstat(fd_, &opened) != 0 || !S_ISREG(opened.st_mode))
    throw InputError(file.string() + ": not a regular file; discard the checkpoint with --force");
}

std::string Checkpoint::header_of(size_t chunk, size_t bytes) const {
  const JobRange& jobs = chunks_.at(chunk);
  return "#chunk " + std::to_string(chunk) + " " + std::to_string(jobs.begin) + " " +
         std::to_string(jobs.end) + " " + identity_ + " " + std::to_string(bytes) + " ";
}

// What is wrong with the record whose header line is `line` (" (chunk C) ..."), or "" with
// `record` and `chunk` set. Most telling first: whose record it is, which chunk, then its bytes.
std::string Checkpoint::check_record(const std::string& line, bool torn, uint64_t at, uint64_t size,
                                     Record& record, size_t& chunk) {
  if (torn) return " is cut short in its header (by a kill while it was written, or damaged)";
  const std::optional<Header> h = parse_header(line);
  if (!h) return " is not a chunk record (damaged on disk)";
  chunk = h->chunk;
  const std::string where = " (chunk " + std::to_string(chunk) + ")";
  if (chunk >= chunks_.size())
    return where + " names a chunk this run has not (it has " + std::to_string(chunks_.size()) +
           ")";
  if (h->identity != identity_)
    return where + " is of another run (identity " + h->identity + "; this run's is " + identity_ +
           ")";
  const JobRange& jobs = chunks_[chunk];
  if (h->first != jobs.begin || h->end != jobs.end || h->first >= h->end)
    return where + " is labelled " + jobs_text(h->first, h->end) + ", but chunk " +
           std::to_string(chunk) + " is " + jobs_text(jobs.begin, jobs.end) + " (relabelled)";
  const uint64_t offset = at + line.size() + 1;
  if (h->bytes > size - offset)
    return where + " claims " + std::to_string(h->bytes) + " bytes, but only " +
           std::to_string(size - offset) + " follow (cut short by a kill, or damaged)";
  const std::string rows = read_at(fd_, dir_ / "chunks.csv", offset, h->bytes);
  Fnv1a sum;
  sum.update(header_of(chunk, h->bytes));
  sum.update(rows);
  if (sum.hex() != h->checksum) return where + " fails its checksum (damaged on disk)";
  if (std::string problem = check_(jobs, rows); !problem.empty()) return where + ": " + problem;
  record = Record{offset, h->bytes, h->checksum};
  return "";
}

// The records that hold, in file order; reading stops at the first that does not (a run killed
// mid-append, a power cut, an edit), and open() cuts the file there.
void Checkpoint::read_records() {
  const fs::path file = dir_ / "chunks.csv";
  struct stat stat {};
  if (::fstat(fd_, &stat) != 0) fail_io(file, "cannot read the checkpoint");
  const auto size = static_cast<uint64_t>(stat.st_size);
  std::vector<size_t> record_of(chunks_.size(), 0);  // the record each chunk came from
  uint64_t at = 0;
  for (size_t number = 1; at < size && damage_.empty(); ++number) {
    const std::string start = read_at(fd_, file, at, std::min<uint64_t>(kLongestHeader, size - at));
    const size_t newline = start.find('\n');
    Record record;
    size_t chunk = 0;
    std::string problem = newline == std::string::npos && start.size() == kLongestHeader
                              ? " is not a chunk record (damaged on disk)"
                              : check_record(start.substr(0, newline), newline == std::string::npos,
                                             at, size, record, chunk);
    if (problem.empty() && record_of[chunk] != 0)
      problem = " repeats chunk " + std::to_string(chunk) + " of record " +
                std::to_string(record_of[chunk]);
    if (!problem.empty()) {
      damage_ = file.string() + ": record " + std::to_string(number) + problem +
                "; its chunk and those of the records after it run again";
      break;
    }
    records_[chunk] = record;
    done_[chunk] = 1;
    record_of[chunk] = number;
    at = record.offset + record.bytes;
  }
  end_ = at;
}

size_t Checkpoint::chunks_on_disk() {
  const std::lock_guard lock(mutex_);
  size_t n = 0;
  for (const auto& r : records_) n += r.has_value();
  return n;
}

void Checkpoint::start_writer() {
  writer_ = std::thread([this] { writer_loop(); });
}

void Checkpoint::write(size_t chunk, std::string rows) {
  {
    const std::lock_guard lock(mutex_);
    if (error_) std::rethrow_exception(error_);
    queue_.emplace_back(chunk, std::move(rows));
  }
  done_[chunk] = 1;
  wake_.notify_one();
}

void Checkpoint::flush() {
  {
    std::unique_lock lock(mutex_);
    drained_.wait(lock, [this] { return (queue_.empty() && !busy_) || error_; });
    if (error_) std::rethrow_exception(error_);
  }
  sync();
}

// Appends what is queued; syncs when the last sync is two seconds old (after an append, or
// when idle with unsynced records). An error stops the writing and reaches the next write() or
// flush().
void Checkpoint::writer_loop() {
  auto last_sync = std::chrono::steady_clock::now();
  bool unsynced = false;
  std::unique_lock lock(mutex_);
  auto outside_lock = [&](auto&& action) {
    lock.unlock();
    std::exception_ptr failed;
    try {
      action();
    } catch (...) {
      failed = std::current_exception();
    }
    lock.lock();
    if (failed) {
      error_ = failed;
      queue_.clear();
    }
  };
  auto sync_if_due = [&] {
    if (!unsynced || std::chrono::steady_clock::now() - last_sync < kSyncEvery) return;
    sync();
    unsynced = false;
    last_sync = std::chrono::steady_clock::now();
  };
  while (!(stopping_ && queue_.empty())) {
    wake_.wait_for(lock, kSyncEvery, [this] { return stopping_ || !queue_.empty(); });
    while (!queue_.empty() && !error_) {
      auto [chunk, rows] = std::move(queue_.front());
      queue_.pop_front();
      busy_ = true;
      outside_lock([&] {
        append(chunk, rows);
        unsynced = true;
        sync_if_due();
      });
      busy_ = false;
    }
    if (!error_) outside_lock(sync_if_due);
    drained_.notify_all();
  }
}

// Writer thread only: the record at the file's end.
void Checkpoint::append(size_t chunk, const std::string& rows) {
  const std::string header = header_of(chunk, rows.size());
  Fnv1a sum;
  sum.update(header);
  sum.update(rows);
  std::string checksum = sum.hex();
  const std::string text = header + checksum + "\n" + rows;
  const fs::path file = dir_ / "chunks.csv";
  size_t done = 0;
  while (done < text.size()) {
    const ssize_t n =
        ::pwrite(fd_, text.data() + done, text.size() - done, static_cast<off_t>(end_ + done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail_io(file, "cannot append to the checkpoint");
    done += static_cast<size_t>(n);
  }
  Record record{end_ + (text.size() - rows.size()), rows.size(), std::move(checksum)};
  end_ += text.size();
  const std::lock_guard lock(mutex_);
  records_[chunk] = std::move(record);
}

void Checkpoint::sync() {
  if (fd_ >= 0 && ::fdatasync(fd_) != 0)
    fail_io(dir_ / "chunks.csv", "fsync of the checkpoint failed");
}

std::string Checkpoint::chunk_rows(size_t chunk) const {
  const std::optional<Record>& r = records_.at(chunk);
  if (!r) throw std::logic_error("checkpoint chunk " + std::to_string(chunk) + " is missing");
  const fs::path file = dir_ / "chunks.csv";
  std::string rows = read_at(fd_, file, r->offset, r->bytes);
  Fnv1a sum;
  sum.update(header_of(chunk, r->bytes));
  sum.update(rows);
  std::string problem = rows.size() != r->bytes    ? "cut short"
                        : sum.hex() != r->checksum ? "fails its checksum"
                                                   : check_(chunks_[chunk], rows);
  if (!problem.empty()) {
    throw InputError(file.string() + ": chunk " + std::to_string(chunk) +
                     " changed on disk since it was written (" + problem +
                     "); run again with --resume");
  }
  return rows;
}

void Checkpoint::remove() {
  std::error_code ec;
  fs::remove_all(dir_, ec);
}

void Checkpoint::check_matches(const json& found, const std::string& what) const {
  auto refuse = [&](const std::string& why) {
    throw InputError(dir_.string() + ": cannot resume " + what + ": " + why +
                     "; run with --force to start again");
  };
  // Most telling first: the records' format, the program, then an input file by name, then
  // the rest.
  if (found.value("record_format", json()) != manifest_["record_format"]) {
    refuse("its chunk records are of an older format, not tied to their run (record_format " +
           found.value("record_format", json()).dump() + ", now " +
           manifest_["record_format"].dump() + ")");
  }
  if (found.value("git_revision", json()) != manifest_["git_revision"]) {
    refuse("the program's revision (" + found.value("git_revision", json()).dump() + " then, " +
           manifest_["git_revision"].dump() + " now) differs from the checkpoint's");
  }
  if (const std::string changed = changed_input(found.value("inputs", json()), manifest_["inputs"]);
      !changed.empty())
    refuse(changed + " since the checkpoint was written");
  for (const char* key : {"identity", "jobs", "chunk_jobs"}) {
    if (found.value(key, json()) == manifest_[key]) continue;
    const std::string differs =
        std::string(key) == "identity" ? "the configuration, seed or settings" : key;
    refuse(differs + " differ from the checkpoint's");
  }
}

}  // namespace aspomdp
