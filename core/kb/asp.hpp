// The one boundary between aspomdp and clingo.
//
// Control owns a clingo control object (move-only, freed on destruction). Answer sets are
// copied out of the solver as sorted vectors of Symbol values, so nothing handed out points
// into solver state that a later solve call would invalidate. Errors carry clingo's own
// `file:line:col: error: ...` text, which the library reports through its logger rather
// than through clingo_error_message().
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "core/kb/clingo_watch.hpp"

struct clingo_control;  // defined by libclingo

namespace aspomdp::asp {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A ground clingo term. clingo interns symbols process-wide and never frees them, so the
// 64-bit handle is a value: copy it freely, compare it, keep it after the control is gone.
// (Interning also means: don't mint unbounded fresh constant names in a long run.)
class Symbol {
 public:
  enum class Type { infimum, number, string, function, supremum };

  Symbol() = default;
  explicit Symbol(uint64_t raw) : raw_(raw) {}

  static Symbol number(int value);
  static Symbol id(std::string_view name, bool positive = true);
  static Symbol function(std::string_view name, const std::vector<Symbol>& arguments,
                         bool positive = true);

  Type type() const;
  int as_number() const;
  std::string_view name() const;  // function (and constant) symbols only
  std::vector<Symbol> arguments() const;
  Symbol argument(size_t index) const;
  size_t arity() const;
  bool is_negative() const;  // classical negation: -holds(...)
  bool is_function(std::string_view name, size_t arity) const;
  std::string to_string() const;
  uint64_t raw() const { return raw_; }

  friend bool operator==(Symbol a, Symbol b);
  friend bool operator<(Symbol a, Symbol b);  // clingo's structural total order

 private:
  uint64_t raw_ = 0;
};

// One answer set: the shown atoms. `atoms` is in canonical order within the process (by the
// interned handle: two answer sets with the same atoms compare equal, and sorting costs no
// calls into clingo); to_strings() is sorted by text, the same in every run.
struct AnswerSet {
  std::vector<Symbol> atoms;

  bool contains(std::string_view atom_text) const;
  std::vector<std::string> to_strings() const;  // sorted by text
  size_t size() const { return atoms.size(); }
  friend bool operator==(const AnswerSet&, const AnswerSet&) = default;
};

struct SolveResult {
  bool satisfiable = false;
  std::vector<AnswerSet> models;  // at most the --models limit given to the control
};

enum class Truth { free_value = 0, true_value = 1, false_value = 2 };

class Control {
 public:
  // `options` are clingo command-line options, e.g. {"--models=2"}.
  explicit Control(const std::vector<std::string>& options = {});
  ~Control();
  Control(Control&& other) noexcept;
  Control& operator=(Control&& other) noexcept;
  Control(const Control&) = delete;
  Control& operator=(const Control&) = delete;

  // Adds program text to the parameterless part `part`.
  void add(std::string_view part, std::string_view program);
  // Parses a file into the base part; syntax errors name the file, line and column.
  void load(const std::string& path);
  // Watched by core/kb/clingo_watch.hpp: over the budget, or on a stop signal, the process
  // ends (clingo cannot interrupt a grounding).
  void ground(const std::vector<std::string>& parts = {"base"});
  // The budget of every later ground() and solve() (none by default: only a stop signal).
  void set_budget(Budget budget) { budget_ = std::move(budget); }

  // Literal of a ground atom, or 0 when grounding did not produce it.
  int32_t literal(Symbol atom) const;
  void assign_external(int32_t literal, Truth value);

  // Interrupted by a stop signal (throws Interrupted) or over the budget's time (throws Error).
  SolveResult solve();

  // Messages clingo logged (warnings and errors) since construction.
  const std::string& log() const;

 private:
  struct Logger;
  [[noreturn]] void fail(std::string_view what) const;

  ::clingo_control* control_ = nullptr;
  std::unique_ptr<Logger> logger_;  // on the heap: clingo keeps its address across moves
  Budget budget_;
  std::vector<uint64_t> shown_;  // a model's shown symbols, reused from solve to solve
};

std::string clingo_version();

// The files clingo's own parser reads for the program file `path` (itself and what it
// includes, however deep), each once, in the order it reads them: those it parses at least
// one statement from. It follows every #include as it goes, so it is only for files already
// known to be safe: the tests and the fuzzer use it to check core/kb/program_file.hpp's
// lexer against clingo's. Syntax errors do not stop it; the files read before them count.
std::vector<std::string> files_clingo_reads(const std::string& path);

}  // namespace aspomdp::asp
