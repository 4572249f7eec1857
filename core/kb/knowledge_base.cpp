#include "core/kb/knowledge_base.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>

#include "core/base/text.hpp"
#include "core/kb/answer_cache.hpp"

namespace aspomdp {

// Generated at build time from core/kb/*.lp (see core/CMakeLists.txt).
extern const char* const kKbRulesLp;
extern const char* const kKbMultiShotLp;

namespace {

// --models=2: the paper assumes a single answer set, so ask for a second one to detect it.
const std::vector<std::string> kControlOptions = {"--models=2"};
// The hot path adds --heuristic=None: with the observations assigned, our axioms decide every
// atom by propagation alone (clasp reports 0 choices), so the decision heuristic's per-solve
// set-up over all variables is pure cost: 8-10 % of the instructions per query (callgrind,
// paper-sized KB). A KB that does need search still gets complete search, just unguided.
const std::vector<std::string> kMultiShotOptions = {"--models=2", "--heuristic=None"};

std::string observation_text(const KbSpec& kb, const Observation& o) {
  return "holds(in(" + kb.objects[o.object].name + "," + kb.rooms[o.room] + ")," +
         std::to_string(o.step) + ")";
}

void validate(const KbSpec& kb, const KbQuery& query) {
  for (const Observation& o : query.observations) {
    if (o.object < 0 || o.object >= static_cast<int>(kb.objects.size()) || o.room < 0 ||
        o.room >= static_cast<int>(kb.rooms.size()) || o.step < 1 || o.step > kb.steps) {
      throw std::out_of_range(kb.source + ": observation (object " + std::to_string(o.object) +
                              ", room " + std::to_string(o.room) + ", step " +
                              std::to_string(o.step) + ") is outside the domain");
    }
  }
}

// Smallest set of observations (by deletion) that still has no answer set: what the user must
// look at. Only on the error path, so the repeated solving does not matter.
std::vector<Observation> minimal_conflict(const KbQuery& query,
                                          const std::function<bool(const KbQuery&)>& satisfiable) {
  KbQuery trial = query;
  for (size_t i = trial.observations.size(); i-- > 0;) {
    KbQuery without = trial;
    without.observations.erase(without.observations.begin() + static_cast<long>(i));
    if (!satisfiable(without)) trial = std::move(without);
  }
  return trial.observations;
}

[[noreturn]] void report_unsatisfiable(const KbSpec& kb, const KbQuery& query,
                                       const std::function<bool(const KbQuery&)>& satisfiable) {
  KbQuery bare = query;
  bare.observations.clear();
  if (!satisfiable(bare)) {
    throw KbError(KbError::Kind::unsatisfiable,
                  kb.source +
                      ": the knowledge base has no answer set even without observations "
                      "(check its defaults" +
                      std::string(kb.programs.empty() ? "" : " and programs") + ")");
  }
  std::string facts;
  for (const Observation& o : minimal_conflict(query, satisfiable)) {
    facts += (facts.empty() ? "" : ", ") + observation_text(kb, o);
  }
  throw KbError(KbError::Kind::unsatisfiable,
                kb.source + ": the knowledge base has no answer set; conflicting facts: " + facts);
}

[[noreturn]] void report_several(const KbSpec& kb, const asp::SolveResult& result) {
  const std::vector<std::string> a = result.models[0].to_strings();
  const std::vector<std::string> b = result.models[1].to_strings();
  std::vector<std::string> only_a, only_b;
  std::set_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(only_a));
  std::set_difference(b.begin(), b.end(), a.begin(), a.end(), std::back_inserter(only_b));
  auto list = [](const std::vector<std::string>& atoms) {
    std::string out;
    for (size_t i = 0; i < atoms.size() && i < 4; ++i) out += (i ? ", " : "") + atoms[i];
    if (atoms.size() > 4) out += ", ...";
    return out.empty() ? std::string("nothing") : out;
  };
  // Answer sets can differ only in atoms that are not shown (holds/2 and -holds/2 are): a
  // choice in a user's program over atoms of its own, say.
  const std::string difference =
      only_a.empty() && only_b.empty()
          ? "they differ only in atoms other than holds/2 and -holds/2 (a choice or disjunction "
            "in an added program?)"
          : "one holds " + list(only_a) + " where another holds " + list(only_b);
  throw KbError(KbError::Kind::several_answer_sets,
                kb.source +
                    ": the knowledge base has more than one answer set (the paper assumes exactly "
                    "one); " +
                    difference + ": add an exception or a fact that decides between them");
}

asp::AnswerSet unique_answer(const KbSpec& kb, const KbQuery& query, asp::SolveResult result,
                             const std::function<bool(const KbQuery&)>& satisfiable) {
  if (result.models.empty()) report_unsatisfiable(kb, query, satisfiable);
  if (result.models.size() > 1) report_several(kb, result);
  return std::move(result.models.front());
}

// The KB's clingo budget. A grounding that explodes is almost always a user program (a rule
// like q(X+1) :- q(X)); without one, it is the domain's size that grows the ground program.
asp::Budget grounding_budget(const KbSpec& kb) {
  asp::Budget budget{.seconds = kb.grounding_seconds,
                     .megabytes = kb.grounding_megabytes,
                     .what = "grounding " + kb.source + "'s programs",
                     .suspects = ""};
  std::vector<std::string> names;
  for (const auto& p : kb.programs) names.push_back(p.filename().string());
  budget.suspects = names.empty() ? " (the KB's " + std::to_string(kb.objects.size()) +
                                        " objects x " + std::to_string(kb.rooms.size()) +
                                        " rooms x " + std::to_string(kb.steps) + " steps)"
                                  : " (" + join(names) + "?)";
  return budget;
}

void load_user_programs(const KbSpec& kb, asp::Control& control) {
  control.set_budget(grounding_budget(kb));
  for (const auto& program : kb.programs) {
    try {
      control.load(program.string());
    } catch (const asp::Error& e) {
      throw KbError(KbError::Kind::program, kb.source + ": program " + e.what());
    }
  }
}

template <typename Action>
auto as_program_error(const KbSpec& kb, Action&& action) {
  try {
    return action();
  } catch (const asp::Error& e) {
    throw KbError(KbError::Kind::program, kb.source + ": " + e.what());
  }
}

}  // namespace

