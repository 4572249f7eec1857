// The robot as the trial loop sees it: a cell belief (Eq. 6-7), a search policy and a learned
// scene model, plus the optional roles a strategy composes into it:
//
//   BeliefMerge       -- decisions use a belief merged from the POMDP belief
//                        (trust factor, ref. [2]); a MergeFeedback says whether the merge
//                        then replaces the POMDP belief
//   PriorReviser      -- the KB is revised now and then, giving a new cell prior
//                        (dynamic KB, Eq. 7)
//   ExistenceMonitor  -- is the target in the domain at all? (metareasoning, §III-D)
//
// The agent sees only what its sensors report (SceneReport) and what it is told; the world's
// truth stays in sim/. One verb per question the trial loop asks: where next, what follows
// from this scene, revise now, what is the best guess.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "core/scene/metareasoning.hpp"
#include "core/search/belief.hpp"
#include "core/search/grid_map.hpp"
#include "core/search/looks.hpp"
#include "core/search/search_policy.hpp"

namespace aspomdp {

// What the robot sensed in one scene.
struct SceneReport {
  int viewpoint = -1;
  bool present = false;         // the target detector's answer (the SP-POMDP hierarchy)
  std::vector<int> recognised;  // objects (KB indices) it recognised in the scene's centre cell
};

class BeliefMerge {
 public:
  virtual ~BeliefMerge() = default;
  // The belief that decisions (the search policy, the tau+ check, the final guess) use.
  virtual Eigen::VectorXd merge(const CellBelief& belief) const = 0;
};

// What becomes of a merge once decisions have it. Ref. [2] fuses its two beliefs without saying
// whether the fused one is kept, and the readings differ in how often the ASP belief enters:
// once per decision, or compounded over every step before it.
class MergeFeedback {
 public:
  virtual ~MergeFeedback() = default;
  // `merged` was just taken from the POMDP belief `belief`, after a change of it.
  virtual void taken(CellBelief& belief, const CellBelief& merged) const = 0;
};

// The POMDP belief stays the observations' own: each merge fuses them with the ASP belief once.
class FreshMerge final : public MergeFeedback {
 public:
  void taken(CellBelief&, const CellBelief&) const override {}
};

// The merge becomes the POMDP belief, as a filter carries its fused estimate forward: the ASP
// belief enters again at every step, and each observation's weight fades under it.
class RecursiveMerge final : public MergeFeedback {
 public:
  void taken(CellBelief& belief, const CellBelief& merged) const override { belief = merged; }
};

class PriorReviser {
 public:
  virtual ~PriorReviser() = default;
  // Told of every analysed scene, after the belief took it in.
  virtual void sensed(const SceneReport& report) = 0;
  // The `revision`-th revision (1, 2, ...): a new cell prior b^KB, or nothing when the KB
  // learnt nothing new.
  virtual std::optional<Eigen::VectorXd> revise(int revision) = 0;
  virtual double period() const = 0;  // time between revisions, > 0
  // §III-C2: "discard" resets b^O on a revision; "reuse" (false) keeps it.
  virtual bool discards_observations() const = 0;
  // The facts the last revision committed, (object, room) in the order learnt (for traces).
  virtual std::vector<std::pair<int, int>> last_committed() const { return {}; }
};

// Metareasoning (§III-D): feeds each scene's Eq. (9) likelihoods to an existence reasoner and
// says when p(not E | o) exceeds tau-. With a reference reasoner (the exact Eq. 10) it also
// measures the approximation's mean error over the trial.
class ExistenceMonitor {
 public:
  ExistenceMonitor(std::unique_ptr<ExistenceReasoner> reasoner,
                   std::unique_ptr<ExistenceReasoner> reference, double tau_minus);
  // `before` is the belief before this scene's update: Eq. (9) needs b_t; `inside[j]` is
  // O(o | target in fov[j].cell) and `outside` the same for every other cell. True: give up.
  bool observe(const CellBelief& before, std::span<const FovCell> fov,
               std::span<const double> inside, double outside);
  // Mean |p(not E | o) - reference| over the observations; NaN without a reference.
  double mean_error() const;
  double p_absent() const;  // p(not E | o) so far (Eq. 10), the prior's before any scene
  double tau_minus() const { return tau_minus_; }

