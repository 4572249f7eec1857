#include "experiments/strategies/builtin.hpp"

namespace aspomdp {

std::vector<Strategy> builtin_strategies() {
  return {
      asp_only_strategy(),   pomdp_only_strategy(),   asp_pomdp_strategy(),
      dynamic_kb_strategy(), trust_factor_strategy(), heuristic_strategy(),
  };
}

}  // namespace aspomdp
