#include "core/search/search_policy.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <optional>

namespace aspomdp {

SceneInformation::SceneInformation(const SceneSensorModel& model)
    : visibility_{model.visibility.of_ring(0), model.visibility.of_ring(1),
                  model.visibility.of_ring(2)},
      true_positive_(model.true_positive),
      false_positive_(model.false_positive),
      empty_entropy_(binary_entropy(model.false_positive)) {
  for (int k = 0; k < 3; ++k) {
    present_[k] = model.p_present(visibility_[k]);
    entropy_[k] = binary_entropy(present_[k]);
  }
  // f(q) = h(fp + (tp - fp) q) - q h(tp) - (1 - q) h(fp), the binary channel of the bound.
  const double tp = model.true_positive, fp = model.false_positive;
  if (tp == fp) return;  // the scene says nothing: f = 0, and so is every bound
  auto f = [&](double q) {
    return binary_entropy(fp + (tp - fp) * q) - q * entropy_[0] - (1 - q) * empty_entropy_;
  };
  auto slope = [&](double q) {
    const double p = fp + (tp - fp) * q;
    return (tp - fp) * std::log((1 - p) / p) - entropy_[0] + empty_entropy_;
  };
  // f'(q) vanishes at P* = fp + (tp - fp) q*.
  const double p_star = 1 / (1 + std::exp((entropy_[0] - empty_entropy_) / (tp - fp)));
  peak_point_ = std::clamp((p_star - fp) / (tp - fp), 0.0, 1.0);
  peak_ = f(peak_point_);
  // With fp of 0 or 1, f rises like q log(1/q): no finite slope at 0 (the largest double keeps 0 *
  // it = 0).
  origin_slope_ = (fp > 0 && fp < 1) ? slope(0) : std::numeric_limits<double>::max();
  for (int j = 0; j < kTangents; ++j) {
    const double q = std::ldexp(1.0, -j);
    tangents_[j] = {q, f(q), slope(q)};
  }
}

const SceneInformation& SceneInformation::cached(const SceneSensorModel& model) {
  // A policy lives for one trial, a learned scene model for a whole run (one per target
  // class), and building the tangents takes ~150 logarithms: a few are kept per thread.
  thread_local std::array<std::optional<SceneInformation>, 16> recent;
  thread_local size_t next = 0;
  for (const auto& info : recent) {
    if (info && info->same_inputs(model)) return *info;
  }
  auto& slot = recent[next++ % recent.size()];
  slot.emplace(model);
  return *slot;
}

double SceneInformation::tangent(int j, double q) const {
  const Tangent& t = tangents_[std::clamp(j, 0, kTangents - 1)];
  return std::isfinite(t.slope) ? t.value + t.slope * (q - t.point)
                                : std::numeric_limits<double>::infinity();
}

EntropyTangents::EntropyTangents() {
  for (int o = 0; o < kOctaves; ++o) {
    for (int j = 0; j < kParts; ++j) {
      const double c = std::ldexp(1.0 + (j + 0.5) / kParts, -1 - o);
      const double slope = std::log((1 - c) / c);  // h'(c)
      tangents_[o * kParts + j] = {binary_entropy(c) - slope * c, slope};
    }
  }
}

const EntropyTangents& EntropyTangents::table() {
  static const EntropyTangents tangents;
  return tangents;
}

// f is concave, so every tangent lies above it: the bound is the lower of the tangents at the
// ends of the octave [2^e, 2^(e+1)) holding q and the quick bound (the tangent at 0, capped
// by max f). It is taken at min(q, q*), q* where f peaks, because callers pass an upper bound
// on q and f falls beyond its peak: so the bound never decreases with q.
double SceneInformation::bound(double effective_mass) const {
  const double q = std::min(effective_mass, peak_point_);
  if (!(q > 0)) return kRounding;
  double lowest = quick_bound(effective_mass) - kRounding;
  if (q < std::ldexp(1.0, -(kTangents - 1))) {
    lowest = std::min(lowest, tangent(kTangents - 1, q));
  } else {
    // q in [2^e, 2^(e+1)), e from the exponent bits (q is normal here).
    const int e = static_cast<int>((std::bit_cast<uint64_t>(q) >> 52) & 0x7ff) - 1023;
    lowest = std::min({lowest, tangent(-e, q), tangent(-e - 1, q)});
  }
  return lowest + kRounding;
}

}  // namespace aspomdp
