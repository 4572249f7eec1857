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
  find_atoms();
  group_points();
  find_layouts();
  order_sets();
  fov_offsets_.resize(static_cast<size_t>(map_.cells()));
  for (int v = 0; v < map_.cells(); ++v) {
    for (const FovCell& f : map_.field_of_view(v)) {
      const int dx = map_.cell_x(f.cell) - map_.cell_x(v),
                dy = map_.cell_y(f.cell) - map_.cell_y(v);
      fov_offsets_[static_cast<size_t>(v)].push_back(static_cast<uint8_t>((dx + 1) + 3 * (dy + 1)));
    }
  }
}

void CameraGeometry::find_atoms() {
  std::map<uint16_t, uint16_t> atom_of_offsets;
  atom_of_.resize(static_cast<size_t>(s_ * s_));
  for (size_t i = 0; i < atom_of_.size(); ++i) {
    uint16_t offsets = 0;
    for (size_t k = 0; k < masks_.size(); ++k) offsets |= static_cast<uint16_t>(masks_[k][i] << k);
    const auto [it, added] =
        atom_of_offsets.try_emplace(offsets, static_cast<uint16_t>(atom_offsets_.size()));
    if (added) atom_offsets_.push_back(offsets);
    atom_of_[i] = it->second;
    for (size_t k = 0; k < masks_.size(); ++k) {
      if (masks_[k][i]) mask_atoms_[k].push_back(it->second);
    }
  }
}

void CameraGeometry::find_layouts() {
  auto same_points = [](const std::vector<Group>& a, const std::vector<Group>& b) {
    if (a.size() != b.size()) return false;
    for (size_t g = 0; g < a.size(); ++g) {
      if (a[g].points != b[g].points) return false;
    }
    return true;
  };
  for (int c = 0; c < map_.cells(); ++c) {
    int layout = 0;
    while (layout < layouts() && !same_points(groups(c), layout_groups(layout))) ++layout;
    if (layout == layouts()) {
      layout_cell_.push_back(c);
      std::vector<double>& uniform = uniform_shares_.emplace_back();
      for (const Group& g : groups(c))
        uniform.push_back(static_cast<double>(g.points.size()) / (s_ * s_));
    }
    layout_of_.push_back(layout);
  }
}

