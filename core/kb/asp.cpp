#include "core/kb/asp.hpp"

#include <algorithm>
#include <cstdio>
#include <utility>

#include "core/base/stop.hpp"
#include "core/kb/clingo_c_api.hpp"
#include "core/kb/kb_spec.hpp"

namespace aspomdp::asp {

namespace {

[[noreturn]] void throw_clingo(std::string_view what, const std::string& logged) {
  std::string message(what);
  // The logger carries the located text ("file:3:5-6: error: syntax error, ..."); the
  // thread-local error message is only a summary such as "parsing failed".
  if (!logged.empty()) {
    message += ": " + logged;
  } else if (const char* summary = clingo_error_message(); summary != nullptr && *summary) {
    message += ": ";
    message += summary;
  }
  while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) {
    message.pop_back();
  }
  throw Error(message);
}

void check(bool ok, std::string_view what) {
  if (!ok) throw_clingo(what, {});
}

}  // namespace

// ---- Symbol ----

Symbol Symbol::number(int value) {
  clingo_symbol_t raw = 0;
  clingo_symbol_create_number(value, &raw);
  return Symbol(raw);
}

Symbol Symbol::id(std::string_view name, bool positive) {
  clingo_symbol_t raw = 0;
  check(clingo_symbol_create_id(std::string(name).c_str(), positive, &raw), "creating a symbol");
  return Symbol(raw);
}

Symbol Symbol::function(std::string_view name, const std::vector<Symbol>& arguments,
                        bool positive) {
  std::vector<clingo_symbol_t> raw_arguments;
  raw_arguments.reserve(arguments.size());
  for (Symbol a : arguments) raw_arguments.push_back(a.raw());
  clingo_symbol_t raw = 0;
  check(clingo_symbol_create_function(std::string(name).c_str(), raw_arguments.data(),
                                      raw_arguments.size(), positive, &raw),
        "creating a symbol");
  return Symbol(raw);
}

Symbol::Type Symbol::type() const {
  switch (clingo_symbol_type(raw_)) {
    case clingo_symbol_type_infimum:
      return Type::infimum;
    case clingo_symbol_type_number:
      return Type::number;
    case clingo_symbol_type_string:
      return Type::string;
    case clingo_symbol_type_function:
      return Type::function;
    default:
      return Type::supremum;
  }
}

int Symbol::as_number() const {
  int value = 0;
  check(clingo_symbol_number(raw_, &value), "reading a number symbol");
  return value;
}

std::string_view Symbol::name() const {
  const char* name = nullptr;
  check(clingo_symbol_name(raw_, &name), "reading a symbol name");
  return name;
}

size_t Symbol::arity() const {
  if (type() != Type::function) return 0;
  const clingo_symbol_t* arguments = nullptr;
  size_t size = 0;
  check(clingo_symbol_arguments(raw_, &arguments, &size), "reading symbol arguments");
  return size;
}

Symbol Symbol::argument(size_t index) const {
  const clingo_symbol_t* arguments = nullptr;
  size_t size = 0;
  check(clingo_symbol_arguments(raw_, &arguments, &size), "reading symbol arguments");
  if (index >= size)
    throw Error("symbol " + to_string() + " has no argument " + std::to_string(index));
  return Symbol(arguments[index]);
}

std::vector<Symbol> Symbol::arguments() const {
  const clingo_symbol_t* arguments = nullptr;
  size_t size = 0;
  check(clingo_symbol_arguments(raw_, &arguments, &size), "reading symbol arguments");
  std::vector<Symbol> out;
  out.reserve(size);
  for (size_t i = 0; i < size; ++i) out.emplace_back(arguments[i]);
  return out;
}

bool Symbol::is_negative() const {
  if (type() != Type::function) return false;
  bool negative = false;
  check(clingo_symbol_is_negative(raw_, &negative), "reading a symbol sign");
  return negative;
}

bool Symbol::is_function(std::string_view function_name, size_t function_arity) const {
  return type() == Type::function && arity() == function_arity && name() == function_name;
}

std::string Symbol::to_string() const {
  size_t size = 0;
  check(clingo_symbol_to_string_size(raw_, &size), "printing a symbol");
  std::string text(size, '\0');
  check(clingo_symbol_to_string(raw_, text.data(), size), "printing a symbol");
  if (!text.empty() && text.back() == '\0') text.pop_back();
  return text;
}

bool operator==(Symbol a, Symbol b) { return clingo_symbol_is_equal_to(a.raw_, b.raw_); }
bool operator<(Symbol a, Symbol b) { return clingo_symbol_is_less_than(a.raw_, b.raw_); }

