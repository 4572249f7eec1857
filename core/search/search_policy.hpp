// Visual-search policies (VS-POMDP level, §III-B): which scene to analyse next. The role itself
// (SearchContext, SearchPolicy) and what the policies that weigh information share: a scene's
// expected information (its answer's likelihoods are Eq. 6's) and its logarithm-free bounds. Each
// policy has a file of its own: one_step_policy.hpp, greedy_policy.hpp, lookahead_policy.hpp,
// kernel_policy.hpp, pouct_policy.hpp.
#pragma once

#include <algorithm>
#include <bit>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "core/search/belief.hpp"
#include "core/search/grid_map.hpp"
#include "core/search/looks.hpp"

namespace aspomdp {

struct SearchContext {
  const GridMap& map;
  const CellBelief& belief;
  const SceneSensorModel& model;  // the robot's learned scene model
  int robot_cell = 0;
  double move_time = 1.0;  // per cell walked
  // How the robot weighs a look; null: independent looks with the model's visibilities.
  const LookModel* looks = nullptr;
  // The trial's stop rules, for planners that simulate episodes to their end: the claim
  // threshold, and p(not E | o) with tau- (NaN: the robot never gives up).
  double tau_plus = 0.8;
  double p_absent = std::numeric_limits<double>::quiet_NaN();
  double tau_minus = 1.0;
  // Time before the trial's limit (a search that does not end costs all of it).
  double time_left = std::numeric_limits<double>::infinity();
  bool independent_looks() const { return looks == nullptr || looks->independent(); }
};

// One verb: pick the viewpoint (the centre cell of the next scene to analyse).
class SearchPolicy {
 public:
  virtual ~SearchPolicy() = default;
  virtual int next_scene(const SearchContext& context) = 0;
  virtual std::string name() const = 0;
  // Whether next_scene may read context.time_left. One that does not decides the same whatever
  // the trial's limit, so a sweep over limits can run a trial once, at the longest; a policy
  // that does not say is taken to read it.
  virtual bool reads_time_left() const { return true; }
};

// Tangents of the binary entropy h, which is concave, so each lies above it: for
// u = min(p, 1 - p) (h(p) = h(u), and 1 - p is exact for p >= 1/2) in the octave
// [2^e, 2^(e+1)), e = -1 .. -kOctaves, the tangent at the middle of the 1/kParts of the octave
// holding u. Its gap is at most (w/2)^2 max|h''| / 2 with w = 2^e / kParts and
// |h''| = 1 / (u (1 - u)) <= 2^(1-e): 2^e / (4 kParts^2) <= 3.1e-5 nats (1.5e-5 for e = -2,
// halving with each octave below). Each tangent is kept as intercept + slope u; its rounding,
// and binary_entropy's, are ~1e-16 nats, far inside the margin added.
class EntropyTangents {
 public:
  static const EntropyTangents& table();  // built once per process
  // >= binary_entropy(p) as computed, for p in [0, 1]; +infinity when min(p, 1 - p) is below
  // 2^-kOctaves (or 0).
  double bound(double p) const {
    const double u = p > 0.5 ? 1 - p : p;
    const uint64_t bits = std::bit_cast<uint64_t>(u);
    const int octave = 1022 - static_cast<int>(bits >> 52);  // u in [2^(-1-octave), 2^-octave)
    if (!(u > 0) || octave < 0 || octave >= kOctaves)
      return std::numeric_limits<double>::infinity();
    const Tangent& t =
        tangents_[octave * kParts + static_cast<int>((bits >> (52 - kPartBits)) & (kParts - 1))];
    return t.intercept + t.slope * u + kMargin;
  }

