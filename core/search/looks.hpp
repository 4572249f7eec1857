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
  // Whether claimable_mass(belief, tau_plus) < level: a model may answer without working the
  // mass out where a bound on it settles the question.
  virtual bool claimable_below(const CellBelief& belief, double tau_plus, double level) const {
    return claimable_mass(belief, tau_plus) < level;
  }
  // For each viewpoint v (by cell), effective[v] = sum_j belief.weight(fov[j].cell) *
  // visibility_j over its field of view in order, and largest[v] = the largest visibility_j:
  // what the one-step policy bounds a look by. Empty when the model keeps none (the policy
  // then sums them itself).
  struct ViewpointSums {
    std::span<const double> effective, largest;
  };
  virtual ViewpointSums viewpoint_sums(const CellBelief& belief) const {
    (void)belief;
    return {};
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
  int points() const { return s_ * s_; }
  const std::array<std::vector<uint8_t>, 9>& masks() const { return masks_; }
  const std::array<double, 9>& coverage() const { return coverage_; }
  const std::vector<Group>& groups(int cell) const { return groups_[static_cast<size_t>(cell)]; }
  size_t sets() const { return sets_; }
  // Points the nine masks see alike (the same offsets see them) form an atom: looks multiply
  // every point of an atom by the same factors, so a belief over positions has one value per
  // atom. atom_of(i) is point i's; atom_offsets(a) has bit k set when mask k sees atom a.
  std::span<const uint16_t> atom_of() const { return atom_of_; }
  std::span<const uint16_t> atom_offsets() const { return atom_offsets_; }
  // The atoms of the points mask k sees, in point order.
  std::span<const uint16_t> mask_atoms(size_t k) const { return mask_atoms_[k]; }
  // Cells whose groups hold the same points in the same order share a layout (a room's inner
  // cells one, each edge and corner its own): layout_of(cell), and each layout's groups.
  int layouts() const { return static_cast<int>(layout_cell_.size()); }
  int layout_of(int cell) const { return layout_of_[static_cast<size_t>(cell)]; }
  const std::vector<Group>& layout_groups(int layout) const {
    return groups(layout_cell_[static_cast<size_t>(layout)]);
  }
  // A layout's groups' shares of uniform positions: points / (s s).
  std::span<const double> uniform_shares(int layout) const {
    return uniform_shares_[static_cast<size_t>(layout)];
  }
  // Every cell's groups numbered cell by cell, group g of cell c as term first_term(c) + g
  // (first_term(cells) is their number); and the terms laid out set by set, the sets in the
  // order a scan of the cells in index order first reaches them, each set's terms in cell
  // order: term t goes to term_slot(t), and the r-th set reached holds the slots
  // [set_begin(r), set_begin(r + 1)). The order of claimable_mass's sums.
  std::span<const int> first_terms() const { return first_term_; }
  std::span<const int> term_slots() const { return term_slot_; }
  std::span<const int> set_begins() const { return set_begin_; }
  // Back the other way: the term in each slot, and each term's cell and set (by the rank in
  // which the scan reaches it).
  std::span<const int> slot_terms() const { return slot_term_; }
  std::span<const int> term_cells() const { return term_cell_; }
  std::span<const int> term_sets() const { return term_set_; }
  // The offset (dx + 1) + 3 (dy + 1) of each cell of field_of_view(viewpoint), in its order.
  std::span<const uint8_t> fov_offsets(int viewpoint) const {
    return fov_offsets_[static_cast<size_t>(viewpoint)];
  }

 private:
  void group_points();
  // The key of the set of viewpoints that see the points of `cell` whose offsets (bit k: mask k
  // sees them) are `offsets`, `viewpoint[k]` the viewpoint at offset k from the cell (-1: none
  // of the cell's room).
  uint64_t set_key(int cell, const std::array<int, 9>& viewpoint, uint16_t offsets) const;
  void find_atoms();
  void find_layouts();
  void order_sets();
  const GridMap& map_;
  double radius_;
  int s_;
  std::array<std::vector<uint8_t>, 9> masks_;  // by offset (dx + 1) + 3 (dy + 1): 1 = seen
  std::array<double, 9> coverage_{};           // each mask's share of points
  std::vector<std::vector<Group>> groups_;     // by cell
  size_t sets_ = 0;
  std::vector<uint16_t> atom_of_, atom_offsets_;
  std::array<std::vector<uint16_t>, 9> mask_atoms_;
  std::vector<int> layout_of_, layout_cell_;  // by cell; each layout's first cell
  std::vector<std::vector<double>> uniform_shares_;
  std::vector<std::vector<uint8_t>> fov_offsets_;
  std::vector<int> first_term_;  // by cell, and the number of terms last
  std::vector<int> term_slot_, set_begin_, slot_term_, term_cell_, term_set_;
};

