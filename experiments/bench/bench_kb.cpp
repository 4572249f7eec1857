// One knowledge-base query on the paper-sized KB (configs/kb_paper.json: 50 objects, 4 rooms,
// 10 primary classes, defaults with the cookbook exception, 40 % of the rooms known), three ways:
//   (a) spawning the clingo binary on the whole program (what a script would do),
//   (b) a fresh in-process control per query (FreshKnowledgeBase, the reference path),
//   (c) multi-shot: ground once, answer by assigning externals (MultiShotKnowledgeBase).
// Every variant reads the answer set back and builds the prior, so they do the same work.
// Run via scripts/bench, which reports medians over repetitions.
#include <benchmark/benchmark.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "core/knowledge_base.hpp"
#include "core/prior.hpp"

namespace {

using namespace aspomdp;

const KbSpec& paper_kb() {
  static const KbSpec kb = load_kb(std::filesystem::path(ASPOMDP_SOURCE_DIR) / "configs/kb_paper.json");
  return kb;
}

// 40 % knowledge: two of every five objects have a known room (spread over all rooms).
KbQuery paper_query() {
  const KbSpec& kb = paper_kb();
  KbQuery query;
  for (int i = 0; i < static_cast<int>(kb.objects.size()); ++i) {
    if (i % 5 < 2) query.observations.push_back({i, (i / 5) % static_cast<int>(kb.rooms.size()), 1});
  }
  return query;
}

// The same query plus one revision at step 2: alternating the two makes multi-shot change
// externals every iteration, as a trial with a dynamic KB does.
KbQuery revised_query() {
  KbQuery query = paper_query();
  query.observations.push_back({2, 3, 2});
  return query;
}

void use(const KbSpec& kb, const asp::AnswerSet& answer, benchmark::State& state) {
  static const RoomCounter counter(paper_kb());
  const RoomPrior prior = room_prior(kb.classes, counter.count(answer), kb.classes.find("cookbook"));
  benchmark::DoNotOptimize(prior.prior.data());
  state.counters["answer_set_size"] = static_cast<double>(answer.size());
}

void BM_Query_ClingoSubprocess(benchmark::State& state) {
  const KbSpec& kb = paper_kb();
  const auto file = std::filesystem::temp_directory_path() / "aspomdp_bench_kb.lp";
  std::ofstream(file) << full_program_text(kb, paper_query());
  const std::string command = std::string(CLINGO_EXECUTABLE) + " --outf=2 --models=2 " + file.string() + " 2>/dev/null";
  size_t atoms = 0;
  for (auto _ : state) {
    FILE* pipe = ::popen(command.c_str(), "r");
    std::string out;
    std::array<char, 65536> buffer{};
    size_t n = 0;
    while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) out.append(buffer.data(), n);
    ::pclose(pipe);
    const auto json = nlohmann::json::parse(out);
    atoms = json["Call"][0]["Witnesses"][0]["Value"].size();
    benchmark::DoNotOptimize(atoms);
  }
  state.counters["answer_set_size"] = static_cast<double>(atoms);
}
BENCHMARK(BM_Query_ClingoSubprocess)->Unit(benchmark::kMillisecond)->MinTime(0.5);

void BM_Query_FreshControl(benchmark::State& state) {
  FreshKnowledgeBase kb(paper_kb());
  const KbQuery query = paper_query();
  for (auto _ : state) use(kb.spec(), kb.answer(query), state);
}
BENCHMARK(BM_Query_FreshControl)->Unit(benchmark::kMillisecond)->MinTime(0.5);

void BM_Query_MultiShot(benchmark::State& state) {
  MultiShotKnowledgeBase kb(paper_kb());
  const KbQuery queries[2] = {paper_query(), revised_query()};
  size_t i = 0;
  for (auto _ : state) use(kb.spec(), kb.answer(queries[i++ & 1]), state);
}
BENCHMARK(BM_Query_MultiShot)->Unit(benchmark::kMillisecond)->MinTime(0.5);

// The same KB with a single time step (knowledge only grows: every observation is at step 1),
// alternating between two step-1 queries. clingo's cost is linear in the steps grounded.
void BM_Query_MultiShotOneStep(benchmark::State& state) {
  KbSpec one_step = paper_kb();
  one_step.steps = 1;
  MultiShotKnowledgeBase kb(one_step);
  KbQuery grown = paper_query();
  grown.observations.push_back({2, 3, 1});
  const KbQuery queries[2] = {paper_query(), grown};
  const RoomCounter counter(kb.spec());
  size_t i = 0;
  for (auto _ : state) {
    const asp::AnswerSet answer = kb.answer(queries[i++ & 1]);
    const RoomPrior prior = room_prior(kb.spec().classes, counter.count(answer),
                                       kb.spec().classes.find("cookbook"));
    benchmark::DoNotOptimize(prior.prior.data());
    state.counters["answer_set_size"] = static_cast<double>(answer.size());
  }
}
BENCHMARK(BM_Query_MultiShotOneStep)->Unit(benchmark::kMillisecond)->MinTime(0.5);

// Only solving and reading back, without the prior: the share of (c) spent in clingo.
void BM_Query_MultiShotAnswerOnly(benchmark::State& state) {
  MultiShotKnowledgeBase kb(paper_kb());
  const KbQuery queries[2] = {paper_query(), revised_query()};
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(kb.answer(queries[i++ & 1]).atoms.data());
}
BENCHMARK(BM_Query_MultiShotAnswerOnly)->Unit(benchmark::kMillisecond)->MinTime(0.5);

}  // namespace

BENCHMARK_MAIN();
