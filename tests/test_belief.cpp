// The cell belief of §III-C2: Eq. (6) observation likelihood, Eq. (7) posterior.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/search/belief.hpp"

namespace aspomdp {
namespace {

std::vector<FovCell> cells(std::initializer_list<int> list) {
  std::vector<FovCell> out;
  for (int c : list) out.push_back({c, 0});
  return out;
}

// Four cells, uniform prior. The scene covers cells 0 and 1 with likelihoods 0.9 and 0.6 for a
// "present" observation; outside, 0.1. By hand: unnormalised 0.25 * (0.9, 0.6, 0.1, 0.1),
// sum 0.425, so b = (0.9, 0.6, 0.1, 0.1) / 1.7.
TEST(Belief, FourCellsOneObservation) {
  CellBelief b(Eigen::Vector4d::Constant(0.25));
  const double inside[] = {0.9, 0.6};
  b.observe(cells({0, 1}), inside, 0.1);
  const double expected[] = {0.9 / 1.7, 0.6 / 1.7, 0.1 / 1.7, 0.1 / 1.7};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(b.probability(i), expected[i], 1e-15) << i;
  EXPECT_EQ(b.mode(), 0);
  // Entropy by hand: -sum p log p of the four values above.
  double h = 0;
  for (double p : expected) h -= p * std::log(p);
  EXPECT_NEAR(b.entropy(), h, 1e-14);
}

// Nine cells (a 3x3 room), prior (0.3 on cell 4, 0.7/8 elsewhere). Two scenes:
// "absent" at {4} with inside 0.2, outside 0.95; then "present" at {0, 1, 3, 4} with inside
// 0.8 and outside 0.05. b^O by hand: cell 4: 0.2 * 0.8 = 0.16; cells 0, 1, 3: 0.95 * 0.8 = 0.76;
// the other five: 0.95 * 0.05 = 0.0475. Posterior ∝ b^O · b^KB (Eq. 7).
TEST(Belief, NineCellsTwoObservationsAndANewPrior) {
  Eigen::VectorXd prior = Eigen::VectorXd::Constant(9, 0.7 / 8);
  prior[4] = 0.3;
  CellBelief b(prior);
  const double absent[] = {0.2};
  b.observe(cells({4}), absent, 0.95);
  const double present[] = {0.8, 0.8, 0.8, 0.8};
  b.observe(cells({0, 1, 3, 4}), present, 0.05);

  std::vector<double> likelihood(9, 0.0475);
  likelihood[0] = likelihood[1] = likelihood[3] = 0.76;
  likelihood[4] = 0.16;
  double sum = 0;
  for (int i = 0; i < 9; ++i) sum += likelihood[i] * prior[i];
  for (int i = 0; i < 9; ++i)
    EXPECT_NEAR(b.probability(i), likelihood[i] * prior[i] / sum, 1e-14) << i;
  // The relative likelihood is b^O up to the global scale.
  const Eigen::VectorXd relative = b.relative_likelihood();
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(relative[i], likelihood[i] / 0.76, 1e-14) << i;

  // Eq. (7): a new KB prior reuses every observation.
  Eigen::VectorXd new_prior = Eigen::VectorXd::Constant(9, 1.0 / 9);
  b.set_prior(new_prior);
  double uniform_sum = 0;
  for (double l : likelihood) uniform_sum += l;
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(b.probability(i), likelihood[i] / uniform_sum, 1e-14);
  // Discard: back to the prior alone.
  b.discard_observations();
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(b.probability(i), 1.0 / 9, 1e-15);
}

// Under long random sequences, the O(|fov|) update must agree with recomputing
// prior .* prod(likelihoods) from scratch in log space, stay normalised and non-negative.
TEST(Belief, LongRandomSequencesMatchTheDirectProduct) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n = 60;
  Eigen::VectorXd prior(n);
  for (int i = 0; i < n; ++i) prior[i] = 0.05 + u(rng);
  CellBelief b(prior);
  std::vector<double> log_weight(n);
  for (int i = 0; i < n; ++i) log_weight[i] = std::log(prior[i] / prior.sum());
  for (int step = 0; step < 3000; ++step) {
    const int centre = static_cast<int>(rng() % (n - 3));
    std::vector<FovCell> fov = cells({centre, centre + 1, centre + 2});
    const double inside[] = {0.02 + 0.9 * u(rng), 0.02 + 0.9 * u(rng), 0.02 + 0.9 * u(rng)};
    const double outside = 0.02 + 0.9 * u(rng);
    b.observe(fov, inside, outside);
    for (int i = 0; i < n; ++i) {
      const bool in = i >= centre && i <= centre + 2;
      log_weight[i] += std::log(in ? inside[i - centre] : outside);
    }
    if (step % 500 == 499) {
      const double max = *std::max_element(log_weight.begin(), log_weight.end());
      double sum = 0;
      for (double lw : log_weight) sum += std::exp(lw - max);
      double total = 0;
      for (int i = 0; i < n; ++i) {
        const double expected = std::exp(log_weight[i] - max) / sum;
        const double p = b.probability(i);
        ASSERT_GE(p, 0.0);
        // 3000 multiplications each with relative error ~1e-16: agreement to 1e-9 relative
        // (plus an absolute floor for tiny probabilities) leaves ample room.
        ASSERT_NEAR(p, expected, 1e-9 * expected + 1e-300) << "step " << step << " cell " << i;
        total += p;
      }
      ASSERT_NEAR(total, 1.0, 1e-9);
    }
  }
}

TEST(Belief, SceneObservationUsesTheSensorModel) {
  // P(present | visibility v) = fp + (tp - fp) v: with tp 0.9, fp 0.1, v = 0.5 gives 0.5.
  // Cell 1 is an edge neighbour (ring 1) of visibility 0.5.
  SceneSensorModel model{.true_positive = 0.9,
                         .false_positive = 0.1,
                         .scene_time = 1.0,
                         .visibility = {.edge = 0.5, .diagonal = 0.25}};
  EXPECT_DOUBLE_EQ(model.p_present(0.5), 0.5);
  CellBelief b(Eigen::Vector3d::Constant(1.0 / 3));
  const std::vector<FovCell> fov = {{0, 0}, {1, 1}};
  b.observe_scene(fov, model, /*present=*/false);
  // Absent: likelihoods 0.1, 0.5, 0.9 -> posterior (0.1, 0.5, 0.9) / 1.5.
  EXPECT_NEAR(b.probability(0), 0.1 / 1.5, 1e-15);
  EXPECT_NEAR(b.probability(1), 0.5 / 1.5, 1e-15);
  EXPECT_NEAR(b.probability(2), 0.9 / 1.5, 1e-15);
  EXPECT_NEAR(b.total_in(fov), 0.6 / 1.5, 1e-15);
}

TEST(Belief, PerfectSensorRulesOutEverythingElse) {
  CellBelief b(Eigen::Vector4d::Constant(0.25));
  const double inside[] = {1.0};
  b.observe(cells({2}), inside, 0.0);
  EXPECT_EQ(b.probability(2), 1.0);
  EXPECT_EQ(b.probability(0), 0.0);
}

TEST(Belief, BadPriorsAreRejected) {
  EXPECT_THROW(CellBelief(Eigen::Vector2d(0.0, 0.0)), std::invalid_argument);
  EXPECT_THROW(CellBelief(Eigen::Vector2d(-1.0, 2.0)), std::invalid_argument);
  CellBelief b(Eigen::Vector2d(0.5, 0.5));
  EXPECT_THROW(b.set_prior(Eigen::Vector3d::Constant(1.0)), std::invalid_argument);
}

}  // namespace
}  // namespace aspomdp
