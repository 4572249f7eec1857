// The behaviours of the paper's §III-A, each checked against real clingo, on both the
// reference (fresh control) and the multi-shot knowledge base.
#include <gtest/gtest.h>

#include <functional>
#include <memory>

#include "core/kb/knowledge_base.hpp"
#include "tests/test_support.hpp"

namespace aspomdp {
namespace {

using Factory = std::function<std::unique_ptr<KnowledgeBase>(KbSpec)>;

class KbBehaviour : public ::testing::TestWithParam<std::string> {
 protected:
  std::unique_ptr<KnowledgeBase> make(const std::string& json,
                                      const std::filesystem::path& base = {}) {
    KbSpec spec = testing::kb_from_json(json, base);
    if (GetParam() == "fresh") return std::make_unique<FreshKnowledgeBase>(std::move(spec));
    return std::make_unique<MultiShotKnowledgeBase>(std::move(spec));
  }
  static Observation obs(const KnowledgeBase& kb, const std::string& object,
                         const std::string& room, int step) {
    return {kb.spec().find_object(object), kb.spec().find_room(room), step};
  }
};

// No literal about `object`'s room at all: neither in(object,R) nor -in(object,R).
bool makes_no_claim_about(const asp::AnswerSet& answer, const std::string& object) {
  for (const std::string& atom : answer.to_strings()) {
    if (atom.find("in(" + object + ",") != std::string::npos) return false;
  }
  return true;
}

const char* kBooks = R"({
  "rooms": ["bedroom", "study", "kitchen"],
  "classes": {"object": null, "book": "object", "textbook": "book", "cookbook": "book"},
  "defaults": [%DEFAULTS%],
  "objects": [{"name": "prml", "class": "textbook"}, {"name": "spices", "class": "cookbook"}%MORE%]
})";

std::string books(const std::string& defaults, const std::string& more = "") {
  std::string text = kBooks;
  text.replace(text.find("%DEFAULTS%"), 10, defaults);
  text.replace(text.find("%MORE%"), 6, more);
  return text;
}

// §III-A: step(1..2), is(prml,book), holds(in(prml,study),1) gives holds(in(prml,study),2)
// and holds(exists(book,study),2); adding holds(in(prml,bedroom),2) revises both.
TEST_P(KbBehaviour, PrmlNonmonotonicRevision) {
  auto kb = make(R"({"rooms": ["bedroom", "study"], "classes": {"object": null, "book": "object"},
                     "objects": [{"name": "prml", "class": "book"}]})");
  KbQuery query{.observations = {obs(*kb, "prml", "study", 1)}, .use_defaults = true};
  const asp::AnswerSet before = kb->answer(query);
  EXPECT_TRUE(before.contains("holds(in(prml,study),2)"));
  EXPECT_TRUE(before.contains("holds(exists(book,study),2)"));
  EXPECT_TRUE(before.contains("-holds(in(prml,bedroom),2)"));
  EXPECT_TRUE(before.contains("-holds(exists(book,bedroom),2)"));  // closed world

  query.observations.push_back(obs(*kb, "prml", "bedroom", 2));
  const asp::AnswerSet after = kb->answer(query);
  EXPECT_TRUE(after.contains("-holds(in(prml,study),2)"));
  EXPECT_TRUE(after.contains("holds(exists(book,bedroom),2)"));
  EXPECT_FALSE(after.contains("holds(in(prml,study),2)"));
  EXPECT_TRUE(after.contains("holds(in(prml,study),1)"));  // the past is not rewritten

  query.observations.pop_back();  // and reverting the revision restores the first answer
  EXPECT_EQ(kb->answer(query), before);
}

// "Textbooks are in the study, cookbooks are a weak exception": prml is placed by the default,
// and nothing is claimed about spices.
TEST_P(KbBehaviour, WeakExceptionMakesNoClaim) {
  auto kb = make(books(R"({"class": "book", "room": "study", "weak_exceptions": ["cookbook"]})"));
  const asp::AnswerSet answer = kb->answer(initial_query(kb->spec()));
  EXPECT_TRUE(answer.contains("holds(in(prml,study),1)"));
  EXPECT_TRUE(answer.contains("holds(in(prml,study),2)"));
  EXPECT_TRUE(makes_no_claim_about(answer, "spices"))
      << ::testing::PrintToString(answer.to_strings());
}

