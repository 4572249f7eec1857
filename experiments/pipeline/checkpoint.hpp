// The on-disk checkpoint of a run or shard: a manifest (what the run is: its identity, revision
// and jobs) and one file per finished chunk, written whole and then renamed, so a chunk file
// that exists is complete. A killed run resumes from it; a finished one is committed from it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace aspomdp {

class Checkpoint {
 public:
  Checkpoint(std::filesystem::path dir, nlohmann::json manifest, size_t chunks);

  // Opens or starts the checkpoint; refuses a partial run unless resuming or forcing. `what`
  // names it in errors ("the run", "shard 1-of-3").
  void open(bool resume, bool force, const std::string& what);

  std::vector<uint8_t>& done() { return done_; }
  size_t chunks_done() const;
  std::filesystem::path chunk_path(size_t chunk) const;
  void write(size_t chunk, const std::string& rows);
  void remove();
  const std::filesystem::path& dir() const { return dir_; }

 private:
  void check_matches(const nlohmann::json& found, const std::string& what) const;
  size_t count_done();

  std::filesystem::path dir_;
  nlohmann::json manifest_;
  std::vector<uint8_t> done_;
};

// A manifest.json (a checkpoint's or a shard's); InputError "PATH: damaged; `advice`".
nlohmann::json read_manifest(const std::filesystem::path& path, const std::string& advice);

}  // namespace aspomdp
