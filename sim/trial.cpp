#include "sim/trial.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <queue>
#include <stdexcept>
#include <unordered_map>

#include "core/base/stop.hpp"
#include "core/base/text.hpp"

namespace aspomdp {

const char* to_string(Termination t) {
  switch (t) {
    case Termination::claimed:
      return "claimed";
    case Termination::stopped:
      return "stopped";
    case Termination::time_limit:
      return "time_limit";
    case Termination::settled:
      return "settled";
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
  friend bool operator>(const Event& a, const Event& b) {
    return a.time != b.time ? a.time > b.time : a.sequence > b.sequence;
  }
};

class EventQueue {
 public:
  void schedule(double time, EventKind kind, int cell = -1) {
    queue_.push({time, next_++, kind, cell});
  }
  Event pop() {
    Event e = queue_.top();
    queue_.pop();
    return e;
  }
  bool empty() const { return queue_.empty(); }
  double next_time() const { return queue_.top().time; }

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

namespace {

// One trial's event loop: the world (truth, simulator) on one side, the agent on the other.
class TrialLoop {
 public:
  TrialLoop(const DomainConfig& domain, const World& world, const SceneSimulator& simulator,
            Agent& agent, uint64_t seed, uint64_t trial, const TraceSink* trace)
      : domain_(domain),
        world_(world),
        simulator_(simulator),
        agent_(agent),
        seed_(seed),
        trial_(trial),
        trace_(trace),
        robot_cell_(world.start_cell) {}

  TrialResult run(const TrialOptions& options, std::span<const double> shorter_limits = {},
                  std::vector<TrialSnapshot>* snapshots = nullptr) {
    refuse_endless(options.time_limit);
    result_.target_present = world_.target_present();
    result_.true_cell = world_.target_cell();
    queue_.schedule(options.time_limit, EventKind::time_limit);
    if (agent_.revision_period() > 0)
      queue_.schedule(agent_.revision_period(), EventKind::kb_revision);
    time_limit_ = options.time_limit;
    plan();
    bool done = false;
    while (!done && !queue_.empty()) {
      stop_if_asked();  // a long trial (a large map, a slow policy) still stops on a signal
      while (!shorter_limits.empty() && shorter_limits.front() <= queue_.next_time()) {
        snapshots->push_back(snapshot(shorter_limits.front()));
        shorter_limits = shorter_limits.subspan(1);
      }
      const Event event = queue_.pop();
      now_ = event.time;
      // A backstop: no sensible trial comes near this (the paper's take tens to hundreds).
      if (++result_.events > max_trial_events) {
        throw InputError(
            domain_.source + ": trial " + std::to_string(trial_) + " (seed " +
            std::to_string(seed_) + "): more than " + std::to_string(max_trial_events) +
            " events without ending; its time limit is too long for its move and scene times");
      }
      done = handle(event);
    }
    result_.time = std::min(now_, options.time_limit);
    return result_;
  }

  // What a run with this time limit reports: its limit's event would be handled now, before
  // any other at or after it.
  TrialSnapshot snapshot(double time_limit) const {
    TrialSnapshot s{time_limit, result_, agent_.existence_error()};
    ++s.result.events;
    s.result.terminated_by = Termination::time_limit;
    s.result.reported_cell = agent_.best_guess_unchanged();
    s.result.time = time_limit;
    return s;
  }

  // Every scene takes at least scene_time and every revision revision_period, so these ratios
  // bound a trial's work before it starts: past them a trial would run for minutes (the
  // paper's allows 5000 scenes, its trials take tens).
  void refuse_endless(double time_limit) const {
    constexpr double max_scenes = 1e5;
    const double scenes = time_limit / domain_.world.scene_time;
    if (scenes > max_scenes) {
      throw InputError(domain_.source + ": time_limit " + readable_number(time_limit) +
                       " / scene_time " + readable_number(domain_.world.scene_time) + " allows " +
                       readable_number(scenes) + " scenes a trial, more than the limit of 1e5");
    }
    const double period = agent_.revision_period();
    if (period > 0 && time_limit / period > max_scenes) {
      throw InputError(domain_.source + ": time_limit " + readable_number(time_limit) +
                       " / revision_period " + readable_number(period) +
                       " allows more than 1e5 KB revisions a trial");
    }
  }

  void emit(const char* kind, int present, double time, const TrialResult* result = nullptr) const {
    if (trace_ == nullptr) return;
    TraceEvent e;
    e.time = time;
    e.kind = kind;
    e.cell = robot_cell_;
    e.present = present;
    e.entropy = agent_.belief().entropy();
    e.top = top_cells(agent_.belief(), 3);
    e.committed = committed_;
    e.belief = &agent_.belief();
    e.p_absent = agent_.p_absent();
    e.tau_plus = agent_.tau_plus();
    e.result = result;
    (*trace_)(e);
  }

 private:
  void plan() {
    const int viewpoint = agent_.next_viewpoint(robot_cell_, time_limit_ - now_);
    queue_.schedule(now_ + domain_.map.distance(robot_cell_, viewpoint) * domain_.world.move_time,
                    EventKind::move_complete, viewpoint);
  }

  // True when the trial ends.
  bool handle(const Event& event) {
    switch (event.kind) {
      case EventKind::move_complete:
        arrive(event.cell);
        return false;
      case EventKind::scene_analysed:
        return analysed();
      case EventKind::kb_revision:
        revise();
        return false;
      case EventKind::time_limit:
        result_.terminated_by = Termination::time_limit;
        result_.reported_cell = agent_.best_guess();
        emit("time_limit", -1, now_);
        return true;
    }
    return true;
  }

  void arrive(int cell) {
    robot_cell_ = cell;
    emit("move_complete", -1, now_);
    // Common random numbers: the noise of the v-th visit to a viewpoint is the same under
    // every strategy of this trial.
    const uint64_t visit = visits_[cell]++;
    Rng noise(seed_, trial_, Stream::sensor, {static_cast<uint64_t>(cell), visit});
    const SceneOutcome outcome = simulator_.analyse(world_, cell, noise);
    analysing_ = {cell, outcome.present, {}};
    // Object recognition runs only for a robot that uses it (a KB reviser commits it).
    if (agent_.uses_recognitions()) {
      Rng recognition(seed_, trial_, Stream::recognition, {static_cast<uint64_t>(cell), visit});
      analysing_.recognised = simulator_.recognise(world_, cell, recognition);
    }
    queue_.schedule(now_ + outcome.time, EventKind::scene_analysed, cell);
  }

  bool analysed() {
    ++result_.scenes;
    const Agent::Verdict verdict = agent_.observe(analysing_);
    emit("scene_analysed", analysing_.present ? 1 : 0, now_);
    if (verdict == Agent::Verdict::claim) {
      result_.terminated_by = Termination::claimed;
      result_.reported_cell = agent_.claimed_cell();
      return true;
    }
    if (verdict == Agent::Verdict::give_up) {
      result_.terminated_by = Termination::stopped;
      result_.reported_cell = -1;
      return true;
    }
    if (verdict == Agent::Verdict::settle) {
      result_.terminated_by = Termination::settled;
      result_.reported_cell = agent_.best_guess();
      return true;
    }
    plan();
    return false;
  }

  void revise() {
    ++result_.revisions;
    agent_.revise(result_.revisions);
    if (trace_ != nullptr) committed_ = agent_.last_committed();  // for the trace only
    emit("kb_revision", -1, now_);
    committed_.clear();
    queue_.schedule(now_ + agent_.revision_period(), EventKind::kb_revision);
  }

  const DomainConfig& domain_;
  const World& world_;
  const SceneSimulator& simulator_;
  Agent& agent_;
  uint64_t seed_, trial_;
  const TraceSink* trace_;
  EventQueue queue_;
  TrialResult result_;
  int robot_cell_;
  double now_ = 0;
  double time_limit_ = 0;
  std::unordered_map<int, uint64_t> visits_;    // per viewpoint: keys the sensor's random streams
  std::vector<std::pair<int, int>> committed_;  // the revision being traced
  SceneReport analysing_;  // the scene under analysis (one at a time: the robot plans after each)
};

}  // namespace

TrialResult run_trial(const DomainConfig& domain, const World& world,
                      const SceneSimulator& simulator, Agent& agent, const TrialOptions& options,
                      uint64_t seed, uint64_t trial, const TraceSink* trace,
                      std::span<const double> shorter_limits,
                      std::vector<TrialSnapshot>* snapshots) {
  if (!shorter_limits.empty() &&
      (snapshots == nullptr || shorter_limits.back() >= options.time_limit))
    throw std::logic_error("run_trial: shorter limits need a snapshot list and must be shorter");
  TrialLoop loop(domain, world, simulator, agent, seed, trial, trace);
  loop.emit("start", -1, 0.0);  // where the robot stands and what it believes before it moves
  const size_t first = snapshots ? snapshots->size() : 0;
  TrialResult result = loop.run(options, shorter_limits, snapshots);
  score(domain.map, world, options.accuracy_sigma, result);
  if (snapshots) {
    for (size_t i = first; i < snapshots->size(); ++i)
      score(domain.map, world, options.accuracy_sigma, (*snapshots)[i].result);
  }
  loop.emit("end", -1, result.time, &result);
  return result;
}

std::optional<int> WorldInformant::room_of(int object, int revision) const {
  if (!world_.in_world(object)) return std::nullopt;
  const GridMap& map = domain_.map;
  const int room = map.room_of(world_.object_cell[static_cast<size_t>(object)]);
  Rng noise(seed_, trial_, Stream::revision,
            {static_cast<uint64_t>(revision), static_cast<uint64_t>(object), 1});
  if (map.rooms() < 2 || !noise.bernoulli(domain_.world.recognition.false_identity)) return room;
  const int other = static_cast<int>(noise.below(static_cast<uint64_t>(map.rooms() - 1)));
  return other >= room ? other + 1 : other;
}

void score(const GridMap& map, const World& world, double accuracy_sigma, TrialResult& result) {
  if (world.target_present()) {
    if (result.reported_cell >= 0) {
      result.error_cells = map.euclidean(result.reported_cell, result.true_cell);
      const double s = accuracy_sigma;
      result.accuracy = std::exp(-result.error_cells * result.error_cells / (2 * s * s));
    } else {
      // Declared absent while it was there: no location, no accuracy. The error is reported
      // as the map's diameter so that error CDFs count it as a miss.
      result.error_cells = map.diameter();
      result.accuracy = 0;
    }
    return;
  }
  // Right unless the robot claimed a cell. Running out of time means "the target is not
  // found" (§III-B), which is the truth here: the belief's mode is only a best guess at a
  // present target. Without this the baseline of Fig. 7 could never pass accuracy 0.5 with
  // half the targets absent, where the paper's reaches 0.85.
  const bool claimed = result.terminated_by == Termination::claimed;
  result.accuracy = claimed ? 0.0 : 1.0;
  result.error_cells = claimed ? map.diameter() : 0.0;
}

}  // namespace aspomdp
