// The aspomdp binary as a user runs it: exit status, stdout, stderr.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/base/text.hpp"
#include "experiments/experiment.hpp"
#include "experiments/files.hpp"
#include "experiments/outputs.hpp"
#include "tests/test_support.hpp"

namespace aspomdp {
namespace {

struct CliRun {
  int status = -1;
  std::string out, err;
};

// With `timeout_seconds`, a command that would hang is killed (status -1) instead.
CliRun run_cli(const std::string& arguments, int timeout_seconds = 0) {
  const auto dir = std::filesystem::temp_directory_path();
  const auto err_file = dir / ("aspomdp_cli_stderr_" + std::to_string(::getpid()));
  const std::string guard =
      timeout_seconds > 0 ? "timeout -s KILL " + std::to_string(timeout_seconds) + " " : "";
  const std::string command =
      guard + std::string(ASPOMDP_CLI) + " " + arguments + " 2>" + err_file.string();
  CliRun run;
  FILE* pipe = ::popen(command.c_str(), "r");
  std::array<char, 4096> buffer{};
  size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    run.out.append(buffer.data(), n);
  const int raw = ::pclose(pipe);
  run.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  std::ifstream in(err_file);
  run.err.assign(std::istreambuf_iterator<char>(in), {});
  std::filesystem::remove(err_file);
  return run;
}

std::string config(const std::string& name) {
  return (testing::source_dir() / "configs" / name).string();
}

TEST(Cli, PriorJsonIsThePapersExample) {
  const CliRun run =
      run_cli("prior --kb " + config("example_fig2.json") + " --target printer --json");
  ASSERT_EQ(run.status, 0) << run.err;
  const auto out = nlohmann::json::parse(run.out);
  EXPECT_EQ(out["rooms"], (nlohmann::json{"bedroom", "study", "kitchen"}));
  const std::vector<double> alpha = {0.250, 1.141, 0.375}, prior = {0.142, 0.646, 0.212};
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_NEAR(out["alpha"][k].get<double>(), alpha[k], 5e-4);
    EXPECT_NEAR(out["prior"][k].get<double>(), prior[k], 5e-4);
    EXPECT_NEAR(out["prior_mixed"][k].get<double>(),
                0.95 * out["prior"][k].get<double>() + 0.05 / 3, 1e-12);
  }
  EXPECT_GT(out["answer_set_size"].get<int>(), 0);
  // The reference path prints the same object.
  const CliRun fresh =
      run_cli("prior --kb " + config("example_fig2.json") + " --target printer --json --fresh");
  EXPECT_EQ(fresh.out, run.out);
}

// A sweep shares a trial's simulation between points where the robot reads neither the
// knowledge nor the time left, and writes the same bytes as when every row runs alone: Fig. 5
// (pomdp_only over its twelve points, asp_pomdp over its two limits), Fig. 7 (five strategies
// over six limits) and a user's KB swept over knowledge (pomdp_only over three points). run.json
// counts what was derived: 30 trials x (11 + 6), 30 x 5 x 5 and 30 x 2.
TEST(Cli, SharedTrialsWriteTheBytesOfRowsRunAlone) {
  const std::vector<std::pair<std::string, int>> runs = {
      {config("fig5.json"), 30 * (11 + 6)},
      {config("fig7.json"), 30 * 5 * 5},
      {config("examples/flat_knowledge/knowledge.json"), 30 * 2}};
  for (const auto& [file, derived] : runs) {
    SCOPED_TRACE(file);
    const auto shared = testing::temp_dir("shared_trials"), alone = testing::temp_dir("alone");
    const std::string args = "run " + file + " --trials 30 --threads 2 --quiet --out ";
    ASSERT_EQ(run_cli(args + shared.string()).status, 0);
    const CliRun each = run_cli(args + alone.string() + " --each-row-alone");
    ASSERT_EQ(each.status, 0) << each.err;
    const std::string name = nlohmann::json::parse(testing::read_text(file))["experiment"];
    EXPECT_EQ(testing::read_text(shared / name / "trials.csv"),
              testing::read_text(alone / name / "trials.csv"));
    EXPECT_EQ(testing::read_text(shared / name / "summary.json"),
              testing::read_text(alone / name / "summary.json"));
    const auto with = nlohmann::json::parse(testing::read_text(shared / name / "run.json"));
    const auto without = nlohmann::json::parse(testing::read_text(alone / name / "run.json"));
    EXPECT_EQ(with["trials_derived"], derived);
    EXPECT_EQ(without["trials_derived"], 0);
    EXPECT_EQ(with["trials_derived"].get<int>() + with["trials_simulated"].get<int>(),
              without["trials_simulated"].get<int>());
  }
}

TEST(Cli, PriorTableAndEpsilon) {
  const CliRun run =
      run_cli("prior --kb " + config("example_fig2.json") + " --target printer --epsilon 0");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("study                 1.141      0.646        0.646"), std::string::npos)
      << run.out;
}

TEST(Cli, AnswerSetListsLiterals) {
  const CliRun run = run_cli("answer-set --kb " + config("example_fig2.json"));
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("holds(in(book4,kitchen),2)\n"), std::string::npos);
  EXPECT_NE(run.out.find("holds(exists(computer_access,study),1)\n"), std::string::npos);
}

TEST(Cli, VersionAndHelp) {
  const CliRun version = run_cli("--version");
  EXPECT_EQ(version.status, 0);
  EXPECT_EQ(version.out.rfind("aspomdp ", 0), 0u) << version.out;
  EXPECT_NE(version.out.find("clingo 5.4"), std::string::npos) << version.out;
  const CliRun help = run_cli("--help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("prior"), std::string::npos);
}

// Bad input: one line on stderr naming the file and the entry, exit 2, nothing on stdout.
void expect_input_error(const CliRun& run, const std::string& fragment) {
  EXPECT_EQ(run.status, 2) << run.err;
  EXPECT_TRUE(run.out.empty()) << run.out;
  EXPECT_NE(run.err.find(fragment), std::string::npos) << run.err;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
}

TEST(Cli, BadInputExitsWithStatus2) {
  const auto dir = testing::temp_dir("cli_bad");
  const auto broken = testing::write_file(dir / "broken.json", "{\"rooms\": [\"a\",]}");
  expect_input_error(run_cli("prior --kb " + broken.string() + " --target x"),
                     broken.string() + ":1:");
  expect_input_error(
      run_cli("prior --kb " + config("example_fig2.json") + " --target printr"),
      "example_fig2.json: --target: unknown class \"printr\" (did you mean \"printer\"?)");
  const auto cycle = testing::write_file(
      dir / "cycle.json",
      R"({"rooms": ["a"], "classes": {"object": null, "x": "y", "y": "x"}, "objects": []})");
  expect_input_error(run_cli("prior --kb " + cycle.string() + " --target x"),
                     "cycle.json: classes: cycle in the class tree");
  const auto duplicate = testing::write_file(
      dir / "duplicate.json",
      R"({"rooms": ["a"], "classes": {"object": null}, "objects": [{"name": "o", "class": "object"}, {"name": "o", "class": "object"}]})");
  expect_input_error(run_cli("prior --kb " + duplicate.string() + " --target object"),
                     "duplicate.json: objects[1] \"o\": duplicate object name");
  const auto unknown_room = testing::write_file(
      dir / "room.json",
      R"({"rooms": ["a"], "classes": {"object": null}, "objects": [{"name": "o", "class": "object", "room": "b"}]})");
  expect_input_error(run_cli("prior --kb " + unknown_room.string() + " --target object"),
                     "room.json: objects[0] \"o\".room: unknown room \"b\"");
  expect_input_error(run_cli("prior --kb " + (dir / "missing.json").string() + " --target x"),
                     "missing.json: cannot open file");
  expect_input_error(
      run_cli("prior --kb " + config("example_fig2.json") + " --target printer --epsilon 2"),
      "--epsilon");
}

TEST(Cli, UsageErrorsExitWithStatus2) {
  EXPECT_EQ(run_cli("").status, 2);
  EXPECT_EQ(run_cli("prior --target printer").status, 2);  // --kb missing
  EXPECT_EQ(run_cli("no-such-command").status, 2);
}

TEST(Cli, KbWithoutAUniqueAnswerSetExitsWithStatus2) {
  const auto dir = testing::temp_dir("cli_two");
  const auto two = testing::write_file(dir / "two.json", R"({"rooms": ["a", "b"],
    "classes": {"object": null, "x": "object"},
    "defaults": [{"class": "object", "room": "a"}, {"class": "x", "room": "b"}],
    "objects": [{"name": "o", "class": "x"}]})");
  expect_input_error(run_cli("prior --kb " + two.string() + " --target x"),
                     "more than one answer set");
  // A choice over atoms of the user's own: the answer sets differ in nothing shown.
  const auto choice = testing::write_file(dir / "choice.lp", "{ extra }.\n");
  expect_input_error(
      run_cli("answer-set --kb " + config("example_fig2.json") + " --lp " + choice.string()),
      "they differ only in atoms other than holds/2 and -holds/2");
  const auto lp = testing::write_file(dir / "bad.lp", "a :- b\n");
  expect_input_error(
      run_cli("answer-set --kb " + config("example_fig2.json") + " --lp " + lp.string()),
      lp.string() + ":2:");
}

