// The strategies aspomdp ships, one file each under experiments/strategies/.
#pragma once

#include <vector>

#include "experiments/strategy.hpp"

namespace aspomdp {

Strategy asp_only_strategy();
Strategy pomdp_only_strategy();
Strategy asp_pomdp_strategy();
Strategy dynamic_kb_strategy();
Strategy trust_factor_strategy();
Strategy heuristic_strategy();

// In the order docs/experiments.md and `--help` list them.
std::vector<Strategy> builtin_strategies();

}  // namespace aspomdp
