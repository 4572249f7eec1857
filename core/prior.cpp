#include "core/prior.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace aspomdp {

RoomClassCounts count_objects_by_room(const KbSpec& kb, const asp::AnswerSet& answer, int step,
                                      int exclude_object) {
  if (step == 0) step = kb.steps;
  std::unordered_map<std::string_view, int> object_index, room_index;
  for (size_t i = 0; i < kb.objects.size(); ++i) object_index.emplace(kb.objects[i].name, static_cast<int>(i));
  for (size_t r = 0; r < kb.rooms.size(); ++r) room_index.emplace(kb.rooms[r], static_cast<int>(r));

  RoomClassCounts counts(kb.rooms.size(), kb.classes.size());
  for (asp::Symbol atom : answer.atoms) {
    if (atom.is_negative() || !atom.is_function("holds", 2)) continue;
    const asp::Symbol fluent = atom.argument(0);
    if (!fluent.is_function("in", 2) || atom.argument(1).as_number() != step) continue;
    const auto object = object_index.find(fluent.argument(0).name());
    const auto room = room_index.find(fluent.argument(1).name());
    if (object == object_index.end() || room == room_index.end()) continue;
    if (object->second == exclude_object) continue;
    ++counts.at(static_cast<size_t>(room->second),
                static_cast<size_t>(kb.objects[static_cast<size_t>(object->second)].cls));
  }
  return counts;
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

RoomPrior room_prior(const ClassTree& classes, const RoomClassCounts& counts, int target,
                     double epsilon, double xi) {
  if (!(epsilon >= 0.0 && epsilon <= 1.0)) {
    throw std::invalid_argument("prior epsilon must lie in [0, 1], got " + std::to_string(epsilon));
  }
  const size_t rooms = counts.rooms();
  RoomPrior out;
  out.alpha.assign(rooms, 0.0);
  for (size_t k = 0; k < rooms; ++k) {
    for (size_t c = 0; c < counts.classes(); ++c) {
      out.alpha[k] += class_support(classes, static_cast<int>(c), target, counts.at(k, c), xi);  // Eq. (4)
    }
  }
  double total = 0.0;
  for (double a : out.alpha) total += a;
  const double uniform = rooms == 0 ? 0.0 : 1.0 / static_cast<double>(rooms);
  out.prior.resize(rooms);
  out.prior_mixed.resize(rooms);
  for (size_t k = 0; k < rooms; ++k) {
    // Eq. (5); with no support anywhere the KB says nothing, which is the uniform prior.
    out.prior[k] = total > 0.0 ? out.alpha[k] / total : uniform;
    out.prior_mixed[k] = (1.0 - epsilon) * out.prior[k] + epsilon * uniform;
  }
  return out;
}

}  // namespace aspomdp
