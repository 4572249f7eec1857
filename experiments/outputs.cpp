#include "experiments/outputs.hpp"

#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <memory>

#include "aspomdp_revision.hpp"
#include "core/base/text.hpp"
#include "experiments/files.hpp"
#include "experiments/metrics.hpp"

namespace aspomdp {

using nlohmann::json;

const char* git_revision() { return ASPOMDP_GIT_REVISION; }

namespace {

// A metric no trial defined (existence_error of a strategy without metareasoning) has no
// mean: null, not a 0 that reads as a measurement.
json summary_json(const Summary& s) {
  if (s.n == 0) return {{"n", 0}, {"mean", nullptr}, {"std", nullptr}, {"ci95", nullptr}};
  return {{"n", s.n}, {"mean", s.mean}, {"std", s.std}, {"ci95", {s.ci_low, s.ci_high}}};
}

// A metric's column: its value in shortest round-trip form, empty where it is not defined.
Column metric_column(const Metric& metric) {
  return {metric.name,
          [&metric](const ExperimentRow& row) { return format_number(metric.value(row.record)); }};
}

json point_values_json(const ExperimentConfig& config, const PointSettings& point) {
  json values = json::object();
  for (size_t a = 0; a < config.sweep.size(); ++a) {
    const SweepAxis& axis = config.sweep[a];
    if (axis.class_sets.empty()) {
      values[axis.parameter] = point.values[a];
    } else {
      values[axis.parameter] = axis_value_text(axis, point.values[a]);
    }
  }
  return values;
}

}  // namespace

std::string csv_header(const std::vector<Column>& columns) {
  std::string line;
  for (size_t c = 0; c < columns.size(); ++c) line += (c ? "," : "") + columns[c].name;
  return line;
}

std::string csv_line(const std::vector<Column>& columns, const ExperimentRow& row) {
  std::string line;
  for (size_t c = 0; c < columns.size(); ++c) line += (c ? "," : "") + columns[c].text(row);
  return line;
}

SummaryBuilder::SummaryBuilder(const ExperimentConfig& config, const std::vector<Column>& columns,
                               const Metric& metric)
    : config_(config), metric_(metric), values_(config.strategies.size()) {
  auto column = [&columns](const std::string& name) {
    for (size_t c = 0; c < columns.size(); ++c) {
      if (columns[c].name == name) return c;
    }
    throw std::logic_error("trials.csv has no column " + name);
  };
  point_column_ = column("point");
  strategy_column_ = column("strategy");
  metric_column_ = column(metric.name);
  for (size_t s = 0; s < config.strategies.size(); ++s)
    strategy_index_[config.strategies[s].name] = s;
}

// The cells of a row are its text: metrics are written in shortest round-trip form, so the
// numbers read back are the numbers the trial produced, and a summary built from shards or
// chunks equals one built from the rows in memory.
void SummaryBuilder::add_line(std::string_view line) {
  std::string_view point_cell, strategy_cell, value_cell;
  for_each_csv_cell(line, [&](size_t index, std::string_view cell) {
    if (index == point_column_) point_cell = cell;
    if (index == strategy_column_) strategy_cell = cell;
    if (index == metric_column_) value_cell = cell;
  });
  long point = -1;
  std::from_chars(point_cell.data(), point_cell.data() + point_cell.size(), point);
  if (point != current_point_) {
    if (current_point_ >= 0) flush_point();
    if (point != current_point_ + 1) throw std::logic_error("trials rows out of point order");
    current_point_ = point;
  }
  const auto strategy = strategy_index_.find(std::string(strategy_cell));
  if (strategy == strategy_index_.end()) throw std::logic_error("a row of an unknown strategy");
  double value = std::nan("");
  if (!value_cell.empty())
    std::from_chars(value_cell.data(), value_cell.data() + value_cell.size(), value);
  values_[strategy->second].push_back(value);
}

// The point's summary of the metric per strategy, and its paired tests for every two
// strategies when the metric is one that summary.json pairs.
void SummaryBuilder::flush_point() {
  const size_t strategies = config_.strategies.size();
  std::vector<json>& summaries = summaries_.emplace_back();
  for (size_t s = 0; s < strategies; ++s) {
    std::vector<double> v = values_[s];
    std::erase_if(v, [](double x) { return std::isnan(x); });
    summaries.push_back(summary_json(summarize(v)));
  }
  std::vector<json>& pairs = pairs_.emplace_back();
  const bool pairs_wanted = metric_.paired;
  const json point = point_values_json(config_, points_->at(static_cast<size_t>(current_point_)));
  for (size_t a = 0; a < strategies; ++a) {
    for (size_t b = a + 1; b < strategies; ++b) {
      std::vector<double> x, y;
      for (size_t t = 0; pairs_wanted && t < values_[a].size() && t < values_[b].size(); ++t) {
        if (!std::isnan(values_[a][t]) && !std::isnan(values_[b][t])) {
          x.push_back(values_[a][t]);
          y.push_back(values_[b][t]);
        }
      }
      pairs.push_back(x.empty() ? json()
                                : paired_test_json(point, config_.strategies[a].name,
                                                   config_.strategies[b].name, metric_.name,
                                                   paired_test(x, y)));
    }
  }
  for (auto& v : values_) v.clear();
}

void SummaryBuilder::finish(const std::vector<PointSettings>& points) {
  points_ = &points;
  if (current_point_ >= 0) flush_point();
  current_point_ = -1;
  // The next metric's pass must not find this one's rows still held.
  for (auto& v : values_) std::vector<double>().swap(v);
}

// summary.json from the rows in one pass: memory holds the metrics of one point.
json build_summary(const ExperimentConfig& config, const ExperimentResult& layout,
                   const std::vector<Column>& columns, const LineSource& lines,
                   const std::function<void(std::string_view)>& also) {
  const std::vector<Metric>& metrics = metric_table();
  std::vector<std::unique_ptr<SummaryBuilder>> builders;
  for (const Metric& metric : metrics) {
    builders.emplace_back(std::make_unique<SummaryBuilder>(config, columns, metric));
    builders.back()->set_points(layout.points);
  }
  lines([&](std::string_view line) {
    if (also) also(line);
    for (auto& builder : builders) builder->add_line(line);
  });
  for (auto& builder : builders) builder->finish(layout.points);
  json points = json::array(), pairs = json::array();
  const size_t strategies = config.strategies.size();
  for (size_t p = 0; p < layout.points.size(); ++p) {
    json by_strategy = json::object();
    for (size_t s = 0; s < strategies; ++s) {
      json summaries = json::object();
      for (size_t m = 0; m < metrics.size(); ++m)
        summaries[metrics[m].name] = builders[m]->summaries().at(p).at(s);
      by_strategy[config.strategies[s].name] = summaries;
    }
    points.push_back(
        {{"point", point_values_json(config, layout.points[p])}, {"strategies", by_strategy}});
    for (size_t k = 0; k < strategies * (strategies - 1) / 2; ++k) {
      for (size_t m = 0; m < metrics.size(); ++m) {
        const json& pair = builders[m]->pairs().at(p).at(k);
        if (!pair.is_null()) pairs.push_back(pair);
      }
    }
  }
  return {{"experiment", config.name},
          {"config", config.document},
          {"settings", config.settings},
          {"trials", config.trials},
          {"seed", config.seed},
          {"git_revision", git_revision()},
          {"points", points},
          {"pairs", pairs}};
}

namespace {

// Which row it is: the run, the sweep point, the trial, the strategy, the seed.
std::vector<Column> identity_columns(const ExperimentConfig& config) {
  const std::string seed = std::to_string(config.seed);
  return {
      {"experiment", [&config](const ExperimentRow&) { return config.name; }},
      {"point", [](const ExperimentRow& row) { return std::to_string(row.point); }},
      {"trial", [](const ExperimentRow& row) { return std::to_string(row.trial); }},
      {"strategy",
       [&config](const ExperimentRow& row) {
         return config.strategies[static_cast<size_t>(row.strategy)].name;
       }},
      {"seed", [seed](const ExperimentRow&) { return seed; }},
  };
}

// The truth of the trial and what the search made of it; a name of the metric table is that
// metric's column.
std::vector<Column> outcome_columns(const ExperimentResult& result) {
  const auto metric = [](const char* name) { return metric_column(find_metric(name)); };
  return {
      {"target_class",
       [&result](const ExperimentRow& row) {
         return result.class_names[static_cast<size_t>(row.record.world.target_class)];
       }},
      {"target_present",
       [](const ExperimentRow& row) {
         return std::string(row.record.result.target_present ? "1" : "0");
       }},
      {"true_room",
       [&result](const ExperimentRow& row) {
         const int room = row.record.true_room;
         return room >= 0 ? result.room_names[static_cast<size_t>(room)] : std::string();
       }},
      {"true_cell",
       [](const ExperimentRow& row) { return std::to_string(row.record.result.true_cell); }},
      {"reported_cell",
       [](const ExperimentRow& row) { return std::to_string(row.record.result.reported_cell); }},
      metric("error_cells"),
      metric("accuracy"),
      metric("time"),
      {"terminated_by",
       [](const ExperimentRow& row) {
         return std::string(to_string(row.record.result.terminated_by));
       }},
      metric("scenes"),
      {"events", [](const ExperimentRow& row) { return std::to_string(row.record.result.events); }},
      {"revisions",
       [](const ExperimentRow& row) { return std::to_string(row.record.result.revisions); }},
      metric("found"),
      metric("claimed_present"),
      metric("top1_correct"),
      metric("top2_correct"),
      metric("existence_error"),
  };
}

}  // namespace

std::vector<Column> trial_columns(const ExperimentConfig& config, const ExperimentResult& result) {
  std::vector<Column> columns = identity_columns(config);
  for (size_t a = 0; a < config.sweep.size(); ++a) {
    columns.push_back({config.sweep[a].parameter, [&config, &result, a](const ExperimentRow& row) {
                         return axis_value_text(
                             config.sweep[a],
                             result.points[static_cast<size_t>(row.point)].values[a]);
                       }});
  }
  const std::vector<Column> outcome = outcome_columns(result);
  columns.insert(columns.end(), outcome.begin(), outcome.end());
  for (const Metric& m : metric_table()) {
    if (std::none_of(outcome.begin(), outcome.end(),
                     [&m](const Column& c) { return c.name == m.name; })) {
      columns.push_back(metric_column(m));
    }
  }
  return columns;
}

json paired_test_json(const json& point, const std::string& a, const std::string& b,
                      const std::string& metric, const PairedTest& test) {
  if (test.n == 0) {
    return {{"point", point},
            {"a", a},
            {"b", b},
            {"metric", metric},
            {"n", 0},
            {"mean_diff", nullptr},
            {"ci95", nullptr},
            {"t", nullptr},
            {"p_t", nullptr},
            {"wilcoxon_w", nullptr},
            {"p_wilcoxon", nullptr}};
  }
  return {{"point", point},
          {"a", a},
          {"b", b},
          {"metric", metric},
          {"n", test.n},
          {"mean_diff", test.mean_diff},
          {"ci95", {test.ci_low, test.ci_high}},
          {"t", test.t},
          {"p_t", test.p_t},
          {"wilcoxon_w", test.wilcoxon_w},
          {"p_wilcoxon", test.p_wilcoxon}};
}

namespace {

// The entries of the old result folder `dir` that the new one keeps: all but the files a commit
// writes and the `consumed` ones.
std::vector<std::string> carried_entries(const std::filesystem::path& dir,
                                         const std::vector<std::string>& consumed) {
  std::vector<std::string> carried;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    const bool ours = name == "trials.csv" || name == "summary.json" || name == "run.json";
    if (!ours && std::find(consumed.begin(), consumed.end(), name) == consumed.end())
      carried.push_back(name);
  }
  std::sort(carried.begin(), carried.end());
  return carried;
}

}  // namespace

