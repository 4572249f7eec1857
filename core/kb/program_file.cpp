#include "core/kb/program_file.hpp"

#include <algorithm>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include "core/base/input_error.hpp"

namespace aspomdp {

namespace fs = std::filesystem;

namespace {

constexpr std::uintmax_t max_program_bytes = 16u << 20;
constexpr size_t max_included_files = 256;

// A directive of the program text that reaches outside it: #include "file", #include <name>,
// or #script.
struct Directive {
  enum class Kind { include_file, include_builtin, script } kind;
  std::string argument;
  int line = 0;
};

bool name_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}

// The directive word at `i` (just after '#'), if it is `word` and not a longer name.
bool word_at(const std::string& text, size_t i, std::string_view word) {
  return text.compare(i, word.size(), word) == 0 &&
         (i + word.size() >= text.size() || !name_char(text[i + word.size()]));
}

// The quoted or bracketed argument after an #include at `i`; nullopt when malformed (then
// clingo's own parser reports it).
std::optional<Directive> include_argument(const std::string& text, size_t i, int line) {
  while (i < text.size() && (text[i] == ' ' || text[i] == '\t')) ++i;
  if (i >= text.size() || (text[i] != '"' && text[i] != '<')) return std::nullopt;
  const char close = text[i] == '"' ? '"' : '>';
  const size_t end = text.find(close, i + 1);
  if (end == std::string::npos) return std::nullopt;
  return Directive{close == '"' ? Directive::Kind::include_file : Directive::Kind::include_builtin,
                   text.substr(i + 1, end - i - 1), line};
}

// Clingo's lexical rules, as far as they matter here: % to the end of a line and %* ... *%
// are comments, "..." a string with backslash escapes. Returns the index of the comment's or
// string's last character, counting its line breaks into `line`; `i` itself when none starts.
size_t skip_comment_or_string(const std::string& text, size_t i, int& line) {
  size_t stop = i;
  if (text.compare(i, 2, "%*") == 0) {
    const size_t end = text.find("*%", i + 2);
    stop = end == std::string::npos ? text.size() - 1 : end + 1;
  } else if (text[i] == '%') {
    const size_t end = text.find('\n', i);
    stop = end == std::string::npos ? text.size() - 1 : end - 1;
  } else if (text[i] == '"') {
    for (stop = i + 1; stop < text.size() && text[stop] != '"'; ++stop) stop += text[stop] == '\\';
    stop = std::min(stop, text.size() - 1);
  }
  line += static_cast<int>(std::count(text.begin() + static_cast<long>(i),
                                      text.begin() + static_cast<long>(stop) + 1, '\n')) *
          (stop > i);
  return stop;
}

std::vector<Directive> directives(const std::string& text) {
  std::vector<Directive> found;
  int line = 1;
  for (size_t i = 0; i < text.size(); ++i) {
    if (const size_t stop = skip_comment_or_string(text, i, line); stop != i) {
      i = stop;
    } else if (text[i] == '\n') {
      ++line;
    } else if (text[i] == '#' && word_at(text, i + 1, "script")) {
      found.push_back({Directive::Kind::script, "", line});
    } else if (text[i] == '#' && word_at(text, i + 1, "include")) {
      if (auto d = include_argument(text, i + 8, line)) found.push_back(*d);
    }
  }
  return found;
}

std::string read_checked(const fs::path& path, const std::string& who) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(who + ": " + path.string() + ": no such file");
  if (!fs::is_regular_file(path, ec))
    throw InputError(who + ": " + path.string() + ": not a regular file");
  if (fs::file_size(path, ec) > max_program_bytes)
    throw InputError(who + ": " + path.string() +
                     ": larger than 16 MiB, the limit for an ASP program");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(who + ": " + path.string() + ": cannot open file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Where clingo finds `name` included from `from`: as given if it exists, else beside `from`.
fs::path resolve_include(const std::string& name, const fs::path& from) {
  const fs::path given(name);
  std::error_code ec;
  if (fs::exists(given, ec) || given.is_absolute()) return given;
  return from.parent_path() / given;
}

bool inside(const fs::path& file, const fs::path& root) {
  std::error_code ec;
  // Absolute first: a relative path whose first folder does not exist stays relative.
  const fs::path real_file = fs::weakly_canonical(fs::absolute(file, ec), ec);
  const fs::path real_root = fs::weakly_canonical(fs::absolute(root, ec), ec);
  auto f = real_file.begin();
  for (auto r = real_root.begin(); r != real_root.end(); ++r, ++f) {
    if (r->empty()) continue;  // a trailing separator
    if (f == real_file.end() || *f != *r) return false;
  }
  return true;
}

void check_file(const fs::path& file, const ProgramRules& rules, std::set<fs::path>& seen,
                std::vector<fs::path>& included) {
  const std::string text = read_checked(file, rules.source);
  for (const Directive& d : directives(text)) {
    const std::string at = file.string() + ":" + std::to_string(d.line) + ": ";
    if (d.kind == Directive::Kind::script) {
      throw InputError(at +
                       "#script is refused: a KB's programs may not run code (see the README's "
                       "note on security)");
    }
    if (d.kind == Directive::Kind::include_builtin) {
      throw InputError(at + "#include <" + d.argument +
                       ">: only #include \"file\" of a file in the KB's folder");
    }
    const fs::path target = resolve_include(d.argument, file);
    if (!rules.include_outside && !inside(target, rules.root)) {
      throw InputError(at + "#include \"" + d.argument + "\": " + target.string() +
                       " is outside the KB's folder " + rules.root.string() +
                       " (the KB may allow it with \"include_outside\": true)");
    }
    std::error_code ec;
    const fs::path key = fs::weakly_canonical(fs::absolute(target, ec), ec);
    if (!seen.insert(key).second) continue;  // clingo reads a file once
    if (seen.size() > max_included_files) throw InputError(at + "more than 256 files included");
    included.push_back(target);
    check_file(target, {rules.root, rules.include_outside, at + "#include"}, seen, included);
  }
}

}  // namespace

std::vector<fs::path> check_program(const fs::path& program, const ProgramRules& rules) {
  std::set<fs::path> seen;
  std::error_code ec;
  seen.insert(fs::weakly_canonical(fs::absolute(program, ec), ec));
  std::vector<fs::path> included;
  check_file(program, rules, seen, included);
  return included;
}

}  // namespace aspomdp
