#include "core/kb/answer_cache.hpp"

#include <utility>

namespace aspomdp {

int AnswerCache::program(const std::string& text) {
  for (size_t i = 0; i < programs_.size(); ++i) {
    if (programs_[i] == text) return static_cast<int>(i);
  }
  programs_.push_back(text);
  return static_cast<int>(programs_.size() - 1);
}

size_t AnswerCache::KeyHash::operator()(const Key& key) const {
  uint64_t h = 1469598103934665603ull ^ static_cast<uint64_t>(key.program) ^
               (key.query.use_defaults ? 0x9e3779b97f4a7c15ull : 0);
  for (const Observation& o : key.query.observations) {
    for (const int v : {o.object, o.room, o.step})
      h = (h ^ static_cast<uint64_t>(v)) * 1099511628211ull;
  }
  return static_cast<size_t>(h);
}

const asp::AnswerSet* AnswerCache::find(int program, const KbQuery& query) {
  ++lookups_;
  const auto it = answers_.find(Key{program, query});
  if (it == answers_.end()) return nullptr;
  ++hits_;
  return &it->second;
}

void AnswerCache::store(int program, const KbQuery& query, const asp::AnswerSet& answer) {
  if (capacity_ == 0) return;
  if (answers_.size() >= capacity_) {
    answers_.erase(order_.front());
    order_.pop_front();
  }
  Key key{program, query};
  if (answers_.emplace(key, answer).second) order_.push_back(std::move(key));
}

}  // namespace aspomdp
