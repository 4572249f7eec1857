// The SP-POMDP of §III-B: a lower-level (LL) POMDP per ROI solved by grid value iteration, and a
// higher-level (HL) POMDP over the scene's ROIs solved by exact expectimax. See scene_pomdp.hpp.
//
// Design decisions worth knowing when reading the numbers this produces:
//
// * LL `action(p, h)` re-evaluates the one-step backup exactly at p against the interpolated
//   V_{h-1}, instead of copying the action of the nearest grid point. The policy is then a
//   function of p alone (not of where the grid happens to put its points), so run() and
//   confusion() -- which visit beliefs reached by exact Bayes updates, almost never grid points
//   -- agree with each other and with value(). On a grid point the stored argmax is returned;
//   it was computed by the very same backup, so the two paths cannot disagree.
// * Ties: differences below kTieTolerance (relative) count as ties, so that rounding noise
//   cannot make a useless operator look worth applying. On a tie, answering beats applying an
//   operator, a lower operator index beats a higher one, and "not target" beats "target" (with
//   rewards that are symmetric in the two answers, p = 0.5 is the only tie, and a false
//   "target" sends the robot on a detour). HL likewise: declaring beats examining, "none"
//   beats declaring an ROI, and a lower ROI index beats a higher one.
// * HL cost of examining ROI j: time_cost * (b(j) * E[LL time | target] + (1 - b(j)) *
//   E[LL time | other]), i.e. the LL run's expected time under the current HL belief. The
//   per-state expected times come from the exact LL confusion, like the observation model.
// * HL beliefs depend only on how often each ROI answered "target" / "not target" (the LL runs
//   are independent given the state), not on the order. The expectimax is memoised on these
//   counts, up to a permutation of the ROIs (they are exchangeable), and the stored policy
//   shares one node per reachable count vector: a DAG, walked exactly like the history tree
//   it represents, but never larger than the 2^(horizon+1) - 1 nodes of that tree (the policy
//   fixes one ROI per node) nor than the number of count vectors, C(horizon + 2M, 2M).
#include "core/scene/scene_pomdp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>

