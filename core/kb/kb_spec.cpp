#include "core/kb/kb_spec.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/base/json_fields.hpp"
#include "core/base/text.hpp"
#include "core/kb/program_file.hpp"

namespace aspomdp {

using nlohmann::json;

// ---- ClassTree ----

ClassTree::ClassTree(std::vector<std::string> names, std::vector<int> parents,
                     const std::string& where)
    : names_(std::move(names)), parents_(std::move(parents)) {
  const int n = static_cast<int>(names_.size());
  // A cycle first: a tree with a cycle may also lack a root, and the cycle is the real problem.
  for (int c = 0; c < n; ++c) {
    std::vector<int> walk;
    for (int x = c; x != kNone; x = parents_[x]) {
      auto seen = std::find(walk.begin(), walk.end(), x);
      if (seen != walk.end()) {
        std::string cycle;
        for (auto it = seen; it != walk.end(); ++it) cycle += names_[*it] + " -> ";
        throw InputError(where + ": cycle in the class tree: " + cycle + names_[x]);
      }
      walk.push_back(x);
    }
  }
  children_.assign(n, {});
  std::vector<int> roots;
  for (int c = 0; c < n; ++c) {
    if (parents_[c] == kNone) {
      roots.push_back(c);
    } else {
      children_[parents_[c]].push_back(c);
    }
  }
  if (roots.size() != 1) {
    std::string list;
    for (int r : roots) list += (list.empty() ? "" : ", ") + names_[r];
    throw InputError(where +
                     ": the class tree needs exactly one root (a class with parent null), found " +
                     std::to_string(roots.size()) + (list.empty() ? "" : ": " + list));
  }
  root_ = roots.front();
  depth_.assign(n, 0);
  for (int c = 0; c < n; ++c) {
    for (int x = c; parents_[x] != kNone; x = parents_[x]) ++depth_[c];
  }
}

int ClassTree::find(std::string_view name) const {
  auto it = std::find(names_.begin(), names_.end(), name);
  return it == names_.end() ? kNone : static_cast<int>(it - names_.begin());
}

void ClassTree::check_class(int c, const char* what) const {
  if (c < 0 || static_cast<size_t>(c) >= names_.size()) {
    throw InputError(
        std::string(what) + ": class index " + std::to_string(c) +
        " is not a class of the KB (0.." + std::to_string(names_.size()) + " - 1" +
        (c == kNone ? "; find() returns kNone for a name the KB does not have)" : ")"));
  }
}

bool ClassTree::is_ancestor_or_self(int ancestor, int c) const {
  check_class(ancestor, "is_ancestor_or_self");
  check_class(c, "is_ancestor_or_self");
  for (int x = c; x != kNone; x = parents_[x]) {
    if (x == ancestor) return true;
  }
  return false;
}

int ClassTree::lowest_common_ancestor(int a, int b) const {
  check_class(a, "lowest_common_ancestor");
  check_class(b, "lowest_common_ancestor");
  while (depth_[a] > depth_[b]) a = parents_[a];
  while (depth_[b] > depth_[a]) b = parents_[b];
  while (a != b) {
    a = parents_[a];
    b = parents_[b];
  }
  return a;
}

// ---- KbSpec ----

int KbSpec::find_room(std::string_view name) const {
  auto it = std::find(rooms.begin(), rooms.end(), name);
  return it == rooms.end() ? -1 : static_cast<int>(it - rooms.begin());
}

int KbSpec::find_object(std::string_view name) const {
  for (size_t i = 0; i < objects.size(); ++i) {
    if (objects[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int KbSpec::require_class(std::string_view name, const std::string& what) const {
  const int c = classes.find(name);
  if (c == ClassTree::kNone) {
    throw InputError(source + ": " + what + ": unknown class \"" + std::string(name) + "\"" +
                     did_you_mean(name, classes.names()));
  }
  return c;
}

// ---- JSON ----

namespace {

std::string line_column(std::string_view text, size_t byte) {
  size_t line = 1, column = 1;
  for (size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return std::to_string(line) + ":" + std::to_string(column);
}

using Fields = JsonFields;

void require_identifier(const std::string& source, const std::string& where,
                        const std::string& name) {
  if (!is_asp_identifier(name)) {
    throw InputError(source + ": " + where + ": \"" + name +
                     "\" is not a valid name (use a lowercase letter, then letters, digits or _)");
  }
}

}  // namespace

namespace {

// Deeper than this is refused before parsing: nlohmann's dump and destructor recurse, so
// 100 000 nested brackets would overflow the stack. No file of ours nests beyond 6.
constexpr int max_json_depth = 64;

struct JsonLevel {
  bool object = false;
  std::set<std::string_view> keys;
};

// The string text[start..end] (quotes included) as a key of `level`'s object, if a ':' follows.
void check_key(std::string_view text, size_t start, size_t end, JsonLevel& level,
               const std::string& source) {
  if (!level.object) return;
  const size_t next = text.find_first_not_of(" \t\r\n", end + 1);
  if (next == std::string_view::npos || text[next] != ':') return;
  const std::string_view key = text.substr(start + 1, end - start - 1);
  if (!level.keys.insert(key).second) {
    throw InputError(source + ":" + line_column(text, start) + ": key \"" + std::string(key) +
                     "\" given twice in one object");
  }
}

// Also refuses a key given twice in one object: nlohmann would keep the last silently, so
// {"seed": 3, "seed": 4} would run with 4. Keys are compared as written (escapes not decoded).
void check_structure(std::string_view text, const std::string& source) {
  std::vector<JsonLevel> levels;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '"') {
      const size_t start = i;
      for (++i; i < text.size() && text[i] != '"'; ++i) i += text[i] == '\\';
      if (i < text.size() && !levels.empty()) check_key(text, start, i, levels.back(), source);
    } else if (c == '[' || c == '{') {
      levels.push_back({c == '{', {}});
      if (levels.size() > static_cast<size_t>(max_json_depth)) {
        throw InputError(source + ":" + line_column(text, i) + ": JSON nested deeper than " +
                         std::to_string(max_json_depth) + " levels");
      }
    } else if ((c == ']' || c == '}') && !levels.empty()) {
      levels.pop_back();
    }
  }
}

}  // namespace

json parse_json_text(std::string_view text, const std::string& source) {
  check_structure(text, source);
  try {
    return json::parse(text.begin(), text.end());
  } catch (const json::parse_error& e) {
    std::string what = e.what();
    // nlohmann's text is "[json.exception.parse_error.101] parse error at line 1, column 5: ..."
    auto colon = what.find(": ", what.find("parse error"));
    std::string detail = colon == std::string::npos ? what : what.substr(colon + 2);
    throw InputError(source + ":" + line_column(text, e.byte == 0 ? 0 : e.byte - 1) +
                     ": malformed JSON: " + detail);
  } catch (const json::out_of_range& e) {
    // A literal beyond a double's range ("1e999") is refused by nlohmann after the parse error
    // path, without a position.
    std::string what = e.what();
    auto bracket = what.find("] ");
    throw InputError(source + ": malformed JSON: " +
                     (bracket == std::string::npos ? what : what.substr(bracket + 2)));
  }
}

namespace {
thread_local FilesRead* files_read = nullptr;
}  // namespace

FilesRead::FilesRead() : outer_(files_read) { files_read = this; }
FilesRead::~FilesRead() { files_read = outer_; }

json load_json_file(const std::filesystem::path& path) {
  for (FilesRead* r = files_read; r != nullptr; r = r->outer_) r->files_.push_back(path);
  // A device or a FIFO ("kb": "/dev/zero") would be read forever.
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError(path.string() + (std::filesystem::exists(path, ec) ? ": not a regular file"
                                                                        : ": cannot open file"));
  }
  constexpr std::uintmax_t max_bytes = 64u << 20;
  if (std::filesystem::file_size(path, ec) > max_bytes) {
    throw InputError(path.string() + ": larger than 64 MiB, the limit for a configuration file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_json_text(text.str(), path.string());
}

namespace {

constexpr size_t max_extends_depth = 8;

// `chain` (the files read so far, the one the user named first) is to go on to `base`.
void refuse_cycle_or_depth(const std::vector<std::filesystem::path>& chain,
                           const std::filesystem::path& base) {
  std::error_code ec;
  for (size_t i = 0; i < chain.size(); ++i) {
    if (!std::filesystem::equivalent(chain[i], base, ec)) continue;
    std::string cycle;
    for (size_t j = i; j < chain.size(); ++j) cycle += chain[j].string() + " extends ";
    throw InputError(chain.back().string() + ": \"extends\": " + base.string() + ": a cycle (" +
                     cycle + base.string() + ")");
  }
  if (chain.size() > max_extends_depth) {
    throw InputError(chain.front().string() + ": \"extends\" goes more than " +
                     std::to_string(max_extends_depth) + " files deep (at " +
                     chain.back().string() + ")");
  }
}

// The lists at `pointers` of a change merge into the base's by "name": an entry patches the
// base's entry of the same name (RFC 7386 inside it, so null deletes a key), a new name is
// appended, the base's order is kept. A list whose entries are not all named replaces whole.
void merge_named_lists(const json& base, json& change, const std::vector<std::string>& pointers) {
  for (const std::string& text : pointers) {
    const json::json_pointer pointer(text);
    bool both = false;
    try {  // a "sensor" that is not an object is the parser's to report, later
      both = change.contains(pointer) && base.contains(pointer);
    } catch (const json::exception&) {
    }
    if (!both) continue;
    json& entries = change[pointer];
    if (!entries.is_array() || !base[pointer].is_array()) continue;
    const bool named = std::all_of(entries.begin(), entries.end(), [](const json& e) {
      return e.is_object() && e.contains("name") && e["name"].is_string();
    });
    if (!named) continue;
    json merged = base[pointer];
    for (const json& entry : entries) {
      auto same = std::find_if(merged.begin(), merged.end(), [&](const json& m) {
        return m.is_object() && m.contains("name") && m["name"] == entry["name"];
      });
      if (same == merged.end()) {
        merged.push_back(entry);
      } else {
        same->merge_patch(entry);
      }
    }
    entries = std::move(merged);
  }
}

// `chain`: the files that led to `path`, the one the user named first.
nlohmann::json load_extending(const std::filesystem::path& path,
                              const std::vector<std::string>& path_keys,
                              const std::vector<std::string>& named_lists,
                              std::vector<std::filesystem::path> chain) {
  json document = load_json_file(path);
  if (!document.is_object() || !document.contains("extends")) return document;
  const json& extends = document["extends"];
  if (!extends.is_string()) throw InputError(path.string() + ": \"extends\" must be a file name");
  std::filesystem::path base_path = extends.get<std::string>();
  if (base_path.is_relative()) base_path = path.parent_path() / base_path;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(base_path, ec)) {
    throw InputError(
        path.string() + ": \"extends\": " + base_path.string() +
        (std::filesystem::exists(base_path, ec) ? ": not a regular file" : ": no such file"));
  }
  chain.push_back(path);
  refuse_cycle_or_depth(chain, base_path);
  json base = load_extending(base_path, path_keys, named_lists, chain);
  if (!base.is_object())
    throw InputError(base_path.string() + ": expected a JSON object (extended by " + path.string() +
                     ")");
  for (const std::string& key : path_keys) {
    if (!base.contains(key) || !base[key].is_string()) continue;
    const std::filesystem::path file = base[key].get<std::string>();
    if (file.is_relative()) {
      base[key] = std::filesystem::relative(base_path.parent_path() / file,
                                            path.parent_path().empty() ? "." : path.parent_path())
                      .string();
    }
  }
  document.erase("extends");
  merge_named_lists(base, document, named_lists);
  base.merge_patch(document);
  return base;
}

}  // namespace

json load_json_extending(const std::filesystem::path& path,
                         const std::vector<std::string>& path_keys,
                         const std::vector<std::string>& named_lists) {
  return load_extending(path, path_keys, named_lists, {});
}

namespace {

void parse_rooms(const Fields& top, const std::string& source, KbSpec& kb) {
  kb.rooms = top.strings("rooms", true);
  if (kb.rooms.empty()) top.fail("\"rooms\" is empty");
  if (kb.rooms.size() > max_kb_rooms) {
    top.fail("\"rooms\" lists " + std::to_string(kb.rooms.size()) + ", more than the limit of " +
             std::to_string(max_kb_rooms));
  }
  for (size_t i = 0; i < kb.rooms.size(); ++i) {
    const std::string where = "rooms[" + std::to_string(i) + "]";
    require_identifier(source, where, kb.rooms[i]);
    if (std::find(kb.rooms.begin(), kb.rooms.begin() + i, kb.rooms[i]) != kb.rooms.begin() + i) {
      throw InputError(source + ": " + where + ": duplicate room \"" + kb.rooms[i] + "\"");
    }
  }
}

// Classes: {"child": "parent" | null}. JSON object order is not kept by nlohmann's default
// map, so classes are indexed in sorted name order: deterministic whatever the file order.
void parse_classes(const Fields& top, const std::string& source, KbSpec& kb) {
  const json& classes = top.get("classes");
  if (!classes.is_object() || classes.empty()) {
    top.fail("\"classes\" must be an object {\"class\": \"parent\" or null}");
  }
  if (classes.size() > max_kb_classes) {
    top.fail("\"classes\" lists " + std::to_string(classes.size()) + ", more than the limit of " +
             std::to_string(max_kb_classes));
  }
  std::vector<std::string> class_names;
  for (const auto& [name, parent] : classes.items()) {
    require_identifier(source, "classes." + name, name);
    if (!parent.is_null() && !parent.is_string()) {
      throw InputError(source + ": classes." + name + ": parent must be a class name or null");
    }
    class_names.push_back(name);
  }
  std::vector<int> parents;
  for (const std::string& name : class_names) {
    const json& parent = classes[name];
    if (parent.is_null()) {
      parents.push_back(ClassTree::kNone);
      continue;
    }
    const std::string parent_name = parent.get<std::string>();
    auto it = std::find(class_names.begin(), class_names.end(), parent_name);
    if (it == class_names.end()) {
      throw InputError(source + ": classes." + name + ": unknown parent class \"" + parent_name +
                       "\"" + did_you_mean(parent_name, class_names));
    }
    parents.push_back(static_cast<int>(it - class_names.begin()));
  }
  kb.classes = ClassTree(class_names, parents, source + ": classes");
}

DefaultRule parse_default(const json& value, size_t i, const std::string& source,
                          const KbSpec& kb) {
  const std::string where = "defaults[" + std::to_string(i) + "]";
  Fields f(value, where, source, {"class", "room", "weak_exceptions", "strong_exceptions", "note"});
  DefaultRule rule;
  rule.cls = kb.require_class(f.string("class"), where + ".class");
  const std::string room = f.string("room");
  rule.room = kb.find_room(room);
  if (rule.room < 0) {
    throw InputError(source + ": " + f.at("room") + ": unknown room \"" + room + "\"" +
                     did_you_mean(room, kb.rooms) + "; the KB's rooms: " + join(kb.rooms));
  }
  auto exceptions = [&](const char* key) {
    std::vector<int> out;
    for (const std::string& e : f.strings(key, false)) {
      const int c = kb.require_class(e, where + "." + key);
      if (!kb.classes.is_ancestor_or_self(rule.cls, c) || c == rule.cls) {
        f.fail(std::string(key) + ": \"" + e + "\" is not a subclass of \"" +
               kb.classes.name(rule.cls) + "\"");
      }
      out.push_back(c);
    }
    return out;
  };
  rule.weak_exceptions = exceptions("weak_exceptions");
  rule.strong_exceptions = exceptions("strong_exceptions");
  return rule;
}

void parse_defaults(const Fields& top, const std::string& source, KbSpec& kb) {
  if (!top.has("defaults")) return;
  const json& defaults = top.get("defaults");
  if (!defaults.is_array()) top.fail("\"defaults\" must be a list");
  for (size_t i = 0; i < defaults.size(); ++i)
    kb.defaults.push_back(parse_default(defaults[i], i, source, kb));
}

// Objects; returns the "on" names to resolve once every object is known.
std::vector<std::pair<size_t, std::string>> parse_objects(const Fields& top,
                                                          const std::string& source, KbSpec& kb) {
  const json& objects = top.get("objects");
  if (!objects.is_array()) top.fail("\"objects\" must be a list");
  if (objects.size() > max_kb_objects) {
    top.fail("\"objects\" lists " + std::to_string(objects.size()) + ", more than the limit of " +
             std::to_string(max_kb_objects));
  }
  std::map<std::string, size_t> first_seen;
  std::vector<std::pair<size_t, std::string>> on_names;
  for (size_t i = 0; i < objects.size(); ++i) {
    std::string where = "objects[" + std::to_string(i) + "]";
    Fields f(objects[i], where, source, {"name", "class", "room", "on"});
    KbObject object;
    object.name = f.string("name");
    where += " \"" + object.name + "\"";
    require_identifier(source, where, object.name);
    if (auto [it, inserted] = first_seen.emplace(object.name, i); !inserted) {
      throw InputError(source + ": " + where + ": duplicate object name (first at objects[" +
                       std::to_string(it->second) + "])");
    }
    object.cls = kb.require_class(f.string("class"), where + ".class");
    if (f.has("room")) {
      const std::string room = f.string("room");
      const int r = kb.find_room(room);
      if (r < 0) {
        throw InputError(source + ": " + where + ".room: unknown room \"" + room + "\"" +
                         did_you_mean(room, kb.rooms));
      }
      object.room = r;
    }
    if (f.has("on")) on_names.emplace_back(i, f.string("on"));
    kb.objects.push_back(std::move(object));
  }
  return on_names;
}

void resolve_on(const std::vector<std::pair<size_t, std::string>>& on_names,
                const std::string& source, KbSpec& kb) {
  for (const auto& [i, name] : on_names) {
    const int o = kb.find_object(name);
    const std::string where =
        "objects[" + std::to_string(i) + "] \"" + kb.objects[i].name + "\".on";
    if (o < 0) {
      std::vector<std::string> names;
      for (const KbObject& x : kb.objects) names.push_back(x.name);
      throw InputError(source + ": " + where + ": unknown object \"" + name + "\"" +
                       did_you_mean(name, names));
    }
    if (o == static_cast<int>(i))
      throw InputError(source + ": " + where + ": an object cannot be on itself");
    kb.objects[i].on = o;
  }
  // A chain of "on" must end on an object that stands on nothing: a cycle (a on b, b on a) has
  // no room to take, and following it would never end. Each object is walked once: a walk
  // meeting an object of an earlier, finished walk stops there.
  std::vector<int> walk_of(kb.objects.size(), -1);
  for (size_t start = 0; start < kb.objects.size(); ++start) {
    std::vector<int> path;
    for (int o = static_cast<int>(start); o >= 0 && walk_of[static_cast<size_t>(o)] < 0;
         o = kb.objects[static_cast<size_t>(o)].on.value_or(-1)) {
      walk_of[static_cast<size_t>(o)] = static_cast<int>(start);
      path.push_back(o);
      const int next = kb.objects[static_cast<size_t>(o)].on.value_or(-1);
      if (next >= 0 && walk_of[static_cast<size_t>(next)] == static_cast<int>(start)) {
        std::string cycle;
        const auto first = std::find(path.begin(), path.end(), next);
        for (auto it = first; it != path.end(); ++it) cycle += kb.objects[*it].name + " on ";
        throw InputError(source + ": objects stand on each other in a cycle (" + cycle +
                         kb.objects[static_cast<size_t>(next)].name +
                         "): an \"on\" chain must end on an object that stands on nothing");
      }
    }
  }
}

void parse_steps_and_programs(const Fields& top, const std::string& source,
                              const std::filesystem::path& base_dir, KbSpec& kb) {
  if (top.has("steps")) {
    const json& steps = top.get("steps");
    // Compared as a double: get<int>() of 4294967298 would wrap to 2.
    if (!steps.is_number_integer() || !(steps.get<double>() >= 1 && steps.get<double>() <= 100)) {
      top.fail("\"steps\" must be an integer in 1..100");
    }
    kb.steps = steps.get<int>();
  }
  if (top.has("include_outside")) {
    if (!top.get("include_outside").is_boolean())
      top.fail("\"include_outside\" must be true or false");
    kb.include_outside = top.get("include_outside").get<bool>();
  }
  kb.grounding_seconds = top.number("grounding_seconds", kb.grounding_seconds, 0.01, 1e6);
  kb.grounding_megabytes = top.number("grounding_megabytes", kb.grounding_megabytes, 1, 1e9);
  namespace fs = std::filesystem;
  const fs::path root = base_dir.empty() ? fs::current_path() : base_dir;
  // A program obeys the rules its includes obey (program_file.hpp): naming a file in
  // "programs" reaches no further than an #include of it would.
  for (const std::string& program : top.strings("programs", false)) {
    fs::path p(program);
    if (p.is_relative()) p = base_dir / p;
    const ProgramRules rules{root, kb.include_outside, source + ": programs \"" + program + "\""};
    for (fs::path& included : check_program(p, rules)) kb.included.push_back(std::move(included));
    kb.programs.push_back(p);
  }
}

}  // namespace

KbSpec parse_kb(const json& document, const std::string& source,
                const std::filesystem::path& base_dir) {
  KbSpec kb;
  kb.source = source;
  Fields top(document, "top level", source,
             {"rooms", "classes", "defaults", "objects", "steps", "programs", "include_outside",
              "grounding_seconds", "grounding_megabytes", "description"});
  parse_rooms(top, source, kb);
  parse_classes(top, source, kb);
  parse_defaults(top, source, kb);
  resolve_on(parse_objects(top, source, kb), source, kb);
  parse_steps_and_programs(top, source, base_dir, kb);
  return kb;
}

KbSpec parse_kb_text(std::string_view text, const std::string& source,
                     const std::filesystem::path& base_dir) {
  return parse_kb(parse_json_text(text, source), source, base_dir);
}

KbSpec load_kb(const std::filesystem::path& path) {
  return parse_kb(load_json_file(path), path.string(), path.parent_path());
}

}  // namespace aspomdp
