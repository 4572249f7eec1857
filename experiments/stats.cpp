#include "experiments/stats.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <utility>
#include <vector>

#include "core/base/input_error.hpp"
#include "core/base/statistics.hpp"
#include "core/base/text.hpp"
#include "experiments/files.hpp"
#include "experiments/metrics.hpp"
#include "experiments/outputs.hpp"

namespace aspomdp {

namespace {

std::vector<std::string> csv_cells(std::string_view line) {
  std::vector<std::string> cells;
  for_each_csv_cell(line, [&cells](size_t, std::string_view cell) { cells.emplace_back(cell); });
  return cells;
}

struct PairedValues {
  double a = std::nan(""), b = std::nan("");
  size_t row_a = 0, row_b = 0;  // the lines they came from (0: not yet)
};

// A cell of `column` at `row`: a finite number, or NaN when empty (a metric a trial does not
// define); the run writes no "nan" or "inf".
double metric_cell(const std::string& csv, const std::string& cell, const std::string& column,
                   size_t row) {
  if (cell.empty()) return std::nan("");
  double value = 0;
  const auto [end, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), value);
  if (ec != std::errc() || end != cell.data() + cell.size() || !std::isfinite(value)) {
    throw InputError(
        csv + ":" + std::to_string(row) + ": column \"" + column + "\" holds \"" + cell +
        "\", not a number (compare numeric columns: " + join(metric_names(), ", ") + ")");
  }
  return value;
}

// Point and trial index the pairs: whole numbers.
long index_cell(const std::string& csv, const std::string& cell, const std::string& column,
                size_t row) {
  unsigned long long value = 0;
  const auto [end, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), value);
  if (cell.empty() || ec != std::errc() || end != cell.data() + cell.size() ||
      value > static_cast<unsigned long long>(std::numeric_limits<long>::max())) {
    throw InputError(csv + ":" + std::to_string(row) + ": column \"" + column + "\" holds \"" +
                     cell + "\", not a whole number");
  }
  return static_cast<long>(value);
}

struct StatsColumns {
  size_t point, trial, strategy, metric, count;
  // The swept parameters' columns (between "seed" and "target_class") and their names.
  std::vector<std::pair<size_t, std::string>> axes;
};

std::vector<std::pair<size_t, std::string>> sweep_columns(const std::vector<std::string>& header) {
  std::vector<std::pair<size_t, std::string>> axes;
  const auto seed = std::find(header.begin(), header.end(), "seed");
  const auto outcome = std::find(seed, header.end(), "target_class");
  if (outcome == header.end()) return axes;  // not a file of `aspomdp run`: points stay indices
  for (auto i = seed + 1; i < outcome; ++i)
    axes.emplace_back(static_cast<size_t>(i - header.begin()), *i);
  return axes;
}

StatsColumns stats_columns(const std::string& csv, const std::vector<std::string>& header,
                           const std::string& metric) {
  auto column = [&](const std::string& name) {
    for (size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return i;
    }
    throw InputError(csv + ": no column \"" + name + "\"" + did_you_mean(name, header));
  };
  return {column("point"), column("trial"), column("strategy"),
          column(metric),  header.size(),   sweep_columns(header)};
}

// A swept parameter's cell as summary.json writes it: a number, or the text (a class set).
nlohmann::json axis_cell(const std::string& cell) {
  double value = 0;
  const auto [end, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), value);
  if (!cell.empty() && ec == std::errc() && end == cell.data() + cell.size()) return value;
  return cell;
}

