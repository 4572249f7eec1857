// Helpers shared by the tests.
#pragma once

#include <fcntl.h>
#include <spawn.h>
#include <unistd.h>  // environ

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "core/kb/kb_spec.hpp"

namespace aspomdp::testing {

inline std::filesystem::path source_dir() { return ASPOMDP_SOURCE_DIR; }

// A fresh empty directory under the system temp dir, unique per test name.
inline std::filesystem::path temp_dir(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / ("aspomdp_test_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::filesystem::path write_file(const std::filesystem::path& path,
                                        const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// A file's bytes ("" when it cannot be read).
inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// A shipped configuration file's path: configs/NAME.
inline std::string config(const std::string& name) {
  return (source_dir() / "configs" / name).string();
}

// How long a stopped process may take to exit. Under AddressSanitizer a process frees memory
// several times slower and LeakSanitizer scans the heap at exit: a long trial (a map of 640 000
// cells, each with its own neighbour and field-of-view lists) measured 0.6-0.9 s there on an
// idle machine and 1.1 s on a loaded one, against 0.1 s in the plain build.
#if defined(__SANITIZE_ADDRESS__)
constexpr double kStopSeconds = 3.0;
#else
constexpr double kStopSeconds = 1.0;
#endif

// The CLI started in the background with `arguments`, its stderr to `err` (and its stdout to
// /dev/null when `quiet`), to be signalled or waited for.
inline pid_t start_cli(const std::vector<std::string>& arguments, const std::filesystem::path& err,
                       bool quiet = false) {
  std::vector<std::string> argv = {ASPOMDP_CLI};
  argv.insert(argv.end(), arguments.begin(), arguments.end());
  std::vector<char*> raw;
  for (std::string& a : argv) raw.push_back(a.data());
  raw.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (quiet) posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  posix_spawn(&pid, raw[0], &actions, nullptr, raw.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return pid;
}

inline KbSpec kb_from_json(const std::string& text, const std::filesystem::path& base = {}) {
  return parse_kb_text(text, "test.json", base);
}

}  // namespace aspomdp::testing
