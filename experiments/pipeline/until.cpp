#include "experiments/pipeline/until.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <charconv>
#include <cmath>

#include "core/base/statistics.hpp"
#include "core/base/text.hpp"
#include "experiments/budget.hpp"
#include "experiments/files.hpp"
#include "experiments/outputs.hpp"
#include "experiments/pipeline/checkpoint.hpp"
#include "experiments/pipeline/pipeline.hpp"
#include "experiments/pipeline/run_identity.hpp"
#include "experiments/pipeline/shards.hpp"
#include "experiments/progress.hpp"

namespace aspomdp {

using nlohmann::json;

UntilRule parse_until(const std::string& text, int max_trials) {
  const std::string form = "--until " + text + ": expected METRIC:ci95<X (e.g. time:ci95<5)";
  const size_t colon = text.find(":ci95<");
  if (colon == std::string::npos) throw InputError(form);
  UntilRule rule;
  rule.metric = text.substr(0, colon);
  try {
    find_metric(rule.metric);
  } catch (const InputError& e) {
    throw InputError(std::string("--until: ") + e.what());
  }
  const std::string number = text.substr(colon + 6);
  const auto [end, ec] =
      std::from_chars(number.data(), number.data() + number.size(), rule.half_width);
  if (ec != std::errc() || end != number.data() + number.size() || !(rule.half_width > 0) ||
      !std::isfinite(rule.half_width)) {
    throw InputError(form + "; X must be a positive number");
  }
  rule.max_trials = max_trials;
  return rule;
}

namespace {

// The rows so far, as trials.csv lines and as the rule's metric, by point and strategy.
class UntilRows {
 public:
  UntilRows(const ExperimentConfig& config, const ExperimentPlan& plan, const Metric& metric)
      : columns_(trial_columns(config, plan.layout())),
        metric_(metric),
        lines_(plan.layout().points.size()),
        values_(lines_.size(), std::vector<std::vector<double>>(config.strategies.size())) {}

  void add(const std::vector<ExperimentRow>& rows) {
    for (const ExperimentRow& row : rows) {
      const size_t p = static_cast<size_t>(row.point);
      lines_[p].push_back(csv_line(columns_, row));
      values_[p][static_cast<size_t>(row.strategy)].push_back(metric_.value(row.record));
    }
  }

  // Every point's CI half-width below the rule's, for every strategy that defines the metric.
  bool precise(double half_width) const {
    for (const auto& point : values_) {
      for (std::vector<double> v : point) {
        std::erase_if(v, [](double x) { return std::isnan(x); });
        if (v.empty()) continue;  // the strategy does not define the metric
        const Summary summary = summarize(v);
        if (v.size() < 2 || !((summary.ci_high - summary.ci_low) / 2 < half_width)) return false;
      }
    }
    return true;
  }

  // Whether any strategy at any point has given the metric a value.
  bool defined() const {
    for (const auto& point : values_) {
      for (const std::vector<double>& v : point) {
        if (std::any_of(v.begin(), v.end(), [](double x) { return !std::isnan(x); })) return true;
      }
    }
    return false;
  }

  LineSource lines() const {
    return [this](const std::function<void(std::string_view)>& line) {
      for (const auto& point : lines_) {
        for (const std::string& l : point) line(l);
      }
    };
  }