TEST(Cli, TrialIsOneJsonObjectAndRepeatable) {
  const auto dir = testing::temp_dir("cli_trial");
  const std::string args = "trial --config " + config("domain_paper.json") +
                           " --strategy asp_pomdp --seed 7 --knowledge 0.6 --trace " +
                           (dir / "t.jsonl").string();
  const CliRun first = run_cli(args);
  ASSERT_EQ(first.status, 0) << first.err;
  const auto out = nlohmann::json::parse(first.out);
  for (const char* key : {"found", "reported_cell", "true_cell", "error_cells", "accuracy", "time",
                          "events", "terminated_by", "calibration", "room_prior"}) {
    EXPECT_TRUE(out.contains(key)) << key;
  }
  EXPECT_EQ(out["strategy"], "asp_pomdp");
  EXPECT_EQ(out["knowledge"], 0.6);
  // Left out, knowledge is the parameter table's default, as in a run whose file leaves it out.
  const CliRun plain = run_cli("trial --config " + config("domain_paper.json") + " --seed 7");
  ASSERT_EQ(plain.status, 0) << plain.err;
  EXPECT_EQ(nlohmann::json::parse(plain.out)["knowledge"], 0.0);
  EXPECT_EQ(out["target_present"], true);
  // The trace: one JSON object per event, then the end; times never decrease.
  std::ifstream trace(dir / "t.jsonl");
  std::string line;
  int lines = 0;
  double last = 0;
  while (std::getline(trace, line)) {
    const auto event = nlohmann::json::parse(line);
    EXPECT_GE(event["t"].get<double>(), last);
    last = event["t"].get<double>();
    EXPECT_TRUE(event.contains("entropy"));
    EXPECT_LE(event["top"].size(), 3u);
    ++lines;
  }
  EXPECT_EQ(lines, out["events"].get<int>() + 1);
  const CliRun second = run_cli(args);
  EXPECT_EQ(second.out, first.out);  // same seed, same output
}

TEST(Cli, TrialBadInput) {
  const auto dir = testing::temp_dir("cli_trial_bad");
  const auto missing_kb = testing::write_file(
      dir / "d.json", R"({"kb": "missing.json", "map": {"rooms": []}, "sensor": {}})");
  const std::string paper = "trial --config " + config("domain_paper.json");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {paper + " --strategy asp_pomdpp",
       "unknown strategy \"asp_pomdpp\" (did you mean \"asp_pomdp\"?)"},
      {paper + " --start 30,2", "--start 30,2: outside the map"},
      {paper + " --knowledge 1.5", "--knowledge"},
      {paper + " --strategy heuristic --prior unifrom",
       "--prior: unknown prior \"unifrom\" (did you mean \"uniform\"?)"},
      {paper + " --prior uniform", "--prior applies to --strategy heuristic only"},
      {"trial --config " + missing_kb.string(), "\"kb\": "},
      {"trial --config " + missing_kb.string(), "missing.json: no such file"},
      {paper + " --knowlege 0.4", "unknown option \"--knowlege\" (did you mean \"--knowledge\"?)"},
      {paper + " --seed -1", "\"-1\" must be a whole number in 0 .. 2^64 - 1"},
      {paper + " --strategy asp_only --metareasoning exact", "asp_only does not search"},
      {paper + " --strategy trust_factor --option w=2", "--option w: 2 is outside [0, 1]"},
      {paper + " --strategy asp_pomdp --option w=0.5",
       "--option w applies to --strategy trust_factor only"},
      {paper + " --strategy trust_factor --option merge=blend",
       "--option merge: unknown merge \"blend\"; known: fresh, recursive"},
      {paper + " --option observaton_reuse=false",
       "--option observaton_reuse: not an option of any strategy (did you mean "
       "\"observation_reuse\"?)"},
  };
  for (const auto& [arguments, message] : cases) {
    SCOPED_TRACE(arguments);
    expect_input_error(run_cli(arguments), message);
  }
}

// trial --set takes the experiment parameters: a 5-unit limit ends the search at 5 units.
// trial --option sets a strategy's own options; the output echoes every option used.
TEST(Cli, TrialTakesTheStrategysOptions) {
  const CliRun run = run_cli("trial --config " + config("domain_paper.json") +
                             " --strategy trust_factor --option w=0.7 --option r=0.5");
  ASSERT_EQ(run.status, 0) << run.err;
  const auto out = nlohmann::json::parse(run.out);
  EXPECT_DOUBLE_EQ(out["options"]["w"].get<double>(), 0.7);
  EXPECT_DOUBLE_EQ(out["options"]["r"].get<double>(), 0.5);
  EXPECT_EQ(out["options"]["metareasoning"], "baseline");
  EXPECT_EQ(out["options"]["merge"], "fresh");
  EXPECT_EQ(out["defaults"], false);
}

TEST(Cli, TrialSetsExperimentParameters) {
  const CliRun run = run_cli("trial --config " + config("domain_paper.json") +
                             " --set time_limit=5 --set knowledge=0.8");
  ASSERT_EQ(run.status, 0) << run.err;
  const auto out = nlohmann::json::parse(run.out);
  EXPECT_EQ(out["terminated_by"], "time_limit");
  EXPECT_DOUBLE_EQ(out["time"].get<double>(), 5.0);
  EXPECT_DOUBLE_EQ(out["knowledge"].get<double>(), 0.8);
  expect_input_error(
      run_cli("trial --config " + config("domain_paper.json") + " --set tau_minu=0.5"),
      "unknown parameter \"tau_minu\" (did you mean \"tau_minus\"?)");
}

// A domain that gives the camera's visibilities takes no radius beside them, from its file or
// from --set (which once replaced them silently).
TEST(Cli, CameraRadiusIsRefusedWhereTheDomainGivesVisibilities) {
  const auto dir = testing::temp_dir("cli_visibilities");
  const auto given = testing::write_file(
      dir / "given.json", R"({"extends": ")" + config("domain_paper.json") +
                              R"(", "camera": {"radius": null, "edge": 0.5, "diagonal": 0.2}})");
  const CliRun plain = run_cli("trial --config " + given.string() + " --set time_limit=5");
  ASSERT_EQ(plain.status, 0) << plain.err;
  expect_input_error(
      run_cli("trial --config " + given.string() + " --set camera_radius=1"),
      given.string() +
          ": camera_radius = 1: the domain gives the camera's \"edge\" and "
          "\"diagonal\" visibilities; give either a radius or visibilities, not both");
  const auto both = testing::write_file(
      dir / "both.json", R"({"extends": ")" + config("domain_paper.json") +
                             R"(", "camera": {"radius": 1, "edge": 0.5, "diagonal": 0.2}})");
  expect_input_error(run_cli("trial --config " + both.string()),
                     "give either \"radius\" or \"edge\" and \"diagonal\", not both");
  const CliRun radius = run_cli("trial --config " + config("domain_paper.json") +
                                " --set camera_radius=1.2 --set time_limit=5");
  EXPECT_EQ(radius.status, 0) << radius.err;
}

