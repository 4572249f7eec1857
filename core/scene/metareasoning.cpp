#include "core/scene/metareasoning.hpp"

#include <algorithm>
#include <boost/math/distributions/beta.hpp>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <stdexcept>
#include <utility>

#include "core/base/input_error.hpp"
#include "core/base/text.hpp"
#include "core/scene/beta_quadrature.hpp"

namespace aspomdp {
namespace {

// ---- Beta draws -------------------------------------------------------------------------------

// log of a Gamma(a, 1) draw. Marsaglia & Tsang (2000) for a >= 1; for a < 1 their shape
// boost, Gamma(a) = Gamma(a + 1) * U^(1/a), kept in logs so that tiny shapes (whose draws underflow
// to 0 in linear space) still give a usable beta draw and an exact logit. Draw order, fixed because
// sample-for-sample reproducibility depends on it: the Gamma(a + 1) draw, then U.
double log_gamma_draw(double a, Rng& rng) {
  if (a < 1) {
    const double log_g = log_gamma_draw(a + 1, rng);
    const double u = 1.0 - rng.uniform();  // (0, 1]: log stays finite
    return log_g + std::log(u) / a;
  }
  const double d = a - 1.0 / 3.0;
  const double c = 1.0 / std::sqrt(9.0 * d);
  for (;;) {
    const double x = rng.normal();
    double v = 1.0 + c * x;
    if (v <= 0) continue;
    v = v * v * v;
    const double u = rng.uniform();
    const double x2 = x * x;
    // The squeeze accepts ~98 % of proposals without a log.
    if (u < 1.0 - 0.0331 * x2 * x2) return std::log(d * v);
    if (std::log(u) < 0.5 * x2 + d * (1.0 - v + std::log(v))) return std::log(d * v);
  }
}

// A beta draw as logs of its two gamma draws, X ~ Gamma(alpha) first, then Y ~ Gamma(beta):
// theta = X / (X + Y), logit(theta) = log X - log Y. The sampling reasoner and sample_beta share
// this, so a test can replay the reasoner's samples through sample_beta.
struct GammaPair {
  double log_x, log_y;
};
GammaPair beta_draw(const BetaPrior& prior, Rng& rng) {
  const double log_x = log_gamma_draw(prior.alpha, rng);
  const double log_y = log_gamma_draw(prior.beta, rng);
  return {log_x, log_y};
}

// The sampling reasoner's inner loop: adds e_j = 1 / (1 + odds_j * evidence) - shift and e_j^2
// for j in [from, n) to sum and sum_sq. Four lanes (j - from mod 4 in whole blocks of four,
// the rest after them in order), combined as (l0 + l1) + (l2 + l3): the same operations in the
// same order whichever clone runs, the AVX2 one (four divisions at once) or the baseline
// one, so results do not depend on the machine.
using Lanes = double __attribute__((vector_size(32)));
__attribute__((target_clones("avx2", "default"))) void sum_absent(const double* odds, size_t from,
                                                                  size_t n, double evidence,
                                                                  double shift, double& sum,
                                                                  double& sum_sq) {
  const Lanes one = {1, 1, 1, 1}, scale = {evidence, evidence, evidence, evidence},
              base = {shift, shift, shift, shift};
  Lanes lanes = {0, 0, 0, 0}, squares = {0, 0, 0, 0};
  size_t j = from;
  for (; j + 4 <= n; j += 4) {
    Lanes o;
    std::memcpy(&o, odds + j, sizeof o);
    const Lanes e = one / (one + o * scale) - base;
    lanes += e;
    squares += e * e;
  }
  double rest = 0, rest_sq = 0;
  for (; j < n; ++j) {
    const double e = 1.0 / (1.0 + odds[j] * evidence) - shift;
    rest += e;
    rest_sq += e * e;
  }
  sum += ((lanes[0] + lanes[1]) + (lanes[2] + lanes[3])) + rest;
  sum_sq += ((squares[0] + squares[1]) + (squares[2] + squares[3])) + rest_sq;
}

// ---- Reasoners -------------------------------------------------------------------------------

// Eq. (12) in logs: products of hundreds of step likelihoods underflow, their log sums do not.
// Only the difference enters Eq. (11)/(13) (the theta-free factor cancels in eta), but both
// sums are kept as the paper writes them.
class SequenceLikelihood {
 public:
  void add(const StepLikelihood& step) {
    for (double l : {step.given_exists, step.given_absent})
      if (!(l >= 0) || !std::isfinite(l))
        throw std::invalid_argument(
            "metareasoning: step likelihoods must be finite and >= 0, got (" +
            std::to_string(step.given_exists) + ", " + std::to_string(step.given_absent) + ")");
    const double log_exists = log_exists_ + std::log(step.given_exists);
    const double log_absent = log_absent_ + std::log(step.given_absent);
    // A zero likelihood (a perfect sensor) is fine under one hypothesis: the posterior is then
    // exactly 0 or 1. Under both, the sequence is impossible and Eq. (11) is 0 / 0.
    if (log_exists == -HUGE_VAL && log_absent == -HUGE_VAL)
      throw std::invalid_argument(
          "metareasoning: the observation sequence has zero likelihood both if the target "
          "exists and if it does not");
    log_exists_ = log_exists;
    log_absent_ = log_absent;
  }
  double log_exists() const { return log_exists_; }
  double log_absent() const { return log_absent_; }
  // log L_E - log L_A; +-inf when one hypothesis is ruled out.
  double log_ratio() const {
    if (log_absent_ == -HUGE_VAL) return HUGE_VAL;
    if (log_exists_ == -HUGE_VAL) return -HUGE_VAL;
    return log_exists_ - log_absent_;
  }

