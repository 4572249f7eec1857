// The visual-search level: the map, and the policies' choices.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/grid_map.hpp"
#include "core/search_policy.hpp"

namespace aspomdp {
namespace {

TEST(GridMap, PaperDomainGeometry) {
  const GridMap map = row_of_rooms({"bedroom", "study", "kitchen", "livingroom"}, 5, 5);
  EXPECT_EQ(map.cells(), 100);
  EXPECT_EQ(map.rooms(), 4);
  std::vector<int> d;
  map.distances_from(map.cell_at(0, 0), d);
  // (0,0) to (19,4): along the bedroom to the door at (4,2): 4 + 2 = 6, then 15 cells east to
  // (19,2) through three doors, then 2 north: 6 + 15 + 2 = 23.
  EXPECT_EQ(d[map.cell_at(19, 4)], 23);
  EXPECT_EQ(d[map.cell_at(5, 2)], 7);  // 6 to the door cell (4,2), then through it
  // (4,0) to (5,0) are neighbours on the grid but a wall lies between: 2 + 1 + 2 = 5.
  map.distances_from(map.cell_at(4, 0), d);
  EXPECT_EQ(d[map.cell_at(5, 0)], 5);
  // Fields of view stay inside the room: corner 4 cells, wall 6, interior 9.
  EXPECT_EQ(map.field_of_view(map.cell_at(0, 0)).size(), 4u);
  EXPECT_EQ(map.field_of_view(map.cell_at(4, 2)).size(), 6u);
  EXPECT_EQ(map.field_of_view(map.cell_at(2, 2)).size(), 9u);
  EXPECT_NEAR(map.euclidean(map.cell_at(0, 0), map.cell_at(3, 4)), 5.0, 1e-15);
}

TEST(GridMap, BadMapsAreRejected) {
  std::vector<RoomRect> rooms = {{"a", 0, 0, 3, 3}, {"b", 3, 0, 3, 3}};
  EXPECT_THROW(GridMap(rooms, {}, {}), std::invalid_argument);  // no door: b unreachable
  EXPECT_NO_THROW(GridMap(rooms, {{2, 1, 3, 1}}, {}));
  EXPECT_THROW(GridMap(rooms, {{2, 1, 4, 1}}, {}), std::invalid_argument);  // not adjacent
  EXPECT_THROW(GridMap({{"a", 0, 0, 3, 3}, {"b", 2, 0, 3, 3}}, {}, {}), std::invalid_argument);
}

// The O(|fov|) information gain must equal the entropy drop computed the slow way: form both
// posteriors explicitly and take their entropies.
TEST(InformationGain, MatchesTheDirectComputation) {
  const GridMap map = row_of_rooms({"a", "b"}, 4, 3);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.01, 1.0);
  Eigen::VectorXd prior(map.cells());
  for (int i = 0; i < map.cells(); ++i) prior[i] = u(rng);
  CellBelief belief(prior);
  const SceneSensorModel model{0.85, 0.07, 1.0};
  const SearchContext context{map, belief, model, 0, 1.0};
  double a = 0;
  for (int i = 0; i < map.cells(); ++i) a += belief.probability(i) * std::log(belief.probability(i));
  for (int c = 0; c < map.cells(); ++c) {
    double expected_after = 0;
    for (bool present : {false, true}) {
      CellBelief after = belief;
      const auto& fov = map.field_of_view(c);
      double p_z = 0;
      for (int i = 0; i < map.cells(); ++i) {
        double l = present ? model.false_positive : 1 - model.false_positive;
        for (const FovCell& f : fov) {
          if (f.cell == i) l = present ? model.p_present(f.visibility) : 1 - model.p_present(f.visibility);
        }
        p_z += l * belief.probability(i);
      }
      after.observe_scene(fov, model, present);
      expected_after += p_z * after.entropy();
    }
    EXPECT_NEAR(InformationGainPolicy::information_gain(context, c, a), belief.entropy() - expected_after, 1e-12)
        << "cell " << c;
  }
  // The all-viewpoints-at-once computation that the policy ranks agrees with the direct one.
  InformationGainPolicy policy;
  Eigen::VectorXd gains;
  policy.information_gains(context, gains);
  for (int c = 0; c < map.cells(); ++c) {
    EXPECT_NEAR(gains[c], InformationGainPolicy::information_gain(context, c, a), 1e-12) << "cell " << c;
  }
}

// Two equally likely hot spots: the policy looks where the mass is, and of the two it takes
// the nearer (information per unit of travel and analysis time).
TEST(InformationGain, LooksWhereTheMassIsAndNearerFirst) {
  const GridMap map = row_of_rooms({"a", "b"}, 5, 5);
  Eigen::VectorXd prior = Eigen::VectorXd::Constant(map.cells(), 0.1);
  const int left = map.cell_at(2, 2), right = map.cell_at(7, 2);
  prior[left] = prior[right] = 5.0;
  CellBelief belief(prior);
  const SceneSensorModel model{0.9, 0.05, 1.0};
  InformationGainPolicy policy;
  EXPECT_EQ(policy.next_scene({map, belief, model, map.cell_at(1, 2), 1.0}), left);
  EXPECT_EQ(policy.next_scene({map, belief, model, map.cell_at(8, 2), 1.0}), right);
}

TEST(Greedy, HeadsForTheMostProbableCellAndBreaksTiesByDistance) {
  const GridMap map = row_of_rooms({"a", "b"}, 5, 5);
  Eigen::VectorXd prior = Eigen::VectorXd::Constant(map.cells(), 1.0);
  prior[map.cell_at(9, 4)] = 3.0;
  prior[map.cell_at(1, 1)] = 3.0;
  CellBelief belief(prior);
  GreedyPolicy greedy;
  const SceneSensorModel model;
  EXPECT_EQ(greedy.next_scene({map, belief, model, map.cell_at(0, 0), 1.0}), map.cell_at(1, 1));
  EXPECT_EQ(greedy.next_scene({map, belief, model, map.cell_at(9, 3), 1.0}), map.cell_at(9, 4));
}

}  // namespace
}  // namespace aspomdp
