// One trial as a discrete-event simulation. The loop, written down once (every strategy runs
// through it):
//
//   t = 0: the robot plans: its search policy picks a viewpoint from its belief.
//   move_complete    -- after path length x move_time; the robot stands at the viewpoint and
//                       starts analysing the scene (the SP-POMDP; the world answers operators).
//   scene_analysed   -- after scene_time + operator times. The stop rule (metareasoning) sees
//                       the observation with the belief as it was before it (Eq. 9 needs
//                       b_t); then the belief takes the scene's present/absent (Eq. 6). Stop
//                       checks, in order: a cell's posterior > tau+ (claim it: "claimed");
//                       the stop rule's verdict ("stopped"). Otherwise plan again.
//   kb_revision      -- every revision period, if the robot has a KB reviser: the reviser
//                       returns a new cell prior and the belief is recomputed by Eq. (7). A
//                       revision does not interrupt a move or a scene.
//   time_limit       -- the trial ends, reporting the belief's mode ("time_limit").
//
// Events at equal times run in the order they were scheduled. Time counts movement and scene
// analysis; reasoning takes no simulated time. The world holds the truth and the noise; the
// robot holds only its belief, its policy and its (learned) sensor model.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/belief.hpp"
#include "core/search_policy.hpp"
#include "sim/sensor.hpp"
#include "sim/world.hpp"

namespace aspomdp {

enum class Termination { claimed, time_limit, stopped };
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
  std::string kind;  // move_complete, scene_analysed, kb_revision, time_limit, end
  int cell = -1;     // where the robot is
  int present = -1;  // scene_analysed: 1 / 0
  double entropy = 0;
  std::vector<std::pair<int, double>> top;  // the three most probable cells
};
using TraceSink = std::function<void(const TraceEvent&)>;

// What a strategy gives the robot.
struct Robot {
  CellBelief belief;
  SearchPolicy* policy = nullptr;
  SceneSensorModel model;  // learned
  // Metareasoning hook: sees each scene observation with the belief before its update;
  // true = give up (the target is judged absent).
  std::function<bool(const CellBelief& before, int viewpoint, bool present)> stop_rule;
  // Told of every analysed scene (e.g. to commit what was seen to a dynamic KB).
  std::function<void(int viewpoint, bool present)> on_scene;
  // Trust factor (ref. [2]): the belief that decisions use, merged from the POMDP belief; the
  // search policy and the tau+ check see this instead of `belief` when it is set.
  std::function<Eigen::VectorXd(const CellBelief& belief)> decision_belief;
  // Dynamic KB: called at each revision time; returns the new cell prior (b^KB) or nothing.
  std::function<std::optional<Eigen::VectorXd>(double time, int revision)> revise_prior;
  double revision_period = 0;  // > 0 with revise_prior
  bool discard_on_revision = false;  // "discard" instead of "reuse" (§III-C2)
};

struct TrialOptions {
  double time_limit = 1000;
  double tau_plus = 0.8;
  double accuracy_sigma = 1.0;
};

TrialResult run_trial(const DomainConfig& domain, const World& world,
                      const SceneSimulator& simulator, Robot& robot, const TrialOptions& options,
                      uint64_t seed, uint64_t trial, const TraceSink* trace = nullptr);

}  // namespace aspomdp
