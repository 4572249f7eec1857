// POUCT (partially observable UCT, the action-selection half of POMCP; Silver & Veness 2010)
// for the VS-POMDP, as the object-search systems a reader of the paper compares with use it
// (pomdp-py's multi-object search, COS-POMDP, GenMOS).
//
// Each simulation samples the target's cell (or "absent", with the existence monitor's
// p(not E | o)) from the robot's exact belief, then walks a tree of histories: at a history
// node UCB1 picks a viewpoint, the robot's own model draws the scene's answer for the sampled
// state (its learned scene rates and field-of-view weights), and the simulated belief takes it
// in by Eq. (6). The reward is minus the time the step takes (the walk at move_time a cell and
// the scene's time), discounted, and an episode ends as a trial does: when a cell's posterior
// passes tau+ (a claim), p(not E | o) passes tau- (giving up) or the trial's time runs out. An
// episode still going at the depth limit is charged the rest of the trial's time, as a trial
// that never ends is (without that charge, looking again from where the robot stands, the
// cheapest scene, would look best whenever a claim lies beyond the depth). Or, as an option,
// COS-POMDP's reward: a bonus for a right claim, a penalty for a wrong one, a cost per unit of
// time (PouctSettings::Reward). Past
// the tree's frontier (one node is added per simulation) the rollout policy finishes the
// episode: the greedy heuristic (the most probable cell of the simulated belief) or a uniformly
// random viewpoint. The decision is the root's most visited viewpoint (ties: the better mean
// return), which a few lucky returns cannot win as they can win the best mean.
//
// Randomness comes from the Rng the policy is built with (the trial's strategy stream): the
// same trial makes the same choices on any thread.
#pragma once

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/base/random.hpp"
#include "core/search/greedy_policy.hpp"
#include "core/search/search_policy.hpp"

namespace aspomdp {

struct PouctSettings {
  int simulations = 150;     // COS-POMDP's budget
  int depth = 20;            // COS-POMDP's planning depth
  double exploration = 100;  // UCB1's constant c, in the return's units (or the spread's)
  double discount = 0.95;    // gamma
  enum class Rollout { greedy, random } rollout = Rollout::greedy;
  // What an episode earns. time: minus the time each scene takes, and an episode still going at
  // the depth limit is charged the rest of the trial's time. claims: the object-search reward
  // of COS-POMDP (Zheng et al. 2022; its code's ObjectSearchRewardModel: hi 100, lo -100,
  // step -1): +claim_reward for a right claim (the claimed cell holds the target; giving up
  // when it is absent), -claim_reward for a wrong one, -time_cost a unit of time, and nothing
  // at the depth limit (pomdp-py's POUCT values a history there at 0).
  enum class Reward { time, claims } reward = Reward::time;
  double claim_reward = 100;
  double time_cost = 1;  // COS-POMDP's -1 a step; a step there is one cell's move, 1 time unit
  // returns: c is in the return's units. spread: in units of the spread of the mean returns
  // the search has held at any node so far (largest minus smallest), as MuZero measures its
  // tree's values in their observed range (Schrittwieser et al. 2020); c = sqrt(2) is then
  // UCB1's constant for rewards in [0, 1] (Auer et al. 2002), whatever the reward's scale.
  enum class ExplorationUnits { returns, spread } exploration_units = ExplorationUnits::returns;
  // > 0: the tree's viewpoints are the root's `width` best by one-step information per unit of
  // time (the horizon planner's beam) instead of every cell; 0: every cell (plain POUCT).
  int width = 0;
  // Read before every simulation: a decision of 10^6 simulations would otherwise hold a stop
  // request for half a minute. Non-zero throws Interrupted; null: never stop.
  const std::atomic<int>* stop = nullptr;
};

class PouctPolicy final : public SearchPolicy {
 public:
  PouctPolicy(PouctSettings settings, Rng rng);
  int next_scene(const SearchContext& context) override;
  std::string name() const override { return "pouct"; }

  // The last decision's root: visits and mean return of every viewpoint (for tests).
  const std::vector<int>& root_visits() const { return root_visits_; }
  const std::vector<double>& root_values() const { return root_values_; }
  int last_nodes() const { return static_cast<int>(nodes_.size()); }

 private:
  struct ActionStats {
    int visits = 0;
    double value = 0;         // mean discounted return
    int child[2] = {-1, -1};  // history node after answer absent [0] / present [1]
  };
  struct Node {
    int visits = 0;
    int tried = 0;     // its actions with a visit
    size_t first = 0;  // its actions' stats: stats_[first .. first + cells)
  };
  // The simulated episode's state: the robot's position, the belief and the log-odds of
  // "absent" against "present" (Eq. 11 with the root's p(not E | o) as the prior).
  struct Episode {
    int target = -1;  // -1: absent
    int robot = 0;
    CellBelief belief;
    double absent_log_odds = 0;
    bool monitors_existence = false;
    double elapsed = 0;
  };

  Episode& sample_episode(const SearchContext& context);
  void prepare_root(const SearchContext& context);
  int root_choice(const SearchContext& context);
  int add_node(int actions);
  int choose(const Node& node, int actions);
  void choose_candidates(const SearchContext& context);
  double step(const SearchContext& context, Episode& e, int viewpoint, bool& terminal,
              bool& present);
  double simulate(const SearchContext& context, Episode& e, int node, int depth);
  double rollout(const SearchContext& context, Episode& e, int depth);
  double unfinished(const SearchContext& context, const Episode& e) const;
  double ending_reward(const Episode& e, bool claim, bool give_up) const;
  int walk(const GridMap& map, int from, int to);
  int greedy(const SearchContext& context, const Episode& e);

  PouctSettings settings_;
  Rng rng_;
  std::vector<Node> nodes_;
  std::vector<ActionStats> stats_;
  std::vector<int> unvisited_;
  // choose()'s exploration terms by visit count, valid where stamped with this choice.
  static constexpr int kBonusCache = 64;
  double bonus_[kBonusCache] = {};
  uint32_t bonus_stamp_of_[kBonusCache] = {};
  uint32_t bonus_stamp_ = 0;
  double lowest_value_ = 0, highest_value_ = 0;  // of any mean return the decision has held
  std::vector<int> candidates_;  // the tree's viewpoints (action a is candidates_[a])
  Eigen::VectorXd gains_;        // the beam's buffers (InformationGainPolicy::best_viewpoints)
  std::vector<double> rate_;
  std::vector<int> root_visits_;
  std::vector<double> root_values_;
  DistancesFrom distances_;
  GreedyPolicy greedy_;
  const CellBelief* root_ = nullptr;        // what episodes start from: the robot's belief, or
  std::optional<CellBelief> tracked_root_;  // its copy that tracks what the rollout reads
  std::optional<Episode> episode_;
};

}  // namespace aspomdp