// Any row of a run can be rerun alone: `trial` with the row's seed, trial index, strategy, its
// options and the point's parameters (all through --set) gives the same row. Fig. 6's setting
// (dynamic KB, trust factor with its w, r and either merge, extra noise, a domain parameter) at
// 4 trials.
TEST(Cli, TrialRerunsAnyRowOfARun) {
  const auto dir = testing::temp_dir("cli_rerun");
  ASSERT_EQ(
      run_cli("run " + config("fig6.json") + " --trials 4 --quiet --out " + dir.string()).status,
      0);
  std::ifstream csv(dir / "fig6" / "trials.csv");
  std::string line;
  std::getline(csv, line);
  const std::vector<std::string> header = split(line, ",");
  auto column = [&](const std::string& name) {
    return static_cast<size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const std::map<std::string, std::string> options = {
      {"dynamic_kb", "--strategy dynamic_kb --set defaults=false"},
      {"static_kb", "--strategy asp_pomdp --set defaults=false"},
      {"trust_factor", "--strategy trust_factor --set defaults=false --set w=0.5 --set r=0"},
      {"trust_factor_recursive",
       "--strategy trust_factor --set defaults=false --set w=0.5 --set r=0 --set merge=recursive"}};
  int rows = 0;
  while (std::getline(csv, line)) {
    const std::vector<std::string> row = split(line, ",");
    const std::string strategy = row[column("strategy")];
    const CliRun rerun =
        run_cli("trial --config " + config("domain_paper.json") + " " + options.at(strategy) +
                " --seed 6 --trial " + row[column("trial")] +
                " --set knowledge=0.2 --set time_limit=100 --set observation_noise_sigma=0.5"
                " --set revision_period=10 --set revision_count=3");
    ASSERT_EQ(rerun.status, 0) << rerun.err;
    const auto out = nlohmann::json::parse(rerun.out);
    EXPECT_EQ(format_number(out["time"].get<double>()), row[column("time")]) << line;
    EXPECT_EQ(format_number(out["accuracy"].get<double>()), row[column("accuracy")]) << line;
    EXPECT_EQ(std::to_string(out["scenes"].get<int>()), row[column("scenes")]) << line;
    EXPECT_EQ(std::to_string(out["reported_cell"]["index"].get<int>()),
              row[column("reported_cell")])
        << line;
    EXPECT_EQ(out["terminated_by"].get<std::string>(), row[column("terminated_by")]) << line;
    ++rows;
  }
  EXPECT_EQ(rows, 16);
  // A name is checked before its value.
  expect_input_error(
      run_cli("trial --config " + config("domain_paper.json") + " --set observation_reuse=maybe"),
      "observation_reuse");
  expect_input_error(run_cli("run " + config("smoke.json") +
                             " --set observation_reuse=false --out " + dir.string()),
                     "unknown parameter \"observation_reuse\"");
}

// Negative knowledge (--exclusions): a user rule ("tools are never in the bathroom") and a
// strong exception ("cookbooks are not in the office", with defaults) give those rooms no
// support; the epsilon mixture still leaves each 0.05 / 5 = 0.01. Off, the paper's Eq. 2-5 give
// the bathroom a share from the toothbrushes and the shelves.
TEST(Cli, PriorExclusionsZeroTheRoomsTheAnswerSetRulesOut) {
  const std::string kb = (testing::source_dir() / "configs/examples/flat/kb_flat.json").string();
  auto prior = [&](const std::string& extra) {
    const CliRun run = run_cli("prior --kb " + kb + " --json " + extra);
    EXPECT_EQ(run.status, 0) << run.err;
    return nlohmann::json::parse(run.out);
  };
  const auto plain = prior("--target hammer"), excluded = prior("--target hammer --exclusions");
  EXPECT_GT(plain["prior"][1].get<double>(),
            0.05);  // rooms: bedroom, bathroom, hall, kitchen, office
  EXPECT_EQ(excluded["excluded"], (nlohmann::json{false, true, false, false, false}));
  EXPECT_DOUBLE_EQ(excluded["alpha"][1].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(excluded["prior"][1].get<double>(), 0.0);
  EXPECT_NEAR(excluded["prior_mixed"][1].get<double>(), 0.01, 1e-12);
  // The other rooms keep their alphas; the prior renormalises over them.
  const double rest = 1.0 - plain["prior"][1].get<double>();
  EXPECT_NEAR(excluded["prior"][2].get<double>(), plain["prior"][2].get<double>() / rest, 1e-12);
  const auto cookbook = prior("--target cookbook --exclusions");
  EXPECT_EQ(cookbook["excluded"], (nlohmann::json{false, false, false, false, true}));
  EXPECT_EQ(prior("--target cookbook --exclusions --no-defaults")["excluded"],
            (nlohmann::json{false, false, false, false, false}));
  EXPECT_TRUE(plain["excluded"].is_null());
}

TEST(Cli, AnswerSetFilter) {
  const CliRun run = run_cli(
      "answer-set --kb " + (testing::source_dir() / "configs/examples/flat/kb_flat.json").string() +
      " --filter 'in(hammer1,'");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(run.out.find("holds(in(hammer1,hall),1)\n") != std::string::npos, true) << run.out;
  EXPECT_EQ(std::count(run.out.begin(), run.out.end(), '\n'), 10);  // 5 rooms x 2 steps
}

// A trial that fails leaves no half-written trace behind (here: no world obeys the KB's rule).
TEST(Cli, AFailedTrialLeavesNoTraceFile) {
  const auto dir = testing::temp_dir("cli_failed_trace");
  testing::write_file(dir / "rule.lp", "-holds(in(hammer1,R),1) :- obs(in(hammer1,R),1).\n");
  testing::write_file(dir / "kb.json",
                      R"({"rooms": ["a", "b"], "classes": {"object": null, "hammer": "object"},
    "objects": [{"name": "hammer1", "class": "hammer"}], "programs": ["rule.lp"]})");
  testing::write_file(dir / "domain.json", R"({"kb": "kb.json",
    "map": {"rooms": [{"name": "a", "x": 0, "y": 0, "width": 2, "height": 2},
                      {"name": "b", "x": 2, "y": 0, "width": 2, "height": 2}], "doors": [[1, 0, 2, 0]]},
    "sensor": {"operators": [{"name": "o", "time": 0.1, "confusion": {"default": [[0.9, 0.1], [0.1, 0.9]]}}]},
    "search": {"calibration_scenes": 50}})");
  const auto trace = dir / "t.jsonl";
  expect_input_error(run_cli("trial --config " + (dir / "domain.json").string() +
                             " --strategy pomdp_only --trace " + trace.string()),
                     "no placement obeys the KB's rules");
  EXPECT_FALSE(std::filesystem::exists(trace));
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
}

// Traces name the room of every cell, and a KB revision lists what the KB took in.
TEST(Cli, TracesNameRoomsAndWhatARevisionCommitted) {
  const auto trace = testing::temp_dir("cli_trace_rooms") / "t.jsonl";
  ASSERT_EQ(run_cli("trial --config " + config("domain_paper.json") +
                    " --strategy dynamic_kb --knowledge 0.2"
                    " --set time_limit=60 --set revision_period=5 --set tau_plus=0.99 --trace " +
                    trace.string())
                .status,
            0);
  std::ifstream in(trace);
  std::string line;
  int revisions = 0, committed = 0;
  while (std::getline(in, line)) {
    const auto event = nlohmann::json::parse(line);
    if (event["cell"].get<int>() >= 0) {
      EXPECT_TRUE(event["room"].is_string()) << line;
    }
    if (event["event"] != "kb_revision") continue;
    ++revisions;
    for (const auto& fact : event["committed"]) {
      EXPECT_TRUE(fact[0].is_string() && fact[1].is_string()) << line;
      ++committed;
    }
  }
  EXPECT_GE(revisions, 5);
  EXPECT_GE(committed, revisions);  // at least the informant's objects, most revisions
}

// --kb-view: the facts a trial gave clingo, which are the rooms of its known objects.
TEST(Cli, TrialKbViewListsTheFactsGivenToClingo) {
  const CliRun run = run_cli("trial --config " + config("domain_paper.json") +
                             " --strategy asp_only --knowledge 0.4 --kb-view");
  ASSERT_EQ(run.status, 0) << run.err;
  const auto view = nlohmann::json::parse(run.out)["kb_view"];
  EXPECT_EQ(view["observations"].size(), 20u);  // round(0.4 * 49 other objects)
  EXPECT_EQ(view["use_defaults"], true);
  EXPECT_EQ(view["steps"], 1);
  const std::string target = view["target_unknown"];
  for (const auto& fact : view["observations"])
    EXPECT_EQ(fact.get<std::string>().find("(" + target + ","), std::string::npos);
  EXPECT_EQ(view["rooms_given_by_kb"], nlohmann::json::array());  // the paper KB gives none
  // The flat example gives the sofa's room: it and the pillows on it are known at knowledge 0.
  const CliRun flat = run_cli("trial --config " + config("examples/flat/domain_flat.json") +
                              " --strategy asp_only --kb-view");
  ASSERT_EQ(flat.status, 0) << flat.err;
  const auto flat_view = nlohmann::json::parse(flat.out)["kb_view"];
  std::set<std::string> given, observed;
  for (const auto& name : flat_view["rooms_given_by_kb"]) given.insert(name.get<std::string>());
  for (const auto& fact : flat_view["observations"]) observed.insert(fact.get<std::string>());
  EXPECT_EQ(given, (std::set<std::string>{"sofa1", "pillow1", "pillow2"}));
  EXPECT_EQ(observed, (std::set<std::string>{"obs(in(sofa1,hall),1)", "obs(in(pillow1,hall),1)",
                                             "obs(in(pillow2,hall),1)"}));
}

