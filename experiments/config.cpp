#include "experiments/config.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <optional>

#include "core/base/json_fields.hpp"
#include "core/base/text.hpp"

namespace aspomdp {

using nlohmann::json;

namespace {

// The strategy's path options given relative, made relative to the experiment file's folder.
void resolve_paths(const Strategy& strategy, const std::filesystem::path& base_dir, json& given) {
  for (const OptionSpec& o : strategy.options) {
    if (!o.path || !given.contains(o.name) || !given[o.name].is_string()) continue;
    const std::filesystem::path p = given[o.name].get<std::string>();
    if (!p.empty() && p.is_relative()) given[o.name] = (base_dir / p).string();
  }
}

StrategyEntry parse_strategy(const json& value, const std::string& source, size_t index,
                             const std::filesystem::path& base_dir) {
  std::vector<std::string> keys = {"name", "strategy"};
  for (const std::string& o : option_names()) keys.push_back(o);
  JsonFields f(value, "strategies[" + std::to_string(index) + "]", source, keys);
  StrategyEntry e;
  const std::string strategy_name = f.string("strategy");  // these two throw with their own place
  const std::optional<std::string> name =
      f.has("name") ? std::optional(f.string("name")) : std::nullopt;
  try {
    e.strategy = &find_strategy(strategy_name);
    e.name = name.value_or(e.strategy->name);
    // Names become CSV cells and file-safe labels: plain characters only.
    const bool plain = !e.name.empty() && e.name.size() <= 64 &&
                       std::all_of(e.name.begin(), e.name.end(), [](char c) {
                         return std::isalnum(static_cast<unsigned char>(c)) || c == '_' ||
                                c == '-' || c == '.' || c == '+';
                       });
    if (!plain) {
      throw InputError("\"name\": " + json(e.name.substr(0, 64)).dump() +
                       " must be 1-64 letters, digits or _ - . + (it labels CSV rows)");
    }
    json given = value;
    given.erase("name");
    given.erase("strategy");
    resolve_paths(*e.strategy, base_dir, given);
    e.options = strategy_options(
        *e.strategy, given, [](const std::string& o) { return "\"" + o + "\""; }, false);
  } catch (const InputError& error) {
    f.fail(error.what());
  }
  return e;
}

void parse_strategies(const JsonFields& top, ExperimentConfig& c,
                      const std::filesystem::path& base_dir) {
  const json& strategies = top.get("strategies");
  if (!strategies.is_array() || strategies.empty())
    top.fail("\"strategies\" must be a non-empty list");
  for (size_t i = 0; i < strategies.size(); ++i)
    c.strategies.push_back(parse_strategy(strategies[i], c.source, i, base_dir));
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
    throw InputError(source +
                     ": sweep.target_classes: each value must be a class name or a "
                     "non-empty list of class names");
  }
  return set;
}

SweepAxis parse_axis(const std::string& key, const json& values, const std::string& source) {
  if (key != "target_classes") find_parameter(key, source + ": sweep");
  if (!values.is_array())
    throw InputError(source + ": sweep." + key + ": must be a list of values, as [" +
                     values.dump() + "]");
  if (values.empty())
    throw InputError(source + ": sweep." + key + ": an empty sweep (give at least one value)");
  SweepAxis axis{.parameter = key, .values = {}, .class_sets = {}};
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
  for (const auto& [key, values] : sweep.items())
    c.sweep.push_back(parse_axis(key, values, c.source));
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
                 {"experiment", "description", "domain", "trials", "seed", "strategies", "settings",
                  "sweep", "target_classes", "paper"});
  c.name = top.string("experiment");
  if (!is_asp_identifier(c.name) || c.name.size() > 64) {
    top.fail(
        "\"experiment\" must be a plain name of at most 64 characters (lowercase letters, digits, "
        "_)");
  }
  c.domain_path = top.string("domain");
  if (c.domain_path.is_relative()) c.domain_path = base_dir / c.domain_path;
  if (!std::filesystem::exists(c.domain_path))
    top.fail("\"domain\": " + c.domain_path.string() + ": no such file");
  if (!std::filesystem::is_regular_file(c.domain_path))
    top.fail("\"domain\": " + c.domain_path.string() + ": not a regular file");
  c.trials = top.integer("trials", c.trials, 1, max_trials);
  c.seed = static_cast<uint64_t>(top.integer("seed", 1, 0, 2147483647));
  parse_strategies(top, c, base_dir);
  c.target_classes = top.strings("target_classes", false);
  parse_settings(top, c);
  parse_sweep(top, c);
  validate_sweep(c);  // every value now, before anything runs
  return c;
}

