#include "experiments/pipeline/checkpoint.hpp"

#include <cstdio>

#include "core/base/input_error.hpp"
#include "experiments/files.hpp"

namespace aspomdp {

using nlohmann::json;
namespace fs = std::filesystem;

json read_manifest(const fs::path& path, const std::string& advice) {
  try {
    return json::parse(read_file(path));
  } catch (const json::exception&) {
    throw InputError(path.string() + ": damaged; " + advice);
  }
}

Checkpoint::Checkpoint(fs::path dir, json manifest, size_t chunks)
    : dir_(std::move(dir)), manifest_(std::move(manifest)), done_(chunks, 0) {}

void Checkpoint::open(bool resume, bool force, const std::string& what) {
  std::error_code ec;
  const bool exists = fs::exists(dir_ / "manifest.json", ec);
  if (exists && force) fs::remove_all(dir_, ec);
  if (exists && !force) {
    const size_t done = count_done();
    if (!resume) {
      throw InputError(dir_.string() + ": holds a partial run (" + std::to_string(done) + " of " +
                       std::to_string(done_.size()) +
                       " chunks done); continue it with --resume or discard it with --force");
    }
    check_matches(read_manifest(dir_ / "manifest.json", "discard the checkpoint with --force"),
                  what);
    return;
  }
  fs::create_directories(dir_, ec);
  if (ec)
    throw InputError(dir_.string() + ": cannot create the checkpoint folder: " + ec.message());
  write_durably(dir_ / "manifest.json", manifest_.dump(1) + "\n");
  sync_directory(dir_);
}

size_t Checkpoint::chunks_done() const {
  size_t n = 0;
  for (uint8_t d : done_) n += d;
  return n;
}

fs::path Checkpoint::chunk_path(size_t chunk) const {
  return dir_ / ("chunk-" + std::to_string(chunk) + ".csv");
}

void Checkpoint::write(size_t chunk, const std::string& rows) {
  const fs::path temporary = chunk_path(chunk).string() + ".tmp";
  write_durably(temporary, rows);
  if (::rename(temporary.c_str(), chunk_path(chunk).c_str()) != 0) {
    throw InputError(chunk_path(chunk).string() + ": cannot finish the checkpoint chunk");
  }
  done_[chunk] = 1;
}

void Checkpoint::remove() {
  std::error_code ec;
  fs::remove_all(dir_, ec);
}

void Checkpoint::check_matches(const json& found, const std::string& what) const {
  for (const char* key : {"identity", "git_revision", "jobs", "chunk_jobs"}) {
    if (found.value(key, json()) == manifest_[key]) continue;
    std::string differs = key;
    if (differs == "identity") differs = "the configuration, seed or settings";
    if (differs == "git_revision") {
      differs = "the program's revision (" + found.value(key, json()).dump() + " then, " +
                manifest_[key].dump() + " now)";
    }
    throw InputError(dir_.string() + ": cannot resume " + what + ": " + differs +
                     " differ from the checkpoint's; run with --force to start again");
  }
}

size_t Checkpoint::count_done() {
  std::error_code ec;
  for (size_t c = 0; c < done_.size(); ++c) done_[c] = fs::exists(chunk_path(c), ec) ? 1 : 0;
  return chunks_done();
}

}  // namespace aspomdp
