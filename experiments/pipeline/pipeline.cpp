#include "experiments/pipeline/pipeline.hpp"

#include <algorithm>
#include <iostream>
#include <memory>

#include "core/base/input_error.hpp"
#include "core/base/text.hpp"
#include "experiments/budget.hpp"
#include "experiments/files.hpp"
#include "experiments/outputs.hpp"
#include "experiments/pipeline/checkpoint.hpp"
#include "experiments/pipeline/run_identity.hpp"
#include "experiments/progress.hpp"

namespace aspomdp {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

// Where a run's files go: its result folder, the shards' folder and its checkpoint.
struct RunPaths {
  RunPaths(const PipelineOptions& options, const std::string& experiment)
      : experiment(options.out / experiment),
        shards(this->experiment / "shards"),
        checkpoint(options.shard ? shards / (shard_name(*options.shard) + ".checkpoint")
                                 : this->experiment / "checkpoint") {}
  fs::path experiment, shards, checkpoint;
};

// Step 1: the output checked writable and locked, before the run rather than after it. Every
// run takes the experiment's lock: a plain run alone, shards together (and each its own).
struct OutputLocks {
  std::unique_ptr<OutputLock> experiment, shard;
};

OutputLocks take_output(const ExperimentConfig& config, const PipelineOptions& options,
                        const RunPaths& paths) {
  require_own_folders(options.out, paths.checkpoint);
  OutputLocks locks;
  if (!options.shard) {
    check_output_directory(options.out, config.name);
    locks.experiment = std::make_unique<OutputLock>(options.out, config.name);
    refuse_beside_shards(paths.experiment);
    return locks;
  }
  // Refused before a folder is made; discarded (--force) only once the lock is held.
  const fs::path plain_checkpoint = paths.experiment / "checkpoint";
  const std::string why = "would leave unused beside the shards";
  if (!options.force) {
    // A checkpoint that a live plain run is still writing: say so first, as for any folder
    // another run holds (the folder exists already, so the probe makes none).
    std::error_code exists_error;
    if (fs::exists(plain_checkpoint, exists_error))
      const OutputLock probe(options.out, config.name, OutputLock::Mode::shared);
    refuse_beside_checkpoint(plain_checkpoint, "--shard", why, false);
  }
  // Shards may start together: their common folders are made, never removed again.
  std::error_code ec;
  fs::create_directories(paths.shards, ec);
  if (ec)
    throw InputError(paths.shards.string() + ": cannot create the shards' folder: " + ec.message());
  if (const std::string problem = write_problem(paths.shards); !problem.empty()) {
    throw InputError(paths.shards.string() + ": not writable (" + problem + ")");
  }
  locks.experiment =
      std::make_unique<OutputLock>(options.out, config.name, OutputLock::Mode::shared);
  locks.shard = std::make_unique<OutputLock>(paths.shards, shard_name(*options.shard));
  refuse_other_splits(paths.shards, *options.shard);
  if (options.force) refuse_beside_checkpoint(plain_checkpoint, "--shard", why, true);
  return locks;
}

// Step 3's manifest: what the run is, for a resume and a merge to check.
json checkpoint_manifest(const ExperimentConfig& config, const PipelineOptions& options,
                         const ExperimentPlan& plan, JobRange range) {
  const json inputs = input_files(config, plan.base_domain());
  const size_t total_jobs = plan.jobs();
  json manifest = {{"experiment", config.name},
                   {"record_format", kRecordFormat},
                   {"identity", run_identity(config, options.overrides, inputs)},
                   {"git_revision", git_revision()},
                   {"inputs", inputs},
                   {"jobs", {range.begin, range.end}},
                   {"total_jobs", total_jobs},
                   {"chunk_jobs", options.chunk_jobs},
                   {"config_path", fs::absolute(options.config_path).lexically_normal().string()},
                   {"overrides", options.overrides},
                   {"settings", config.settings},
                   {"trials", config.trials},
                   {"seed", config.seed}};
  if (options.shard)
    manifest["shard"] =
        std::to_string(options.shard->index) + "/" + std::to_string(options.shard->count);
  return manifest;
}

// A finished result's record of how it was made: run.json of a whole run, the manifest of a
// shard. Null when there is none (nothing finished there yet).
json finished_record(const RunPaths& paths, const PipelineOptions& options) {
  const fs::path file = options.shard ? paths.shards / shard_name(*options.shard) / "manifest.json"
                                      : paths.experiment / "run.json";
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return nullptr;
  json record = read_manifest(file, "run without --resume to replace it");
  return record.is_object() ? record : json::object();
}

// --resume where the run already finished: nothing to do if it was made from the same
// configuration and the same input files, else refused naming what changed (the result on disk
// would not be this command's).
bool finished_unchanged(const RunPaths& paths, const PipelineOptions& options,
                        const json& manifest) {
  std::error_code ec;
  if (!options.resume || fs::exists(paths.checkpoint, ec)) return false;
  const json record = finished_record(paths, options);
  if (record.is_null()) return false;
  const std::string where =
      (options.shard ? paths.shards / shard_name(*options.shard) : paths.experiment).string();
  auto refuse = [&](const std::string& why) {
    throw InputError(where + ": finished, but " + why +
                     "; run without --resume to replace it with this configuration's result");
  };
  if (!record.contains("identity") || !record.contains("inputs"))
    refuse("it does not record its inputs (written by an older aspomdp)");
  if (const std::string changed = changed_input(record["inputs"], manifest["inputs"]);
      !changed.empty())
    refuse(changed + " since it ran");
  if (record["identity"] != manifest["identity"])
    refuse("the configuration, seed, trials or --set overrides differ from those it ran with");
  if (record.value("git_revision", json()) != manifest["git_revision"]) {
    refuse("it was made by revision " + record.value("git_revision", json()).dump() +
           " and this is " + manifest["git_revision"].dump());
  }
  return true;
}

PipelineOutcome already_complete(const RunPaths& paths, const PipelineOptions& options) {
  PipelineOutcome complete;
  complete.already_complete = true;
  complete.written = options.shard ? paths.shards / shard_name(*options.shard) : paths.experiment;
  return complete;
}

// A chunk's rows are its jobs', in order, one per strategy: each begins with the job's
// "experiment,point,trial,strategy,seed," (trials.csv's first columns). A record with any other
// rows (shortened, copied from another chunk, of another seed) is not this chunk's.
RowCheck row_check(const ExperimentConfig& config) {
  return [&config](const JobRange& jobs, std::string_view rows) -> std::string {
    const size_t strategies = config.strategies.size(), want = jobs.size() * strategies;
    const auto lines = static_cast<size_t>(std::count(rows.begin(), rows.end(), '\n'));
    if (lines != want || (!rows.empty() && rows.back() != '\n')) {
      return "holds " + std::to_string(lines) + " rows, its " + std::to_string(jobs.size()) +
             " jobs have " + std::to_string(want);
    }
    const auto trials = static_cast<size_t>(config.trials);
    const std::string seed = "," + std::to_string(config.seed) + ",";
    size_t at = 0;
    for (size_t row = 0; row < want; ++row) {
      const size_t job = jobs.begin + row / strategies;
      const std::string start = config.name + "," + std::to_string(job / trials) + "," +
                                std::to_string(job % trials) + "," +
                                config.strategies[row % strategies].name + seed;
      if (rows.compare(at, start.size(), start) != 0) {
        return "row " + std::to_string(row + 1) + " is not job " + std::to_string(job) + "'s (\"" +
               start + "...\")";
      }
      at = rows.find('\n', at) + 1;
    }
    return "";
  };
}

// Where a run's wall time went, for run.json: anyone can see it without a profiler.
struct RunPhases {
  double start_up = 0;         // output checks, the domain, its scene models and calibration
  double trials = 0;           // the chunks computed (and stored as they finished)
  double checkpoint_wait = 0;  // the checkpoint's writer catching up at the end
  double output = 0;           // trials.csv and summary.json
};

json phases_json(const RunPhases& phases, const PlanTimes& times) {
  return {{"start_up_seconds", phases.start_up},
          {"trials_seconds", phases.trials},
          {"checkpoint_wait_seconds", phases.checkpoint_wait},
          {"output_seconds", phases.output},
          {"trial_thread_seconds", times.trials},
          {"clingo_thread_seconds", times.clingo}};
}

// Strategy-trials simulated, and rows taken from another point's simulation of the trial.
void add_trial_counts(json& run, const TrialCounts& counts) {
  run["trials_simulated"] = counts.run;
  run["trials_derived"] = counts.derived;
}

// Step 4: the chunks not done, on every rank; an interruption says how much was saved.
PipelineOutcome run_missing_chunks(const ExperimentPlan& plan, const ExperimentConfig& config,
                                   const PipelineOptions& options,
                                   const std::vector<JobRange>& chunks, Checkpoint& checkpoint,
                                   bool writer, RunPhases& phases) {
  std::vector<uint8_t> done =
      options.cluster ? options.cluster->share_done(checkpoint.done()) : checkpoint.done();
  PipelineOutcome outcome;
  for (size_t c = 0; c < chunks.size(); ++c)
    (done[c] ? outcome.jobs_reused : outcome.jobs_run) += chunks[c].size();
  try {
    Progress progress(outcome.jobs_run, options.progress && writer, config.name);
    const RunClock running;
    run_chunks(plan, config, chunks, writer ? &checkpoint : nullptr,
               writer ? checkpoint.done() : done, options.cluster, progress, *options.stop);
    phases.trials = running.seconds();
    const RunClock waiting;
    if (writer) checkpoint.flush();
    phases.checkpoint_wait = waiting.seconds();
  } catch (const Interrupted& stop) {
    if (options.cluster) {
      options.cluster->stop_all(stop.signal(), [&](size_t chunk, std::string&& rows) {
        if (writer) checkpoint.write(chunk, std::move(rows));
      });
    }
    if (!writer) {
      const Cluster& cluster = *options.cluster;
      throw Interrupted(stop.signal(), "rank " + std::to_string(cluster.rank()) + " had sent " +
                                           std::to_string(cluster.chunks_sent()) +
                                           " chunks to rank 0, which keeps the checkpoint");
    }
    checkpoint.flush();  // the chunks finished before the signal are kept
    throw Interrupted(stop.signal(),
                      checkpoint.dir().string() + ": " +
                          std::to_string(checkpoint.chunks_on_disk()) + " of " +
                          std::to_string(chunks.size()) +
                          " chunks saved; run the same command with --resume to continue");
  }
  outcome.wrote = writer;
  return outcome;
}

// A run that failed before any chunk was saved leaves neither its checkpoint nor the empty
// folders made for it; one that saved some keeps them for --resume.
void forget_if_empty(Checkpoint& checkpoint, const RunPaths& paths) {
  if (!checkpoint.started_here() || checkpoint.chunks_on_disk() > 0) return;
  checkpoint.remove();
  std::error_code ec;
  for (const fs::path& dir : {paths.shards, paths.experiment}) fs::remove(dir, ec);  // if empty
}

// Step 5 for a whole run: trials.csv from the chunks in order, then summary.json and run.json.
void commit_run(const ExperimentConfig& config, const ExperimentPlan& plan,
                const PipelineOptions& options, const Checkpoint& checkpoint, size_t chunks,
                json run, RunPhases phases) {
  const RunClock writing;
  commit_results(
      config, plan.layout(),
      [&](const std::function<void(std::string_view)>& line) {
        for (size_t c = 0; c < chunks; ++c) for_each_line(checkpoint.chunk_rows(c), line);
      },
      options.out,
      [&] {
        phases.output = writing.seconds();
        run["phases"] = phases_json(phases, plan.times());
        return run;
      },
      {"checkpoint"});
}

}  // namespace

