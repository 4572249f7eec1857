// Strategies wired into trials: a registry of named strategies (compositions of a prior, a
// search policy, a KB reviser, a belief merge and a metareasoner), and the per-thread context
// that runs one trial of one strategy.
#pragma once

#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/knowledge_base.hpp"
#include "core/metareasoning.hpp"
#include "core/prior.hpp"
#include "sim/domain.hpp"
#include "sim/sensor.hpp"
#include "sim/trial.hpp"
#include "sim/world.hpp"

namespace aspomdp {

// How one strategy entry of an experiment is configured.
struct StrategyOptions {
  std::string kind = "asp_pomdp";      // registry name
  bool defaults = true;                // use the KB's default rules
  std::string metareasoning = "baseline";
  bool observation_reuse = true;       // dynamic_kb: reuse (default) or discard b^O on revision
  double trust_w = 0.5;                // trust_factor: weight of the ASP belief
  double trust_r = 0.0;                // trust_factor: power of the mean (0 = geometric)
  bool answer_set_prior = true;        // heuristic: start from the answer-set prior (or uniform)
};

// The parameters a sweep may vary (one point of it).
struct TrialSettings {
  double knowledge = 0.0;
  double p_target_absent = 0.0;
  int start_cell = -1;
  std::vector<int> target_classes;  // empty: any object may be the target
  double time_limit = -1;   // < 0: the domain's
  double tau_plus = -1;     // < 0: the domain's
  double tau_minus = 0.7;
  double beta_alpha = 6, beta_beta = 2;  // historical counts (alpha', beta' before the KB)
  double kb_evidence = 1;   // added to alpha' when the answer set holds an instance of the class
  double value_ub = 0.9;
  int samples = 100;        // sampling: N_0
  int max_samples = 10000;
  double revision_period = 20;  // dynamic_kb
  int revision_count = 2;
};

struct StrategyInfo {
  std::string name;
  std::string description;
};
const std::vector<StrategyInfo>& strategies();
// Throws InputError "unknown strategy "x" (did you mean ...); known: ...".
const StrategyInfo& find_strategy(const std::string& name);
std::vector<std::string> strategy_names();

struct TrialRecord {
  TrialResult result;
  World world;
  Calibration calibration;
  std::vector<double> room_prior;  // the planning prior over rooms the robot started with
  int true_room = -1;
  bool top1_correct = false;       // the true room is the prior's most likely room
  bool top2_correct = false;       // ... or its second
  bool room_level_only = false;    // asp_only: a room ranking, no search (no cell, no time)
  bool defaults_used = false;      // the KB's defaults took part (never for trust_factor or
                                   // the strategies without a KB)
  // Metareasoning approximations: mean |p(not E | o) - exact Eq. (10)| over the trial's
  // observations -- the error of the approximation; NaN for baseline and exact.
  double existence_error = std::nan("");
};

struct KbPrior {
  RoomPrior prior;
  bool has_instance_of_target_class = false;  // answer-set evidence for existence
  std::vector<int> counts_of_target_class;    // per room
};

// The robot's scene models for every target class of a domain: SP-POMDP policies and
// calibrations. Built once, in parallel over classes, then shared read-only by all threads.
class DomainModels {
 public:
  DomainModels(const DomainConfig& domain, uint64_t seed);
  const SceneSimulator& simulator(int target_class) const;
  const Calibration& calibration(int target_class) const;

 private:
  std::vector<std::unique_ptr<SceneSimulator>> simulators_;  // by class; null: no objects
  std::vector<Calibration> calibrations_;
};

// Everything a thread needs to run trials on one domain: its own clingo control (controls are
// not shared between threads), and the scene policies and calibrations per target class.
class TrialContext {
 public:
  // `shared`: models built beforehand (a sweep); without, they are built on first use.
  TrialContext(const DomainConfig& domain, uint64_t seed, const DomainModels* shared = nullptr);

  TrialRecord run(const std::string& strategy, const StrategyOptions& options, uint64_t trial,
                  const TrialSettings& settings, const TraceSink* trace = nullptr);

  // The answer-set prior over rooms for the world's target, given which objects are known.
  KbPrior kb_prior(const World& world, const std::vector<int>& known, bool defaults);
  // Room prior spread uniformly over each room's cells.
  Eigen::VectorXd cell_prior(const std::vector<double>& room_prior) const;

  const SceneSimulator& simulator(int target_class);
  const Calibration& calibration(int target_class);
  const DomainConfig& domain() const { return domain_; }
  uint64_t seed() const { return seed_; }

 private:
  const DomainConfig& domain_;
  uint64_t seed_;
  const DomainModels* shared_;
  MultiShotKnowledgeBase kb_;
  RoomCounter counter_;
  std::map<int, std::unique_ptr<SceneSimulator>> simulators_;
  std::map<int, Calibration> calibrations_;
};

}  // namespace aspomdp
