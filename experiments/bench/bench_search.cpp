// The visual-search kernels and a whole trial.
//   belief update per scene for N = 100, 10^4, 10^6 cells: O(|fov|), so flat in N;
//   action selection (information gain for every viewpoint) for N = 100 and 10^4;
//   one whole pomdp_only / asp_pomdp trial on the paper domain (configs/domain_paper.json).
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>

#include "core/belief.hpp"
#include "core/search_policy.hpp"
#include "experiments/trial_runner.hpp"

namespace {

using namespace aspomdp;

// A square-ish row of 5x5-cell... rooms: N cells as rooms of 25 cells in a row (N = 100 is the
// paper's map), except 10^6, which is one 1000x1000 room.
GridMap map_with(int cells) {
  if (cells >= 1000000) return GridMap({{"hall", 0, 0, 1000, 1000}}, {}, {});
  std::vector<std::string> names;
  for (int r = 0; r < cells / 25; ++r) names.push_back("r" + std::to_string(r));
  return row_of_rooms(names, 5, 5);
}

void BM_BeliefUpdate(benchmark::State& state) {
  const GridMap map = map_with(static_cast<int>(state.range(0)));
  CellBelief belief(Eigen::VectorXd::Constant(map.cells(), 1.0));
  const SceneSensorModel model{0.9, 0.05, 1.0};
  uint64_t i = 0;
  for (auto _ : state) {
    // Interior viewpoints spread over the map, alternating outcomes.
    const int cell = static_cast<int>((i * 7919) % static_cast<uint64_t>(map.cells()));
    belief.observe_scene(map.field_of_view(cell), model, (i & 3) == 0);
    ++i;
  }
  benchmark::DoNotOptimize(belief.probability(0));
}
BENCHMARK(BM_BeliefUpdate)->Arg(100)->Arg(10000)->Arg(1000000);

// The same, with the viewpoints of a robot walking (each scene a few cells from the last), as
// in a search: at 10^6 cells the random-viewpoint variant above measures memory latency.
void BM_BeliefUpdateWalk(benchmark::State& state) {
  const GridMap map = map_with(static_cast<int>(state.range(0)));
  CellBelief belief(Eigen::VectorXd::Constant(map.cells(), 1.0));
  const SceneSensorModel model{0.9, 0.05, 1.0};
  uint64_t i = 0;
  for (auto _ : state) {
    const int cell = static_cast<int>((i * 3) % static_cast<uint64_t>(map.cells()));
    belief.observe_scene(map.field_of_view(cell), model, (i & 3) == 0);
    ++i;
  }
  benchmark::DoNotOptimize(belief.probability(0));
}
BENCHMARK(BM_BeliefUpdateWalk)->Arg(100)->Arg(10000)->Arg(1000000);

void BM_ActionSelection(benchmark::State& state) {
  const GridMap map = map_with(static_cast<int>(state.range(0)));
  Eigen::VectorXd prior(map.cells());
  for (int c = 0; c < map.cells(); ++c) prior[c] = 1.0 + (c % 7);
  CellBelief belief(prior);
  const SceneSensorModel model{0.9, 0.05, 1.0};
  InformationGainPolicy policy;
  for (auto _ : state) {
    benchmark::DoNotOptimize(policy.next_scene({map, belief, model, 0, 1.0}));
  }
  state.counters["evaluated"] = policy.last_evaluated();
}
BENCHMARK(BM_ActionSelection)->Arg(100)->Arg(10000)->Unit(benchmark::kMicrosecond);

const DomainConfig& paper_domain() {
  static const DomainConfig d =
      load_domain(std::filesystem::path(ASPOMDP_SOURCE_DIR) / "configs/domain_paper.json");
  return d;
}

// One trial per iteration, a new trial index each time (so new worlds); the context's
// per-class SP-POMDP policies and calibrations are built before timing starts.
void trial_benchmark(benchmark::State& state, const char* strategy, double knowledge) {
  TrialContext context(paper_domain(), 1);
  for (int c = 0; c < static_cast<int>(paper_domain().kb.classes.size()); ++c) {
    bool used = false;
    for (const auto& o : paper_domain().kb.objects) used |= o.cls == c;
    if (used) context.calibration(c);
  }
  uint64_t trial = 0;
  double scenes = 0;
  for (auto _ : state) {
    const TrialRecord r = context.run(strategy, {}, trial++, {knowledge});
    scenes += r.result.scenes;
  }
  state.counters["scenes_per_trial"] = scenes / static_cast<double>(trial);
}
void BM_Trial_PomdpOnly(benchmark::State& state) { trial_benchmark(state, "pomdp_only", 0.0); }
void BM_Trial_AspPomdp(benchmark::State& state) { trial_benchmark(state, "asp_pomdp", 0.4); }
BENCHMARK(BM_Trial_PomdpOnly)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Trial_AspPomdp)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
