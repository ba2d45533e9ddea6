#pragma once
/// A seeded generator of a large parking facility (an underground car park): outer
/// walls with an entrance gap and ramp, two-way aisles, rows of 2.5 x 5 m bays with
/// parked cars, pillars between bay groups, and unknown space outside the building.
/// docs/facility.md describes the layout, every option and the shipped files.
///
/// The layout is defined in metres and only then rasterised, so the same options
/// (and seed) give the same facility at any resolution:
/// - every obstacle rectangle is snapped to the design lattice `snap_m` (0.2 m by
///   default), so at any resolution that divides it (0.2, 0.1, 0.05 m, ...) every
///   rectangle edge lies on a cell edge and the rasterised geometry is *identical*
///   (the same square metres blocked at every such resolution);
/// - rasterisation rule: a cell is blocked when its square overlaps the interior of
///   an obstacle rectangle (conservative: at a resolution that does not divide the
///   lattice an obstacle grows by less than one cell, never shrinks); the same rule
///   as the scenario files' `box:` obstacles (docs/scenarios.md);
/// - start and goal are snapped to centres of the 0.05 m lattice (k * 0.05 + 0.025),
///   which lie strictly inside one cell at 0.2, 0.1 and 0.05 m.
///
/// NB: everything random draws from one chargenav::Rng seeded with `seed`, in a fixed
/// order that does not depend on the resolution, so a seed gives the same facility on
/// every platform and at every resolution.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "chargenav/core/geometry.hpp"
#include "chargenav/grid/grid_map.hpp"

