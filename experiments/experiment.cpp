#include "experiments/experiment.hpp"

#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <thread>
#include <unistd.h>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include "core/json_fields.hpp"
#include "core/statistics.hpp"
#include "core/text.hpp"

#ifndef ASPOMDP_GIT_REVISION
#define ASPOMDP_GIT_REVISION "unknown"
#endif

namespace aspomdp {

using nlohmann::json;

const std::vector<std::string>& parameter_names() {
  static const std::vector<std::string> names = {
      "knowledge", "p_target_absent", "time_limit", "tau_plus", "tau_minus",
      "beta_alpha", "beta_beta", "kb_evidence", "value_ub", "samples", "max_samples",
      "revision_period", "revision_count", "observation_noise_sigma"};
  return names;
}

const std::vector<std::string>& metric_names() {
  static const std::vector<std::string> names = {"accuracy", "time", "error_cells", "found",
                                                 "top1_correct", "top2_correct", "scenes",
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
  if (metric == "found") {
    if (record.room_level_only) return std::nan("");
    return r.terminated_by == Termination::claimed && r.target_present ? 1 : 0;
  }
  if (metric == "top1_correct") return record.true_room < 0 ? std::nan("") : record.top1_correct;
  if (metric == "top2_correct") return record.true_room < 0 ? std::nan("") : record.top2_correct;
  if (metric == "scenes") return record.room_level_only ? std::nan("") : r.scenes;
  if (metric == "existence_error") return record.existence_error;
  throw InputError("unknown metric \"" + metric + "\"" + did_you_mean(metric, metric_names()));
}

namespace {

void check_parameter(const std::string& name, const std::string& where) {
  const auto& names = parameter_names();
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    throw InputError(where + ": unknown parameter \"" + name + "\"" + did_you_mean(name, names));
  }
}

StrategyEntry parse_strategy(const json& value, const std::string& source, size_t index) {
  const std::string where = "strategies[" + std::to_string(index) + "]";
  JsonFields f(value, where, source,
               {"name", "strategy", "defaults", "metareasoning", "observation_reuse", "w", "r", "prior"});
  StrategyEntry e;
  e.kind = f.string("strategy");
  try {
    find_strategy(e.kind);
  } catch (const InputError& error) {
    f.fail(error.what());
  }
  e.name = f.has("name") ? f.string("name") : e.kind;
  if (f.has("defaults")) {
    if (!f.get("defaults").is_boolean()) f.fail("\"defaults\" must be true or false");
    e.options.defaults = f.get("defaults").get<bool>();
  }
  if (f.has("observation_reuse")) {
    if (!f.get("observation_reuse").is_boolean()) f.fail("\"observation_reuse\" must be true or false");
    e.options.observation_reuse = f.get("observation_reuse").get<bool>();
  }
  if (f.has("prior")) {
    const std::string prior = f.string("prior");
    if (e.kind != "heuristic") f.fail("\"prior\" applies to the heuristic strategy only");
    if (prior != "answer_set" && prior != "uniform") {
      f.fail("unknown prior \"" + prior + "\"" + did_you_mean(prior, {"answer_set", "uniform"}) +
             "; known: answer_set, uniform");
    }
    e.options.answer_set_prior = prior == "answer_set";
  }
  if (f.has("metareasoning")) {
    e.options.metareasoning = f.string("metareasoning");
    const std::vector<std::string>& approaches = existence_approaches();
    if (std::find(approaches.begin(), approaches.end(), e.options.metareasoning) == approaches.end()) {
      f.fail("unknown metareasoning \"" + e.options.metareasoning + "\"" +
             did_you_mean(e.options.metareasoning, approaches) +
             "; known: " + join(approaches));
    }
  }
  if (e.kind == "asp_only" && e.options.metareasoning != "baseline") {
    f.fail("\"metareasoning\" applies to the search strategies; asp_only does not search");
  }
  e.options.trust_w = f.probability("w", e.options.trust_w);
  e.options.trust_r = f.number("r", e.options.trust_r, -100, 100);
  return e;
}

}  // namespace

void set_parameter(PointSettings& p, const std::string& name, double v, const std::string& where) {
  auto require = [&](bool ok, const std::string& rule) {
    if (!ok) throw InputError(where + ": " + name + " = " + format_number(v) + ": " + rule);
  };
  TrialSettings& t = p.trial;
  if (name == "knowledge") { require(v >= 0 && v <= 1, "must lie in [0, 1]"); t.knowledge = v; }
  else if (name == "p_target_absent") { require(v >= 0 && v <= 1, "must lie in [0, 1]"); t.p_target_absent = v; }
  else if (name == "time_limit") { require(v > 0, "must be positive"); t.time_limit = v; }
  else if (name == "tau_plus") { require(v > 0 && v < 1, "must lie in (0, 1)"); t.tau_plus = v; }
  else if (name == "tau_minus") { require(v > 0 && v < 1, "must lie in (0, 1)"); t.tau_minus = v; }
  else if (name == "beta_alpha") { require(v > 0, "beta parameters must be > 0"); t.beta_alpha = v; }
  else if (name == "beta_beta") { require(v > 0, "beta parameters must be > 0"); t.beta_beta = v; }
  else if (name == "kb_evidence") { require(v >= 0, "must be >= 0"); t.kb_evidence = v; }
  else if (name == "value_ub") { require(v > 0 && v < 1, "must lie in (0, 1)"); t.value_ub = v; }
  else if (name == "samples") { require(v >= 1 && v == std::floor(v), "must be a positive integer"); t.samples = static_cast<int>(v); }
  else if (name == "max_samples") { require(v >= 1 && v == std::floor(v), "must be a positive integer"); t.max_samples = static_cast<int>(v); }
  else if (name == "revision_period") { require(v > 0, "must be positive"); t.revision_period = v; }
  else if (name == "revision_count") { require(v >= 0 && v == std::floor(v), "must be a non-negative integer"); t.revision_count = static_cast<int>(v); }
  else if (name == "observation_noise_sigma") { require(v >= 0, "must be >= 0"); p.observation_noise_sigma = v; }
  else check_parameter(name, where);
  if (t.max_samples < t.samples) t.max_samples = t.samples;
}

ExperimentConfig load_experiment(const std::filesystem::path& path) {
  ExperimentConfig c;
  c.source = path.string();
  c.document = load_json_file(path);
  JsonFields top(c.document, "top level", c.source,
                 {"experiment", "description", "domain", "trials", "seed", "strategies", "settings", "sweep",
                  "target_classes", "paper"});
  c.name = top.string("experiment");
  if (!is_asp_identifier(c.name)) top.fail("\"experiment\" must be a plain name (lowercase letters, digits, _)");
  c.domain_path = top.string("domain");
  if (c.domain_path.is_relative()) c.domain_path = path.parent_path() / c.domain_path;
  if (!std::filesystem::exists(c.domain_path)) top.fail("\"domain\": " + c.domain_path.string() + ": no such file");
  c.trials = top.integer("trials", c.trials, 1, 100000000);
  c.seed = static_cast<uint64_t>(top.integer("seed", 1, 0, 2147483647));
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
  c.target_classes = top.strings("target_classes", false);
  if (top.has("settings")) {
    const json& settings = top.get("settings");
    if (!settings.is_object()) top.fail("\"settings\" must be an object {parameter: value}");
    for (const auto& [key, value] : settings.items()) {
      check_parameter(key, c.source + ": settings");
      if (!value.is_number()) throw InputError(c.source + ": settings." + key + ": must be a number");
      c.settings[key] = value;
    }
  }
  if (top.has("sweep")) {
    const json& sweep = top.get("sweep");
    if (!sweep.is_object()) top.fail("\"sweep\" must be an object {parameter: [values]}");
    for (const auto& [key, values] : sweep.items()) {
      if (key != "target_classes") check_parameter(key, c.source + ": sweep");
      if (!values.is_array()) throw InputError(c.source + ": sweep." + key + ": must be a list of values, as [" + values.dump() + "]");
      if (values.empty()) throw InputError(c.source + ": sweep." + key + ": an empty sweep (give at least one value)");
      SweepAxis axis{key, {}, {}};
      for (const json& v : values) {
        if (key == "target_classes") {
          // A class name, or a list of them to draw the target among.
          std::vector<std::string> set;
          if (v.is_string()) set.push_back(v.get<std::string>());
          if (v.is_array()) {
            for (const json& name : v) {
              if (name.is_string()) set.push_back(name.get<std::string>());
            }
          }
          if (set.empty() || (v.is_array() && set.size() != v.size())) {
            throw InputError(c.source + ": sweep.target_classes: each value must be a class name or a "
                             "non-empty list of class names");
          }
          axis.values.push_back(static_cast<double>(axis.class_sets.size()));
          axis.class_sets.push_back(std::move(set));
          continue;
        }
        if (!v.is_number()) throw InputError(c.source + ": sweep." + key + ": values must be numbers");
        axis.values.push_back(v.get<double>());
      }
      c.sweep.push_back(std::move(axis));
    }
  }
  expand_sweep(c);  // validates every value now, before anything runs
  return c;
}

std::pair<std::string, double> parse_assignment(const std::string& assignment) {
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos) throw InputError("--set " + assignment + ": expected key=value");
  const std::string key = assignment.substr(0, eq), text = assignment.substr(eq + 1);
  double value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size()) {
    throw InputError("--set " + assignment + ": \"" + text + "\" is not a number");
  }
  return {key, value};
}

