// The greedy heuristic (Table I): head for the most probable cell.
#include "core/search/greedy_policy.hpp"
#include "experiments/strategies/builtin.hpp"
#include "experiments/strategies/compose.hpp"

namespace aspomdp {

Strategy heuristic_strategy() {
  return {
      "heuristic",
      "the greedy policy: head for the most probable cell; `\"prior\": \"answer_set\"` (default) "
      "starts from "
      "the answer-set prior, `\"uniform\"` from a uniform belief with no KB (Table I's baseline, "
      "`configs/table1.json`)",
      true,
      {defaults_option(), metareasoning_option(), exclusions_option(),
       choice_option("prior", "answer_set", {"answer_set", "uniform"}, "prior",
                     "start from the answer-set prior or, without the KB, from a uniform belief")},
      [](const StrategyInputs& in) {
        StrategyPlan plan;
        const bool uses_kb = in.options.text("prior") == "answer_set";
        if (!uses_kb) {
          plan.room_prior = uniform_rooms(in.map.rooms());
          plan.agent = search_agent(in, Eigen::VectorXd::Constant(in.map.cells(), 1.0),
                                    std::make_unique<GreedyPolicy>(), false);
          return plan;
        }
        plan.defaults_used = in.options.flag("defaults");
        const KbPrior kb = in.answer_set_prior(plan.defaults_used, in.options.flag("exclusions"));
        plan.room_prior = kb.prior.prior_mixed;
        plan.agent = search_agent(in, spread_over_cells(in.map, plan.room_prior),
                                  std::make_unique<GreedyPolicy>(), true);
        return plan;
      }};
}

}  // namespace aspomdp
