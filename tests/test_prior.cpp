// The answer-set prior of §III-C1, Eq. (2)-(5).
#include <gtest/gtest.h>

#include <cmath>

#include "core/agent/kb_prior.hpp"
#include "core/kb/knowledge_base.hpp"
#include "core/kb/prior.hpp"
#include "core/search/grid_map.hpp"
#include "tests/test_support.hpp"

namespace aspomdp {
namespace {

RoomPrior prior_for(const KbSpec& spec, const std::string& target, bool defaults = true,
                    double epsilon = 0.05) {
  MultiShotKnowledgeBase kb(spec);
  const asp::AnswerSet answer = kb.answer(initial_query(spec, defaults));
  return room_prior(spec.classes, count_objects_by_room(spec, answer), spec.classes.find(target),
                    epsilon);
}

// Golden: the paper's worked example (§III-C1, p. 702): alpha = [0.250, 1.141, 0.375] and
// b_KB = [0.142, 0.646, 0.212], printed to 3 decimals, hence the 5e-4 tolerance.
TEST(Prior, PaperFigure2Example) {
  const KbSpec spec = load_kb(testing::source_dir() / "configs/example_fig2.json");
  const RoomPrior p = prior_for(spec, "printer");
  ASSERT_EQ(spec.rooms, (std::vector<std::string>{"bedroom", "study", "kitchen"}));
  const std::vector<double> alpha = {0.250, 1.141, 0.375}, prior = {0.142, 0.646, 0.212};
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_NEAR(p.alpha[k], alpha[k], 5e-4) << spec.rooms[k];
    EXPECT_NEAR(p.prior[k], prior[k], 5e-4) << spec.rooms[k];
  }
  // Hand calculation of the study's alpha, all terms exact:
  // computer 1/3 + fax 1/3 + book (ln 3 + 1)/8 + magazine (ln 2 + 1)/8.
  EXPECT_NEAR(p.alpha[1], 2.0 / 3.0 + (std::log(3.0) + 1) / 8 + (std::log(2.0) + 1) / 8, 1e-12);
  // Epsilon mixture: (1 - 0.05) * prior + 0.05 / 3.
  for (size_t k = 0; k < 3; ++k) EXPECT_NEAR(p.prior_mixed[k], 0.95 * p.prior[k] + 0.05 / 3, 1e-12);
}

// A deeper, uneven tree. object -> {a, b}; a -> {a1, a2, a3}; a1 -> {x, y}; b -> {z}.
// Target x (under a1 under a).
const char* kDeep = R"({
  "rooms": ["r1", "r2", "r3"],
  "classes": {"object": null, "a": "object", "b": "object", "a1": "a", "a2": "a", "a3": "a",
              "x": "a1", "y": "a1", "z": "b"},
  "defaults": [%DEFAULTS%],
  "objects": [
    {"name": "x1", "class": "x", "room": "r1"}, {"name": "x2", "class": "x", "room": "r1"},
    {"name": "y1", "class": "y", "room": "r2"},
    {"name": "a2_1", "class": "a2", "room": "r2"},
    {"name": "z1", "class": "z", "room": "r3"}, {"name": "z2", "class": "z", "room": "r3"},
    {"name": "z3", "class": "z"},
    {"name": "x3", "class": "x"}]
})";

std::string deep(const std::string& defaults) {
  std::string text = kDeep;
  text.replace(text.find("%DEFAULTS%"), 10, defaults);
  return text;
}

TEST(Prior, DeepUnevenHierarchyByHand) {
  const KbSpec spec = testing::kb_from_json(deep(""));
  const RoomPrior p = prior_for(spec, "x");
  // r1: two x, LCA(x, x) = x, H = 1: ln 2 + 1.
  EXPECT_NEAR(p.alpha[0], std::log(2.0) + 1, 1e-12);
  // r2: y (LCA a1, path y -> a1: W = 2) = 1/2; a2 (LCA a, path a2 -> a: W = 3) = 1/3.
  EXPECT_NEAR(p.alpha[1], 0.5 + 1.0 / 3.0, 1e-12);
  // r3: two z, LCA object, path z -> b (1 child) -> object (2 children): (ln 2 + 1)/2.
  EXPECT_NEAR(p.alpha[2], (std::log(2.0) + 1) / 2, 1e-12);
  const double total = p.alpha[0] + p.alpha[1] + p.alpha[2];
  for (size_t k = 0; k < 3; ++k) EXPECT_NEAR(p.prior[k], p.alpha[k] / total, 1e-12);
}

