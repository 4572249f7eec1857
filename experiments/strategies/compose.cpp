#include "experiments/strategies/compose.hpp"

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>

#include "core/kernel_policy.hpp"
#include "core/lookahead_policy.hpp"
#include "core/metareasoning.hpp"
#include "core/text.hpp"
#include "experiments/experiment.hpp"

namespace aspomdp {

OptionSpec boolean_option(const std::string& name, bool fallback, const std::string& doc) {
  return {name, doc, fallback, [](const nlohmann::json& v) { return v.is_boolean() ? "" : "must be true or false"; }};
}

OptionSpec number_option(const std::string& name, double fallback, double low, double high, const std::string& doc) {
  return {name, doc, fallback, [low, high](const nlohmann::json& v) -> std::string {
            if (!v.is_number()) return "must be a number";
            const double x = v.get<double>();
            if (x >= low && x <= high) return "";
            return format_number(x) + " is outside [" + format_number(low) + ", " + format_number(high) + "]";
          }};
}

OptionSpec choice_option(const std::string& name, const std::string& fallback, const std::vector<std::string>& choices,
                         const std::string& kind, const std::string& doc) {
  return {name, doc, fallback, [choices, kind](const nlohmann::json& v) -> std::string {
            if (!v.is_string()) return "must be one of " + join(choices);
            const std::string x = v.get<std::string>();
            if (std::find(choices.begin(), choices.end(), x) != choices.end()) return "";
            return "unknown " + kind + " \"" + x + "\"" + did_you_mean(x, choices) + "; known: " + join(choices);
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
                        "rooms where the answer set says the target cannot be get no support (off: the paper's Eq. 2–5)");
}

OptionSpec integer_option(const std::string& name, int fallback, int low, int high, const std::string& doc) {
  return {name, doc, fallback, [low, high](const nlohmann::json& v) -> std::string {
            if (!v.is_number() || v.get<double>() != std::floor(v.get<double>())) return "must be a whole number";
            const double x = v.get<double>();
            if (x >= low && x <= high) return "";
            return format_number(x) + " is outside [" + std::to_string(low) + ", " + std::to_string(high) + "]";
          }};
}

namespace {

const PolicyKernel& policy_kernel(const std::string& path);

struct SearchPolicyChoice {
  std::string name;
  std::function<std::unique_ptr<SearchPolicy>(const StrategyOptions&)> make;
};

const std::vector<SearchPolicyChoice>& search_policy_choices() {
  static const std::vector<SearchPolicyChoice> choices = {
      {"one_step", [](const StrategyOptions&) { return std::make_unique<InformationGainPolicy>(); }},
      {"lookahead",
       [](const StrategyOptions& o) {
         return std::make_unique<LookaheadPolicy>(static_cast<int>(o.number("horizon")), static_cast<int>(o.number("width")));
       }},
      {"kernel", [](const StrategyOptions& o) { return std::make_unique<KernelPolicy>(policy_kernel(o.text("kernel_file"))); }},
  };
  return choices;
}

// The kernel in `path` ("" the built-in one), read once per process: trials share it.
const PolicyKernel& policy_kernel(const std::string& path) {
  if (path.empty()) return default_policy_kernel();
  static std::mutex mutex;
  static std::map<std::string, std::unique_ptr<PolicyKernel>> loaded;
  const std::lock_guard<std::mutex> lock(mutex);
  auto& kernel = loaded[path];
  if (!kernel) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path + ": cannot read the policy kernel");
    const nlohmann::json json = nlohmann::json::parse(in, nullptr, false);
    if (json.is_discarded()) throw InputError(path + ": not valid JSON");
    try {
      kernel = std::make_unique<PolicyKernel>(PolicyKernel::from_json(json, path));
    } catch (const std::invalid_argument& e) {
      throw InputError(e.what());
    }
  }
  return *kernel;
}

}  // namespace

