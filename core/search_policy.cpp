#include "core/search_policy.hpp"

#include <cmath>
#include <limits>

namespace aspomdp {

namespace {
double x_log_x(double x) { return x > 0 ? x * std::log(x) : 0.0; }
}  // namespace

// For an outcome z with likelihood L_j in the field of view F and L_o elsewhere, the posterior
// is q_i = p_i L_i / P(z). Cells outside F all scale by L_o / P(z), so their share of the
// posterior entropy follows from A = sum_i p_i log p_i and the sums over F alone:
//   sum_{i not in F} q_i log q_i = (L_o/P) [ (A - A_F) + (1 - m_F) log(L_o/P) ].
// That makes the expected entropy after one scene an O(|F|) computation.
double InformationGainPolicy::information_gain(const SearchContext& context, int cell,
                                               double sum_p_log_p) {
  const auto& fov = context.map.field_of_view(cell);
  const SceneSensorModel& model = context.model;
  double a_fov = 0;
  for (const FovCell& f : fov) a_fov += x_log_x(context.belief.probability(f.cell));
  double expected_entropy = 0;
  for (int z = 0; z < 2; ++z) {
    const FovLikelihood in_view = fov_likelihood(context.belief, fov, model, z == 1);
    const double rest = std::max(0.0, 1.0 - in_view.mass);
    const double outside = model.outside_likelihood(z == 1);
    const double p_z = rest * outside + in_view.likelihood;
    if (p_z <= 0) continue;
    double inside_terms = 0;
    for (const FovCell& f : fov) {
      inside_terms += x_log_x(context.belief.probability(f.cell) * model.likelihood(f.visibility, z == 1) / p_z);
    }
    const double scale = outside / p_z;
    const double outside_terms = scale > 0 ? scale * (sum_p_log_p - a_fov + rest * std::log(scale)) : 0.0;
    expected_entropy += p_z * -(inside_terms + outside_terms);
  }
  return -sum_p_log_p - expected_entropy;
}

// All viewpoints at once. The likelihood in the field of view depends only on the ring
// (centre, edge, corner), so each viewpoint needs six sums over its field of view -- the
// posterior mass M_k and the p log p mass A_k per ring k, i.e. the belief and p log p
// convolved with the ring kernels -- and then, with L_k the ring's likelihood for outcome z,
//   P(z)            = sum_k M_k L_k + (1 - m) L_o
//   sum_F q log q   = [ sum_k (A_k L_k + M_k L_k log L_k) - log P(z) sum_k M_k L_k ] / P(z)
// plus the outside share above. The logarithms left (log P(z)) are taken for all viewpoints
// together, vectorised.
void InformationGainPolicy::information_gains(const SearchContext& context, Eigen::VectorXd& gains) {
  const int n = context.map.cells();
  const SceneSensorModel& model = context.model;
  p_.resize(n);
  for (int i = 0; i < n; ++i) p_[i] = context.belief.probability(i);
  p_log_p_ = (p_ > 0).select(p_ * p_.max(1e-300).log(), 0.0);
  const double sum_p_log_p = p_log_p_.sum();
  double visibility[3] = {1.0, context.map.fov_weights().edge, context.map.fov_weights().diagonal};
  for (int k = 0; k < 3; ++k) {
    mass_[k].setZero(n);
    mass_log_[k].setZero(n);
  }
  for (int c = 0; c < n; ++c) {
    for (const FovCell& f : context.map.field_of_view(c)) {
      mass_[f.ring][c] += p_[f.cell];
      mass_log_[f.ring][c] += p_log_p_[f.cell];
    }
  }
  double l_present[3], l_absent[3], ll_present[3], ll_absent[3];
  for (int k = 0; k < 3; ++k) {
    l_present[k] = model.p_present(visibility[k]);
    l_absent[k] = 1.0 - l_present[k];
    ll_present[k] = x_log_x(l_present[k]);
    ll_absent[k] = x_log_x(l_absent[k]);
  }
  const Eigen::ArrayXd mass = mass_[0] + mass_[1] + mass_[2];
  const Eigen::ArrayXd a_fov = mass_log_[0] + mass_log_[1] + mass_log_[2];
  const Eigen::ArrayXd rest = (1.0 - mass).max(0.0);
  const Eigen::ArrayXd a_rest = sum_p_log_p - a_fov;
  Eigen::ArrayXd expected_entropy = Eigen::ArrayXd::Zero(n);
  for (int z = 0; z < 2; ++z) {
    const double* l = z ? l_present : l_absent;
    const double* ll = z ? ll_present : ll_absent;
    const double outside = z ? model.false_positive : 1.0 - model.false_positive;
    const Eigen::ArrayXd inside_mass = mass_[0] * l[0] + mass_[1] * l[1] + mass_[2] * l[2];
    const Eigen::ArrayXd p_z = inside_mass + rest * outside;
    const Eigen::ArrayXd log_p_z = p_z.max(1e-300).log();
    const Eigen::ArrayXd inside_terms =
        (mass_log_[0] * l[0] + mass_log_[1] * l[1] + mass_log_[2] * l[2] + mass_[0] * ll[0] +
         mass_[1] * ll[1] + mass_[2] * ll[2] - log_p_z * inside_mass) /
        p_z.max(1e-300);
    const double log_outside = outside > 0 ? std::log(outside) : 0.0;
    const Eigen::ArrayXd scale = outside / p_z.max(1e-300);
    const Eigen::ArrayXd outside_terms =
        outside > 0 ? Eigen::ArrayXd(scale * (a_rest + rest * (log_outside - log_p_z)))
                    : Eigen::ArrayXd::Zero(n);
    expected_entropy += (p_z > 0).select(p_z * -(inside_terms + outside_terms), 0.0);
  }
  gains = (-sum_p_log_p - expected_entropy).matrix();
}

int InformationGainPolicy::next_scene(const SearchContext& context) {
  const int n = context.map.cells();
  information_gains(context, gains_);
  context.map.distances_from(context.robot_cell, distances_);
  int best = 0;
  double best_value = -std::numeric_limits<double>::infinity();
  const double scene_time = std::max(context.model.scene_time, 1e-9);
  for (int c = 0; c < n; ++c) {
    const double cost = distances_[static_cast<size_t>(c)] * context.move_time + scene_time;
    const double value = gains_[c] / cost;
    if (value > best_value) {
      best_value = value;
      best = c;
    }
  }
  return best;
}

int GreedyPolicy::next_scene(const SearchContext& context) {
  const int n = context.map.cells();
  context.map.distances_from(context.robot_cell, distances_);
  int best = 0;
  double best_p = -1;
  for (int c = 0; c < n; ++c) {
    const double p = context.belief.probability(c);
    // Equal within rounding counts as a tie, broken by distance (then by index).
    if (p > best_p * (1 + 1e-12) || (p >= best_p * (1 - 1e-12) && distances_[c] < distances_[best])) {
      best_p = std::max(p, best_p);
      best = c;
    }
  }
  return best;
}

}  // namespace aspomdp
