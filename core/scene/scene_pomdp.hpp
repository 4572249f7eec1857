// Scene processing: the SP-POMDP of §III-B (paper ref. [28]), two levels.
//
// Lower level (LL), one per region of interest (ROI): states {target, not target}; actions are
// visual operators (colour, shape, feature matching, ...) each with a time cost and a 2x2
// confusion matrix, plus the terminal answers "target" / "not target". Solved by finite-horizon
// value iteration over the 2-state belief p = P(target) on a uniform grid (linear
// interpolation between grid points).
//
// Higher level (HL): which of the scene's M ROIs holds the target, or none. Actions: examine
// ROI j (run the LL policy on it to termination; its answer is the HL observation), or declare
// "ROI j" / "none". The HL observation model is the LL policy's confusion, computed exactly
// from the LL model (not assumed). Solved by exact expectimax over the HL belief to a finite
// horizon; the policy is stored as a tree keyed by the history of (ROI, answer) pairs.
//
// The scene's emergent rates -- P(scene says "present" | target among the ROIs),
// P("present" | target not in the scene) and the expected times -- are what the visual-search
// level uses.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace aspomdp {

struct VisualOperator {
  std::string name;
  double time = 1.0;          // simulation time units per application
  double p_yes_target = 0.9;  // P(operator says "match" | ROI holds the target)
  double p_yes_other = 0.1;   // P(operator says "match" | ROI holds something else)
};

struct LowLevelModel {
  std::vector<VisualOperator> operators;
  double prior_target = 0.5;     // belief that the ROI holds the target when LL starts
  double reward_correct = 10.0;  // terminal answer right
  double reward_wrong = -20.0;   // terminal answer wrong (a false "target" is costly)
  double time_cost = 1.0;        // reward per time unit spent on operators (subtracted)
  int horizon = 8;               // at most this many operator applications, then answer
  int grid_points = 2001;        // belief grid resolution (>= 3)
};

// One decision of the LL policy.
struct LowLevelAction {
  enum class Kind { apply_operator, answer_target, answer_not_target };
  Kind kind = Kind::answer_not_target;
  int operator_index = -1;  // for apply_operator
};

// The LL policy's emergent behaviour from its prior: exact, by enumerating the policy tree.
struct LowLevelConfusion {
  double p_yes_given_target = 0;    // P(answer "target" | ROI holds target)
  double p_yes_given_other = 0;     // P(answer "target" | ROI holds something else)
  double expected_time_target = 0;  // E[operator time | target]
  double expected_time_other = 0;   // E[operator time | other]
};

class LowLevelPolicy {
 public:
  explicit LowLevelPolicy(
      LowLevelModel model);  // solves; throws std::invalid_argument on a bad model

  // Best action with `steps_left` operator applications still allowed (0 forces an answer).
  LowLevelAction action(double belief_target, int steps_left) const;
  double value(double belief_target, int steps_left) const;  // V_{steps_left}(p), interpolated
  // Bayes update of p = P(target) after operator k said yes/no.
  double update(double belief_target, int operator_index, bool said_yes) const;

  const LowLevelModel& model() const { return model_; }
  LowLevelConfusion confusion() const;  // from model().prior_target with the full horizon

  // Runs the policy on one ROI. `observe(k)` returns operator k's yes/no on this ROI (the
  // world answers, with its own noise). Returns the answer; adds the operator time to *time.
  bool run(const std::function<bool(int)>& observe, double* time) const;

 private:
  void build_run_tree();

  LowLevelModel model_;
  std::vector<std::vector<double>> values_;  // [steps_left][grid point]
  std::vector<std::vector<LowLevelAction>> actions_;
  // run()'s walk, precomputed: from the prior, the belief after each answer sequence is fixed,
  // so the actions along every run form a tree (nodes of equal (steps left, belief) shared).
  // Empty when it would pass kMaxRunTree nodes; run() then decides on line, as the tree does.
  struct RunNode {
    LowLevelAction action;
    int child_yes = -1, child_no = -1;
  };
  static constexpr size_t kMaxRunTree = size_t{1} << 16;
  std::vector<RunNode> run_tree_;
};

struct HighLevelModel {
  int max_rois = 4;              // scenes with more ROIs are not expected; policies up to this
  double prior_none = 0.5;       // P(target in none of the ROIs) when HL starts
  double reward_correct = 10.0;  // declare the right ROI (or "none" correctly)
  double reward_wrong = -20.0;   // declare a wrong ROI, or "none" when the target is there
  double time_cost = 1.0;        // per expected LL time unit
  int horizon = 6;               // at most this many ROI examinations, then declare
};

// What the scene reports to the visual-search level.
struct SceneResult {
  bool present = false;  // HL declared an ROI
  int roi = -1;          // which, when present
  double time = 0;       // total operator time spent
};

struct SceneConfusion {
  double p_present_given_target = 0;  // target is one of the ROIs (uniformly which)
  double p_present_given_absent = 0;  // none of the ROIs is the target
  double expected_time_target = 0;
  double expected_time_absent = 0;
};

class ScenePolicy {
 public:
  ScenePolicy(LowLevelPolicy low_level, HighLevelModel model);  // solves the HL for 1..max_rois

  // Runs HL + LL on a scene with `rois` ROIs (1..max_rois; 0 ROIs reports absent at no time).
  // `observe(roi, k)` returns operator k's yes/no on ROI `roi`.
  SceneResult run(int rois, const std::function<bool(int, int)>& observe) const;

  // Exact emergent rates for a scene with `rois` ROIs, from the models (no sampling).
  SceneConfusion confusion(int rois) const;

  const LowLevelConfusion& low_level_confusion() const { return low_level_confusion_; }
  const HighLevelModel& model() const { return model_; }

 private:
  // HL policy trees, one per ROI count (implementation detail; see scene_pomdp.cpp). Histories
  // with the same answer counts per ROI have the same belief and share a node, so a "tree" is
  // a DAG in breadth-first order (children have larger indices than their parents).
  struct TreeNode {
    int action = -1;     // ROI to examine, or -1 for "declare"
    int declare = -1;    // when declaring: ROI index, or -1 for "none"
    int child_yes = -1;  // node index after the examined ROI answered "target"
    int child_no = -1;
  };
  LowLevelPolicy low_level_;
  HighLevelModel model_;
  LowLevelConfusion low_level_confusion_;
  std::vector<std::vector<TreeNode>> trees_;  // [rois] -> nodes, root at index 0
};

}  // namespace aspomdp