namespace aspomdp {
namespace {

// Relative size below which two values are a tie (see the file comment).
constexpr double kTieTolerance = 1e-9;

bool clearly_greater(double candidate, double incumbent) {
  return candidate > incumbent + kTieTolerance * (1.0 + std::abs(incumbent));
}

bool is_probability(double x) { return x >= 0.0 && x <= 1.0; }  // false for NaN
bool is_nonnegative(double x) { return x >= 0.0 && std::isfinite(x); }

void require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument(message);
}

// The reward structure both levels share.
void validate_rewards(const std::string& model, double reward_correct, double reward_wrong,
                      double time_cost, int horizon) {
  require(
      std::isfinite(reward_correct) && std::isfinite(reward_wrong) && reward_correct > reward_wrong,
      model + ": reward_correct must exceed reward_wrong, got " + std::to_string(reward_correct) +
          " <= " + std::to_string(reward_wrong));
  require(is_nonnegative(time_cost),
          model + ": time_cost must be >= 0, got " + std::to_string(time_cost));
  require(horizon >= 0, model + ": horizon must be >= 0, got " + std::to_string(horizon));
}

void validate(const LowLevelModel& m) {
  require(!m.operators.empty(), "LowLevelModel: at least one visual operator is needed");
  for (size_t k = 0; k < m.operators.size(); ++k) {
    const VisualOperator& op = m.operators[k];
    const std::string which =
        "LowLevelModel: operator " + std::to_string(k) + " ('" + op.name + "')";
    require(is_probability(op.p_yes_target),
            which + ": p_yes_target must lie in [0, 1], got " + std::to_string(op.p_yes_target));
    require(is_probability(op.p_yes_other),
            which + ": p_yes_other must lie in [0, 1], got " + std::to_string(op.p_yes_other));
    require(is_nonnegative(op.time), which + ": time must be >= 0, got " + std::to_string(op.time));
  }
  require(is_probability(m.prior_target),
          "LowLevelModel: prior_target must lie in [0, 1], got " + std::to_string(m.prior_target));
  validate_rewards("LowLevelModel", m.reward_correct, m.reward_wrong, m.time_cost, m.horizon);
  require(m.grid_points >= 3,
          "LowLevelModel: grid_points must be >= 3, got " + std::to_string(m.grid_points));
}

void validate(const HighLevelModel& m) {
  require(m.max_rois >= 1,
          "HighLevelModel: max_rois must be >= 1, got " + std::to_string(m.max_rois));
  require(is_probability(m.prior_none),
          "HighLevelModel: prior_none must lie in [0, 1], got " + std::to_string(m.prior_none));
  validate_rewards("HighLevelModel", m.reward_correct, m.reward_wrong, m.time_cost, m.horizon);
}

void require_belief(double p) {
  if (!is_probability(p)) {
    throw std::invalid_argument("LowLevelPolicy: belief must lie in [0, 1], got " +
                                std::to_string(p));
  }
}

// ---- lower level ----------------------------------------------------------------------------

double grid_point(int i, int points) { return static_cast<double>(i) / (points - 1); }

double interpolate(const std::vector<double>& values, double p) {
  const int points = static_cast<int>(values.size());
  const double x = p * (points - 1);
  const int i = std::clamp(static_cast<int>(std::floor(x)), 0, points - 2);
  const double frac = x - i;
  return values[static_cast<size_t>(i)] +
         frac * (values[static_cast<size_t>(i) + 1] - values[static_cast<size_t>(i)]);
}

double probability_of(const VisualOperator& op, double p, bool said_yes) {
  const double yes = p * op.p_yes_target + (1 - p) * op.p_yes_other;
  return said_yes ? yes : p * (1 - op.p_yes_target) + (1 - p) * (1 - op.p_yes_other);
}

// An observation the model deems impossible carries no usable evidence: keep the belief, so
// that run() survives a world noisier than the model.
double bayes(const VisualOperator& op, double p, bool said_yes) {
  const double joint = said_yes ? p * op.p_yes_target : p * (1 - op.p_yes_target);
  const double evidence = probability_of(op, p, said_yes);
  return evidence > 0 ? joint / evidence : p;
}

struct Backup {
  LowLevelAction action;
  double value = 0;
};

Backup answer_now(const LowLevelModel& m, double p) {
  const double say_target = p * m.reward_correct + (1 - p) * m.reward_wrong;
  const double say_other = (1 - p) * m.reward_correct + p * m.reward_wrong;
  Backup best{{LowLevelAction::Kind::answer_not_target, -1}, say_other};
  if (clearly_greater(say_target, say_other))
    best = {{LowLevelAction::Kind::answer_target, -1}, say_target};
  return best;
}

// V_h(p) = max(V_0(p), max_k [-time_cost*time_k + sum_o P(o|p,k) V_{h-1}(p'_{k,o})]), with
// V_{h-1} interpolated on the grid; `next` is null for h = 0.
Backup backup(const LowLevelModel& m, const std::vector<double>* next, double p) {
  Backup best = answer_now(m, p);
  if (next == nullptr) return best;
  for (size_t k = 0; k < m.operators.size(); ++k) {
    const VisualOperator& op = m.operators[k];
    // An uninformative operator leaves p unchanged, so applying it is worth V_{h-1}(p) - cost
    // <= V_h(p): never strictly better, exactly. On the grid, though, the interpolated
    // V_{h-1}(p) overestimates the convex V near a kink and could make a free one look useful.
    if (op.p_yes_target == op.p_yes_other) continue;
    double q = -m.time_cost * op.time;
    for (const bool said_yes : {true, false}) {
      const double likelihood = probability_of(op, p, said_yes);
      if (likelihood > 0) q += likelihood * interpolate(*next, bayes(op, p, said_yes));
    }
    if (clearly_greater(q, best.value)) {
      best = {{LowLevelAction::Kind::apply_operator, static_cast<int>(k)}, q};
    }
  }
  return best;
}

void enumerate_policy_tree(const LowLevelPolicy& policy, double p, int steps_left,
                           double mass_target, double mass_other, double time,
                           LowLevelConfusion& out) {
  if (mass_target == 0 && mass_other == 0) return;  // unreachable under either state
  const LowLevelAction a = policy.action(p, steps_left);
  if (a.kind != LowLevelAction::Kind::apply_operator) {
    if (a.kind == LowLevelAction::Kind::answer_target) {
      out.p_yes_given_target += mass_target;
      out.p_yes_given_other += mass_other;
    }
    out.expected_time_target += mass_target * time;
    out.expected_time_other += mass_other * time;
    return;
  }
  const VisualOperator& op = policy.model().operators[static_cast<size_t>(a.operator_index)];
  for (const bool said_yes : {true, false}) {
    const double given_target = said_yes ? op.p_yes_target : 1 - op.p_yes_target;
    const double given_other = said_yes ? op.p_yes_other : 1 - op.p_yes_other;
    enumerate_policy_tree(policy, policy.update(p, a.operator_index, said_yes), steps_left - 1,
                          mass_target * given_target, mass_other * given_other, time + op.time,
                          out);
  }
}

// ---- higher level ---------------------------------------------------------------------------

// Memoised expectimax over HL beliefs, keyed by answer counts: counts[2j] = "target" answers
// from ROI j, counts[2j + 1] = "not target" answers.
class HighLevelSearch {
 public:
  struct Decision {
    double value = 0;
    int examine = -1;       // ROI to examine, or -1 to declare now
    int best_declare = -1;  // best declaration here (ROI, or -1 for none), even when examining
  };
  using Counts = std::vector<int>;

