// The visual-search level: the map, and the policies' choices.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "core/search/greedy_policy.hpp"
#include "core/search/grid_map.hpp"
#include "core/search/one_step_policy.hpp"
#include "core/search/search_policy.hpp"
#include "sim/domain.hpp"
#include "tests/random_floor.hpp"
#include "tests/test_support.hpp"

namespace aspomdp {
namespace {

using testing::random_floor;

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
  EXPECT_THROW(GridMap(rooms, {}), std::invalid_argument);  // no door: b unreachable
  EXPECT_NO_THROW(GridMap(rooms, {{2, 1, 3, 1}}));
  EXPECT_THROW(GridMap(rooms, {{2, 1, 4, 1}}), std::invalid_argument);  // not adjacent
  EXPECT_THROW(GridMap({{"a", 0, 0, 3, 3}, {"b", 2, 0, 3, 3}}, {}), std::invalid_argument);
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
  for (int i = 0; i < map.cells(); ++i)
    a += belief.probability(i) * std::log(belief.probability(i));
  for (int c = 0; c < map.cells(); ++c) {
    double expected_after = 0;
    for (bool present : {false, true}) {
      CellBelief after = belief;
      const auto& fov = map.field_of_view(c);
      double p_z = 0;
      for (int i = 0; i < map.cells(); ++i) {
        double l = present ? model.false_positive : 1 - model.false_positive;
        for (const FovCell& f : fov) {
          if (f.cell == i)
            l = present ? model.likelihood_in_ring(f.ring, true)
                        : model.likelihood_in_ring(f.ring, false);
        }
        p_z += l * belief.probability(i);
      }
      after.observe_scene(fov, model, present);
      expected_after += p_z * after.entropy();
    }
    EXPECT_NEAR(InformationGainPolicy::information_gain(context, c, a),
                belief.entropy() - expected_after, 1e-12)
        << "cell " << c;
  }
  // The all-viewpoints-at-once computation that the policy ranks agrees with the direct one.
  InformationGainPolicy policy;
  Eigen::VectorXd gains;
  policy.information_gains(context, gains);
  for (int c = 0; c < map.cells(); ++c) {
    EXPECT_NEAR(gains[c], InformationGainPolicy::information_gain(context, c, a), 1e-12)
        << "cell " << c;
  }
}

// Walking distances from the door table (GridMap::distance, DistancesFrom) equal a
// breadth-first search over the cells, on 200 random floors from every cell.
TEST(GridMap, DoorTableDistancesEqualBreadthFirstSearch) {
  std::mt19937_64 rng(11);
  long checked = 0;
  for (int floor = 0; floor < 200; ++floor) {
    const GridMap map = random_floor(rng);
    std::vector<int> bfs;
    DistancesFrom from;
    for (int a = 0; a < map.cells(); ++a) {
      map.distances_from(a, bfs);
      from.reset(map, a);
      for (int b = 0; b < map.cells(); ++b) {
        ASSERT_EQ(from.to(b), bfs[b]) << "floor " << floor << ", " << a << " to " << b;
        ASSERT_EQ(map.distance(a, b), bfs[b]) << "floor " << floor << ", " << a << " to " << b;
        ASSERT_LE(map.distance_to_room_at_least(a, map.room_of(b)), bfs[b]);
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 100000);
}

// The walk table stands in for DistancesFrom in the greedy rollouts, whose choices must not
// change: every pair of cells, and each room's nearest cell (the lowest among equals, as a
// scan in cell order takes it), on the paper's and the office's maps and 200 random floors.
TEST(GridMap, WalkTableEqualsDistancesFrom) {
  std::vector<GridMap> maps = {
      load_domain(testing::source_dir() / "configs/domain_paper.json").map,
      load_domain(testing::source_dir() / "configs/domain_office.json").map};
  std::mt19937_64 rng(13);
  for (int floor = 0; floor < 200; ++floor) maps.push_back(random_floor(rng));
  long checked = 0;
  DistancesFrom from;
  for (size_t m = 0; m < maps.size(); ++m) {
    const GridMap& map = maps[m];
    const WalkTable* table = map.walk_table();
    ASSERT_NE(table, nullptr) << "map " << m << ", " << map.cells() << " cells";
    for (int a = 0; a < map.cells(); ++a) {
      from.reset(map, a);
      for (int b = 0; b < map.cells(); ++b) {
        ASSERT_EQ(table->walk(a, b), from.to(b)) << "map " << m << ", " << a << " to " << b;
        ASSERT_EQ(table->from(a)[static_cast<size_t>(b)], from.to(b));
        ++checked;
      }
      for (int r = 0; r < map.rooms(); ++r) {
        int nearest = -1;
        for (int c : map.cells_of_room(r))
          if (nearest < 0 || from.to(c) < from.to(nearest)) nearest = c;
        ASSERT_EQ(table->nearest(a, r).cell, nearest) << "map " << m << ", " << a << ", room " << r;
        ASSERT_EQ(table->nearest(a, r).walk, from.to(nearest));
      }
    }
  }
  EXPECT_GT(checked, 100000);
  const GridMap copy = maps[1];  // a run's points copy the domain: one table serves them all
  EXPECT_EQ(copy.walk_table(), maps[1].walk_table());
}

TEST(GridMap, NoWalkTablePastItsSize) {
  EXPECT_NE(GridMap({{"hall", 0, 0, 64, 32}}, {}).walk_table(), nullptr);  // 2048 cells
  EXPECT_EQ(GridMap({{"hall", 0, 0, 64, 33}}, {}).walk_table(), nullptr);
  EXPECT_EQ(GridMap().walk_table(), nullptr);
}

// The bound the pruning relies on: gain(M) <= bound(sum_k M_k v_k) for random ring masses,
// sensor models and visibilities, including masses at the edges (0, all of it in one ring).
TEST(InformationGain, BoundHoldsForEverySplitOfTheMass) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int tight = 0;
  for (int i = 0; i < 200000; ++i) {
    SceneSensorModel model{u(rng), u(rng) * (i % 3 == 0 ? 1e-3 : 1.0), 1.0};
    const FovWeights fov{u(rng), u(rng)};
    model.visibility = fov;
    const SceneInformation info(model);
    double mass[3] = {u(rng), u(rng), u(rng)};
    const double scale = (i % 4 == 0) ? 1e-6 : 1.0;
    const double total = mass[0] + mass[1] + mass[2] + (i % 5 == 0 ? 0.0 : u(rng));
    for (double& m : mass) m *= scale / total;
    if (i % 7 == 0) mass[1] = mass[2] = 0;
    const double effective = mass[0] + mass[1] * fov.edge + mass[2] * fov.diagonal;
    const double gain = info.gain(mass), bound = info.bound(effective);
    ASSERT_LE(gain, bound) << "model (" << model.true_positive << ", " << model.false_positive
                           << ")";
    // Callers pass an upper bound on the effective mass: the bound must not fall as it grows.
    ASSERT_LE(gain, info.bound(effective * (1 + 10 * u(rng))));
    ASSERT_LE(bound, info.quick_bound(effective));
    ASSERT_GE(gain, -1e-15);
    tight += bound - gain < 1e-3 * bound;
  }
  EXPECT_GT(tight, 100);  // and it is not vacuous: often within 0.1 %
}

// The logarithm-free bound the beam and the horizon planner rank by: h(p) <= bound(p)
// <= h(p) + 3.1e-5 (EntropyTangents' gap, plus its 1e-12 margin), with p drawn uniformly and
// log-uniformly towards both ends, and +infinity (no bound) only below 2^-60 of an end.
TEST(InformationGain, EntropyBoundHoldsAndIsTight) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 200000; ++i) {
    double p = u(rng);
    if (i % 3 == 1) p = std::exp2(-62 * u(rng));
    if (i % 3 == 2) p = 1 - std::exp2(-52 * u(rng));
    if (i % 1000 == 0) p = std::vector<double>{0.0, 1.0, 0.5, 0.25, std::exp2(-60)}[i / 1000 % 5];
    const double h = binary_entropy(p), bound = EntropyTangents::table().bound(p);
    const double end = std::min(p, 1 - p);
    if (!(end >= std::exp2(-60))) {
      EXPECT_EQ(bound, std::numeric_limits<double>::infinity()) << p;
      continue;
    }
    ASSERT_LE(h, bound) << p;
    ASSERT_LE(bound - h, 3.1e-5) << p;
  }
  // And the gain's: gain(split) <= gain_bound(split) for random ring masses and models.
  for (int i = 0; i < 100000; ++i) {
    const SceneSensorModel model{u(rng), u(rng) * (i % 3 == 0 ? 1e-3 : 1.0), 1.0, {u(rng), u(rng)}};
    const SceneInformation info(model);
    double mass[3] = {u(rng), u(rng), u(rng)};
    const double total = mass[0] + mass[1] + mass[2] + (i % 5 == 0 ? 0.0 : u(rng));
    for (double& m : mass) m /= total;
    const SceneInformation::Split split = info.split(mass);
    ASSERT_EQ(SceneInformation::gain(split), info.gain(mass));
    ASSERT_LE(info.gain(mass), info.gain_bound(split));
  }
}

