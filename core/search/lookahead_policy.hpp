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
//
// Most of the tree's nodes are leaves (the last depth), and a leaf's value at a rate needs the
// information of its best choice alone. A leaf's choices keep a logarithm-free bound on their
// information (SceneInformation::gain_bound, within 3.1e-5 nats) and take the logarithms only
// when the bound cannot rule the choice out. A node above leaves bounds each plan by its
// leaves' bounds, and values exactly only the plans those bounds cannot rule out, with their
// leaves. The values, and so the choices, are the same to the last bit as with every
// information taken and every plan valued (tested), at a fraction of the logarithms.
#pragma once

#include <atomic>
#include <limits>
#include <string>
#include <vector>

#include "core/search/search_policy.hpp"

namespace aspomdp {

class LookaheadPolicy final : public SearchPolicy {
 public:
  static constexpr int kMaxHorizon = 4;
  // What a strategy's "horizon" and "width" default to.
  static constexpr int kDefaultHorizon = 2, kDefaultWidth = 8;
  // horizon in [1, kMaxHorizon], width >= 1. `stop` is read while a decision expands and
  // weighs its tree (non-zero throws Interrupted; null: never stop). Without `prune` every
  // gain of the tree is taken exactly (the reference the pruned planner is tested against;
  // both choose alike).
  LookaheadPolicy(int horizon, int width, const std::atomic<int>* stop = nullptr,
                  bool prune = true);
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
  struct Choice {  // one action at one node
    double information, time, p_present;
    int children;  // index of the absent child; present is next (or -1 at the last depth)
  };
  struct Node {
    int robot;          // index into candidates_, or -1 for the root's own position
    int first_choice;   // choices_[first_choice + k] (leaf_*_ at a leaf) for candidate k
    bool leaf;          // a last-depth node below the root, its gains taken as best_leaf needs
    bool above_leaves;  // below the root, its children leaves: valued by best_above_leaves
  };
  struct LeafTop {  // a leaf's largest gain bound and shortest time
    double bound, time;
  };
  struct PlanValue {
    double value, information, time;
  };

  void choose_candidates(const SearchContext& context);
  void index_seen_cells(const SearchContext& context);
  void expand(int node, int depth, double normaliser);
  PlanValue evaluate(double rate);
  PlanValue plan_after(const Choice& c, double rate) const;
  static constexpr double kNone = -std::numeric_limits<double>::infinity();
  // evaluate()'s rule: a plan of `value` starting with candidate a beats the best so far (of
  // value `best`, starting with `chosen`; -1: none yet) when larger; ties go to the lower
  // cell, as in the one-step policy.
  bool beats(double value, int a, double best, int chosen) const {
    return chosen < 0 || value > best ||
           (value == best &&
            candidates_[static_cast<size_t>(a)] < candidates_[static_cast<size_t>(chosen)]);
  }
  // One leaf at one rate: its choices' times, where they start in leaf_*_, their values
  // (kNone for the open) and their bounds' (kNone for the taken), and the best taken so far.
  struct LeafPass {
    const double* time;
    size_t first;
    double *value, *open;
    double rate;
    int chosen = -1;
    double best = kNone;
    void consider(size_t a, const LookaheadPolicy& p) {
      if (p.beats(value[a], static_cast<int>(a), best, chosen)) {
        chosen = static_cast<int>(a);
        best = value[a];
      }
    }
  };
  void value_choices(int node, int depth, double normaliser);
  PlanValue best_leaf(const Node& node, double rate);
  void take_leaf_gains(LeafPass& pass);
  void take_leaf_gain(LeafPass& pass, size_t a);
  void value_leaves(const Choice& c, double rate);
  double plan_bound(const Choice& c, double rate) const;
  PlanValue best_above_leaves(const Node& node, double rate);

  int horizon_, width_;
  const std::atomic<int>* stop_;
  bool prune_;
  const SceneInformation* info_ = nullptr;  // this decision's (SceneInformation::cached)
  std::vector<int> candidates_;
  Eigen::VectorXd gains_;              // one-step information of every viewpoint
  std::vector<double> one_step_rate_;  // and per unit of time
  std::vector<double> travel_;         // [from + 1][to] over candidates; row 0 from the robot
  std::vector<Node> nodes_;
  std::vector<Choice> choices_;
  // The leaves' choices (at last-depth nodes below the root): the gain's parts, and the gain's
  // bound while the gain is not taken (then -inf) or the gain once taken (-inf before).
  std::vector<SceneInformation::Split> leaf_split_;
  std::vector<double> leaf_bound_, leaf_gain_;
  std::vector<double> leaf_values_;  // best_leaf's buffer: the choices' values and bounds'
  std::vector<LeafTop> leaf_top_;    // per node (set at leaves)
  std::vector<double> above_bound_;  // best_above_leaves' buffer: the plans' bounds

  std::vector<PlanValue> node_value_;  // each node's best plan at the rate last evaluated
  std::vector<int> seen_cells_;        // every cell some candidate sees
  std::vector<int> cell_index_;        // cell -> index into seen_cells_, -1 between decisions
  // Candidate a's field of view in ring r, as indices into seen_cells_:
  // view_cells_[view_begin_[3a + r] .. view_begin_[3a + r + 1]).
  std::vector<int> view_cells_, view_begin_;
  std::vector<double> answer_likelihood_;  // [candidate][absent, present][seen cell]
  std::vector<double> level_weights_;      // [depth][seen cell]: posterior weights
  std::vector<FirstAction> first_actions_;
  double rate_ = 0;
  DistancesFrom distances_;
};

}  // namespace aspomdp