 private:
  double log_exists_ = 0;
  double log_absent_ = 0;
};

// Never gives up: the paper's baseline, which searches until it claims a cell or time runs out.
class BaselineReasoner final : public ExistenceReasoner {
 public:
  void observe(const StepLikelihood& step) override { likelihood_.add(step); }
  double p_absent() const override { return 0; }
  std::string name() const override { return "baseline"; }

 private:
  SequenceLikelihood likelihood_;
};

// Expectation (theta = prior mean) and upper bound (theta = value_ub quantile): Eq. (11) with
// one theta, unrolled over the sequence (Eq. 12) so it is one logistic of the log odds.
class PointThetaReasoner final : public ExistenceReasoner {
 public:
  PointThetaReasoner(std::string name, double theta) : name_(std::move(name)), theta_(theta) {}
  void observe(const StepLikelihood& step) override { likelihood_.add(step); }
  double p_absent() const override {
    // Eq. (11) for not-E is Eq. (11) for E with the roles swapped: computed directly rather
    // than as 1 - p(E | o), so a tiny p(not E | o) keeps its digits.
    return posterior_exists(1.0 - theta_, likelihood_.log_absent(), likelihood_.log_exists());
  }
  std::string name() const override { return name_; }

 private:
  std::string name_;
  double theta_;
  SequenceLikelihood likelihood_;
};

// Monte-Carlo estimate of Eq. (10) with the adaptive sample count of Eq. (14).
//
// Each sample is stored as its prior logit w_j = log(theta_j / (1 - theta_j)) and its prior
// odds exp(w_j). The sequence likelihoods of Eq. (12) do not depend on theta, so Eq. (13)'s
// normalised posterior is p_j(not E | o) = 1 / (1 + exp(w_j + D)), D = log L_E - log L_A:
// one observation updates one scalar D and then costs O(samples), with no allocation. While
// |w_j| and |D| stay within kOddsRange (e^350 ~ 1e152), exp(w_j + D) is formed as
// odds_j * exp(D) -- one exp per observation instead of one per sample, and the product can
// neither overflow nor go subnormal. Beyond that (strong evidence, or shapes so small that a
// theta_j lies within 1e-152 of an end) the pass takes one exp per sample on the logits.
//
// Samples are drawn from the reasoner's own Rng in sequence (N_0 at construction, then every
// addition), so sample j is always the j-th sample_beta draw on a copy of that Rng: with a
// ReasonerStore, the first ones are taken from what an earlier reasoner on the same prior and
// stream drew, and the reasoner keeps what it drew beyond them when it ends.
class SamplingReasoner final : public ExistenceReasoner {
 public:
  SamplingReasoner(const MetareasoningSettings& settings, Rng rng, ReasonerStore* store)
      : prior_(settings.prior),
        stream_(rng),
        rng_(rng),
        cap_(static_cast<size_t>(settings.max_samples)),
        z_(settings.z),
        tau_minus_(settings.tau_minus),
        store_(store) {
    if (store_ != nullptr) kept_ = store_->samples(prior_, stream_);
    draw(static_cast<size_t>(settings.initial_samples));
    // Before any observation the posterior is the prior: mean of 1 - theta_j. Eq. (14) is
    // applied from the first observation on, as in the paper's loop (step 4 follows an update).
    mean_absent_ = accumulate(Moments{}, 0, 0).mean;
  }