 private:
  std::unique_ptr<ExistenceReasoner> reasoner_, reference_;
  double tau_minus_;
  double error_sum_ = 0;
  int error_steps_ = 0;
};

class Agent {
 public:
  // settle: the look model is more than tau+ sure that no looks could justify a claim (even
  // noise-free ones would leave every cell at or below tau+): stop, and report the best guess.
  enum class Verdict { search_on, claim, give_up, settle };

  // `tau_plus`: the trial's claim threshold, which whoever composes the robot resolves; the
  // robot keeps it for the trial, so every question it is asked stops at the same one.
  // `looks` null: independent looks with the model's learned visibilities (the paper's model).
  Agent(const GridMap& map, double move_time, CellBelief belief,
        std::unique_ptr<SearchPolicy> policy, SceneSensorModel model, double tau_plus,
        std::unique_ptr<LookModel> looks = nullptr);

  void merge_with(std::unique_ptr<BeliefMerge> merge, std::unique_ptr<MergeFeedback> feedback);
  void revise_with(std::unique_ptr<PriorReviser> reviser) { reviser_ = std::move(reviser); }
  void monitor_existence(std::unique_ptr<ExistenceMonitor> monitor) {
    existence_ = std::move(monitor);
  }

  // The viewpoint of the next scene, from where the robot stands; `time_left` is the time
  // before the trial's limit (planners that simulate episodes end them there, and at tau+).
  int next_viewpoint(int robot_cell, double time_left = std::numeric_limits<double>::infinity());
  // The scene's observation: the existence monitor sees it with the belief before the update,
  // then Eq. (6) with the look model's visibilities, then the look model and the reviser are
  // told. A cell above tau+ is claimed (the claim wins over
  // giving up); otherwise the monitor's verdict; otherwise settle when the look model is
  // more than tau+ sure that no looks could justify a claim.
  Verdict observe(const SceneReport& report);
  int claimed_cell() const { return claimed_; }
  double tau_plus() const { return tau_plus_; }
  // A revision (Eq. 7). False when the KB learnt nothing new.
  bool revise(int revision);
  // The decision belief's mode: what the robot reports when time runs out.
  int best_guess();
  // The mode best_guess() would report now, leaving the robot as it is: a fed-back merge is
  // not taken (it compounds only when the robot's own questions take it).
  int best_guess_unchanged() const;
  // Whether the robot's choices read the time left before the limit (its search policy's).
  bool reads_time_left() const { return policy_->reads_time_left(); }

  // The POMDP belief; with a RecursiveMerge, the last merge.
  const CellBelief& belief() const { return belief_; }
  // What decisions use: the merge of belief() when there is a BeliefMerge, else belief().
  const CellBelief& decision_belief();
  // p(not E | o) of the existence monitor; NaN for a robot that never gives up.
  double p_absent() const;
  const SceneSensorModel& model() const { return model_; }
  const LookModel& looks() const { return *looks_; }
  double revision_period() const { return reviser_ ? reviser_->period() : 0.0; }
  std::vector<std::pair<int, int>> last_committed() const {
    return reviser_ ? reviser_->last_committed() : std::vector<std::pair<int, int>>{};
  }
  // Whether SceneReport::recognised is read at all (by the reviser): the simulator spares the
  // recognition draw otherwise.
  bool uses_recognitions() const { return reviser_ != nullptr; }
  double existence_error() const;

 private:
  const GridMap& map_;
  double move_time_;
  CellBelief belief_;
  std::unique_ptr<SearchPolicy> policy_;
  SceneSensorModel model_;
  double tau_plus_;
  std::unique_ptr<LookModel> looks_;
  std::unique_ptr<BeliefMerge> merge_;
  std::unique_ptr<MergeFeedback> feedback_;
  std::unique_ptr<PriorReviser> reviser_;
  std::unique_ptr<ExistenceMonitor> existence_;
  std::optional<CellBelief> merged_;  // the merge of the current belief_, when up to date
  bool merged_stale_ = true;
  int claimed_ = -1;
};

}  // namespace aspomdp
