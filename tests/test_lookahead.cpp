// The horizon planner (core/search/lookahead_policy.hpp): hand-computed two-cell cases, the
// one-step policy at H = 1, and a brute force over every contingent plan on small floors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <random>

#include "core/search/kernel_policy.hpp"
#include "core/search/lookahead_policy.hpp"
#include "core/search/one_step_policy.hpp"
#include "tests/random_floor.hpp"
#include "tests/test_support.hpp"

namespace aspomdp {
namespace {

using testing::random_floor;

double binary_entropy(double p) {
  return -(p > 0 ? p * std::log(p) : 0) - (p < 1 ? (1 - p) * std::log(1 - p) : 0);
}

// Two one-cell rooms side by side: each scene sees exactly its own cell, and walking to the
// other costs one cell. Sensor tp = 0.8, fp = 0.05; scene time 1, move time 1; the robot in
// cell 0; b = (0.3, 0.7). h is the binary entropy in nats.
//
// One scene at cell a: I = h(P(z+)) - b_a h(tp) - (1 - b_a) h(fp).
//   a = 0: P(z+) = 0.3·0.8 + 0.7·0.05 = 0.275, I = 0.299087379950623, time 1 -> rate 0.29909;
//   a = 1: P(z+) = 0.7·0.8 + 0.3·0.05 = 0.575, I = 0.272018339250290, time 2 -> rate 0.13601.
// So at H = 1 the robot looks at its own cell, at rate 0.299087379950623.
//
// H = 2, first a = 0. After "present" b = (0.872727, 0.127273): a second look at cell 0 gains
// 0.144983192721833 in time 1, at cell 1 0.177805580520096 in time 2. After "absent"
// b = (0.082759, 0.917241): cell 0 gains 0.127320254963089 (time 1), cell 1 0.099791227884325
// (time 2). Of the eight contingent plans the best ratio is "look at 0 twice":
//   E[I] = 0.299087 + 0.275·0.144983 + 0.725·0.127320 = 0.431264942797368, E[time] = 2,
//   rate 0.215632471398684.
// First a = 1 (time 2): after "present" b = (0.026087, 0.973913) staying gains 0.033830014845058
// in time 1, after "absent" b = (0.670588, 0.329412) staying gains 0.310391182222753 (walking
// back is worse at that rate either way), so E[I] = 0.272018 + 0.575·0.033830 + 0.425·0.310391
// = 0.423386850230868 and E[time] = 3.
// These were computed by a separate brute force over all plans (Python, maximising the ratio
// directly rather than by Dinkelbach's method).
struct TwoCells {
  GridMap map = row_of_rooms({"a", "b"}, 1, 1);
  CellBelief belief{Eigen::Vector2d(0.3, 0.7)};
  SceneSensorModel model{0.8, 0.05, 1.0};
  SearchContext context{map, belief, model, 0, 1.0};
};

TEST(Lookahead, TwoCellsHorizonOne) {
  TwoCells t;
  LookaheadPolicy policy(1, 2);
  EXPECT_EQ(policy.next_scene(t.context), 0);
  EXPECT_NEAR(policy.last_rate(), 0.299087379950623, 1e-12);
  ASSERT_EQ(policy.last_first_actions().size(), 2u);
  const auto& stay = policy.last_first_actions()[0];
  const auto& walk = policy.last_first_actions()[1];
  EXPECT_EQ(stay.cell, 0);
  EXPECT_NEAR(stay.information, 0.299087379950623, 1e-12);
  EXPECT_DOUBLE_EQ(stay.time, 1.0);
  EXPECT_EQ(walk.cell, 1);
  EXPECT_NEAR(walk.information, 0.272018339250290, 1e-12);
  EXPECT_DOUBLE_EQ(walk.time, 2.0);
}

TEST(Lookahead, TwoCellsHorizonTwo) {
  TwoCells t;
  LookaheadPolicy policy(2, 2);
  EXPECT_EQ(policy.next_scene(t.context), 0);
  EXPECT_NEAR(policy.last_rate(), 0.215632471398684, 1e-12);
  const auto& stay = policy.last_first_actions()[0];
  const auto& walk = policy.last_first_actions()[1];
  EXPECT_NEAR(stay.information, 0.431264942797368, 1e-12);
  EXPECT_NEAR(stay.time, 2.0, 1e-12);
  EXPECT_NEAR(stay.value, 0.0, 1e-12);  // the chosen plan's E[I] - rate E[time]
  EXPECT_NEAR(walk.information, 0.423386850230868, 1e-12);
  EXPECT_NEAR(walk.time, 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(walk.first_time, 2.0);
}

struct RandomCase {
  GridMap map;
  CellBelief belief;
  SceneSensorModel model;
  int robot;
  double move_time;
  SearchContext context() const { return {map, belief, model, robot, move_time}; }
};

RandomCase random_case(std::mt19937_64& rng, int i) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const FovWeights fov{u(rng), u(rng)};
  GridMap map = random_floor(rng);
  Eigen::VectorXd prior(map.cells());
  for (int c = 0; c < map.cells(); ++c) prior[c] = i % 2 ? u(rng) : std::exp(8 * u(rng));
  CellBelief belief(prior);
  const SceneSensorModel model{0.5 + 0.5 * u(rng), 0.2 * u(rng) + 1e-3, 0.5 + u(rng), fov};
  const int robot = static_cast<int>(rng() % map.cells());
  return {std::move(map), std::move(belief), model, robot, u(rng)};
}

// At H = 1 the plan is one scene and its ratio is the one-step policy's value: the chosen
// viewpoint's value equals the best one (to rounding; exact ties may fall either way).
TEST(Lookahead, HorizonOneIsTheOneStepPolicy) {
  std::mt19937_64 rng(21);
  for (int i = 0; i < 300; ++i) {
    const RandomCase c = random_case(rng, i);
    InformationGainPolicy one_step(false);
    LookaheadPolicy lookahead(1, i % 2 ? 3 : 1000);
    const int a = one_step.next_scene(c.context()), b = lookahead.next_scene(c.context());
    Eigen::VectorXd gains;
    InformationGainPolicy::information_gains(c.context(), gains);
    auto rate = [&](int cell) {
      return gains[cell] / (c.map.distance(c.robot, cell) * c.move_time + c.model.scene_time);
    };
    EXPECT_NEAR(rate(b), rate(a), 1e-12 * rate(a)) << "case " << i;
    EXPECT_NEAR(lookahead.last_rate(), rate(a), 1e-12 * rate(a)) << "case " << i;
  }
}

// On floors of at most 8 cells with the full width, the planner's ratio equals the best
// E[I] / E[time] over every contingent two-scene plan (N first scenes times N^2 replies),
// enumerated here without Dinkelbach's method; the beliefs are formed explicitly.
TEST(Lookahead, ExactOnSmallFloorsAgainstEveryPlan) {
  std::mt19937_64 rng(5);
  int checked = 0;
  for (int i = 0; checked < 150; ++i) {
    ASSERT_LT(i, 20000) << "too few small cases";
    const RandomCase c = random_case(rng, i);
    const int n = c.map.cells();
    if (n > 8) continue;
    ++checked;
    auto likelihood = [&](int viewpoint, int cell, bool present) {
      for (const FovCell& f : c.map.field_of_view(viewpoint)) {
        if (f.cell == cell) return c.model.likelihood_in_ring(f.ring, present);
      }
      return c.model.outside_likelihood(present);
    };
    auto scene = [&](const std::vector<double>& b, int a, double& p_present) {  // information
      p_present = 0;
      double given = 0;
      for (int x = 0; x < n; ++x) {
        p_present += b[x] * likelihood(a, x, true);
        given += b[x] * binary_entropy(likelihood(a, x, true));
      }
      return binary_entropy(p_present) - given;
    };
    auto time = [&](int from, int to) {
      return c.map.distance(from, to) * c.move_time + c.model.scene_time;
    };
    std::vector<double> b(n);
    for (int x = 0; x < n; ++x) b[x] = c.belief.probability(x);
    double best = -1;
    for (int a = 0; a < n; ++a) {
      double p = 0;
      const double first = scene(b, a, p);
      // After each answer the reply is chosen from all n: enumerate both replies.
      std::vector<double> info[2], times[2], weight(2);
      for (int z = 0; z < 2; ++z) {
        std::vector<double> post(n);
        double sum = 0;
        for (int x = 0; x < n; ++x) sum += post[x] = b[x] * likelihood(a, x, z == 1);
        weight[z] = z == 1 ? p : 1 - p;
        for (int r = 0; r < n; ++r) {
          double unused = 0;
          std::vector<double> normalised(n);
          for (int x = 0; x < n; ++x) normalised[x] = sum > 0 ? post[x] / sum : 0;
          info[z].push_back(sum > 0 ? scene(normalised, r, unused) : 0);
          times[z].push_back(time(a, r));
        }
      }
      for (int r1 = 0; r1 < n; ++r1) {
        for (int r0 = 0; r0 < n; ++r0) {
          const double ei = first + weight[1] * info[1][r1] + weight[0] * info[0][r0];
          const double et = time(c.robot, a) + weight[1] * times[1][r1] + weight[0] * times[0][r0];
          best = std::max(best, ei / et);
        }
      }
    }
    LookaheadPolicy policy(2, 1000);
    policy.next_scene(c.context());
    EXPECT_NEAR(policy.last_rate(), best, 1e-11 * best) << "case " << i;
  }
}

// The beam's plans are a subset of the full width's, so it never finds a higher rate. Cases are
// drawn until 40 small enough for the full width qualify, and the beam must cut some plan that
// mattered: were it as wide as the full search, the bound would hold trivially.
TEST(Lookahead, ANarrowerBeamNeverPlansAHigherRate) {
  std::mt19937_64 rng(8);
  int checked = 0, cut = 0;
  for (int i = 0; checked < 40; ++i) {
    ASSERT_LT(i, 2000) << "too few small cases";
    const RandomCase c = random_case(rng, i);
    if (c.map.cells() > 16) continue;  // the full width is (2N)^(H-1) nodes
    ++checked;
    for (int h = 1; h <= 3; ++h) {
      LookaheadPolicy full(h, 1000), narrow(h, 3);
      full.next_scene(c.context());
      narrow.next_scene(c.context());
      EXPECT_LE(narrow.last_rate(), full.last_rate() * (1 + 1e-12)) << "case " << i << " H " << h;
      cut += narrow.last_rate() < full.last_rate() * (1 - 1e-9);
    }
  }
  EXPECT_GT(cut, 0);
}

// The planner takes a leaf's gains only where their bounds could change its choice: the same
// choice, rate and first-action plans, to the last bit, as taking every gain of the tree, for
// horizons 1 to 3 and beams of 3, 8 and every cell. The beliefs are a search's: a prior flat
// within rooms (as the KB's), or smooth, then up to 12 scenes at random viewpoints answered
// by the model for a random target. Flat rooms give exact ties between mirrored viewpoints,
// and such beliefs give gains closer than the bounds' slack (3e-5 nats), which the bounds
// cannot settle. Such a leaf is about one in 5 000 (the office ablation meets thousands a run),
// and few of them reach the root's plans: 3000 cases are needed for taking only the largest
// bound's gain to fail here.
TEST(Lookahead, PruningTheLeavesChangesNothing) {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 3000; ++i) {
    const RandomCase r = random_case(rng, i);
    const GridMap map = i % 2 ? row_of_rooms({"a", "b", "c"}, 5, 5) : random_floor(rng);
    Eigen::VectorXd prior(map.cells());
    std::vector<double> room(static_cast<size_t>(map.rooms()));
    for (double& w : room) w = u(rng) < 0.3 ? 0.0 : u(rng);
    room[0] += 0.1;
    for (int c = 0; c < map.cells(); ++c)
      prior[c] = i % 3 == 2 ? u(rng) : room[static_cast<size_t>(map.room_of(c))];
    CellBelief belief(prior);
    const int target = static_cast<int>(rng() % map.cells());
    const int scenes = static_cast<int>(rng() % 13);
    for (int s = 0; s < scenes; ++s) {
      const int viewpoint = static_cast<int>(rng() % map.cells());
      const int ring = map.ring_in_view(viewpoint, target);
      const double p =
          ring < 0 ? r.model.false_positive : r.model.p_present(r.model.visibility.of_ring(ring));
      belief.observe_scene(map.field_of_view(viewpoint), r.model, u(rng) < p);
    }
    const int robot = static_cast<int>(rng() % map.cells());
    const SearchContext context{map, belief, r.model, robot, i % 5 == 0 ? 0.0 : r.move_time};
    const int width = std::vector<int>{3, 8, 1000}[i % 3];
    if (width == 1000 && map.cells() > 12) continue;
    for (int h = 1; h <= 3; ++h) {
      LookaheadPolicy pruned(h, width), full(h, width, nullptr, false);
      ASSERT_EQ(pruned.next_scene(context), full.next_scene(context)) << "case " << i << " H " << h;
      ASSERT_EQ(pruned.last_rate(), full.last_rate()) << "case " << i << " H " << h;
      const auto& p = pruned.last_first_actions();
      const auto& f = full.last_first_actions();
      ASSERT_EQ(p.size(), f.size());
      for (size_t a = 0; a < p.size(); ++a) {
        ASSERT_EQ(p[a].cell, f[a].cell);
        ASSERT_EQ(p[a].information, f[a].information) << "case " << i << " H " << h;
        ASSERT_EQ(p[a].time, f[a].time) << "case " << i << " H " << h;
        ASSERT_EQ(p[a].value, f[a].value) << "case " << i << " H " << h;
      }
    }
  }
}

TEST(Lookahead, RejectsBadSettings) {
  EXPECT_THROW(LookaheadPolicy(0, 4), std::invalid_argument);
  EXPECT_THROW(LookaheadPolicy(5, 4), std::invalid_argument);
  EXPECT_THROW(LookaheadPolicy(2, 0), std::invalid_argument);
}

// The kernel's orbits: the eight symmetries of the square map an offset onto its own orbit,
// and the orbits of radius 3 are the 10 pairs a >= b >= 0.
TEST(PolicyKernel, OrbitsAreTheSquaresSymmetryClasses) {
  EXPECT_EQ(PolicyKernel::orbits(3), 10);
  for (int dx = -3; dx <= 3; ++dx) {
    for (int dy = -3; dy <= 3; ++dy) {
      const int o = PolicyKernel::orbit(dx, dy);
      EXPECT_LT(o, 10);
      for (auto [x, y] : {std::pair{-dx, dy}, {dx, -dy}, {dy, dx}, {-dy, -dx}})
        EXPECT_EQ(PolicyKernel::orbit(x, y), o);
    }
  }
  EXPECT_EQ(PolicyKernel::orbit(0, 0), 0);
  EXPECT_EQ(PolicyKernel::orbit(1, 0), 1);
  EXPECT_EQ(PolicyKernel::orbit(1, 1), 2);
  EXPECT_EQ(PolicyKernel::orbit(-3, 2), 8);
}

// Scores are the kernel convolved with the posterior inside each room: checked by hand on a
// 3 x 2 room, and rotating a square room's belief rotates its scores.
TEST(PolicyKernel, ScoresConvolveTheBeliefWithinTheRoom) {
  PolicyKernel kernel;
  kernel.radius = 2;
  kernel.weights = {1.0, 0.5, 0.25, 0.125, 0.0625, 0.03125};
  const GridMap map = row_of_rooms({"a", "b"}, 3, 2);  // cells 0-5 room a, 6-11 room b
  Eigen::VectorXd prior = Eigen::VectorXd::Zero(map.cells());
  prior[0] = 1;  // (0,0) of room a
  prior[4] = 3;  // (1,1) of room a
  prior[6] = 4;  // (0,0) of room b: no other room's viewpoint may count it
  const CellBelief belief(prior);
  const SceneSensorModel model;
  Eigen::VectorXd scores;
  KernelPolicy::scores({map, belief, model, 0, 1.0}, kernel, scores);
  // Viewpoint (2,0) of room a: (0,0) is offset (-2,0), orbit 3; (1,1) is (-1,1), orbit 2.
  EXPECT_NEAR(scores[2], (1 * 0.125 + 3 * 0.25) / 8, 1e-15);
  // Viewpoint (0,0) of room b sees only its own cell: weight 1.
  EXPECT_NEAR(scores[6], 4.0 / 8, 1e-15);
  EXPECT_NEAR(scores[8], 4 * 0.125 / 8, 1e-15);  // (2,0) of room b: offset (-2,0)

  const GridMap square = row_of_rooms({"s"}, 5, 5);
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::VectorXd weights(25), rotated(25);
  for (int c = 0; c < 25; ++c) weights[c] = u(rng);
  for (int x = 0; x < 5; ++x) {
    for (int y = 0; y < 5; ++y) rotated[square.cell_at(4 - y, x)] = weights[square.cell_at(x, y)];
  }
  const CellBelief a(weights), b(rotated);
  Eigen::VectorXd sa, sb;
  KernelPolicy::scores({square, a, model, 0, 1.0}, kernel, sa);
  KernelPolicy::scores({square, b, model, 0, 1.0}, kernel, sb);
  for (int x = 0; x < 5; ++x) {
    for (int y = 0; y < 5; ++y)
      EXPECT_NEAR(sb[square.cell_at(4 - y, x)], sa[square.cell_at(x, y)], 1e-14);
  }
}

// The scores are the window's sum in for_each_in_window's order (rows, then columns), each
// weight its orbit's: bit for bit, for radii 0 to 3 (1 and 2 unrolled, 0 and 3 not) on random
// floors and beliefs.
TEST(PolicyKernel, ScoresAreTheWindowSumsInOrder) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const SceneSensorModel model;
  for (int i = 0; i < 200; ++i) {
    const GridMap map = random_floor(rng);
    Eigen::VectorXd prior(map.cells());
    for (int c = 0; c < map.cells(); ++c) prior[c] = u(rng) < 0.2 ? 0.0 : std::exp(4 * u(rng));
    prior[0] += 1;
    const CellBelief belief(prior);
    PolicyKernel kernel;
    kernel.radius = i % 4;
    for (int o = 0; o < PolicyKernel::orbits(kernel.radius); ++o)
      kernel.weights.push_back(u(rng) - 0.3);
    Eigen::VectorXd scores;
    KernelPolicy::scores({map, belief, model, 0, 1.0}, kernel, scores);
    for (int c = 0; c < map.cells(); ++c) {
      const RoomRect& rect = map.room(map.room_of(c));
      double s = 0;
      for (int y = rect.y; y < rect.y + rect.height; ++y) {
        for (int x = rect.x; x < rect.x + rect.width; ++x) {
          const int dx = x - map.cell_x(c), dy = y - map.cell_y(c);
          if (std::abs(dx) > kernel.radius || std::abs(dy) > kernel.radius) continue;
          s += kernel.weights[PolicyKernel::orbit(dx, dy)] * belief.weight(map.cell_at(x, y));
        }
      }
      ASSERT_EQ(scores[c], s * (1 / belief.total_weight())) << "case " << i << " cell " << c;
    }
  }
}

