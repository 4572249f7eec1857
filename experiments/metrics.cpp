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
      {.name = "time",
       .meaning = "simulation time of the search: travel, scenes and their operators (empty for "
                  "`asp_only`)",
       .unit = "time units",
       .value = search_time,
       .paired = true},
      {.name = "accuracy",
       .meaning =
           "exp(−d²/2σ²) of the reported cell's distance d; for an absent target 1 unless a cell "
           "was claimed; for `asp_only` the top-1 room hit",
       .unit = "0 to 1",
       .value = accuracy,
       .paired = true},
      {.name = "error_cells",
       .meaning =
           "Euclidean distance of the reported cell from the target's (empty for `asp_only`)",
       .unit = "cells",
       .value = error_cells,
       .paired = true},
      {.name = "found",
       .meaning = "the claimed cell is the target's",
       .unit = "0 or 1",
       .value = found},
      {.name = "claimed_present",
       .meaning = "a cell was claimed while the target was there, right cell or not",
       .unit = "0 or 1",
       .value = claimed_while_present},
      {.name = "top1_correct",
       .meaning =
           "the true room is the planning prior's first room (empty when the target is absent)",
       .unit = "0 or 1",
       .value = top1_correct},
      {.name = "top2_correct",
       .meaning = "the true room is the planning prior's first or second room",
       .unit = "0 or 1",
       .value = top2_correct},
      {.name = "scenes", .meaning = "scenes analysed", .unit = "scenes", .value = scenes},
      {.name = "existence_error",
       .meaning =
           "metareasoning approximations: mean \\|p(¬E \\| o) − exact Eq. 10\\| over the trial's "
           "observations (empty otherwise)",
       .unit = "probability",
       .value = existence_error},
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
