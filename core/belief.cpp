#include "core/belief.hpp"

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
  return prior / sum;
}

}  // namespace

CellBelief::CellBelief(const Eigen::VectorXd& prior) : prior_(normalised(prior)) {
  cells_.resize(2, prior_.size());
  discard_observations();
}

void CellBelief::observe(std::span<const FovCell> fov, std::span<const double> inside,
                         double outside) {
  if (fov.size() != inside.size()) throw std::invalid_argument("belief: fov/likelihood size mismatch");
  if (!(outside > 1e-300)) {
    // Nothing outside the field of view can explain this observation: zero it all, O(N).
    Eigen::ArrayXd keep = Eigen::ArrayXd::Zero(size());
    for (size_t j = 0; j < fov.size(); ++j) keep[fov[j].cell] = inside[j] * cells_(0, fov[j].cell);
    cells_.row(0) = keep.transpose();
    cells_.row(1) = cells_.row(0) * prior_.array().transpose();
    total_ = cells_.row(1).sum();
    if (!(total_ > 0)) throw std::domain_error("belief: observation has probability 0 under the model");
    return;
  }
  // Eq. (6) with the outside factor folded into the global scale: cells outside keep their
  // relative weight, cells inside are multiplied by inside/outside.
  double before = 0, after = 0;
  for (size_t j = 0; j < fov.size(); ++j) {
    const int c = fov[j].cell;
    const double ratio = inside[j] / outside;
    before += cells_(1, c);
    cells_(0, c) *= ratio;
    cells_(1, c) *= ratio;
    after += cells_(1, c);
  }
  const double updated = total_ - before + after;
  // Subtracting a mass that was nearly all of the total loses digits: then sum afresh.
  total_ = (updated < 1e-6 * total_) ? cells_.row(1).sum() : updated;
  if (!(total_ > 0)) throw std::domain_error("belief: observation has probability 0 under the model");
  rescale_if_needed();
}

void CellBelief::observe_scene(std::span<const FovCell> fov, const SceneSensorModel& model,
                               bool present) {
  double inside[16];
  if (fov.size() > 16) throw std::invalid_argument("belief: field of view larger than 16 cells");
  for (size_t j = 0; j < fov.size(); ++j) inside[j] = model.likelihood(fov[j].visibility, present);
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
}

void CellBelief::discard_observations() {
  cells_.row(0).setOnes();
  cells_.row(1) = prior_.array().transpose();
  total_ = cells_.row(1).sum();
}

double CellBelief::total_in(std::span<const FovCell> fov) const {
  double mass = 0;
  for (const FovCell& f : fov) mass += cells_(1, f.cell);
  return mass / total_;
}

int CellBelief::mode() const {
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
                             const SceneSensorModel& model, bool present) {
  FovLikelihood out;
  for (const FovCell& f : fov) {
    const double p = belief.probability(f.cell);
    out.likelihood += model.likelihood(f.visibility, present) * p;
    out.mass += p;
  }
  return out;
}

}  // namespace aspomdp
