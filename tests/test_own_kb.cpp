// A KB of one's own: worlds that obey the KB's rules, `on` stacks, clear errors
// when a trial's facts contradict the KB. configs/examples/flat is the worked example.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <tuple>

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
    const World w = generate_world(domain, config.seed, t, {.knowledge = 0.4});
    for (int o = 0; o < static_cast<int>(w.object_cell.size()); ++o) {
      broken += domain.kb.classes.is_ancestor_or_self(tool, domain.primary_class_of(o)) &&
                domain.map.room_of(w.object_cell[static_cast<size_t>(o)]) == bathroom;
    }
  }
  EXPECT_GT(broken, 0);
}

// "Copy the folder": the example names no file outside it, so a copy anywhere runs as it is.
TEST(OwnKb, TheExampleRunsWhereverItsFolderIsCopied) {
  const auto copy = testing::temp_dir("flat_copy") / "somewhere" / "else";
  std::filesystem::create_directories(copy.parent_path());
  std::filesystem::copy(flat(), copy, std::filesystem::copy_options::recursive);
  ExperimentConfig config = load_experiment(copy / "flat.json");
  config.trials = 3;
  const ExperimentResult result = run_experiment(config, {0, false});
  EXPECT_EQ(result.rows.size(), 3 * config.strategies.size());
  for (const auto& file : load_domain(copy / "domain_flat.json").files)
    EXPECT_EQ(file.parent_path().lexically_normal(), copy.lexically_normal()) << file;
}

// Stacks in the KB: where the book is seen, so is its shelf (the shelf's default gives way),
// and a stacked object's own class default does not apply (the pillow is where the sofa is).
TEST(OwnKb, StacksFollowTheirSupport) {
  const KbSpec kb = load_kb(flat() / "kb_flat.json");
  FreshKnowledgeBase reasoner(kb);
  const int textbook1 = kb.find_object("textbook1"), bedroom = kb.find_room("bedroom");
  const asp::AnswerSet seen =
      reasoner.answer({.observations = {{textbook1, bedroom, 1}}, .use_defaults = true});
  EXPECT_TRUE(holds(seen, "holds(in(shelf1,bedroom),1)"));
  EXPECT_FALSE(holds(seen, "holds(in(shelf1,office),1)"));
  const asp::AnswerSet defaults = reasoner.answer({.observations = {}, .use_defaults = true});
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

// A two-room-and-more domain around a KB of the test's own (the sensor as in domain_with_rule).
std::filesystem::path domain_with_kb(const std::string& name, const std::string& kb,
                                     const std::string& rule = "") {
  const auto dir = testing::temp_dir(name);
  testing::write_file(dir / "kb.json", kb);
  testing::write_file(dir / "rule.lp", rule);
  testing::write_file(dir / "domain.json", R"({"kb": "kb.json",
    "map": {"rooms": [{"name": "a", "x": 0, "y": 0, "width": 3, "height": 3},
                      {"name": "b", "x": 3, "y": 0, "width": 3, "height": 3},
                      {"name": "c", "x": 6, "y": 0, "width": 3, "height": 3}],
            "doors": [[2, 1, 3, 1], [5, 1, 6, 1]]},
    "sensor": {"operators": [{"name": "o", "time": 0.1, "confusion": {"default": [[0.9, 0.1], [0.1, 0.9]]}}]},
    "search": {"calibration_scenes": 200}})");
  return dir / "domain.json";
}

// Books usually in a, cookbooks never there; book2 given in c and a cookbook on it; a cup given
// in b with a hammer on it; pens, of which the KB places none; "hammers are never in c" as a rule.
const char* const kFactsKb = R"({"rooms": ["a", "b", "c"],
  "classes": {"object": null, "book": "object", "cookbook": "book", "cup": "object", "hammer": "object",
              "pen": "object"},
  "defaults": [{"class": "book", "room": "a", "weak_exceptions": ["cookbook"], "strong_exceptions": ["cookbook"]},
               {"class": "hammer", "room": "c"}],
  "objects": [{"name": "book1", "class": "book"}, {"name": "book2", "class": "book", "room": "c"},
              {"name": "cook1", "class": "cookbook"}, {"name": "cook2", "class": "cookbook", "on": "book2"},
              {"name": "cook3", "class": "cookbook"}, {"name": "cup1", "class": "cup", "room": "b"},
              {"name": "hammer1", "class": "hammer", "on": "cup1"}, {"name": "hammer2", "class": "hammer"},
              {"name": "cup2", "class": "cup"}, {"name": "pen1", "class": "pen"},
              {"name": "pen2", "class": "pen"}], "programs": ["rule.lp"]})";

