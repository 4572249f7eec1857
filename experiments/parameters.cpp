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
      {.name = "knowledge",
       .scope = S::trial,
       .default_text = "0",
       .doc =
           "fraction of the other objects whose room the robot is told (besides the rooms the KB "
           "gives)",
       .check = unit_closed(),
       .set = field(&TrialSettings::knowledge)},
      {.name = "p_target_absent",
       .scope = S::trial,
       .default_text = "0",
       .doc = "probability that the target's class is left out of the world",
       .check = unit_closed(),
       .set = field(&TrialSettings::p_target_absent)},
      {.name = "history_domains",
       .scope = S::trial,
       .default_text = "−1 (off)",
       .doc = "≥ 0: the history model — comparable domains the robot has searched; the class's "
              "presence and α′, β′ follow from the domain's `existence.hyper_prior` (replaces "
              "`p_target_absent`, `beta_alpha`, `beta_beta`)",
       .check = integer_at_least(-1, "must be -1 (off) or a non-negative integer"),
       .set = field(&TrialSettings::history_domains)},
      {.name = "presence_rate",
       .scope = S::trial,
       .default_text = "−1 (off)",
       .doc = "history model only: the class is present in the searched world at this fixed rate, "
              "whatever the rate its comparable domains were drawn from (a history that misleads); "
              "the robot is not told it, its α′, β′ stay those of its history; −1: at that rate",
       .check =
           [](double v) {
             return v == -1 || (v >= 0 && v <= 1) ? "" : "must be -1 (off) or lie in [0, 1]";
           },
       .set = field(&TrialSettings::presence_rate)},
      {.name = "time_limit",
       .scope = S::trial,
       .default_text = "the domain's (1000)",
       .doc = "the search's time limit",
       .check = positive(),
       .set = field(&TrialSettings::time_limit)},
      {.name = "tau_plus",
       .scope = S::trial,
       .default_text = "the domain's (0.8)",
       .doc = "the posterior a cell needs to be claimed",
       .check = unit_open(),
       .set = field(&TrialSettings::tau_plus)},
  };
}

// How the robot reasons about existence: metareasoning (Eq. 8-14).
std::vector<Parameter> metareasoning_parameters() {
  using S = ParameterScope;
  return {
      {.name = "tau_minus",
       .scope = S::strategy,
       .default_text = "0.7",
       .doc = "metareasoning gives up when p(¬E \\| o) exceeds it",
       .check = unit_open(),
       .set = field(&TrialSettings::tau_minus)},
      {.name = "beta_alpha",
       .scope = S::strategy,
       .default_text = "6",
       .doc = "the historical beta count α′ (before the KB)",
       .check = beta_count(false),
       .set = field(&TrialSettings::beta_alpha)},
      {.name = "beta_beta",
       .scope = S::strategy,
       .default_text = "2",
       .doc = "the historical beta count β′",
       .check = beta_count(false),
       .set = field(&TrialSettings::beta_beta)},
      {.name = "kb_evidence",
       .scope = S::strategy,
       .default_text = "1",
       .doc =
           "added to α′ when the answer set places an instance of the target's class from what the "
           "robot was told",
       .check = beta_count(true),
       .set = field(&TrialSettings::kb_evidence)},
      {.name = "value_ub",
       .scope = S::strategy,
       .default_text = "0.9",
       .doc = "upper bound: the beta quantile taken as θ",
       .check = unit_open(),
       .set = field(&TrialSettings::value_ub)},
      {.name = "samples",
       .scope = S::strategy,
       .default_text = "100",
       .doc = "sampling: N₀",
       .check = integer_at_least(1, "must be a positive integer"),
       .set = field(&TrialSettings::samples)},
      {.name = "max_samples",
       .scope = S::strategy,
       .default_text = "10000",
       .doc = "sampling: the cap of Eq. 14 (raised to `samples` if below)",
       .check = integer_at_least(1, "must be a positive integer"),
       .set = field(&TrialSettings::max_samples)},
  };
}

