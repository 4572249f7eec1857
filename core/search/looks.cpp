#include "core/search/looks.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "core/search/camera.hpp"

namespace aspomdp {

double binary_entropy(double p) {
  auto x_log_x = [](double x) { return x > 0 ? x * std::log(x) : 0.0; };
  return -x_log_x(p) - x_log_x(1 - p);
}

IndependentLooks::IndependentLooks(const SceneSensorModel& model) : visibility_(model.visibility) {
  for (int ring = 0; ring < 3; ++ring) {
    entropy_[static_cast<size_t>(ring)] =
        binary_entropy(std::clamp(model.p_present(visibility_.of_ring(ring)), 0.0, 1.0));
  }
}

CameraGeometry::CameraGeometry(const GridMap& map, double camera_radius, int subdivisions)
    : map_(map), radius_(camera_radius), s_(subdivisions) {
  if (s_ < 1 || s_ > 64)
    throw std::invalid_argument("correlated looks: subdivisions must lie in [1, 64]");
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      const size_t k = static_cast<size_t>((dx + 1) + 3 * (dy + 1));
      masks_[k].resize(static_cast<size_t>(s_ * s_));
      int seen = 0;
      for (int j = 0; j < s_; ++j) {
        for (int i = 0; i < s_; ++i) {
          const bool in = camera_sees(camera_radius, dx, dy, {(i + 0.5) / s_, (j + 0.5) / s_});
          masks_[k][static_cast<size_t>(i + s_ * j)] = in;
          seen += in;
        }
      }
      coverage_[k] = static_cast<double>(seen) / (s_ * s_);
    }
  }
  if (!(coverage_[4] > 0))
    throw std::invalid_argument("correlated looks: the camera sees none of its own cell");
  group_points();
}

std::shared_ptr<const CameraGeometry> CameraGeometryCache::get(double camera_radius,
                                                               int subdivisions) {
  for (const auto& geometry : built_) {
    if (geometry->camera_radius() == camera_radius && geometry->subdivisions() == subdivisions)
      return geometry;
  }
  built_.push_back(std::make_shared<const CameraGeometry>(map_, camera_radius, subdivisions));
  return built_.back();
}

CorrelatedLooks::CorrelatedLooks(const GridMap& map, const SceneSensorModel& model,
                                 int subdivisions)
    : CorrelatedLooks(
          std::make_shared<const CameraGeometry>(map, model.camera_radius, subdivisions), model) {}

CorrelatedLooks::CorrelatedLooks(std::shared_ptr<const CameraGeometry> geometry,
                                 const SceneSensorModel& model)
    : geometry_(std::move(geometry)),
      map_(geometry_->map()),
      model_(model),
      s_(geometry_->subdivisions()),
      masks_(geometry_->masks()),
      coverage_(geometry_->coverage()),
      slot_(static_cast<size_t>(map_.cells()), -1),
      set_mass_(geometry_->sets()) {
  if (geometry_->camera_radius() != model.camera_radius)
    throw std::invalid_argument(
        "correlated looks: the geometry's camera radius is not the model's");
  // The model's true-positive rate is the centre cell's, which the camera covers only in part
  // when its radius is below sqrt(2)/2: a seen target answers fp + (tp - fp) / coverage.
  p_present_seen_ = std::clamp(model.p_present(1.0 / coverage_[4]), 0.0, 1.0);
  const double span = model_.true_positive - model_.false_positive;
  visibility_scale_ = span != 0 ? (p_present_seen_ - model_.false_positive) / span : 1.0;
  for (size_t k = 0; k < coverage_.size(); ++k) coverage_entropy_[k] = answer_entropy(coverage_[k]);
}

double CorrelatedLooks::answer_entropy(double p_seen) const {
  return binary_entropy(std::clamp(model_.p_present(p_seen * visibility_scale_), 0.0, 1.0));
}

size_t CorrelatedLooks::offset(int viewpoint, int cell) const {
  const int dx = map_.cell_x(cell) - map_.cell_x(viewpoint),
            dy = map_.cell_y(cell) - map_.cell_y(viewpoint);
  return static_cast<size_t>((dx + 1) + 3 * (dy + 1));
}

double CorrelatedLooks::p_seen(int viewpoint, int cell) const {
  const int slot = slot_[static_cast<size_t>(cell)];
  const std::array<double, 9>& share =
      slot < 0 ? coverage_ : seen_share_[static_cast<size_t>(slot)];
  return share[offset(viewpoint, cell)];
}

// The visibility v with fp + (tp - fp) v = P(seen) P(present | seen) + (1 - P(seen)) fp.
void CorrelatedLooks::visibilities(int viewpoint, std::span<const FovCell> fov,
                                   std::span<double> out) const {
  for (size_t j = 0; j < fov.size(); ++j)
    out[j] = p_seen(viewpoint, fov[j].cell) * visibility_scale_;
}

void CorrelatedLooks::answer_entropies(int viewpoint, std::span<const FovCell> fov,
                                       std::span<double> out) const {
  for (size_t j = 0; j < fov.size(); ++j) {
    const int slot = slot_[static_cast<size_t>(fov[j].cell)];
    const size_t k = offset(viewpoint, fov[j].cell);
    out[j] = slot < 0 ? coverage_entropy_[k] : entropy_[static_cast<size_t>(slot)][k];
  }
}

