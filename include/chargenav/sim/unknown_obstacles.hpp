#pragma once
/// The simulator's ideal static sensor (docs/simulation.md, "Sensing"): the unknown
/// obstacle cells (blocked in the true map, free in the known one) that the robot has
/// not seen yet, revealed by radius without occlusion. `run_episode` hands what it
/// reveals to the controller's KnownMap::add_obstacles(), as a robot's own sensor
/// would; the lidar (sim/lidar.hpp) is the realistic alternative.
#include <cstddef>
#include <span>
#include <vector>

#include "chargenav/core/geometry.hpp"
#include "chargenav/grid/grid_map.hpp"

namespace chargenav {

/// The unknown obstacle cells of `truth` not in `known`, revealed by range.
class UnknownObstacleSensor {
 public:
  /// `known` and `truth` must have the same size, resolution and origin (InvalidInput).
  UnknownObstacleSensor(const GridMap& known, const GridMap& truth);
  /// Removes and returns every pending cell within range of `from` (cell_in_range), in
  /// row-major order; valid until the next call. O(pending cells).
  std::span<const Cell> sense(Vec2 from, double range);
  /// Unknown obstacle cells not seen yet.
  std::size_t pending() const noexcept { return pending_.size(); }

 private:
  GridMap geometry_;  ///< an empty grid of the map's size, resolution and origin (cell_in_range)
  std::vector<Cell> pending_;
  std::vector<Cell> seen_;
};

}  // namespace chargenav
