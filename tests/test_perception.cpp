// The world's perception (learned and camera), the camera's geometry, what calibration learns
// from each, and the robot's correlated-look model.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "core/agent/agent.hpp"
#include "core/search/camera.hpp"
#include "core/search/looks.hpp"
#include "core/search/one_step_policy.hpp"
#include "sim/domain.hpp"
#include "sim/perception.hpp"
#include "sim/sensor.hpp"
#include "sim/world.hpp"
#include "tests/test_support.hpp"

namespace aspomdp {
namespace {

DomainConfig paper_domain(const std::string& perception) {
  DomainConfig d = load_domain(testing::source_dir() / "configs/domain_paper.json");
  d.world.perception = perception;
  return d;
}

// Closed forms for a radius of one cell: the part of an edge neighbour within one cell of the
// viewpoint's centre is sqrt(3)/4 + pi/6 - 1/2, of a corner neighbour pi/12 - sqrt(3)/4 + 1/4
// (the disc's segment beyond x = 1/2, integrated by hand); the centre is covered whole.
TEST(Camera, CoverageMatchesTheClosedForms) {
  EXPECT_NEAR(camera_coverage(1.0, 0, 0), 1.0, 1e-12);
  EXPECT_NEAR(camera_coverage(1.0, 1, 0), std::sqrt(3.0) / 4 + M_PI / 6 - 0.5, 1e-12);
  EXPECT_NEAR(camera_coverage(1.0, 0, -1), std::sqrt(3.0) / 4 + M_PI / 6 - 0.5, 1e-12);
  EXPECT_NEAR(camera_coverage(1.0, 1, 1), M_PI / 12 - std::sqrt(3.0) / 4 + 0.25, 1e-12);
  // Radius 1/2: the inscribed disc, pi/4 of the centre, nothing of the neighbours.
  EXPECT_NEAR(camera_coverage(0.5, 0, 0), M_PI / 4, 1e-12);
  EXPECT_NEAR(camera_coverage(0.5, 1, 0), 0.0, 1e-12);
  // Radius 3/2 covers the edge neighbour to x = 3/2 except two corners: 1 - 2 * the part of
  // [1/2, 3/2] x [1/2, 1/2 + ...] outside; checked against a fine midpoint sum instead.
  double sum = 0;
  const int n = 2000;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) sum += camera_sees(1.5, 1, 0, {(i + 0.5) / n, (j + 0.5) / n});
  EXPECT_NEAR(camera_coverage(1.5, 1, 0), sum / (double(n) * n), 1e-5);
}

TEST(Camera, TheRadiusIsRecoveredFromTheEdgeWeight) {
  for (double r : {0.55, 0.7, 0.8, 1.0, 1.2, 1.45}) {
    EXPECT_NEAR(camera_radius_for_edge_weight(camera_field_of_view(r).edge), r, 1e-9) << r;
  }
}

// The paper domain's learned world draws each look with the camera's coverage.
TEST(Perception, LearnedWorldsVisibilitiesAreTheCamerasCoverage) {
  const DomainConfig d = paper_domain("learned");
  EXPECT_EQ(d.world.perception, "learned");
  EXPECT_NEAR(d.world.look_visibility[1], std::sqrt(3.0) / 4 + M_PI / 6 - 0.5, 1e-12);
  EXPECT_NEAR(d.world.look_visibility[2], M_PI / 12 - std::sqrt(3.0) / 4 + 0.25, 1e-12);
}

// Learned perception: over 20 000 looks per ring from fixed viewpoints, the share that sees an
// object is its ring's visibility, within 4 standard errors (binomial: sqrt(v (1 - v) / n)).
TEST(Perception, LearnedLooksSeeWithTheRingsVisibility) {
  const DomainConfig d = paper_domain("learned");
  const auto perception = make_perception(d.world);
  World w = generate_world(d, 3, 0, {});
  const int object = w.target, cell = w.target_cell();
  const int n = 20000;
  for (int ring = 0; ring < 3; ++ring) {
    int viewpoint = -1;
    for (int c = 0; c < d.map.cells() && viewpoint < 0; ++c) {
      if (d.map.ring_in_view(c, cell) == ring) viewpoint = c;
    }
    ASSERT_GE(viewpoint, 0);
    int seen = 0;
    for (int i = 0; i < n; ++i) {
      Rng rng(1, static_cast<uint64_t>(i), Stream::sensor, {static_cast<uint64_t>(ring)});
      seen += perception->sees(w, d.map, viewpoint, object, ring, rng);
    }
    const double v = d.world.look_visibility[static_cast<size_t>(ring)];
    EXPECT_NEAR(static_cast<double>(seen) / n, v, 4 * std::sqrt(v * (1 - v) / n) + 1e-12)
        << "ring " << ring;
  }
}

// The visual operators answer from their learned confusions: with the target alone in view
// (learned perception; centre visibility 1, so it is the scene's one ROI), the share of scenes
// that say "present" is the SP-POMDP's exact emergent rate for one ROI, within 4 standard errors.
TEST(Perception, OperatorsAnswerFromTheirConfusions) {
  const auto dir = testing::temp_dir("operator_domain");
  testing::write_file(dir / "domain.json", R"({
    "kb": {"rooms": ["a", "b"], "classes": {"object": null, "mug": "object", "pen": "object"},
           "objects": [{"name": "mug1", "class": "mug"}, {"name": "pen1", "class": "pen"}]},
    "map": {"rooms": [{"name": "a", "x": 0, "y": 0, "width": 3, "height": 3},
                      {"name": "b", "x": 3, "y": 0, "width": 3, "height": 3}],
            "doors": [[2, 1, 3, 1]]},
    "sensor": {"operators": [{"name": "colour", "time": 0.1, "confusion": {"default": [[0.7, 0.3], [0.2, 0.8]]}},
                             {"name": "shape", "time": 0.2, "confusion": {"default": [[0.85, 0.15], [0.1, 0.9]]}}]},
    "search": {"calibration_scenes": 200}
  })");
  const DomainConfig d = load_domain(dir / "domain.json");
  const int mug = d.kb.classes.find("mug");
  const SceneSimulator simulator(d, mug);
  World w;
  w.object_cell = {d.map.cell_at(1, 1), d.map.cell_at(4, 1)};
  w.object_offset = {{0.5, 0.5}, {0.5, 0.5}};
  w.target = w.searched_object = 0;
  w.target_class = mug;
  const int n = 40000;
  int present = 0;
  for (int i = 0; i < n; ++i) {
    Rng rng(2, static_cast<uint64_t>(i), Stream::sensor);
    present += simulator.analyse(w, w.object_cell[0], rng).present;
  }
  const double p = simulator.policy().confusion(1).p_present_given_target;
  EXPECT_NEAR(static_cast<double>(present) / n, p, 4 * std::sqrt(p * (1 - p) / n));
}

