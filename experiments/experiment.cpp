#include "experiments/experiment.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cctype>
#include <charconv>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <map>
#include <mutex>
#include <optional>
#include <thread>
#include <unistd.h>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include "core/base/json_fields.hpp"
#include "experiments/progress.hpp"
#include "core/base/text.hpp"

namespace aspomdp {

using nlohmann::json;

const std::vector<std::string>& metric_names() {
  static const std::vector<std::string> names = {"accuracy", "time", "error_cells", "found",
                                                 "claimed_present", "top1_correct", "top2_correct", "scenes",
                                                 "existence_error"};
  return names;
}

std::string format_number(double x) {
  if (std::isnan(x)) return "";
  char buffer[64];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, x);
  return ec == std::errc() ? std::string(buffer, end) : std::string("nan");
}

double metric_value(const TrialRecord& record, const std::string& metric) {
  const TrialResult& r = record.result;
  if (metric == "accuracy") return r.accuracy;
  if (metric == "time") return record.room_level_only ? std::nan("") : r.time;
  if (metric == "error_cells") return r.error_cells;
  // found: the claimed cell is the target's; claimed_present: a cell was claimed while the
  // target was there (right cell or not).
  if (metric == "found" || metric == "claimed_present") {
    if (record.room_level_only) return std::nan("");
    const bool claimed_present = r.terminated_by == Termination::claimed && r.target_present;
    return (metric == "found" ? claimed_present && r.reported_cell == r.true_cell : claimed_present) ? 1 : 0;
  }
  if (metric == "top1_correct") return record.true_room < 0 ? std::nan("") : record.top1_correct;
  if (metric == "top2_correct") return record.true_room < 0 ? std::nan("") : record.top2_correct;
  if (metric == "scenes") return record.room_level_only ? std::nan("") : r.scenes;
  if (metric == "existence_error") return record.existence_error;
  throw InputError("unknown metric \"" + metric + "\"" + did_you_mean(metric, metric_names()));
}

namespace {

StrategyEntry parse_strategy(const json& value, const std::string& source, size_t index) {
  std::vector<std::string> keys = {"name", "strategy"};
  for (const std::string& o : option_names()) keys.push_back(o);
  JsonFields f(value, "strategies[" + std::to_string(index) + "]", source, keys);
  StrategyEntry e;
  const std::string strategy_name = f.string("strategy");  // these two throw with their own place
  const std::optional<std::string> name = f.has("name") ? std::optional(f.string("name")) : std::nullopt;
  try {
    e.strategy = &find_strategy(strategy_name);
    e.name = name.value_or(e.strategy->name);
    // Names become CSV cells and file-safe labels: plain characters only.
    const bool plain = !e.name.empty() && e.name.size() <= 64 && std::all_of(e.name.begin(), e.name.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' || c == '+';
    });
    if (!plain) {
      throw InputError("\"name\": " + json(e.name.substr(0, 64)).dump() +
                       " must be 1-64 letters, digits or _ - . + (it labels CSV rows)");
    }
    json given = value;
    given.erase("name");
    given.erase("strategy");
    e.options = strategy_options(*e.strategy, given, [](const std::string& o) { return "\"" + o + "\""; }, false);
  } catch (const InputError& error) {
    f.fail(error.what());
  }
  return e;
}

void parse_strategies(const JsonFields& top, ExperimentConfig& c) {
  const json& strategies = top.get("strategies");
  if (!strategies.is_array() || strategies.empty()) top.fail("\"strategies\" must be a non-empty list");
  for (size_t i = 0; i < strategies.size(); ++i) c.strategies.push_back(parse_strategy(strategies[i], c.source, i));
  for (size_t i = 0; i < c.strategies.size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      if (c.strategies[i].name == c.strategies[j].name) {
        throw InputError(c.source + ": strategies[" + std::to_string(i) + "]: duplicate name \"" +
                         c.strategies[i].name + "\" (give each entry a distinct \"name\")");
      }
    }
  }
}