// The beam (best_viewpoints) takes exact gains only of viewpoints whose bound could rank them:
// the same viewpoints in the same order as ranking every viewpoint's exact rate, on random
// floors, beliefs (with ties and zeros) and widths, with and without a walk table.
TEST(InformationGain, BeamRanksAsTheFullRanking) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::VectorXd gains, all;
  std::vector<double> rate;
  std::vector<int> beam;
  DistancesFrom distances;
  for (int i = 0; i < 3000; ++i) {
    const GridMap map = i % 10 == 0 ? row_of_rooms({"a", "b", "c"}, 40, 20) : random_floor(rng);
    Eigen::VectorXd prior(map.cells());
    for (int c = 0; c < map.cells(); ++c) {
      prior[c] = i % 4 == 0 ? 1.0 : i % 4 == 1 ? (u(rng) < 0.2 ? u(rng) : 0.0) : u(rng);
    }
    if (prior.sum() == 0) prior[0] = 1;
    const CellBelief belief(prior);
    const SceneSensorModel model{
        0.5 + 0.5 * u(rng), 0.2 * u(rng) + 1e-4, 0.5 + u(rng), {u(rng), u(rng)}};
    const SearchContext context{map, belief, model, static_cast<int>(rng() % map.cells()),
                                i % 5 == 0 ? 0.0 : u(rng)};
    const int width = std::vector<int>{0, 1, 3, 8, 20, 1000}[i % 6];
    InformationGainPolicy::best_viewpoints(context, width, gains, rate, distances, beam);
    InformationGainPolicy::information_gains(context, all);
    std::vector<double> exact(static_cast<size_t>(map.cells()));
    for (int c = 0; c < map.cells(); ++c) {
      exact[c] = all[c] / (map.distance(context.robot_cell, c) * context.move_time +
                           context.model.scene_time);
    }
    std::vector<int> full(static_cast<size_t>(map.cells()));
    std::iota(full.begin(), full.end(), 0);
    std::sort(full.begin(), full.end(),
              [&](int a, int b) { return exact[a] > exact[b] || (exact[a] == exact[b] && a < b); });
    full.resize(std::min(full.size(), static_cast<size_t>(width)));
    ASSERT_EQ(beam, full) << "case " << i;
    for (int c : beam) ASSERT_EQ(gains[c], all[c]) << "case " << i;
  }
}

