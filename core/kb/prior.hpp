// From an answer set to the multinomial prior over rooms (paper §III-C1, Eq. 2-5).
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "core/kb/asp.hpp"
#include "core/kb/kb_spec.hpp"

namespace aspomdp {

// counts[room][class]: objects of each (primary) class that the answer set places in each room.
class RoomClassCounts {
 public:
  RoomClassCounts(size_t rooms, size_t classes) : classes_(classes), counts_(rooms * classes, 0) {}
  int& at(size_t room, size_t cls) { return counts_[room * classes_ + cls]; }
  int at(size_t room, size_t cls) const { return counts_[room * classes_ + cls]; }
  size_t rooms() const { return classes_ == 0 ? 0 : counts_.size() / classes_; }
  size_t classes() const { return classes_; }

 private:
  size_t classes_;
  std::vector<int> counts_;
};

// Counts, for many answer sets of one KB, the positive literals holds(in(O,R),step) by O's
// class. The literals' symbols are built once: clingo interns symbols, so recognising an atom
// is one hash lookup instead of a walk through its structure.
class RoomCounter {
 public:
  explicit RoomCounter(const KbSpec& kb, int step = 0);
  RoomClassCounts count(const asp::AnswerSet& answer, int exclude_object = -1) const;

 private:
  struct Placement {
    int object, room, cls;
  };
  size_t rooms_, classes_;
  std::unordered_map<uint64_t, Placement> placements_;  // raw symbol of holds(in(O,R),step)
};

// Counts the positive literals holds(in(O,R),step) of the answer set by O's class: the
// "cardinality of the set of relevant answer set statements" of Eq. (4). `step` 0 means the
// KB's last step. `exclude_object` (an object index, or -1) is left out: a trial's target must
// not count as evidence for itself.
RoomClassCounts count_objects_by_room(const KbSpec& kb, const asp::AnswerSet& answer, int step = 0,
                                      int exclude_object = -1);

struct RoomPrior {
  std::vector<double> alpha;        // Eq. (4): support per room
  std::vector<double> prior;        // Eq. (5): alpha / sum(alpha); uniform when all alpha are 0
  std::vector<double> prior_mixed;  // (1 - epsilon) * prior + epsilon * uniform
};

// Eq. (3): support that `count` known instances of primary class `cls` give a target of class
// `target`: (ln a + xi) / prod_{h=1..H} W_h, where the product runs over the path from `cls`
// (h = 1, W_1 = 1) up to the lowest common ancestor with `target` (h = H), W_h being the number
// of children of the class at height h.
double class_support(const ClassTree& classes, int cls, int target, int count, double xi = 1.0);

// Eq. (4)-(5) and the epsilon mixture. epsilon keeps every room possible: with alpha_k = 0 the
// robot could otherwise never find a target in room k (our assumption, not the paper's;
// default 0.05).
// `excluded` (optional, one flag per room): rooms where the answer set says the target cannot
// be. They get no support before the epsilon mixture (docs/kb-and-domain.md, "Negative
// knowledge"); the paper's Eq. 2-5 have no such step, so it is off unless asked for.
RoomPrior room_prior(const ClassTree& classes, const RoomClassCounts& counts, int target,
                     double epsilon = 0.05, double xi = 1.0,
                     const std::vector<bool>& excluded = {});

}  // namespace aspomdp
