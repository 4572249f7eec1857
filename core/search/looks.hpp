// How the robot weighs successive looks: what it expects a scene to show of a target standing
// in each cell of the scene's field of view, given the looks it has taken so far. Eq. (6)
// multiplies these in, Eq. (9) sums them, and the search policy weighs a look by them.
//
//   IndependentLooks -- the paper's model: every look sees a target in ring k afresh with the
//                       ring's learned visibility, whatever earlier looks showed.
//   CorrelatedLooks  -- a camera that sees a fixed disc: a target stands somewhere within its
//                       cell, and is seen from a viewpoint on every look or on none. The robot
//                       keeps, for each cell it has looked at, a belief over sub-cell positions
//                       (an s x s grid), so that a look repeated from one viewpoint is not
//                       counted as new evidence about where in the view the target is, and
//                       looks from different viewpoints combine through the same positions.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "core/search/belief.hpp"
#include "core/search/grid_map.hpp"

namespace aspomdp {

class LookModel {
 public:
  virtual ~LookModel() = default;
  // out[j] = the scene's visibility of a target in fov[j].cell (the `visibility` of
  // SceneSensorModel::likelihood), given the looks so far.
  virtual void visibilities(int viewpoint, std::span<const FovCell> fov,
                            std::span<double> out) const = 0;
  // out[j] = h(P(present | target in fov[j].cell)), the entropy (nats) of the scene's answer
  // under the sensor model the look model was built with: what the one-step gain subtracts
  // per cell.
  virtual void answer_entropies(int viewpoint, std::span<const FovCell> fov,
                                std::span<double> out) const = 0;
  // Takes in a look's answer; called after the belief took it in with visibilities().
  virtual void observe(int viewpoint, std::span<const FovCell> fov, bool present) = 0;
  // True when visibilities() is the ring's fixed visibility, look after look: policies may then
  // use their ring tables.
  virtual bool independent() const = 0;
  // The probability, under `belief`, that looks could justify a claim: that even noise-free
  // looks from every viewpoint would leave some cell above tau_plus. 1 when looks can always
  // tell cells apart in the end (independent looks).
  virtual double claimable_mass(const CellBelief& belief, double tau_plus) const {
    (void)belief;
    (void)tau_plus;
    return 1.0;
  }
};

class IndependentLooks final : public LookModel {
 public:
  explicit IndependentLooks(const SceneSensorModel& model);
  void visibilities(int, std::span<const FovCell> fov, std::span<double> out) const override {
    for (size_t j = 0; j < fov.size(); ++j) out[j] = visibility_.of_ring(fov[j].ring);
  }
  void answer_entropies(int, std::span<const FovCell> fov, std::span<double> out) const override {
    for (size_t j = 0; j < fov.size(); ++j) out[j] = entropy_[static_cast<size_t>(fov[j].ring)];
  }
  void observe(int, std::span<const FovCell>, bool) override {}
  bool independent() const override { return true; }

 private:
  FovWeights visibility_;
  std::array<double, 3> entropy_{};
};

// The binary entropy h(p) = -p ln p - (1 - p) ln(1 - p), in nats.
double binary_entropy(double p);

// What a disc camera of one radius fixes on a map, whatever the belief: which of a cell's s x s
// points a viewpoint at each of the nine offsets sees, and each cell's points grouped by the
// set of viewpoints that see them (the sets numbered densely). It depends on the map, the
// radius and s alone, so one is built per domain and shared read-only by every trial's
// CorrelatedLooks (building it walks every point of every cell).
class CameraGeometry {
 public:
  CameraGeometry(const GridMap& map, double camera_radius, int subdivisions = 16);
  struct Group {
    int set;                  // the set of viewpoints that see these points, numbered densely
    std::vector<int> points;  // indices i + s j of the cell's s x s grid
  };
  const GridMap& map() const { return map_; }
  double camera_radius() const { return radius_; }
  int subdivisions() const { return s_; }
  const std::array<std::vector<uint8_t>, 9>& masks() const { return masks_; }
  const std::array<double, 9>& coverage() const { return coverage_; }
  const std::vector<Group>& groups(int cell) const { return groups_[static_cast<size_t>(cell)]; }
  size_t sets() const { return sets_; }