// The pruned scan chooses exactly what the full scan does: 3000 random floors, beliefs
// (smooth, sparse, concentrated, uniform with ties), sensor models and robot cells.
TEST(InformationGain, PruningNeverChangesTheChoice) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  long evaluated = 0, cells = 0;
  for (int i = 0; i < 3000; ++i) {
    const FovWeights fov{u(rng), u(rng)};
    const GridMap map = random_floor(rng);
    Eigen::VectorXd prior(map.cells());
    for (int c = 0; c < map.cells(); ++c) {
      switch (i % 4) {
        case 0:
          prior[c] = u(rng);
          break;
        case 1:
          prior[c] = u(rng) < 0.1 ? u(rng) : 0.0;
          break;
        case 2:
          prior[c] = std::exp(30 * u(rng));
          break;
        default:
          prior[c] = 1.0;
          break;
      }
    }
    if (prior.sum() == 0) prior[0] = 1;
    CellBelief belief(prior);
    const SceneSensorModel model{0.5 + 0.5 * u(rng), 0.2 * u(rng) + 1e-4, 0.5 + u(rng), fov};
    const int robot = static_cast<int>(rng() % map.cells());
    const double move_time = i % 5 == 0 ? 0.0 : u(rng);
    InformationGainPolicy pruned, full(false);
    const SearchContext context{map, belief, model, robot, move_time};
    ASSERT_EQ(pruned.next_scene(context), full.next_scene(context)) << "case " << i;
    EXPECT_EQ(full.last_evaluated(), map.cells());
    evaluated += pruned.last_evaluated();
    cells += map.cells();
  }
  EXPECT_LT(evaluated, cells / 2);  // the pruning does prune
}

