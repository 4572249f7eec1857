// Strategies as recipes of role objects, registered once.
//
// A strategy entry holds its name, a description, the options it accepts (each with its
// default and its check) and a factory that composes the robot from the roles of core/: a
// prior (the answer set's, or none), a search policy, and optionally a belief merge, a KB
// reviser and an existence monitor. The trial runner, the config loader, the CLI and the
// table of docs/experiments.md all read the registry; nothing compares strategy names.
//
// Adding a strategy: write one file under experiments/strategies/ defining a function that
// returns its Strategy, and add one line to the list in experiments/strategies/builtin.cpp
// (or call register_strategy() before running, as tests/test_strategy.cpp does).
#pragma once

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/agent/agent.hpp"
#include "core/agent/kb_prior.hpp"
#include "experiments/parameters.hpp"

namespace aspomdp {

struct OptionSpec {
  std::string name;
  std::string doc;
  nlohmann::json fallback;  // the value when the option is not given
  // "" when the value is fine, else the problem ("must be true or false").
  std::function<std::string(const nlohmann::json&)> check;
  // Optional: "" when the value fits the strategy's other options (every option filled in).
  std::function<std::string(const nlohmann::json& value, const nlohmann::json& all)>
      check_together = nullptr;
  // A file's path. Written in an experiment file, a relative one is taken from that file's
  // folder (as its "domain" is), so the experiment runs from any directory; given on the
  // command line, from the current directory.
  bool path = false;
  // Optional: the spec that governs the value given under `key` (this option's name or one of
  // its former names) when the strategy's options are `given` -- its default, checks and former
  // names; its name and path stay this one's. An option several search policies take follows
  // the chosen policy's row (experiments/strategies/search_policies.hpp).
  std::function<const OptionSpec&(const nlohmann::json& given, const std::string& key)> follows =
      nullptr;
  // Names the option had before a rename. One given stands for the option where the spec that
  // governs it lists the name, so that a file written before keeps its meaning; given beside the
  // option itself it is refused.
  std::vector<std::string> former_names = {};
};

// A strategy's options, every accepted one present (given or defaulted).
class StrategyOptions {
 public:
  StrategyOptions() = default;
  explicit StrategyOptions(nlohmann::json values) : values_(std::move(values)) {}
  bool flag(const std::string& name) const { return value(name).get<bool>(); }
  double number(const std::string& name) const { return value(name).get<double>(); }
  std::string text(const std::string& name) const { return value(name).get<std::string>(); }
  bool has(const std::string& name) const { return values_.contains(name); }
  const nlohmann::json& values() const { return values_; }

 private:
  const nlohmann::json& value(const std::string& name) const;
  nlohmann::json values_ = nlohmann::json::object();
};

// The rooms the robot is told at the start, read through facts(). A robot that never reads
// them does not depend on how much it is told: a sweep over knowledge then runs its trials once
// (ExperimentPlan), so there is no other way to them.
class Briefing {
 public:
  explicit Briefing(const std::vector<Observation>& facts) : facts_(facts) {}
  const std::vector<Observation>& facts() const {
    read_ = true;
    return facts_;
  }
  bool read() const { return read_; }

 private:
  const std::vector<Observation>& facts_;
  mutable bool read_ = false;
};

// What a factory composes the robot from: the robot's knowledge and settings, never the world.
// The settings hold what the robot is told as numbers; the trial's knowledge (told as facts,
// `known`), time limit (told as the time left, at each decision) and the world's presence rate
// (not told) are NaN there.
struct StrategyInputs {
  const GridMap& map;
  double move_time;      // the robot's own speed, per cell
  double prior_epsilon;  // the uniform share mixed into the answer-set prior
  SearchTask task;
  const Briefing& known;
  const TrialSettings& settings;
  const StrategyOptions& options;
  const SceneSensorModel& model;  // learned by calibration
  AnswerSetPriors& kb;
  const Informant& informant;
  BetaPrior history;     // alpha', beta' from the robot's history, before the answer set (Eq. 8)
  uint64_t seed, trial;  // for the roles' own random streams
  CameraGeometryCache& cameras;  // camera geometries and look states, shared by the thread's trials
  ReasonerStore* reasoners;      // what the run's existence reasoners share (null: nothing)

  KbPrior answer_set_prior(bool defaults, bool exclusions = false) const {
    return kb.prior(known.facts(), defaults, task, prior_epsilon, exclusions);
  }
};

struct StrategyPlan {
  std::vector<double> room_prior;  // the planning prior over rooms (ranked for top1 / top2)
  bool defaults_used = false;      // the KB's defaults took part
  std::unique_ptr<Agent> agent;    // null: the room ranking is the whole answer (no search)
};

struct Strategy {
  std::string name;
  std::string description;
  bool searches = true;  // false: a room ranking, no search (asp_only)
  std::vector<OptionSpec> options;
  std::function<StrategyPlan(const StrategyInputs&)> compose;
};

// Every strategy: the built-in ones (experiments/strategies/builtin.cpp), then those
// registered since. Register before running trials (the registry is not locked).
const std::vector<Strategy>& strategies();
void register_strategy(Strategy strategy);
std::vector<std::string> strategy_names();
// Throws InputError "unknown strategy "x" (did you mean ...); known: ...".
const Strategy& find_strategy(const std::string& name);

// The options of `strategy` from `given` (option -> value), defaults filled in. A problem is
// reported as `label(option) + ": " + problem`; an option the strategy does not take, by
// which strategies do take it. `cli` words that as "--x applies to --strategy y only".
StrategyOptions strategy_options(const Strategy& strategy, const nlohmann::json& given,
                                 const std::function<std::string(const std::string&)>& label,
                                 bool cli);
// Every option name any strategy accepts, former names included.
std::vector<std::string> option_names();
// docs/experiments.md's strategy table, from a list of strategies (the registry's, by default).
std::string strategy_table_markdown(const std::vector<Strategy>& list = strategies());

}  // namespace aspomdp
