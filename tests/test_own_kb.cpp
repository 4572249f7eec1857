// A KB of one's own: worlds that obey the KB's rules, `on` stacks, clear errors
// when a trial's facts contradict the KB. configs/examples/flat is the worked example.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "core/kb/knowledge_base.hpp"
#include "experiments/experiment.hpp"
#include "experiments/files.hpp"
#include "experiments/outputs.hpp"
#include "experiments/trial_runner.hpp"
#include "sim/world.hpp"
#include "tests/test_support.hpp"

namespace aspomdp {
namespace {

std::filesystem::path flat() { return testing::source_dir() / "configs/examples/flat"; }

bool holds(const asp::AnswerSet& answer, const std::string& atom) {
  const auto atoms = answer.to_strings();
  return std::find(atoms.begin(), atoms.end(), atom) != atoms.end();
}

// "Tools are never in the bathroom" (the example's rules.lp) holds in every generated world,
// though the placement alone would break it: redrawn worlds, not a lucky seed.
TEST(OwnKb, EveryStrategyRunsAndNoWorldBreaksTheRule) {
  ExperimentConfig config = load_experiment(flat() / "flat.json");
  config.trials = 60;
  const ExperimentResult result = run_experiment(config, {0, false});
  const DomainConfig domain = load_domain(flat() / "domain_flat.json");
  const int bathroom = domain.kb.find_room("bathroom"), tool = domain.kb.classes.find("tool");
  std::set<int> strategies;
  for (const ExperimentRow& row : result.rows) {
    strategies.insert(row.strategy);
    const World& w = row.record.world;
    for (int o = 0; o < static_cast<int>(w.object_cell.size()); ++o) {
      if (!w.in_world(o)) continue;
      const int room = domain.map.room_of(w.object_cell[static_cast<size_t>(o)]);
      if (domain.kb.classes.is_ancestor_or_self(tool, domain.primary_class_of(o))) {
        EXPECT_NE(room, bathroom) << domain.kb.objects[static_cast<size_t>(o)].name << " in trial "
                                  << row.trial;
      }
      if (const auto& on = domain.kb.objects[static_cast<size_t>(o)].on) {
        EXPECT_EQ(w.object_cell[static_cast<size_t>(o)], w.object_cell[static_cast<size_t>(*on)]);
      }
    }
  }
  EXPECT_EQ(strategies.size(), config.strategies.size());
  // Without the check, the same trials' placements do put tools in the bathroom.
  int broken = 0;
  for (uint64_t t = 0; t < 60; ++t) {
    const World w = generate_world(domain, config.seed, t, {0.4});
    for (int o = 0; o < static_cast<int>(w.object_cell.size()); ++o) {
      broken += domain.kb.classes.is_ancestor_or_self(tool, domain.primary_class_of(o)) &&
                domain.map.room_of(w.object_cell[static_cast<size_t>(o)]) == bathroom;
    }
  }
  EXPECT_GT(broken, 0);
}

// Stacks in the KB: where the book is seen, so is its shelf (the shelf's default gives way),
// and a stacked object's own class default does not apply (the pillow is where the sofa is).
TEST(OwnKb, StacksFollowTheirSupport) {
  const KbSpec kb = load_kb(flat() / "kb_flat.json");
  FreshKnowledgeBase reasoner(kb);
  const int textbook1 = kb.find_object("textbook1"), bedroom = kb.find_room("bedroom");
  const asp::AnswerSet seen = reasoner.answer({{{textbook1, bedroom, 1}}, true});
  EXPECT_TRUE(holds(seen, "holds(in(shelf1,bedroom),1)"));
  EXPECT_FALSE(holds(seen, "holds(in(shelf1,office),1)"));
  const asp::AnswerSet defaults = reasoner.answer({{}, true});
  EXPECT_TRUE(holds(defaults, "holds(in(sofa1,hall),1)"));
  EXPECT_TRUE(holds(defaults, "holds(in(pillow2,hall),1)"));     // on pillow1, on sofa1
  EXPECT_TRUE(holds(defaults, "holds(in(pillow3,bedroom),1)"));  // on nothing: its default
}

// The trial's prior with "exclusions": the user rule rules the bathroom out for a tool target,
// so it keeps only the epsilon share, 0.05 / 5 rooms; without the option it has more.
TEST(OwnKb, ExclusionsReachTheTrialsPrior) {
  const DomainConfig domain = load_domain(flat() / "domain_flat.json");
  TrialContext context(domain, 2);
  TrialSettings settings;
  settings.target_classes = {domain.kb.classes.find("hammer")};
  const int bathroom = domain.kb.find_room("bathroom");
  for (const char* strategy : {"asp_only", "asp_pomdp", "dynamic_kb", "heuristic"}) {
    const TrialRecord with = context.run(strategy, {{"exclusions", true}}, 0, settings);
    const TrialRecord without = context.run(strategy, {{"exclusions", false}}, 0, settings);
    EXPECT_NEAR(with.room_prior[static_cast<size_t>(bathroom)], 0.01, 1e-12) << strategy;
    EXPECT_GT(without.room_prior[static_cast<size_t>(bathroom)], 0.02) << strategy;
  }
}

std::filesystem::path domain_with_rule(const std::string& name, const std::string& rule) {
  const auto dir = testing::temp_dir(name);
  const auto kb = dir / "kb.json", domain = dir / "domain.json";
  testing::write_file(dir / "rule.lp", rule);
  testing::write_file(
      kb, R"({"rooms": ["a", "b"], "classes": {"object": null, "hammer": "object", "cup": "object"},
    "defaults": [{"class": "hammer", "room": "a"}],
    "objects": [{"name": "hammer1", "class": "hammer"}, {"name": "cup1", "class": "cup"},
                {"name": "cup2", "class": "cup"}], "programs": ["rule.lp"]})");
  testing::write_file(domain, R"({"kb": "kb.json",
    "map": {"rooms": [{"name": "a", "x": 0, "y": 0, "width": 3, "height": 3},
                      {"name": "b", "x": 3, "y": 0, "width": 3, "height": 3}], "doors": [[2, 1, 3, 1]]},
    "sensor": {"operators": [{"name": "o", "time": 0.1, "confusion": {"default": [[0.9, 0.1], [0.1, 0.9]]}}]},
    "search": {"calibration_scenes": 200}})");
  return domain;
}