std::vector<OptionSpec> with_search_policy_options(std::vector<OptionSpec> options) {
  std::vector<std::string> names;
  for (const auto& c : search_policy_choices()) names.push_back(c.name);
  options.push_back(choice_option("policy", names.front(), names, "policy",
                                  "how the VS-POMDP picks the next scene (§III-B): the largest one-step information "
                                  "per unit of time, the horizon planner, or the convolutional kernel learned from it"));
  options.push_back(integer_option("horizon", 2, 1, LookaheadPolicy::kMaxHorizon, "lookahead: scenes planned ahead"));
  options.push_back(integer_option("width", 8, 1, 1000000,
                                   "lookahead: the viewpoints each node chooses among (the root's best one-step ones)"));
  options.push_back({"kernel_file",
                     "kernel: a file from `aspomdp learn-kernel`, from the current directory (\"\": the built-in "
                     "configs/policy_kernel.json)",
                     "", [](const nlohmann::json& v) -> std::string {
                       if (!v.is_string()) return "must be a file name";
                       try {
                         policy_kernel(v.get<std::string>());
                       } catch (const InputError& e) {
                         return e.what();
                       }
                       return "";
                     }});
  OptionSpec looks = choice_option(
      "looks", "independent", {"independent", "correlated"}, "looks",
      "how the robot weighs successive looks: independent draws (the paper's model), or a camera that sees a "
      "fixed disc, with a belief over where in its cell the target stands (core/looks.hpp)");
  looks.check_together = [](const nlohmann::json& value, const nlohmann::json& all) -> std::string {
    if (value == "correlated" && all.value("policy", "one_step") != "one_step") {
      return "\"correlated\" works with policy one_step only (the horizon planner and the kernel weigh looks as "
             "independent)";
    }
    return "";
  };
  options.push_back(std::move(looks));
  return options;
}

std::unique_ptr<SearchPolicy> search_policy(const StrategyInputs& in) {
  const std::string name = in.options.text("policy");
  for (const auto& c : search_policy_choices()) {
    if (c.name == name) return c.make(in.options);
  }
  throw InputError("unknown policy \"" + name + "\"");  // the option's check rules this out
}

std::vector<double> uniform_rooms(int rooms) { return std::vector<double>(static_cast<size_t>(rooms), 1.0 / rooms); }

std::unique_ptr<Agent> search_agent(const StrategyInputs& in, const Eigen::VectorXd& cell_prior,
                                    std::unique_ptr<SearchPolicy> policy, bool uses_kb) {
  std::unique_ptr<LookModel> looks;
  if (in.options.has("looks") && in.options.text("looks") == "correlated") {
    looks = std::make_unique<CorrelatedLooks>(in.map, in.model);
  }
  auto agent = std::make_unique<Agent>(in.map, in.move_time, CellBelief(cell_prior), std::move(policy), in.model,
                                       std::move(looks));
  const ExistenceApproach& approach = find_existence_approach(in.options.text("metareasoning"));
  if (!approach.can_give_up) return agent;
  const TrialSettings& t = in.settings;
  MetareasoningSettings m;
  m.approach = approach.name;
  const bool evidence = uses_kb && in.kb.places_observed_instance(in.known, in.task);
  m.prior = {in.history.alpha + (evidence ? t.kb_evidence : 0.0), in.history.beta};  // Eq. (8)
  m.value_ub = t.value_ub;
  m.initial_samples = t.samples;
  m.max_samples = t.max_samples;
  m.tau_minus = t.tau_minus;
  auto reasoner = make_existence_reasoner(m, Rng(in.seed, in.trial, Stream::strategy));
  std::unique_ptr<ExistenceReasoner> reference;
  if (!approach.exact) {
    MetareasoningSettings exact = m;
    for (const ExistenceApproach& a : existence_approach_table()) {
      if (a.exact) exact.approach = a.name;
    }
    reference = make_existence_reasoner(exact, Rng(in.seed, in.trial, Stream::strategy));
  }
  agent->monitor_existence(std::make_unique<ExistenceMonitor>(std::move(reasoner), std::move(reference), t.tau_minus));
  return agent;
}

}  // namespace aspomdp
