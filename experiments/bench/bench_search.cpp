// The visual-search kernels and a whole trial.
//   belief update per scene for N = 100, 10^4, 10^6 cells: O(|fov|), so flat in N;
//   action selection (information gain for every viewpoint) for N = 100 and 10^4;
//   one whole pomdp_only / asp_pomdp trial on the paper domain (configs/domain_paper.json).
#include <benchmark/benchmark.h>
#include <malloc.h>

#include <cmath>
#include <filesystem>
#include <memory>

#include "core/agent/agent.hpp"
#include "core/search/belief.hpp"
#include "core/search/camera.hpp"
#include "core/search/kernel_policy.hpp"
#include "core/search/lookahead_policy.hpp"
#include "core/search/one_step_policy.hpp"
#include "core/search/pouct_policy.hpp"
#include "core/search/search_policy.hpp"
#include "experiments/trial_runner.hpp"

namespace {

using namespace aspomdp;

// A square-ish row of 5x5-cell... rooms: N cells as rooms of 25 cells in a row (N = 100 is the
// paper's map), except 10^6, which is one 1000x1000 room.
GridMap map_with(int cells) {
  if (cells >= 1000000) return GridMap({{"hall", 0, 0, 1000, 1000}}, {});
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

// ---- The search policies, one decision each (the per-step planning cost) --------

// A decision in the middle of a search on the paper's map (4 rooms of 5 x 5): the belief after
// a run of scenes chosen by the one-step policy (absent, except every 7th), with the paper
// domain's calibrated scene model. Arg: 0 one-step, 1 kernel, H >= 2 lookahead of horizon H
// (beam width 8, the default); the second arg is the width when given; -1 POUCT with COS-POMDP's
// values and the second arg's simulations (greedy rollouts), -2 the same with GenMOS's depth 6
// and exploration 1000, -3 COS-POMDP's over the one-step policy's 8 best viewpoints, -4
// COS-POMDP's values and its reward (+-100 claims), -5 the time reward with c = sqrt 2 in the
// returns' spread (the correlated-look scan is BM_CorrelatedDecision).
void BM_PolicyDecision(benchmark::State& state) {
  const GridMap map = map_with(100);
  const SceneSensorModel model{0.975, 0.009, 1.74};
  CellBelief belief(Eigen::VectorXd::Constant(map.cells(), 1.0));
  InformationGainPolicy walker;
  int robot = 0;
  for (int s = 0; s < 12; ++s) {
    robot = walker.next_scene({map, belief, model, robot, 1.0});
    belief.observe_scene(map.field_of_view(robot), model, s % 7 == 6);
  }
  const int kind = static_cast<int>(state.range(0));
  const int width = state.range(1) > 0 ? static_cast<int>(state.range(1)) : 8;
  std::unique_ptr<SearchPolicy> policy;
  if (kind == 0) policy = std::make_unique<InformationGainPolicy>();
  if (kind == 1) policy = std::make_unique<KernelPolicy>(default_policy_kernel());
  if (kind >= 2) policy = std::make_unique<LookaheadPolicy>(kind, width);
  if (kind == -1)
    policy = std::make_unique<PouctPolicy>(PouctSettings{width, 20, 100, 0.95},
                                           Rng(1, 0, Stream::strategy));
  if (kind == -2)
    policy = std::make_unique<PouctPolicy>(PouctSettings{width, 6, 1000, 0.95},
                                           Rng(1, 0, Stream::strategy));
  if (kind == -3) {
    PouctSettings beam{width, 20, 100, 0.95};
    beam.width = 8;
    policy = std::make_unique<PouctPolicy>(beam, Rng(1, 0, Stream::strategy));
  }
  if (kind == -4) {
    PouctSettings claims{width, 20, 100, 0.95};
    claims.reward = PouctSettings::Reward::claims;
    policy = std::make_unique<PouctPolicy>(claims, Rng(1, 0, Stream::strategy));
  }
  if (kind == -5) {
    PouctSettings spread{width, 20, std::sqrt(2.0), 0.95};
    spread.exploration_units = PouctSettings::ExplorationUnits::spread;
    policy = std::make_unique<PouctPolicy>(spread, Rng(1, 0, Stream::strategy));
  }
  for (auto _ : state)
    benchmark::DoNotOptimize(policy->next_scene({map, belief, model, robot, 1.0}));
  state.SetLabel(policy->name());
}
BENCHMARK(BM_PolicyDecision)
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({2, 0})
    ->Args({3, 0})
    ->Args({2, 100})
    ->Args({-1, 150})
    ->Args({-1, 1000})
    ->Args({-2, 400})
    ->Args({-3, 1000})
    ->Args({-4, 150})
    ->Args({-4, 1000})
    ->Args({-5, 150})
    ->Args({-5, 1000})
    ->Unit(benchmark::kMicrosecond);

// The correlated-look robot's decision on the paper's map after 24 looks (a third of them
// "present"), its sub-cell positions covering the looked-at cells.
void BM_CorrelatedDecision(benchmark::State& state) {
  const GridMap map = map_with(100);
  SceneSensorModel model{0.975, 0.009, 1.74};
  model.visibility = camera_field_of_view(1.0);
  Agent agent(map, 1.0, CellBelief(Eigen::VectorXd::Constant(map.cells(), 1.0)),
              std::make_unique<InformationGainPolicy>(), model,
              std::make_unique<CorrelatedLooks>(map, model));
  int robot = 0;
  for (int s = 0; s < 24; ++s) {
    robot = agent.next_viewpoint(robot);
    agent.observe({robot, s % 3 == 0, {}}, 0.999);
  }
  for (auto _ : state) benchmark::DoNotOptimize(agent.next_viewpoint(robot));
}
BENCHMARK(BM_CorrelatedDecision)->Unit(benchmark::kMicrosecond);

// ---- Scaling with the map (results/figures/scaling.png) -------------------------------------

// A square block of k x k rooms of 5 x 5 cells (N = 25 k^2), each joined to its east and north
// neighbours by a door in the middle of the shared wall.
GridMap block_of_rooms(int cells) {
  const int k = static_cast<int>(std::lround(std::sqrt(cells / 25.0)));
  std::vector<RoomRect> rooms;
  std::vector<Door> doors;
  for (int j = 0; j < k; ++j) {
    for (int i = 0; i < k; ++i) {
      rooms.push_back({"r" + std::to_string(j * k + i), 5 * i, 5 * j, 5, 5});
      if (i > 0) doors.push_back({5 * i - 1, 5 * j + 2, 5 * i, 5 * j + 2});
      if (j > 0) doors.push_back({5 * i + 2, 5 * j - 1, 5 * i + 2, 5 * j});
    }
  }
  return GridMap(std::move(rooms), doors);
}

// One scene of a search, as the agent does it: choose the viewpoint (information gain with
// the room bound), take in the scene's answer (Eq. 6), check tau+ (the belief's mode). The
// belief starts uniform and a new search starts every 64 scenes; the answers are "absent"
// except every 17th. Counters: the map's and belief's heap bytes (glibc's allocated-bytes
// count before and after building them) and the viewpoints evaluated per scene.
void BM_ScenePerMapSize(benchmark::State& state) {
  const size_t heap_before = mallinfo2().uordblks;
  const GridMap map = block_of_rooms(static_cast<int>(state.range(0)));
  const SceneSensorModel model{0.975, 0.009, 1.74};  // the paper domain's calibration
  CellBelief belief(Eigen::VectorXd::Constant(map.cells(), 1.0));
  belief.track_regions(map.room_first_cells());  // as the agent's belief does
  const double bytes = static_cast<double>(mallinfo2().uordblks - heap_before);
  InformationGainPolicy policy;
  int robot = map.cells() / 2;
  uint64_t i = 0;
  double evaluated = 0;
  for (auto _ : state) {
    if (i % 64 == 0) belief.discard_observations();
    const int viewpoint = policy.next_scene({map, belief, model, robot, 1.0});
    evaluated += policy.last_evaluated();
    belief.observe_scene(map.field_of_view(viewpoint), model, i % 17 == 16);
    benchmark::DoNotOptimize(belief.probability(belief.mode()));
    robot = viewpoint;
    ++i;
  }
  state.counters["cells"] = map.cells();
  state.counters["map_and_belief_bytes"] = bytes;
  state.counters["evaluated_per_scene"] = evaluated / static_cast<double>(i);
}
BENCHMARK(BM_ScenePerMapSize)
    ->Arg(100)
    ->Arg(400)
    ->Arg(2500)
    ->Arg(10000)
    ->Unit(benchmark::kMicrosecond);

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
