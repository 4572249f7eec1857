// The simulated world and whole trials.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "core/base/random.hpp"
#include "core/scene/metareasoning.hpp"
#include "experiments/trial_runner.hpp"
#include "sim/domain.hpp"
#include "sim/world.hpp"
#include "tests/test_support.hpp"

namespace aspomdp {
namespace {

const DomainConfig& paper_domain() {
  static const DomainConfig d = load_domain(testing::source_dir() / "configs/domain_paper.json");
  return d;
}

TEST(Domain, PaperDomainLoads) {
  const DomainConfig& d = paper_domain();
  EXPECT_EQ(d.map.cells(), 100);
  EXPECT_EQ(d.kb.objects.size(), 50u);
  EXPECT_EQ(d.world.operators.size(), 3u);
  // The world's default rooms come from the KB's defaults: cookbooks are the exception to
  // "books are in the study" and have their own default, the kitchen.
  const int cookbook = d.kb.find_object("cookbook1"), textbook = d.kb.find_object("textbook1");
  EXPECT_EQ(d.kb.rooms[static_cast<size_t>(d.world.default_room[static_cast<size_t>(cookbook)])],
            "kitchen");
  EXPECT_EQ(d.kb.rooms[static_cast<size_t>(d.world.default_room[static_cast<size_t>(textbook)])],
            "study");
}

TEST(World, SameSeedSameWorldAndNestedKnowledge) {
  const DomainConfig& d = paper_domain();
  const World a =
      generate_world(d, 42, 7, {.knowledge = 0.4, .p_target_absent = 0, .start_cell = -1});
  const World b =
      generate_world(d, 42, 7, {.knowledge = 0.4, .p_target_absent = 0, .start_cell = -1});
  EXPECT_EQ(a.object_cell, b.object_cell);
  EXPECT_EQ(a.target, b.target);
  EXPECT_EQ(a.start_cell, b.start_cell);
  EXPECT_EQ(a.known_objects, b.known_objects);
  EXPECT_EQ(a.known_objects.size(), 20u);  // round(0.4 * 49)
  const World more =
      generate_world(d, 42, 7, {.knowledge = 0.8, .p_target_absent = 0, .start_cell = -1});
  EXPECT_EQ(more.object_cell, a.object_cell);  // knowledge does not change the world
  for (size_t i = 0; i < a.known_objects.size(); ++i)
    EXPECT_EQ(more.known_objects[i], a.known_objects[i]);
  for (int o : a.known_objects) EXPECT_NE(o, a.target);
  EXPECT_NE(generate_world(d, 43, 7, {}).object_cell, a.object_cell);
}

// Placement: P(object in its default room) = p_default = 0.8. Over 400 worlds x 50 objects
// (n = 20000, sigma = sqrt(0.8 * 0.2 / n) = 0.0028) the fraction lies within 4 sigma.
// A target class stands for its subclasses: "book" draws textbooks and cookbooks.
// Users' values are checked by the parameter table; a C++ caller's are refused here, before
// the known objects are counted past the end of their list.
TEST(World, KnowledgeOutsideZeroToOneIsRefused) {
  const DomainConfig& d = paper_domain();
  for (const double k : {-0.1, 1.5, std::nan("")}) {
    EXPECT_THROW(generate_world(d, 1, 0, {.knowledge = k}), std::invalid_argument) << k;
    EXPECT_THROW(generate_world(d, 1, 0, {.p_target_absent = k}), std::invalid_argument) << k;
  }
  EXPECT_NO_THROW(generate_world(d, 1, 0, {.knowledge = 1, .p_target_absent = 1}));
}

TEST(World, TargetClassIncludesItsSubclasses) {
  const DomainConfig& d = paper_domain();
  const int book = d.kb.classes.find("book");
  std::set<std::string> drawn;
  for (uint64_t t = 0; t < 40; ++t) {
    const World w = generate_world(
        d, 8, t,
        {.knowledge = 0.4, .p_target_absent = 0, .start_cell = -1, .target_classes = {book}});
    drawn.insert(d.kb.classes.name(w.target_class));
  }
  EXPECT_EQ(drawn, (std::set<std::string>{"cookbook", "textbook"}));
}

// Independent placement: P(object in its default room) = p_default = 0.8. Over 400 worlds x
// the objects with a default room (n ~ 18000, sigma = sqrt(0.8 * 0.2 / n) = 0.003) the
// fraction lies within 4 sigma.
TEST(World, IndependentObjectsAreInTheirDefaultRoomWithPDefault) {
  DomainConfig d = paper_domain();
  d.world.placement = Placement::independent;
  int home = 0, n = 0;
  for (uint64_t t = 0; t < 400; ++t) {
    const World w = generate_world(d, 1, t, {});
    for (size_t o = 0; o < w.object_cell.size(); ++o) {
      if (d.world.default_room[o] < 0) continue;
      ++n;
      home += d.map.room_of(w.object_cell[o]) == d.world.default_room[o];
    }
  }
  const double fraction = static_cast<double>(home) / n, sigma = std::sqrt(0.8 * 0.2 / n);
  EXPECT_NEAR(fraction, 0.8, 4 * sigma);
}

// Clustered placement, against its closed forms (R = 4 rooms, p_d = 0.8, p_c = 0.95):
//   P(an instance in its default room) = p_d p_c + (1 - p_d)(1 - p_c)/(R - 1) = 0.76333;
//   P(two instances of one class share a room) = p_c^2 + (1 - p_c)^2/(R - 1) = 0.90333.
// 1000 worlds: ~45000 instances with a default room, ~100000 pairs (not independent within a
// world, so the pair bound uses the number of worlds x classes, 10000, as n: sigma <= 0.003).
TEST(World, ClusteredInstancesShareTheirClassRoom) {
  const DomainConfig& d = paper_domain();
  ASSERT_EQ(d.world.placement, Placement::clustered);
  const double pd = d.world.p_default, pc = d.world.p_cluster, rooms = d.map.rooms();
  int home = 0, n = 0, shared = 0, pairs = 0;
  for (uint64_t t = 0; t < 1000; ++t) {
    const World w = generate_world(d, 2, t, {});
    for (size_t o = 0; o < w.object_cell.size(); ++o) {
      const int room = d.map.room_of(w.object_cell[o]);
      if (d.world.default_room[o] >= 0) {
        ++n;
        home += room == d.world.default_room[o];
      }
      for (size_t p = o + 1; p < w.object_cell.size(); ++p) {
        if (d.primary_class_of(static_cast<int>(p)) != d.primary_class_of(static_cast<int>(o)))
          continue;
        ++pairs;
        shared += d.map.room_of(w.object_cell[p]) == room;
      }
    }
  }
  const double p_home = pd * pc + (1 - pd) * (1 - pc) / (rooms - 1);
  EXPECT_NEAR(static_cast<double>(home) / n, p_home, 4 * std::sqrt(p_home * (1 - p_home) / n));
  const double p_pair = pc * pc + (1 - pc) * (1 - pc) / (rooms - 1);
  EXPECT_NEAR(static_cast<double>(shared) / pairs, p_pair,
              4 * std::sqrt(p_pair * (1 - p_pair) / 10000));
}

TEST(World, AbsentTargetsAtTheRequestedRate) {
  const DomainConfig& d = paper_domain();
  int absent = 0;
  const int n = 2000;
  for (int t = 0; t < n; ++t)
    absent += !generate_world(d, 5, static_cast<uint64_t>(t),
                              {.knowledge = 0, .p_target_absent = 0.5, .start_cell = -1})
                   .target_present();
  EXPECT_NEAR(static_cast<double>(absent) / n, 0.5, 4 * std::sqrt(0.25 / n));
}

// "Absent" means the class is absent: no instance of the target's class is in the world, and
// the robot is told only about objects that are.
TEST(World, AnAbsentTargetTakesItsWholeClassAway) {
  const DomainConfig& d = paper_domain();
  int absent = 0;
  for (uint64_t t = 0; t < 200; ++t) {
    const World w =
        generate_world(d, 6, t, {.knowledge = 1.0, .p_target_absent = 0.5, .start_cell = -1});
    int siblings_here = 0;
    for (size_t o = 0; o < w.object_cell.size(); ++o) {
      if (static_cast<int>(o) != w.searched_object &&
          d.primary_class_of(static_cast<int>(o)) == w.target_class) {
        siblings_here += w.in_world(static_cast<int>(o));
      }
    }
    for (int o : w.known_objects) EXPECT_TRUE(w.in_world(o));
    if (w.target_present()) {
      EXPECT_GT(siblings_here, 0);
      EXPECT_EQ(w.known_objects.size(),
                w.object_cell.size() - 1);  // all knowledge: every other object
      continue;
    }
    ++absent;
    EXPECT_FALSE(w.in_world(w.searched_object));
    EXPECT_EQ(siblings_here, 0) << "trial " << t;
  }
  EXPECT_GT(absent, 60);
}

// The history model (§III-D): the robot's beta after its history, (a + found, b + n - found),
// is the posterior of the process that drew the world, so among trials with `found` = k the
// class exists at the rate (a + k) / (a + b + n). Checked per k over 40000 trials (n = 6,
// Beta(1, 1)): each bucket holds ~5700 trials, sigma <= 0.0066, bound 4 sigma; and the mean of
// the posterior means equals the overall presence rate.
TEST(World, TheHistoryBetaIsThePosteriorOfTheWorldsExistence) {
  const DomainConfig& d = paper_domain();
  const BetaPrior hyper = d.world.existence_hyper_prior;
  const int n = 6, trials = 40000;
  std::vector<int> count(n + 1), present(n + 1);
  double mean_posterior = 0;
  int total_present = 0;
  for (int t = 0; t < trials; ++t) {
    WorldOptions options;
    options.history_domains = n;
    const World w = generate_world(d, 11, static_cast<uint64_t>(t), options);
    ASSERT_EQ(w.history.searches, n);
    ++count[static_cast<size_t>(w.history.found)];
    present[static_cast<size_t>(w.history.found)] += w.target_present();
    total_present += w.target_present();
    mean_posterior += (hyper.alpha + w.history.found) / (hyper.alpha + hyper.beta + n);
  }
  for (int k = 0; k <= n; ++k) {
    const double expected = (hyper.alpha + k) / (hyper.alpha + hyper.beta + n);
    const auto m = static_cast<double>(count[static_cast<size_t>(k)]);
    ASSERT_GT(m, 1000) << "found = " << k;
    EXPECT_NEAR(present[static_cast<size_t>(k)] / m, expected,
                4 * std::sqrt(expected * (1 - expected) / m))
        << "found = " << k;
  }
  EXPECT_NEAR(mean_posterior / trials, static_cast<double>(total_present) / trials,
              4 * std::sqrt(0.25 / trials));
}

// presence_rate -1 is the history model as it always was: the class exists here when the
// existence stream's draw after the record falls below the record's own rate. Rebuilt here from
// the stream, in the order sim/world.cpp's class_exists draws it, over 2000 trials.
TEST(World, PresenceRateOffDrawsThePresenceFromTheHistorysRate) {
  const DomainConfig& d = paper_domain();
  const int n = 6;
  for (uint64_t t = 0; t < 2000; ++t) {
    WorldOptions options;
    options.history_domains = n;
    const World w = generate_world(d, 11, t, options);
    Rng existence(11, t, Stream::existence);
    const double rate = sample_beta(d.world.existence_hyper_prior, existence);
    int found = 0;
    for (int k = 0; k < n; ++k) found += existence.bernoulli(rate);
    const bool exists = existence.bernoulli(rate) ||
                        d.world.kb_facts.never_absent[static_cast<size_t>(w.target_class)];
    ASSERT_EQ(w.history.rate, rate) << "trial " << t;
    ASSERT_EQ(w.history.found, found) << "trial " << t;
    ASSERT_EQ(w.target_present(), exists) << "trial " << t;
  }
}

// presence_rate fixes the world's presence whatever the rate the record came from, and changes
// nothing else the trial draws: the record (what the robot's beta is made of), the target, the
// start and the placement are those of presence_rate -1. Over 20000 trials each: the share
// present has sigma = sqrt(p (1 - p) / 20000) <= 0.0036, bound 4 sigma; split by the record's
// `found` (buckets of ~2900, sigma <= 0.0093, bound 4 sigma) it does not follow the record,
// where with -1 it rises from 1/8 to 7/8 (the test above). Targets of a class the KB's given
// rooms keep in every world are left out of the shares (none in the paper's domain).
TEST(World, PresenceRateFixesThePresenceAndLeavesTheRecord) {
  const DomainConfig& d = paper_domain();
  const int n = 6, trials = 20000;
  for (double p : {0.5, 0.2}) {
    SCOPED_TRACE(p);
    std::vector<int> count(n + 1), present(n + 1);
    int total = 0, total_present = 0, differs = 0;
    for (int t = 0; t < trials; ++t) {
      WorldOptions matched;
      matched.knowledge = 0.4;
      matched.history_domains = n;
      WorldOptions fixed = matched;
      fixed.presence_rate = p;
      const World a = generate_world(d, 11, static_cast<uint64_t>(t), matched);
      const World b = generate_world(d, 11, static_cast<uint64_t>(t), fixed);
      ASSERT_EQ(b.history.searches, a.history.searches);
      ASSERT_EQ(b.history.found, a.history.found);
      ASSERT_EQ(b.history.rate, a.history.rate);
      ASSERT_EQ(b.searched_object, a.searched_object);
      ASSERT_EQ(b.target_class, a.target_class);
      ASSERT_EQ(b.start_cell, a.start_cell);
      differs += a.target_present() != b.target_present();
      if (a.target_present() == b.target_present()) ASSERT_EQ(b.object_cell, a.object_cell);
      if (d.world.kb_facts.never_absent[static_cast<size_t>(b.target_class)]) continue;
      ++total;
      total_present += b.target_present();
      ++count[static_cast<size_t>(b.history.found)];
      present[static_cast<size_t>(b.history.found)] += b.target_present();
    }
    ASSERT_GT(total, trials * 9 / 10);
    EXPECT_NEAR(static_cast<double>(total_present) / total, p, 4 * std::sqrt(p * (1 - p) / total));
    EXPECT_GT(differs, trials / 10);  // the two worlds do differ, often
    for (int k = 0; k <= n; ++k) {
      const auto m = static_cast<double>(count[static_cast<size_t>(k)]);
      ASSERT_GT(m, 1000) << "found = " << k;
      EXPECT_NEAR(present[static_cast<size_t>(k)] / m, p, 4 * std::sqrt(p * (1 - p) / m))
          << "found = " << k;
    }
  }
}

// An object standing on another shares its cell in every world, both placements.
TEST(World, AnObjectOnAnotherSharesItsCell) {
  const auto dir = testing::temp_dir("on_domain");
  nlohmann::json domain = nlohmann::json::parse(R"({
    "kb": {"rooms": ["a", "b", "c"], "classes": {"object": null, "pillow": "object", "sofa": "object"},
           "defaults": [{"class": "sofa", "room": "a"}],
           "objects": [{"name": "sofa1", "class": "sofa"}, {"name": "pillow1", "class": "pillow", "on": "sofa1"},
                       {"name": "pillow2", "class": "pillow", "on": "pillow1"}, {"name": "pillow3", "class": "pillow"}]},
    "map": {"rooms": [{"name": "a", "x": 0, "y": 0, "width": 3, "height": 3},
                      {"name": "b", "x": 3, "y": 0, "width": 3, "height": 3},
                      {"name": "c", "x": 6, "y": 0, "width": 3, "height": 3}],
            "doors": [[2, 1, 3, 1], [5, 1, 6, 1]]},
    "sensor": {"operators": [{"name": "o", "time": 0.1, "confusion": {"default": [[0.9, 0.1], [0.1, 0.9]]}}]}
  })");
  for (const char* placement : {"clustered", "independent"}) {
    domain["placement"] = placement;
    testing::write_file(dir / "domain.json", domain.dump());
    const DomainConfig d = load_domain(dir / "domain.json");
    int pillow_apart = 0;
    for (uint64_t t = 0; t < 300; ++t) {
      const World w = generate_world(d, 4, t, {});
      EXPECT_EQ(w.object_cell[1], w.object_cell[0]) << placement << " trial " << t;
      EXPECT_EQ(w.object_cell[2], w.object_cell[0]) << placement << " trial " << t;
      pillow_apart += w.object_cell[3] != w.object_cell[0];
    }
    EXPECT_GT(pillow_apart, 200) << placement;  // a pillow on nothing is placed on its own
  }
}

std::filesystem::path perfect_domain() {
  const auto dir = testing::temp_dir("perfect_domain");
  nlohmann::json domain = nlohmann::json::parse(R"({
    "kb": {"rooms": ["a", "b"], "classes": {"object": null, "mug": "object", "pen": "object"},
           "objects": [{"name": "mug1", "class": "mug"}, {"name": "pen1", "class": "pen"}]},
    "map": {"rooms": [{"name": "a", "x": 0, "y": 0, "width": 4, "height": 4},
                      {"name": "b", "x": 4, "y": 0, "width": 4, "height": 4}],
            "doors": [[3, 1, 4, 1]]},
    "camera": {"edge": 1.0, "diagonal": 1.0},
    "sensor": {"operators": [{"name": "oracle", "time": 0.1,
                              "confusion": {"default": [[1.0, 0.0], [0.0, 1.0]]}}]},
    "search": {"calibration_scenes": 200, "time_limit": 500}
  })");
  testing::write_file(dir / "domain.json", domain.dump());
  return dir / "domain.json";
}