// Camera perception: two looks from one viewpoint see exactly the same objects, and an object
// is seen exactly when its position lies within the radius.
TEST(Perception, CameraLooksFromOneViewpointAgree) {
  const DomainConfig d = paper_domain("camera");
  const auto perception = make_perception(d.world);
  int seen_total = 0, unseen_total = 0;
  for (uint64_t t = 0; t < 50; ++t) {
    const World w = generate_world(d, 9, t, {});
    for (int viewpoint = 0; viewpoint < d.map.cells(); ++viewpoint) {
      for (int o = 0; o < static_cast<int>(w.object_cell.size()); ++o) {
        const int cell = w.object_cell[static_cast<size_t>(o)];
        if (cell < 0) continue;
        const int ring = d.map.ring_in_view(viewpoint, cell);
        if (ring < 0) continue;
        Rng first(1, t, Stream::sensor, {static_cast<uint64_t>(viewpoint), 0});
        Rng second(1, t, Stream::sensor, {static_cast<uint64_t>(viewpoint), 1});
        const bool a = perception->sees(w, d.map, viewpoint, o, ring, first);
        ASSERT_EQ(a, perception->sees(w, d.map, viewpoint, o, ring, second));
        const double dx = d.map.cell_x(cell) - d.map.cell_x(viewpoint) +
                          w.object_offset[static_cast<size_t>(o)][0] - 0.5;
        const double dy = d.map.cell_y(cell) - d.map.cell_y(viewpoint) +
                          w.object_offset[static_cast<size_t>(o)][1] - 0.5;
        ASSERT_EQ(a, dx * dx + dy * dy <= 1.0);
        (a ? seen_total : unseen_total)++;
      }
    }
  }
  EXPECT_GT(seen_total, 1000);
  EXPECT_GT(unseen_total, 1000);
}

