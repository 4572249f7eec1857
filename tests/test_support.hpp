// Helpers shared by the tests.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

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

inline KbSpec kb_from_json(const std::string& text, const std::filesystem::path& base = {}) {
  return parse_kb_text(text, "test.json", base);
}

}  // namespace aspomdp::testing
