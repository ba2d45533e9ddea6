#pragma once
/// Exact ray casting on an occupancy grid and against the moving obstacles' shapes
/// (docs/perception.md, "Lidar"), and the cells a segment crosses (for clearing).
///
/// A ray is `from + t dir`, t >= 0, with `dir` a unit vector (t is then in metres).
/// Every function returns the smallest t >= 0 at which the ray meets the closed shape,
/// or +infinity when it never does (within `max_range` for the grid).
///
/// Grid cells are closed squares: cell (x, y) is [ex(x), ex(x+1)] x [ey(y), ey(y+1)]
/// with ex(k) = origin.x + k res, ey(k) = origin.y + k res. A ray grazing a blocked
/// cell's corner or running along its edge hits it.
///
/// NB: exactness. Every crossing of a grid line is computed once, from the start
/// point, as t = (e - from) * (1 / d) per axis (no accumulated tDelta), the same
/// expression ray_box() evaluates for the cell's slab: cast_ray_grid() returns
/// bit for bit the minimum of ray_box() over the blocked cells (and the border ring
/// when the outside is blocked), ties at cell corners and rays along grid lines
/// included. Knows grid/ and core/ only.
#include <limits>
#include <vector>

#include "chargenav/core/geometry.hpp"
#include "chargenav/grid/clearance.hpp"
#include "chargenav/grid/grid_map.hpp"

namespace chargenav {

/// Smallest t >= 0 with |from + t dir - center| <= radius (0 when `from` is inside or
/// on the disc), +infinity when the ray misses. `dir` must be a unit vector.
double ray_circle(Vec2 from, Vec2 dir, Vec2 center, double radius) noexcept;

/// Smallest t >= 0 with from + t dir in the closed axis-aligned box [lo, hi] (0 when
/// `from` is inside or on it), +infinity when the ray misses (slab method; a zero
/// direction component needs `from` within that slab).
double ray_box(Vec2 from, Vec2 dir, Vec2 lo, Vec2 hi) noexcept;

/// Distance t (m) along the ray to the first blocked cell of `map` (and, with
/// OutsideMap::blocked, to the map's edge: everything outside is blocked), or
/// +infinity when there is none with t <= max_range. NB: a ray starting inside or on
/// a blocked cell (or, with the outside blocked, outside or on the map's edge)
/// returns 0. A start outside the map with OutsideMap::ignored is fine: the ray is
/// cast from where it enters the map. Amanatides-Woo traversal: O(cells crossed up to
/// the hit or max_range), no allocation. `dir` must be a unit vector; max_range >= 0.
double cast_ray_grid(const GridMap& map, Vec2 from, Vec2 dir, double max_range,
                     OutsideMap outside = OutsideMap::blocked) noexcept;

/// The in-map cells the segment [a, b] passes through, in order from a to b,
/// appended to `out` after clearing it (no allocation when `out` has the capacity:
/// at most W + H + 1 cells). The same traversal as cast_ray_grid(), on the cell the
/// segment is in at each point (a point on a grid line counts for the cell the
/// segment goes into): the cell at a first, then one cell per grid line crossed
/// strictly before b. At an exact corner the traversal steps diagonally (the two
/// side cells, touched only at that point, are not listed); a segment along a grid
/// line lists the cells above / right of it. So every cell whose interior the
/// segment crosses is listed, each listed cell's closed square meets the segment,
/// and consecutive cells are 8-neighbours. a == b lists a's cell (when on the map).
/// Points outside the map are fine: the part of the segment on the map is traversed.
void segment_cells(const GridMap& map, Vec2 a, Vec2 b, std::vector<Cell>& out);

}  // namespace chargenav
