// ASP + POMDP with a static KB: the answer-set prior (Eq. 2-5, epsilon-mixed) spread over each
// room's cells starts the POMDP hierarchy's belief.
#include "experiments/strategies/builtin.hpp"
#include "experiments/strategies/search_policies.hpp"

namespace aspomdp {

Strategy asp_pomdp_strategy() {
  return {
      "asp_pomdp",
      "the answer-set prior (Eq. 2–5, ε-mixed, spread over each room's cells), static KB", true,
      with_search_policy_options({defaults_option(), metareasoning_option(), exclusions_option()}),
      [](const StrategyInputs& in) {
        StrategyPlan plan;
        plan.defaults_used = in.options.flag("defaults");
        const KbPrior kb = in.answer_set_prior(plan.defaults_used, in.options.flag("exclusions"));
        plan.room_prior = kb.prior.prior_mixed;
        plan.agent =
            search_agent(in, spread_over_cells(in.map, plan.room_prior), search_policy(in), true);
        return plan;
      }};
}

}  // namespace aspomdp
