// One trial and a small sweep through the installed library, as `aspomdp trial` and
// `aspomdp run` make them: tests/consumer/check.cmake compares the two with the CLI's.
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "experiments/experiment.hpp"
#include "experiments/outputs.hpp"
#include "experiments/trial_runner.hpp"
#include "sim/domain.hpp"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: run_trial DOMAIN.json EXPERIMENT.json OUT_DIR\n");
    return 2;
  }
  try {
    const aspomdp::DomainConfig domain = aspomdp::load_domain(argv[1]);
    aspomdp::TrialContext context(domain, 1);
    const aspomdp::TrialRecord r =
        context.run("asp_pomdp", nlohmann::json::object(), 0, aspomdp::TrialSettings{});
    // As the CLI's JSON prints them.
    std::printf("time %s\nscenes %d\nreported_cell %d\ntrue_cell %d\n",
                nlohmann::json(r.result.time).dump().c_str(), r.result.scenes,
                r.result.reported_cell, r.result.true_cell);
    aspomdp::ExperimentConfig config = aspomdp::load_experiment(argv[2]);
    config.trials = 3;
    std::filesystem::create_directories(argv[3]);  // it writes OUT_DIR/<experiment>/
    aspomdp::write_outputs(config, aspomdp::run_experiment(config, {1, false}), argv[3]);
  } catch (const aspomdp::InputError& e) {
    std::fprintf(stderr, "run_trial: %s\n", e.what());
    return 2;
  }
  return 0;
}
