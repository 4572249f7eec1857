// The robot's KB as a trial uses it: what the robot knows (rooms of objects, observed at step
// 1) turned into the answer-set prior over rooms for its target (Eq. 2-5), and the dynamic
// KB's reviser that adds what it learns during the search (§III-C2, Eq. 7).
#pragma once

#include <Eigen/Core>
#include <map>
#include <optional>
#include <vector>

#include "core/agent/agent.hpp"
#include "core/base/random.hpp"
#include "core/kb/kb_spec.hpp"
#include "core/kb/knowledge_base.hpp"
#include "core/kb/prior.hpp"
#include "core/search/grid_map.hpp"

namespace aspomdp {

struct KbPrior {
  RoomPrior prior;
  std::vector<int> counts_of_target_class;  // per room
};

// What the robot searches for: one object of the KB, and its primary class.
struct SearchTask {
  int object = -1;
  int target_class = 0;
};

// One clingo control per instance (controls are not shared between threads).
class AnswerSetPriors {
 public:
  // A trial asks the KB about one situation: the objects it knows, each observed at step 1,
  // and nothing observed later. Past step 1 such an answer set only copies step 1 by inertia,
  // so the KB is grounded at a single step: it halves clingo's work per query
  // (tests/test_kb_equivalence checks that the one-step answer set equals the last step of the
  // full horizon's).
  explicit AnswerSetPriors(const KbSpec& kb);
  // The target never vouches for itself: its own object is left out of the counts.
  // `exclusions`: rooms where the answer set says the target cannot be get no support
  // (excluded_rooms below); off, the paper's Eq. 2-5.
  KbPrior prior(const std::vector<Observation>& known, bool defaults, const SearchTask& task,
                double epsilon, bool exclusions = false);
  // Eq. 8's answer-set evidence for existence: whether the answer set places an instance of
  // the target's class (other than the target) from what the robot was told, defaults left
  // out -- a default places every class somewhere, whether it exists here or not.
  bool places_observed_instance(const std::vector<Observation>& known, const SearchTask& task);
  // Whether these facts (every object's room, say) agree with the KB's rules: "" when they
  // do, else clingo's account of the conflict. Defaults are left out: they give way to facts.
  std::string conflict(const std::vector<Observation>& facts);
  const KbSpec& spec() const { return kb_.spec(); }
  // Answers shared with the other knowledge bases of this thread (null: none).
  void share_answers(AnswerCache* cache) { kb_.share_answers(cache); }
  double solve_seconds() const { return kb_.solve_seconds(); }  // in clingo so far

 private:
  MultiShotKnowledgeBase kb_;
  RoomCounter counter_;
};

// Negative knowledge about `object`, per room: the KB's hard conclusions -holds(in(object, r), 1)
// in `hard`, an answer set without defaults (with them, every object placed by a default would
// be "not" in all other rooms); and, when `defaults` is on, the room of each default whose
// strong exception covers the object's class ("cookbooks are not in the study"), unless the
// object stands on another (then its support decides).
std::vector<bool> excluded_rooms(const KbSpec& kb, const asp::AnswerSet& hard, int object,
                                 bool defaults);

// A room prior spread uniformly over each room's cells.
Eigen::VectorXd spread_over_cells(const GridMap& map, const std::vector<double>& room_prior);

// What the robot learns about an object it asks after at a revision (the paper: "to simulate
// learning from sensor inputs"): the room it is told, or nothing when nobody can say.
class Informant {
 public:
  virtual ~Informant() = default;
  virtual std::optional<int> room_of(int object, int revision) const = 0;
};

// The dynamic KB: every `period` the robot asks about `count` randomly chosen objects whose
// room it does not know, adds what it recognised in the scenes analysed since (commitments:
// the room of the scene's viewpoint), and re-solves the KB; the new room prior enters Eq. (7).
// A later fact about an object replaces an earlier one, so the KB never holds two rooms for it.
// Sensing is noisy: a commitment that contradicts the KB (a book seen in the bedroom while the
// shelf it stands on is known to be in the office) leaves it without an answer set. Such a
// revision keeps what it can: the new facts are tried one at a time, in the order learnt, and
// each that contradicts the KB with the ones kept before it is rejected.
struct KbRevisionSettings {
  double period = 20;
  int count = 2;
  bool defaults = true;
  bool exclusions = false;
  bool discard_observations = false;
  double epsilon = 0.05;
};

class KbReviser final : public PriorReviser {
 public:
  KbReviser(AnswerSetPriors& kb, const GridMap& map, const Informant& informant, SearchTask task,
            const std::vector<Observation>& known, KbRevisionSettings settings, uint64_t seed,
            uint64_t trial);
  void sensed(const SceneReport& report) override;
  std::optional<Eigen::VectorXd> revise(int revision) override;
  double period() const override { return settings_.period; }
  bool discards_observations() const override { return settings_.discard_observations; }
  std::vector<std::pair<int, int>> last_committed() const override { return last_committed_; }

 private:
  void learn(int object, int room);
  std::vector<Observation> facts(const std::map<int, int>& rooms) const;
  KbPrior prior_of(const std::map<int, int>& rooms);

  AnswerSetPriors& kb_;
  const GridMap& map_;
  const Informant& informant_;
  SearchTask task_;
  KbRevisionSettings settings_;
  uint64_t seed_, trial_;
  std::map<int, int> rooms_;                 // object -> the room the robot believes
  std::map<int, int> committed_;             // rooms_ as of the last revision the KB accepted
  std::vector<std::pair<int, int>> learnt_;  // (object, room) since then, in order
  std::vector<std::pair<int, int>> last_committed_;  // what the last revision kept of learnt_
  bool changed_ = false;
};

}  // namespace aspomdp
