// Visual-search policies (VS-POMDP level, §III-B): which scene to analyse next.
#pragma once

#include <memory>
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

// Expected entropy reduction of analysing the scene centred at each cell, computed for all
// cells at once: the belief (and p log p) convolved with the field-of-view detection kernel,
// the convolutional policy of the paper's ref. [28]. The entropy reduction is traded against
// the cost of getting there: value = information gain / (travel time + scene time), nats per
// time unit. (A difference IG - c * distance needs c in nats per cell, which has no natural
// scale: too large and the robot stays put re-analysing an empty scene forever.)
// O(N * |fov|) per decision.
class InformationGainPolicy final : public SearchPolicy {
 public:
  InformationGainPolicy() = default;
  int next_scene(const SearchContext& context) override;
  std::string name() const override { return "information_gain"; }
  // The expected information gain of the scene centred at `cell` (exposed for tests).
  // The expected information gain of every viewpoint at once (what next_scene ranks).
  void information_gains(const SearchContext& context, Eigen::VectorXd& gains);
  // One viewpoint, computed directly from the field of view (the reference the all-at-once
  // computation is tested against).
  static double information_gain(const SearchContext& context, int cell, double sum_p_log_p);

 private:
  std::vector<int> distances_;
  Eigen::ArrayXd p_, p_log_p_, mass_[3], mass_log_[3], p_present_, log_present_, log_absent_;
  Eigen::VectorXd gains_;
};

// Greedy heuristic (Table I): head for the most probable cell; ties go to the nearest.
class GreedyPolicy final : public SearchPolicy {
 public:
  int next_scene(const SearchContext& context) override;
  std::string name() const override { return "greedy"; }

 private:
  std::vector<int> distances_;
};

}  // namespace aspomdp
