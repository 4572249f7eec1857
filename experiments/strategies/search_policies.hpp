// The search policies a searching strategy may be given (its "policy" option: how its VS-POMDP
// picks the next scene, §III-B), one row each: its name, what it is, its options, the look
// models it can weigh, and a factory. The option checks, the strategies' option lists and the
// memory check before a run read the table, and a test holds docs/experiments.md's list of
// policies to it; nothing compares policy names.
//
// A row's options are its own, named so that one word means one thing in every row that takes
// it, each row with its own default and range: `width` is the beam of the root's best one-step
// viewpoints for the horizon planner (8) and for POUCT (0, no beam). Every searching strategy
// takes every row's options; an option the chosen policy does not take is checked as the first
// row that takes it says, and not read. Defaults come from the policy's own settings
// (PouctSettings{}, LookaheadPolicy's constants), so each is written once.
//
// Adding a policy: its class in a file of its own, and its row in search_policy_kinds()
// (experiments/strategies/search_policies.cpp); docs/experiments.md, "Adding a search policy".
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "experiments/strategies/compose.hpp"

namespace aspomdp {

// The look models (core/search/looks.hpp) a policy's choice weighs rightly.
enum class PolicyLooks {
  independent,  // independent looks only: with correlated ones it is refused
  correlated,   // correlated looks too (it ranks a look by the look model's own likelihoods)
};

struct SearchPolicyKind {
  std::string name;   // the value of "policy"
  std::string title;  // how a sentence names it ("the horizon planner")
  std::string doc;
  std::vector<OptionSpec> options = {};
  PolicyLooks looks = PolicyLooks::independent;
  std::function<std::unique_ptr<SearchPolicy>(const StrategyInputs&)> make;
  // The bytes the largest decision's tree can take on a map of `cells` cells, for the memory
  // check before a run (docs/cli.md, "Limits, and how inputs are tested"); null: nothing that
  // grows with the options.
  std::function<double(const StrategyOptions& options, double cells)> tree_bytes = nullptr;
};

// The rows, the default first.
const std::vector<SearchPolicyKind>& search_policy_kinds();
// Throws InputError "unknown policy "x" (did you mean ...); known: ...".
const SearchPolicyKind& find_search_policy(const std::string& name);

// `options` followed by "policy", every row's options and "looks": how a searching strategy's
// VS-POMDP picks scenes (§III-B) and weighs its looks.
std::vector<OptionSpec> with_search_policy_options(std::vector<OptionSpec> options);
// The search policy those options name.
std::unique_ptr<SearchPolicy> search_policy(const StrategyInputs& in);

}  // namespace aspomdp