// docs/kb-and-domain.md's example of knowledge lowering the prior
// (configs/examples/flat_knowledge): told drill1's room, the bedroom, the hammer's prior leaves
// the hall, where the hammer is. The drill is a tool like the hammer (weight 1/2 in Eq. 3, as the
// screwdriver's in the hall), though the world draws the two classes' rooms apart and the KB
// says power tools are never in the hall.
TEST(Cli, TrialKbViewShowsAToldRelativeMovingThePrior) {
  const auto trial = [](const std::string& knowledge) {
    const CliRun run =
        run_cli("trial --config " + config("examples/flat_knowledge/domain_flat.json") +
                " --strategy asp_only --seed 11 --trial 34 --kb-view --knowledge " + knowledge);
    EXPECT_EQ(run.status, 0) << run.err;
    return nlohmann::json::parse(run.out);
  };
  const auto before = trial("0"), after = trial("0.4");
  for (const auto& r : {before, after}) {
    EXPECT_EQ(r["target"], "hammer1");
    EXPECT_EQ(r["true_cell"]["room"], "hall");
  }
  const std::vector<double> hall_first = {0.314, 0.262, 0.195, 0.141, 0.087};
  const std::vector<double> bedroom_first = {0.240, 0.201, 0.128, 0.109, 0.322};
  for (size_t k = 0; k < 5; ++k) {
    EXPECT_NEAR(before["room_prior"][k].get<double>(), hall_first[k], 5e-4) << k;
    EXPECT_NEAR(after["room_prior"][k].get<double>(), bedroom_first[k], 5e-4) << k;
  }
  EXPECT_EQ(before["top1_correct"], true);
  EXPECT_EQ(after["top1_correct"], false);
  std::set<std::string> told;
  for (const auto& fact : after["kb_view"]["observations"]) told.insert(fact.get<std::string>());
  EXPECT_EQ(told.count("obs(in(drill1,bedroom),1)"), 1u);
  EXPECT_EQ(told.size(), before["kb_view"]["observations"].size() + 4);  // round(0.4 * 10)
}

// Hostile inputs that once crashed or hung: each is now one clear line, exit 2, and a
// run refused this way writes nothing.
TEST(Cli, HostileInputsAreRefusedNotCrashedOrHung) {
  const auto dir = testing::temp_dir("cli_hostile");
  const std::string domain = config("domain_paper.json");
  // 100 000 nested brackets in a description: the JSON dump overflowed the stack.
  testing::write_file(dir / "deep.json",
                      R"({"experiment": "deep", "domain": ")" + domain + R"(", "trials": 1,
    "strategies": [{"strategy": "pomdp_only"}], "description": )" +
                          std::string(100000, '[') + std::string(100000, ']') + "}");
  expect_input_error(
      run_cli("run " + (dir / "deep.json").string() + " --out " + (dir / "out").string()),
      "deep.json:2:127: JSON nested deeper than 64 levels");
  // A revision period of 1e-300 never let time pass.
  expect_input_error(
      run_cli("trial --config " + domain + " --strategy dynamic_kb --set revision_period=1e-300"),
      "revision_period = 1e-300: must be at least 0.01");
  // A KB read from a device grew without end.
  testing::write_file(dir / "zero.json", R"({"kb": "/dev/zero", "map": {"rooms": [{"name": "a"}]},
    "sensor": {"operators": [{"name": "o", "confusion": {"default": [[0.9, 0.1], [0.1, 0.9]]}}]}})");
  expect_input_error(run_cli("trial --config " + (dir / "zero.json").string()),
                     "/dev/zero: not a regular file");
  // Scenes that take no time: a robot looking again from where it stands stopped the clock.
  testing::write_file(dir / "still.json", R"({"extends": ")" + domain + R"(", "scene_time": 0})");
  expect_input_error(run_cli("trial --config " + (dir / "still.json").string()),
                     "\"scene_time\" = 0 is outside [0.001, 1e+09]");
  // A strategy name with a comma or a newline broke the CSV.
  for (const char* name : {"a,b", "a\\nb", ""}) {
    testing::write_file(
        dir / "names.json",
        std::string(R"({"experiment": "names", "domain": ")") + domain +
            R"(", "trials": 1, "strategies": [{"strategy": "pomdp_only", "name": ")" + name +
            R"("}]})");
    expect_input_error(
        run_cli("run " + (dir / "names.json").string() + " --out " + (dir / "out").string()),
        "must be 1-64 letters, digits or _ - . +");
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

// A KB's programs reach nothing but regular files inside the KB's folder, and run no code.
TEST(Cli, ProgramsIncludeOnlyRegularFilesInTheKbsFolderAndNoScripts) {
  const auto dir = testing::temp_dir("cli_programs");
  nlohmann::json kb = nlohmann::json::parse(std::ifstream(config("kb_paper.json")));
  kb["programs"] = {"main.lp"};
  testing::write_file(dir / "kb.json", kb.dump());
  const std::string answer = "answer-set --kb " + (dir / "kb.json").string();
  auto with_main = [&](const std::string& text) {
    testing::write_file(dir / "main.lp", text);
    return run_cli(answer);
  };
  // Followed: an include beside the program, once however often named; a commented-out or
  // quoted one is no include.
  std::filesystem::create_directories(dir / "rules");
  testing::write_file(dir / "rules" / "extra.lp", "holds(extra_fact, 1).\n");
  testing::write_file(dir / "rules" / "more.lp", "#include \"extra.lp\".\n");
  const CliRun followed = with_main(
      "% #include \"/nonexistent\".\nnote(\"#include <x>\").\n#include \"rules/more.lp\".\n"
      "#include \"rules/extra.lp\".\n");
  EXPECT_EQ(followed.status, 0) << followed.err;
  EXPECT_NE(followed.out.find("extra_fact"), std::string::npos) << followed.out;
  expect_input_error(with_main("#include \"/etc/hostname\".\n"),
                     "main.lp:1: #include \"/etc/hostname\": /etc/hostname is outside the KB's "
                     "folder");
  expect_input_error(with_main("a.\n#include \"../cli_programs/../x.lp\".\n"),
                     "main.lp:2: #include \"../cli_programs/../x.lp\"");
  expect_input_error(with_main("#include \"rules\".\n"), "rules: not a regular file");
  ASSERT_EQ(::mkfifo((dir / "fifo.lp").c_str(), 0600), 0);
  expect_input_error(with_main("#include \"fifo.lp\".\n"), "fifo.lp: not a regular file");
  expect_input_error(with_main("#include <incmode>.\n"),
                     "main.lp:1: #include <incmode>: only #include \"file\"");
  expect_input_error(with_main("p.\n#script (python)\nimport os\n#end.\n"),
                     "main.lp:2: #script is refused: a KB's programs may not run code");
  // An include behind a line break, and a /proc file as a program, reached clingo: the FIFO
  // blocked the command for ever, /proc/self/environ was parsed.
  ASSERT_EQ(::mkfifo((dir / "rules" / "fifo").c_str(), 0600), 0);
  testing::write_file(dir / "main.lp", "#include\n\"rules/fifo\".\n");
  expect_input_error(run_cli(answer, 60),
                     "main.lp:1: #include \"rules/fifo\": " + (dir / "rules/fifo").string() +
                         ": not a regular file");
  kb["programs"] = {"/proc/self/environ"};
  testing::write_file(dir / "kb.json", kb.dump());
  expect_input_error(run_cli(answer),
                     "kb.json: programs \"/proc/self/environ\": "
                     "/proc/self/environ (/proc/");
  kb["programs"] = {"main.lp"};
  testing::write_file(dir / "kb.json", kb.dump());
  testing::write_file(dir / "rules" / "script.lp", "#script (lua) #end.\n");
  expect_input_error(with_main("#include \"rules/script.lp\".\n"),
                     "script.lp:1: #script is refused");
  // The same limits for --lp, and the KB may let includes leave its folder.
  testing::write_file(dir / "main.lp", "p.\n");
  expect_input_error(run_cli("prior --kb " + (dir / "kb.json").string() + " --target book --lp " +
                             (dir / "fifo.lp").string()),
                     "fifo.lp: not a regular file");
  expect_input_error(
      run_cli("prior --kb " + (dir / "kb.json").string() + " --target book --lp " + dir.string()),
      "--lp: " + dir.string() + ": not a regular file");
  testing::write_file(dir / ".." / "aspomdp_test_cli_programs_outside.lp",
                      "holds(outside_fact, 1).\n");
  testing::write_file(dir / "main.lp", "#include \"../aspomdp_test_cli_programs_outside.lp\".\n");
  kb["include_outside"] = true;
  testing::write_file(dir / "kb.json", kb.dump());
  const CliRun outside = run_cli(answer);
  EXPECT_EQ(outside.status, 0) << outside.err;
  EXPECT_NE(outside.out.find("outside_fact"), std::string::npos) << outside.out;
  std::filesystem::remove(dir / ".." / "aspomdp_test_cli_programs_outside.lp");
}