// Calibration learns the field of view from whichever perception the world has: in the learned
// world the given visibilities, in the camera world the coverage (positions are uniform in a
// cell), both within 4 standard errors of the looks it took; and the radius near 1.
TEST(Calibration, LearnsTheFieldOfViewFromEitherPerception) {
  for (const std::string kind : {"learned", "camera"}) {
    const DomainConfig d = paper_domain(kind);
    const SceneSimulator simulator(d, d.kb.classes.find("textbook"));
    const Calibration c = calibrate(d, simulator, 17);
    ASSERT_GT(c.looks[1], 3000) << kind;
    for (size_t ring = 1; ring < 3; ++ring) {
      const double v = d.world.look_visibility[ring];
      EXPECT_NEAR(c.seen_rate[ring], v, 4 * std::sqrt(v * (1 - v) / c.looks[ring]))
          << kind << " ring " << ring;
    }
    EXPECT_DOUBLE_EQ(c.seen_rate[0], 1.0) << kind;
    EXPECT_DOUBLE_EQ(c.model.visibility.edge, c.seen_rate[1]);
    // d r / d edge is about 1.3 near r = 1 and the edge's standard error about 0.008.
    EXPECT_NEAR(c.model.camera_radius, 1.0, 4 * 1.3 * 0.008) << kind;
  }
}

// A one-room 3 x 1 map, the robot's camera of radius 1: cells 0, 1, 2 in a row.
struct Row {
  GridMap map = row_of_rooms({"r"}, 3, 1);
};

// Deterministic seeing: a scene says "present" exactly when the camera sees the target (tp 1,
// fp 0). Two identical looks from one viewpoint then tell no more than one: the posterior after
// the second equals the posterior after the first. The independent-look model, which would
// count the second look again, moves.
TEST(CorrelatedLooks, ASecondIdenticalLookUnderDeterministicSeeingChangesNothing) {
  const Row row;
  SceneSensorModel model{1.0, 0.0, 1.0, camera_field_of_view(1.0), 1.0};
  CorrelatedLooks looks(row.map, model);
  CellBelief belief(Eigen::Vector3d::Constant(1.0 / 3));
  const auto& fov = row.map.field_of_view(0);  // cells 0 and 1
  // The 16 x 16 grid's coverage of cell 1 before any look.
  const double e = looks.p_seen(0, 1) / looks.p_seen(0, 0);
  auto look = [&](bool present) {
    double v[16], inside[16];
    looks.visibilities(0, fov, std::span<double>(v, fov.size()));
    for (size_t j = 0; j < fov.size(); ++j) inside[j] = model.likelihood(v[j], present);
    belief.observe(fov, std::span<const double>(inside, fov.size()),
                   model.outside_likelihood(present));
    looks.observe(0, fov, present);
  };
  look(true);
  const Eigen::VectorXd once = belief.posterior();
  // By hand: posterior (1, e, 0) / (1 + e).
  EXPECT_NEAR(once[0], 1 / (1 + e), 1e-15);
  EXPECT_NEAR(once[1], e / (1 + e), 1e-15);
  EXPECT_EQ(once[2], 0.0);
  EXPECT_NEAR(e, camera_coverage(1.0, 1, 0), 0.02);  // the grid's resolution
  look(true);
  const Eigen::VectorXd twice = belief.posterior();
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(twice[c], once[c], 1e-15) << c;
  // Cell 1's target is now known to stand within the radius: it is seen for sure from 0.
  EXPECT_NEAR(looks.p_seen(0, 1), 1.0, 1e-15);
}