  HighLevelSearch(const HighLevelModel& model, const LowLevelConfusion& ll, int rois)
      : model_(model), ll_(ll), rois_(rois) {}

  // b over ROI 0..M-1 holding the target and, last, none. Computed from the counts directly
  // (not by sequential updates) so each count vector has one canonical belief.
  std::vector<double> belief(const Counts& counts) const {
    std::vector<double> b(static_cast<size_t>(rois_) + 1);
    const double per_roi = (1 - model_.prior_none) / rois_;
    double total = 0;
    for (int s = 0; s <= rois_; ++s) {
      double mass = s < rois_ ? per_roi : model_.prior_none;
      for (int j = 0; j < rois_; ++j) {
        const double yes = j == s ? ll_.p_yes_given_target : ll_.p_yes_given_other;
        mass *= std::pow(yes, counts[2 * static_cast<size_t>(j)]) *
                std::pow(1 - yes, counts[2 * static_cast<size_t>(j) + 1]);
      }
      b[static_cast<size_t>(s)] = mass;
      total += mass;
    }
    if (total > 0) {
      for (double& x : b) x /= total;
    }
    return b;
  }

  double p_yes(const std::vector<double>& b, int roi) const {
    const double here = b[static_cast<size_t>(roi)];
    return here * ll_.p_yes_given_target + (1 - here) * ll_.p_yes_given_other;
  }

  // V(counts), the expectimax value. ROIs are exchangeable (uniform prior, one LL model), so
  // the value is memoised on the sorted multiset of per-ROI counts: permuted histories share
  // one entry. M = 4, horizon = 6 needs at most 247 entries (of 3003 count vectors); M = 6,
  // horizon = 12 at most 12902 (of 2.7 million).
  double value(const Counts& counts) {
    std::vector<std::pair<int, int>> pairs;
    for (size_t j = 0; j < counts.size(); j += 2) pairs.emplace_back(counts[j], counts[j + 1]);
    std::sort(pairs.begin(), pairs.end());
    Counts key;
    for (const auto& [yes, no] : pairs) key.insert(key.end(), {yes, no});
    if (const auto it = memo_.find(key); it != memo_.end()) return it->second;
    const double v = decide(counts).value;
    memo_.emplace(std::move(key), v);
    return v;
  }

  // The best action for these very counts (ROI indices matter here, for the tie rule).
  Decision decide(const Counts& counts) {
    const std::vector<double> b = belief(counts);
    int used = 0;
    for (const int c : counts) used += c;
    Decision d = best_declaration(b);
    if (used >= model_.horizon) return d;
    const auto same_counts = [&](int i, int j) {
      return counts[2 * static_cast<size_t>(i)] == counts[2 * static_cast<size_t>(j)] &&
             counts[2 * static_cast<size_t>(i) + 1] == counts[2 * static_cast<size_t>(j) + 1];
    };
    std::vector<double> examine(static_cast<size_t>(rois_));
    for (int j = 0; j < rois_; ++j) {
      // ROIs with equal counts are worth the same to examine: reuse, so that they tie exactly
      // and the lowest index wins.
      int twin = 0;
      while (twin < j && !same_counts(twin, j)) ++twin;
      const double q = twin < j ? examine[static_cast<size_t>(twin)] : examine_value(counts, b, j);
      examine[static_cast<size_t>(j)] = q;
      if (clearly_greater(q, d.value)) {
        d.value = q;
        d.examine = j;
      }
    }
    return d;
  }