void commit_results(const ExperimentConfig& config, const ExperimentResult& layout,
                    const LineSource& lines, const std::filesystem::path& directory,
                    const RunInfo& run_info, const std::vector<std::string>& consumed) {
  check_output_directory(directory, config.name);
  const std::filesystem::path dir = directory / config.name;
  const std::filesystem::path fresh = fresh_folder(directory, config.name);
  std::error_code ec;
  if (!std::filesystem::create_directory(fresh, ec)) {
    throw InputError(fresh.string() +
                     ": cannot create the folder for the new results: " + ec.message());
  }
  std::vector<std::string> carried;
  try {
    const std::vector<Column> columns = trial_columns(config, layout);
    DurableFile csv(fresh / "trials.csv");
    csv.write(csv_header(columns) + "\n");
    const json summary =
        build_summary(config, layout, columns, lines, [&csv](std::string_view line) {
          csv.write(line);
          csv.write("\n");
        });
    csv.close();
    write_durably(fresh / "summary.json", summary.dump(1) + "\n");
    if (run_info) write_durably(fresh / "run.json", run_info().dump(1) + "\n");
    // A rerun deletes nothing it did not write: the rest of the old folder moves over.
    for (const std::string& name : carried_entries(dir, consumed)) {
      if (::rename((dir / name).c_str(), (fresh / name).c_str()) != 0)
        fail_io(dir / name, "cannot carry it over to the new results");
      carried.push_back(name);
    }
    sync_directory(fresh);
    swap_in(fresh, dir);
  } catch (...) {
    for (const std::string& name : carried) ::rename((fresh / name).c_str(), (dir / name).c_str());
    std::filesystem::remove_all(fresh, ec);  // the old result stays as it was
    throw;
  }
}

void write_outputs(const ExperimentConfig& config, const ExperimentResult& result,
                   const std::filesystem::path& directory) {
  const std::vector<Column> columns = trial_columns(config, result);
  commit_results(config, result,
                 [&](const std::function<void(std::string_view)>& line) {
                   for (const ExperimentRow& row : result.rows) line(csv_line(columns, row));
                 },
                 directory, nullptr, {});
}

}  // namespace aspomdp