TEST(PolicyKernel, FileErrorsNameTheProblem) {
  auto problem = [](const std::string& text) {
    try {
      PolicyKernel::from_json(nlohmann::json::parse(text), "k.json");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(problem(R"({"radius": 1, "weights": [1, 0.5, 0.2]})"), "(accepted)");
  EXPECT_EQ(problem(R"({"radius": 1, "weights": [1, 0.5]})"),
            "k.json: radius 1 needs 3 weights, one per orbit; got 2");
  EXPECT_EQ(problem(R"({"weights": [1]})"), "k.json: \"radius\" must be an integer");
  EXPECT_EQ(problem(R"({"radius": 0, "weights": ["x"]})"),
            "k.json: \"weights\" must be finite numbers");
  EXPECT_EQ(problem(R"([1])"), "k.json: a policy kernel must be a JSON object");
}

// The fit on a small sample: the kernel takes the planner's choice (or one of equal value) on
// a stated share of held-out beliefs. The shipped kernel (4 000 beliefs) reaches 80 % there,
// against the one-step policy's 84 %; with 400 beliefs the share is noisier, so the bound is
// 0.7, more than four standard errors (sqrt(0.8 0.2 / 400) = 0.02) below 0.8. A kernel of
// zeros would take cell 0 every time (under 1 in 25 of the choices); the least-squares fit of
// the planner's values this replaced reached 0.68.
TEST(PolicyKernel, TheFittedKernelTakesThePlannersChoiceOnHeldOutBeliefs) {
  KernelTraining training;
  training.model = {0.9, 0.02, 1.7, {0.46, 0.08}};
  training.beliefs = 400;
  const KernelFit fit = fit_policy_kernel(training);
  ASSERT_EQ(fit.kernel.weights.size(), 3u);
  EXPECT_GT(fit.kernel.weights[0], fit.kernel.weights[1]);  // the centre is seen best
  EXPECT_GT(fit.kernel.weights[1], 0.0);
  EXPECT_GT(fit.held_out_agreement, 0.7);
  EXPECT_GT(fit.held_out_value_share, 0.95);
  EXPECT_GT(fit.log_likelihood, std::log(1.0 / 25));  // better than chance
}

// The shipped kernel is what its recorded command produces: the command is run again (from
// the source folder, into a temporary file) and gives the same weights, bit for bit.
TEST(PolicyKernel, TheBuiltInKernelIsWhatItsRecordedCommandLearns) {
  const PolicyKernel& shipped = default_policy_kernel();
  std::string command = shipped.provenance.value("command", std::string());
  ASSERT_EQ(command.rfind("aspomdp learn-kernel ", 0), 0u) << command;
  const auto out = testing::temp_dir("kernel") / "kernel.json";
  command = command.substr(0, command.find(" --out ")) + " --out " + out.string();
  command = "cd " + testing::source_dir().string() + " && " + ASPOMDP_CLI +
            command.substr(std::string("aspomdp").size());
  ASSERT_EQ(std::system((command + " > /dev/null").c_str()), 0) << command;
  std::ifstream in(out);
  const PolicyKernel learned = PolicyKernel::from_json(nlohmann::json::parse(in), out.string());
  EXPECT_EQ(learned.radius, shipped.radius);
  EXPECT_EQ(learned.weights, shipped.weights);
}

}  // namespace
}  // namespace aspomdp
