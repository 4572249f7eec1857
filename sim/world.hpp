// One trial's ground truth: where every object is, which is the target (or none), where the
// robot starts, and which objects' rooms the robot is told. Drawn from streams derived from
// (seed, trial), so every strategy run on trial i meets the same world (paired trials).
#pragma once

#include <cstdint>
#include <vector>

#include "sim/domain.hpp"

namespace aspomdp {

struct World {
  std::vector<int> object_cell;  // truth, per KB object
  int target = -1;               // object index; -1 when the target does not exist
  int target_class = 0;          // the class searched for (also when absent)
  int removed_object = -1;       // the would-be target, taken out of the world when absent
  int start_cell = 0;
  std::vector<int> known_objects;  // objects whose room the robot is told (never the target)

  bool target_present() const { return target >= 0; }
  int target_cell() const { return target >= 0 ? object_cell[static_cast<size_t>(target)] : -1; }
};

struct WorldOptions {
  double knowledge = 0.0;       // fraction of the other objects whose room the robot is told
  double p_target_absent = 0.0; // metareasoning trials: the target is removed from the world
  int start_cell = -1;          // -1: drawn uniformly
  std::vector<int> target_classes;  // draw the target among objects of these classes; empty: any
};

// Knowledge levels are nested: for one (seed, trial) the objects known at 20 % are among
// those known at 40 %, so a sweep over knowledge is paired too.
World generate_world(const DomainConfig& domain, uint64_t seed, uint64_t trial,
                     const WorldOptions& options);

}  // namespace aspomdp
