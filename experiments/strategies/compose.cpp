#include "experiments/strategies/compose.hpp"

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>

#include "core/base/stop.hpp"
#include "core/base/text.hpp"
#include "core/kb/kb_spec.hpp"
#include "core/scene/metareasoning.hpp"
#include "core/search/kernel_policy.hpp"
#include "core/search/lookahead_policy.hpp"
#include "core/search/one_step_policy.hpp"
#include "core/search/pouct_policy.hpp"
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

namespace {

const PolicyKernel& policy_kernel(const std::string& path);

struct SearchPolicyChoice {
  std::string name;
  std::function<std::unique_ptr<SearchPolicy>(const StrategyInputs&)> make;
};

std::unique_ptr<SearchPolicy> pouct_policy(const StrategyInputs& in) {
  PouctSettings s;
  s.simulations = static_cast<int>(in.options.number("simulations"));
  s.depth = static_cast<int>(in.options.number("depth"));
  s.exploration = in.options.number("exploration");
  s.discount = in.options.number("discount");
  s.rollout = in.options.text("rollout") == "random" ? PouctSettings::Rollout::random
                                                     : PouctSettings::Rollout::greedy;
  s.width = static_cast<int>(in.options.number("pouct_width"));
  s.reward = in.options.text("reward") == "claims" ? PouctSettings::Reward::claims
                                                   : PouctSettings::Reward::time;
  s.claim_reward = in.options.number("claim_reward");
  s.time_cost = in.options.number("time_cost");
  s.exploration_units = in.options.text("exploration_units") == "spread"
                            ? PouctSettings::ExplorationUnits::spread
                            : PouctSettings::ExplorationUnits::returns;
  s.stop = &stop_signal;  // a long decision stops within a second of SIGINT or SIGTERM
  // The strategy stream with a key of its own: the existence reasoner draws from the plain one.
  return std::make_unique<PouctPolicy>(s, Rng(in.seed, in.trial, Stream::strategy, {0x70C7}));
}

const std::vector<SearchPolicyChoice>& search_policy_choices() {
  static const std::vector<SearchPolicyChoice> choices = {
      {"one_step", [](const StrategyInputs&) { return std::make_unique<InformationGainPolicy>(); }},
      {"lookahead",
       [](const StrategyInputs& in) {
         return std::make_unique<LookaheadPolicy>(static_cast<int>(in.options.number("horizon")),
                                                  static_cast<int>(in.options.number("width")),
                                                  &stop_signal);
       }},
      {"kernel",
       [](const StrategyInputs& in) {
         return std::make_unique<KernelPolicy>(policy_kernel(in.options.text("kernel_file")));
       }},
      {"pouct", pouct_policy},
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
    // Read as every configuration file is: a regular file, size and nesting limited, no key
    // given twice.
    const nlohmann::json json = load_json_file(path);
    try {
      kernel = std::make_unique<PolicyKernel>(PolicyKernel::from_json(json, path));
    } catch (const std::invalid_argument& e) {
      throw InputError(e.what());
    }
  }
  return *kernel;
}

// POUCT's defaults are COS-POMDP's (Zheng et al., ICRA 2022); GenMOS (ICRA 2023) used depth 6,
// 400 simulations and exploration 1000.
void with_pouct_options(std::vector<OptionSpec>& options) {
  options.push_back(integer_option("simulations", 150, 1, 1000000,
                                   "pouct: simulations a decision (COS-POMDP 150, GenMOS 400)"));
  options.push_back(integer_option(
      "depth", 20, 1, 1000, "pouct: scenes an episode plans ahead (COS-POMDP 20, GenMOS 6)"));
  options.push_back(number_option(
      "exploration", 100, 0, 1e9,
      "pouct: UCB1's exploration constant, in the return's units or the spread's (COS-POMDP 100, "
      "GenMOS 1000)"));
  options.push_back(number_option("discount", 0.95, 1e-9, 1,
                                  "pouct: the discount of later scenes' time (COS-POMDP 0.95)"));
  options.push_back(
      integer_option("pouct_width", 0, 0, 1000000,
                     "pouct: > 0, the tree chooses among the root's best one-step viewpoints (the "
                     "horizon planner's beam); 0, among every cell (plain POUCT)"));
  options.push_back(choice_option(
      "rollout", "greedy", {"greedy", "random"}, "rollout",
      "pouct: the rollout policy past the tree (the greedy heuristic, or a random viewpoint)"));
  options.push_back(choice_option(
      "reward", "time", {"time", "claims"}, "reward",
      "pouct: what an episode earns: minus its time (and the trial's rest at the depth limit), "
      "or COS-POMDP's reward (+claim_reward for a right claim, -claim_reward for a wrong one, "
      "-time_cost a unit of time)"));
  options.push_back(number_option("claim_reward", 100, 0, 1e9,
                                  "pouct, reward claims: a right claim's bonus and a wrong one's "
                                  "penalty (COS-POMDP 100)"));
  options.push_back(number_option(
      "time_cost", 1, 0, 1e9,
      "pouct, reward claims: the cost of a unit of time (COS-POMDP -1 a step of one cell)"));
  options.push_back(choice_option(
      "exploration_units", "returns", {"returns", "spread"}, "units",
      "pouct: exploration in the return's units, or in the spread of the mean returns the "
      "search has held (MuZero's normalisation; exploration 1.414 is then UCB1's constant)"));
}

}  // namespace

