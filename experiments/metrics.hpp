// The metrics of a trial, as one table: a row gives a metric's name (its trials.csv column and
// its key in summary.json), what it means, its unit, how it is read from a trial record, and
// whether summary.json pairs strategies on it. trials.csv, summary.json, `--until`,
// `aspomdp stats`, `aspomdp metrics`, the Python module and scripts/claims.py all read it:
// adding a metric is adding a row.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "experiments/trial_runner.hpp"

namespace aspomdp {

struct Metric {
  std::string name;
  std::string meaning;
  std::string unit;
  double (*value)(const TrialRecord& record);  // NaN where the record's strategy does not define it
  bool paired = false;  // summary.json's paired tests between every two strategies
};

// In the order summary.json lists the paired tests of a pair of strategies.
const std::vector<Metric>& metric_table();
const std::vector<std::string>& metric_names();
// Throws InputError "unknown metric "x" (did you mean ...); known: ...".
const Metric& find_metric(std::string_view name);
inline double metric_value(const TrialRecord& record, std::string_view metric) {
  return find_metric(metric).value(record);
}

// The table as docs/experiments.md shows it (`aspomdp metrics`), and as JSON (`aspomdp metrics
// --json`, read by the Python module and scripts/claims.py).
std::string metric_table_markdown();
std::string metric_table_json();

}  // namespace aspomdp
