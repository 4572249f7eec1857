// Target-existence reasoning (§III-D, Eq. 8-14). Every expected number is derived in the
// comment next to it: by hand, by an independent quadrature written here (composite Simpson,
// linear-space formulas instead of the implementation's log odds), by a closed form, or by
// scipy / mpmath with the command given.
#include <gtest/gtest.h>

#include <boost/math/quadrature/tanh_sinh.hpp>
#include <boost/math/special_functions/beta.hpp>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/kb/kb_spec.hpp"
#include "core/scene/metareasoning.hpp"

namespace aspomdp {
namespace {

Rng test_rng(uint64_t seed) { return Rng(seed, 0, Stream::strategy); }

StepLikelihood step(double exists, double absent) { return {exists, absent}; }

// The same sequence of beta draws a sampling reasoner makes from `rng`: it documents that its
// sample j is the j-th sample_beta draw on (a copy of) its Rng.
std::vector<double> replay_draws(const BetaPrior& prior, Rng rng, int n) {
  std::vector<double> thetas;
  for (int i = 0; i < n; ++i) thetas.push_back(sample_beta(prior, rng));
  return thetas;
}

// Eq. (13) in linear space (the implementation works in log odds): the normalised posterior
// of not-E for one sampled theta, given the sequence likelihoods of Eq. (12).
double sample_absent(double theta, double l_exists, double l_absent) {
  return (1 - theta) * l_absent / ((1 - theta) * l_absent + theta * l_exists);
}

struct MeanSd {
  double mean, sd;
};
// Two-pass mean and sample standard deviation (n - 1) of the first n values.
MeanSd mean_sd(const std::vector<double>& v, size_t n) {
  double sum = 0;
  for (size_t i = 0; i < n; ++i) sum += v[i];
  const double mean = sum / n;
  double ss = 0;
  for (size_t i = 0; i < n; ++i) ss += (v[i] - mean) * (v[i] - mean);
  return {mean, n > 1 ? std::sqrt(ss / (n - 1)) : 0.0};
}

// Eq. (14), written out again: ceil((z * sd / (mean - tau))^2).
size_t eq14(const MeanSd& m, double z, double tau) {
  const double r = z * m.sd / (m.mean - tau);
  return static_cast<size_t>(std::ceil(r * r));
}

// Independent brute force for Eq. (10): composite Simpson with 2e5 intervals of
// g(theta) * Beta(theta; a, b) on [0, 1], for a, b >= 1 (a finite, smooth-enough integrand;
// the error is ~h^4 f''''/180 with h = 5e-6, below 1e-12 for the cases used). The density is
// normalised with tgamma, not by the same rule.
template <class G>
double simpson_beta(double a, double b, G g) {
  const int n = 200000;
  const double h = 1.0 / n;
  const double norm = std::tgamma(a + b) / (std::tgamma(a) * std::tgamma(b));
  auto f = [&](double t) { return g(t) * std::pow(t, a - 1) * std::pow(1 - t, b - 1) * norm; };
  double sum = f(0) + f(1);
  for (int i = 1; i < n; ++i) sum += (i % 2 ? 4 : 2) * f(i * h);
  return sum * h / 3;
}

// p_theta(E | o) by Bayes' rule in linear space, with D = log L_E - log L_A.
double exists_given(double theta, double d) { return theta / (theta + (1 - theta) * std::exp(-d)); }

// ---- (a) Eq. (9) --------------------------------------------------------------------------------

TEST(MetareasoningStepLikelihood, HandExample) {
  // Belief with 0.6 of its mass in the field of view; the FoV cells' observation-weighted mass
  // sum_{i in FoV} O(o, a, s_i) b(i) is 0.3, the rest (0.4) is outside. fp = 0.1, tn = 0.8.
  // o+: p(o|E) = 0.3 + fp * 0.4 = 0.3 + 0.04 = 0.34;  p(o|not E) = fp = 0.1.
  const StepLikelihood plus = step_likelihood(true, 0.3, 0.4, 0.1, 0.8);
  EXPECT_NEAR(plus.given_exists, 0.34, 1e-15);
  EXPECT_EQ(plus.given_absent, 0.1);
  // o-: p(o|E) = 0.3 + tn * 0.4 = 0.3 + 0.32 = 0.62;  p(o|not E) = tn = 0.8.
  const StepLikelihood minus = step_likelihood(false, 0.3, 0.4, 0.1, 0.8);
  EXPECT_NEAR(minus.given_exists, 0.62, 1e-15);
  EXPECT_EQ(minus.given_absent, 0.8);
  // Nothing outside the FoV: the likelihood under E is the FoV sum alone.
  EXPECT_EQ(step_likelihood(true, 0.25, 0.0, 0.1, 0.8).given_exists, 0.25);
}

// ---- Eq. (11) for one theta ---------------------------------------------------------------------

TEST(MetareasoningPosterior, OneThetaClosedFormAndLongSequences) {
  // theta = 0.6, L_E = 0.2, L_A = 0.5: 0.12 / (0.12 + 0.2) = 0.375.
  EXPECT_NEAR(posterior_exists(0.6, std::log(0.2), std::log(0.5)), 0.375, 1e-15);
  // No evidence: the prior.
  EXPECT_NEAR(posterior_exists(0.3, 0, 0), 0.3, 1e-15);
  // A hypothesis with zero likelihood is ruled out exactly.
  EXPECT_EQ(posterior_exists(0.6, -INFINITY, std::log(0.5)), 0.0);
  EXPECT_EQ(posterior_exists(0.6, std::log(0.2), -INFINITY), 1.0);

  // 300 steps with L_E = 0.009, L_A = 0.01: the products 0.009^300 ~ 1e-614 and 0.01^300 =
  // 1e-600 underflow to 0 (linear-space Eq. 11 would be 0/0), but their ratio 0.9^300 =
  // 1.87e-14 is harmless: p = theta r / (theta r + 1 - theta).
  double log_e = 0, log_a = 0;
  for (int t = 0; t < 300; ++t) {
    log_e += std::log(0.009);
    log_a += std::log(0.01);
  }
  const double r = std::pow(0.9, 300);
  const double theta = 0.75;
  EXPECT_NEAR(posterior_exists(theta, log_e, log_a), theta * r / (theta * r + 1 - theta),
              1e-24);  // relative ~1e-10 on a 5.6e-14 value
  EXPECT_GT(posterior_exists(theta, log_e, log_a), 0.0);
}

// ---- (b) three hand-computed steps --------------------------------------------------------------

// alpha = 6, beta = 2, fp = 0.1, tn = 0.9. Three scenes (FoV likelihood, outside mass):
//   1: o-, 0.05, 0.60 -> L_E = 0.05 + 0.9 * 0.60 = 0.59,  L_A = 0.9
//   2: o+, 0.02, 0.50 -> L_E = 0.02 + 0.1 * 0.50 = 0.07,  L_A = 0.1
//   3: o-, 0.03, 0.55 -> L_E = 0.03 + 0.9 * 0.55 = 0.525, L_A = 0.9
// Eq. (12): L_E(1:3) = 0.59 * 0.07 * 0.525 = 0.0216825; L_A(1:3) = 0.9 * 0.1 * 0.9 = 0.081.
struct ThreeSteps {
  double fp = 0.1, tn = 0.9;
  std::vector<StepLikelihood> steps() const {
    return {step_likelihood(false, 0.05, 0.60, fp, tn), step_likelihood(true, 0.02, 0.50, fp, tn),
            step_likelihood(false, 0.03, 0.55, fp, tn)};
  }
  static constexpr double l_exists = 0.59 * 0.07 * 0.525;
  static constexpr double l_absent = 0.9 * 0.1 * 0.9;
};

MetareasoningSettings settings_for(const std::string& approach, double alpha, double beta) {
  MetareasoningSettings s;
  s.approach = approach;
  s.prior = {alpha, beta};
  return s;
}

TEST(MetareasoningPointTheta, ThreeStepExpectation) {
  const ThreeSteps seq;
  auto r = make_existence_reasoner(settings_for("expectation", 6, 2), test_rng(1));
  EXPECT_EQ(r->name(), "expectation");
  const double theta = 6.0 / 8.0;  // E[theta] = alpha / (alpha + beta) = 0.75
  // Before anything: the prior, 1 - 0.75.
  EXPECT_NEAR(r->p_absent(), 0.25, 1e-15);
  const auto steps = seq.steps();
  // After scene 1, Eq. (11): 0.25 * 0.9 / (0.75 * 0.59 + 0.25 * 0.9) = 0.225 / 0.6675 = 0.33708.
  r->observe(steps[0]);
  EXPECT_NEAR(r->p_absent(), 0.225 / 0.6675, 1e-12);
  // After scene 2: 0.25 * 0.09 / (0.75 * 0.0413 + 0.25 * 0.09) = 0.0225 / 0.053475 = 0.42076.
  r->observe(steps[1]);
  EXPECT_NEAR(r->p_absent(), 0.0225 / 0.053475, 1e-12);
  // After scene 3: 0.25 * 0.081 / (0.75 * 0.0216825 + 0.25 * 0.081)
  //              = 0.02025 / (0.016261875 + 0.02025) = 0.02025 / 0.036511875 = 0.554614.
  r->observe(steps[2]);
  const double expected =
      (1 - theta) * seq.l_absent / ((1 - theta) * seq.l_absent + theta * seq.l_exists);
  EXPECT_NEAR(expected, 0.554614, 1e-6);  // the hand arithmetic above
  EXPECT_NEAR(r->p_absent(), expected, 1e-12);
  EXPECT_TRUE(r->stop(0.5));  // 0.5546 > 0.5
  EXPECT_FALSE(r->stop(0.6));
}

TEST(MetareasoningPointTheta, ThreeStepUpperBound) {
  // The 0.9 quantile of beta(6, 2), computed independently with scipy 1.10.1:
  //   /usr/bin/python3 -c "from scipy.stats import beta; print(repr(beta.ppf(0.9, 6, 2)))"
  //   -> 0.9211765538398587
  const double theta = 0.9211765538398587;
  const ThreeSteps seq;
  auto r = make_existence_reasoner(settings_for("upper_bound", 6, 2), test_rng(1));
  EXPECT_EQ(r->name(), "upper_bound");
  // Before anything: 1 - theta = 0.0788234.
  EXPECT_NEAR(r->p_absent(), 1 - theta, 1e-12);
  const auto steps = seq.steps();
  // After scene 1: 0.0788234 * 0.9 / (0.9211766 * 0.59 + 0.0788234 * 0.9)
  //              = 0.0709411 / (0.5434942 + 0.0709411) = 0.115457.
  r->observe(steps[0]);
  EXPECT_NEAR(r->p_absent(), (1 - theta) * 0.9 / (theta * 0.59 + (1 - theta) * 0.9), 1e-12);
  r->observe(steps[1]);
  r->observe(steps[2]);
  // After scene 3: 0.0788234 * 0.081 / (0.9211766 * 0.0216825 + 0.0788234 * 0.081)
  //              = 0.00638470 / (0.01997338 + 0.00638470) = 0.242229.
  const double expected =
      (1 - theta) * seq.l_absent / ((1 - theta) * seq.l_absent + theta * seq.l_exists);
  EXPECT_NEAR(expected, 0.242229, 1e-6);
  EXPECT_NEAR(r->p_absent(), expected, 1e-12);
  // The higher prior of the upper bound keeps it searching where the expectation gives up.
  EXPECT_FALSE(r->stop(0.5));
}

// ---- (c) exact Eq. (10) -------------------------------------------------------------------------

TEST(MetareasoningExact, MatchesSimpsonForSmoothPriors) {
  struct Case {
    double a, b, d;
  };
  // D = log L_E - log L_A; -1.3179 is the three scenes above (log(0.0216825 / 0.081)), -7 puts
  // the posterior's logistic front at theta ~ 1e-3, near the edge.
  const double d3 = std::log(ThreeSteps::l_exists / ThreeSteps::l_absent);
  for (const Case& c :
       {Case{6, 2, d3}, Case{2, 5, 3.0}, Case{1, 1, -7.0}, Case{3, 3, 0.5}, Case{20, 3, -4.0}}) {
    const double expected = simpson_beta(c.a, c.b, [&](double t) { return exists_given(t, c.d); });
    EXPECT_NEAR(posterior_exists_exact({c.a, c.b}, c.d, 0.0), expected, 1e-11)
        << "alpha " << c.a << " beta " << c.b << " D " << c.d;
    // Only the difference of the logs matters (the theta-free factor cancels in Eq. 11).
    EXPECT_NEAR(posterior_exists_exact({c.a, c.b}, c.d - 400, -400), expected, 1e-11);
  }
}

TEST(MetareasoningExact, MatchesScipyForSingularPriors) {
  // alpha or beta < 1: the density is infinite at an end. References by scipy 1.10.1's QAWS
  // rule, which integrates f(t) t^(a-1) (1-t)^(b-1) with the algebraic weight analytically,
  // cross-checked with mpmath 1.2.1 at 40 digits (agreement ~1e-16):
  //   from scipy.integrate import quad; from scipy.special import beta as B; import math
  //   f = lambda t: t / (t + (1 - t) * math.exp(-d))
  //   quad(f, 0, 1, weight='alg', wvar=(a - 1, b - 1), epsabs=1e-15, epsrel=1e-13,
  //        limit=200)[0] / B(a, b)
  struct Case {
    double a, b, d, expected;
  };
  for (const Case& c :
       {Case{0.5, 0.5, -3.0, 0.1824255238063563}, Case{0.3, 2.0, 2.0, 0.34036017790990875},
        Case{4.0, 0.7, -8.0, 0.024017735477649467}, Case{0.2, 0.6, 5.0, 0.6684320449068466}}) {
    EXPECT_NEAR(posterior_exists_exact({c.a, c.b}, c.d, 0.0), c.expected, 1e-11)
        << "alpha " << c.a << " beta " << c.b << " D " << c.d;
  }
}

// alpha = 1, beta = 1/2 has a closed form. With u = 1 - theta, density u^(-1/2) / B(1, 1/2),
// B(1, 1/2) = 2, R = exp(-D) and k = R - 1:
//   p(E | o) = (1/2) int_0^1 (1 - u) u^(-1/2) / (1 + k u) du
//            = atan(sqrt k) / sqrt k - (1 - atan(sqrt k) / sqrt k) / k,
// from int_0^1 u^(-1/2) / (1 + k u) du = 2 atan(sqrt k) / sqrt k and u^(1/2) / (1 + k u) =
// (u^(-1/2) - u^(-1/2) / (1 + k u)) / k. (Checked against mpmath at 50 digits: D = -3 gives
// 0.27179334663965911559 both ways.) For strongly negative D the integrand's front sits at
// u ~ 1/R, i.e. 1 - theta ~ 1e-26 for D = -60 and 1e-304 for D = -700: invisible to any
// quadrature in theta near 1 (double spacing there is 1e-16), hence the implementation's
// logit variable.
double closed_form_alpha1_beta_half(double d) {
  const double k = std::expm1(-d);
  const double s = std::sqrt(k);
  return std::atan(s) / s - (1 - std::atan(s) / s) / k;
}

TEST(MetareasoningExact, ClosedFormAlphaOneBetaHalf) {
  for (double d : {-0.5, -3.0, -30.0, -60.0, -700.0}) {
    const double expected = closed_form_alpha1_beta_half(d);
    const double got = posterior_exists_exact({1.0, 0.5}, d, 0.0);
    EXPECT_NEAR(got, expected, 1e-12) << "D " << d;
    EXPECT_NEAR(got / expected, 1.0, 1e-9) << "D " << d;  // small values keep their digits
  }
  // Mirror: alpha = 1/2, beta = 1 and D -> -D swaps E and not-E, so the exact reasoner's
  // p(not E | o) after evidence D = +40 is the same closed form at -40, 3.24e-9.
  MetareasoningSettings s = settings_for("exact", 0.5, 1.0);
  auto r = make_existence_reasoner(s, test_rng(1));
  r->observe(step(1.0, std::exp(-40.0)));
  const double expected = closed_form_alpha1_beta_half(-40.0);
  EXPECT_NEAR(r->p_absent() / expected, 1.0, 1e-9);
}

TEST(MetareasoningExact, KeepsTinyPosteriors) {
  // For large |D| the posterior is the prior expectation of the odds times exp(-|D|), up to a
  // relative O(exp(-|D|)) correction:
  //   D = -50, beta(6, 3): p(E | o) ~ e^-50 E[theta / (1 - theta)] = e^-50 alpha / (beta - 1)
  //                        = 3 e^-50 = 5.7862495438917533e-22 (mpmath: 5.78624954389175335e-22)
  EXPECT_NEAR(posterior_exists_exact({6, 3}, -50.0, 0.0) / (3 * std::exp(-50.0)), 1.0, 1e-9);
  //   D = +50, beta(6, 2): p(not E | o) ~ e^-50 E[(1 - theta) / theta] = e^-50 beta / (alpha -1)
  //                        = 0.4 e^-50 = 7.715e-23 (mpmath: 7.71499939185567113e-23)
  auto r = make_existence_reasoner(settings_for("exact", 6, 2), test_rng(1));
  r->observe(step(1.0, std::exp(-50.0)));
  EXPECT_NEAR(r->p_absent() / (0.4 * std::exp(-50.0)), 1.0, 1e-9);
  EXPECT_EQ(posterior_exists_exact({6, 2}, 50.0, 0.0), 1.0);  // 1 - 7.7e-23 in double
  //   D = -700, beta(0.5, 0.5): near theta = 1 (u = 1 - theta) the density is u^(-1/2) / pi
  //   and p_theta(E | o) = 1 / (1 + u R), R = e^700, so p(E | o) = R^(-1/2) int_0^inf
  //   x^(-1/2) / (1 + x) dx / pi = R^(-1/2) = e^-350 = 9.93e-153, up to relative O(R^-1/2).
  EXPECT_NEAR(posterior_exists_exact({0.5, 0.5}, -700.0, 0.0) / std::exp(-350.0), 1.0, 1e-9);
  // A ruled-out hypothesis: exactly 0 or 1, also for singular priors.
  EXPECT_EQ(posterior_exists_exact({0.5, 0.5}, -INFINITY, 0.0), 0.0);
  EXPECT_EQ(posterior_exists_exact({0.5, 0.5}, 0.0, -INFINITY), 1.0);
  // Extreme shapes: beta(0.01, 0.01) puts half its mass within 1e-30 of each end; with no
  // evidence the posterior is the prior mean 1/2.
  EXPECT_NEAR(posterior_exists_exact({0.01, 0.01}, 0.0, 0.0), 0.5, 1e-12);
  EXPECT_NEAR(posterior_exists_exact({0.02, 0.05}, 0.0, 0.0), 0.02 / 0.07, 1e-12);
  // Large alpha + beta: B(800, 200) underflows in double, the prior mean must not.
  EXPECT_NEAR(posterior_exists_exact({800, 200}, 0.0, 0.0), 0.8, 1e-12);
}

// The exact reasoner's fast path, the prior's logit grid, against two independent
// quadratures: the adaptive exp-sinh in the logit (posterior_exists_exact) everywhere, and
// Boost's adaptive tanh-sinh directly in theta, (1 - theta) / (1 - theta + theta e^D) times
// the beta density (boost::math::ibeta_derivative), for the evidence the theta form resolves.
// Shapes from 0.3 to 2000, evidence from -200 to 200: absolute error <= 1e-10 (a tenth of the
// 1e-9 asked; the largest seen is 2.5e-11, beta(0.3, 150), and most are near rounding).
TEST(MetareasoningExact, LogitGridMatchesAdaptiveQuadratures) {
  boost::math::quadrature::tanh_sinh<double> theta_rule;
  int compared_in_theta = 0;
  double worst = 0;
  for (double a : {0.3, 0.5, 1.0, 2.0, 6.0, 20.0, 150.0, 2000.0}) {
    for (double b : {0.3, 0.5, 1.0, 2.0, 6.0, 20.0, 150.0, 2000.0}) {
      for (double d = -200; d <= 200; d += (std::abs(d) < 12 ? 0.37 : 7.3)) {
        const double grid = posterior_absent_on_grid({a, b}, d);
        ASSERT_TRUE(std::isfinite(grid)) << a << ", " << b;
        const double logit_reference = 1 - posterior_exists_exact({a, b}, d, 0.0);
        EXPECT_NEAR(grid, logit_reference, 1e-10) << "beta(" << a << ", " << b << "), D " << d;
        worst = std::max(worst, std::abs(grid - logit_reference));
        if (std::abs(d) > 25 || std::min(a, b) < 0.5) continue;
        const double theta_reference = theta_rule.integrate(
            [&](double t) {
              return (1 - t) / (1 - t + t * std::exp(d)) * boost::math::ibeta_derivative(a, b, t);
            },
            0.0, 1.0);
        EXPECT_NEAR(grid, theta_reference, 1e-10) << "beta(" << a << ", " << b << "), D " << d;
        ++compared_in_theta;
      }
    }
  }
  EXPECT_GT(compared_in_theta, 1000);
  std::printf("largest |grid - adaptive| = %.2e\n", worst);
  // Shapes whose tails pass |logit| = 700 have no grid (the reasoner uses the adaptive rule).
  EXPECT_TRUE(std::isnan(posterior_absent_on_grid({0.01, 1}, 0.0)));
}

TEST(MetareasoningExact, ReasonerFollowsTheSequence) {
  const ThreeSteps seq;
  auto r = make_existence_reasoner(settings_for("exact", 6, 2), test_rng(1));
  EXPECT_EQ(r->name(), "exact");
  for (const StepLikelihood& s : seq.steps()) r->observe(s);
  const double d3 = std::log(seq.l_exists / seq.l_absent);
  const double expected = 1 - simpson_beta(6, 2, [&](double t) { return exists_given(t, d3); });
  EXPECT_NEAR(r->p_absent(), expected, 1e-11);
  // The beta's spread matters: the exact 0.5113 (Simpson above) is not the expectation
  // approach's 0.5546 -- p_theta(not E | o) is not linear in theta, so averaging over theta
  // and plugging in the mean theta differ.
  EXPECT_NEAR(r->p_absent(), 0.511307, 1e-6);
  EXPECT_GT(std::abs(r->p_absent() - 0.5546140810352796), 0.04);
}

// ---- (d) sampling converges ---------------------------------------------------------------------

TEST(MetareasoningSampling, ConvergesToExactAtTheMonteCarloRate) {
  // beta(6, 2) and the three scenes above. The Monte-Carlo estimate (Eq. 13 averaged) of
  // p(not E | o) from N independent draws has standard error
  //   sigma_N = sqrt(Var_theta[p_theta(not E | o)] / N),
  // with the variance by Simpson. initial_samples = max_samples = N fixes the count (Eq. 14
  // cannot add any).
  const ThreeSteps seq;
  const double d3 = std::log(seq.l_exists / seq.l_absent);
  auto absent = [&](double t) { return 1 - exists_given(t, d3); };
  const double p_exact = simpson_beta(6, 2, absent);
  const double second = simpson_beta(6, 2, [&](double t) { return absent(t) * absent(t); });
  const double var = second - p_exact * p_exact;
  ASSERT_GT(var, 0.0);

  std::vector<double> mae;
  for (int n : {100, 1000, 10000}) {
    const double sigma_n = std::sqrt(var / n);
    double abs_error_sum = 0;
    const int seeds = 20;
    for (int seed = 0; seed < seeds; ++seed) {
      MetareasoningSettings s = settings_for("sampling", 6, 2);
      s.initial_samples = n;
      s.max_samples = n;
      auto r = make_existence_reasoner(s, test_rng(1000 + seed));
      for (const StepLikelihood& st : seq.steps()) r->observe(st);
      const double error = std::abs(r->p_absent() - p_exact);
      EXPECT_LE(error, 4 * sigma_n) << "N " << n << " seed " << seed;
      abs_error_sum += error;
    }
    mae.push_back(abs_error_sum / seeds);
    // E|error| = sigma_N sqrt(2 / pi) for a normal error; the mean of 20 |Z| has a relative
    // spread of 0.755 / 0.798 / sqrt(20) = 17 %, so [0.4, 1.6] is a > 3.5 sd band.
    const double expected_mae = sigma_n * std::sqrt(2 / std::numbers::pi);
    EXPECT_GT(mae.back(), 0.4 * expected_mae) << "N " << n;
    EXPECT_LT(mae.back(), 1.6 * expected_mae) << "N " << n;
  }
  EXPECT_GT(mae[0], mae[1]);
  EXPECT_GT(mae[1], mae[2]);
}

TEST(MetareasoningSampling, AgreesWithExactForSingularPriorsAndExtremeEvidence) {
  // Fixed N = 4000. A [0, 1] variable has variance <= p (1 - p), so 4 sqrt(p (1 - p) / N)
  // bounds 4 standard errors of the Monte-Carlo mean without knowing the variance.
  auto run = [](BetaPrior prior, const std::vector<StepLikelihood>& steps, uint64_t seed) {
    MetareasoningSettings s = settings_for("sampling", prior.alpha, prior.beta);
    s.initial_samples = 4000;
    s.max_samples = 4000;
    auto r = make_existence_reasoner(s, test_rng(seed));
    for (const StepLikelihood& st : steps) r->observe(st);
    return r->p_absent();
  };
  auto bound = [](double p) { return 4 * std::sqrt(p * (1 - p) / 4000); };
  // Arcsine prior, D = -3: 1 - 0.1824255238063563 (the scipy value above).
  const double arcsine = 1 - 0.1824255238063563;
  EXPECT_NEAR(run({0.5, 0.5}, {step(std::exp(-3.0), 1)}, 4), arcsine, bound(arcsine));
  // beta(1, 0.005): 1 - theta = U^200 roughly, so prior logits reach the hundreds and the
  // evidence that matters is |D| ~ 100-1000 -- the per-sample exp path. Reference: the exact
  // reasoner; rough independent check: with R = e^-D, p(E | o) ~ P(1 - theta < 1 / R) =
  // R^-beta = e^(beta D), e.g. D = -400: 1 - e^-2 = 0.8647 (exact: 0.864659).
  for (double d : {-100.0, -400.0, -800.0}) {
    const std::vector<StepLikelihood> steps = {step(std::exp(d / 2), 1), step(std::exp(d / 2), 1)};
    auto exact = make_existence_reasoner(settings_for("exact", 1, 0.005), test_rng(1));
    for (const StepLikelihood& st : steps) exact->observe(st);
    const double p = exact->p_absent();
    EXPECT_NEAR(p, 1 - std::exp(0.005 * d), 0.02) << "D " << d;
    EXPECT_NEAR(run({1, 0.005}, steps, 3), p, bound(p)) << "D " << d;
  }
}

// ---- (e) Eq. (14) -------------------------------------------------------------------------------

// beta(6, 2), N_0 = 10, z = 1.645. A first observation with L_E = L_A (D = 0) leaves
// p_j(not E | o) = 1 - theta_j (the prior's sd is 0.144). tau- is put 0.02 above the mean of
// the 10 initial values (from the replayed draws), so Eq. (14) asks for about
// (1.645 * 0.144 / 0.02)^2 ~ 140 samples, far more than 10 (the tests assert it).
MetareasoningSettings adaptive_settings(int cap, const Rng& rng) {
  MetareasoningSettings s = settings_for("sampling", 6, 2);
  s.initial_samples = 10;
  s.max_samples = cap;
  s.z = 1.645;
  std::vector<double> one_minus;
  for (double t : replay_draws(s.prior, rng, 10)) one_minus.push_back(1 - t);
  s.tau_minus = mean_sd(one_minus, 10).mean + 0.02;
  return s;
}

std::vector<double> absent_of(const std::vector<double>& thetas, double l_e, double l_a) {
  std::vector<double> p;
  for (double t : thetas) p.push_back(sample_absent(t, l_e, l_a));
  return p;
}

TEST(MetareasoningSampling, AdaptiveCountGrowsByEq14) {
  const Rng rng = test_rng(7);
  const MetareasoningSettings s = adaptive_settings(100000, rng);
  const std::vector<double> thetas = replay_draws(s.prior, rng, 1000);
  auto r = make_existence_reasoner(s, rng);
  EXPECT_NEAR(r->p_absent(), mean_sd(absent_of(thetas, 1, 1), 10).mean, 1e-14);

  // Scene 1, D = 0: Eq. (14) on the 10 initial samples.
  r->observe(step(0.5, 0.5));
  const std::vector<double> p1 = absent_of(thetas, 0.5, 0.5);
  const size_t n1 = eq14(mean_sd(p1, 10), s.z, s.tau_minus);
  ASSERT_GT(n1, 10u) << "the case must make Eq. (14) grow the count";
  ASSERT_LT(n1, 1000u);
  // Step 5: the estimate is the mean over the first n1 draws, not 10 (nor n1 + 1).
  EXPECT_NEAR(r->p_absent(), mean_sd(p1, n1).mean, 1e-14);
  EXPECT_GT(std::abs(mean_sd(p1, n1).mean - mean_sd(p1, 10).mean), 1e-6);
  EXPECT_GT(std::abs(mean_sd(p1, n1).mean - mean_sd(p1, n1 + 1).mean), 1e-6);

  // Scene 2, strong evidence of absence (L_E = 0.02, L_A = 0.9): the mean moves far above
  // tau-, Eq. (14) asks for fewer than n1, and the samples already drawn are all kept.
  r->observe(step(0.02, 0.9));
  const std::vector<double> p2 = absent_of(thetas, 0.5 * 0.02, 0.5 * 0.9);
  ASSERT_LE(eq14(mean_sd(p2, n1), s.z, s.tau_minus), n1);
  EXPECT_NEAR(r->p_absent(), mean_sd(p2, n1).mean, 1e-14);
}

TEST(MetareasoningSampling, AdaptiveCountIsCappedAtMaxSamples) {
  const int cap = 15;
  const Rng rng = test_rng(7);  // the same draws as above, where Eq. (14) asked for > 15
  const MetareasoningSettings s = adaptive_settings(cap, rng);
  const std::vector<double> thetas = replay_draws(s.prior, rng, 100);
  auto r = make_existence_reasoner(s, rng);
  r->observe(step(0.5, 0.5));
  const std::vector<double> p1 = absent_of(thetas, 0.5, 0.5);
  ASSERT_GT(eq14(mean_sd(p1, 10), s.z, s.tau_minus), static_cast<size_t>(cap));
  EXPECT_NEAR(r->p_absent(), mean_sd(p1, cap).mean, 1e-14);
  EXPECT_GT(std::abs(mean_sd(p1, cap).mean - mean_sd(p1, cap + 1).mean), 1e-6);
  // Still near tau- after another uninformative scene: Eq. (14) asks for more again, the cap
  // holds.
  r->observe(step(0.3, 0.3));
  EXPECT_NEAR(r->p_absent(), mean_sd(absent_of(thetas, 0.15, 0.15), cap).mean, 1e-14);
}

TEST(MetareasoningSampling, MeanEqualToTauTakesTheCap) {
  // Make mean == tau- exactly: with D = 0 the posterior samples are the prior's, so the mean
  // after an uninformative scene is bit-for-bit the initial p_absent(). Eq. (14) then divides
  // by zero; the documented answer is the cap.
  const Rng rng = test_rng(11);
  MetareasoningSettings s = adaptive_settings(40, rng);
  const double m0 = make_existence_reasoner(s, rng)->p_absent();
  s.tau_minus = m0;
  auto r = make_existence_reasoner(s, rng);
  r->observe(step(1, 1));
  const std::vector<double> p = absent_of(replay_draws(s.prior, rng, 40), 1, 1);
  EXPECT_NEAR(r->p_absent(), mean_sd(p, 40).mean, 1e-14);
  EXPECT_GT(std::abs(mean_sd(p, 40).mean - m0), 1e-6);  // it did change: 40 samples, not 10
}

// ---- (f) priors and the baseline ----------------------------------------------------------------

TEST(ExistencePrior, InitialPAbsentIsOneMinusThePriorTheta) {
  // beta(6, 2): prior mean 0.75, so p(not E) = beta / (alpha + beta) = 0.25 before any scene.
  EXPECT_NEAR(make_existence_reasoner(settings_for("expectation", 6, 2), test_rng(1))->p_absent(),
              0.25, 1e-15);
  // Exact: the quadrature of 1 - theta over the beta, again 0.25; also for a singular prior,
  // beta(0.5, 2): 2 / 2.5 = 0.8.
  EXPECT_NEAR(make_existence_reasoner(settings_for("exact", 6, 2), test_rng(1))->p_absent(), 0.25,
              1e-12);
  EXPECT_NEAR(make_existence_reasoner(settings_for("exact", 0.5, 2), test_rng(1))->p_absent(), 0.8,
              1e-12);
  // Upper bound: 1 - 0.9211765538398587 (the scipy quantile quoted above).
  EXPECT_NEAR(make_existence_reasoner(settings_for("upper_bound", 6, 2), test_rng(1))->p_absent(),
              1 - 0.9211765538398587, 1e-12);
  // Sampling: the mean of 1 - theta_j over its N_0 = 100 draws, exactly; and that is within
  // 4 sd / sqrt(100) of 0.25, sd = sqrt(alpha beta / ((alpha + beta)^2 (alpha + beta + 1)))
  // = sqrt(12 / 576) = 0.1443.
  const Rng rng = test_rng(3);
  auto sampling = make_existence_reasoner(settings_for("sampling", 6, 2), rng);
  EXPECT_EQ(sampling->name(), "sampling");
  const std::vector<double> thetas = replay_draws({6, 2}, rng, 100);
  EXPECT_NEAR(sampling->p_absent(), 1 - mean_sd(thetas, 100).mean, 1e-14);
  EXPECT_NEAR(sampling->p_absent(), 0.25, 4 * std::sqrt(12.0 / 576.0) / 10);
}

TEST(ExistenceReasonerBaseline, NeverStops) {
  auto r = make_existence_reasoner(settings_for("baseline", 6, 2), test_rng(1));
  EXPECT_EQ(r->name(), "baseline");
  EXPECT_EQ(r->p_absent(), 0.0);
  // 1000 scenes, each 50 times likelier without the target: every other approach would have
  // given up long ago.
  for (int t = 0; t < 1000; ++t) {
    r->observe(step(0.002, 0.1));
    EXPECT_FALSE(r->stop(1e-9));
  }
  EXPECT_EQ(r->p_absent(), 0.0);
}

TEST(ExistenceReasoner, LongSequencesAndRuledOutHypotheses) {
  for (const char* approach : {"expectation", "upper_bound", "sampling", "exact"}) {
    SCOPED_TRACE(approach);
    // 400 empty-looking scenes (L_E = 0.0085, L_A = 0.01): the products underflow in linear
    // space (1e-800), the log sums of Eq. (12) do not; p(not E) climbs monotonically to ~1.
    auto r = make_existence_reasoner(settings_for(approach, 6, 2), test_rng(5));
    double last = r->p_absent();
    for (int t = 0; t < 400; ++t) {
      r->observe(step(0.0085, 0.01));
      ASSERT_TRUE(std::isfinite(r->p_absent()));
      // (Sampling may grow its sample set, which can move the estimate down slightly.)
      if (std::string(approach) != "sampling") {
        EXPECT_GE(r->p_absent(), last - 1e-15);
      }
      last = r->p_absent();
    }
    EXPECT_GT(r->p_absent(), 0.999);
    EXPECT_TRUE(r->stop(0.99));
    // A perfect detector's positive (fp = 0: L_A = 0) proves existence outright.
    r->observe(step(0.3, 0.0));
    EXPECT_EQ(r->p_absent(), 0.0);
    // ... after which a scene impossible if the target exists leaves no hypothesis standing.
    EXPECT_THROW(r->observe(step(0.0, 0.5)), std::invalid_argument);
  }
}

TEST(ExistenceReasoner, RejectsInvalidSteps) {
  for (const char* approach : {"baseline", "expectation", "upper_bound", "sampling", "exact"}) {
    SCOPED_TRACE(approach);
    auto r = make_existence_reasoner(settings_for(approach, 6, 2), test_rng(1));
    EXPECT_THROW(r->observe(step(-0.1, 0.5)), std::invalid_argument);
    EXPECT_THROW(r->observe(step(0.5, std::nan(""))), std::invalid_argument);
    EXPECT_THROW(r->observe(step(INFINITY, 0.5)), std::invalid_argument);
    EXPECT_THROW(r->observe(step(0.0, 0.0)), std::invalid_argument);
    // A rejected step leaves the state as it was.
    r->observe(step(0.5, 0.5));
    EXPECT_TRUE(std::isfinite(r->p_absent()));
  }
}

// ---- (g) beta sampler ---------------------------------------------------------------------------

// Raw moments of beta(a, b): E[X^k] = prod_{i < k} (a + i) / (a + b + i). The sample mean of N
// draws has sd sigma / sqrt(N) with sigma^2 = Var X; the sample variance has sd
// ~sqrt((mu4 - sigma^4) / N), where mu4 is the central fourth moment (the variance of
// (X - mu)^2). Both checked to 4 of their sds.
void check_beta_moments(double a, double b, uint64_t seed) {
  const int n = 20000;
  Rng rng = test_rng(seed);
  std::vector<double> x;
  for (int i = 0; i < n; ++i) {
    const double v = sample_beta({a, b}, rng);
    ASSERT_GE(v, 0.0);
    ASSERT_LE(v, 1.0);
    x.push_back(v);
  }
  double m[5] = {1, 0, 0, 0, 0};
  for (int k = 1; k <= 4; ++k) m[k] = m[k - 1] * (a + k - 1) / (a + b + k - 1);
  const double mu = m[1];
  const double var = m[2] - mu * mu;
  const double mu4 = m[4] - 4 * mu * m[3] + 6 * mu * mu * m[2] - 3 * mu * mu * mu * mu;
  const MeanSd got = mean_sd(x, n);
  EXPECT_NEAR(got.mean, mu, 4 * std::sqrt(var / n));
  EXPECT_NEAR(got.sd * got.sd, var, 4 * std::sqrt((mu4 - var * var) / n));
}

TEST(BetaSampler, MomentsOfBeta62) {
  // beta(6, 2): mean 0.75, variance 12 / (64 * 9) = 0.0208333; sd of the mean over 20000
  // draws 0.1443 / 141.4 = 0.00102.
  check_beta_moments(6, 2, 21);
}

TEST(BetaSampler, MomentsOfArcsineBeta) {
  // beta(0.5, 0.5), the arcsine law (both shapes < 1: the U^(1/a) boost path): X =
  // (1 - cos(pi U)) / 2, mean 1/2, variance 1/8, central fourth moment E[cos^4] / 16 = 3/128,
  // so the sample variance's sd is sqrt((3/128 - 1/64) / N) = 0.0884 / sqrt(N).
  check_beta_moments(0.5, 0.5, 22);
}

TEST(BetaSampler, DeterministicAndSafeForTinyShapes) {
  Rng a = test_rng(9), b = test_rng(9);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(sample_beta({2.5, 0.7}, a), sample_beta({2.5, 0.7}, b));
  // beta(0.01, 0.01): a shape-0.01 gamma draw is ~U^100 (e^-100 typically, below 1e-308 for
  // U < 8e-4), so X / (X + Y) in linear space would now and then be 0 / 0; the draw is formed
  // from the logs, so it stays a number in [0, 1].
  Rng c = test_rng(10);
  int near_ends = 0;
  for (int i = 0; i < 1000; ++i) {
    const double v = sample_beta({0.01, 0.01}, c);
    ASSERT_TRUE(v >= 0 && v <= 1) << v;
    near_ends += (v < 1e-10 || v > 1 - 1e-10);
  }
  // P(X < 1e-10) ~ (1e-10)^0.01 / (0.01 B(0.01, 0.01)) = 0.794 / 2 per end: ~79 % near an end.
  EXPECT_GT(near_ends, 700);
  EXPECT_THROW(sample_beta({0, 1}, c), std::invalid_argument);
}

// ---- (h) settings -------------------------------------------------------------------------------

TEST(MetareasoningSettingsValidation, InvalidSettingsThrow) {
  auto throws = [](MetareasoningSettings s, const std::string& fragment) {
    try {
      make_existence_reasoner(s, test_rng(1));
      ADD_FAILURE() << "no throw; expected a message with '" << fragment << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  const MetareasoningSettings ok = settings_for("sampling", 6, 2);
  auto with = [&](auto change) {
    MetareasoningSettings s = ok;
    change(s);
    return s;
  };
  // An unknown approach is bad input (exit 2 at the CLI), never a fallback to another one.
  try {
    make_existence_reasoner(with([](auto& s) { s.approach = "exakt"; }), test_rng(1));
    ADD_FAILURE() << "an unknown approach was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "unknown approach \"exakt\" (did you mean \"exact\"?); known: baseline, "
                  "expectation, upper_bound, sampling, exact"),
              std::string::npos)
        << e.what();
  }
  throws(with([](auto& s) { s.prior.alpha = 0; }), "alpha");
  throws(with([](auto& s) { s.prior.alpha = -1; }), "alpha");
  throws(with([](auto& s) { s.prior.alpha = std::nan(""); }), "alpha");
  throws(with([](auto& s) { s.prior.beta = 0; }), "beta");
  throws(with([](auto& s) { s.prior.beta = INFINITY; }), "beta");
  throws(with([](auto& s) { s.value_ub = 0; }), "value_ub");
  throws(with([](auto& s) { s.value_ub = 1; }), "value_ub");
  throws(with([](auto& s) { s.tau_minus = 0; }), "tau_minus");
  throws(with([](auto& s) { s.tau_minus = 1.2; }), "tau_minus");
  throws(with([](auto& s) { s.initial_samples = 0; }), "initial_samples");
  throws(with([](auto& s) { s.max_samples = 50; }), "max_samples");  // < initial 100
  throws(with([](auto& s) { s.z = 0; }), "z must be");
  throws(with([](auto& s) { s.z = -1.645; }), "z must be");
  // Every field is checked whatever the approach.
  throws(with([](auto& s) {
           s.approach = "baseline";
           s.prior.beta = -2;
         }),
         "beta");
  EXPECT_NO_THROW(make_existence_reasoner(ok, test_rng(1)));
  EXPECT_THROW(posterior_exists_exact({1, 0}, 0, 0), std::invalid_argument);
}

// ---- A run's store ------------------------------------------------------------------------------

// The p_absent after each step of `steps`, from a reasoner built with `store` (or without).
std::vector<double> trajectory(const MetareasoningSettings& s, uint64_t seed,
                               const std::vector<StepLikelihood>& steps, ReasonerStore* store) {
  auto r = make_existence_reasoner(s, test_rng(seed), store);
  std::vector<double> p{r->p_absent()};
  for (const StepLikelihood& st : steps) {
    r->observe(st);
    p.push_back(r->p_absent());
  }
  return p;
}

std::vector<StepLikelihood> steps_of(int n, double exists) {
  return std::vector<StepLikelihood>(static_cast<size_t>(n), step(exists, 0.9));
}

// Sampling reasoners that share a store give, step by step, the numbers of reasoners without
// one (==): on one stream, observations that ask for few samples, for many and for some in
// between, in several orders, two reasoners alive at once, with a store that keeps everything
// and one that can keep almost nothing; and on a stream of logits beyond the odds' range
// (beta(1, 0.005)).
TEST(ReasonerStore, SamplingReasonersThatShareAStoreGiveTheNumbersOfOnesWithout) {
  const std::vector<std::vector<StepLikelihood>> runs = {steps_of(2, 0.8), steps_of(12, 0.3),
                                                         steps_of(6, 0.5)};
  for (const BetaPrior prior :
       {BetaPrior{.alpha = 6, .beta = 2}, BetaPrior{.alpha = 1, .beta = 0.005}}) {
    MetareasoningSettings s = settings_for("sampling", prior.alpha, prior.beta);
    s.initial_samples = 10;
    s.max_samples = 5000;
    for (const size_t room : {size_t{1} << 20, size_t{30}}) {
      for (const std::vector<int>& order : {std::vector<int>{0, 1, 2}, {1, 0, 2}, {2, 1, 0}}) {
        ReasonerStore store(room);
        for (const int run : order) {
          const auto& steps = runs[static_cast<size_t>(run)];
          ASSERT_EQ(trajectory(s, 7, steps, &store), trajectory(s, 7, steps, nullptr))
              << "run " << run << " room " << room;
        }
      }
      // Two at once: the second starts before the first has kept anything.
      ReasonerStore store(room);
      auto a = make_existence_reasoner(s, test_rng(7), &store);
      auto b = make_existence_reasoner(s, test_rng(7), &store);
      for (const StepLikelihood& st : runs[1]) a->observe(st);
      for (const StepLikelihood& st : runs[2]) b->observe(st);
      EXPECT_EQ(a->p_absent(), trajectory(s, 7, runs[1], nullptr).back());
      EXPECT_EQ(b->p_absent(), trajectory(s, 7, runs[2], nullptr).back());
    }
  }
  // Another stream draws samples of its own.
  const MetareasoningSettings s = settings_for("sampling", 6, 2);
  ReasonerStore store(size_t{1} << 20);
  trajectory(s, 7, runs[1], &store);
  EXPECT_GT(store.samples_kept(), 0u);
  EXPECT_EQ(trajectory(s, 8, runs[1], &store), trajectory(s, 8, runs[1], nullptr));
}

// Exact reasoners that share a store give the numbers of ones without: beta(1, 0.005) under
// |D| of hundreds takes the quadrature (the grid's tails are too wide), as do posteriors near 0
// and 1 for beta(6, 2); each sequence twice, so that the second asks for kept posteriors.
TEST(ReasonerStore, ExactReasonersThatShareAStoreGiveTheNumbersOfOnesWithout) {
  for (const BetaPrior prior :
       {BetaPrior{.alpha = 1, .beta = 0.005}, BetaPrior{.alpha = 6, .beta = 2}}) {
    const MetareasoningSettings e = settings_for("exact", prior.alpha, prior.beta);
    ReasonerStore store(0);
    for (const double exists : {std::exp(-200.0), 1e-3, 0.5, 0.999}) {
      const std::vector<StepLikelihood> steps = steps_of(4, exists);
      for (int twice = 0; twice < 2; ++twice)
        ASSERT_EQ(trajectory(e, 1, steps, &store), trajectory(e, 1, steps, nullptr))
            << "prior " << prior.alpha << ", " << prior.beta << " exists " << exists;
    }
  }
}

}  // namespace
}  // namespace aspomdp