// With a noisy sensor (tp 0.9, fp 0.1) the second look is still evidence about whether the
// scene's answer was noise, but not about where in the view the target is: by hand, the
// correlated posterior after two "present" looks from cell 0 is, per cell,
//   cell 0: 0.9^2,  cell 1: e 0.9^2 + (1 - e) 0.1^2,  cell 2: 0.1^2   (then normalised),
// where the independent model would give cell 1 (e 0.9 + (1 - e) 0.1)^2.
TEST(CorrelatedLooks, TwoNoisyLooksByHand) {
  const Row row;
  SceneSensorModel model{0.9, 0.1, 1.0, camera_field_of_view(1.0), 1.0};
  CorrelatedLooks looks(row.map, model);
  Agent agent(row.map, 1.0, CellBelief(Eigen::Vector3d::Constant(1.0 / 3)),
              std::make_unique<InformationGainPolicy>(), model,
              std::make_unique<CorrelatedLooks>(row.map, model));
  const double e = looks.p_seen(0, 1);
  agent.observe({0, true, {}}, 0.999);
  agent.observe({0, true, {}}, 0.999);
  const double w0 = 0.81, w1 = e * 0.81 + (1 - e) * 0.01, w2 = 0.01, total = w0 + w1 + w2;
  EXPECT_NEAR(agent.belief().probability(0), w0 / total, 1e-14);
  EXPECT_NEAR(agent.belief().probability(1), w1 / total, 1e-14);
  EXPECT_NEAR(agent.belief().probability(2), w2 / total, 1e-14);
}

// The policy weighs looks with the same model: after many "present" looks from cell 0, one
// more from there gains (almost) nothing, so the correlated robot looks from elsewhere, while
// the independent one keeps looking from where it stands.
TEST(CorrelatedLooks, ThePolicyStopsRepeatingALookThatCannotTellCellsApart) {
  const GridMap map = row_of_rooms({"r"}, 4, 1);
  SceneSensorModel model{0.9, 0.05, 1.0, camera_field_of_view(1.0), 1.0};
  Eigen::VectorXd prior(4);
  prior << 0.45, 0.45, 0.05, 0.05;
  Agent correlated(map, 1.0, CellBelief(prior), std::make_unique<InformationGainPolicy>(), model,
                   std::make_unique<CorrelatedLooks>(map, model));
  Agent independent(map, 1.0, CellBelief(prior), std::make_unique<InformationGainPolicy>(), model);
  for (int i = 0; i < 6; ++i) {
    correlated.observe({0, true, {}}, 0.999);
    independent.observe({0, true, {}}, 0.999);
  }
  EXPECT_NE(correlated.next_viewpoint(0), 0);
  // The independent robot believes cell 0 ever more (each look is new evidence for it).
  EXPECT_GT(independent.belief().probability(0), correlated.belief().probability(0));
}

// With correlated looks the pruned scan chooses what the full scan does: 300 random beliefs on
// the paper's map after 0-40 random looks.
TEST(CorrelatedLooks, PruningNeverChangesTheChoice) {
  const GridMap map = row_of_rooms({"a", "b", "c", "d"}, 5, 5);
  std::mt19937_64 rng(19);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int moved = 0;
  for (int i = 0; i < 300; ++i) {
    const SceneSensorModel model{0.6 + 0.4 * u(rng), 0.1 * u(rng) + 1e-3, 0.5 + u(rng),
                                 camera_field_of_view(1.0), 1.0};
    Eigen::VectorXd prior(map.cells());
    for (int c = 0; c < map.cells(); ++c) prior[c] = i % 2 ? u(rng) : std::exp(10 * u(rng));
    Agent agent(map, 1.0, CellBelief(prior), std::make_unique<InformationGainPolicy>(), model,
                std::make_unique<CorrelatedLooks>(map, model));
    const int looks = static_cast<int>(rng() % 41);
    for (int k = 0; k < looks; ++k)
      agent.observe({static_cast<int>(rng() % 100), u(rng) < 0.3, {}}, 0.9999);
    const int robot = static_cast<int>(rng() % 100);
    InformationGainPolicy pruned, full(false);
    const SearchContext context{map, agent.belief(), model, robot, 1.0, &agent.looks()};
    ASSERT_EQ(pruned.next_scene(context), full.next_scene(context)) << "case " << i;
    moved += pruned.last_evaluated() < full.last_evaluated();
  }
  EXPECT_GT(moved, 150);  // and the pruning does skip work
}

