#include "core/search/belief.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>
#include <string>

namespace aspomdp {

namespace {

Eigen::VectorXd normalised(const Eigen::VectorXd& prior) {
  if (prior.size() == 0) throw std::invalid_argument("belief: empty prior");
  if ((prior.array() < 0).any() || !prior.allFinite()) {
    throw std::invalid_argument("belief: prior entries must be finite and non-negative");
  }
  const double sum = prior.sum();
  if (!(sum > 0)) throw std::invalid_argument("belief: prior sums to 0");
  // A prior the same in every cell is the uniform one whatever its scale: 1/N exactly, as POMDP
  // only's ones give it. Divided by its rounded sum, a KB that knows nothing (0.25 a room over
  // 25 cells) came out 1.7e-18 off, and its searches parted from POMDP only's by rounding.
  if ((prior.array() == prior[0]).all())
    return Eigen::VectorXd::Constant(prior.size(), 1.0 / static_cast<double>(prior.size()));
  return prior / sum;
}

}  // namespace

CellBelief::CellBelief(const Eigen::VectorXd& prior) : prior_(normalised(prior)) {
  cells_.resize(2, prior_.size());
  discard_observations();
}

void CellBelief::observe(std::span<const FovCell> fov, std::span<const double> inside,
                         double outside) {
  if (fov.size() != inside.size())
    throw std::invalid_argument("belief: fov/likelihood size mismatch");
  if (!(outside > 1e-300)) {
    // Nothing outside the field of view can explain this observation: zero it all, O(N).
    Eigen::ArrayXd keep = Eigen::ArrayXd::Zero(size());
    for (size_t j = 0; j < fov.size(); ++j) keep[fov[j].cell] = inside[j] * cells_(0, fov[j].cell);
    cells_.row(0) = keep.transpose();
    cells_.row(1) = cells_.row(0) * prior_.array().transpose();
    total_ = cells_.row(1).sum();
    if (!(total_ > 0))
      throw std::domain_error("belief: observation has probability 0 under the model");
    refresh_regions();
    return;
  }
  // Eq. (6) with the outside factor folded into the global scale: cells outside keep their
  // relative weight, cells inside are multiplied by inside/outside.
  double before = 0, after = 0;
  double old_weight[16];
  const bool regions = tracks_regions() && fov.size() <= 16;
  for (size_t j = 0; j < fov.size(); ++j) {
    const int c = fov[j].cell;
    const double ratio = inside[j] / outside;
    if (regions) old_weight[j] = cells_(1, c);
    before += cells_(1, c);
    cells_(0, c) *= ratio;
    cells_(1, c) *= ratio;
    after += cells_(1, c);
  }
  const double updated = total_ - before + after;
  // Subtracting a mass that was nearly all of the total loses digits: then sum afresh.
  total_ = (updated < 1e-6 * total_) ? cells_.row(1).sum() : updated;
  if (!(total_ > 0))
    throw std::domain_error("belief: observation has probability 0 under the model");
  if (regions) {
    update_regions(fov, std::span<const double>(old_weight, fov.size()));
  } else if (tracks_regions()) {
    refresh_regions();
  }
  rescale_if_needed();
}

void CellBelief::track_regions(std::vector<int> region_begin) {
  if (region_begin.empty() || region_begin.front() != 0 ||
      !std::is_sorted(region_begin.begin(), region_begin.end()) || region_begin.back() >= size()) {
    throw std::invalid_argument(
        "belief: regions must start at cell 0 and ascend within the belief");
  }
  region_begin_ = std::move(region_begin);
  if (tracks_region_tops()) {  // the new regions' tops, from the refresh below
    top_count_.assign(region_begin_.size(), 0);
    top_apart_.assign(region_begin_.size(), 0);
  }
  region_of_.resize(static_cast<size_t>(size()));
  for (size_t r = 0; r < region_begin_.size(); ++r) {
    const int end = r + 1 < region_begin_.size() ? region_begin_[r + 1] : size();
    for (int c = region_begin_[r]; c < end; ++c)
      region_of_[static_cast<size_t>(c)] = static_cast<int>(r);
  }
  refresh_regions();
}

void CellBelief::refresh_regions() {
  if (!tracks_regions()) return;
  region_sum_.resize(region_begin_.size());
  region_max_.resize(region_begin_.size());
  region_argmax_.resize(region_begin_.size());
  for (size_t r = 0; r < region_begin_.size(); ++r) refresh_region(static_cast<int>(r));
}

// The region's sum afresh, and its largest weight at the lowest such cell.
void CellBelief::refresh_region(int r) {
  const auto ur = static_cast<size_t>(r);
  if (tracks_region_tops()) return refresh_region_and_top(ur);
  const int end = ur + 1 < region_begin_.size() ? region_begin_[ur + 1] : size();
  double sum = 0, max = -1;
  int argmax = region_begin_[ur];
  for (int c = region_begin_[ur]; c < end; ++c) {
    const double w = cells_(1, c);
    sum += w;
    if (w > max) {
      max = w;
      argmax = c;
    }
  }
  region_sum_[ur] = sum;
  region_max_[ur] = max;
  region_argmax_[ur] = argmax;
}

// Region r's bits, a word at a time.
inline void CellBelief::clear_top(size_t r) {
  const int begin = region_begin_[r], last = region_end(r) - 1;
  if (last < begin) return;
  for (int w = begin / 64; w <= last / 64; ++w) {
    uint64_t keep = 0;
    if (w == begin / 64) keep |= ~(~uint64_t{0} << (begin % 64));
    if (w == last / 64 && last % 64 < 63) keep |= ~uint64_t{0} << (last % 64 + 1);
    top_bits_[static_cast<size_t>(w)] &= keep;
  }
  top_count_[r] = 0;
}

inline void CellBelief::add_top(size_t r, int cell) {
  uint64_t& word = top_bits_[static_cast<size_t>(cell) / 64];
  const uint64_t bit = uint64_t{1} << (cell % 64);
  top_count_[r] += (word & bit) == 0;
  word |= bit;
}

inline void CellBelief::remove_top(size_t r, int cell) {
  uint64_t& word = top_bits_[static_cast<size_t>(cell) / 64];
  const uint64_t bit = uint64_t{1} << (cell % 64);
  top_count_[r] -= (word & bit) != 0;
  word &= ~bit;
}

// The same pass, with the top: the pass waits on its running sum, so the top costs little.
// Every cell off the top weighs at most `below`, the largest weight under the maximum.
void CellBelief::refresh_region_and_top(size_t r) {
  const int begin = region_begin_[r], end = region_end(r);
  double sum = 0, max = -1, below = -1;
  int argmax = begin;
  for (int c = begin; c < end; ++c) {
    const double w = cells_(1, c);
    sum += w;
    if (w > max) {
      below = max;
      max = w;
      argmax = c;
      clear_top(r);
    } else if (w < max) {
      below = std::max(below, w);
    }
    if (w == max) add_top(r, c);
  }
  region_sum_[r] = sum;
  region_max_[r] = max;
  region_argmax_[r] = argmax;
  top_apart_[r] = below < max * (1 - kTopGap);
}

void CellBelief::track_region_tops() {
  if (!tracks_regions()) throw std::logic_error("belief: region tops need regions");
  top_bits_.assign((static_cast<size_t>(size()) + 63) / 64, 0);
  top_count_.assign(region_begin_.size(), 0);
  top_apart_.assign(region_begin_.size(), 0);
  for (size_t r = 0; r < region_begin_.size(); ++r) refresh_region_and_top(r);
}

// One cell's new weight against the region's largest before it: above, it is the top alone,
// and the old top (no cell lay higher) must clear the gap; at it, it joins the top; below, it
// leaves it, and must clear the gap itself. A fallen largest cell refreshes the region later.
inline void CellBelief::update_top(size_t r, int cell, double weight) {
  const double max = region_max_[r];
  if (weight > max) {
    clear_top(r);
    top_apart_[r] = max < weight * (1 - kTopGap);
  } else if (weight < max) {
    remove_top(r, cell);
    if (!(weight < max * (1 - kTopGap))) top_apart_[r] = false;
    return;
  }
  add_top(r, cell);
}

// After an update of the field of view: sums change by the cells' differences (summed afresh
// when that cancels most of a region, as for total_); a maximum moves to a cell that passed it,
// or is searched afresh when its own cell fell -- unless other cells of the top hold it still,
// which, in a room the rollouts have barely looked into, they nearly always do.
void CellBelief::update_regions(std::span<const FovCell> fov, std::span<const double> before) {
  for (size_t j = 0; j < fov.size(); ++j) {
    const int c = fov[j].cell;
    const auto r = static_cast<size_t>(region_of_[static_cast<size_t>(c)]);
    const double w = cells_(1, c);
    const double updated = region_sum_[r] - before[j] + w;
    region_sum_[r] = updated;
    if (tracks_region_tops()) update_top(r, c, w);
    if (w > region_max_[r] || (w == region_max_[r] && c < region_argmax_[r])) {
      region_max_[r] = w;
      region_argmax_[r] = c;
    }
  }
  for (size_t j = 0; j < fov.size(); ++j) {
    const int c = fov[j].cell;
    const auto r = static_cast<size_t>(region_of_[static_cast<size_t>(c)]);
    const bool max_fell = region_argmax_[r] == c && cells_(1, c) < before[j];
    // Cancellation: the running sum kept less than a millionth of what it subtracted.
    const bool cancelled = region_sum_[r] < 1e-6 * before[j];
    if (max_fell && !cancelled && tracks_region_tops() && top_count_[r] > 0) {
      region_argmax_[r] = first_top(r);
    } else if (max_fell || cancelled) {
      refresh_region(static_cast<int>(r));
    }
  }
}

int CellBelief::first_top(size_t r) const {
  const int begin = region_begin_[r];
  for (int w = begin / 64;; ++w) {
    uint64_t word = top_bits_[static_cast<size_t>(w)];
    if (w == begin / 64) word &= ~uint64_t{0} << (begin % 64);
    if (word != 0) return 64 * w + std::countr_zero(word);
  }
}

void CellBelief::observe_scene(std::span<const FovCell> fov, const SceneSensorModel& model,
                               bool present) {
  double inside[16];
  if (fov.size() > 16) throw std::invalid_argument("belief: field of view larger than 16 cells");
  for (size_t j = 0; j < fov.size(); ++j)
    inside[j] = model.likelihood_in_ring(fov[j].ring, present);
  observe(fov, std::span<const double>(inside, fov.size()), model.outside_likelihood(present));
}

void CellBelief::rescale_if_needed() {
  // Long sequences drift the global scale; renormalise (O(N)) only when it nears the limits
  // of double, which takes hundreds of observations.
  if (total_ > 1e-200 && total_ < 1e200) return;
  const double max = cells_.row(0).maxCoeff();
  if (!(max > 0)) return;
  cells_.row(0) /= max;
  cells_.row(1) = cells_.row(0) * prior_.array().transpose();
  total_ = cells_.row(1).sum();
  refresh_regions();
}

void CellBelief::set_prior(const Eigen::VectorXd& prior) {
  if (prior.size() != prior_.size()) {
    throw std::invalid_argument("belief: new prior has " + std::to_string(prior.size()) +
                                " cells, expected " + std::to_string(prior_.size()));
  }
  prior_ = normalised(prior);
  cells_.row(1) = cells_.row(0) * prior_.array().transpose();  // Eq. (7)
  total_ = cells_.row(1).sum();
  if (!(total_ > 0)) {
    // The new prior rules out every cell the observations allow: the KB and the sensors
    // disagree completely. Trust the observations alone rather than divide by zero.
    cells_.row(1) = cells_.row(0);
    total_ = cells_.row(1).sum();
  }
  refresh_regions();
}

void CellBelief::discard_observations() {
  cells_.row(0).setOnes();
  cells_.row(1) = prior_.array().transpose();
  total_ = cells_.row(1).sum();
  refresh_regions();
}

double CellBelief::total_in(std::span<const FovCell> fov) const {
  double mass = 0;
  for (const FovCell& f : fov) mass += cells_(1, f.cell);
  return mass / total_;
}

int CellBelief::mode() const {
  if (tracks_regions()) {
    size_t best = 0;  // regions ascend, so the first largest maximum is the lowest cell
    for (size_t r = 1; r < region_max_.size(); ++r) {
      if (region_max_[r] > region_max_[best]) best = r;
    }
    return region_argmax_[best];
  }
  Eigen::Index best = 0;
  cells_.row(1).maxCoeff(&best);
  return static_cast<int>(best);
}

double CellBelief::entropy() const {
  double h = 0;
  for (Eigen::Index i = 0; i < cells_.cols(); ++i) {
    const double p = cells_(1, i) / total_;
    if (p > 0) h -= p * std::log(p);
  }
  return h;
}

Eigen::VectorXd CellBelief::relative_likelihood() const {
  const Eigen::VectorXd likelihood = cells_.row(0).transpose().matrix();
  const double max = likelihood.maxCoeff();
  return max > 0 ? Eigen::VectorXd(likelihood / max) : likelihood;
}

FovLikelihood fov_likelihood(const CellBelief& belief, std::span<const FovCell> fov,
                             std::span<const double> inside) {
  FovLikelihood out;
  for (size_t j = 0; j < fov.size(); ++j) {
    const double p = belief.probability(fov[j].cell);
    out.likelihood += inside[j] * p;
    out.mass += p;
  }
  return out;
}

FovLikelihood fov_likelihood(const CellBelief& belief, std::span<const FovCell> fov,
                             const SceneSensorModel& model, bool present) {
  if (fov.size() > 16) throw std::invalid_argument("belief: field of view larger than 16 cells");
  double inside[16];
  for (size_t j = 0; j < fov.size(); ++j)
    inside[j] = model.likelihood_in_ring(fov[j].ring, present);
  return fov_likelihood(belief, fov, std::span<const double>(inside, fov.size()));
}

}  // namespace aspomdp
