// Durable writes: every write, fsync and close checked; a result folder swapped in with one
// atomic rename (renameat2 RENAME_EXCHANGE), so a crash at any moment leaves either the complete
// old result or the complete new one, never a new CSV beside an old summary.
#include "experiments/files.hpp"

#include <fcntl.h>
#include <stdio.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include "core/base/input_error.hpp"

namespace aspomdp {

[[noreturn]] void fail_io(const std::filesystem::path& path, const char* what) {
  throw InputError(path.string() + ": " + what + ": " + std::strerror(errno));
}

void require_regular_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_regular_file(path, ec)) return;
  throw InputError(path.string() +
                   (std::filesystem::exists(path, ec) ? ": not a regular file" : ": no such file"));
}

std::string read_file(const std::filesystem::path& path) {
  require_regular_file(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

namespace {

const char* kind_of(const struct stat& s) {
  if (S_ISLNK(s.st_mode)) return "a symbolic link";
  if (S_ISDIR(s.st_mode)) return "a folder";
  if (S_ISFIFO(s.st_mode)) return "a FIFO";
  if (S_ISCHR(s.st_mode) || S_ISBLK(s.st_mode)) return "a device";
  if (S_ISSOCK(s.st_mode)) return "a socket";
  return nullptr;
}

}  // namespace

std::string entry_kind(const std::filesystem::path& path) {
  struct stat s {};
  if (::lstat(path.c_str(), &s) != 0) return "";
  const char* kind = kind_of(s);
  return kind ? kind : "a regular file";
}

void require_own_folders(const std::filesystem::path& root, const std::filesystem::path& dir) {
  std::filesystem::path at = root;
  for (const std::filesystem::path& part : dir.lexically_relative(root)) {
    if (part.empty() || part == ".") continue;
    at /= part;
    const std::string kind = entry_kind(at);
    if (kind.empty()) return;  // made by the run, below --out
    if (kind == "a folder") continue;
    throw InputError(at.string() + ": is " + kind +
                     ", not a folder of its own; a run writes only inside --out (move it away, "
                     "or name the other place as --out)");
  }
}

std::filesystem::path named_folder(const std::filesystem::path& path) {
  if (path.empty()) throw InputError("the folder's name is empty; name a folder");
  std::filesystem::path folder = path.lexically_normal();
  if (folder.filename().empty()) folder = folder.parent_path();  // "runs/fig4/"
  // "." and "../.." name a folder only the working directory knows the name of.
  if (folder.empty() || folder.filename() == "." || folder.filename() == "..")
    folder = std::filesystem::absolute(folder.empty() ? "." : folder).lexically_normal();
  if (folder.filename().empty() && folder.has_parent_path() && folder != folder.root_path())
    folder = folder.parent_path();
  return folder;
}

DurableFile::DurableFile(std::filesystem::path path) : path_(std::move(path)) {
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd_ < 0) fail_io(path_, "cannot create");
}

DurableFile::~DurableFile() {
  if (fd_ >= 0) ::close(fd_);
}

void DurableFile::write(std::string_view text) {
  buffer_.append(text);
  if (buffer_.size() >= (1u << 20)) flush();
}

void DurableFile::flush() {
  size_t done = 0;
  while (done < buffer_.size()) {
    const ssize_t n = ::write(fd_, buffer_.data() + done, buffer_.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail_io(path_, "write failed");
    done += static_cast<size_t>(n);
  }
  buffer_.clear();
}

// Makes the whole text durable, or says why not (a full disk, say).
void DurableFile::close() {
  flush();
  if (::fsync(fd_) != 0) fail_io(path_, "fsync failed");
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) fail_io(path_, "close failed");
}

void write_durably(const std::filesystem::path& path, std::string_view text) {
  DurableFile file(path);
  file.write(text);
  file.close();
}

OutputFile::OutputFile(std::filesystem::path path, const std::vector<std::filesystem::path>& inputs)
    : path_(std::move(path)) {
  struct stat target {};
  if (::lstat(path_.c_str(), &target) == 0) {
    if (const char* kind = kind_of(target)) {
      throw InputError(path_.string() + ": is " + kind +
                       ", not a regular file; name a file to write");
    }
    for (const std::filesystem::path& input : inputs) {
      struct stat read {};
      if (::stat(input.c_str(), &read) == 0 && read.st_dev == target.st_dev &&
          read.st_ino == target.st_ino)
        throw InputError(path_.string() + ": is an input of this command; name another file");
    }
  }
  const std::filesystem::path dir = path_.parent_path().empty() ? "." : path_.parent_path();
  // Named here: the temporary file the failure would otherwise name is not the user's path.
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    throw InputError(path_.string() + ": " + dir.string() +
                     (std::filesystem::exists(dir, ec) ? " is not a folder" : " does not exist") +
                     "; name a file in an existing folder");
  }
  temporary_ = dir / ("." + path_.filename().string() + ".tmp-" + std::to_string(::getpid()));
  file_ = std::make_unique<DurableFile>(temporary_);
}

OutputFile::~OutputFile() {
  if (committed_) return;
  file_.reset();
  std::error_code ec;
  std::filesystem::remove(temporary_, ec);
}

