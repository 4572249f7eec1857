#include "core/agent/kb_prior.hpp"

namespace aspomdp {

namespace {

KbSpec one_step(KbSpec kb) {
  kb.steps = 1;
  return kb;
}

void check_object(const KbSpec& kb, int object, const char* what) {
  if (object < 0 || static_cast<size_t>(object) >= kb.objects.size()) {
    throw InputError(std::string(what) + ": object index " + std::to_string(object) +
                     " is not an object of the KB");
  }
}

void check_task(const KbSpec& kb, const SearchTask& task, const char* what) {
  check_object(kb, task.object, what);
  kb.classes.check_class(task.target_class, what);
}

}  // namespace

AnswerSetPriors::AnswerSetPriors(const KbSpec& kb) : kb_(one_step(kb)), counter_(kb_.spec()) {}

std::vector<bool> excluded_rooms(const KbSpec& kb, const asp::AnswerSet& hard, int object,
                                 bool defaults) {
  check_object(kb, object, "excluded_rooms");
  const KbObject& o = kb.objects[static_cast<size_t>(object)];
  std::vector<bool> excluded(kb.rooms.size(), false);
  for (size_t r = 0; r < kb.rooms.size(); ++r) {
    excluded[r] = hard.contains("-holds(in(" + o.name + "," + kb.rooms[r] + "),1)");
  }
  if (!defaults || o.on) return excluded;
  for (const DefaultRule& rule : kb.defaults) {
    if (!kb.classes.is_ancestor_or_self(rule.cls, o.cls)) continue;
    for (int e : rule.strong_exceptions) {
      if (kb.classes.is_ancestor_or_self(e, o.cls)) excluded[static_cast<size_t>(rule.room)] = true;
    }
  }
  return excluded;
}

KbPrior AnswerSetPriors::prior(const std::vector<Observation>& known, bool defaults,
                               const SearchTask& task, double epsilon, bool exclusions) {
  check_task(spec(), task, "AnswerSetPriors::prior");
  KbQuery query;
  query.use_defaults = defaults;
  query.observations = known;
  const asp::AnswerSet answer = kb_.answer(query);
  const RoomClassCounts counts = counter_.count(answer, task.object);
  KbPrior out;
  std::vector<bool> excluded;
  if (exclusions) {
    query.use_defaults = false;
    excluded = excluded_rooms(spec(), kb_.answer(query), task.object, defaults);
  }
  out.prior =
      room_prior(spec().classes, counts, task.target_class, epsilon, 1.0, excluded);  // Eq. (2)-(5)
  for (size_t r = 0; r < counts.rooms(); ++r) {
    const int n = counts.at(r, static_cast<size_t>(task.target_class));
    out.counts_of_target_class.push_back(n);
  }
  return out;
}

bool AnswerSetPriors::places_observed_instance(const std::vector<Observation>& known,
                                               const SearchTask& task) {
  check_task(spec(), task, "places_observed_instance");
  KbQuery query;
  query.use_defaults = false;
  query.observations = known;
  const RoomClassCounts counts = counter_.count(kb_.answer(query), task.object);
  for (size_t r = 0; r < counts.rooms(); ++r) {
    if (counts.at(r, static_cast<size_t>(task.target_class)) > 0) return true;
  }
  return false;
}

std::string AnswerSetPriors::conflict(const std::vector<Observation>& facts) {
  try {
    kb_.answer({.observations = facts, .use_defaults = false});
    return "";
  } catch (const KbError& e) {
    return e.what();
  }
}

Eigen::VectorXd spread_over_cells(const GridMap& map, const std::vector<double>& room_prior) {
  Eigen::VectorXd prior(map.cells());
  for (int c = 0; c < map.cells(); ++c) {
    const int room = map.room_of(c);
    prior[c] =
        room_prior[static_cast<size_t>(room)] / static_cast<double>(map.cells_of_room(room).size());
  }
  return prior;
}

KbReviser::KbReviser(AnswerSetPriors& kb, const GridMap& map, const Informant& informant,
                     SearchTask task, const std::vector<Observation>& known,
                     KbRevisionSettings settings, uint64_t seed, uint64_t trial)
    : kb_(kb),
      map_(map),
      informant_(informant),
      task_(task),
      settings_(settings),
      seed_(seed),
      trial_(trial) {
  for (const Observation& o : known) rooms_[o.object] = o.room;
  committed_ = rooms_;
}

void KbReviser::learn(int object, int room) {
  if (object == task_.object) return;  // the target is what the search itself finds
  auto [slot, added] = rooms_.try_emplace(object, room);
  if (added || slot->second != room) changed_ = true;
  slot->second = room;
  learnt_.emplace_back(object, room);
}

void KbReviser::sensed(const SceneReport& report) {
  const int room = map_.room_of(report.viewpoint);
  for (int object : report.recognised) learn(object, room);
}

std::vector<Observation> KbReviser::facts(const std::map<int, int>& rooms) const {
  std::vector<Observation> known;
  for (const auto& [object, room] : rooms) known.push_back({object, room, 1});
  return known;
}

KbPrior KbReviser::prior_of(const std::map<int, int>& rooms) {
  return kb_.prior(facts(rooms), settings_.defaults, task_, settings_.epsilon,
                   settings_.exclusions);
}

std::optional<Eigen::VectorXd> KbReviser::revise(int revision) {
  std::vector<int> unknown;
  const int objects = static_cast<int>(kb_.spec().objects.size());
  for (int o = 0; o < objects; ++o) {
    if (!rooms_.count(o) && o != task_.object) unknown.push_back(o);
  }
  Rng pick(seed_, trial_, Stream::revision, {static_cast<uint64_t>(revision)});
  for (int i = 0; i < settings_.count && !unknown.empty(); ++i) {
    const size_t j = pick.below(unknown.size());
    if (const std::optional<int> room = informant_.room_of(unknown[j], revision))
      learn(unknown[j], *room);
    unknown.erase(unknown.begin() + static_cast<long>(j));
  }
  last_committed_.clear();
  if (!changed_) return std::nullopt;
  changed_ = false;
  std::optional<KbPrior> kb;
  try {
    kb = prior_of(rooms_);
  } catch (const KbError&) {
    // Some commitment contradicts the KB: keep the consistent ones, in the order learnt.
    rooms_ = committed_;
    for (const auto& [object, room] : learnt_) {
      std::map<int, int> trial_rooms = rooms_;
      trial_rooms[object] = room;
      try {
        kb = prior_of(trial_rooms);
        rooms_ = std::move(trial_rooms);
      } catch (const KbError&) {
      }
    }
    if (!kb) kb = prior_of(rooms_);
  }
  for (const auto& [object, room] : learnt_) {
    const auto kept = rooms_.find(object);
    if (kept != rooms_.end() && kept->second == room) last_committed_.emplace_back(object, room);
  }
  committed_ = rooms_;
  learnt_.clear();
  return spread_over_cells(map_, kb->prior.prior_mixed);
}

}  // namespace aspomdp