// What a run would have done silently: stop at once on a metric no strategy gives, run every
// rank of mpirun as a whole run, miscount a shard's rows.
TEST(Cli, NoSilentNoOps) {
  const auto dir = testing::temp_dir("cli_no_ops");
  testing::write_file(dir / "asp_only.json", R"({"experiment": "asp_only", "domain": ")" +
                                                 config("domain_paper.json") +
                                                 R"(", "trials": 4, "seed": 1,
    "strategies": [{"strategy": "asp_only"}]})");
  expect_input_error(run_cli("run " + (dir / "asp_only.json").string() +
                             " --until 'time:ci95<5' --quiet --out " + (dir / "out").string()),
                     "--until time: no strategy of " + (dir / "asp_only.json").string() +
                         " gave it a value in the first 4 trials");
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  ::setenv("OMPI_COMM_WORLD_SIZE", "2", 1);  // as mpirun -n 2 sets it for each rank
  const CliRun rank = run_cli("run " + config("smoke.json") + " --out " + (dir / "out2").string());
  ::unsetenv("OMPI_COMM_WORLD_SIZE");
  expect_input_error(rank,
                     "started as one of 2 MPI ranks (OMPI_COMM_WORLD_SIZE) without --mpi: add "
                     "--mpi");
  EXPECT_FALSE(std::filesystem::exists(dir / "out2"));
  const CliRun shard = run_cli("run " + config("smoke.json") + " --trials 4 --shard 0/2 --out " +
                               (dir / "shards").string());
  EXPECT_EQ(shard.status, 0) << shard.err;
  EXPECT_NE(shard.err.find("smoke: 48 trial rows (this shard's part of 2 points x 4 trials x 12 "
                           "strategies)"),
            std::string::npos)
      << shard.err;
}

// presence_rate: -1 (off) or a rate in [0, 1], and only under the history model (without it
// p_target_absent is the setting); each refusal one line, exit 2, nothing written.
TEST(Cli, PresenceRateIsRefusedOutOfRangeOrWithoutTheHistoryModel) {
  const auto dir = testing::temp_dir("cli_presence_rate");
  const std::string out = " --trials 2 --quiet --out " + (dir / "out").string();
  for (const char* bad : {"1.5", "-0.5", "-2", "nan"}) {
    expect_input_error(run_cli("run " + config("fig7.json") + " --set presence_rate=" + bad + out),
                       ": must be -1 (off) or lie in [0, 1]");
  }
  const std::string needs =
      "presence_rate = 0.5 applies under the history model only "
      "(history_domains >= 0, here -1); without it, p_target_absent sets";
  expect_input_error(run_cli("run " + config("fig8.json") + " --set presence_rate=0.5" + out),
                     "fig8.json: settings: " + needs);
  expect_input_error(
      run_cli("run " + config("fig7_misspecified.json") + " --set history_domains=-1" + out),
      "fig7_misspecified.json: settings: " + needs);
  const auto swept = testing::write_file(dir / "swept.json",
                                         R"({"extends": ")" + config("fig7_misspecified.json") +
                                             R"(", "sweep": {"history_domains": [6, -1]}})");
  expect_input_error(run_cli("run " + swept.string() + out), "swept.json: sweep: " + needs);
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  expect_input_error(
      run_cli("trial --config " + config("domain_paper.json") + " --set presence_rate=0.5"),
      "--set: " + needs);
  const CliRun history = run_cli("trial --config " + config("domain_paper.json") +
                                 " --set presence_rate=0.5 --set history_domains=6");
  EXPECT_EQ(history.status, 0) << history.err;
}

// presence_rate -1 is no setting at all: a history-model run's rows are the same bytes with it
// given and without (the run's identity, which hashes the settings given, differs).
TEST(Cli, PresenceRateOffIsByteIdentical) {
  const auto dir = testing::temp_dir("cli_presence_off");
  const std::string run = "run " + config("fig7.json") + " --trials 6 --quiet --set time_limit=50";
  ASSERT_EQ(run_cli(run + " --out " + (dir / "plain").string()).status, 0);
  ASSERT_EQ(run_cli(run + " --set presence_rate=-1 --out " + (dir / "off").string()).status, 0);
  const std::string plain = testing::read_text(dir / "plain" / "fig7" / "trials.csv");
  EXPECT_EQ(std::count(plain.begin(), plain.end(), '\n'), 6 * 5 + 1);
  EXPECT_EQ(testing::read_text(dir / "off" / "fig7" / "trials.csv"), plain);
}

// Fig. 5's 0 % point: a KB that knows nothing and uses no defaults gives the uniform prior,
// and asp_pomdp is then POMDP only trial for trial, in every column but the strategy's name
// (the prior once differed from it by 1.7e-18, and 14 of 60 traces parted at the fifth event).
TEST(Cli, NoKnowledgeAndNoDefaultsIsPomdpOnlyBitForBit) {
  const auto dir = testing::temp_dir("cli_zero_knowledge");
  ASSERT_EQ(
      run_cli("run " + config("fig5.json") +
              " --trials 40 --set knowledge=0 --set time_limit=1000 --quiet --out " + dir.string())
          .status,
      0);
  std::ifstream in(dir / "fig5" / "trials.csv");
  std::string header, line;
  std::getline(in, header);
  std::map<std::string, std::map<std::string, std::string>> by_trial;  // trial -> strategy -> row
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream fields(line);
    for (std::string cell; std::getline(fields, cell, ',');) cells.push_back(cell);
    ASSERT_GE(cells.size(), 4u) << line;
    const std::string strategy = cells[3];
    cells[3].clear();
    std::string rest;
    for (const std::string& c : cells) rest += c + ",";
    by_trial[cells[1] + "/" + cells[2]][strategy] = rest;
  }
  ASSERT_EQ(by_trial.size(), 40u);
  for (const auto& [trial, rows] : by_trial) {
    ASSERT_EQ(rows.size(), 2u) << trial;
    EXPECT_EQ(rows.at("pomdp_only"), rows.at("asp_pomdp")) << trial;
  }
}

// An ad-hoc run without --out writes under runs/ of where it is started, never into results/.
TEST(Cli, RunsGoToRunsByDefault) {
  const auto dir = testing::temp_dir("cli_default_out");
  ASSERT_EQ(std::system(("cd " + dir.string() + " && " + ASPOMDP_CLI + " run " +
                         config("smoke.json") + " --trials 1 --quiet")
                            .c_str()),
            0);
  EXPECT_TRUE(std::filesystem::exists(dir / "runs" / "smoke" / "summary.json"));
  EXPECT_FALSE(std::filesystem::exists(dir / "results"));
}

