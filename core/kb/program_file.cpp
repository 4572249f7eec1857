#include "core/kb/program_file.hpp"

#include <sys/stat.h>
#include <sys/vfs.h>

#include <algorithm>
#include <fstream>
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

// Why not clingo's own parser: clingo_parse_program (5.4) follows an #include itself while
// parsing (it reads the file, and blocks for ever on a FIFO) and its AST has no statement for
// one, so it cannot say what a program includes before the file is read. Hence this lexer,
// written to what the gringo 5.4.1 binary does (each rule measured with `gringo --text`; the
// tests compare the includes found here with the files clingo's parser reads):
//  - between tokens: space, tab, CR and LF; a form feed, vertical tab or other control byte
//    is a lexer error after which clingo still reads on, with the next string's value
//    starting one byte early (#include\f"x" opens `"x`), so it is refused;
//  - `%` outside a block comment runs to the next LF (a CR does not end it);
//  - `%*` opens a block comment and block comments nest (`%* %* *% #include "x". *%` reads
//    nothing); inside one, `%` not followed by `*` is a line comment to the next LF that hides
//    a `*%`; quotes mean nothing there; an unclosed one runs to the end (clingo then reads
//    nothing more and reports the error);
//  - a string is "..." with the escapes \" \\ \n only, on one line; after any other escape,
//    a line break or the end of the file clingo's error recovery takes the closing quote for
//    an opening one and reads the rest with strings and code swapped, so these are refused;
//  - `#include` may be followed by any of the above before its "file" or <name>; #includex is
//    a lexer error to clingo, and anything but a string or <...> after #include is refused.
class Lexer {
 public:
  Lexer(const std::string& text, std::string where) : text_(text), where_(std::move(where)) {}
  std::vector<Directive> directives();

 private:
  [[noreturn]] void fail(const std::string& why) const {
    throw InputError(where_ + ":" + std::to_string(line_) + ": " + why);
  }
  bool at(std::string_view s) const { return text_.compare(i_, s.size(), s) == 0; }
  void advance() { line_ += text_[i_++] == '\n'; }
  void skip_line_comment() {
    while (i_ < text_.size() && text_[i_] != '\n') ++i_;
  }
  void skip_block_comment();
  void skip_space_and_comments();
  std::string read_string();
  void read_include(std::vector<Directive>& found);

  const std::string& text_;
  std::string where_;
  size_t i_ = 0;
  int line_ = 1;
};

void Lexer::skip_block_comment() {
  int depth = 0;
  while (i_ < text_.size()) {
    if (at("%*")) {
      ++depth;
      i_ += 2;
    } else if (at("*%")) {
      i_ += 2;
      if (--depth == 0) return;
    } else if (text_[i_] == '%') {
      skip_line_comment();
    } else {
      advance();
    }
  }
}

void Lexer::skip_space_and_comments() {
  while (i_ < text_.size()) {
    const char c = text_[i_];
    if (c == ' ' || c == '\t' || c == '\r' || c == '\n') {
      advance();
    } else if (at("%*")) {
      skip_block_comment();
    } else if (c == '%') {
      skip_line_comment();
    } else {
      return;
    }
  }
}

std::string Lexer::read_string() {
  std::string value;
  for (++i_; i_ < text_.size(); ++i_) {
    const char c = text_[i_];
    if (c == '"') {
      ++i_;
      return value;
    }
    if (c == '\n') fail("a line break inside a string: clingo would read on out of step");
    if (c != '\\') {
      value += c;
      continue;
    }
    const char e = i_ + 1 < text_.size() ? text_[++i_] : '\0';
    if (e != '"' && e != '\\' && e != 'n') {
      fail(std::string("\\") + e +
           " in a string: clingo knows only \\\" \\\\ and \\n, and reads on out of step after "
           "any other");
    }
    value += e == 'n' ? '\n' : e;
  }
  fail("a string is not closed: clingo would read on out of step");
}

void Lexer::read_include(std::vector<Directive>& found) {
  const int line = line_;
  i_ += 8;  // "#include"
  skip_space_and_comments();
  if (i_ < text_.size() && text_[i_] == '"') {
    found.push_back({Directive::Kind::include_file, read_string(), line});
  } else if (i_ < text_.size() && text_[i_] == '<') {
    const size_t end = text_.find_first_of(">\n", i_);
    found.push_back({Directive::Kind::include_builtin, text_.substr(i_ + 1, end - i_ - 1), line});
    i_ = end == std::string::npos ? text_.size() : end;
  } else {
    fail("#include must be followed by a quoted file name");
  }
}

std::vector<Directive> Lexer::directives() {
  if (const size_t nul = text_.find('\0'); nul != std::string::npos) {
    i_ = nul;
    line_ += static_cast<int>(std::count(text_.begin(), text_.begin() + long(nul), '\n'));
    fail("a NUL byte: not a program clingo can read");
  }
  std::vector<Directive> found;
  while (i_ < text_.size()) {
    const auto c = static_cast<unsigned char>(text_[i_]);
    if (at("%*")) {
      skip_block_comment();
    } else if (c == '%') {
      skip_line_comment();
    } else if (c == '"') {
      read_string();
    } else if (at("#script")) {
      found.push_back({Directive::Kind::script, "", line_});
      i_ += 7;
    } else if (at("#include")) {
      read_include(found);
    } else if ((c < 0x20 && c != '\t' && c != '\r' && c != '\n') || c == 0x7f) {
      fail("control character " + std::to_string(c) +
           " outside a comment: clingo would read on out of step");
    } else {
      advance();
    }
  }
  return found;
}

