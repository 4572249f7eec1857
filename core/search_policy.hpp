// Visual-search policies (VS-POMDP level, §III-B): which scene to analyse next.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/belief.hpp"
#include "core/grid_map.hpp"

namespace aspomdp {

struct SearchContext {
  const GridMap& map;
  const CellBelief& belief;
  const SceneSensorModel& model;  // the robot's learned scene model
  int robot_cell = 0;
  double move_time = 1.0;  // per cell walked
};

// One verb: pick the viewpoint (the centre cell of the next scene to analyse).
class SearchPolicy {
 public:
  virtual ~SearchPolicy() = default;
  virtual int next_scene(const SearchContext& context) = 0;
  virtual std::string name() const = 0;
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
// (data processing). f is concave with f(0) = 0, so f(q) <= min(f'(0) q, max f): a bound from
// the mass alone, which ranks rooms (q <= the room's mass) and viewpoints before their
// logarithms are taken.
class SceneInformation {
 public:
  SceneInformation(const SceneSensorModel& model, const FovWeights& weights);
  bool same_inputs(const SceneSensorModel& model, const FovWeights& weights) const {
    return model.true_positive == true_positive_ && model.false_positive == false_positive_ &&
           weights.edge == visibility_[1] && weights.diagonal == visibility_[2];
  }
  // mass[k] = M_k, the belief mass in ring k of the field of view.
  double gain(const double mass[3]) const;
  // >= gain(mass) for every split of the effective mass q = sum_k M_k v_k over the rings,
  // allowing for rounding; +inf when the model gives no finite bound (fp of 0 or 1).
  double bound(double effective_mass) const;
  double visibility(int ring) const { return visibility_[ring]; }

 private:
  double visibility_[3], present_[3], entropy_[3];
  double true_positive_, false_positive_, empty_entropy_;
  double slope_ = 0, peak_ = 0;  // f'(0) and max f
};

// The information-gain policy: the viewpoint of the largest expected entropy reduction per
// unit of time, value = I / (travel time + scene time), nats per time unit. (A difference
// I - c * distance needs c in nats per cell, which has no natural scale: too large and the
// robot stays put re-analysing an empty scene forever.) Ties go to the lowest cell index.
//
// The scan is pruned without changing the choice. Rooms are visited best bound first, where a
// room's bound is SceneInformation::bound of the largest effective mass a viewpoint there can
// have (at most the room's mass, and at most its largest cell mass times the window's total
// visibility) over the time to its nearest cell; a room,
// or a viewpoint within one (bounded by its own effective mass and exact time), whose bound
// cannot beat the best value found so far is skipped. The bounds are upper bounds with a
// margin for rounding, so exactly the viewpoints that could win are evaluated, with the same
// arithmetic as the full scan (tests compare the two on random maps and beliefs).
class InformationGainPolicy final : public SearchPolicy {
 public:
  explicit InformationGainPolicy(bool prune = true) : prune_(prune) {}
  int next_scene(const SearchContext& context) override;
  std::string name() const override { return "information_gain"; }
  // The expected information gain of every viewpoint (what next_scene ranks).
  static void information_gains(const SearchContext& context, Eigen::VectorXd& gains);
  // One viewpoint, computed from the posterior entropies (the reference the mutual-information
  // form is tested against).
  static double information_gain(const SearchContext& context, int cell, double sum_p_log_p);
  // Viewpoints whose logarithms the last next_scene took (of map.cells()).
  int last_evaluated() const { return evaluated_; }

 private:
  struct Best {
    double value;
    int cell;
  };
  void scan_room(const SearchContext& context, int room, Best& best);

  bool prune_;
  std::optional<SceneInformation> info_;  // for the last model seen (its logarithms are kept)
  int evaluated_ = 0;
  DistancesFrom distances_;
  std::vector<double> room_bound_;
  std::vector<DistancesFrom::Portal> portals_;
};

// Greedy heuristic (Table I): head for the most probable cell; ties go to the nearest.
class GreedyPolicy final : public SearchPolicy {
 public:
  int next_scene(const SearchContext& context) override;
  std::string name() const override { return "greedy"; }

 private:
  DistancesFrom distances_;
};

}  // namespace aspomdp
