// No input can hang a run or take the machine: a run's memory estimated and refused up front,
// clingo's grounding ended at the KB's budget, and SIGINT / SIGTERM obeyed within a second
// while clingo grounds or solves and inside a long POUCT or horizon-planner decision.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "core/base/stop.hpp"
#include "core/kb/asp.hpp"
#include "core/search/lookahead_policy.hpp"
#include "core/search/pouct_policy.hpp"
#include "tests/test_support.hpp"

extern char** environ;

namespace aspomdp {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

using testing::config;
using testing::kStopSeconds;
using testing::read_text;
using testing::start_cli;

struct Ended {
  int status;  // the exit status, or minus the signal that killed it
  double seconds, peak_megabytes;
};

Ended wait_for(pid_t pid, Clock::time_point since) {
  int raw = 0;
  struct rusage usage {};
  ::wait4(pid, &raw, 0, &usage);
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -WTERMSIG(raw),
          std::chrono::duration<double>(Clock::now() - since).count(), usage.ru_maxrss / 1024.0};
}

Ended run_to_end(const std::vector<std::string>& arguments, const fs::path& err) {
  const auto start = Clock::now();
  return wait_for(start_cli(arguments, err, true), start);
}

// Six parameters of ten values each: 10^6 sweep points, one trial each.
fs::path million_point_experiment(const fs::path& dir) {
  const nlohmann::json sweep = {
      {"knowledge", {0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9}},
      {"time_limit", {100, 200, 300, 400, 500, 600, 700, 800, 900, 1000}},
      {"tau_minus", {0.5, 0.55, 0.6, 0.65, 0.7, 0.75, 0.8, 0.85, 0.9, 0.95}},
      {"beta_alpha", {1, 2, 3, 4, 5, 6, 7, 8, 9, 10}},
      {"beta_beta", {1, 2, 3, 4, 5, 6, 7, 8, 9, 10}},
      {"kb_evidence", {0, 1, 2, 3, 4, 5, 6, 7, 8, 9}}};
  const nlohmann::json experiment = {{"experiment", "million"},
                                     {"domain", config("domain_paper.json")},
                                     {"trials", 1},
                                     {"strategies", {{{"strategy", "heuristic"}}}},
                                     {"sweep", sweep}};
  return testing::write_file(dir / "million.json", experiment.dump());
}

TEST(Bounds, AMillionPointSweepIsRefusedUpFrontWithItsEstimate) {
  const fs::path dir = testing::temp_dir("bounds_million");
  const fs::path file = million_point_experiment(dir);
  const Ended end = run_to_end({"run", file.string(), "--threads", "1", "--memory-limit", "21.5",
                                "--out", (dir / "out").string()},
                               dir / "err");
  EXPECT_EQ(end.status, 2);
  // 10^6 x (0.56 MiB + 100 cells x 180 B).
  EXPECT_EQ(read_text(dir / "err"),
            "aspomdp: " + file.string() +
                ": the run needs about 564 GiB (1000000 sweep points x 0.577 MiB), more than the "
                "21.5 GiB of --memory-limit; use fewer sweep points, fewer threads or a smaller "
                "search, or --memory-limit GB to allow more\n");
  EXPECT_LT(end.seconds, 2.0);
  EXPECT_LT(end.peak_megabytes, 100.0);  // the points were never made
  EXPECT_FALSE(fs::exists(dir / "out"));
}

// Without --memory-limit the limit is what the machine has available: 564 GiB is more than any
// machine this runs on has.
TEST(Bounds, TheDefaultLimitIsTheMachinesAvailableMemory) {
  const fs::path dir = testing::temp_dir("bounds_available");
  const Ended end =
      run_to_end({"run", million_point_experiment(dir).string(), "--out", (dir / "out").string()},
                 dir / "err");
  EXPECT_EQ(end.status, 2);
  EXPECT_NE(read_text(dir / "err").find("of this machine's available memory (MemAvailable)"),
            std::string::npos)
      << read_text(dir / "err");
}