void apply_override(ExperimentConfig& config, const std::string& assignment) {
  if (assignment.substr(0, assignment.find('=')) == "target_classes") {
    throw InputError("--set target_classes: a list of class names; set it (or its sweep) in " + config.source);
  }
  const auto [key, value] = parse_assignment(assignment);
  if (key == "trials") {
    if (value < 1) throw InputError("--set trials: must be at least 1");
    config.trials = static_cast<int>(value);
  } else if (key == "seed") {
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
    std::erase_if(config.sweep, [&](const SweepAxis& a) { return a.parameter == key; });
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

namespace {

// Progress on stderr: a bar with rate and ETA on a terminal, a plain line every ~10 %
// otherwise (logs stay readable).
class Progress {
 public:
  Progress(size_t total, bool enabled, std::string label)
      : total_(total), enabled_(enabled), label_(std::move(label)), tty_(::isatty(2) != 0),
        start_(std::chrono::steady_clock::now()) {
    if (enabled_) thread_ = std::thread([this] { loop(); });
  }
  ~Progress() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
    if (enabled_) print(true);
  }
  void add(size_t n) { done_.fetch_add(n, std::memory_order_relaxed); }

 private:
  void loop() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!wake_.wait_for(lock, std::chrono::milliseconds(tty_ ? 200 : 1000), [this] { return stop_; })) {
      print(false);
    }
  }
  void print(bool final) {
    const size_t done = done_.load();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double rate = seconds > 0 ? done / seconds : 0;
    const double eta = rate > 0 ? (total_ - done) / rate : 0;
    const int percent = total_ ? static_cast<int>(100.0 * done / total_) : 100;
    if (tty_) {
      const int width = 30, filled = width * percent / 100;
      std::fprintf(stderr, "\r%s [%.*s%*s] %3d%% %zu/%zu trials %.0f/s ETA %.0fs%s", label_.c_str(), filled,
                   "##############################", width - filled, "", percent, done, total_, rate, eta,
                   final ? "\n" : "");
    } else if (final || percent >= last_percent_ + 10) {
      last_percent_ = percent;
      std::fprintf(stderr, "%s: %d%% (%zu/%zu trials, %.0f/s, ETA %.0fs)\n", label_.c_str(), percent, done,
                   total_, rate, eta);
    }
    std::fflush(stderr);
  }
  size_t total_;
  bool enabled_;
  std::string label_;
  bool tty_;
  std::chrono::steady_clock::time_point start_;
  std::atomic<size_t> done_{0};
  int last_percent_ = -10;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace

ExperimentResult run_experiment(const ExperimentConfig& config, const RunOptions& options) {
  ExperimentResult result;
  result.points = expand_sweep(config);
  const DomainConfig base_domain = load_domain(config.domain_path);
  for (PointSettings& p : result.points) {
    const bool swept = !p.target_classes.empty();
    const std::string where = config.source + (swept ? ": sweep.target_classes" : ": target_classes");
    for (const std::string& name : swept ? p.target_classes : config.target_classes) {
      const int c = base_domain.kb.classes.find(name);
      if (c == ClassTree::kNone) {
        throw InputError(where + ": unknown class \"" + name + "\"" +
                         did_you_mean(name, base_domain.kb.classes.names()) + " (classes of " +
                         base_domain.kb.source + ")");
      }
      p.trial.target_classes.push_back(c);
    }
    if (p.trial.target_classes.empty()) continue;
    bool any = false;
    for (const KbObject& object : base_domain.kb.objects) {
      for (int c : p.trial.target_classes) any |= base_domain.kb.classes.is_ancestor_or_self(c, object.cls);
    }
    if (!any) {
      const std::vector<std::string>& names = swept ? p.target_classes : config.target_classes;
      throw InputError(where + ": no object of " + join(names) + " (or a subclass) in " + base_domain.kb.source);
    }
  }
  result.class_names = base_domain.kb.classes.names();
  result.room_names = base_domain.kb.rooms;
  std::vector<DomainConfig> domains;  // one per point when the sweep changes the domain
  for (const PointSettings& p : result.points) {
    domains.push_back(base_domain);
    if (p.observation_noise_sigma >= 0) domains.back().observation_noise_sigma = p.observation_noise_sigma;
  }

  const size_t points = result.points.size(), trials = static_cast<size_t>(config.trials);
  const size_t strategies = config.strategies.size();
  result.rows.resize(points * trials * strategies);

  std::unique_ptr<tbb::global_control> limit;
  if (options.threads > 0) {
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                  static_cast<size_t>(options.threads));
  }
  const auto start = std::chrono::steady_clock::now();
  // Scene models per point (they depend on the domain's noise), shared by every thread.
  std::vector<std::unique_ptr<DomainModels>> models(points);
  for (size_t p = 0; p < points; ++p) {
    const bool same_as_first = p > 0 && domains[p].observation_noise_sigma == domains[0].observation_noise_sigma;
    if (!same_as_first) models[p] = std::make_unique<DomainModels>(domains[p], config.seed);
  }
  auto models_for = [&](size_t p) -> const DomainModels* { return models[p] ? models[p].get() : models[0].get(); };
  // One context per thread and point: clingo controls are not shared between threads.
  tbb::enumerable_thread_specific<std::vector<std::unique_ptr<TrialContext>>> contexts;
  {
    Progress progress(points * trials, options.progress, config.name);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, points * trials, 4), [&](const tbb::blocked_range<size_t>& range) {
      auto& mine = contexts.local();
      if (mine.empty()) mine.resize(points);
      for (size_t job = range.begin(); job != range.end(); ++job) {
        const size_t point = job / trials;
        const uint64_t trial = job % trials;
        if (!mine[point]) mine[point] = std::make_unique<TrialContext>(domains[point], config.seed, models_for(point));
        for (size_t s = 0; s < strategies; ++s) {
          ExperimentRow& row = result.rows[job * strategies + s];
          row.point = static_cast<int>(point);
          row.trial = trial;
          row.strategy = static_cast<int>(s);
          row.record = mine[point]->run(config.strategies[s].kind, config.strategies[s].options, trial,
                                        result.points[point].trial);
        }
        progress.add(1);
      }
    });
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

