// `aspomdp stats`: a paired t-test and Wilcoxon signed-rank test of two strategies on one
// metric, read back from a trials.csv, one test per sweep point as summary.json's "pairs"
// writes it (so a test can be asked of a run after the fact, for any two strategies).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace aspomdp {

struct PairedStatsQuery {
  std::string csv;              // a trials.csv written by `aspomdp run`
  std::string metric = "time";  // the column compared
  std::string pair;             // "A,B": the two strategies (differences are A - B)
};

// Every point's test, in point order, each with its "point_index". Rows where either strategy
// leaves the metric empty are not paired; a point with no pair left has no test. InputError for
// a file that is not a trials.csv, a column or strategy it does not have (with the closest
// name), a cell that is not a number, or a (point, trial, strategy) row given twice.
nlohmann::json paired_stats(const PairedStatsQuery& query);

}  // namespace aspomdp
