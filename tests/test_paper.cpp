// The paper's experiments at tiny scale, end to end, checking the qualitative claims that
// must hold at any scale (configs/paper.json lists the experiments). The margins asserted are
// far larger than the sampling noise at these trial counts (checked on several seeds).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "experiments/experiment.hpp"
#include "experiments/files.hpp"
#include "experiments/outputs.hpp"
#include "tests/test_support.hpp"

namespace aspomdp {
namespace {

ExperimentResult run(const std::string& name, int trials, ExperimentConfig* out_config = nullptr) {
  ExperimentConfig config = load_experiment(testing::source_dir() / "configs" / (name + ".json"));
  config.trials = trials;
  ExperimentResult result = run_experiment(config, {0, false});
  if (out_config != nullptr) *out_config = config;
  return result;
}

// Mean of a metric for one strategy over the rows of the points accepted by `at`.
template <typename Filter>
double mean(const ExperimentConfig& config, const ExperimentResult& result,
            const std::string& strategy, const std::string& metric, Filter at) {
  double sum = 0;
  int n = 0;
  for (const ExperimentRow& row : result.rows) {
    if (config.strategies[static_cast<size_t>(row.strategy)].name != strategy) continue;
    if (!at(result.points[static_cast<size_t>(row.point)], row.record)) continue;
    const double v = metric_value(row.record, metric);
    if (std::isnan(v)) continue;
    sum += v;
    ++n;
  }
  EXPECT_GT(n, 0) << strategy << " " << metric;
  return sum / n;
}

TEST(Paper, EveryExperimentOfPaperJsonLoads) {
  std::ifstream in(testing::source_dir() / "configs/paper.json");
  const auto paper = nlohmann::json::parse(in);
  for (const auto& name : paper["experiments"]) {
    EXPECT_NO_THROW(
        load_experiment(testing::source_dir() / "configs" / (name.get<std::string>() + ".json")))
        << name;
    EXPECT_TRUE(paper["quick_trials"].contains(name.get<std::string>())) << name;
  }
}

// fig7_misspecified is fig7 in a world the history misleads about: the same trials, seed,
// strategies and sweep, with the world's presence rate fixed at the paper's 50 %.
TEST(Paper, Fig7MisspecifiedIsFig7WithAFixedPresenceRate) {
  const auto configs = testing::source_dir() / "configs";
  const ExperimentConfig matched = load_experiment(configs / "fig7.json");
  const ExperimentConfig misspecified = load_experiment(configs / "fig7_misspecified.json");
  EXPECT_EQ(misspecified.name, "fig7_misspecified");
  EXPECT_EQ(misspecified.seed, matched.seed);
  EXPECT_EQ(misspecified.trials, matched.trials);
  EXPECT_EQ(misspecified.domain_path, matched.domain_path);
  EXPECT_EQ(misspecified.document["strategies"], matched.document["strategies"]);
  EXPECT_EQ(misspecified.document["sweep"], matched.document["sweep"]);
  nlohmann::json settings = misspecified.settings;
  EXPECT_EQ(settings["presence_rate"], 0.5);
  settings.erase("presence_rate");
  EXPECT_EQ(settings, matched.settings);
}

// Every experiment of paper.json, every strategy, end to end at a tiny scale: it runs, every
// row has a finite time (asp_only: none), accuracies lie in [0, 1].
TEST(Paper, EveryExperimentRunsEndToEndAtTinyScale) {
  std::ifstream in(testing::source_dir() / "configs/paper.json");
  const auto paper = nlohmann::json::parse(in);
  for (const auto& name : paper["experiments"]) {
    ExperimentConfig config;
    const ExperimentResult r = run(name.get<std::string>(), 3, &config);
    EXPECT_EQ(r.rows.size(), r.points.size() * 3 * config.strategies.size()) << name;
    for (const ExperimentRow& row : r.rows) {
      const double accuracy = metric_value(row.record, "accuracy");
      EXPECT_GE(accuracy, 0.0) << name;
      EXPECT_LE(accuracy, 1.0) << name;
      if (!row.record.room_level_only) {
        EXPECT_TRUE(std::isfinite(row.record.result.time)) << name;
      }
    }
  }
}

TEST(Paper, Fig4AspOnlyAccuracyRisesWithKnowledgeAndDefaultsHelpWhenItIsLow) {
  ExperimentConfig config;
  const ExperimentResult r = run("fig4", 300, &config);
  auto knowledge = [](double k) {
    return [k](const PointSettings& p, const TrialRecord&) { return p.trial.knowledge == k; };
  };
  const double none_low = mean(config, r, "asp_no_defaults", "top1_correct", knowledge(0.0));
  const double none_high = mean(config, r, "asp_no_defaults", "top1_correct", knowledge(1.0));
  const double defaults_low = mean(config, r, "asp_defaults", "top1_correct", knowledge(0.0));
  EXPECT_GT(none_high, none_low + 0.3);     // ~0.25 (a guess among 4 rooms) -> ~0.75
  EXPECT_GT(defaults_low, none_low + 0.3);  // defaults: ~0.8 with no knowledge at all
  // top1/top2 against an independent count: the true room's rank in the row's own prior (rooms
  // of higher prior, and of equal prior with a lower index, come first). The second room must
  // also catch trials the first misses, or top-2 is only top-1 again.
  size_t top1 = 0, top2 = 0, ranked = 0;
  for (const ExperimentRow& row : r.rows) {
    const TrialRecord& t = row.record;
    if (t.true_room < 0 || !t.room_level_only) continue;
    const auto truth = static_cast<size_t>(t.true_room);
    size_t rank = 0;
    for (size_t room = 0; room < t.room_prior.size(); ++room) {
      rank += t.room_prior[room] > t.room_prior[truth] ||
              (t.room_prior[room] == t.room_prior[truth] && room < truth);
    }
    EXPECT_EQ(t.top1_correct, rank == 0);
    EXPECT_EQ(t.top2_correct, rank <= 1);
    top1 += rank == 0;
    top2 += rank <= 1;
    ++ranked;
  }
  EXPECT_GT(ranked, 1000u);
  EXPECT_GT(top2, top1 + ranked / 20);  // the second room adds more than 5 % of the trials
}

// Postulate 1's clusters are what lets the answer set name the target's room: with all other
// rooms known, top-1 is ~0.91 in the clustered world against ~0.75 (about p_default) in the
// independent one, and only in the clustered world do defaults plus knowledge keep improving
// (0.75 -> 0.91; independent: 0.80 -> 0.75). At 300 trials a top-1 mean's standard error is at
// most 0.029, so the 0.08 and 0.06 margins are about 2-3 standard errors of the differences
// below the full-scale gaps of 0.155 and 0.156.
TEST(Paper, Fig4ClustersLetTheAnswerSetNameTheRoom) {
  ExperimentConfig clustered_config, independent_config;
  const ExperimentResult clustered = run("fig4", 300, &clustered_config);
  const ExperimentResult independent = run("fig4_independent", 300, &independent_config);
  auto knowledge = [](double k) {
    return [k](const PointSettings& p, const TrialRecord&) { return p.trial.knowledge == k; };
  };
  EXPECT_GT(
      mean(clustered_config, clustered, "asp_no_defaults", "top1_correct", knowledge(1.0)),
      mean(independent_config, independent, "asp_no_defaults", "top1_correct", knowledge(1.0)) +
          0.08);
  EXPECT_GT(
      mean(clustered_config, clustered, "asp_defaults", "top1_correct", knowledge(1.0)),
      mean(clustered_config, clustered, "asp_defaults", "top1_correct", knowledge(0.0)) + 0.06);
}

TEST(Paper, Fig5MoreKnowledgeShortensTheSearch) {
  ExperimentConfig config;
  const ExperimentResult r = run("fig5", 80, &config);
  auto at = [](double k, double limit) {
    return [k, limit](const PointSettings& p, const TrialRecord&) {
      return p.trial.knowledge == k && p.trial.time_limit == limit;
    };
  };
  const double none = mean(config, r, "asp_pomdp", "time", at(0.0, 1000));
  const double full = mean(config, r, "asp_pomdp", "time", at(1.0, 1000));
  EXPECT_LT(full, 0.85 * none) << none << " -> " << full;
  EXPECT_LT(mean(config, r, "asp_pomdp", "time", at(1.0, 1000)),
            mean(config, r, "pomdp_only", "time", at(1.0, 1000)));
  EXPECT_GT(mean(config, r, "asp_pomdp", "accuracy", at(1.0, 100)),
            mean(config, r, "pomdp_only", "accuracy", at(1.0, 100)));
}

TEST(Paper, Fig7MetareasoningStopsAbsentTargetTrialsEarlier) {
  ExperimentConfig config;
  const ExperimentResult r = run("fig7", 60, &config);
  auto absent_at_200 = [](const PointSettings& p, const TrialRecord& t) {
    return p.trial.time_limit == 200 && !t.world.target_present();
  };
  // Under the history model the robot's beta differs from trial to trial.
  std::set<int> found;
  for (const ExperimentRow& row : r.rows) found.insert(row.record.world.history.found);
  EXPECT_GE(found.size(), 4u);
  // The baseline cannot stop early: it runs every absent-target trial to the limit.
  const double baseline = mean(config, r, "baseline", "time", absent_at_200);
  EXPECT_DOUBLE_EQ(baseline, 200.0);
  // The expectation approach (which ignores the beta's variance) gives up soonest; sampling
  // and exact use the variance and are more cautious, but still stop some trials early.
  EXPECT_LT(mean(config, r, "expectation", "time", absent_at_200), 0.95 * baseline);
  for (const char* approach : {"sampling", "exact"}) {
    EXPECT_LT(mean(config, r, approach, "time", absent_at_200), baseline) << approach;
  }
  // "The robot can localize the target more accurately if given more time": running out of
  // time reports "not found", right for the absent half, so the baseline's accuracy climbs
  // with its limit (0.69 at 25 units to 0.94 at 200 at full scale; the standard error of
  // each mean is below 0.06 at 60 trials).
  auto limit = [](double t) {
    return [t](const PointSettings& p, const TrialRecord&) { return p.trial.time_limit == t; };
  };
  EXPECT_GT(mean(config, r, "baseline", "accuracy", limit(200)),
            mean(config, r, "baseline", "accuracy", limit(25)) + 0.1);
}

TEST(Paper, ReuseBeatsDiscard) {
  ExperimentConfig config;
  const ExperimentResult r = run("ablation_reuse", 80, &config);
  auto all = [](const PointSettings&, const TrialRecord&) { return true; };
  EXPECT_GT(mean(config, r, "reuse", "accuracy", all),
            mean(config, r, "discard", "accuracy", all) + 0.1);
}

}  // namespace
}  // namespace aspomdp