namespace {

void write_atomically(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path temporary = path.string() + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(temporary.string() + ": cannot write");
    out << text;
    if (!out) throw InputError(temporary.string() + ": write failed");
  }
  std::filesystem::rename(temporary, path);
}

json summary_json(const Summary& s) {
  return {{"n", s.n}, {"mean", s.mean}, {"std", s.std}, {"ci95", {s.ci_low, s.ci_high}}};
}

}  // namespace

json paired_test_json(const json& point, const std::string& a, const std::string& b,
                      const std::string& metric, const PairedTest& test) {
  return {{"point", point}, {"a", a}, {"b", b}, {"metric", metric}, {"n", test.n},
          {"mean_diff", test.mean_diff}, {"ci95", {test.ci_low, test.ci_high}}, {"t", test.t},
          {"p_t", test.p_t}, {"wilcoxon_w", test.wilcoxon_w}, {"p_wilcoxon", test.p_wilcoxon}};
}

void check_output_directory(const ExperimentConfig& config, const std::filesystem::path& directory) {
  const std::filesystem::path dir = directory / config.name;
  // The folders this check creates, deepest last: it removes them again, so that a run refused
  // later (a missing domain file, say) leaves no empty output folder behind.
  std::vector<std::filesystem::path> created;
  for (std::filesystem::path p = dir; !p.empty() && !std::filesystem::exists(p); p = p.parent_path()) {
    created.insert(created.begin(), p);
    if (p == p.parent_path()) break;
  }
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) throw InputError(dir.string() + ": cannot create the output directory: " + error.message());
  const std::filesystem::path probe = dir / ".write_test";
  const bool writable = static_cast<bool>(std::ofstream(probe));
  std::filesystem::remove(probe, error);
  for (auto p = created.rbegin(); p != created.rend(); ++p) std::filesystem::remove(*p, error);
  if (!writable) throw InputError(dir.string() + ": the output directory is not writable");
}

