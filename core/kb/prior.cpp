#include "core/kb/prior.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "core/base/input_error.hpp"
#include "core/base/text.hpp"

namespace aspomdp {

RoomCounter::RoomCounter(const KbSpec& kb, int step)
    : rooms_(kb.rooms.size()), classes_(kb.classes.size()) {
  if (step == 0) step = kb.steps;
  const asp::Symbol step_symbol = asp::Symbol::number(step);
  for (size_t o = 0; o < kb.objects.size(); ++o) {
    const asp::Symbol object = asp::Symbol::id(kb.objects[o].name);
    for (size_t r = 0; r < kb.rooms.size(); ++r) {
      const asp::Symbol in = asp::Symbol::function("in", {object, asp::Symbol::id(kb.rooms[r])});
      const asp::Symbol holds = asp::Symbol::function("holds", {in, step_symbol});
      placements_.emplace(holds.raw(),
                          Placement{static_cast<int>(o), static_cast<int>(r), kb.objects[o].cls});
    }
  }
}

RoomClassCounts RoomCounter::count(const asp::AnswerSet& answer, int exclude_object) const {
  RoomClassCounts counts(rooms_, classes_);
  for (asp::Symbol atom : answer.atoms) {
    const auto it = placements_.find(atom.raw());
    if (it == placements_.end() || it->second.object == exclude_object) continue;
    ++counts.at(static_cast<size_t>(it->second.room), static_cast<size_t>(it->second.cls));
  }
  return counts;
}

RoomClassCounts count_objects_by_room(const KbSpec& kb, const asp::AnswerSet& answer, int step,
                                      int exclude_object) {
  return RoomCounter(kb, step).count(answer, exclude_object);
}

double class_support(const ClassTree& classes, int cls, int target, int count, double xi) {
  if (count <= 0) return 0.0;  // Eq. (2): no instances, no support
  const int ancestor = classes.lowest_common_ancestor(cls, target);
  double dilution = 1.0;  // W_1 = 1: the first postulate already accounts for the instances
  for (int node = cls; node != ancestor;) {
    node = classes.parent(node);
    dilution *= classes.children_count(node);
  }
  return (std::log(static_cast<double>(count)) + xi) / dilution;  // Eq. (3)
}

namespace {

void check_prior_arguments(const ClassTree& classes, const RoomClassCounts& counts, int target,
                           double epsilon, double xi, const std::vector<bool>& excluded) {
  // A library caller's mistakes are refused as the CLI refuses them: a target looked up with
  // ClassTree::find that the KB does not have is kNone, and would walk off the tree.
  classes.check_class(target, "room_prior: target");
  if (counts.classes() != classes.size()) {
    throw InputError("room_prior: counts of " + std::to_string(counts.classes()) +
                     " classes for a class tree of " + std::to_string(classes.size()));
  }
  if (!(epsilon >= 0.0 && epsilon <= 1.0))
    throw InputError("room_prior: epsilon " + number_in_message(epsilon) + " must lie in [0, 1]");
  if (!std::isfinite(xi)) throw InputError("room_prior: xi must be a finite number");
  if (!excluded.empty() && excluded.size() != counts.rooms()) {
    throw InputError("room_prior: " + std::to_string(excluded.size()) + " exclusion flags for " +
                     std::to_string(counts.rooms()) + " rooms");
  }
}

}  // namespace

RoomPrior room_prior(const ClassTree& classes, const RoomClassCounts& counts, int target,
                     double epsilon, double xi, const std::vector<bool>& excluded) {
  check_prior_arguments(classes, counts, target, epsilon, xi, excluded);
  const size_t rooms = counts.rooms();
  RoomPrior out;
  out.alpha.assign(rooms, 0.0);
  for (size_t k = 0; k < rooms; ++k) {
    for (size_t c = 0; c < counts.classes(); ++c) {
      out.alpha[k] +=
          class_support(classes, static_cast<int>(c), target, counts.at(k, c), xi);  // Eq. (4)
    }
  }
  auto is_excluded = [&](size_t k) { return k < excluded.size() && excluded[k]; };
  size_t open_rooms = 0;
  for (size_t k = 0; k < rooms; ++k) {
    if (is_excluded(k)) out.alpha[k] = 0.0;
    open_rooms += !is_excluded(k);
  }
  double total = 0.0;
  for (double a : out.alpha) total += a;
  const double uniform = rooms == 0 ? 0.0 : 1.0 / static_cast<double>(rooms);
  out.prior.resize(rooms);
  out.prior_mixed.resize(rooms);
  for (size_t k = 0; k < rooms; ++k) {
    // Eq. (5); with no support anywhere the KB says nothing, which is the uniform prior (over
    // the rooms not excluded; over all if every room is).
    const double nothing_known = open_rooms == 0  ? uniform
                                 : is_excluded(k) ? 0.0
                                                  : 1.0 / static_cast<double>(open_rooms);
    out.prior[k] = total > 0.0 ? out.alpha[k] / total : nothing_known;
    out.prior_mixed[k] = (1.0 - epsilon) * out.prior[k] + epsilon * uniform;
  }
  return out;
}

}  // namespace aspomdp
