// The geometry of a disc camera on the cell grid: a scene taken from a viewpoint cell sees the
// points of its room within `radius` cells of that cell's centre. The world's camera
// perception (sim/perception.hpp) uses it with the world's true radius; the robot uses it with
// the radius it learned by calibration, for the correlated-look model (core/search/looks.hpp).
#pragma once

#include <array>

#include "core/search/belief.hpp"

namespace aspomdp {

// Whether a camera at the centre of a viewpoint cell sees the point `offset` ([0, 1)^2 from the
// lower-left corner) of the cell `dx`, `dy` cells away.
inline bool camera_sees(double radius, int dx, int dy, const std::array<double, 2>& offset) {
  const double x = dx + offset[0] - 0.5, y = dy + offset[1] - 0.5;
  return x * x + y * y <= radius * radius;
}

// The share of the cell `dx`, `dy` cells away that lies within `radius` of the viewpoint
// cell's centre: the probability that the camera sees an object placed uniformly in that cell.
// Exact up to quadrature rounding (1e-12).
double camera_coverage(double radius, int dx, int dy);

// The field-of-view weights such a camera shows (Eq. 6): each ring's coverage relative to the
// centre cell's, so that a scene's true-positive rate, measured with the target in the centre
// cell, scales by them.
FovWeights camera_field_of_view(double radius);

// The radius whose edge weight is `edge` (the inverse of camera_field_of_view(r).edge, which
// rises with r): what a robot that measured its field of view infers about its camera.
// Clamped to [0.05, 1.5].
double camera_radius_for_edge_weight(double edge);

}  // namespace aspomdp