// Bayes over each covered cell's points: a seen point explains the answer as the centre cell
// does, an unseen one as an empty scene does.
void CorrelatedLooks::observe(int viewpoint, std::span<const FovCell> fov, bool present) {
  const double seen_likelihood = present ? p_present_seen_ : 1.0 - p_present_seen_;
  const double unseen = model_.outside_likelihood(present);
  for (const FovCell& f : fov) {
    int& slot = slot_[static_cast<size_t>(f.cell)];
    if (slot < 0) {
      slot = static_cast<int>(position_.size());
      position_.emplace_back(static_cast<size_t>(s_ * s_), 1.0 / (s_ * s_));
      seen_share_.push_back(coverage_);
      entropy_.push_back(coverage_entropy_);
    }
    std::vector<double>& p = position_[static_cast<size_t>(slot)];
    std::array<double, 9>& shares = seen_share_[static_cast<size_t>(slot)];
    std::array<double, 9>& entropies = entropy_[static_cast<size_t>(slot)];
    const std::vector<uint8_t>& m = masks_[offset(viewpoint, f.cell)];
    double total = 0;
    for (size_t i = 0; i < p.size(); ++i) {
      p[i] *= m[i] ? seen_likelihood : unseen;
      total += p[i];
    }
    // Both likelihoods 0 cannot happen for a sensor model with fp in (0, 1); start again from
    // uniform positions rather than divide by 0 if it does.
    if (!(total > 0)) {
      p.assign(p.size(), 1.0 / static_cast<double>(p.size()));
      shares = coverage_;
      entropies = coverage_entropy_;
      continue;
    }
    for (double& x : p) x /= total;
    for (size_t k = 0; k < masks_.size(); ++k) {
      double share = 0;
      for (size_t i = 0; i < p.size(); ++i) share += masks_[k][i] ? p[i] : 0.0;
      shares[k] = share;
      entropies[k] = answer_entropy(share);
    }
  }
}

// A point is seen from the viewpoints of its room within the radius, all inside the 3 x 3 block
// around its cell. The key names that set: its first viewpoint in row order (a cell) and the
// others' offsets from it (dx in [-2, 2], dy in [0, 2]: 15 bits). Sets are numbered in the order
// of their keys.
void CameraGeometry::group_points() {
  std::vector<std::map<uint64_t, std::vector<int>>> by_cell(static_cast<size_t>(map_.cells()));
  std::map<uint64_t, int> set_of_key;
  for (int c = 0; c < map_.cells(); ++c) {
    const int x = map_.cell_x(c), y = map_.cell_y(c);
    for (int i = 0; i < s_ * s_; ++i) {
      int anchor = -1, anchor_x = 0, anchor_y = 0;
      uint64_t bits = 0;
      for (int dy = 1; dy >= -1; --dy) {  // viewpoint rows from the lowest y up
        for (int dx = 1; dx >= -1; --dx) {
          // The viewpoint at (x - dx, y - dy) sees this cell at offset (dx, dy).
          const int vx = x - dx, vy = y - dy, viewpoint = map_.cell_at(vx, vy);
          if (viewpoint < 0 || map_.ring_in_view(viewpoint, c) < 0) continue;
          if (!masks_[static_cast<size_t>((dx + 1) + 3 * (dy + 1))][static_cast<size_t>(i)])
            continue;
          if (anchor < 0) {
            anchor = viewpoint;
            anchor_x = vx;
            anchor_y = vy;
          }
          bits |= uint64_t{1} << ((vx - anchor_x + 2) + 5 * (vy - anchor_y));
        }
      }
      // Unseen from everywhere (radius below 1/2): its own cell alone, never confused.
      const uint64_t key = anchor < 0 ? (uint64_t{1} << 63) | static_cast<uint64_t>(c)
                                      : (static_cast<uint64_t>(anchor) << 15) | bits;
      by_cell[static_cast<size_t>(c)][key].push_back(i);
      set_of_key.emplace(key, 0);
    }
  }
  int next = 0;
  for (auto& [key, set] : set_of_key) set = next++;
  sets_ = set_of_key.size();
  groups_.resize(by_cell.size());
  for (size_t c = 0; c < by_cell.size(); ++c) {
    for (auto& [key, points] : by_cell[c])
      groups_[c].push_back({set_of_key[key], std::move(points)});
  }
}

// Each set's mass is summed over its cells in cell order, as each cell adds its share once.
double CorrelatedLooks::claimable_mass(const CellBelief& belief, double tau_plus) const {
  const double scale = 1 / belief.total_weight();
  for (int c = 0; c < map_.cells(); ++c) {
    const double weight = belief.weight(c) * scale;
    if (!(weight > 0)) continue;
    const int slot = slot_[static_cast<size_t>(c)];
    for (const CameraGeometry::Group& g : geometry_->groups(c)) {
      double share = 0;
      if (slot < 0) {
        share = static_cast<double>(g.points.size()) / (s_ * s_);
      } else {
        const std::vector<double>& p = position_[static_cast<size_t>(slot)];
        for (int i : g.points) share += p[static_cast<size_t>(i)];
      }
      SetMass& set = set_mass_[static_cast<size_t>(g.set)];
      if (!set.touched) touched_.push_back(g.set);
      set.touched = true;
      set.total += weight * share;
      set.best = std::max(set.best, weight * share);
    }
  }
  double claimable = 0;
  for (int set : touched_) {
    SetMass& mass = set_mass_[static_cast<size_t>(set)];
    if (mass.best > tau_plus * mass.total) claimable += mass.total;
    mass = SetMass{};
  }
  touched_.clear();
  return std::min(1.0, claimable);
}

}  // namespace aspomdp
