#include "experiments/strategies/search_policies.hpp"

#include <algorithm>
#include <map>
#include <mutex>
#include <stdexcept>
#include <utility>

#include "core/base/stop.hpp"
#include "core/base/text.hpp"
#include "core/kb/kb_spec.hpp"
#include "core/search/kernel_policy.hpp"
#include "core/search/lookahead_policy.hpp"
#include "core/search/one_step_policy.hpp"
#include "core/search/pouct_policy.hpp"

namespace aspomdp {

namespace {

// An enum's values by the names an option gives them, in the order its errors list them.
template <class E>
using EnumNames = std::vector<std::pair<std::string, E>>;

template <class E>
const std::string& name_of(const EnumNames<E>& names, E value) {
  for (const auto& [name, v] : names) {
    if (v == value) return name;
  }
  throw std::logic_error("an enum value without a name");
}

template <class E>
E value_of(const EnumNames<E>& names, const std::string& name) {
  for (const auto& [n, v] : names) {
    if (n == name) return v;
  }
  throw std::logic_error("\"" + name + "\" names no value");  // the option's check rules it out
}

template <class E>
OptionSpec enum_option(const std::string& name, E fallback, const EnumNames<E>& names,
                       const std::string& kind, const std::string& doc) {
  std::vector<std::string> choices;
  for (const auto& entry : names) choices.push_back(entry.first);
  return choice_option(name, name_of(names, fallback), choices, kind, doc);
}

using Pouct = PouctSettings;
const EnumNames<Pouct::Rollout> rollouts = {{"greedy", Pouct::Rollout::greedy},
                                            {"random", Pouct::Rollout::random}};
const EnumNames<Pouct::Reward> rewards = {{"time", Pouct::Reward::time},
                                          {"claims", Pouct::Reward::claims}};
const EnumNames<Pouct::ExplorationUnits> units = {{"returns", Pouct::ExplorationUnits::returns},
                                                  {"spread", Pouct::ExplorationUnits::spread}};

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

OptionSpec kernel_file_option() {
  return {.name = "kernel_file",
          .doc =
              "a file from `aspomdp learn-kernel`, in an experiment file from that file's "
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
          .path = true};
}

std::vector<OptionSpec> lookahead_options() {
  return {integer_option("horizon", LookaheadPolicy::kDefaultHorizon, 1,
                         LookaheadPolicy::kMaxHorizon, "scenes planned ahead"),
          integer_option("width", LookaheadPolicy::kDefaultWidth, 1, 1000000,
                         "the viewpoints each node chooses among (the root's best one-step ones)")};
}

// POUCT's defaults are COS-POMDP's (Zheng et al., ICRA 2022); GenMOS (ICRA 2023) used depth 6,
// 400 simulations and exploration 1000.
std::vector<OptionSpec> pouct_options() {
  const Pouct d;
  OptionSpec width = integer_option(
      "width", d.width, 0, 1000000,
      "> 0, the tree chooses among the root's best one-step viewpoints (the horizon planner's "
      "beam); 0, among every cell (plain POUCT)");
  // Its name before it joined the horizon planner's: a file written then, as the committed runs'
  // configs/ablation_pouct*.json are, reads as it did.
  width.former_names = {"pouct_width"};
  return {
      integer_option("simulations", d.simulations, 1, 1000000,
                     "simulations a decision (COS-POMDP 150, GenMOS 400)"),
      integer_option("depth", d.depth, 1, 1000,
                     "scenes an episode plans ahead (COS-POMDP 20, GenMOS 6)"),
      number_option("exploration", d.exploration, 0, 1e9,
                    "UCB1's exploration constant, in the return's units or the spread's "
                    "(COS-POMDP 100, GenMOS 1000)"),
      number_option("discount", d.discount, 1e-9, 1,
                    "the discount of later scenes' time (COS-POMDP 0.95)"),
      std::move(width),
      enum_option("rollout", d.rollout, rollouts, "rollout",
                  "the rollout policy past the tree (the greedy heuristic, or a random "
                  "viewpoint)"),
      enum_option("reward", d.reward, rewards, "reward",
                  "what an episode earns: minus its time (and the trial's rest at the depth "
                  "limit), or COS-POMDP's reward (+claim_reward for a right claim, -claim_reward "
                  "for a wrong one, -time_cost a unit of time)"),
      number_option("claim_reward", d.claim_reward, 0, 1e9,
                    "reward claims: a right claim's bonus and a wrong one's penalty (COS-POMDP "
                    "100)"),
      number_option("time_cost", d.time_cost, 0, 1e9,
                    "reward claims: the cost of a unit of time (COS-POMDP -1 a step of one cell)"),
      enum_option("exploration_units", d.exploration_units, units, "units",
                  "exploration in the return's units, or in the spread of the mean returns the "
                  "search has held (MuZero's normalisation; exploration 1.414 is then UCB1's "
                  "constant)"),
  };
}

std::unique_ptr<SearchPolicy> make_pouct(const StrategyInputs& in) {
  const StrategyOptions& o = in.options;
  Pouct s;
  s.simulations = static_cast<int>(o.number("simulations"));
  s.depth = static_cast<int>(o.number("depth"));
  s.exploration = o.number("exploration");
  s.discount = o.number("discount");
  s.rollout = value_of(rollouts, o.text("rollout"));
  s.width = static_cast<int>(o.number("width"));
  s.reward = value_of(rewards, o.text("reward"));
  s.claim_reward = o.number("claim_reward");
  s.time_cost = o.number("time_cost");
  s.exploration_units = value_of(units, o.text("exploration_units"));
  s.stop = &stop_signal;  // a long decision stops within a second of SIGINT or SIGTERM
  // The strategy stream with a key of its own: the existence reasoner draws from the plain one.
  return std::make_unique<PouctPolicy>(s, Rng(in.seed, in.trial, Stream::strategy, {0x70C7}));
}

// sizeof of PouctPolicy's ActionStats and Node, LookaheadPolicy's Choice + Node + PlanValue.
constexpr double kPouctActionBytes = 24, kPouctNodeBytes = 16;
constexpr double kLookaheadChoiceBytes = 32, kLookaheadNodeBytes = 32;

// POUCT adds at most one node a simulation, each with a statistics entry per viewpoint.
double pouct_bytes(const StrategyOptions& options, double cells) {
  const double width = options.number("width");
  const double actions = width > 0 ? std::min(width, cells) : cells;
  return (options.number("simulations") + 1) * (kPouctNodeBytes + actions * kPouctActionBytes);
}

// The horizon planner's tree: (2k)^d nodes at depth d < horizon, k choices each.
double lookahead_bytes(const StrategyOptions& options, double cells) {
  const double k = std::min(options.number("width"), cells);
  double nodes = 0, level = 1;
  for (int d = 0; d < static_cast<int>(options.number("horizon")); ++d, level *= 2 * k)
    nodes += level;
  return nodes * (k * kLookaheadChoiceBytes + kLookaheadNodeBytes) + (k + 1) * k * 8;
}

}  // namespace

const std::vector<SearchPolicyKind>& search_policy_kinds() {
  static const std::vector<SearchPolicyKind> kinds = {
      {.name = "one_step",
       .title = "the one-step policy",
       .doc = "the largest expected entropy reduction of one scene per unit of time (Eq. 6)",
       .looks = PolicyLooks::correlated,
       .make = [](const StrategyInputs&) { return std::make_unique<InformationGainPolicy>(); }},
      {.name = "lookahead",
       .title = "the horizon planner",
       .doc = "an expectimax over `horizon` scenes, the largest expected information per "
              "expected time",
       .options = lookahead_options(),
       .make =
           [](const StrategyInputs& in) {
             return std::make_unique<LookaheadPolicy>(
                 static_cast<int>(in.options.number("horizon")),
                 static_cast<int>(in.options.number("width")), &stop_signal);
           },
       .tree_bytes = lookahead_bytes},
      {.name = "kernel",
       .title = "the kernel",
       .doc = "the convolutional kernel learned from the horizon planner (ref. [28])",
       .options = {kernel_file_option()},
       .make =
           [](const StrategyInputs& in) {
             return std::make_unique<KernelPolicy>(policy_kernel(in.options.text("kernel_file")));
           }},
      {.name = "pouct",
       .title = "POUCT",
       .doc = "Monte-Carlo tree search over the trial's own episodes (COS-POMDP's planner)",
       .options = pouct_options(),
       .make = make_pouct,
       .tree_bytes = pouct_bytes},
  };
  return kinds;
}

const SearchPolicyKind& find_search_policy(const std::string& name) {
  return find_named(search_policy_kinds(), name, "policy");
}

namespace {

// The row's own spec of option `name`, or null when the row does not take it.
const OptionSpec* row_option(const SearchPolicyKind& row, const std::string& name) {
  for (const OptionSpec& o : row.options) {
    if (o.name == name) return &o;
  }
  return nullptr;
}

// Whether `spec` reads the value given under `key`: its name or one of its former names.
bool reads(const OptionSpec* spec, const std::string& key) {
  return spec != nullptr &&
         (spec->name == key || std::find(spec->former_names.begin(), spec->former_names.end(),
                                         key) != spec->former_names.end());
}

// The spec of option `name` that governs the value given under `key`: the chosen policy's if it
// reads it, else the first row's that does.
const OptionSpec& policy_option(const std::string& name, const nlohmann::json& given,
                                const std::string& key) {
  const auto& kinds = search_policy_kinds();
  const nlohmann::json chosen = given.value("policy", nlohmann::json(kinds.front().name));
  for (const SearchPolicyKind& row : kinds) {
    if (chosen == row.name && reads(row_option(row, name), key)) return *row_option(row, name);
  }
  for (const SearchPolicyKind& row : kinds) {
    if (reads(row_option(row, name), key)) return *row_option(row, name);
  }
  throw std::logic_error("no search policy takes option \"" + name + "\"");
}

// Every row's options once, in the rows' order, each governed by the chosen policy's row.
std::vector<OptionSpec> every_policy_option() {
  std::vector<OptionSpec> merged;
  for (const SearchPolicyKind& row : search_policy_kinds()) {
    for (const OptionSpec& o : row.options) {
      auto same = std::find_if(merged.begin(), merged.end(),
                               [&](const OptionSpec& m) { return m.name == o.name; });
      if (same == merged.end()) {
        same = merged.insert(merged.end(), o);
        same->doc = row.name + ": " + o.doc;
        same->follows = [name = o.name](const nlohmann::json& given,
                                        const std::string& key) -> const OptionSpec& {
          return policy_option(name, given, key);
        };
      } else {
        same->doc += "; " + row.name + ": " + o.doc;
        same->former_names.insert(same->former_names.end(), o.former_names.begin(),
                                  o.former_names.end());
      }
    }
  }
  return merged;
}

// "a, b and c".
std::string in_words(const std::vector<std::string>& items) {
  if (items.size() < 2) return join(items);
  return join(std::vector<std::string>(items.begin(), items.end() - 1)) + " and " + items.back();
}

// Correlated looks only with a policy that weighs them (PolicyLooks::correlated).
std::string looks_problem(const nlohmann::json& value, const nlohmann::json& all) {
  if (value != "correlated" ||
      find_search_policy(all.value("policy", "")).looks == PolicyLooks::correlated)
    return "";
  std::vector<std::string> able, unable;
  for (const SearchPolicyKind& row : search_policy_kinds()) {
    if (row.looks == PolicyLooks::correlated) able.push_back(row.name);
    if (row.looks == PolicyLooks::independent) unable.push_back(row.title);
  }
  return "\"correlated\" works with policy " + join(able) + " only (" + in_words(unable) +
         " weigh looks as independent)";
}

// "policy"'s doc, from the rows'.
std::string policy_doc() {
  std::vector<std::string> rows;
  for (const SearchPolicyKind& row : search_policy_kinds())
    rows.push_back(row.name + ", " + row.doc);
  return "how the VS-POMDP picks the next scene (§III-B): " + join(rows, "; ");
}

}  // namespace

std::vector<OptionSpec> with_search_policy_options(std::vector<OptionSpec> options) {
  options.push_back(choice_option("policy", search_policy_kinds().front().name,
                                  names_of(search_policy_kinds()), "policy", policy_doc()));
  for (OptionSpec& o : every_policy_option()) options.push_back(std::move(o));
  OptionSpec looks = choice_option(
      "looks", "independent", {"independent", "correlated"}, "looks",
      "how the robot weighs successive looks: independent draws (the paper's model), or a camera "
      "that sees a fixed disc, with a belief over where in its cell the target stands "
      "(core/search/looks.hpp)");
  looks.check_together = looks_problem;
  options.push_back(std::move(looks));
  return options;
}

std::unique_ptr<SearchPolicy> search_policy(const StrategyInputs& in) {
  return find_search_policy(in.options.text("policy")).make(in);
}

}  // namespace aspomdp
