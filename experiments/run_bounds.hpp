// What a run or a trial will need of memory, estimated before anything large is allocated, and
// refused with the estimate when it exceeds what the machine has (MemAvailable) or what
// --memory-limit allows. The estimates are upper-bound formulas over what grows with the
// inputs -- sweep points, map cells, POUCT's tree, the horizon planner's tree -- with their
// constants measured (experiments/run_bounds.cpp says how; a search policy's tree is its row's,
// experiments/strategies/search_policies.cpp).
#pragma once

#include <string>

#include "experiments/config.hpp"

namespace aspomdp {

// --memory-limit GB: the limit for this process (0: the machine's available memory).
void set_memory_limit_gb(double gigabytes);
// The limit in bytes, and where it comes from ("--memory-limit", "MemAvailable").
double memory_limit_bytes();
std::string memory_limit_source();

// One strategy's search policy at its largest decision on a map of `cells` cells, in bytes.
double policy_bytes(const StrategyOptions& options, double cells);

struct MemoryEstimate {
  double bytes = 0;
  std::string detail;  // "10^6 sweep points x 0.56 MiB + ..."
};

// A run: every point's domain and per-thread knowledge bases, and each thread's largest policy.
MemoryEstimate run_memory(const ExperimentConfig& config, double cells, int threads);
// One trial of one strategy.
MemoryEstimate trial_memory(const StrategyOptions& options, double cells);

// InputError "<source>: <what> needs about X (detail), more than the Y ...; <advice>".
void refuse_beyond_memory_limit(const MemoryEstimate& estimate, const std::string& source,
                                const std::string& what, const std::string& advice);

// `aspomdp run`'s checks before any output: the domain loaded (its KB grounded, under the KB's
// grounding budget, as every thread will ground it) and the run's memory estimated.
void check_run_bounds(const ExperimentConfig& config, int threads);

}  // namespace aspomdp
