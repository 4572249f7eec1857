// `aspomdp prior` and `aspomdp answer-set`: a knowledge base file queried through clingo.
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "core/base/text.hpp"
#include "experiments/cli/commands.hpp"
#include "experiments/kb_report.hpp"

namespace aspomdp::cli {

namespace {

struct KbOptions : KbRequest {
  bool json = false;
};

void add_kb_options(CLI::App& command, KbOptions& options) {
  command.add_option("--kb", options.kb_path, "knowledge base (JSON; see docs/kb-and-domain.md)")
      ->required();
  command.add_option("--lp", options.extra_programs,
                     "extra ASP program (.lp) added to the KB's own; repeatable");
  command.add_flag("--no-defaults", options.no_defaults, "answer without the KB's default rules");
  command.add_flag("--fresh", options.fresh,
                   "use the reference path (a new clingo control per query) instead of multi-shot");
  command.add_flag("--json", options.json, "print one JSON object instead of a table");
}

int run_prior(const KbOptions& options, const std::string& target, double epsilon) {
  const nlohmann::json out = prior_report(options, target, epsilon);
  if (options.json) {
    std::cout << out.dump() << '\n';
    return 0;
  }
  std::printf("knowledge base %s, target class %s, defaults %s, answer set of %zu literals\n",
              options.kb_path.c_str(), target.c_str(), options.no_defaults ? "off" : "on",
              out["answer_set_size"].get<size_t>());
  std::printf("%-16s %10s %10s %12s\n", "room", "alpha", "prior", "prior_mixed");
  for (size_t k = 0; k < out["rooms"].size(); ++k) {
    std::printf("%-16s %10.3f %10.3f %12.3f\n", out["rooms"][k].get<std::string>().c_str(),
                out["alpha"][k].get<double>(), out["prior"][k].get<double>(),
                out["prior_mixed"][k].get<double>());
  }
  std::printf("alpha: Eq. (4); prior: Eq. (5); prior_mixed: (1 - %.3g) * prior + %.3g * uniform\n",
              epsilon, epsilon);
  if (options.exclusions) {
    std::vector<std::string> rooms;
    for (size_t k = 0; k < out["excluded"].size(); ++k) {
      if (out["excluded"][k].get<bool>()) rooms.push_back(out["rooms"][k].get<std::string>());
    }
    std::printf("excluded (no support): %s\n", rooms.empty() ? "none" : join(rooms).c_str());
  }
  return 0;
}

int run_answer_set(const KbOptions& options) {
  const nlohmann::json out = answer_set_report(options);
  if (options.json) {
    std::cout << out.dump() << '\n';
    return 0;
  }
  for (const auto& atom : out["answer_set"]) std::cout << atom.get<std::string>() << '\n';
  return 0;
}

}  // namespace

void add_kb_commands(CLI::App& app, Runner& run) {
  auto options = std::make_shared<KbOptions>();
  auto target = std::make_shared<std::string>();
  auto epsilon = std::make_shared<double>(0.05);

  CLI::App* prior = app.add_subcommand(
      "prior", "the multinomial prior over rooms for a target class (paper Eq. 2-5)");
  add_kb_options(*prior, *options);
  prior->add_option("--target", *target, "target class")->required();
  prior
      ->add_option("--epsilon", *epsilon,
                   "weight of the uniform distribution mixed into the prior for planning")
      ->capture_default_str();
  prior->add_flag(
      "--exclusions", options->exclusions,
      "rooms where the answer set says a new instance of the target class cannot be get no support "
      "(docs/kb-and-domain.md, \"Negative knowledge\")");
  prior->callback([&run, options, target, epsilon] {
    run = [options, target, epsilon] { return run_prior(*options, *target, *epsilon); };
  });

  auto answer_options = std::make_shared<KbOptions>();
  CLI::App* answer = app.add_subcommand(
      "answer-set", "the knowledge base's unique answer set (holds/2 and -holds/2 literals)");
  add_kb_options(*answer, *answer_options);
  answer->add_option(
      "--filter", answer_options->filter,
      "print only the literals containing this text (e.g. \"in(hammer1,\" or \"bathroom\")");
  answer->callback([&run, answer_options] {
    run = [answer_options] { return run_answer_set(*answer_options); };
  });
}

}  // namespace aspomdp::cli