  // Declaring now: "none" first so that it wins ties (see the file comment), then each ROI.
  Decision best_declaration(const std::vector<double>& b) const {
    Decision d;
    d.value = model_.reward_correct * b.back() + model_.reward_wrong * (1 - b.back());
    for (int j = 0; j < rois_; ++j) {
      const double here = b[static_cast<size_t>(j)];
      const double declare = model_.reward_correct * here + model_.reward_wrong * (1 - here);
      if (clearly_greater(declare, d.value)) {
        d.value = declare;
        d.best_declare = j;
      }
    }
    return d;
  }

  // The value of examining ROI j next; -infinity where the answer cannot move the belief (an
  // uninformative LL, or an ROI whose content is already certain): examining could only burn a
  // step, never strictly gain, and with free LL runs the ROI tie rule could pick it over a
  // useful ROI. Skipping it also means both answers are possible at every examine node.
  double examine_value(const Counts& counts, const std::vector<double>& b, int j) {
    const double here = b[static_cast<size_t>(j)];
    const double yes = p_yes(b, j);
    if (ll_.p_yes_given_target == ll_.p_yes_given_other || !(here > 0 && here < 1) ||
        !(yes > 0 && yes < 1)) {
      return -std::numeric_limits<double>::infinity();
    }
    const double expected_time =
        here * ll_.expected_time_target + (1 - here) * ll_.expected_time_other;
    return -model_.time_cost * expected_time + yes * value(child(counts, j, true)) +
           (1 - yes) * value(child(counts, j, false));
  }

  static Counts child(Counts counts, int roi, bool said_yes) {
    ++counts[2 * static_cast<size_t>(roi) + (said_yes ? 0 : 1)];
    return counts;
  }

 private:
  const HighLevelModel& model_;
  const LowLevelConfusion& ll_;
  int rois_;
  std::map<Counts, double> memo_;  // sorted per-ROI counts -> value
};

}  // namespace

// ---- LowLevelPolicy -------------------------------------------------------------------------

LowLevelPolicy::LowLevelPolicy(LowLevelModel model) : model_(std::move(model)) {
  validate(model_);
  const int points = model_.grid_points;
  values_.assign(static_cast<size_t>(model_.horizon) + 1,
                 std::vector<double>(static_cast<size_t>(points)));
  actions_.assign(static_cast<size_t>(model_.horizon) + 1,
                  std::vector<LowLevelAction>(static_cast<size_t>(points)));
  for (int h = 0; h <= model_.horizon; ++h) {
    const std::vector<double>* next = h == 0 ? nullptr : &values_[static_cast<size_t>(h) - 1];
    for (int i = 0; i < points; ++i) {
      const Backup b = backup(model_, next, grid_point(i, points));
      values_[static_cast<size_t>(h)][static_cast<size_t>(i)] = b.value;
      actions_[static_cast<size_t>(h)][static_cast<size_t>(i)] = b.action;
    }
  }
  build_run_tree();
}

void LowLevelPolicy::build_run_tree() {
  std::map<std::pair<int, double>, int> index;  // (steps left, belief) -> node
  std::vector<std::pair<int, double>> state;    // per node
  auto node_for = [&](int steps_left, double p) {
    const auto [it, inserted] =
        index.emplace(std::make_pair(steps_left, p), static_cast<int>(run_tree_.size()));
    if (inserted) {
      run_tree_.push_back({action(p, steps_left)});
      state.emplace_back(steps_left, p);
    }
    return it->second;
  };
  node_for(model_.horizon, model_.prior_target);
  for (size_t n = 0; n < run_tree_.size(); ++n) {
    if (run_tree_.size() > kMaxRunTree) {
      run_tree_.clear();
      return;
    }
    const LowLevelAction a = run_tree_[n].action;
    if (a.kind != LowLevelAction::Kind::apply_operator) continue;
    const auto [steps_left, p] = state[n];
    const int yes = node_for(steps_left - 1, update(p, a.operator_index, true));
    const int no = node_for(steps_left - 1, update(p, a.operator_index, false));
    run_tree_[n].child_yes = yes;
    run_tree_[n].child_no = no;
  }
}

