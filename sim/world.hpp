// One trial's ground truth: where every object is, which is the target (and whether its class
// exists here), where the robot starts, which objects' rooms the robot is told, and the
// robot's history of comparable domains. Drawn from streams derived from (seed, trial), so
// every strategy run on trial i meets the same world (paired trials).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "sim/domain.hpp"

namespace aspomdp {

// The robot's record of earlier searches for the target's class in `searches` comparable
// domains, `found` of which held it (§III-D: the historical part of alpha', beta').
struct ExistenceHistory {
  int searches = 0;
  int found = 0;
  double rate = 0;  // the class's long-run existence rate these were drawn from (truth)
};

struct World {
  std::vector<int> object_cell;  // truth, per KB object; -1: not in this world
  // Where inside its cell each object stands, in [0, 1)^2 from the cell's lower-left corner:
  // what decides whether a scene's camera sees it (a geometric field of view).
  std::vector<std::array<double, 2>> object_offset;
  int searched_object = -1;  // the object the robot looks for (in the world or not)
  int target = -1;           // = searched_object when its class exists here, else -1
  int target_class = 0;      // the searched object's primary class
  int start_cell = 0;
  std::vector<int> known_objects;  // objects whose room the robot is told (never the target)
  ExistenceHistory history;        // drawn only when the experiment uses the history model

  bool target_present() const { return target >= 0; }
  bool in_world(int object) const { return object_cell[static_cast<size_t>(object)] >= 0; }
  int target_cell() const { return target >= 0 ? object_cell[static_cast<size_t>(target)] : -1; }
};

struct WorldOptions {
  // Both in [0, 1], which the experiments' parameter table checks where a user gives them.
  double knowledge = 0.0;        // fraction of the other objects here whose room the robot is told
  double p_target_absent = 0.0;  // the target's class is left out of the world (fixed rate)
  int start_cell = -1;           // -1: drawn uniformly
  std::vector<int> target_classes = {};  // draw the target among these classes' objects; empty: any
  // >= 0: the history model (§III-D, docs/experiments.md "Strategies", metareasoning): the
  // class's existence rate is drawn from the domain's hyper-prior, the robot's history is this
  // many comparable domains drawn from that rate, and the class exists here with that rate
  // (p_target_absent is not used).
  int history_domains = -1;
  // >= 0, under the history model: the class exists here with this fixed rate instead, whatever
  // the rate its history was drawn from -- a world the robot's history misleads it about. The
  // robot is never told it (its beta comes from the history alone).
  double presence_rate = -1;
  // Whether a drawn world obeys the KB's own rules ("" when it does, else the conflict). A world
  // that does not is drawn again, from the next attempt's stream, up to `max_world_draws` times.
  std::function<std::string(const World&)> obeys_kb = nullptr;
};
inline constexpr int max_world_draws = 1000;
// Whether two sets of options draw the same world for a trial of one domain and seed
// (`obeys_kb` aside: it belongs to the KB, which the domain fixes).
inline bool same_draws(const WorldOptions& a, const WorldOptions& b) {
  return a.knowledge == b.knowledge && a.p_target_absent == b.p_target_absent &&
         a.start_cell == b.start_cell && a.target_classes == b.target_classes &&
         a.history_domains == b.history_domains && a.presence_rate == b.presence_rate;
}

// Placement (§IV-A, Postulate 1), per domain.world.placement:
//   clustered   -- each primary class draws its room (its default room with p_default, else
//                  another room uniformly); each instance stands in its class's room with
//                  p_cluster, else in another room uniformly;
//   independent -- each object in its own default room with p_default, else elsewhere.
// An object standing on another shares its cell. "Rooms" are those the KB's facts leave
// (sim/kb_facts.hpp): an object whose room the KB gives stands there, is known in every trial,
// is never the target, and its class is never absent. When the target's class is absent, none
// of its instances is in the world (nor what stands on them). Knowledge levels are nested: for
// one (seed, trial) the objects known at 20 % are among those known at 40 %. With `obeys_kb`
// the placement is redrawn until the KB's rules hold; after max_world_draws an InputError
// names the trial, the seed and the last conflict.
World generate_world(const DomainConfig& domain, uint64_t seed, uint64_t trial,
                     const WorldOptions& options);

}  // namespace aspomdp