// The correlated-look model point by point, as it was first written: each looked-at cell keeps
// its own s x s vector of point probabilities, updated and summed point by point. The shared
// look states must give its numbers bit for bit.
class PointByPoint {
 public:
  PointByPoint(const CameraGeometry& geometry, const SceneSensorModel& model)
      : g_(geometry),
        model_(model),
        position_(static_cast<size_t>(geometry.map().cells())),
        reset_(position_.size()) {
    p_present_seen_ = std::clamp(model.p_present(1.0 / g_.coverage()[4]), 0.0, 1.0);
    const double span = model.true_positive - model.false_positive;
    scale_ = span != 0 ? (p_present_seen_ - model.false_positive) / span : 1.0;
  }
  size_t offset(int viewpoint, int cell) const {
    const GridMap& map = g_.map();
    return static_cast<size_t>((map.cell_x(cell) - map.cell_x(viewpoint) + 1) +
                               3 * (map.cell_y(cell) - map.cell_y(viewpoint) + 1));
  }
  double p_seen(int viewpoint, int cell) const {
    const std::vector<double>& p = position_[static_cast<size_t>(cell)];
    if (p.empty() || reset_[static_cast<size_t>(cell)])
      return g_.coverage()[offset(viewpoint, cell)];
    const std::vector<uint8_t>& m = g_.masks()[offset(viewpoint, cell)];
    double share = 0;
    for (size_t i = 0; i < p.size(); ++i) share += m[i] ? p[i] : 0.0;
    return share;
  }
  double entropy(int viewpoint, int cell) const {
    return binary_entropy(std::clamp(model_.p_present(p_seen(viewpoint, cell) * scale_), 0.0, 1.0));
  }
  void observe(int viewpoint, bool present) {
    const double seen = present ? p_present_seen_ : 1.0 - p_present_seen_;
    const double unseen = model_.outside_likelihood(present);
    for (const FovCell& f : g_.map().field_of_view(viewpoint)) {
      std::vector<double>& p = position_[static_cast<size_t>(f.cell)];
      if (p.empty()) p.assign(static_cast<size_t>(g_.points()), 1.0 / g_.points());
      const std::vector<uint8_t>& m = g_.masks()[offset(viewpoint, f.cell)];
      double total = 0;
      for (size_t i = 0; i < p.size(); ++i) {
        p[i] *= m[i] ? seen : unseen;
        total += p[i];
      }
      reset_[static_cast<size_t>(f.cell)] = !(total > 0);
      if (!(total > 0)) {
        p.assign(p.size(), 1.0 / static_cast<double>(p.size()));
        continue;
      }
      for (double& x : p) x /= total;
    }
  }
  double claimable_mass(const CellBelief& belief, double tau_plus) const {
    std::vector<double> total(g_.sets()), best(g_.sets());
    std::vector<int> order;
    std::vector<char> touched(g_.sets());
    const double scale = 1 / belief.total_weight();
    for (int c = 0; c < g_.map().cells(); ++c) {
      const double weight = belief.weight(c) * scale;
      if (!(weight > 0)) continue;
      const std::vector<double>& p = position_[static_cast<size_t>(c)];
      for (const CameraGeometry::Group& group : g_.groups(c)) {
        double share = 0;
        if (p.empty()) {
          share = static_cast<double>(group.points.size()) / g_.points();
        } else {
          for (int i : group.points) share += p[static_cast<size_t>(i)];
        }
        const size_t set = static_cast<size_t>(group.set);
        if (!touched[set]) order.push_back(group.set);
        touched[set] = 1;
        total[set] += weight * share;
        best[set] = std::max(best[set], weight * share);
      }
    }
    double claimable = 0;
    for (int set : order) {
      if (best[static_cast<size_t>(set)] > tau_plus * total[static_cast<size_t>(set)])
        claimable += total[static_cast<size_t>(set)];
    }
    return std::min(1.0, claimable);
  }