// A perfect sensor that sees its whole field of view: the robot must localise the target
// exactly, whatever the start.
TEST(Trial, PerfectSensorFindsTheTarget) {
  const DomainConfig d = load_domain(perfect_domain());
  TrialContext context(d, 3);
  for (uint64_t t = 0; t < 20; ++t) {
    const TrialRecord r = context.run("pomdp_only", {}, t, {});
    EXPECT_EQ(r.result.terminated_by, Termination::claimed) << "trial " << t;
    EXPECT_EQ(r.result.reported_cell, r.result.true_cell) << "trial " << t;
    EXPECT_DOUBLE_EQ(r.result.accuracy, 1.0);
  }
  // Calibration learns the perfect rates (add-one smoothed: (n + 1)/(n + 2) and 1/(n + 2)).
  const Calibration& c = context.calibration(d.primary_class_of(0));
  EXPECT_NEAR(c.model.true_positive, 201.0 / 202.0, 1e-12);
  EXPECT_NEAR(c.model.false_positive, 1.0 / 202.0, 1e-12);
}

TEST(Trial, SameSeedSameResult) {
  const DomainConfig& d = paper_domain();
  for (const char* name : {"pomdp_only", "asp_pomdp", "heuristic"}) {
    TrialContext a(d, 11), b(d, 11);
    for (uint64_t t = 0; t < 5; ++t) {
      const TrialResult x = a.run(name, {}, t, {0.4}).result;
      const TrialResult y = b.run(name, {}, t, {0.4}).result;
      EXPECT_EQ(x.reported_cell, y.reported_cell);
      EXPECT_EQ(x.time, y.time);
      EXPECT_EQ(x.events, y.events);
    }
  }
}

