#include "experiments/experiment.hpp"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <future>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <tuple>

#include "core/base/text.hpp"
#include "core/kb/answer_cache.hpp"
#include "experiments/budget.hpp"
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
    TrialCounts counts;
  };
  tbb::enumerable_thread_specific<Mine> mine;
  // Trial i's existence reasoners work on the same inputs at every point and for every strategy
  // with the same prior: the run keeps their samples (up to 2^22, 32 MiB) and posteriors once.
  ReasonerStore reasoners{size_t{1} << 22};
};

// Which points' rows each strategy takes from one simulation of the trial, and the simulations
// some jobs still need (ExperimentPlan's constructor comment).
struct TrialSharing {
  struct Group {
    size_t source = 0;                   // the point simulated: the longest time limit
    std::vector<size_t> members;         // every point served, the source among them
    std::vector<double> shorter_limits;  // the members' limits below the source's, ascending
  };
  std::vector<StrategyReads> reads;                 // by strategy, from composing at point 0
  std::vector<std::vector<int>> group_of;           // [strategy][point]: -1 simulated alone
  std::vector<std::vector<Group>> groups;           // [strategy]
  std::vector<std::pair<size_t, size_t>> expected;  // job ranges to run, sorted; empty: none
  bool any = false;                                 // some strategy shares
  std::once_flag found;
  struct Entry {
    std::shared_future<std::shared_ptr<const SharedTrial>> trial;
    size_t takers_left = 0;  // expected member jobs that have not taken their row yet
  };
  std::mutex mutex;
  std::map<std::tuple<size_t, size_t, uint64_t>, Entry> kept;  // (strategy, group, trial)

  bool expects(size_t job) const {
    auto it = std::upper_bound(expected.begin(), expected.end(), job,
                               [](size_t j, const auto& r) { return j < r.first; });
    return it != expected.begin() && job < std::prev(it)->second;
  }
};

namespace {

// The settings a strategy's rows depend on, given what its robot reads: the point's, less the
// knowledge and the time limit where the robot reads neither.
PointSettings what_rows_depend_on(PointSettings point, const StrategyReads& reads) {
  point.values.clear();
  if (!reads.briefing) point.trial.knowledge = -1;
  if (!reads.time_left) point.trial.time_limit = -2;
  return point;
}

}  // namespace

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

ExperimentPlan::ExperimentPlan(const ExperimentConfig& config, bool share_answers,
                               bool share_trials)
    : config_(config), share_answers_(share_answers), threads_(std::make_unique<Threads>()) {
  base_domain_ = std::make_unique<DomainConfig>(load_domain(config.domain_path));
  layout_ = layout_of(config, *base_domain_);
  share_answers_ = share_answers_ && points_share_worlds(layout_.points);
  domains_ =
      std::make_unique<PointDomains>(point_domains(*base_domain_, layout_.points, config.seed));
  bool shareable_axis = false;
  for (const SweepAxis& axis : config.sweep) {
    shareable_axis |=
        (axis.parameter == "knowledge" || axis.parameter == "time_limit") && axis.values.size() > 1;
  }
  if (share_trials && shareable_axis) sharing_ = std::make_unique<TrialSharing>();
}

namespace {

// The points whose sweep values agree but on the axes the robot does not read (`reads`): each
// set of two or more is one shared trial's.
std::vector<std::vector<size_t>> points_alike(const ExperimentConfig& config,
                                              const std::vector<PointSettings>& points,
                                              const StrategyReads& reads) {
  std::map<std::vector<double>, std::vector<size_t>> by_others;
  for (size_t p = 0; p < points.size(); ++p) {
    std::vector<double> others;
    for (size_t a = 0; a < config.sweep.size(); ++a) {
      const std::string& name = config.sweep[a].parameter;
      if ((name == "knowledge" && !reads.briefing) || (name == "time_limit" && !reads.time_left))
        continue;
      others.push_back(points[p].values[a]);
    }
    by_others[others].push_back(p);
  }
  std::vector<std::vector<size_t>> alike;
  for (auto& [others, members] : by_others) {
    if (members.size() > 1) alike.push_back(std::move(members));
  }
  return alike;
}

}  // namespace

