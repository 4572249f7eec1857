#include "experiments/trial_runner.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include <tbb/parallel_for.h>

#include "core/text.hpp"

namespace aspomdp {

const std::vector<StrategyInfo>& strategies() {
  static const std::vector<StrategyInfo> all = {
      {"asp_only", "answer-set room ranking alone (Fig. 4): no search; top-1 / top-2 room"},
      {"pomdp_only", "the hierarchy of POMDPs alone: uniform prior over cells"},
      {"asp_pomdp", "answer-set prior (Eq. 2-5) with the POMDP hierarchy, static KB"},
      {"dynamic_kb", "asp_pomdp whose KB is revised every revision_period (Eq. 7)"},
      {"trust_factor", "ref. [2]: heuristic ASP belief merged with the POMDP belief by a weighted power mean"},
      {"heuristic", "greedy: head for the most probable cell (Table I); \"prior\": answer_set (default) or uniform"},
  };
  return all;
}

std::vector<std::string> strategy_names() {
  std::vector<std::string> names;
  for (const StrategyInfo& s : strategies()) names.push_back(s.name);
  return names;
}

const StrategyInfo& find_strategy(const std::string& name) {
  for (const StrategyInfo& s : strategies()) {
    if (s.name == name) return s;
  }
  std::string all;
  for (const std::string& n : strategy_names()) all += (all.empty() ? "" : ", ") + n;
  throw InputError("unknown strategy \"" + name + "\"" + did_you_mean(name, strategy_names()) +
                   "; known: " + all);
}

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
  tbb::parallel_for(size_t{0}, used.size(), [&](size_t i) {
    const int c = used[i];
    simulators_[static_cast<size_t>(c)] = std::make_unique<SceneSimulator>(domain, c);
    calibrations_[static_cast<size_t>(c)] = calibrate(domain, *simulators_[static_cast<size_t>(c)], seed);
  });
}

const SceneSimulator& DomainModels::simulator(int target_class) const {
  return *simulators_.at(static_cast<size_t>(target_class));
}

const Calibration& DomainModels::calibration(int target_class) const {
  return calibrations_.at(static_cast<size_t>(target_class));
}

namespace {

// A trial asks the KB about one situation: the objects it knows, each observed at step 1, and
// nothing observed later. Past step 1 such an answer set only copies step 1 by inertia, so
// the trial grounds a single step: it halves clingo's work per query (tests/test_kb_equivalence
// checks that the one-step answer set equals the last step of the full horizon's).
KbSpec snapshot_kb(KbSpec kb) {
  kb.steps = 1;
  return kb;
}

}  // namespace

TrialContext::TrialContext(const DomainConfig& domain, uint64_t seed, const DomainModels* shared)
    : domain_(domain),
      seed_(seed),
      shared_(shared),
      kb_(snapshot_kb(domain.kb)),
      counter_(kb_.spec()) {}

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
    it = calibrations_.emplace(target_class, calibrate(domain_, simulator(target_class), seed_)).first;
  }
  return it->second;
}

