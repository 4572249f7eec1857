// The robot's belief over the target's cell (§III-C2).
//
// Two factors are kept apart, so that a new prior from the KB can be combined with every
// observation made so far:
//   b^O_i  -- the likelihood of the observation sequence if the target is in cell i (Eq. 6)
//   b^KB_i -- the room prior from the answer set, spread over the room's cells
// and the posterior is b_i ∝ b^O_i · b^KB_i (Eq. 7).
//
// An observation multiplies the cells in the field of view by their own likelihoods and every
// other cell by one common factor. That common factor is folded into a global scale (which
// cancels in the normalised posterior) instead of touching all N cells, so an update costs
// O(|field of view|), whatever N is.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "core/search/grid_map.hpp"

namespace aspomdp {

// How well a scene shows a target in each ring of its field of view, relative to the centre
// cell: the share of looks on which it is seen at all.
struct FovWeights {
  double edge = 0.6;       // a cell sharing an edge with the centre
  double diagonal = 0.35;  // a cell sharing a corner
  double of_ring(int ring) const { return ring == 0 ? 1.0 : ring == 1 ? edge : diagonal; }
};

// The robot's (learned) model of what a scene reports: the scene says "present" with
// probability fp + (tp - fp) * visibility when the target is in a field-of-view cell, and
// with probability fp when it is elsewhere. Every field is learned by calibration.
struct SceneSensorModel {
  double true_positive = 0.9;    // target at the scene's centre
  double false_positive = 0.05;  // target not in the field of view
  double scene_time = 1.0;       // expected time to analyse one scene
  FovWeights visibility{};       // each ring's share of looks that see the target
  // The disc camera whose geometry gives `visibility.edge` (core/search/camera.hpp): what the
  // correlated-look model (core/search/looks.hpp) assumes about where within a cell it sees.
  double camera_radius = 1.0;

  double p_present(double visibility) const {
    return false_positive + (true_positive - false_positive) * visibility;
  }
  // O(o | target in a field-of-view cell of this visibility): the factor Eq. (6) multiplies in,
  // the term Eq. (9) sums, the likelihood the information gain weighs.
  double likelihood(double visibility, bool present) const {
    const double p = p_present(visibility);
    return present ? p : 1.0 - p;
  }
  // The same for a cell in ring `ring` of the field of view.
  double likelihood_in_ring(int ring, bool present) const {
    return likelihood(visibility.of_ring(ring), present);
  }
  // O(o | target outside the field of view).
  double outside_likelihood(bool present) const {
    return present ? false_positive : 1.0 - false_positive;
  }
};

class CellBelief {
 public:
  explicit CellBelief(const Eigen::VectorXd& prior);  // b^KB; normalised here

  int size() const { return static_cast<int>(prior_.size()); }

  // Eq. (6): multiply b^O by the scene's likelihood. `fov` lists the cells of the scene and
  // `inside[j]` is P(observation | target in fov[j].cell); `outside` is the same for every other
  // cell. Cost O(|fov|) unless `outside` is 0 (a perfect sensor), which costs O(N).
  void observe(std::span<const FovCell> fov, std::span<const double> inside, double outside);
  // The usual case: a present/absent scene observation under `model`.
  void observe_scene(std::span<const FovCell> fov, const SceneSensorModel& model, bool present);

  // Eq. (7): a new prior from the KB, combined with every observation kept so far (reuse).
  void set_prior(const Eigen::VectorXd& prior);
  // The "discard" strategy: forget the observation sequence (b^O = 1).
  void discard_observations();

  double probability(int cell) const { return cells_(1, cell) / total_; }
  // The unnormalised posterior b^O_i b^KB_i and its sum: probability = weight / total_weight,
  // for loops that would otherwise divide once per cell.
  double weight(int cell) const { return cells_(1, cell); }
  double total_weight() const { return total_; }
  auto weights() const { return cells_.row(1); }
  Eigen::VectorXd posterior() const { return cells_.row(1).transpose().matrix() / total_; }
  double total_in(std::span<const FovCell> fov) const;  // posterior mass of the cells listed
  int mode() const;                                     // O(N); ties: lowest cell index
  double entropy() const;                               // nats, O(N)
  // Relative likelihood b^O_i / max_j b^O_j (the global scale is arbitrary).
  Eigen::VectorXd relative_likelihood() const;
  const Eigen::VectorXd& prior() const { return prior_; }

