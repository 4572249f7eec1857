// Bad knowledge-base files: each is refused with one line naming the file and the entry.
#include <gtest/gtest.h>

#include "core/base/text.hpp"
#include "core/kb/asp.hpp"
#include "core/kb/kb_spec.hpp"
#include "tests/test_support.hpp"

namespace aspomdp {
namespace {

std::string error_of(const std::string& json) {
  try {
    testing::kb_from_json(json);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

const std::string kGood = R"({"rooms": ["bedroom", "study"],
  "classes": {"object": null, "book": "object", "cookbook": "book"},
  "defaults": [{"class": "book", "room": "study", "weak_exceptions": ["cookbook"]}],
  "objects": [{"name": "prml", "class": "book", "room": "study"}, {"name": "spices", "class": "cookbook"}]})";

std::string with(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(KbInput, GoodFileParses) {
  const KbSpec kb = testing::kb_from_json(kGood);
  EXPECT_EQ(kb.rooms.size(), 2u);
  EXPECT_EQ(kb.classes.size(), 3u);
  EXPECT_EQ(kb.objects.size(), 2u);
  EXPECT_EQ(kb.objects[1].room, std::nullopt);
  EXPECT_EQ(kb.classes.name(kb.classes.root()), "object");
  EXPECT_EQ(kb.steps, 2);
}

TEST(KbInput, MalformedJsonNamesLineAndColumn) {
  const std::string message = error_of("{\"rooms\": [\"a\",\n  \"b\" \"c\"]}");
  EXPECT_EQ(message.rfind("test.json:2:", 0), 0u) << message;
  EXPECT_NE(message.find("malformed JSON"), std::string::npos) << message;
}

TEST(KbInput, UnknownClassSuggestsTheNearest) {
  EXPECT_EQ(error_of(with(kGood, R"("class": "cookbook"})", R"("class": "cokbook"})")),
            "test.json: objects[1] \"spices\".class: unknown class \"cokbook\" (did you mean "
            "\"cookbook\"?)");
}

TEST(KbInput, UnknownRoom) {
  EXPECT_EQ(
      error_of(with(kGood, R"("room": "study"},)", R"("room": "studdy"},)")),
      "test.json: objects[0] \"prml\".room: unknown room \"studdy\" (did you mean \"study\"?)");
  EXPECT_EQ(error_of(with(kGood, R"("room": "study", "weak)", R"("room": "attic", "weak)")),
            "test.json: defaults[0].room: unknown room \"attic\"; the KB's rooms: bedroom, study");
}

TEST(KbInput, CycleInTheClassTree) {
  const std::string message = error_of(with(kGood, R"("book": "object")", R"("book": "cookbook")"));
  EXPECT_NE(message.find("test.json: classes: cycle in the class tree: "), std::string::npos)
      << message;
  EXPECT_NE(message.find("book -> cookbook -> book"), std::string::npos) << message;
}

TEST(KbInput, DuplicateObjectName) {
  EXPECT_EQ(error_of(with(kGood, R"("name": "spices")", R"("name": "prml")")),
            "test.json: objects[1] \"prml\": duplicate object name (first at objects[0])");
}

TEST(KbInput, MoreThanOneRoot) {
  EXPECT_NE(error_of(with(kGood, R"("book": "object")", R"("book": null)"))
                .find("exactly one root (a class with parent null), found 2: book, object"),
            std::string::npos);
}

TEST(KbInput, TheGroundingBudgetIsChecked) {
  EXPECT_EQ(testing::kb_from_json(
                R"({"rooms": ["r"], "classes": {"o": null}, "defaults": [], "objects": [],
      "grounding_seconds": 5, "grounding_megabytes": 300})")
                .grounding_megabytes,
            300);
  EXPECT_EQ(
      error_of(
          R"({"rooms": ["r"], "classes": {"o": null}, "defaults": [], "objects": [], "grounding_seconds": 0})"),
      "test.json: top level: \"grounding_seconds\" = 0 is outside [0.01, 1e+06]");
}

TEST(KbInput, OtherMistakes) {
  EXPECT_EQ(error_of(with(kGood, R"("defaults")", R"("defualts")")),
            "test.json: top level: unknown key \"defualts\" (did you mean \"defaults\"?); valid "
            "keys: rooms, classes, "
            "defaults, objects, steps, programs, include_outside, grounding_seconds, "
            "grounding_megabytes, description");
  EXPECT_EQ(error_of(with(kGood, R"(["cookbook"])", R"(["object"])")),
            "test.json: defaults[0]: weak_exceptions: \"object\" is not a subclass of \"book\"");
  EXPECT_EQ(error_of(with(kGood, R"("name": "prml")", R"("name": "Prml")")),
            "test.json: objects[0] \"Prml\": \"Prml\" is not a valid name (use a lowercase letter, "
            "then letters, digits or _)");
  EXPECT_EQ(error_of(with(kGood, R"("cookbook": "book")", R"("cookbook": "bok")")),
            "test.json: classes.cookbook: unknown parent class \"bok\" (did you mean \"book\"?)");
  EXPECT_EQ(error_of(R"({"rooms": [], "classes": {"object": null}, "objects": []})"),
            "test.json: top level: \"rooms\" is empty");
  EXPECT_EQ(error_of(with(kGood, R"("name": "spices", "class": "cookbook")",
                          R"("name": "spices", "class": "cookbook", "on": "shelf")")),
            "test.json: objects[1] \"spices\".on: unknown object \"shelf\"");
}

// "on" chains must end: a cycle of any length is refused when the KB is read, so that
// `prior`, `answer-set`, `trial` and `run` all refuse it alike, and nothing loops on it.
TEST(KbInput, ObjectsStandingOnEachOtherInACycle) {
  const std::string three = R"({"rooms": ["a"], "classes": {"object": null},
    "objects": [{"name": "x", "class": "object", "on": "y"}, {"name": "y", "class": "object", "on": "z"},
                {"name": "z", "class": "object", "on": "x"}, {"name": "w", "class": "object", "on": "x"}]})";
  EXPECT_EQ(error_of(three),
            "test.json: objects stand on each other in a cycle (x on y on z on x): an \"on\" "
            "chain must end on an object that stands on nothing");
  const auto kb = [](const std::string& x_on, const std::string& y_on) {
    return R"({"rooms": ["a"], "classes": {"object": null}, "objects": [)"
           R"({"name": "x", "class": "object")" +
           x_on + R"(}, {"name": "y", "class": "object")" + y_on +
           R"(}, {"name": "z", "class": "object", "on": "y"}]})";
  };
  EXPECT_NE(error_of(kb(R"(, "on": "y")", R"(, "on": "z")")).find("(y on z on y)"),
            std::string::npos)
      << error_of(kb(R"(, "on": "y")", R"(, "on": "z")"));
  const std::string chain = kb(R"(, "on": "y")", "");  // x on y, z on y: no cycle
  EXPECT_EQ(error_of(chain), "(accepted)");
  EXPECT_EQ(testing::kb_from_json(chain).objects[0].on, 1);
}

