#include "sim/sensor.hpp"

#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <cstdlib>

#include "core/search/camera.hpp"

namespace aspomdp {

namespace {

// Extra detector noise (Fig. 6): an operator says "match" when a latent score
// Phi^-1(p) + N(0, 1) + N(0, sigma^2) is positive. With sigma = 0 that is P(match) = p; noise
// pulls every rate towards 1/2: P = Phi(Phi^-1(p) / sqrt(1 + sigma^2)).
double with_noise(double p, double sigma) {
  if (sigma <= 0 || p <= 0 || p >= 1) return p;
  const boost::math::normal standard;
  return boost::math::cdf(standard,
                          boost::math::quantile(standard, p) / std::sqrt(1 + sigma * sigma));
}

}  // namespace

SceneSimulator::SceneSimulator(const DomainConfig& domain, int target_class)
    : domain_(domain), target_class_(target_class), perception_(make_perception(domain.world)) {
  policy_ = std::make_unique<ScenePolicy>(LowLevelPolicy(domain.low_level_for(target_class)),
                                          domain.robot.high_level);
  for (const OperatorSpec& op : domain.world.operators) {
    const Confusion& c = op.confusion_for(target_class, domain.kb.classes);
    p_match_.push_back({with_noise(c[0][0], domain.world.observation_noise_sigma),
                        with_noise(c[1][0], domain.world.observation_noise_sigma)});
  }
}

SceneOutcome SceneSimulator::analyse(const World& world, int viewpoint, Rng& rng) const {
  struct Roi {
    bool target;
  };
  Roi rois[64];
  int count = 0;
  const GridMap& map = domain_.map;
  // Objects are few (tens): scanning them beats keeping a per-cell index per world.
  for (size_t o = 0; o < world.object_cell.size(); ++o) {
    const int cell = world.object_cell[o];
    if (cell < 0) continue;  // not in this world
    const int ring = map.ring_in_view(viewpoint, cell);
    if (ring < 0) continue;
    const bool seen = perception_->sees(world, map, viewpoint, static_cast<int>(o), ring, rng);
    if (seen && count < 64) rois[count++] = {static_cast<int>(o) == world.target};
  }
  // More candidates than the scene processing handles: a random subset (shuffle, then cut).
  for (int i = count; i > 1; --i) std::swap(rois[i - 1], rois[rng.below(static_cast<uint64_t>(i))]);
  count = std::min(count, domain_.world.max_rois);

  SceneOutcome outcome;
  outcome.rois = count;
  for (int i = 0; i < count; ++i) outcome.target_in_rois |= rois[i].target;
  const SceneResult result = policy_->run(count, [&](int roi, int op) {
    return rng.bernoulli(p_match_[static_cast<size_t>(op)][rois[roi].target ? 0 : 1]);
  });
  outcome.present = result.present;
  outcome.time = domain_.world.scene_time + result.time;
  return outcome;
}

std::vector<int> SceneSimulator::recognise(const World& world, int viewpoint, Rng& rng) const {
  const Recognition& r = domain_.world.recognition;
  std::vector<int> recognised;
  const int objects = static_cast<int>(world.object_cell.size());
  for (int o = 0; o < objects; ++o) {
    if (world.object_cell[static_cast<size_t>(o)] != viewpoint || o == world.searched_object)
      continue;
    if (!rng.bernoulli(r.true_positive)) continue;
    int named = o;
    if (objects > 1 && rng.bernoulli(r.false_identity)) {
      // Mistaken for another object of the domain, uniformly.
      named = static_cast<int>(rng.below(static_cast<uint64_t>(objects - 1)));
      if (named >= o) ++named;
    }
    recognised.push_back(named);
  }
  return recognised;
}

namespace {

// One look at the target from a viewpoint in each ring around its cell (a random one of the
// ring's cells in its room): what the world's perception shows of an object there.
void look_in_each_ring(const GridMap& map, const Perception& perception, const World& world,
                       Rng rng, std::array<int, 3>& seen, std::array<int, 3>& looks) {
  const int cell = world.target_cell();
  if (cell < 0) return;
  for (int ring = 0; ring < 3; ++ring) {
    int candidates[4];
    int count = 0;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (std::abs(dx) + std::abs(dy) != ring) continue;
        const int viewpoint = map.cell_at(map.cell_x(cell) + dx, map.cell_y(cell) + dy);
        if (viewpoint >= 0 && map.ring_in_view(viewpoint, cell) == ring)
          candidates[count++] = viewpoint;
      }
    }
    if (count == 0) continue;
    const int viewpoint = candidates[rng.below(static_cast<uint64_t>(count))];
    ++looks[static_cast<size_t>(ring)];
    seen[static_cast<size_t>(ring)] +=
        perception.sees(world, map, viewpoint, world.target, ring, rng);
  }
}

}  // namespace

