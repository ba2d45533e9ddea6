#pragma once
/// What the robot senses and remembers (docs/simulation.md, "Sensing").
///
/// An ideal range sensor without occlusion: every true obstacle cell any point of
/// which lies within `range_m` of the robot's centre is seen, and every moving
/// obstacle any point of whose shape lies within range is seen with its exact
/// position and velocity. Static obstacles once seen are remembered: they are added
/// to the robot's known GridMap, whose DistanceField is then recomputed (only on a
/// cycle that revealed something, so the cost is paid a handful of times per episode).
/// Moving obstacles are not remembered: out of range means unknown.
///
/// NB: only *missing* obstacles are discovered (cells blocked in truth, free in the
/// known map). A cell the known map wrongly marks blocked stays blocked.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "chargenav/core/geometry.hpp"
#include "chargenav/grid/clearance.hpp"
#include "chargenav/grid/fields.hpp"
#include "chargenav/grid/grid_map.hpp"
#include "chargenav/local/obstacles.hpp"
#include "chargenav/perception/scan.hpp"

namespace chargenav {

struct SensorOptions {
  double range_m = 4.0;  ///< sensing radius around the robot's centre (m), > 0
  /// Throws InvalidInput for a non-positive or non-finite range.
  void validate() const;
};

/// True when some point of cell c's square lies within `range` of `from`.
bool cell_in_range(const GridMap& map, Cell c, Vec2 from, double range) noexcept;

/// True when some point of the obstacle's shape lies within `range` of `from`.
bool moving_in_range(const MovingObstacle& o, Vec2 from, double range) noexcept;

/// The moving obstacles within range (some point of the shape within `range` of
/// `from`), appended to `out` after clearing it.
void sense_moving(std::span<const MovingObstacle> truth, Vec2 from, double range, std::vector<MovingObstacle>& out);

/// `map` with every cell split into k x k cells of resolution res / k (same origin,
/// same obstacle set as a region of the plane). Throws InvalidInput for k < 1.
GridMap upsample_map(const GridMap& map, int k);

/// How fine the DWA's copy of the map is (KnownMap's dwa_factor).
struct DwaMapOptions {
  /// Target resolution (m): the map is split k = ceil(res / resolution_m) times per
  /// axis; 0 = always the map's own cells.
  double resolution_m = 0.05;
  /// Maps whose cells are at most this large (m) are read as they are (k = 1): on them
  /// the DWA's half-diagonal loss is already <= 0.071 m.
  double native_below_m = 0.1;
  /// Upper bound on the fine grid's padded cell count ((W k + 2) (H k + 2)); k is
  /// lowered until it fits (never below 1; never above GridMap's 2^30 cells). The
  /// default 2^25 keeps the fine grid and its DistanceField under ~300 MB.
  std::size_t max_cells = std::size_t{1} << 25;
  /// Throws InvalidInput naming the field.
  void validate() const;
};

/// The factor k >= 1 of the DWA's copy of `map` under `opt` (see DwaMapOptions).
/// NB: (W k + 2) (H k + 2) <= min(max_cells, 2^30) whenever k > 1.
int dwa_map_factor(const GridMap& map, const DwaMapOptions& opt);

/// How a lidar scan marks and clears the known map (KnownMap::integrate_scan,
/// docs/perception.md "Marking and clearing"; Nav2's obstacle layer is the reference:
/// its obstacle_max_range, raytrace_max_range and the static layer underneath).
struct ScanMarkingOptions {
  /// Returns within this distance (m) of an obstacle of the static map (the map the
  /// robot started with) are explained by it and not marked, >= 0. With pose noise a
  /// wall's returns scatter about it by the position error plus the range noise; the
  /// default 0.15 m is 3 cells of 5 cm (Nav2 AMCL-grade localisation: ~5-10 cm).
  double static_tolerance_m = 0.15;
  /// Returns farther than this (m) are not marked (Nav2 obstacle_max_range), > 0;
  /// +infinity (default): the scan's range_max.
  double mark_max_m = std::numeric_limits<double>::infinity();
  /// Beams clear at most this far (m) (Nav2 raytrace_max_range), > 0; beams without a
  /// return clear to min(range_max, this). +infinity (default): the scan's range_max.
  double raytrace_max_m = std::numeric_limits<double>::infinity();
  /// Throws InvalidInput naming the field ("scan_marking.mark_max_m: ...").
  void validate() const;
};

/// What one KnownMap::integrate_scan() changed (planning-grid cells; valid until the
/// next call). A cell is in at most one list: the net change of the call.
struct ScanChanges {
  std::span<const Cell> marked;   ///< free before, now blocked
  std::span<const Cell> cleared;  ///< marked by an earlier scan, now free again
  bool empty() const noexcept { return marked.empty() && cleared.empty(); }
};

/// The robot's static map: the map it planned on plus what it has sensed since.
///
/// It is kept at two resolutions: the planning grid (the map's own cells, which the
/// global planner searches) and a `dwa_factor` times finer copy of the same obstacle
/// set for the DWA. NB: the DWA's static clearance is a lower bound that loses up to
/// half a cell diagonal (local/obstacles.hpp), 0.71 m on the paper's 1 m cells; on the
/// finer copy it loses only res / (k sqrt 2). The obstacles themselves are identical.
class KnownMap {
 public:
  /// `exact_below_m`: sensing updates the fields locally (DistanceField::update) when
  /// that is cheaper than recomputing them; every value below this distance (m) is then
  /// exact, values at or above it may be stale but stay >= it (the DWA caps its
  /// clearance at 1.5 m, the planner reads radii below 1 m). +infinity: always exact.
  /// NB: the map knows no true world (a robot's map): obstacles enter it through
  /// add_obstacles() (the simulator's ideal sensor, sim/unknown_obstacles.hpp, or a
  /// user's own) and integrate_scan() only.
  explicit KnownMap(GridMap known, int dwa_factor = 1, double exact_below_m = 5.0);