// A rule no placement can satisfy: a clear error naming the trial, the seed and the conflict.
TEST(OwnKb, NoWorldObeysTheRuleIsAClearError) {
  const DomainConfig d = load_domain(
      domain_with_rule("no_world", "-holds(in(hammer1,R),1) :- obs(in(hammer1,R),1).\n"));
  TrialContext context(d, 5);
  try {
    context.run("pomdp_only", {}, 3, {});
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("trial 3 (seed 5): no placement obeys the KB's rules in 1000 draws"),
              std::string::npos)
        << message;
    EXPECT_NE(message.find("hammer1"), std::string::npos) << message;
  }
}

// Facts of the simulated world that contradict the KB only with its defaults: the error names
// the point, the trial, the seed, the strategy, and where the facts came from.
TEST(OwnKb, ATrialWithoutAnAnswerSetSaysWhoseFactsConflict) {
  const auto domain =
      domain_with_rule("conflict", ":- use_defaults, obs(in(cup1,R),1), room(R).\n");
  const auto dir = domain.parent_path();
  testing::write_file(dir / "experiment.json",
                      R"({"experiment": "conflict", "domain": "domain.json", "trials": 4,
    "target_classes": ["hammer"], "strategies": [{"strategy": "asp_only"}], "settings": {"knowledge": 1.0}})");
  try {
    run_experiment(load_experiment(dir / "experiment.json"), {1, false});
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string message = e.what();
    for (const char* part :
         {"experiment.json: point 0, strategy \"asp_only\"", "trial 0 (seed 1, strategy asp_only)",
          "come from the simulated world", "rule.lp"}) {
      EXPECT_NE(message.find(part), std::string::npos) << part << " in: " << message;
    }
  }
}

}  // namespace
}  // namespace aspomdp