// Every row's metric for strategies a and b by (point, trial); each strategy's row of a pair
// once. `names` receives every strategy the file holds.
std::map<std::pair<long, long>, PairedValues> read_pairs(std::istream& in, const std::string& csv,
                                                         const StatsColumns& column,
                                                         const std::string& metric,
                                                         const std::string& a, const std::string& b,
                                                         std::vector<std::string>& names,
                                                         std::map<long, nlohmann::json>& points) {
  std::string line;
  std::map<std::pair<long, long>, PairedValues> values;  // (point, trial) -> the pair
  size_t row = 1;
  while (std::getline(in, line)) {
    ++row;
    const std::vector<std::string> cells = csv_cells(line);
    if (cells.size() != column.count) {
      throw InputError(csv + ":" + std::to_string(row) + ": " + std::to_string(cells.size()) +
                       " cells, the header has " + std::to_string(column.count));
    }
    const std::string& s = cells[column.strategy];
    if (std::find(names.begin(), names.end(), s) == names.end()) names.push_back(s);
    if (s != a && s != b) continue;
    const double v = metric_cell(csv, cells[column.metric], metric, row);
    const long point = index_cell(csv, cells[column.point], "point", row);
    nlohmann::json& at = points[point];
    for (const auto& [axis, name] : column.axes) at[name] = axis_cell(cells[axis]);
    PairedValues& pair = values[{point, index_cell(csv, cells[column.trial], "trial", row)}];
    size_t& seen = s == a ? pair.row_a : pair.row_b;
    if (seen != 0) {
      throw InputError(csv + ":" + std::to_string(row) + ": point " + cells[column.point] +
                       ", trial " + cells[column.trial] + ", strategy " + s +
                       " again (first at line " + std::to_string(seen) + ")");
    }
    seen = row;
    (s == a ? pair.a : pair.b) = v;
  }
  return values;
}

// The pair's two names, A and B of "A,B".
std::pair<std::string, std::string> strategy_pair(const std::string& pair) {
  const size_t comma = pair.find(',');
  if (comma == std::string::npos)
    throw InputError("--pair " + pair + ": expected A,B (two strategy names)");
  std::pair<std::string, std::string> names{pair.substr(0, comma), pair.substr(comma + 1)};
  if (names.first == names.second)
    throw InputError("--pair " + pair + ": name two different strategies");
  return names;
}

// Each point's paired test of the values both strategies define.
nlohmann::json point_tests(const std::map<std::pair<long, long>, PairedValues>& values,
                           std::map<long, nlohmann::json>& points, const std::string& a,
                           const std::string& b, const std::string& metric) {
  nlohmann::json out = nlohmann::json::array();
  std::map<long, std::pair<std::vector<double>, std::vector<double>>> by_point;
  for (const auto& [key, v] : values) {
    if (std::isnan(v.a) || std::isnan(v.b)) continue;
    by_point[key.first].first.push_back(v.a);
    by_point[key.first].second.push_back(v.b);
  }
  for (const auto& [point, v] : by_point) {
    nlohmann::json at = points[point].is_null() ? nlohmann::json::object() : points[point];
    out.push_back(paired_test_json(at, a, b, metric, paired_test(v.first, v.second)));
    out.back()["point_index"] = point;
  }
  return out;
}

}  // namespace

nlohmann::json paired_stats(const PairedStatsQuery& query) {
  require_regular_file(query.csv);
  std::ifstream in(query.csv);
  if (!in) throw InputError(query.csv + ": cannot open file");
  std::string line;
  if (!std::getline(in, line)) throw InputError(query.csv + ": empty file");
  const StatsColumns columns = stats_columns(query.csv, csv_cells(line), query.metric);
  const auto [a, b] = strategy_pair(query.pair);
  std::vector<std::string> names;
  std::map<long, nlohmann::json> points;  // each point's swept values, as summary.json has them
  const auto values = read_pairs(in, query.csv, columns, query.metric, a, b, names, points);
  for (const std::string& name : {a, b}) {
    if (std::find(names.begin(), names.end(), name) == names.end()) {
      throw InputError(query.csv + ": no strategy \"" + name + "\"" + did_you_mean(name, names));
    }
  }
  return point_tests(values, points, a, b, query.metric);
}

}  // namespace aspomdp
