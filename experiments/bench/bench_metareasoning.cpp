// One metareasoning update (observe + p_absent) per approach. A reasoner lives for one
// search: a new one every 64 observations, so that the evidence stays in the range searches
// reach (64 mostly-absent scenes take p(not E | o) from 0.25 to about 0.85). Building it (for
// `sampling` its first draws, for `exact` the prior's grid) is timed on its own below.
#include <benchmark/benchmark.h>

#include "core/scene/metareasoning.hpp"

namespace {

using namespace aspomdp;

void update(benchmark::State& state, const char* approach, int samples) {
  MetareasoningSettings settings;
  settings.approach = approach;
  settings.prior = {6, 2};
  settings.initial_samples = samples;
  settings.max_samples = samples;  // fixed count: measure the update, not growth
  settings.tau_minus = 0.99;
  std::unique_ptr<ExistenceReasoner> reasoner;
  uint64_t i = 0;
  double p_absent = 0;
  for (auto _ : state) {
    if (i % 64 == 0) {
      state.PauseTiming();
      reasoner = make_existence_reasoner(settings, Rng(1, i, Stream::strategy));
      state.ResumeTiming();
    }
    // Mostly "absent" scenes with a little mass in view, as in a search for a missing target.
    const bool present = (i++ % 17) == 0;
    reasoner->observe(step_likelihood(present, present ? 0.02 : 0.03, 0.9, 0.05, 0.95));
    benchmark::DoNotOptimize(reasoner->p_absent());
    if (i % 64 == 63) p_absent += reasoner->p_absent();
  }
  state.counters["p_absent_at_64"] = p_absent / static_cast<double>(i / 64);
}
void BM_Update_Expectation(benchmark::State& s) { update(s, "expectation", 1); }
void BM_Update_UpperBound(benchmark::State& s) { update(s, "upper_bound", 1); }
void BM_Update_Sampling1000(benchmark::State& s) { update(s, "sampling", 1000); }
void BM_Update_Exact(benchmark::State& s) { update(s, "exact", 1); }
BENCHMARK(BM_Update_Expectation);
BENCHMARK(BM_Update_UpperBound);
BENCHMARK(BM_Update_Sampling1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Update_Exact)->Unit(benchmark::kMicrosecond);

// A new reasoner, as each metareasoning trial builds one (a beta(6, 2) prior).
void build(benchmark::State& state, const char* approach, int samples) {
  MetareasoningSettings settings;
  settings.approach = approach;
  settings.prior = {6, 2};
  settings.initial_samples = samples;
  settings.max_samples = samples;
  uint64_t i = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(make_existence_reasoner(settings, Rng(1, i++, Stream::strategy)));
}
void BM_New_Sampling1000(benchmark::State& s) { build(s, "sampling", 1000); }
void BM_New_Exact(benchmark::State& s) { build(s, "exact", 1); }
BENCHMARK(BM_New_Sampling1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_New_Exact)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