// A belief that tracks the rooms keeps their sums and maxima, and so its mode, equal to a
// fresh computation through observations (both answers, sharp and blunt sensors), new priors
// and discards: 300 random floors, 60 updates each.
TEST(CellBelief, TrackedRoomsMatchAFreshComputation) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int floor = 0; floor < 300; ++floor) {
    const GridMap map = random_floor(rng);
    Eigen::VectorXd prior(map.cells());
    for (int c = 0; c < map.cells(); ++c) prior[c] = floor % 3 == 0 ? 1.0 : u(rng);
    CellBelief tracked(prior), plain(prior);
    tracked.track_regions(map.room_first_cells());
    const SceneSensorModel model{0.6 + 0.4 * u(rng), 0.2 * u(rng), 1.0};
    for (int step = 0; step < 60; ++step) {
      const int roll = static_cast<int>(rng() % 20);
      if (roll == 0) {
        for (int c = 0; c < map.cells(); ++c) prior[c] = u(rng);
        tracked.set_prior(prior);
        plain.set_prior(prior);
      } else if (roll == 1) {
        tracked.discard_observations();
        plain.discard_observations();
      } else {
        const auto& fov = map.field_of_view(static_cast<int>(rng() % map.cells()));
        const bool present = u(rng) < 0.2;
        tracked.observe_scene(fov, model, present);
        plain.observe_scene(fov, model, present);
      }
      ASSERT_EQ(tracked.mode(), plain.mode()) << "floor " << floor << ", step " << step;
      for (int r = 0; r < map.rooms(); ++r) {
        double sum = 0, max = 0;
        for (int c : map.cells_of_room(r)) {
          sum += plain.weight(c);
          max = std::max(max, plain.weight(c));
        }
        ASSERT_NEAR(tracked.region_weight(r), sum, 1e-12 * plain.total_weight())
            << "floor " << floor << ", room " << r;
        ASSERT_EQ(tracked.region_max_weight(r), max) << "floor " << floor << ", room " << r;
      }
    }
  }
}

