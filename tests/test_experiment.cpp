// Paired experiments end to end: thread-count invariance, a golden summary, bad input.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "core/base/text.hpp"
#include "experiments/experiment.hpp"
#include "experiments/files.hpp"
#include "experiments/outputs.hpp"
#include "experiments/pipeline/until.hpp"
#include "experiments/progress.hpp"
#include "tests/test_support.hpp"

namespace aspomdp {
namespace {

std::string read(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

ExperimentConfig smoke() { return load_experiment(testing::source_dir() / "configs/smoke.json"); }

TEST(Experiment, ByteIdenticalForOneAndTwoThreads) {
  const ExperimentConfig config = smoke();
  const auto one = testing::temp_dir("threads_1"), two = testing::temp_dir("threads_2");
  write_outputs(config, run_experiment(config, {1, false}), one);
  write_outputs(config, run_experiment(config, {2, false}), two);
  const std::string csv = read(one / "smoke/trials.csv");
  EXPECT_EQ(csv, read(two / "smoke/trials.csv"));
  EXPECT_EQ(read(one / "smoke/summary.json"), read(two / "smoke/summary.json"));
  // 2 points x 6 trials x 12 strategies rows, plus the header.
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 2 * 6 * 12 + 1);
}

// The search policies keep the run independent of the thread count too (POUCT draws from the
// trial's own stream; the correlated looks keep their state per robot).
TEST(Experiment, SearchPoliciesAreByteIdenticalForOneAndTwoThreads) {
  const std::string text = R"({
    "experiment": "policies", "domain": "domain_paper.json", "trials": 8, "seed": 5,
    "strategies": [
      {"name": "lookahead", "strategy": "pomdp_only", "policy": "lookahead", "horizon": 3, "width": 5},
      {"name": "kernel", "strategy": "asp_pomdp", "policy": "kernel"},
      {"name": "one_step", "strategy": "asp_pomdp"},
      {"name": "pouct", "strategy": "asp_pomdp", "policy": "pouct", "simulations": 40, "metareasoning": "sampling"},
      {"name": "correlated", "strategy": "asp_pomdp", "looks": "correlated"}],
    "settings": {"knowledge": 0.4, "time_limit": 200}})";
  const ExperimentConfig config = parse_experiment(nlohmann::json::parse(text), "policies.json",
                                                   testing::source_dir() / "configs");
  const auto one = testing::temp_dir("policies_1"), two = testing::temp_dir("policies_2");
  write_outputs(config, run_experiment(config, {1, false}), one);
  write_outputs(config, run_experiment(config, {2, false}), two);
  const std::string csv = read(one / "policies/trials.csv");
  EXPECT_EQ(csv, read(two / "policies/trials.csv"));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 8 * 5 + 1);
}

// The summary's statistics against the committed expected file. Regenerate after a deliberate
// change with ASPOMDP_UPDATE_GOLDEN=1 (then review the diff before committing it).
TEST(Experiment, SmokeSummaryMatchesTheGoldenFile) {
  const ExperimentConfig config = smoke();
  const auto dir = testing::temp_dir("golden");
  write_outputs(config, run_experiment(config, {2, false}), dir);
  nlohmann::json summary = nlohmann::json::parse(read(dir / "smoke/summary.json"));
  const nlohmann::json actual = {{"points", summary["points"]}, {"pairs", summary["pairs"]}};
  const auto golden_path = testing::source_dir() / "tests/golden/smoke_summary.json";
  if (std::getenv("ASPOMDP_UPDATE_GOLDEN") != nullptr) {
    std::filesystem::create_directories(golden_path.parent_path());
    std::ofstream(golden_path) << actual.dump(1) << '\n';
    GTEST_SKIP() << "golden file rewritten: " << golden_path;
  }
  ASSERT_TRUE(std::filesystem::exists(golden_path))
      << "missing " << golden_path << " (run with ASPOMDP_UPDATE_GOLDEN=1)";
  const nlohmann::json expected = nlohmann::json::parse(read(golden_path));
  const nlohmann::json patch = nlohmann::json::diff(expected, actual);
  EXPECT_TRUE(patch.empty()) << "summary differs from " << golden_path << ":\n"
                             << patch.dump(1).substr(0, 3000);
}

