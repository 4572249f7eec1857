#include "core/search/pouct_policy.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "core/base/stop.hpp"
#include "core/scene/metareasoning.hpp"
#include "core/search/one_step_policy.hpp"

namespace aspomdp {

PouctPolicy::PouctPolicy(PouctSettings settings, Rng rng) : settings_(settings), rng_(rng) {
  if (settings_.simulations < 1)
    throw std::invalid_argument("pouct: simulations must be at least 1");
  if (settings_.depth < 1) throw std::invalid_argument("pouct: depth must be at least 1");
  if (!(settings_.discount > 0 && settings_.discount <= 1))
    throw std::invalid_argument("pouct: discount must lie in (0, 1]");
  if (!(settings_.exploration >= 0) || !std::isfinite(settings_.exploration)) {
    throw std::invalid_argument("pouct: the exploration constant must be finite and >= 0");
  }
  if (!(std::isfinite(settings_.claim_reward) && std::isfinite(settings_.time_cost)))
    throw std::invalid_argument("pouct: the claim reward and the time cost must be finite");
}

int PouctPolicy::add_node(int actions) {
  nodes_.push_back({0, 0, stats_.size()});
  stats_.resize(stats_.size() + static_cast<size_t>(actions));
  return static_cast<int>(nodes_.size()) - 1;
}

// UCB1: every viewpoint once first (a uniformly drawn unvisited one), then the largest
// mean + c sqrt(ln N / n); ties go to the lowest cell. Within one choice the exploration term
// depends on n alone, and most viewpoints have been tried a few times only: each small n's
// term is worked out once per choice (the same expression, so the same value).
int PouctPolicy::choose(const Node& node, int actions) {
  if (node.tried < actions) {
    unvisited_.clear();
    for (int a = 0; a < actions; ++a) {
      if (stats_[node.first + static_cast<size_t>(a)].visits == 0) unvisited_.push_back(a);
    }
    return unvisited_[rng_.below(unvisited_.size())];
  }
  const double log_visits = std::log(static_cast<double>(std::max(node.visits, 1)));
  // Every action here has a visit, so some value has been backed up and the spread is finite.
  const double c = settings_.exploration_units == PouctSettings::ExplorationUnits::spread
                       ? settings_.exploration * (highest_value_ - lowest_value_)
                       : settings_.exploration;
  if (++bonus_stamp_ == 0) {
    std::fill(std::begin(bonus_stamp_of_), std::end(bonus_stamp_of_), 0u);
    bonus_stamp_ = 1;
  }
  int best = 0;
  double best_score = -std::numeric_limits<double>::infinity();
  for (int a = 0; a < actions; ++a) {
    const ActionStats& s = stats_[node.first + static_cast<size_t>(a)];
    double bonus;
    if (s.visits < kBonusCache) {
      if (bonus_stamp_of_[s.visits] != bonus_stamp_) {
        bonus_[s.visits] = c * std::sqrt(log_visits / s.visits);
        bonus_stamp_of_[s.visits] = bonus_stamp_;
      }
      bonus = bonus_[s.visits];
    } else {
      bonus = c * std::sqrt(log_visits / s.visits);
    }
    const double score = s.value + bonus;
    if (score > best_score) {
      best_score = score;
      best = a;
    }
  }
  return best;
}

// One scene of a simulated episode: the walk and the scene's time (the reward is minus it),
// the answer drawn from the robot's model for the sampled state, Eq. (6) on the simulated
// belief, Eq. (11)'s odds of absence, and the trial's own stop rules.
double PouctPolicy::step(const SearchContext& context, Episode& e, int viewpoint, bool& terminal,
                         bool& present) {
  const GridMap& map = context.map;
  const SceneSensorModel& model = context.model;
  const double time =
      walk(map, e.robot, viewpoint) * context.move_time + std::max(model.scene_time, 1e-9);
  double p = model.false_positive;
  if (e.target >= 0) {
    const int ring = map.ring_in_view(viewpoint, e.target);
    if (ring >= 0) p = model.p_present(model.visibility.of_ring(ring));
  }
  present = rng_.bernoulli(std::clamp(p, 0.0, 1.0));
  const std::span<const FovCell> fov(map.field_of_view(viewpoint));
  double inside[16];
  const size_t n = std::min<size_t>(fov.size(), 16);
  for (size_t j = 0; j < n; ++j) inside[j] = model.likelihood_in_ring(fov[j].ring, present);
  const std::span<const double> likelihoods(inside, n);
  const double outside = model.outside_likelihood(present);
  if (e.monitors_existence) {
    const FovLikelihood in_view = fov_likelihood(e.belief, fov.first(n), likelihoods);
    const StepLikelihood s = step_likelihood(
        true, in_view.likelihood, std::max(0.0, 1 - in_view.mass), outside, outside);  // Eq. (9)
    e.absent_log_odds += std::log(s.given_absent) - std::log(s.given_exists);
  }
  e.belief.observe(fov.first(n), likelihoods, outside);
  e.robot = viewpoint;
  e.elapsed += time;
  const bool claim = e.belief.probability(e.belief.mode()) > context.tau_plus;
  const bool give_up =
      e.monitors_existence && 1 / (1 + std::exp(-e.absent_log_odds)) > context.tau_minus;
  terminal = claim || give_up || e.elapsed >= context.time_left;
  if (settings_.reward == PouctSettings::Reward::time) return -time;
  return -settings_.time_cost * time + ending_reward(e, claim, give_up);
}

// COS-POMDP's bonus or penalty for how the episode ended, if by a claim (checked first, as
// the trial checks it) or by giving up; a time-out earns neither.
double PouctPolicy::ending_reward(const Episode& e, bool claim, bool give_up) const {
  if (claim) return e.target == e.belief.mode() ? settings_.claim_reward : -settings_.claim_reward;
  if (give_up) return e.target < 0 ? settings_.claim_reward : -settings_.claim_reward;
  return 0;
}

int PouctPolicy::walk(const GridMap& map, int from, int to) {
  if (const WalkTable* walks = map.walk_table()) return walks->walk(from, to);
  distances_.reset(map, from);
  return distances_.to(to);
}

// What an episode still going at the depth limit costs: the rest of the trial's time (under
// COS-POMDP's reward, nothing).
double PouctPolicy::unfinished(const SearchContext& context, const Episode& e) const {
  if (settings_.reward == PouctSettings::Reward::claims) return 0;
  return std::isfinite(context.time_left) ? -std::max(0.0, context.time_left - e.elapsed) : 0.0;
}

int PouctPolicy::greedy(const SearchContext& context, const Episode& e) {
  // The heuristic of Table I on the simulated belief: the most probable cell, ties nearest.
  const SearchContext here{context.map, e.belief, context.model, e.robot, context.move_time};
  return greedy_.next_scene(here);
}

double PouctPolicy::rollout(const SearchContext& context, Episode& e, int depth) {
  double total = 0, weight = 1;
  for (int d = depth; d < settings_.depth; ++d) {
    const int viewpoint =
        settings_.rollout == PouctSettings::Rollout::greedy
            ? greedy(context, e)
            : static_cast<int>(rng_.below(static_cast<uint64_t>(context.map.cells())));
    bool terminal = false, present = false;
    total += weight * step(context, e, viewpoint, terminal, present);
    weight *= settings_.discount;
    if (terminal) return total;
  }
  return total + weight * unfinished(context, e);
}

double PouctPolicy::simulate(const SearchContext& context, Episode& e, int node, int depth) {
  const int cells = static_cast<int>(candidates_.size());
  const int a = choose(nodes_[static_cast<size_t>(node)], cells);
  bool terminal = false, present = false;
  const double reward = step(context, e, candidates_[static_cast<size_t>(a)], terminal, present);
  double future = 0;
  if (!terminal && depth + 1 >= settings_.depth) future = unfinished(context, e);
  if (!terminal && depth + 1 < settings_.depth) {
    const size_t slot = nodes_[static_cast<size_t>(node)].first + static_cast<size_t>(a);
    int child = stats_[slot].child[present];
    if (child < 0) {
      child = add_node(cells);  // may move stats_: index again below
      stats_[slot].child[present] = child;
      nodes_[static_cast<size_t>(child)].visits = 1;
      future = rollout(context, e, depth + 1);
    } else {
      future = simulate(context, e, child, depth + 1);
    }
  }
  const double total = reward + settings_.discount * future;
  Node& n = nodes_[static_cast<size_t>(node)];
  ++n.visits;
  ActionStats& s = stats_[n.first + static_cast<size_t>(a)];
  n.tried += s.visits == 0;
  ++s.visits;
  s.value += (total - s.value) / s.visits;
  lowest_value_ = std::min(lowest_value_, s.value);
  highest_value_ = std::max(highest_value_, s.value);
  return total;
}

void PouctPolicy::choose_candidates(const SearchContext& context) {
  const int cells = context.map.cells();
  if (settings_.width > 0 && settings_.width < cells) {
    InformationGainPolicy::best_viewpoints(context, settings_.width, gains_, rate_, distances_,
                                           candidates_);
    return;
  }
  candidates_.resize(static_cast<size_t>(cells));
  std::iota(candidates_.begin(), candidates_.end(), 0);
}

// The root state from the exact belief: absent with p(not E | o), else a cell by its mass.
// The episode's buffers are the last episode's: a simulation allocates nothing.
PouctPolicy::Episode& PouctPolicy::sample_episode(const SearchContext& context) {
  const bool monitors = !std::isnan(context.p_absent);
  const double p_absent = monitors ? std::clamp(context.p_absent, 1e-12, 1 - 1e-12) : 0.0;
  if (!episode_) episode_.emplace(Episode{.belief = *root_});
  Episode& e = *episode_;
  e.target = -1;
  e.robot = context.robot_cell;
  e.belief = *root_;
  e.absent_log_odds = monitors ? std::log(p_absent / (1 - p_absent)) : 0.0;
  e.monitors_existence = monitors;
  e.elapsed = 0;
  if (!(monitors && rng_.uniform() < p_absent)) {
    double u = rng_.uniform() * context.belief.total_weight();
    int c = 0;
    while (c + 1 < context.map.cells() && (u -= context.belief.weight(c)) > 0) ++c;
    e.target = c;
  }
  return e;
}

// The simulations' belief: the robot's, with the rooms' sums and maxima and (where the map has
// a walk table, which the greedy choice needs to use them) their tops, for the greedy rollout
// to skip rooms and read a room's top instead of its cells. They change no weight, so the
// episodes are the ones the robot's own belief would give.
void PouctPolicy::prepare_root(const SearchContext& context) {
  const bool greedy = settings_.rollout == PouctSettings::Rollout::greedy;
  if (!greedy) {
    root_ = &context.belief;
    return;
  }
  tracked_root_ = context.belief;
  if (!tracked_root_->tracks_regions())
    tracked_root_->track_regions(context.map.room_first_cells());
  if (context.map.walk_table() != nullptr) tracked_root_->track_region_tops();
  root_ = &*tracked_root_;
}

// The root's most visited viewpoint (ties: the better mean return); its stats kept for tests.
int PouctPolicy::root_choice(const SearchContext& context) {
  root_visits_.assign(static_cast<size_t>(context.map.cells()), 0);
  root_values_.assign(static_cast<size_t>(context.map.cells()), 0.0);
  int best = -1;
  for (size_t a = 0; a < candidates_.size(); ++a) {
    const ActionStats& s = stats_[a];
    root_visits_[static_cast<size_t>(candidates_[a])] = s.visits;
    root_values_[static_cast<size_t>(candidates_[a])] = s.value;
    if (s.visits == 0) continue;
    const ActionStats* b = best < 0 ? nullptr : &stats_[static_cast<size_t>(best)];
    if (b == nullptr || s.visits > b->visits || (s.visits == b->visits && s.value > b->value))
      best = static_cast<int>(a);
  }
  return best < 0 ? context.robot_cell : candidates_[static_cast<size_t>(best)];
}

int PouctPolicy::next_scene(const SearchContext& context) {
  choose_candidates(context);
  nodes_.clear();
  stats_.clear();
  lowest_value_ = std::numeric_limits<double>::infinity();
  highest_value_ = -std::numeric_limits<double>::infinity();
  const int root = add_node(static_cast<int>(candidates_.size()));
  prepare_root(context);
  for (int i = 0; i < settings_.simulations; ++i) {
    stop_if_set(settings_.stop);
    simulate(context, sample_episode(context), root, 0);
  }
  return root_choice(context);
}

}  // namespace aspomdp
