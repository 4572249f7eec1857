// The strategy registry and the parameter table: a strategy defined here alone runs end to
// end; the tables of docs/experiments.md are the registry's and the table's; no parameter can
// be accepted and ignored; the robot is not told the world's presence rate; the dynamic KB
// learns what the robot sensed, not the truth; the trust factor's two merges, by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "core/agent/kb_prior.hpp"
#include "core/search/lookahead_policy.hpp"
#include "core/search/one_step_policy.hpp"
#include "core/search/pouct_policy.hpp"
#include "experiments/experiment.hpp"
#include "experiments/files.hpp"
#include "experiments/outputs.hpp"
#include "experiments/strategies/builtin.hpp"
#include "experiments/strategies/compose.hpp"
#include "experiments/strategies/search_policies.hpp"
#include "experiments/strategies/trust_factor.hpp"
#include "experiments/trial_runner.hpp"
#include "tests/test_support.hpp"

namespace aspomdp {
namespace {

// A lawn-mower sweep: viewpoints in cell order, `stride` cells apart, whatever the belief.
class SweepPolicy final : public SearchPolicy {
 public:
  explicit SweepPolicy(int stride) : stride_(stride) {}
  int next_scene(const SearchContext& context) override {
    next_ = (next_ + stride_) % context.map.cells();
    return next_;
  }
  std::string name() const override { return "sweep"; }

 private:
  int stride_;
  int next_ = 0;
};

// The whole definition of a new strategy: a name, a description, its options, a factory.
Strategy sweep_strategy() {
  return {"test_sweep",
          "visits cells in order, `stride` apart, from the answer-set prior (a test-only strategy)",
          true,
          {metareasoning_option(), number_option("stride", 3, 1, 1000, "cells between viewpoints")},
          [](const StrategyInputs& in) {
            StrategyPlan plan;
            const KbPrior kb = in.answer_set_prior(true);
            plan.room_prior = kb.prior.prior_mixed;
            plan.defaults_used = true;
            plan.agent = search_agent(
                in, spread_over_cells(in.map, plan.room_prior),
                std::make_unique<SweepPolicy>(static_cast<int>(in.options.number("stride"))), true);
            return plan;
          }};
}

const Strategy& registered_sweep() {
  static const bool once = [] {
    register_strategy(sweep_strategy());
    return true;
  }();
  (void)once;
  return find_strategy("test_sweep");
}

TEST(StrategyRegistry, AStrategyDefinedInThisFileRunsThroughRunExperiment) {
  registered_sweep();
  const auto dir = testing::temp_dir("test_sweep");
  testing::write_file(dir / "x.json",
                      R"({"experiment": "sweep", "domain": ")" +
                          (testing::source_dir() / "configs/domain_paper.json").string() + R"(",
    "trials": 4, "seed": 2, "settings": {"knowledge": 0.5, "time_limit": 400},
    "strategies": [{"strategy": "test_sweep", "stride": 7}, {"strategy": "asp_pomdp"}]})");
  const ExperimentConfig config = load_experiment(dir / "x.json");
  const ExperimentResult result = run_experiment(config, {1, false});
  ASSERT_EQ(result.rows.size(), 8u);
  for (const ExperimentRow& row : result.rows) {
    const TrialResult& r = row.record.result;
    EXPECT_GT(r.scenes, 0);
    EXPECT_LE(r.time, 400.0);
    EXPECT_GE(r.accuracy, 0.0);
    EXPECT_LE(r.accuracy, 1.0);
  }
  // Paired: both strategies met the same target in trial t.
  for (size_t t = 0; t < 4; ++t)
    EXPECT_EQ(result.rows[2 * t].record.result.true_cell,
              result.rows[2 * t + 1].record.result.true_cell);
  write_outputs(config, result, dir);
  std::ifstream csv(dir / "sweep/trials.csv");
  const std::string text((std::istreambuf_iterator<char>(csv)), {});
  EXPECT_NE(text.find(",test_sweep,"), std::string::npos);
}