// The beliefs over a cell's positions that looks lead to, under one sensor model and camera
// geometry. A cell's belief depends only on the looks that covered it (each one's offset from
// its viewpoint and its answer), not on which cell it is nor on the trial, so each belief
// reached is computed once, numbered, and kept with its successors and the shares the policy
// and the claim check ask of it: a look then costs each covered cell one step in this table.
// Every number is what the cell's own s x s vector would give, by the same operations in the
// same order. The trials a thread runs with one model share one; not thread-safe.
class LookStates {
 public:
  static constexpr int kUniform = 0;  // uniform positions, before any look (or after a reset)
  LookStates(std::shared_ptr<const CameraGeometry> geometry, const SceneSensorModel& model);
  const CameraGeometry& geometry() const { return *geometry_; }
  // Whether a model gives this table's numbers: the same rates and camera radius.
  bool serves(const SceneSensorModel& model) const;
  // The belief after a look from offset k of the 3 x 3 block answered `present`.
  int after(int state, size_t k, bool present);
  // The share of the state's positions each offset's mask sees, and the answer's entropy there.
  const std::array<double, 9>& seen_shares(int state) const {
    return shares_[static_cast<size_t>(state)];
  }
  const std::array<double, 9>& entropies(int state) const {
    return entropies_[static_cast<size_t>(state)];
  }
  // Each share times visibility_scale(): what CorrelatedLooks::visibilities gives.
  const std::array<double, 9>& visibilities(int state) const {
    return visibilities_[static_cast<size_t>(state)];
  }
  // Where group_share_pool() holds the state's shares in each group of a layout, in the
  // layout's order; for state -1 (a cell no look has covered), the uniform shares
  // CameraGeometry::uniform_shares. Valid until clear().
  int group_shares_at(int state, int layout);
  const double* group_share_pool() const { return group_share_.data(); }
  double visibility_scale() const { return visibility_scale_; }
  size_t size() const { return shares_.size(); }
  // Back to the uniform belief alone (states numbered before are no longer valid).
  void clear();

 private:
  int add_state(const double* values, const std::array<double, 9>& shares,
                const std::array<double, 9>& entropies);
  double answer_entropy(double p_seen) const;
  std::shared_ptr<const CameraGeometry> geometry_;
  SceneSensorModel model_;
  size_t atoms_;
  double p_present_seen_ = 1;    // P(the scene says present | the camera sees the target)
  double visibility_scale_ = 1;  // P(seen) -> the visibility of SceneSensorModel::likelihood
  std::array<double, 9> coverage_entropy_{};
  // By state: each atom's probability (of a point in it), the successors by 2 k + present (-1
  // until reached), the shares and entropies, and where its group shares start in
  // group_share_ for each layout (-1 until asked for); the uniform shares' start by layout.
  std::vector<double> values_;
  std::vector<std::array<int, 18>> next_;
  std::vector<std::array<double, 9>> shares_, entropies_, visibilities_;
  std::vector<int> group_share_at_;
  std::vector<double> group_share_;
  std::vector<int> uniform_at_;
  std::vector<double> scratch_;
};