bool inside(const fs::path& real_file, const fs::path& real_root) {
  auto f = real_file.begin();
  for (auto r = real_root.begin(); r != real_root.end(); ++r, ++f) {
    if (r->empty()) continue;  // a trailing separator
    if (f == real_file.end() || *f != *r) return false;
  }
  return true;
}

// Why `real` (the file, links resolved) may not be read; "" when it may.
std::string refusal(const fs::path& real, const ProgramRules& rules) {
  const std::string top = real.begin() == real.end() ? "" : std::next(real.begin())->string();
  if (top == "proc" || top == "sys" || top == "dev")
    return ": under /" + top + ", which no KB may read";
  struct statfs fs_info {};
  // proc and sysfs report a size of 0 for files that yield anything, or block.
  constexpr long proc_magic = 0x9fa0, sysfs_magic = 0x62656572;
  if (::statfs(real.c_str(), &fs_info) == 0 &&
      (fs_info.f_type == proc_magic || fs_info.f_type == sysfs_magic))
    return ": on a proc or sysfs file system, which no KB may read";
  std::error_code ec;
  if (!fs::is_regular_file(real, ec)) return ": not a regular file";
  if (!rules.include_outside && !inside(real, fs::canonical(rules.root, ec)))
    return " is outside the KB's folder " + rules.root.string() +
           " (the KB may allow it with \"include_outside\": true)";
  if (fs::file_size(real, ec) > max_program_bytes)
    return ": larger than 16 MiB, the limit for an ASP program";
  return "";
}

// The file's text once it obeys the rules (program_file.hpp); `at` starts each message.
std::string read_checked(const fs::path& path, const ProgramRules& rules, const std::string& at) {
  std::error_code ec;
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) throw InputError(at + path.string() + ": no such file");
  const fs::path real = fs::canonical(path, ec);
  if (ec) throw InputError(at + path.string() + ": cannot resolve: " + ec.message());
  // A link is named with where it leads, which is what the rules judge.
  const std::string shown = real == fs::absolute(path, ec).lexically_normal()
                                ? path.string()
                                : path.string() + " (" + real.string() + ")";
  if (const std::string why = refusal(real, rules); !why.empty())
    throw InputError(at + shown + why);
  std::ifstream in(real, std::ios::binary);
  if (!in) throw InputError(at + shown + ": cannot open file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Where clingo finds `name` included from `from`: as given if something is there, else (a
// relative name) beside `from`.
fs::path resolve_include(const std::string& name, const fs::path& from) {
  struct stat info {};
  const fs::path given(name);
  if (::stat(name.c_str(), &info) == 0 || given.is_absolute()) return given;
  return from.parent_path() / given;
}

// An include's name as the program spells it, so that a message stays one unambiguous line.
std::string spelled(const std::string& name) {
  std::string out;
  for (const char c : name) {
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}

void check_directive(const Directive& d, const std::string& at) {
  if (d.kind == Directive::Kind::script) {
    throw InputError(at +
                     "#script is refused: a KB's programs may not run code (see docs/cli.md, "
                     "\"Security\")");
  }
  if (d.kind == Directive::Kind::include_builtin) {
    throw InputError(at + "#include <" + d.argument +
                     ">: only #include \"file\" of a file in the KB's folder");
  }
  for (const char c : d.argument) {
    if (static_cast<unsigned char>(c) < 0x20)
      throw InputError(at + "#include \"" + spelled(d.argument) +
                       "\": a control character in the name");
  }
}

struct Walk {
  const ProgramRules& rules;
  std::set<fs::path> seen;
  std::vector<fs::path> included;
};

void check_file(const fs::path& file, const std::string& text, Walk& walk) {
  const std::string who = walk.rules.source + ": ";
  for (const Directive& d : Lexer(text, who + file.string()).directives()) {
    const std::string at = who + file.string() + ":" + std::to_string(d.line) + ": ";
    check_directive(d, at);
    const fs::path target = resolve_include(d.argument, file);
    const std::string include_at = at + "#include \"" + spelled(d.argument) + "\": ";
    const std::string target_text = read_checked(target, walk.rules, include_at);
    std::error_code ec;
    if (!walk.seen.insert(fs::canonical(target, ec)).second) continue;  // clingo reads a file once
    if (walk.seen.size() > max_included_files)
      throw InputError(at + "more than 256 files included");
    walk.included.push_back(target);
    check_file(target, target_text, walk);
  }
}

}  // namespace

std::vector<fs::path> check_program(const fs::path& program, const ProgramRules& rules) {
  Walk walk{rules, {}, {}};
  const std::string text = read_checked(program, rules, rules.source + ": ");
  std::error_code ec;
  walk.seen.insert(fs::canonical(program, ec));
  check_file(program, text, walk);
  return walk.included;
}

}  // namespace aspomdp
