#include "experiments/trial_runner.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace aspomdp {

DomainModels::DomainModels(const DomainConfig& domain, uint64_t seed)
    : simulators_(domain.kb.classes.size()), calibrations_(domain.kb.classes.size()) {
  std::vector<int> used;
  for (size_t c = 0; c < domain.kb.classes.size(); ++c) {
    for (const KbObject& o : domain.kb.objects) {
      if (o.cls == static_cast<int>(c)) {
        used.push_back(static_cast<int>(c));
        break;
      }
    }
  }
  // The calibration worlds are the same for every class: drawn once, in parallel.
  std::vector<World> worlds(static_cast<size_t>(domain.robot.search.calibration_scenes));
  tbb::parallel_for(size_t{0}, worlds.size(), [&](size_t i) {
    worlds[i] = calibration_world(domain, seed, static_cast<int>(i));
  });
  tbb::parallel_for(size_t{0}, used.size(), [&](size_t i) {
    const auto c = static_cast<size_t>(used[i]);
    simulators_[c] = std::make_unique<SceneSimulator>(domain, used[i]);
    calibrations_[c] = calibrate(domain, *simulators_[c], seed, &worlds);
  });
}

const SceneSimulator& DomainModels::simulator(int target_class) const {
  return *simulators_.at(static_cast<size_t>(target_class));
}

const Calibration& DomainModels::calibration(int target_class) const {
  return calibrations_.at(static_cast<size_t>(target_class));
}

TrialContext::TrialContext(const DomainConfig& domain, uint64_t seed, const DomainModels* shared,
                           AnswerCache* answers, CameraGeometryCache* cameras,
                           ReasonerStore* reasoners)
    : domain_(domain),
      seed_(seed),
      shared_(shared),
      kb_(domain.kb),
      own_cameras_(domain.map),
      cameras_(cameras != nullptr && cameras->serves(domain.map) ? cameras : &own_cameras_),
      reasoners_(reasoners) {
  kb_.share_answers(answers);
}

const SceneSimulator& TrialContext::simulator(int target_class) {
  if (shared_ != nullptr) return shared_->simulator(target_class);
  auto& slot = simulators_[target_class];
  if (!slot) slot = std::make_unique<SceneSimulator>(domain_, target_class);
  return *slot;
}

const Calibration& TrialContext::calibration(int target_class) {
  if (shared_ != nullptr) return shared_->calibration(target_class);
  auto it = calibrations_.find(target_class);
  if (it == calibrations_.end()) {
    it = calibrations_.emplace(target_class, calibrate(domain_, simulator(target_class), seed_))
             .first;
  }
  return it->second;
}

// The world as KB facts: every object here in its room, at step 1.
std::vector<Observation> TrialContext::world_facts(const World& world) const {
  std::vector<Observation> facts;
  for (int o = 0; o < static_cast<int>(world.object_cell.size()); ++o) {
    if (world.in_world(o))
      facts.push_back({o, domain_.map.room_of(world.object_cell[static_cast<size_t>(o)]), 1});
  }
  return facts;
}

namespace {

void rank_rooms(TrialRecord& record) {
  std::vector<int> order(record.room_prior.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  // Ties are broken by room index: deterministic, and no strategy is favoured.
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return record.room_prior[static_cast<size_t>(a)] > record.room_prior[static_cast<size_t>(b)];
  });
  if (record.true_room >= 0) {
    record.top1_correct = order[0] == record.true_room;
    record.top2_correct = record.top1_correct || (order.size() > 1 && order[1] == record.true_room);
  }
}

// Fig. 4: the room ranking is the whole answer; no cell, no time.
void score_room_ranking(TrialRecord& record) {
  record.room_level_only = true;
  TrialResult& r = record.result;
  r.target_present = record.world.target_present();
  r.true_cell = record.world.target_cell();
  r.terminated_by = Termination::claimed;
  r.accuracy = record.top1_correct ? 1.0 : 0.0;
  r.error_cells = std::nan("");
}

// What the robot is told at the start: the rooms of the known objects.
std::vector<Observation> briefing(const GridMap& map, const World& world) {
  std::vector<Observation> known;
  for (int o : world.known_objects)
    known.push_back({o, map.room_of(world.object_cell[static_cast<size_t>(o)]), 1});
  return known;
}

