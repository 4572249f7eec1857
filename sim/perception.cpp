#include "sim/perception.hpp"

#include "core/base/json_fields.hpp"
#include "core/search/camera.hpp"
#include "sim/domain.hpp"

namespace aspomdp {

namespace {

class LearnedPerception final : public Perception {
 public:
  explicit LearnedPerception(const std::array<double, 3>& visibility) : visibility_(visibility) {}
  bool sees(const World&, const GridMap&, int, int, int ring, Rng& rng) const override {
    return rng.bernoulli(visibility_[static_cast<size_t>(ring)]);
  }

 private:
  std::array<double, 3> visibility_;
};

class CameraPerception final : public Perception {
 public:
  explicit CameraPerception(double radius) : radius_(radius) {}
  bool sees(const World& world, const GridMap& map, int viewpoint, int object, int,
            Rng&) const override {
    const int cell = world.object_cell[static_cast<size_t>(object)];
    return camera_sees(radius_, map.cell_x(cell) - map.cell_x(viewpoint),
                       map.cell_y(cell) - map.cell_y(viewpoint),
                       world.object_offset[static_cast<size_t>(object)]);
  }

 private:
  double radius_;
};

}  // namespace

const std::vector<PerceptionKind>& perception_kinds() {
  static const std::vector<PerceptionKind> kinds = {
      {.name = "learned",
       .doc = "each look drawn afresh from the learned models (the paper's simulation)",
       .make =
           [](const WorldTruth& w) {
             return std::make_unique<LearnedPerception>(w.look_visibility);
           }},
      {.name = "camera",
       .doc = "a geometric camera over object positions fixed for the trial (correlated looks)",
       .make =
           [](const WorldTruth& w) { return std::make_unique<CameraPerception>(w.camera_radius); }},
  };
  return kinds;
}

std::vector<std::string> perception_names() { return names_of(perception_kinds()); }

std::unique_ptr<Perception> make_perception(const WorldTruth& world) {
  return find_named(perception_kinds(), world.perception, "perception").make(world);
}

}  // namespace aspomdp