 private:
  void group_points();
  const GridMap& map_;
  double radius_;
  int s_;
  std::array<std::vector<uint8_t>, 9> masks_;  // by offset (dx + 1) + 3 (dy + 1): 1 = seen
  std::array<double, 9> coverage_{};           // each mask's share of points
  std::vector<std::vector<Group>> groups_;     // by cell
  size_t sets_ = 0;
};

// The geometries of one map, one per (camera radius, subdivisions), each built on first use:
// the trials a thread runs on a domain share them. Not thread-safe: one per thread.
class CameraGeometryCache {
 public:
  explicit CameraGeometryCache(const GridMap& map) : map_(map) {}
  std::shared_ptr<const CameraGeometry> get(double camera_radius, int subdivisions = 16);

 private:
  const GridMap& map_;
  std::vector<std::shared_ptr<const CameraGeometry>> built_;
};

// Each cell's target position is uniform over s x s points at first; a look from a viewpoint
// sees exactly the points within the camera's radius of the viewpoint cell's centre. The
// scene's answer on a look that sees the target has the probability the sensor model gives the
// centre cell (whose every point the camera sees, for radii of at least sqrt(2)/2 cells);
// otherwise an empty scene's. On a first look the two models agree up to the grid's resolution.
// The camera's radius is the model's learned one (SceneSensorModel::camera_radius).
class CorrelatedLooks final : public LookModel {
 public:
  CorrelatedLooks(const GridMap& map, const SceneSensorModel& model, int subdivisions = 16);
  // With a geometry built beforehand for the model's camera radius on this map.
  CorrelatedLooks(std::shared_ptr<const CameraGeometry> geometry, const SceneSensorModel& model);
  void visibilities(int viewpoint, std::span<const FovCell> fov,
                    std::span<double> out) const override;
  void answer_entropies(int viewpoint, std::span<const FovCell> fov,
                        std::span<double> out) const override;
  void observe(int viewpoint, std::span<const FovCell> fov, bool present) override;
  bool independent() const override { return false; }
  // All that looks can reveal about a target at a point is the set of viewpoints whose disc
  // covers it. Points that share that set cannot be told apart; where the set's most likely
  // cell holds at most tau_plus of its mass, no noise-free looks could raise a cell past
  // tau_plus. The claimable mass is that of the other sets.
  double claimable_mass(const CellBelief& belief, double tau_plus) const override;
  // P(the camera sees the target from `viewpoint` | the target in `cell`, the looks so far),
  // absolute (not relative to the centre).
  double p_seen(int viewpoint, int cell) const;
  int subdivisions() const { return s_; }

 private:
  // The index of `cell`'s offset from `viewpoint` in the 3 x 3 block (masks_, shares).
  size_t offset(int viewpoint, int cell) const;

  std::shared_ptr<const CameraGeometry> geometry_;
  const GridMap& map_;
  SceneSensorModel model_;
  int s_;
  double p_present_seen_ = 1;  // P(the scene says present | the camera sees the target)
  const std::array<std::vector<uint8_t>, 9>& masks_;  // the geometry's, by offset
  std::array<double, 9> coverage_{};
  // Cells a look has covered get a slot (slot_[cell], -1 before: uniform positions): their
  // points' probabilities given the looks so far (summing to 1), and the share of them each
  // of the nine offsets' masks sees, kept with them so that the policy's questions cost O(1).
  std::vector<int> slot_;
  std::vector<std::vector<double>> position_;
  std::vector<std::array<double, 9>> seen_share_;
  std::vector<std::array<double, 9>> entropy_;  // the answer's entropy for each share
  std::array<double, 9> coverage_entropy_{};
  double visibility_scale_ = 1;  // P(seen) -> the visibility of SceneSensorModel::likelihood
  double answer_entropy(double p_seen) const;
  // claimable_mass's per-set sums, kept between calls so that no call allocates.
  struct SetMass {
    double total = 0, best = 0;
    bool touched = false;
  };
  mutable std::vector<SetMass> set_mass_;
  mutable std::vector<int> touched_;  // the sets with mass, in the order first reached
};

}  // namespace aspomdp
