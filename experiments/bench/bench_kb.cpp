// One knowledge-base query on the paper-sized KB (configs/kb_paper.json: 50 objects, 4 rooms,
// 10 primary classes, defaults with the cookbook exception, 40 % of the objects' rooms known),
// three ways, side by side:
//   (a) spawning the clingo binary on the whole program (what a script would do),
//   (b) a fresh in-process control per query (FreshKnowledgeBase, the reference path),
//   (c) multi-shot: ground once, answer by assigning externals (MultiShotKnowledgeBase).
// The query is the one a trial asks (experiments/trial_runner.cpp): what is known, observed at
// step 1, on the one-step program a trial grounds. The *Revision variants ask the KB's own
// two-step program with a revision at step 2, the paper's prml case.
// Every variant reads the answer set back and builds the prior, so they do the same work.
// Run via scripts/bench, which reports medians over repetitions.
#include <benchmark/benchmark.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <vector>

#include "core/kb/knowledge_base.hpp"
#include "core/kb/prior.hpp"

namespace {

using namespace aspomdp;

const KbSpec& paper_kb() {  // two steps, as configs/kb_paper.json leaves the default
  static const KbSpec kb =
      load_kb(std::filesystem::path(ASPOMDP_SOURCE_DIR) / "configs/kb_paper.json");
  return kb;
}

const KbSpec& trial_kb() {  // what a trial grounds: the same KB at one step
  static const KbSpec kb = [] {
    KbSpec one_step = paper_kb();
    one_step.steps = 1;
    return one_step;
  }();
  return kb;
}

// 40 % knowledge: two of every five objects have a known room (spread over all rooms).
KbQuery paper_query() {
  const KbSpec& kb = paper_kb();
  KbQuery query;
  for (int i = 0; i < static_cast<int>(kb.objects.size()); ++i) {
    if (i % 5 < 2)
      query.observations.push_back({i, (i / 5) % static_cast<int>(kb.rooms.size()), 1});
  }
  return query;
}

// MultiShotKnowledgeBase remembers its last four answers, so a benchmark that cycled through
// fewer distinct queries would time the memory, not clingo. These are `base` with one more
// object known, a different one each (8 > 4): every answer is a real solve, and consecutive
// queries change externals, as consecutive trials do.
constexpr int kQueryVariants = 8;
std::vector<KbQuery> variants_of(const KbQuery& base, int room, int step) {
  std::vector<KbQuery> queries;
  for (int i = 0; static_cast<int>(queries.size()) < kQueryVariants; ++i) {
    if (i % 5 < 2) continue;  // already known in paper_query()
    KbQuery query = base;
    query.observations.push_back({i, room, step});
    queries.push_back(std::move(query));
  }
  return queries;
}

std::vector<KbQuery> grown_queries() { return variants_of(paper_query(), 3, 1); }

// A revision at step 2: an object unknown, and so placed by its default at step 1, is
// observed in room 3 at step 2.
KbQuery revised_query() {
  KbQuery query = paper_query();
  query.observations.push_back({2, 3, 2});
  return query;
}
std::vector<KbQuery> revised_queries() { return variants_of(paper_query(), 3, 2); }

void use(const KbSpec& kb, const asp::AnswerSet& answer, benchmark::State& state) {
  static const RoomCounter one_step_counter(trial_kb()), two_step_counter(paper_kb());
  const RoomCounter& counter = kb.steps == 1 ? one_step_counter : two_step_counter;
  const RoomPrior prior =
      room_prior(kb.classes, counter.count(answer), kb.classes.find("cookbook"));
  benchmark::DoNotOptimize(prior.prior.data());
  state.counters["answer_set_size"] = static_cast<double>(answer.size());
}

void query_by_subprocess(benchmark::State& state, const KbSpec& kb, const KbQuery& query) {
  const auto file = std::filesystem::temp_directory_path() / "aspomdp_bench_kb.lp";
  std::ofstream(file) << full_program_text(kb, query);
  const std::string command =
      std::string(CLINGO_EXECUTABLE) + " --outf=2 --models=2 " + file.string() + " 2>/dev/null";
  size_t atoms = 0;
  for (auto _ : state) {
    FILE* pipe = ::popen(command.c_str(), "r");
    std::string out;
    std::array<char, 65536> buffer{};
    size_t n = 0;
    while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
      out.append(buffer.data(), n);
    ::pclose(pipe);
    const auto json = nlohmann::json::parse(out);
    atoms = json["Call"][0]["Witnesses"][0]["Value"].size();
    benchmark::DoNotOptimize(atoms);
  }
  state.counters["answer_set_size"] = static_cast<double>(atoms);
}

void query_by_fresh_control(benchmark::State& state, const KbSpec& spec, const KbQuery& query) {
  FreshKnowledgeBase kb(spec);
  for (auto _ : state) use(kb.spec(), kb.answer(query), state);
}

void query_by_multishot(benchmark::State& state, const KbSpec& spec,
                        const std::vector<KbQuery>& queries) {
  MultiShotKnowledgeBase kb(spec);
  size_t i = 0;
  for (auto _ : state) use(kb.spec(), kb.answer(queries[i++ % queries.size()]), state);
}

void BM_Query_ClingoSubprocess(benchmark::State& state) {
  query_by_subprocess(state, trial_kb(), paper_query());
}
BENCHMARK(BM_Query_ClingoSubprocess)->Unit(benchmark::kMillisecond)->MinTime(0.5);

void BM_Query_FreshControl(benchmark::State& state) {
  query_by_fresh_control(state, trial_kb(), paper_query());
}
BENCHMARK(BM_Query_FreshControl)->Unit(benchmark::kMillisecond)->MinTime(0.5);

void BM_Query_MultiShot(benchmark::State& state) {
  query_by_multishot(state, trial_kb(), grown_queries());
}
BENCHMARK(BM_Query_MultiShot)->Unit(benchmark::kMillisecond)->MinTime(0.5);

void BM_Revision_ClingoSubprocess(benchmark::State& state) {
  query_by_subprocess(state, paper_kb(), revised_query());
}
BENCHMARK(BM_Revision_ClingoSubprocess)->Unit(benchmark::kMillisecond)->MinTime(0.5);

void BM_Revision_FreshControl(benchmark::State& state) {
  query_by_fresh_control(state, paper_kb(), revised_query());
}
BENCHMARK(BM_Revision_FreshControl)->Unit(benchmark::kMillisecond)->MinTime(0.5);

// Step-2 revisions of different objects, on the two-step program.
void BM_Revision_MultiShot(benchmark::State& state) {
  query_by_multishot(state, paper_kb(), revised_queries());
}
BENCHMARK(BM_Revision_MultiShot)->Unit(benchmark::kMillisecond)->MinTime(0.5);

// Only solving and reading back, without the prior: the share of (c) spent in clingo.
void BM_Query_MultiShotAnswerOnly(benchmark::State& state) {
  MultiShotKnowledgeBase kb(trial_kb());
  const std::vector<KbQuery> queries = grown_queries();
  size_t i = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(kb.answer(queries[i++ % queries.size()]).atoms.data());
}
BENCHMARK(BM_Query_MultiShotAnswerOnly)->Unit(benchmark::kMillisecond)->MinTime(0.5);

// ---- Scaling with the KB (results/figures/scaling.png) ----------------------------------------

// The paper KB with its objects repeated to `objects` (copies keep their class, and stand on
// the copy of what the original stands on), at one step, as a trial grounds it.
KbSpec kb_with(int objects) {
  KbSpec kb = trial_kb();
  const std::vector<KbObject> originals = kb.objects;
  const int n = static_cast<int>(originals.size());
  kb.objects.clear();
  for (int i = 0; i < objects; ++i) {
    KbObject o = originals[static_cast<size_t>(i % n)];
    o.name += "_" + std::to_string(i / n);
    if (o.on) *o.on += (i / n) * n;
    if (o.on && *o.on >= objects) o.on.reset();
    kb.objects.push_back(o);
  }
  return kb;
}

KbQuery query_for(const KbSpec& kb) {  // 40 % known, as paper_query()
  KbQuery query;
  for (int i = 0; i < static_cast<int>(kb.objects.size()); ++i) {
    if (i % 5 < 2)
      query.observations.push_back({i, (i / 5) % static_cast<int>(kb.rooms.size()), 1});
  }
  return query;
}

// Grounding: building the multi-shot control (parse, ground, prepare the externals).
void BM_KbGround(benchmark::State& state) {
  const KbSpec kb = kb_with(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    MultiShotKnowledgeBase ground(kb);
    benchmark::DoNotOptimize(&ground);
  }
  state.counters["objects"] = static_cast<double>(kb.objects.size());
}
BENCHMARK(BM_KbGround)->Arg(50)->Arg(200)->Arg(1000)->Unit(benchmark::kMillisecond);

// A trial's query on the grounded KB, cycling through more knowledge patterns than the KB
// remembers.
void BM_KbQuery(benchmark::State& state) {
  const KbSpec kb = kb_with(static_cast<int>(state.range(0)));
  MultiShotKnowledgeBase ground(kb);
  const std::vector<KbQuery> queries = variants_of(query_for(kb), 1, 1);
  size_t i = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(ground.answer(queries[i++ % queries.size()]).atoms.data());
  state.counters["objects"] = static_cast<double>(kb.objects.size());
}
BENCHMARK(BM_KbQuery)->Arg(50)->Arg(200)->Arg(1000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