// ---- AnswerSet ----

bool AnswerSet::contains(std::string_view atom_text) const {
  return std::any_of(atoms.begin(), atoms.end(),
                     [&](Symbol s) { return s.to_string() == atom_text; });
}

std::vector<std::string> AnswerSet::to_strings() const {
  std::vector<std::string> out;
  out.reserve(atoms.size());
  for (Symbol s : atoms) out.push_back(s.to_string());
  std::sort(out.begin(), out.end());
  return out;
}

// ---- Control ----

struct Control::Logger {
  std::string all;    // everything logged since construction
  std::string since;  // logged since the last call into the control: what an error shows
  static constexpr size_t kKeep = 1 << 16;
  static void log(clingo_warning_t, const char* message, void* data) {
    auto* self = static_cast<Logger*>(data);
    if (self->all.size() < kKeep) {  // a long multi-shot run must not grow without bound
      self->all += message;
      self->all += '\n';
    }
    if (self->since.size() >= kKeep) return;
    self->since += message;
    self->since += '\n';
  }
};

namespace {

// core/kb/clingo_c_api.hpp declares the 5.4 series' C API by hand; another series may differ in
// layout or meaning, so it is refused rather than called.
void require_clingo_5_4() {
  static const bool ok = [] {
    int major = 0, minor = 0, revision = 0;
    ::clingo_version(&major, &minor, &revision);
    return major == 5 && minor == 4;
  }();
  if (!ok) {
    throw InputError("the clingo library is version " + clingo_version() +
                     "; aspomdp is built against the 5.4 series' C API (Debian's gringo package)");
  }
}

// clingo 5.4 lists a model's shown symbols afresh on every call, for the count as for the
// symbols themselves: asking for the count first lists them twice, 6-7 % of a query's
// instructions on the paper's KB. Instead the buffer is filled with a symbol no program text
// can make (a constant whose name has spaces; only a script could) and given to clingo whole: the
// symbols listed are those before the first filler. Only when a model lists more symbols than the
// buffer holds (clingo refuses it) is the count asked for, and the buffer grows with room to spare.
bool shown_symbols(const clingo_model_t* model, std::vector<uint64_t>& buffer, size_t& size) {
  static const clingo_symbol_t filler = Symbol::id("aspomdp: not listed").raw();
  if (!buffer.empty()) {
    std::fill(buffer.begin(), buffer.end(), filler);
    if (clingo_model_symbols(model, clingo_show_type_shown, buffer.data(), buffer.size())) {
      size = static_cast<size_t>(std::find(buffer.begin(), buffer.end(), filler) - buffer.begin());
      return true;
    }
  }
  if (!clingo_model_symbols_size(model, clingo_show_type_shown, &size)) return false;
  buffer.resize(size + size / 4 + 16);
  return clingo_model_symbols(model, clingo_show_type_shown, buffer.data(), buffer.size());
}

}  // namespace

Control::Control(const std::vector<std::string>& options) : logger_(std::make_unique<Logger>()) {
  require_clingo_5_4();
  std::vector<const char*> arguments;
  arguments.reserve(options.size());
  for (const std::string& o : options) arguments.push_back(o.c_str());
  if (!clingo_control_new(arguments.data(), arguments.size(), &Logger::log, logger_.get(), 20,
                          &control_)) {
    control_ = nullptr;
    throw_clingo("creating a clingo control", logger_->since);
  }
}

Control::~Control() {
  if (control_ != nullptr) clingo_control_free(control_);
}

Control::Control(Control&& other) noexcept
    : control_(std::exchange(other.control_, nullptr)),
      logger_(std::move(other.logger_)),
      budget_(std::move(other.budget_)),
      shown_(std::move(other.shown_)) {}

Control& Control::operator=(Control&& other) noexcept {
  if (this != &other) {
    if (control_ != nullptr) clingo_control_free(control_);
    control_ = std::exchange(other.control_, nullptr);
    logger_ = std::move(other.logger_);
    budget_ = std::move(other.budget_);
    shown_ = std::move(other.shown_);
  }
  return *this;
}

void Control::fail(std::string_view what) const { throw_clingo(what, logger_->since); }

void Control::add(std::string_view part, std::string_view program) {
  logger_->since.clear();
  const std::string part_name(part);
  const std::string text(program);
  if (!clingo_control_add(control_, part_name.c_str(), nullptr, 0, text.c_str())) {
    fail("parsing program part '" + part_name + "'");
  }
}

