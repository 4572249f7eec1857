// The convolutional policy kernel of §III-B and ref. [28]: the horizon planner is exact only on
// small regions, so a kernel is learned from its action values on one small room and then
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
// What the kernel is fitted to (fit_policy_kernel): for every first viewpoint a of the
// planner's tree, y(a) = E[I] - rate (E[time] - time(a)), the plan's information less the
// rate-priced time of the scenes after the first. The planner's choice maximises
// y(a) - rate time(a), and y(a) depends on the belief and a alone (not on where the robot
// stands), which is what a convolution of the belief can learn. Least squares over the
// samples' (features, y) pairs gives the weights.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/lookahead_policy.hpp"

namespace aspomdp {

struct PolicyKernel {
  int radius = 0;
  std::vector<double> weights;  // one per orbit, in orbit() order
  nlohmann::json provenance = nlohmann::json::object();  // how it was learned (for the file)

  // Orbits of the offsets with |dx|, |dy| <= radius: pairs a >= b >= 0, numbered a(a+1)/2 + b.
  static int orbits(int radius) { return (radius + 1) * (radius + 2) / 2; }
  static int orbit(int dx, int dy);
  double weight(int dx, int dy) const { return weights[static_cast<size_t>(orbit(dx, dy))]; }

  nlohmann::json to_json() const;
  // Throws std::invalid_argument naming `source` and the problem.
  static PolicyKernel from_json(const nlohmann::json& json, const std::string& source);
};

// The kernel learned from the horizon planner, shipped as configs/policy_kernel.json (embedded
// at build time; `aspomdp learn-kernel` regenerates it).
const PolicyKernel& default_policy_kernel();

class KernelPolicy final : public SearchPolicy {
 public:
  explicit KernelPolicy(const PolicyKernel& kernel) : kernel_(kernel) {}
  int next_scene(const SearchContext& context) override;
  std::string name() const override { return "kernel"; }
  // The orbit sums of the posterior around `viewpoint` (the features the weights multiply).
  static void features(const SearchContext& context, int radius, int viewpoint, std::vector<double>& out);
  // The score of every viewpoint: the kernel convolved with the posterior.
  static void scores(const SearchContext& context, const PolicyKernel& kernel, Eigen::VectorXd& out);

 private:
  const PolicyKernel& kernel_;
  Eigen::VectorXd scores_;
  DistancesFrom distances_;
};

// Learning the kernel on one small room.
struct KernelTraining {
  int room_width = 5, room_height = 5;
  FovWeights fov;
  SceneSensorModel model;
  double move_time = 1;
  int horizon = 2;
  int radius = 1;
  int beliefs = 4000;  // training beliefs; as many again are held out
  int max_observations = 12;  // scenes of the planner's own search before a belief is taken
  uint64_t seed = 1;
};

struct KernelFit {
  PolicyKernel kernel;
  double training_agreement = 0, held_out_agreement = 0;  // the kernel's choice is the planner's
  // Over the held-out beliefs: the planner's plan rate at the kernel's choice, as a share of
  // its best (1 = no loss).
  double held_out_value_share = 0;
  double r_squared = 0;  // of the least-squares fit of y on the training samples
  // The one-step policy's agreement and value share on the same held-out beliefs: what the
  // kernel is to be compared with.
  double one_step_agreement = 0, one_step_value_share = 0;
};

KernelFit fit_policy_kernel(const KernelTraining& training);

}  // namespace aspomdp
