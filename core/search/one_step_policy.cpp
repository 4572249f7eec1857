#include "core/search/one_step_policy.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>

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
      inside_terms += x_log_x(context.belief.probability(f.cell) *
                              model.likelihood_in_ring(f.ring, z == 1) / p_z);
    }
    const double scale = outside / p_z;
    const double outside_terms =
        scale > 0 ? scale * (sum_p_log_p - a_fov + rest * std::log(scale)) : 0.0;
    expected_entropy += p_z * -(inside_terms + outside_terms);
  }
  return -sum_p_log_p - expected_entropy;
}

namespace {

// The ring masses of the scene centred at (x, y) of a w x h room whose cells start at `first`
// (row by row, GridMap's numbering): the 3 x 3 window clipped to the room, which is
// GridMap::field_of_view, summed by index arithmetic instead of through the cell lists.
template <class Weights>
void window_masses(const Weights& weight, double scale, int first, int w, int h, int x, int y,
                   double mass[3]) {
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

void InformationGainPolicy::information_gains(const SearchContext& context,
                                              Eigen::VectorXd& gains) {
  const SceneInformation& info = SceneInformation::cached(context.model);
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

namespace {

// The time to walk to each viewpoint from the robot and analyse its scene: the walks from the
// map's table where it has one, else from `distances` (reset at the robot's cell).
struct ViewpointTimes {
  const SearchContext& context;
  const DistancesFrom& distances;
  std::span<const uint16_t> walk;  // empty without the table
  double scene_time;
  double operator()(int c) const {
    return (walk.empty() ? distances.to(c) : walk[static_cast<size_t>(c)]) * context.move_time +
           scene_time;
  }
};

// Each viewpoint's gain bound over its time: >= its rate (gain / time), as rounding is
// monotonic.
void bound_rates(const SearchContext& context, const SceneInformation& info,
                 const ViewpointTimes& time, std::vector<double>& rate) {
  const GridMap& map = context.map;
  const auto weight = context.belief.weights();
  const double scale = 1 / context.belief.total_weight();
  for (int r = 0; r < map.rooms(); ++r) {
    const RoomRect& rect = map.room(r);
    const int first = map.cells_of_room(r).front();
    for (int y = 0; y < rect.height; ++y) {
      for (int x = 0; x < rect.width; ++x) {
        double mass[3];
        window_masses(weight, scale, first, rect.width, rect.height, x, y, mass);
        const int c = first + y * rect.width + x;
        rate[c] = info.gain_bound(info.split(mass)) / time(c);
      }
    }
  }
}

// The gain of viewpoint c exactly as information_gains takes it, and its rate.
void exact_rate(const SearchContext& context, const SceneInformation& info,
                const ViewpointTimes& time, int c, Eigen::VectorXd& gains,
                std::vector<double>& rate) {
  const GridMap& map = context.map;
  const int room = map.room_of(c);
  const RoomRect& rect = map.room(room);
  double mass[3];
  window_masses(context.belief.weights(), 1 / context.belief.total_weight(),
                map.cells_of_room(room).front(), rect.width, rect.height, map.cell_x(c) - rect.x,
                map.cell_y(c) - rect.y, mass);
  gains[c] = info.gain(mass);
  rate[c] = gains[c] / time(c);
}

}  // namespace

// The ranking needs the exact rate of few viewpoints: each one's bound rate is >= its rate.
// The `width` largest bounds' exact rates have a minimum L that the width-th best rate is at
// least, so a viewpoint of bound below L ranks below the beam; those left are ranked by the
// exact rate, as before. Gains of the viewpoints not ranked are left NaN, their rates bounds.
void InformationGainPolicy::best_viewpoints(const SearchContext& context, int width,
                                            Eigen::VectorXd& gains, std::vector<double>& rate,
                                            DistancesFrom& distances, std::vector<int>& out) {
  const GridMap& map = context.map;
  const int cells = map.cells();
  const size_t k = std::min(static_cast<size_t>(cells), static_cast<size_t>(std::max(width, 0)));
  distances.reset(map, context.robot_cell);
  const WalkTable* walks = map.walk_table();
  const ViewpointTimes time{context, distances,
                            walks ? walks->from(context.robot_cell) : std::span<const uint16_t>(),
                            std::max(context.model.scene_time, 1e-9)};
  rate.resize(static_cast<size_t>(cells));
  auto by_rate = [&](int a, int b) { return rate[a] > rate[b] || (rate[a] == rate[b] && a < b); };
  out.resize(static_cast<size_t>(cells));
  std::iota(out.begin(), out.end(), 0);
  if (k == static_cast<size_t>(cells)) {  // every viewpoint ranked: no bound can skip one
    information_gains(context, gains);
    for (int c = 0; c < cells; ++c) rate[c] = gains[c] / time(c);
    std::sort(out.begin(), out.end(), by_rate);
    return;
  }
  const SceneInformation& info = SceneInformation::cached(context.model);
  gains.setConstant(cells, std::numeric_limits<double>::quiet_NaN());
  bound_rates(context, info, time, rate);
  if (k == 0) {
    out.clear();
    return;
  }
  const auto beam = out.begin() + static_cast<long>(k);
  std::nth_element(out.begin(), beam - 1, out.end(), by_rate);  // the k largest bounds first
  double floor = std::numeric_limits<double>::infinity();
  for (auto c = out.begin(); c != beam; ++c) {
    exact_rate(context, info, time, *c, gains, rate);
    floor = std::min(floor, rate[*c]);
  }
  auto kept = beam;
  for (auto c = beam; c != out.end(); ++c) {
    if (!(rate[*c] < floor)) {
      exact_rate(context, info, time, *c, gains, rate);
      *kept++ = *c;
    }
  }
  std::partial_sort(out.begin(), beam, kept, by_rate);
  out.resize(k);
}

namespace {

// The walk to (x, y) through the nearest of a room's portals; without x, to the row's nearest
// cell.
int portal_walk(const std::vector<DistancesFrom::Portal>& portals, std::optional<int> x, int y) {
  int walk = std::numeric_limits<int>::max();
  for (const auto& p : portals)
    walk = std::min(walk, p.base + (x ? std::abs(*x - p.x) : 0) + std::abs(y - p.y));
  return walk;
}

}  // namespace

// With pruning, a candidate is skipped when bound <= best value * time: compared as products,
// which round differently from the quotient value = gain / time by an ulp, far inside the
// bounds' 1e-12 margin.
void InformationGainPolicy::scan_room(const SearchContext& context, int room, Best& best) {
  const SceneInformation& info = *info_;
  const RoomRect& rect = context.map.room(room);
  const int first = context.map.cells_of_room(room).front();
  const bool by_portals = distances_.portals(room, portals_);
  const auto weight = context.belief.weights();
  const double scale = 1 / context.belief.total_weight();
  const double scene_time = std::max(context.model.scene_time, 1e-9);
  const double room_bound = prune_ ? room_gain_bound_[static_cast<size_t>(room)] : 0.0;
  auto beaten = [&](double bound, double time) { return prune_ && bound < best.value * time; };
  for (int y = 0; y < rect.height; ++y) {
    // The row's nearest cell first: a row too far to win is skipped whole.
    if (by_portals &&
        beaten(room_bound,
               portal_walk(portals_, std::nullopt, rect.y + y) * context.move_time + scene_time))
      continue;
    for (int x = 0; x < rect.width; ++x) {
      const int c = first + y * rect.width + x;
      const int walk =
          by_portals ? portal_walk(portals_, rect.x + x, rect.y + y) : distances_.to(c);
      const double time = walk * context.move_time + scene_time;
      if (beaten(room_bound, time)) continue;
      double mass[3];
      window_masses(weight, scale, first, rect.width, rect.height, x, y, mass);
      ++scanned_;
      if (prune_) {
        const double effective =
            mass[0] + mass[1] * info.visibility(1) + mass[2] * info.visibility(2);
        if (beaten(info.quick_bound(effective), time) || beaten(info.bound(effective), time))
          continue;
      }
      ++evaluated_;
      const double value = info.gain(mass) / time;
      if (value > best.value || (value == best.value && c < best.cell)) best = {value, c};
    }
  }
}

struct InformationGainPolicy::LookScan {
  const SearchContext& context;
  const SceneInformation& info;
  double empty_entropy, scale;
  LookModel::ViewpointSums sums;  // the look model's, if it keeps them (with pruning only)
};

void InformationGainPolicy::consider_with_looks(const LookScan& scan, int c, double time,
                                                Best& best) {
  const SearchContext& context = scan.context;
  const auto& fov = context.map.field_of_view(c);
  double visibility[16], entropy[16];
  const bool kept = !scan.sums.effective.empty();
  if (!kept) context.looks->visibilities(c, fov, std::span<double>(visibility, fov.size()));
  ++scanned_;
  // The bound of SceneInformation holds for any visibilities in [0, 1]: a cell's answer is
  // the centre's with its visibility and an empty scene's otherwise. The quick bound lies
  // above it: where that is beaten already, so is the bound.
  if (prune_) {
    double effective = 0, largest = 0;
    if (kept) {
      effective = scan.sums.effective[static_cast<size_t>(c)];
      largest = scan.sums.largest[static_cast<size_t>(c)];
    } else {
      for (size_t j = 0; j < fov.size(); ++j) {
        effective += context.belief.weight(fov[j].cell) * visibility[j];
        largest = std::max(largest, visibility[j]);
      }
    }
    const double limit = best.value * time, q = effective * scan.scale;
    if (largest <= 1 && (scan.info.quick_bound(q) < limit || scan.info.bound(q) < limit)) return;
  }
  if (kept) context.looks->visibilities(c, fov, std::span<double>(visibility, fov.size()));
  context.looks->answer_entropies(c, fov, std::span<double>(entropy, fov.size()));
  const SceneSensorModel& model = context.model;
  double mass = 0, present = 0, given_cell = 0;
  for (size_t j = 0; j < fov.size(); ++j) {
    const double p = context.belief.weight(fov[j].cell) * scan.scale;
    mass += p;
    present += p * std::clamp(model.p_present(visibility[j]), 0.0, 1.0);
    given_cell += p * entropy[j];
  }
  const double rest = std::max(0.0, 1.0 - mass);
  present = std::clamp(present + rest * model.false_positive, 0.0, 1.0);
  const double value = (binary_entropy(present) - given_cell - rest * scan.empty_entropy) / time;
  ++evaluated_;
  if (value > best.value || (value == best.value && c < best.cell)) best = {value, c};
}

int InformationGainPolicy::scan_with_looks(const SearchContext& context) {
  const GridMap& map = context.map;
  const SceneSensorModel& model = context.model;
  const LookScan scan{
      context, SceneInformation::cached(model), binary_entropy(model.false_positive),
      1 / context.belief.total_weight(),
      prune_ ? context.looks->viewpoint_sums(context.belief) : LookModel::ViewpointSums{}};
  const double scene_time = std::max(model.scene_time, 1e-9);
  // Walks from the map's table where it has one (DistancesFrom's, one load each).
  const WalkTable* walks = map.walk_table();
  const std::span<const uint16_t> walk =
      walks != nullptr ? walks->from(context.robot_cell) : std::span<const uint16_t>();
  Best best{-std::numeric_limits<double>::infinity(), -1};
  auto consider = [&](int c) {
    const int steps = walks != nullptr ? walk[static_cast<size_t>(c)] : distances_.to(c);
    consider_with_looks(scan, c, steps * context.move_time + scene_time, best);
  };
  // Where the robot stands and where the mode is first: good values early let the bound skip
  // more. The order cannot change the choice (ties go to the lowest cell whatever the order).
  const int first = context.robot_cell, second = context.belief.mode();
  consider(first);
  if (second != first) consider(second);
  for (int c = 0; c < map.cells(); ++c) {
    if (c != first && c != second) consider(c);
  }
  return best.cell;
}

// First pass, O(1) a room: the quick bound over a lower bound on the time to get there (the
// Manhattan distance to its rectangle). Returns the room where that is largest, to scan first.
int InformationGainPolicy::bound_rooms(const SearchContext& context, const SceneInformation& info,
                                       double scene_time) {
  const GridMap& map = context.map;
  room_mass_.resize(static_cast<size_t>(map.rooms()));
  room_quick_.resize(static_cast<size_t>(map.rooms()));
  room_gain_bound_.resize(static_cast<size_t>(map.rooms()));
  const auto weight = context.belief.weights();
  const double scale = 1 / context.belief.total_weight();
  // A viewpoint's effective mass is at most its room's mass, and at most the room's largest
  // cell mass times the window's total visibility.
  const double window = 1 + 4 * info.visibility(1) + 4 * info.visibility(2);
  // A belief that tracks the rooms has their sums and maxima at hand (kept incrementally: a
  // relative 1e-9 covers their drift); others are summed here, O(N).
  const bool tracked = context.belief.tracks_regions();
  int first = 0;
  for (int r = 0; r < map.rooms(); ++r) {
    double sum = 0, max = 0;
    if (tracked) {
      sum = context.belief.region_weight(r) * (1 + 1e-9);
      max = context.belief.region_max_weight(r);
    } else {
      const int begin = map.cells_of_room(r).front();
      const int end = begin + static_cast<int>(map.cells_of_room(r).size());
      for (int c = begin; c < end; ++c) {
        sum += weight(c);
        max = std::max(max, weight(c));
      }
    }
    room_mass_[r] = std::min(sum, window * max) * scale;
    const double time =
        map.distance_to_room_at_least(context.robot_cell, r) * context.move_time + scene_time;
    room_quick_[r] = info.quick_bound(room_mass_[r]) / time;
    if (room_quick_[r] > room_quick_[first]) first = r;
  }
  return first;
}

int InformationGainPolicy::next_scene(const SearchContext& context) {
  const GridMap& map = context.map;
  if (!context.independent_looks()) {
    distances_.reset(map, context.robot_cell);
    scanned_ = evaluated_ = 0;
    return scan_with_looks(context);
  }
  if (info_ == nullptr || !info_->same_inputs(context.model)) {
    info_ = &SceneInformation::cached(context.model);
  }
  const SceneInformation& info = *info_;
  distances_.reset(map, context.robot_cell);
  scanned_ = evaluated_ = 0;
  Best best{-std::numeric_limits<double>::infinity(), -1};
  if (!prune_) {
    for (int r = 0; r < map.rooms(); ++r) scan_room(context, r, best);
    return best.cell;
  }
  const double scene_time = std::max(context.model.scene_time, 1e-9);
  const int first = bound_rooms(context, info, scene_time);
  // Then each room that might still win: the tight bound over the exact time to its nearest
  // cell, and if that might too, its viewpoints.
  auto consider = [&](int r) {
    if (room_quick_[r] < best.value) return;
    room_gain_bound_[r] = info.bound(room_mass_[r]);
    if (room_gain_bound_[r] < best.value * (distances_.to_room(r) * context.move_time + scene_time))
      return;
    scan_room(context, r, best);
  };
  consider(first);
  for (int r = 0; r < map.rooms(); ++r) {
    if (r != first) consider(r);
  }
  return best.cell;
}

}  // namespace aspomdp
