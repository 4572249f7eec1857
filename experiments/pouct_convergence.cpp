#include "experiments/pouct_convergence.hpp"

#include <tbb/parallel_for.h>

#include <cmath>
#include <limits>

#include "core/search/episode_expectimax.hpp"

namespace aspomdp {
namespace {

// Four scenes ahead: the exact tree has (2 cells)^4 histories at its last depth, some
// thousands here.
constexpr int kDepth = 4;

Eigen::VectorXd vector_of(std::initializer_list<double> values) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (const double x : values) v[i++] = x;
  return v;
}

// Beliefs that put the most mass away from the robot, noisy sensors (several scenes an
// episode), and each of the stop rules in play somewhere: a time limit within reach of the
// depth, giving up, or neither.
const std::vector<ConvergenceProblem>& problems() {
  static const std::vector<ConvergenceProblem> all = [] {
    const double never = std::numeric_limits<double>::quiet_NaN();
    const double unlimited = std::numeric_limits<double>::infinity();
    std::vector<ConvergenceProblem> p;
    p.push_back({.name = "three rooms of 2 x 1; may be absent; 20 time units left",
                 .map = row_of_rooms({"a", "b", "c"}, 2, 1),
                 .belief = CellBelief(vector_of({0.05, 0.1, 0.3, 0.05, 0.4, 0.1})),
                 .model = {.true_positive = 0.8, .false_positive = 0.2, .scene_time = 0.1},
                 .robot = 0,
                 .p_absent = 0.2,
                 .tau_minus = 0.9,
                 .time_left = 20});
    p.push_back({.name = "two rooms of 2 x 2; always present; no time limit",
                 .map = row_of_rooms({"a", "b"}, 2, 2),
                 .belief = CellBelief(vector_of({0.2, 0.05, 0.05, 0.1, 0.1, 0.3, 0.1, 0.1})),
                 .model = {.true_positive = 0.9,
                           .false_positive = 0.1,
                           .scene_time = 0.2,
                           .visibility = {.edge = 0.46, .diagonal = 0.08}},
                 .robot = 3,
                 .p_absent = never,
                 .tau_minus = 1.0,
                 .time_left = unlimited});
    p.push_back({.name = "three rooms of 1 x 2; may be absent; 15 time units left",
                 .map = row_of_rooms({"a", "b", "c"}, 1, 2),
                 .belief = CellBelief(vector_of({0.3, 0.1, 0.05, 0.25, 0.2, 0.1})),
                 .model = {.true_positive = 0.7, .false_positive = 0.15, .scene_time = 0.3},
                 .robot = 2,
                 .p_absent = 0.1,
                 .tau_minus = 0.95,
                 .time_left = 15});
    return p;
  }();
  return all;
}

}  // namespace

std::vector<ConvergenceSetting> convergence_settings() {
  PouctSettings time;
  time.depth = kDepth;
  PouctSettings time_spread = time;
  time_spread.exploration = std::sqrt(2.0);
  time_spread.exploration_units = PouctSettings::ExplorationUnits::spread;
  PouctSettings claims = time;
  claims.reward = PouctSettings::Reward::claims;
  PouctSettings claims_spread = time_spread;
  claims_spread.reward = PouctSettings::Reward::claims;
  return {{.name = "time_c100", .settings = time},
          {.name = "time_spread", .settings = time_spread},
          {.name = "claims_c100", .settings = claims},
          {.name = "claims_spread", .settings = claims_spread}};
}

int convergence_problems() { return static_cast<int>(problems().size()); }

const ConvergenceProblem& convergence_problem(int problem) {
  return problems().at(static_cast<size_t>(problem));
}

SearchContext ConvergenceProblem::context() const {
  return {.map = map,
          .belief = belief,
          .model = model,
          .robot_cell = robot,
          .move_time = 1.0,
          .tau_plus = 0.8,
          .p_absent = p_absent,
          .tau_minus = tau_minus,
          .time_left = time_left};
}

std::vector<ConvergenceRow> pouct_convergence(const std::vector<int>& budgets, int seeds,
                                              const std::vector<ConvergenceSetting>& settings) {
  const size_t n_problems = problems().size(), n_budgets = budgets.size();
  const size_t n_seeds = static_cast<size_t>(seeds);
  std::vector<EpisodeValues> exact;  // by (setting, problem)
  for (const ConvergenceSetting& s : settings) {
    for (const ConvergenceProblem& p : problems())
      exact.push_back(exact_episode_values(p.context(), s.settings));
  }
  std::vector<ConvergenceRow> rows(settings.size() * n_problems * n_budgets * n_seeds);
  // One task a (setting, problem, seed): its budgets in turn, each a fresh search.
  tbb::parallel_for(size_t{0}, settings.size() * n_problems * n_seeds, [&](size_t task) {
    const size_t seed = task % n_seeds, sp = task / n_seeds;
    const size_t problem = sp % n_problems, setting = sp / n_problems;
    const EpisodeValues& values = exact[sp];
    const SearchContext context = problems()[problem].context();
    for (size_t b = 0; b < n_budgets; ++b) {
      PouctSettings s = settings[setting].settings;
      s.simulations = budgets[b];
      PouctPolicy policy(s, Rng(seed, static_cast<uint64_t>(budgets[b]), Stream::strategy));
      const int choice = policy.next_scene(context);
      const double value = values.first[static_cast<size_t>(choice)];
      rows[((sp * n_budgets) + b) * n_seeds + seed] = {
          settings[setting].name,
          static_cast<int>(problem),
          budgets[b],
          seed,
          choice,
          values.best,
          values.value - value,
          policy.root_values()[static_cast<size_t>(choice)],
          value};
    }
  });
  return rows;
}

}  // namespace aspomdp