 private:
  EntropyTangents();
  static constexpr int kOctaves = 60, kPartBits = 6, kParts = 1 << kPartBits;
  static constexpr double kMargin = 1e-12;
  struct Tangent {
    double intercept, slope;
  };
  Tangent tangents_[kOctaves * kParts];
};

// The expected entropy reduction of one scene is the mutual information between the target's
// cell X and the scene's answer Z. The answer depends on X only through the ring of the field
// of view X lies in (centre, edge, corner) or "outside", so I(X; Z) = I(G; Z) for G with the
// distribution of the ring masses (M_0, M_1, M_2, 1 - m):
//   I = h(P(z+)) - sum_k M_k h(L_k) - (1 - m) h(fp),   P(z+) = sum_k M_k L_k + (1 - m) fp,
// h the binary entropy and L_k = P(z+ | ring k): two logarithms a viewpoint, whatever the
// belief holds elsewhere.
//
// It also gives a bound. Ring k's answer is the centre's with probability v_k (its visibility)
// and an empty scene's otherwise, so G reaches Z through a binary "seen as the centre" variable
// of probability q = sum_k M_k v_k, and I <= f(q), the information of that binary channel
// (data processing). f is concave, so any of its tangents bounds it from above: a bound from the
// mass alone, which ranks rooms and viewpoints before their logarithms are taken.
class SceneInformation {
 public:
  explicit SceneInformation(const SceneSensorModel& model);
  // One built earlier on this thread for the same inputs, or a new one. The reference stays
  // valid for the thread's life, but its slot is reused after 16 others: check same_inputs()
  // before each use.
  static const SceneInformation& cached(const SceneSensorModel& model);
  bool same_inputs(const SceneSensorModel& model) const {
    return model.true_positive == true_positive_ && model.false_positive == false_positive_ &&
           model.visibility.edge == visibility_[1] && model.visibility.diagonal == visibility_[2];
  }
  // mass[k] = M_k, the belief mass in ring k of the field of view.
  double gain(const double mass[3]) const { return gain(split(mass)); }
  // P(z+), the scene's probability of answering "present" (clamped to [0, 1]).
  double p_present(const double mass[3]) const {
    const double rest = std::max(0.0, 1.0 - (mass[0] + mass[1] + mass[2]));
    const double present = mass[0] * present_[0] + mass[1] * present_[1] + mass[2] * present_[2] +
                           rest * false_positive_;
    return std::clamp(present, 0.0, 1.0);
  }
  // The gain's two parts: P(z+), and the answer's entropy given the target's ring,
  // sum_k M_k h(L_k) + (1 - m) h(fp). gain = h(present) - given_ring, its only logarithms h's.
  // (Inline, as p_present: the planners take millions a run.)
  struct Split {
    double present, given_ring;
  };
  Split split(const double mass[3]) const {
    const double rest = std::max(0.0, 1.0 - (mass[0] + mass[1] + mass[2]));
    const double given_ring = mass[0] * entropy_[0] + mass[1] * entropy_[1] +
                              mass[2] * entropy_[2] + rest * empty_entropy_;
    return {p_present(mass), given_ring};
  }
  static double gain(const Split& s) { return binary_entropy(s.present) - s.given_ring; }
  // >= gain(s) as computed, within 3.1e-5 nats of it, without a logarithm: a bound that
  // settles most comparisons between gains before either is taken (+infinity when P(z+) or
  // 1 - P(z+) is below 2^-60, or 0). Rounding is monotonic, so a gain's bound less any
  // quantity is at least the gain less it, and the same holds for a quotient by a time.
  double gain_bound(const Split& s) const {
    return entropy_tangents_->bound(s.present) - s.given_ring;
  }
  // >= gain(mass) for every split over the rings of every effective mass sum_k M_k v_k up to
  // `effective_mass`, allowing for rounding.
  double bound(double effective_mass) const;
  // A looser bound of the same kind, at the cost of a multiplication.
  double quick_bound(double effective_mass) const {
    return std::min(origin_slope_ * std::max(effective_mass, 0.0), peak_) + kRounding;
  }
  double visibility(int ring) const { return visibility_[ring]; }

 private:
  double tangent(int j, double q) const;  // f's tangent at 2^-j, evaluated at q

  double visibility_[3], present_[3], entropy_[3];
  double true_positive_, false_positive_, empty_entropy_;
  const EntropyTangents* entropy_tangents_ = &EntropyTangents::table();
  static constexpr int kTangents = 48;
  // The gains are differences of O(1) terms: 1e-12 nats covers their rounding many times over.
  static constexpr double kRounding = 1e-12;
  struct Tangent {
    double point = 1, value = 0, slope = 0;
  };
  Tangent tangents_[kTangents];  // at q = 2^-j: all zero (f = 0) when the scene says nothing
  double origin_slope_ = 0, peak_point_ = 0, peak_ = 0;  // f'(0), argmax f and max f
};

}  // namespace aspomdp