// Files a run names that are not files, a FIFO where a CSV should be, a folder name the system
// refuses: one line each, exit 2, nothing written.
TEST(Cli, WhatIsNotARegularFileIsNamedByTheFileThatNamesIt) {
  const auto dir = testing::temp_dir("cli_not_files");
  std::filesystem::create_directories(dir / "folder");
  testing::write_file(dir / "kb_folder.json", R"({"extends": ")" + config("domain_paper.json") +
                                                  R"(", "kb": ")" + (dir / "folder").string() +
                                                  R"("})");
  expect_input_error(
      run_cli("trial --config " + (dir / "kb_folder.json").string()),
      "kb_folder.json: top level: \"kb\": " + (dir / "folder").string() + ": not a regular file");
  nlohmann::json experiment = nlohmann::json::parse(std::ifstream(config("smoke.json")));
  experiment["domain"] = (dir / "folder").string();
  testing::write_file(dir / "domain_folder.json", experiment.dump());
  expect_input_error(
      run_cli("run " + (dir / "domain_folder.json").string() + " --out " + (dir / "out").string()),
      "domain_folder.json: top level: \"domain\": " + (dir / "folder").string() +
          ": not a regular file");
  ASSERT_EQ(::mkfifo((dir / "rows.csv").c_str(), 0600), 0);
  expect_input_error(run_cli("stats " + (dir / "rows.csv").string() + " --pair a,b"),
                     "rows.csv: not a regular file");
  const std::string long_name(300, 'a');
  expect_input_error(
      run_cli("run " + config("smoke.json") + " --quiet --out " + (dir / long_name).string()),
      long_name + "/smoke: File name too long");
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// The commit protocol. A write that fails (here: a file-size limit, as a full disk would) is an
// error naming the file and errno, and the earlier results stay complete and untouched, with
// no half-written folder beside them; the output probe writes real bytes, so a limit below it
// is refused before the run. A second run into a locked output folder is refused.
TEST(Cli, ResultsAreCommittedWholeOrNotAtAll) {
  const auto dir = testing::temp_dir("cli_commit");
  const std::string out = (dir / "out").string();
  // What a commit killed half-way left is removed by the next commit of the same experiment
  // (it holds the experiment's lock); another experiment's, or a folder not named so, stays.
  for (const char* leftover : {".smoke.new-99999", ".smoke.new-1", ".other.new-5", ".smoke.new-x"})
    std::filesystem::create_directories(dir / "out" / leftover);
  ASSERT_EQ(run_cli("run " + config("smoke.json") + " --quiet --out " + out).status, 0);
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / ".smoke.new-99999"));
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / ".smoke.new-1"));
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / ".other.new-5"));
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / ".smoke.new-x"));
  for (const char* leftover : {".other.new-5", ".smoke.new-x"})
    std::filesystem::remove(dir / "out" / leftover);
  const std::string csv = read_text(dir / "out/smoke/trials.csv"),
                    summary = read_text(dir / "out/smoke/summary.json");
  ASSERT_GT(summary.size(), 8u * 1024);
  for (int kib : {2, 6}) {
    // bash's ulimit -f counts KiB; SIGXFSZ ignored, so the write fails with EFBIG instead.
    const std::string command = "bash -c \"trap '' XFSZ; ulimit -f " + std::to_string(kib) + "; " +
                                std::string(ASPOMDP_CLI) + " run " + config("smoke.json") +
                                " --quiet --seed 9 --out " + out + "\"";
    FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
    std::string err;
    std::array<char, 4096> buffer{};
    size_t n = 0;
    while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
      err.append(buffer.data(), n);
    const int raw = ::pclose(pipe);
    EXPECT_EQ(WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, 2) << err;
    EXPECT_NE(err.find("File too large"), std::string::npos) << err;
    if (kib == 2) {
      EXPECT_NE(err.find("the output directory is not writable"), std::string::npos) << err;
    }
    EXPECT_EQ(read_text(dir / "out/smoke/trials.csv"), csv);
    EXPECT_EQ(read_text(dir / "out/smoke/summary.json"), summary);
    for (const auto& entry : std::filesystem::directory_iterator(dir / "out")) {
      EXPECT_EQ(entry.path().filename(), "smoke") << "left behind: " << entry.path();
    }
  }
  {
    const OutputLock held(dir / "out", "smoke");
    expect_input_error(run_cli("run " + config("smoke.json") + " --quiet --out " + out),
                       "another run is writing these results");
  }
  // Chunks the failed run saved wait in its checkpoint: a plain run says so, --resume completes
  // it once there is room. A run that saved none left no checkpoint: --resume finds the earlier
  // finished result, of another seed, and refuses to pass it off; a plain run replaces it.
  const std::string seed_9 = "run " + config("smoke.json") + " --quiet --seed 9 --out " + out;
  if (std::filesystem::exists(dir / "out/smoke/checkpoint")) {
    expect_input_error(run_cli(seed_9), "holds a partial run");
    ASSERT_EQ(run_cli(seed_9 + " --resume").status, 0);
  } else {
    expect_input_error(run_cli(seed_9 + " --resume"), "finished, but the configuration, seed");
    ASSERT_EQ(run_cli(seed_9).status, 0);
  }
  EXPECT_NE(read_text(dir / "out/smoke/trials.csv"), csv);
}

// Numbers are range-checked before any conversion (1e12 trials once died in the
// allocator, seed -1 became 2^64 - 1, 2.7 trials became 2, --seed -5 was ignored, a huge
// kb_evidence broke the quadrature), and a run too big for memory is refused up front.
TEST(Cli, NumbersAreCheckedBeforeTheyAreConverted) {
  const std::string run = "run " + config("smoke.json") + " --quiet --out " +
                          (testing::temp_dir("cli_numbers") / "o").string();
  expect_input_error(run_cli(run + " --set trials=1e12"),
                     "--set trials=1e+12: must be an integer in [1, 10000000]");
  expect_input_error(run_cli(run + " --set trials=2.7"), "--set trials=2.7: must be an integer");
  expect_input_error(run_cli(run + " --set seed=-1"),
                     "--set seed=-1: must be an integer in [0, 2^53]");
  // Unsigned options neither wrap a sign nor clamp a number too long for 64 bits.
  const std::string unsigned_error = "must be a whole number in 0 .. 2^64 - 1";
  expect_input_error(run_cli(run + " --seed -5"), "--seed: \"-5\" " + unsigned_error);
  expect_input_error(run_cli(run + " --seed 18446744073709551616"), unsigned_error);
  expect_input_error(run_cli(run + " --seed 99999999999999999999999"), unsigned_error);
  expect_input_error(run_cli("trial --config " + config("domain_paper.json") + " --trial 1e3"),
                     "--trial: \"1e3\" " + unsigned_error);
  expect_input_error(run_cli("learn-kernel --out /tmp/never_written --seed -1"),
                     "--seed: \"-1\" " + unsigned_error);
  EXPECT_EQ(
      run_cli("trial --config " + config("domain_paper.json") + " --seed 18446744073709551615")
          .status,
      0);
  // NaN is named in a message, not left out.
  expect_input_error(run_cli(run + " --set time_limit=nan"), "time_limit = NaN: must be positive");
  expect_input_error(run_cli("trial --config " + config("domain_paper.json") + " --knowledge nan"),
                     "--knowledge NaN: must lie in [0, 1]");
  // A door's coordinate of 2^32 + 4 became 4; a key given twice kept the last silently.
  const auto dir = testing::temp_dir("cli_numbers");
  nlohmann::json domain = nlohmann::json::parse(std::ifstream(config("domain_paper.json")));
  domain["kb"] = config("kb_paper.json");
  domain["map"]["doors"][0][0] = 4294967300LL;
  testing::write_file(dir / "doors.json", domain.dump());
  expect_input_error(run_cli("trial --config " + (dir / "doors.json").string()),
                     "doors.json: map.doors[0]: must be [x1, y1, x2, y2], whole numbers in");
  testing::write_file(dir / "twice.json", "{\"experiment\": \"x\",\n \"seed\": 3, \"seed\": 4}");
  expect_input_error(
      run_cli("run " + (dir / "twice.json").string() + " --out " + (dir / "o").string()),
      "twice.json:2:13: key \"seed\" given twice in one object");
  EXPECT_FALSE(std::filesystem::exists(dir / "o"));
  expect_input_error(run_cli(run + " --set kb_evidence=1e308"),
                     "kb_evidence = 1e+308: must lie in [0, 1e6]");
  expect_input_error(run_cli(run + " --set samples=1e308"),
                     "samples = 1e+308: must be a positive integer");
  // Rows stream to disk (a run that cannot fit there is refused up front); --until keeps them
  // in memory, and is refused up front when they cannot fit.
  expect_input_error(
      run_cli("run " + config("fig8.json") +
              " --until 'time:ci95<0.001' --max-trials 10000000 --quiet --out /tmp/never_written"),
      "more than half this machine's memory");
  EXPECT_FALSE(std::filesystem::exists("/tmp/never_written"));
}