  void observe(const StepLikelihood& step) override {
    likelihood_.add(step);
    const double d = likelihood_.log_ratio();
    // Steps 2-3: Eq. (13) for every sample; their mean is the estimate of Eq. (10).
    Moments m = accumulate(Moments{}, d, 0);
    // Step 4, Eq. (14).
    const size_t wanted = required_samples(m);
    if (wanted > logits_.size()) {
      // Step 5: the new samples' posteriors join the same sums (steps 2-3 for them only).
      // Samples are never discarded when Eq. (14) later asks for fewer: they are as good as
      // new ones, and dropping them would make the estimate jump.
      const size_t old = logits_.size();
      draw(wanted - old);
      m = accumulate(m, d, old);
    }
    mean_absent_ = m.mean;
  }

  ~SamplingReasoner() override {
    if (store_ != nullptr && drew_)
      store_->keep(prior_, stream_,
                   std::make_shared<const ReasonerStore::Drawn>(
                       ReasonerStore::Drawn{std::move(logits_), rng_}));
  }

  double p_absent() const override { return mean_absent_; }
  std::string name() const override { return "sampling"; }

 private:
  static constexpr double kOddsRange = 350;

  // Sums of p_j - shift and of its square, shifted by the first sample's value so the variance
  // does not cancel catastrophically when all p_j are close (e.g. all near 1).
  struct Moments {
    double shift = 0, sum = 0, sum_sq = 0;
    double mean = 0, stdev = 0;
  };

  void draw(size_t count) {
    for (size_t i = 0; i < count; ++i) {
      const double w = next_logit();
      if (std::abs(w) > kOddsRange) extreme_logits_ = true;
      logits_.push_back(w);
      odds_.push_back(std::exp(std::clamp(w, -kOddsRange, kOddsRange)));
    }
  }

  // The next sample's logit: the kept one while the store has it, else drawn (the stream then
  // resuming where the kept ones ended).
  double next_logit() {
    const size_t j = logits_.size();
    if (kept_ != nullptr) {
      if (j < kept_->logits.size()) return kept_->logits[j];
      rng_ = kept_->after;
      kept_.reset();
    }
    drew_ = true;
    const GammaPair g = beta_draw(prior_, rng_);
    // A draw of exactly 0 or 1 (tiny shapes) would give +-inf, and inf - inf = NaN against a
    // ruled-out hypothesis; the largest finite logit gives the same posterior otherwise.
    return std::clamp(g.log_x - g.log_y, -std::numeric_limits<double>::max(),
                      std::numeric_limits<double>::max());
  }

