// `aspomdp prior` and `aspomdp answer-set`: a knowledge base file queried through clingo.
#include <cstdio>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "core/kb_prior.hpp"
#include "core/kb_spec.hpp"
#include "core/knowledge_base.hpp"
#include "core/prior.hpp"
#include "core/text.hpp"
#include "experiments/experiment.hpp"
#include "experiments/cli/commands.hpp"

namespace aspomdp::cli {

namespace {

struct KbOptions {
  std::string kb_path;
  std::vector<std::string> extra_programs;
  bool no_defaults = false;
  bool fresh = false;
  bool json = false;
  bool exclusions = false;  // prior only
  std::string filter;       // answer-set only: keep literals containing this text
};

void add_kb_options(CLI::App& command, KbOptions& options) {
  command.add_option("--kb", options.kb_path, "knowledge base (JSON; see README)")->required();
  command.add_option("--lp", options.extra_programs,
                     "extra ASP program (.lp) added to the KB's own; repeatable");
  command.add_flag("--no-defaults", options.no_defaults,
                   "answer without the KB's default rules");
  command.add_flag("--fresh", options.fresh,
                   "use the reference path (a new clingo control per query) instead of multi-shot");
  command.add_flag("--json", options.json, "print one JSON object instead of a table");
}

struct LoadedKb {
  KbSpec spec;
  asp::AnswerSet answer;
};

LoadedKb load_and_answer(const KbOptions& options) {
  KbSpec spec = load_kb(options.kb_path);
  for (const std::string& program : options.extra_programs) {
    if (!std::filesystem::exists(program)) {
      throw InputError(program + ": --lp: no such file");
    }
    spec.programs.emplace_back(program);
  }
  const KbQuery query = initial_query(spec, !options.no_defaults);
  std::unique_ptr<KnowledgeBase> kb;
  if (options.fresh) {
    kb = std::make_unique<FreshKnowledgeBase>(spec);
  } else {
    kb = std::make_unique<MultiShotKnowledgeBase>(spec);
  }
  asp::AnswerSet answer = kb->answer(query);
  return {std::move(spec), std::move(answer)};
}

int run_prior(const KbOptions& options, const std::string& target, double epsilon) {
  if (!(epsilon >= 0.0 && epsilon <= 1.0)) {
    throw InputError("--epsilon " + format_number(epsilon) + ": must lie in [0, 1]");
  }
  // Parse and check the target before any solving so a typo fails fast.
  const KbSpec checked = load_kb(options.kb_path);
  checked.require_class(target, "--target");
  const LoadedKb loaded = load_and_answer(options);
  const int target_class = loaded.spec.classes.find(target);
  const RoomClassCounts counts = count_objects_by_room(loaded.spec, loaded.answer);
  std::vector<bool> excluded;
  if (options.exclusions) {
    // The target is a hypothetical new instance of its class: what the KB's hard rules say of
    // any such object (answered without defaults; strong exceptions when defaults are on).
    KbSpec with_target = loaded.spec;
    std::string name = "hypothetical_" + target;
    while (with_target.find_object(name) >= 0) name += "_";
    with_target.objects.push_back({name, target_class, std::nullopt, std::nullopt});
    FreshKnowledgeBase hard(with_target);
    excluded = excluded_rooms(with_target, hard.answer(initial_query(with_target, false)),
                              static_cast<int>(with_target.objects.size()) - 1, !options.no_defaults);
  }
  const RoomPrior prior = room_prior(loaded.spec.classes, counts, target_class, epsilon, 1.0, excluded);

  if (options.json) {
    nlohmann::json out = {{"rooms", loaded.spec.rooms},
                          {"alpha", prior.alpha},
                          {"prior", prior.prior},
                          {"prior_mixed", prior.prior_mixed},
                          {"answer_set_size", loaded.answer.size()},
                          {"target", target},
                          {"epsilon", epsilon},
                          {"defaults", !options.no_defaults},
                          {"excluded", options.exclusions ? nlohmann::json(excluded) : nlohmann::json(nullptr)}};
    std::cout << out.dump() << '\n';
    return 0;
  }
  std::printf("knowledge base %s, target class %s, defaults %s, answer set of %zu literals\n",
              options.kb_path.c_str(), target.c_str(), options.no_defaults ? "off" : "on",
              loaded.answer.size());
  std::printf("%-16s %10s %10s %12s\n", "room", "alpha", "prior", "prior_mixed");
  for (size_t k = 0; k < loaded.spec.rooms.size(); ++k) {
    std::printf("%-16s %10.3f %10.3f %12.3f\n", loaded.spec.rooms[k].c_str(), prior.alpha[k],
                prior.prior[k], prior.prior_mixed[k]);
  }
  std::printf("alpha: Eq. (4); prior: Eq. (5); prior_mixed: (1 - %.3g) * prior + %.3g * uniform\n",
              epsilon, epsilon);
  if (options.exclusions) {
    std::vector<std::string> rooms;
    for (size_t k = 0; k < excluded.size(); ++k) {
      if (excluded[k]) rooms.push_back(loaded.spec.rooms[k]);
    }
    std::printf("excluded (no support): %s\n", rooms.empty() ? "none" : join(rooms).c_str());
  }
  return 0;
}

int run_answer_set(const KbOptions& options) {
  const LoadedKb loaded = load_and_answer(options);
  std::vector<std::string> atoms = loaded.answer.to_strings();
  if (!options.filter.empty()) {
    std::erase_if(atoms, [&](const std::string& atom) { return atom.find(options.filter) == std::string::npos; });
  }
  if (options.json) {
    std::cout << nlohmann::json{{"answer_set", atoms}, {"size", atoms.size()}}.dump() << '\n';
    return 0;
  }
  for (const std::string& atom : atoms) std::cout << atom << '\n';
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
  prior->add_option("--epsilon", *epsilon,
                    "weight of the uniform distribution mixed into the prior for planning")
      ->capture_default_str();
  prior->add_flag("--exclusions", options->exclusions,
                  "rooms where the answer set says a new instance of the target class cannot be get no support "
                  "(README, \"Negative knowledge\")");
  prior->callback([&run, options, target, epsilon] {
    run = [options, target, epsilon] { return run_prior(*options, *target, *epsilon); };
  });

  auto answer_options = std::make_shared<KbOptions>();
  CLI::App* answer = app.add_subcommand(
      "answer-set", "the knowledge base's unique answer set (holds/2 and -holds/2 literals)");
  add_kb_options(*answer, *answer_options);
  answer->add_option("--filter", answer_options->filter,
                     "print only the literals containing this text (e.g. \"in(hammer1,\" or \"bathroom\")");
  answer->callback([&run, answer_options] {
    run = [answer_options] { return run_answer_set(*answer_options); };
  });
}

}  // namespace aspomdp::cli
