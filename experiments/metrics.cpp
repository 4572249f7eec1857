#include "experiments/metrics.hpp"

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "core/base/text.hpp"

namespace aspomdp {

namespace {

constexpr double undefined = std::numeric_limits<double>::quiet_NaN();

// A cell was claimed while the target was there (right cell or not).
bool claimed_present(const TrialResult& r) {
  return r.terminated_by == Termination::claimed && r.target_present;
}

// Search metrics are undefined for a room ranking without a search (asp_only); room-ranking
// metrics are undefined when the target is absent (it has no room).
double search_time(const TrialRecord& r) { return r.room_level_only ? undefined : r.result.time; }
double accuracy(const TrialRecord& r) { return r.result.accuracy; }
double error_cells(const TrialRecord& r) { return r.result.error_cells; }
double found(const TrialRecord& r) {
  if (r.room_level_only) return undefined;
  return claimed_present(r.result) && r.result.reported_cell == r.result.true_cell ? 1 : 0;
}
double claimed_while_present(const TrialRecord& r) {
  return r.room_level_only ? undefined : claimed_present(r.result) ? 1 : 0;
}
double top1_correct(const TrialRecord& r) { return r.true_room < 0 ? undefined : r.top1_correct; }
double top2_correct(const TrialRecord& r) { return r.true_room < 0 ? undefined : r.top2_correct; }
double scenes(const TrialRecord& r) { return r.room_level_only ? undefined : r.result.scenes; }
double existence_error(const TrialRecord& r) { return r.existence_error; }

}  // namespace

const std::vector<Metric>& metric_table() {
  static const std::vector<Metric> table = {
      {"time",
       "simulation time of the search: travel, scenes and their operators (empty for `asp_only`)",
       "time units", search_time, true},
      {"accuracy",
       "exp(−d²/2σ²) of the reported cell's distance d; for an absent target 1 unless a cell was "
       "claimed; for "
       "`asp_only` the top-1 room hit",
       "0 to 1", accuracy, true},
      {"error_cells",
       "Euclidean distance of the reported cell from the target's (empty for `asp_only`)", "cells",
       error_cells, true},
      {"found", "the claimed cell is the target's", "0 or 1", found},
      {"claimed_present", "a cell was claimed while the target was there, right cell or not",
       "0 or 1", claimed_while_present},
      {"top1_correct",
       "the true room is the planning prior's first room (empty when the target is absent)",
       "0 or 1", top1_correct},
      {"top2_correct", "the true room is the planning prior's first or second room", "0 or 1",
       top2_correct},
      {"scenes", "scenes analysed", "scenes", scenes},
      {"existence_error",
       "metareasoning approximations: mean \\|p(¬E \\| o) − exact Eq. 10\\| over the trial's "
       "observations (empty otherwise)",
       "probability", existence_error},
  };
  return table;
}

const std::vector<std::string>& metric_names() {
  static const std::vector<std::string> names = names_of(metric_table());
  return names;
}

const Metric& find_metric(std::string_view name) {
  return find_named(metric_table(), name, "metric");
}

std::string metric_table_markdown() {
  std::string out = "| metric | meaning | unit | paired |\n|---|---|---|---|\n";
  for (const Metric& m : metric_table()) {
    out += "| `" + m.name + "` | " + m.meaning + " | " + m.unit + " | " +
           (m.paired ? "yes" : "no") + " |\n";
  }
  return out;
}

std::string metric_table_json() {
  nlohmann::json table = nlohmann::json::array();
  for (const Metric& m : metric_table()) {
    table.push_back(
        {{"name", m.name}, {"meaning", m.meaning}, {"unit", m.unit}, {"paired", m.paired}});
  }
  return table.dump(1) + "\n";
}

}  // namespace aspomdp