// How the dynamic KB revises the robot's knowledge.
std::vector<Parameter> dynamic_kb_parameters() {
  using S = ParameterScope;
  return {
      {.name = "revision_period",
       .scope = S::strategy,
       .default_text = "20",
       .doc = "dynamic KB: time between revisions (at least 0.01)",
       .check =
           [](double v) {
             return v >= 0.01 && std::isfinite(v)
                        ? ""
                        : "must be at least 0.01 (a revision has to let time pass)";
           },
       .set = field(&TrialSettings::revision_period)},
      {.name = "revision_count",
       .scope = S::strategy,
       .default_text = "2",
       .doc = "dynamic KB: objects whose rooms the robot is told at each revision",
       .check = integer_at_least(0, "must be a non-negative integer"),
       .set = field(&TrialSettings::revision_count)},
  };
}

void scale_operator_times(DomainConfig& d, double scale) {
  for (OperatorSpec& op : d.world.operators) op.time *= scale;
}

// What the world is: its noise, clustering, camera and times (each point may change them).
std::vector<Parameter> domain_parameters() {
  using S = ParameterScope;
  return {
      {.name = "observation_noise_sigma",
       .scope = S::domain,
       .default_text = "the domain's (0)",
       .doc = "extra sensor noise on detector scores (Fig. 6)",
       .check = non_negative(),
       .set = domain_value("observation_noise_sigma"),
       .apply_to_domain = [](DomainConfig& d, double v) { d.world.observation_noise_sigma = v; }},
      {.name = "p_cluster",
       .scope = S::domain,
       .default_text = "the domain's (0.95)",
       .doc = "clustered world: an instance stands in its class's room",
       .check = unit_closed(),
       .set = domain_value("p_cluster"),
       .apply_to_domain = [](DomainConfig& d, double v) { d.world.p_cluster = v; }},
      {.name = "camera_radius",
       .scope = S::domain,
       .default_text = "the domain's (1)",
       .doc =
           "how far (cells) from the viewpoint's centre the camera sees (the camera world's "
           "geometry, the learned world's visibilities); the robot learns its field of view again",
       .check = [](double v) { return v >= 0.5 && v <= 1.5 ? "" : "must lie in [0.5, 1.5]"; },
       .set = domain_value("camera_radius"),
       .apply_to_domain = [](DomainConfig& d, double v) { set_camera_radius(d, v); }},
      {.name = "move_time",
       .scope = S::domain,
       .default_text = "the domain's (1)",
       .doc = "time per cell walked",
       .check = non_negative(),
       .set = domain_value("move_time"),
       .apply_to_domain = [](DomainConfig& d, double v) { d.world.move_time = v; }},
      {.name = "scene_time",
       .scope = S::domain,
       .default_text = "the domain's (0.2)",
       .doc =
           "time to capture a scene and extract its regions of interest, before any operator (at "
           "least 0.001)",
       .check = [](double v) { return v >= 1e-3 && v <= 1e9 ? "" : "must lie in [0.001, 1e9]"; },
       .set = domain_value("scene_time"),
       .apply_to_domain = [](DomainConfig& d, double v) { d.world.scene_time = v; }},
      {.name = "operator_time_scale",
       .scope = S::domain,
       .default_text = "1",
       .doc = "multiplies every visual operator's time (the robot plans with the scaled times)",
       .check = positive(),
       .set = domain_value("operator_time_scale"),
       .apply_to_domain = scale_operator_times},
      {.name = "p_default",
       .scope = S::domain,
       .default_text = "the domain's (0.8)",
       .doc = "a class (independent world: an object) is in its default room",
       .check = unit_closed(),
       .set = domain_value("p_default"),
       .apply_to_domain = [](DomainConfig& d, double v) { d.world.p_default = v; }},
  };
}

}  // namespace

// The table in docs/experiments.md's order: trial, then strategy, then domain parameters.
const std::vector<Parameter>& parameters() {
  static const std::vector<Parameter> table = [] {
    std::vector<Parameter> all = trial_parameters();
    for (auto more : {metareasoning_parameters(), dynamic_kb_parameters(), domain_parameters()})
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
