// Answer sets remembered across the knowledge bases of one thread, so that a question one of
// them solved is not solved again by another (MultiShotKnowledgeBase::share_answers).
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/kb/asp.hpp"
#include "core/kb/knowledge_base.hpp"

namespace aspomdp {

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

}  // namespace aspomdp
