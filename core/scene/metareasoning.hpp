// Reasoning about the target's existence (§III-D, Eq. 8-14): is the target in the domain at
// all, and should the robot give up?
//
// The prior probability theta = P(E) that the target exists has a beta density (Eq. 8) with
// parameters (alpha', beta'): historical counts from comparable domains plus the answer set's
// evidence. Each scene observation o_t has a likelihood under E and under not-E (Eq. 9); their
// products over the sequence (Eq. 12) are kept in log space. p(not E | o_1:t) is then
// computed by one of the approaches below; the robot stops when it exceeds tau-.
#pragma once

#include <array>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <tuple>
#include <vector>

#include "core/base/random.hpp"
#include "core/scene/beta_quadrature.hpp"

namespace aspomdp {

// Eq. (9). `in_fov_likelihood` is sum_{i in FoV} O(o_t, a_t, s_i) b_t(i) and `outside_mass`
// is sum_{i not in FoV} b_t(i), with b_t the cell belief (assuming existence) before the
// update; fp and tn are the sensor's false-positive and true-negative rates.
struct StepLikelihood {
  double given_exists = 1;  // p(o_t | E, a_t, b_t)
  double given_absent = 1;  // p(o_t | not E, a_t, b_t)
};
StepLikelihood step_likelihood(bool present, double in_fov_likelihood, double outside_mass,
                               double false_positive, double true_negative);

// One verb: take the next observation's likelihoods, then say p(not E | o_1:t).
// observe() throws std::invalid_argument for a negative or non-finite likelihood, or when the
// sequence so far has zero likelihood under both E and not E (the state is then unchanged).
class ExistenceReasoner {
 public:
  virtual ~ExistenceReasoner() = default;
  virtual void observe(const StepLikelihood& step) = 0;
  virtual double p_absent() const = 0;  // p(not E | o_1:t)
  virtual std::string name() const = 0;
  bool stop(double tau_minus) const { return p_absent() > tau_minus; }
};

struct MetareasoningSettings {
  std::string approach = "baseline";  // baseline | expectation | upper_bound | sampling | exact
  BetaPrior prior;
  double value_ub = 0.9;  // upper_bound: theta is the value_ub quantile of the beta
  // sampling: after each observation Eq. (14) gives N_t; samples are added (never removed) up
  // to min(N_t, max_samples); mean == tau_minus (Eq. 14 divides by zero) takes max_samples.
  int initial_samples = 100;  // sampling: N_0
  int max_samples = 10000;    // sampling: cap on the adaptive count of Eq. (14)
  double z = 1.645;           // sampling: z_sigma of Eq. (14) (90 % confidence)
  double tau_minus = 0.7;     // Eq. (14) uses it; stop when p(not E | o) > tau_minus
};

// What a run's existence reasoners compute is a function of their inputs alone, and a trial's
// strategies, at every point of a sweep, build theirs on the same inputs: the sampling
// approach's samples depend on its prior and random stream, the exact approach's grid and
// quadrature on its prior, and a quadrature posterior on the prior and the log-likelihood
// ratio, which trials sharing a prefix of observations share. A store keeps each once for the
// run, and a reasoner takes from it what another computed before. The numbers are the same;
// only the work is saved. Thread-safe: one per run, shared by its threads.
class ReasonerStore {
 public:
  // At most `max_samples` samples are kept in all (8 bytes each), and 2^14 posteriors a prior;
  // past that, new ones are computed and not kept.
  explicit ReasonerStore(size_t max_samples);
  ~ReasonerStore();
  struct Drawn {
    std::vector<double> logits;  // the sampling reasoner's logits, in the order drawn
    Rng after;                   // the stream after them
  };
  // What was kept for (prior, stream); null when nothing was.
  std::shared_ptr<const Drawn> samples(const BetaPrior& prior, const Rng& stream) const;
  // Keeps `drawn` for (prior, stream) unless as many were kept already or the store is full.
  void keep(const BetaPrior& prior, const Rng& stream, std::shared_ptr<const Drawn> drawn);
  size_t samples_kept() const;
  // The exact approach's (in metareasoning.cpp).
  struct Exact;
  std::shared_ptr<Exact> exact(const BetaPrior& prior);

 private:
  using Key = std::tuple<double, double, std::array<uint64_t, 4>>;
  mutable std::mutex mutex_;
  std::map<Key, std::shared_ptr<const Drawn>> drawn_;
  std::map<std::pair<double, double>, std::shared_ptr<Exact>> exact_;
  size_t max_samples_, samples_ = 0;
};

// The approaches, registered once by name: what each is, and a factory. `rng` feeds the
// sampling approach (a trial's strategy stream); `store` is the run's (null: none).
struct ExistenceApproach {
  using Make = std::function<std::unique_ptr<ExistenceReasoner>(const MetareasoningSettings&, Rng,
                                                                ReasonerStore*)>;
  std::string name;
  std::string description;
  bool can_give_up = true;  // false for the baseline, which never stops a search
  bool exact = false;       // the reference itself: its error is not measured
  Make make;
};
const std::vector<ExistenceApproach>& existence_approach_table();  // in the paper's order
const std::vector<std::string>& existence_approaches();            // their names
// Throws InputError "unknown approach "x" (did you mean ...); known: ...".
const ExistenceApproach& find_existence_approach(const std::string& name);

// The approach named in `settings`. Throws InputError for an unknown name, and
// std::invalid_argument for invalid settings (alpha or beta <= 0, value_ub or tau_minus
// outside (0, 1), sample counts < 1, max_samples < initial_samples, z <= 0), whichever
// approach is named.
std::unique_ptr<ExistenceReasoner> make_existence_reasoner(const MetareasoningSettings& settings,
                                                           Rng rng);
// The same, the reasoner sharing what it computes through the run's `store` (null: none).
std::unique_ptr<ExistenceReasoner> make_existence_reasoner(const MetareasoningSettings& settings,
                                                           Rng rng, ReasonerStore* store);

// Building blocks, exposed for tests:
// Eq. (11) in closed form for one theta: p_theta(E | o_1:t) from the log sequence likelihoods.
double posterior_exists(double theta, double log_likelihood_exists, double log_likelihood_absent);
// Eq. (10) by quadrature: posterior_exists_exact and posterior_absent_on_grid
// (core/scene/beta_quadrature.hpp).
// A beta(alpha, beta) draw from our own gamma sampler (Marsaglia-Tsang), deterministic per Rng.
double sample_beta(const BetaPrior& prior, Rng& rng);

}  // namespace aspomdp