  const GridMap& grid() const noexcept { return grid_; }
  /// The planning grid's field. NB: with dwa_factor > 1, add_obstacles() leaves it stale (only
  /// the global planner reads it, a few times per episode): bring it up to date with
  /// update_field(). A const KnownMap never changes, so any number of threads may read
  /// one at once (field() does not compute anything); field() throws std::logic_error
  /// when the field is stale instead of returning a field of another map.
  const DistanceField& field() const;
  /// True when field() is up to date with grid() (always with dwa_factor == 1).
  bool field_current() const noexcept { return stale_.empty(); }
  /// Brings the planning field up to date with the cells add_obstacles() added (locally, or
  /// by a recompute when that is cheaper) and returns it. Not thread-safe (it writes).
  const DistanceField& update_field();
  /// The finer copy for the DWA (the planning grid itself when dwa_factor == 1).
  const GridMap& dwa_grid() const noexcept { return factor_ == 1 ? grid_ : fine_; }
  /// Always current (updated by every change).
  const DistanceField& dwa_field() const noexcept { return factor_ == 1 ? field_ : fine_field_; }
  int dwa_factor() const noexcept { return factor_; }
  /// Incremented every time the map changes.
  std::uint64_t version() const noexcept { return version_; }

  /// Marks every cell of `cells` that is free blocked (cells already blocked are
  /// skipped; a cell off the map throws InvalidInput naming it) and, when anything
  /// changed, updates the fields (locally around the new cells, or by a full recompute
  /// when that is cheaper). Returns the cells that were free, in
  /// the order given (valid until the next call; `cells` must not be such a span).
  std::span<const Cell> add_obstacles(std::span<const Cell> cells);

  /// Marks and clears the map from one lidar scan taken at `pose`, the robot's
  /// ESTIMATED pose (every return enters the map through it, as on a real robot).
  /// - Marking: the cell of each valid return within opt.mark_max_m is blocked,
  ///   except returns within opt.static_tolerance_m of an obstacle of the static map
  ///   (the map given to the constructor: explained by it) and beams i with
  ///   no_mark[i] != 0 (returns of tracked moving obstacles; the caller decides).
  /// - Clearing: the cells each beam crosses (segment_cells) up to its return, not
  ///   the return's cell, or up to min(range_max, opt.raytrace_max_m) for a beam with
  ///   no return (+infinity; NaN, a dropped beam, and returns below range_min clear
  ///   nothing), are freed when an earlier integrate_scan() marked them. NB: cells of
  ///   the static map and cells from add_obstacles() are never cleared
  ///   (they are the static layer); all clearing happens before marking, so a cell
  ///   one beam crosses and another hits stays blocked (Nav2's order).
  /// Both grids (planning and DWA copy) change together; both fields are brought up
  /// to date (DistanceField::update_freed and update: exact below exact_below_m), the
  /// planning field included (with dwa_factor > 1 also for what add_obstacles() left stale:
  /// field_current() is true afterwards). version() counts one change when anything
  /// changed. `no_mark` is empty or has one entry per beam (else InvalidInput); opt
  /// is validated. No allocation once the scratch has grown (O(cells crossed)).
  ScanChanges integrate_scan(const LaserScan& scan, const Pose2& pose, const ScanMarkingOptions& opt = {},
                             std::span<const std::uint8_t> no_mark = {});
  /// True when cell c was marked by integrate_scan() and not cleared since.
  bool scan_marked(Cell c) const noexcept;
  /// The distance below which the fields stay exact from now on (m, > 0). Lowering it
  /// is always valid (every value below the new bound is exact) and makes the local
  /// updates cheaper: a lidar changes the map every scan, and the DWA and the planner
  /// read the fields only below ~1.5 m. Raising it is refused (InvalidInput): values
  /// above the old bound may be stale.
  void lower_exact_below(double m);
  /// Forgets the cells integrate_scan() marked within `radius` of `center` (any point
  /// of the cell's square; the static layer and sensed cells stay), with both fields
  /// updated: the recovery's "clear" (Nav2's clear_costmap_around_robot); the next scans
  /// mark what is really there again. Returns the freed cells (valid until the next
  /// call that changes the map). Throws InvalidInput for a negative radius.
  std::span<const Cell> clear_marks(Vec2 center, double radius);
  /// Forgets the marks of the given cells (cells out of the map or not marked by a scan
  /// are skipped), with both fields updated: the marks a slow object left where it no
  /// longer is (ObstacleTracking::released_marks). Returns the freed cells as clear_marks.
  std::span<const Cell> clear_cells(std::span<const Cell> cells);
  double exact_below_m() const noexcept { return exact_below_m_; }
  /// True when c is an obstacle of the static map (the map given to the constructor).
  bool static_obstacle(Cell c) const noexcept;
  /// True when an obstacle the map is sure of lies within `tol` of `p` (any point of a
  /// blocked cell's square), or `p` is off the map or within `tol` of its edge (an
  /// obstacle to the planner and the DWA): a cell of the static map, one from
  /// add_obstacles(), or a scan's mark at least `min_mark_age_s` old at time
  /// `now` (marked by a scan stamped <= now - min_mark_age_s and not cleared since).
  /// NB: a younger mark may be something moving that no track explains yet; it does not
  /// explain the returns near it (ObstacleTrackingOptions::explain_mark_age_s). A mark
  /// explains within `mark_tol` (< 0: `tol`): an object creeping slower than
  /// mark_tol / min_mark_age_s is explained by its own marks
  /// (ObstacleTrackingOptions::explained_mark_tolerance_m).
  bool explains(Vec2 p, double tol, double now, double min_mark_age_s, double mark_tol = -1.0) const noexcept;

