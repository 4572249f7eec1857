// ASP only (Fig. 4): the answer set's room ranking is the whole answer; no search.
#include "experiments/strategies/builtin.hpp"
#include "experiments/strategies/compose.hpp"

namespace aspomdp {

Strategy asp_only_strategy() {
  return {.name = "asp_only",
          .description =
              "the answer set's room ranking alone (Fig. 4): no search; `top1_correct`, "
              "`top2_correct`; its accuracy is the top-1 hit (`terminated_by` is `claimed`: the "
              "ranking is its answer), so an absent target scores 0",
          .searches = false,
          .options = {defaults_option(), exclusions_option()},
          .compose = [](const StrategyInputs& in) {
            StrategyPlan plan;
            plan.defaults_used = in.options.flag("defaults");
            plan.room_prior = in.answer_set_prior(plan.defaults_used, in.options.flag("exclusions"))
                                  .prior.prior_mixed;
            return plan;
          }};
}

}  // namespace aspomdp