namespace {

// An object of the simulator's class, drawn to be the calibration scene's target.
int calibration_target(const DomainConfig& domain, const SceneSimulator& simulator, Rng& rng) {
  std::vector<int> candidates;
  for (size_t o = 0; o < domain.kb.objects.size(); ++o) {
    if (domain.primary_class_of(static_cast<int>(o)) == simulator.target_class())
      candidates.push_back(static_cast<int>(o));
  }
  if (candidates.empty())
    throw InputError(domain.source + ": no object of class \"" +
                     domain.kb.classes.name(simulator.target_class()) +
                     "\" to calibrate the scene model on");
  return candidates[rng.below(candidates.size())];
}

// A viewpoint whose field of view misses the target (the false-positive scene).
int viewpoint_missing(const GridMap& map, int target_cell, Rng& rng) {
  int away = target_cell;
  for (int tries = 0; tries < 1000; ++tries) {
    away = static_cast<int>(rng.below(static_cast<uint64_t>(map.cells())));
    bool sees = false;
    for (const FovCell& f : map.field_of_view(away)) sees |= f.cell == target_cell;
    if (!sees) break;
  }
  return away;
}

// What the calibration scenes counted.
struct Counts {
  int scenes = 0, hits = 0, false_alarms = 0;
  double time = 0;
  std::array<int, 3> seen{}, looks{};
};

// The learned model from the counts.
Calibration learned_model(const Counts& k) {
  Calibration c;
  const int n = k.scenes;
  c.scenes = n;
  c.model.scene_time = k.time / (2.0 * n);
  // Keep the learned rates off 0 and 1: a rate of exactly 0 would make one contrary
  // observation impossible under the robot's model (add-one smoothing).
  c.model.true_positive = (k.hits + 1.0) / (n + 2.0);
  c.model.false_positive = (k.false_alarms + 1.0) / (n + 2.0);
  c.tp_stderr = std::sqrt(c.model.true_positive * (1 - c.model.true_positive) / n);
  c.fp_stderr = std::sqrt(c.model.false_positive * (1 - c.model.false_positive) / n);
  for (size_t r = 0; r < 3; ++r) {
    c.looks[r] = k.looks[r];
    c.seen_rate[r] = k.looks[r] > 0 ? static_cast<double>(k.seen[r]) / k.looks[r] : 0.0;
  }
  // Relative to the centre's, as the true-positive rate is measured there; a ring never looked
  // at (rooms one cell wide) keeps 0.
  const double centre = c.seen_rate[0] > 0 ? c.seen_rate[0] : 1.0;
  c.model.visibility.edge = std::min(1.0, c.seen_rate[1] / centre);
  c.model.visibility.diagonal = std::min(1.0, c.seen_rate[2] / centre);
  c.model.camera_radius = camera_radius_for_edge_weight(c.model.visibility.edge);
  return c;
}

}  // namespace

World calibration_world(const DomainConfig& domain, uint64_t seed, int scene) {
  return generate_world(domain, seed ^ 0x5ca1ab1eULL, static_cast<uint64_t>(scene), {});
}

Calibration calibrate(const DomainConfig& domain, const SceneSimulator& simulator, uint64_t seed,
                      const std::vector<World>* worlds) {
  // In each calibration world the scene is taken centred on the target (true positives) or
  // away from it (false positives).
  Counts counts;
  counts.scenes = domain.robot.search.calibration_scenes;
  const auto target_class = static_cast<uint64_t>(simulator.target_class());
  for (int i = 0; i < counts.scenes; ++i) {
    World world = worlds ? (*worlds)[static_cast<size_t>(i)] : calibration_world(domain, seed, i);
    // Calibrate for the simulator's class: make an object of that class the target.
    Rng rng(seed, static_cast<uint64_t>(i), Stream::calibration, {target_class});
    world.target = world.searched_object = calibration_target(domain, simulator, rng);
    world.target_class = simulator.target_class();
    const int target_cell = world.target_cell();
    const SceneOutcome on = simulator.analyse(world, target_cell, rng);
    counts.hits += on.present;
    counts.time += on.time;
    const SceneOutcome off =
        simulator.analyse(world, viewpoint_missing(domain.map, target_cell, rng), rng);
    counts.false_alarms += off.present;
    counts.time += off.time;
    // Its own stream, so that the scenes above draw what they drew before rings were calibrated.
    const Rng ring_looks(seed, static_cast<uint64_t>(i), Stream::calibration, {target_class, 0xF0});
    look_in_each_ring(domain.map, simulator.perception(), world, ring_looks, counts.seen,
                      counts.looks);
  }
  return learned_model(counts);
}

}  // namespace aspomdp