// What the robot's history says about the target's existence, before the answer set's
// evidence (alpha', beta' of Eq. 8): the experiment's fixed counts, or under the history
// model the domain's hyper-prior updated with the found / not-found counts of the comparable
// domains -- the exact posterior of the class's existence rate. It reads the robot's record
// only: presence_rate, the world's rate when the history misleads, never reaches the robot.
BetaPrior existence_prior(const DomainConfig& domain, const TrialSettings& settings,
                          const World& world) {
  if (settings.history_domains < 0) return {settings.beta_alpha, settings.beta_beta};
  const BetaPrior& hyper = domain.world.existence_hyper_prior;
  const ExistenceHistory& h = world.history;
  return {hyper.alpha + h.found, hyper.beta + (h.searches - h.found)};
}

// The settings the robot is told: the trial's less the world's presence rate, which it is not
// told, and the knowledge and time limit, which it is told otherwise (as facts, as the time
// left); the claim threshold resolved here, once a trial, so that the robot composed from these
// is the only holder of it.
TrialSettings settings_told(const DomainConfig& domain, const TrialSettings& settings) {
  TrialSettings told = settings;
  told.presence_rate = -1;
  told.knowledge = std::nan("");
  told.time_limit = std::nan("");
  if (!(told.tau_plus > 0)) told.tau_plus = domain.robot.search.tau_plus;
  return told;
}

}  // namespace

TrialRecord TrialContext::run(const Strategy& strategy, const StrategyOptions& options,
                              uint64_t trial, const TrialSettings& settings,
                              const TraceSink* trace) {
  return run_checked(strategy, options, trial, settings, trace, {});
}

SharedTrial TrialContext::run_shared(const Strategy& strategy, const StrategyOptions& options,
                                     uint64_t trial, const TrialSettings& settings,
                                     std::span<const double> shorter_limits) {
  SharedTrial shared;
  shared.record = run_checked(
      strategy, options, trial, settings, nullptr,
      {.shorter_limits = shorter_limits, .snapshots = &shared.snapshots, .reads = &shared.reads});
  return shared;
}

StrategyReads TrialContext::reads(const Strategy& strategy, const StrategyOptions& options,
                                  uint64_t trial, const TrialSettings& settings) {
  StrategyReads reads;
  run_checked(strategy, options, trial, settings, nullptr, {.reads = &reads, .compose_only = true});
  return reads;
}

TrialRecord TrialContext::derive(const SharedTrial& shared, uint64_t trial,
                                 const TrialSettings& settings) {
  TrialRecord record = shared.record;
  // The world differs at most in the objects the robot is told, which this robot never read.
  record.world = world_for(trial, settings);
  const double limit = time_limit_of(domain_, settings);
  for (const TrialSnapshot& s : shared.snapshots) {
    if (s.time_limit == limit) {
      record.result = s.result;
      record.existence_error = s.existence_error;
    }
  }
  return record;
}

double time_limit_of(const DomainConfig& domain, const TrialSettings& settings) {
  return settings.time_limit >= 0 ? settings.time_limit : domain.robot.search.time_limit;
}

TrialRecord TrialContext::run_checked(const Strategy& strategy, const StrategyOptions& options,
                                      uint64_t trial, const TrialSettings& settings,
                                      const TraceSink* trace, const Extras& extras) {
  try {
    return run_unchecked(strategy, options, trial, settings, trace, extras);
  } catch (const KbError& e) {
    // Which facts were whose: the robot's KB in a trial is the file's classes, defaults and
    // rules, with the rooms the simulated world told it (the file's own rooms among them).
    std::string rules = domain_.kb.source;
    for (const auto& program : domain_.kb.programs) rules += ", " + program.string();
    throw InputError(
        domain_.kb.source + ": trial " + std::to_string(trial) + " (seed " + std::to_string(seed_) +
        ", strategy " + strategy.name +
        "): the KB has no single answer set for this trial: " + e.what() +
        ". The holds(in(...),1) facts come from the simulated world (the rooms the robot was told, "
        "and what it learnt during the search); the rules from " +
        rules);
  }
}

