#include "sim/domain.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/json_fields.hpp"
#include "core/knowledge_base.hpp"
#include "core/prior.hpp"

namespace aspomdp {

using nlohmann::json;

const Confusion& OperatorSpec::confusion_for(int target_class) const {
  for (const auto& [cls, confusion] : by_class) {
    if (cls == target_class) return confusion;
  }
  return default_confusion;
}

LowLevelModel DomainConfig::low_level_for(int target_class) const {
  LowLevelModel model = low_level;
  model.operators.clear();
  for (const OperatorSpec& op : operators) {
    const Confusion& c = op.confusion_for(target_class);
    model.operators.push_back({op.name, op.time, c[0][0], c[1][0]});
  }
  return model;
}

namespace {

Confusion parse_confusion(const json& value, const std::string& source, const std::string& where) {
  auto fail = [&](const std::string& problem) { throw InputError(source + ": " + where + ": " + problem); };
  if (!value.is_array() || value.size() != 2) fail("a confusion matrix is [[P(match|target), P(no match|target)], [P(match|other), P(no match|other)]]");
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
      fail("row " + std::to_string(row) + " sums to " + json(c[row][0] + c[row][1]).dump() + ", not 1");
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
  const asp::AnswerSet answer = reasoner.answer({{}, true});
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

}  // namespace

DomainConfig parse_domain(const json& document, const std::string& source,
                          const std::filesystem::path& base_dir) {
  DomainConfig d;
  d.source = source;
  JsonFields top(document, "top level", source,
                 {"description", "kb", "map", "p_default", "move_time", "scene_time", "fov", "sensor", "search"});

  // The KB: a file name (relative to this file) or the KB object itself.
  const json& kb = top.get("kb");
  if (kb.is_string()) {
    std::filesystem::path path = kb.get<std::string>();
    if (path.is_relative()) path = base_dir / path;
    if (!std::filesystem::exists(path)) top.fail("\"kb\": " + path.string() + ": no such file");
    d.kb = load_kb(path);
  } else {
    d.kb = parse_kb(kb, source + " (kb)", base_dir);
  }

  // Map.
  FovWeights fov;
  if (top.has("fov")) {
    JsonFields f(top.get("fov"), "fov", source, {"edge", "diagonal"});
    fov.edge = f.probability("edge", fov.edge);
    fov.diagonal = f.probability("diagonal", fov.diagonal);
  }
  JsonFields map(top.get("map"), "map", source, {"rooms", "doors"});
  const json& rooms = map.get("rooms");
  if (!rooms.is_array() || rooms.empty()) map.fail("\"rooms\" must be a non-empty list");
  std::vector<RoomRect> rects;
  for (size_t i = 0; i < rooms.size(); ++i) {
    JsonFields r(rooms[i], "map.rooms[" + std::to_string(i) + "]", source, {"name", "x", "y", "width", "height"});
    RoomRect rect;
    rect.name = r.string("name");
    rect.x = r.integer("x", 0, -100000, 100000);
    rect.y = r.integer("y", 0, -100000, 100000);
    rect.width = r.integer("width", 5, 1, 10000);
    rect.height = r.integer("height", 5, 1, 10000);
    rects.push_back(rect);
  }
  if (rects.size() != d.kb.rooms.size()) {
    map.fail("has " + std::to_string(rects.size()) + " rooms but the KB has " + std::to_string(d.kb.rooms.size()));
  }
  for (size_t i = 0; i < rects.size(); ++i) {
    if (rects[i].name != d.kb.rooms[i]) {
      throw InputError(source + ": map.rooms[" + std::to_string(i) + "]: \"" + rects[i].name +
                       "\" but the KB's room " + std::to_string(i) + " is \"" + d.kb.rooms[i] +
                       "\" (same rooms, same order)");
    }
  }
  std::vector<Door> doors;
  if (map.has("doors")) {
    const json& list = map.get("doors");
    if (!list.is_array()) map.fail("\"doors\" must be a list of [x1, y1, x2, y2]");
    for (size_t i = 0; i < list.size(); ++i) {
      const json& door = list[i];
      if (!door.is_array() || door.size() != 4 ||
          !std::all_of(door.begin(), door.end(), [](const json& v) { return v.is_number_integer(); })) {
        throw InputError(source + ": map.doors[" + std::to_string(i) + "]: must be [x1, y1, x2, y2]");
      }
      doors.push_back({door[0].get<int>(), door[1].get<int>(), door[2].get<int>(), door[3].get<int>()});
    }
  }
  try {
    d.map = GridMap(rects, doors, fov);
  } catch (const std::invalid_argument& e) {
    throw InputError(source + ": " + e.what());
  }

  d.p_default = top.probability("p_default", d.p_default);
  d.move_time = top.number("move_time", d.move_time, 0, 1e9);
  d.scene_time = top.number("scene_time", d.scene_time, 0, 1e9);

  // Sensor: the operators' true confusion per target class, and the SP-POMDP's rewards.
  JsonFields sensor(top.get("sensor"), "sensor", source,
                    {"observation_noise_sigma", "max_rois", "operators", "low_level", "high_level"});
  d.observation_noise_sigma = sensor.number("observation_noise_sigma", 0.0, 0, 100);
  d.max_rois = sensor.integer("max_rois", d.max_rois, 1, 4);
  const json& operators = sensor.get("operators");
  if (!operators.is_array() || operators.empty()) sensor.fail("\"operators\" must be a non-empty list");
  for (size_t i = 0; i < operators.size(); ++i) {
    const std::string where = "sensor.operators[" + std::to_string(i) + "]";
    JsonFields o(operators[i], where, source, {"name", "time", "confusion"});
    OperatorSpec op;
    op.name = o.string("name");
    op.time = o.number("time", 1.0, 0, 1e9);
    JsonFields confusion(o.get("confusion"), where + ".confusion", source, [&] {
      std::vector<std::string> keys = d.kb.classes.names();
      keys.push_back("default");
      return keys;
    }());
    if (!confusion.has("default")) confusion.fail("needs a \"default\" matrix");
    for (const auto& [key, value] : o.get("confusion").items()) {
      const Confusion c = parse_confusion(value, source, where + ".confusion." + key);
      if (key == "default") {
        op.default_confusion = c;
      } else {
        op.by_class.emplace_back(d.kb.classes.find(key), c);
      }
    }
    d.operators.push_back(std::move(op));
  }
  if (sensor.has("low_level")) {
    JsonFields ll(sensor.get("low_level"), "sensor.low_level", source,
                  {"prior_target", "reward_correct", "reward_wrong", "time_cost", "horizon", "grid_points"});
    d.low_level.prior_target = ll.probability("prior_target", d.low_level.prior_target);
    d.low_level.reward_correct = ll.number("reward_correct", d.low_level.reward_correct, -1e6, 1e6);
    d.low_level.reward_wrong = ll.number("reward_wrong", d.low_level.reward_wrong, -1e6, 1e6);
    d.low_level.time_cost = ll.number("time_cost", d.low_level.time_cost, 0, 1e6);
    d.low_level.horizon = ll.integer("horizon", d.low_level.horizon, 0, 50);
    d.low_level.grid_points = ll.integer("grid_points", d.low_level.grid_points, 3, 1000001);
    if (d.low_level.reward_correct <= d.low_level.reward_wrong) {
      ll.fail("\"reward_correct\" must exceed \"reward_wrong\"");
    }
  }
  d.high_level.max_rois = d.max_rois;
  if (sensor.has("high_level")) {
    JsonFields hl(sensor.get("high_level"), "sensor.high_level", source,
                  {"prior_none", "reward_correct", "reward_wrong", "time_cost", "horizon"});
    d.high_level.prior_none = hl.probability("prior_none", d.high_level.prior_none);
    d.high_level.reward_correct = hl.number("reward_correct", d.high_level.reward_correct, -1e6, 1e6);
    d.high_level.reward_wrong = hl.number("reward_wrong", d.high_level.reward_wrong, -1e6, 1e6);
    d.high_level.time_cost = hl.number("time_cost", d.high_level.time_cost, 0, 1e6);
    d.high_level.horizon = hl.integer("horizon", d.high_level.horizon, 0, 12);
    if (d.high_level.reward_correct <= d.high_level.reward_wrong) {
      hl.fail("\"reward_correct\" must exceed \"reward_wrong\"");
    }
  }

  if (top.has("search")) {
    JsonFields s(top.get("search"), "search", source,
                 {"tau_plus", "time_limit", "prior_epsilon", "accuracy_sigma", "calibration_scenes"});
    d.search.tau_plus = s.open_probability("tau_plus", d.search.tau_plus);
    d.search.time_limit = s.number("time_limit", d.search.time_limit, 0, 1e12);
    d.search.prior_epsilon = s.probability("prior_epsilon", d.search.prior_epsilon);
    d.search.accuracy_sigma = s.number("accuracy_sigma", d.search.accuracy_sigma, 1e-9, 1e9);
    d.search.calibration_scenes = s.integer("calibration_scenes", d.search.calibration_scenes, 10, 10000000);
  }

  try {
    d.default_room = default_rooms(d.kb);
  } catch (const KbError& e) {
    throw InputError(source + ": the KB's defaults do not give one answer set: " + e.what());
  }
  return d;
}

DomainConfig load_domain(const std::filesystem::path& path) {
  return parse_domain(load_json_file(path), path.string(), path.parent_path());
}

}  // namespace aspomdp
