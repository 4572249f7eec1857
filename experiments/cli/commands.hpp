// Subcommands of the aspomdp CLI. Each registers itself on the app and, when chosen, runs and
// returns the process exit status. Bad input is reported as aspomdp::InputError (exit 2).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace aspomdp::cli {

using Runner = std::function<int()>;

// Adds `prior` and `answer-set`; `run` is set to the chosen command's body.
void add_kb_commands(CLI::App& app, Runner& run);
// Adds `trial`.
void add_trial_command(CLI::App& app, Runner& run);
// Adds `learn-kernel`.
void add_kernel_command(CLI::App& app, Runner& run);
// Adds `pouct-convergence`.
void add_convergence_command(CLI::App& app, Runner& run);
// Adds `run`, `merge`, `strategies`, `parameters`, `metrics` and `stats`.
void add_run_commands(CLI::App& app, Runner& run);

// For an unsigned option (a seed, a trial index): a whole number as written, within 0 .. 2^64 - 1.
// CLI11 alone would read "-1" as 2^64 - 1 and clamp a longer number to it.
const CLI::Validator& unsigned_64();

// --memory-limit GB: what the up-front memory estimate may reach (experiments/run_bounds.hpp).
void add_memory_limit_option(CLI::App& command, double& gigabytes);

// The process's argv, for run.json.
const std::vector<std::string>& command_line();
void set_command_line(int argc, char** argv);

}  // namespace aspomdp::cli

namespace aspomdp {
class Cluster;
}

namespace aspomdp::cli {

// The MPI world this process belongs to (MPI initialised on first call, finalised at exit);
// an InputError when aspomdp was built without MPI.
std::unique_ptr<Cluster> connect_mpi();
// After an error on one rank: ends every rank with `status` (nothing without MPI or alone).
void abort_mpi_ranks(int status);

}  // namespace aspomdp::cli