// More hostile inputs: null is not "the default"; a domain's time limit of 0 is refused as --set
// refuses it; a 300-character experiment name is refused before any folder is made; clingo's
// multi-line report of an unsafe variable arrives as one line.
TEST(Cli, NullsZeroLimitsLongNamesAndMultiLineErrors) {
  const auto dir = testing::temp_dir("cli_more_hostile");
  const std::string domain = config("domain_paper.json");
  // (Not through "extends": in a merge patch null deletes a key.)
  std::ifstream in(domain);
  nlohmann::json with_null = nlohmann::json::parse(in);
  with_null["kb"] = config("kb_paper.json");
  with_null["scene_time"] = nullptr;
  testing::write_file(dir / "null.json", with_null.dump());
  expect_input_error(run_cli("trial --config " + (dir / "null.json").string()),
                     "\"scene_time\" is null; leave it out to take its default");
  testing::write_file(dir / "zero_limit.json",
                      R"({"extends": ")" + domain + R"(", "search": {"time_limit": 0}})");
  expect_input_error(run_cli("trial --config " + (dir / "zero_limit.json").string()),
                     "\"time_limit\" = 0 is outside");
  testing::write_file(dir / "long.json",
                      R"({"experiment": ")" + std::string(300, 'a') + R"(", "domain": ")" + domain +
                          R"(", "trials": 1, "strategies": [{"strategy": "pomdp_only"}]})");
  expect_input_error(
      run_cli("run " + (dir / "long.json").string() + " --out " + (dir / "out").string()),
      "at most 64 characters");
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  testing::write_file(dir / "unsafe.lp", "p(X) :- q.\n");
  testing::write_file(
      dir / "kb.json",
      R"({"rooms": ["a"], "classes": {"object": null}, "objects": [], "programs": ["unsafe.lp"]})");
  expect_input_error(run_cli("answer-set --kb " + (dir / "kb.json").string()), "unsafe");
}

// Found by the mutation fuzzer (tests/fuzz/mutate_configs.py): each of these was an internal
// error, a message naming the wrong file, a doubled prefix, a run of hours or a silly hint.
TEST(Cli, DefectsTheMutationFuzzerFound) {
  const auto dir = testing::temp_dir("cli_fuzz_found");
  const std::string domain = config("domain_paper.json");
  testing::write_file(dir / "overflow.json",
                      R"({"extends": ")" + domain + R"(", "move_time": -1e999})");
  expect_input_error(run_cli("trial --config " + (dir / "overflow.json").string()),
                     "overflow.json: malformed JSON: number overflow parsing '-1e999'");
  testing::write_file(dir / "device.json", R"({"extends": "/dev/zero"})");
  expect_input_error(run_cli("trial --config " + (dir / "device.json").string()),
                     "device.json: \"extends\": /dev/zero: not a regular file");
  testing::write_file(dir / "x.json",
                      R"({"experiment": "x", "domain": ")" + domain + R"(", "trials": 1,
    "strategies": [{"strategy": 7}]})");
  const CliRun typed =
      run_cli("run " + (dir / "x.json").string() + " --out " + (dir / "out").string());
  expect_input_error(typed, "x.json: strategies[0]: \"strategy\" must be a string");
  EXPECT_EQ(typed.err.find("strategies[0]", typed.err.find("strategies[0]") + 1), std::string::npos)
      << typed.err;
  // Would have simulated 2e10 scenes a trial (hours, not an error).
  expect_input_error(run_cli("trial --config " + domain + " --set time_limit=4294967298"),
                     "time_limit 4.29497e+09 / scene_time 0.2 allows 2.14748e+10 scenes a trial, "
                     "more than the limit of 1e5");
  expect_input_error(
      run_cli("trial --config " + domain +
              " --strategy dynamic_kb --set revision_period=0.01 --set time_limit=1001"),
      "revision_period 0.01 allows more than 1e5 KB revisions a trial");
  // A low-level horizon of 50 would enumerate a policy tree of 2^50 leaves.
  testing::write_file(dir / "horizon.json", R"({"extends": ")" + domain +
                                                R"(", "sensor": {"low_level": {"horizon": 21}}})");
  expect_input_error(run_cli("trial --config " + (dir / "horizon.json").string()),
                     "\"horizon\" = 21 is outside [0, 20]");
  testing::write_file(
      dir / "grid.json",
      R"({"extends": ")" + domain + R"(", "sensor": {"low_level": {"grid_points": 1000001}}})");
  expect_input_error(run_cli("trial --config " + (dir / "grid.json").string()),
                     "\"grid_points\" = 1000001 is outside");
  testing::write_file(
      dir / "calibration.json",
      R"({"extends": ")" + domain + R"(", "search": {"calibration_scenes": 10000000}})");
  expect_input_error(run_cli("trial --config " + (dir / "calibration.json").string()),
                     "\"calibration_scenes\" = 10000000 is outside [10, 1000000]");
  // "kb" is two edits from "w": no hint; a control character from a damaged file never reaches the
  // terminal.
  testing::write_file(dir / "hint.json",
                      R"({"experiment": "x", "domain": ")" + domain + R"(", "trials": 1,
    "strategies": [{"strategy": "asp_pomdp", "kb": 1}]})");
  const CliRun hint =
      run_cli("run " + (dir / "hint.json").string() + " --out " + (dir / "out").string());
  expect_input_error(hint, "unknown key \"kb\"; valid keys");
  testing::write_file(dir / "bell.json", "{\"experiment\": \"a\u0007b\"}");
  const CliRun bell =
      run_cli("run " + (dir / "bell.json").string() + " --out " + (dir / "out").string());
  expect_input_error(bell, "bell.json");
  EXPECT_EQ(bell.err.find('\a'), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

TEST(Cli, KbSizeIsCapped) {
  const auto dir = testing::temp_dir("cli_kb_caps");
  nlohmann::json kb = {
      {"rooms", {"a"}}, {"classes", {{"object", nullptr}}}, {"objects", nlohmann::json::array()}};
  for (int i = 0; i <= 10000; ++i)
    kb["objects"].push_back({{"name", "o" + std::to_string(i)}, {"class", "object"}});
  testing::write_file(dir / "big.json", kb.dump());
  expect_input_error(run_cli("answer-set --kb " + (dir / "big.json").string()),
                     "big.json: top level: \"objects\" lists 10001, more than the limit of 10000");
}

// A run refused after its output folder was checked leaves no empty folder behind.
TEST(Cli, RefusedRunCreatesNoOutputFolder) {
  const auto dir = testing::temp_dir("cli_refused");
  const auto domain = config("domain_office.json");
  testing::write_file(dir / "x.json",
                      R"({"experiment": "x", "domain": ")" + domain + R"(", "trials": 2,
    "strategies": [{"strategy": "asp_pomdp"}], "sweep": {"target_classes": ["humanoidd"]}})");
  expect_input_error(
      run_cli("run " + (dir / "x.json").string() + " --out " + (dir / "out").string()),
      "unknown class \"humanoidd\" (did you mean \"humanoid\"?)");
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  testing::write_file(dir / "y.json", R"({"experiment": "y", "domain": "nowhere.json", "trials": 2,
    "strategies": [{"strategy": "asp_pomdp"}]})");
  expect_input_error(
      run_cli("run " + (dir / "y.json").string() + " --out " + (dir / "out").string()),
      "\"domain\": ");
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  // Refused by the first trial (a time limit no trial could reach): no checkpoint is left to
  // block the next run, and no folder.
  const std::string smoke =
      "run " + config("smoke.json") + " --trials 2 --out " + (dir / "out").string();
  expect_input_error(run_cli(smoke + " --quiet --set time_limit=1e308"),
                     "more than the limit of 1e5");
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  EXPECT_EQ(run_cli(smoke + " --quiet").status, 0);
}

