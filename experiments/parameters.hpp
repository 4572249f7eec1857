// The experiment parameters, in one table: each one's name, where it applies, its default, its
// range check and its setter. The config loader, --set, trial --set, the sweep, the scene-model
// sharing key and docs/experiments.md's table all read this table, so a parameter cannot be
// accepted and then ignored.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "sim/domain.hpp"

namespace aspomdp {

// The settings of one trial that a sweep may vary.
struct TrialSettings {
  double knowledge = 0.0;
  double p_target_absent = 0.0;
  int start_cell = -1;
  std::vector<int> target_classes;  // empty: any object may be the target
  double time_limit = -1;           // < 0: the domain's
  double tau_plus = -1;             // < 0: the domain's (resolved where the robot is composed)
  double tau_minus = 0.7;
  double beta_alpha = 6, beta_beta = 2;  // historical counts (alpha', beta' before the KB)
  double kb_evidence = 1;     // added to alpha' when the answer set places an instance of the class
  int history_domains = -1;   // >= 0: the history model of existence (sim/world.hpp)
  double presence_rate = -1;  // >= 0, history model: the world's presence rate (not the robot's)
  double value_ub = 0.9;
  int samples = 100;  // sampling: N_0
  int max_samples = 10000;
  double revision_period = 20;  // dynamic_kb
  int revision_count = 2;
  friend bool operator==(const TrialSettings&, const TrialSettings&) = default;
};

// One point of a sweep.
struct PointSettings {
  std::vector<double> values;  // one per sweep axis
  TrialSettings trial;
  std::vector<std::string> target_classes;  // from a "target_classes" sweep; empty: the config's
  // The domain-level parameters set at this point, by name: they change the world, so points
  // share scene models (SP-POMDP policies, calibrations) only when these are equal.
  std::map<std::string, double> domain;
  friend bool operator==(const PointSettings&, const PointSettings&) = default;
};

enum class ParameterScope { trial, domain, strategy };
const char* to_string(ParameterScope scope);

struct Parameter {
  std::string name;
  ParameterScope scope;
  std::string default_text;  // as docs/experiments.md shows it
  std::string doc;
  std::function<std::string(double)> check;  // "" when the value is fine, else the rule it breaks
  std::function<void(PointSettings&, double)> set;
  std::function<void(DomainConfig&, double)> apply_to_domain = nullptr;  // domain scope only
};

const std::vector<Parameter>& parameters();
std::vector<std::string> parameter_names();
// Throws InputError "<where>: unknown parameter "x" (did you mean ...)".
const Parameter& find_parameter(const std::string& name, const std::string& where);
// A numeric parameter's default as the table states it, for commands that take it directly
// (`trial --knowledge`): stated once, here.
double parameter_default(const std::string& name);
// Checks the range and sets; errors start with `where` and name the value.
void set_parameter(PointSettings& point, const std::string& name, double value,
                   const std::string& where);
// The same for a command's own flag of a parameter (`trial --knowledge`), checked by the same
// row: errors read "<flag> <value>: <the rule>".
void set_parameter_flag(PointSettings& point, const std::string& name, double value,
                        const std::string& flag);
// The rules between parameters, which a parameter's own check cannot see: "" when the trial's
// settings agree, else the rule they break, naming the values.
std::string settings_conflict(const TrialSettings& settings);
// Whether settings_conflict reads the parameter (a sweep is checked on those axes' product).
bool read_by_settings_conflict(const std::string& name);
// The point's domain-level parameters applied to (a copy of) the domain.
void apply_domain_parameters(const PointSettings& point, DomainConfig& domain);
// docs/experiments.md's parameter table, from this one.
std::string parameter_table_markdown();

// "key=value" with a number for value; throws InputError naming the assignment.
std::pair<std::string, double> parse_assignment(const std::string& assignment);

}  // namespace aspomdp
