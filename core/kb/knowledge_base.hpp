// The knowledge base role: given what the robot has observed, what holds?
//
// Two implementations that must give identical answer sets:
//   FreshKnowledgeBase     -- a new clingo control per query (the reference path: slow, obvious)
//   MultiShotKnowledgeBase -- ground once per domain, then answer each query by assigning
//                             externals (the hot path of every trial)
// The ASP axioms live in core/kb/rules.lp; the domain's facts are generated from a KbSpec.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/kb/asp.hpp"
#include "core/kb/kb_spec.hpp"

namespace aspomdp {

// "holds(in(object, room), step)" observed (or told); indices into the KbSpec.
struct Observation {
  int object = 0;
  int room = 0;
  int step = 1;
  friend bool operator==(const Observation&, const Observation&) = default;
};

struct KbQuery {
  std::vector<Observation> observations;
  bool use_defaults = true;
  friend bool operator==(const KbQuery&, const KbQuery&) = default;
};

// The query a KB file states by itself: every object with a known room, observed at step 1.
KbQuery initial_query(const KbSpec& kb, bool use_defaults = true);

// The paper assumes a KB has exactly one answer set; anything else is reported as this error.
class KbError : public std::runtime_error {
 public:
  enum class Kind { unsatisfiable, several_answer_sets, program };
  KbError(Kind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  Kind kind() const { return kind_; }

 private:
  Kind kind_;
};

class KnowledgeBase {
 public:
  virtual ~KnowledgeBase() = default;
  // The unique answer set for `query`; throws KbError when there is none or several.
  virtual asp::AnswerSet answer(const KbQuery& query) = 0;
  virtual const KbSpec& spec() const = 0;
};

// The domain's facts as ASP text (rooms, class tree, objects, defaults, steps).
std::string domain_facts(const KbSpec& kb);
// The query's observations as ASP facts (reference path).
std::string query_facts(const KbSpec& kb, const KbQuery& query);
// The whole single-shot program for a query: axioms + domain + query (what `clingo` would read).
std::string full_program_text(const KbSpec& kb, const KbQuery& query);
const std::string& kb_rules_text();

class FreshKnowledgeBase final : public KnowledgeBase {
 public:
  explicit FreshKnowledgeBase(KbSpec kb);
  asp::AnswerSet answer(const KbQuery& query) override;
  const KbSpec& spec() const override { return kb_; }

 private:
  asp::SolveResult solve(const KbQuery& query);
  KbSpec kb_;
  std::string domain_;
};

// Answers kept for the knowledge bases of one thread: a question asked again -- the same
// program (the domain's facts and the user's programs) and the same query -- is answered from
// memory, whichever knowledge base solved it first (the sweep points of a run each have their
// own, and ask the same questions of trial i). An answer set is unique (otherwise KbError,
// which is never kept), so it cannot depend on who solved it: outputs are the same with the
// cache as without. The oldest answers go first past `capacity`. Not thread-safe.
class AnswerCache {
 public:
  explicit AnswerCache(size_t capacity = 8192) : capacity_(capacity) {}
  // The program's number: knowledge bases of one program share their answers.
  int program(const std::string& text);
  const asp::AnswerSet* find(int program, const KbQuery& query);
  void store(int program, const KbQuery& query, const asp::AnswerSet& answer);
  uint64_t lookups() const { return lookups_; }
  uint64_t hits() const { return hits_; }

 private:
  struct Key {
    int program;
    KbQuery query;
    friend bool operator==(const Key&, const Key&) = default;
  };
  struct KeyHash {
    size_t operator()(const Key& key) const;
  };
  size_t capacity_;
  std::vector<std::string> programs_;
  std::unordered_map<Key, asp::AnswerSet, KeyHash> answers_;
  std::deque<Key> order_;  // oldest first
  uint64_t lookups_ = 0, hits_ = 0;
};

class MultiShotKnowledgeBase final : public KnowledgeBase {
 public:
  explicit MultiShotKnowledgeBase(KbSpec kb);
  asp::AnswerSet answer(const KbQuery& query) override;
  const KbSpec& spec() const override { return kb_; }
  // From now on, answers come from `cache` when it has them, and go into it (null: none).
  void share_answers(AnswerCache* cache);
  double solve_seconds() const { return solve_seconds_; }  // spent in clingo so far

 private:
  asp::SolveResult solve(const KbQuery& query);
  int32_t& observation_literal(const Observation& o);

  KbSpec kb_;
  asp::Control control_;
  int32_t use_defaults_literal_ = 0;
  std::vector<int32_t> observation_literals_;  // [object][room][step-1]
  std::vector<char> assigned_true_;            // current truth of each observation external
  bool defaults_true_ = false;
  // The last few queries answered and their answers: the strategies of one trial all ask the
  // same questions (the room prior with defaults, the evidence without), and the answer set is
  // unique, so a repeat needs no solve.
  struct Remembered {
    KbQuery query;
    asp::AnswerSet answer;
  };
  std::array<std::optional<Remembered>, 4> recent_;
  size_t next_slot_ = 0;
  AnswerCache* cache_ = nullptr;
  int program_ = -1;  // in cache_
  double solve_seconds_ = 0;
};

}  // namespace aspomdp
