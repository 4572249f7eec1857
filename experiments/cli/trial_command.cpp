// `aspomdp trial`: one discrete-event trial, printed as one JSON object.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "core/base/text.hpp"
#include "core/scene/metareasoning.hpp"
#include "experiments/cli/commands.hpp"
#include "experiments/experiment.hpp"
#include "experiments/files.hpp"
#include "experiments/run_bounds.hpp"
#include "experiments/strategy.hpp"
#include "experiments/trial_request.hpp"

namespace aspomdp::cli {

namespace {

struct TrialCli {
  TrialRequest request;
  std::string trace_path;
  double memory_limit_gb = 0;
};

int run_trial_command(const TrialCli& cli) {
  set_memory_limit_gb(cli.memory_limit_gb);
  // A failed trial leaves no half-written trace: the file is replaced only when complete.
  std::unique_ptr<OutputFile> trace_file;
  std::function<void(const nlohmann::json&)> trace;
  std::function<void(const std::vector<std::filesystem::path>&)> open_trace;
  if (!cli.trace_path.empty()) {
    open_trace = [&](const std::vector<std::filesystem::path>& inputs) {
      trace_file = std::make_unique<OutputFile>(cli.trace_path, inputs);
    };
    trace = [&](const nlohmann::json& line) { trace_file->write(line.dump() + "\n"); };
  }
  const nlohmann::json out = run_trial_request(cli.request, trace, open_trace);
  if (trace_file) trace_file->commit();
  std::cout << out.dump() << '\n';
  return 0;
}

}  // namespace

void add_memory_limit_option(CLI::App& command, double& gigabytes) {
  command
      .add_option("--memory-limit", gigabytes,
                  "GB: refuse up front what is estimated to need more (default: the memory this "
                  "machine has available)")
      ->check(CLI::Range(0.001, 1e6));
}

void add_trial_command(CLI::App& app, Runner& run) {
  auto cli = std::make_shared<TrialCli>();
  TrialRequest* o = &cli->request;
  CLI::App* trial =
      app.add_subcommand("trial", "run one discrete-event trial and print its result as JSON");
  trial->add_option("--config", o->config, "domain file (e.g. configs/domain_paper.json)")
      ->required();
  trial
      ->add_option("--strategy", o->strategy,
                   join(strategy_names(), " | ") + " ('aspomdp strategies' lists their options)")
      ->capture_default_str();
  trial->add_option("--metareasoning", o->metareasoning,
                    join(existence_approaches(), " | ") + " (default baseline)");
  trial
      ->add_option("--p-absent", o->p_absent,
                   "probability that the target's class is not in the world")
      ->capture_default_str();
  trial->add_option("--seed", o->seed, "master seed")->capture_default_str()->check(unsigned_64());
  trial->add_option("--trial", o->trial, "trial index (worlds are keyed by seed and index)")
      ->capture_default_str()
      ->check(unsigned_64());
  trial
      ->add_option(
          "--knowledge", o->knowledge,
          "fraction of the other objects whose room the robot is told, besides those the KB gives")
      ->capture_default_str();
  trial->add_flag("--no-defaults", o->no_defaults, "reason without the KB's default rules");
  trial->add_flag("--kb-view", o->kb_view,
                  "add kb_view: the facts this trial gave clingo (see docs/experiments.md)");
  trial->add_flag("--exclusions", o->exclusions,
                  "negative knowledge: rooms the answer set rules out get no support");
  trial->add_option("--prior", o->prior,
                    "heuristic only: answer_set (default) | uniform (no KB, Table I's baseline)");
  trial->add_option("--start", o->start, "robot start cell x,y (default: drawn)");
  trial->add_option("--trace", cli->trace_path, "write one JSON line per event to this file");
  trial->add_flag("--trace-belief", o->trace_belief,
                  "trace lines also carry the whole cell belief and p(not E | o) "
                  "(scripts/plot-trace draws them)");
  trial->add_option("--option", o->options,
                    "name=value, any option of the strategy (e.g. w=0.7 for trust_factor)");
  trial->add_option(
      "--set", o->sets,
      "key=value: any experiment parameter (time_limit, tau_minus, ...; see docs/experiments.md), "
      "any strategy option (w=0.7, observation_reuse=false) or target_classes=a|b: what a row of "
      "a run has");
  trial->add_option("--target-class", o->target_classes,
                    "draw the target among objects of this class (repeatable)");
  add_memory_limit_option(*trial, cli->memory_limit_gb);
  trial->callback([&run, cli] { run = [cli] { return run_trial_command(*cli); }; });
}

}  // namespace aspomdp::cli
