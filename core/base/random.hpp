// Randomness from identity: every engine is derived from (master seed, trial, named stream,
// keys...), so a draw never depends on which thread ran what, or in which order (OpenMC's
// approach). Distributions are our own: std::normal_distribution and friends differ between
// standard libraries, and results must be byte-identical everywhere.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <numbers>

namespace aspomdp {

// Named streams: each consumer of randomness has its own, so adding draws to one never shifts
// another's (common random numbers across strategies).
enum class Stream : uint64_t {
  world = 1,             // object placements
  target = 2,            // which object is the target, and whether it exists
  start = 3,             // robot start cell
  knowledge = 4,         // which objects' rooms the robot is told
  sensor = 5,            // scene processing noise, keyed by (scene cell, visit)
  strategy = 6,          // a strategy's own draws (e.g. metareasoning samples)
  calibration = 7,       // the robot's calibration runs
  revision = 8,          // dynamic-KB revisions
  recognition = 9,       // which objects a scene recognises, keyed by (scene cell, visit)
  existence = 10,        // the target class's existence rate, the robot's history, its presence
  kernel_training = 11,  // the beliefs the policy kernel is learned from
};

inline uint64_t splitmix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// xoshiro256** (Blackman & Vigna): small state, cheap to seed, so one engine per scene visit
// costs nothing.
class Rng {
 public:
  Rng(uint64_t seed, uint64_t trial, Stream stream, std::initializer_list<uint64_t> keys = {}) {
    uint64_t h = splitmix64(seed ^ 0x6a09e667f3bcc909ULL);
    h = splitmix64(h ^ trial);
    h = splitmix64(h ^ static_cast<uint64_t>(stream));
    for (uint64_t k : keys) h = splitmix64(h ^ k);
    for (uint64_t& s : state_) s = h = splitmix64(h);
  }

  uint64_t next() {
    const uint64_t result = rotl(state_[1] * 5, 7) * 9;
    const uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = rotl(state_[3], 45);
    return result;
  }

  // Uniform in [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  bool bernoulli(double p) { return uniform() < p; }
  // Uniform integer in [0, n), n > 0 (Lemire's multiply-shift; the bias for n << 2^64 is
  // below 2^-40 and the same on every platform).
  uint64_t below(uint64_t n) {
    return static_cast<uint64_t>((static_cast<unsigned __int128>(next()) * n) >> 64);
  }
  // Two engines are equal when they will draw the same numbers from here on.
  bool operator==(const Rng& other) const = default;
  // The engine's state, to tell streams apart (equal states draw equal numbers).
  std::array<uint64_t, 4> state() const { return {state_[0], state_[1], state_[2], state_[3]}; }
  // Standard normal by Box-Muller (one of the pair; simple beats fast here).
  double normal() {
    double u1 = uniform();
    while (u1 <= 0.0) u1 = uniform();
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }

 private:
  static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t state_[4];
};

}  // namespace aspomdp