const std::string& kb_rules_text() {
  static const std::string text = kKbRulesLp;
  return text;
}

KbQuery initial_query(const KbSpec& kb, bool use_defaults) {
  KbQuery query;
  query.use_defaults = use_defaults;
  for (size_t i = 0; i < kb.objects.size(); ++i) {
    if (kb.objects[i].room)
      query.observations.push_back({static_cast<int>(i), *kb.objects[i].room, 1});
  }
  return query;
}

std::string domain_facts(const KbSpec& kb) {
  std::string out;
  out.reserve(4096);
  for (const std::string& r : kb.rooms) out += "room(" + r + ").\n";
  for (size_t c = 0; c < kb.classes.size(); ++c) {
    out += "class(" + kb.classes.name(static_cast<int>(c)) + ").\n";
    if (const int p = kb.classes.parent(static_cast<int>(c)); p != ClassTree::kNone) {
      out += "subclass(" + kb.classes.name(static_cast<int>(c)) + "," + kb.classes.name(p) + ").\n";
    }
  }
  for (const KbObject& o : kb.objects) {
    out += "obj(" + o.name + "). is(" + o.name + "," + kb.classes.name(o.cls) + ").\n";
    if (o.on) out += "initially_on(" + o.name + "," + kb.objects[*o.on].name + ").\n";
  }
  for (size_t d = 0; d < kb.defaults.size(); ++d) {
    const DefaultRule& rule = kb.defaults[d];
    const std::string id = "d" + std::to_string(d + 1);
    out += "default_class(" + id + "," + kb.classes.name(rule.cls) + "). default_room(" + id + "," +
           kb.rooms[rule.room] + ").\n";
    for (int e : rule.weak_exceptions)
      out += "weak_exception(" + id + "," + kb.classes.name(e) + ").\n";
    for (int e : rule.strong_exceptions) {
      out += "strong_exception(" + id + "," + kb.classes.name(e) + ").\n";
    }
  }
  out += "step(1.." + std::to_string(kb.steps) + ").\n";
  return out;
}

std::string query_facts(const KbSpec& kb, const KbQuery& query) {
  std::string out;
  if (query.use_defaults) out += "use_defaults.\n";
  for (const Observation& o : query.observations) {
    out += "obs(in(" + kb.objects[o.object].name + "," + kb.rooms[o.room] + ")," +
           std::to_string(o.step) + ").\n";
  }
  return out;
}

std::string full_program_text(const KbSpec& kb, const KbQuery& query) {
  return kb_rules_text() + "\n" + domain_facts(kb) + query_facts(kb, query);
}

// ---- Reference path: a fresh control per query ----

FreshKnowledgeBase::FreshKnowledgeBase(KbSpec kb)
    : kb_(std::move(kb)), domain_(domain_facts(kb_)) {}

asp::SolveResult FreshKnowledgeBase::solve(const KbQuery& query) {
  validate(kb_, query);
  asp::Control control(kControlOptions);
  load_user_programs(kb_, control);
  return as_program_error(kb_, [&] {
    control.add("base", kKbRulesLp);
    control.add("base", domain_);
    control.add("base", query_facts(kb_, query));
    control.ground();
    return control.solve();
  });
}