// The tops a belief keeps (CellBelief::track_region_tops) equal a fresh computation through
// the same updates, and a top said to stand apart does; the rooms' maxima, sums and the mode,
// which the tops keep without a fresh search, stay right: priors flat, random, and with peaks a
// rounding apart (which must read as not apart), on 300 random floors, 60 updates each.
TEST(CellBelief, TrackedTopsMatchAFreshComputation) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  long apart = 0, together = 0;
  for (int floor = 0; floor < 300; ++floor) {
    const GridMap map = random_floor(rng);
    Eigen::VectorXd prior(map.cells());
    for (int c = 0; c < map.cells(); ++c) {
      const int kind = floor % 3;
      prior[c] = kind == 0      ? 1.0
                 : kind == 1    ? u(rng)
                 : u(rng) < 0.3 ? 3 + (u(rng) - 0.5) * 4e-12
                                : 1;
    }
    CellBelief tracked(prior), plain(prior);
    tracked.track_regions(map.room_first_cells());
    tracked.track_region_tops();
    const SceneSensorModel model{0.6 + 0.4 * u(rng), 0.2 * u(rng), 1.0};
    for (int step = 0; step < 60; ++step) {
      const int roll = static_cast<int>(rng() % 20);
      if (roll == 0) {
        for (int c = 0; c < map.cells(); ++c) prior[c] = u(rng) < 0.5 ? 1.0 : u(rng);
        tracked.set_prior(prior);
        plain.set_prior(prior);
      } else if (roll == 1) {
        tracked.discard_observations();
        plain.discard_observations();
      } else {
        const auto& fov = map.field_of_view(static_cast<int>(rng() % map.cells()));
        const bool present = u(rng) < 0.2;
        tracked.observe_scene(fov, model, present);
        plain.observe_scene(fov, model, present);
      }
      ASSERT_EQ(tracked.mode(), plain.mode()) << "floor " << floor << ", step " << step;
      const std::span<const uint64_t> bits = tracked.top_bits();
      for (int r = 0; r < map.rooms(); ++r) {
        const double max = tracked.region_max_weight(r);
        double fresh_max = 0, sum = 0;
        for (int c : map.cells_of_room(r)) {
          fresh_max = std::max(fresh_max, plain.weight(c));
          sum += plain.weight(c);
        }
        ASSERT_EQ(max, fresh_max) << "floor " << floor << ", room " << r;
        ASSERT_NEAR(tracked.region_weight(r), sum, 1e-12 * plain.total_weight());
        int count = 0;
        bool clear = true;
        for (int c : map.cells_of_room(r)) {
          const bool top = (bits[static_cast<size_t>(c) / 64] >> (c % 64)) & 1;
          ASSERT_EQ(top, tracked.weight(c) == max) << "floor " << floor << ", cell " << c;
          count += top;
          clear = clear && (top || tracked.weight(c) < max * (1 - CellBelief::kTopGap));
        }
        ASSERT_EQ(tracked.region_top_count(r), count) << "floor " << floor << ", room " << r;
        ASSERT_TRUE(clear || !tracked.region_top_apart(r)) << "floor " << floor << ", room " << r;
        apart += tracked.region_top_apart(r);
        together += !clear;
      }
    }
  }
  EXPECT_GT(apart, 10000);    // the shortcut is there to take
  EXPECT_GT(together, 1000);  // and the near ties that must not take it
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

// The rule the greedy heuristic states, cell by cell with the map's own distances: the most
// probable cell, near ties (1e-12 relative) to the nearer, then to the lower index.
int greedy_by_rule(const GridMap& map, const CellBelief& belief, int robot) {
  int best = 0;
  double best_p = -1;
  for (int c = 0; c < map.cells(); ++c) {
    const double p = belief.probability(c);
    const bool more = p > best_p * (1 + 1e-12);
    const bool tie_nearer =
        !more && p >= best_p * (1 - 1e-12) && map.distance(robot, c) < map.distance(robot, best);
    if (more || tie_nearer) {
      best_p = std::max(p, best_p);
      best = c;
    }
  }
  return best;
}

