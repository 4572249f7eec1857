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
#include <memory>
#include <optional>
#include <string>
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

// Answers shared by the knowledge bases of a thread (core/kb/answer_cache.hpp).
class AnswerCache;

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