// The second form of the weak exception: a book not known to be a non-cookbook (its class is
// just "book") might be a cookbook, so the default does not place it either.
TEST_P(KbBehaviour, WeakExceptionCoversMembersThatMightBeExceptions) {
  auto kb = make(books(R"({"class": "book", "room": "study", "weak_exceptions": ["cookbook"]})",
                       R"(, {"name": "unlabelled", "class": "book"})"));
  const asp::AnswerSet answer = kb->answer(initial_query(kb->spec()));
  EXPECT_TRUE(answer.contains("holds(in(prml,study),1)"));
  EXPECT_TRUE(makes_no_claim_about(answer, "unlabelled"));
}

TEST_P(KbBehaviour, WithoutTheExceptionTheDefaultAppliesToAllBooks) {
  auto kb = make(books(R"({"class": "book", "room": "study"})"));
  const asp::AnswerSet answer = kb->answer(initial_query(kb->spec()));
  EXPECT_TRUE(answer.contains("holds(in(spices,study),1)"));
  EXPECT_TRUE(answer.contains("holds(exists(cookbook,study),1)"));
}

// The strong exception falsifies the default: spices is known NOT to be in the study.
TEST_P(KbBehaviour, StrongExceptionFalsifiesTheDefault) {
  auto kb = make(books(R"({"class": "book", "room": "study", "strong_exceptions": ["cookbook"]})"));
  const asp::AnswerSet answer = kb->answer(initial_query(kb->spec()));
  EXPECT_TRUE(answer.contains("-holds(in(spices,study),1)"));
  EXPECT_FALSE(answer.contains("holds(in(spices,study),1)"));
  EXPECT_FALSE(answer.contains("holds(in(spices,kitchen),1)"));
  EXPECT_TRUE(answer.contains("holds(in(prml,study),1)"));
  EXPECT_TRUE(answer.contains("-holds(exists(cookbook,study),1)"));
}

// A cookbook seen in the study is in the study: the observation wins over the exception.
TEST_P(KbBehaviour, ObservationOverridesAStrongException) {
  auto kb = make(books(R"({"class": "book", "room": "study", "strong_exceptions": ["cookbook"]})"));
  const asp::AnswerSet answer =
      kb->answer({.observations = {obs(*kb, "spices", "study", 1)}, .use_defaults = true});
  EXPECT_TRUE(answer.contains("holds(in(spices,study),1)"));
  EXPECT_FALSE(answer.contains("-holds(in(spices,study),1)"));
}

// The paper's cookbook: exception to "books are in the study", with a default of its own.
TEST_P(KbBehaviour, ExceptionWithItsOwnDefault) {
  auto kb = make(books(R"({"class": "book", "room": "study", "weak_exceptions": ["cookbook"],
                           "strong_exceptions": ["cookbook"]},
                          {"class": "cookbook", "room": "kitchen"})"));
  const asp::AnswerSet answer = kb->answer(initial_query(kb->spec()));
  EXPECT_TRUE(answer.contains("holds(in(spices,kitchen),2)"));
  EXPECT_TRUE(answer.contains("holds(in(prml,study),2)"));
}

TEST_P(KbBehaviour, KnownLocationBeatsTheDefault) {
  auto kb = make(books(R"({"class": "book", "room": "study"})"));
  const asp::AnswerSet answer =
      kb->answer({.observations = {obs(*kb, "prml", "bedroom", 1)}, .use_defaults = true});
  EXPECT_TRUE(answer.contains("holds(in(prml,bedroom),1)"));
  EXPECT_TRUE(answer.contains("-holds(in(prml,study),1)"));
  EXPECT_FALSE(answer.contains("holds(in(prml,study),1)"));
  EXPECT_TRUE(answer.contains("holds(in(spices,study),1)"));  // others still follow the default
}

TEST_P(KbBehaviour, DefaultsCanBeSwitchedOff) {
  auto kb = make(books(R"({"class": "book", "room": "study"})"));
  EXPECT_TRUE(
      kb->answer({.observations = {}, .use_defaults = true}).contains("holds(in(prml,study),1)"));
  const asp::AnswerSet off = kb->answer({.observations = {}, .use_defaults = false});
  EXPECT_TRUE(makes_no_claim_about(off, "prml"));
  EXPECT_TRUE(
      kb->answer({.observations = {}, .use_defaults = true}).contains("holds(in(prml,study),1)"));
}

