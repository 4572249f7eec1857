// Subcommands of the aspomdp CLI. Each registers itself on the app and, when chosen, runs and
// returns the process exit status. Bad input is reported as aspomdp::InputError (exit 2).
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace aspomdp::cli {

using Runner = std::function<int()>;

// Adds `prior` and `answer-set`; `run` is set to the chosen command's body.
void add_kb_commands(CLI::App& app, Runner& run);
// Adds `trial`.
void add_trial_command(CLI::App& app, Runner& run);
// Adds `run` and `stats`.
void add_run_commands(CLI::App& app, Runner& run);

}  // namespace aspomdp::cli