// An independent check of the facts, in ASP: clingo refuses a world that puts a member of a strong
// exception in the default's room, or a given object elsewhere (stacks and the rule: rules.lp).
std::filesystem::path facts_checker(const std::filesystem::path& dir, const KbSpec& kb) {
  std::string program =
      ":- obs(in(X,R),1), strong_exception(D,E), default_room(D,R), member(X,E).\n"
      ":- given(X,R), not obs(in(X,R),1).\n";
  for (const KbObject& o : kb.objects) {
    if (o.room)
      program += "given(" + o.name + "," + kb.rooms[static_cast<size_t>(*o.room)] + ").\n";
  }
  return testing::write_file(dir / "facts.lp", program);
}

TEST(OwnKb, EveryWorldKeepsEveryFactTheKbStates) {
  const auto path =
      domain_with_kb("kb_facts", kFactsKb, "-holds(in(X,c),1) :- member(X,hammer).\n");
  const DomainConfig domain = load_domain(path);
  KbSpec checked = domain.kb;
  checked.programs.push_back(facts_checker(path.parent_path(), domain.kb));
  AnswerSetPriors checker(checked);
  TrialContext context(domain, 7);
  TrialSettings settings;
  settings.p_target_absent = 0.5;
  int given_known = 0, cookbook_targets = 0;
  for (uint64_t t = 0; t < 150; ++t) {
    const World w = context.run("asp_only", {}, t, settings).world;
    std::vector<Observation> facts;
    for (int o = 0; o < static_cast<int>(w.object_cell.size()); ++o) {
      if (w.in_world(o))
        facts.push_back({o, domain.map.room_of(w.object_cell[static_cast<size_t>(o)]), 1});
    }
    EXPECT_EQ(checker.conflict(facts), "") << "trial " << t;
    EXPECT_TRUE(w.in_world(domain.kb.find_object("book2")) &&
                w.in_world(domain.kb.find_object("cup1")));
    for (const char* given : {"book2", "cook2", "cup1", "hammer1"}) {
      const int o = domain.kb.find_object(given);
      EXPECT_NE(w.searched_object, o) << "trial " << t;
      given_known += std::count(w.known_objects.begin(), w.known_objects.end(), o) == 1;
    }
    cookbook_targets +=
        domain.primary_class_of(w.searched_object) == domain.kb.classes.find("cookbook");
  }
  EXPECT_EQ(given_known, 4 * 150);  // told at knowledge 0, in every trial
  EXPECT_GT(cookbook_targets, 10);
  // The checker can fail: a cookbook in room a, or book2 out of c, is refused.
  const int a = 0, b = 1, c = 2;
  const auto obj = [&](const char* n) { return domain.kb.find_object(n); };
  std::vector<Observation> good{
      {obj("book1"), a, 1}, {obj("book2"), c, 1}, {obj("cook1"), b, 1},   {obj("cook2"), c, 1},
      {obj("cook3"), b, 1}, {obj("cup1"), b, 1},  {obj("hammer1"), b, 1}, {obj("hammer2"), a, 1},
      {obj("cup2"), a, 1},  {obj("pen1"), a, 1},  {obj("pen2"), b, 1}};
  EXPECT_EQ(checker.conflict(good), "");
  std::vector<Observation> cookbook_in_a = good;
  cookbook_in_a[2].room = a;
  EXPECT_NE(checker.conflict(cookbook_in_a), "");
  std::vector<Observation> book2_moved = good;
  book2_moved[1].room = b;
  book2_moved[3].room = b;
  EXPECT_NE(checker.conflict(book2_moved), "");
}