// POUCT keeps a node a simulation with a statistics entry per viewpoint: (10^6 + 1) x (16 +
// 100 x 24) bytes on the paper's map.
TEST(Bounds, ATrialsSearchTreeIsEstimatedAgainstTheLimit) {
  const fs::path dir = testing::temp_dir("bounds_trial");
  const Ended end =
      run_to_end({"trial", "--config", config("domain_paper.json"), "--strategy", "pomdp_only",
                  "--option", "policy=pouct", "--option", "simulations=1000000", "--memory-limit",
                  "1", "--trace", (dir / "trace.jsonl").string()},
                 dir / "err");
  EXPECT_EQ(end.status, 2);
  EXPECT_EQ(read_text(dir / "err"),
            "aspomdp: " + config("domain_paper.json") +
                ": the trial needs about 2.25 GiB (the domain, and 2.25 GiB for the search tree), "
                "more than the 1 GiB of --memory-limit; choose a smaller search, or "
                "--memory-limit GB to allow more\n");
  EXPECT_FALSE(fs::exists(dir / "trace.jsonl"));
}

// The paper's KB with a program whose grounding never ends.
fs::path explosive_kb(const fs::path& dir, const nlohmann::json& budget) {
  testing::write_file(dir / "grows.lp", "q(1). q(X+1) :- q(X).\n");
  nlohmann::json kb = nlohmann::json::parse(read_text(config("kb_paper.json")));
  kb["programs"] = {"grows.lp"};
  kb.update(budget);
  return testing::write_file(dir / "kb.json", kb.dump());
}

TEST(Bounds, AnExplosiveProgramEndsAtTheKbsGroundingBudget) {
  const fs::path dir = testing::temp_dir("bounds_grounding");
  const fs::path kb = explosive_kb(dir, {{"grounding_megabytes", 50}});
  Ended end = run_to_end({"prior", "--kb", kb.string(), "--target", "cup"}, dir / "err");
  EXPECT_EQ(end.status, 2);
  const std::string memory = read_text(dir / "err");
  EXPECT_EQ(
      memory.rfind(
          "aspomdp: grounding " + kb.string() + "'s programs exceeded 50 MB of memory after ", 0),
      0u)
      << memory;
  EXPECT_NE(memory.find(" s (grows.lp?); the KB's \"grounding_megabytes\" raises the limit if "
                        "that is expected\n"),
            std::string::npos)
      << memory;
  EXPECT_LT(end.peak_megabytes, 200.0);

  explosive_kb(dir, {{"grounding_seconds", 0.5}});
  end = run_to_end({"answer-set", "--kb", kb.string()}, dir / "err");
  EXPECT_EQ(end.status, 2);
  EXPECT_EQ(read_text(dir / "err"), "aspomdp: grounding " + kb.string() +
                                        "'s programs took more than 0.5 s (grows.lp?); the KB's "
                                        "\"grounding_seconds\" raises the limit if that is "
                                        "expected\n");
  EXPECT_LT(end.seconds, 0.5 + kStopSeconds);
}

// `run` grounds the KB before it makes any folder: the budget leaves nothing behind.
TEST(Bounds, ARunOnAnExplosiveKbEndsBeforeItWritesAnything) {
  const fs::path dir = testing::temp_dir("bounds_grounding_run");
  explosive_kb(dir, {{"grounding_seconds", 0.5}});
  nlohmann::json domain = nlohmann::json::parse(read_text(config("domain_paper.json")));
  domain["kb"] = (dir / "kb.json").string();
  testing::write_file(dir / "domain.json", domain.dump());
  testing::write_file(dir / "grows.json", R"({"experiment": "grows", "domain": "domain.json",
    "trials": 2, "strategies": [{"strategy": "asp_pomdp"}]})");
  const Ended end = run_to_end(
      {"run", (dir / "grows.json").string(), "--out", (dir / "out").string()}, dir / "err");
  EXPECT_EQ(end.status, 2);
  EXPECT_NE(read_text(dir / "err").find("'s programs took more than 0.5 s (grows.lp?)"),
            std::string::npos)
      << read_text(dir / "err");
  EXPECT_FALSE(fs::exists(dir / "out"));
}

