// Dynamic KB (§III-C2): asp_pomdp whose KB is revised during the search with what the robot
// is told and what it recognised; the new prior enters by Eq. (7).
#include "experiments/strategies/builtin.hpp"
#include "experiments/strategies/search_policies.hpp"

namespace aspomdp {

Strategy dynamic_kb_strategy() {
  return {
      "dynamic_kb",
      "`asp_pomdp` whose KB is revised every `revision_period` with the rooms of `revision_count` "
      "randomly chosen objects it did not know, as its recognition reports them (a wrong room with "
      "`sensor.recognition.false_identity`), plus commitments: the objects it recognised in the "
      "centre "
      "cell of an analysed scene (a noisy recognition, `sensor.recognition`), placed in that "
      "scene's room; "
      "the new prior enters by Eq. 7, reusing the observation likelihood (`\"observation_reuse\": "
      "false` "
      "discards it)",
      true,
      with_search_policy_options(
          {defaults_option(), metareasoning_option(), exclusions_option(),
           boolean_option("observation_reuse", true,
                          "keep b^O on a revision (reuse) or reset it (discard)")}),
      [static_kb = asp_pomdp_strategy()](const StrategyInputs& in) {
        // The static KB's robot, and a reviser on top.
        StrategyPlan plan = static_kb.compose(in);
        KbRevisionSettings revision;
        revision.period = in.settings.revision_period;
        revision.count = in.settings.revision_count;
        revision.defaults = plan.defaults_used;
        revision.exclusions = in.options.flag("exclusions");
        revision.discard_observations = !in.options.flag("observation_reuse");
        revision.epsilon = in.prior_epsilon;
        plan.agent->revise_with(std::make_unique<KbReviser>(
            in.kb, in.map, in.informant, in.task, in.known.facts(), revision, in.seed, in.trial));
        return plan;
      }};
}

}  // namespace aspomdp
