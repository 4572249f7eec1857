// aspomdp: mixed logical inference (ASP) and probabilistic planning (POMDPs) for robot search.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>

#include "core/base/text.hpp"
#include "core/kb/asp.hpp"
#include "core/kb/kb_spec.hpp"
#include "core/kb/knowledge_base.hpp"
#include "experiments/cli/commands.hpp"
#include "experiments/experiment.hpp"
#include "experiments/outputs.hpp"

namespace {

// A command-line mistake as one line, with the nearest command or option suggested.
void report_parse_error(CLI::App& app, int argc, char** argv, const CLI::ParseError& e) {
  std::vector<std::string> commands;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    commands.push_back(sub->get_name());
  }
  const bool known_command =
      argc > 1 && std::find(commands.begin(), commands.end(), argv[1]) != commands.end();
  // CLI11 reports a misspelt option as an unexpected argument; name it and suggest the
  // command's nearest option instead.
  std::string unknown_option, suggestion;
  if (known_command) {
    std::vector<std::string> options;
    for (const CLI::Option* option : app.get_subcommand(argv[1])->get_options()) {
      for (const std::string& name : option->get_lnames()) options.push_back("--" + name);
    }
    for (int i = 2; i < argc && unknown_option.empty(); ++i) {
      const std::string token = std::string(argv[i]).substr(0, std::string(argv[i]).find('='));
      if (token.rfind("--", 0) == 0 &&
          std::find(options.begin(), options.end(), token) == options.end()) {
        unknown_option = token;
        suggestion = aspomdp::did_you_mean(token, options);
      }
    }
  }
  if (argc > 1 && argv[1][0] != '-' && !known_command) {
    std::cerr << "aspomdp: unknown command \"" << argv[1] << "\""
              << aspomdp::did_you_mean(argv[1], commands) << " (run 'aspomdp --help' for usage)\n";
  } else if (!unknown_option.empty()) {
    std::cerr << "aspomdp " << argv[1] << ": unknown option \"" << unknown_option << "\""
              << suggestion << " (run 'aspomdp " << argv[1] << " --help' for its options)\n";
  } else {
    std::cerr << "aspomdp: " << e.what() << " (run 'aspomdp --help' for usage)\n";
  }
}

}  // namespace

// What a command printed counts as its output: a full disk or a closed pipe is an error.
void check_stdout_written() {
  std::cout.flush();
  if (!std::cout || std::fflush(stdout) != 0 || std::ferror(stdout)) {
    throw aspomdp::InputError(std::string("standard output: cannot write (") +
                              std::strerror(errno) + ")");
  }
}

namespace {

// Every error is one line (scripts grep them): clingo's multi-line reports and names with
// line breaks are folded, and control characters echoed from a damaged file cannot reach
// the terminal. A message stays readable however long the name it quotes.
std::string one_line(std::string text) {
  std::replace_if(
      text.begin(), text.end(), [](char c) { return (c >= 0 && c < ' ') || c == 0x7f; }, ' ');
  constexpr size_t max_length = 2000;
  if (text.size() > max_length) text = text.substr(0, max_length) + " ...";
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

// The chosen command's exit status; bad input (exit 2) and internal errors (exit 1) reported.
int run_reporting_errors(const aspomdp::cli::Runner& run) {
  auto refuse = [](const std::string& message) {
    std::cerr << "aspomdp: " << one_line(message) << '\n';
    aspomdp::cli::abort_mpi_ranks(2);
    return 2;
  };
  try {
    const int status = run ? run() : 2;
    check_stdout_written();
    return status;
  } catch (const aspomdp::InputError& e) {
    return refuse(e.what());
  } catch (const aspomdp::KbError& e) {
    return refuse(e.what());
  } catch (const std::filesystem::filesystem_error& e) {
    // A path the system refuses (a name too long, no permission): the user's to change.
    return refuse(e.path1().string() + ": " + e.code().message());
  } catch (const std::exception& e) {
    std::cerr << "aspomdp: internal error: " << one_line(e.what()) << '\n';
    aspomdp::cli::abort_mpi_ranks(1);
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "aspomdp: knowledge bases in Answer Set Prolog (clingo) turned into priors for a hierarchy "
      "of POMDPs, and paired Monte-Carlo experiments reproducing Zhang, Sridharan & Wyatt (T-RO "
      "2015)."};
  app.set_version_flag("--version", std::string("aspomdp ") + ASPOMDP_VERSION + " (git " +
                                        aspomdp::git_revision() + ", clingo " +
                                        aspomdp::asp::clingo_version() + ")");
  app.require_subcommand(1);
  aspomdp::cli::set_command_line(argc, argv);
  aspomdp::cli::Runner run;
  aspomdp::cli::add_kb_commands(app, run);
  aspomdp::cli::add_trial_command(app, run);
  aspomdp::cli::add_run_commands(app, run);
  aspomdp::cli::add_kernel_command(app, run);
  aspomdp::cli::add_convergence_command(app, run);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    report_parse_error(app, argc, argv, e);
    return 2;
  }

  return run_reporting_errors(run);
}
