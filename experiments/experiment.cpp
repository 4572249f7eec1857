#include "experiments/experiment.hpp"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <array>
#include <chrono>
#include <map>
#include <optional>
#include <set>
#include <tuple>

#include "core/base/text.hpp"
#include "experiments/files.hpp"
#include "experiments/progress.hpp"

namespace aspomdp {

using nlohmann::json;

// The domain each point runs on, and its scene models: points whose domain-level parameters
// agree share one set (they do not depend on anything else).
struct PointDomains {
  std::vector<DomainConfig> domains;                  // per point
  std::vector<std::unique_ptr<DomainModels>> models;  // per distinct domain
  std::vector<size_t> model_of;                       // per point
};

namespace {

// The target classes of each point as class indices, checked against the domain's KB.
void resolve_target_classes(const ExperimentConfig& config, const DomainConfig& domain,
                            std::vector<PointSettings>& points) {
  for (PointSettings& p : points) {
    const bool swept = !p.target_classes.empty();
    const std::string where =
        config.source + (swept ? ": sweep.target_classes" : ": target_classes");
    const std::vector<std::string>& names = swept ? p.target_classes : config.target_classes;
    for (const std::string& name : names) {
      const int c = domain.kb.classes.find(name);
      if (c == ClassTree::kNone) {
        throw InputError(where + ": unknown class \"" + name + "\"" +
                         did_you_mean(name, domain.kb.classes.names()) + " (classes of " +
                         domain.kb.source + ")");
      }
      p.trial.target_classes.push_back(c);
    }
    if (p.trial.target_classes.empty()) continue;
    bool any = false;
    for (const KbObject& object : domain.kb.objects) {
      for (int c : p.trial.target_classes)
        any |= domain.kb.classes.is_ancestor_or_self(c, object.cls);
    }
    if (!any)
      throw InputError(where + ": no object of " + join(names) + " (or a subclass) in " +
                       domain.kb.source);
  }
}

PointDomains point_domains(const DomainConfig& base, const std::vector<PointSettings>& points,
                           uint64_t seed) {
  PointDomains out;
  std::map<std::map<std::string, double>, size_t> index;
  for (const PointSettings& p : points) {
    out.domains.push_back(base);
    apply_domain_parameters(p, out.domains.back());
  }
  for (size_t p = 0; p < points.size(); ++p) {
    auto [it, added] = index.try_emplace(points[p].domain, out.models.size());
    if (added) out.models.push_back(std::make_unique<DomainModels>(out.domains[p], seed));
    out.model_of.push_back(it->second);
  }
  return out;
}

// " (knowledge = 0.4, time_limit = 100)": a point's sweep values, for messages.
std::string point_text(const ExperimentConfig& config, const PointSettings& point) {
  std::vector<std::string> parts;
  for (size_t a = 0; a < config.sweep.size() && a < point.values.size(); ++a) {
    parts.push_back(config.sweep[a].parameter + " = " +
                    axis_value_text(config.sweep[a], point.values[a]));
  }
  return parts.empty() ? "" : " (" + join(parts) + ")";
}

}  // namespace

struct ExperimentPlan::Threads {
  // One context per thread and point: clingo controls are not shared between threads. A
  // thread's contexts share its answers: trial i asks the same questions at every point. They
  // share its camera geometries and look states too: the points' domains differ in the world's
  // parameters, never in the map.
  struct Mine {
    AnswerCache answers;
    std::optional<CameraGeometryCache> cameras;
    std::vector<std::unique_ptr<TrialContext>> contexts;
    double trial_seconds = 0;
  };
  tbb::enumerable_thread_specific<Mine> mine;
  // Trial i's existence reasoners work on the same inputs at every point and for every strategy
  // with the same prior: the run keeps their samples (up to 2^22, 32 MiB) and posteriors once.
  ReasonerStore reasoners{size_t{1} << 22};
};

namespace {

ExperimentResult layout_of(const ExperimentConfig& config, const DomainConfig& domain) {
  ExperimentResult layout;
  layout.points = expand_sweep(config);
  resolve_target_classes(config, domain, layout.points);
  layout.class_names = domain.kb.classes.names();
  layout.room_names = domain.kb.rooms;
  return layout;
}

}  // namespace

namespace {

// Whether two points draw the same world for a trial (they differ only in what the world does
// not depend on, such as the time limit or the metareasoning): only then do their knowledge
// bases ask the same questions, and an answer cache can give any back. Otherwise it would
// only copy answers (fig4's knowledge sweep: no question asked twice).
bool points_share_worlds(const std::vector<PointSettings>& points) {
  // same_draws compares fields for equality, so a repeated key is a shared pair: one pass over
  // a set rather than every pair (a sweep of 10^4 points would compare 5 * 10^7 of them).
  using Key =
      std::tuple<std::map<std::string, double>, double, double, int, std::vector<int>, int, double>;
  std::set<Key> seen;
  for (const PointSettings& p : points) {
    const WorldOptions w = world_options(p.trial);
    if (!seen.emplace(p.domain, w.knowledge, w.p_target_absent, w.start_cell, w.target_classes,
                      w.history_domains, w.presence_rate)
             .second)
      return true;
  }
  return false;
}

}  // namespace

ExperimentResult experiment_layout(const ExperimentConfig& config) {
  return layout_of(config, load_domain(config.domain_path));
}

ExperimentResult experiment_layout(const ExperimentConfig& config, const DomainConfig& domain) {
  return layout_of(config, domain);
}

ExperimentPlan::ExperimentPlan(const ExperimentConfig& config, bool share_answers)
    : config_(config), share_answers_(share_answers), threads_(std::make_unique<Threads>()) {
  base_domain_ = std::make_unique<DomainConfig>(load_domain(config.domain_path));
  layout_ = layout_of(config, *base_domain_);
  share_answers_ = share_answers_ && points_share_worlds(layout_.points);
  domains_ =
      std::make_unique<PointDomains>(point_domains(*base_domain_, layout_.points, config.seed));
}

ExperimentPlan::~ExperimentPlan() = default;

AnswerCacheStats ExperimentPlan::answer_cache_stats() const {
  AnswerCacheStats stats;
  for (const Threads::Mine& thread : threads_->mine) {
    stats.lookups += thread.answers.lookups();
    stats.hits += thread.answers.hits();
  }
  return stats;
}

PlanTimes ExperimentPlan::times() const {
  PlanTimes times;
  for (const Threads::Mine& thread : threads_->mine) {
    times.trials += thread.trial_seconds;
    for (const auto& context : thread.contexts) {
      if (context) times.clingo += context->kb_seconds();
    }
  }
  return times;
}

size_t ExperimentPlan::jobs() const {
  return layout_.points.size() * static_cast<size_t>(config_.trials);
}

void ExperimentPlan::run_job(size_t job, ExperimentRow* rows) const {
  const size_t trials = static_cast<size_t>(config_.trials);
  run_trial(job / trials, job % trials, rows);
}

void ExperimentPlan::run_trial(size_t point, uint64_t trial, ExperimentRow* rows) const {
  Threads::Mine& thread = threads_->mine.local();
  auto& mine = thread.contexts;
  if (mine.empty()) mine.resize(layout_.points.size());
  if (!thread.cameras) thread.cameras.emplace(base_domain_->map);
  if (!mine[point]) {
    mine[point] = std::make_unique<TrialContext>(
        domains_->domains[point], config_.seed, domains_->models[domains_->model_of[point]].get(),
        share_answers_ ? &thread.answers : nullptr, &*thread.cameras, &threads_->reasoners);
  }
  const auto start = std::chrono::steady_clock::now();
  for (size_t s = 0; s < config_.strategies.size(); ++s) {
    ExperimentRow& row = rows[s];
    row.point = static_cast<int>(point);
    row.trial = trial;
    row.strategy = static_cast<int>(s);
    const StrategyEntry& entry = config_.strategies[s];
    try {
      row.record =
          mine[point]->run(*entry.strategy, entry.options, trial, layout_.points[point].trial);
    } catch (const InputError& e) {
      throw InputError(config_.source + ": point " + std::to_string(point) +
                       point_text(config_, layout_.points[point]) + ", strategy \"" + entry.name +
                       "\": " + e.what());
    }
  }
  thread.trial_seconds +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::unique_ptr<tbb::global_control> thread_limit(int threads) {
  if (threads <= 0) return nullptr;
  return std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                               static_cast<size_t>(threads));
}

ExperimentResult run_experiment(const ExperimentConfig& config, const RunOptions& options) {
  const auto limit = thread_limit(options.threads);
  const auto start = std::chrono::steady_clock::now();
  const ExperimentPlan plan(config, options.share_answers);
  ExperimentResult result = plan.layout();
  const size_t jobs = plan.jobs(), strategies = config.strategies.size();
  // Every row keeps its world until the end: refuse up front a run that cannot fit, rather
  // than dying of bad_alloc after an hour (`aspomdp run` streams its rows instead).
  const size_t objects = plan.base_domain().kb.objects.size();
  const double row_bytes = sizeof(ExperimentRow) +
                           objects * (sizeof(int) * 2 + sizeof(std::array<double, 2>)) +
                           sizeof(double) * plan.base_domain().map.rooms() + 64;
  const double need = row_bytes * static_cast<double>(jobs) * static_cast<double>(strategies);
  refuse_beyond_memory(need,
                       config.source + ": " + std::to_string(jobs) + " jobs x " +
                           std::to_string(strategies) + " strategies' rows need",
                       "use fewer trials or points");
  result.rows.resize(jobs * strategies);
  {
    Progress progress(jobs, options.progress, config.name);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, jobs, 4),
                      [&](const tbb::blocked_range<size_t>& range) {
                        for (size_t job = range.begin(); job != range.end(); ++job) {
                          plan.run_job(job, &result.rows[job * strategies]);
                          progress.add(1);
                        }
                      });
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace aspomdp