PipelineOutcome run_pipeline(ExperimentConfig& config, const PipelineOptions& options) {
  if (options.until) return run_until(config, options);
  const RunClock clock;
  const auto limit = thread_limit(options.threads);
  const bool writer = !options.cluster || options.cluster->rank() == 0;
  const RunPaths paths(options, config.name);
  const OutputLocks locks = writer ? take_output(config, options, paths) : OutputLocks{};
  // Step 2: this run's jobs, in chunks.
  const ExperimentPlan plan(config, true, options.share_trials);
  RunPhases phases;
  phases.start_up = clock.seconds();
  const JobRange range =
      options.shard ? shard_range(*options.shard, plan.jobs()) : JobRange{0, plan.jobs()};
  const std::vector<JobRange> chunks = chunks_of(range, options.chunk_jobs);
  if (writer)
    refuse_beyond_disk(config.source, options.out, range.size() * config.strategies.size());
  // Step 3.
  const json manifest = checkpoint_manifest(config, options, plan, range);
  if (writer && finished_unchanged(paths, options, manifest))
    return already_complete(paths, options);
  Checkpoint checkpoint(paths.checkpoint, manifest, chunks, row_check(config));
  if (writer) {
    checkpoint.open(options.resume, options.force,
                    options.shard ? "shard " + shard_name(*options.shard) : "the run");
    if (!checkpoint.damage().empty()) std::cerr << "aspomdp: " << checkpoint.damage() << '\n';
  }
  // Step 4.
  PipelineOutcome outcome;
  try {
    outcome = run_missing_chunks(plan, config, options, chunks, checkpoint, writer, phases);
  } catch (const Interrupted&) {
    throw;
  } catch (...) {
    forget_if_empty(checkpoint, paths);  // refused before a result: nothing left behind
    throw;
  }
  outcome.trials = config.trials;
  outcome.rows = range.size() * config.strategies.size();
  outcome.points = plan.layout().points.size();
  if (!writer) return outcome;
  // Step 5.
  outcome.seconds = clock.seconds();
  json run = provenance(options, clock);
  run["jobs_run"] = outcome.jobs_run;
  run["jobs_resumed"] = outcome.jobs_reused;
  run["answer_cache"] = answer_cache_json(plan.answer_cache_stats());
  add_trial_counts(run, plan.trial_counts());
  run["identity"] = manifest["identity"];  // what a later --resume checks the result against
  run["inputs"] = manifest["inputs"];
  if (options.shard) {
    commit_shard(paths.shards, *options.shard, manifest, checkpoint, chunks.size());
    checkpoint.remove();
    outcome.written = paths.shards / shard_name(*options.shard);
    return outcome;
  }
  commit_run(config, plan, options, checkpoint, chunks.size(), std::move(run), phases);
  outcome.written = paths.experiment;  // the checkpoint went with the old folder
  return outcome;
}

}  // namespace aspomdp
