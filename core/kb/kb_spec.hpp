// A robot's knowledge base as users write it (JSON), validated into plain values.
//
//   {"rooms": ["bedroom", ...],
//    "classes": {"pillow": "bedding", ..., "object": null},
//    "defaults": [{"class": C, "room": R, "weak_exceptions": [..], "strong_exceptions": [..]}],
//    "objects": [{"name": N, "class": C, "room": R (omitted when unknown), "on": N2}],
//    "steps": 2, "programs": ["extra.lp"], "grounding_seconds": 120, "grounding_megabytes": 4096}
//
// "on", "steps", "programs" and the grounding budget are optional. Program paths are relative to
// the JSON file; a program and what it includes are checked as core/kb/program_file.hpp says
// ("include_outside": true lets a program or an #include leave the KB's folder).
#pragma once

#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/base/input_error.hpp"

namespace aspomdp {

// The class hierarchy: a tree rooted at one class (parent null in the JSON).
class ClassTree {
 public:
  static constexpr int kNone = -1;

  ClassTree() = default;
  // parents[i] is the index of class i's parent, or kNone for the root. Throws InputError on a
  // cycle or when there is not exactly one root (messages prefixed by `where`).
  ClassTree(std::vector<std::string> names, std::vector<int> parents, const std::string& where);

  size_t size() const { return names_.size(); }
  // Every function taking a class index throws InputError for one that is not a class (kNone,
  // what find() returns for an unknown name, included).
  const std::string& name(int c) const { return names_[checked(c, "name")]; }
  const std::vector<std::string>& names() const { return names_; }
  int find(std::string_view name) const;  // kNone when absent
  int parent(int c) const { return parents_[checked(c, "parent")]; }
  int root() const { return root_; }
  int children_count(int c) const {
    return static_cast<int>(children_[checked(c, "children_count")].size());
  }
  const std::vector<int>& children(int c) const { return children_[checked(c, "children")]; }
  bool is_ancestor_or_self(int ancestor, int c) const;
  int lowest_common_ancestor(int a, int b) const;
  // InputError naming `what` unless 0 <= c < size().
  void check_class(int c, const char* what) const;

 private:
  size_t checked(int c, const char* what) const {
    if (c < 0 || static_cast<size_t>(c) >= names_.size()) check_class(c, what);
    return static_cast<size_t>(c);
  }
  std::vector<std::string> names_;
  std::vector<int> parents_;
  std::vector<std::vector<int>> children_;
  std::vector<int> depth_;
  int root_ = kNone;
};

struct DefaultRule {
  int cls = 0;  // "members of class cls are usually in room"
  int room = 0;
  std::vector<int> weak_exceptions;    // subclasses to which the default does not apply
  std::vector<int> strong_exceptions;  // subclasses known NOT to be in `room`
};

struct KbObject {
  std::string name;
  int cls = 0;
  std::optional<int> room;  // known room, or unknown
  std::optional<int> on;    // index of the object it stands on
};

struct KbSpec {
  std::string source;  // the file (or label) for error messages
  std::vector<std::string> rooms;
  ClassTree classes;
  std::vector<DefaultRule> defaults;
  std::vector<KbObject> objects;
  int steps = 2;
  std::vector<std::filesystem::path> programs;  // user .lp files, absolute or cwd-relative
  std::vector<std::filesystem::path> included;  // the files they #include (checked, see below)
  bool include_outside = false;                 // may a program or #include leave the KB's folder
  // clingo's budget for this KB (core/kb/clingo_watch.hpp): one grounding (or one solve) at
  // most this long, and the process's memory grown by at most this much while it grounds.
  double grounding_seconds = 120;
  double grounding_megabytes = 4096;

  int find_room(std::string_view name) const;    // -1 when absent
  int find_object(std::string_view name) const;  // -1 when absent
  // Index of a class by name; throws InputError with a suggestion when absent.
  int require_class(std::string_view name, const std::string& what) const;
};

// `source` labels error messages; `base_dir` resolves relative program paths.
// Limits on a KB's size: far above any real household (the paper's has 50 objects), low enough
// that grounding stays within seconds and a mistyped generator cannot ask for gigabytes.
inline constexpr size_t max_kb_objects = 10000;
inline constexpr size_t max_kb_classes = 10000;
inline constexpr size_t max_kb_rooms = 1000;

KbSpec parse_kb(const nlohmann::json& document, const std::string& source,
                const std::filesystem::path& base_dir);
KbSpec parse_kb_text(std::string_view text, const std::string& source,
                     const std::filesystem::path& base_dir = {});
KbSpec load_kb(const std::filesystem::path& path);

// Parses JSON text; a syntax error names source, line and column.
nlohmann::json parse_json_text(std::string_view text, const std::string& source);
nlohmann::json load_json_file(const std::filesystem::path& path);

// While one lives, every JSON file load_json_file reads on this thread is listed in it (and in
// every recorder it is nested in): the files a run was built from, which its identity hashes.
class FilesRead {
 public:
  FilesRead();
  ~FilesRead();
  FilesRead(const FilesRead&) = delete;
  FilesRead& operator=(const FilesRead&) = delete;
  const std::vector<std::filesystem::path>& files() const { return files_; }

 private:
  friend nlohmann::json load_json_file(const std::filesystem::path& path);
  FilesRead* outer_;
  std::vector<std::filesystem::path> files_;
};
// A file that may start from another: {"extends": "base.json", ...changes}. The changes are
// merged into the base as a JSON merge patch (RFC 7386: objects merge key by key, anything
// else replaces, null deletes). The base's relative file names under `path_keys` (top-level
// string fields such as "kb" or "domain") are resolved against the base's folder, so the
// result reads as if written beside `path`. Bases may extend bases, up to 8 deep. The lists
// at the JSON pointers `named_lists` (a domain's "/sensor/operators") merge entry by entry,
// matched by their "name", instead of being replaced whole.
nlohmann::json load_json_extending(const std::filesystem::path& path,
                                   const std::vector<std::string>& path_keys,
                                   const std::vector<std::string>& named_lists = {});

}  // namespace aspomdp
