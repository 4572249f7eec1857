// The multi-shot knowledge base (ground once, assign externals) must answer every query
// exactly as a fresh control does: same answer set, or the same error. Checked on random KBs
// (random class trees, defaults with exceptions, objects on objects) with random sequences of
// queries, so that assigning and un-assigning externals is exercised in every order.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <random>

#include "core/kb/knowledge_base.hpp"
#include "tests/test_support.hpp"

namespace aspomdp {
namespace {

nlohmann::json random_kb(std::mt19937_64& rng) {
  auto uniform = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  nlohmann::json kb;
  const int rooms = uniform(2, 5);
  for (int r = 0; r < rooms; ++r) kb["rooms"].push_back("r" + std::to_string(r));

  const int classes = uniform(2, 12);
  std::vector<int> parent(classes, -1);
  kb["classes"]["c0"] = nullptr;
  for (int c = 1; c < classes; ++c) {
    parent[c] = uniform(0, c - 1);
    kb["classes"]["c" + std::to_string(c)] = "c" + std::to_string(parent[c]);
  }
  auto descendants = [&](int c) {
    std::vector<int> out;
    for (int d = 0; d < classes; ++d) {
      if (d == c) continue;
      for (int x = d; x != -1; x = parent[x]) {
        if (x == c) {
          out.push_back(d);
          break;
        }
      }
    }
    return out;
  };

  kb["defaults"] = nlohmann::json::array();
  const int defaults = uniform(0, 3);
  for (int d = 0; d < defaults; ++d) {
    const int c = uniform(0, classes - 1);
    nlohmann::json rule = {{"class", "c" + std::to_string(c)},
                           {"room", "r" + std::to_string(uniform(0, rooms - 1))}};
    for (int e : descendants(c)) {
      const int kind = uniform(0, 5);
      if (kind == 0) rule["weak_exceptions"].push_back("c" + std::to_string(e));
      if (kind == 1) rule["strong_exceptions"].push_back("c" + std::to_string(e));
    }
    kb["defaults"].push_back(rule);
  }

  const int objects = uniform(2, 16);
  for (int o = 0; o < objects; ++o) {
    nlohmann::json object = {{"name", "o" + std::to_string(o)},
                             {"class", "c" + std::to_string(uniform(0, classes - 1))}};
    if (uniform(0, 3) == 0) object["room"] = "r" + std::to_string(uniform(0, rooms - 1));
    if (o > 0 && uniform(0, 6) == 0) object["on"] = "o" + std::to_string(uniform(0, o - 1));
    kb["objects"].push_back(object);
  }
  return kb;
}

KbQuery random_query(const KbSpec& kb, std::mt19937_64& rng) {
  auto uniform = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  KbQuery query = initial_query(kb, uniform(0, 3) != 0);
  const int extra = uniform(0, 4);
  for (int i = 0; i < extra; ++i) {
    query.observations.push_back({uniform(0, static_cast<int>(kb.objects.size()) - 1),
                                  uniform(0, static_cast<int>(kb.rooms.size()) - 1),
                                  uniform(1, kb.steps)});
  }
  if (uniform(0, 2) == 0 && !query.observations.empty()) {
    query.observations.erase(query.observations.begin() +
                             uniform(0, static_cast<int>(query.observations.size()) - 1));
  }
  return query;
}

// "ok:<atoms>", "error<kind>:<message>" for no answer set (the conflict found is deterministic),
// or just the kind for several answer sets (which two models clingo meets first depends on
// the solver's search history, so the message may name different literals).
std::string outcome(KnowledgeBase& kb, const KbQuery& query) {
  try {
    std::string text = "ok:";
    for (const std::string& atom : kb.answer(query).to_strings()) text += atom + " ";
    return text;
  } catch (const KbError& e) {
    const std::string kind = "error" + std::to_string(static_cast<int>(e.kind()));
    return e.kind() == KbError::Kind::several_answer_sets ? kind : kind + ":" + e.what();
  }
}

TEST(KbEquivalence, MultiShotMatchesFreshOnRandomKbs) {
  std::mt19937_64 rng(20150506);  // fixed: the paper's publication date
  int answered = 0, errors = 0;
  for (int k = 0; k < 40; ++k) {
    const nlohmann::json document = random_kb(rng);
    const KbSpec spec = parse_kb(document, "random" + std::to_string(k), {});
    FreshKnowledgeBase fresh(spec);
    MultiShotKnowledgeBase multishot(spec);
    for (int q = 0; q < 15; ++q) {
      const KbQuery query = random_query(spec, rng);
      const std::string expected = outcome(fresh, query);
      ASSERT_EQ(outcome(multishot, query), expected) << "KB " << document.dump() << " query " << q;
      (expected.rfind("ok:", 0) == 0 ? answered : errors) += 1;
    }
  }
  // The generator must exercise both outcomes, or the comparison proves little.
  EXPECT_GT(answered, 300);
  EXPECT_GT(errors, 5);
}

// What a trial relies on (experiments/trial_runner.cpp, snapshot_kb): when every observation
// is at step 1, the answer set at the last step of the full horizon is the one-step answer set
// with its step renumbered, and the two programs fail alike. Past step 1 only inertia acts.
std::string at_step(const std::string& outcome_text, int step) {
  if (outcome_text.rfind("ok:", 0) != 0) return outcome_text.substr(0, outcome_text.find(':'));
  const std::string suffix = "," + std::to_string(step) + ")";
  std::string kept = "ok:";
  size_t begin = 3;
  while (begin < outcome_text.size()) {
    const size_t end = outcome_text.find(' ', begin);
    const std::string atom = outcome_text.substr(begin, end - begin);
    if (atom.size() > suffix.size() &&
        atom.compare(atom.size() - suffix.size(), suffix.size(), suffix) == 0) {
      kept += atom.substr(0, atom.size() - suffix.size()) + ",*) ";
    }
    begin = end + 1;
  }
  return kept;
}

TEST(KbEquivalence, OneStepSnapshotEqualsTheLastStepWhenNothingIsObservedLater) {
  std::mt19937_64 rng(19);
  int answered = 0, errors = 0;
  for (int k = 0; k < 30; ++k) {
    const nlohmann::json document = random_kb(rng);
    KbSpec full = parse_kb(document, "random" + std::to_string(k), {});
    full.steps = 2 + k % 2;
    KbSpec snapshot = full;
    snapshot.steps = 1;
    FreshKnowledgeBase reference(full);
    MultiShotKnowledgeBase one_step(snapshot);
    for (int q = 0; q < 10; ++q) {
      const KbQuery query = random_query(snapshot, rng);  // every observation at step 1
      const std::string expected = at_step(outcome(reference, query), full.steps);
      ASSERT_EQ(at_step(outcome(one_step, query), 1), expected)
          << "KB " << document.dump() << " query " << q;
      (expected.rfind("ok:", 0) == 0 ? answered : errors) += 1;
    }
  }
  // Observations all at step 1 contradict each other often (one object, two rooms): both
  // outcomes must be well represented.
  EXPECT_GT(answered, 100);
  EXPECT_GT(errors, 50);
}

}  // namespace
}  // namespace aspomdp
