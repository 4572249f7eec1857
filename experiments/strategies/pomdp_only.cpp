// POMDP only: the hierarchy of POMDPs without the KB, from a uniform belief over cells.
#include "experiments/strategies/builtin.hpp"
#include "experiments/strategies/search_policies.hpp"

namespace aspomdp {

Strategy pomdp_only_strategy() {
  return {"pomdp_only", "the hierarchy of POMDPs with a uniform prior over cells", true,
          with_search_policy_options({metareasoning_option()}), [](const StrategyInputs& in) {
            StrategyPlan plan;
            plan.room_prior = uniform_rooms(in.map.rooms());
            plan.agent = search_agent(in, Eigen::VectorXd::Constant(in.map.cells(), 1.0),
                                      search_policy(in), false);
            return plan;
          }};
}

}  // namespace aspomdp