  // Adds samples [from, end) under evidence d to m; from == 0 starts afresh (and sets the
  // shift).
  Moments accumulate(Moments m, double d, size_t from) const {
    const size_t n = logits_.size();
    double sum = m.sum, sum_sq = m.sum_sq;
    if (!extreme_logits_ && std::abs(d) <= kOddsRange) {
      const double evidence = std::exp(d);
      if (from == 0) m.shift = 1.0 / (1.0 + odds_[0] * evidence);
      sum_absent(odds_.data(), from, n, evidence, m.shift, sum, sum_sq);
    } else {
      const double* w = logits_.data();
      auto absent_of = [&](size_t j) { return 1.0 / (1.0 + std::exp(w[j] + d)); };
      if (from == 0) m.shift = absent_of(0);
      for (size_t j = from; j < n; ++j) {
        const double e = absent_of(j) - m.shift;
        sum += e;
        sum_sq += e * e;
      }
    }
    m.sum = sum;
    m.sum_sq = sum_sq;
    const double dn = static_cast<double>(n);
    m.mean = m.shift + sum / dn;
    // Sample standard deviation (n - 1), the estimate of the spread of p_theta(not E | o) over
    // the beta that Eq. (14) needs; 0 for a single sample.
    m.stdev = n > 1 ? std::sqrt(std::max(0.0, (sum_sq - sum * sum / dn) / (dn - 1))) : 0.0;
    return m;
  }

  // Eq. (14): N_t = ceil((z * stdev / (mean - tau-))^2), the count whose standard error puts
  // tau- z standard errors away from the mean, capped at max_samples. When mean == tau- exactly
  // no count suffices (division by zero, or 0/0 if stdev is 0 too): the cap is taken, as is any
  // non-finite or over-cap result.
  size_t required_samples(const Moments& m) const {
    const double gap = m.mean - tau_minus_;
    if (gap == 0) return cap_;
    const double ratio = z_ * m.stdev / gap;
    const double needed = std::ceil(ratio * ratio);
    if (!(needed < static_cast<double>(cap_))) return cap_;
    return static_cast<size_t>(needed);
  }

  BetaPrior prior_;
  Rng stream_;  // as given: the store's key
  Rng rng_;     // where the next drawn sample comes from
  size_t cap_;
  double z_;
  double tau_minus_;
  ReasonerStore* store_;
  std::shared_ptr<const ReasonerStore::Drawn> kept_;  // the store's, until used up
  bool drew_ = false;  // some samples are the reasoner's own draws (kept at its end)
  std::vector<double> logits_;
  std::vector<double> odds_;
  bool extreme_logits_ = false;
  SequenceLikelihood likelihood_;
  double mean_absent_ = 0;
};

// Eq. (10), recomputed after each observation (p_absent() is then a read, and the trial loop
// asks after every observation anyway): on the prior's logit grid where that is exact to
// ~1e-15, else by the adaptive quadrature (see LogitGridRule). The normaliser is computed once.
}  // namespace

// The exact approach's work for one prior: its grid, its quadrature (built when first asked
// for), and the quadrature's posteriors by log-likelihood ratio.
struct ReasonerStore::Exact {
  explicit Exact(const BetaPrior& prior) : prior(prior), grid(prior) {}
  // p(not E | o) by quadrature for the ratio d, from the kept ones where d was asked before.
  double absent(double d);
  const BetaPrior prior;
  const LogitGridRule grid;
  std::mutex mutex;
  std::optional<BetaQuadrature> quadrature;
  std::map<double, double> absent_by_ratio;
  static constexpr size_t kMaxPosteriors = size_t{1} << 14;
};

double ReasonerStore::Exact::absent(double d) {
  const std::lock_guard<std::mutex> lock(mutex);
  if (const auto it = absent_by_ratio.find(d); it != absent_by_ratio.end()) return it->second;
  if (!quadrature) quadrature.emplace(prior);  // its normaliser alone costs tens of us
  const double p = exact_posterior(*quadrature, d).absent;
  if (!std::isnan(d) && absent_by_ratio.size() < kMaxPosteriors) absent_by_ratio.emplace(d, p);
  return p;
}

namespace {

class ExactReasoner final : public ExistenceReasoner {
 public:
  ExactReasoner(const BetaPrior& prior, ReasonerStore* store)
      : prior_(prior),
        shared_(store != nullptr ? store->exact(prior) : nullptr),
        own_grid_(shared_ ? std::nullopt : std::optional<LogitGridRule>(prior)),
        grid_(shared_ ? shared_->grid : *own_grid_) {
    p_absent_ = absent(0);
  }
  void observe(const StepLikelihood& step) override {
    likelihood_.add(step);
    p_absent_ = absent(likelihood_.log_ratio());
  }
  double p_absent() const override { return p_absent_; }
  std::string name() const override { return "exact"; }