LowLevelAction LowLevelPolicy::action(double belief_target, int steps_left) const {
  require_belief(belief_target);
  if (steps_left < 0 || steps_left > model_.horizon) {
    throw std::out_of_range("LowLevelPolicy::action: steps_left " + std::to_string(steps_left) +
                            " outside [0, " + std::to_string(model_.horizon) + "]");
  }
  const int points = model_.grid_points;
  const double x = belief_target * (points - 1);
  const int nearest = static_cast<int>(std::lround(x));
  if (grid_point(nearest, points) == belief_target) {
    return actions_[static_cast<size_t>(steps_left)][static_cast<size_t>(nearest)];
  }
  const std::vector<double>* next =
      steps_left == 0 ? nullptr : &values_[static_cast<size_t>(steps_left) - 1];
  return backup(model_, next, belief_target).action;
}

double LowLevelPolicy::value(double belief_target, int steps_left) const {
  require_belief(belief_target);
  if (steps_left < 0 || steps_left > model_.horizon) {
    throw std::out_of_range("LowLevelPolicy::value: steps_left " + std::to_string(steps_left) +
                            " outside [0, " + std::to_string(model_.horizon) + "]");
  }
  return interpolate(values_[static_cast<size_t>(steps_left)], belief_target);
}

double LowLevelPolicy::update(double belief_target, int operator_index, bool said_yes) const {
  require_belief(belief_target);
  if (operator_index < 0 || operator_index >= static_cast<int>(model_.operators.size())) {
    throw std::out_of_range("LowLevelPolicy::update: no operator " +
                            std::to_string(operator_index));
  }
  return bayes(model_.operators[static_cast<size_t>(operator_index)], belief_target, said_yes);
}

LowLevelConfusion LowLevelPolicy::confusion() const {
  // run() follows exactly this tree: the belief after an observation sequence is a
  // deterministic function of it, so the tree's leaves are all the runs there are. At most
  // 2^horizon leaves (256 for the default 8); branches impossible under both states are cut.
  LowLevelConfusion out;
  enumerate_policy_tree(*this, model_.prior_target, model_.horizon, 1.0, 1.0, 0.0, out);
  return out;
}

bool LowLevelPolicy::run(const std::function<bool(int)>& observe, double* time) const {
  if (!run_tree_.empty()) {
    for (const RunNode* n = &run_tree_[0];;) {
      const LowLevelAction& a = n->action;
      if (a.kind != LowLevelAction::Kind::apply_operator)
        return a.kind == LowLevelAction::Kind::answer_target;
      const bool said_yes = observe(a.operator_index);
      if (time != nullptr) *time += model_.operators[static_cast<size_t>(a.operator_index)].time;
      n = &run_tree_[static_cast<size_t>(said_yes ? n->child_yes : n->child_no)];
    }
  }
  double p = model_.prior_target;
  for (int steps_left = model_.horizon;; --steps_left) {
    const LowLevelAction a = action(p, steps_left);
    if (a.kind != LowLevelAction::Kind::apply_operator)
      return a.kind == LowLevelAction::Kind::answer_target;
    const bool said_yes = observe(a.operator_index);
    if (time != nullptr) *time += model_.operators[static_cast<size_t>(a.operator_index)].time;
    p = update(p, a.operator_index, said_yes);
  }
}

// ---- ScenePolicy ----------------------------------------------------------------------------

