// What a run writes: trials.csv from the column table, summary.json with statistics and
// paired tests, each file written whole and then renamed into place.
#include <cmath>
#include <fstream>

#include "core/statistics.hpp"
#include "experiments/experiment.hpp"

#include "aspomdp_revision.hpp"

namespace aspomdp {

using nlohmann::json;

const char* git_revision() { return ASPOMDP_GIT_REVISION; }

namespace {

void write_atomically(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path temporary = path.string() + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(temporary.string() + ": cannot write");
    out << text;
    if (!out) throw InputError(temporary.string() + ": write failed");
  }
  std::filesystem::rename(temporary, path);
}

json summary_json(const Summary& s) {
  return {{"n", s.n}, {"mean", s.mean}, {"std", s.std}, {"ci95", {s.ci_low, s.ci_high}}};
}

// A column whose text is a metric (empty where the strategy does not define it).
Column metric_column(const std::string& metric) {
  return {metric, [metric](const ExperimentRow& row) { return format_number(metric_value(row.record, metric)); }};
}

std::string csv_text(const std::vector<Column>& columns, const std::vector<ExperimentRow>& rows) {
  std::string csv;
  for (size_t c = 0; c < columns.size(); ++c) csv += (c ? "," : "") + columns[c].name;
  csv += "\n";
  for (const ExperimentRow& row : rows) {
    for (size_t c = 0; c < columns.size(); ++c) csv += (c ? "," : "") + columns[c].text(row);
    csv += "\n";
  }
  return csv;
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

// Per point and strategy every metric; paired tests for every two strategies.
void summarise_point(const ExperimentConfig& config, const ExperimentResult& result, size_t p, json& points,
                     json& pairs) {
  const size_t strategies = config.strategies.size(), trials = static_cast<size_t>(config.trials);
  const json point_values = point_values_json(config, result.points[p]);
  auto values = [&](size_t s, const std::string& metric) {
    std::vector<double> out;
    for (size_t t = 0; t < trials; ++t) out.push_back(metric_value(result.rows[(p * trials + t) * strategies + s].record, metric));
    return out;
  };
  json by_strategy = json::object();
  for (size_t s = 0; s < strategies; ++s) {
    json metrics = json::object();
    for (const std::string& metric : metric_names()) {
      std::vector<double> v = values(s, metric);
      std::erase_if(v, [](double x) { return std::isnan(x); });
      metrics[metric] = summary_json(summarize(v));
    }
    by_strategy[config.strategies[s].name] = metrics;
  }
  points.push_back({{"point", point_values}, {"strategies", by_strategy}});
  for (size_t a = 0; a < strategies; ++a) {
    for (size_t b = a + 1; b < strategies; ++b) {
      for (const std::string metric : {"time", "accuracy", "error_cells"}) {
        std::vector<double> va = values(a, metric), vb = values(b, metric), x, y;
        for (size_t t = 0; t < trials; ++t) {
          if (!std::isnan(va[t]) && !std::isnan(vb[t])) {
            x.push_back(va[t]);
            y.push_back(vb[t]);
          }
        }
        if (x.empty()) continue;
        pairs.push_back(paired_test_json(point_values, config.strategies[a].name, config.strategies[b].name, metric,
                                         paired_test(x, y)));
      }
    }
  }
}

}  // namespace

std::vector<Column> trial_columns(const ExperimentConfig& config, const ExperimentResult& result) {
  const std::string seed = std::to_string(config.seed);
  std::vector<Column> columns = {
      {"experiment", [&config](const ExperimentRow&) { return config.name; }},
      {"point", [](const ExperimentRow& row) { return std::to_string(row.point); }},
      {"trial", [](const ExperimentRow& row) { return std::to_string(row.trial); }},
      {"strategy", [&config](const ExperimentRow& row) { return config.strategies[static_cast<size_t>(row.strategy)].name; }},
      {"seed", [seed](const ExperimentRow&) { return seed; }},
  };
  for (size_t a = 0; a < config.sweep.size(); ++a) {
    columns.push_back({config.sweep[a].parameter, [&config, &result, a](const ExperimentRow& row) {
                         return axis_value_text(config.sweep[a], result.points[static_cast<size_t>(row.point)].values[a]);
                       }});
  }
  const std::vector<Column> outcome = {
      {"target_class",
       [&result](const ExperimentRow& row) { return result.class_names[static_cast<size_t>(row.record.world.target_class)]; }},
      {"target_present", [](const ExperimentRow& row) { return std::string(row.record.result.target_present ? "1" : "0"); }},
      {"true_room",
       [&result](const ExperimentRow& row) {
         const int room = row.record.true_room;
         return room >= 0 ? result.room_names[static_cast<size_t>(room)] : std::string();
       }},
      {"true_cell", [](const ExperimentRow& row) { return std::to_string(row.record.result.true_cell); }},
      {"reported_cell", [](const ExperimentRow& row) { return std::to_string(row.record.result.reported_cell); }},
      {"error_cells", [](const ExperimentRow& row) { return format_number(row.record.result.error_cells); }},
      {"accuracy", [](const ExperimentRow& row) { return format_number(row.record.result.accuracy); }},
      metric_column("time"),
      {"terminated_by", [](const ExperimentRow& row) { return std::string(to_string(row.record.result.terminated_by)); }},
      metric_column("scenes"),
      {"events", [](const ExperimentRow& row) { return std::to_string(row.record.result.events); }},
      {"revisions", [](const ExperimentRow& row) { return std::to_string(row.record.result.revisions); }},
      metric_column("found"),
      metric_column("claimed_present"),
      metric_column("top1_correct"),
      metric_column("top2_correct"),
      {"existence_error", [](const ExperimentRow& row) { return format_number(row.record.existence_error); }},
  };
  columns.insert(columns.end(), outcome.begin(), outcome.end());
  return columns;
}

json paired_test_json(const json& point, const std::string& a, const std::string& b,
                      const std::string& metric, const PairedTest& test) {
  return {{"point", point}, {"a", a}, {"b", b}, {"metric", metric}, {"n", test.n},
          {"mean_diff", test.mean_diff}, {"ci95", {test.ci_low, test.ci_high}}, {"t", test.t},
          {"p_t", test.p_t}, {"wilcoxon_w", test.wilcoxon_w}, {"p_wilcoxon", test.p_wilcoxon}};
}

void check_output_directory(const ExperimentConfig& config, const std::filesystem::path& directory) {
  const std::filesystem::path dir = directory / config.name;
  // The folders this check creates, deepest last: it removes them again, so that a run refused
  // later (a missing domain file, say) leaves no empty output folder behind.
  std::vector<std::filesystem::path> created;
  for (std::filesystem::path p = dir; !p.empty() && !std::filesystem::exists(p); p = p.parent_path()) {
    created.insert(created.begin(), p);
    if (p == p.parent_path()) break;
  }
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) throw InputError(dir.string() + ": cannot create the output directory: " + error.message());
  const std::filesystem::path probe = dir / ".write_test";
  const bool writable = static_cast<bool>(std::ofstream(probe));
  std::filesystem::remove(probe, error);
  for (auto p = created.rbegin(); p != created.rend(); ++p) std::filesystem::remove(*p, error);
  if (!writable) throw InputError(dir.string() + ": the output directory is not writable");
}

void write_outputs(const ExperimentConfig& config, const ExperimentResult& result,
                   const std::filesystem::path& directory) {
  check_output_directory(config, directory);
  const std::filesystem::path dir = directory / config.name;
  std::filesystem::create_directories(dir);
  const std::string csv = csv_text(trial_columns(config, result), result.rows);
  json points = json::array(), pairs = json::array();
  for (size_t p = 0; p < result.points.size(); ++p) summarise_point(config, result, p, points, pairs);
  json summary = {{"experiment", config.name},
                  {"config", config.document},
                  {"settings", config.settings},
                  {"trials", config.trials},
                  {"seed", config.seed},
                  {"git_revision", git_revision()},
                  {"points", points},
                  {"pairs", pairs}};
  write_atomically(dir / "trials.csv", csv);
  write_atomically(dir / "summary.json", summary.dump(1) + "\n");
}

}  // namespace aspomdp