void apply_override(ExperimentConfig& config, const std::string& assignment) {
  if (assignment.substr(0, assignment.find('=')) == "target_classes") {
    throw InputError("--set target_classes: a list of class names; set it (or its sweep) in " +
                     config.source);
  }
  {
    // The name first: "--set observation_reuse=false" is an unknown parameter, not a bad number.
    const std::string name = assignment.substr(0, assignment.find('='));
    std::vector<std::string> keys = parameter_names();
    keys.push_back("trials");
    keys.push_back("seed");
    if (assignment.find('=') != std::string::npos &&
        std::find(keys.begin(), keys.end(), name) == keys.end()) {
      throw InputError("--set: unknown parameter \"" + name + "\"" + did_you_mean(name, keys) +
                       " (strategy options are set per strategy in " + config.source + ")");
    }
  }
  const auto [key, value] = parse_assignment(assignment);
  // Checked before any conversion: a double outside an integer's range is undefined to cast.
  if (key == "trials") {
    if (!(value >= 1 && value <= max_trials && value == std::floor(value))) {
      throw InputError("--set trials=" + number_in_message(value) + ": must be an integer in [1, " +
                       std::to_string(max_trials) + "]");
    }
    config.trials = static_cast<int>(value);
  } else if (key == "seed") {
    if (!(value >= 0 && value <= 9007199254740992.0 && value == std::floor(value))) {
      throw InputError("--set seed=" + number_in_message(value) +
                       ": must be an integer in [0, 2^53] (use --seed for larger)");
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
  validate_sweep(config);
}

std::string axis_value_text(const SweepAxis& axis, double value) {
  if (axis.class_sets.empty()) return format_number(value);
  return join(axis.class_sets.at(static_cast<size_t>(value)), "|");
}

namespace {

// The rules between parameters (settings_conflict) at every point, on the product of only the
// axes they read: the other axes cannot change their verdict.
void validate_conflicts(const ExperimentConfig& config, const PointSettings& base) {
  std::vector<PointSettings> points = {base};
  bool swept = false;
  for (const SweepAxis& axis : config.sweep) {
    if (!axis.class_sets.empty() || !read_by_settings_conflict(axis.parameter)) continue;
    swept = true;
    std::vector<PointSettings> next;
    for (const PointSettings& p : points) {
      for (double v : axis.values) {
        PointSettings q = p;
        set_parameter(q, axis.parameter, v, config.source + ": sweep");
        next.push_back(std::move(q));
      }
    }
    points = std::move(next);
  }
  for (const PointSettings& p : points) {
    const std::string problem = settings_conflict(p.trial);
    if (!problem.empty())
      throw InputError(config.source + (swept ? ": sweep: " : ": settings: ") + problem);
  }
}

}  // namespace

// Each axis's values on the settings alone: a parameter's check reads no other parameter, so
// this finds what expanding the sweep would, without allocating its points (a sweep of 10^6
// points would take 350 MB and seconds before the run's memory estimate could refuse it). The
// few rules between parameters are checked on the axes they read.
void validate_sweep(const ExperimentConfig& config) {
  PointSettings base;
  for (const auto& [key, value] : config.settings.items()) {
    set_parameter(base, key, value.get<double>(), config.source + ": settings");
  }
  for (const SweepAxis& axis : config.sweep) {
    if (!axis.class_sets.empty()) continue;
    for (double v : axis.values) {
      PointSettings q = base;
      set_parameter(q, axis.parameter, v, config.source + ": sweep");
    }
  }
  validate_conflicts(config, base);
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

}  // namespace aspomdp