namespace chargenav {

/// An axis-aligned rectangle in world metres, [x0, x1] x [y0, y1] (x0 < x1, y0 < y1).
struct AxisRect {
  double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;
  double width() const noexcept { return x1 - x0; }
  double height() const noexcept { return y1 - y0; }
  double area() const noexcept { return width() * height(); }
  Vec2 center() const noexcept { return {0.5 * (x0 + x1), 0.5 * (y0 + y1)}; }
  bool contains(Vec2 p) const noexcept { return p.x >= x0 && p.x <= x1 && p.y >= y0 && p.y <= y1; }
  bool operator==(const AxisRect&) const noexcept = default;
};

/// A wall of the building.
enum class FacilitySide { west, east };
std::string_view to_string(FacilitySide s) noexcept;
/// "west" or "east"; throws InvalidInput otherwise.
FacilitySide parse_facility_side(std::string_view name);

/// An entrance: a gap in the west or east outer wall at the end of a main aisle, with
/// a free ramp through the unknown margin to the map edge.
struct FacilityEntrance {
  FacilitySide side = FacilitySide::west;  ///< which outer wall
  int aisle = 0;          ///< which main aisle it opens into, 0 = the bottom one
  double width_m = 0.0;   ///< gap width; 0 (default) = the aisle's width
};

/// Options of generate_parking_facility(). All lengths in metres.
struct FacilityOptions {
  double width_m = 100.0;        ///< map width (x), > 0
  double height_m = 60.0;        ///< map height (y), > 0
  double resolution_m = 0.05;    ///< cell size, > 0 (0.05, 0.1, 0.2 give identical geometry)
  std::uint64_t seed = 1;        ///< draws the parked cars and the goal bay
  double margin_m = 1.0;         ///< unknown band outside the outer walls, >= 0
  double wall_thickness_m = 0.4; ///< outer walls, > 0
  double lane_width_m = 6.0;     ///< minimum aisle width (two-way), >= 5; main aisles widen to fill the height
  double bay_width_m = 2.5;      ///< bay width along the aisle, > car width
  double bay_depth_m = 5.0;      ///< bay depth, > car length
  /// Rows of bays, even, >= 2: one single row along the bottom wall, (rows-2)/2
  /// back-to-back double rows, one single row along the top wall; rows/2 main aisles.
  int bay_rows = 6;
  int bays_per_group = 3;        ///< bays between two pillar lines, >= 2 (the goal pair lies in one group)
  double pillar_size_m = 0.6;    ///< square pillars, > 0
  /// Gap between bay groups that holds the pillars (>= pillar_size_m); the bays keep
  /// their full width. The pillars stand in it at the aisle end of each row.
  double pillar_gap_m = 0.8;
  double car_width_m = 1.8;      ///< parked car, < bay_width_m
  double car_length_m = 4.4;     ///< parked car, < bay_depth_m (4.4: a multiple of snap_m)
  double fill_ratio = 0.75;      ///< probability that a bay holds a parked car, in [0, 1]
  /// Largest random shift of a car in its bay, across (x) and along (y) the bay,
  /// >= 0; it is clamped so that a car keeps >= 0.1 m from its bay's lines.
  double car_jitter_m = 0.15;
  /// The robot stops this far (m) from the side of the vehicle to charge, its front
  /// facing the vehicle's charging port; > 0.
  double charge_gap_m = 0.5;
  double robot_half_length_m = 0.3;  ///< the goal is charge_gap_m + this from the car side
  /// Distance (m) of the charging port from the car's aisle end, along the car, > 0.
  double port_offset_m = 1.2;
  /// Design lattice (m): every obstacle rectangle is snapped to it; 0 = no snapping.
  double snap_m = 0.2;
  std::vector<FacilityEntrance> entrances = {FacilityEntrance{}};  ///< >= 1
  /// Throws InvalidInput naming the first bad field and the expected value.
  void validate() const;
};

/// A parking bay and what is parked in it.
struct FacilityBay {
  AxisRect area;               ///< the painted bay (not an obstacle)
  int row = 0;             ///< 0 = bottom row
  int index = 0;           ///< 0 = westmost bay of the row
  bool faces_up = false;   ///< the aisle is above the bay (+y), else below
  int car = -1;            ///< index into Facility::cars, -1 = free
};

/// A main (east-west) or cross (north-south) aisle.
struct FacilityAisle {
  AxisRect area;                      ///< the drivable band between bay rows / walls
  std::vector<Vec2> centre_line;  ///< polyline along its centre (2 points)
  bool cross = false;             ///< a north-south cross aisle at the west or east end
};

/// A generated facility: the grid plus the metadata the scenario needs.
struct Facility {
  FacilityOptions options;
  /// The occupancy grid (row 0 at the bottom, origin (0, 0)). Walls, pillars, cars
  /// and the unknown band outside the walls are blocked.
  GridMap grid;
  /// One byte per cell (row-major from row 0), 1 = unknown (outside the building).
  /// Unknown cells are also blocked in `grid`; write_ros_map(path, grid, unknown)
  /// writes them as ROS unknown.
  std::vector<std::uint8_t> unknown;
  AxisRect building;                   ///< the outer walls' outer boundary
  std::vector<AxisRect> walls;         ///< wall pieces (with the entrance gaps cut out)
  std::vector<AxisRect> pillars;
  std::vector<AxisRect> cars;          ///< parked cars (snapped)
  std::vector<FacilityBay> bays;
  std::vector<FacilityAisle> aisles;  ///< main aisles bottom to top, then the cross aisles west, east
  std::vector<AxisRect> entrance_gaps;    ///< the gaps in the walls plus their ramps to the map edge
  Pose2 start;                    ///< inside the first entrance, on its aisle's centre line, heading in
  Pose2 goal;                     ///< in the free charging bay, facing the target car's charging port
  int goal_bay = -1;              ///< index into bays of the free bay the goal lies in
  int target_car = -1;            ///< index into cars of the car to charge
  Vec2 charging_port;             ///< on the target car's side facing the goal
};

/// Generates the facility. Deterministic for the options (seed included); the
/// geometry does not depend on resolution_m (see the file comment). Throws
/// InvalidInput for bad options, or when the layout does not fit the map or no
/// parked car has a free neighbouring bay in its group.
Facility generate_parking_facility(const FacilityOptions& opt);

/// The cells whose square overlaps the interior of `r` (clipped to the map), as an
/// inclusive cell range; empty (x0 > x1) when none. The rasterisation rule used for
/// every obstacle.
struct CellRange {
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;
  bool empty() const noexcept { return x0 > x1 || y0 > y1; }
};
CellRange cells_overlapping(const GridMap& map, const AxisRect& r);

}  // namespace chargenav