void parse_settings(const JsonFields& top, ExperimentConfig& c) {
  if (!top.has("settings")) return;
  const json& settings = top.get("settings");
  if (!settings.is_object()) top.fail("\"settings\" must be an object {parameter: value}");
  for (const auto& [key, value] : settings.items()) {
    find_parameter(key, c.source + ": settings");
    if (!value.is_number()) throw InputError(c.source + ": settings." + key + ": must be a number");
    c.settings[key] = value;
  }
}

// A "target_classes" value: a class name, or a list of them to draw the target among.
std::vector<std::string> class_set(const json& v, const std::string& source) {
  std::vector<std::string> set;
  if (v.is_string()) set.push_back(v.get<std::string>());
  if (v.is_array()) {
    for (const json& name : v) {
      if (name.is_string()) set.push_back(name.get<std::string>());
    }
  }
  if (set.empty() || (v.is_array() && set.size() != v.size())) {
    throw InputError(source + ": sweep.target_classes: each value must be a class name or a "
                     "non-empty list of class names");
  }
  return set;
}

SweepAxis parse_axis(const std::string& key, const json& values, const std::string& source) {
  if (key != "target_classes") find_parameter(key, source + ": sweep");
  if (!values.is_array()) throw InputError(source + ": sweep." + key + ": must be a list of values, as [" + values.dump() + "]");
  if (values.empty()) throw InputError(source + ": sweep." + key + ": an empty sweep (give at least one value)");
  SweepAxis axis{key, {}, {}};
  for (const json& v : values) {
    if (key == "target_classes") {
      axis.values.push_back(static_cast<double>(axis.class_sets.size()));
      axis.class_sets.push_back(class_set(v, source));
      continue;
    }
    if (!v.is_number()) throw InputError(source + ": sweep." + key + ": values must be numbers");
    axis.values.push_back(v.get<double>());
  }
  return axis;
}

void parse_sweep(const JsonFields& top, ExperimentConfig& c) {
  if (!top.has("sweep")) return;
  const json& sweep = top.get("sweep");
  if (!sweep.is_object()) top.fail("\"sweep\" must be an object {parameter: [values]}");
  for (const auto& [key, values] : sweep.items()) c.sweep.push_back(parse_axis(key, values, c.source));
}

}  // namespace

ExperimentConfig load_experiment(const std::filesystem::path& path) {
  return parse_experiment(load_json_extending(path, {"domain"}), path.string(), path.parent_path());
}

ExperimentConfig parse_experiment(nlohmann::json document, const std::string& source,
                                  const std::filesystem::path& base_dir) {
  ExperimentConfig c;
  c.source = source;
  c.document = std::move(document);
  JsonFields top(c.document, "top level", c.source,
                 {"experiment", "description", "domain", "trials", "seed", "strategies", "settings", "sweep",
                  "target_classes", "paper"});
  c.name = top.string("experiment");
  if (!is_asp_identifier(c.name) || c.name.size() > 64) {
    top.fail("\"experiment\" must be a plain name of at most 64 characters (lowercase letters, digits, _)");
  }
  c.domain_path = top.string("domain");
  if (c.domain_path.is_relative()) c.domain_path = base_dir / c.domain_path;
  if (!std::filesystem::exists(c.domain_path)) top.fail("\"domain\": " + c.domain_path.string() + ": no such file");
  c.trials = top.integer("trials", c.trials, 1, max_trials);
  c.seed = static_cast<uint64_t>(top.integer("seed", 1, 0, 2147483647));
  parse_strategies(top, c);
  c.target_classes = top.strings("target_classes", false);
  parse_settings(top, c);
  parse_sweep(top, c);
  expand_sweep(c);  // validates every value now, before anything runs
  return c;
}