// A signal while clingo grounds: `prior` has no handler and dies of it; `run` asks to stop,
// and the watch ends the grounding it cannot interrupt.
TEST(Bounds, SigintAndSigtermStopAGroundingWithinASecond) {
  const fs::path dir = testing::temp_dir("bounds_grounding_signal");
  const fs::path kb = explosive_kb(dir, nlohmann::json::object());
  nlohmann::json domain = nlohmann::json::parse(read_text(config("domain_paper.json")));
  domain["kb"] = kb.string();
  testing::write_file(dir / "domain.json", domain.dump());
  testing::write_file(dir / "grows.json", R"({"experiment": "grows", "domain": "domain.json",
    "trials": 2, "strategies": [{"strategy": "asp_pomdp"}]})");
  const std::vector<std::string> prior = {"prior", "--kb", kb.string(), "--target", "cup"};
  const std::vector<std::string> run = {"run", (dir / "grows.json").string(), "--out",
                                        (dir / "out").string()};
  for (const auto& [arguments, signal, status] :
       std::vector<std::tuple<std::vector<std::string>, int, int>>{
           {prior, SIGINT, -SIGINT}, {run, SIGINT, 130}, {run, SIGTERM, 143}}) {
    const pid_t pid = start_cli(arguments, dir / "err", true);
    std::this_thread::sleep_for(std::chrono::seconds(1));  // well into the grounding
    const auto sent = Clock::now();
    ::kill(pid, signal);
    const Ended end = wait_for(pid, sent);
    EXPECT_EQ(end.status, status) << arguments[0];
    EXPECT_LT(end.seconds, kStopSeconds) << arguments[0];
    if (arguments[0] != "run") continue;
    EXPECT_EQ(read_text(dir / "err"),
              std::string("aspomdp: stopped by ") + (signal == SIGINT ? "SIGINT" : "SIGTERM") +
                  " while grounding " + kb.string() +
                  "'s programs (clingo cannot interrupt a grounding, so the process ends here; a "
                  "run's checkpoint keeps the chunks it had saved)\n");
    EXPECT_FALSE(fs::exists(dir / "out"));
  }
}

// One decision of 10^6 simulations 1000 scenes deep takes tens of seconds: SIGINT stops the run
// in the middle of it.
TEST(Bounds, SigintStopsAPouctDecisionWithinASecond) {
  const fs::path dir = testing::temp_dir("bounds_pouct");
  testing::write_file(dir / "pouct.json",
                      R"({"experiment": "pouct", "domain": ")" + config("domain_paper.json") +
                          R"(", "trials": 1, "strategies": [{"strategy": "pomdp_only",
      "policy": "pouct", "simulations": 1000000, "depth": 1000, "width": 10}]})");
  const pid_t pid = start_cli({"run", (dir / "pouct.json").string(), "--quiet", "--threads", "1",
                               "--out", (dir / "out").string()},
                              dir / "err", true);
  // The checkpoint's manifest is written once start-up is over: then the trial is under way.
  const auto deadline = Clock::now() + std::chrono::seconds(60);
  while (!fs::exists(dir / "out" / "pouct" / "checkpoint" / "manifest.json") &&
         Clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::this_thread::sleep_for(std::chrono::seconds(1));
  const auto sent = Clock::now();
  ::kill(pid, SIGINT);
  const Ended end = wait_for(pid, sent);
  EXPECT_EQ(end.status, 130) << read_text(dir / "err");
  EXPECT_LT(end.seconds, kStopSeconds);
  EXPECT_NE(read_text(dir / "err").find("stopped by SIGINT: "), std::string::npos)
      << read_text(dir / "err");
  EXPECT_NE(read_text(dir / "err").find("0 of 1 chunks saved"), std::string::npos)
      << read_text(dir / "err");
}