// Running out of time reports "not found" (§III-B): right for an absent target, and a present
// one is scored at the belief's mode. 15 time units are too few to search 100 cells.
TEST(Trial, TimeLimitScoresAbsentTargetsAsNotFound) {
  const DomainConfig& d = paper_domain();
  TrialContext context(d, 3);
  int timed_out = 0;  // present targets whose search the limit ended: the second half's cases
  for (uint64_t t = 0; t < 5; ++t) {
    TrialSettings absent;
    absent.p_target_absent = 1.0;
    absent.time_limit = 15;
    const TrialResult r = context.run("asp_pomdp", {}, t, absent).result;
    ASSERT_FALSE(r.target_present);
    EXPECT_EQ(r.terminated_by, Termination::time_limit);
    EXPECT_EQ(r.accuracy, 1.0);
    EXPECT_EQ(r.error_cells, 0.0);

    TrialSettings present;
    present.time_limit = 15;
    const TrialResult q = context.run("pomdp_only", {}, t, present).result;
    if (q.terminated_by != Termination::time_limit) continue;
    ++timed_out;
    EXPECT_GE(q.reported_cell, 0);
    EXPECT_NEAR(q.accuracy, std::exp(-q.error_cells * q.error_cells / 2), 1e-12);
  }
  // Limit 15 is too short for any of the 5 present searches: every one is checked.
  EXPECT_EQ(timed_out, 5);
}

