// The world's side of scene processing: which regions of interest a scene contains and what
// each visual operator truly answers on them, with the world's noise. The robot's side -- the
// SP-POMDP policies deciding which operator to run -- is core/scene/scene_pomdp.hpp.
#pragma once

#include <memory>
#include <vector>

#include "core/base/random.hpp"
#include "core/scene/scene_pomdp.hpp"
#include "core/search/belief.hpp"
#include "sim/domain.hpp"
#include "sim/perception.hpp"
#include "sim/world.hpp"

namespace aspomdp {

struct SceneOutcome {
  bool present = false;
  double time = 0;  // scene capture + every operator applied
  int rois = 0;
  bool target_in_rois = false;
};

class SceneSimulator {
 public:
  // Solves the robot's SP-POMDPs for `target_class` (LL and HL) once.
  SceneSimulator(const DomainConfig& domain, int target_class);

  // Analyses the scene seen from `viewpoint`: objects in its field of view become ROIs when the
  // world's perception sees them, at most max_rois of them; the HL/LL policies run on them and
  // the world answers each operator from its true confusion.
  SceneOutcome analyse(const World& world, int viewpoint, Rng& rng) const;

  // The objects the robot recognises in the scene's centre cell (what a dynamic KB commits):
  // each object standing there (the search target aside: that is the scene analysis's job) is
  // recognised with the domain's recognition.true_positive and then named wrongly, as a
  // uniformly drawn other object, with recognition.false_identity.
  std::vector<int> recognise(const World& world, int viewpoint, Rng& rng) const;

  const ScenePolicy& policy() const { return *policy_; }
  const Perception& perception() const { return *perception_; }
  int target_class() const { return target_class_; }

 private:
  const DomainConfig& domain_;
  int target_class_;
  std::unique_ptr<ScenePolicy> policy_;
  std::unique_ptr<Perception> perception_;
  // P(match) per operator for an ROI holding the target [0] or something else [1], after the
  // extra observation noise.
  std::vector<std::array<double, 2>> p_match_;
};

// The robot's learned scene model, estimated by Monte-Carlo calibration runs on random worlds
// (stream `calibration`, independent of trials): true/false positive rates and the mean scene
// time from whole scenes; the field-of-view weights from how often the world's perception sees
// an object placed in each ring of a view (relative to the centre), and from them the radius
// of the disc camera that shows those weights.
struct Calibration {
  SceneSensorModel model;
  int scenes = 0;
  double tp_stderr = 0, fp_stderr = 0;
  std::array<double, 3> seen_rate{};  // the share of looks that saw the object, by ring
  std::array<int, 3> looks{};         // looks per ring
};
// The worlds calibration looks at: ordinary random worlds of the domain (the robot has seen such
// rooms before), one per calibration scene, the same for every class.
World calibration_world(const DomainConfig& domain, uint64_t seed, int scene);
// `worlds`: calibration_world(domain, seed, i) for every scene i, drawn once for all classes;
// null: drawn here.
Calibration calibrate(const DomainConfig& domain, const SceneSimulator& simulator, uint64_t seed,
                      const std::vector<World>* worlds = nullptr);

}  // namespace aspomdp