void OutputFile::commit() {
  file_->close();
  if (::rename(temporary_.c_str(), path_.c_str()) != 0) fail_io(path_, "cannot replace");
  committed_ = true;
  sync_directory(path_.parent_path().empty() ? "." : path_.parent_path());
}

void sync_directory(const std::filesystem::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) fail_io(dir, "cannot open the folder to sync it");
  const int result = ::fsync(fd);
  ::close(fd);
  if (result != 0) fail_io(dir, "fsync of the folder failed");
}

std::filesystem::path fresh_folder(const std::filesystem::path& directory,
                                   const std::string& name) {
  const std::string prefix = "." + name + ".new-";
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(directory, ec)) {
    const std::string leaf = entry.path().filename().string();
    if (leaf.rfind(prefix, 0) == 0 && leaf.size() > prefix.size() &&
        leaf.find_first_not_of("0123456789", prefix.size()) == std::string::npos) {
      std::filesystem::remove_all(entry.path(), ec);
    }
  }
  return directory / (prefix + std::to_string(::getpid()));
}

// Puts the complete folder `fresh` where `target` is, in one step when the filesystem can
// exchange two names atomically; the old result is then removed.
void swap_in(const std::filesystem::path& fresh, const std::filesystem::path& target) {
  std::error_code ec;
  if (!std::filesystem::exists(target, ec)) {
    if (::rename(fresh.c_str(), target.c_str()) != 0)
      fail_io(target, "cannot move the new results into place");
  } else if (::renameat2(AT_FDCWD, fresh.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) != 0) {
    // No atomic exchange here (an old kernel or filesystem): two renames, the old result kept
    // beside until the new one is in place.
    const std::filesystem::path old = fresh.string() + ".old";
    if (::rename(target.c_str(), old.c_str()) != 0)
      fail_io(target, "cannot move the old results aside");
    if (::rename(fresh.c_str(), target.c_str()) != 0)
      fail_io(target, "cannot move the new results into place");
    std::filesystem::remove_all(old, ec);
  } else {
    std::filesystem::remove_all(fresh, ec);  // after the exchange, `fresh` holds the old result
  }
  sync_directory(target.parent_path().empty() ? "." : target.parent_path());
}

void check_output_directory(const std::filesystem::path& directory, const std::string& experiment) {
  const std::filesystem::path dir = directory / experiment;
  // The folders this check creates, deepest last: it removes them again, so that a run refused
  // later (a missing domain file, say) leaves no empty output folder behind.
  std::vector<std::filesystem::path> created;
  for (std::filesystem::path p = dir; !p.empty() && !std::filesystem::exists(p);
       p = p.parent_path()) {
    created.insert(created.begin(), p);
    if (p == p.parent_path()) break;
  }
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error)
    throw InputError(dir.string() + ": cannot create the output directory: " + error.message());
  const std::string problem = write_problem(dir);
  for (auto p = created.rbegin(); p != created.rend(); ++p) std::filesystem::remove(*p, error);
  if (!problem.empty())
    throw InputError(dir.string() + ": the output directory is not writable (" + problem + ")");
}

std::string write_problem(const std::filesystem::path& dir) {
  // The probe writes bytes and syncs them: a full disk fails here, before the run, not after
  // it. Its name is the process's own, so shards starting together do not share one.
  const std::filesystem::path probe = dir / (".write_test-" + std::to_string(::getpid()));
  std::string problem;
  try {
    write_durably(probe, std::string(4096, '\n'));
  } catch (const InputError& e) {
    problem = e.what();
  }
  std::error_code error;
  std::filesystem::remove(probe, error);
  return problem;
}

OutputLock::OutputLock(const std::filesystem::path& directory, const std::string& experiment,
                       Mode mode) {
  std::error_code ec;
  if (!std::filesystem::exists(directory, ec)) {
    std::filesystem::create_directories(directory, ec);
    created_ = directory;
  }
  path_ = directory / ("." + experiment + ".lock");
  // The last holder removes the file, so a lock taken on a file just removed is no lock: take
  // it again until the file locked is the one at the path.
  for (;;) {
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) fail_io(path_, "cannot create the lock file");
    if (::flock(fd_, (mode == Mode::shared ? LOCK_SH : LOCK_EX) | LOCK_NB) != 0) {
      ::close(fd_);
      fd_ = -1;
      throw InputError((directory / experiment).string() +
                       ": another run is writing these results (" + path_.string() +
                       " is locked); wait for it or choose another --out");
    }
    struct stat held {
    }, named{};
    if (::fstat(fd_, &held) == 0 && ::stat(path_.c_str(), &named) == 0 &&
        held.st_ino == named.st_ino && held.st_dev == named.st_dev)
      return;
    ::close(fd_);
  }
}

OutputLock::~OutputLock() {
  if (fd_ < 0) return;
  std::error_code ec;
  // Only the last holder (the one that can have it exclusively) removes the file.
  if (::flock(fd_, LOCK_EX | LOCK_NB) == 0) std::filesystem::remove(path_, ec);
  ::close(fd_);
  // A run refused after the lock was taken leaves no empty output folder behind.
  if (!created_.empty()) std::filesystem::remove(created_, ec);  // only removes it if empty
}

}  // namespace aspomdp
