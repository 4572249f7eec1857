#include "sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "core/base/random.hpp"
#include "core/scene/metareasoning.hpp"
#include "sim/kb_facts.hpp"

namespace aspomdp {

namespace {

// `home` with probability p, else another of `rooms` uniformly; any of `rooms` uniformly when
// there is no home or the KB's facts rule it out here.
int usually_in(const std::vector<int>& rooms, int home, double p, Rng& rng) {
  const auto at = std::find(rooms.begin(), rooms.end(), home);
  if (at == rooms.end()) return rooms[rng.below(rooms.size())];
  if (rng.bernoulli(p) || rooms.size() == 1) return home;
  size_t other = rng.below(rooms.size() - 1);
  if (other >= static_cast<size_t>(at - rooms.begin())) ++other;
  return rooms[other];
}

// The room of every object (Postulate 1's clusters, or independent), within the rooms the KB's
// facts leave it (sim/kb_facts.hpp). Only the rooms of objects on nothing are used.
std::vector<int> draw_rooms(const DomainConfig& domain, Rng& place) {
  const WorldTruth& truth = domain.world;
  const KbFacts& facts = truth.kb_facts;
  const size_t objects = domain.kb.objects.size();
  std::vector<int> room(objects, -1);
  if (truth.placement == Placement::independent) {
    for (size_t o = 0; o < objects; ++o)
      room[o] = usually_in(facts.rooms[o], truth.default_room[o], truth.p_default, place);
    return room;
  }
  // Each primary class with objects draws its room once, in class order; its instances follow.
  std::vector<int> class_room(domain.kb.classes.size(), -2);
  for (size_t o = 0; o < objects; ++o) {
    const auto cls = static_cast<size_t>(domain.primary_class_of(static_cast<int>(o)));
    // Objects of one primary class share their default room (defaults follow the class tree).
    if (class_room[cls] == -2) {
      class_room[cls] =
          usually_in(facts.class_rooms[cls], truth.default_room[o], truth.p_default, place);
    }
  }
  for (size_t o = 0; o < objects; ++o) {
    const int cluster =
        class_room[static_cast<size_t>(domain.primary_class_of(static_cast<int>(o)))];
    room[o] = usually_in(facts.rooms[o], cluster, truth.p_cluster, place);
  }
  return room;
}

// Draw `attempt` of the placement; attempt 0 is the stream's first (worlds whose KB has no
// rules of its own are always drawn once).
void place_objects(const DomainConfig& domain, uint64_t seed, uint64_t trial, int attempt,
                   World& world) {
  const GridMap& map = domain.map;
  const size_t objects = domain.kb.objects.size();
  Rng place = attempt == 0 ? Rng(seed, trial, Stream::world)
                           : Rng(seed, trial, Stream::world, {static_cast<uint64_t>(attempt)});
  const std::vector<int> room = draw_rooms(domain, place);
  world.object_cell.assign(objects, -1);
  world.object_offset.assign(objects, {0.5, 0.5});
  for (size_t o = 0; o < objects; ++o) {
    if (domain.kb.objects[o].on) continue;
    const auto& cells = map.cells_of_room(room[o]);
    world.object_cell[o] = cells[place.below(cells.size())];
  }
  for (size_t o = 0; o < objects; ++o) {
    world.object_cell[o] =
        world.object_cell[static_cast<size_t>(support_of(domain.kb, static_cast<int>(o)))];
    world.object_offset[o] = {place.uniform(), place.uniform()};
  }
}

void choose_target(const DomainConfig& domain, uint64_t seed, uint64_t trial,
                   const WorldOptions& options, World& world) {
  Rng pick(seed, trial, Stream::target);
  std::vector<int> candidates;
  for (int o = 0; o < static_cast<int>(domain.kb.objects.size()); ++o) {
    // A class stands for its subclasses too: target "book" draws among textbooks and cookbooks.
    bool wanted = options.target_classes.empty();
    for (int c : options.target_classes)
      wanted |= domain.kb.classes.is_ancestor_or_self(c, domain.primary_class_of(o));
    // An object whose room the KB gives is not searched for: the robot knows where it is.
    if (wanted && !domain.world.kb_facts.given[static_cast<size_t>(o)]) candidates.push_back(o);
  }
  if (candidates.empty()) {
    throw InputError(domain.source +
                     ": no object of the requested target classes whose room the KB leaves open");
  }
  world.searched_object = candidates[pick.below(candidates.size())];
  world.target_class = domain.primary_class_of(world.searched_object);
}

// Whether the target's class exists here: a fixed rate, or the history model (§III-D), whose
// presence follows the history's rate unless presence_rate fixes it.
bool class_exists(const DomainConfig& domain, uint64_t seed, uint64_t trial,
                  const WorldOptions& options, World& world) {
  if (options.history_domains < 0) {
    Rng presence(seed, trial, Stream::target, {1});
    return !presence.bernoulli(options.p_target_absent);
  }
  Rng existence(seed, trial, Stream::existence);
  ExistenceHistory& h = world.history;
  h.rate = sample_beta(domain.world.existence_hyper_prior, existence);
  h.searches = options.history_domains;
  for (int d = 0; d < h.searches; ++d) h.found += existence.bernoulli(h.rate);
  // The same draw of the stream, after the history, whichever rate it is compared with: a
  // presence_rate changes no other draw, and leaves the record the robot reasons from as it is.
  return existence.bernoulli(options.presence_rate >= 0 ? options.presence_rate : h.rate);
}

// Takes the target's class out of the world, and whatever stands on its instances.
void remove_class(const DomainConfig& domain, int target_class, World& world) {
  for (size_t o = 0; o < domain.kb.objects.size(); ++o) {
    if (leaves_with(domain.kb, target_class, static_cast<int>(o))) world.object_cell[o] = -1;
  }
}

void choose_start(const DomainConfig& domain, uint64_t seed, uint64_t trial,
                  const WorldOptions& options, World& world) {
  const GridMap& map = domain.map;
  if (options.start_cell >= 0) {
    if (options.start_cell >= map.cells())
      throw InputError(domain.source + ": start cell " + std::to_string(options.start_cell) +
                       " is outside the map");
    world.start_cell = options.start_cell;
    return;
  }
  Rng start(seed, trial, Stream::start);
  world.start_cell = static_cast<int>(start.below(static_cast<uint64_t>(map.cells())));
}

// Known objects: those whose room the KB gives, then of a random order of all the others, those
// in this world, the first round(k * their number). The order does not depend on k, so levels
// are nested.
void choose_known(const DomainConfig& domain, uint64_t seed, uint64_t trial, double knowledge,
                  World& world) {
  std::vector<int> others;
  for (int o = 0; o < static_cast<int>(domain.kb.objects.size()); ++o) {
    if (o != world.searched_object) others.push_back(o);
  }
  Rng order(seed, trial, Stream::knowledge);
  for (size_t i = others.size(); i > 1; --i) std::swap(others[i - 1], others[order.below(i)]);
  std::erase_if(others, [&](int o) { return !world.in_world(o); });
  const std::vector<bool>& given = domain.world.kb_facts.given;
  world.known_objects.clear();
  for (int o : others) {
    if (given[static_cast<size_t>(o)]) world.known_objects.push_back(o);
  }
  std::erase_if(others, [&](int o) { return given[static_cast<size_t>(o)]; });
  const size_t known =
      static_cast<size_t>(std::lround(knowledge * static_cast<double>(others.size())));
  world.known_objects.insert(world.known_objects.end(), others.begin(),
                             others.begin() + static_cast<long>(known));
}

}  // namespace

World generate_world(const DomainConfig& domain, uint64_t seed, uint64_t trial,
                     const WorldOptions& options) {
  if (domain.kb.objects.empty()) throw InputError(domain.source + ": the domain has no objects");
  // A caller's contract, not a user's input (the parameter table checks those, with their own
  // messages): outside [0, 1] the known objects would be counted past the end of the list.
  if (!(options.knowledge >= 0 && options.knowledge <= 1) ||
      !(options.p_target_absent >= 0 && options.p_target_absent <= 1)) {
    throw std::invalid_argument("generate_world: knowledge and p_target_absent lie in [0, 1]");
  }
  World world;
  choose_target(domain, seed, trial, options, world);
  const bool exists = class_exists(domain, seed, trial, options, world) ||
                      domain.world.kb_facts.never_absent[static_cast<size_t>(world.target_class)];
  for (int attempt = 0;; ++attempt) {
    place_objects(domain, seed, trial, attempt, world);
    if (exists) {
      world.target = world.searched_object;
    } else {
      remove_class(domain, world.target_class, world);
    }
    if (!options.obeys_kb) break;
    const std::string conflict = options.obeys_kb(world);
    if (conflict.empty()) break;
    if (attempt + 1 == max_world_draws) {
      throw InputError(domain.source + ": trial " + std::to_string(trial) + " (seed " +
                       std::to_string(seed) + "): no placement obeys the KB's rules in " +
                       std::to_string(max_world_draws) +
                       " draws; the last one broke them: " + conflict);
    }
  }
  choose_start(domain, seed, trial, options, world);
  choose_known(domain, seed, trial, options.knowledge, world);
  return world;
}

}  // namespace aspomdp
