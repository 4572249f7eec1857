// The POUCT search policy: hand-computed values on a two-cell floor, convergence to the right
// first look, the rollout policy's part, and a golden tree.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <tuple>

#include "core/search/episode_expectimax.hpp"
#include "core/search/pouct_policy.hpp"
#include "experiments/pouct_convergence.hpp"

namespace aspomdp {
namespace {

// Two rooms of one cell each, joined by a door: cell 0 (where the robot stands) and cell 1, one
// cell's walk apart. A scene at a cell sees that cell only.
struct TwoCells {
  GridMap map = row_of_rooms({"a", "b"}, 1, 1);
  CellBelief belief{Eigen::Vector2d(0.3, 0.7)};
};

SearchContext context(const TwoCells& f, const SceneSensorModel& model) {
  SearchContext c{
      .map = f.map, .belief = f.belief, .model = model, .robot_cell = 0, .move_time = 1.0};
  c.tau_plus = 0.8;
  return c;
}

// Prior 0.3 / 0.7, a sharp sensor (tp 0.99, fp 0.01), scene time 0.1, move time 1. By hand:
// a look at cell 0 ends the episode whatever it answers -- "present" gives cell 0
// 0.297 / (0.297 + 0.007) = 0.977, "absent" gives cell 1 0.693 / (0.693 + 0.003) = 0.996, both
// above tau+ 0.8 -- so its return is exactly -0.1. A look at cell 1 also ends it, after the walk:
// -1.1. The optimal first look is the nearer, less probable cell 0, which the greedy heuristic
// (most probable cell) would not take.
TEST(Pouct, TwoCellsByHand) {
  const TwoCells f;
  const SceneSensorModel model{.true_positive = 0.99, .false_positive = 0.01, .scene_time = 0.1};
  PouctPolicy policy({50, 5, 1.0, 0.95}, Rng(1, 0, Stream::strategy));
  EXPECT_EQ(policy.next_scene(context(f, model)), 0);
  EXPECT_NEAR(policy.root_values()[0], -0.1, 1e-12);
  EXPECT_NEAR(policy.root_values()[1], -1.1, 1e-12);
  EXPECT_EQ(policy.root_visits()[0] + policy.root_visits()[1], 50);
  GreedyPolicy greedy;
  EXPECT_EQ(greedy.next_scene(context(f, model)), 1);
  // The exact values are the same: every episode here is one scene long.
  const EpisodeValues exact = exact_episode_values(context(f, model), {50, 5, 1.0, 0.95});
  EXPECT_NEAR(exact.first[0], -0.1, 1e-12);
  EXPECT_NEAR(exact.first[1], -1.1, 1e-12);
  EXPECT_EQ(exact.best, 0);
}

// COS-POMDP's reward on the same floor, by hand. A look at cell 0 answers present with
// 0.3 * 0.99 + 0.7 * 0.01 = 0.304 and claims cell 0, right with 0.297 / 0.304; absent, it
// claims cell 1, right with 0.693 / 0.696. The claim earns 100 (2 P(right) - 1) on each side,
// 100 ((0.594 - 0.304) + (1.386 - 0.696)) = 98 in all, less the 0.1 of the scene: 97.9. A look
// at cell 1 ends with the same claims and the same 98, less the walk and the scene: 96.9.
TEST(Pouct, ClaimsRewardByHand) {
  const TwoCells f;
  const SceneSensorModel model{.true_positive = 0.99, .false_positive = 0.01, .scene_time = 0.1};
  PouctSettings s{.simulations = 400, .depth = 5, .exploration = 100.0, .discount = 0.95};
  s.reward = PouctSettings::Reward::claims;
  const EpisodeValues exact = exact_episode_values(context(f, model), s);
  EXPECT_NEAR(exact.first[0], 97.9, 1e-9);
  EXPECT_NEAR(exact.first[1], 96.9, 1e-9);
  // POUCT's means: each claim is right or wrong, +-100, so they only approach these. Its
  // returns lie in [-100 - 1.1, 100]; by Hoeffding a mean of n of them is within
  // 201.1 sqrt(ln(2 / 1e-6) / 2n) of its expectation but for a chance of 1e-6.
  PouctPolicy policy(s, Rng(3, 0, Stream::strategy));
  EXPECT_EQ(policy.next_scene(context(f, model)), 0);
  for (int a = 0; a < 2; ++a) {
    const int n = policy.root_visits()[static_cast<size_t>(a)];
    ASSERT_GT(n, 0);
    EXPECT_NEAR(policy.root_values()[static_cast<size_t>(a)], exact.first[static_cast<size_t>(a)],
                201.1 * std::sqrt(std::log(2 / 1e-6) / (2.0 * n)));
  }
}

// One scene ahead, POUCT's mean return of a first look is the plain average of that look's
// sampled episodes (no choice below it to bias it), so it must approach the exact value on
// every small floor, under either reward: within Hoeffding's bound for the returns' range (the
// walk and scene, the rest of the trial's time, and the claims' +-100), but for a chance of
// 1e-6 a look. A large exploration constant spreads the visits over every look.
TEST(Pouct, ExactValuesAreWhatOneSceneEpisodesAverage) {
  for (const auto reward : {PouctSettings::Reward::time, PouctSettings::Reward::claims}) {
    for (int problem = 0; problem < convergence_problems(); ++problem) {
      const ConvergenceProblem& p = convergence_problem(problem);
      const SearchContext c = p.context();
      PouctSettings s{.simulations = 200000, .depth = 1, .exploration = 1e4, .discount = 0.95};
      s.reward = reward;
      const std::string name = reward == PouctSettings::Reward::time ? "time" : "claims";
      const EpisodeValues exact = exact_episode_values(c, s);
      PouctPolicy policy(s, Rng(5, 0, Stream::strategy));
      policy.next_scene(c);
      const double time_range = 8 + (std::isfinite(c.time_left) ? c.time_left : 0);
      const double range =
          time_range + (s.reward == PouctSettings::Reward::claims ? 2 * s.claim_reward : 0);
      for (int a = 0; a < p.map.cells(); ++a) {
        const int n = policy.root_visits()[static_cast<size_t>(a)];
        ASSERT_GT(n, 1000) << name << " problem " << problem << " cell " << a;
        EXPECT_NEAR(policy.root_values()[static_cast<size_t>(a)],
                    exact.first[static_cast<size_t>(a)],
                    range * std::sqrt(std::log(2 / 1e-6) / (2.0 * n)))
            << name << " problem " << problem << " cell " << a;
      }
    }
  }
}

// The convergence study's small floors (experiments/pouct_convergence.hpp), four scenes ahead,
// 20 searches a budget. Under the time reward (c = 100 in time units, or sqrt 2 in the
// returns' spread) every search from 3000 simulations on chose the exact best first look:
// required here at 10 000 of at least 18 of 20 on each floor (a search that picks the best with
// probability 0.99 falls below that with probability 1e-3), and the mean regret at 10 000 at
// most a fifth of that at 10. Under COS-POMDP's reward (+-100 for claims) the regret falls more
// slowly -- the means of looks visited early stay below their worth, and UCB1 settles on
// another look first -- at least by half here.
TEST(Pouct, ConvergesToTheExactFirstLookOnSmallFloors) {
  const std::vector<int> budgets = {10, 10000};
  const int seeds = 20;
  const std::vector<ConvergenceSetting> settings = convergence_settings();
  const std::vector<ConvergenceRow> rows = pouct_convergence(budgets, seeds, settings);
  ASSERT_EQ(rows.size(), settings.size() * convergence_problems() * budgets.size() * seeds);
  std::map<std::tuple<std::string, int, int>, std::pair<int, double>> right_and_regret;
  for (const ConvergenceRow& r : rows) {
    auto& [right, regret] = right_and_regret[{r.setting, r.problem, r.simulations}];
    right += r.choice == r.best || r.regret <= 1e-12;
    regret += r.regret / seeds;
    EXPECT_GE(r.regret, 0);
  }
  int checked = 0;
  for (const ConvergenceSetting& s : settings) {
    const bool time = s.settings.reward == PouctSettings::Reward::time;
    for (int problem = 0; problem < convergence_problems(); ++problem) {
      const auto [right_few, regret_few] = right_and_regret[{s.name, problem, 10}];
      const auto [right_many, regret_many] = right_and_regret[{s.name, problem, 10000}];
      SCOPED_TRACE(s.name + " problem " + std::to_string(problem));
      EXPECT_GT(regret_few, 0);
      if (time) {
        EXPECT_GE(right_many, 18);
        EXPECT_LE(regret_many, regret_few / 5);
      } else {
        EXPECT_LE(regret_many, regret_few / 2);
      }
      ++checked;
    }
  }
  EXPECT_EQ(checked, 12);
}

// A noisy sensor (tp 0.8, fp 0.2): episodes take several scenes and returns vary. With two
// simulations each first look is tried once and one noisy return decides; with more the
// choice settles on cell 0 -- cheap looks where the robot stands, as above (the same
// information for 0.1 instead of 1.1). Over 40 seeds the share choosing cell 0 grows with the
// budget and reaches all of them. The exploration constant is on the returns' scale (10 time
// units); with c = 1 a single unlucky first return of cell 0 can keep UCB1 away from it.
TEST(Pouct, ConvergesToTheCheaperFirstLookAsSimulationsGrow) {
  const TwoCells f;
  const SceneSensorModel model{.true_positive = 0.8, .false_positive = 0.2, .scene_time = 0.1};
  std::vector<int> right;
  for (int simulations : {2, 20, 2000}) {
    int count = 0;
    for (uint64_t seed = 0; seed < 40; ++seed) {
      PouctPolicy policy({simulations, 30, 10.0, 0.95}, Rng(seed, 0, Stream::strategy));
      count += policy.next_scene(context(f, model)) == 0;
    }
    right.push_back(count);
  }
  EXPECT_LT(right[0], 40);
  EXPECT_LE(right[0], right[1]);
  EXPECT_EQ(right[2], 40);
}

// The rollout policy decides the tree's frontier. One simulation of depth 2 from cell 0 with a
// sensor that says nothing (tp = fp = 0.5): the root's look (cell 0 or 1, drawn) then one
// rollout scene. Greedy goes to the most probable cell, 1, every time, so the root's return is
// -t1 - 0.95 t2 with t2 the walk to cell 1 plus 0.1; a random rollout goes to either.
TEST(Pouct, TheRolloutPolicyIsRespected) {
  const TwoCells f;
  const SceneSensorModel model{.true_positive = 0.5, .false_positive = 0.5, .scene_time = 0.1};
  auto time_to = [](int from, int to) { return (from == to ? 0.0 : 1.0) + 0.1; };
  int random_to_cell0 = 0, random_to_cell1 = 0;
  for (uint64_t seed = 0; seed < 60; ++seed) {
    for (auto rollout : {PouctSettings::Rollout::greedy, PouctSettings::Rollout::random}) {
      PouctSettings s{
          .simulations = 1, .depth = 2, .exploration = 1.0, .discount = 0.95, .rollout = rollout};
      PouctPolicy policy(s, Rng(seed, 0, Stream::strategy));
      policy.next_scene(context(f, model));
      const int first = policy.root_visits()[0] == 1 ? 0 : 1;
      const double value = policy.root_values()[static_cast<size_t>(first)];
      const double via_cell1 = -time_to(0, first) - 0.95 * time_to(first, 1);
      const double via_cell0 = -time_to(0, first) - 0.95 * time_to(first, 0);
      if (rollout == PouctSettings::Rollout::greedy) {
        EXPECT_NEAR(value, via_cell1, 1e-12) << "seed " << seed;
      } else {
        random_to_cell1 += std::abs(value - via_cell1) < 1e-12;
        random_to_cell0 +=
            std::abs(value - via_cell0) < 1e-12 && std::abs(via_cell0 - via_cell1) > 1e-9;
      }
    }
  }
  EXPECT_GT(random_to_cell0, 5);
  EXPECT_GT(random_to_cell1, 5);
}

// Golden: the root of one decision on two 3 x 3 rooms, a fixed belief and seed. The numbers
// were recorded from this implementation when it was written; a change to them must be a
// deliberate change of the algorithm (or of its random draws).
TEST(Pouct, GoldenTree) {
  const GridMap map = row_of_rooms({"a", "b"}, 3, 3);
  Eigen::VectorXd prior(map.cells());
  for (int c = 0; c < map.cells(); ++c) prior[c] = 1.0 + c % 5;
  const CellBelief belief(prior);
  const SceneSensorModel model{.true_positive = 0.9,
                               .false_positive = 0.05,
                               .scene_time = 0.3,
                               .visibility = {.edge = 0.46, .diagonal = 0.08}};
  SearchContext c{.map = map, .belief = belief, .model = model, .robot_cell = 4, .move_time = 1.0};
  c.tau_plus = 0.8;
  PouctPolicy policy({300, 10, 10.0, 0.95}, Rng(42, 7, Stream::strategy));
  const int choice = policy.next_scene(c);
  std::string visits, values;
  for (int a = 0; a < map.cells(); ++a) {
    visits += std::to_string(policy.root_visits()[static_cast<size_t>(a)]) + " ";
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.6f ", policy.root_values()[static_cast<size_t>(a)]);
    values += buffer;
  }
  EXPECT_EQ(choice, 4);  // where the robot stands
  EXPECT_EQ(visits, "12 32 11 32 66 4 14 6 20 7 14 4 10 35 4 17 7 5 ");
  EXPECT_EQ(values,
            "-17.349009 -14.258528 -17.269886 -14.146598 -12.618832 -24.807859 -16.297719 "
            "-19.664304 -15.751671 "
            "-19.433215 -16.589497 -23.348080 -17.533966 -14.013279 -21.697578 -15.610871 "
            "-19.354363 -20.526705 ");
  EXPECT_EQ(policy.last_nodes(), 301);  // the root and one node a simulation
}

}  // namespace
}  // namespace aspomdp