// "Books are on the bookshelf": an object standing on another shares its room.
TEST_P(KbBehaviour, ObjectOnAnotherSharesItsRoom) {
  auto kb = make(R"({"rooms": ["bedroom", "study"],
    "classes": {"object": null, "book": "object", "shelf": "object"},
    "objects": [{"name": "shelf1", "class": "shelf", "room": "study"},
                {"name": "prml", "class": "book", "on": "shelf1"}]})");
  const asp::AnswerSet answer = kb->answer(initial_query(kb->spec()));
  EXPECT_TRUE(answer.contains("holds(on(prml,shelf1),2)"));
  EXPECT_TRUE(answer.contains("holds(in(prml,study),2)"));
  EXPECT_TRUE(answer.contains("holds(accessible(bedroom),1)"));
}

// Two defaults that disagree about cookbooks, with no exception to decide: two answer sets.
TEST_P(KbBehaviour, TwoAnswerSetsAreAnError) {
  auto kb = make(
      books(R"({"class": "book", "room": "study"}, {"class": "cookbook", "room": "kitchen"})"));
  try {
    kb->answer(initial_query(kb->spec()));
    FAIL() << "expected KbError";
  } catch (const KbError& e) {
    EXPECT_EQ(e.kind(), KbError::Kind::several_answer_sets);
    const std::string message = e.what();
    EXPECT_NE(message.find("test.json"), std::string::npos) << message;
    EXPECT_NE(message.find("more than one answer set"), std::string::npos) << message;
    EXPECT_NE(message.find("spices"), std::string::npos) << message;
  }
}

// Contradictory observations: the error names exactly the facts in conflict.
TEST_P(KbBehaviour, UnsatisfiableNamesTheConflictingFacts) {
  auto kb = make(books(R"({"class": "book", "room": "study"})"));
  const KbQuery query{
      .observations = {obs(*kb, "spices", "kitchen", 1), obs(*kb, "prml", "bedroom", 1),
                       obs(*kb, "prml", "kitchen", 1)},
      .use_defaults = true};
  try {
    kb->answer(query);
    FAIL() << "expected KbError";
  } catch (const KbError& e) {
    EXPECT_EQ(e.kind(), KbError::Kind::unsatisfiable);
    const std::string message = e.what();
    EXPECT_NE(
        message.find("conflicting facts: holds(in(prml,bedroom),1), holds(in(prml,kitchen),1)"),
        std::string::npos)
        << message;
    EXPECT_EQ(message.find("spices"), std::string::npos) << message;
  }
  // The control is still usable after the error.
  EXPECT_TRUE(kb->answer({.observations = {obs(*kb, "prml", "bedroom", 1)}, .use_defaults = true})
                  .contains("holds(in(prml,bedroom),2)"));
}

TEST_P(KbBehaviour, SyntaxErrorInAUserProgramNamesItsLine) {
  const auto dir = testing::temp_dir("kb_syntax_" + GetParam());
  testing::write_file(dir / "extra.lp",
                      "% my rules\nnear(X,Y) :- holds(in(X,R),1), holds(in(Y,R),1)\nbad(.\n");
  try {
    auto kb = make(R"({"rooms": ["study"], "classes": {"object": null},
                       "objects": [{"name": "a", "class": "object"}], "programs": ["extra.lp"]})",
                   dir);
    kb->answer({.observations = {}, .use_defaults = true});
    FAIL() << "expected KbError";
  } catch (const KbError& e) {
    EXPECT_EQ(e.kind(), KbError::Kind::program);
    const std::string message = e.what();
    EXPECT_NE(message.find((dir / "extra.lp").string() + ":3:"), std::string::npos) << message;
  }
}

TEST_P(KbBehaviour, UserProgramsExtendTheAnswerSet) {
  const auto dir = testing::temp_dir("kb_extend_" + GetParam());
  testing::write_file(dir / "extra.lp",
                      "holds(in(X,R),I) :- holds(in(Y,R),I), is(Y,shelf), is(X,book), step(I).\n");
  auto kb = make(R"({"rooms": ["bedroom", "study"],
                     "classes": {"object": null, "book": "object", "shelf": "object"},
                     "objects": [{"name": "s", "class": "shelf", "room": "study"},
                                 {"name": "b", "class": "book"}], "programs": ["extra.lp"]})",
                 dir);
  EXPECT_TRUE(kb->answer(initial_query(kb->spec())).contains("holds(in(b,study),2)"));
}

INSTANTIATE_TEST_SUITE_P(BothPaths, KbBehaviour, ::testing::Values("fresh", "multishot"),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace aspomdp
