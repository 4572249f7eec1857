// Strategies wired into trials: a registry of named strategies (compositions of a prior, a
// search policy and options), and the per-thread context that runs one trial of one strategy.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/knowledge_base.hpp"
#include "core/prior.hpp"
#include "sim/domain.hpp"
#include "sim/sensor.hpp"
#include "sim/trial.hpp"
#include "sim/world.hpp"

namespace aspomdp {

struct StrategySpec {
  std::string name;
  enum class Prior { uniform, knowledge_base } prior = Prior::uniform;
  enum class Policy { information_gain, greedy } policy = Policy::information_gain;
  std::string description;
};

// Throws InputError "unknown strategy "x" (did you mean ...)" for names not registered.
const StrategySpec& find_strategy(const std::string& name);
std::vector<std::string> strategy_names();

struct TrialSettings {
  double knowledge = 0.0;
  bool defaults = true;
  double p_target_absent = 0.0;
  int start_cell = -1;
};

struct TrialRecord {
  TrialResult result;
  World world;
  Calibration calibration;
  std::vector<double> room_prior;  // the planning prior over rooms the robot started with
};

// Everything a thread needs to run trials on one domain: its own clingo control (controls are
// not shared between threads), and the scene policies and calibrations per target class.
class TrialContext {
 public:
  TrialContext(const DomainConfig& domain, uint64_t seed);

  TrialRecord run(const StrategySpec& strategy, uint64_t trial, const TrialSettings& settings,
                  const TraceSink* trace = nullptr);

  // b^KB over rooms for the world's target, from the answer set (Eq. 2-5, epsilon-mixed).
  RoomPrior kb_room_prior(const World& world, bool defaults);
  // Room prior spread uniformly over each room's cells.
  Eigen::VectorXd cell_prior(const std::vector<double>& room_prior) const;

  const SceneSimulator& simulator(int target_class);
  const Calibration& calibration(int target_class);
  const DomainConfig& domain() const { return domain_; }

 private:
  const DomainConfig& domain_;
  uint64_t seed_;
  MultiShotKnowledgeBase kb_;
  RoomCounter counter_;
  std::map<int, std::unique_ptr<SceneSimulator>> simulators_;
  std::map<int, Calibration> calibrations_;
};

}  // namespace aspomdp
