// `aspomdp pouct-convergence`: POUCT's first looks on small floors against the exact values of
// its own episodes, at growing simulation budgets (experiments/pouct_convergence.hpp).
#include <iostream>

#include "core/base/input_error.hpp"
#include "core/base/text.hpp"
#include "experiments/cli/commands.hpp"
#include "experiments/files.hpp"
#include "experiments/pouct_convergence.hpp"

namespace aspomdp::cli {

namespace {

struct ConvergenceCli {
  std::string out;
  int seeds = 20;
  int max_simulations = 1000000;
};

// 10, 30, 100, 300, ... up to the largest.
std::vector<int> budgets_up_to(int largest) {
  std::vector<int> budgets;
  for (long long decade = 10; decade <= largest; decade *= 10) {
    budgets.push_back(static_cast<int>(decade));
    if (3 * decade <= largest) budgets.push_back(static_cast<int>(3 * decade));
  }
  return budgets;
}

int pouct_convergence_command(const ConvergenceCli& o) {
  if (o.seeds < 1 || o.seeds > 10000) throw InputError("--seeds must lie in [1, 10000]");
  if (o.max_simulations < 10 || o.max_simulations > 10000000)
    throw InputError("--max-simulations must lie in [10, 10000000]");
  OutputFile file(o.out, {});  // refused before the searches, not after
  const std::vector<int> budgets = budgets_up_to(o.max_simulations);
  const std::vector<ConvergenceRow> rows =
      pouct_convergence(budgets, o.seeds, convergence_settings());
  std::string text =
      "setting,problem,floor,simulations,seed,choice,best,regret,estimate,choice_value\n";
  for (const ConvergenceRow& r : rows) {
    text += r.setting + "," + std::to_string(r.problem) + "," +
            convergence_problem(r.problem).name + "," + std::to_string(r.simulations) + "," +
            std::to_string(r.seed) + "," + std::to_string(r.choice) + "," + std::to_string(r.best) +
            "," + format_number(r.regret) + "," + format_number(r.estimate) + "," +
            format_number(r.choice_value) + "\n";
  }
  file.write(text);
  file.commit();
  std::cout << rows.size() << " decisions (" << convergence_settings().size() << " settings, "
            << convergence_problems() << " problems, " << budgets.size() << " budgets up to "
            << o.max_simulations << ", " << o.seeds << " seeds) -> " << o.out << "\n";
  return 0;
}

}  // namespace

void add_convergence_command(CLI::App& app, Runner& run) {
  auto options = std::make_shared<ConvergenceCli>();
  CLI::App* command = app.add_subcommand(
      "pouct-convergence",
      "POUCT's first looks on small floors against the exact values of its episodes, at "
      "growing simulation budgets: a CSV of every decision");
  command->add_option("--out", options->out, "CSV file to write")->required();
  command->add_option("--seeds", options->seeds, "searches a (setting, floor, budget)")
      ->capture_default_str();
  command
      ->add_option("--max-simulations", options->max_simulations,
                   "the largest budget (10, 30, 100, ... up to it)")
      ->capture_default_str();
  command->callback(
      [&run, options] { run = [options] { return pouct_convergence_command(*options); }; });
}

}  // namespace aspomdp::cli
