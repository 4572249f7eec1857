// One trial as `aspomdp trial` runs it, for the CLI and the Python module alike: the request
// (what the command line or the keyword arguments give), and the JSON the command prints.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "experiments/parameters.hpp"
#include "sim/domain.hpp"

namespace aspomdp {

struct TrialRequest {
  std::string config;  // the domain file
  std::string strategy = "asp_pomdp";
  uint64_t seed = 1;
  uint64_t trial = 0;
  double knowledge = parameter_default("knowledge");
  bool no_defaults = false;
  bool exclusions = false;
  bool kb_view = false;
  bool trace_belief = false;         // trace lines carry the whole cell belief and p(not E | o)
  std::string start;                 // "x,y"
  std::string metareasoning;         // empty: the strategy's default
  std::string prior;                 // empty: the strategy's default
  std::vector<std::string> options;  // name=value: any option of the strategy
  std::vector<std::string> sets;     // key=value: a parameter, a strategy option or target_classes
  std::vector<std::string> target_classes;
  double p_absent = parameter_default("p_target_absent");
};

// Runs the trial and returns what `aspomdp trial` prints; `trace`, when given, receives each
// event's JSON line as it happens, and `loaded` (when given) every file the trial reads (the
// domain's, a kernel file) once they are read, before the trial starts (where the trace is
// going can be checked against them). Bad input throws InputError with the CLI's message.
nlohmann::json run_trial_request(
    const TrialRequest& request, const std::function<void(const nlohmann::json&)>& trace = {},
    const std::function<void(const std::vector<std::filesystem::path>& inputs)>& loaded = {});

}  // namespace aspomdp
