#include "core/scene/beta_quadrature.hpp"

#include <algorithm>
#include <boost/math/quadrature/exp_sinh.hpp>
#include <stdexcept>
#include <string>

namespace aspomdp {

namespace {

// softplus(x) = log(1 + e^x), without overflow for large x or loss for very negative x.
double softplus(double x) { return std::max(x, 0.0) + std::log1p(std::exp(-std::abs(x))); }

// The Beta(a, b) prior of theta = logistic(l) as a density over the logit l, up to a constant:
// theta^a (1 - theta)^b, the Jacobian included.
double beta_log_kernel(double a, double b, double l) { return -a * softplus(-l) - b * softplus(l); }

// Boost 1.74 declares integrate() const but defines it non-const, so the rule cannot be a
// shared const object; one per thread (its node tables are built once per thread and
// extended lazily) keeps trial threads from ever sharing mutable tables.
boost::math::quadrature::exp_sinh<double>& rule() {
  thread_local boost::math::quadrature::exp_sinh<double> instance;
  return instance;
}
constexpr double kTolerance = 1e-10;

}  // namespace

void check_beta_prior(const BetaPrior& prior) {
  // `!(x > 0)` also rejects NaN; an infinite parameter has no density.
  if (!(prior.alpha > 0) || !std::isfinite(prior.alpha))
    throw std::invalid_argument("metareasoning: beta prior alpha must be finite and > 0, got " +
                                std::to_string(prior.alpha));
  if (!(prior.beta > 0) || !std::isfinite(prior.beta))
    throw std::invalid_argument("metareasoning: beta prior beta must be finite and > 0, got " +
                                std::to_string(prior.beta));
}

BetaQuadrature::BetaQuadrature(const BetaPrior& prior) : a_(prior.alpha), b_(prior.beta) {
  const Peak p = integrate(0, 0, /*with_evidence=*/false);
  log_norm_peak_ = p.log_peak;
  norm_ = p.integral;
}

double BetaQuadrature::expectation(double sign, double d) const {
  const Peak p = integrate(sign, d, /*with_evidence=*/true);
  return std::exp(p.log_peak - log_norm_peak_) * (p.integral / norm_);
}

BetaQuadrature::Peak BetaQuadrature::integrate(double sign, double d, bool with_evidence) const {
  auto log_f = [&](double l) {
    return beta_log_kernel(a_, b_, l) - (with_evidence ? softplus(-sign * (l + d)) : 0.0);
  };
  // (log f)' = alpha - (alpha + beta) logistic(l) + sign * logistic(-sign (l + d)): strictly
  // decreasing; the kernel's part vanishes at log(alpha / beta), the evidence's part has the
  // sign of `sign`, so the peak lies on that side of it.
  auto slope = [&](double l) {
    double s = a_ - (a_ + b_) * logistic(l);
    if (with_evidence) s += sign * logistic(-sign * (l + d));
    return s;
  };
  double lo = std::log(a_) - std::log(b_), hi = lo;
  if (with_evidence) {
    double step = 1;
    double& moving = sign > 0 ? hi : lo;
    for (int i = 0; i < 64 && (slope(moving) > 0) == (sign > 0); ++i) {
      (sign > 0 ? lo : hi) = moving;
      moving += sign * step;
      step *= 2;
    }
    for (int i = 0; i < 100 && hi - lo > 1e-9 * (1 + std::abs(lo)); ++i) {
      const double mid = 0.5 * (lo + hi);
      (slope(mid) > 0 ? lo : hi) = mid;
    }
  }
  const double peak = 0.5 * (lo + hi);
  const double log_peak = log_f(peak);
  // Curvature width: -(log f)'' = (alpha + beta) th (1 - th) + q (1 - q), q = g at the peak.
  const double th = logistic(peak);
  double curvature = (a_ + b_) * th * (1 - th);
  if (with_evidence) {
    const double q = logistic(sign * (peak + d));
    curvature += q * (1 - q);
  }
  // Floor: where theta (1 - theta) and q (1 - q) both underflow (|peak| > 745), the tails'
  // own scale 1 / min(alpha, beta, 1) is the width that matters.
  const double shape = std::min({a_, b_, 1.0});
  const double width = 1 / std::sqrt(std::max(curvature, 0.01 * shape * shape));
  auto side = [&](double direction) {
    return rule().integrate(
        [&](double u) { return std::exp(log_f(peak + direction * width * u) - log_peak); },
        kTolerance);
  };
  return {log_peak, width * (side(1) + side(-1))};
}

LogitGridRule::LogitGridRule(const BetaPrior& prior) {
  const double a = prior.alpha, b = prior.beta;
  auto log_kernel = [&](double l) { return beta_log_kernel(a, b, l); };
  const double centre = std::log(a) - std::log(b);
  const double top = log_kernel(centre);
  // log K is concave: step out until it is 46 below its peak, then bisect.
  auto edge = [&](double direction) {
    double inside = centre, step = 1;
    double outside = centre + direction * step;
    while (log_kernel(outside) > top - kTailDrop) {
      inside = outside;
      step *= 2;
      outside = centre + direction * step;
      if (std::abs(outside) > kMaxLogit) return std::nan("");
    }
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (inside + outside);
      (log_kernel(mid) > top - kTailDrop ? inside : outside) = mid;
    }
    return outside;
  };
  const double lo = edge(-1), hi = edge(1);
  if (!std::isfinite(lo) || !std::isfinite(hi)) return;
  // The step: 0.4 for the evidence factor's unit-width front; for a concentrated prior, half
  // its width; and for a lopsided one, whose steep side falls at rate max(alpha, beta),
  // 0.8 / sqrt(that) (measured: these keep the error below 3e-11 for shapes 0.3 to 2000).
  const double h = std::min({0.4, 0.5 * std::sqrt(1 / a + 1 / b), 0.8 / std::sqrt(std::max(a, b))});
  const auto nodes = static_cast<size_t>(std::ceil((hi - lo) / h)) + 1;
  if (nodes > kMaxNodes) return;
  weights_.resize(nodes);
  odds_.resize(nodes);
  double total = 0;
  for (size_t k = 0; k < nodes; ++k) {
    const double l = lo + static_cast<double>(k) * h;
    weights_[k] = std::exp(log_kernel(l) - top);
    odds_[k] = std::exp(l);
    total += weights_[k];
  }
  for (double& w : weights_) w /= total;
}

Posterior exact_posterior(const BetaQuadrature& quadrature, double d) {
  if (std::isnan(d)) return {d, d};
  if (d == HUGE_VAL) return {1, 0};  // not-E ruled out
  if (d == -HUGE_VAL) return {0, 1};
  const double exists = quadrature.expectation(1, d);
  if (exists <= 0.5) return {exists, 1.0 - exists};
  const double absent = quadrature.expectation(-1, d);
  return {1.0 - absent, absent};
}

double posterior_exists_exact(const BetaPrior& prior, double log_likelihood_exists,
                              double log_likelihood_absent) {
  check_beta_prior(prior);
  // +-inf when one hypothesis is ruled out; NaN (returned as such) when both are.
  const double d = log_likelihood_exists - log_likelihood_absent;
  return exact_posterior(BetaQuadrature(prior), d).exists;
}

double posterior_absent_on_grid(const BetaPrior& prior, double log_likelihood_ratio) {
  check_beta_prior(prior);
  const LogitGridRule grid(prior);
  return grid.usable() ? grid.absent(log_likelihood_ratio) : std::nan("");
}

}  // namespace aspomdp