// A user's strategy over a sweep of time limits: its policy does not say whether it reads the
// time left, so it is taken to, and every row of it is simulated (asp_pomdp's one-step policy
// says it does not: one trial serves both limits).
TEST(StrategyRegistry, APolicyThatDoesNotSayIsTakenToReadTheTimeLeft) {
  registered_sweep();
  const auto dir = testing::temp_dir("test_sweep_limits");
  testing::write_file(dir / "x.json",
                      R"({"experiment": "sweep", "domain": ")" +
                          (testing::source_dir() / "configs/domain_paper.json").string() + R"(",
    "trials": 4, "seed": 2, "settings": {"knowledge": 0.5},
    "sweep": {"time_limit": [100, 400]},
    "strategies": [{"strategy": "test_sweep", "stride": 7}, {"strategy": "asp_pomdp"}]})");
  const ExperimentConfig config = load_experiment(dir / "x.json");
  const ExperimentPlan plan(config);
  plan.expect_jobs({{0, plan.jobs()}});
  std::vector<ExperimentRow> rows(2);
  for (size_t job = 0; job < plan.jobs(); ++job) plan.run_job(job, rows.data());
  EXPECT_EQ(plan.trial_counts().derived, 4u);   // asp_pomdp's rows at the shorter limit
  EXPECT_EQ(plan.trial_counts().run, 8u + 4u);  // every test_sweep row, asp_pomdp's at 400
}

