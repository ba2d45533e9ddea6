#pragma once
/// The robot's footprint and its conservative cover by circles.
///
/// Every clearance test in chargenav's local planner works on circles: a point's
/// clearance minus a radius is the clearance of a disc, exactly. A rectangle is
/// covered by a row of discs along its long axis (each disc circumscribes one
/// slice of the rectangle), so "all discs clear" implies "rectangle clear".
#include <vector>

#include "chargenav/core/geometry.hpp"

namespace chargenav {

/// A disc; in the body frame unless said otherwise.
struct Circle {
  Vec2 center{};
  double radius = 0.0;
};

enum class FootprintShape { circle, rectangle };

struct Footprint {
  FootprintShape shape = FootprintShape::circle;
  double radius_m = 0.45;  ///< circle: its radius (centred on the body origin)
  double length_m = 0.70;  ///< rectangle: extent along body x, centred on the origin
  double width_m = 0.55;   ///< rectangle: extent along body y, centred on the origin
  /// rectangle: number of covering discs; 0 (default) = ceil(long side / short side),
  /// which keeps each disc's overhang beyond the rectangle below ~41 % of the short side.
  int covering_circles = 0;
  /// rectangle: rows of covering discs across the short side, 1..8. With m rows the
  /// discs circumscribe the cells of an n x m grid over the rectangle, and 0 covering
  /// circles means n = ceil(m L / W) (near-square cells). NB: one row's discs overhang
  /// the rectangle's ends far more than its sides (0.6 x 0.5 m, 2 discs: 0.14 m beyond
  /// each end, 0.04 m beyond each side; 3 discs: 0.17 and 0.02 m); 2 rows (6 discs)
  /// overhang by 0.06 and 0.035 m, at twice or three times the discs to check. Which
  /// is better depends on the place: a finer model lets the DWA drive closer to posts,
  /// into nooks it cannot turn out of (docs/robot.md, "Footprint").
  int covering_rows = 1;

  /// Throws InvalidInput for non-positive / non-finite sizes or a negative count.
  void validate() const;
};

/// The body-frame discs covering the footprint: one disc for a circle; for an
/// L x W rectangle (long side L along the axis a) n x m discs (m = covering_rows) of
/// radius sqrt((L/(2n))^2 + (W/(2m))^2) centred at (-L/2 + (i + 1/2) L/n,
/// -W/2 + (k + 1/2) W/m), each the circumscribed disc of one L/n x W/m cell (so the
/// union covers the rectangle); row after row (k), each along the axis (i).
std::vector<Circle> covering_circles(const Footprint& f);

/// Radius of the smallest origin-centred disc containing the covering discs
/// (max |c_i| + r_i): a bound used for broad-phase culling.
double bounding_radius(const std::vector<Circle>& circles) noexcept;

}  // namespace chargenav
