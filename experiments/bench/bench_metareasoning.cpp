// One metareasoning update (observe + p_absent) per approach; `sampling` at 1000 samples is
// the target (<= 20 us per step).
#include <benchmark/benchmark.h>

#include "core/metareasoning.hpp"

namespace {

using namespace aspomdp;

void update(benchmark::State& state, const char* approach, int samples) {
  MetareasoningSettings settings;
  settings.approach = approach;
  settings.prior = {6, 2};
  settings.initial_samples = samples;
  settings.max_samples = samples;  // fixed count: measure the update, not growth
  settings.tau_minus = 0.99;
  auto reasoner = make_existence_reasoner(settings, Rng(1, 0, Stream::strategy));
  uint64_t i = 0;
  for (auto _ : state) {
    // Mostly "absent" scenes with a little mass in view, as in a search for a missing target.
    const bool present = (i++ % 17) == 0;
    reasoner->observe(step_likelihood(present, present ? 0.02 : 0.08, 0.9, 0.05, 0.95));
    benchmark::DoNotOptimize(reasoner->p_absent());
  }
}
void BM_Update_Expectation(benchmark::State& s) { update(s, "expectation", 1); }
void BM_Update_UpperBound(benchmark::State& s) { update(s, "upper_bound", 1); }
void BM_Update_Sampling1000(benchmark::State& s) { update(s, "sampling", 1000); }
void BM_Update_Exact(benchmark::State& s) { update(s, "exact", 1); }
BENCHMARK(BM_Update_Expectation);
BENCHMARK(BM_Update_UpperBound);
BENCHMARK(BM_Update_Sampling1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Update_Exact)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
