#include "core/search_policy.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace aspomdp {

namespace {
double x_log_x(double x) { return x > 0 ? x * std::log(x) : 0.0; }
double binary_entropy(double p) { return -x_log_x(p) - x_log_x(1 - p); }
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

SceneInformation::SceneInformation(const SceneSensorModel& model, const FovWeights& weights)
    : visibility_{1.0, weights.edge, weights.diagonal},
      true_positive_(model.true_positive),
      false_positive_(model.false_positive),
      empty_entropy_(binary_entropy(model.false_positive)) {
  for (int k = 0; k < 3; ++k) {
    present_[k] = model.p_present(visibility_[k]);
    entropy_[k] = binary_entropy(present_[k]);
  }
  // f(q) = h(fp + (tp - fp) q) - q h(tp) - (1 - q) h(fp), the binary channel of the bound.
  const double tp = model.true_positive, fp = model.false_positive;
  if (tp == fp) return;  // the scene says nothing: f = 0
  auto f = [&](double q) { return binary_entropy(fp + (tp - fp) * q) - q * entropy_[0] - (1 - q) * empty_entropy_; };
  slope_ = (fp > 0 && fp < 1) ? (tp - fp) * std::log((1 - fp) / fp) - entropy_[0] + empty_entropy_
                              : std::numeric_limits<double>::infinity();
  // f'(q) = (tp - fp) log((1 - P) / P) - h(tp) + h(fp) vanishes at P* below.
  const double p_star = 1 / (1 + std::exp((entropy_[0] - empty_entropy_) / (tp - fp)));
  peak_ = f(std::clamp((p_star - fp) / (tp - fp), 0.0, 1.0));
}

double SceneInformation::gain(const double mass[3]) const {
  const double rest = std::max(0.0, 1.0 - (mass[0] + mass[1] + mass[2]));
  const double present = mass[0] * present_[0] + mass[1] * present_[1] + mass[2] * present_[2] + rest * false_positive_;
  const double given_cell =
      mass[0] * entropy_[0] + mass[1] * entropy_[1] + mass[2] * entropy_[2] + rest * empty_entropy_;
  return binary_entropy(std::clamp(present, 0.0, 1.0)) - given_cell;
}

double SceneInformation::bound(double effective_mass) const {
  // The gains are differences of O(1) terms: 1e-12 nats covers their rounding many times over.
  constexpr double rounding = 1e-12;
  const double linear = std::isfinite(slope_) ? slope_ * effective_mass : peak_;
  return std::min(linear, peak_) + rounding;
}

namespace {

// The ring masses of the scene centred at (x, y) of a w x h room whose cells start at `first`
// (row by row, GridMap's numbering): the 3 x 3 window clipped to the room, which is
// GridMap::field_of_view, summed by index arithmetic instead of through the cell lists.
template <class Weights>
void window_masses(const Weights& weight, double scale, int first, int w, int h, int x, int y, double mass[3]) {
  const int c = first + y * w + x;
  const bool left = x > 0, right = x + 1 < w, down = y > 0, up = y + 1 < h;
  double edge = 0, corner = 0;
  if (left) edge += weight(c - 1);
  if (right) edge += weight(c + 1);
  if (down) {
    edge += weight(c - w);
    if (left) corner += weight(c - w - 1);
    if (right) corner += weight(c - w + 1);
  }
  if (up) {
    edge += weight(c + w);
    if (left) corner += weight(c + w - 1);
    if (right) corner += weight(c + w + 1);
  }
  mass[0] = weight(c) * scale;
  mass[1] = edge * scale;
  mass[2] = corner * scale;
}

}  // namespace

void InformationGainPolicy::information_gains(const SearchContext& context, Eigen::VectorXd& gains) {
  const SceneInformation info(context.model, context.map.fov_weights());
  const auto weight = context.belief.weights();
  const double scale = 1 / context.belief.total_weight();
  gains.resize(context.map.cells());
  for (int r = 0; r < context.map.rooms(); ++r) {
    const RoomRect& rect = context.map.room(r);
    const int first = context.map.cells_of_room(r).front();
    for (int y = 0; y < rect.height; ++y) {
      for (int x = 0; x < rect.width; ++x) {
        double mass[3];
        window_masses(weight, scale, first, rect.width, rect.height, x, y, mass);
        gains[first + y * rect.width + x] = info.gain(mass);
      }
    }
  }
}

void InformationGainPolicy::scan_room(const SearchContext& context, int room, Best& best) {
  const SceneInformation& info = *info_;
  const RoomRect& rect = context.map.room(room);
  const int first = context.map.cells_of_room(room).front();
  const bool by_portals = distances_.portals(room, portals_);
  const auto weight = context.belief.weights();
  const double scale = 1 / context.belief.total_weight();
  const double scene_time = std::max(context.model.scene_time, 1e-9);
  for (int y = 0; y < rect.height; ++y) {
    for (int x = 0; x < rect.width; ++x) {
      const int c = first + y * rect.width + x;
      int walk = std::numeric_limits<int>::max();
      if (by_portals) {
        for (const auto& p : portals_) walk = std::min(walk, p.base + std::abs(rect.x + x - p.x) + std::abs(rect.y + y - p.y));
      } else {
        walk = distances_.to(c);
      }
      const double time = walk * context.move_time + scene_time;
      double mass[3];
      window_masses(weight, scale, first, rect.width, rect.height, x, y, mass);
      if (prune_) {
        const double effective = mass[0] + mass[1] * info.visibility(1) + mass[2] * info.visibility(2);
        if (info.bound(effective) / time < best.value) continue;
      }
      ++evaluated_;
      const double value = info.gain(mass) / time;
      if (value > best.value || (value == best.value && c < best.cell)) best = {value, c};
    }
  }
}

int InformationGainPolicy::next_scene(const SearchContext& context) {
  const GridMap& map = context.map;
  if (!info_ || !info_->same_inputs(context.model, map.fov_weights())) info_.emplace(context.model, map.fov_weights());
  const SceneInformation& info = *info_;
  distances_.reset(map, context.robot_cell);
  evaluated_ = 0;
  Best best{-std::numeric_limits<double>::infinity(), -1};
  if (!prune_) {
    for (int r = 0; r < map.rooms(); ++r) scan_room(context, r, best);
    return best.cell;
  }
  const double scene_time = std::max(context.model.scene_time, 1e-9);
  room_bound_.resize(static_cast<size_t>(map.rooms()));
  int first = 0;
  const auto weight = context.belief.weights();
  const double scale = 1 / context.belief.total_weight();
  // A viewpoint's effective mass is at most its room's mass, and at most the room's largest
  // cell mass times the window's total visibility.
  const double window = 1 + 4 * info.visibility(1) + 4 * info.visibility(2);
  for (int r = 0; r < map.rooms(); ++r) {
    const int begin = map.cells_of_room(r).front();
    const int end = begin + static_cast<int>(map.cells_of_room(r).size());
    double sum = 0, max = 0;
    for (int c = begin; c < end; ++c) {
      sum += weight(c);
      max = std::max(max, weight(c));
    }
    const double time = distances_.to_room(r) * context.move_time + scene_time;
    room_bound_[r] = info.bound(std::min(sum, window * max) * scale) / time;
    if (room_bound_[r] > room_bound_[first]) first = r;
  }
  scan_room(context, first, best);
  for (int r = 0; r < map.rooms(); ++r) {
    if (r != first && !(room_bound_[r] < best.value)) scan_room(context, r, best);
  }
  return best.cell;
}

int GreedyPolicy::next_scene(const SearchContext& context) {
  const int n = context.map.cells();
  distances_.reset(context.map, context.robot_cell);
  int best = 0, best_distance = -1;  // the walk to `best`, taken when a tie needs it
  double best_p = -1;
  for (int c = 0; c < n; ++c) {
    const double p = context.belief.probability(c);
    // Equal within rounding counts as a tie, broken by distance (then by index).
    bool take = p > best_p * (1 + 1e-12);
    int distance = -1;
    if (!take && p >= best_p * (1 - 1e-12)) {
      if (best_distance < 0) best_distance = distances_.to(best);
      distance = distances_.to(c);
      take = distance < best_distance;
    }
    if (take) {
      best_p = std::max(p, best_p);
      best = c;
      best_distance = distance;
    }
  }
  return best;
}

}  // namespace aspomdp