TEST(KbInput, MissingFile) {
  try {
    load_kb("/nonexistent/kb.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/kb.json: cannot open file");
  }
}

TEST(KbInput, RequireClassForATarget) {
  const KbSpec kb = testing::kb_from_json(kGood);
  EXPECT_EQ(kb.require_class("cookbook", "--target"), kb.classes.find("cookbook"));
  try {
    kb.require_class("cookbok", "--target");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "test.json: --target: unknown class \"cookbok\" (did you mean \"cookbook\"?)");
  }
}

TEST(Text, EditDistanceAndSuggestions) {
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(did_you_mean("studdy", {"bedroom", "study"}), " (did you mean \"study\"?)");
  EXPECT_EQ(did_you_mean("garage", {"bedroom", "study"}), "");
  EXPECT_TRUE(is_asp_identifier("coffee_machine1"));
  EXPECT_FALSE(is_asp_identifier("coffee machine"));
  EXPECT_FALSE(is_asp_identifier("_x"));
  EXPECT_FALSE(is_asp_identifier("not"));
}

// "steps": 4294967298 once wrapped to 2; a folder given as a program was accepted.
TEST(KbInput, StepsAndProgramsAreCheckedNotCoerced) {
  const auto dir = testing::temp_dir("kb_steps_programs");
  std::filesystem::create_directories(dir / "folder.lp");
  auto error = [&](const std::string& extra) {
    try {
      testing::kb_from_json(
          R"({"rooms": ["a"], "classes": {"object": null}, "objects": [], )" + extra + "}", dir);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_NE(error(R"("steps": 4294967298)").find("\"steps\" must be an integer in 1..100"),
            std::string::npos);
  EXPECT_NE(error(R"("programs": ["folder.lp"])").find("not a regular file"), std::string::npos);
}

}  // namespace
}  // namespace aspomdp