// The policies read the flag they are given, and only that one.
TEST(Bounds, PoliciesStopWhenTheirFlagIsSet) {
  const GridMap map = row_of_rooms({"a", "b"}, 3, 3);
  const CellBelief belief(Eigen::VectorXd::Constant(map.cells(), 1.0 / map.cells()));
  const SceneSensorModel model{0.8, 0.2, 0.1};
  SearchContext context{map, belief, model, 0, 1.0};
  context.tau_plus = 0.8;
  std::atomic<int> flag{0};
  PouctSettings settings;
  settings.simulations = 50;
  settings.stop = &flag;
  PouctPolicy pouct(settings, Rng(1, 0, Stream::strategy));
  LookaheadPolicy lookahead(2, 4, &flag);
  EXPECT_NO_THROW(pouct.next_scene(context));
  EXPECT_NO_THROW(lookahead.next_scene(context));
  flag = SIGTERM;
  try {
    pouct.next_scene(context);
    ADD_FAILURE() << "pouct did not stop";
  } catch (const Interrupted& stop) {
    EXPECT_EQ(stop.signal(), SIGTERM);
  }
  EXPECT_THROW(lookahead.next_scene(context), Interrupted);
  settings.stop = nullptr;  // the default: nothing read
  EXPECT_NO_THROW(PouctPolicy(settings, Rng(1, 0, Stream::strategy)).next_scene(context));
  EXPECT_NO_THROW(LookaheadPolicy(2, 4).next_scene(context));
}

// Pigeonhole: 11 pigeons in 10 holes, which clingo takes far longer than the budget to refute
// (13 s with the clingo binary here; 9 in 8 took 0.2 s, no longer than the budget).
constexpr const char* kHardProgram =
    "pigeon(1..11). hole(1..10). 1 { in(P, H) : hole(H) } 1 :- pigeon(P)."
    ":- in(P, H), in(Q, H), P < Q.";

TEST(Bounds, ASolveIsInterruptedAtItsTimeOrByASignal) {
  asp::Control control({"--models=2"});
  control.add("base", kHardProgram);
  control.set_budget({0.2, 0, "grounding test.lp", " (test.lp?)"});
  control.ground();
  auto start = Clock::now();
  try {
    control.solve();
    ADD_FAILURE() << "the solve was not interrupted";
  } catch (const asp::Error& e) {
    EXPECT_STREQ(e.what(),
                 "solving took more than 0.2 s (test.lp?) (the KB's \"grounding_seconds\" bounds "
                 "each solve too)");
  }
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - start).count(), 0.2 + kStopSeconds);

  asp::Control stopped({"--models=2"});
  stopped.add("base", kHardProgram);
  stopped.ground();
  std::thread signal([] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    stop_signal = SIGINT;
  });
  start = Clock::now();
  try {
    stopped.solve();
    ADD_FAILURE() << "the solve was not interrupted";
  } catch (const Interrupted& stop) {
    EXPECT_EQ(stop.signal(), SIGINT);
  }
  signal.join();
  stop_signal = 0;
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - start).count(), 0.2 + kStopSeconds);
}

// A run solves thousands of times a second; the monitor checks every 25 ms and must not be
// woken by each solve (before it was, a wake a solve cost speed.json 8 % of its wall time).
// 2 000 watches in a burst wake it at most once a 25 ms of the burst, plus the first.
TEST(Bounds, ABurstOfSolvesDoesNotWakeTheMonitorEachTime) {
  const asp::Budget budget{10, 0, "solving", ""};
  {
    const asp::Watch first(budget, [] {});
  }  // the monitor's thread started and asleep
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const uint64_t before = asp::Watch::monitor_wakes();
  const auto start = Clock::now();
  for (int i = 0; i < 2000; ++i) {
    const asp::Watch watch(budget, [] {});
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  const uint64_t wakes = asp::Watch::monitor_wakes() - before;
  EXPECT_GE(wakes, 1u);
  EXPECT_LE(static_cast<double>(wakes), 2 + seconds / 0.025) << seconds << " s";
}

}  // namespace
}  // namespace aspomdp