TEST(StrategyRegistry, OptionsAreCheckedByTheStrategyThatDeclaresThem) {
  const Strategy& sweep = registered_sweep();
  auto quoted = [](const std::string& o) { return "\"" + o + "\""; };
  auto problem = [&](const Strategy& s, const nlohmann::json& given) {
    try {
      strategy_options(s, given, quoted, false);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(strategy_options(sweep, nlohmann::json::object(), quoted, false).number("stride"), 3);
  EXPECT_EQ(problem(sweep, {{"stride", 0}}), "\"stride\": 0 is outside [1, 1000]");
  EXPECT_EQ(problem(sweep, {{"strid", 2}}),
            "\"strid\": not an option of any strategy (did you mean \"stride\"?); test_sweep "
            "takes: metareasoning, stride");
  EXPECT_EQ(problem(find_strategy("asp_pomdp"), {{"stride", 2}}),
            "\"stride\" applies to the test_sweep strategy only");
  EXPECT_EQ(problem(find_strategy("asp_only"), {{"metareasoning", "exact"}}),
            "\"metareasoning\" applies to the search strategies; asp_only does not search");
  EXPECT_EQ(problem(find_strategy("trust_factor"), {{"defaults", true}}),
            "\"defaults\": trust_factor reasons without defaults, as ref. [2] did: must be false");
  EXPECT_EQ(problem(find_strategy("trust_factor"), {{"merge", "recursiv"}}),
            "\"merge\": unknown merge \"recursiv\" (did you mean \"recursive\"?); known: fresh, "
            "recursive");
  EXPECT_EQ(problem(find_strategy("trust_factor"), {{"merge", true}}),
            "\"merge\": must be one of fresh, recursive");
  EXPECT_EQ(problem(find_strategy("asp_pomdp"), {{"merge", "recursive"}}),
            "\"merge\" applies to the trust_factor strategy only");
  EXPECT_EQ(strategy_options(find_strategy("trust_factor"), nlohmann::json::object(), quoted, false)
                .text("merge"),
            "fresh");
  EXPECT_NE(problem(find_strategy("asp_pomdp"), {{"metareasoning", "oracle"}})
                .find("unknown metareasoning \"oracle\""),
            std::string::npos);
  // The search policy's options.
  EXPECT_EQ(problem(find_strategy("pomdp_only"), {{"policy", "lookahed"}}),
            "\"policy\": unknown policy \"lookahed\" (did you mean \"lookahead\"?); known: "
            "one_step, lookahead, kernel, pouct");
  EXPECT_EQ(problem(find_strategy("pomdp_only"), {{"horizon", 5}}),
            "\"horizon\": 5 is outside [1, 4]");
  EXPECT_EQ(problem(find_strategy("pomdp_only"), {{"horizon", 1.5}}),
            "\"horizon\": must be a whole number");
  EXPECT_EQ(problem(find_strategy("asp_pomdp"), {{"width", 0}}),
            "\"width\": 0 is outside [1, 1000000]");
  EXPECT_EQ(problem(find_strategy("asp_pomdp"), {{"kernel_file", "/nonexistent/k.json"}}),
            "\"kernel_file\": /nonexistent/k.json: cannot open file");
  EXPECT_EQ(
      problem(find_strategy("heuristic"), {{"policy", "kernel"}}).find("\"policy\" applies to"),
      0u);
  // POUCT's options, and the correlated looks' one policy.
  EXPECT_EQ(problem(find_strategy("asp_pomdp"), {{"simulations", 0}}),
            "\"simulations\": 0 is outside [1, 1000000]");
  EXPECT_EQ(problem(find_strategy("asp_pomdp"), {{"discount", 0}}),
            "\"discount\": 0 is outside [1e-09, 1]");
  EXPECT_NE(
      problem(find_strategy("asp_pomdp"), {{"rollout", "smart"}}).find("unknown rollout \"smart\""),
      std::string::npos);
  EXPECT_EQ(problem(find_strategy("pomdp_only"), {{"looks", "correlated"}, {"policy", "pouct"}}),
            "\"looks\": \"correlated\" works with policy one_step only (the horizon planner, the "
            "kernel and POUCT "
            "weigh looks as independent)");
  EXPECT_EQ(problem(find_strategy("pomdp_only"), {{"looks", "correlated"}}), "(accepted)");
  EXPECT_EQ(strategy_options(find_strategy("dynamic_kb"), nlohmann::json::object(), quoted, false)
                .text("policy"),
            "one_step");
}

// A table of docs/experiments.md, which holds the strategy, parameter and metric tables: the
// lines from its header row to the first line that is not a table row.
std::string docs_table(const std::string& header) {
  std::ifstream in(testing::source_dir() / "docs" / "experiments.md");
  std::string line, table;
  bool inside = false;
  while (std::getline(in, line)) {
    if (line == header) inside = true;
    if (!inside) continue;
    if (line.empty() || line[0] != '|') break;
    table += line + "\n";
  }
  return table;
}

TEST(StrategyRegistry, TheDocsListExactlyTheBuiltInStrategies) {
  EXPECT_EQ(docs_table("| name | options | what |"), strategy_table_markdown(builtin_strategies()))
      << "docs/experiments.md's strategy table differs from the registry; paste:\n"
      << strategy_table_markdown(builtin_strategies());
}

// ---- the search policies: one row each ------------------------------------------------------

// docs/experiments.md describes each row in a bullet of its own, "* `name`: ...".
TEST(SearchPolicyTable, TheDocsDescribeEveryRow) {
  std::ifstream in(testing::source_dir() / "docs" / "experiments.md");
  const std::string docs((std::istreambuf_iterator<char>(in)), {});
  for (const SearchPolicyKind& row : search_policy_kinds())
    EXPECT_NE(docs.find("\n* `" + row.name + "`"), std::string::npos) << row.name;
}

// The policy a row makes names itself by the row (benchmarks label their results with name()),
// and correlated looks are refused exactly with the rows that weigh looks as independent.
TEST(SearchPolicyTable, EachRowsPolicyIsNamedByItsRow) {
  const DomainConfig domain = load_domain(testing::source_dir() / "configs/domain_paper.json");
  TrialContext context(domain, 3);
  TrialSettings settings;
  settings.target_classes = {domain.kb.classes.find("printer")};  // one class: one calibration
  std::string made;
  const Strategy probe = {"test_policy_probe", "makes its search policy", false,
                          with_search_policy_options({}), [&made](const StrategyInputs& in) {
                            made = search_policy(in)->name();
                            StrategyPlan plan;
                            plan.room_prior = uniform_rooms(in.map.rooms());
                            return plan;
                          }};
  auto quoted = [](const std::string& o) { return "\"" + o + "\""; };
  for (const SearchPolicyKind& row : search_policy_kinds()) {
    const nlohmann::json given = {{"policy", row.name}};
    context.run(probe, strategy_options(probe, given, quoted, false), 0, settings);
    EXPECT_EQ(made, row.name);
    nlohmann::json correlated = given;
    correlated["looks"] = "correlated";
    bool accepted = true;
    try {
      strategy_options(probe, correlated, quoted, false);
    } catch (const InputError&) {
      accepted = false;
    }
    EXPECT_EQ(accepted, row.looks == PolicyLooks::correlated) << row.name;
  }
}

// `width` is each row's own: its default and range follow the chosen policy, an option the
// chosen policy does not take is checked as the first row that takes it says, and POUCT's former
// name for it, `pouct_width`, still reads as it did.
TEST(SearchPolicyTable, AnOptionSharedByTwoRowsFollowsTheChosenOne) {
  const Strategy& s = find_strategy("asp_pomdp");
  auto quoted = [](const std::string& o) { return "\"" + o + "\""; };
  auto width = [&](const nlohmann::json& given) {
    return strategy_options(s, given, quoted, false).number("width");
  };
  auto problem = [&](const nlohmann::json& given) {
    try {
      strategy_options(s, given, quoted, false);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(width({{"policy", "lookahead"}}), LookaheadPolicy::kDefaultWidth);
  EXPECT_EQ(width({{"policy", "pouct"}}), PouctSettings{}.width);
  EXPECT_EQ(width({{"policy", "pouct"}, {"width", 8}}), 8);
  EXPECT_EQ(width({{"policy", "pouct"}, {"pouct_width", 8}}), 8);
  EXPECT_EQ(problem({{"policy", "pouct"}, {"width", 0}}), "(accepted)");
  EXPECT_EQ(problem({{"policy", "lookahead"}, {"width", 0}}),
            "\"width\": 0 is outside [1, 1000000]");
  EXPECT_EQ(problem({{"policy", "pouct"}, {"pouct_width", -1}}),
            "\"pouct_width\": -1 is outside [0, 1000000]");
  EXPECT_EQ(problem({{"policy", "pouct"}, {"width", 8}, {"pouct_width", 8}}),
            "\"pouct_width\": the former name of \"width\"; give one of the two");
  // Given with another policy, pouct_width is POUCT's: checked, and not read.
  EXPECT_EQ(width({{"policy", "lookahead"}, {"pouct_width", 0}}), LookaheadPolicy::kDefaultWidth);
  EXPECT_EQ(problem({{"pouct_width", -1}}), "\"pouct_width\": -1 is outside [0, 1000000]");
  // The name a strategy takes, for --set and experiment files alike.
  const std::vector<std::string> names = option_names();
  EXPECT_NE(std::find(names.begin(), names.end(), "pouct_width"), names.end());
}

TEST(ParameterTable, TheDocsListExactlyTheTable) {
  EXPECT_EQ(docs_table("| parameter | applies to | default | meaning |"),
            parameter_table_markdown())
      << "docs/experiments.md's parameter table differs from experiments/parameters.cpp; paste:\n"
      << parameter_table_markdown();
}

TEST(MetricTable, TheDocsListExactlyTheTable) {
  EXPECT_EQ(docs_table("| metric | meaning | unit | paired |"), metric_table_markdown())
      << "docs/experiments.md's metric table differs from experiments/metrics.cpp; paste:\n"
      << metric_table_markdown();
}

// No parameter is accepted and ignored: setting each to a valid value other than its default
// changes the point's settings (a domain parameter: its sharing key too).
TEST(ParameterTable, EveryParameterHasAnEffect) {
  for (const Parameter& p : parameters()) {
    SCOPED_TRACE(p.name);
    bool changed = false;
    for (double v : {0.35, 0.6, 3.0, 7.0, 250.0}) {
      if (!p.check(v).empty()) continue;
      PointSettings point;
      set_parameter(point, p.name, v, "test");
      changed |= !(point == PointSettings{});
      if (p.scope == ParameterScope::domain) {
        EXPECT_EQ(point.domain.at(p.name), v);
        EXPECT_TRUE(static_cast<bool>(p.apply_to_domain));
      }
    }
    EXPECT_TRUE(changed);
  }
  PointSettings point;
  EXPECT_THROW(set_parameter(point, "tau_minus", 1.5, "here"), InputError);
  EXPECT_THROW(set_parameter(point, "knowlege", 0.5, "here"), InputError);
}

// ---- the robot is not told the world's presence rate ----------------------------------------

// What a strategy was composed from, per trial: its history beta and the settings it was given.
struct Seen {
  BetaPrior history;
  TrialSettings settings;
  bool present = false;
};

// A room ranking that records what the robot was handed (a test-only strategy, never registered).
Strategy probe_strategy(std::map<uint64_t, Seen>& seen) {
  return {"test_probe", "records its inputs", false, {}, [&seen](const StrategyInputs& in) {
            seen[in.trial] = {in.history, in.settings, false};
            StrategyPlan plan;
            plan.room_prior = in.answer_set_prior(true).prior.prior_mixed;
            return plan;
          }};
}

// presence_rate is the world's, never the robot's: for the same trial the robot's history beta
// (alpha', beta' before the answer set) and every setting it sees are those of presence_rate -1,
// while the world's presence follows presence_rate (0 and 1: absent and present in every trial).
TEST(PresenceRate, TheRobotIsNotToldIt) {
  const DomainConfig domain = load_domain(testing::source_dir() / "configs/domain_paper.json");
  TrialContext context(domain, 7);
  TrialSettings matched;
  matched.knowledge = 0.4;
  matched.history_domains = 6;
  matched.target_classes = {domain.kb.classes.find("printer")};  // one class: one calibration
  std::map<double, std::map<uint64_t, Seen>> seen;
  for (double rate : {-1.0, 0.0, 0.5, 1.0}) {
    TrialSettings settings = matched;
    settings.presence_rate = rate;
    const Strategy probe = probe_strategy(seen[rate]);
    for (uint64_t t = 0; t < 200; ++t) {
      const TrialRecord record = context.run(probe, StrategyOptions(), t, settings);
      seen[rate][t].present = record.world.target_present();
    }
  }
  // The knowledge and the time limit reach the robot as facts and as the time left, never as
  // settings.
  auto as_told = [&](TrialSettings seen_settings) {
    EXPECT_TRUE(std::isnan(seen_settings.knowledge) && std::isnan(seen_settings.time_limit));
    seen_settings.knowledge = matched.knowledge;
    seen_settings.time_limit = matched.time_limit;
    return seen_settings == matched;
  };
  int differs = 0;
  for (uint64_t t = 0; t < 200; ++t) {
    const Seen& off = seen[-1.0][t];
    EXPECT_TRUE(as_told(off.settings));
    for (double rate : {0.0, 0.5, 1.0}) {
      const Seen& on = seen[rate][t];
      EXPECT_EQ(on.history.alpha, off.history.alpha) << "trial " << t << ", rate " << rate;
      EXPECT_EQ(on.history.beta, off.history.beta) << "trial " << t << ", rate " << rate;
      EXPECT_TRUE(as_told(on.settings)) << "trial " << t << ", rate " << rate;
      differs += on.present != off.present;
    }
    EXPECT_FALSE(seen[0.0][t].present);
    EXPECT_TRUE(seen[1.0][t].present);
  }
  EXPECT_GT(differs, 100);  // the worlds differ in presence, often; the robot's inputs do not
}

// ---- the dynamic KB learns what it sensed --------------------------------------------------

class FixedInformant final : public Informant {
 public:
  std::optional<int> room_of(int, int) const override { return 0; }
};

KbSpec three_rooms() {
  return testing::kb_from_json(R"({
    "rooms": ["bedroom", "study", "kitchen"],
    "classes": {"object": null, "book": "object", "cup": "object"},
    "objects": [{"name": "book1", "class": "book"}, {"name": "book2", "class": "book"},
                {"name": "cup1", "class": "cup"}]})");
}

GridMap three_by_three() {
  return GridMap({{"bedroom", 0, 0, 3, 3}, {"study", 3, 0, 3, 3}, {"kitchen", 6, 0, 3, 3}},
                 {{2, 1, 3, 1}, {5, 1, 6, 1}});
}

// A recognised object's room is the scene's room; the target is never committed; nothing
// new, no new prior.
TEST(KbReviser, CommitsTheRecognisedObjectsInTheScenesRoom) {
  const KbSpec kb = three_rooms();
  const GridMap map = three_by_three();
  AnswerSetPriors priors(kb);
  const FixedInformant informant;
  KbRevisionSettings settings;
  settings.count = 0;  // no informant: only what the robot recognises
  settings.epsilon = 0;
  const SearchTask task{0, kb.classes.find("book")};  // looking for book1
  KbReviser reviser(priors, map, informant, task, {}, settings, 1, 0);
  EXPECT_FALSE(reviser.revise(1).has_value());
  reviser.sensed({map.cell_at(4, 1), true, {0}});  // the target itself: not committed
  EXPECT_FALSE(reviser.revise(2).has_value());
  reviser.sensed({map.cell_at(4, 1), false, {1}});  // book2, seen in the study
  const auto prior = reviser.revise(3);
  ASSERT_TRUE(prior.has_value());
  // Eq. (2)-(5): the study holds the only known book, so all the mass is there, 1/9 a cell.
  EXPECT_NEAR((*prior)[map.cell_at(4, 1)], 1.0 / 9, 1e-12);
  EXPECT_NEAR((*prior)[map.cell_at(0, 0)], 0.0, 1e-12);
  EXPECT_FALSE(reviser.revise(4).has_value());
  reviser.sensed({map.cell_at(7, 1), false, {1}});  // book2 again, now in the kitchen: replaces
  const auto moved = reviser.revise(5);
  ASSERT_TRUE(moved.has_value());
  EXPECT_NEAR((*moved)[map.cell_at(7, 1)], 1.0 / 9, 1e-12);
}

// The simulator's recognitions follow the domain's sensor.recognition: an object alone in the
// scene's centre cell is named rightly with tp (1 - fi) and wrongly with tp fi. 20 000 scenes:
// the bound is 4 binomial standard deviations.
TEST(Recognition, RatesFollowTheDomainsRecognitionModel) {
  const DomainConfig domain = load_domain(testing::source_dir() / "configs/domain_paper.json");
  const World world = generate_world(domain, 5, 0, {});
  int object = -1;
  for (size_t o = 0; o < world.object_cell.size() && object < 0; ++o) {
    if (static_cast<int>(o) == world.target) continue;
    const int cell = world.object_cell[o];
    if (std::count(world.object_cell.begin(), world.object_cell.end(), cell) == 1)
      object = static_cast<int>(o);
  }
  ASSERT_GE(object, 0);
  const SceneSimulator simulator(domain, world.target_class);
  const int n = 20000;
  int right = 0, wrong = 0;
  for (int i = 0; i < n; ++i) {
    Rng rng(1, static_cast<uint64_t>(i), Stream::recognition);
    for (int named :
         simulator.recognise(world, world.object_cell[static_cast<size_t>(object)], rng)) {
      (named == object ? right : wrong) += 1;
    }
  }
  const Recognition& r = domain.world.recognition;
  const double p_right = r.true_positive * (1 - r.false_identity),
               p_wrong = r.true_positive * r.false_identity;
  EXPECT_NEAR(right / double(n), p_right, 4 * std::sqrt(p_right * (1 - p_right) / n));
  EXPECT_NEAR(wrong / double(n), p_wrong, 4 * std::sqrt(p_wrong * (1 - p_wrong) / n));
}

// The trust factor's two merges on two cells, by hand. One room of cells 0 and 1; the robot
// looks from cell 0 and sees nothing twice (tp 0.9, fp 0.1, the neighbour unseen: each look's
// likelihood is 0.1 for cell 0 and 0.9 for cell 1). The ASP belief a = (0.9, 0.1) is wrong:
// the target is in cell 1. With w 0.5 and r 0 the merge is sqrt(a b), renormalised. In odds
// o = p0 / p1 a look divides by 9 and a merge takes o to sqrt(9 o) = 3 sqrt(o):
//   fresh      the POMDP belief keeps the looks alone: o = 1, 1/9, 1/81, merged at each
//              decision to 3, 1, 1/3: (0.75, 0.25), (0.5, 0.5), (0.25, 0.75);
//   recursive  the merge is the belief: o = 3, then 3 sqrt(3/9) = sqrt(3), then
//              3 sqrt(sqrt(3)/9) = 3^(1/4), so p0 = 0.75, 0.634, 0.568. Each look's weight
//              halves at every later step and the ASP belief's grows to its full a, so the
//              odds tend to 1 (o = 3 sqrt(o / 9)): the wrong ASP belief keeps half the mass.
struct TwoCells {
  GridMap map = row_of_rooms({"r"}, 2, 1);
  SceneSensorModel model{0.9, 0.1, 1.0, {0.0, 0.0}};
  Agent agent(std::unique_ptr<MergeFeedback> feedback) const {
    Agent robot(map, 1.0, CellBelief(Eigen::Vector2d::Constant(0.5)),
                std::make_unique<InformationGainPolicy>(), model);
    robot.merge_with(power_mean_merge(Eigen::Vector2d(0.9, 0.1), 0.5, 0.0), std::move(feedback));
    return robot;
  }
};

TEST(TrustFactor, ARecursiveMergeCompoundsTheAspBeliefByHand) {
  const TwoCells two;
  Agent robot = two.agent(std::make_unique<RecursiveMerge>());
  EXPECT_NEAR(robot.belief().probability(0), 0.75, 1e-12);  // the prior's merge, before a look
  EXPECT_EQ(robot.observe({0, false, {}}, 0.7), Agent::Verdict::search_on);
  EXPECT_NEAR(robot.belief().probability(0), std::sqrt(3.0) / (1 + std::sqrt(3.0)), 1e-12);
  EXPECT_EQ(robot.observe({0, false, {}}, 0.7), Agent::Verdict::search_on);
  const double odds = std::pow(3.0, 0.25);
  EXPECT_NEAR(robot.belief().probability(0), odds / (1 + odds), 1e-12);
  // What decisions use is the belief itself: the ASP belief is not merged in twice.
  EXPECT_NEAR(robot.decision_belief().probability(0), odds / (1 + odds), 1e-12);
  EXPECT_EQ(robot.best_guess(), 0);
}

// The same looks, merged afresh: the POMDP belief is exactly Eq. (6)'s without a merge, and
// only decisions see the ASP belief; the second look lets the robot claim cell 1 (0.75 > 0.7),
// where the recursive robot above still searches with cell 0 its best guess.
TEST(TrustFactor, AFreshMergeLeavesThePomdpBeliefAlone) {
  const TwoCells two;
  Agent robot = two.agent(std::make_unique<FreshMerge>());
  CellBelief alone(Eigen::Vector2d::Constant(0.5));
  EXPECT_NEAR(robot.decision_belief().probability(0), 0.75, 1e-12);
  EXPECT_EQ(robot.observe({0, false, {}}, 0.7), Agent::Verdict::search_on);
  alone.observe_scene(two.map.field_of_view(0), two.model, false);
  EXPECT_NEAR(robot.decision_belief().probability(0), 0.5, 1e-12);
  EXPECT_EQ(robot.observe({0, false, {}}, 0.7), Agent::Verdict::claim);
  alone.observe_scene(two.map.field_of_view(0), two.model, false);
  EXPECT_EQ(robot.claimed_cell(), 1);
  EXPECT_NEAR(robot.decision_belief().probability(1), 0.75, 1e-12);
  for (int c = 0; c < 2; ++c) EXPECT_EQ(robot.belief().probability(c), alone.probability(c)) << c;
  EXPECT_NEAR(robot.belief().probability(0), 1.0 / 82, 1e-12);
}

}  // namespace
}  // namespace aspomdp
