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
// the convolutional policy of the paper's ref. [28]. Value = information gain (nats) minus
// distance_cost * travel time. O(N * |fov|) per decision.
class InformationGainPolicy final : public SearchPolicy {
 public:
  explicit InformationGainPolicy(double distance_cost) : distance_cost_(distance_cost) {}
  int next_scene(const SearchContext& context) override;
  std::string name() const override { return "information_gain"; }
  // The expected information gain of the scene centred at `cell` (exposed for tests).
  static double information_gain(const SearchContext& context, int cell, double sum_p_log_p);

 private:
  double distance_cost_;
  std::vector<int> distances_;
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