// With "members of b are usually in r2", the unknown z3 is placed in r2 by the default and
// adds (ln 1 + 1)/2 = 1/2 there; without defaults nothing changes. x3 (the target's class,
// room unknown, no default for x) counts nowhere.
TEST(Prior, DefaultsAddSupport) {
  const KbSpec spec = testing::kb_from_json(deep(R"({"class": "b", "room": "r2"})"));
  const RoomPrior with = prior_for(spec, "x", true);
  const RoomPrior without = prior_for(spec, "x", false);
  EXPECT_NEAR(without.alpha[1], 0.5 + 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(with.alpha[1], 0.5 + 1.0 / 3.0 + 0.5, 1e-12);
  EXPECT_NEAR(with.alpha[0], without.alpha[0], 1e-12);
  // z1, z2 are known in r3: the default does not move them.
  EXPECT_NEAR(with.alpha[2], without.alpha[2], 1e-12);
}

// A default for the target's own class: the target-class instance with unknown room (x3) is
// placed in r3 and counts with the full weight of its class there: ln 1 + 1 = 1.
TEST(Prior, DefaultForTheTargetClass) {
  const KbSpec spec = testing::kb_from_json(deep(R"({"class": "x", "room": "r3"})"));
  const RoomPrior p = prior_for(spec, "x", true);
  EXPECT_NEAR(p.alpha[2], (std::log(2.0) + 1) / 2 + 1.0, 1e-12);
  // The trial's target must not vouch for itself: excluding x3 removes exactly that term.
  MultiShotKnowledgeBase kb(spec);
  const asp::AnswerSet answer = kb.answer(initial_query(spec));
  const RoomPrior excluded =
      room_prior(spec.classes, count_objects_by_room(spec, answer, 0, spec.find_object("x3")),
                 spec.classes.find("x"));
  EXPECT_NEAR(excluded.alpha[2], (std::log(2.0) + 1) / 2, 1e-12);
}

// Why knowing more of the other objects can lower the prior's accuracy (docs/kb-and-domain.md,
// "When knowledge helps the room prior"). Target plate1, the only plate; object ->
// {kitchenware, book, tool}, kitchenware -> {cup, plate}; "kitchenware is usually in r1"; book1
// is given in r3.
// A sibling class's instance counts (ln 1 + 1) / 2 (kitchenware has 2 children), book1
// (ln 1 + 1) / 3 (LCA object, 3 children), a plate ln 1 + 1 = 1 (Eq. 3, W_1 = 1).
std::string kitchen(bool second_plate) {
  return std::string(R"({"rooms": ["r1", "r2", "r3"],
    "classes": {"object": null, "kitchenware": "object", "cup": "kitchenware",
                "plate": "kitchenware", "book": "object", "tool": "object"},
    "defaults": [{"class": "kitchenware", "room": "r1"}],
    "objects": [{"name": "plate1", "class": "plate"}, {"name": "cup1", "class": "cup"},
                {"name": "book1", "class": "book", "room": "r3"})") +
         (second_plate ? R"(, {"name": "plate2", "class": "plate"})" : "") + "]}";
}

// What a trial computes for target plate1 when it is told `known`, besides book1's given room
// (a trial tells the robot the rooms the KB gives, sim/world.cpp).
RoomPrior trial_prior(const KbSpec& spec, std::vector<Observation> known) {
  known.push_back({spec.find_object("book1"), 2, 1});
  AnswerSetPriors priors(spec);
  const SearchTask task{.object = spec.find_object("plate1"),
                        .target_class = spec.classes.find("plate")};
  return priors.prior(known, true, task, 0.05).prior;
}

std::vector<double> trial_alpha(const KbSpec& spec, const std::vector<Observation>& known) {
  return trial_prior(spec, known).alpha;
}

void expect_alpha(const std::vector<double>& got, const std::vector<double>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (size_t k = 0; k < want.size(); ++k) EXPECT_NEAR(got[k], want[k], 1e-12) << "room " << k;
}

TEST(Prior, ASingleInstanceTargetsDefaultReachesItOnlyThroughItsRelatives) {
  const KbSpec spec = testing::kb_from_json(kitchen(false));
  const int cup1 = spec.find_object("cup1");
  // Nothing told: the default places cup1 in r1, and that sibling carries kitchenware's default
  // to the plate (the plate itself is the target and never counts for itself).
  const std::vector<double> untold = trial_alpha(spec, {});
  expect_alpha(untold, {0.5, 0.0, 1.0 / 3.0});
  const RoomPrior p = trial_prior(spec, {});
  EXPECT_NEAR(p.prior[0], 0.6, 1e-12);
  EXPECT_NEAR(p.prior_mixed[0], 0.95 * 0.6 + 0.05 / 3, 1e-12);
  // cup1 told in r2: the whole sibling term moves with it, and r2 becomes the most likely room,
  // whatever the plate's own default; a clustered world draws the plate's room without the cup's.
  expect_alpha(trial_alpha(spec, {{cup1, 1, 1}}), {0.0, 0.5, 1.0 / 3.0});
  // cup1 told in r1, where the default had put it: the prior is the untold one.
  expect_alpha(trial_alpha(spec, {{cup1, 0, 1}}), untold);
}

TEST(Prior, AToldInstanceOfTheTargetsOwnClassOutweighsASibling) {
  const KbSpec spec = testing::kb_from_json(kitchen(true));
  const int cup1 = spec.find_object("cup1"), plate2 = spec.find_object("plate2");
  // plate2 placed in r1 by the default: 1 + 1/2 there.
  expect_alpha(trial_alpha(spec, {}), {1.5, 0.0, 1.0 / 3.0});
  // The sibling told elsewhere no longer decides: r1 keeps 1 of 11/6.
  expect_alpha(trial_alpha(spec, {{cup1, 1, 1}}), {1.0, 0.5, 1.0 / 3.0});
  // The plate's own class told elsewhere does: the evidence a clustered world gives.
  expect_alpha(trial_alpha(spec, {{plate2, 1, 1}}), {0.5, 1.0, 1.0 / 3.0});
}

TEST(Prior, NoKnowledgeGivesTheUniformPrior) {
  const KbSpec spec = testing::kb_from_json(R"({"rooms": ["r1", "r2", "r3", "r4"],
      "classes": {"object": null, "a": "object"}, "objects": [{"name": "a1", "class": "a"}]})");
  const RoomPrior p = prior_for(spec, "a");
  for (size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(p.alpha[k], 0.0);
    EXPECT_DOUBLE_EQ(p.prior[k], 0.25);
    EXPECT_DOUBLE_EQ(p.prior_mixed[k], 0.25);
  }
}

// Eq. (3) directly: the dilution multiplies the child counts of every class above the primary
// class up to and including the LCA.
TEST(Prior, ClassSupportEquation3) {
  const KbSpec spec = testing::kb_from_json(deep(""));
  const ClassTree& t = spec.classes;
  EXPECT_EQ(class_support(t, t.find("x"), t.find("x"), 0), 0.0);  // Eq. (2)
  EXPECT_NEAR(class_support(t, t.find("x"), t.find("x"), 3), std::log(3.0) + 1, 1e-12);
  EXPECT_NEAR(class_support(t, t.find("y"), t.find("x"), 1), 1.0 / 2, 1e-12);
  EXPECT_NEAR(class_support(t, t.find("z"), t.find("x"), 1), 1.0 / (1 * 2), 1e-12);
  EXPECT_NEAR(class_support(t, t.find("x"), t.find("z"), 1), 1.0 / (2 * 3 * 2), 1e-12);
  // A target that is an inner class: LCA(x, a) = a.
  EXPECT_NEAR(class_support(t, t.find("x"), t.find("a"), 1), 1.0 / (2 * 3), 1e-12);
  EXPECT_NEAR(class_support(t, t.find("x"), t.find("x"), 1, 0.5), 0.5, 1e-12);  // xi
}

TEST(Prior, EpsilonOutsideTheUnitIntervalIsRejected) {
  const KbSpec spec = testing::kb_from_json(deep(""));
  RoomClassCounts counts(3, spec.classes.size());
  EXPECT_THROW(room_prior(spec.classes, counts, 0, 1.5), InputError);
  EXPECT_THROW(room_prior(spec.classes, counts, 0, -0.1), InputError);
}

// A class name the KB lacks is kNone from find(): it walked up from index -1 for ever.
TEST(Prior, AClassThatIsNotInTheKbIsRefusedNotAHang) {
  const KbSpec spec = testing::kb_from_json(deep(""));
  RoomClassCounts counts(3, spec.classes.size());
  const int missing = spec.classes.find("nosuchclass");
  ASSERT_EQ(missing, ClassTree::kNone);
  try {
    room_prior(spec.classes, counts, missing);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "room_prior: target: class index -1 is not a class of the KB (0.." +
                  std::to_string(spec.classes.size()) +
                  " - 1; find() returns kNone for a name the KB does not have)");
  }
  EXPECT_THROW(class_support(spec.classes, 0, missing, 1), InputError);
  EXPECT_THROW(class_support(spec.classes, static_cast<int>(spec.classes.size()), 0, 1),
               InputError);
  EXPECT_THROW(room_prior(spec.classes, RoomClassCounts(3, 1), 0), InputError);
  EXPECT_THROW(room_prior(spec.classes, counts, 0, 0.05, 1.0, {true}), InputError);
}

