#include "sim/trial.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <queue>
#include <unordered_map>

namespace aspomdp {

const char* to_string(Termination t) {
  switch (t) {
    case Termination::claimed: return "claimed";
    case Termination::stopped: return "stopped";
    case Termination::time_limit: return "time_limit";
  }
  return "?";
}

namespace {

enum class EventKind { move_complete, scene_analysed, kb_revision, time_limit };

struct Event {
  double time;
  uint64_t sequence;  // scheduling order: breaks ties between equal times deterministically
  EventKind kind;
  int cell;
  bool present;
  friend bool operator>(const Event& a, const Event& b) {
    return a.time != b.time ? a.time > b.time : a.sequence > b.sequence;
  }
};

class EventQueue {
 public:
  void schedule(double time, EventKind kind, int cell = -1, bool present = false) {
    queue_.push({time, next_++, kind, cell, present});
  }
  Event pop() {
    Event e = queue_.top();
    queue_.pop();
    return e;
  }
  bool empty() const { return queue_.empty(); }

 private:
  std::priority_queue<Event, std::vector<Event>, std::greater<>> queue_;
  uint64_t next_ = 0;
};

std::vector<std::pair<int, double>> top_cells(const CellBelief& belief, int k) {
  std::vector<std::pair<int, double>> top;
  for (int c = 0; c < belief.size(); ++c) {
    const double p = belief.probability(c);
    if (static_cast<int>(top.size()) < k || p > top.back().second) {
      top.emplace_back(c, p);
      std::sort(top.begin(), top.end(), [](auto& a, auto& b) {
        return a.second != b.second ? a.second > b.second : a.first < b.first;
      });
      if (static_cast<int>(top.size()) > k) top.pop_back();
    }
  }
  return top;
}

}  // namespace

TrialResult run_trial(const DomainConfig& domain, const World& world,
                      const SceneSimulator& simulator, Robot& robot, const TrialOptions& options,
                      uint64_t seed, uint64_t trial, const TraceSink* trace) {
  const GridMap& map = domain.map;
  TrialResult result;
  result.target_present = world.target_present();
  result.true_cell = world.target_cell();

  EventQueue queue;
  int robot_cell = world.start_cell;
  double now = 0;
  std::vector<int> distances;
  std::unordered_map<int, uint64_t> visits;  // per viewpoint: keys the sensor's random stream

  auto emit = [&](const char* kind, int present) {
    if (trace == nullptr) return;
    TraceEvent e;
    e.time = now;
    e.kind = kind;
    e.cell = robot_cell;
    e.present = present;
    e.entropy = robot.belief.entropy();
    e.top = top_cells(robot.belief, 3);
    (*trace)(e);
  };
  // The belief decisions are made on: the robot's own, or the trust-factor merge of it.
  std::optional<CellBelief> merged;
  auto decision = [&]() -> const CellBelief& {
    if (!robot.decision_belief) return robot.belief;
    merged.emplace(robot.decision_belief(robot.belief));
    return *merged;
  };
  auto plan = [&] {
    const SearchContext context{map, decision(), robot.model, robot_cell, domain.move_time};
    const int viewpoint = robot.policy->next_scene(context);
    map.distances_from(robot_cell, distances);
    queue.schedule(now + distances[static_cast<size_t>(viewpoint)] * domain.move_time,
                   EventKind::move_complete, viewpoint);
  };

  queue.schedule(options.time_limit, EventKind::time_limit);
  if (robot.revise_prior && robot.revision_period > 0) {
    queue.schedule(robot.revision_period, EventKind::kb_revision);
  }
  plan();

  bool done = false;
  while (!done && !queue.empty()) {
    const Event event = queue.pop();
    now = event.time;
    ++result.events;
    switch (event.kind) {
      case EventKind::move_complete: {
        robot_cell = event.cell;
        emit("move_complete", -1);
        // Common random numbers: the noise of the v-th visit to a viewpoint is the same under
        // every strategy of this trial.
        Rng noise(seed, trial, Stream::sensor,
                  {static_cast<uint64_t>(event.cell), visits[event.cell]++});
        const SceneOutcome outcome = simulator.analyse(world, event.cell, noise);
        queue.schedule(now + outcome.time, EventKind::scene_analysed, event.cell, outcome.present);
        break;
      }
      case EventKind::scene_analysed: {
        ++result.scenes;
        const auto& fov = map.field_of_view(event.cell);
        const bool give_up = robot.stop_rule && robot.stop_rule(robot.belief, event.cell, event.present);
        robot.belief.observe_scene(fov, robot.model, event.present);  // Eq. (6)
        if (robot.on_scene) robot.on_scene(event.cell, event.present);
        emit("scene_analysed", event.present ? 1 : 0);
        const CellBelief& deciding = decision();
        const int mode = deciding.mode();
        if (deciding.probability(mode) > options.tau_plus) {
          result.terminated_by = Termination::claimed;
          result.reported_cell = mode;
          done = true;
        } else if (give_up) {
          result.terminated_by = Termination::stopped;
          result.reported_cell = -1;
          done = true;
        } else {
          plan();
        }
        break;
      }
      case EventKind::kb_revision: {
        ++result.revisions;
        if (auto prior = robot.revise_prior(now, result.revisions)) {
          if (robot.discard_on_revision) robot.belief.discard_observations();
          robot.belief.set_prior(*prior);  // Eq. (7)
        }
        emit("kb_revision", -1);
        queue.schedule(now + robot.revision_period, EventKind::kb_revision);
        break;
      }
      case EventKind::time_limit:
        result.terminated_by = Termination::time_limit;
        result.reported_cell = decision().mode();
        emit("time_limit", -1);
        done = true;
        break;
    }
  }
  result.time = std::min(now, options.time_limit);

  if (world.target_present()) {
    if (result.reported_cell >= 0) {
      result.error_cells = map.euclidean(result.reported_cell, result.true_cell);
      const double s = options.accuracy_sigma;
      result.accuracy = std::exp(-result.error_cells * result.error_cells / (2 * s * s));
    } else {
      // Declared absent while it was there: no location, no accuracy. The error is reported
      // as the map's diameter so that error CDFs count it as a miss.
      result.error_cells = map.diameter();
      result.accuracy = 0;
    }
  } else {
    // Right unless the robot claimed a cell. Running out of time means "the target is not
    // found" (§III-B), which is the truth here: the belief's mode is only a best guess at a
    // present target. Without this the baseline of Fig. 7 could never pass accuracy 0.5 with
    // half the targets absent, where the paper's reaches 0.85.
    const bool claimed = result.terminated_by == Termination::claimed;
    result.accuracy = claimed ? 0.0 : 1.0;
    result.error_cells = claimed ? map.diameter() : 0.0;
  }
  if (trace != nullptr) {
    TraceEvent e;
    e.time = result.time;
    e.kind = "end";
    e.cell = robot_cell;
    e.entropy = robot.belief.entropy();
    e.top = top_cells(robot.belief, 3);
    (*trace)(e);
  }
  return result;
}

}  // namespace aspomdp