void CameraGeometry::order_sets() {
  std::vector<int> rank(sets_, -1);
  std::vector<std::vector<int>> terms;  // by rank
  first_term_.push_back(0);
  for (int c = 0; c < map_.cells(); ++c) {
    const std::vector<Group>& cell_groups = groups(c);
    for (size_t g = 0; g < cell_groups.size(); ++g) {
      int& r = rank[static_cast<size_t>(cell_groups[g].set)];
      if (r < 0) {
        r = static_cast<int>(terms.size());
        terms.emplace_back();
      }
      terms[static_cast<size_t>(r)].push_back(first_term_.back() + static_cast<int>(g));
    }
    first_term_.push_back(first_term_.back() + static_cast<int>(cell_groups.size()));
  }
  term_slot_.resize(static_cast<size_t>(first_term_.back()));
  term_set_.resize(term_slot_.size());
  set_begin_.push_back(0);
  for (size_t r = 0; r < terms.size(); ++r) {
    set_begin_.push_back(set_begin_.back());
    for (const int term : terms[r]) {
      term_slot_[static_cast<size_t>(term)] = set_begin_.back()++;
      term_set_[static_cast<size_t>(term)] = static_cast<int>(r);
      slot_term_.push_back(term);
    }
  }
  for (int c = 0; c < map_.cells(); ++c)
    term_cell_.insert(term_cell_.end(), static_cast<size_t>(first_term_[c + 1] - first_term_[c]),
                      c);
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

bool CameraGeometryCache::serves(const GridMap& map) const {
  if (map.rooms() != map_.rooms()) return false;
  for (int r = 0; r < map.rooms(); ++r) {
    const RoomRect &a = map.room(r), &b = map_.room(r);
    if (a.x != b.x || a.y != b.y || a.width != b.width || a.height != b.height) return false;
  }
  return true;
}

std::shared_ptr<LookStates> CameraGeometryCache::look_states(const SceneSensorModel& model,
                                                             int subdivisions) {
  size_t held = 0;
  for (const auto& states : states_) held += states->size();
  if (held > kMaxStates) {
    for (const auto& states : states_) {
      if (states.use_count() == 1) states->clear();
    }
  }
  for (const auto& states : states_) {
    if (states->serves(model) && states->geometry().subdivisions() == subdivisions) return states;
  }
  states_.push_back(std::make_shared<LookStates>(get(model.camera_radius, subdivisions), model));
  return states_.back();
}

LookStates::LookStates(std::shared_ptr<const CameraGeometry> geometry,
                       const SceneSensorModel& model)
    : geometry_(std::move(geometry)), model_(model), atoms_(geometry_->atom_offsets().size()) {
  if (geometry_->camera_radius() != model.camera_radius)
    throw std::invalid_argument(
        "correlated looks: the geometry's camera radius is not the model's");
  const std::array<double, 9>& coverage = geometry_->coverage();
  // The model's true-positive rate is the centre cell's, which the camera covers only in part
  // when its radius is below sqrt(2)/2: a seen target answers fp + (tp - fp) / coverage.
  p_present_seen_ = std::clamp(model.p_present(1.0 / coverage[4]), 0.0, 1.0);
  const double span = model_.true_positive - model_.false_positive;
  visibility_scale_ = span != 0 ? (p_present_seen_ - model_.false_positive) / span : 1.0;
  for (size_t k = 0; k < coverage.size(); ++k) coverage_entropy_[k] = answer_entropy(coverage[k]);
  scratch_.resize(atoms_);
  clear();
}

bool LookStates::serves(const SceneSensorModel& model) const {
  return model.true_positive == model_.true_positive &&
         model.false_positive == model_.false_positive &&
         model.camera_radius == geometry_->camera_radius();
}

void LookStates::clear() {
  values_.clear();
  next_.clear();
  shares_.clear();
  entropies_.clear();
  visibilities_.clear();
  group_share_at_.clear();
  group_share_.clear();
  uniform_at_.clear();
  for (int layout = 0; layout < geometry_->layouts(); ++layout) {
    uniform_at_.push_back(static_cast<int>(group_share_.size()));
    const std::span<const double> uniform = geometry_->uniform_shares(layout);
    group_share_.insert(group_share_.end(), uniform.begin(), uniform.end());
  }
  scratch_.assign(atoms_, 1.0 / (geometry_->points()));
  add_state(scratch_.data(), geometry_->coverage(), coverage_entropy_);
}

int LookStates::add_state(const double* values, const std::array<double, 9>& shares,
                          const std::array<double, 9>& entropies) {
  const int state = static_cast<int>(shares_.size());
  values_.insert(values_.end(), values, values + atoms_);
  std::array<int, 18> none;
  none.fill(-1);
  next_.push_back(none);
  shares_.push_back(shares);
  entropies_.push_back(entropies);
  std::array<double, 9>& visibility = visibilities_.emplace_back();
  for (size_t k = 0; k < shares.size(); ++k) visibility[k] = shares[k] * visibility_scale_;
  group_share_at_.resize(group_share_at_.size() + static_cast<size_t>(geometry_->layouts()), -1);
  return state;
}

double LookStates::answer_entropy(double p_seen) const {
  return binary_entropy(std::clamp(model_.p_present(p_seen * visibility_scale_), 0.0, 1.0));
}

// Bayes over the points: a seen point explains the answer as the centre cell does, an unseen
// one as an empty scene does. Point by point in index order, as a cell's own vector of points
// would be updated: each point's value is its atom's.
int LookStates::after(int state, size_t k, bool present) {
  const size_t edge = 2 * k + present;
  if (const int known = next_[static_cast<size_t>(state)][edge]; known >= 0) return known;
  const double seen_likelihood = present ? p_present_seen_ : 1.0 - p_present_seen_;
  const double unseen = model_.outside_likelihood(present);
  const std::span<const uint16_t> atom_of = geometry_->atom_of(),
                                  offsets = geometry_->atom_offsets();
  double* p = scratch_.data();
  const double* before = values_.data() + static_cast<size_t>(state) * atoms_;
  for (size_t a = 0; a < atoms_; ++a)
    p[a] = before[a] * ((offsets[a] >> k & 1) ? seen_likelihood : unseen);
  double total = 0;
  for (const uint16_t a : atom_of) total += p[a];
  // Both likelihoods 0 cannot happen for a sensor model with fp in (0, 1); start again from
  // uniform positions rather than divide by 0 if it does.
  int reached = kUniform;
  if (total > 0) {
    for (size_t a = 0; a < atoms_; ++a) p[a] /= total;
    // Each share sums the points its mask sees in point order (the others would add +0).
    std::array<double, 9> shares, entropies;
    for (size_t m = 0; m < shares.size(); ++m) {
      double share = 0;
      for (const uint16_t a : geometry_->mask_atoms(m)) share += p[a];
      shares[m] = share;
      entropies[m] = answer_entropy(share);
    }
    reached = add_state(p, shares, entropies);
  }
  next_[static_cast<size_t>(state)][edge] = reached;
  return reached;
}

int LookStates::group_shares_at(int state, int layout) {
  if (state < 0) return uniform_at_[static_cast<size_t>(layout)];
  int& at = group_share_at_[static_cast<size_t>(state) * static_cast<size_t>(geometry_->layouts()) +
                            static_cast<size_t>(layout)];
  if (at < 0) {
    at = static_cast<int>(group_share_.size());
    const double* p = values_.data() + static_cast<size_t>(state) * atoms_;
    const std::span<const uint16_t> atom_of = geometry_->atom_of();
    for (const CameraGeometry::Group& g : geometry_->layout_groups(layout)) {
      double share = 0;
      for (int i : g.points) share += p[atom_of[static_cast<size_t>(i)]];
      group_share_.push_back(share);
    }
  }
  return at;
}

CorrelatedLooks::CorrelatedLooks(const GridMap& map, const SceneSensorModel& model,
                                 int subdivisions)
    : CorrelatedLooks(
          std::make_shared<const CameraGeometry>(map, model.camera_radius, subdivisions), model) {}

CorrelatedLooks::CorrelatedLooks(std::shared_ptr<const CameraGeometry> geometry,
                                 const SceneSensorModel& model)
    : CorrelatedLooks(std::make_shared<LookStates>(std::move(geometry), model), model) {}

CorrelatedLooks::CorrelatedLooks(std::shared_ptr<LookStates> states, const SceneSensorModel& model)
    : states_(std::move(states)),
      geometry_(states_->geometry()),
      map_(geometry_.map()),
      state_(static_cast<size_t>(map_.cells()), LookStates::kUniform),
      terms_(static_cast<size_t>(geometry_.first_terms().back())),
      set_mass_(geometry_.sets()) {
  if (!states_->serves(model))
    throw std::invalid_argument("correlated looks: the look states are not the model's");
  for (int c = 0; c < map_.cells(); ++c)
    share_at_.push_back(states_->group_shares_at(-1, geometry_.layout_of(c)));
  const size_t cells = state_.size(), terms = terms_.size(),
               sets = geometry_.set_begins().size() - 1;
  bound_.weight.assign(cells, std::numeric_limits<double>::quiet_NaN());
  bound_.share_at.assign(cells, -1);
  bound_.term.assign(terms, 0.0);
  bound_.sure.assign(sets, 0);
  bound_.cell_sure.assign(cells, 0.0);
  bound_.set_dirty.assign(sets, 0);
  bound_.cell_dirty.assign(cells, 0);
  sums_.weight.assign(cells, std::numeric_limits<double>::quiet_NaN());
  sums_.state.assign(cells, -1);
  sums_.effective.assign(cells, 0.0);
  sums_.largest.assign(cells, 0.0);
  sums_.dirty.assign(cells, 0);
}

size_t CorrelatedLooks::offset(int viewpoint, int cell) const {
  const int dx = map_.cell_x(cell) - map_.cell_x(viewpoint),
            dy = map_.cell_y(cell) - map_.cell_y(viewpoint);
  return static_cast<size_t>((dx + 1) + 3 * (dy + 1));
}

double CorrelatedLooks::p_seen(int viewpoint, int cell) const {
  return states_->seen_shares(state_[static_cast<size_t>(cell)])[offset(viewpoint, cell)];
}

// The visibility v with fp + (tp - fp) v = P(seen) P(present | seen) + (1 - P(seen)) fp.
void CorrelatedLooks::visibilities(int viewpoint, std::span<const FovCell> fov,
                                   std::span<double> out) const {
  const std::span<const uint8_t> k = geometry_.fov_offsets(viewpoint);
  for (size_t j = 0; j < fov.size(); ++j)
    out[j] = states_->visibilities(state_[static_cast<size_t>(fov[j].cell)])[k[j]];
}

void CorrelatedLooks::answer_entropies(int viewpoint, std::span<const FovCell> fov,
                                       std::span<double> out) const {
  const std::span<const uint8_t> k = geometry_.fov_offsets(viewpoint);
  for (size_t j = 0; j < fov.size(); ++j)
    out[j] = states_->entropies(state_[static_cast<size_t>(fov[j].cell)])[k[j]];
}

void CorrelatedLooks::observe(int viewpoint, std::span<const FovCell> fov, bool present) {
  const std::span<const uint8_t> k = geometry_.fov_offsets(viewpoint);
  for (size_t j = 0; j < fov.size(); ++j) {
    const size_t cell = static_cast<size_t>(fov[j].cell);
    int& state = state_[cell];
    state = states_->after(state, k[j], present);
    share_at_[cell] = states_->group_shares_at(state, geometry_.layout_of(fov[j].cell));
  }
}

// A point is seen from the viewpoints of its room within the radius, all inside the 3 x 3 block
// around its cell. The key names that set: its first viewpoint in row order (a cell) and the
// others' offsets from it (dx in [-2, 2], dy in [0, 2]: 15 bits). Sets are numbered in the order
// of their keys.
uint64_t CameraGeometry::set_key(int cell, const std::array<int, 9>& viewpoint,
                                 uint16_t offsets) const {
  const int x = map_.cell_x(cell), y = map_.cell_y(cell);
  int anchor = -1, anchor_x = 0, anchor_y = 0;
  uint64_t bits = 0;
  for (int dy = 1; dy >= -1; --dy) {  // viewpoint rows from the lowest y up
    for (int dx = 1; dx >= -1; --dx) {
      const int k = (dx + 1) + 3 * (dy + 1), vx = x - dx, vy = y - dy;
      if (viewpoint[static_cast<size_t>(k)] < 0 || !(offsets >> k & 1)) continue;
      if (anchor < 0) {
        anchor = viewpoint[static_cast<size_t>(k)];
        anchor_x = vx;
        anchor_y = vy;
      }
      bits |= uint64_t{1} << ((vx - anchor_x + 2) + 5 * (vy - anchor_y));
    }
  }
  // Unseen from everywhere (radius below 1/2): its own cell alone, never confused.
  return anchor < 0 ? (uint64_t{1} << 63) | static_cast<uint64_t>(cell)
                    : (static_cast<uint64_t>(anchor) << 15) | bits;
}

void CameraGeometry::group_points() {
  std::vector<std::map<uint64_t, std::vector<int>>> by_cell(static_cast<size_t>(map_.cells()));
  std::map<uint64_t, int> set_of_key;
  std::vector<std::vector<int>*> group_of_atom(atom_offsets_.size());
  for (int c = 0; c < map_.cells(); ++c) {
    const int x = map_.cell_x(c), y = map_.cell_y(c);
    // The viewpoints around that see this cell, the same for all its points; then each atom's
    // key (its points are seen alike), then the points in order into their atoms' groups.
    std::array<int, 9> viewpoint{};
    for (int dy = 1; dy >= -1; --dy) {
      for (int dx = 1; dx >= -1; --dx) {
        // The viewpoint at (x - dx, y - dy) sees this cell at offset (dx, dy).
        const int v = map_.cell_at(x - dx, y - dy);
        viewpoint[static_cast<size_t>((dx + 1) + 3 * (dy + 1))] =
            v >= 0 && map_.ring_in_view(v, c) >= 0 ? v : -1;
      }
    }
    for (size_t a = 0; a < atom_offsets_.size(); ++a) {
      const uint64_t key = set_key(c, viewpoint, atom_offsets_[a]);
      group_of_atom[a] = &by_cell[static_cast<size_t>(c)][key];
      set_of_key.emplace(key, 0);
    }
    for (int i = 0; i < s_ * s_; ++i) group_of_atom[atom_of_[static_cast<size_t>(i)]]->push_back(i);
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

// With every cell's weight positive, the scan below reaches the sets in the geometry's order:
// the same sums, term by term, set by set.
bool CorrelatedLooks::claimable_mass_by_sets(const CellBelief& belief, double tau_plus,
                                             double& claimable) const {
  const double scale = 1 / belief.total_weight();
  const double* pool = states_->group_share_pool();
  const int* first = geometry_.first_terms().data();
  const int* slot = geometry_.term_slots().data();
  double* term = terms_.data();
  for (int c = 0; c < map_.cells(); ++c) {
    const double weight = belief.weight(c) * scale;
    if (!(weight > 0)) return false;
    const double* share = pool + share_at_[static_cast<size_t>(c)] - first[c];
    for (int t = first[c]; t < first[c + 1]; ++t) term[slot[t]] = weight * share[t];
  }
  claimable = 0;
  const std::span<const int> begin = geometry_.set_begins();
  for (size_t r = 0; r + 1 < begin.size(); ++r) {
    double total = 0, best = 0;
    for (int i = begin[r]; i < begin[r + 1]; ++i) {
      total += term[i];
      best = std::max(best, term[i]);
    }
    if (best > tau_plus * total) claimable += total;
  }
  return true;
}

// The bound. claimable_mass adds, set by set, each claimable set's total, the sum of its terms
// (weight * scale) * share with scale = 1 / total weight. Each such term lies within a relative
// 4u (u = 2^-53) of scale times weight * share, the unscaled term kept here; so a set's total
// lies within 13u of scale times T, the sum of its unscaled terms, and its largest term within
// 4u of scale times B, the largest of them (subnormal numbers add at most 1e-300 in all, far
// below every margin here). A set with B > tau+ T (1 + 1e-12) is then claimable in
// claimable_mass's own arithmetic, whatever the scale. A rounded sum of n nonnegative numbers
// lies within a relative n u of the exact one, and leaving terms out never raises it, so
// claimable_mass >= scale * L * (1 - 1e-9), L the unscaled terms of those sets summed cell by
// cell: the rounding comes to about (sets + cells) u, far inside 1e-9 on any map.
bool CorrelatedLooks::claimable_at_least(const CellBelief& belief, double tau_plus,
                                         double level) const {
  const double scale = 1 / belief.total_weight();
  if (!(tau_plus > 0 && tau_plus < 1 && level <= 1 && scale > 0 && std::isfinite(scale)))
    return false;
  const bool retau = tau_plus != bound_.tau_plus;
  for (int c = 0; c < map_.cells(); ++c) {
    const double w = belief.weight(c);
    if (!(w >= 0 && w <= std::numeric_limits<double>::max())) return false;
  }
  for (int c = 0; c < map_.cells(); ++c) {
    const size_t cell = static_cast<size_t>(c);
    const double w = belief.weight(c);
    if (retau || w != bound_.weight[cell] || share_at_[cell] != bound_.share_at[cell])
      bound_cell_terms(c, w);
  }
  bound_.tau_plus = tau_plus;
  bound_sets(tau_plus);
  double sure = 0;
  for (const double mass : bound_.cell_sure) sure += mass;
  return scale * sure * (1 - 1e-9) >= level;
}

void CorrelatedLooks::bound_cell_terms(int cell, double weight) const {
  const size_t c = static_cast<size_t>(cell);
  bound_.weight[c] = weight;
  bound_.share_at[c] = share_at_[c];
  const int* first = geometry_.first_terms().data();
  const double* share = states_->group_share_pool() + share_at_[c] - first[cell];
  for (int t = first[cell]; t < first[cell + 1]; ++t) {
    bound_.term[static_cast<size_t>(t)] = weight > 0 ? weight * share[t] : 0.0;
    const int r = geometry_.term_sets()[static_cast<size_t>(t)];
    if (!bound_.set_dirty[static_cast<size_t>(r)]) bound_.dirty_sets.push_back(r);
    bound_.set_dirty[static_cast<size_t>(r)] = 1;
  }
}

// The dirty sets' verdicts afresh, then the sure mass of every cell of theirs.
void CorrelatedLooks::bound_sets(double tau_plus) const {
  const std::span<const int> begin = geometry_.set_begins(), term_of = geometry_.slot_terms(),
                             cell_of = geometry_.term_cells(), set_of = geometry_.term_sets(),
                             first = geometry_.first_terms();
  for (const int r : bound_.dirty_sets) {
    double total = 0, best = 0;
    for (int i = begin[static_cast<size_t>(r)]; i < begin[static_cast<size_t>(r) + 1]; ++i) {
      const double x = bound_.term[static_cast<size_t>(term_of[static_cast<size_t>(i)])];
      total += x;
      best = std::max(best, x);
    }
    bound_.sure[static_cast<size_t>(r)] = total > 0 && best > tau_plus * total * (1 + 1e-12);
    bound_.set_dirty[static_cast<size_t>(r)] = 0;
    for (int i = begin[static_cast<size_t>(r)]; i < begin[static_cast<size_t>(r) + 1]; ++i) {
      const size_t c =
          static_cast<size_t>(cell_of[static_cast<size_t>(term_of[static_cast<size_t>(i)])]);
      if (!bound_.cell_dirty[c]) bound_.dirty_cells.push_back(static_cast<int>(c));
      bound_.cell_dirty[c] = 1;
    }
  }
  bound_.dirty_sets.clear();
  for (const int c : bound_.dirty_cells) {
    double mass = 0;
    for (int t = first[static_cast<size_t>(c)]; t < first[static_cast<size_t>(c) + 1]; ++t) {
      if (bound_.sure[static_cast<size_t>(set_of[static_cast<size_t>(t)])])
        mass += bound_.term[static_cast<size_t>(t)];
    }
    bound_.cell_sure[static_cast<size_t>(c)] = mass;
    bound_.cell_dirty[static_cast<size_t>(c)] = 0;
  }
  bound_.dirty_cells.clear();
}

LookModel::ViewpointSums CorrelatedLooks::viewpoint_sums(const CellBelief& belief) const {
  for (int c = 0; c < map_.cells(); ++c) {
    const size_t cell = static_cast<size_t>(c);
    const double w = belief.weight(c);
    // NaN never equals itself: such a cell's views are summed every time.
    if (w == sums_.weight[cell] && state_[cell] == sums_.state[cell]) continue;
    sums_.weight[cell] = w;
    sums_.state[cell] = state_[cell];
    // The views that hold this cell are those of the cells in its own.
    for (const FovCell& f : map_.field_of_view(c)) sums_.dirty[static_cast<size_t>(f.cell)] = 1;
  }
  for (int v = 0; v < map_.cells(); ++v) {
    if (!sums_.dirty[static_cast<size_t>(v)]) continue;
    const auto& fov = map_.field_of_view(v);
    const std::span<const uint8_t> k = geometry_.fov_offsets(v);
    double effective = 0, largest = 0;
    for (size_t j = 0; j < fov.size(); ++j) {
      const double visibility =
          states_->visibilities(state_[static_cast<size_t>(fov[j].cell)])[k[j]];
      effective += belief.weight(fov[j].cell) * visibility;
      largest = std::max(largest, visibility);
    }
    sums_.effective[static_cast<size_t>(v)] = effective;
    sums_.largest[static_cast<size_t>(v)] = largest;
    sums_.dirty[static_cast<size_t>(v)] = 0;
  }
  return {sums_.effective, sums_.largest};
}

bool CorrelatedLooks::claimable_below(const CellBelief& belief, double tau_plus,
                                      double level) const {
  return !claimable_at_least(belief, tau_plus, level) && claimable_mass(belief, tau_plus) < level;
}

// Each set's mass is summed over its cells in cell order, as each cell adds its share once.
double CorrelatedLooks::claimable_mass(const CellBelief& belief, double tau_plus) const {
  if (double claimable = 0; claimable_mass_by_sets(belief, tau_plus, claimable))
    return std::min(1.0, claimable);
  const double scale = 1 / belief.total_weight();
  for (int c = 0; c < map_.cells(); ++c) {
    const double weight = belief.weight(c) * scale;
    if (!(weight > 0)) continue;
    const double* shares = states_->group_share_pool() + share_at_[static_cast<size_t>(c)];
    const std::vector<CameraGeometry::Group>& groups = geometry_.groups(c);
    for (size_t g = 0; g < groups.size(); ++g) {
      SetMass& set = set_mass_[static_cast<size_t>(groups[g].set)];
      if (!set.touched) touched_.push_back(groups[g].set);
      set.touched = true;
      set.total += weight * shares[g];
      set.best = std::max(set.best, weight * shares[g]);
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
