#include "experiments/parameters.hpp"

#include <charconv>
#include <cmath>

#include "core/base/text.hpp"
#include "experiments/experiment.hpp"

namespace aspomdp {

const char* to_string(ParameterScope scope) {
  switch (scope) {
    case ParameterScope::trial:
      return "trial";
    case ParameterScope::domain:
      return "domain";
    case ParameterScope::strategy:
      return "strategy";
  }
  return "?";
}

namespace {

using Check = std::function<std::string(double)>;

Check unit_closed() {
  return [](double v) { return v >= 0 && v <= 1 ? "" : "must lie in [0, 1]"; };
}
Check unit_open() {
  return [](double v) { return v > 0 && v < 1 ? "" : "must lie in (0, 1)"; };
}
Check positive(const char* rule = "must be positive") {
  return [rule](double v) { return v > 0 && std::isfinite(v) ? "" : rule; };
}
Check non_negative() {
  return [](double v) { return v >= 0 && std::isfinite(v) ? "" : "must be >= 0"; };
}
// Beta counts: positive, and at most a million (Eq. 10's quadrature is checked up to there;
// a million comparable domains is more history than any robot has).
Check beta_count(bool zero_allowed) {
  return [zero_allowed](double v) {
    const bool low_ok = zero_allowed ? v >= 0 : v > 0;
    return low_ok && v <= 1e6 ? ""
           : zero_allowed     ? "must lie in [0, 1e6]"
                              : "beta parameters must lie in (0, 1e6]";
  };
}
Check integer_at_least(int low, const char* rule) {
  return [low, rule](double v) { return v >= low && v == std::floor(v) && v < 2e9 ? "" : rule; };
}

// A trial or strategy parameter stored in one field of TrialSettings.
template <typename Field>
std::function<void(PointSettings&, double)> field(Field TrialSettings::*member) {
  return [member](PointSettings& p, double v) { p.trial.*member = static_cast<Field>(v); };
}

// A domain parameter: recorded by name at the point, applied to the domain copy it runs on.
std::function<void(PointSettings&, double)> domain_value(const std::string& name) {
  return [name](PointSettings& p, double v) { p.domain[name] = v; };
}

}  // namespace

namespace {

// What a trial is: the robot's knowledge, the target's presence, the limits.
std::vector<Parameter> trial_parameters() {
  using S = ParameterScope;
  return {
      {"knowledge", S::trial, "0",
       "fraction of the other objects whose room the robot is told (besides the rooms the KB "
       "gives)",
       unit_closed(), field(&TrialSettings::knowledge), nullptr},
      {"p_target_absent", S::trial, "0",
       "probability that the target's class is left out of the world", unit_closed(),
       field(&TrialSettings::p_target_absent), nullptr},
      {"history_domains", S::trial, "−1 (off)",
       "≥ 0: the history model — comparable domains the robot has searched; the class's presence "
       "and α′, β′ follow from the domain's `existence.hyper_prior` (replaces `p_target_absent`, "
       "`beta_alpha`, `beta_beta`)",
       integer_at_least(-1, "must be -1 (off) or a non-negative integer"),
       field(&TrialSettings::history_domains), nullptr},
      {"presence_rate", S::trial, "−1 (off)",
       "history model only: the class is present in the searched world at this fixed rate, "
       "whatever the rate its comparable domains were drawn from (a history that misleads); the "
       "robot is not told it, its α′, β′ stay those of its history; −1: at that rate",
       [](double v) {
         return v == -1 || (v >= 0 && v <= 1) ? "" : "must be -1 (off) or lie in [0, 1]";
       },
       field(&TrialSettings::presence_rate), nullptr},
      {"time_limit", S::trial, "the domain's (1000)", "the search's time limit", positive(),
       field(&TrialSettings::time_limit), nullptr},
      {"tau_plus", S::trial, "the domain's (0.8)", "the posterior a cell needs to be claimed",
       unit_open(), field(&TrialSettings::tau_plus), nullptr},
  };
}

// How the robot reasons: metareasoning about existence (Eq. 8-14) and the dynamic KB.
std::vector<Parameter> strategy_parameters() {
  using S = ParameterScope;
  return {
      {"tau_minus", S::strategy, "0.7", "metareasoning gives up when p(¬E \\| o) exceeds it",
       unit_open(), field(&TrialSettings::tau_minus), nullptr},
      {"beta_alpha", S::strategy, "6", "the historical beta count α′ (before the KB)",
       beta_count(false), field(&TrialSettings::beta_alpha), nullptr},
      {"beta_beta", S::strategy, "2", "the historical beta count β′", beta_count(false),
       field(&TrialSettings::beta_beta), nullptr},
      {"kb_evidence", S::strategy, "1",
       "added to α′ when the answer set places an instance of the target's class from what the "
       "robot was told",
       beta_count(true), field(&TrialSettings::kb_evidence), nullptr},
      {"value_ub", S::strategy, "0.9", "upper bound: the beta quantile taken as θ", unit_open(),
       field(&TrialSettings::value_ub), nullptr},
      {"samples", S::strategy, "100", "sampling: N₀",
       integer_at_least(1, "must be a positive integer"), field(&TrialSettings::samples), nullptr},
      {"max_samples", S::strategy, "10000",
       "sampling: the cap of Eq. 14 (raised to `samples` if below)",
       integer_at_least(1, "must be a positive integer"), field(&TrialSettings::max_samples),
       nullptr},
      {"revision_period", S::strategy, "20", "dynamic KB: time between revisions (at least 0.01)",
       [](double v) {
         return v >= 0.01 && std::isfinite(v)
                    ? ""
                    : "must be at least 0.01 (a revision has to let time pass)";
       },
       field(&TrialSettings::revision_period), nullptr},
      {"revision_count", S::strategy, "2",
       "dynamic KB: objects whose rooms the robot is told at each revision",
       integer_at_least(0, "must be a non-negative integer"), field(&TrialSettings::revision_count),
       nullptr},
  };
}

// What the world is: its noise, clustering, camera and times (each point may change them).
std::vector<Parameter> domain_parameters() {
  using S = ParameterScope;
  return {
      {"observation_noise_sigma", S::domain, "the domain's (0)",
       "extra sensor noise on detector scores (Fig. 6)", non_negative(),
       domain_value("observation_noise_sigma"),
       [](DomainConfig& d, double v) { d.world.observation_noise_sigma = v; }},
      {"p_cluster", S::domain, "the domain's (0.95)",
       "clustered world: an instance stands in its class's room", unit_closed(),
       domain_value("p_cluster"), [](DomainConfig& d, double v) { d.world.p_cluster = v; }},
      {"camera_radius", S::domain, "the domain's (1)",
       "how far (cells) from the viewpoint's centre the camera sees (the camera world's geometry, "
       "the learned world's visibilities); the robot learns its field of view again",
       [](double v) { return v >= 0.5 && v <= 1.5 ? "" : "must lie in [0.5, 1.5]"; },
       domain_value("camera_radius"), [](DomainConfig& d, double v) { set_camera_radius(d, v); }},
      {"move_time", S::domain, "the domain's (1)", "time per cell walked", non_negative(),
       domain_value("move_time"), [](DomainConfig& d, double v) { d.world.move_time = v; }},
      {"scene_time", S::domain, "the domain's (0.2)",
       "time to capture a scene and extract its regions of interest, before any operator "
       "(at least 0.001)",
       [](double v) { return v >= 1e-3 && v <= 1e9 ? "" : "must lie in [0.001, 1e9]"; },
       domain_value("scene_time"), [](DomainConfig& d, double v) { d.world.scene_time = v; }},
      {"operator_time_scale", S::domain, "1",
       "multiplies every visual operator's time (the robot plans with the scaled times)",
       positive(), domain_value("operator_time_scale"),
       [](DomainConfig& d, double v) {
         for (OperatorSpec& op : d.world.operators) op.time *= v;
       }},
      {"p_default", S::domain, "the domain's (0.8)",
       "a class (independent world: an object) is in its default room", unit_closed(),
       domain_value("p_default"), [](DomainConfig& d, double v) { d.world.p_default = v; }},
  };
}

}  // namespace

// The table in docs/experiments.md's order: trial, then strategy, then domain parameters.
const std::vector<Parameter>& parameters() {
  static const std::vector<Parameter> table = [] {
    std::vector<Parameter> all = trial_parameters();
    for (auto more : {strategy_parameters(), domain_parameters()})
      all.insert(all.end(), more.begin(), more.end());
    return all;
  }();
  return table;
}

std::vector<std::string> parameter_names() { return names_of(parameters()); }

double parameter_default(const std::string& name) {
  return std::stod(find_parameter(name, "parameter_default").default_text);
}

const Parameter& find_parameter(const std::string& name, const std::string& where) {
  try {
    return find_named(parameters(), name, "parameter");
  } catch (const InputError& e) {
    throw InputError(where + ": " + e.what());
  }
}

namespace {

void assign(PointSettings& point, const Parameter& p, double value) {
  p.set(point, value);
  TrialSettings& t = point.trial;
  if (t.max_samples < t.samples) t.max_samples = t.samples;
}

}  // namespace

void set_parameter(PointSettings& point, const std::string& name, double value,
                   const std::string& where) {
  const Parameter& p = find_parameter(name, where);
  const std::string problem = p.check(value);
  if (!problem.empty())
    throw InputError(where + ": " + name + " = " + number_in_message(value) + ": " + problem);
  assign(point, p, value);
}

void set_parameter_flag(PointSettings& point, const std::string& name, double value,
                        const std::string& flag) {
  const Parameter& p = find_parameter(name, flag);
  const std::string problem = p.check(value);
  if (!problem.empty()) throw InputError(flag + " " + number_in_message(value) + ": " + problem);
  assign(point, p, value);
}

std::string settings_conflict(const TrialSettings& settings) {
  if (settings.presence_rate >= 0 && settings.history_domains < 0) {
    return "presence_rate = " + number_in_message(settings.presence_rate) +
           " applies under the history model only (history_domains >= 0, here " +
           std::to_string(settings.history_domains) +
           "); without it, p_target_absent sets how often the target's class is absent";
  }
  return "";
}

bool read_by_settings_conflict(const std::string& name) {
  return name == "presence_rate" || name == "history_domains";
}

void apply_domain_parameters(const PointSettings& point, DomainConfig& domain) {
  for (const auto& [name, value] : point.domain)
    find_parameter(name, "domain").apply_to_domain(domain, value);
}

std::string parameter_table_markdown() {
  std::string out = "| parameter | applies to | default | meaning |\n|---|---|---|---|\n";
  for (const Parameter& p : parameters()) {
    out += "| `" + p.name + "` | " + to_string(p.scope) + " | " + p.default_text + " | " + p.doc +
           " |\n";
  }
  return out;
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

}  // namespace aspomdp
