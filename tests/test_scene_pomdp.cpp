// The SP-POMDP of §III-B: LL grid value iteration against hand arithmetic and an independent
// brute-force expectimax, LL and HL exact confusions against Monte Carlo, sanity cases, and
// bad-model rejection.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/scene/scene_pomdp.hpp"

namespace aspomdp {
namespace {

using Kind = LowLevelAction::Kind;

// Three operators of increasing reliability and cost, like colour / shape / feature matching.
// From p = 0.5 its LL runs take 2 to 8 applications (mostly colour, sometimes shape), which makes
// the confusion and Monte Carlo tests non-trivial.
LowLevelModel three_operators(int horizon = 8, int grid_points = 2001) {
  LowLevelModel m;
  m.operators = {
      {"colour", 1.0, 0.85, 0.20}, {"shape", 2.0, 0.90, 0.10}, {"sift", 4.0, 0.97, 0.05}};
  m.horizon = horizon;
  m.grid_points = grid_points;
  return m;
}

// A variant whose policy uses every action somewhere on [0, 1] (sift near 0.5, shape beside
// it, colour nearer the answers), so comparisons of actions exercise all of them.
LowLevelModel every_action_used(int horizon = 8, int grid_points = 2001) {
  LowLevelModel m = three_operators(horizon, grid_points);
  m.operators = {
      {"colour", 1.0, 0.80, 0.25}, {"shape", 2.0, 0.90, 0.10}, {"sift", 3.5, 0.97, 0.03}};
  return m;
}

// ---- an independent exact solver: recursive expectimax over observation sequences, no grid --

struct Candidate {
  LowLevelAction action;
  double value;
};

double brute_force_value(const LowLevelModel& m, double p, int steps_left);

// Every first action's exact value at p (answers first, then operators in index order).
std::vector<Candidate> brute_force_candidates(const LowLevelModel& m, double p, int steps_left) {
  std::vector<Candidate> out = {
      {{Kind::answer_target, -1}, p * m.reward_correct + (1 - p) * m.reward_wrong},
      {{Kind::answer_not_target, -1}, (1 - p) * m.reward_correct + p * m.reward_wrong}};
  if (steps_left == 0) return out;
  for (size_t k = 0; k < m.operators.size(); ++k) {
    const VisualOperator& op = m.operators[k];
    const double yes = p * op.p_yes_target + (1 - p) * op.p_yes_other;
    double q = -m.time_cost * op.time;
    if (yes > 0) q += yes * brute_force_value(m, p * op.p_yes_target / yes, steps_left - 1);
    if (yes < 1)
      q += (1 - yes) * brute_force_value(m, p * (1 - op.p_yes_target) / (1 - yes), steps_left - 1);
    out.push_back({{Kind::apply_operator, static_cast<int>(k)}, q});
  }
  return out;
}

double brute_force_value(const LowLevelModel& m, double p, int steps_left) {
  double best = -1e300;
  for (const Candidate& c : brute_force_candidates(m, p, steps_left))
    best = std::max(best, c.value);
  return best;
}

bool same(const LowLevelAction& a, const LowLevelAction& b) {
  return a.kind == b.kind &&
         (a.kind != Kind::apply_operator || a.operator_index == b.operator_index);
}

// Per-level linear-interpolation error bound. V_h is convex and piecewise linear with slopes
// alpha_target - alpha_other, each alpha within [reward_wrong - time_cost*h*max_time,
// reward_correct], so |slope| <= S = (reward_correct - reward_wrong) + time_cost*h*max_time.
// Interpolating a convex function over a cell of width D errs by at most (slope change)*D/4
// <= 2S*D/4 = S*D/2. A backup averages its successors' errors (the P(o) sum to 1), so grid
// values of V_h are off by <= h*e, and interpolating them off-grid adds one more e.
double interpolation_error_per_level(const LowLevelModel& m, int steps_left) {
  double max_time = 0;
  for (const VisualOperator& op : m.operators) max_time = std::max(max_time, op.time);
  const double slope = (m.reward_correct - m.reward_wrong) + m.time_cost * steps_left * max_time;
  return slope / (m.grid_points - 1) / 2;
}

// ---- Monte Carlo helpers --------------------------------------------------------------------

struct Sample {
  double sum = 0, sum_squares = 0;
  int n = 0;
  void add(double x) {
    sum += x;
    sum_squares += x * x;
    ++n;
  }
  double mean() const { return sum / n; }
  double sd() const { return std::sqrt(std::max(0.0, sum_squares / n - mean() * mean())); }
};

// A sample mean of N i.i.d. draws is within 4 sigma/sqrt(N) of the true mean except with
// probability ~6e-5 (normal tail; N = 20000 makes the CLT accurate), so each check fails
// spuriously about once in 16000 runs -- and never, with the fixed seeds used here. For a
// Bernoulli rate sigma = sqrt(p(1-p)) from the exact p (0 when p is 0 or 1: then every draw
// must agree); for times the sample sd.
void expect_rate_near(double exact, const Sample& s, const char* what) {
  const double bound = 4 * std::sqrt(exact * (1 - exact) / s.n) + 1e-12;
  EXPECT_NEAR(s.mean(), exact, bound) << what;
}
void expect_mean_near(double exact, const Sample& s, const char* what) {
  const double bound = 4 * s.sd() / std::sqrt(static_cast<double>(s.n)) + 1e-12;
  EXPECT_NEAR(s.mean(), exact, bound) << what;
}

// Operator k's answer on an ROI whose true content is `holds_target`, drawn from the model.
bool draw(const LowLevelModel& m, int k, bool holds_target, std::mt19937_64& rng) {
  const VisualOperator& op = m.operators[static_cast<size_t>(k)];
  return std::bernoulli_distribution(holds_target ? op.p_yes_target : op.p_yes_other)(rng);
}

// ---- LL: hand arithmetic --------------------------------------------------------------------

// One operator (time 1, P(yes|target) = 0.9, P(yes|other) = 0.2), rewards +10 / -20, time cost 1.
LowLevelModel one_operator(int horizon) {
  LowLevelModel m;
  m.operators = {{"colour", 1.0, 0.9, 0.2}};
  m.horizon = horizon;
  return m;
}

TEST(LowLevelPolicy, BayesUpdateByHand) {
  const LowLevelPolicy policy(one_operator(1));
  // p = 0.5: P(yes) = 0.45 + 0.10 = 0.55, p' = 0.45 / 0.55 = 9/11;
  //          P(no) = 0.05 + 0.40 = 0.45,  p' = 0.05 / 0.45 = 1/9.
  EXPECT_NEAR(policy.update(0.5, 0, true), 9.0 / 11, 1e-15);
  EXPECT_NEAR(policy.update(0.5, 0, false), 1.0 / 9, 1e-15);
  // Certain beliefs stay certain whatever is seen.
  EXPECT_EQ(policy.update(1.0, 0, false), 1.0);
  EXPECT_EQ(policy.update(0.0, 0, true), 0.0);
}

TEST(LowLevelPolicy, HorizonOneByHand) {
  const LowLevelPolicy policy(one_operator(1));
  // V_0(0.5) = max(0.5*10 + 0.5*(-20), same) = -5: both answers are coin flips.
  EXPECT_NEAR(policy.value(0.5, 0), -5.0, 1e-12);
  // Applying the operator at p = 0.5 (posteriors from BayesUpdateByHand):
  //   yes (0.55): V_0(9/11) = 9/11*10 + 2/11*(-20) = 50/11 ("target")
  //   no  (0.45): V_0(1/9)  = 8/9*10  + 1/9*(-20)  = 60/9  ("not target")
  //   q = -1 + 0.55*50/11 + 0.45*60/9 = -1 + 2.5 + 3 = 4.5 > -5, so V_1(0.5) = 4.5.
  // 0.5 is a grid point and 9/11, 1/9 lie in cells where V_0 is linear (its only kink is at
  // 0.5), so interpolation is exact here: only rounding remains.
  EXPECT_NEAR(policy.value(0.5, 1), 4.5, 1e-9);
  EXPECT_EQ(policy.action(0.5, 1).kind, Kind::apply_operator);
  EXPECT_EQ(policy.action(0.5, 1).operator_index, 0);
  // p = 0.05: both posteriors (0.19, 0.0065) stay below 0.5, where V_0 is the single line
  // "not target", so the expected V_0 after looking is V_0(0.05) itself and looking just
  // costs 1: V_1(0.05) = V_0(0.05) = 0.95*10 + 0.05*(-20) = 8.5, answered "not target".
  EXPECT_NEAR(policy.value(0.05, 1), 8.5, 1e-9);
  EXPECT_EQ(policy.action(0.05, 1).kind, Kind::answer_not_target);
  // With no steps left the policy must answer, by the sign of p - 0.5.
  EXPECT_EQ(policy.action(0.5, 0).kind, Kind::answer_not_target);  // tie: "not target"
  EXPECT_EQ(policy.action(0.7, 0).kind, Kind::answer_target);
}

// ---- LL: against the brute-force expectimax --------------------------------------------------

TEST(LowLevelPolicy, MatchesBruteForceExpectimax) {
  const std::vector<LowLevelModel> models = {[] {
                                               LowLevelModel m = three_operators(3);
                                               m.operators.pop_back();  // two operators
                                               return m;
                                             }(),
                                             three_operators(4), every_action_used(4)};
  for (const LowLevelModel& m : models) {
    const LowLevelPolicy policy(m);
    const int h = m.horizon;
    const double e = interpolation_error_per_level(m, h);
    // value(p, h): grid error h*e plus one interpolation (see interpolation_error_per_level).
    const double value_tolerance = (h + 1) * e;
    // action(p, h) backs up exactly at p from the interpolated V_{h-1}: each candidate's value
    // is off by <= (h-1)*e + e = h*e, so a brute-force winner ahead by more than 2*h*e must win.
    const double clear_margin = 2 * h * e;
    int actions_checked = 0;
    for (int i = 0; i < 20; ++i) {
      const double p = 0.01 + 0.98 * i / 19.0;  // ~20 points, most of them off the grid
      std::vector<Candidate> c = brute_force_candidates(m, p, h);
      std::sort(c.begin(), c.end(),
                [](const Candidate& a, const Candidate& b) { return a.value > b.value; });
      EXPECT_NEAR(policy.value(p, h), c[0].value, value_tolerance) << "p = " << p << ", h = " << h;
      if (c[0].value - c[1].value > clear_margin) {
        ++actions_checked;
        const LowLevelAction a = policy.action(p, h);
        EXPECT_TRUE(same(a, c[0].action))
            << "p = " << p << ", h = " << h << ": policy kind " << static_cast<int>(a.kind)
            << " op " << a.operator_index << ", brute force kind "
            << static_cast<int>(c[0].action.kind) << " op " << c[0].action.operator_index;
      }
    }
    // The margin (0.05 to 0.09 here, on values of order 10) must not excuse most of the
    // comparisons: 16 or 17 of the 20 points are decided by more than it.
    EXPECT_GE(actions_checked, 14) << "h = " << h;
  }
}

// ---- LL: grid refinement ---------------------------------------------------------------------

// Index into a tally of the five actions: answer target, answer other, operator 0, 1, 2.
size_t action_slot(const LowLevelAction& a) {
  return a.kind == Kind::answer_target       ? 0
         : a.kind == Kind::answer_not_target ? 1
                                             : 2 + static_cast<size_t>(a.operator_index);
}

TEST(LowLevelPolicy, GridRefinementKeepsActions) {
  // action(p, h) backs up exactly at p, so a coarser grid only perturbs each candidate's value
  // by its interpolation error, which moves a decision boundary by about that error over the
  // difference of the two candidates' slopes in p (slopes of order reward_correct -
  // reward_wrong = 30). So 1001 and 4001 points may disagree only next to a boundary; we allow
  // kNearBoundary = 0.01 (10 coarse cells), far more than the ~1e-4-wide strips seen in
  // practice. At these 200 beliefs the two grids in fact agree everywhere.
  constexpr double kNearBoundary = 0.01;
  const LowLevelPolicy coarse(every_action_used(8, 1001));
  const LowLevelPolicy fine(every_action_used(8, 4001));
  std::vector<int> seen(5, 0);
  int disagreements = 0;
  for (int i = 0; i < 200; ++i) {
    const double p = (i + 0.5) / 200;
    for (int h = 1; h <= 8; ++h) {
      const LowLevelAction a = coarse.action(p, h), b = fine.action(p, h);
      ++seen[action_slot(b)];
      if (same(a, b)) continue;
      ++disagreements;
      bool boundary_nearby = false;
      for (int step = -10; step <= 10 && !boundary_nearby; ++step) {
        const double q = std::clamp(p + step * kNearBoundary / 10, 0.0, 1.0);
        boundary_nearby = !same(fine.action(q, h), b);
      }
      EXPECT_TRUE(boundary_nearby) << "p = " << p << ", h = " << h;
    }
  }
  EXPECT_EQ(disagreements, 0);
  // Not vacuous: every action is chosen somewhere.
  for (size_t a = 0; a < seen.size(); ++a)
    EXPECT_GT(seen[a], 0) << "action " << a << " never chosen";
}

// ---- LL: exact confusion against Monte Carlo -------------------------------------------------

TEST(LowLevelPolicy, ConfusionMatchesMonteCarlo) {
  const LowLevelModel m = three_operators();
  const LowLevelPolicy policy(m);
  const LowLevelConfusion exact = policy.confusion();
  // A useful LL: it detects most targets and rejects most others.
  EXPECT_GT(exact.p_yes_given_target, 0.8);
  EXPECT_LT(exact.p_yes_given_other, 0.1);
  std::mt19937_64 rng(20150301);
  const int n = 20000;
  for (const bool holds_target : {true, false}) {
    Sample yes, time;
    for (int r = 0; r < n; ++r) {
      double t = 0;
      yes.add(policy.run([&](int k) { return draw(m, k, holds_target, rng); }, &t) ? 1 : 0);
      time.add(t);
    }
    if (holds_target) {
      expect_rate_near(exact.p_yes_given_target, yes, "P(yes | target)");
      expect_mean_near(exact.expected_time_target, time, "E[time | target]");
    } else {
      expect_rate_near(exact.p_yes_given_other, yes, "P(yes | other)");
      expect_mean_near(exact.expected_time_other, time, "E[time | other]");
    }
  }
}

// ---- HL: exact scene confusion against Monte Carlo -------------------------------------------

TEST(HighLevelPolicy, SceneConfusionMatchesMonteCarlo) {
  const LowLevelModel m = three_operators();
  const ScenePolicy scene(LowLevelPolicy(m), HighLevelModel{});
  std::mt19937_64 rng(7031);
  const int n = 20000;
  for (int rois = 1; rois <= 3; ++rois) {
    const SceneConfusion exact = scene.confusion(rois);
    for (const bool target_in_scene : {true, false}) {
      Sample present, time;
      for (int r = 0; r < n; ++r) {
        // The target case draws which ROI holds it uniformly, as confusion() averages.
        const int target_roi =
            target_in_scene ? std::uniform_int_distribution<int>(0, rois - 1)(rng) : -1;
        const SceneResult result =
            scene.run(rois, [&](int roi, int k) { return draw(m, k, roi == target_roi, rng); });
        present.add(result.present ? 1 : 0);
        time.add(result.time);
      }
      SCOPED_TRACE("rois = " + std::to_string(rois));
      if (target_in_scene) {
        expect_rate_near(exact.p_present_given_target, present, "P(present | target)");
        expect_mean_near(exact.expected_time_target, time, "E[time | target]");
      } else {
        expect_rate_near(exact.p_present_given_absent, present, "P(present | absent)");
        expect_mean_near(exact.expected_time_absent, time, "E[time | absent]");
      }
    }
  }
}

// ---- sanity ----------------------------------------------------------------------------------

LowLevelModel perfect_operator() {
  LowLevelModel m;
  m.operators = {{"oracle", 0.1, 1.0, 0.0}};
  return m;
}

TEST(ScenePomdp, PerfectOperatorIsNeverWrong) {
  const ScenePolicy scene(LowLevelPolicy(perfect_operator()), HighLevelModel{});
  // LL at p = 0.5: answering is worth -5, looking once -0.1 + 10 = 9.9, after which p is 0 or
  // 1 and the answer is right. So every ROI costs exactly one application (0.1).
  const LowLevelConfusion& ll = scene.low_level_confusion();
  EXPECT_DOUBLE_EQ(ll.p_yes_given_target, 1.0);
  EXPECT_DOUBLE_EQ(ll.p_yes_given_other, 0.0);
  EXPECT_DOUBLE_EQ(ll.expected_time_target, 0.1);
  EXPECT_DOUBLE_EQ(ll.expected_time_other, 0.1);
  // M = 1, prior_none = 0.5: declaring is worth -5, examining -0.1 + 10, then certain.
  const SceneConfusion one = scene.confusion(1);
  EXPECT_DOUBLE_EQ(one.p_present_given_target, 1.0);
  EXPECT_DOUBLE_EQ(one.p_present_given_absent, 0.0);
  EXPECT_DOUBLE_EQ(one.expected_time_target, 0.1);
  EXPECT_DOUBLE_EQ(one.expected_time_absent, 0.1);
  // M = 3 (each ROI 1/6): a "no" leaves none 0.6 / 0.75 (declaring none worth -2 / 2.5), each
  // further examination is worth -0.1 + 10 after which all is known, so the HL examines ROIs
  // 0, 1, 2 in turn and stops at the first "yes". Target in ROI s costs s + 1 examinations:
  // mean (0.1 + 0.2 + 0.3) / 3 = 0.2; absent costs all three: 0.3.
  const SceneConfusion three = scene.confusion(3);
  EXPECT_NEAR(three.p_present_given_target, 1.0, 1e-12);
  EXPECT_NEAR(three.p_present_given_absent, 0.0, 1e-12);
  EXPECT_NEAR(three.expected_time_target, 0.2, 1e-12);
  EXPECT_NEAR(three.expected_time_absent, 0.3, 1e-12);
  // And run() on a scene with the target in ROI 2 finds it there after three examinations.
  const SceneResult found = scene.run(3, [](int roi, int) { return roi == 2; });
  EXPECT_TRUE(found.present);
  EXPECT_EQ(found.roi, 2);
  EXPECT_NEAR(found.time, 0.3, 1e-12);
}

TEST(ScenePomdp, FreePerfectOperatorWastesNoExaminations) {
  // At zero cost an ROI already known to be empty ties with a useful one on value (looking
  // again changes nothing and costs nothing); the HL must still not re-examine it. Target in
  // ROI 2 of 3: ROI 0 "no", ROI 1 "no", ROI 2 "yes" -- three LL runs of one application each
  // (p = 0.5 -> 0 or 1, then answering wins the tie), hence exactly three operator calls.
  LowLevelModel m = perfect_operator();
  m.operators[0].time = 0;
  const ScenePolicy scene(LowLevelPolicy(m), HighLevelModel{});
  int calls = 0;
  const SceneResult r = scene.run(3, [&](int roi, int) {
    ++calls;
    return roi == 2;
  });
  EXPECT_TRUE(r.present);
  EXPECT_EQ(r.roi, 2);
  EXPECT_EQ(calls, 3);
  EXPECT_EQ(r.time, 0.0);
}

TEST(LowLevelPolicy, UselessOperatorIsNeverApplied) {
  // P(yes | target) == P(yes | other): the posterior equals the prior, so looking can only
  // burn a step and is never strictly better than answering. The hard case is a free operator
  // with an even grid: V_0's kink at 0.5 then falls inside a cell, where the interpolated
  // V_{h-1}(p) exceeds V_0(p) by up to 30 * (1/1999) / 4 and "looking" would seem to gain.
  // The policy must still answer at once, from the prior alone.
  LowLevelModel m;
  m.operators = {{"coin", 0.0, 0.6, 0.6}};
  m.grid_points = 2000;
  const LowLevelPolicy policy(m);
  for (int i = 0; i <= 100; ++i) {
    for (const double p : {i / 100.0, std::min(1.0, i / 100.0 + 1.234e-4)}) {
      for (int h = 0; h <= m.horizon; ++h) {
        EXPECT_NE(policy.action(p, h).kind, Kind::apply_operator) << "p = " << p << ", h = " << h;
      }
    }
  }
  // Prior 0.5 is a tie between the answers, resolved to "not target": never "yes", no time.
  const LowLevelConfusion c = policy.confusion();
  EXPECT_EQ(c.p_yes_given_target, 0.0);
  EXPECT_EQ(c.p_yes_given_other, 0.0);
  EXPECT_EQ(c.expected_time_target, 0.0);
  EXPECT_EQ(c.expected_time_other, 0.0);
  // Prior 0.7: "target" (0.7*10 - 0.3*20 = 1 beats 0.3*10 - 0.7*20 = -11), whatever the truth.
  m.prior_target = 0.7;
  const LowLevelConfusion c7 = LowLevelPolicy(m).confusion();
  EXPECT_EQ(c7.p_yes_given_target, 1.0);
  EXPECT_EQ(c7.p_yes_given_other, 1.0);
}

TEST(ScenePomdp, NoRoisReportsAbsentAtNoCost) {
  const ScenePolicy scene(LowLevelPolicy(three_operators()), HighLevelModel{});
  int calls = 0;
  const SceneResult r = scene.run(0, [&](int, int) {
    ++calls;
    return true;
  });
  EXPECT_FALSE(r.present);
  EXPECT_EQ(r.roi, -1);
  EXPECT_EQ(r.time, 0.0);
  EXPECT_EQ(calls, 0);  // nothing to look at
}

TEST(ScenePomdp, RunFollowsTheAnswers) {
  // A world where every operator says "match" on ROI 1 and never elsewhere: each "match"
  // raises the LL belief and each "no match" lowers it, so the LL answers "target" on ROI 1
  // and "not target" on the others, and the HL, whose belief then concentrates on ROI 1, must
  // declare it. The time is a sum of whole applications (times 1, 2, 4): an integer.
  const ScenePolicy scene(LowLevelPolicy(three_operators()), HighLevelModel{});
  const SceneResult r = scene.run(3, [](int roi, int) { return roi == 1; });
  EXPECT_TRUE(r.present);
  EXPECT_EQ(r.roi, 1);
  EXPECT_GT(r.time, 0.0);
  EXPECT_EQ(r.time, std::round(r.time));
  // All ROIs silent: "none".
  const SceneResult none = scene.run(3, [](int, int) { return false; });
  EXPECT_FALSE(none.present);
  EXPECT_EQ(none.roi, -1);
}

// ---- bad models ------------------------------------------------------------------------------

// Expects construction to throw std::invalid_argument whose message names the culprit.
template <typename Build>
void expect_rejected(Build build, const std::string& names) {
  try {
    build();
    ADD_FAILURE() << "accepted a model with bad " << names;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(names), std::string::npos) << e.what();
  }
}

TEST(LowLevelPolicy, RejectsBadModels) {
  // Each model breaks exactly one documented constraint of LowLevelModel / VisualOperator
  // (probabilities in [0, 1], non-negative times, horizon >= 0, grid_points >= 3, a correct
  // answer worth more than a wrong one), so each must be refused, naming that field.
  const auto rejected = [](auto change, const std::string& names) {
    LowLevelModel m = three_operators();
    change(m);
    expect_rejected([&] { LowLevelPolicy{m}; }, names);
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  rejected([](LowLevelModel& m) { m.operators.clear(); }, "operator");
  rejected([](LowLevelModel& m) { m.operators[1].p_yes_target = 1.1; }, "p_yes_target");
  rejected([](LowLevelModel& m) { m.operators[0].p_yes_other = -0.1; }, "p_yes_other");
  rejected([&](LowLevelModel& m) { m.operators[2].p_yes_other = nan; }, "p_yes_other");
  rejected([](LowLevelModel& m) { m.operators[2].time = -1; }, "time");
  rejected([](LowLevelModel& m) { m.horizon = -1; }, "horizon");
  rejected([](LowLevelModel& m) { m.grid_points = 2; }, "grid_points");
  rejected([](LowLevelModel& m) { m.prior_target = 1.5; }, "prior_target");
  rejected([](LowLevelModel& m) { m.reward_wrong = m.reward_correct; }, "reward_correct");
  rejected([](LowLevelModel& m) { m.time_cost = -1; }, "time_cost");
  // The boundaries themselves are allowed: certain priors, free operators, horizon 0, 3 points.
  LowLevelModel edge = three_operators();
  edge.prior_target = 1;
  edge.operators[0].time = 0;
  edge.horizon = 0;
  edge.grid_points = 3;
  EXPECT_NO_THROW(LowLevelPolicy{edge});
  // Queries outside what was solved (horizon 8, operators 0..2, beliefs in [0, 1]).
  const LowLevelPolicy policy(three_operators());
  EXPECT_THROW(policy.action(0.5, 9), std::out_of_range);
  EXPECT_THROW(policy.value(0.5, -1), std::out_of_range);
  EXPECT_THROW(policy.action(1.5, 1), std::invalid_argument);
  EXPECT_THROW(policy.update(0.5, 3, true), std::out_of_range);
}

TEST(HighLevelPolicy, RejectsBadModels) {
  // As above for HighLevelModel: max_rois >= 1, prior_none in [0, 1], horizon >= 0,
  // reward_correct > reward_wrong (-30 < -20 here), time_cost >= 0.
  const LowLevelPolicy ll(three_operators());
  const auto rejected = [&](auto change, const std::string& names) {
    HighLevelModel m;
    change(m);
    expect_rejected([&] { ScenePolicy(ll, m); }, names);
  };
  rejected([](HighLevelModel& m) { m.max_rois = 0; }, "max_rois");
  rejected([](HighLevelModel& m) { m.prior_none = -0.2; }, "prior_none");
  rejected([](HighLevelModel& m) { m.horizon = -1; }, "horizon");
  rejected([](HighLevelModel& m) { m.reward_correct = -30; }, "reward_correct");
  rejected([](HighLevelModel& m) { m.time_cost = -1; }, "time_cost");
  // A scene with more ROIs than solved for (max_rois = 4), or fewer than none, is refused.
  const ScenePolicy scene(ll, HighLevelModel{});
  EXPECT_THROW(scene.run(5, [](int, int) { return false; }), std::invalid_argument);
  EXPECT_THROW(scene.run(-1, [](int, int) { return false; }), std::invalid_argument);
  EXPECT_THROW(scene.confusion(5), std::invalid_argument);
}

}  // namespace
}  // namespace aspomdp