// The library's other entry points taking a class, room or object index refuse a bad one
// (operator[] on a vector read past its end before).
TEST(Prior, EveryIndexTakingFunctionRefusesABadIndex) {
  const KbSpec spec = testing::kb_from_json(deep(""));
  const ClassTree& classes = spec.classes;
  const int n = static_cast<int>(classes.size());
  for (int bad : {ClassTree::kNone, n, n + 1000}) {
    EXPECT_THROW(classes.name(bad), InputError) << bad;
    EXPECT_THROW(classes.parent(bad), InputError) << bad;
    EXPECT_THROW(classes.children(bad), InputError) << bad;
    EXPECT_THROW(classes.children_count(bad), InputError) << bad;
    EXPECT_THROW(classes.is_ancestor_or_self(0, bad), InputError) << bad;
  }
  EXPECT_EQ(classes.name(classes.root()), "object");
  const GridMap map({{"a", 0, 0, 2, 2}, {"b", 2, 0, 2, 2}}, {{1, 0, 2, 0}});
  for (int bad : {-1, 2}) {
    EXPECT_THROW(map.room(bad), InputError) << bad;
    EXPECT_THROW(map.cells_of_room(bad), InputError) << bad;
  }
  EXPECT_EQ(map.cells_of_room(1).size(), 4u);
  FreshKnowledgeBase reasoner(spec);
  const asp::AnswerSet answer = reasoner.answer({.observations = {}, .use_defaults = false});
  AnswerSetPriors priors(spec);
  for (int bad : {-1, static_cast<int>(spec.objects.size())}) {
    EXPECT_THROW(excluded_rooms(spec, answer, bad, true), InputError) << bad;
    EXPECT_THROW(priors.prior({}, true, {bad, 0}, 0.05), InputError) << bad;
    EXPECT_THROW(priors.places_observed_instance({}, {bad, 0}), InputError) << bad;
  }
  EXPECT_THROW(priors.prior({}, true, {0, ClassTree::kNone}, 0.05), InputError);
  EXPECT_THROW(priors.places_observed_instance({}, {0, n}), InputError);
  EXPECT_EQ(priors.prior({}, true, {0, 0}, 0.05).prior.prior.size(), 3u);
}

}  // namespace
}  // namespace aspomdp