ScenePolicy::ScenePolicy(LowLevelPolicy low_level, HighLevelModel model)
    : low_level_(std::move(low_level)), model_(model) {
  validate(model_);
  low_level_confusion_ = low_level_.confusion();
  // trees_[0] stays empty: a scene without ROIs needs no policy.
  trees_.resize(static_cast<size_t>(model_.max_rois) + 1);
  for (int rois = 1; rois <= model_.max_rois; ++rois) {
    HighLevelSearch search(model_, low_level_confusion_, rois);
    std::vector<TreeNode>& nodes = trees_[static_cast<size_t>(rois)];
    // Breadth-first, so every child gets a larger index than its parent: confusion() then
    // propagates probability mass in one pass in index order.
    std::map<HighLevelSearch::Counts, int> index;
    std::vector<HighLevelSearch::Counts> counts_of;
    const HighLevelSearch::Counts root(2 * static_cast<size_t>(rois), 0);
    index.emplace(root, 0);
    counts_of.push_back(root);
    nodes.emplace_back();
    for (size_t n = 0; n < counts_of.size(); ++n) {
      const HighLevelSearch::Counts counts = counts_of[n];
      const HighLevelSearch::Decision d = search.decide(counts);
      nodes[n].action = d.examine;
      nodes[n].declare = d.best_declare;
      if (d.examine < 0) continue;
      // Both answers have positive probability here (decide() examines only then), so both
      // children are real beliefs, and run() has somewhere to go whatever the world answers.
      for (const bool said_yes : {true, false}) {
        const HighLevelSearch::Counts next = HighLevelSearch::child(counts, d.examine, said_yes);
        const auto [it, inserted] = index.emplace(next, static_cast<int>(nodes.size()));
        if (inserted) {
          counts_of.push_back(next);
          nodes.emplace_back();
        }
        (said_yes ? nodes[n].child_yes : nodes[n].child_no) = it->second;
      }
    }
  }
}

SceneResult ScenePolicy::run(int rois, const std::function<bool(int, int)>& observe) const {
  if (rois < 0 || rois > model_.max_rois) {
    throw std::invalid_argument("ScenePolicy::run: " + std::to_string(rois) + " ROIs outside [0, " +
                                std::to_string(model_.max_rois) + "]");
  }
  SceneResult result;
  if (rois == 0) return result;
  const std::vector<TreeNode>& nodes = trees_[static_cast<size_t>(rois)];
  int n = 0;
  while (nodes[static_cast<size_t>(n)].action >= 0) {
    const int roi = nodes[static_cast<size_t>(n)].action;
    const bool said_target = low_level_.run([&](int k) { return observe(roi, k); }, &result.time);
    n = said_target ? nodes[static_cast<size_t>(n)].child_yes
                    : nodes[static_cast<size_t>(n)].child_no;
  }
  result.roi = nodes[static_cast<size_t>(n)].declare;
  result.present = result.roi >= 0;
  return result;
}

SceneConfusion ScenePolicy::confusion(int rois) const {
  if (rois < 0 || rois > model_.max_rois) {
    throw std::invalid_argument("ScenePolicy::confusion: " + std::to_string(rois) +
                                " ROIs outside [0, " + std::to_string(model_.max_rois) + "]");
  }
  SceneConfusion out;
  if (rois == 0) return out;  // nothing to examine: "absent" at no time, whatever the truth
  const std::vector<TreeNode>& nodes = trees_[static_cast<size_t>(rois)];
  const LowLevelConfusion& ll = low_level_confusion_;
  const size_t states = static_cast<size_t>(rois) + 1;  // target in ROI s, or (last) in none
  // reach[n][s] = P(the walk visits node n | true state s). Each LL run's answer depends only
  // on its own ROI's state, so the mass splits by the LL confusion independently of the past,
  // and (linearity) E[time | s] = sum over examine nodes of reach * E[LL time | ROI's state].
  std::vector<std::vector<double>> reach(nodes.size(), std::vector<double>(states, 0.0));
  std::vector<double> present(states, 0.0), time(states, 0.0);
  reach[0].assign(states, 1.0);
  for (size_t n = 0; n < nodes.size(); ++n) {
    const TreeNode& node = nodes[n];
    for (size_t s = 0; s < states; ++s) {
      const double mass = reach[n][s];
      if (mass == 0) continue;
      if (node.action < 0) {
        if (node.declare >= 0) present[s] += mass;
        continue;
      }
      const bool holds_target = s == static_cast<size_t>(node.action);
      const double yes = holds_target ? ll.p_yes_given_target : ll.p_yes_given_other;
      time[s] += mass * (holds_target ? ll.expected_time_target : ll.expected_time_other);
      reach[static_cast<size_t>(node.child_yes)][s] += mass * yes;
      reach[static_cast<size_t>(node.child_no)][s] += mass * (1 - yes);
    }
  }
  for (size_t s = 0; s + 1 < states; ++s) {
    out.p_present_given_target += present[s] / rois;
    out.expected_time_target += time[s] / rois;
  }
  out.p_present_given_absent = present.back();
  out.expected_time_absent = time.back();
  return out;
}

}  // namespace aspomdp
