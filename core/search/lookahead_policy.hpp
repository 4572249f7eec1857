// The VS-POMDP over a planning horizon (§III-B: "a policy that maps belief states to actions by
// minimizing entropy over a planning horizon").
//
// An expectimax over H scenes: at each node the robot picks a viewpoint, the scene answers
// present or absent with the probabilities the robot's learned scene model gives under the
// node's belief (Eq. 6's likelihoods), and the belief is updated by Bayes. A plan's reward is
// the entropy it is expected to remove, I = sum of the scenes' mutual informations (the chain
// rule makes that the whole plan's expected entropy reduction), and its cost the expected
// time, walking plus analysis. The one-step policy ranks viewpoints by I / time; the
// horizon planner maximises the same ratio for contingent plans, E[I] / E[time], by
// Dinkelbach's method: the plan maximising E[I] - rho E[time] is found by expectimax (that
// objective adds up along the tree), rho is set to that plan's ratio, and this repeats until
// rho stops growing. At H = 1 it is the one-step policy's choice.
//
// Exact when `width` is at least the number of cells. Otherwise every node chooses among the
// `width` viewpoints of the best one-step value at the root (a beam: the tree has
// (2 width)^(H-1) nodes), which is how it stays fast on the paper's maps.
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "core/search/search_policy.hpp"

namespace aspomdp {

class LookaheadPolicy final : public SearchPolicy {
 public:
  static constexpr int kMaxHorizon = 4;
  // horizon in [1, kMaxHorizon], width >= 1. `stop` is read while a decision expands and
  // weighs its tree (non-zero throws Interrupted; null: never stop).
  LookaheadPolicy(int horizon, int width, const std::atomic<int>* stop = nullptr);
  int next_scene(const SearchContext& context) override;
  std::string name() const override { return "lookahead"; }
  bool reads_time_left() const override { return false; }

  // What the last next_scene found for each viewpoint it considered first: the expected
  // information and time of the best plan that starts there (at the final rate), the time
  // of its first scene, and its value E[I] - rate E[time].
  struct FirstAction {
    int cell;
    double information, time, first_time, value;
  };
  const std::vector<FirstAction>& last_first_actions() const { return first_actions_; }
  double last_rate() const { return rate_; }  // E[I] / E[time] of the chosen plan
  int horizon() const { return horizon_; }
  int width() const { return width_; }

 private:
  struct SeenCell {  // a cell of a candidate's field of view
    int index;       // into seen_cells_
    int ring;
  };
  struct Choice {  // one action at one node
    double information, time, p_present;
    int children;  // index of the absent child; present is next (or -1 at the last depth)
  };
  struct Node {
    int robot;         // index into candidates_, or -1 for the root's own position
    int first_choice;  // choices_[first_choice + k] for candidate k
  };
  struct PlanValue {
    double value, information, time;
  };

  void choose_candidates(const SearchContext& context);
  void index_seen_cells(const SearchContext& context);
  void expand(int node, int depth, double normaliser);
  PlanValue evaluate(double rate);
  PlanValue plan_after(const Choice& c, double rate) const;

  int horizon_, width_;
  const std::atomic<int>* stop_;
  const SceneInformation* info_ = nullptr;  // this decision's (SceneInformation::cached)
  std::vector<int> candidates_;
  Eigen::VectorXd gains_;              // one-step information of every viewpoint
  std::vector<double> one_step_rate_;  // and per unit of time
  std::vector<double> travel_;         // [from + 1][to] over candidates; row 0 from the robot
  std::vector<Node> nodes_;
  std::vector<Choice> choices_;
  std::vector<PlanValue> node_value_;         // each node's best plan at the rate last evaluated
  std::vector<int> seen_cells_;               // every cell some candidate sees
  std::vector<std::vector<SeenCell>> views_;  // per candidate, its field of view in order
  std::vector<double> answer_likelihood_;     // [candidate][absent, present][seen cell]
  std::vector<double> level_weights_;         // [depth][seen cell]: posterior weights
  std::vector<FirstAction> first_actions_;
  double rate_ = 0;
  DistancesFrom distances_;
};

}  // namespace aspomdp