TEST(Cli, RunThenStatsReproducesTheSummaryPairs) {
  const auto dir = testing::temp_dir("cli_run");
  const CliRun run = run_cli("run " + config("smoke.json") +
                             " --trials 4 --threads 2 --quiet --out " + dir.string());
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_TRUE(run.out.empty());
  const auto summary = nlohmann::json::parse(std::ifstream(dir / "smoke/summary.json"));
  EXPECT_EQ(summary["trials"], 4);
  const CliRun stats = run_cli("stats " + (dir / "smoke/trials.csv").string() +
                               " --metric time --pair pomdp_only,asp_pomdp");
  ASSERT_EQ(stats.status, 0) << stats.err;
  const auto tests = nlohmann::json::parse(stats.out);
  ASSERT_EQ(tests.size(), 2u);  // one per sweep point
  EXPECT_EQ(stats.out.back(), '\n');
  EXPECT_GT(std::count(stats.out.begin(), stats.out.end(), '\n'), 10) << "laid out to be read";
  EXPECT_EQ(tests[1]["point_index"], 1);
  for (const auto& pair : summary["pairs"]) {
    if (pair["a"] != "pomdp_only" || pair["b"] != "asp_pomdp" || pair["metric"] != "time") continue;
    const double knowledge = pair["point"]["knowledge"].get<double>();
    const auto& mine = tests[knowledge < 0.5 ? 0 : 1];
    EXPECT_EQ(mine["point"], pair["point"]);  // the swept values, as summary.json names them
    EXPECT_EQ(mine["n"], pair["n"]);
    EXPECT_DOUBLE_EQ(mine["mean_diff"].get<double>(), pair["mean_diff"].get<double>());
    EXPECT_DOUBLE_EQ(mine["p_t"].get<double>(), pair["p_t"].get<double>());
    EXPECT_DOUBLE_EQ(mine["p_wilcoxon"].get<double>(), pair["p_wilcoxon"].get<double>());
  }
  expect_input_error(run_cli("stats " + (dir / "smoke/trials.csv").string() +
                             " --metric time --pair pomdp_only,asp_pomdq"),
                     "no strategy \"asp_pomdq\" (did you mean \"asp_pomdp\"?)");
  expect_input_error(run_cli("stats " + (dir / "smoke/trials.csv").string() +
                             " --metric target_class --pair pomdp_only,asp_pomdp"),
                     "column \"target_class\" holds");
  // asp_only has no time: its cells are empty, so stats finds no pairs, as summary.json has none.
  const CliRun none = run_cli("stats " + (dir / "smoke/trials.csv").string() +
                              " --metric time --pair asp_only,asp_pomdp");
  ASSERT_EQ(none.status, 0) << none.err;
  EXPECT_EQ(nlohmann::json::parse(none.out).size(), 0u);
  // A row twice (it would overwrite its pair), a trial that is not a whole number (it would be
  // paired with another row) and a "nan" or "inf" the run never writes are refused by line.
  std::vector<std::string> lines;
  {
    std::ifstream in(dir / "smoke/trials.csv");
    for (std::string line; std::getline(in, line);) lines.push_back(line);
  }
  const auto split_csv = [](const std::string& line) {  // empty cells kept
    std::vector<std::string> cells(1);
    for (char c : line) {
      if (c == ',') {
        cells.emplace_back();
      } else {
        cells.back().push_back(c);
      }
    }
    return cells;
  };
  const std::vector<std::string> header = split_csv(lines[0]);
  const auto at = [&](const std::string& name) {
    return static_cast<size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const auto damaged = [&](size_t column, const std::string& value, bool duplicate) {
    std::vector<std::string> cells = split_csv(lines[3]);
    if (!duplicate) cells[column] = value;
    std::string text = lines[0] + "\n" + join(cells, ",") + "\n";
    if (duplicate) text += lines[3] + "\n";
    testing::write_file(dir / "bad.csv", text);
    return run_cli("stats " + (dir / "bad.csv").string() + " --pair asp_pomdp,pomdp_only");
  };
  expect_input_error(damaged(0, "", true), "bad.csv:3: point 0, trial 0, strategy " +
                                               split_csv(lines[3])[at("strategy")] +
                                               " again (first at line 2)");
  expect_input_error(damaged(at("trial"), "1.7", false),
                     "bad.csv:2: column \"trial\" holds \"1.7\"");
  expect_input_error(damaged(at("point"), "-1", false), "column \"point\" holds \"-1\"");
  for (const char* value : {"nan", "inf"})
    expect_input_error(damaged(at("time"), value, false), "column \"time\" holds");
}

TEST(Cli, BadRunLeavesEarlierResultsUntouched) {
  const auto dir = testing::temp_dir("cli_run_bad");
  ASSERT_EQ(
      run_cli("run " + config("smoke.json") + " --trials 2 --quiet --out " + dir.string()).status,
      0);
  const auto csv = dir / "smoke/trials.csv";
  const auto before = std::filesystem::last_write_time(csv);
  std::ifstream in(csv);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  expect_input_error(run_cli("run " + config("smoke.json") + " --quiet --out " + dir.string() +
                             " --set tau_minus=1.5"),
                     "tau_minus = 1.5: must lie in (0, 1)");
  expect_input_error(run_cli("run " + config("smoke.json") + " --quiet --out " + dir.string() +
                             " --set knowlege=0.5"),
                     "unknown parameter \"knowlege\" (did you mean \"knowledge\"?)");
  testing::write_file(dir / "a_file", "x");
  expect_input_error(
      run_cli("run " + config("smoke.json") + " --quiet --out " + (dir / "a_file").string()),
      "cannot create the output directory");
  EXPECT_EQ(std::filesystem::last_write_time(csv), before);
  std::ifstream again(csv);
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(again)), {}), text);
}

// Files a command writes where the user says: never over a folder, FIFO, symlink or one of
// the command's own inputs; on a failed write the old file stays and no temporary file is left;
// and output that cannot be written to stdout is an error, not a silent exit 0.
TEST(Cli, OutputPathsAreNeverClobberedAndWriteErrorsAreErrors) {
  namespace fs = std::filesystem;
  const auto dir = testing::temp_dir("cli_output_paths");
  for (const char* name : {"domain_paper.json", "kb_paper.json"})
    fs::copy_file(testing::source_dir() / "configs" / name, dir / name);
  const std::string trial = "trial --config " + (dir / "domain_paper.json").string() + " --trace ";
  const std::string kb = read_text(dir / "kb_paper.json");
  expect_input_error(run_cli(trial + (dir / "kb_paper.json").string()),
                     "is an input of this command");
  EXPECT_EQ(read_text(dir / "kb_paper.json"), kb);
  fs::create_directory(dir / "folder");
  expect_input_error(run_cli(trial + (dir / "folder").string()), "is a folder");
  fs::create_symlink(dir / "kb_paper.json", dir / "link");
  expect_input_error(run_cli(trial + (dir / "link").string()), "is a symbolic link");
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0644), 0);
  expect_input_error(run_cli(trial + (dir / "fifo").string()), "is a FIFO");
  expect_input_error(run_cli(trial + (dir / "nowhere" / "t.jsonl").string()),
                     "t.jsonl: " + (dir / "nowhere").string() +
                         " does not exist; name a file in an existing folder");
  expect_input_error(run_cli(trial + (dir / "fifo" / "t.jsonl").string()), "fifo is not a folder");
  EXPECT_FALSE(fs::exists(dir / "nowhere"));
  expect_input_error(run_cli("learn-kernel --domain " + (dir / "domain_paper.json").string() +
                             " --out " + (dir / "kb_paper.json").string()),
                     "is an input of this command");
  EXPECT_EQ(read_text(dir / "kb_paper.json"), kb);
  // A write that fails part way (files limited to 1 KiB; the trace is longer): the old trace
  // stays whole and nothing else is left in the folder.
  testing::write_file(dir / "t.jsonl", "old\n");
  const std::string limited = "sh -c 'trap \"\" XFSZ; ulimit -f 1; exec " +
                              std::string(ASPOMDP_CLI) + " " + trial + (dir / "t.jsonl").string() +
                              "' >/dev/null 2>" + (dir / "err").string();
  const int raw = std::system(limited.c_str());
  EXPECT_EQ(WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, 2);
  EXPECT_NE(read_text(dir / "err").find("t.jsonl.tmp-"), std::string::npos)
      << read_text(dir / "err");
  EXPECT_EQ(read_text(dir / "t.jsonl"), "old\n");
  fs::remove(dir / "err");
  const CliRun full = run_cli(trial + (dir / "t.jsonl").string() + " > /dev/full");
  expect_input_error(full, "standard output: cannot write");
  const CliRun written = run_cli(trial + (dir / "t.jsonl").string());
  EXPECT_EQ(written.status, 0) << written.err;
  EXPECT_GT(read_text(dir / "t.jsonl").size(), 1000u);
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  for (const char* command : {"strategies", "metrics"})
    expect_input_error(run_cli(std::string(command) + " > /dev/full"), "cannot write");
}

// A kernel file is an input of the trial as much as the domain: a trace over it is refused and
// the kernel stays as it was.
TEST(Cli, ATraceNeverReplacesTheKernelFileTheTrialReads) {
  const auto dir = testing::temp_dir("cli_trace_kernel");
  std::filesystem::copy_file(testing::source_dir() / "configs" / "policy_kernel.json",
                             dir / "k.json");
  const std::string kernel = read_text(dir / "k.json");
  const std::string trial = "trial --config " + config("domain_paper.json") +
                            " --strategy pomdp_only --option policy=kernel --option kernel_file=" +
                            (dir / "k.json").string() + " --trace ";
  expect_input_error(run_cli(trial + (dir / "k.json").string()),
                     "k.json: is an input of this command; name another file");
  EXPECT_EQ(read_text(dir / "k.json"), kernel);
  const CliRun traced = run_cli(trial + (dir / "t.jsonl").string());
  EXPECT_EQ(traced.status, 0) << traced.err;
  EXPECT_GT(read_text(dir / "t.jsonl").size(), 100u);
}

}  // namespace
}  // namespace aspomdp