 private:
  std::vector<Column> columns_;
  const Metric& metric_;
  std::vector<std::vector<std::string>> lines_;           // [point][trial * strategies + s]
  std::vector<std::vector<std::vector<double>>> values_;  // [point][strategy][trial]
};

// The most trials a point may take: --max-trials, or 100 batches.
int trial_cap(const UntilRule& rule, int batch) {
  const int max = rule.max_trials > 0 ? rule.max_trials : std::min(max_trials, 100 * batch);
  if (max > max_trials)
    throw InputError("--max-trials " + std::to_string(max) + ": more than " +
                     std::to_string(max_trials));
  if (max < batch)
    throw InputError("--max-trials " + std::to_string(max) + ": below one batch (" +
                     std::to_string(batch) + " trials)");
  return max;
}

// Trials [first, last) of every point, in parallel.
std::vector<ExperimentRow> run_batch(const ExperimentPlan& plan, size_t strategies, int first,
                                     int last, Progress& progress, const std::atomic<int>& stop) {
  const size_t points = plan.layout().points.size(), width = static_cast<size_t>(last - first);
  std::vector<ExperimentRow> rows(points * width * strategies);
  tbb::parallel_for(size_t{0}, points * width, [&](size_t job) {
    if (const int signal = stop.load())
      throw Interrupted(signal, "--until runs keep no checkpoint; nothing was written");
    plan.run_trial(job / width, static_cast<uint64_t>(first) + job % width,
                   &rows[job * strategies]);
    progress.add(1);
  });
  return rows;
}

}  // namespace

PipelineOutcome run_until(ExperimentConfig& config, const PipelineOptions& options) {
  if (options.shard || options.cluster || options.resume) {
    throw InputError(
        "--until runs in one process: it cannot be combined with --shard, --mpi or --resume");
  }
  const RunClock clock;
  const auto limit = thread_limit(options.threads);
  require_own_folders(options.out, options.out / config.name);
  check_output_directory(options.out, config.name);
  const OutputLock lock(options.out, config.name);
  refuse_beside_shards(options.out / config.name);
  refuse_beside_checkpoint(options.out / config.name / "checkpoint", "--until", "would discard",
                           options.force);
  const UntilRule& rule = *options.until;
  const int batch = config.trials, max = trial_cap(rule, batch);
  const ExperimentPlan plan(config);
  const size_t points = plan.layout().points.size(), strategies = config.strategies.size();
  const size_t most_rows = static_cast<size_t>(max) * points * strategies;
  // --until keeps its rows in memory until the final count is known (about 250 bytes a row).
  refuse_beyond_memory(
      250.0 * static_cast<double>(most_rows),
      config.source + ": --until up to " + std::to_string(most_rows) + " trial rows needs",
      "lower --max-trials");
  refuse_beyond_disk(config.source, options.out, most_rows / 2);
  UntilRows rows(config, plan, find_metric(rule.metric));
  Progress progress(static_cast<size_t>(max) * points, options.progress, config.name);
  int trials = 0;
  std::vector<int> history;
  do {
    const int next = std::min(max, trials + batch);
    rows.add(run_batch(plan, strategies, trials, next, progress, *options.stop));
    history.push_back(trials = next);
    // Otherwise the rule holds at once, vacuously, and the run stops after one batch unasked.
    if (!rows.defined()) {
      throw InputError("--until " + rule.metric + ": no strategy of " + config.source +
                       " gave it a value in the first " + std::to_string(trials) +
                       " trials (see aspomdp metrics); nothing written");
    }
  } while (!rows.precise(rule.half_width) && trials < max);
  config.trials = trials;
  PipelineOutcome outcome;
  outcome.trials = trials;
  outcome.rows = points * static_cast<size_t>(trials) * strategies;
  outcome.points = points;
  outcome.jobs_run = points * static_cast<size_t>(trials);
  outcome.seconds = clock.seconds();
  json run = provenance(options, clock);
  run["answer_cache"] = answer_cache_json(plan.answer_cache_stats());
  run["inputs"] = input_files(config, plan.base_domain());
  run["identity"] = run_identity(config, options.overrides, run["inputs"]);
  run["until"] = {{"metric", rule.metric}, {"ci95_half_width_below", rule.half_width},
                  {"batch", batch},        {"max_trials", max},
                  {"batches", history},    {"final_trials", trials}};
  commit_results(config, plan.layout(), rows.lines(), options.out, [&run] { return run; }, {});
  outcome.written = options.out / config.name;
  return outcome;
}

}  // namespace aspomdp