void Control::load(const std::string& path) {
  logger_->since.clear();
  if (!clingo_control_load(control_, path.c_str())) fail("loading " + path);
}

void Control::ground(const std::vector<std::string>& parts) {
  logger_->since.clear();
  std::vector<clingo_part_t> raw_parts;
  raw_parts.reserve(parts.size());
  for (const std::string& p : parts) raw_parts.push_back({p.c_str(), nullptr, 0});
  const Watch watch(budget_);
  if (!clingo_control_ground(control_, raw_parts.data(), raw_parts.size(), nullptr, nullptr)) {
    fail("grounding");
  }
}

int32_t Control::literal(Symbol atom) const {
  const clingo_symbolic_atoms_t* atoms = nullptr;
  if (!clingo_control_symbolic_atoms(control_, &atoms)) fail("reading symbolic atoms");
  clingo_symbolic_atom_iterator_t it = 0;
  bool valid = false;
  if (!clingo_symbolic_atoms_find(atoms, atom.raw(), &it) ||
      !clingo_symbolic_atoms_is_valid(atoms, it, &valid)) {
    fail("looking up atom " + atom.to_string());
  }
  if (!valid) return 0;
  clingo_literal_t literal = 0;
  if (!clingo_symbolic_atoms_literal(atoms, it, &literal)) fail("reading a literal");
  return literal;
}

void Control::assign_external(int32_t literal, Truth value) {
  if (!clingo_control_assign_external(control_, literal, static_cast<int>(value))) {
    fail("assigning an external");
  }
}

SolveResult Control::solve() {
  logger_->since.clear();
  const Watch watch(budget_, [control = control_] { clingo_control_interrupt(control); });
  clingo_solve_handle_t* handle = nullptr;
  if (!clingo_control_solve(control_, clingo_solve_mode_yield, nullptr, 0, nullptr, nullptr,
                            &handle)) {
    fail("solving");
  }
  SolveResult result;
  bool ok = true;
  for (;;) {
    const clingo_model_t* model = nullptr;
    if (!(ok = clingo_solve_handle_model(handle, &model)) || model == nullptr) break;
    size_t size = 0;
    if (!(ok = shown_symbols(model, shown_, size))) break;
    AnswerSet answer;
    answer.atoms.reserve(size);
    for (size_t i = 0; i < size; ++i) answer.atoms.emplace_back(shown_[i]);
    std::sort(answer.atoms.begin(), answer.atoms.end(),
              [](Symbol a, Symbol b) { return a.raw() < b.raw(); });
    result.models.push_back(std::move(answer));
    if (!(ok = clingo_solve_handle_resume(handle))) break;
  }
  clingo_solve_result_bitset_t bits = 0;
  if (ok) ok = clingo_solve_handle_get(handle, &bits);
  const bool closed = clingo_solve_handle_close(handle);
  if (const int by = watch.interrupted_by(); by > 0) {
    throw Interrupted(by, "clingo's solve was interrupted");
  } else if (by == Watch::kOverTime) {
    char limit[32];
    std::snprintf(limit, sizeof limit, "%.3g s", budget_.seconds);
    throw Error("solving took more than " + std::string(limit) + budget_.suspects +
                " (the KB's \"grounding_seconds\" bounds each solve too)");
  }
  if (!ok || !closed) fail("solving");
  result.satisfiable = (bits & clingo_solve_result_satisfiable) != 0;
  return result;
}

const std::string& Control::log() const { return logger_->all; }

std::string clingo_version() {
  int major = 0, minor = 0, revision = 0;
  ::clingo_version(&major, &minor, &revision);
  return std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(revision);
}

std::vector<std::string> files_clingo_reads(const std::string& path) {
  require_clingo_5_4();
  std::string quoted;
  for (const char c : path) {
    if (c == '"' || c == '\\') quoted += '\\';
    quoted += c;
  }
  const std::string program = "#include \"" + quoted + "\".";
  std::vector<std::string> files;
  auto on_statement = [](const clingo_ast_statement_t* statement, void* data) {
    auto& seen = *static_cast<std::vector<std::string>*>(data);
    const std::string file = statement->location.begin_file;
    if (file != "<string>" && std::find(seen.begin(), seen.end(), file) == seen.end())
      seen.push_back(file);
    return true;
  };
  auto quiet = [](clingo_warning_t, const char*, void*) {};
  clingo_parse_program(program.c_str(), on_statement, &files, quiet, nullptr, 20);
  return files;
}

}  // namespace aspomdp::asp
