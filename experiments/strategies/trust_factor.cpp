// Trust factor, ref. [2]: no defaults; a heuristic room belief from the static KB merged with
// the POMDP belief by a weighted power mean whenever a decision is made; the "merge" option
// says whether that merge is then kept as the POMDP belief.
#include "experiments/strategies/trust_factor.hpp"

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "core/base/input_error.hpp"
#include "experiments/strategies/builtin.hpp"
#include "experiments/strategies/search_policies.hpp"

namespace aspomdp {

namespace {

// (w a^r + (1 - w) b^r)^(1/r), renormalised: ref. [2]'s r-norm; r = 0 is the weighted
// geometric mean, its limit.
class PowerMeanMerge final : public BeliefMerge {
 public:
  PowerMeanMerge(Eigen::VectorXd asp_cells, double w, double r)
      : asp_cells_(std::move(asp_cells)), w_(w), r_(r) {}

  Eigen::VectorXd merge(const CellBelief& belief) const override {
    const Eigen::VectorXd b = belief.posterior();
    Eigen::ArrayXd merged;
    if (std::abs(r_) < 1e-12) {
      merged = (w_ * asp_cells_.array().max(1e-300).log() + (1 - w_) * b.array().max(1e-300).log())
                   .exp();
    } else {
      merged = (w_ * asp_cells_.array().max(0.0).pow(r_) + (1 - w_) * b.array().max(0.0).pow(r_))
                   .pow(1.0 / r_);
    }
    const double sum = merged.sum();
    return sum > 0 ? Eigen::VectorXd(merged / sum) : b;
  }

 private:
  Eigen::VectorXd asp_cells_;
  double w_, r_;
};

struct MergeChoice {
  std::string name;
  std::function<std::unique_ptr<MergeFeedback>()> make;
};

// The two readings of ref. [2]'s "weighted averaging" of the two beliefs (docs/values.md,
// "Values a claim hangs on"); the first is the default, so that Fig. 6 keeps the reading it was
// run with.
const std::vector<MergeChoice>& merge_choices() {
  static const std::vector<MergeChoice> choices = {
      {"fresh", [] { return std::make_unique<FreshMerge>(); }},
      {"recursive", [] { return std::make_unique<RecursiveMerge>(); }},
  };
  return choices;
}

OptionSpec merge_option() {
  std::vector<std::string> names;
  for (const MergeChoice& c : merge_choices()) names.push_back(c.name);
  return choice_option("merge", names.front(), names, "merge",
                       "fresh: each decision merges the ASP belief into the observations' belief "
                       "afresh; recursive: the merge replaces the POMDP belief, so the ASP belief "
                       "compounds over the steps");
}

std::unique_ptr<MergeFeedback> merge_feedback(const std::string& name) {
  for (const MergeChoice& c : merge_choices()) {
    if (c.name == name) return c.make();
  }
  throw InputError("unknown merge \"" + name + "\"");  // the option's check rules this out
}

}  // namespace

std::unique_ptr<BeliefMerge> power_mean_merge(Eigen::VectorXd asp_cells, double w, double r) {
  return std::make_unique<PowerMeanMerge>(std::move(asp_cells), w, r);
}

Strategy trust_factor_strategy() {
  OptionSpec no_defaults =
      boolean_option("defaults", false, "ref. [2] reasons without defaults: must be false");
  no_defaults.check = [](const nlohmann::json& v) -> std::string {
    if (!v.is_boolean()) return "must be true or false";
    return v.get<bool>() ? "trust_factor reasons without defaults, as ref. [2] did: must be false"
                         : "";
  };
  return {"trust_factor",
          "ref. [2]: no defaults; a heuristic room belief (1 + known instances of the target's "
          "class per room) "
          "merged with the POMDP belief by the weighted power mean (w·b₁ʳ + (1−w)·b₂ʳ)^(1/r), "
          "renormalised (`w`, "
          "`r`; r = 0 is the geometric mean, the default); `\"merge\": \"fresh\"` (default) "
          "merges afresh at each decision, `\"recursive\"` makes the merge the POMDP belief, so "
          "that the ASP belief compounds over the steps",
          true,
          with_search_policy_options(
              {no_defaults, metareasoning_option(),
               number_option("w", 0.5, 0, 1, "the weight of the ASP belief"),
               number_option("r", 0.0, -100, 100, "the power of the mean (0: geometric)"),
               merge_option()}),
          [](const StrategyInputs& in) {
            StrategyPlan plan;
            const KbPrior kb = in.answer_set_prior(false);
            // The heuristic ASP belief of ref. [2]: rooms ranked by the known instances of the
            // target's class, plus one so that no room is ruled out.
            double total = 0;
            plan.room_prior.assign(static_cast<size_t>(in.map.rooms()), 0.0);
            for (size_t r = 0; r < plan.room_prior.size(); ++r) {
              total += plan.room_prior[r] = 1.0 + kb.counts_of_target_class[r];
            }
            for (double& p : plan.room_prior) p /= total;
            // The POMDP belief starts uniform; the ASP belief enters only through the merge.
            plan.agent = search_agent(in, Eigen::VectorXd::Constant(in.map.cells(), 1.0),
                                      search_policy(in), true);
            plan.agent->merge_with(power_mean_merge(spread_over_cells(in.map, plan.room_prior),
                                                    in.options.number("w"), in.options.number("r")),
                                   merge_feedback(in.options.text("merge")));
            return plan;
          }};
}

}  // namespace aspomdp
