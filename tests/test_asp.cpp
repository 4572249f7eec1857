// The clingo binding: every C API function declared in core/kb/clingo_c_api.hpp is exercised
// here, because a wrong declaration links fine and fails only at run time.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "core/kb/asp.hpp"
#include "tests/test_support.hpp"

namespace aspomdp::asp {
namespace {

TEST(Asp, VersionIsFiveFour) { EXPECT_EQ(clingo_version().substr(0, 4), "5.4."); }

TEST(Asp, SymbolsRoundTrip) {
  const Symbol in = Symbol::function("in", {Symbol::id("prml"), Symbol::id("study")});
  const Symbol holds = Symbol::function("holds", {in, Symbol::number(2)}, /*positive=*/false);
  EXPECT_EQ(holds.to_string(), "-holds(in(prml,study),2)");
  EXPECT_TRUE(holds.is_negative());
  EXPECT_TRUE(holds.is_function("holds", 2));
  EXPECT_EQ(holds.argument(1).as_number(), 2);
  EXPECT_EQ(holds.argument(0).argument(0).name(), "prml");
  EXPECT_EQ(holds.arguments().size(), 2u);
  EXPECT_EQ(Symbol::number(7).type(), Symbol::Type::number);
  EXPECT_EQ(in.type(), Symbol::Type::function);
  // Interned: the same term built twice is the same symbol.
  EXPECT_EQ(in, Symbol::function("in", {Symbol::id("prml"), Symbol::id("study")}));
  EXPECT_TRUE(Symbol::number(1) < Symbol::number(2));
}

TEST(Asp, SolvesAndSortsTheAnswerSet) {
  Control control;
  control.add("base", "c. b. a :- b. #show a/0. #show c/0. #show b/0.");
  control.ground();
  const SolveResult result = control.solve();
  ASSERT_TRUE(result.satisfiable);
  ASSERT_EQ(result.models.size(), 1u);
  EXPECT_EQ(result.models[0].to_strings(), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_TRUE(result.models[0].contains("b"));
  EXPECT_FALSE(result.models[0].contains("d"));
}

TEST(Asp, EnumeratesUpToTheModelLimit) {
  Control control({"--models=2"});
  control.add("base", "{ a; b; c }.");
  control.ground();
  const SolveResult result = control.solve();
  EXPECT_TRUE(result.satisfiable);
  EXPECT_EQ(result.models.size(), 2u);
}

TEST(Asp, ReportsUnsatisfiable) {
  Control control;
  control.add("base", "a. -a.");
  control.ground();
  const SolveResult result = control.solve();
  EXPECT_FALSE(result.satisfiable);
  EXPECT_TRUE(result.models.empty());
}

TEST(Asp, ExternalsRevise) {
  Control control;
  control.add("base", "#external e. a :- e. b :- not e. #show a/0. #show b/0.");
  control.ground();
  const int32_t e = control.literal(Symbol::id("e"));
  ASSERT_NE(e, 0);
  EXPECT_EQ(control.literal(Symbol::id("nowhere")), 0);
  EXPECT_EQ(control.solve().models.at(0).to_strings(), std::vector<std::string>{"b"});
  control.assign_external(e, Truth::true_value);
  EXPECT_EQ(control.solve().models.at(0).to_strings(), std::vector<std::string>{"a"});
  control.assign_external(e, Truth::false_value);
  EXPECT_EQ(control.solve().models.at(0).to_strings(), std::vector<std::string>{"b"});
}

// A control lists a model's symbols into a buffer it keeps from solve to solve: a model larger
// than any before (41 symbols after 1), smaller ones after it, and every subset of three atoms
// (from none to all) in one solve must each come out whole.
TEST(Asp, ModelsOfEverySizeAreListedWhole) {
  Control control;
  control.add("base", "#external e. p(1..40) :- e. q. #show p/1. #show q/0.");
  control.ground();
  const int32_t e = control.literal(Symbol::id("e"));
  for (const bool on : {false, true, false, true}) {
    control.assign_external(e, on ? Truth::true_value : Truth::false_value);
    const AnswerSet answer = control.solve().models.at(0);
    ASSERT_EQ(answer.size(), on ? 41u : 1u);
    EXPECT_TRUE(answer.contains("q"));
    EXPECT_EQ(answer.contains("p(40)"), on);
  }
  Control subsets({"--models=0"});
  subsets.add("base", "{ a; b; c }.");
  subsets.ground();
  std::vector<std::string> seen;
  for (const AnswerSet& model : subsets.solve().models) {
    std::string atoms;
    for (const std::string& a : model.to_strings()) atoms += a;
    seen.push_back(atoms);
  }
  std::sort(seen.begin(), seen.end());
  EXPECT_EQ(seen, (std::vector<std::string>{"", "a", "ab", "abc", "ac", "b", "bc", "c"}));
}

TEST(Asp, SyntaxErrorInAFileNamesFileLineAndColumn) {
  const auto dir = aspomdp::testing::temp_dir("asp_syntax");
  const auto file = aspomdp::testing::write_file(dir / "broken.lp", "a.\nb :- a.\nc :- b(.\n");
  Control control;
  try {
    control.load(file.string());
    FAIL() << "expected a parse error";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(file.string() + ":3:"), std::string::npos) << message;
    EXPECT_NE(message.find("syntax error"), std::string::npos) << message;
  }
}

TEST(Asp, SyntaxErrorInTextIsReported) {
  Control control;
  EXPECT_THROW(control.add("base", "a :- b(."), Error);
}

TEST(Asp, UnknownOptionFails) { EXPECT_THROW(Control({"--no-such-option"}), Error); }

TEST(Asp, ControlMovesKeepTheLogger) {
  Control a;
  Control b(std::move(a));
  b.add("base", "x :- y. #show x/0.");  // y undefined: an info message through the logger
  b.ground();
  EXPECT_TRUE(b.solve().satisfiable);
  EXPECT_NE(b.log().find("y"), std::string::npos) << b.log();
}

}  // namespace
}  // namespace aspomdp::asp