// The scan skips whole rooms by their largest cell and their distance, and with the rooms'
// tops reads a room's top alone: on random floors, beliefs flat, with exact and near ties, and
// after scenes (which the rooms' maxima follow), it must choose as the rule does from every
// start.
TEST(Greedy, SkippingRoomsChoosesAsTheCellByCellRule) {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const SceneSensorModel model;
  int checked = 0, ties = 0;
  for (int floor = 0; floor < 150; ++floor) {
    const GridMap map = random_floor(rng);
    Eigen::VectorXd prior = Eigen::VectorXd::Constant(map.cells(), 1.0);
    const int kind = floor % 3;  // flat; a few equal peaks; peaks a rounding apart
    for (int c = 0; c < map.cells() && kind > 0; ++c) {
      if (u(rng) < 0.2) prior[c] = kind == 1 ? 3.0 : 3.0 * (1 + (u(rng) - 0.5) * 4e-12);
    }
    CellBelief tracked(prior), plain(prior), topped(prior);
    tracked.track_regions(map.room_first_cells());
    topped.track_regions(map.room_first_cells());
    topped.track_region_tops();
    GreedyPolicy greedy;
    for (int scene = 0; scene < 6; ++scene) {
      for (int robot = 0; robot < map.cells(); ++robot) {
        const int rule = greedy_by_rule(map, plain, robot);
        ASSERT_EQ(greedy.next_scene({map, tracked, model, robot, 1.0}), rule)
            << "floor " << floor << ", scene " << scene << ", robot " << robot;
        ASSERT_EQ(greedy.next_scene({map, plain, model, robot, 1.0}), rule);
        ASSERT_EQ(greedy.next_scene({map, topped, model, robot, 1.0}), rule)
            << "floor " << floor << ", scene " << scene << ", robot " << robot;
        ties += map.distance(robot, rule) > 0 &&
                plain.probability(rule) == plain.probability(plain.mode());
        ++checked;
      }
      const int viewpoint = static_cast<int>(u(rng) * map.cells());
      const bool present = u(rng) < 0.3;
      tracked.observe_scene(map.field_of_view(viewpoint), model, present);
      plain.observe_scene(map.field_of_view(viewpoint), model, present);
      topped.observe_scene(map.field_of_view(viewpoint), model, present);
    }
  }
  EXPECT_GT(checked, 10000);
  EXPECT_GT(ties, 1000);  // decisions that a tie broken by distance settled
}

// Past the walk table's size the choice walks by the door table instead: the same rule.
TEST(Greedy, WithoutTheWalkTableChoosesAsTheCellByCellRule) {
  const GridMap map = row_of_rooms({"a", "b", "c", "d", "e", "f", "g", "h", "i"}, 16, 16);
  ASSERT_EQ(map.walk_table(), nullptr);
  std::mt19937_64 rng(29);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const SceneSensorModel model;
  Eigen::VectorXd prior = Eigen::VectorXd::Constant(map.cells(), 1.0);
  for (int c = 0; c < map.cells(); ++c)
    if (u(rng) < 0.01) prior[c] = 3.0 * (1 + (u(rng) - 0.5) * 4e-12);
  CellBelief tracked(prior), plain(prior);
  tracked.track_regions(map.room_first_cells());
  GreedyPolicy greedy;
  for (int scene = 0; scene < 40; ++scene) {
    for (int k = 0; k < 10; ++k) {
      const int robot = static_cast<int>(u(rng) * map.cells());
      const int rule = greedy_by_rule(map, plain, robot);
      ASSERT_EQ(greedy.next_scene({map, tracked, model, robot, 1.0}), rule) << "scene " << scene;
      ASSERT_EQ(greedy.next_scene({map, plain, model, robot, 1.0}), rule) << "scene " << scene;
    }
    const int viewpoint = greedy_by_rule(map, plain, static_cast<int>(u(rng) * map.cells()));
    const bool present = u(rng) < 0.2;
    tracked.observe_scene(map.field_of_view(viewpoint), model, present);
    plain.observe_scene(map.field_of_view(viewpoint), model, present);
  }
}

}  // namespace
}  // namespace aspomdp