  // Optional bookkeeping by regions (contiguous cell ranges; the map's rooms): each region's
  // weight sum and largest weight, kept up to date by every update in O(|field of view|), so
  // that a room's mass, its largest cell and the mode cost O(regions), not O(N).
  // `region_begin` lists each region's first cell, ascending from 0; the last runs to size().
  void track_regions(std::vector<int> region_begin);
  bool tracks_regions() const { return !region_begin_.empty(); }
  std::span<const int> region_begins() const { return region_begin_; }
  double region_weight(int r) const { return region_sum_[static_cast<size_t>(r)]; }
  double region_max_weight(int r) const { return region_max_[static_cast<size_t>(r)]; }

  // Optional on top of the regions (POUCT's simulated beliefs turn it on): each region's top,
  // the cells at its largest weight, and whether every other cell of it lies below the top by
  // more than a relative kTopGap. A tolerance for rounding (the greedy rule's 1e-12) then
  // admits no cell but the top's, so the region's most probable cells are known without reading
  // the rest: a rollout's greedy step reads a room's top instead of its cells. A region whose
  // largest cell falls while other cells hold the top is then not searched afresh, nor its sum
  // summed afresh: it stays the running sum, accurate to rounding.
  static constexpr double kTopGap = 1e-9;
  void track_region_tops();
  bool tracks_region_tops() const { return !top_bits_.empty(); }
  // False as soon as a cell comes within the gap, until the region is next refreshed.
  bool region_top_apart(int r) const { return top_apart_[static_cast<size_t>(r)] != 0; }
  int region_top_count(int r) const { return top_count_[static_cast<size_t>(r)]; }
  // Bit c % 64 of word c / 64 is set when cell c is at its region's largest weight.
  std::span<const uint64_t> top_bits() const { return top_bits_; }

 private:
  void rescale_if_needed();
  void refresh_regions();
  void refresh_region(int r);
  void update_regions(std::span<const FovCell> fov, std::span<const double> before);
  int region_end(size_t r) const {
    return r + 1 < region_begin_.size() ? region_begin_[r + 1] : size();
  }
  void refresh_region_and_top(size_t r);
  void update_top(size_t r, int cell, double weight);
  void clear_top(size_t r);
  void add_top(size_t r, int cell);
  void remove_top(size_t r, int cell);
  int first_top(size_t r) const;  // the lowest cell of a top that has one
  Eigen::VectorXd prior_;         // b^KB, sums to 1
  // Per cell, side by side so that an update touches one cache line per cell:
  // row 0 = b^O up to a global factor, row 1 = row 0 * b^KB, the unnormalised posterior.
  Eigen::Array2Xd cells_;
  double total_ = 1.0;  // sum of row 1, maintained incrementally
  std::vector<int> region_begin_, region_of_, region_argmax_;
  std::vector<double> region_sum_, region_max_;
  std::vector<uint64_t> top_bits_;
  std::vector<int> top_count_;
  std::vector<char> top_apart_;
};

// The field of view's share of a scene observation under a belief: Eq. (9)'s first sum,
// sum_{i in FoV} O(o | i) b(i), and the belief's mass in the field of view.
struct FovLikelihood {
  double likelihood = 0;
  double mass = 0;
};
// `inside[j]` is O(o | target in fov[j].cell), from whatever look model the robot uses.
FovLikelihood fov_likelihood(const CellBelief& belief, std::span<const FovCell> fov,
                             std::span<const double> inside);
// The same with `model`'s ring visibilities (independent looks).
FovLikelihood fov_likelihood(const CellBelief& belief, std::span<const FovCell> fov,
                             const SceneSensorModel& model, bool present);

}  // namespace aspomdp