asp::AnswerSet FreshKnowledgeBase::answer(const KbQuery& query) {
  return unique_answer(kb_, query, solve(query),
                       [this](const KbQuery& q) { return solve(q).satisfiable; });
}

// ---- Hot path: ground once, answer by externals ----

MultiShotKnowledgeBase::MultiShotKnowledgeBase(KbSpec kb)
    : kb_(std::move(kb)), control_(kMultiShotOptions) {
  load_user_programs(kb_, control_);
  as_program_error(kb_, [&] {
    control_.add("base", kKbRulesLp);
    control_.add("base", kKbMultiShotLp);
    control_.add("base", domain_facts(kb_));
    control_.ground();
    return 0;
  });
  use_defaults_literal_ = control_.literal(asp::Symbol::id("use_defaults"));
  const size_t objects = kb_.objects.size(), rooms = kb_.rooms.size();
  observation_literals_.assign(objects * rooms * static_cast<size_t>(kb_.steps), 0);
  assigned_true_.assign(observation_literals_.size(), 0);
  std::vector<asp::Symbol> room_symbols;
  for (const std::string& r : kb_.rooms) room_symbols.push_back(asp::Symbol::id(r));
  for (size_t o = 0; o < objects; ++o) {
    const asp::Symbol object = asp::Symbol::id(kb_.objects[o].name);
    for (size_t r = 0; r < rooms; ++r) {
      const asp::Symbol in = asp::Symbol::function("in", {object, room_symbols[r]});
      for (int s = 1; s <= kb_.steps; ++s) {
        const asp::Symbol atom = asp::Symbol::function("obs", {in, asp::Symbol::number(s)});
        observation_literal({static_cast<int>(o), static_cast<int>(r), s}) = control_.literal(atom);
      }
    }
  }
}

int32_t& MultiShotKnowledgeBase::observation_literal(const Observation& o) {
  const size_t index =
      (static_cast<size_t>(o.object) * kb_.rooms.size() + static_cast<size_t>(o.room)) *
          static_cast<size_t>(kb_.steps) +
      static_cast<size_t>(o.step - 1);
  return observation_literals_[index];
}

asp::SolveResult MultiShotKnowledgeBase::solve(const KbQuery& query) {
  validate(kb_, query);
  // Change only the externals whose truth differs from the previous query.
  std::vector<char> wanted(assigned_true_.size(), 0);
  for (const Observation& o : query.observations) {
    wanted[static_cast<size_t>(&observation_literal(o) - observation_literals_.data())] = 1;
  }
  for (size_t i = 0; i < wanted.size(); ++i) {
    if (wanted[i] != assigned_true_[i] && observation_literals_[i] != 0) {
      control_.assign_external(observation_literals_[i],
                               wanted[i] ? asp::Truth::true_value : asp::Truth::false_value);
    }
  }
  assigned_true_ = std::move(wanted);
  if (query.use_defaults != defaults_true_ && use_defaults_literal_ != 0) {
    control_.assign_external(use_defaults_literal_,
                             query.use_defaults ? asp::Truth::true_value : asp::Truth::false_value);
    defaults_true_ = query.use_defaults;
  }
  const auto start = std::chrono::steady_clock::now();
  asp::SolveResult result = as_program_error(kb_, [&] { return control_.solve(); });
  solve_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

asp::AnswerSet MultiShotKnowledgeBase::answer(const KbQuery& query) {
  for (const auto& r : recent_) {
    if (r && r->query == query) return r->answer;
  }
  if (cache_ != nullptr) {
    if (const asp::AnswerSet* known = cache_->find(program_, query)) {
      recent_[next_slot_++ % recent_.size()] = Remembered{query, *known};
      return *known;
    }
  }
  // solve() tracks the externals' truth itself, so answering from memory leaves it consistent.
  asp::AnswerSet answer = unique_answer(kb_, query, solve(query),
                                        [this](const KbQuery& q) { return solve(q).satisfiable; });
  recent_[next_slot_++ % recent_.size()] = Remembered{query, answer};
  if (cache_ != nullptr) cache_->store(program_, query, answer);
  return answer;
}

void MultiShotKnowledgeBase::share_answers(AnswerCache* cache) {
  cache_ = cache;
  if (cache_ == nullptr) return;
  // The program as the control holds it: the domain's facts and each user program's text.
  std::string text = domain_facts(kb_);
  std::vector<std::filesystem::path> files = kb_.programs;
  files.insert(files.end(), kb_.included.begin(), kb_.included.end());
  for (const std::filesystem::path& p : files) {
    std::ifstream in(p, std::ios::binary);
    text += "\n%% " + p.string() + "\n" + std::string(std::istreambuf_iterator<char>(in), {});
  }
  program_ = cache_->program(text);
}

}  // namespace aspomdp
