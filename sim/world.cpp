#include "sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "core/random.hpp"

namespace aspomdp {

World generate_world(const DomainConfig& domain, uint64_t seed, uint64_t trial,
                     const WorldOptions& options) {
  const GridMap& map = domain.map;
  const int objects = static_cast<int>(domain.kb.objects.size());
  const int rooms = map.rooms();
  if (objects == 0) throw InputError(domain.source + ": the domain has no objects");
  World world;

  // Placement (§IV-A): the default room with probability p_default, else one of the other
  // rooms uniformly; a uniform cell inside the room.
  Rng place(seed, trial, Stream::world);
  world.object_cell.resize(static_cast<size_t>(objects));
  for (int o = 0; o < objects; ++o) {
    const int home = domain.world.default_room[static_cast<size_t>(o)];
    int room = 0;
    if (home < 0 || rooms == 1) {
      room = static_cast<int>(place.below(static_cast<uint64_t>(rooms)));
    } else if (place.bernoulli(domain.world.p_default)) {
      room = home;
    } else {
      room = static_cast<int>(place.below(static_cast<uint64_t>(rooms - 1)));
      if (room >= home) ++room;
    }
    const auto& cells = map.cells_of_room(room);
    world.object_cell[static_cast<size_t>(o)] = cells[place.below(cells.size())];
  }

  Rng pick(seed, trial, Stream::target);
  std::vector<int> candidates;
  for (int o = 0; o < objects; ++o) {
    // A class stands for its subclasses too: target "book" draws among textbooks and cookbooks.
    bool wanted = options.target_classes.empty();
    for (int c : options.target_classes) wanted |= domain.kb.classes.is_ancestor_or_self(c, domain.primary_class_of(o));
    if (wanted) candidates.push_back(o);
  }
  if (candidates.empty()) throw InputError(domain.source + ": no object of the requested target classes");
  const int target = candidates[pick.below(candidates.size())];
  world.target_class = domain.primary_class_of(target);
  const bool absent = pick.bernoulli(options.p_target_absent);
  world.target = absent ? -1 : target;
  world.removed_object = absent ? target : -1;

  if (options.start_cell >= 0) {
    if (options.start_cell >= map.cells()) throw InputError(domain.source + ": start cell " + std::to_string(options.start_cell) + " is outside the map");
    world.start_cell = options.start_cell;
  } else {
    Rng start(seed, trial, Stream::start);
    world.start_cell = static_cast<int>(start.below(static_cast<uint64_t>(map.cells())));
  }

  // Known objects: a random order of the others, of which the first round(k * (n - 1)).
  if (!(options.knowledge >= 0 && options.knowledge <= 1)) {
    throw InputError("knowledge must lie in [0, 1]");
  }
  std::vector<int> others;
  for (int o = 0; o < objects; ++o) {
    if (o != target) others.push_back(o);
  }
  Rng order(seed, trial, Stream::knowledge);
  for (size_t i = others.size(); i > 1; --i) std::swap(others[i - 1], others[order.below(i)]);
  const size_t known = static_cast<size_t>(std::lround(options.knowledge * static_cast<double>(others.size())));
  world.known_objects.assign(others.begin(), others.begin() + static_cast<long>(known));
  return world;
}

}  // namespace aspomdp
