#include "core/search/lookahead_policy.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "core/base/stop.hpp"
#include "core/search/one_step_policy.hpp"

namespace aspomdp {

LookaheadPolicy::LookaheadPolicy(int horizon, int width, const std::atomic<int>* stop, bool prune)
    : horizon_(horizon), width_(width), stop_(stop), prune_(prune) {
  if (horizon < 1 || horizon > kMaxHorizon)
    throw std::invalid_argument("lookahead horizon must lie in [1, 4]");
  if (width < 1) throw std::invalid_argument("lookahead width must be at least 1");
}

// The `width` viewpoints of the largest one-step value I / time from the robot (ties: the
// lower cell), and the walking times between them.
void LookaheadPolicy::choose_candidates(const SearchContext& context) {
  const GridMap& map = context.map;
  const double scene_time = std::max(context.model.scene_time, 1e-9);
  InformationGainPolicy::best_viewpoints(context, width_, gains_, one_step_rate_, distances_,
                                         candidates_);
  const size_t k = candidates_.size();
  travel_.assign((k + 1) * k, 0.0);
  if (const WalkTable* walks = map.walk_table()) {  // the same walks, one load each
    for (size_t from = 0; from <= k; ++from) {
      const int cell = from == 0 ? context.robot_cell : candidates_[from - 1];
      for (size_t to = 0; to < k; ++to)
        travel_[from * k + to] =
            walks->walk(cell, candidates_[to]) * context.move_time + scene_time;
    }
    return;
  }
  for (size_t to = 0; to < k; ++to)
    travel_[to] = distances_.to(candidates_[to]) * context.move_time + scene_time;
  for (size_t from = 0; from < k; ++from) {
    distances_.reset(map, candidates_[from]);
    for (size_t to = 0; to < k; ++to) {
      travel_[(from + 1) * k + to] =
          distances_.to(candidates_[to]) * context.move_time + scene_time;
    }
  }
}

// The cells any candidate sees, once: each candidate's field of view as indices into them,
// ring by ring (in the field of view's order within a ring, the order its masses are summed
// in), and the likelihood of each answer of each candidate's scene for each of them (Eq. 6's
// factors).
void LookaheadPolicy::index_seen_cells(const SearchContext& context) {
  const GridMap& map = context.map;
  seen_cells_.clear();
  cell_index_.resize(static_cast<size_t>(map.cells()), -1);
  const size_t k = candidates_.size();
  view_cells_.clear();
  view_begin_.assign(1, 0);
  for (size_t a = 0; a < k; ++a) {
    const std::vector<FovCell>& fov = map.field_of_view(candidates_[a]);
    for (int ring = 0; ring < 3; ++ring) {
      for (const FovCell& f : fov) {
        if (f.ring != ring) continue;
        int& i = cell_index_[static_cast<size_t>(f.cell)];
        if (i < 0) {
          i = static_cast<int>(seen_cells_.size());
          seen_cells_.push_back(f.cell);
        }
        view_cells_.push_back(i);
      }
      view_begin_.push_back(static_cast<int>(view_cells_.size()));
    }
  }
  for (int c : seen_cells_) cell_index_[static_cast<size_t>(c)] = -1;  // clean for the next
  const size_t n = seen_cells_.size();
  answer_likelihood_.resize(2 * k * n);
  for (size_t a = 0; a < k; ++a) {
    for (size_t i = 0; i < n; ++i) {
      const int ring = map.ring_in_view(candidates_[a], seen_cells_[i]);
      for (int z = 0; z < 2; ++z) {
        answer_likelihood_[(2 * a + static_cast<size_t>(z)) * n + i] =
            ring < 0 ? context.model.outside_likelihood(z == 1)
                     : context.model.likelihood_in_ring(ring, z == 1);
      }
    }
  }
  // Level 0 holds the belief's weights; level d those after the path's first d answers.
  level_weights_.assign(static_cast<size_t>(horizon_) * n, 0.0);
  for (size_t i = 0; i < n; ++i) level_weights_[i] = context.belief.weight(seen_cells_[i]);
}

// Builds the node's choices, and below the last depth its children. `normaliser` is the sum of
// the node's posterior weights: the root's total weight times the probability of the path's
// answers. The posterior weights of the seen cells are carried down the path, one level a
// depth: each child multiplies its parent's by its answer's likelihoods (Eq. 6), in the order
// the answers came, so they equal the product over the path recomputed at every node.
//
// A node at the last depth (below the root) only needs its best choice's information at each
// rate evaluate() asks about: its choices keep the gain's parts and bound, and best_leaf takes
// the logarithms of those the bound cannot rule out.
void LookaheadPolicy::expand(int node, int depth, double normaliser) {
  const int k = static_cast<int>(candidates_.size());
  stop_if_set(stop_);
  const bool last = depth + 1 == horizon_;
  nodes_[node].leaf = prune_ && last && depth > 0;
  nodes_[node].above_leaves = prune_ && depth + 2 == horizon_ && depth > 0;
  value_choices(node, depth, normaliser);
  if (last) return;
  const int first = nodes_[node].first_choice;
  const size_t n = seen_cells_.size();
  const double* weights = &level_weights_[static_cast<size_t>(depth) * n];
  for (int a = 0; a < k; ++a) {
    const int children = static_cast<int>(nodes_.size());
    choices_[first + a].children = children;
    nodes_.push_back({a, -1, false, false});
    nodes_.push_back({a, -1, false, false});
    leaf_top_.resize(nodes_.size());
    const double p_present = choices_[first + a].p_present;
    for (int z = 0; z < 2; ++z) {
      const double p = z == 1 ? p_present : 1 - p_present;
      if (!(p > 0)) {  // an answer that cannot come: its subtree is never weighed
        nodes_[children + z].first_choice = -1;
        continue;
      }
      const double* likelihood = &answer_likelihood_[(2 * static_cast<size_t>(a) + z) * n];
      double* next = &level_weights_[static_cast<size_t>(depth + 1) * n];
      for (size_t i = 0; i < n; ++i) next[i] = weights[i] * likelihood[i];
      expand(children + z, depth + 1, normaliser * p);
    }
  }
}

// The node's choices from the posterior weights of its depth: each candidate's ring masses,
// then its information, time and P(z+) (a leaf: the gain's parts and bound; and the leaf's
// bound at any rate, its largest gain bound and its shortest time).
void LookaheadPolicy::value_choices(int node, int depth, double normaliser) {
  const SceneInformation& info = *info_;
  const int k = static_cast<int>(candidates_.size());
  const bool leaf = nodes_[node].leaf;
  const int first = static_cast<int>(leaf ? leaf_split_.size() : choices_.size());
  nodes_[node].first_choice = first;
  if (leaf) {
    leaf_split_.resize(leaf_split_.size() + static_cast<size_t>(k));
    leaf_bound_.resize(leaf_bound_.size() + static_cast<size_t>(k));
    leaf_gain_.resize(leaf_gain_.size() + static_cast<size_t>(k), kNone);
  } else {
    choices_.resize(choices_.size() + static_cast<size_t>(k));
  }
  const int from = nodes_[node].robot + 1;
  const double* weights = &level_weights_[static_cast<size_t>(depth) * seen_cells_.size()];
  const double* time = &travel_[static_cast<size_t>(from * k)];
  double top = kNone, shortest = time[0];  // apart: a struct here went through the stack
  for (int a = 0; a < k; ++a) {
    double mass[3];
    for (int ring = 0; ring < 3; ++ring) {
      double m = 0;
      for (int j = view_begin_[3 * a + ring]; j < view_begin_[3 * a + ring + 1]; ++j)
        m += weights[view_cells_[static_cast<size_t>(j)]];
      mass[ring] = m / normaliser;
    }
    const SceneInformation::Split split = info.split(mass);
    const auto i = static_cast<size_t>(first + a);
    if (leaf) {
      leaf_split_[i] = split;
      leaf_bound_[i] = info.gain_bound(split);
      top = std::max(top, leaf_bound_[i]);
      shortest = std::min(shortest, time[a]);
    } else {
      choices_[i] = {SceneInformation::gain(split), time[a], split.present, -1};
    }
  }
  if (leaf) leaf_top_[static_cast<size_t>(node)] = {top, shortest};
}

// The best plan that starts with choice `c`: its own scene, then the best plan below each
// answer (node_value_, filled by evaluate), weighed by the answer's probability.
LookaheadPolicy::PlanValue LookaheadPolicy::plan_after(const Choice& c, double rate) const {
  PlanValue plan{c.information - rate * c.time, c.information, c.time};
  if (c.children < 0) return plan;
  for (int z = 0; z < 2; ++z) {
    if (nodes_[c.children + z].first_choice < 0) continue;
    const double p = z == 1 ? c.p_present : 1 - c.p_present;
    const PlanValue& below = node_value_[static_cast<size_t>(c.children + z)];
    plan.value += p * below.value;
    plan.information += p * below.information;
    plan.time += p * below.time;
  }
  return plan;
}

// A last-depth node's best choice by evaluate()'s rule (the largest I - rate time, ties to the
// lower cell), from exact gains. A choice's bound less rate time is at least its value
// (rounding is monotonic), so a choice whose bound's value is below the best exact one can
// neither win nor tie. A choice is either open (its bound in leaf_bound_, -inf in leaf_gain_)
// or taken (the reverse), so the largest of each kind is a maximum without a branch; in most
// passes after the first the best taken choice's value beats every open bound, and only its
// cell is looked for. Otherwise take_leaf_gains takes what the bounds cannot settle.
LookaheadPolicy::PlanValue LookaheadPolicy::best_leaf(const Node& node, double rate) {
  const size_t k = candidates_.size();
  LeafPass pass{&travel_[static_cast<size_t>(node.robot + 1) * k],
                static_cast<size_t>(node.first_choice), leaf_values_.data(),
                leaf_values_.data() + k, rate};
  double best_value = kNone, best_open = kNone;
  for (size_t a = 0; a < k; ++a) {
    const double cost = rate * pass.time[a];
    pass.value[a] = leaf_gain_[pass.first + a] - cost;
    pass.open[a] = leaf_bound_[pass.first + a] - cost;
    best_value = std::max(best_value, pass.value[a]);
    best_open = std::max(best_open, pass.open[a]);
  }
  if (best_open < best_value) {
    for (size_t a = 0; a < k; ++a) {
      if (pass.value[a] == best_value) pass.consider(a, *this);
    }
  } else {
    take_leaf_gains(pass);
  }
  const auto c = static_cast<size_t>(pass.chosen);
  return {pass.value[c], leaf_gain_[pass.first + c], pass.time[c]};
}

// The best taken choice so far, then the open choice of the largest bound exactly (after it,
// few others' bounds reach the best value), then every open one whose bound still does.
void LookaheadPolicy::take_leaf_gains(LeafPass& pass) {
  const size_t k = candidates_.size();
  for (size_t a = 0; a < k; ++a) {
    if (pass.value[a] != kNone) pass.consider(a, *this);
  }
  size_t top = 0;
  for (size_t a = 1; a < k; ++a) {
    if (pass.open[a] > pass.open[top]) top = a;
  }
  take_leaf_gain(pass, top);
  for (size_t a = 0; a < k; ++a) {
    if (pass.open[a] != kNone && !(pass.open[a] < pass.best)) take_leaf_gain(pass, a);
  }
}

void LookaheadPolicy::take_leaf_gain(LeafPass& pass, size_t a) {
  const size_t i = pass.first + a;
  leaf_gain_[i] = SceneInformation::gain(leaf_split_[i]);
  leaf_bound_[i] = kNone;
  pass.value[a] = leaf_gain_[i] - pass.rate * pass.time[a];
  pass.open[a] = kNone;
  pass.consider(a, *this);
}

// The leaves below choice `c` valued at `rate`, for plan_after.
void LookaheadPolicy::value_leaves(const Choice& c, double rate) {
  if (c.children < 0) return;
  for (int z = 0; z < 2; ++z) {
    const Node& child = nodes_[static_cast<size_t>(c.children + z)];
    if (child.leaf && child.first_choice >= 0)
      node_value_[static_cast<size_t>(c.children + z)] = best_leaf(child, rate);
  }
}

// plan_after's value with each leaf's value replaced by the leaf's bound, its largest gain
// bound less rate times its shortest time: at least the plan's value, since every leaf
// choice's value is at most that and the sum, in plan_after's order, is monotonic in it
// (p >= 0).
double LookaheadPolicy::plan_bound(const Choice& c, double rate) const {
  double value = c.information - rate * c.time;
  for (int z = 0; z < 2; ++z) {
    const auto child = static_cast<size_t>(c.children + z);
    if (nodes_[child].first_choice < 0) continue;
    const double p = z == 1 ? c.p_present : 1 - c.p_present;
    value += p * (leaf_top_[child].bound - rate * leaf_top_[child].time);
  }
  return value;
}

// The best plan at a node above leaves (below the root): the choices are valued exactly in the
// order of their plan bounds until the best value beats every bound left. The others can
// neither win nor tie, and their leaves are not valued at this rate.
LookaheadPolicy::PlanValue LookaheadPolicy::best_above_leaves(const Node& node, double rate) {
  const size_t k = candidates_.size();
  for (size_t a = 0; a < k; ++a)
    above_bound_[a] = plan_bound(choices_[static_cast<size_t>(node.first_choice) + a], rate);
  PlanValue result{kNone, 0, 0};
  int chosen = -1;
  for (;;) {
    int top = -1;
    for (size_t a = 0; a < k; ++a) {
      if (above_bound_[a] != kNone && (top < 0 || above_bound_[a] > above_bound_[top]))
        top = static_cast<int>(a);
    }
    if (top < 0 || (chosen >= 0 && above_bound_[top] < result.value)) break;
    above_bound_[top] = kNone;  // taken
    const Choice& c = choices_[static_cast<size_t>(node.first_choice + top)];
    value_leaves(c, rate);
    const PlanValue plan = plan_after(c, rate);
    if (beats(plan.value, top, result.value, chosen)) {
      result = plan;
      chosen = top;
    }
  }
  return result;
}

// Expectimax of E[I] - rate E[time] at every node, the root's last. A node's children come
// after it (expand numbers them so), so one pass from the last node back has each child's
// value ready when its parent needs it; leaves are valued when their parent needs them.
LookaheadPolicy::PlanValue LookaheadPolicy::evaluate(double rate) {
  node_value_.resize(nodes_.size());
  leaf_values_.resize(2 * candidates_.size());
  above_bound_.resize(candidates_.size());
  const int k = static_cast<int>(candidates_.size());
  for (size_t node = nodes_.size(); node-- > 0;) {
    if (node % 1024 == 0) stop_if_set(stop_);
    const int first = nodes_[node].first_choice;
    if (first < 0 || nodes_[node].leaf) continue;  // an answer that cannot come; a leaf
    if (nodes_[node].above_leaves) {
      node_value_[node] = best_above_leaves(nodes_[node], rate);
      continue;
    }
    PlanValue result{kNone, 0, 0};
    int chosen = -1;
    for (int a = 0; a < k; ++a) {
      value_leaves(choices_[first + a], rate);
      const PlanValue plan = plan_after(choices_[first + a], rate);
      if (beats(plan.value, a, result.value, chosen)) {
        result = plan;
        chosen = a;
      }
    }
    node_value_[node] = result;
  }
  return node_value_[0];
}

int LookaheadPolicy::next_scene(const SearchContext& context) {
  info_ = &SceneInformation::cached(context.model);
  choose_candidates(context);
  nodes_.assign(1, {-1, -1, false, false});
  leaf_top_.resize(1);
  choices_.clear();
  leaf_split_.clear();
  leaf_bound_.clear();
  leaf_gain_.clear();
  index_seen_cells(context);
  expand(0, 0, context.belief.total_weight());
  // Dinkelbach: from rate 0 (the plan of most information) each step's plan has a ratio at
  // least the last one's, so rho rises to the best E[I] / E[time] in a few steps. (The
  // one-step ratio is no start: a plan of H scenes usually has a lower one.)
  rate_ = 0;
  double evaluated_at = std::numeric_limits<double>::quiet_NaN();
  for (int step = 0; step < 50; ++step) {
    const PlanValue plan = evaluate(rate_);
    evaluated_at = rate_;
    const double next = plan.time > 0 ? plan.information / plan.time : 0.0;
    if (!(next > rate_ * (1 + 1e-13))) break;
    rate_ = next;
  }
  if (!(evaluated_at == rate_)) evaluate(rate_);
  // The root's plans at the final rate, once: what last_first_actions() reports, and the
  // choice, by evaluate()'s rule (the largest value; ties to the lower cell).
  first_actions_.clear();
  size_t best = 0;
  for (size_t a = 0; a < candidates_.size(); ++a) {
    const PlanValue plan = plan_after(choices_[a], rate_);
    first_actions_.push_back(
        {candidates_[a], plan.information, plan.time, choices_[a].time, plan.value});
    const FirstAction& chosen = first_actions_[best];
    if (plan.value > chosen.value || (plan.value == chosen.value && candidates_[a] < chosen.cell))
      best = a;
  }
  return candidates_[best];
}

}  // namespace aspomdp