 private:
  const CameraGeometry& g_;
  SceneSensorModel model_;
  double p_present_seen_ = 1, scale_ = 1;
  std::vector<std::vector<double>> position_;
  std::vector<char> reset_;  // the last look left no mass: uniform again, shares the coverage
};

// One table of look states shared by successive trials (each a fresh CorrelatedLooks, as the
// trials of a thread are), emptied after the second, gives every number the point-by-point
// model gives: visibilities, entropies and claimable masses, == bit for bit; the claim check's
// bound gives the mass's own verdict, and the viewpoints' kept sums are the sums afresh. Radii
// below and above sqrt(2)/2, noisy models and a noise-free one (whose impossible answers reset
// a cell), and beliefs with and without empty cells, fixed and moved by the looks.
TEST(CorrelatedLooks, SharedLookStatesGiveThePointByPointNumbers) {
  const GridMap map = row_of_rooms({"a", "b", "c", "d"}, 5, 5);
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const double radius : {0.6, 1.0, 1.3}) {
    const auto geometry = std::make_shared<const CameraGeometry>(map, radius);
    for (int m = 0; m < 3; ++m) {
      SceneSensorModel model{0.6 + 0.4 * u(rng), 0.1 * u(rng) + 1e-3, 1.0,
                             camera_field_of_view(radius), radius};
      if (m == 2) model.true_positive = 1, model.false_positive = 0;
      auto states = std::make_shared<LookStates>(geometry, model);
      for (int trial = 0; trial < 4; ++trial) {
        if (trial == 2) states->clear();
        CorrelatedLooks looks(states, model);
        PointByPoint reference(*geometry, model);
        Eigen::VectorXd prior(map.cells());
        for (int c = 0; c < map.cells(); ++c) prior[c] = trial % 2 && c % 7 == 0 ? 0.0 : u(rng);
        CellBelief belief(prior);
        for (int k = 0; k < 40; ++k) {
          const int viewpoint = static_cast<int>(rng() % 100);
          const auto& fov = map.field_of_view(viewpoint);
          double v[16], h[16], inside[16];
          looks.visibilities(viewpoint, fov, std::span<double>(v, fov.size()));
          looks.answer_entropies(viewpoint, fov, std::span<double>(h, fov.size()));
          for (size_t j = 0; j < fov.size(); ++j) {
            ASSERT_EQ(looks.p_seen(viewpoint, fov[j].cell),
                      reference.p_seen(viewpoint, fov[j].cell));
            ASSERT_EQ(h[j], reference.entropy(viewpoint, fov[j].cell));
          }
          // The viewpoints' kept sums are the sums over their views as they stand.
          const LookModel::ViewpointSums sums = looks.viewpoint_sums(belief);
          for (int c = 0; c < map.cells(); c += 7) {
            const auto& view = map.field_of_view(c);
            double w[16], effective = 0, largest = 0;
            looks.visibilities(c, view, std::span<double>(w, view.size()));
            for (size_t j = 0; j < view.size(); ++j) {
              effective += belief.weight(view[j].cell) * w[j];
              largest = std::max(largest, w[j]);
            }
            ASSERT_EQ(sums.effective[static_cast<size_t>(c)], effective) << "viewpoint " << c;
            ASSERT_EQ(sums.largest[static_cast<size_t>(c)], largest) << "viewpoint " << c;
          }
          for (const double tau : {0.5, 0.8, 0.999}) {
            const double mass = reference.claimable_mass(belief, tau);
            ASSERT_EQ(looks.claimable_mass(belief, tau), mass)
                << "radius " << radius << " model " << m << " trial " << trial << " look " << k;
            // The bound's verdict is the mass's, the level just above or at it included.
            for (const double level : {1 - tau, mass, std::nextafter(mass, 2.0), 0.5 * mass})
              ASSERT_EQ(looks.claimable_below(belief, tau, level), mass < level)
                  << "level " << level << " mass " << mass << " look " << k;
          }
          // Half the trials move the belief with the looks (of a noisy model: the noise-free one's
          // random answers can be impossible), so that the bound sees weights change.
          const bool present = u(rng) < 0.3;
          if (trial < 2 && m < 2) {
            for (size_t j = 0; j < fov.size(); ++j) inside[j] = model.likelihood(v[j], present);
            belief.observe(fov, std::span<const double>(inside, fov.size()),
                           model.outside_likelihood(present));
          }
          looks.observe(viewpoint, fov, present);
          reference.observe(viewpoint, present);
        }
      }
      EXPECT_GT(states->size(), 1u);
    }
  }
}

