#pragma once
/// The occupancy grid every planner, smoother and controller reads.
///
/// Conventions (docs/architecture.md):
/// - A cell is `Cell{x, y}`: x = column, y = row, both 0-based, with row 0 at the
///   *bottom* of the world (world y grows with the row), so the frame is
///   right-handed. Loaders of top-down formats (MovingAI, PGM, BARN npy, text)
///   flip rows on load; the paper's 1-based (1,1) is the bottom-left cell (0,0).
/// - Cell (x, y) covers the world square
///   [origin.x + x*res, origin.x + (x+1)*res) x [origin.y + y*res, origin.y + (y+1)*res).
/// - Storage is a flat row-major array padded with a one-cell blocked border, so
///   neighbour loops need no bounds checks. `index()` gives the padded index.
///
/// NB: a GridMap is built once and then shared read-only; per-query state lives in
/// workspaces (search), per-map derived data in fields (grid/fields.hpp).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "chargenav/core/geometry.hpp"

namespace chargenav {

struct Cell {
  int x = 0;
  int y = 0;
  constexpr bool operator==(const Cell&) const noexcept = default;
};

class GridMap {
 public:
  /// An all-free map. Throws InvalidInput for a non-positive size, a resolution
  /// that is not a positive finite number, or a non-finite origin.
  GridMap(int width, int height, double resolution = 1.0, Vec2 origin = {0.0, 0.0});
  GridMap() = default;  ///< An empty 0x0 map; only useful as a placeholder.
  /// A copy has the same contents under a new revision (see revision()).
  GridMap(const GridMap& o);
  GridMap& operator=(const GridMap& o);
  /// A move hands the revision over; the moved-from map gets a new one.
  GridMap(GridMap&& o) noexcept;
  GridMap& operator=(GridMap&& o) noexcept;
  ~GridMap() = default;

  int width() const noexcept { return width_; }
  int height() const noexcept { return height_; }
  double resolution() const noexcept { return resolution_; }
  Vec2 origin() const noexcept { return origin_; }
  bool empty() const noexcept { return width_ == 0 || height_ == 0; }
  /// A 64-bit hash of the size, resolution, origin and every cell's state: two maps
  /// with different contents differ here with overwhelming probability. Fields
  /// record it so a planner can refuse fields computed for another map of the same
  /// size. O(W*H), about 1 ms for 2.4 M cells; not cached (the map is mutable).
  std::uint64_t fingerprint() const noexcept;
  /// An O(1) identity of the map's contents, for caches of data derived from them
  /// (the jump tables of search/jps.hpp): two equal revisions, of this map at two
  /// times or of two maps, mean the same cells. NB: `id` is drawn from a process-wide
  /// counter at construction, copy and for a moved-from map; `edits` counts
  /// set_blocked() calls since; so a revision is never reused for other contents.
  /// Different revisions do not imply different contents (compare for that).
  struct Revision {
    std::uint64_t id = 0;
    std::uint64_t edits = 0;
    constexpr bool operator==(const Revision&) const noexcept = default;
  };
  Revision revision() const noexcept { return {id_, edits_}; }
  std::size_t cell_count() const noexcept {
    return static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  }

  bool in_bounds(Cell c) const noexcept {
    return c.x >= 0 && c.y >= 0 && c.x < width_ && c.y < height_;
  }
  /// True for obstacle cells and for every cell outside the map.
  bool blocked(Cell c) const noexcept { return in_bounds(c) ? occ_[index(c)] != 0 : true; }
  bool is_free(Cell c) const noexcept { return !blocked(c); }
  /// Throws InvalidInput when c is outside the map.
  void set_blocked(Cell c, bool blocked = true);

  // --- padded flat indexing (hot loops) ---
  /// Row stride of the padded array (width + 2).
  int stride() const noexcept { return width_ + 2; }
  /// Size of the padded array ((width + 2) * (height + 2)).
  std::size_t padded_size() const noexcept { return occ_.size(); }
  /// Padded index of an in-bounds cell. NB: no bounds check.
  int index(Cell c) const noexcept { return (c.y + 1) * stride() + (c.x + 1); }
  Cell cell_of(int idx) const noexcept { return {idx % stride() - 1, idx / stride() - 1}; }
  /// Padded occupancy, 1 = blocked (the border is blocked), 0 = free.
  const std::uint8_t* occupancy() const noexcept { return occ_.data(); }
  bool blocked_at(int idx) const noexcept { return occ_[static_cast<std::size_t>(idx)] != 0; }

