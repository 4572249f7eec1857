#include "experiments/pipeline/checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "core/base/input_error.hpp"
#include "experiments/files.hpp"
#include "experiments/pipeline/run_identity.hpp"

namespace aspomdp {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

constexpr auto kSyncEvery = std::chrono::seconds(2);

std::string record_header(size_t chunk, size_t bytes, const std::string& checksum) {
  return "#chunk " + std::to_string(chunk) + " " + std::to_string(bytes) + " " + checksum + "\n";
}

}  // namespace

json read_manifest(const fs::path& path, const std::string& advice) {
  try {
    return json::parse(read_file(path));
  } catch (const json::exception&) {
    throw InputError(path.string() + ": damaged; " + advice);
  }
}

Checkpoint::Checkpoint(fs::path dir, json manifest, size_t chunks)
    : dir_(std::move(dir)), manifest_(std::move(manifest)), done_(chunks, 0), records_(chunks) {}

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
  std::error_code ec;
  const bool exists = fs::exists(dir_ / "manifest.json", ec);
  if (exists && force) fs::remove_all(dir_, ec);
  if (exists && !force) {
    read_records();
    if (!resume) {
      throw InputError(dir_.string() + ": holds a partial run (" +
                       std::to_string(chunks_on_disk()) + " of " + std::to_string(done_.size()) +
                       " chunks done); continue it with --resume or discard it with --force");
    }
    check_matches(read_manifest(dir_ / "manifest.json", "discard the checkpoint with --force"),
                  what);
  } else {
    fs::create_directories(dir_, ec);
    if (ec)
      throw InputError(dir_.string() + ": cannot create the checkpoint folder: " + ec.message());
    write_durably(dir_ / "manifest.json", manifest_.dump(1) + "\n");
    started_here_ = true;
  }
  const fs::path file = dir_ / "chunks.csv";
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) fail_io(file, "cannot open the checkpoint");
  if (::ftruncate(fd_, static_cast<off_t>(end_)) != 0) fail_io(file, "cannot cut the checkpoint");
  sync_directory(dir_);
  start_writer();
}

// The records that hold, in file order; reading stops at the first that does not (a run killed
// mid-append, or a power cut), and open() cuts the file there.
void Checkpoint::read_records() {
  const fs::path file = dir_ / "chunks.csv";
  std::ifstream in(file, std::ios::binary);
  std::string header;
  uint64_t at = 0;
  size_t good = 0;
  while (std::getline(in, header)) {
    size_t chunk = 0, bytes = 0;
    char sum[17] = {};
    const bool torn = in.eof();  // the header's line never ended: a kill mid-append
    if (std::sscanf(header.c_str(), "#chunk %zu %zu %16s", &chunk, &bytes, sum) != 3 ||
        chunk >= done_.size() || bytes > (1ull << 34)) {
      if (!torn) damage_ = "record " + std::to_string(good + 1) + " is not a chunk record";
      break;
    }
    std::string rows(bytes, '\0');
    if (!in.read(rows.data(), static_cast<std::streamsize>(bytes))) break;  // torn
    if (fnv1a_hex(rows) != sum) {
      damage_ = "record " + std::to_string(good + 1) + " (chunk " + std::to_string(chunk) +
                ") fails its checksum";
      break;
    }
    const uint64_t offset = at + header.size() + 1;
    records_[chunk] = Record{offset, bytes, sum};
    done_[chunk] = 1;
    at = offset + bytes;
    ++good;
  }
  end_ = at;
  if (!damage_.empty()) {
    damage_ = file.string() + ": " + damage_ + " (damaged on disk); its chunk and those of the " +
              "records after it run again";
  }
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
  std::string checksum = fnv1a_hex(rows);
  const std::string text = record_header(chunk, rows.size(), checksum) + rows;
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
  std::string rows(r->bytes, '\0');
  size_t done = 0;
  while (done < rows.size()) {
    const ssize_t n =
        ::pread(fd_, rows.data() + done, rows.size() - done, static_cast<off_t>(r->offset + done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail_io(dir_ / "chunks.csv", "cannot read the checkpoint");
    done += static_cast<size_t>(n);
  }
  if (fnv1a_hex(rows) != r->checksum) {
    throw InputError((dir_ / "chunks.csv").string() + ": chunk " + std::to_string(chunk) +
                     " changed on disk since it was written; run again with --resume");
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
  // Most telling first: the program, then an input file by name, then the rest.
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
