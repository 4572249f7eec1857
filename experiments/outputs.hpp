// What a run writes: trials.csv, one row per point x trial x strategy, from a table of columns;
// summary.json built from those rows (so a summary from chunks, shards or ranks equals one from
// memory), with per-strategy statistics and paired tests of every metric the metric table
// pairs; and the commit that swaps a complete result folder in (experiments/files.hpp).
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "core/base/statistics.hpp"
#include "experiments/experiment.hpp"

namespace aspomdp {

// One column of trials.csv (and of any table built from the rows): its name, and its text for
// a row ("" where the row's strategy does not define it).
struct Column {
  std::string name;
  std::function<std::string(const ExperimentRow& row)> text;
};
// The columns in order: identity, one per sweep axis, the truth, the outcome; every metric of
// the metric table is a column (one not placed among the outcome's comes last).
std::vector<Column> trial_columns(const ExperimentConfig& config, const ExperimentResult& result);

std::string csv_header(const std::vector<Column>& columns);
std::string csv_line(const std::vector<Column>& columns, const ExperimentRow& row);  // no newline

// Calls `cell(index, text)` for each cell of a trials.csv line, in order; an empty line has
// none. No cell the run writes holds a comma or a quote, so every comma ends a cell. The one
// reader of those lines: summary.json's builder and `aspomdp stats` read them alike.
template <class F>
void for_each_csv_cell(std::string_view line, F&& cell) {
  if (line.empty()) return;
  size_t start = 0;
  for (size_t index = 0;; ++index) {
    const size_t comma = line.find(',', start);
    cell(index, line.substr(start, comma == std::string_view::npos ? comma : comma - start));
    if (comma == std::string_view::npos) return;
    start = comma + 1;
  }
}

// Calls its argument once per trials.csv row, in order.
using LineSource = std::function<void(const std::function<void(std::string_view)>&)>;

// One metric's part of summary.json from trials.csv rows given in order (point-major): per
// point, its summary per strategy and its paired tests. Memory: that metric of one point.
class SummaryBuilder {
 public:
  SummaryBuilder(const ExperimentConfig& config, const std::vector<Column>& columns,
                 const Metric& metric);
  void set_points(const std::vector<PointSettings>& points) { points_ = &points; }
  void add_line(std::string_view line);
  void finish(const std::vector<PointSettings>& points);
  const std::vector<std::vector<nlohmann::json>>& summaries() const {
    return summaries_;
  }  // [point][strategy]
  const std::vector<std::vector<nlohmann::json>>& pairs() const {
    return pairs_;
  }  // [point][a<b], null: none

 private:
  void flush_point();
  const ExperimentConfig& config_;
  const Metric& metric_;
  const std::vector<PointSettings>* points_ = nullptr;
  size_t point_column_ = 0, strategy_column_ = 0, metric_column_ = 0;
  std::map<std::string, size_t> strategy_index_;
  std::vector<std::vector<double>> values_;  // [strategy][row of the point]
  long current_point_ = -1;
  std::vector<std::vector<nlohmann::json>> summaries_, pairs_;
};

// summary.json from the rows, in one pass over them (`also` sees every line of it, so the CSV
// is written in the same read).
nlohmann::json build_summary(const ExperimentConfig& config, const ExperimentResult& layout,
                             const std::vector<Column>& columns, const LineSource& lines,
                             const std::function<void(std::string_view)>& also);

// One paired comparison as summary.json's "pairs" and `aspomdp stats` print it.
nlohmann::json paired_test_json(const nlohmann::json& point, const std::string& a,
                                const std::string& b, const std::string& metric,
                                const PairedTest& test);

// Writes trials.csv (header + lines), summary.json and, unless `run_info` is empty, run.json
// (made when the other two are written, so it can say what writing them cost) into a fresh
// folder and swaps it in for directory/<experiment>. Everything else in the old folder (a
// merge's shards, the user's notes or figures) moves into the new one, but for the `consumed`
// entries the result was made from (a plain run's checkpoint), which go with the old result.
using RunInfo = std::function<nlohmann::json()>;
void commit_results(const ExperimentConfig& config, const ExperimentResult& layout,
                    const LineSource& lines, const std::filesystem::path& directory,
                    const RunInfo& run_info, const std::vector<std::string>& consumed);
// The rows of a run held in memory (run_experiment), committed as above without run.json.
void write_outputs(const ExperimentConfig& config, const ExperimentResult& result,
                   const std::filesystem::path& directory);

// The git revision this binary was built from; "-dirty" marks uncommitted changes.
const char* git_revision();

}  // namespace aspomdp
