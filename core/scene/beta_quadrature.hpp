// Eq. (10)'s integral over the beta prior of theta (Eq. 8), done numerically: the posterior of
// existence p(E | o_1:t) for a log-likelihood ratio of the observations so far. The exact
// reasoner of metareasoning.hpp is built on it, and the other approaches are measured against
// it, so it must hold its digits where they cannot: posteriors of e^-1000, shapes from 1e-3 to
// thousands.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

namespace aspomdp {

struct BetaPrior {
  double alpha = 1;  // support for existence (alpha' of Eq. 8), > 0
  double beta = 1;   // support for non-existence (beta'), > 0
};

// std::invalid_argument unless alpha and beta are both finite and > 0.
void check_beta_prior(const BetaPrior& prior);

// 1 / (1 + e^-x): exact 0 and 1 at -inf and +inf, and full relative precision for the small
// tail, which is what lets p(not E | o) keep its digits when it is tiny.
inline double logistic(double x) { return 1.0 / (1.0 + std::exp(-x)); }

// Eq. (10) integrated over the prior logit l = log(theta / (1 - theta)) instead of theta.
//
// Why the logit: in theta, the beta density has endpoint singularities for alpha < 1 or
// beta < 1, and strong evidence moves the features of p_theta(E | o) to within
// ~L_E / L_A of an end -- 1 - theta ~ 1e-300 for D = log L_E - log L_A = -700, far below double
// spacing near 1 and far below where any quadrature in theta puts nodes. In l, with
// theta = logistic(l), the density is theta^alpha (1 - theta)^beta / B(alpha, beta) dl: smooth
// for every alpha, beta > 0 and decaying like e^(alpha l) and e^(-beta l) in the tails, and
// p_theta(E | o) = logistic(l + D) (Eq. 11 unrolled) is a unit-width front at l = -D, however
// large |D|. log theta = -softplus(-l) and log(1 - theta) = -softplus(l) come out exactly.
//
// Each integrand f = kernel * g (g = logistic(+-(l + D)), or 1 for the normaliser) is
// log-concave, so it has one peak: we find it by bisection on (log f)', split the real line
// there, scale by f(peak) (nothing underflows, even for posteriors of e^-1000 or alpha + beta
// in the thousands, whose B(alpha, beta) underflows), and integrate both halves outwards with
// exp-sinh, in units of the peak's curvature width. Double-exponential nodes then cover the
// near-Gaussian peak and tails of scale 1 / alpha or 1 / beta (hundreds for tiny shapes)
// alike. Its error estimate is the difference of successive levels and the rule converges
// quadratically, so a 1e-10 estimate means errors near rounding (~1e-16 against scipy, mpmath
// and closed forms; the tests demand 1e-11 or better).
class BetaQuadrature {
 public:
  explicit BetaQuadrature(const BetaPrior& prior);

  // E[logistic(sign * (l + d))] over the prior: p(E | o) for sign = +1, p(not E | o) for -1.
  double expectation(double sign, double d) const;

 private:
  struct Peak {
    double log_peak, integral;  // log f at the peak; integral of f / f(peak)
  };
  Peak integrate(double sign, double d, bool with_evidence) const;

  double a_, b_;
  double log_norm_peak_ = 0;
  double norm_ = 1;
};

// Eq. (10) for one prior on a fixed grid in the prior logit l, for the exact reasoner: with
// t_k = e^(l_k), p(not E | o) = sum_k W_k / (1 + t_k e^D) -- one exp per observation, then a
// multiply-add and a division per node. The weights W_k = K(l_k) / sum_j K(l_j) are the beta
// density in l (BetaQuadrature's kernel) on an even grid, normalised on the grid, so no
// evidence gives exactly sum W = 1. The trapezoid rule converges geometrically for functions
// analytic in a strip: K and the evidence factor 1 / (1 + e^(l + D)) are analytic for
// |Im l| < pi, so a step of 0.4 leaves ~e^(-2 pi 2.8 / 0.4) ~ 1e-19 of the evidence's front.
// The grid spans K down to e^-46 of its peak either side. Its error is absolute (~1e-15,
// tested against two independent quadratures): ExactReasoner keeps the adaptive quadrature
// for posteriors within 1e-4 of 0 or 1, whose small side needs its relative digits, and for
// priors whose tails are too wide for a grid (shapes below ~0.07 reach past |l| = 700).
class LogitGridRule {
 public:
  explicit LogitGridRule(const BetaPrior& prior);

  bool usable() const { return !weights_.empty(); }

  // Here, not in the source file: the exact reasoner calls it after every observation.
  double absent(double d) const {
    const double evidence = std::exp(d);
    // Four partial sums: independent divisions overlap in the pipeline.
    double sum[4] = {0, 0, 0, 0};
    const size_t n = weights_.size();
    size_t k = 0;
    for (; k + 4 <= n; k += 4) {
      for (size_t j = 0; j < 4; ++j) sum[j] += weights_[k + j] / (1 + odds_[k + j] * evidence);
    }
    for (; k < n; ++k) sum[0] += weights_[k] / (1 + odds_[k] * evidence);
    return (sum[0] + sum[1]) + (sum[2] + sum[3]);
  }

 private:
  static constexpr double kTailDrop = 46;   // e^-46 ~ 1e-20 of the peak
  static constexpr double kMaxLogit = 700;  // e^700 and e^-700 stay finite and nonzero
  static constexpr size_t kMaxNodes = size_t{1} << 14;
  std::vector<double> weights_, odds_;
};

struct Posterior {
  double exists, absent;
};

// Eq. (10) for the log-likelihood ratio d = log L_E - log L_A. The smaller of p(E | o) and
// p(not E | o) is always the one integrated, so it keeps its relative precision however close
// the other is to 1; the larger is its complement.
Posterior exact_posterior(const BetaQuadrature& quadrature, double d);

// Eq. (10): integral of p_theta(E | o) over the beta density, by numerical quadrature.
double posterior_exists_exact(const BetaPrior& prior, double log_likelihood_exists,
                              double log_likelihood_absent);
// Eq. (10)'s p(not E | o) on the prior's logit grid, what the exact reasoner uses away from 0
// and 1 (absolute error ~1e-15); NaN for priors whose tails are too wide for the grid.
double posterior_absent_on_grid(const BetaPrior& prior, double log_likelihood_ratio);

}  // namespace aspomdp