TEST(Experiment, SummaryHasThePairsOfEveryTwoStrategies) {
  ExperimentConfig config = smoke();
  const auto dir = testing::temp_dir("pairs");
  write_outputs(config, run_experiment(config, {2, false}), dir);
  const auto summary = nlohmann::json::parse(read(dir / "smoke/summary.json"));
  EXPECT_EQ(summary["points"].size(), 2u);
  EXPECT_FALSE(summary["git_revision"].get<std::string>().empty());
  int found = 0;
  for (const auto& pair : summary["pairs"]) {
    if (pair["a"] == "pomdp_only" && pair["b"] == "asp_pomdp" && pair["metric"] == "time") {
      ++found;
      EXPECT_EQ(pair["n"], 6);
      EXPECT_TRUE(pair.contains("p_t") && pair.contains("p_wilcoxon") && pair.contains("ci95"));
    }
  }
  EXPECT_EQ(found, 2);  // one per point
  const auto& asp_only = summary["points"][0]["strategies"]["asp_only"];
  EXPECT_EQ(asp_only["error_cells"]["n"], 0);  // undefined for a room-level answer
}

std::string load_error(const std::string& from, const std::string& to) {
  std::string text = read(testing::source_dir() / "configs/smoke.json");
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  const auto dir = testing::temp_dir("bad_experiment");
  testing::write_file(dir / "x.json", text);
  std::filesystem::copy_file(testing::source_dir() / "configs/domain_paper.json",
                             dir / "domain_paper.json");
  std::filesystem::copy_file(testing::source_dir() / "configs/kb_paper.json",
                             dir / "kb_paper.json");
  try {
    load_experiment(dir / "x.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(Experiment, BadInputIsRefusedWithTheEntryNamed) {
  EXPECT_NE(
      load_error("\"strategy\": \"heuristic\"", "\"strategy\": \"heuristik\"")
          .find("strategies[7]: unknown strategy \"heuristik\" (did you mean \"heuristic\"?)"),
      std::string::npos);
  EXPECT_NE(load_error("[0.2, 0.8]", "[]").find("sweep.knowledge: an empty sweep"),
            std::string::npos);
  EXPECT_NE(load_error("\"tau_minus\": 0.7", "\"tau_minus\": 1.2")
                .find("tau_minus = 1.2: must lie in (0, 1)"),
            std::string::npos);
  EXPECT_NE(load_error("\"tau_minus\": 0.7", "\"beta_beta\": 0")
                .find("beta_beta = 0: beta parameters must lie in (0, 1e6]"),
            std::string::npos);
  EXPECT_NE(load_error("\"revision_count\": 2", "\"revison_count\": 2")
                .find("unknown parameter \"revison_count\" (did you mean \"revision_count\"?)"),
            std::string::npos);
  EXPECT_NE(load_error("\"metareasoning\": \"exact\"", "\"metareasoning\": \"exakt\"")
                .find("unknown metareasoning \"exakt\" (did you mean \"exact\"?)"),
            std::string::npos);
  EXPECT_NE(load_error("\"knowledge\": [0.2, 0.8]", "\"target_classes\": [\"cup\", 3]")
                .find("sweep.target_classes: each value must be a class name or a non-empty list"),
            std::string::npos);
  EXPECT_NE(load_error("{\"strategy\": \"pomdp_only\"}",
                       "{\"strategy\": \"pomdp_only\", \"prior\": \"uniform\"}")
                .find("strategies[1]: \"prior\" applies to the heuristic strategy only"),
            std::string::npos);
  EXPECT_NE(load_error("{\"strategy\": \"heuristic\"}",
                       "{\"strategy\": \"heuristic\", \"prior\": \"unifrom\"}")
                .find("unknown prior \"unifrom\" (did you mean \"uniform\"?)"),
            std::string::npos);
  ExperimentConfig config = smoke();
  EXPECT_THROW(apply_override(config, "knowledge=2"), InputError);
  EXPECT_THROW(apply_override(config, "knowlege=0.5"), InputError);
  apply_override(config, "knowledge=0.5");  // replaces the sweep axis
  EXPECT_EQ(expand_sweep(config).size(), 1u);
}

// Table I sweeps the target class by name: each point's targets come from its own classes, and
// the CSV and summary show the names.
TEST(Experiment, TargetClassSweepDrawsEachPointsTargetsFromItsClasses) {
  ExperimentConfig config = load_experiment(testing::source_dir() / "configs/table1.json");
  config.trials = 3;
  config.sweep = {{"target_classes", {0, 1}, {{"microwave"}, {"humanoid", "printer"}}}};
  const auto dir = testing::temp_dir("class_sweep");
  write_outputs(config, run_experiment(config, {2, false}), dir);
  std::ifstream csv(dir / "table1/trials.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_NE(line.find(",seed,target_classes,target_class,"), std::string::npos) << line;
  int rows = 0;
  while (std::getline(csv, line)) {
    ++rows;
    const bool first = line.find(",microwave,microwave,") != std::string::npos;
    const bool second = line.find(",humanoid|printer,humanoid,") != std::string::npos ||
                        line.find(",humanoid|printer,printer,") != std::string::npos;
    EXPECT_TRUE(first != second) << line;
  }
  EXPECT_EQ(rows, 2 * 3 * 4);
  const auto summary = nlohmann::json::parse(read(dir / "table1/summary.json"));
  EXPECT_EQ(summary["points"][1]["point"]["target_classes"], "humanoid|printer");

  config.sweep[0].class_sets[1] = {"humanoyd"};
  try {
    run_experiment(config, {1, false});
    ADD_FAILURE() << "an unknown class was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sweep.target_classes"), std::string::npos) << e.what();
  }
}

TEST(Experiment, UnwritableOutputDirectoryIsRefusedBeforeRunning) {
  const auto dir = testing::temp_dir("unwritable");
  testing::write_file(dir / "a_file", "x");
  EXPECT_THROW(check_output_directory(dir / "a_file", smoke().name), InputError);
}

// found means the claimed cell is the target's; claimed_present keeps the looser older meaning
// (a cell was claimed while the target was there, whichever cell).
TEST(Metrics, FoundMeansTheRightCell) {
  TrialRecord record;
  record.result.target_present = true;
  record.result.true_cell = 7;
  record.result.terminated_by = Termination::claimed;
  record.result.reported_cell = 8;
  EXPECT_EQ(metric_value(record, "found"), 0);
  EXPECT_EQ(metric_value(record, "claimed_present"), 1);
  record.result.reported_cell = 7;
  EXPECT_EQ(metric_value(record, "found"), 1);
  record.result.terminated_by = Termination::time_limit;
  EXPECT_EQ(metric_value(record, "found"), 0);
  EXPECT_EQ(metric_value(record, "claimed_present"), 0);
}

// Each thread's knowledge bases share their answers across the points: with two time limits
// every question of the second point was asked at the first. The rows are the same with the
// cache or without, for one thread or two.
TEST(AnswerCache, SharedAnswersLeaveEveryRowAsItWas) {
  ExperimentConfig config = smoke();
  config.sweep = {SweepAxis{.parameter = "time_limit", .values = {100, 300}, .class_sets = {}}};
  config.settings["knowledge"] = 0.4;
  auto csv = [&config](const ExperimentResult& result) {
    std::string text;
    const std::vector<Column> columns = trial_columns(config, result);
    for (const ExperimentRow& row : result.rows) text += csv_line(columns, row) + "\n";
    return text;
  };
  const std::string without = csv(run_experiment(config, {1, false, false}));
  EXPECT_EQ(csv(run_experiment(config, {1, false, true})), without);
  EXPECT_EQ(csv(run_experiment(config, {2, false, true})), without);
  const ExperimentPlan plan(config);
  std::vector<ExperimentRow> rows(config.strategies.size());
  for (size_t job = 0; job < plan.jobs(); ++job) plan.run_job(job, rows.data());
  const AnswerCacheStats stats = plan.answer_cache_stats();
  EXPECT_GT(stats.lookups, 0u);
  // Point 1 (run after point 0, on the same thread) finds every question of point 0's again;
  // only its dynamic KB's revisions past t = 100 are new (68 of 147 lookups hit today).
  EXPECT_GT(3 * stats.hits, stats.lookups);
}

// A sweep over knowledge and time limits simulates a trial once where the robot reads neither
// (pomdp_only, the uniform heuristic: one run for the ten points) or once per knowledge where it
// reads no time left (the answer-set strategies: at the longest limit, the shorter ones' rows
// from its state there), and POUCT, which plans to the limit, at every point. The limits meet
// the dynamic KB's revisions (every 20) and each other exactly, so ties are where they break.
// Every row is the row of its own run, for one thread or two.
TEST(SharedTrials, EveryRowIsTheRowItsOwnRunGives) {
  const std::string text = R"({
    "experiment": "shared", "domain": "domain_paper.json", "trials": 12, "seed": 9,
    "strategies": [
      {"strategy": "pomdp_only"},
      {"name": "heuristic_uniform", "strategy": "heuristic", "prior": "uniform"},
      {"name": "pomdp_sampling", "strategy": "pomdp_only", "metareasoning": "sampling"},
      {"strategy": "asp_pomdp"},
      {"strategy": "dynamic_kb"},
      {"name": "trust_recursive", "strategy": "trust_factor", "merge": "recursive"},
      {"name": "sampling", "strategy": "asp_pomdp", "metareasoning": "sampling"},
      {"name": "correlated", "strategy": "asp_pomdp", "looks": "correlated"},
      {"strategy": "asp_only"},
      {"name": "pouct", "strategy": "asp_pomdp", "policy": "pouct", "simulations": 30}],
    "settings": {"p_target_absent": 0.25, "revision_period": 20, "tau_minus": 0.7},
    "sweep": {"knowledge": [0.2, 0.8], "time_limit": [20, 40, 60, 95.5, 300]}})";
  const ExperimentConfig config = parse_experiment(nlohmann::json::parse(text), "shared.json",
                                                   testing::source_dir() / "configs");
  auto csv = [&config](const ExperimentResult& result) {
    std::string out;
    const std::vector<Column> columns = trial_columns(config, result);
    for (const ExperimentRow& row : result.rows) out += csv_line(columns, row) + "\n";
    return out;
  };
  const std::string alone = csv(run_experiment(config, {1, false, true, false}));
  EXPECT_EQ(csv(run_experiment(config, {1, false, true, true})), alone);
  EXPECT_EQ(csv(run_experiment(config, {2, false, true, true})), alone);

  // Per trial: 9 rows derived for each of the three robots that read neither, 8 (two runs of
  // five limits) for the five that read the briefing, 8 for asp_only (no search: its ranking
  // is the same at every limit), none for POUCT.
  const ExperimentPlan plan(config);
  ASSERT_TRUE(plan.shares_trials());
  plan.expect_jobs({{0, plan.jobs()}});
  std::vector<ExperimentRow> rows(config.strategies.size());
  for (uint64_t t = 0; t < 12; ++t) {
    for (size_t p = 0; p < plan.layout().points.size(); ++p) plan.run_trial(p, t, rows.data());
  }
  const TrialCounts counts = plan.trial_counts();
  EXPECT_EQ(counts.derived, 12u * (3 * 9 + 5 * 8 + 8));
  EXPECT_EQ(counts.run + counts.derived, 10u * 12 * config.strategies.size());
}

