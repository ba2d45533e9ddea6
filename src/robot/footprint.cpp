#include "chargenav/robot/footprint.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "chargenav/core/error.hpp"
#include "chargenav/core/options.hpp"

namespace chargenav {

void Footprint::validate() const {
  if (shape == FootprintShape::circle) {
    require_positive(radius_m, "footprint.radius_m");
  } else {
    require_positive(length_m, "footprint.length_m");
    require_positive(width_m, "footprint.width_m");
    require_count(covering_circles, 0, 64, "footprint.covering_circles");
    require_count(covering_rows, 1, 8, "footprint.covering_rows");
  }
}

std::vector<Circle> covering_circles(const Footprint& f) {
  f.validate();
  if (f.shape == FootprintShape::circle) return {Circle{{0.0, 0.0}, f.radius_m}};
  const bool along_x = f.length_m >= f.width_m;
  const double long_side = along_x ? f.length_m : f.width_m;
  const double short_side = along_x ? f.width_m : f.length_m;
  const int m = f.covering_rows;
  const int n = f.covering_circles > 0
                    ? f.covering_circles
                    : std::max(1, static_cast<int>(std::ceil(m * long_side / short_side - 1e-12)));
  const double slice = long_side / n, row = short_side / m;
  const double radius = std::hypot(slice / 2.0, row / 2.0);
  std::vector<Circle> out;
  out.reserve(static_cast<std::size_t>(n) * static_cast<std::size_t>(m));
  for (int k = 0; k < m; ++k) {
    // NB: one row lies on the axis exactly (0.0, not -W/2 + W/2).
    const double b = m == 1 ? 0.0 : -short_side / 2.0 + (k + 0.5) * row;
    for (int i = 0; i < n; ++i) {
      const double c = -long_side / 2.0 + (i + 0.5) * slice;
      out.push_back(Circle{along_x ? Vec2{c, b} : Vec2{b, c}, radius});
    }
  }
  return out;
}

double bounding_radius(const std::vector<Circle>& circles) noexcept {
  double r = 0.0;
  for (const Circle& c : circles) r = std::max(r, norm(c.center) + c.radius);
  return r;
}

}  // namespace chargenav
