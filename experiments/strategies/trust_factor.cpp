// Trust factor, ref. [2]: no defaults; a heuristic room belief from the static KB merged with
// the POMDP belief by a weighted power mean whenever a decision is made.
#include <cmath>

#include "experiments/strategies/builtin.hpp"
#include "experiments/strategies/compose.hpp"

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

}  // namespace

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
          "`r`; r = 0 is the geometric mean, the default)",
          true,
          with_search_policy_options(
              {no_defaults, metareasoning_option(),
               number_option("w", 0.5, 0, 1, "the weight of the ASP belief"),
               number_option("r", 0.0, -100, 100, "the power of the mean (0: geometric)")}),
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
            plan.agent->merge_with(
                std::make_unique<PowerMeanMerge>(spread_over_cells(in.map, plan.room_prior),
                                                 in.options.number("w"), in.options.number("r")));
            return plan;
          }};
}

}  // namespace aspomdp
