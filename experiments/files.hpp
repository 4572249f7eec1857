// How a run's files reach the disk: whole files read with one clear error, durable writes
// (every write, fsync and close checked), a complete folder swapped in atomically, and a lock
// that keeps a second run out of an output folder.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace aspomdp {

// Throws InputError "PATH: WHAT: <strerror(errno)>".
[[noreturn]] void fail_io(const std::filesystem::path& path, const char* what);

// An input a command is about to read: InputError "PATH: no such file" or "PATH: not a regular
// file" (a FIFO or device would be read for ever, a folder as nothing).
void require_regular_file(const std::filesystem::path& path);
// The whole file, after require_regular_file; InputError "PATH: cannot open file".
std::string read_file(const std::filesystem::path& path);

// What `path` itself is, a symbolic link not followed: "" when nothing is there, else "a regular
// file", "a folder", "a symbolic link", "a FIFO", "a device" or "a socket".
std::string entry_kind(const std::filesystem::path& path);
// Every folder from `root` down to `dir` that exists is a real folder, not a link or a file: a
// run writes and replaces only inside its --out. InputError naming the first that is not.
void require_own_folders(const std::filesystem::path& root, const std::filesystem::path& dir);
// A folder named on the command line as a path whose last part is its name: "runs/fig4/" and
// "." (inside it) are the folder fig4. InputError for "".
std::filesystem::path named_folder(const std::filesystem::path& path);

// A file written in pieces and made durable by close(): every write, the fsync and the close
// are checked and errno reported. Without close() nothing is promised. A symbolic link at the
// path is refused, never followed: the bytes go where the caller named.
class DurableFile {
 public:
  explicit DurableFile(std::filesystem::path path);
  ~DurableFile();
  DurableFile(const DurableFile&) = delete;
  DurableFile& operator=(const DurableFile&) = delete;
  void write(std::string_view text);
  void close();

 private:
  void flush();
  std::filesystem::path path_;
  std::string buffer_;
  int fd_ = -1;
};

void write_durably(const std::filesystem::path& path, std::string_view text);
// A file a command writes where the user said (a trace, a kernel): the text goes to a
// temporary file beside `path`, which replaces it only once complete and durable, so a failed
// write leaves `path` as it was. Refused with an InputError before anything is written: a
// `path` that exists but is not a regular file (a device, FIFO, folder or symlink, which a
// rename would replace), or that is one of the command's `inputs`.
class OutputFile {
 public:
  OutputFile(std::filesystem::path path, const std::vector<std::filesystem::path>& inputs);
  ~OutputFile();  // removes the temporary file unless committed
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  void write(std::string_view text) { file_->write(text); }
  void commit();

 private:
  std::filesystem::path path_, temporary_;
  std::unique_ptr<DurableFile> file_;
  bool committed_ = false;
};

// The folder `.NAME.new-PID` in `directory` where a commit gathers the new `NAME` before it is
// swapped in, after removing what a killed commit of NAME left there: the caller holds the lock
// that makes it the only one committing NAME, so any other such folder is a dead one's.
std::filesystem::path fresh_folder(const std::filesystem::path& directory, const std::string& name);

// Why bytes cannot be written and synced in `dir` ("" when they can).
std::string write_problem(const std::filesystem::path& dir);
void sync_directory(const std::filesystem::path& dir);
// Puts the complete folder `fresh` where `target` is, atomically where the filesystem can.
void swap_in(const std::filesystem::path& fresh, const std::filesystem::path& target);

// Creates DIRECTORY/<experiment> and proves it writable, before a long run starts.
void check_output_directory(const std::filesystem::path& directory, const std::string& experiment);

// Keeps other runs out of DIRECTORY/<experiment> while this one lives: flock on one lock file
// beside it, DIRECTORY/.<experiment>.lock, which every kind of run takes. A plain run, a merge
// and --until take it exclusively; the shards of a split run share it (each also holding its
// own shard's lock), so shards run side by side but never beside a run that would replace
// the folder they write into. A run that cannot have the lock is refused with an InputError.
class OutputLock {
 public:
  enum class Mode { exclusive, shared };
  OutputLock(const std::filesystem::path& directory, const std::string& experiment,
             Mode mode = Mode::exclusive);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

 private:
  std::filesystem::path path_;
  std::filesystem::path created_;  // the output folder, when this lock created it
  int fd_ = -1;
};

}  // namespace aspomdp
