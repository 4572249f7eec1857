#include "experiments/strategies/compose.hpp"

#include <cmath>

#include "core/base/text.hpp"
#include "core/scene/metareasoning.hpp"
#include "experiments/experiment.hpp"

namespace aspomdp {

OptionSpec boolean_option(const std::string& name, bool fallback, const std::string& doc) {
  return {name, doc, fallback,
          [](const nlohmann::json& v) { return v.is_boolean() ? "" : "must be true or false"; }};
}

OptionSpec number_option(const std::string& name, double fallback, double low, double high,
                         const std::string& doc) {
  return {name, doc, fallback, [low, high](const nlohmann::json& v) -> std::string {
            if (!v.is_number()) return "must be a number";
            const double x = v.get<double>();
            if (x >= low && x <= high) return "";
            return format_number(x) + " is outside [" + format_number(low) + ", " +
                   format_number(high) + "]";
          }};
}

OptionSpec choice_option(const std::string& name, const std::string& fallback,
                         const std::vector<std::string>& choices, const std::string& kind,
                         const std::string& doc) {
  return {name, doc, fallback, [choices, kind](const nlohmann::json& v) -> std::string {
            if (!v.is_string()) return "must be one of " + join(choices);
            const std::string x = v.get<std::string>();
            if (std::find(choices.begin(), choices.end(), x) != choices.end()) return "";
            return "unknown " + kind + " \"" + x + "\"" + did_you_mean(x, choices) +
                   "; known: " + join(choices);
          }};
}

OptionSpec defaults_option() {
  return boolean_option("defaults", true, "reason with the KB's default rules");
}

OptionSpec metareasoning_option() {
  return choice_option("metareasoning", "baseline", existence_approaches(), "metareasoning",
                       "how the robot decides the target is absent (§III-D)");
}

OptionSpec exclusions_option() {
  return boolean_option("exclusions", false,
                        "rooms where the answer set says the target cannot be get no support (off: "
                        "the paper's Eq. 2–5)");
}

OptionSpec integer_option(const std::string& name, int fallback, int low, int high,
                          const std::string& doc) {
  return {name, doc, fallback, [low, high](const nlohmann::json& v) -> std::string {
            if (!v.is_number() || v.get<double>() != std::floor(v.get<double>()))
              return "must be a whole number";
            const double x = v.get<double>();
            if (x >= low && x <= high) return "";
            return format_number(x) + " is outside [" + std::to_string(low) + ", " +
                   std::to_string(high) + "]";
          }};
}

std::vector<double> uniform_rooms(int rooms) {
  return std::vector<double>(static_cast<size_t>(rooms), 1.0 / rooms);
}

std::unique_ptr<Agent> search_agent(const StrategyInputs& in, const Eigen::VectorXd& cell_prior,
                                    std::unique_ptr<SearchPolicy> policy, bool uses_kb) {
  std::unique_ptr<LookModel> looks;
  if (in.options.has("looks") && in.options.text("looks") == "correlated") {
    looks = std::make_unique<CorrelatedLooks>(in.cameras.look_states(in.model), in.model);
  }
  auto agent = std::make_unique<Agent>(in.map, in.move_time, CellBelief(cell_prior),
                                       std::move(policy), in.model, std::move(looks));
  const ExistenceApproach& approach = find_existence_approach(in.options.text("metareasoning"));
  if (!approach.can_give_up) return agent;
  const TrialSettings& t = in.settings;
  MetareasoningSettings m;
  m.approach = approach.name;
  const bool evidence = uses_kb && in.kb.places_observed_instance(in.known.facts(), in.task);
  m.prior = {in.history.alpha + (evidence ? t.kb_evidence : 0.0), in.history.beta};  // Eq. (8)
  m.value_ub = t.value_ub;
  m.initial_samples = t.samples;
  m.max_samples = t.max_samples;
  m.tau_minus = t.tau_minus;
  auto reasoner =
      make_existence_reasoner(m, Rng(in.seed, in.trial, Stream::strategy), in.reasoners);
  std::unique_ptr<ExistenceReasoner> reference;
  if (!approach.exact) {
    MetareasoningSettings exact = m;
    for (const ExistenceApproach& a : existence_approach_table()) {
      if (a.exact) exact.approach = a.name;
    }
    reference =
        make_existence_reasoner(exact, Rng(in.seed, in.trial, Stream::strategy), in.reasoners);
  }
  agent->monitor_existence(
      std::make_unique<ExistenceMonitor>(std::move(reasoner), std::move(reference), t.tau_minus));
  return agent;
}

}  // namespace aspomdp
