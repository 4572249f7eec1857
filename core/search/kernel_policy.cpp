#include "core/search/kernel_policy.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/base/random.hpp"
#include "core/search/one_step_policy.hpp"

namespace aspomdp {

// Generated at build time from configs/policy_kernel.json (see core/CMakeLists.txt).
extern const char* const kPolicyKernelJson;

int PolicyKernel::orbit(int dx, int dy) {
  const int a = std::max(std::abs(dx), std::abs(dy)), b = std::min(std::abs(dx), std::abs(dy));
  return a * (a + 1) / 2 + b;
}

nlohmann::json PolicyKernel::to_json() const {
  nlohmann::json orbit_list = nlohmann::json::array();
  for (int a = 0; a <= radius; ++a) {
    for (int b = 0; b <= a; ++b) orbit_list.push_back({a, b});
  }
  return {
      {"radius", radius}, {"orbits", orbit_list}, {"weights", weights}, {"provenance", provenance}};
}

PolicyKernel PolicyKernel::from_json(const nlohmann::json& json, const std::string& source) {
  auto fail = [&](const std::string& why) { throw std::invalid_argument(source + ": " + why); };
  if (!json.is_object()) fail("a policy kernel must be a JSON object");
  if (!json.contains("radius") || !json["radius"].is_number_integer())
    fail("\"radius\" must be an integer");
  PolicyKernel kernel;
  kernel.radius = json["radius"].get<int>();
  if (kernel.radius < 0 || kernel.radius > 10) fail("\"radius\" must lie in [0, 10]");
  if (!json.contains("weights") || !json["weights"].is_array())
    fail("\"weights\" must be an array of numbers");
  for (const auto& w : json["weights"]) {
    if (!w.is_number() || !std::isfinite(w.get<double>()))
      fail("\"weights\" must be finite numbers");
    kernel.weights.push_back(w.get<double>());
  }
  if (static_cast<int>(kernel.weights.size()) != orbits(kernel.radius)) {
    fail("radius " + std::to_string(kernel.radius) + " needs " +
         std::to_string(orbits(kernel.radius)) + " weights, one per orbit; got " +
         std::to_string(kernel.weights.size()));
  }
  if (json.contains("provenance")) kernel.provenance = json["provenance"];
  return kernel;
}

const PolicyKernel& default_policy_kernel() {
  static const PolicyKernel kernel = PolicyKernel::from_json(
      nlohmann::json::parse(kPolicyKernelJson), "configs/policy_kernel.json");
  return kernel;
}

namespace {

// Calls visit(orbit, cell) for every cell within `radius` of (x, y) in a room of `rect`'s size
// whose cells start at `first`, row by row: the window the kernel covers (walls bound it, as
// they bound the field of view).
template <class Visit>
void for_each_in_window(const RoomRect& rect, int first, int x, int y, int radius, Visit visit) {
  for (int j = std::max(0, y - radius); j <= std::min(rect.height - 1, y + radius); ++j) {
    for (int i = std::max(0, x - radius); i <= std::min(rect.width - 1, x + radius); ++i) {
      visit(PolicyKernel::orbit(i - x, j - y), first + j * rect.width + i);
    }
  }
}

}  // namespace

KernelPolicy::KernelPolicy(const PolicyKernel& kernel) : kernel_(kernel) {
  offset_weights(kernel_, offset_weights_);
}

void KernelPolicy::offset_weights(const PolicyKernel& kernel, std::vector<double>& out) {
  const int r = kernel.radius, side = 2 * r + 1;
  out.resize(static_cast<size_t>(side) * side);
  for (int dy = -r; dy <= r; ++dy) {
    for (int dx = -r; dx <= r; ++dx) {
      out[static_cast<size_t>((dy + r) * side + dx + r)] =
          kernel.weights[static_cast<size_t>(PolicyKernel::orbit(dx, dy))];
    }
  }
}

void KernelPolicy::features(const SearchContext& context, int radius, int viewpoint,
                            std::vector<double>& out) {
  const GridMap& map = context.map;
  out.assign(static_cast<size_t>(PolicyKernel::orbits(radius)), 0.0);
  const RoomRect& rect = map.room(map.room_of(viewpoint));
  const int first = map.cells_of_room(map.room_of(viewpoint)).front();
  const double scale = 1 / context.belief.total_weight();
  for_each_in_window(rect, first, map.cell_x(viewpoint) - rect.x, map.cell_y(viewpoint) - rect.y,
                     radius, [&](int orbit, int cell) {
                       out[static_cast<size_t>(orbit)] += context.belief.weight(cell) * scale;
                     });
}

void KernelPolicy::scores(const SearchContext& context, const PolicyKernel& kernel,
                          Eigen::VectorXd& out) {
  std::vector<double> weights;
  offset_weights(kernel, weights);
  scores(context, kernel.radius, weights, out);
}

namespace {

// The score of every viewpoint of every room: the window's cells row by row and, within a row,
// by column, as for_each_in_window visits them, each weight looked up by its offset (the
// orbit's weight, tabulated once), so the sum runs in the same order without an orbit() per
// cell. With the radius fixed at compile time (R > 0) the window's loops unroll.
template <int R, class Weights>
void convolve(const GridMap& map, const Weights& weight, double scale, int radius,
              const double* offset_weight, Eigen::VectorXd& out) {
  if constexpr (R > 0) radius = R;
  const int side = 2 * radius + 1;
  for (int room = 0; room < map.rooms(); ++room) {
    const RoomRect& rect = map.room(room);
    const int first = map.cells_of_room(room).front();
    for (int y = 0; y < rect.height; ++y) {
      for (int x = 0; x < rect.width; ++x) {
        double s = 0;
        for (int dy = -radius; dy <= radius; ++dy) {
          if (y + dy < 0 || y + dy >= rect.height) continue;
          const int row = first + (y + dy) * rect.width + x;
          const double* w = offset_weight + (dy + radius) * side + radius;
          for (int dx = -radius; dx <= radius; ++dx) {
            if (x + dx < 0 || x + dx >= rect.width) continue;
            s += w[dx] * weight(row + dx);
          }
        }
        out[first + y * rect.width + x] = s * scale;
      }
    }
  }
}

}  // namespace

void KernelPolicy::scores(const SearchContext& context, int radius,
                          const std::vector<double>& offset_weight, Eigen::VectorXd& out) {
  out.resize(context.map.cells());
  const double scale = 1 / context.belief.total_weight();
  const auto weight = context.belief.weights();
  const double* w = offset_weight.data();
  switch (radius) {
    case 1:
      return convolve<1>(context.map, weight, scale, radius, w, out);
    case 2:
      return convolve<2>(context.map, weight, scale, radius, w, out);
    default:
      return convolve<0>(context.map, weight, scale, radius, w, out);
  }
}

// A negative score (the fit can give one where there is almost no mass) is worth nothing:
// divided by time it would favour the farthest viewpoint. The walks are the map's table's where
// it has one (DistancesFrom's walks, one load each).
int KernelPolicy::next_scene(const SearchContext& context) {
  scores(context, kernel_.radius, offset_weights_, scores_);
  const double scene_time = std::max(context.model.scene_time, 1e-9);
  int best = -1;
  double best_value = -1;
  auto consider = [&](int c, int walk) {
    const double value = std::max(scores_[c], 0.0) / (walk * context.move_time + scene_time);
    if (value > best_value) {
      best_value = value;
      best = c;
    }
  };
  const int cells = context.map.cells();
  if (const WalkTable* walks = context.map.walk_table()) {
    const std::span<const uint16_t> walk = walks->from(context.robot_cell);
    for (int c = 0; c < cells; ++c) consider(c, walk[static_cast<size_t>(c)]);
    return best;
  }
  distances_.reset(context.map, context.robot_cell);
  for (int c = 0; c < cells; ++c) consider(c, distances_.to(c));
  return best;
}

namespace {

// A belief as a search produces them, where the robot stands then: a rough prior (log-normal
// cell weights of a random spread), a target drawn from it, and up to `max_observations`
// scenes chosen by the planner itself, answered by the robot's own model: the beliefs a
// search following the planner meets, after any number of "absent" answers.
CellBelief training_belief(const GridMap& map, const KernelTraining& t, Rng& rng, int& robot) {
  const double spread = 1.5 * rng.uniform();
  Eigen::VectorXd prior(map.cells());
  for (int c = 0; c < map.cells(); ++c) prior[c] = std::exp(spread * rng.normal());
  CellBelief belief(prior);
  double u = rng.uniform() * belief.total_weight();
  int target = 0;
  while (target + 1 < map.cells() && (u -= belief.weight(target)) > 0) ++target;
  robot = static_cast<int>(rng.below(static_cast<uint64_t>(map.cells())));
  const int scenes = static_cast<int>(rng.below(static_cast<uint64_t>(t.max_observations + 1)));
  LookaheadPolicy planner(t.horizon, map.cells());
  for (int s = 0; s < scenes; ++s) {
    const int viewpoint = planner.next_scene({map, belief, t.model, robot, t.move_time});
    const int ring = map.ring_in_view(viewpoint, target);
    const double p_present =
        ring < 0 ? t.model.false_positive : t.model.p_present(t.model.visibility.of_ring(ring));
    belief.observe_scene(map.field_of_view(viewpoint), t.model, rng.bernoulli(p_present));
    robot = viewpoint;
  }
  return belief;
}

struct Sample {
  // Per viewpoint: the kernel's features over the time to get there and analyse the scene,
  // so that the policy's value is weights . inputs[a], linear in the weights.
  std::vector<Eigen::VectorXd> inputs;
  std::vector<double> plan_rate;  // the planner's best plan ratio starting at each viewpoint
  int planner_choice = 0;
  CellBelief belief;
  int robot = 0;
};

Sample planner_sample(const GridMap& map, const KernelTraining& t, uint64_t index) {
  Rng rng(t.seed, index, Stream::kernel_training);
  int robot = 0;
  CellBelief belief = training_belief(map, t, rng, robot);
  Sample s{{}, {}, 0, std::move(belief), robot};
  const SearchContext context{map, s.belief, t.model, s.robot, t.move_time};
  LookaheadPolicy planner(t.horizon, map.cells());
  s.planner_choice = planner.next_scene(context);
  s.inputs.resize(static_cast<size_t>(map.cells()));
  s.plan_rate.resize(static_cast<size_t>(map.cells()));
  std::vector<double> f;
  for (const auto& a : planner.last_first_actions()) {
    KernelPolicy::features(context, t.radius, a.cell, f);
    s.inputs[a.cell] =
        Eigen::Map<const Eigen::VectorXd>(f.data(), static_cast<long>(f.size())) / a.first_time;
    s.plan_rate[a.cell] = a.information / a.time;
  }
  return s;
}

// The log-likelihood of the planner's choices under P(a) ∝ exp(w . inputs[a]), less a small
// ridge, its gradient and its (negative definite) Hessian.
struct Likelihood {
  double value = 0;
  Eigen::VectorXd gradient;
  Eigen::MatrixXd hessian;
};

Likelihood choice_likelihood(const std::vector<Sample>& samples, const Eigen::VectorXd& w,
                             double ridge) {
  const long n = w.size();
  Likelihood l{-0.5 * ridge * w.squaredNorm(), -ridge * w,
               -ridge * Eigen::MatrixXd::Identity(n, n)};
  Eigen::VectorXd mean(n);
  Eigen::MatrixXd second(n, n);
  std::vector<double> score;
  for (const Sample& s : samples) {
    score.resize(s.inputs.size());
    double top = -std::numeric_limits<double>::infinity();
    for (size_t a = 0; a < s.inputs.size(); ++a) top = std::max(top, score[a] = w.dot(s.inputs[a]));
    double z = 0;
    mean.setZero();
    second.setZero();
    for (size_t a = 0; a < s.inputs.size(); ++a) {
      const double p = std::exp(score[a] - top);
      z += p;
      mean += p * s.inputs[a];
      second.noalias() += p * s.inputs[a] * s.inputs[a].transpose();
    }
    mean /= z;
    second /= z;
    l.value += score[static_cast<size_t>(s.planner_choice)] - top - std::log(z);
    l.gradient += s.inputs[static_cast<size_t>(s.planner_choice)] - mean;
    l.hessian -= second - mean * mean.transpose();
  }
  return l;
}

}  // namespace

// The weights are the maximum-likelihood multinomial logit of the planner's choices: the
// policy takes argmax_a w . inputs[a], so the fit asks directly for the planner's choices
// (a least-squares fit of the planner's action values, tried first, matched them on 68 % of
// held-out beliefs and lingered in trials, 2.4 times the one-step policy's search time: a
// linear kernel cannot follow the values' curvature, only their ranking). The likelihood is
// concave, so Newton's method from w = 0 finds its maximum; the ridge (1e-6 of the
// curvature's scale) only keeps the weights finite when the choices are separable.
KernelFit fit_policy_kernel(const KernelTraining& t) {
  const GridMap map = row_of_rooms({"region"}, t.room_width, t.room_height);
  const int orbits = PolicyKernel::orbits(t.radius);
  std::vector<Sample> training, held_out;
  for (int i = 0; i < t.beliefs; ++i)
    training.push_back(planner_sample(map, t, static_cast<uint64_t>(i)));
  for (int i = 0; i < t.beliefs; ++i)
    held_out.push_back(planner_sample(map, t, static_cast<uint64_t>(t.beliefs + i)));
  Eigen::VectorXd w = Eigen::VectorXd::Zero(orbits);
  const double ridge = 1e-6 * -choice_likelihood(training, w, 0).hessian.trace() / orbits;
  double last = -std::numeric_limits<double>::infinity();
  for (int step = 0; step < 100; ++step) {
    const Likelihood l = choice_likelihood(training, w, ridge);
    Eigen::VectorXd move = -l.hessian.ldlt().solve(l.gradient);
    // A halved step when the full one lowers the likelihood (far from the maximum).
    double value = choice_likelihood(training, w + move, ridge).value;
    while (value < l.value && move.norm() > 1e-12 * (1 + w.norm())) {
      move /= 2;
      value = choice_likelihood(training, w + move, ridge).value;
    }
    w += move;
    if (value - last < 1e-10 * std::abs(value)) break;
    last = value;
  }
  KernelFit fit;
  fit.kernel.radius = t.radius;
  fit.kernel.weights.assign(w.data(), w.data() + orbits);
  fit.log_likelihood =
      choice_likelihood(training, w, 0).value / static_cast<double>(training.size());
  auto agreement = [&](const std::vector<Sample>& samples, SearchPolicy& policy,
                       double* value_share) {
    double agree = 0, share = 0;
    for (const Sample& s : samples) {
      const int k = policy.next_scene({map, s.belief, t.model, s.robot, t.move_time});
      const double best = s.plan_rate[s.planner_choice];
      // A tie in the planner's values counts as agreement.
      agree += k == s.planner_choice || s.plan_rate[k] >= best * (1 - 1e-9);
      share += best > 0 ? s.plan_rate[k] / best : 1.0;
    }
    if (value_share) *value_share = share / static_cast<double>(samples.size());
    return agree / static_cast<double>(samples.size());
  };
  KernelPolicy kernel(fit.kernel);
  InformationGainPolicy one_step;
  fit.training_agreement = agreement(training, kernel, nullptr);
  fit.held_out_agreement = agreement(held_out, kernel, &fit.held_out_value_share);
  fit.one_step_agreement = agreement(held_out, one_step, &fit.one_step_value_share);
  return fit;
}

}  // namespace aspomdp