WorldOptions world_options(const TrialSettings& settings) {
  return {.knowledge = settings.knowledge,
          .p_target_absent = settings.p_target_absent,
          .start_cell = settings.start_cell,
          .target_classes = settings.target_classes,
          .history_domains = settings.history_domains,
          .presence_rate = settings.presence_rate,
          .obeys_kb = nullptr};
}

// The world a trial at `settings` searches; the KB's facts hold by construction
// (sim/kb_facts.hpp: given rooms, stacks, strong exceptions; one room each); rules of the user's
// own .lp files are checked with clingo, and a world breaking one is drawn again.
const World& TrialContext::world_for(uint64_t trial, const TrialSettings& settings) {
  WorldOptions options = world_options(settings);
  if (!domain_.kb.programs.empty())
    options.obeys_kb = [this](const World& w) { return kb_.conflict(world_facts(w)); };
  return world_of(trial, options);
}

// The strategies of a job run on one world: drawn once, then copied.
const World& TrialContext::world_of(uint64_t trial, const WorldOptions& options) {
  if (!last_world_ || last_world_->trial != trial || !same_draws(last_world_->options, options)) {
    last_world_.emplace(DrawnWorld{.trial = trial,
                                   .options = options,
                                   .world = generate_world(domain_, seed_, trial, options)});
  }
  return last_world_->world;
}

TrialRecord TrialContext::run_unchecked(const Strategy& strategy, const StrategyOptions& options,
                                        uint64_t trial, const TrialSettings& settings,
                                        const TraceSink* trace, const Extras& extras) {
  TrialRecord record;
  record.world = world_for(trial, settings);
  const World& world = record.world;
  record.true_room = world.target_present() ? domain_.map.room_of(world.target_cell()) : -1;
  const SceneSimulator& sim = simulator(world.target_class);
  record.calibration = calibration(world.target_class);

  // The robot searches for its target object; when the world lacks it, for the one removed.
  const SearchTask task{.object = world.searched_object, .target_class = world.target_class};
  const std::vector<Observation> known_facts = briefing(domain_.map, world);
  const Briefing known(known_facts);
  const WorldInformant informant(domain_, world, seed_, trial);
  const TrialSettings robot_settings = settings_told(domain_, settings);
  const StrategyInputs inputs{.map = domain_.map,
                              .move_time = domain_.world.move_time,
                              .prior_epsilon = domain_.robot.search.prior_epsilon,
                              .task = task,
                              .known = known,
                              .settings = robot_settings,
                              .options = options,
                              .model = record.calibration.model,
                              .kb = kb_,
                              .informant = informant,
                              .history = existence_prior(domain_, robot_settings, world),
                              .seed = seed_,
                              .trial = trial,
                              .cameras = *cameras_,
                              .reasoners = reasoners_};
  StrategyPlan plan = strategy.compose(inputs);
  if (extras.reads)
    *extras.reads = {.briefing = known.read(),
                     .time_left = plan.agent != nullptr && plan.agent->reads_time_left()};
  if (extras.compose_only) return record;
  record.room_prior = plan.room_prior;
  record.defaults_used = plan.defaults_used;
  rank_rooms(record);
  if (!plan.agent) {
    score_room_ranking(record);
    return record;
  }
  const TrialOptions trial_options{.time_limit = time_limit_of(domain_, settings),
                                   .accuracy_sigma = domain_.robot.search.accuracy_sigma};
  record.result = run_trial(domain_, world, sim, *plan.agent, trial_options, seed_, trial, trace,
                            extras.shorter_limits, extras.snapshots);
  record.existence_error = plan.agent->existence_error();
  return record;
}

TrialRecord TrialContext::run(const std::string& strategy, const nlohmann::json& options,
                              uint64_t trial, const TrialSettings& settings,
                              const TraceSink* trace) {
  const Strategy& s = find_strategy(strategy);
  const StrategyOptions parsed = strategy_options(
      s, options.is_null() ? nlohmann::json::object() : options,
      [](const std::string& o) { return "\"" + o + "\""; }, false);
  return run(s, parsed, trial, settings, trace);
}

}  // namespace aspomdp
