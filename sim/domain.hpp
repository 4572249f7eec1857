// A simulated domain (§IV-A): the map, the objects and their classes (the KB file), how the
// world places them, and the sensor's true behaviour. Every number comes from the JSON file;
// see configs/domain_paper.json for the fields and docs/values.md for which values are the
// paper's.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "core/kb/kb_spec.hpp"
#include "core/scene/metareasoning.hpp"
#include "core/scene/scene_pomdp.hpp"
#include "core/search/grid_map.hpp"
#include "sim/kb_facts.hpp"

namespace aspomdp {

// Rows: truth (target, not target); columns: operator says (match, no match). Rows sum to 1.
using Confusion = std::array<std::array<double, 2>, 2>;

struct OperatorSpec {
  std::string name;
  double time = 1.0;
  Confusion default_confusion{};                    // for target classes not listed
  std::vector<std::pair<int, Confusion>> by_class;  // (class index, confusion)
  // The matrix of the target's class or of its nearest ancestor that has one ("tool" covers
  // hammers and screwdrivers), else the default.
  const Confusion& confusion_for(int target_class, const ClassTree& classes) const;
};

// How the robot recognises the objects it sees (the dynamic KB's commitments): an object in a
// scene's centre cell is recognised with `true_positive`; a recognition names another object
// with `false_identity`.
struct Recognition {
  double true_positive = 0.92;
  double false_identity = 0.05;
};

// The world's truth: how objects are placed, how long moving and sensing take, what the visual
// operators truly answer. The robot never reads these; it learns its scene model by calibration.
enum class Placement { clustered, independent };
const char* to_string(Placement placement);

struct WorldTruth {
  Placement placement = Placement::clustered;  // sim/world.hpp says how each places objects
  double p_default = 0.8;   // a class (clustered) or object (independent) is in its default room
  double p_cluster = 0.95;  // clustered: an instance stands in its class's room
  // What a look truly yields (sim/perception.hpp): "learned" (the paper's simulation, each look
  // drawn afresh) or "camera" (positions fixed for the trial, correlated looks).
  std::string perception = "learned";
  // The camera sees points of its room within this many cells of the viewpoint cell's centre.
  double camera_radius = 1.0;
  // The learned perception's visibilities by ring (centre, edge, corner): the share of a cell
  // the camera covers (core/search/camera.hpp), unless the domain gives them.
  std::array<double, 3> look_visibility{1, 0, 0};
  bool visibility_given = false;  // the domain's "camera" gives "edge" / "diagonal"
  // Each class's long-run existence rate in comparable domains is drawn from this beta (the
  // history model of metareasoning trials).
  BetaPrior existence_hyper_prior{.alpha = 1, .beta = 1};
  double move_time = 1.0;   // per cell walked
  double scene_time = 0.5;  // capturing a scene and extracting its ROIs, before any operator
  double observation_noise_sigma = 0.0;  // extra Gaussian noise on detector scores (Fig. 6)
  int max_rois = 4;
  std::vector<OperatorSpec> operators;
  Recognition recognition;
  // Where the world puts each object "by default": the room the KB's defaults give it (no
  // observations), or -1 where the defaults make no claim (then any room is equally likely).
  std::vector<int> default_room;
  // What the KB states as fact (given rooms, stacks, strong exceptions): every world keeps it.
  KbFacts kb_facts;
};

struct SearchSettings {
  double tau_plus = 0.8;        // claim a cell when its posterior exceeds this (paper: 0.8)
  double time_limit = 1000;     // simulation time units
  double prior_epsilon = 0.05;  // uniform mixture in the planning prior: no room impossible (ours)
  double accuracy_sigma = 1.0;  // accuracy = exp(-d^2 / 2 sigma^2), d in cells
  int calibration_scenes = 4000;
};

// The robot's side: its SP-POMDP models' rewards and horizons, and how it searches.
struct RobotSettings {
  LowLevelModel low_level;  // operators filled in per target class
  HighLevelModel high_level;
  SearchSettings search;
};

struct DomainConfig {
  std::string source;
  // The files load_domain read it from, in order: the domain file and every file it extends,
  // its KB file (and what that extends) and the KB's programs. What a run's identity hashes.
  std::vector<std::filesystem::path> files;
  KbSpec kb;  // classes, defaults, objects; its rooms are the map's rooms, in order
  GridMap map;
  WorldTruth world;
  RobotSettings robot;

  int primary_class_of(int object) const { return kb.objects[static_cast<size_t>(object)].cls; }
  // The robot's LL model for a target class: the operators with that class's confusion.
  LowLevelModel low_level_for(int target_class) const;
};

// A new camera radius: the camera world's and the learned world's looks follow it (the robot
// learns its model again by calibration). Refused (InputError) where the domain gives the
// visibilities, as the domain file refuses a radius beside them.
void set_camera_radius(DomainConfig& domain, double radius);

// Reads and validates; throws InputError naming the file and the field.
DomainConfig load_domain(const std::filesystem::path& path);
DomainConfig parse_domain(const nlohmann::json& document, const std::string& source,
                          const std::filesystem::path& base_dir);

}  // namespace aspomdp