void apply_override(ExperimentConfig& config, const std::string& assignment) {
  if (assignment.substr(0, assignment.find('=')) == "target_classes") {
    throw InputError("--set target_classes: a list of class names; set it (or its sweep) in " + config.source);
  }
  {
    // The name first: "--set observation_reuse=false" is an unknown parameter, not a bad number.
    const std::string name = assignment.substr(0, assignment.find('='));
    std::vector<std::string> keys = parameter_names();
    keys.push_back("trials");
    keys.push_back("seed");
    if (assignment.find('=') != std::string::npos && std::find(keys.begin(), keys.end(), name) == keys.end()) {
      throw InputError("--set: unknown parameter \"" + name + "\"" + did_you_mean(name, keys) +
                       " (strategy options are set per strategy in " + config.source + ")");
    }
  }
  const auto [key, value] = parse_assignment(assignment);
  // Checked before any conversion: a double outside an integer's range is undefined to cast.
  if (key == "trials") {
    if (!(value >= 1 && value <= max_trials && value == std::floor(value))) {
      throw InputError("--set trials=" + format_number(value) + ": must be an integer in [1, " +
                       std::to_string(max_trials) + "]");
    }
    config.trials = static_cast<int>(value);
  } else if (key == "seed") {
    if (!(value >= 0 && value <= 9007199254740992.0 && value == std::floor(value))) {
      throw InputError("--set seed=" + format_number(value) + ": must be an integer in [0, 2^53] (use --seed for larger)");
    }
    config.seed = static_cast<uint64_t>(value);
  } else {
    std::vector<std::string> keys = parameter_names();
    keys.push_back("trials");
    keys.push_back("seed");
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) {
      throw InputError("--set: unknown parameter \"" + key + "\"" + did_you_mean(key, keys));
    }
    PointSettings check;
    set_parameter(check, key, value, "--set");  // blames the command line, not the file
    config.settings[key] = value;
    // A parameter set on the command line replaces its sweep axis.
    std::erase_if(config.sweep, [&key = key](const SweepAxis& a) { return a.parameter == key; });
  }
  expand_sweep(config);
}

std::string axis_value_text(const SweepAxis& axis, double value) {
  if (axis.class_sets.empty()) return format_number(value);
  return join(axis.class_sets.at(static_cast<size_t>(value)), "|");
}

std::vector<PointSettings> expand_sweep(const ExperimentConfig& config) {
  PointSettings base;
  for (const auto& [key, value] : config.settings.items()) {
    set_parameter(base, key, value.get<double>(), config.source + ": settings");
  }
  std::vector<PointSettings> points = {base};
  for (const SweepAxis& axis : config.sweep) {
    std::vector<PointSettings> next;
    for (const PointSettings& p : points) {
      for (double v : axis.values) {
        PointSettings q = p;
        q.values.push_back(v);
        if (axis.class_sets.empty()) {
          set_parameter(q, axis.parameter, v, config.source + ": sweep");
        } else {
          q.target_classes = axis.class_sets[static_cast<size_t>(v)];
        }
        next.push_back(std::move(q));
      }
    }
    points = std::move(next);
  }
  return points;
}

// The domain each point runs on, and its scene models: points whose domain-level parameters
// agree share one set (they do not depend on anything else).
struct PointDomains {
  std::vector<DomainConfig> domains;                   // per point
  std::vector<std::unique_ptr<DomainModels>> models;   // per distinct domain
  std::vector<size_t> model_of;                        // per point
};

namespace {

// The target classes of each point as class indices, checked against the domain's KB.
void resolve_target_classes(const ExperimentConfig& config, const DomainConfig& domain,
                            std::vector<PointSettings>& points) {
  for (PointSettings& p : points) {
    const bool swept = !p.target_classes.empty();
    const std::string where = config.source + (swept ? ": sweep.target_classes" : ": target_classes");
    const std::vector<std::string>& names = swept ? p.target_classes : config.target_classes;
    for (const std::string& name : names) {
      const int c = domain.kb.classes.find(name);
      if (c == ClassTree::kNone) {
        throw InputError(where + ": unknown class \"" + name + "\"" + did_you_mean(name, domain.kb.classes.names()) +
                         " (classes of " + domain.kb.source + ")");
      }
      p.trial.target_classes.push_back(c);
    }
    if (p.trial.target_classes.empty()) continue;
    bool any = false;
    for (const KbObject& object : domain.kb.objects) {
      for (int c : p.trial.target_classes) any |= domain.kb.classes.is_ancestor_or_self(c, object.cls);
    }
    if (!any) throw InputError(where + ": no object of " + join(names) + " (or a subclass) in " + domain.kb.source);
  }
}

PointDomains point_domains(const DomainConfig& base, const std::vector<PointSettings>& points, uint64_t seed) {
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
    parts.push_back(config.sweep[a].parameter + " = " + axis_value_text(config.sweep[a], point.values[a]));
  }
  return parts.empty() ? "" : " (" + join(parts) + ")";
}

}  // namespace

