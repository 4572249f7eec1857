// An experiment file as the run reads it: the strategies (each a registered strategy with its
// options), the settings, the sweep (a cartesian product of parameter values) and the target
// classes, validated; `--set` overrides; and the sweep expanded into its points.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "experiments/parameters.hpp"
#include "experiments/strategy.hpp"

namespace aspomdp {

inline constexpr int max_trials = 10'000'000;  // per point

struct StrategyEntry {
  std::string name;                    // label in the outputs
  const Strategy* strategy = nullptr;  // in the registry
  StrategyOptions options;
};

struct SweepAxis {
  std::string parameter;
  std::vector<double> values;
  // Only for the "target_classes" axis, whose values are class names: the class sets, one per
  // point (values then hold their positions 0, 1, ...).
  std::vector<std::vector<std::string>> class_sets;
};
// How a sweep value appears in trials.csv and summary.json: the number, or for the
// "target_classes" axis the class names joined by "|".
std::string axis_value_text(const SweepAxis& axis, double value);

struct ExperimentConfig {
  std::string name;
  std::string source;
  nlohmann::json document;  // echoed into summary.json
  std::filesystem::path domain_path;
  int trials = 100;
  uint64_t seed = 1;
  std::vector<StrategyEntry> strategies;
  nlohmann::json settings = nlohmann::json::object();  // parameter -> value, before the sweep
  std::vector<SweepAxis> sweep;                        // cartesian product, in order
  std::vector<std::string> target_classes;             // the target is drawn among these
                                                       // (a sweep may vary them per point)
};

ExperimentConfig load_experiment(const std::filesystem::path& path);
// The same from a document already read (its "extends" resolved); `source` labels errors and
// `base_dir` resolves the domain's file name.
ExperimentConfig parse_experiment(nlohmann::json document, const std::string& source,
                                  const std::filesystem::path& base_dir);
// --set key=value (a parameter, or trials / seed). Throws InputError with a suggestion.
void apply_override(ExperimentConfig& config, const std::string& assignment);

// Every value of the settings and the sweep checked (tau in (0,1), beta > 0, ...), as
// expand_sweep would, without expanding the sweep.
void validate_sweep(const ExperimentConfig& config);
// Every point of the sweep with its settings; validates values (tau in (0,1), beta > 0, ...).
std::vector<PointSettings> expand_sweep(const ExperimentConfig& config);

}  // namespace aspomdp