// Table I's heuristic baseline without the KB: its room belief is uniform whatever is known,
// while the default heuristic starts from the answer-set prior.
TEST(Trial, HeuristicWithoutTheKbStartsUniform) {
  const DomainConfig& d = paper_domain();
  TrialContext context(d, 4);
  const TrialRecord plain = context.run("heuristic", {{"prior", "uniform"}}, 0, {1.0});
  for (double p : plain.room_prior) EXPECT_DOUBLE_EQ(p, 0.25);
  const TrialRecord informed = context.run("heuristic", {}, 0, {1.0});
  EXPECT_GT(*std::max_element(informed.room_prior.begin(), informed.room_prior.end()), 0.4);
}

// Knowledge helps: over 60 paired trials at full knowledge, the KB prior finds targets in
// less time on average than the uniform prior (a qualitative claim of Fig. 5 that holds by a
// wide margin in this domain; the paired difference is far beyond its standard error).
TEST(Trial, KnowledgeShortensTheSearch) {
  const DomainConfig& d = paper_domain();
  TrialContext context(d, 2);
  double with = 0, without = 0;
  for (uint64_t t = 0; t < 60; ++t) {
    with += context.run("asp_pomdp", {}, t, {1.0}).result.time;
    without += context.run("pomdp_only", {}, t, {1.0}).result.time;
  }
  EXPECT_LT(with, 0.8 * without) << "asp_pomdp " << with / 60 << " vs pomdp_only " << without / 60;
}