std::vector<OptionSpec> with_search_policy_options(std::vector<OptionSpec> options) {
  std::vector<std::string> names;
  for (const auto& c : search_policy_choices()) names.push_back(c.name);
  options.push_back(choice_option(
      "policy", names.front(), names, "policy",
      "how the VS-POMDP picks the next scene (§III-B): the largest one-step information "
      "per unit of time, the horizon planner, the convolutional kernel learned from it, or "
      "POUCT (Monte-Carlo tree search over the trial's own episodes)"));
  options.push_back(integer_option("horizon", 2, 1, LookaheadPolicy::kMaxHorizon,
                                   "lookahead: scenes planned ahead"));
  options.push_back(integer_option(
      "width", 8, 1, 1000000,
      "lookahead: the viewpoints each node chooses among (the root's best one-step ones)"));
  options.push_back(
      {.name = "kernel_file",
       .doc = "kernel: a file from `aspomdp learn-kernel`, in an experiment file from that file's "
              "folder, on the command line from the current directory (\"\": the built-in "
              "configs/policy_kernel.json)",
       .fallback = "",
       .check = [](const nlohmann::json& v) -> std::string {
         if (!v.is_string()) return "must be a file name";
         try {
           policy_kernel(v.get<std::string>());
         } catch (const InputError& e) {
           return e.what();
         }
         return "";
       },
       .path = true});
  with_pouct_options(options);
  OptionSpec looks = choice_option(
      "looks", "independent", {"independent", "correlated"}, "looks",
      "how the robot weighs successive looks: independent draws (the paper's model), or a camera "
      "that sees a "
      "fixed disc, with a belief over where in its cell the target stands (core/search/looks.hpp)");
  looks.check_together = [](const nlohmann::json& value, const nlohmann::json& all) -> std::string {
    if (value == "correlated" && all.value("policy", "one_step") != "one_step") {
      return "\"correlated\" works with policy one_step only (the horizon planner, the kernel and "
             "POUCT "
             "weigh looks as independent)";
    }
    return "";
  };
  options.push_back(std::move(looks));
  return options;
}

std::unique_ptr<SearchPolicy> search_policy(const StrategyInputs& in) {
  const std::string name = in.options.text("policy");
  for (const auto& c : search_policy_choices()) {
    if (c.name == name) return c.make(in);
  }
  throw InputError("unknown policy \"" + name + "\"");  // the option's check rules this out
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
