#include "core/search/episode_expectimax.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace aspomdp {
namespace {

struct History {
  CellBelief belief;
  double p_absent;  // 0 where the robot does not monitor existence
  int robot;
  double elapsed;
};

class Expectimax {
 public:
  Expectimax(const SearchContext& context, const PouctSettings& settings)
      : context_(context), settings_(settings), monitors_(!std::isnan(context.p_absent)) {
    const int cells = context.map.cells();
    DistancesFrom distances;
    walks_.resize(static_cast<size_t>(cells) * static_cast<size_t>(cells));
    for (int from = 0; from < cells; ++from) {
      distances.reset(context.map, from);
      for (int to = 0; to < cells; ++to) walks_[index(from, to)] = distances.to(to);
    }
  }

  History root() const {
    // As POUCT's root: the odds of absence kept off 0 and 1.
    const double p = monitors_ ? std::clamp(context_.p_absent, 1e-12, 1 - 1e-12) : 0.0;
    return {context_.belief, p, context_.robot_cell, 0.0};
  }

  // The value of a look at `viewpoint` from history h at `depth`, then playing best.
  double look(const History& h, int viewpoint, int depth) const {
    const GridMap& map = context_.map;
    const SceneSensorModel& model = context_.model;
    const double time =
        walks_[index(h.robot, viewpoint)] * context_.move_time + std::max(model.scene_time, 1e-9);
    const std::span<const FovCell> fov(map.field_of_view(viewpoint));
    const size_t n = std::min<size_t>(fov.size(), 16);
    double value = 0;
    for (const bool present : {false, true}) {
      double inside[16];
      for (size_t j = 0; j < n; ++j) inside[j] = model.likelihood_in_ring(fov[j].ring, present);
      const double outside = model.outside_likelihood(present);
      // P(answer | h): the likelihood over the target's posterior, cell by cell, absent apart.
      double given_exists = 0;
      for (int c = 0; c < map.cells(); ++c) {
        const int ring = map.ring_in_view(viewpoint, c);
        given_exists += h.belief.probability(c) *
                        (ring >= 0 ? model.likelihood_in_ring(ring, present) : outside);
      }
      const double p_answer = (1 - h.p_absent) * given_exists + h.p_absent * outside;
      if (!(p_answer > 0)) continue;
      History next{h.belief, h.p_absent * outside / p_answer, viewpoint, h.elapsed + time};
      next.belief.observe(fov.first(n), std::span<const double>(inside, n), outside);
      value += p_answer * (reward(next, time) + settings_.discount * future(next, depth));
    }
    return value;
  }

  // The best look's value at history h.
  double best(const History& h, int depth) const {
    double top = -std::numeric_limits<double>::infinity();
    for (int a = 0; a < context_.map.cells(); ++a) top = std::max(top, look(h, a, depth));
    return top;
  }

 private:
  size_t index(int from, int to) const {
    return static_cast<size_t>(from) * static_cast<size_t>(context_.map.cells()) +
           static_cast<size_t>(to);
  }

  bool claims(const History& h) const {
    return h.belief.probability(h.belief.mode()) > context_.tau_plus;
  }
  bool gives_up(const History& h) const { return monitors_ && h.p_absent > context_.tau_minus; }
  bool ends(const History& h) const {
    return claims(h) || gives_up(h) || h.elapsed >= context_.time_left;
  }

  // The step's reward in expectation over where the target is, given the history after it.
  double reward(const History& next, double time) const {
    if (settings_.reward == PouctSettings::Reward::time) return -time;
    const double r = settings_.claim_reward;
    double ending = 0;
    if (claims(next)) {
      const double right = (1 - next.p_absent) * next.belief.probability(next.belief.mode());
      ending = r * right - r * (1 - right);
    } else if (gives_up(next)) {
      ending = r * next.p_absent - r * (1 - next.p_absent);
    }
    return -settings_.time_cost * time + ending;
  }

  double future(const History& next, int depth) const {
    if (ends(next)) return 0;
    if (depth + 1 < settings_.depth) return best(next, depth + 1);
    if (settings_.reward == PouctSettings::Reward::claims) return 0;
    return std::isfinite(context_.time_left) ? -std::max(0.0, context_.time_left - next.elapsed)
                                             : 0.0;
  }

  const SearchContext& context_;
  const PouctSettings& settings_;
  bool monitors_;
  std::vector<int> walks_;
};

}  // namespace

EpisodeValues exact_episode_values(const SearchContext& context, const PouctSettings& settings,
                                   double max_histories) {
  const double branching = 2.0 * context.map.cells();
  double histories = 0;
  for (int d = 0; d < settings.depth; ++d) histories += std::pow(branching, d);
  if (!(histories <= max_histories))
    throw std::invalid_argument("exact episode values: the tree would be too large");
  const Expectimax expectimax(context, settings);
  const History root = expectimax.root();
  EpisodeValues values;
  for (int a = 0; a < context.map.cells(); ++a) values.first.push_back(expectimax.look(root, a, 0));
  values.best = static_cast<int>(std::max_element(values.first.begin(), values.first.end()) -
                                 values.first.begin());
  values.value = values.first[static_cast<size_t>(values.best)];
  return values;
}

}  // namespace aspomdp
