#include "experiments/kb_report.hpp"

#include <filesystem>
#include <memory>

#include "core/agent/kb_prior.hpp"
#include "core/base/text.hpp"
#include "core/kb/kb_spec.hpp"
#include "core/kb/knowledge_base.hpp"
#include "core/kb/prior.hpp"
#include "core/kb/program_file.hpp"
#include "experiments/experiment.hpp"

namespace aspomdp {

namespace {

struct LoadedKb {
  KbSpec spec;
  asp::AnswerSet answer;
};

LoadedKb load_and_answer(const KbRequest& options) {
  KbSpec spec = load_kb(options.kb_path);
  for (const std::string& program : options.extra_programs) {
    if (!std::filesystem::exists(program)) {
      throw InputError(program + ": --lp: no such file");
    }
    // Its includes may reach the folder it is in: the user named it on the command line.
    const std::filesystem::path folder = std::filesystem::absolute(program).parent_path();
    for (auto& included : check_program(program, {folder, spec.include_outside, "--lp"}))
      spec.included.push_back(std::move(included));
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

}  // namespace

nlohmann::json prior_report(const KbRequest& options, const std::string& target, double epsilon) {
  if (!(epsilon >= 0.0 && epsilon <= 1.0)) {
    throw InputError("--epsilon " + number_in_message(epsilon) + ": must lie in [0, 1]");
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
    excluded =
        excluded_rooms(with_target, hard.answer(initial_query(with_target, false)),
                       static_cast<int>(with_target.objects.size()) - 1, !options.no_defaults);
  }
  const RoomPrior prior =
      room_prior(loaded.spec.classes, counts, target_class, epsilon, 1.0, excluded);

  return {{"rooms", loaded.spec.rooms},
          {"alpha", prior.alpha},
          {"prior", prior.prior},
          {"prior_mixed", prior.prior_mixed},
          {"answer_set_size", loaded.answer.size()},
          {"target", target},
          {"epsilon", epsilon},
          {"defaults", !options.no_defaults},
          {"excluded", options.exclusions ? nlohmann::json(excluded) : nlohmann::json(nullptr)}};
}

nlohmann::json answer_set_report(const KbRequest& options) {
  const LoadedKb loaded = load_and_answer(options);
  std::vector<std::string> atoms = loaded.answer.to_strings();
  if (!options.filter.empty()) {
    std::erase_if(atoms, [&](const std::string& atom) {
      return atom.find(options.filter) == std::string::npos;
    });
  }
  return {{"answer_set", atoms}, {"size", atoms.size()}};
}

}  // namespace aspomdp