KbPrior TrialContext::kb_prior(const World& world, const std::vector<int>& known, bool defaults) {
  KbQuery query;
  query.use_defaults = defaults;
  for (int o : known) {
    query.observations.push_back({o, domain_.map.room_of(world.object_cell[static_cast<size_t>(o)]), 1});
  }
  const asp::AnswerSet answer = kb_.answer(query);
  // The target never vouches for itself (nor, when absent, the object taken out).
  const int target = world.target >= 0 ? world.target : world.removed_object;
  const RoomClassCounts counts = counter_.count(answer, target);
  KbPrior out;
  out.prior = room_prior(domain_.kb.classes, counts, world.target_class, domain_.search.prior_epsilon);
  for (size_t r = 0; r < counts.rooms(); ++r) {
    const int n = counts.at(r, static_cast<size_t>(world.target_class));
    out.counts_of_target_class.push_back(n);
    out.has_instance_of_target_class |= n > 0;
  }
  return out;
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

namespace {

// Weighted power mean of two distributions, renormalised (ref. [2]'s r-norm; r = 0 is the
// weighted geometric mean, its limit).
Eigen::VectorXd power_mean(const Eigen::VectorXd& a, const Eigen::VectorXd& b, double w, double r) {
  Eigen::ArrayXd merged;
  if (std::abs(r) < 1e-12) {
    merged = (w * a.array().max(1e-300).log() + (1 - w) * b.array().max(1e-300).log()).exp();
  } else {
    merged = (w * a.array().max(0.0).pow(r) + (1 - w) * b.array().max(0.0).pow(r)).pow(1.0 / r);
  }
  const double sum = merged.sum();
  return sum > 0 ? Eigen::VectorXd(merged / sum) : Eigen::VectorXd(b);
}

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

}  // namespace

TrialRecord TrialContext::run(const std::string& strategy, const StrategyOptions& options,
                              uint64_t trial, const TrialSettings& settings, const TraceSink* trace) {
  find_strategy(strategy);
  TrialRecord record;
  record.world = generate_world(domain_, seed_, trial,
                                {settings.knowledge, settings.p_target_absent, settings.start_cell,
                                 settings.target_classes});
  const World& world = record.world;
  record.true_room = world.target_present() ? domain_.map.room_of(world.target_cell()) : -1;
  const SceneSimulator& sim = simulator(world.target_class);
  record.calibration = calibration(world.target_class);
  const int rooms = domain_.map.rooms();

  // Table I's heuristic baseline may run without the KB: greedy on a uniform belief.
  const bool kb_free_heuristic = strategy == "heuristic" && !options.answer_set_prior;
  const bool uses_kb = strategy != "pomdp_only" && !kb_free_heuristic;
  const bool defaults = options.defaults && strategy != "trust_factor";  // ref. [2] had none
  KbPrior kb;
  if (uses_kb) kb = kb_prior(world, world.known_objects, defaults);
  record.defaults_used = uses_kb && defaults;

  if (strategy == "trust_factor") {
    // The heuristic ASP belief of ref. [2]: rooms ranked by the known instances of the
    // target's class, plus one so that no room is ruled out.
    double total = 0;
    record.room_prior.assign(static_cast<size_t>(rooms), 0.0);
    for (int r = 0; r < rooms; ++r) total += record.room_prior[static_cast<size_t>(r)] = 1.0 + kb.counts_of_target_class[static_cast<size_t>(r)];
    for (double& p : record.room_prior) p /= total;
  } else if (uses_kb) {
    record.room_prior = kb.prior.prior_mixed;
  } else {
    record.room_prior.assign(static_cast<size_t>(rooms), 1.0 / rooms);
  }
  rank_rooms(record);

  if (strategy == "asp_only") {
    // Fig. 4: the answer set's room ranking is the whole answer; no cell, no time.
    record.room_level_only = true;
    TrialResult& r = record.result;
    r.target_present = world.target_present();
    r.true_cell = world.target_cell();
    r.terminated_by = Termination::claimed;
    r.accuracy = record.top1_correct ? 1.0 : 0.0;
    r.error_cells = std::nan("");
    return record;
  }

  // Without a KB the POMDP belief starts uniform over cells, and so does trust_factor's (it
  // adds the ASP belief only when merging); the others start from the answer-set prior.
  const bool uniform_start = !uses_kb || strategy == "trust_factor";
  const Eigen::VectorXd prior = uniform_start ? Eigen::VectorXd::Constant(domain_.map.cells(), 1.0)
                                              : cell_prior(record.room_prior);

  InformationGainPolicy information_gain;
  GreedyPolicy greedy;
  Robot robot{CellBelief(prior),
              strategy == "heuristic" ? static_cast<SearchPolicy*>(&greedy) : &information_gain,
              record.calibration.model,
              {}, {}, {}, {}, 0, false};

  if (strategy == "trust_factor") {
    const Eigen::VectorXd asp_cells = cell_prior(record.room_prior);
    robot.decision_belief = [asp_cells, w = options.trust_w, r = options.trust_r](const CellBelief& b) {
      return power_mean(asp_cells, b.posterior(), w, r);
    };
  }

  std::vector<int> known = world.known_objects;
  std::set<int> seen;  // outlives the trial: the hooks below refer to it
  if (strategy == "dynamic_kb") {
    // Commitments: an object standing in the centre cell of an analysed scene is seen with
    // high certainty; its room goes into the KB at the next revision.
    robot.on_scene = [&, this](int viewpoint, bool) {
      for (size_t o = 0; o < world.object_cell.size(); ++o) {
        const int object = static_cast<int>(o);
        if (world.object_cell[o] == viewpoint && object != world.target && object != world.removed_object) {
          seen.insert(object);
        }
      }
    };
    robot.revision_period = settings.revision_period;
    robot.discard_on_revision = !options.observation_reuse;
    robot.revise_prior = [&, this](double, int revision) -> std::optional<Eigen::VectorXd> {
      std::set<int> known_set(known.begin(), known.end());
      known_set.insert(seen.begin(), seen.end());
      // revision_count objects the robot learns about (from people, from other robots).
      std::vector<int> unknown;
      for (size_t o = 0; o < world.object_cell.size(); ++o) {
        const int object = static_cast<int>(o);
        if (!known_set.count(object) && object != world.target && object != world.removed_object) {
          unknown.push_back(object);
        }
      }
      Rng pick(seed_, trial, Stream::revision, {static_cast<uint64_t>(revision)});
      for (int i = 0; i < settings.revision_count && !unknown.empty(); ++i) {
        const size_t j = pick.below(unknown.size());
        known_set.insert(unknown[j]);
        unknown.erase(unknown.begin() + static_cast<long>(j));
      }
      if (known_set.size() == known.size()) return std::nullopt;
      known.assign(known_set.begin(), known_set.end());
      return cell_prior(kb_prior(world, known, defaults).prior.prior_mixed);
    };
  }

  std::unique_ptr<ExistenceReasoner> existence, reference;
  double error_sum = 0;
  int error_steps = 0;
  if (options.metareasoning != "baseline") {
    MetareasoningSettings m;
    m.approach = options.metareasoning;
    // alpha' = historical support plus the answer set's evidence (an instance of the class).
    m.prior = {settings.beta_alpha + (kb.has_instance_of_target_class ? settings.kb_evidence : 0.0),
               settings.beta_beta};
    m.value_ub = settings.value_ub;
    m.initial_samples = settings.samples;
    m.max_samples = settings.max_samples;
    m.tau_minus = settings.tau_minus;
    existence = make_existence_reasoner(m, Rng(seed_, trial, Stream::strategy));
    if (m.approach != "exact") {
      MetareasoningSettings exact = m;
      exact.approach = "exact";
      reference = make_existence_reasoner(exact, Rng(seed_, trial, Stream::strategy));
    }
    const SceneSensorModel& model = record.calibration.model;
    robot.stop_rule = [&, tau = settings.tau_minus](const CellBelief& before, int viewpoint, bool present) {
      double in_fov = 0, fov_mass = 0;
      for (const FovCell& f : domain_.map.field_of_view(viewpoint)) {
        const double p = before.probability(f.cell);
        const double o = model.p_present(f.visibility);
        in_fov += (present ? o : 1 - o) * p;  // Eq. (9), first sum
        fov_mass += p;
      }
      const StepLikelihood step = step_likelihood(present, in_fov, std::max(0.0, 1 - fov_mass),
                                                  model.false_positive, 1 - model.false_positive);
      existence->observe(step);
      if (reference) {
        reference->observe(step);
        error_sum += std::abs(existence->p_absent() - reference->p_absent());
        ++error_steps;
      }
      return existence->stop(tau);
    };
  }

  const TrialOptions trial_options{settings.time_limit >= 0 ? settings.time_limit : domain_.search.time_limit,
                                   settings.tau_plus > 0 ? settings.tau_plus : domain_.search.tau_plus,
                                   domain_.search.accuracy_sigma};
  record.result = run_trial(domain_, world, sim, robot, trial_options, seed_, trial, trace);
  if (error_steps > 0) record.existence_error = error_sum / error_steps;
  return record;
}

}  // namespace aspomdp
