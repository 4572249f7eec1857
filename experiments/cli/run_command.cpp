// The options of `aspomdp run`, `merge`, the tables and `stats`; what `stats` computes is in
// experiments/stats.hpp.
#include <charconv>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <optional>

#include "experiments/cli/commands.hpp"
#include "experiments/experiment.hpp"
#include "experiments/pipeline/pipeline.hpp"
#include "experiments/run_bounds.hpp"
#include "experiments/stats.hpp"

namespace aspomdp::cli {

namespace {

struct RunCli {
  std::string config;
  int trials = 0;
  int threads = 0;
  std::optional<uint64_t> seed;
  std::string out = "runs";
  std::vector<std::string> sets;
  bool quiet = false;
  std::string shard;
  bool resume = false, force = false, mpi = false;
  std::string until;
  int max_trials = 0;
  int chunk_jobs = 64;
  double memory_limit_gb = 0;
  bool each_row_alone = false;
};

ShardSpec parse_shard(const std::string& text) {
  const size_t slash = text.find('/');
  int k = -1, n = 0;
  const char* end = text.data() + text.size();
  const bool parsed =
      slash != std::string::npos &&
      std::from_chars(text.data(), text.data() + slash, k).ptr == text.data() + slash &&
      std::from_chars(text.data() + slash + 1, end, n).ptr == end;
  if (!parsed || n < 1 || n > 100000 || k < 0 || k >= n) {
    throw InputError("--shard " + text + ": expected K/N with 0 <= K < N <= 100000 (e.g. 0/4)");
  }
  return {k, n};
}

// SIGINT and SIGTERM ask the run to stop after the jobs in flight; a second one kills at once.
extern "C" void on_stop_signal(int signal) {
  stop_signal.store(signal);
  std::signal(signal, SIG_DFL);
}

// The command line's options for the pipeline, checked.
PipelineOptions pipeline_options(const RunCli& o, const std::vector<std::string>& argv) {
  if (o.threads < 0) throw InputError("--threads " + std::to_string(o.threads) + ": must be >= 0");
  if (o.chunk_jobs < 1 || o.chunk_jobs > 1000000)
    throw InputError("--chunk-jobs " + std::to_string(o.chunk_jobs) + ": must be in [1, 1000000]");
  if (o.resume && o.force)
    throw InputError("--resume and --force: choose one (continue the checkpoint, or discard it)");
  if (o.max_trials != 0 && o.until.empty()) throw InputError("--max-trials: only with --until");
  // An empty name would put the results in the working directory, unasked.
  if (o.out.empty()) throw InputError("--out \"\": empty; name the output folder (default runs)");
  PipelineOptions options;
  options.out = o.out;
  options.threads = o.threads;
  options.progress = !o.quiet;
  options.resume = o.resume;
  options.force = o.force;
  if (!o.shard.empty()) options.shard = parse_shard(o.shard);
  if (!o.until.empty()) options.until = parse_until(o.until, o.max_trials);
  options.chunk_jobs = static_cast<size_t>(o.chunk_jobs);
  options.share_trials = !o.each_row_alone;
  options.argv = argv;
  options.config_path = o.config;
  options.overrides = o.sets;
  return options;
}

// A run stopped by a signal: what was kept, and the exit status. Over MPI every rank reports
// its part, and a rank that the others did not answer in time ends the job.
int report_stop(const Interrupted& stop, Cluster* cluster) {
  const char* name = stop.signal() == SIGINT ? "SIGINT" : "SIGTERM";
  const int status = 128 + stop.signal();
  if (!cluster) {
    std::fprintf(stderr, "aspomdp: stopped by %s: %s\n", name, stop.what());
    return status;
  }
  if (cluster->stopped_by() == cluster->rank()) {
    std::fprintf(stderr, "aspomdp: rank %d stopped by %s: %s\n", cluster->rank(), name,
                 stop.what());
  } else {
    std::fprintf(stderr, "aspomdp: rank %d stopped (%s sent to rank %d): %s\n", cluster->rank(),
                 name, cluster->stopped_by(), stop.what());
  }
  if (cluster->abandoned()) {
    std::fprintf(stderr, "aspomdp: rank %d: the other ranks did not stop in time; ending them\n",
                 cluster->rank());
    std::fflush(stderr);
    cluster->end_all_ranks(status);
  }
  return status;
}

// Started by mpirun or srun with several ranks but without --mpi, every rank would run the
// whole experiment into the same folder, and all but one would die on its lock.
void refuse_ranks_without_mpi(bool mpi) {
  if (mpi) return;
  for (const char* variable :
       {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE", "MPI_LOCALNRANKS"}) {
    const char* value = std::getenv(variable);
    if (value != nullptr && std::atoi(value) > 1) {
      throw InputError(std::string("started as one of ") + value + " MPI ranks (" + variable +
                       ") without --mpi: add --mpi to share the run among them");
    }
  }
}

int run_command(const RunCli& o, const std::vector<std::string>& argv) {
  refuse_ranks_without_mpi(o.mpi);
  ExperimentConfig config = load_experiment(o.config);
  if (o.trials > 0) config.trials = o.trials;
  if (o.seed) config.seed = *o.seed;
  for (const std::string& s : o.sets) apply_override(config, s);
  PipelineOptions options = pipeline_options(o, argv);
  // From here a signal is a request: the KB's grounding below ends with a message for it.
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  set_memory_limit_gb(o.memory_limit_gb);
  check_run_bounds(config, o.threads);
  std::unique_ptr<Cluster> cluster;
  if (o.mpi) {
    cluster = connect_mpi();
    options.cluster = cluster.get();
    std::signal(SIGINT, on_stop_signal);  // again: MPI's start-up may have set its own
    std::signal(SIGTERM, on_stop_signal);
  }
  try {
    const PipelineOutcome outcome = run_pipeline(config, options);
    if (outcome.already_complete) {
      std::fprintf(stderr,
                   "%s: already complete in %s/ (same configuration and inputs); nothing "
                   "to resume\n",
                   config.name.c_str(), outcome.written.c_str());
      return 0;
    }
    if (o.quiet || !outcome.wrote) return 0;
    const size_t points = outcome.points;
    std::fprintf(
        stderr,
        "%s: %zu trial rows (%s%zu point%s x %d trials x %zu strategies) in %.2f s -> %s/\n",
        config.name.c_str(), outcome.rows, options.shard ? "this shard's part of " : "", points,
        points == 1 ? "" : "s", outcome.trials, config.strategies.size(), outcome.seconds,
        outcome.written.c_str());
    if (outcome.jobs_reused > 0) {
      std::fprintf(stderr, "%s: resumed: %zu jobs from the checkpoint, %zu run now\n",
                   config.name.c_str(), outcome.jobs_reused, outcome.jobs_run);
    }
    return 0;
  } catch (const Interrupted& stop) {
    return report_stop(stop, cluster.get());
  }
}

}  // namespace

namespace {
std::vector<std::string> process_arguments;
}

const std::vector<std::string>& command_line() { return process_arguments; }

const CLI::Validator& unsigned_64() {
  static const CLI::Validator validator(
      [](std::string& text) -> std::string {
        uint64_t value = 0;
        const char* end = text.data() + text.size();
        const auto [stop, error] = std::from_chars(text.data(), end, value);
        if (text.empty() || error != std::errc() || stop != end)
          return "\"" + text + "\" must be a whole number in 0 .. 2^64 - 1";
        return "";
      },
      "0 .. 2^64 - 1");
  return validator;
}
void set_command_line(int argc, char** argv) { process_arguments.assign(argv, argv + argc); }

namespace {

void add_run_command(CLI::App& app, Runner& run) {
  auto o = std::make_shared<RunCli>();
  CLI::App* cmd = app.add_subcommand(
      "run", "run a paired experiment (a sweep x strategies x trials) in parallel");
  cmd->add_option("config", o->config, "experiment file (e.g. configs/smoke.json)")->required();
  cmd->add_option("--trials", o->trials, "trials per sweep point (overrides the file)")
      ->check(CLI::Range(1, max_trials));
  cmd->add_option("--threads", o->threads, "worker threads (0: all cores)")->capture_default_str();
  cmd->add_option("--seed", o->seed, "master seed, 0 .. 2^64 - 1 (overrides the file)")
      ->check(unsigned_64());
  cmd->add_option("--out", o->out, "output directory; files go to OUT/<experiment>/")
      ->capture_default_str();
  cmd->add_option("--set", o->sets, "override a parameter: key=value (repeatable)");
  cmd->add_flag("--quiet", o->quiet, "print nothing but errors");
  cmd->add_option("--shard", o->shard,
                  "K/N: run the K-th of N contiguous parts of the jobs into "
                  "OUT/<experiment>/shards/K-of-N/ ('aspomdp merge' joins them)");
  cmd->add_flag(
      "--resume", o->resume,
      "continue a killed or stopped run from its checkpoint (same config, seed and settings)");
  cmd->add_flag("--force", o->force, "discard a partial run's checkpoint and start again");
  cmd->add_option("--until", o->until,
                  "METRIC:ci95<X: add batches of the file's trials until every point's 95% CI "
                  "half-width of METRIC is below X");
  cmd->add_option("--max-trials", o->max_trials,
                  "with --until: stop at this many trials a point (default 100 batches)");
  cmd->add_flag("--mpi", o->mpi,
                "spread the jobs over MPI ranks (start with mpirun); rank 0 writes");
  cmd->add_flag("--each-row-alone", o->each_row_alone,
                "simulate every row on its own, sharing no trial between sweep points (the rows "
                "are the same; for timing the simulations)");
  cmd->add_option("--chunk-jobs", o->chunk_jobs, "(point, trial) jobs per checkpoint chunk")
      ->capture_default_str();
  add_memory_limit_option(*cmd, o->memory_limit_gb);
  cmd->callback([&run, o] { run = [o] { return run_command(*o, command_line()); }; });
}

// merge's DIR: the experiment's folder or, with --config, the run's --out folder that holds it,
// as the Slurm recipe passes it.
std::filesystem::path experiment_folder(const std::filesystem::path& dir,
                                        const std::string& config_path) {
  std::error_code ec;
  if (config_path.empty() || std::filesystem::is_directory(dir / "shards", ec)) return dir;
  const std::string name = load_experiment(config_path).name;
  return std::filesystem::is_directory(dir / name / "shards", ec) ? dir / name : dir;
}

void add_merge_command(CLI::App& app, Runner& run) {
  auto m = std::make_shared<std::pair<std::string, std::string>>();
  CLI::App* merge = app.add_subcommand(
      "merge",
      "join the shards of a run (OUT/<experiment>/shards/*) into trials.csv and summary.json");
  merge
      ->add_option("dir", m->first,
                   "the experiment's folder, e.g. runs/fig4 (with --config also the --out "
                   "folder, e.g. runs)")
      ->required();
  merge->add_option("--config", m->second,
                    "the experiment file (default: the one the shards recorded)");
  merge->callback([&run, m] {
    run = [m] {
      const PipelineOutcome outcome =
          merge_shards(experiment_folder(m->first, m->second), m->second, command_line());
      std::fprintf(stderr, "merged %zu trial rows (%d trials a point) -> %s/\n", outcome.rows,
                   outcome.trials, outcome.written.c_str());
      return 0;
    };
  });
}

// The tables a user reads to write an experiment file: strategies, parameters, metrics.
void add_table_commands(CLI::App& app, Runner& run) {
  app.add_subcommand("strategies",
                     "list the registered strategies and their options (a markdown table)")
      ->callback([&run] {
        run = [] {
          std::cout << strategy_table_markdown();
          return 0;
        };
      });
  app.add_subcommand("parameters",
                     "list the experiment parameters, where they apply and their defaults")
      ->callback([&run] {
        run = [] {
          std::cout << parameter_table_markdown();
          return 0;
        };
      });
  auto as_json = std::make_shared<bool>(false);
  CLI::App* metrics = app.add_subcommand(
      "metrics", "list the metrics of trials.csv and summary.json (a markdown table)");
  metrics->add_flag("--json", *as_json, "as a JSON list of {name, meaning, unit, paired}");
  metrics->callback([&run, as_json] {
    run = [as_json] {
      std::cout << (*as_json ? metric_table_json() : metric_table_markdown());
      return 0;
    };
  });
}

void add_stats_command(CLI::App& app, Runner& run) {
  auto s = std::make_shared<PairedStatsQuery>();
  CLI::App* stats =
      app.add_subcommand("stats", "paired t-test and Wilcoxon signed-rank test from a trials.csv");
  stats->add_option("csv", s->csv, "trials.csv written by `aspomdp run`")->required();
  stats->add_option("--metric", s->metric, "column to compare")->capture_default_str();
  stats->add_option("--pair", s->pair, "A,B: the two strategies (differences are A - B)")
      ->required();
  stats->callback([&run, s] {
    run = [s] {
      std::cout << paired_stats(*s).dump(1) << '\n';
      return 0;
    };
  });
}

}  // namespace

void add_run_commands(CLI::App& app, Runner& run) {
  add_run_command(app, run);
  add_merge_command(app, run);
  add_table_commands(app, run);
  add_stats_command(app, run);
}

}  // namespace aspomdp::cli