// The geometries of one map, one per (camera radius, subdivisions), each built on first use,
// and the look states on them, one per sensor model: the trials a thread runs share them, on
// any domain with the map's rooms. Not thread-safe: one per thread.
class CameraGeometryCache {
 public:
  explicit CameraGeometryCache(const GridMap& map) : map_(map) {}
  // Whether `map` lays out the same cells (the same room rectangles in the same order): the
  // geometries depend on nothing else of a map, so they serve it too.
  bool serves(const GridMap& map) const;
  std::shared_ptr<const CameraGeometry> get(double camera_radius, int subdivisions = 16);
  // The look states for `model`'s rates on the geometry of its camera radius. Once the tables
  // hold more than kMaxStates states in all, those nobody else holds are emptied first, so that
  // memory stays bounded (a state is a few hundred bytes) over any number of trials.
  std::shared_ptr<LookStates> look_states(const SceneSensorModel& model, int subdivisions = 16);
  static constexpr size_t kMaxStates = size_t{1} << 16;

 private:
  const GridMap& map_;
  std::vector<std::shared_ptr<const CameraGeometry>> built_;
  std::vector<std::shared_ptr<LookStates>> states_;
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
  // With look states built beforehand for the model (shared with other trials).
  CorrelatedLooks(std::shared_ptr<LookStates> states, const SceneSensorModel& model);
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
  // First by a lower bound on the mass kept from call to call (claimable_at_least), which
  // settles nearly every call: the mass itself is worked out only where the bound falls short.
  bool claimable_below(const CellBelief& belief, double tau_plus, double level) const override;
  // Kept from call to call: a viewpoint's are summed again only when a cell of its view has
  // changed weight or state since.
  ViewpointSums viewpoint_sums(const CellBelief& belief) const override;
  // P(the camera sees the target from `viewpoint` | the target in `cell`, the looks so far),
  // absolute (not relative to the centre).
  double p_seen(int viewpoint, int cell) const;
  int subdivisions() const { return geometry_.subdivisions(); }

 private:
  // The index of `cell`'s offset from `viewpoint` in the 3 x 3 block (masks, shares).
  size_t offset(int viewpoint, int cell) const;

  std::shared_ptr<LookStates> states_;
  const CameraGeometry& geometry_;
  const GridMap& map_;
  // Each cell's state in states_ (uniform positions before a look covers it, which have the
  // coverage as shares), and where its group shares lie in the pool: the uniform shares until a
  // look covers it, then its state's for the cell's layout.
  std::vector<int> state_, share_at_;
  // claimable_mass when every cell has weight: each term weight * share cell by cell into its
  // slot of terms_, then each set's sum over its slots; false (nothing summed) when some cell
  // has none.
  bool claimable_mass_by_sets(const CellBelief& belief, double tau_plus, double& claimable) const;
  mutable std::vector<double> terms_;
  // claimable_mass's per-set sums otherwise, kept between calls so that no call allocates.
  struct SetMass {
    double total = 0, best = 0;
    bool touched = false;
  };
  mutable std::vector<SetMass> set_mass_;
  mutable std::vector<int> touched_;  // the sets with mass, in the order first reached
  // Whether claimable_mass(belief, tau_plus) >= level, proved from the mass of the sets that
  // are claimable beyond doubt (false: not proved). Each set's terms are kept unscaled, weight
  // times share, between calls; a call finds the cells whose weight or shares changed, updates
  // their sets and the cells of those, then sums the cells' shares of such sets.
  bool claimable_at_least(const CellBelief& belief, double tau_plus, double level) const;
  void bound_cell_terms(int cell, double weight) const;
  void bound_sets(double tau_plus) const;
  struct ClaimBound {
    double tau_plus = -1;           // the sets' verdicts are for this tau+ (-1: none yet)
    std::vector<double> weight;     // by cell, as last seen (NaN: never)
    std::vector<int> share_at;      // by cell, as last seen
    std::vector<double> term;       // by term: weight * share (0 for a cell without weight)
    std::vector<char> sure;         // by set rank: claimable beyond doubt
    std::vector<double> cell_sure;  // by cell: its terms in sure sets, summed
    std::vector<char> set_dirty, cell_dirty;
    std::vector<int> dirty_sets, dirty_cells;
  };
  mutable ClaimBound bound_;
  struct Sums {
    std::vector<double> weight;  // by cell, as last seen (NaN: never)
    std::vector<int> state;      // by cell, as last seen
    std::vector<double> effective, largest;
    std::vector<char> dirty;  // by viewpoint
  };
  mutable Sums sums_;
};

}  // namespace aspomdp
