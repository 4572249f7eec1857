// One trial of one strategy: the world drawn for (seed, trial), the robot composed by the
// strategy's factory from what it is told, the discrete-event loop, the scoring.
#pragma once

#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/agent/kb_prior.hpp"
#include "experiments/parameters.hpp"
#include "experiments/strategy.hpp"
#include "sim/domain.hpp"
#include "sim/sensor.hpp"
#include "sim/trial.hpp"
#include "sim/world.hpp"

namespace aspomdp {

struct TrialRecord {
  TrialResult result;
  World world;
  Calibration calibration;
  std::vector<double> room_prior;  // the planning prior over rooms the robot started with
  int true_room = -1;
  bool top1_correct = false;     // the true room is the prior's most likely room
  bool top2_correct = false;     // ... or its second
  bool room_level_only = false;  // a room ranking, no search (no cell, no time)
  bool defaults_used = false;    // the KB's defaults took part
  // Metareasoning approximations: mean |p(not E | o) - exact Eq. (10)| over the trial's
  // observations -- the error of the approximation; NaN for baseline and exact.
  double existence_error = std::nan("");
};

// Which of the trial's inputs a strategy's robot read when it was composed: what its rows can
// depend on beyond the world and the settings it is told.
struct StrategyReads {
  bool briefing = true;   // the rooms it was told (StrategyInputs::known), so the knowledge
  bool time_left = true;  // the time before the limit, at each decision
};

// One trial of a strategy run at a time limit, with its state at shorter limits: what a sweep
// over limits (and, for a robot that reads no briefing, over knowledge) derives its rows from.
struct SharedTrial {
  TrialRecord record;
  std::vector<TrialSnapshot> snapshots;  // the shorter limits the trial reached, ascending
  StrategyReads reads;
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
// The world options a trial's settings give (without the KB check, which the context adds).
WorldOptions world_options(const TrialSettings& settings);

// The time limit a trial at `settings` runs to: the settings', else the domain's.
double time_limit_of(const DomainConfig& domain, const TrialSettings& settings);

class TrialContext {
 public:
  // `shared`: models built beforehand (a sweep); without, they are built on first use.
  // `answers`: the thread's answer cache, shared with its other contexts (null: none).
  // `cameras`: the thread's camera geometries and look states, shared with its other contexts
  // (null, or one on a map of other rooms: the context keeps its own). `reasoners`: what the
  // run's existence reasoners share, by all its contexts (null: nothing).
  TrialContext(const DomainConfig& domain, uint64_t seed, const DomainModels* shared = nullptr,
               AnswerCache* answers = nullptr, CameraGeometryCache* cameras = nullptr,
               ReasonerStore* reasoners = nullptr);

  TrialRecord run(const Strategy& strategy, const StrategyOptions& options, uint64_t trial,
                  const TrialSettings& settings, const TraceSink* trace = nullptr);
  // The trial at settings' time limit, with snapshots at `shorter_limits` (ascending).
  SharedTrial run_shared(const Strategy& strategy, const StrategyOptions& options, uint64_t trial,
                         const TrialSettings& settings, std::span<const double> shorter_limits);
  // The row a run at `settings` gives, from `shared`, a run of the same trial at settings that
  // differ at most in what the robot did not read (`shared.reads`) and in a longer time limit.
  TrialRecord derive(const SharedTrial& shared, uint64_t trial, const TrialSettings& settings);
  // What the strategy's robot reads, from composing it for (trial, settings) without a search.
  StrategyReads reads(const Strategy& strategy, const StrategyOptions& options, uint64_t trial,
                      const TrialSettings& settings);
  // By name, with options given as {option: value} (defaults for the rest).
  TrialRecord run(const std::string& strategy, const nlohmann::json& options, uint64_t trial,
                  const TrialSettings& settings, const TraceSink* trace = nullptr);

  const SceneSimulator& simulator(int target_class);
  const Calibration& calibration(int target_class);
  const DomainConfig& domain() const { return domain_; }
  double kb_seconds() const { return kb_.solve_seconds(); }  // in clingo so far
  uint64_t seed() const { return seed_; }

 private:
  const DomainConfig& domain_;
  uint64_t seed_;
  std::vector<Observation> world_facts(const World& world) const;
  // What run_unchecked does besides the plain run: snapshots, the reads, or only composing.
  struct Extras {
    std::span<const double> shorter_limits = {};
    std::vector<TrialSnapshot>* snapshots = nullptr;
    StrategyReads* reads = nullptr;
    bool compose_only = false;
  };
  TrialRecord run_unchecked(const Strategy& strategy, const StrategyOptions& options,
                            uint64_t trial, const TrialSettings& settings, const TraceSink* trace,
                            const Extras& extras);
  TrialRecord run_checked(const Strategy& strategy, const StrategyOptions& options, uint64_t trial,
                          const TrialSettings& settings, const TraceSink* trace,
                          const Extras& extras);
  const World& world_of(uint64_t trial, const WorldOptions& options);
  const World& world_for(uint64_t trial, const TrialSettings& settings);

  const DomainModels* shared_;
  AnswerSetPriors kb_;
  struct DrawnWorld {
    uint64_t trial;
    WorldOptions options;
    World world;
  };
  std::optional<DrawnWorld> last_world_;
  std::map<int, std::unique_ptr<SceneSimulator>> simulators_;
  std::map<int, Calibration> calibrations_;
  CameraGeometryCache own_cameras_;
  CameraGeometryCache* cameras_;
  ReasonerStore* reasoners_;
};

}  // namespace aspomdp
