// The convolutional policy kernel of §III-B and ref. [28]: the horizon planner is exact only on
// small regions, so a kernel is learned from its choices on one small room and then
// convolved with the belief of any map.
//
// Visual search is invariant to shifts (a viewpoint's worth depends on the belief around it,
// not on where it is) and to the square's rotations and reflections, so the kernel has one
// weight per orbit of offsets (dx, dy) under those eight symmetries: 10 weights for radius 3.
// A viewpoint's score is the kernel applied to the posterior around it, counting only cells
// of its own room (walls block the view, as in the field of view), and the policy takes the
// largest score per unit of time, as the one-step policy takes the largest information:
//   value(a) = sum_(dx,dy) w(|dx|,|dy|) b(a + (dx,dy)) / (travel time + scene time).
//
// How it is learned (fit_policy_kernel): the planner, exact on a 5 x 5 room, chooses a
// viewpoint for beliefs taken from its own searches there; the weights are the
// maximum-likelihood multinomial logit of those choices, P(a) ∝ exp(value(a)), which is
// linear in the weights (value(a) = w . features(a) / time(a)). The radius is 1, the field of
// view: radii 2 and 3 take the planner's choice slightly more often on the training room
// (81.7 and 81.7 % of held-out beliefs against 79.8 %) but credit a viewpoint with mass it
// cannot see, and in 300 paired paper-domain trials they lingered (mean time 154 and 178
// against 128; the one-step policy 102).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/search/lookahead_policy.hpp"

namespace aspomdp {

struct PolicyKernel {
  int radius = 0;
  std::vector<double> weights;                           // one per orbit, in orbit() order
  nlohmann::json provenance = nlohmann::json::object();  // how it was learned (for the file)

  // Orbits of the offsets with |dx|, |dy| <= radius: pairs a >= b >= 0, numbered a(a+1)/2 + b.
  static int orbits(int radius) { return (radius + 1) * (radius + 2) / 2; }
  static int orbit(int dx, int dy);

  nlohmann::json to_json() const;
  // Throws std::invalid_argument naming `source` and the problem.
  static PolicyKernel from_json(const nlohmann::json& json, const std::string& source);
};

// The kernel learned from the horizon planner, shipped as configs/policy_kernel.json (embedded
// at build time; `aspomdp learn-kernel` regenerates it).
const PolicyKernel& default_policy_kernel();

class KernelPolicy final : public SearchPolicy {
 public:
  explicit KernelPolicy(const PolicyKernel& kernel);
  int next_scene(const SearchContext& context) override;
  std::string name() const override { return "kernel"; }
  bool reads_time_left() const override { return false; }
  // The orbit sums of the posterior around `viewpoint` (the features the weights multiply).
  static void features(const SearchContext& context, int radius, int viewpoint,
                       std::vector<double>& out);
  // The score of every viewpoint: the kernel convolved with the posterior.
  static void scores(const SearchContext& context, const PolicyKernel& kernel,
                     Eigen::VectorXd& out);

 private:
  // Each offset's weight (its orbit's), at [(dy + r)(2r + 1) + dx + r] for radius r.
  static void offset_weights(const PolicyKernel& kernel, std::vector<double>& out);
  static void scores(const SearchContext& context, int radius,
                     const std::vector<double>& offset_weight, Eigen::VectorXd& out);

  const PolicyKernel& kernel_;
  std::vector<double> offset_weights_;
  Eigen::VectorXd scores_;
  DistancesFrom distances_;
};

// Learning the kernel on one small room.
struct KernelTraining {
  int room_width = 5, room_height = 5;
  SceneSensorModel model;  // its field-of-view weights included
  double move_time = 1;
  int horizon = 2;
  int radius = 1;
  int beliefs = 4000;         // training beliefs; as many again are held out
  int max_observations = 12;  // scenes of the planner's own search before a belief is taken
  uint64_t seed = 1;
};

struct KernelFit {
  PolicyKernel kernel;
  double training_agreement = 0, held_out_agreement = 0;  // the kernel's choice is the planner's
  // Over the held-out beliefs: the planner's plan rate at the kernel's choice, as a share of
  // its best (1 = no loss).
  double held_out_value_share = 0;
  double log_likelihood = 0;  // of the planner's training choices, per belief (log 1/25 is chance)
  // The one-step policy's agreement and value share on the same held-out beliefs: what the
  // kernel is to be compared with.
  double one_step_agreement = 0, one_step_value_share = 0;
};

KernelFit fit_policy_kernel(const KernelTraining& training);

}  // namespace aspomdp