// Points are grouped by their other axes' values, then each group is checked by the settings
// themselves: two points of a group must differ in nothing but what the robot does not read.
// Found by the first job that runs, with its thread's context: the start-up grounds no KB of
// its own for it.
void ExperimentPlan::find_shared_trials(TrialContext& probe) const {
  TrialSharing* sharing = sharing_.get();
  const std::vector<PointSettings>& points = layout_.points;
  auto limit = [&](size_t p) { return time_limit_of(domains_->domains[p], points[p].trial); };
  for (const StrategyEntry& entry : config_.strategies) {
    StrategyReads reads;  // a strategy that cannot be composed here shares nothing
    try {
      reads = probe.reads(*entry.strategy, entry.options, 0, points[0].trial);
    } catch (const InputError&) {
    }
    sharing->reads.push_back(reads);
    std::vector<int> group_of(points.size(), -1);
    std::vector<TrialSharing::Group> groups;
    for (std::vector<size_t>& members : points_alike(config_, points, reads)) {
      TrialSharing::Group group;
      group.source = *std::max_element(members.begin(), members.end(), [&](size_t a, size_t b) {
        return limit(a) < limit(b);  // the first of the longest
      });
      const PointSettings depends = what_rows_depend_on(points[group.source], reads);
      for (size_t m : members) {
        if (!(what_rows_depend_on(points[m], reads) == depends) ||
            domains_->model_of[m] != domains_->model_of[group.source])
          throw std::logic_error(
              "points grouped for a shared trial differ in more than the knowledge and the time "
              "limit");
        if (limit(m) < limit(group.source)) group.shorter_limits.push_back(limit(m));
        group_of[m] = static_cast<int>(groups.size());
      }
      std::sort(group.shorter_limits.begin(), group.shorter_limits.end());
      group.shorter_limits.erase(
          std::unique(group.shorter_limits.begin(), group.shorter_limits.end()),
          group.shorter_limits.end());
      group.members = std::move(members);
      groups.push_back(std::move(group));
    }
    sharing->any |= !groups.empty();
    sharing->group_of.push_back(std::move(group_of));
    sharing->groups.push_back(std::move(groups));
  }
}

void ExperimentPlan::expect_jobs(const std::vector<std::pair<size_t, size_t>>& ranges) const {
  if (!sharing_) return;
  const std::lock_guard<std::mutex> lock(sharing_->mutex);
  sharing_->expected = ranges;
  std::sort(sharing_->expected.begin(), sharing_->expected.end());
  sharing_->kept.clear();
}

bool ExperimentPlan::shares_trials() const { return sharing_ != nullptr; }