struct ExperimentPlan::Threads {
  // One context per thread and point: clingo controls are not shared between threads.
  tbb::enumerable_thread_specific<std::vector<std::unique_ptr<TrialContext>>> contexts;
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

ExperimentResult experiment_layout(const ExperimentConfig& config) {
  return layout_of(config, load_domain(config.domain_path));
}

ExperimentPlan::ExperimentPlan(const ExperimentConfig& config) : config_(config), threads_(std::make_unique<Threads>()) {
  base_domain_ = std::make_unique<DomainConfig>(load_domain(config.domain_path));
  layout_ = layout_of(config, *base_domain_);
  domains_ = std::make_unique<PointDomains>(point_domains(*base_domain_, layout_.points, config.seed));
}

ExperimentPlan::~ExperimentPlan() = default;

size_t ExperimentPlan::jobs() const { return layout_.points.size() * static_cast<size_t>(config_.trials); }

void ExperimentPlan::run_job(size_t job, ExperimentRow* rows) const {
  const size_t trials = static_cast<size_t>(config_.trials);
  run_trial(job / trials, job % trials, rows);
}

void ExperimentPlan::run_trial(size_t point, uint64_t trial, ExperimentRow* rows) const {
  auto& mine = threads_->contexts.local();
  if (mine.empty()) mine.resize(layout_.points.size());
  if (!mine[point]) {
    mine[point] = std::make_unique<TrialContext>(domains_->domains[point], config_.seed,
                                                 domains_->models[domains_->model_of[point]].get());
  }
  for (size_t s = 0; s < config_.strategies.size(); ++s) {
    ExperimentRow& row = rows[s];
    row.point = static_cast<int>(point);
    row.trial = trial;
    row.strategy = static_cast<int>(s);
    const StrategyEntry& entry = config_.strategies[s];
    try {
      row.record = mine[point]->run(*entry.strategy, entry.options, trial, layout_.points[point].trial);
    } catch (const InputError& e) {
      throw InputError(config_.source + ": point " + std::to_string(point) + point_text(config_, layout_.points[point]) +
                       ", strategy \"" + entry.name + "\": " + e.what());
    }
  }
}

std::unique_ptr<tbb::global_control> thread_limit(int threads) {
  if (threads <= 0) return nullptr;
  return std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                               static_cast<size_t>(threads));
}

ExperimentResult run_experiment(const ExperimentConfig& config, const RunOptions& options) {
  const auto limit = thread_limit(options.threads);
  const auto start = std::chrono::steady_clock::now();
  const ExperimentPlan plan(config);
  ExperimentResult result = plan.layout();
  const size_t jobs = plan.jobs(), strategies = config.strategies.size();
  // Every row keeps its world until the end: refuse up front a run that cannot fit, rather
  // than dying of bad_alloc after an hour (`aspomdp run` streams its rows instead).
  const size_t objects = plan.base_domain().kb.objects.size();
  const double row_bytes = sizeof(ExperimentRow) + objects * (sizeof(int) * 2 + sizeof(std::array<double, 2>)) +
                           sizeof(double) * plan.base_domain().map.rooms() + 64;
  const double need = row_bytes * static_cast<double>(jobs) * static_cast<double>(strategies);
  const double memory = static_cast<double>(::sysconf(_SC_PHYS_PAGES)) * static_cast<double>(::sysconf(_SC_PAGE_SIZE));
  if (memory > 0 && need > memory / 2) {
    char text[512];
    std::snprintf(text, sizeof text, ": %zu jobs x %zu strategies need about %.1f GiB for their rows, more "
                  "than half this machine's memory (%.1f GiB); use fewer trials or points", jobs, strategies,
                  need / 1073741824.0, memory / 1073741824.0);
    throw InputError(config.source + text);
  }
  result.rows.resize(jobs * strategies);
  {
    Progress progress(jobs, options.progress, config.name);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, jobs, 4), [&](const tbb::blocked_range<size_t>& range) {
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