// Without expect_jobs a plan shares nothing (a caller running jobs its own way, such as
// --until), and a point whose partners will not run (another shard's) runs on its own.
TEST(SharedTrials, OnlyExpectedPartnersShare) {
  ExperimentConfig config = smoke();
  config.sweep = {SweepAxis{.parameter = "time_limit", .values = {50, 300}, .class_sets = {}}};
  const ExperimentPlan plan(config);
  std::vector<ExperimentRow> rows(config.strategies.size());
  plan.run_job(0, rows.data());
  EXPECT_EQ(plan.trial_counts().derived, 0u);
  plan.expect_jobs({{0, 6}});  // point 0's trials only
  for (size_t job = 0; job < 6; ++job) plan.run_job(job, rows.data());
  EXPECT_EQ(plan.trial_counts().derived, 0u);
  EXPECT_EQ(plan.trial_counts().run, 7u * config.strategies.size());
}

// Nothing here names a metric: every row of the metric table must be a trials.csv column whose
// cells are its value of the row's record, a summary entry of every strategy, a paired test
// exactly when the table says so, and a rule `--until` accepts.
TEST(Metrics, EveryMetricOfTheTableReachesTheCsvTheSummaryAndUntil) {
  const ExperimentConfig config = smoke();
  const ExperimentResult result = run_experiment(config, {2, false});
  const auto dir = testing::temp_dir("metric_table");
  write_outputs(config, result, dir);
  const std::string csv = read(dir / "smoke/trials.csv");
  const std::vector<std::string> header = split(csv.substr(0, csv.find('\n')), ",");
  const auto summary = nlohmann::json::parse(read(dir / "smoke/summary.json"));
  const std::vector<Column> columns = trial_columns(config, result);
  ASSERT_GE(metric_table().size(), 9u);
  for (const Metric& metric : metric_table()) {
    SCOPED_TRACE(metric.name);
    EXPECT_FALSE(metric.meaning.empty() || metric.unit.empty());
    const auto column = std::find(header.begin(), header.end(), metric.name);
    ASSERT_NE(column, header.end());
    const Column& c = columns[static_cast<size_t>(column - header.begin())];
    for (const ExperimentRow& row : result.rows)
      EXPECT_EQ(c.text(row), format_number(metric.value(row.record)));
    for (const auto& point : summary["points"]) {
      for (const auto& [strategy, metrics] : point["strategies"].items())
        EXPECT_TRUE(metrics.contains(metric.name)) << strategy;
    }
    size_t pairs = 0;
    for (const auto& pair : summary["pairs"]) pairs += pair["metric"] == metric.name;
    if (metric.paired) {
      EXPECT_GT(pairs, 0u);
    } else {
      EXPECT_EQ(pairs, 0u);
    }
    EXPECT_EQ(parse_until(metric.name + ":ci95<0.5", 0).metric, metric.name);
  }
  EXPECT_THROW(parse_until("tme:ci95<5", 0), InputError);
  EXPECT_THROW(find_metric("events"), InputError);  // a column, not a metric
}

// Progress before the first trial is done has no rate to estimate from: it says so, rather
// than "ETA 0s". Its lines go to stderr (fd 2), captured here in a file.
TEST(Progress, GivesNoEstimateBeforeTheFirstTrialIsDone) {
  const auto path = testing::temp_dir("progress") / "stderr";
  std::fflush(stderr);
  const int saved = ::dup(2);
  const int file = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  ASSERT_GE(file, 0);
  ::dup2(file, 2);
  {
    Progress progress(10, true, "test");
    std::this_thread::sleep_for(std::chrono::milliseconds(1300));  // one report a second
    progress.add(10);
  }
  std::fflush(stderr);
  ::dup2(saved, 2);
  ::close(saved);
  ::close(file);
  std::ifstream in(path);
  std::string first, last;
  std::getline(in, first);
  for (std::string line; std::getline(in, line);) last = line;
  EXPECT_EQ(first, "test: 0% (0/10 trials, 0/s, ETA --)");
  EXPECT_NE(last.find("test: 100% (10/10 trials, "), std::string::npos) << last;
  EXPECT_NE(last.find("ETA 0s)"), std::string::npos) << last;
}

}  // namespace
}  // namespace aspomdp
