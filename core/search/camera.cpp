#include "core/search/camera.hpp"

#include <algorithm>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <cmath>
#include <vector>

namespace aspomdp {

// The covered area is the integral over the cell's rows y of the chord the disc cuts from the
// row, clipped to the cell's columns. The chord's length is smooth between the heights where
// the disc's edge crosses a column boundary or the disc ends, so the integral is taken piece
// by piece between those heights, each piece by adaptive Gauss-Kronrod.
double camera_coverage(double radius, int dx, int dy) {
  const double x0 = dx - 0.5, x1 = dx + 0.5, y0 = dy - 0.5, y1 = dy + 0.5, r = radius;
  auto chord = [&](double y) {
    const double s2 = r * r - y * y;
    if (s2 <= 0) return 0.0;
    const double s = std::sqrt(s2);
    return std::max(0.0, std::min(x1, s) - std::max(x0, -s));
  };
  std::vector<double> cuts{y0, y1};
  for (double x : {x0, x1, 0.0}) {
    const double h2 = r * r - x * x;
    if (h2 < 0) continue;
    for (double y : {-std::sqrt(h2), std::sqrt(h2)}) {
      if (y > y0 && y < y1) cuts.push_back(y);
    }
  }
  std::sort(cuts.begin(), cuts.end());
  double area = 0;
  for (size_t i = 0; i + 1 < cuts.size(); ++i) {
    if (cuts[i + 1] - cuts[i] <= 0) continue;
    area += boost::math::quadrature::gauss_kronrod<double, 31>::integrate(chord, cuts[i],
                                                                          cuts[i + 1], 15, 1e-14);
  }
  return std::clamp(area, 0.0, 1.0);
}

FovWeights camera_field_of_view(double radius) {
  const double centre = camera_coverage(radius, 0, 0);
  FovWeights w;
  w.edge = centre > 0 ? camera_coverage(radius, 1, 0) / centre : 0.0;
  w.diagonal = centre > 0 ? camera_coverage(radius, 1, 1) / centre : 0.0;
  return w;
}

namespace {

// camera_field_of_view(radius).edge without the corner's coverage, and without the centre's
// where the edge's is 0 (the weight is then 0 whatever the centre's): near some radii the
// quadrature of either takes milliseconds.
double edge_weight(double radius) {
  const double edge = camera_coverage(radius, 1, 0);
  if (edge == 0) return 0.0;
  const double centre = camera_coverage(radius, 0, 0);
  return centre > 0 ? edge / centre : 0.0;
}

}  // namespace

double camera_radius_for_edge_weight(double edge) {
  double low = 0.05, high = 1.5;
  if (edge <= edge_weight(0.5)) high = 0.5;  // the edge weight is 0 below r = 0.5
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (low + high);
    (edge_weight(mid) < edge ? low : high) = mid;
  }
  return 0.5 * (low + high);
}

}  // namespace aspomdp
