#include "experiments/trial_runner.hpp"

#include "core/text.hpp"

namespace aspomdp {

namespace {

const std::vector<StrategySpec>& registry() {
  static const std::vector<StrategySpec> strategies = {
      {"pomdp_only", StrategySpec::Prior::uniform, StrategySpec::Policy::information_gain,
       "the hierarchy of POMDPs alone: uniform prior over cells"},
      {"asp_pomdp", StrategySpec::Prior::knowledge_base, StrategySpec::Policy::information_gain,
       "answer-set prior (Eq. 2-5) with the POMDP hierarchy, static KB"},
      {"heuristic", StrategySpec::Prior::knowledge_base, StrategySpec::Policy::greedy,
       "answer-set prior, greedy: head for the most probable cell (Table I)"},
  };
  return strategies;
}

}  // namespace

const StrategySpec& find_strategy(const std::string& name) {
  for (const StrategySpec& s : registry()) {
    if (s.name == name) return s;
  }
  throw InputError("unknown strategy \"" + name + "\"" + did_you_mean(name, strategy_names()) +
                   "; known: " + [] {
                     std::string all;
                     for (const std::string& n : strategy_names()) all += (all.empty() ? "" : ", ") + n;
                     return all;
                   }());
}

std::vector<std::string> strategy_names() {
  std::vector<std::string> names;
  for (const StrategySpec& s : registry()) names.push_back(s.name);
  return names;
}

TrialContext::TrialContext(const DomainConfig& domain, uint64_t seed)
    : domain_(domain), seed_(seed), kb_(domain.kb), counter_(domain.kb) {}

const SceneSimulator& TrialContext::simulator(int target_class) {
  auto& slot = simulators_[target_class];
  if (!slot) slot = std::make_unique<SceneSimulator>(domain_, target_class);
  return *slot;
}

const Calibration& TrialContext::calibration(int target_class) {
  auto it = calibrations_.find(target_class);
  if (it == calibrations_.end()) {
    it = calibrations_.emplace(target_class, calibrate(domain_, simulator(target_class), seed_)).first;
  }
  return it->second;
}

RoomPrior TrialContext::kb_room_prior(const World& world, bool defaults) {
  KbQuery query;
  query.use_defaults = defaults;
  for (int o : world.known_objects) {
    query.observations.push_back({o, domain_.map.room_of(world.object_cell[static_cast<size_t>(o)]), 1});
  }
  const asp::AnswerSet answer = kb_.answer(query);
  // The target never vouches for itself (nor, when absent, the object taken out).
  const int target = world.target >= 0 ? world.target : world.removed_object;
  return room_prior(domain_.kb.classes, counter_.count(answer, target), world.target_class,
                    domain_.search.prior_epsilon);
}

Eigen::VectorXd TrialContext::cell_prior(const std::vector<double>& room_prior) const {
  Eigen::VectorXd prior(domain_.map.cells());
  for (int c = 0; c < domain_.map.cells(); ++c) {
    const int room = domain_.map.room_of(c);
    prior[c] = room_prior[static_cast<size_t>(room)] /
               static_cast<double>(domain_.map.cells_of_room(room).size());
  }
  return prior;
}

TrialRecord TrialContext::run(const StrategySpec& strategy, uint64_t trial,
                              const TrialSettings& settings, const TraceSink* trace) {
  TrialRecord record;
  record.world = generate_world(domain_, seed_, trial,
                                {settings.knowledge, settings.p_target_absent, settings.start_cell});
  const World& world = record.world;
  const SceneSimulator& sim = simulator(world.target_class);
  record.calibration = calibration(world.target_class);

  const int rooms = domain_.map.rooms();
  if (strategy.prior == StrategySpec::Prior::knowledge_base) {
    record.room_prior = kb_room_prior(world, settings.defaults).prior_mixed;
  } else {
    record.room_prior.assign(static_cast<size_t>(rooms), 1.0 / rooms);
  }
  // A uniform room prior over unequal rooms is not uniform over cells: pomdp_only is uniform
  // over cells.
  Eigen::VectorXd prior = strategy.prior == StrategySpec::Prior::uniform
                              ? Eigen::VectorXd::Constant(domain_.map.cells(), 1.0)
                              : cell_prior(record.room_prior);

  InformationGainPolicy information_gain;
  GreedyPolicy greedy;
  Robot robot{CellBelief(prior),
              strategy.policy == StrategySpec::Policy::greedy ? static_cast<SearchPolicy*>(&greedy)
                                                              : &information_gain,
              record.calibration.model,
              {},
              {},
              0,
              false};
  const TrialOptions options{domain_.search.time_limit, domain_.search.tau_plus,
                             domain_.search.accuracy_sigma};
  record.result = run_trial(domain_, world, sim, robot, options, seed_, trial, trace);
  return record;
}

}  // namespace aspomdp