std::string domain_error(const std::string& from, const std::string& to) {
  std::string text = testing::source_dir().string() + "/configs/domain_paper.json";
  std::ifstream in(text);
  std::string json((std::istreambuf_iterator<char>(in)), {});
  const size_t at = json.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  json.replace(at, from.size(), to);
  const auto dir = testing::temp_dir("bad_domain");
  std::filesystem::copy_file(testing::source_dir() / "configs/kb_paper.json",
                             dir / "kb_paper.json");
  testing::write_file(dir / "domain.json", json);
  try {
    load_domain(dir / "domain.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(Domain, BadDomainsNameFileAndField) {
  const std::string disconnected = domain_error("[9, 2, 10, 2],", "");
  EXPECT_NE(disconnected.find("domain.json: map: room \"kitchen\" cannot be reached"),
            std::string::npos)
      << disconnected;
  const std::string probability = domain_error("\"p_default\": 0.8", "\"p_default\": 1.3");
  EXPECT_NE(probability.find("domain.json: top level: \"p_default\" = 1.3 is outside [0, 1]"),
            std::string::npos)
      << probability;
  const std::string rows =
      domain_error("[[0.75, 0.25], [0.25, 0.75]]", "[[0.75, 0.3], [0.25, 0.75]]");
  EXPECT_NE(
      rows.find("domain.json: sensor.operators[0].confusion.default: row 0 sums to 1.05, not 1"),
      std::string::npos)
      << rows;
  const std::string entry =
      domain_error("[[0.8, 0.2], [0.15, 0.85]]", "[[1.2, -0.2], [0.15, 0.85]]");
  EXPECT_NE(entry.find("confusion.default: entry [0][0] = 1.2 is not a probability"),
            std::string::npos)
      << entry;
  const std::string room =
      domain_error("\"name\": \"kitchen\", \"x\": 10", "\"name\": \"kichen\", \"x\": 10");
  EXPECT_NE(room.find("map.rooms[2]: \"kichen\" but the KB's room 2 is \"kitchen\""),
            std::string::npos)
      << room;
  const std::string key = domain_error("\"move_time\"", "\"move_tme\"");
  EXPECT_NE(key.find("unknown key \"move_tme\" (did you mean \"move_time\"?)"), std::string::npos)
      << key;
  const std::string extra =
      domain_error(R"({"name": "livingroom", "x": 15, "y": 0, "width": 5, "height": 5})",
                   R"({"name": "livingroom", "x": 15, "y": 0, "width": 5, "height": 5},
                                            {"name": "attic", "x": 20, "y": 0, "width": 2, "height": 2})");
  EXPECT_NE(extra.find("map: has 5 rooms but the KB has 4; only the map has attic"),
            std::string::npos)
      << extra;
  // Two small rooms 200 000 cells apart asked for a 160 GB lookup grid.
  const std::string far = domain_error(R"("x": 15, "y": 0)", R"("x": 100000, "y": 100000)");
  EXPECT_NE(far.find("more than the 10^7 this map allows"), std::string::npos) << far;
}

// A confusion matrix given for a class above the primary ones ("book") is used for every
// target class below it that has none of its own: cookbook keeps its own, textbook takes book's.
TEST(Domain, AConfusionForAParentClassCoversItsSubclasses) {
  const std::string text = [] {
    std::ifstream in(testing::source_dir() / "configs/domain_paper.json");
    std::string json((std::istreambuf_iterator<char>(in)), {});
    const std::string from = R"("cookbook": [[0.65, 0.35], [0.3, 0.7]])";
    json.replace(json.find(from), from.size(), from + R"(, "book": [[0.6, 0.4], [0.2, 0.8]])");
    return json;
  }();
  const auto dir = testing::temp_dir("parent_confusion");
  std::filesystem::copy_file(testing::source_dir() / "configs/kb_paper.json",
                             dir / "kb_paper.json");
  testing::write_file(dir / "domain.json", text);
  const DomainConfig d = load_domain(dir / "domain.json");
  EXPECT_DOUBLE_EQ(d.low_level_for(d.kb.classes.find("textbook")).operators[0].p_yes_target, 0.6);
  EXPECT_DOUBLE_EQ(d.low_level_for(d.kb.classes.find("cookbook")).operators[0].p_yes_target, 0.65);
  EXPECT_DOUBLE_EQ(d.low_level_for(d.kb.classes.find("cup")).operators[0].p_yes_target, 0.75);
}

// "extends": a domain file in another folder starting from the paper domain. Its change (the
// placement) is merged in, the base's relative "kb" still finds kb_paper.json, and a cycle of
// files extending each other is refused.
// A domain with a KB of its own extends the paper's in a few lines: its operators merge by name
// (a class the KB lacks deleted with null, a new operator added), the rest kept.
TEST(Domain, OperatorsMergeByName) {
  const auto dir = testing::temp_dir("extends_operators");
  const std::string paper = (testing::source_dir() / "configs" / "domain_paper.json").string();
  testing::write_file(dir / "d.json", R"({"extends": ")" + paper + R"(",
    "sensor": {"operators": [{"name": "shape", "time": 0.3, "confusion": {"cup": null}},
                             {"name": "depth", "time": 0.4,
                              "confusion": {"default": [[0.9, 0.1], [0.1, 0.9]]}}]}})");
  const DomainConfig base = load_domain(paper);
  const DomainConfig d = load_domain(dir / "d.json");
  const auto& ops = d.world.operators;
  ASSERT_EQ(ops.size(), 4u);
  EXPECT_EQ(ops[0].name, "colour");
  EXPECT_EQ(ops[1].name, "shape");
  EXPECT_EQ(ops[2].name, "feature_matching");
  EXPECT_EQ(ops[3].name, "depth");
  EXPECT_DOUBLE_EQ(ops[1].time, 0.3);
  EXPECT_TRUE(ops[1].by_class.empty());  // "cup" deleted
  EXPECT_FALSE(base.world.operators[1].by_class.empty());
  EXPECT_EQ(ops[0].by_class.size(), base.world.operators[0].by_class.size());
  EXPECT_DOUBLE_EQ(ops[2].time, base.world.operators[2].time);
}

// The flat example writes the paper domain's values out (so its folder runs wherever it is
// copied): they must stay the paper's, less the class-specific confusions.
TEST(Domain, TheFlatExampleKeepsThePaperDomainsValues) {
  const DomainConfig base = load_domain(testing::source_dir() / "configs" / "domain_paper.json");
  const DomainConfig flat =
      load_domain(testing::source_dir() / "configs" / "examples" / "flat" / "domain_flat.json");
  ASSERT_EQ(flat.world.operators.size(), base.world.operators.size());
  for (size_t i = 0; i < base.world.operators.size(); ++i) {
    const OperatorSpec &f = flat.world.operators[i], &b = base.world.operators[i];
    EXPECT_EQ(f.name, b.name);
    EXPECT_DOUBLE_EQ(f.time, b.time);
    EXPECT_EQ(f.default_confusion, b.default_confusion) << f.name;
    EXPECT_TRUE(f.by_class.empty()) << f.name;
  }
  const WorldTruth &f = flat.world, &b = base.world;
  EXPECT_EQ(f.placement, b.placement);
  EXPECT_EQ(f.perception, b.perception);
  for (const auto& [x, y] : {std::pair{f.p_default, b.p_default},
                             {f.p_cluster, b.p_cluster},
                             {f.move_time, b.move_time},
                             {f.scene_time, b.scene_time},
                             {f.camera_radius, b.camera_radius},
                             {f.observation_noise_sigma, b.observation_noise_sigma},
                             {f.recognition.true_positive, b.recognition.true_positive},
                             {f.recognition.false_identity, b.recognition.false_identity}})
    EXPECT_DOUBLE_EQ(x, y);
  EXPECT_EQ(f.max_rois, b.max_rois);
  const LowLevelModel &fl = flat.robot.low_level, &bl = base.robot.low_level;
  EXPECT_EQ(nlohmann::json({fl.prior_target, fl.reward_correct, fl.reward_wrong, fl.time_cost,
                            fl.horizon, fl.grid_points}),
            nlohmann::json({bl.prior_target, bl.reward_correct, bl.reward_wrong, bl.time_cost,
                            bl.horizon, bl.grid_points}));
  const HighLevelModel &fh = flat.robot.high_level, &bh = base.robot.high_level;
  EXPECT_EQ(nlohmann::json({fh.max_rois, fh.prior_none, fh.reward_correct, fh.reward_wrong,
                            fh.time_cost, fh.horizon}),
            nlohmann::json({bh.max_rois, bh.prior_none, bh.reward_correct, bh.reward_wrong,
                            bh.time_cost, bh.horizon}));
  const SearchSettings &fs = flat.robot.search, &bs = base.robot.search;
  EXPECT_EQ(nlohmann::json({fs.tau_plus, fs.time_limit, fs.prior_epsilon, fs.accuracy_sigma,
                            fs.calibration_scenes}),
            nlohmann::json({bs.tau_plus, bs.time_limit, bs.prior_epsilon, bs.accuracy_sigma,
                            bs.calibration_scenes}));
}

TEST(Domain, AFileExtendsAnotherAsAMergePatch) {
  const auto dir = testing::temp_dir("extends") / "sub";
  std::filesystem::create_directories(dir);
  const auto base =
      std::filesystem::relative(testing::source_dir() / "configs/domain_paper.json", dir);
  testing::write_file(dir / "d.json",
                      R"({"extends": ")" + base.string() + R"(", "placement": "independent",
                                          "search": {"time_limit": 77}})");
  const DomainConfig d = load_domain(dir / "d.json");
  EXPECT_EQ(d.world.placement, Placement::independent);
  EXPECT_EQ(d.kb.objects.size(), 50u);
  EXPECT_DOUBLE_EQ(d.robot.search.time_limit, 77);
  EXPECT_DOUBLE_EQ(d.robot.search.tau_plus, 0.8);  // kept from the base's "search"
  testing::write_file(dir / "a.json", R"({"extends": "b.json"})");
  testing::write_file(dir / "b.json", R"({"extends": "a.json"})");
  try {
    load_domain(dir / "a.json");
    FAIL() << "a cycle was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("b.json: \"extends\": " + (dir / "a.json").string() +
                                         ": a cycle (" + (dir / "a.json").string() + " extends " +
                                         (dir / "b.json").string() + " extends "),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace aspomdp