 private:
  double absent(double d) const {
    if (grid_.usable() && std::isfinite(d)) {
      const double p = grid_.absent(d);
      if (p > kKeepDigits && p < 1 - kKeepDigits) return p;
    }
    if (shared_) return shared_->absent(d);
    if (!quadrature_) quadrature_.emplace(prior_);  // its normaliser alone costs tens of us
    return exact_posterior(*quadrature_, d).absent;
  }
  static constexpr double kKeepDigits = 1e-4;

  BetaPrior prior_;
  mutable std::optional<BetaQuadrature> quadrature_;
  std::shared_ptr<ReasonerStore::Exact> shared_;  // the run's, with a store
  std::optional<LogitGridRule> own_grid_;         // without one
  const LogitGridRule& grid_;
  SequenceLikelihood likelihood_;
  double p_absent_;
};

void check_settings(const MetareasoningSettings& s) {
  // Every field is checked whatever the approach: a bad value in a config is an error even
  // where the chosen approach would ignore it.
  check_beta_prior(s.prior);
  auto unit = [](double x) { return x > 0 && x < 1; };
  if (!unit(s.value_ub))
    throw std::invalid_argument("metareasoning: value_ub must be in (0, 1), got " +
                                std::to_string(s.value_ub));
  if (!unit(s.tau_minus))
    throw std::invalid_argument("metareasoning: tau_minus must be in (0, 1), got " +
                                std::to_string(s.tau_minus));
  if (s.initial_samples < 1)
    throw std::invalid_argument("metareasoning: initial_samples must be >= 1, got " +
                                std::to_string(s.initial_samples));
  if (s.max_samples < s.initial_samples)
    throw std::invalid_argument("metareasoning: max_samples (" + std::to_string(s.max_samples) +
                                ") must be >= initial_samples (" +
                                std::to_string(s.initial_samples) + ")");
  if (!(s.z > 0) || !std::isfinite(s.z))
    throw std::invalid_argument("metareasoning: z must be finite and > 0, got " +
                                std::to_string(s.z));
}

}  // namespace

// Eq. (9).
StepLikelihood step_likelihood(bool present, double in_fov_likelihood, double outside_mass,
                               double false_positive, double true_negative) {
  // Outside the field of view the scene says nothing about the target, so an observation there
  // is as likely as for an empty scene: FP for o+, TN for o-.
  const double empty_scene = present ? false_positive : true_negative;
  return {in_fov_likelihood + empty_scene * outside_mass, empty_scene};
}

// Eq. (11) unrolled: theta L_E / (theta L_E + (1 - theta) L_A) = logistic of the posterior log
// odds. NaN only where the formula is 0 / 0 (e.g. theta = 0 and L_A = 0).
double posterior_exists(double theta, double log_likelihood_exists, double log_likelihood_absent) {
  return logistic((std::log(theta) + log_likelihood_exists) -
                  (std::log1p(-theta) + log_likelihood_absent));
}

double sample_beta(const BetaPrior& prior, Rng& rng) {
  check_beta_prior(prior);
  const GammaPair g = beta_draw(prior, rng);
  // X / (X + Y) from the logs: X and Y may underflow for tiny shapes, their ratio need not.
  return logistic(g.log_x - g.log_y);
}

const std::vector<ExistenceApproach>& existence_approach_table() {
  using Make = ExistenceApproach::Make;
  static const std::vector<ExistenceApproach> table = {
      {.name = "baseline",
       .description = "never gives up (no existence reasoning)",
       .can_give_up = false,
       .exact = false,
       .make = Make([](const MetareasoningSettings&, Rng, ReasonerStore*) {
         return std::make_unique<BaselineReasoner>();
       })},
      {.name = "expectation",
       .description = "theta = alpha' / (alpha' + beta'), the beta's mean (§III-D1)",
       .can_give_up = true,
       .exact = false,
       .make = Make([](const MetareasoningSettings& s, Rng, ReasonerStore*) {
         return std::make_unique<PointThetaReasoner>(
             "expectation", s.prior.alpha / (s.prior.alpha + s.prior.beta));
       })},
      {.name = "upper_bound",
       .description = "theta = the value_ub quantile of the beta (§III-D2)",
       .can_give_up = true,
       .exact = false,
       .make = Make([](const MetareasoningSettings& s, Rng, ReasonerStore*) {
         // theta with integral_0^theta f = value_ub.
         const boost::math::beta_distribution<double> density(s.prior.alpha, s.prior.beta);
         return std::make_unique<PointThetaReasoner>("upper_bound",
                                                     boost::math::quantile(density, s.value_ub));
       })},
      {.name = "sampling",
       .description =
           "Monte-Carlo over theta, N_0 = samples grown by Eq. (14) up to max_samples (§III-D3)",
       .can_give_up = true,
       .exact = false,
       .make = Make([](const MetareasoningSettings& s, Rng rng, ReasonerStore* store) {
         return std::make_unique<SamplingReasoner>(s, rng, store);
       })},
      {.name = "exact",
       .description =
           "Eq. (10) by numerical quadrature (ours: the reference the others are measured against)",
       .can_give_up = true,
       .exact = true,
       .make = Make([](const MetareasoningSettings& s, Rng, ReasonerStore* store) {
         return std::make_unique<ExactReasoner>(s.prior, store);
       })},
  };
  return table;
}

const std::vector<std::string>& existence_approaches() {
  static const std::vector<std::string> names = names_of(existence_approach_table());
  return names;
}

const ExistenceApproach& find_existence_approach(const std::string& name) {
  return find_named(existence_approach_table(), name, "approach");
}

std::unique_ptr<ExistenceReasoner> make_existence_reasoner(const MetareasoningSettings& settings,
                                                           Rng rng) {
  return make_existence_reasoner(settings, rng, nullptr);
}

std::unique_ptr<ExistenceReasoner> make_existence_reasoner(const MetareasoningSettings& settings,
                                                           Rng rng, ReasonerStore* store) {
  const ExistenceApproach& approach = find_existence_approach(settings.approach);
  check_settings(settings);
  return approach.make(settings, rng, store);
}

ReasonerStore::ReasonerStore(size_t max_samples) : max_samples_(max_samples) {}
ReasonerStore::~ReasonerStore() = default;

std::shared_ptr<const ReasonerStore::Drawn> ReasonerStore::samples(const BetaPrior& prior,
                                                                   const Rng& stream) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  const auto it = drawn_.find(Key{prior.alpha, prior.beta, stream.state()});
  return it == drawn_.end() ? nullptr : it->second;
}

std::shared_ptr<ReasonerStore::Exact> ReasonerStore::exact(const BetaPrior& prior) {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::shared_ptr<Exact>& exact = exact_[{prior.alpha, prior.beta}];
  if (!exact) exact = std::make_shared<Exact>(prior);
  return exact;
}

void ReasonerStore::keep(const BetaPrior& prior, const Rng& stream,
                         std::shared_ptr<const Drawn> drawn) {
  const std::lock_guard<std::mutex> lock(mutex_);
  const Key key{prior.alpha, prior.beta, stream.state()};
  const auto it = drawn_.find(key);
  const size_t had = it != drawn_.end() ? it->second->logits.size() : 0, has = drawn->logits.size();
  if (has <= had || samples_ - had + has > max_samples_) return;
  samples_ = samples_ - had + has;
  drawn_.insert_or_assign(key, std::move(drawn));
}

size_t ReasonerStore::samples_kept() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return samples_;
}

}  // namespace aspomdp
