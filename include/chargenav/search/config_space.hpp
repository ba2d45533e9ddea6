#pragma once
/// The configuration space of a disc robot on a grid map (docs/search.md,
/// "Planning for the robot's size").
///
/// A free cell is usable by a disc of radius R when its centre keeps >= R from
/// every obstacle square (the exact DistanceField, grid/fields.hpp) and from the
/// map's outer edge. Searched with 8-connected moves whose diagonals need both
/// side cells usable, every segment of the resulting cell-centre path keeps >= R:
/// the squared distance to an axis-aligned square is a sum of a function of x and
/// a function of y, each smallest at an end of the unit interval between lattice
/// points, so over the unit square spanned by a move's cells it is smallest at one
/// of its four corner cells (and the edge's half-planes are linear). NB: this is
/// why the corner rule is raised to need_both on a configuration space.
///
/// It is one more GridMap (1 byte per cell), built in O(cells) from the field:
/// no second inflation code.
#include <span>
#include <vector>

#include "chargenav/core/geometry.hpp"
#include "chargenav/grid/fields.hpp"
#include "chargenav/grid/grid_map.hpp"
#include "chargenav/search/planner.hpp"

namespace chargenav {

/// Clearance (m) of cell c's centre with the map's edge counted as an obstacle:
/// min(field.clearance(c), distance from the centre to the map's outer edge).
double cell_clearance_with_edge(const GridMap& map, const DistanceField& field, Cell c) noexcept;

/// Slack (m) of the >= R comparison (rounding only).
inline constexpr double kClearanceSlackM = 1e-9;

class ConfigurationSpace {
 public:
  ConfigurationSpace() = default;
  /// Builds the space for radius_m >= 0 (finite). `field` must be
  /// DistanceField::compute(map) (a field of another size: InvalidInput).
  /// Cells listed in `carve` that are free in `map` are usable whatever their
  /// clearance (EndpointPolicy::escape).
  static ConfigurationSpace build(const GridMap& map, const DistanceField& field, double radius_m,
                                  std::span<const Cell> carve = {});

  /// The grid to search: a copy of the map with every cell the disc cannot
  /// centre on blocked.
  const GridMap& grid() const noexcept { return grid_; }
  double radius_m() const noexcept { return radius_m_; }
  /// Cells free in the map but blocked here.
  std::size_t blocked_by_radius() const noexcept { return blocked_by_radius_; }

 private:
  GridMap grid_;
  double radius_m_ = 0.0;
  std::size_t blocked_by_radius_ = 0;
};

/// The free cells within `radius_m` of cell `c`'s centre (c included when free):
/// the zone EndpointPolicy::escape lets into the configuration space.
std::vector<Cell> escape_zone(const GridMap& map, Cell c, double radius_m);

/// Widest-path search on the free cells of `map` (8-connected, diagonals need both
/// side cells free): among all routes from start to goal, the one whose smallest
/// cell clearance (edge counted) is largest, and that smallest clearance. Used to
/// explain a failed configuration-space query. O(cells log cells).
Bottleneck find_bottleneck(const GridMap& map, const DistanceField& field, Cell start, Cell goal);

}  // namespace chargenav