  // --- world coordinates ---
  Vec2 cell_center(Cell c) const noexcept {
    return {origin_.x + (c.x + 0.5) * resolution_, origin_.y + (c.y + 0.5) * resolution_};
  }
  /// The cell containing world point p (may be out of bounds: check in_bounds()).
  Cell world_to_cell(Vec2 p) const noexcept;
  /// True when p lies inside the map's rectangle.
  bool contains(Vec2 p) const noexcept;
  /// Blocked test for a world point (outside the map counts as blocked).
  bool blocked_world(Vec2 p) const noexcept { return blocked(world_to_cell(p)); }
  /// True when p lies within tol (m) of the edge of the map's rectangle, inside or out.
  bool near_edge(Vec2 p, double tol) const noexcept {
    const double w = width() * resolution(), h = height() * resolution();
    return p.x - origin().x <= tol || origin().x + w - p.x <= tol || p.y - origin().y <= tol ||
           origin().y + h - p.y <= tol;
  }

  std::size_t obstacle_count() const noexcept;
  /// Share of in-map cells that are obstacles, in [0, 1].
  double obstacle_ratio() const noexcept;

  /// Same size, resolution, origin and cells (the revision is not compared).
  bool operator==(const GridMap& o) const noexcept;

 private:
  int width_ = 0;
  int height_ = 0;
  double resolution_ = 1.0;
  Vec2 origin_{};
  std::vector<std::uint8_t> occ_;
  std::uint64_t id_ = next_id();
  std::uint64_t edits_ = 0;  ///< set_blocked() calls since id_ was drawn
  static std::uint64_t next_id() noexcept;
};

/// What load_ros_map read from a map_server image, pixel by pixel, by map_server's
/// rules (occupancy p per pixel: > occupied_thresh occupied, < free_thresh free, else
/// unknown). The counts near a threshold say why a map plans where its author did not
/// mean it to: grey a level or two lighter than free_thresh is free, so unexplored space
/// drawn that way is planned through (map_server agrees); a faint wall just under
/// occupied_thresh is not an obstacle. near_threshold_notes() (map_io.hpp) words them.
struct RosImageSummary {
  /// How close to a threshold counts as near, in occupancy (0..1): about 5 grey
  /// levels of 255.
  static constexpr double kNearBand = 0.02;
  double free_thresh = 0.0;
  double occupied_thresh = 0.0;
  bool negate = false;
  std::uint32_t maxval = 255;  ///< the image's maximum grey value
  bool unknown_blocked = true; ///< how the unknown pixels entered the grid (MapLoadOptions::unknown)
  std::size_t free = 0;        ///< pixels with p < free_thresh
  std::size_t occupied = 0;    ///< pixels with p > occupied_thresh
  std::size_t unknown = 0;     ///< the others
  /// Free pixels with p in [free_thresh - kNearBand, free_thresh), and their grey range.
  std::size_t near_free = 0;
  std::uint32_t near_free_grey_min = 0, near_free_grey_max = 0;
  /// Pixels not occupied with p in [occupied_thresh - kNearBand, occupied_thresh], and
  /// their grey range.
  std::size_t near_occupied = 0;
  std::uint32_t near_occupied_grey_min = 0, near_occupied_grey_max = 0;
};

/// A map as read from a file, with the start and goal the file marks (text
/// grids, the paper maps), if any.
struct LoadedMap {
  GridMap grid;
  std::optional<Cell> start;
  std::optional<Cell> goal;
  std::string source;  ///< the path it was read from
  /// ROS map_server maps: what the image held (the others: none).
  std::optional<RosImageSummary> ros_image = std::nullopt;
  /// One byte per cell (row-major from row 0), 1 = unknown space in the file (ROS
  /// maps: neither free nor occupied, whether loaded as blocked or free); empty when
  /// the file has no unknown cells. Only for messages: `grid` holds what is blocked.
  std::vector<std::uint8_t> unknown;
  /// Whether in-map cell `c` is unknown space in the file.
  bool is_unknown(Cell c) const noexcept {
    return !unknown.empty() && grid.in_bounds(c) &&
           unknown[static_cast<std::size_t>(c.y) * static_cast<std::size_t>(grid.width()) + static_cast<std::size_t>(c.x)] != 0;
  }
};

/// What is wrong with `c` as a start or goal of `map` without a robot size: "" for
/// a free in-map cell, else "is occupied", "is unknown space (loaded as blocked)"
/// or "is outside the WxH-cell map".
std::string endpoint_cell_problem(const LoadedMap& map, Cell c);

/// "(x, y) m = cell (cx, cy)": a point and its cell, for messages (the point as
/// given, with 3 decimals).
std::string point_and_cell(Vec2 p, Cell c);

}  // namespace chargenav
