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
// That makes the expected entropy after the scene an O(|F|) computation.
double InformationGainPolicy::information_gain(const SearchContext& context, int cell,
                                               double sum_p_log_p) {
  const auto& fov = context.map.field_of_view(cell);
  const SceneSensorModel& model = context.model;
  double mass = 0, a_fov = 0;
  double p[16], present[16];
  const size_t n = fov.size();
  for (size_t j = 0; j < n; ++j) {
    p[j] = context.belief.probability(fov[j].cell);
    present[j] = model.p_present(fov[j].visibility);
    mass += p[j];
    a_fov += x_log_x(p[j]);
  }
  const double rest = std::max(0.0, 1.0 - mass), a_rest = sum_p_log_p - a_fov;
  double expected_entropy = 0;
  for (int z = 0; z < 2; ++z) {
    const double outside = z ? model.false_positive : 1.0 - model.false_positive;
    double p_z = rest * outside, inside_terms = 0;
    for (size_t j = 0; j < n; ++j) p_z += p[j] * (z ? present[j] : 1.0 - present[j]);
    if (p_z <= 0) continue;
    for (size_t j = 0; j < n; ++j) {
      inside_terms += x_log_x(p[j] * (z ? present[j] : 1.0 - present[j]) / p_z);
    }
    const double scale = outside / p_z;
    const double outside_terms = scale > 0 ? scale * (a_rest + rest * std::log(scale)) : 0.0;
    expected_entropy += p_z * -(inside_terms + outside_terms);
  }
  return -sum_p_log_p - expected_entropy;
}

int InformationGainPolicy::next_scene(const SearchContext& context) {
  const int n = context.map.cells();
  double sum_p_log_p = 0;
  for (int i = 0; i < n; ++i) sum_p_log_p += x_log_x(context.belief.probability(i));
  context.map.distances_from(context.robot_cell, distances_);
  int best = 0;
  double best_value = -std::numeric_limits<double>::infinity();
  for (int c = 0; c < n; ++c) {
    const double value = information_gain(context, c, sum_p_log_p) -
                         distance_cost_ * distances_[c] * context.move_time;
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
