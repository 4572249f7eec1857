#include "sim/domain.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/base/json_fields.hpp"
#include "core/base/random.hpp"
#include "core/base/text.hpp"
#include "core/kb/knowledge_base.hpp"
#include "core/kb/prior.hpp"
#include "core/search/camera.hpp"
#include "sim/perception.hpp"

namespace aspomdp {

using nlohmann::json;

const char* to_string(Placement placement) {
  return placement == Placement::clustered ? "clustered" : "independent";
}

const Confusion& OperatorSpec::confusion_for(int target_class, const ClassTree& classes) const {
  for (int c = target_class; c >= 0; c = classes.parent(c)) {
    for (const auto& [cls, confusion] : by_class) {
      if (cls == c) return confusion;
    }
  }
  return default_confusion;
}

LowLevelModel DomainConfig::low_level_for(int target_class) const {
  LowLevelModel model = robot.low_level;
  model.operators.clear();
  for (const OperatorSpec& op : world.operators) {
    const Confusion& c = op.confusion_for(target_class, kb.classes);
    model.operators.push_back({op.name, op.time, c[0][0], c[1][0]});
  }
  return model;
}

namespace {

Confusion parse_confusion(const json& value, const std::string& source, const std::string& where) {
  auto fail = [&](const std::string& problem) {
    throw InputError(source + ": " + where + ": " + problem);
  };
  if (!value.is_array() || value.size() != 2)
    fail(
        "a confusion matrix is [[P(match|target), P(no match|target)], [P(match|other), P(no "
        "match|other)]]");
  Confusion c{};
  for (size_t row = 0; row < 2; ++row) {
    const json& r = value[row];
    if (!r.is_array() || r.size() != 2 || !r[0].is_number() || !r[1].is_number()) {
      fail("row " + std::to_string(row) + " must be two numbers");
    }
    for (size_t col = 0; col < 2; ++col) {
      c[row][col] = r[col].get<double>();
      if (!(c[row][col] >= 0 && c[row][col] <= 1)) {
        fail("entry [" + std::to_string(row) + "][" + std::to_string(col) + "] = " + r[col].dump() +
             " is not a probability");
      }
    }
    if (std::abs(c[row][0] + c[row][1] - 1.0) > 1e-9) {
      fail("row " + std::to_string(row) + " sums to " + json(c[row][0] + c[row][1]).dump() +
           ", not 1");
    }
  }
  return c;
}

// The world's "default room" for each object: what the KB's defaults alone conclude.
std::vector<int> default_rooms(const KbSpec& kb) {
  KbSpec bare = kb;
  for (KbObject& o : bare.objects) {
    o.room.reset();
    o.on.reset();
  }
  FreshKnowledgeBase reasoner(bare);
  const asp::AnswerSet answer = reasoner.answer({.observations = {}, .use_defaults = true});
  // Print the answer set once, sorted, rather than once per (object, room) looked up.
  const std::vector<std::string> atoms = answer.to_strings();
  std::vector<int> rooms(kb.objects.size(), -1);
  for (size_t o = 0; o < kb.objects.size(); ++o) {
    for (size_t r = 0; r < kb.rooms.size(); ++r) {
      const std::string atom = "holds(in(" + kb.objects[o].name + "," + kb.rooms[r] + "),1)";
      if (std::binary_search(atoms.begin(), atoms.end(), atom)) rooms[o] = static_cast<int>(r);
    }
  }
  return rooms;
}

// The KB: a file name (relative to the domain file) or the KB object itself.
KbSpec parse_kb_field(const JsonFields& top, const std::string& source,
                      const std::filesystem::path& base_dir) {
  const json& kb = top.get("kb");
  if (!kb.is_string()) return parse_kb(kb, source + " (kb)", base_dir);
  std::filesystem::path path = kb.get<std::string>();
  if (path.is_relative()) path = base_dir / path;
  if (!std::filesystem::exists(path)) top.fail("\"kb\": " + path.string() + ": no such file");
  if (!std::filesystem::is_regular_file(path))
    top.fail("\"kb\": " + path.string() + ": not a regular file");
  return load_kb(path);
}

std::vector<RoomRect> parse_rooms(const JsonFields& map, const KbSpec& kb,
                                  const std::string& source) {
  const json& rooms = map.get("rooms");
  if (!rooms.is_array() || rooms.empty()) map.fail("\"rooms\" must be a non-empty list");
  std::vector<RoomRect> rects;
  for (size_t i = 0; i < rooms.size(); ++i) {
    JsonFields r(rooms[i], "map.rooms[" + std::to_string(i) + "]", source,
                 {"name", "x", "y", "width", "height"});
    RoomRect rect;
    rect.name = r.string("name");
    rect.x = r.integer("x", 0, -100000, 100000);
    rect.y = r.integer("y", 0, -100000, 100000);
    rect.width = r.integer("width", 5, 1, 10000);
    rect.height = r.integer("height", 5, 1, 10000);
    rects.push_back(rect);
  }
  if (rects.size() != kb.rooms.size()) {
    std::vector<std::string> map_only, kb_only;
    for (const RoomRect& r : rects) {
      if (kb.find_room(r.name) < 0) map_only.push_back(r.name);
    }
    for (const std::string& name : kb.rooms) {
      if (std::none_of(rects.begin(), rects.end(),
                       [&](const RoomRect& r) { return r.name == name; }))
        kb_only.push_back(name);
    }
    std::string which;
    if (!kb_only.empty()) which += "; only the KB has " + join(kb_only);
    if (!map_only.empty()) which += "; only the map has " + join(map_only);
    map.fail("has " + std::to_string(rects.size()) + " rooms but the KB has " +
             std::to_string(kb.rooms.size()) + which);
  }
  for (size_t i = 0; i < rects.size(); ++i) {
    if (rects[i].name != kb.rooms[i]) {
      throw InputError(source + ": map.rooms[" + std::to_string(i) + "]: \"" + rects[i].name +
                       "\" but the KB's room " + std::to_string(i) + " is \"" + kb.rooms[i] +
                       "\" (same rooms, same order)");
    }
  }
  return rects;
}

std::vector<Door> parse_doors(const JsonFields& map, const std::string& source) {
  std::vector<Door> doors;
  if (!map.has("doors")) return doors;
  const json& list = map.get("doors");
  if (!list.is_array()) map.fail("\"doors\" must be a list of [x1, y1, x2, y2]");
  for (size_t i = 0; i < list.size(); ++i) {
    const json& door = list[i];
    // Compared as doubles: get<int>() of 4294967300 would wrap to 4.
    if (!door.is_array() || door.size() != 4 ||
        !std::all_of(door.begin(), door.end(), [](const json& v) {
          return v.is_number_integer() && std::abs(v.get<double>()) <= 1000000;
        })) {
      throw InputError(source + ": map.doors[" + std::to_string(i) +
                       "]: must be [x1, y1, x2, y2], whole numbers in [-1000000, 1000000]");
    }
    doors.push_back(
        {door[0].get<int>(), door[1].get<int>(), door[2].get<int>(), door[3].get<int>()});
  }
  return doors;
}

std::array<double, 3> camera_coverages(double radius) {
  return {camera_coverage(radius, 0, 0), camera_coverage(radius, 1, 0),
          camera_coverage(radius, 1, 1)};
}

// "perception": which world's looks (sim/perception.hpp); "camera": {"radius": r}, or for the
// learned world the visibilities themselves, {"edge": e, "diagonal": d} (the centre's is 1).
void parse_perception(const JsonFields& top, WorldTruth& world) {
  if (top.has("fov")) {
    top.fail(
        "\"fov\" is now \"camera\" ({\"radius\": r}), and \"perception\" chooses the world's looks "
        "(" +
        join(perception_names()) + ")");
  }
  if (top.has("perception")) {
    const std::string name = top.string("perception");
    try {
      find_named(perception_kinds(), name, "perception");
    } catch (const InputError& e) {
      top.fail(std::string("\"perception\": ") + e.what());
    }
    world.perception = name;
  }
  bool given = false;
  if (top.has("camera")) {
    JsonFields c(top.get("camera"), "camera", top.source(), {"radius", "edge", "diagonal"});
    given = c.has("edge") || c.has("diagonal");
    if (given && c.has("radius"))
      c.fail(
          "give either \"radius\" or \"edge\" and \"diagonal\", not both (extending a domain that "
          "gives "
          "a radius, \"radius\": null removes it)");
    if (given && world.perception != "learned") {
      c.fail("a " + world.perception + " world needs the camera's \"radius\", not visibilities");
    }
    world.camera_radius = c.number("radius", world.camera_radius, 0.5, 1.5);
    if (given)
      world.look_visibility = {1.0, c.probability("edge", 0.6), c.probability("diagonal", 0.35)};
  }
  if (!given) world.look_visibility = camera_coverages(world.camera_radius);
  world.visibility_given = given;
}

GridMap parse_map(const JsonFields& top, const KbSpec& kb, const std::string& source) {
  JsonFields map(top.get("map"), "map", source, {"rooms", "doors"});
  const std::vector<RoomRect> rooms = parse_rooms(map, kb, source);
  const std::vector<Door> doors = parse_doors(map, source);
  try {
    return GridMap(rooms, doors);
  } catch (const std::invalid_argument& e) {
    throw InputError(source + ": " + e.what());
  }
}

// How the world places objects and how often the target's class exists (docs/kb-and-domain.md,
// "Domain files").
void parse_placement(const JsonFields& top, WorldTruth& world) {
  if (top.has("placement")) {
    const std::string p = top.string("placement");
    if (p == "clustered") {
      world.placement = Placement::clustered;
    } else if (p == "independent") {
      world.placement = Placement::independent;
    } else {
      top.fail("\"placement\": unknown placement \"" + p + "\"" +
               did_you_mean(p, {"clustered", "independent"}) + "; known: clustered, independent");
    }
  }
  world.p_default = top.probability("p_default", world.p_default);
  world.p_cluster = top.probability("p_cluster", world.p_cluster);
  if (top.has("existence")) {
    JsonFields e(top.get("existence"), "existence", top.source(), {"hyper_prior"});
    const nlohmann::json& h = e.get("hyper_prior");
    if (!h.is_array() || h.size() != 2 || !h[0].is_number() || !h[1].is_number() ||
        !(h[0].get<double>() > 0) || !(h[1].get<double>() > 0) ||
        !std::isfinite(h[0].get<double>()) || !std::isfinite(h[1].get<double>())) {
      e.fail(
          "\"hyper_prior\" must be [a, b], two positive numbers (the beta of a class's existence "
          "rate)");
    }
    world.existence_hyper_prior = {h[0].get<double>(), h[1].get<double>()};
  }
}

OperatorSpec parse_operator(const json& value, const ClassTree& classes, const std::string& source,
                            size_t i) {
  const std::string where = "sensor.operators[" + std::to_string(i) + "]";
  JsonFields o(value, where, source, {"name", "time", "confusion"});
  OperatorSpec op;
  op.name = o.string("name");
  op.time = o.number("time", 1.0, 0, 1e9);
  std::vector<std::string> keys = classes.names();
  keys.push_back("default");
  JsonFields confusion(o.get("confusion"), where + ".confusion", source, keys);
  if (!confusion.has("default")) confusion.fail("needs a \"default\" matrix");
  for (const auto& [key, matrix] : o.get("confusion").items()) {
    const Confusion c = parse_confusion(matrix, source, where + ".confusion." + key);
    if (key == "default") {
      op.default_confusion = c;
    } else {
      op.by_class.emplace_back(classes.find(key), c);
    }
  }
  return op;
}

// The sensor's truth: the operators' confusion per target class, the noise, recognition.
void parse_sensor_truth(const JsonFields& sensor, const ClassTree& classes,
                        const std::string& source, WorldTruth& world) {
  world.observation_noise_sigma = sensor.number("observation_noise_sigma", 0.0, 0, 100);
  world.max_rois = sensor.integer("max_rois", world.max_rois, 1, 4);
  const json& operators = sensor.get("operators");
  if (!operators.is_array() || operators.empty())
    sensor.fail("\"operators\" must be a non-empty list");
  for (size_t i = 0; i < operators.size(); ++i)
    world.operators.push_back(parse_operator(operators[i], classes, source, i));
  if (sensor.has("recognition")) {
    JsonFields r(sensor.get("recognition"), "sensor.recognition", source,
                 {"true_positive", "false_identity"});
    world.recognition.true_positive =
        r.probability("true_positive", world.recognition.true_positive);
    world.recognition.false_identity =
        r.probability("false_identity", world.recognition.false_identity);
  }
}

// The robot's SP-POMDP models (§III-B): rewards, time cost, horizons.
void parse_scene_models(const JsonFields& sensor, const std::string& source, int max_rois,
                        RobotSettings& robot) {
  if (sensor.has("low_level")) {
    JsonFields ll(
        sensor.get("low_level"), "sensor.low_level", source,
        {"prior_target", "reward_correct", "reward_wrong", "time_cost", "horizon", "grid_points"});
    LowLevelModel& m = robot.low_level;
    m.prior_target = ll.probability("prior_target", m.prior_target);
    m.reward_correct = ll.number("reward_correct", m.reward_correct, -1e6, 1e6);
    m.reward_wrong = ll.number("reward_wrong", m.reward_wrong, -1e6, 1e6);
    m.time_cost = ll.number("time_cost", m.time_cost, 0, 1e6);
    // The policy tree has 2^horizon leaves: 20 takes 0.06 s, 30 takes 12 s.
    m.horizon = ll.integer("horizon", m.horizon, 0, 20);
    // Memory grows as horizon x grid points: 10^5 + 1 points take 25 MB, 10^6 + 1 take 280 MB.
    m.grid_points = ll.integer("grid_points", m.grid_points, 3, 100001);
    if (m.reward_correct <= m.reward_wrong)
      ll.fail("\"reward_correct\" must exceed \"reward_wrong\"");
  }
  robot.high_level.max_rois = max_rois;
  if (sensor.has("high_level")) {
    JsonFields hl(sensor.get("high_level"), "sensor.high_level", source,
                  {"prior_none", "reward_correct", "reward_wrong", "time_cost", "horizon"});
    HighLevelModel& m = robot.high_level;
    m.prior_none = hl.probability("prior_none", m.prior_none);
    m.reward_correct = hl.number("reward_correct", m.reward_correct, -1e6, 1e6);
    m.reward_wrong = hl.number("reward_wrong", m.reward_wrong, -1e6, 1e6);
    m.time_cost = hl.number("time_cost", m.time_cost, 0, 1e6);
    m.horizon = hl.integer("horizon", m.horizon, 0, 12);
    if (m.reward_correct <= m.reward_wrong)
      hl.fail("\"reward_correct\" must exceed \"reward_wrong\"");
  }
}

SearchSettings parse_search(const JsonFields& top, const std::string& source) {
  SearchSettings search;
  if (!top.has("search")) return search;
  JsonFields s(top.get("search"), "search", source,
               {"tau_plus", "time_limit", "prior_epsilon", "accuracy_sigma", "calibration_scenes"});
  search.tau_plus = s.open_probability("tau_plus", search.tau_plus);
  search.time_limit =
      s.number("time_limit", search.time_limit, 1e-6, 1e12);  // as --set's: positive
  search.prior_epsilon = s.probability("prior_epsilon", search.prior_epsilon);
  search.accuracy_sigma = s.number("accuracy_sigma", search.accuracy_sigma, 1e-9, 1e9);
  // 10^6 scenes take 2.5 s per target class, once per run; the default 4000 estimates the
  // rates to about 0.005.
  search.calibration_scenes =
      s.integer("calibration_scenes", search.calibration_scenes, 10, 1000000);
  return search;
}

}  // namespace

DomainConfig parse_domain(const json& document, const std::string& source,
                          const std::filesystem::path& base_dir) {
  DomainConfig d;
  d.source = source;
  JsonFields top(document, "top level", source,
                 {"description", "kb", "map", "placement", "p_default", "p_cluster", "existence",
                  "move_time", "scene_time", "perception", "camera", "fov", "sensor", "search"});
  d.kb = parse_kb_field(top, source, base_dir);
  d.robot.search = parse_search(top, source);
  d.map = parse_map(top, d.kb, source);
  parse_perception(top, d.world);
  parse_placement(top, d.world);
  d.world.move_time = top.number("move_time", d.world.move_time, 0, 1e9);
  // Every scene must take time, or a robot looking again from where it stands would never let
  // the clock move (a trial that never ends).
  d.world.scene_time = top.number("scene_time", d.world.scene_time, 1e-3, 1e9);
  JsonFields sensor(top.get("sensor"), "sensor", source,
                    {"observation_noise_sigma", "max_rois", "operators", "recognition", "low_level",
                     "high_level"});
  parse_sensor_truth(sensor, d.kb.classes, source, d.world);
  parse_scene_models(sensor, source, d.world.max_rois, d.robot);
  try {
    d.world.default_room = default_rooms(d.kb);
  } catch (const KbError& e) {
    throw InputError(source + ": the KB's defaults do not give one answer set: " + e.what());
  }
  d.world.kb_facts = kb_facts(d.kb);
  const KbQuery given = initial_query(d.kb, false);
  try {
    // The rooms the KB gives must agree with its rules, or no world could keep both.
    if (!given.observations.empty()) FreshKnowledgeBase(d.kb).answer(given);
  } catch (const KbError& e) {
    throw InputError(source + ": the rooms the KB gives break its rules: " + e.what());
  }
  return d;
}

void set_camera_radius(DomainConfig& domain, double radius) {
  if (domain.world.visibility_given) {
    throw InputError(domain.source + ": camera_radius = " + number_in_message(radius) +
                     ": the domain gives the camera's \"edge\" and \"diagonal\" visibilities; "
                     "give either a radius or visibilities, not both");
  }
  domain.world.camera_radius = radius;
  domain.world.look_visibility = camera_coverages(radius);
}

DomainConfig load_domain(const std::filesystem::path& path) {
  const FilesRead read;
  DomainConfig domain = parse_domain(load_json_extending(path, {"kb"}, {"/sensor/operators"}),
                                     path.string(), path.parent_path());
  domain.files = read.files();
  domain.files.insert(domain.files.end(), domain.kb.programs.begin(), domain.kb.programs.end());
  domain.files.insert(domain.files.end(), domain.kb.included.begin(), domain.kb.included.end());
  return domain;
}

}  // namespace aspomdp
