// One trial as a discrete-event simulation. The loop, written down once (every strategy runs
// through it):
//
//   t = 0: the robot plans: its search policy picks a viewpoint from its belief.
//   move_complete    -- after path length x move_time; the robot stands at the viewpoint and
//                       starts analysing the scene (the SP-POMDP; the world answers operators,
//                       and says which other objects the robot recognises there).
//   scene_analysed   -- after scene_time + operator times. The existence monitor
//                       (metareasoning) sees the observation with the belief as it was before
//                       it (Eq. 9 needs b_t); then the belief takes the scene's present/absent
//                       (Eq. 6) and a KB reviser is told what was recognised. Stop checks, in
//                       order: a cell's posterior > tau+ (claim it: "claimed"); the monitor's
//                       verdict ("stopped"); no looks could justify a claim ("settled",
//                       the mode reported: only a correlated-look robot says so).
//                       Otherwise plan again.
//   kb_revision      -- every revision period, if the robot has a KB reviser: the reviser
//                       returns a new cell prior and the belief is recomputed by Eq. (7). A
//                       revision does not interrupt a move or a scene.
//   time_limit       -- the trial ends, reporting the belief's mode ("time_limit").
//
// Events at equal times run in the order they were scheduled. Time counts movement and scene
// analysis; reasoning takes no simulated time. The world holds the truth and the noise; the
// robot (core/agent/agent.hpp) holds only its belief, its roles and its (learned) sensor model, and
// learns about the world only through SceneReports and its informant.
#pragma once

#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/agent/agent.hpp"
#include "core/agent/kb_prior.hpp"
#include "sim/sensor.hpp"
#include "sim/world.hpp"

namespace aspomdp {

// settled: the robot stopped because no looks could justify a claim (its look model cannot
// tell the remaining cells apart); it reports the belief's mode, as at the time limit.
enum class Termination { claimed, time_limit, stopped, settled };
inline constexpr int max_trial_events = 10'000'000;
const char* to_string(Termination t);

struct TrialResult {
  bool target_present = true;
  int true_cell = -1;      // -1 when absent
  int reported_cell = -1;  // the claimed cell, or the belief's mode at the end; -1 when the
                           // robot declared the target absent
  double error_cells = 0;  // Euclidean distance, cells (absent target: 0 unless a cell was claimed)
  double accuracy = 0;     // exp(-d^2 / 2 sigma^2); absent target: 1 unless a cell was claimed
  double time = 0;
  int events = 0;
  int scenes = 0;
  int revisions = 0;
  Termination terminated_by = Termination::time_limit;
};

struct TraceEvent {
  double time = 0;
  std::string kind;  // start, move_complete, scene_analysed, kb_revision, time_limit, end
  int cell = -1;     // where the robot is
  int present = -1;  // scene_analysed: 1 / 0
  double entropy = 0;
  std::vector<std::pair<int, double>> top;     // the three most probable cells
  std::vector<std::pair<int, int>> committed;  // kb_revision: (object, room) the KB took in
  // The robot's belief at the event (valid during the sink's call only) and p(not E | o)
  // (NaN without metareasoning): for traces that draw the search.
  const CellBelief* belief = nullptr;
  double p_absent = 0;
  double tau_plus = 0;  // the robot's claim threshold, which a drawing of the search marks
  const TrialResult* result = nullptr;  // the `end` event only
};
using TraceSink = std::function<void(const TraceEvent&)>;

// The claim threshold is not here: the agent holds it (Agent::tau_plus), so that the loop and
// the robot cannot stop at different ones.
struct TrialOptions {
  double time_limit = 1000;
  double accuracy_sigma = 1.0;
};

// How the trial would have ended at a shorter time limit: what it reports when that limit
// comes before its own end.
struct TrialSnapshot {
  double time_limit = 0;
  TrialResult result;
  double existence_error = 0;  // the robot's Agent::existence_error() then
};

// The loop above, for one agent in one world; then score() judges where it ended.
//
// `shorter_limits` (ascending, each below options.time_limit): for each limit the trial
// reaches before it ends, `snapshots` gets the result a run with that limit would give, taken
// before any event at or after the limit is handled (the limit's event is scheduled first, so
// it wins ties). For a robot whose choices do not read the time left, that is the shorter
// run's result exactly, so one run serves every limit of a sweep.
TrialResult run_trial(const DomainConfig& domain, const World& world,
                      const SceneSimulator& simulator, Agent& agent, const TrialOptions& options,
                      uint64_t seed, uint64_t trial, const TraceSink* trace = nullptr,
                      std::span<const double> shorter_limits = {},
                      std::vector<TrialSnapshot>* snapshots = nullptr);
// Error and accuracy of a finished trial (`result` holds how it ended and the reported cell).
void score(const GridMap& map, const World& world, double accuracy_sigma, TrialResult& result);

// The dynamic KB's informant: what the robot's recognition would report about an object, not
// the truth. The object's room, except that with the recognition's false_identity rate the
// report is another room (drawn uniformly); nothing about an object not in this world.
class WorldInformant final : public Informant {
 public:
  WorldInformant(const DomainConfig& domain, const World& world, uint64_t seed, uint64_t trial)
      : domain_(domain), world_(world), seed_(seed), trial_(trial) {}
  std::optional<int> room_of(int object, int revision) const override;

 private:
  const DomainConfig& domain_;
  const World& world_;
  uint64_t seed_, trial_;
};

}  // namespace aspomdp
