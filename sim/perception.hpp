// The world's perception: what a look truly yields. A scene taken from a viewpoint turns the
// objects of its field of view that the camera sees into regions of interest (ROIs); this role
// says which it sees. The robot never reads it: it learns its sensor model (core/search/belief.hpp)
// by calibration against whichever perception the world has (sim/sensor.hpp).
//
//   learned -- the paper's simulation (§IV: "learned object models and observation models to
//              simulate motion and perception"): each look sees an object in ring k of the
//              field of view afresh, with the ring's visibility -- the share of the cell a
//              camera of the domain's radius covers. The robot's independent-look model is
//              then the world's own.
//   camera  -- a geometric camera: each object stands at a continuous position in its cell,
//              fixed for the trial, and a look sees it when that position lies within the
//              camera's radius of the viewpoint cell's centre. Looks from one viewpoint are
//              correlated: an object is seen on every look or on none.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/base/random.hpp"
#include "core/search/grid_map.hpp"
#include "sim/world.hpp"

namespace aspomdp {

struct WorldTruth;

class Perception {
 public:
  virtual ~Perception() = default;
  // Whether this look from `viewpoint` sees `object`, which stands in ring `ring` of the
  // viewpoint's field of view. `rng` is the look's own stream.
  virtual bool sees(const World& world, const GridMap& map, int viewpoint, int object, int ring,
                    Rng& rng) const = 0;
};

struct PerceptionKind {
  std::string name;
  std::string doc;
  std::function<std::unique_ptr<Perception>(const WorldTruth&)> make;
};
// The kinds a domain's "perception" may name, learned first (the default).
const std::vector<PerceptionKind>& perception_kinds();
std::vector<std::string> perception_names();
// The perception `world.perception` names (checked when the domain was read).
std::unique_ptr<Perception> make_perception(const WorldTruth& world);

}  // namespace aspomdp