 private:
  /// Blocks `c` in both grids and records it in revealed_.
  void block_(Cell c);
  /// The fields after the cells of revealed_ were blocked; counts a version.
  void refresh_revealed_();
  /// Brings `f` (the field of `g` before `cells` were blocked) up to date.
  void refresh_(DistanceField& f, const GridMap& g, std::span<const Cell> cells) const;

  GridMap grid_;
  DistanceField field_;
  std::vector<Cell> stale_;  ///< revealed cells not yet in field_ (dwa_factor > 1)
  double exact_below_m_ = 5.0;
  std::vector<Cell> fine_revealed_;
  int factor_ = 1;
  GridMap fine_;
  DistanceField fine_field_;
  std::vector<Cell> revealed_;
  std::uint64_t version_ = 0;
  // --- integrate_scan() ---
  /// Returns within opt.static_tolerance_m of a static obstacle square.
  bool near_static_(Vec2 p, double tol) const noexcept;
  /// True when some in-map cell c (padded index j) with counts(c, j) has a point of
  /// its square within `tol` of `p`.
  template <class Counts>
  bool any_cell_within_(Vec2 p, double tol, Counts&& counts) const noexcept {
    const Cell lo = grid_.world_to_cell(p - Vec2{tol, tol}), hi = grid_.world_to_cell(p + Vec2{tol, tol});
    const int x0 = std::max(lo.x, 0), y0 = std::max(lo.y, 0);
    const int x1 = std::min(hi.x, grid_.width() - 1), y1 = std::min(hi.y, grid_.height() - 1);
    const double r = grid_.resolution();
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const Cell c{x, y};
        if (!counts(c, static_cast<std::size_t>(grid_.index(c)))) continue;
        const Vec2 a{grid_.origin().x + x * r, grid_.origin().y + y * r};
        if (point_box_distance(p, a, a + Vec2{r, r}) <= tol) return true;
      }
    return false;
  }
  /// Unblocks `c` in both grids.
  void unblock_(Cell c);
  void unmark_(Cell c, std::size_t j);
  std::span<const Cell> finish_clearing_();
  /// `cells` of the planning grid as the dwa_factor^2 cells of the fine copy each.
  void expand_(std::span<const Cell> cells, std::vector<Cell>& out) const;
  /// integrate_scan's clearing: the marks along every beam that saw something (up to
  /// its return) or nothing within range, `trace_max` at most; the pending cells kept.
  void clear_along_beams_(const LaserScan& scan, const Pose2& pose, double trace_max);
  std::vector<std::uint8_t> static_;  ///< padded occupancy of the map given to the constructor
  std::vector<double> mark_t_;        ///< padded: the stamp of the scan that marked the cell
  std::vector<std::uint8_t> marks_;   ///< padded: 1 = marked by a scan (empty until the first)
  std::vector<std::uint8_t> pending_; ///< padded scratch: 1 = to be marked by this scan
  std::vector<Cell> to_mark_, marked_, cleared_, ray_, fine_freed_;
};

}  // namespace chargenav