// The paper KB's strong exception is world truth: in no world is a cookbook in the study, though
// the cookbooks' cluster leaves the kitchen one time in five.
TEST(OwnKb, ThePaperKbsCookbooksAreNeverInTheStudy) {
  for (const char* file : {"configs/domain_paper.json", "configs/domain_paper_independent.json"}) {
    const DomainConfig domain = load_domain(testing::source_dir() / file);
    const int cookbook = domain.kb.classes.find("cookbook"), study = domain.kb.find_room("study");
    const int kitchen = domain.kb.find_room("kitchen");
    int away = 0;
    for (uint64_t t = 0; t < 400; ++t) {
      const World w = generate_world(domain, 1, t, {});
      for (int o = 0; o < static_cast<int>(w.object_cell.size()); ++o) {
        if (!w.in_world(o) || domain.primary_class_of(o) != cookbook) continue;
        const int room = domain.map.room_of(w.object_cell[static_cast<size_t>(o)]);
        EXPECT_NE(room, study) << file << " trial " << t;
        away += room != kitchen;
      }
    }
    // 400 trials x 5 cookbooks, each away from the kitchen with about 0.2 (+0.05): far above 100.
    EXPECT_GT(away, 200) << file;
  }
}

// Facts that contradict each other: refused when the domain loads, naming the objects.
TEST(OwnKb, ContradictoryFactsAreRefusedNamingThem) {
  const std::string head = R"({"rooms": ["a", "b", "c"],
    "classes": {"object": null, "book": "object", "cookbook": "book", "cup": "object", "mug": "cup",
                "ware": "object", "pan": "ware"},
    "defaults": [{"class": "book", "room": "a", "strong_exceptions": ["cookbook"]},
                 {"class": "cup", "room": "b", "strong_exceptions": ["mug"]},
                 {"class": "ware", "room": "c", "strong_exceptions": ["pan"]}],
    "programs": ["rule.lp"], "objects": )";
  const std::vector<std::tuple<std::string, std::string, std::string>> cases{
      {R"([{"name": "s", "class": "book", "room": "a"}, {"name": "t", "class": "book", "on": "s", "room": "b"}])",
       "", "s and t stand in one stack (\"on\"), but the KB puts s in the a and t in the b"},
      {R"([{"name": "k", "class": "cookbook", "room": "a"}])", "",
       "the KB puts k in the a, but the default for book has a strong exception: no cookbook is in "
       "the a"},
      {R"([{"name": "s", "class": "book"}, {"name": "k", "class": "cookbook", "on": "s"},
           {"name": "u", "class": "mug", "on": "k"}, {"name": "w", "class": "pan", "on": "u"}])",
       "", "no room is left for s and what stands on it"},
      {R"([{"name": "s", "class": "book", "room": "b"}])", "-holds(in(s,b),1).\n",
       "the rooms the KB gives break its rules"}};
  for (const auto& [objects, rule, expected] : cases) {
    const auto path = domain_with_kb("contradiction", head + objects + "}", rule);
    try {
      load_domain(path);
      ADD_FAILURE() << "expected an InputError for " << objects;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  }
}

// A class with an object the KB places is never absent, and the robot knows that object's room.
TEST(OwnKb, AClassWithAGivenObjectIsNeverAbsent) {
  const DomainConfig domain = load_domain(domain_with_kb("never_absent", kFactsKb));
  WorldOptions options;
  options.p_target_absent = 1.0;
  options.target_classes = {domain.kb.classes.find("book"), domain.kb.classes.find("pen")};
  int kept = 0, absent = 0;
  for (uint64_t t = 0; t < 60; ++t) {
    const World w = generate_world(domain, 3, t, options);
    // book2 stands in c, and cook2 on it; no pen's room is given.
    if (domain.primary_class_of(w.searched_object) == domain.kb.classes.find("pen")) {
      absent += !w.target_present();
      EXPECT_FALSE(w.target_present()) << "trial " << t;
    } else {
      kept += w.target_present();
      EXPECT_TRUE(w.target_present()) << "trial " << t;
    }
  }
  EXPECT_GT(kept, 10);
  EXPECT_GT(absent, 10);
}

}  // namespace
}  // namespace aspomdp
