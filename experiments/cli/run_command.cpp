// `aspomdp run` (a paired sweep in parallel) and `aspomdp stats` (a paired test from a CSV).
#include <optional>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/statistics.hpp"
#include "core/text.hpp"
#include "experiments/cli/commands.hpp"
#include "experiments/experiment.hpp"

namespace aspomdp::cli {

namespace {

struct RunCli {
  std::string config;
  int trials = 0;
  int threads = 0;
  std::optional<uint64_t> seed;
  std::string out = "results";
  std::vector<std::string> sets;
  bool quiet = false;
};

int run_command(const RunCli& o) {
  ExperimentConfig config = load_experiment(o.config);
  if (o.trials > 0) config.trials = o.trials;
  if (o.seed) config.seed = *o.seed;
  for (const std::string& s : o.sets) apply_override(config, s);
  if (o.threads < 0) throw InputError("--threads " + std::to_string(o.threads) + ": must be >= 0");
  check_output_directory(config, o.out);  // fail before the run, not after it
  const OutputLock lock(o.out, config.name);
  RunOptions options;
  options.threads = o.threads;
  options.progress = !o.quiet;
  const ExperimentResult result = run_experiment(config, options);
  write_outputs(config, result, o.out);
  const size_t trials = result.rows.size();
  if (o.quiet) return 0;
  std::fprintf(stderr, "%s: %zu trial rows (%zu point%s x %d trials x %zu strategies) in %.2f s -> %s/%s/\n",
               config.name.c_str(), trials, result.points.size(), result.points.size() == 1 ? "" : "s",
               config.trials, config.strategies.size(),
               result.seconds, o.out.c_str(), config.name.c_str());
  return 0;
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

struct StatsCli {
  std::string csv;
  std::string metric = "time";
  std::string pair;
};

int stats_command(const StatsCli& o) {
  std::ifstream in(o.csv);
  if (!in) throw InputError(o.csv + ": cannot open file");
  std::string line;
  if (!std::getline(in, line)) throw InputError(o.csv + ": empty file");
  const std::vector<std::string> header = split_csv_line(line);
  auto column = [&](const std::string& name) {
    for (size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return i;
    }
    throw InputError(o.csv + ": no column \"" + name + "\"" + did_you_mean(name, header));
  };
  const size_t point_col = column("point"), trial_col = column("trial"), strategy_col = column("strategy");
  const size_t metric_col = column(o.metric);
  const size_t comma = o.pair.find(',');
  if (comma == std::string::npos) throw InputError("--pair " + o.pair + ": expected A,B (two strategy names)");
  const std::string a = o.pair.substr(0, comma), b = o.pair.substr(comma + 1);
  if (a == b) throw InputError("--pair " + o.pair + ": name two different strategies");
  // An empty cell is a value the metric does not define (NaN); anything else must be a number.
  auto number = [&](const std::string& cell, const std::string& name, size_t row) {
    if (cell.empty()) return std::nan("");
    double value = 0;
    const auto [end, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), value);
    if (ec != std::errc() || end != cell.data() + cell.size()) {
      throw InputError(o.csv + ":" + std::to_string(row) + ": column \"" + name + "\" holds \"" + cell +
                       "\", not a number (compare numeric columns: " + join(metric_names(), ", ") + ")");
    }
    return value;
  };
  // (point, trial) -> value for a and for b
  std::map<std::pair<long, long>, std::pair<double, double>> values;
  std::vector<std::string> names;
  size_t row = 1;
  while (std::getline(in, line)) {
    ++row;
    const std::vector<std::string> cells = split_csv_line(line);
    if (cells.size() != header.size()) {
      throw InputError(o.csv + ":" + std::to_string(row) + ": " + std::to_string(cells.size()) +
                       " cells, the header has " + std::to_string(header.size()));
    }
    const std::string& s = cells[strategy_col];
    if (std::find(names.begin(), names.end(), s) == names.end()) names.push_back(s);
    if (s != a && s != b) continue;
    const double v = number(cells[metric_col], o.metric, row);
    auto& slot = values.try_emplace({static_cast<long>(number(cells[point_col], "point", row)),
                                     static_cast<long>(number(cells[trial_col], "trial", row))},
                                    std::nan(""), std::nan("")).first->second;
    (s == a ? slot.first : slot.second) = v;
  }
  for (const std::string& name : {a, b}) {
    if (std::find(names.begin(), names.end(), name) == names.end()) {
      throw InputError(o.csv + ": no strategy \"" + name + "\"" + did_you_mean(name, names));
    }
  }
  nlohmann::json out = nlohmann::json::array();
  std::map<long, std::pair<std::vector<double>, std::vector<double>>> by_point;
  for (const auto& [key, v] : values) {
    if (std::isnan(v.first) || std::isnan(v.second)) continue;
    by_point[key.first].first.push_back(v.first);
    by_point[key.first].second.push_back(v.second);
  }
  for (const auto& [point, v] : by_point) {
    out.push_back(paired_test_json(point, a, b, o.metric, paired_test(v.first, v.second)));
  }
  std::cout << out.dump() << '\n';
  return 0;
}

}  // namespace

void add_run_commands(CLI::App& app, Runner& run) {
  auto o = std::make_shared<RunCli>();
  CLI::App* cmd = app.add_subcommand("run", "run a paired experiment (a sweep x strategies x trials) in parallel");
  cmd->add_option("config", o->config, "experiment file (e.g. configs/smoke.json)")->required();
  cmd->add_option("--trials", o->trials, "trials per sweep point (overrides the file)")->check(CLI::Range(1, max_trials));
  cmd->add_option("--threads", o->threads, "worker threads (0: all cores)")->capture_default_str();
  // CLI11 would read "-5" into an unsigned as 2^64 - 5; refuse a sign instead.
  cmd->add_option("--seed", o->seed, "master seed, 0 .. 2^64 - 1 (overrides the file)")
      ->check(CLI::Validator([](std::string& t) { return !t.empty() && t[0] == '-' ? "must be non-negative" : ""; },
                             "N >= 0"));
  cmd->add_option("--out", o->out, "output directory; files go to OUT/<experiment>/")->capture_default_str();
  cmd->add_option("--set", o->sets, "override a parameter: key=value (repeatable)");
  cmd->add_flag("--quiet", o->quiet, "print nothing but errors");
  cmd->callback([&run, o] { run = [o] { return run_command(*o); }; });

  app.add_subcommand("strategies", "list the registered strategies and their options (a markdown table)")
      ->callback([&run] { run = [] { std::cout << strategy_table_markdown(); return 0; }; });
  app.add_subcommand("parameters", "list the experiment parameters, where they apply and their defaults")
      ->callback([&run] { run = [] { std::cout << parameter_table_markdown(); return 0; }; });

  auto s = std::make_shared<StatsCli>();
  CLI::App* stats = app.add_subcommand("stats", "paired t-test and Wilcoxon signed-rank test from a trials.csv");
  stats->add_option("csv", s->csv, "trials.csv written by `aspomdp run`")->required();
  stats->add_option("--metric", s->metric, "column to compare")->capture_default_str();
  stats->add_option("--pair", s->pair, "A,B: the two strategies (differences are A - B)")->required();
  stats->callback([&run, s] { run = [s] { return stats_command(*s); }; });
}

}  // namespace aspomdp::cli