// Two cells side by side (radius 1): a point of cell 0 seen from viewpoint 1 is seen from both
// viewpoints, as is its mirror point in cell 1, so the set {0, 1} holds equal masses of both
// cells and can never be claimed; the points seen from their own cell alone can. By hand, with
// the grid's coverage e of the neighbour: claimable mass 1 - e under a uniform belief. After a
// noise-free "present" from each viewpoint only the shared set is left: the robot settles, and
// reports a cell of the pair.
TEST(CorrelatedLooks, ARobotThatCannotTellTheCellsApartSettles) {
  const GridMap map = row_of_rooms({"r"}, 2, 1);
  const SceneSensorModel model{1.0, 0.0, 1.0, camera_field_of_view(1.0), 1.0};
  const CorrelatedLooks looks(map, model);
  const CellBelief uniform(Eigen::Vector2d::Constant(0.5));
  const double e = looks.p_seen(1, 0);
  EXPECT_NEAR(looks.claimable_mass(uniform, 0.8), 1 - e, 1e-12);
  Agent agent(map, 1.0, CellBelief(Eigen::Vector2d::Constant(0.5)),
              std::make_unique<InformationGainPolicy>(), model,
              std::make_unique<CorrelatedLooks>(map, model));
  EXPECT_EQ(agent.observe({0, true, {}}, 0.8), Agent::Verdict::search_on);
  EXPECT_EQ(agent.observe({1, true, {}}, 0.8), Agent::Verdict::settle);
  EXPECT_NEAR(agent.belief().probability(0), 0.5, 1e-12);
  EXPECT_NEAR(agent.looks().claimable_mass(agent.belief(), 0.8), 0.0, 1e-12);
  // The independent-look robot claims cell 0 or 1 on the same looks' evidence, never settles.
  Agent independent(map, 1.0, CellBelief(Eigen::Vector2d::Constant(0.5)),
                    std::make_unique<InformationGainPolicy>(), model);
  EXPECT_NE(independent.observe({0, true, {}}, 0.8), Agent::Verdict::settle);
}

// The independent-look model is the paper's Eq. (6): an agent without a look model updates
// exactly as CellBelief::observe_scene with the model's ring visibilities.
TEST(IndependentLooks, AreTheRingVisibilitiesOfEq6) {
  const GridMap map = row_of_rooms({"a", "b"}, 5, 5);
  const SceneSensorModel model{0.85, 0.04, 0.7, {0.456, 0.079}};
  Eigen::VectorXd prior = Eigen::VectorXd::LinSpaced(map.cells(), 1, 2);
  Agent agent(map, 1.0, CellBelief(prior), std::make_unique<InformationGainPolicy>(), model);
  CellBelief reference(prior);
  const int viewpoints[] = {12, 12, 7, 30, 44, 12};
  for (int i = 0; i < 6; ++i) {
    const bool present = i % 3 == 0;
    agent.observe({viewpoints[i], present, {}}, 0.999);
    reference.observe_scene(map.field_of_view(viewpoints[i]), model, present);
  }
  for (int c = 0; c < map.cells(); ++c)
    EXPECT_EQ(agent.belief().probability(c), reference.probability(c)) << c;
}

}  // namespace
}  // namespace aspomdp
