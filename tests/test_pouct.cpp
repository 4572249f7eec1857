// The POUCT search policy: hand-computed values on a two-cell floor, convergence to the right
// first look, the rollout policy's part, and a golden tree.
#include <gtest/gtest.h>

#include <cmath>

#include "core/search/pouct_policy.hpp"

namespace aspomdp {
namespace {

// Two rooms of one cell each, joined by a door: cell 0 (where the robot stands) and cell 1, one
// cell's walk apart. A scene at a cell sees that cell only.
struct TwoCells {
  GridMap map = row_of_rooms({"a", "b"}, 1, 1);
  CellBelief belief{Eigen::Vector2d(0.3, 0.7)};
};

SearchContext context(const TwoCells& f, const SceneSensorModel& model) {
  SearchContext c{f.map, f.belief, model, 0, 1.0};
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
  const SceneSensorModel model{0.99, 0.01, 0.1};
  PouctPolicy policy({50, 5, 1.0, 0.95}, Rng(1, 0, Stream::strategy));
  EXPECT_EQ(policy.next_scene(context(f, model)), 0);
  EXPECT_NEAR(policy.root_values()[0], -0.1, 1e-12);
  EXPECT_NEAR(policy.root_values()[1], -1.1, 1e-12);
  EXPECT_EQ(policy.root_visits()[0] + policy.root_visits()[1], 50);
  GreedyPolicy greedy;
  EXPECT_EQ(greedy.next_scene(context(f, model)), 1);
}

// A noisy sensor (tp 0.8, fp 0.2): episodes take several scenes and returns vary. With two
// simulations each first look is tried once and one noisy return decides; with more the
// choice settles on cell 0 -- cheap looks where the robot stands, as above (the same
// information for 0.1 instead of 1.1). Over 40 seeds the share choosing cell 0 grows with the
// budget and reaches all of them. The exploration constant is on the returns' scale (10 time
// units); with c = 1 a single unlucky first return of cell 0 can keep UCB1 away from it.
TEST(Pouct, ConvergesToTheCheaperFirstLookAsSimulationsGrow) {
  const TwoCells f;
  const SceneSensorModel model{0.8, 0.2, 0.1};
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
  const SceneSensorModel model{0.5, 0.5, 0.1};
  auto time_to = [](int from, int to) { return (from == to ? 0.0 : 1.0) + 0.1; };
  int random_to_cell0 = 0, random_to_cell1 = 0;
  for (uint64_t seed = 0; seed < 60; ++seed) {
    for (auto rollout : {PouctSettings::Rollout::greedy, PouctSettings::Rollout::random}) {
      PouctSettings s{1, 2, 1.0, 0.95, rollout};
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
  const SceneSensorModel model{0.9, 0.05, 0.3, {0.46, 0.08}};
  SearchContext c{map, belief, model, 4, 1.0};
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