void write_outputs(const ExperimentConfig& config, const ExperimentResult& result,
                   const std::filesystem::path& directory) {
  check_output_directory(config, directory);
  const std::filesystem::path dir = directory / config.name;
  std::filesystem::create_directories(dir);

  // trials.csv, in index order.
  std::string csv = "experiment,point,trial,strategy,seed";
  for (const SweepAxis& axis : config.sweep) csv += "," + axis.parameter;
  csv += ",target_class,target_present,true_room,true_cell,reported_cell,error_cells,accuracy,time,"
         "terminated_by,scenes,events,revisions,found,top1_correct,top2_correct,existence_error\n";
  for (const ExperimentRow& row : result.rows) {
    const TrialRecord& r = row.record;
    csv += config.name + "," + std::to_string(row.point) + "," + std::to_string(row.trial) + "," +
           config.strategies[static_cast<size_t>(row.strategy)].name + "," + std::to_string(config.seed);
    const std::vector<double>& values = result.points[static_cast<size_t>(row.point)].values;
    for (size_t a = 0; a < values.size(); ++a) csv += "," + axis_value_text(config.sweep[a], values[a]);
    csv += "," + result.class_names[static_cast<size_t>(r.world.target_class)];
    csv += std::string(",") + (r.result.target_present ? "1" : "0");
    csv += "," + (r.true_room >= 0 ? result.room_names[static_cast<size_t>(r.true_room)] : std::string());
    csv += "," + std::to_string(r.result.true_cell) + "," + std::to_string(r.result.reported_cell);
    // Through metric_value, so that what a strategy does not define (asp_only's time and
    // scenes) is empty here as it is absent from summary.json.
    csv += "," + format_number(r.result.error_cells) + "," + format_number(r.result.accuracy) + "," +
           format_number(metric_value(r, "time")) + "," + to_string(r.result.terminated_by);
    csv += "," + format_number(metric_value(r, "scenes")) + "," + std::to_string(r.result.events) + "," +
           std::to_string(r.result.revisions);
    csv += "," + format_number(metric_value(r, "found")) + "," + format_number(metric_value(r, "top1_correct")) +
           "," + format_number(metric_value(r, "top2_correct")) + "," + format_number(r.existence_error) + "\n";
  }

  // summary.json: per point and strategy, every metric; paired tests for every two strategies.
  const size_t strategies = config.strategies.size(), trials = static_cast<size_t>(config.trials);
  json points = json::array(), pairs = json::array();
  for (size_t p = 0; p < result.points.size(); ++p) {
    json point_values = json::object();
    for (size_t a = 0; a < config.sweep.size(); ++a) {
      const SweepAxis& axis = config.sweep[a];
      if (axis.class_sets.empty()) {
        point_values[axis.parameter] = result.points[p].values[a];
      } else {
        point_values[axis.parameter] = axis_value_text(axis, result.points[p].values[a]);
      }
    }
    auto values = [&](size_t s, const std::string& metric) {
      std::vector<double> out;
      for (size_t t = 0; t < trials; ++t) {
        out.push_back(metric_value(result.rows[(p * trials + t) * strategies + s].record, metric));
      }
      return out;
    };
    json by_strategy = json::object();
    for (size_t s = 0; s < strategies; ++s) {
      json metrics = json::object();
      for (const std::string& metric : metric_names()) {
        std::vector<double> v = values(s, metric);
        std::erase_if(v, [](double x) { return std::isnan(x); });
        metrics[metric] = summary_json(summarize(v));
      }
      by_strategy[config.strategies[s].name] = metrics;
    }
    points.push_back({{"point", point_values}, {"strategies", by_strategy}});
    for (size_t a = 0; a < strategies; ++a) {
      for (size_t b = a + 1; b < strategies; ++b) {
        for (const std::string metric : {"time", "accuracy", "error_cells"}) {
          std::vector<double> va = values(a, metric), vb = values(b, metric), x, y;
          for (size_t t = 0; t < trials; ++t) {
            if (!std::isnan(va[t]) && !std::isnan(vb[t])) {
              x.push_back(va[t]);
              y.push_back(vb[t]);
            }
          }
          if (x.empty()) continue;
          pairs.push_back(paired_test_json(point_values, config.strategies[a].name,
                                           config.strategies[b].name, metric, paired_test(x, y)));
        }
      }
    }
  }
  json summary = {{"experiment", config.name},
                  {"config", config.document},
                  {"settings", config.settings},
                  {"trials", config.trials},
                  {"seed", config.seed},
                  {"git_revision", ASPOMDP_GIT_REVISION},
                  {"points", points},
                  {"pairs", pairs}};
  write_atomically(dir / "trials.csv", csv);
  write_atomically(dir / "summary.json", summary.dump(1) + "\n");
}

}  // namespace aspomdp
