// Beyond one process through the CLI, as a user runs it: shards merged, MPI ranks, kill -9 then
// --resume, SIGINT and SIGTERM, --until, run.json. Every comparison is byte for byte against
// a plain run of the same configuration.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string_view>
#include <thread>

#include "tests/test_support.hpp"

extern char** environ;

namespace aspomdp {
namespace {

namespace fs = std::filesystem;

using testing::config;
using testing::kStopSeconds;
using testing::read_text;
using testing::start_cli;

int shell(const std::string& command) {
  const int raw = std::system(command.c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

int wait_status(pid_t pid, bool* signalled = nullptr) {
  int raw = 0;
  ::waitpid(pid, &raw, 0);
  if (signalled) *signalled = WIFSIGNALED(raw);
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -WTERMSIG(raw);
}

// The chunk records a checkpoint's chunks.csv holds so far (a torn last one counts too).
size_t chunk_files(const fs::path& checkpoint) {
  std::ifstream in(checkpoint / "chunks.csv", std::ios::binary);
  size_t n = 0;
  for (std::string line; std::getline(in, line);) n += line.rfind("#chunk ", 0) == 0;
  return n;
}

// The records of chunks.csv whose rows are all there: a kill -9 may leave the last one torn,
// and a resume runs that chunk again.
size_t complete_records(const fs::path& checkpoint) {
  std::ifstream in(checkpoint / "chunks.csv", std::ios::binary);
  size_t n = 0;
  for (std::string header; std::getline(in, header);) {
    size_t chunk = 0, first = 0, end = 0, bytes = 0;
    char identity[17] = {};
    if (std::sscanf(header.c_str(), "#chunk %zu %zu %zu %16s %zu", &chunk, &first, &end, identity,
                    &bytes) != 5)
      break;
    std::string rows(bytes, '\0');
    if (!in.read(rows.data(), static_cast<std::streamsize>(bytes))) break;
    ++n;
  }
  return n;
}

void expect_same_result(const fs::path& a, const fs::path& b) {
  const std::string csv = read_text(a / "trials.csv");
  ASSERT_FALSE(csv.empty()) << a;
  EXPECT_EQ(csv, read_text(b / "trials.csv")) << b;
  EXPECT_EQ(read_text(a / "summary.json"), read_text(b / "summary.json")) << b;
}

// A plain run of smoke.json with `trials` trials into dir/plain.
fs::path plain_run(const fs::path& dir, int trials) {
  EXPECT_EQ(shell(std::string(ASPOMDP_CLI) + " run " + config("smoke.json") + " --trials " +
                  std::to_string(trials) + " --quiet --out " + (dir / "plain").string()),
            0);
  return dir / "plain" / "smoke";
}

TEST(ScaleOut, FourShardsOutOfOrderMergeToThePlainRunByteForByte) {
  const fs::path dir = testing::temp_dir("scaleout_shards");
  const fs::path plain = plain_run(dir, 5);
  const std::string cli = std::string(ASPOMDP_CLI) + " run " + config("smoke.json") +
                          " --trials 5 --quiet --out " + (dir / "sharded").string();
  // Any order, any thread count, two at once into a folder that does not exist yet (they
  // once removed each other's freshly made folders).
  ASSERT_EQ(
      shell("(" + cli + " --shard 2/4 --threads 1 & " + cli + " --shard 0/4 --threads 1 & wait)"),
      0);
  ASSERT_EQ(shell(cli + " --shard 3/4 --threads 0"), 0);
  ASSERT_EQ(shell(cli + " --shard 1/4 --threads 2"), 0);
  for (const char* shard : {"0-of-4", "2-of-4"})
    ASSERT_TRUE(fs::exists(dir / "sharded" / "smoke" / "shards" / shard / "rows.csv")) << shard;
  const fs::path merged = dir / "sharded" / "smoke";
  const auto manifest =
      nlohmann::json::parse(read_text(merged / "shards" / "1-of-4" / "manifest.json"));
  EXPECT_EQ(manifest["jobs"], (nlohmann::json{2, 5}));  // 10 jobs: [0,2) [2,5) [5,7) [7,10)
  EXPECT_EQ(manifest["rows"], 36);                      // 3 jobs x 12 strategies
  EXPECT_EQ(manifest["seed"], 3);
  EXPECT_EQ(manifest["shard"], "1/4");
  ASSERT_EQ(shell(std::string(ASPOMDP_CLI) + " merge " + merged.string() + " 2>/dev/null"), 0);
  expect_same_result(plain, merged);
  EXPECT_TRUE(fs::exists(merged / "shards" / "3-of-4" / "rows.csv"));  // kept beside the result
  EXPECT_TRUE(fs::exists(merged / "run.json"));
}

TEST(ScaleOut, MissingMismatchedOrDamagedShardsAreRefused) {
  const fs::path dir = testing::temp_dir("scaleout_bad_shards");
  const std::string cli = std::string(ASPOMDP_CLI) + " run " + config("smoke.json") +
                          " --trials 4 --quiet --out " + (dir / "out").string();
  const std::string merge = std::string(ASPOMDP_CLI) + " merge " +
                            (dir / "out" / "smoke").string() + " 2>" + (dir / "err").string();
  for (int k : {0, 2}) ASSERT_EQ(shell(cli + " --shard " + std::to_string(k) + "/3"), 0);
  EXPECT_EQ(shell(merge), 2);
  EXPECT_NE(read_text(dir / "err").find("jobs 2..4 in no shard (a shard is missing before 2-of-3)"),
            std::string::npos)
      << read_text(dir / "err");
  EXPECT_FALSE(fs::exists(dir / "out" / "smoke" / "trials.csv"));
  // A shard of another seed does not belong to this run.
  ASSERT_EQ(shell(cli + " --shard 1/3 --seed 4"), 0);
  EXPECT_EQ(shell(merge), 2);
  EXPECT_NE(read_text(dir / "err").find("its identity differs"), std::string::npos)
      << read_text(dir / "err");
  ASSERT_EQ(shell(cli + " --shard 1/3"), 0);
  std::ofstream(dir / "out" / "smoke" / "shards" / "1-of-3" / "rows.csv", std::ios::app) << "x\n";
  EXPECT_EQ(shell(merge), 2);
  EXPECT_NE(read_text(dir / "err").find("checksum or row count differs from its manifest"),
            std::string::npos);
  // A manifest without a field merge reads, or with one of the wrong type.
  const fs::path manifest = dir / "out" / "smoke" / "shards" / "2-of-3" / "manifest.json";
  const std::string good = read_text(manifest);
  for (const auto& [key, value] : std::vector<std::pair<std::string, nlohmann::json>>{
           {"jobs", nullptr}, {"checksum", 7}, {"jobs", {3}}}) {
    nlohmann::json damaged = nlohmann::json::parse(good);
    if (value.is_null()) {
      damaged.erase(key);
    } else {
      damaged[key] = value;
    }
    std::ofstream(manifest, std::ios::trunc) << damaged.dump();
    EXPECT_EQ(shell(merge), 2) << key;
    EXPECT_NE(read_text(dir / "err").find("manifest.json: \"" + key + "\" is missing or malformed"),
              std::string::npos)
        << read_text(dir / "err");
  }
  std::ofstream(manifest, std::ios::trunc) << good;
  // A FIFO where a shard's rows should be was read for ever.
  const fs::path rows = dir / "out" / "smoke" / "shards" / "1-of-3" / "rows.csv";
  fs::remove(rows);
  ASSERT_EQ(::mkfifo(rows.c_str(), 0600), 0);
  EXPECT_EQ(shell(merge), 2);
  EXPECT_NE(read_text(dir / "err").find("rows.csv: not a regular file"), std::string::npos)
      << read_text(dir / "err");
  fs::remove(rows);
  ASSERT_EQ(shell(cli + " --shard 1/3"), 0);
  EXPECT_EQ(shell(merge), 0);
  EXPECT_EQ(
      shell(std::string(ASPOMDP_CLI) + " run " + config("smoke.json") + " --shard 3/3 2>/dev/null"),
      2);
}

TEST(ScaleOut, MpiRanksGiveThePlainRun) {
  if (shell("command -v mpirun >/dev/null") != 0)
    GTEST_SKIP() << "mpirun not installed (scripts/setup installs it)";
  const fs::path dir = testing::temp_dir("scaleout_mpi");
  const fs::path plain = plain_run(dir, 5);
  for (int ranks : {2, 3}) {
    const fs::path out = dir / ("ranks" + std::to_string(ranks));
    // As root Open MPI wants both variables; --oversubscribe lets 3 ranks share 2 cores. Under
    // the sanitizer suite the ranks skip leak detection only: Open MPI's plugins leak at exit
    // from code it has already unloaded, which no suppression can name.
    const std::string command =
        "ASAN_OPTIONS=abort_on_error=1:detect_leaks=0 "
        "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "
        "OMPI_MCA_rmaps_base_oversubscribe=1 "
        "mpirun --oversubscribe -n " +
        std::to_string(ranks) + " " + ASPOMDP_CLI + " run " + config("smoke.json") +
        " --trials 5 --mpi --chunk-jobs 1 --quiet --out " + out.string();
    ASSERT_EQ(shell(command), 0) << command;
    expect_same_result(plain, out / "smoke");
    EXPECT_EQ(nlohmann::json::parse(read_text(out / "smoke" / "run.json"))["ranks"], ranks);
  }
}

// The process of MPI rank `rank` whose command line names `marker`; -1 when there is none.
pid_t rank_pid(const std::string& marker, int rank) {
  const std::string wanted = "OMPI_COMM_WORLD_RANK=" + std::to_string(rank);
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string cmdline = read_text(entry.path() / "cmdline");
    if (cmdline.rfind(ASPOMDP_CLI, 0) != 0 || cmdline.find(marker) == std::string::npos) continue;
    std::string environment = read_text(entry.path() / "environ");
    std::replace(environment.begin(), environment.end(), '\0', '\n');
    if (("\n" + environment + "\n").find("\n" + wanted + "\n") != std::string::npos)
      return static_cast<pid_t>(std::stol(name));
  }
  return -1;
}

// A signal to one rank, the first or a worker, stops every rank within seconds; rank 0's
// checkpoint keeps what had arrived, and each rank says what it did.
TEST(ScaleOut, ASignalToAnyMpiRankStopsThemAllAndResumes) {
  if (shell("command -v mpirun >/dev/null") != 0)
    GTEST_SKIP() << "mpirun not installed (scripts/setup installs it)";
  const fs::path dir = testing::temp_dir("scaleout_mpi_signal");
  const fs::path plain = plain_run(dir, 100);
  for (int signalled : {1, 0}) {
    const fs::path out = dir / ("to" + std::to_string(signalled));
    std::vector<std::string> argv = {"env",
                                     "ASAN_OPTIONS=abort_on_error=1:detect_leaks=0",
                                     "OMPI_ALLOW_RUN_AS_ROOT=1",
                                     "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1",
                                     "OMPI_MCA_rmaps_base_oversubscribe=1",
                                     "mpirun",
                                     "--oversubscribe",
                                     "-n",
                                     "3",
                                     ASPOMDP_CLI,
                                     "run",
                                     config("smoke.json"),
                                     "--trials",
                                     "100",
                                     "--mpi",
                                     "--chunk-jobs",
                                     "2",
                                     "--threads",
                                     "1",
                                     "--quiet",
                                     "--out",
                                     out.string()};
    std::vector<char*> raw;
    for (std::string& a : argv) raw.push_back(a.data());
    raw.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    const std::string err = (dir / "err").string();
    posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    pid_t mpirun = -1;
    ASSERT_EQ(posix_spawnp(&mpirun, "env", &actions, nullptr, raw.data(), environ), 0);
    posix_spawn_file_actions_destroy(&actions);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    // Past every rank's start-up: each rank runs a trial range at both points in turn (they
    // share trials), so by its second chunk it has grounded the KB for each; a signal during a
    // grounding ends a rank at once (clingo cannot interrupt one), which another test covers.
    while (chunk_files(out / "smoke" / "checkpoint") < 9 &&
           std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    const pid_t rank = rank_pid(out.string(), signalled);
    ASSERT_GT(rank, 0) << "rank " << signalled << " not found";
    const auto sent = std::chrono::steady_clock::now();
    ::kill(rank, SIGTERM);
    EXPECT_EQ(wait_status(mpirun), 143) << read_text(dir / "err");
    // Each rank stops between two jobs (tens of milliseconds here) and then waits for the
    // others: a few seconds at most, against the 10 s after which a rank gives up on the rest.
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count(), 8.0);
    const std::string text = read_text(dir / "err");
    const std::string by = signalled == 0 ? "rank 0 stopped by SIGTERM: "
                                          : "rank 0 stopped (SIGTERM sent to rank 1): ";
    EXPECT_NE(text.find(by), std::string::npos) << text;
    EXPECT_NE(text.find("chunks saved; run the same command with --resume"), std::string::npos)
        << text;
    for (int r : {1, 2}) {
      EXPECT_NE(text.find("rank " + std::to_string(r) + " stopped"), std::string::npos) << text;
    }
    EXPECT_NE(text.find("chunks to rank 0, which keeps the checkpoint"), std::string::npos) << text;
    EXPECT_EQ(text.find("did not stop in time"), std::string::npos) << text;
    EXPECT_EQ(text.find(": 0 of 100 chunks saved"), std::string::npos) << text;
    ASSERT_EQ(shell(std::string(ASPOMDP_CLI) + " run " + config("smoke.json") +
                    " --trials 100 --chunk-jobs 2 --quiet --resume --out " + out.string()),
              0);
    expect_same_result(plain, out / "smoke");
  }
}

// smoke.json at 100 trials (200 jobs, 100 chunks of 2) on one thread into DIR/out: far from
// done when a test kills it.
std::vector<std::string> chunked_run(const fs::path& dir) {
  return {"run",
          config("smoke.json"),
          "--trials",
          "100",
          "--quiet",
          "--chunk-jobs",
          "2",
          "--threads",
          "1",
          "--out",
          (dir / "out").string()};
}

// Starts `args` and kills it with SIGKILL once `checkpoint` holds `records` chunk records;
// false when the run ended before it was killed.
bool killed_at(const std::vector<std::string>& args, const fs::path& checkpoint, size_t records,
               const fs::path& err) {
  const pid_t pid = start_cli(args, err);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (chunk_files(checkpoint) < records && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ::kill(pid, SIGKILL);
  bool signalled = false;
  wait_status(pid, &signalled);
  return signalled;
}

TEST(ScaleOut, KillNineHalfWayThenResumeGivesTheUninterruptedRun) {
  const fs::path dir = testing::temp_dir("scaleout_resume");
  const fs::path plain = plain_run(dir, 100);
  const fs::path checkpoint = dir / "out" / "smoke" / "checkpoint";
  ASSERT_TRUE(killed_at(chunked_run(dir), checkpoint, 20, dir / "err"))
      << "the run ended before it was killed";
  const size_t saved = complete_records(checkpoint);
  ASSERT_GE(saved, 20u);
  ASSERT_LT(saved, 100u);
  // A plain run into it says there is a partial run and refuses; --resume continues it.
  const std::string cli = std::string(ASPOMDP_CLI) + " run " + config("smoke.json") +
                          " --trials 100 --quiet --chunk-jobs 2 --out " + (dir / "out").string();
  EXPECT_EQ(shell(cli + " 2>" + (dir / "err").string()), 2);
  EXPECT_NE(read_text(dir / "err").find("holds a partial run"), std::string::npos)
      << read_text(dir / "err");
  EXPECT_EQ(shell(cli + " --resume --set tau_minus=0.6 2>" + (dir / "err").string()), 2);
  EXPECT_NE(read_text(dir / "err").find("differ from the checkpoint's"), std::string::npos)
      << read_text(dir / "err");
  ASSERT_EQ(shell(cli + " --resume"), 0);
  expect_same_result(plain, dir / "out" / "smoke");
  // Only the unfinished work was redone.
  const auto provenance = nlohmann::json::parse(read_text(dir / "out" / "smoke" / "run.json"));
  EXPECT_EQ(provenance["jobs_resumed"].get<size_t>(), 2 * saved);
  EXPECT_EQ(provenance["jobs_run"].get<size_t>(), 200 - 2 * saved);
  EXPECT_FALSE(fs::exists(checkpoint));
}

// kill -9 at three points, each time resuming the same checkpoint; then a record torn in the
// middle (the file cut short) and one whose rows were changed on disk (its checksum no longer
// holds). Each resume keeps the records before the first bad one, runs the rest, and ends in
// the bytes of the uninterrupted run.
TEST(ScaleOut, KillsAndDamagedRecordsResumeToTheUninterruptedRun) {
  const fs::path dir = testing::temp_dir("scaleout_damage");
  const fs::path plain = plain_run(dir, 100);
  const std::vector<std::string> run = chunked_run(dir);
  std::vector<std::string> resume = run;
  resume.push_back("--resume");
  const fs::path checkpoint = dir / "out" / "smoke" / "checkpoint";
  for (const size_t at : {6u, 14u, 24u}) {
    ASSERT_TRUE(killed_at(at == 6 ? run : resume, checkpoint, at, dir / "err"))
        << "the run ended before it was killed at " << at;
  }
  std::string records = read_text(checkpoint / "chunks.csv");
  const size_t kept = chunk_files(checkpoint);
  ASSERT_GE(kept, 24u);
  // Change a row of the fifth record, and cut the file inside the last one.
  size_t fifth = 0;
  for (int i = 0; i < 4; ++i) fifth = records.find("#chunk ", fifth + 1);  // the first is at 0
  const size_t row = records.find('\n', fifth) + 1;
  records[row + 20] = records[row + 20] == '1' ? '2' : '1';
  records.resize(records.rfind("#chunk ") + 30);
  std::ofstream(checkpoint / "chunks.csv", std::ios::binary | std::ios::trunc) << records;
  ASSERT_EQ(shell(std::string(ASPOMDP_CLI) + " run " + config("smoke.json") +
                  " --trials 100 --quiet --chunk-jobs 2 --resume --out " + (dir / "out").string() +
                  " 2>" + (dir / "err").string()),
            0);
  expect_same_result(plain, dir / "out" / "smoke");
  // The damage is reported by record, once, on one line.
  const std::string err = read_text(dir / "err");
  // (The records follow the order the chunks ran in: the trial ranges, each at every point,
  // since the sweep's points share trials.)
  EXPECT_NE(err.find("chunks.csv: record 5 (chunk "), std::string::npos) << err;
  EXPECT_NE(err.find(") fails its checksum (damaged on disk)"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  // The four records before the changed one were reused; everything from it on ran again.
  const auto provenance = nlohmann::json::parse(read_text(dir / "out" / "smoke" / "run.json"));
  EXPECT_EQ(provenance["jobs_resumed"].get<size_t>(), 2u * 4u);
  // Where the time went: the main thread's phases add up to no more than the run's wall time,
  // and clingo's share lies within the trials' thread time.
  const auto& phases = provenance["phases"];
  ASSERT_EQ(phases.size(), 6u) << phases.dump();
  for (const auto& [name, seconds] : phases.items()) EXPECT_GE(seconds.get<double>(), 0) << name;
  EXPECT_LE(phases["start_up_seconds"].get<double>() + phases["trials_seconds"].get<double>() +
                phases["checkpoint_wait_seconds"].get<double>(),
            provenance["wall_seconds"].get<double>());
  EXPECT_GT(phases["clingo_thread_seconds"].get<double>(), 0);
  EXPECT_LE(phases["clingo_thread_seconds"].get<double>(),
            phases["trial_thread_seconds"].get<double>());
  // smoke's points differ in knowledge: no two draw the same world, so no cache is kept.
  EXPECT_EQ(provenance["answer_cache"]["lookups"].get<double>(), 0);
}

// The domain and KB files are part of a run as much as the experiment file: a resume or a merge
// after either changed is refused, naming the file; put back, the run goes on to the
// uninterrupted run's bytes.
TEST(ScaleOut, AChangedDomainOrKbFileIsRefusedOnResumeAndMerge) {
  const fs::path dir = testing::temp_dir("scaleout_inputs");
  const fs::path cfg = dir / "cfg";
  fs::create_directories(cfg);
  for (const char* name : {"smoke.json", "domain_paper.json", "kb_paper.json"})
    fs::copy_file(testing::source_dir() / "configs" / name, cfg / name);
  const fs::path plain = plain_run(dir, 100);
  std::vector<std::string> run = chunked_run(dir);
  run[1] = (cfg / "smoke.json").string();
  ASSERT_TRUE(killed_at(run, dir / "out" / "smoke" / "checkpoint", 4, dir / "err"));
  const std::string domain = read_text(cfg / "domain_paper.json");
  std::string edited = domain;
  const size_t at = edited.find("\"p_default\": 0.8");
  ASSERT_NE(at, std::string::npos);
  edited.replace(at, 16, "\"p_default\": 0.3");
  std::ofstream(cfg / "domain_paper.json", std::ios::trunc) << edited;
  std::string resume;
  for (const std::string& a : run) resume += " " + a;
  resume = std::string(ASPOMDP_CLI) + resume + " --resume 2>" + (dir / "err").string();
  EXPECT_EQ(shell(resume), 2);
  EXPECT_NE(read_text(dir / "err").find("domain_paper.json has changed (fnv1a "), std::string::npos)
      << read_text(dir / "err");
  EXPECT_NE(read_text(dir / "err").find(" now) since the checkpoint was written"),
            std::string::npos)
      << read_text(dir / "err");
  std::ofstream(cfg / "domain_paper.json", std::ios::trunc) << domain;
  ASSERT_EQ(shell(resume), 0) << read_text(dir / "err");
  expect_same_result(plain, dir / "out" / "smoke");
  // Shards, then the KB edited before the merge.
  const std::string shard = std::string(ASPOMDP_CLI) + " run " + (cfg / "smoke.json").string() +
                            " --trials 4 --quiet --out " + (dir / "sharded").string();
  for (int k : {0, 1}) ASSERT_EQ(shell(shard + " --shard " + std::to_string(k) + "/2"), 0);
  std::ofstream(cfg / "kb_paper.json", std::ios::app) << "\n";
  EXPECT_EQ(shell(std::string(ASPOMDP_CLI) + " merge " + (dir / "sharded" / "smoke").string() +
                  " 2>" + (dir / "err").string()),
            2);
  EXPECT_NE(read_text(dir / "err").find(" now) since the shards ran"), std::string::npos)
      << read_text(dir / "err");
  EXPECT_NE(read_text(dir / "err").find("kb_paper.json has changed (fnv1a "), std::string::npos)
      << read_text(dir / "err");
  EXPECT_FALSE(fs::exists(dir / "sharded" / "smoke" / "trials.csv"));
}

// Plain runs, shards and merges share one lock per experiment folder: a plain run never
// replaces a folder with shards in it, running or finished, and a shard never starts beside a
// plain run.
TEST(ScaleOut, PlainRunsAndShardsNeverClobberEachOther) {
  const fs::path dir = testing::temp_dir("scaleout_locks");
  const std::string out = (dir / "out").string();
  const std::string cli = std::string(ASPOMDP_CLI) + " run " + config("smoke.json") +
                          " --trials 4 --quiet --out " + out;
  // A shard still running: a plain run (and a merge) into the same folder is refused.
  std::vector<std::string> running = chunked_run(dir);
  running.insert(running.end(), {"--shard", "0/2"});
  const fs::path shard_checkpoint = dir / "out" / "smoke" / "shards" / "0-of-2.checkpoint";
  const pid_t pid = start_cli(running, dir / "shard_err");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (chunk_files(shard_checkpoint) < 2 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  EXPECT_EQ(shell(cli + " 2>" + (dir / "err").string()), 2);
  EXPECT_NE(read_text(dir / "err").find("another run is writing these results"), std::string::npos)
      << read_text(dir / "err");
  ::kill(pid, SIGKILL);
  wait_status(pid);
  EXPECT_GE(chunk_files(shard_checkpoint), 2u);  // the running shard's work is still there
  // Finished shards: a plain run refuses to replace them.
  fs::remove_all(dir / "out");
  ASSERT_EQ(shell(cli + " --shard 0/2"), 0);
  EXPECT_EQ(shell(cli + " 2>" + (dir / "err").string()), 2);
  EXPECT_NE(read_text(dir / "err").find("holds 1 shard folder(s) of a split run"),
            std::string::npos)
      << read_text(dir / "err");
  EXPECT_EQ(shell(cli + " --until \"time:ci95<5\" 2>" + (dir / "err").string()), 2);
  EXPECT_NE(read_text(dir / "err").find("holds 1 shard folder(s)"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "out" / "smoke" / "shards" / "0-of-2" / "rows.csv"));
  ASSERT_EQ(shell(cli + " --shard 1/2"), 0);
  ASSERT_EQ(shell(std::string(ASPOMDP_CLI) + " merge " + out + "/smoke 2>/dev/null"), 0);
  // A plain run while one holds the folder: a shard is refused too.
  const pid_t plain = start_cli({"run", config("smoke.json"), "--trials", "100", "--quiet",
                                 "--threads", "1", "--out", (dir / "other").string()},
                                dir / "plain_err");
  const fs::path lock = dir / "other" / ".smoke.lock";
  const auto started = std::chrono::steady_clock::now();
  while (!fs::exists(lock) && std::chrono::steady_clock::now() < started + std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  EXPECT_EQ(shell(std::string(ASPOMDP_CLI) + " run " + config("smoke.json") +
                  " --trials 100 --quiet --shard 0/2 --out " + (dir / "other").string() + " 2>" +
                  (dir / "err").string()),
            2);
  EXPECT_NE(read_text(dir / "err").find("another run is writing these results"), std::string::npos)
      << read_text(dir / "err");
  ::kill(plain, SIGKILL);
  wait_status(plain);
}

TEST(ScaleOut, SigintAndSigtermStopWithinASecondAndLeaveAResumableCheckpoint) {
  const fs::path dir = testing::temp_dir("scaleout_signals");
  const fs::path plain = plain_run(dir, 30);
  const std::vector<std::string> run = {
      "run",   config("smoke.json"),  "--trials", "30", "--quiet", "--chunk-jobs", "2",
      "--out", (dir / "out").string()};
  for (const auto& [signal, status] :
       std::vector<std::pair<int, int>>{{SIGINT, 130}, {SIGTERM, 143}}) {
    const pid_t pid = start_cli(signal == SIGINT ? run : [&] {
      std::vector<std::string> resume = run;
      resume.push_back("--resume");
      return resume;
    }(), dir / "err");
    const fs::path checkpoint = dir / "out" / "smoke" / "checkpoint";
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (chunk_files(checkpoint) < (signal == SIGINT ? 3u : 8u) &&
           std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    const auto sent = std::chrono::steady_clock::now();
    ::kill(pid, signal);
    EXPECT_EQ(wait_status(pid), status);
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count(),
              kStopSeconds);
    const std::string err = read_text(dir / "err");
    EXPECT_NE(err.find(signal == SIGINT ? "stopped by SIGINT" : "stopped by SIGTERM"),
              std::string::npos)
        << err;
    EXPECT_NE(err.find("chunks saved; run the same command with --resume"), std::string::npos)
        << err;
  }
  ASSERT_EQ(shell(std::string(ASPOMDP_CLI) + " run " + config("smoke.json") +
                  " --trials 30 --quiet --chunk-jobs 2 --resume --out " + (dir / "out").string()),
            0);
  expect_same_result(plain, dir / "out" / "smoke");
}

// One trial that runs for seconds (four 400 x 400 rooms, the horizon planner): SIGTERM stops
// it within a second, in the middle of the trial, not after it.
TEST(ScaleOut, ASignalStopsALongTrialInTheMiddle) {
  const fs::path dir = testing::temp_dir("scaleout_long_trial");
  nlohmann::json domain = nlohmann::json::parse(read_text(config("domain_paper.json")));
  domain["kb"] = config("kb_paper.json");
  for (size_t r = 0; r < 4; ++r) {
    domain["map"]["rooms"][r]["x"] = 400 * r;
    domain["map"]["rooms"][r]["width"] = domain["map"]["rooms"][r]["height"] = 400;
  }
  domain["map"]["doors"] = {{399, 2, 400, 2}, {799, 2, 800, 2}, {1199, 2, 1200, 2}};
  domain["search"]["calibration_scenes"] = 200;
  std::ofstream(dir / "domain.json") << domain.dump();
  std::ofstream(dir / "long.json") << R"({"experiment": "long", "domain": "domain.json",
    "trials": 1, "strategies": [{"strategy": "pomdp_only", "policy": "lookahead", "horizon": 3}]})";
  const pid_t pid = start_cli({"run", (dir / "long.json").string(), "--quiet", "--threads", "1",
                               "--out", (dir / "out").string()},
                              dir / "err");
  // The checkpoint's manifest is written once start-up is over: then the trial is under way.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!fs::exists(dir / "out" / "long" / "checkpoint" / "manifest.json") &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::this_thread::sleep_for(std::chrono::seconds(1));
  const auto sent = std::chrono::steady_clock::now();
  ::kill(pid, SIGTERM);
  EXPECT_EQ(wait_status(pid), 143) << read_text(dir / "err");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count(),
            kStopSeconds);
  EXPECT_NE(read_text(dir / "err").find("0 of 1 chunks saved"), std::string::npos)
      << read_text(dir / "err");
}

TEST(ScaleOut, UntilEqualsThePlainRunAtItsFinalTrialCount) {
  const fs::path dir = testing::temp_dir("scaleout_until");
  ASSERT_EQ(
      shell(std::string(ASPOMDP_CLI) + " run " + config("smoke.json") +
            " --quiet --until 'time:ci95<40' --max-trials 60 --out " + (dir / "until").string()),
      0);
  const auto provenance = nlohmann::json::parse(read_text(dir / "until" / "smoke" / "run.json"));
  const int final_trials = provenance["until"]["final_trials"].get<int>();
  EXPECT_EQ(final_trials % 6, 0);  // batches of the file's 6 trials
  EXPECT_GT(final_trials, 6);      // one batch is not precise enough for 40 s
  EXPECT_LE(final_trials, 60);
  const auto summary = nlohmann::json::parse(read_text(dir / "until" / "smoke" / "summary.json"));
  EXPECT_EQ(summary["trials"], final_trials);
  // The stopping rule held at the end (or the cap was reached): every defined half-width < 40.
  if (final_trials < 60) {
    for (const auto& point : summary["points"]) {
      for (const auto& [name, metrics] : point["strategies"].items()) {
        if (metrics["time"]["n"].get<int>() == 0) continue;
        EXPECT_LT(
            (metrics["time"]["ci95"][1].get<double>() - metrics["time"]["ci95"][0].get<double>()) /
                2,
            40)
            << name;
      }
    }
  }
  const fs::path plain = plain_run(dir, final_trials);
  expect_same_result(plain, dir / "until" / "smoke");
}

TEST(ScaleOut, RunJsonRecordsProvenanceAndSummaryStaysFreeOfIt) {
  const fs::path dir = testing::temp_dir("scaleout_provenance");
  const fs::path plain = plain_run(dir, 2);
  const auto run = nlohmann::json::parse(read_text(plain / "run.json"));
  for (const char* key : {"argv", "threads", "ranks", "started", "wall_seconds", "host",
                          "git_revision", "versions"}) {
    EXPECT_TRUE(run.contains(key)) << key;
  }
  EXPECT_EQ(run["versions"]["clingo"].get<std::string>().rfind("5.4", 0), 0u);
  for (const char* key : {"onetbb", "boost", "compiler"})
    EXPECT_FALSE(run["versions"][key].get<std::string>().empty());
  EXPECT_EQ(run["argv"][1], "run");
  const std::string summary = read_text(plain / "summary.json");
  EXPECT_EQ(summary.find("\"host\""), std::string::npos);
  EXPECT_EQ(summary.find("\"started\""), std::string::npos);
  EXPECT_EQ(summary.find("wall_seconds"), std::string::npos);
}

// scripts/slurm-array.sh's shard and merge steps, run locally as an array job would run them.
// As sbatch runs it: a copy of the script in a spool folder of its own, the binary named only
// by the ASPOMDP that submit exports, one task killed half-way and requeued, then the merge.
TEST(ScaleOut, TheSlurmRecipeRunsAsSbatchRunsIt) {
  const fs::path dir = testing::temp_dir("scaleout_slurm");
  const fs::path plain = plain_run(dir, 60);
  const fs::path source = testing::source_dir() / "scripts" / "slurm-array.sh";
  // Submission: an array of 3 shard tasks, then a merge that waits for all of them, each told
  // where the binary is, with the config and the output folder made absolute.
  const fs::path bin = dir / "bin";
  fs::create_directories(bin);
  testing::write_file(bin / "sbatch", "#!/bin/sh\necho \"$*\" >> " + (dir / "sbatch.log").string() +
                                          "\necho 4242\n");
  fs::permissions(bin / "sbatch", fs::perms::owner_all);
  fs::create_directories(dir / "work" / "configs");
  for (const char* file : {"smoke.json", "domain_paper.json", "kb_paper.json"})
    fs::copy_file(config(file), dir / "work" / "configs" / file);
  ASSERT_EQ(shell("cd " + (dir / "work").string() + " && PATH=" + bin.string() +
                  ":$PATH ASPOMDP=" + ASPOMDP_CLI + " " + source.string() +
                  " submit configs/smoke.json 3 out --trials 60 >/dev/null"),
            0);
  const std::string log = read_text(dir / "sbatch.log");
  EXPECT_NE(log.find("--array=0-2"), std::string::npos) << log;
  EXPECT_NE(log.find("--dependency=afterok:4242"), std::string::npos) << log;
  EXPECT_NE(log.find(std::string("--export=ALL,ASPOMDP=") + ASPOMDP_CLI), std::string::npos) << log;
  const std::string cfg = (dir / "work" / "configs" / "smoke.json").string();
  const std::string out = (dir / "work" / "out").string();
  EXPECT_NE(log.find("shard " + cfg + " 3 " + out + " --trials 60"), std::string::npos) << log;
  // The spool copy, run from another folder with nothing of this tree near it.
  const fs::path spool = dir / "spool" / "job4242";
  fs::create_directories(spool);
  fs::copy_file(source, spool / "slurm_script");
  fs::permissions(spool / "slurm_script", fs::perms::owner_all);
  const std::string task_args = " shard " + cfg + " 3 " + out + " --trials 60 --threads 1";
  const std::string in_spool = "cd " + spool.string() + " && PATH=/usr/bin:/bin ";
  EXPECT_EQ(shell(in_spool + "SLURM_ARRAY_TASK_ID=0 ./slurm_script" + task_args + " 2>" +
                  (dir / "err").string()),
            2);
  EXPECT_NE(read_text(dir / "err").find("no aspomdp binary: set ASPOMDP"), std::string::npos)
      << read_text(dir / "err");
  const std::string task = in_spool + "ASPOMDP=" + ASPOMDP_CLI + " SLURM_ARRAY_TASK_ID=";
  for (int k : {2, 0})
    ASSERT_EQ(shell(task + std::to_string(k) + " ./slurm_script" + task_args), 0);
  // Task 1 killed half-way (a time limit, a node lost), then requeued: it continues. The
  // script ends in exec, so the process started is, in the end, the binary itself.
  const fs::path checkpoint = dir / "work" / "out" / "smoke" / "shards" / "1-of-3.checkpoint";
  std::string line = task + "1 exec ./slurm_script" + task_args + " --chunk-jobs 1";
  std::vector<char*> argv = {const_cast<char*>("/bin/sh"), const_cast<char*>("-c"), line.data(),
                             nullptr};
  pid_t pid = -1;
  ASSERT_EQ(posix_spawn(&pid, "/bin/sh", nullptr, nullptr, argv.data(), environ), 0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (chunk_files(checkpoint) < 3 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ::kill(pid, SIGKILL);
  wait_status(pid);
  ASSERT_GE(chunk_files(checkpoint), 3u);
  ASSERT_FALSE(fs::exists(checkpoint.parent_path() / "rows.csv"))
      << "the task ended before it was killed";
  ASSERT_EQ(shell(task + "1 ./slurm_script" + task_args + " --chunk-jobs 1"), 0);
  ASSERT_EQ(shell(in_spool + "ASPOMDP=" + ASPOMDP_CLI + " ./slurm_script merge " + cfg + " 3 " +
                  out + " --trials 60 2>/dev/null"),
            0);
  expect_same_result(plain, dir / "work" / "out" / "smoke");
}

// The shard example of docs/scale-out.md, word for word, with the built program on the PATH:
// from a folder laid out as the repository's root (configs/ beside runs/) and, with the
// experiment file named by its absolute path, from any other folder. Both merge to a plain
// run's bytes.
TEST(ScaleOut, TheDocsShardExampleMergesFromAnyFolder) {
  const std::string readme = read_text(testing::source_dir() / "docs" / "scale-out.md");
  const size_t at = readme.find("`for k in 0 1 2 3; do aspomdp run configs/fig4.json");
  ASSERT_NE(at, std::string::npos) << "docs/scale-out.md's shard example moved";
  const std::string example = readme.substr(at + 1, readme.find('`', at + 1) - at - 1);
  ASSERT_NE(example.find("aspomdp merge runs/fig4"), std::string::npos) << example;
  const fs::path dir = testing::temp_dir("scaleout_readme_shards");
  const std::string path =
      "export PATH=" + fs::path(ASPOMDP_CLI).parent_path().string() + ":$PATH; ";
  fs::create_directories(dir / "root");
  fs::create_directory_symlink(testing::source_dir() / "configs", dir / "root" / "configs");
  ASSERT_EQ(shell("cd " + (dir / "root").string() + " && " + path + "{ " + example + "; } 2>" +
                  (dir / "err").string()),
            0)
      << read_text(dir / "err");
  ASSERT_EQ(shell(std::string(ASPOMDP_CLI) + " run " + config("fig4.json") + " --quiet --out " +
                  (dir / "plain").string()),
            0);
  expect_same_result(dir / "plain" / "fig4", dir / "root" / "runs" / "fig4");
  std::string elsewhere = example;
  for (size_t k = elsewhere.find("configs/"); k != std::string::npos;
       k = elsewhere.find("configs/", k + config("").size()))
    elsewhere.replace(k, 8, config(""));
  fs::create_directories(dir / "elsewhere");
  ASSERT_EQ(shell("cd " + (dir / "elsewhere").string() + " && " + path + "{ " + elsewhere +
                  "; } 2>" + (dir / "err").string()),
            0)
      << elsewhere << "\n"
      << read_text(dir / "err");
  expect_same_result(dir / "plain" / "fig4", dir / "elsewhere" / "runs" / "fig4");
}

// Shards run with a relative config path, merged with an absolute one (and the other way), from
// another folder, with a trailing slash or as "." from inside the experiment's folder.
TEST(ScaleOut, ShardsMergeWhateverPathsTheyWereGiven) {
  const fs::path dir = testing::temp_dir("scaleout_shard_paths");
  fs::create_directories(dir / "work" / "configs");
  for (const char* file : {"smoke.json", "domain_paper.json", "kb_paper.json"})
    fs::copy_file(config(file), dir / "work" / "configs" / file);
  const fs::path plain = plain_run(dir, 4);
  const std::string cli = std::string(ASPOMDP_CLI);
  const std::string in_work = "cd " + (dir / "work").string() + " && ";
  ASSERT_EQ(shell(in_work + cli + " run configs/smoke.json --trials 4 --quiet --shard 0/2"), 0);
  ASSERT_EQ(shell(cli + " run " + (dir / "work" / "configs" / "smoke.json").string() +
                  " --trials 4 --quiet --shard 1/2 --out " + (dir / "work" / "runs").string()),
            0);
  ASSERT_EQ(shell("cd " + dir.string() + " && " + cli + " merge work/runs/smoke/ 2>" +
                  (dir / "err").string()),
            0)
      << read_text(dir / "err");
  expect_same_result(plain, dir / "work" / "runs" / "smoke");
  ASSERT_EQ(shell("cd " + (dir / "work" / "runs" / "smoke").string() + " && " + cli +
                  " merge . 2>" + (dir / "err").string()),
            0)
      << read_text(dir / "err");
  expect_same_result(plain, dir / "work" / "runs" / "smoke");
  // An input edited since: the message names the file with its old and new hash.
  std::ofstream(dir / "work" / "configs" / "kb_paper.json", std::ios::app) << "\n";
  EXPECT_EQ(shell(in_work + cli + " merge runs/smoke 2>" + (dir / "err").string()), 2);
  const std::string err = read_text(dir / "err");
  EXPECT_NE(err.find("configs/kb_paper.json has changed (fnv1a "), std::string::npos) << err;
  EXPECT_NE(err.find(" then, "), std::string::npos) << err;
  EXPECT_NE(err.find("put the file back as it was, or run every shard again"), std::string::npos)
      << err;
}

// --resume on a finished run or shard: nothing to do when nothing changed, refused (naming the
// file) when an input did, so old results are never passed off as the edited configuration's.
TEST(ScaleOut, ResumingAFinishedRunChecksItsInputs) {
  const fs::path dir = testing::temp_dir("scaleout_resume_finished");
  fs::create_directories(dir / "configs");
  for (const char* file : {"smoke.json", "domain_paper.json", "kb_paper.json"})
    fs::copy_file(config(file), dir / "configs" / file);
  const std::string run =
      "cd " + dir.string() + " && " + ASPOMDP_CLI + " run configs/smoke.json --trials 3 --out out";
  const std::string shard = "cd " + dir.string() + " && " + ASPOMDP_CLI +
                            " run configs/smoke.json --trials 3 --out split --shard 0/2";
  ASSERT_EQ(shell(run + " --quiet"), 0);
  ASSERT_EQ(shell(shard + " --quiet"), 0);
  const std::string csv = read_text(dir / "out" / "smoke" / "trials.csv");
  const std::string run_json = read_text(dir / "out" / "smoke" / "run.json");
  ASSERT_EQ(shell(run + " --resume 2>" + (dir / "err").string()), 0);
  EXPECT_NE(read_text(dir / "err").find("smoke: already complete in out/smoke/"), std::string::npos)
      << read_text(dir / "err");
  EXPECT_EQ(read_text(dir / "out" / "smoke" / "run.json"), run_json);  // nothing ran again
  ASSERT_EQ(shell(shard + " --resume 2>" + (dir / "err").string()), 0);
  EXPECT_NE(read_text(dir / "err").find("already complete in split/smoke/shards/0-of-2/"),
            std::string::npos)
      << read_text(dir / "err");
  std::ofstream(dir / "configs" / "domain_paper.json", std::ios::app) << "\n";
  for (const std::string& command : {run, shard}) {
    EXPECT_EQ(shell(command + " --resume 2>" + (dir / "err").string()), 2) << command;
    const std::string err = read_text(dir / "err");
    EXPECT_NE(err.find(": finished, but configs/domain_paper.json has changed (fnv1a "),
              std::string::npos)
        << err;
    EXPECT_NE(err.find("run without --resume to replace it"), std::string::npos) << err;
  }
  EXPECT_EQ(read_text(dir / "out" / "smoke" / "trials.csv"), csv);
  ASSERT_EQ(shell(run + " --quiet --set tau_plus=0.9"), 0);  // replaced, as asked
  EXPECT_EQ(shell(run + " --resume 2>" + (dir / "err").string()), 2);
  EXPECT_NE(
      read_text(dir / "err").find("the configuration, seed, trials or --set overrides differ"),
      std::string::npos)
      << read_text(dir / "err");
}

// One folder holds one split: a shard of a 3-way split beside those of a 2-way one would
// overlap them, and the merge could only refuse.
TEST(ScaleOut, AShardOfAnotherSplitIsRefusedWhenItIsRun) {
  const fs::path dir = testing::temp_dir("scaleout_other_split");
  const std::string run = std::string(ASPOMDP_CLI) + " run " + config("smoke.json") +
                          " --trials 3 --quiet --out " + dir.string();
  ASSERT_EQ(shell(run + " --shard 0/2"), 0);
  EXPECT_EQ(shell(run + " --shard 1/3 2>" + (dir / "err").string()), 2);
  EXPECT_NE(read_text(dir / "err")
                .find("holds shard 0-of-2 of a 2-way split, and this is shard "
                      "1-of-3; one folder takes one split"),
            std::string::npos)
      << read_text(dir / "err");
  EXPECT_FALSE(fs::exists(dir / "smoke" / "shards" / "1-of-3"));
  EXPECT_FALSE(fs::exists(dir / "smoke" / "shards" / "1-of-3.checkpoint"));
  EXPECT_EQ(shell(run + " --shard 1/2"), 0);
}

// The recipe's merge step on any experiment file: a file the CLI refuses is refused in the
// CLI's one line, never a Python traceback.
TEST(ScaleOut, TheSlurmMergeStepRefusesABadConfigInOneLine) {
  const fs::path dir = testing::temp_dir("scaleout_slurm_bad_config");
  nlohmann::json document = nlohmann::json::parse(read_text(config("smoke.json")));
  document.erase("experiment");
  document["domain"] = config("domain_paper.json");
  testing::write_file(dir / "nameless.json", document.dump());
  const std::string script = (testing::source_dir() / "scripts" / "slurm-array.sh").string();
  EXPECT_EQ(shell("ASPOMDP=" + std::string(ASPOMDP_CLI) + " " + script + " merge " +
                  (dir / "nameless.json").string() + " 2 " + (dir / "out").string() + " 2>" +
                  (dir / "err").string()),
            2);
  const std::string err = read_text(dir / "err");
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_NE(err.find("\"experiment\""), std::string::npos) << err;
  EXPECT_EQ(err.find("Traceback"), std::string::npos) << err;
}

// Checkpoints built by hand, as an attacker or an accident would leave them: a record as the
// run writes one names its chunk, the chunk's jobs [first, end) and the run's identity, and its
// FNV-1a covers that header and the rows.
std::string fnv1a(std::string_view text) {
  uint64_t hash = 14695981039346656037ull;
  for (unsigned char c : text) {
    hash ^= c;
    hash *= 1099511628211ull;
  }
  char out[17];
  std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(hash));
  return out;
}

std::string chunk_record(size_t chunk, size_t first, size_t end, const std::string& identity,
                         const std::string& rows) {
  const std::string head = "#chunk " + std::to_string(chunk) + " " + std::to_string(first) + " " +
                           std::to_string(end) + " " + identity + " " +
                           std::to_string(rows.size()) + " ";
  return head + fnv1a(head + rows) + "\n" + rows;
}

// smoke.json at 8 trials in chunks of 2 jobs: 16 jobs, 8 chunks, 12 rows a job. A shard that
// covers every job has the plain run's manifest and rows, which make its checkpoint.
struct SmallRun {
  nlohmann::json manifest;
  std::vector<std::string> jobs;  // each job's rows

  std::string identity() const { return manifest["identity"].get<std::string>(); }
  std::string rows(size_t chunk) const { return jobs[2 * chunk] + jobs[2 * chunk + 1]; }
  std::string record(size_t chunk) const {
    return chunk_record(chunk, 2 * chunk, 2 * chunk + 2, identity(), rows(chunk));
  }
};

std::string small_cli(const fs::path& dir) {
  return std::string(ASPOMDP_CLI) + " run " + config("smoke.json") +
         " --trials 8 --chunk-jobs 2 --quiet --out " + (dir / "out").string();
}

SmallRun small_run(const fs::path& dir, const std::string& options = "") {
  const fs::path whole = dir / "whole";
  EXPECT_EQ(shell(std::string(ASPOMDP_CLI) + " run " + config("smoke.json") +
                  " --trials 8 --chunk-jobs 2 --quiet --shard 0/1 --out " + whole.string() + " " +
                  options),
            0);
  const fs::path shard = whole / "smoke" / "shards" / "0-of-1";
  SmallRun run{nlohmann::json::parse(read_text(shard / "manifest.json")), {}};
  std::istringstream rows(read_text(shard / "rows.csv"));
  size_t n = 0;
  for (std::string line; std::getline(rows, line); ++n) {
    if (n % 12 == 0) run.jobs.emplace_back();
    run.jobs.back() += line + "\n";
  }
  EXPECT_EQ(run.jobs.size(), 16u);
  fs::remove_all(whole);
  return run;
}

// DIR/out/smoke/checkpoint with `manifest` and `records` in chunks.csv.
fs::path write_checkpoint(const fs::path& dir, const nlohmann::json& manifest,
                          const std::string& records) {
  const fs::path checkpoint = dir / "out" / "smoke" / "checkpoint";
  fs::create_directories(checkpoint);
  std::ofstream(checkpoint / "manifest.json", std::ios::binary) << manifest.dump(1);
  std::ofstream(checkpoint / "chunks.csv", std::ios::binary) << records;
  return checkpoint;
}

// --resume of the checkpoint in DIR/out, its stderr in DIR/err.
int resume_small(const fs::path& dir) {
  return shell(small_cli(dir) + " --resume 2>" + (dir / "err").string());
}

size_t jobs_resumed(const fs::path& dir) {
  return nlohmann::json::parse(read_text(dir / "out" / "smoke" / "run.json"))["jobs_resumed"]
      .get<size_t>();
}

// The records a run writes are the records the test builds: resumed, none is run again.
TEST(ScaleOut, ResumeUsesTheRecordsOfItsOwnRun) {
  const fs::path dir = testing::temp_dir("scaleout_own_records");
  const fs::path plain = plain_run(dir, 8);
  const SmallRun run = small_run(dir);
  write_checkpoint(dir, run.manifest, run.record(0) + run.record(1) + run.record(2));
  ASSERT_EQ(resume_small(dir), 0) << read_text(dir / "err");
  EXPECT_EQ(read_text(dir / "err"), "");
  EXPECT_EQ(jobs_resumed(dir), 6u);
  expect_same_result(plain, dir / "out" / "smoke");
  EXPECT_FALSE(fs::exists(dir / "out" / "smoke" / "checkpoint"));
}

// Two records' chunk numbers swapped (their headers no longer name their jobs, or, with the
// jobs swapped too, fail their checksums), and a copy of record 0 relabelled as chunk 1 with a
// checksum made anew: each is reported by number and its chunk runs again.
TEST(ScaleOut, ASwappedOrRelabelledRecordIsRunAgain) {
  const fs::path dir = testing::temp_dir("scaleout_relabelled");
  const fs::path plain = plain_run(dir, 8);
  const SmallRun run = small_run(dir);
  auto relabel = [](std::string record, const std::string& from, const std::string& to) {
    EXPECT_EQ(record.rfind(from, 0), 0u);
    return to + record.substr(from.size());
  };
  const std::vector<std::pair<std::string, std::string>> cases = {
      {run.record(0) + relabel(run.record(1), "#chunk 1 ", "#chunk 2 ") +
           relabel(run.record(2), "#chunk 2 ", "#chunk 1 "),
       "record 2 (chunk 2) is labelled jobs 2..3, but chunk 2 is jobs 4..5 (relabelled)"},
      {run.record(0) + relabel(run.record(1), "#chunk 1 2 4 ", "#chunk 2 4 6 ") +
           relabel(run.record(2), "#chunk 2 4 6 ", "#chunk 1 2 4 "),
       "record 2 (chunk 2) fails its checksum"},
      {run.record(0) + chunk_record(1, 2, 4, run.identity(), run.rows(0)) + run.record(2),
       "record 2 (chunk 1): row 1 is not job 2's (\"smoke,0,2,asp_only,3,...\")"}};
  for (const auto& [records, message] : cases) {
    write_checkpoint(dir, run.manifest, records);
    ASSERT_EQ(resume_small(dir), 0) << read_text(dir / "err");
    const std::string err = read_text(dir / "err");
    EXPECT_NE(err.find("chunks.csv: " + message), std::string::npos) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_EQ(jobs_resumed(dir), 2u);  // record 0 only
    expect_same_result(plain, dir / "out" / "smoke");
  }
}

// chunks.csv of a --seed 2 run in the seed-3 checkpoint, as it is (another run's identity) or
// relabelled with this run's and checksummed anew (rows of another seed): none is used.
TEST(ScaleOut, RecordsOfAnotherRunAreRunAgain) {
  const fs::path dir = testing::temp_dir("scaleout_other_run");
  const fs::path plain = plain_run(dir, 8);
  const SmallRun run = small_run(dir), other = small_run(dir, "--seed 2");
  ASSERT_NE(other.identity(), run.identity());
  const std::vector<std::pair<std::string, std::string>> cases = {
      {other.record(0) + other.record(1), "record 1 (chunk 0) is of another run (identity " +
                                              other.identity() + "; this run's is " +
                                              run.identity() + ")"},
      {chunk_record(0, 0, 2, run.identity(), other.rows(0)),
       "record 1 (chunk 0): row 1 is not job 0's (\"smoke,0,0,asp_only,3,...\")"}};
  for (const auto& [records, message] : cases) {
    write_checkpoint(dir, run.manifest, records);
    ASSERT_EQ(resume_small(dir), 0) << read_text(dir / "err");
    EXPECT_NE(read_text(dir / "err").find("chunks.csv: " + message), std::string::npos)
        << read_text(dir / "err");
    EXPECT_EQ(jobs_resumed(dir), 0u);
    expect_same_result(plain, dir / "out" / "smoke");
  }
}

// A record checksummed anew over 3 of its rows, or over none: a row count short of its jobs'.
TEST(ScaleOut, AShortenedOrEmptyRecordIsRunAgain) {
  const fs::path dir = testing::temp_dir("scaleout_short_record");
  const fs::path plain = plain_run(dir, 8);
  const SmallRun run = small_run(dir);
  const std::string rows = run.rows(1);
  size_t end = 0;
  for (int line = 0; line < 3; ++line) end = rows.find('\n', end) + 1;
  const std::string three = rows.substr(0, end);
  for (const auto& [kept, count] : std::vector<std::pair<std::string, int>>{{three, 3}, {"", 0}}) {
    write_checkpoint(dir, run.manifest,
                     run.record(0) + chunk_record(1, 2, 4, run.identity(), kept) + run.record(2));
    ASSERT_EQ(resume_small(dir), 0) << read_text(dir / "err");
    EXPECT_NE(read_text(dir / "err")
                  .find("chunks.csv: record 2 (chunk 1): holds " + std::to_string(count) +
                        " rows, its 2 jobs have 24"),
              std::string::npos)
        << read_text(dir / "err");
    EXPECT_EQ(jobs_resumed(dir), 2u);
    expect_same_result(plain, dir / "out" / "smoke");
  }
}

// A header claiming 3 000 000 000 bytes (the file holds a few thousand) is damage, reported,
// not a 2.8 GiB allocation: under a 1.5 GiB memory cap the resume still succeeds.
TEST(ScaleOut, ARecordLongerThanTheFileIsDamageNotAnAllocation) {
  const fs::path dir = testing::temp_dir("scaleout_long_claim");
  const fs::path plain = plain_run(dir, 8);
  const SmallRun run = small_run(dir);
  std::string second = run.record(1);
  const std::string bytes = std::to_string(run.rows(1).size());
  second.replace(second.find(" " + bytes + " "), bytes.size() + 2, " 3000000000 ");
  const size_t rest = second.size() - second.find('\n') - 1 + run.record(2).size();
  write_checkpoint(dir, run.manifest, run.record(0) + second + run.record(2));
  // AddressSanitizer reserves terabytes of address space, so there the cap is its own: an
  // allocation over 1500 MB aborts the run.
#if defined(__SANITIZE_ADDRESS__)
  const std::string cap = "ASAN_OPTIONS=abort_on_error=1:max_allocation_size_mb=1500 exec ";
#else
  const std::string cap = "ulimit -v 1500000; exec ";
#endif
  ASSERT_EQ(shell("sh -c '" + cap + small_cli(dir) + " --resume' 2>" + (dir / "err").string()), 0)
      << read_text(dir / "err");
  EXPECT_NE(read_text(dir / "err")
                .find("record 2 (chunk 1) claims 3000000000 bytes, but only " +
                      std::to_string(rest) + " follow"),
            std::string::npos)
      << read_text(dir / "err");
  EXPECT_EQ(jobs_resumed(dir), 2u);
  expect_same_result(plain, dir / "out" / "smoke");
}

// chunks.csv a link to a file outside --out, the checkpoint folder a link to another folder,
// chunks.csv a FIFO: refused (exit 2, at once), and nothing outside --out is written.
TEST(ScaleOut, CheckpointFilesThatAreNotItsOwnAreRefused) {
  const fs::path dir = testing::temp_dir("scaleout_not_own");
  const SmallRun run = small_run(dir);
  const fs::path checkpoint = write_checkpoint(dir, run.manifest, run.record(0));
  testing::write_file(dir / "precious.csv", "precious\n");
  fs::remove(checkpoint / "chunks.csv");
  fs::create_symlink(dir / "precious.csv", checkpoint / "chunks.csv");
  for (const std::string how : {" --resume", ""}) {
    EXPECT_EQ(shell(small_cli(dir) + how + " 2>" + (dir / "err").string()), 2) << how;
    EXPECT_NE(read_text(dir / "err")
                  .find("checkpoint/chunks.csv: is a symbolic link, not a "
                        "regular file of the checkpoint's own"),
              std::string::npos)
        << read_text(dir / "err");
    EXPECT_EQ(read_text(dir / "precious.csv"), "precious\n");
  }
  // The checkpoint folder a link to a folder elsewhere: nothing is written there.
  fs::remove_all(checkpoint);
  fs::create_directory(dir / "elsewhere");
  fs::create_directory_symlink(dir / "elsewhere", checkpoint);
  for (const std::string how : {"", " --resume", " --force"}) {
    EXPECT_EQ(shell(small_cli(dir) + how + " 2>" + (dir / "err").string()), 2) << how;
    EXPECT_NE(read_text(dir / "err")
                  .find("smoke/checkpoint: is a symbolic link, not a folder of "
                        "its own; a run writes only inside --out"),
              std::string::npos)
        << read_text(dir / "err");
    EXPECT_TRUE(fs::is_empty(dir / "elsewhere")) << how;
  }
  // A FIFO once blocked the run in open(), deaf to the first SIGINT.
  fs::remove(checkpoint);
  write_checkpoint(dir, run.manifest, "");
  fs::remove(checkpoint / "chunks.csv");
  ASSERT_EQ(::mkfifo((checkpoint / "chunks.csv").c_str(), 0600), 0);
  const pid_t pid = start_cli({"run", config("smoke.json"), "--trials", "8", "--chunk-jobs", "2",
                               "--quiet", "--resume", "--out", (dir / "out").string()},
                              dir / "err");
  int raw = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (::waitpid(pid, &raw, WNOHANG) == 0 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  if (std::chrono::steady_clock::now() >= deadline) {
    ::kill(pid, SIGKILL);
    wait_status(pid);
    FAIL() << "the run blocked on the FIFO";
  }
  EXPECT_EQ(WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, 2);
  EXPECT_NE(read_text(dir / "err").find("checkpoint/chunks.csv: is a FIFO, not a regular file"),
            std::string::npos)
      << read_text(dir / "err");
}

// Records without their manifest cannot be tied to a run: --resume (or a plain run) refuses and
// leaves them; --force discards them. A checkpoint of the older record format is refused too.
TEST(ScaleOut, RecordsWithoutTheirManifestOrOfAnOlderFormatAreRefused) {
  const fs::path dir = testing::temp_dir("scaleout_no_manifest");
  const fs::path plain = plain_run(dir, 8);
  const SmallRun run = small_run(dir);
  const std::string records = run.record(0) + run.record(1);
  const fs::path checkpoint = write_checkpoint(dir, run.manifest, records);
  fs::remove(checkpoint / "manifest.json");
  for (const std::string how : {" --resume", ""}) {
    EXPECT_EQ(shell(small_cli(dir) + how + " 2>" + (dir / "err").string()), 2) << how;
    EXPECT_NE(read_text(dir / "err")
                  .find("checkpoint: holds chunks.csv but no manifest.json, so "
                        "its records cannot be tied to a run; discard the "
                        "checkpoint with --force"),
              std::string::npos)
        << read_text(dir / "err");
    EXPECT_EQ(read_text(checkpoint / "chunks.csv"), records);
  }
  nlohmann::json older = run.manifest;
  older.erase("record_format");
  write_checkpoint(dir, older, records);
  EXPECT_EQ(resume_small(dir), 2);
  EXPECT_NE(read_text(dir / "err")
                .find("cannot resume the run: its chunk records are of an older "
                      "format, not tied to their run"),
            std::string::npos)
      << read_text(dir / "err");
  EXPECT_EQ(read_text(checkpoint / "chunks.csv"), records);
  ASSERT_EQ(shell(small_cli(dir) + " --force"), 0);
  expect_same_result(plain, dir / "out" / "smoke");
}

// A partial plain run's checkpoint is never dropped unasked: --until, which keeps none, and a
// shard, which keeps its own, refuse beside it; --force discards it.
TEST(ScaleOut, UntilOrAShardBesideAPartialRunIsRefused) {
  const fs::path dir = testing::temp_dir("scaleout_beside_partial");
  const SmallRun run = small_run(dir);
  const std::string records = run.record(0) + run.record(1);
  const fs::path checkpoint = write_checkpoint(dir, run.manifest, records);
  const std::string until = " --until 'time:ci95<40' --max-trials 16";
  for (const auto& [how, flag] : std::vector<std::pair<std::string, std::string>>{
           {until, "--until would discard"},
           {" --shard 0/2", "--shard would leave unused beside the shards"}}) {
    EXPECT_EQ(shell(small_cli(dir) + how + " 2>" + (dir / "err").string()), 2) << how;
    EXPECT_NE(read_text(dir / "err")
                  .find("checkpoint: holds the checkpoint of a partial run, "
                        "which " +
                        flag + "; continue that run with --resume (without " +
                        flag.substr(0, flag.find(' ')) + "), or discard it with --force"),
              std::string::npos)
        << read_text(dir / "err");
    EXPECT_EQ(read_text(checkpoint / "chunks.csv"), records);
    EXPECT_FALSE(fs::exists(dir / "out" / "smoke" / "shards"));
  }
  ASSERT_EQ(shell(small_cli(dir) + until + " --force"), 0);
  EXPECT_FALSE(fs::exists(checkpoint));
  EXPECT_TRUE(fs::exists(dir / "out" / "smoke" / "trials.csv"));
}

// What the user put in an experiment's folder (notes, figures) survives a rerun, a resumed
// run and --until; the checkpoint a run was committed from does not.
TEST(ScaleOut, ARerunKeepsTheFilesItDidNotWrite) {
  const fs::path dir = testing::temp_dir("scaleout_keeps_files");
  const fs::path plain = plain_run(dir, 8);
  const SmallRun run = small_run(dir);
  const fs::path result = dir / "out" / "smoke";
  ASSERT_EQ(shell(small_cli(dir)), 0);
  testing::write_file(result / "notes.txt", "why this run\n");
  fs::create_directory(result / "figures");
  testing::write_file(result / "figures" / "a.svg", "<svg/>");
  auto kept = [&](const std::string& after) {
    EXPECT_EQ(read_text(result / "notes.txt"), "why this run\n") << after;
    EXPECT_EQ(read_text(result / "figures" / "a.svg"), "<svg/>") << after;
  };
  ASSERT_EQ(shell(small_cli(dir)), 0);
  kept("a rerun");
  expect_same_result(plain, result);
  write_checkpoint(dir, run.manifest, run.record(0));
  ASSERT_EQ(resume_small(dir), 0) << read_text(dir / "err");
  kept("a resume");
  EXPECT_FALSE(fs::exists(result / "checkpoint"));
  expect_same_result(plain, result);
  ASSERT_EQ(shell(small_cli(dir) + " --until 'time:ci95<1000'"), 0);
  kept("--until");
}

// `merge` takes the experiment's folder however it is named: with a trailing slash, or as "."
// from inside it.
TEST(ScaleOut, MergeTakesTheFolderHoweverItIsNamed) {
  const fs::path dir = testing::temp_dir("scaleout_merge_names");
  const fs::path plain = plain_run(dir, 2);
  const std::string shard = std::string(ASPOMDP_CLI) + " run " + config("smoke.json") +
                            " --trials 2 --quiet --out " + (dir / "t1").string();
  for (int k : {0, 1}) ASSERT_EQ(shell(shard + " --shard " + std::to_string(k) + "/2"), 0);
  const fs::path folder = dir / "t1" / "smoke";
  ASSERT_EQ(shell(std::string(ASPOMDP_CLI) + " merge " + folder.string() + "/ 2>" +
                  (dir / "err").string()),
            0)
      << read_text(dir / "err");
  expect_same_result(plain, folder);
  fs::remove(folder / "trials.csv");
  ASSERT_EQ(shell("cd " + folder.string() + " && " + ASPOMDP_CLI + " merge . 2>" +
                  (dir / "err").string()),
            0)
      << read_text(dir / "err");
  expect_same_result(plain, folder);
}

// --out "" once wrote the experiment's folder into the working directory.
TEST(ScaleOut, AnEmptyOutIsRefused) {
  const fs::path dir = testing::temp_dir("scaleout_empty_out");
  EXPECT_EQ(shell("cd " + dir.string() + " && " + ASPOMDP_CLI + " run " + config("smoke.json") +
                  " --trials 1 --out '' 2>err"),
            2);
  EXPECT_EQ(read_text(dir / "err"),
            "aspomdp: --out \"\": empty; name the output folder (default runs)\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);  // err
}

// One decision of a large POUCT takes tens of seconds. A signal to rank 1 reaches rank 0's
// planner inside its decision (its main thread looks for stops while the jobs run elsewhere),
// so the job ends in about a second, not after the 10 s a rank waits before it gives up on the
// others (52 s once: the planner never looked).
TEST(ScaleOut, ASignalToRankOneStopsRankZerosPlannerMidDecision) {
  if (shell("command -v mpirun >/dev/null") != 0)
    GTEST_SKIP() << "mpirun not installed (scripts/setup installs it)";
  const fs::path dir = testing::temp_dir("scaleout_mpi_pouct");
  testing::write_file(dir / "pouct.json",
                      R"({"experiment": "pouct", "domain": ")" + config("domain_paper.json") +
                          R"(", "trials": 4, "strategies": [{"strategy": "pomdp_only", )"
                          R"("policy": "pouct", "simulations": 1000000, "depth": 1000}]})");
  std::vector<std::string> argv = {"env",
                                   "ASAN_OPTIONS=abort_on_error=1:detect_leaks=0",
                                   "OMPI_ALLOW_RUN_AS_ROOT=1",
                                   "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1",
                                   "OMPI_MCA_rmaps_base_oversubscribe=1",
                                   "mpirun",
                                   "--oversubscribe",
                                   "-n",
                                   "2",
                                   ASPOMDP_CLI,
                                   "run",
                                   (dir / "pouct.json").string(),
                                   "--mpi",
                                   "--chunk-jobs",
                                   "1",
                                   "--threads",
                                   "1",
                                   "--quiet",
                                   "--out",
                                   (dir / "out").string()};
  std::vector<char*> raw;
  for (std::string& a : argv) raw.push_back(a.data());
  raw.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  const std::string err = (dir / "err").string();
  posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t mpirun = -1;
  ASSERT_EQ(posix_spawnp(&mpirun, "env", &actions, nullptr, raw.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  pid_t rank = -1;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while ((rank = rank_pid((dir / "out").string(), 1)) < 0 &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_GT(rank, 0) << "rank 1 not found";
  // Both ranks past their start-up (calibration, grounding: seconds under a sanitizer on a busy
  // machine) and deep in a first decision, which lasts far longer.
  std::this_thread::sleep_for(std::chrono::seconds(8));
  ASSERT_EQ(chunk_files(dir / "out" / "pouct" / "checkpoint"), 0u) << "a decision ended first";
  const auto sent = std::chrono::steady_clock::now();
  ::kill(rank, SIGTERM);
  EXPECT_EQ(wait_status(mpirun), 143) << read_text(dir / "err");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count(),
            2.0 + 2 * kStopSeconds)
      << read_text(dir / "err");
  EXPECT_NE(read_text(dir / "err").find("rank 0 stopped (SIGTERM sent to rank 1): "),
            std::string::npos)
      << read_text(dir / "err");
}

}  // namespace
}  // namespace aspomdp