TrialCounts ExperimentPlan::trial_counts() const {
  TrialCounts counts;
  for (const Threads::Mine& thread : threads_->mine) {
    counts.run += thread.counts.run;
    counts.derived += thread.counts.derived;
  }
  return counts;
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

TrialContext& ExperimentPlan::context(size_t point) const {
  Threads::Mine& thread = threads_->mine.local();
  auto& mine = thread.contexts;
  if (mine.empty()) mine.resize(layout_.points.size());
  if (!thread.cameras) thread.cameras.emplace(base_domain_->map);
  if (!mine[point]) {
    mine[point] = std::make_unique<TrialContext>(
        domains_->domains[point], config_.seed, domains_->models[domains_->model_of[point]].get(),
        share_answers_ ? &thread.answers : nullptr, &*thread.cameras, &threads_->reasoners);
  }
  return *mine[point];
}

// A member's row from its group's simulation of the trial: the first member to ask simulates
// it (others asking meanwhile wait for it), and it is kept until every expected member has
// taken its row.
std::optional<TrialRecord> ExperimentPlan::shared_record(size_t strategy, size_t point,
                                                         uint64_t trial) const {
  TrialSharing& sharing = *sharing_;
  const auto g = static_cast<size_t>(sharing.group_of[strategy][point]);
  const TrialSharing::Group& group = sharing.groups[strategy][g];
  const auto key = std::make_tuple(strategy, g, trial);
  const auto trials = static_cast<size_t>(config_.trials);
  std::shared_future<std::shared_ptr<const SharedTrial>> shared;
  std::promise<std::shared_ptr<const SharedTrial>> mine;
  bool simulate = false;
  {
    const std::lock_guard<std::mutex> lock(sharing.mutex);
    auto it = sharing.kept.find(key);
    if (it == sharing.kept.end()) {
      size_t takers = 0;
      for (size_t m : group.members) takers += sharing.expects(m * trials + trial);
      if (takers < 2) return std::nullopt;  // no one else to share with: a run of its own
      simulate = true;
      shared = mine.get_future().share();
      sharing.kept.emplace(key, TrialSharing::Entry{shared, takers - 1});
    } else {
      shared = it->second.trial;
      if (--it->second.takers_left == 0) sharing.kept.erase(it);
    }
  }
  Threads::Mine& thread = threads_->mine.local();
  if (simulate) {
    const StrategyEntry& entry = config_.strategies[strategy];
    try {
      auto run = std::make_shared<SharedTrial>(
          context(group.source)
              .run_shared(*entry.strategy, entry.options, trial, layout_.points[group.source].trial,
                          group.shorter_limits));
      const StrategyReads& probed = sharing.reads[strategy];
      if ((run->reads.briefing && !probed.briefing) || (run->reads.time_left && !probed.time_left))
        throw std::logic_error("strategy \"" + entry.name + "\" read at trial " +
                               std::to_string(trial) + " what it did not read at trial 0");
      mine.set_value(std::move(run));
    } catch (...) {
      mine.set_exception(std::current_exception());
    }
    ++thread.counts.run;
  } else {
    ++thread.counts.derived;
  }
  return context(point).derive(*shared.get(), trial, layout_.points[point].trial);
}

void ExperimentPlan::run_trial(size_t point, uint64_t trial, ExperimentRow* rows) const {
  Threads::Mine& thread = threads_->mine.local();
  TrialContext& own = context(point);
  bool sharing = sharing_ && !sharing_->expected.empty();
  if (sharing) {
    std::call_once(sharing_->found, [&] { find_shared_trials(context(0)); });
    sharing = sharing_->any;
  }
  const auto start = std::chrono::steady_clock::now();
  for (size_t s = 0; s < config_.strategies.size(); ++s) {
    ExperimentRow& row = rows[s];
    row.point = static_cast<int>(point);
    row.trial = trial;
    row.strategy = static_cast<int>(s);
    const StrategyEntry& entry = config_.strategies[s];
    try {
      std::optional<TrialRecord> shared;
      if (sharing && sharing_->group_of[s][point] >= 0) shared = shared_record(s, point, trial);
      if (shared) {
        row.record = std::move(*shared);
      } else {
        row.record = own.run(*entry.strategy, entry.options, trial, layout_.points[point].trial);
        ++thread.counts.run;
      }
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
  const ExperimentPlan plan(config, options.share_answers, options.share_trials);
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
    plan.expect_jobs({{0, jobs}});
    // Trial-major, so that the points sharing a trial's simulation ask for it together.
    const size_t points = result.points.size(), trials = jobs / std::max<size_t>(points, 1);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, jobs, 4),
                      [&](const tbb::blocked_range<size_t>& range) {
                        for (size_t i = range.begin(); i != range.end(); ++i) {
                          const size_t job = (i % points) * trials + i / points;
                          plan.run_job(job, &result.rows[job * strategies]);
                          progress.add(1);
                        }
                      });
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace aspomdp
