#pragma once
/// Path metrics on a map: every metric the CLI, the reports and the benchmarks
/// print is defined once, here, and documented exactly in docs/metrics.md.
///
/// The paper (Zhu & Chen 2025, Tables 1-4; SPEC section 5) reports a "minimum
/// safe distance" and a "collision rate" without defining either. This module
/// gives both exact definitions:
/// - min_clearance_m: exact distance from the *continuous* polyline to the
///   nearest obstacle square (grid/clearance.hpp), minus the robot radius;
/// - collision_rate: share of fixed-arc-length samples whose robot disc touches
///   an obstacle (the figure tables report as "CR"), with the exact
///   collision_length_share it converges to, and the paper-like
///   segment_collision_rate / run_collision_rate (k/N over path pieces).
///
/// Episode metrics of the simulator will live beside this file
/// (metrics/episode_metrics.hpp); they reuse the same options and definitions.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>

#include "chargenav/core/geometry.hpp"
#include "chargenav/core/result_fields.hpp"
#include "chargenav/grid/clearance.hpp"
#include "chargenav/grid/fields.hpp"
#include "chargenav/grid/grid_map.hpp"
#include "chargenav/metrics/polyline.hpp"

namespace chargenav {

/// Options of every path metric. Defaults measure a point robot on the map's own
/// resolution; every value is validated (InvalidInput on NaN/negative values).
struct MetricOptions {
  /// Radius (m) of the disc robot; 0 = a point robot (the paper gives no robot
  /// size). Clearances are reported minus this radius; collisions use it.
  double robot_radius_m = 0.0;
  /// Arc-length step (m) of the sampled collision_rate; 0 (default) = the map
  /// resolution / 10 (0.1 m on the paper's 1 m cells).
  double sample_step_m = 0.0;
  /// A vertex whose direction changes by more than this (rad) turns at all (below:
  /// rounding noise, a straight vertex): the straight runs of run_collision_rate,
  /// and the noise level of turning_points (count_turns()).
  double turn_threshold_rad = kDefaultTurnThresholdRad;
  /// The smallest bend (rad) turning_points counts: same-direction vertices
  /// totalling at least this (count_turns(); 10 deg).
  double min_turn_rad = kDefaultMinTurnRad;
  /// A vertex turning by at least this (rad) is a corner, one turn of its own
  /// (count_turns(); 40 deg: every grid turn is one).
  double corner_rad = kDefaultCornerRad;
  /// "Touch": a distance <= robot_radius_m + touch_tol_m counts as contact, so a
  /// path grazing an obstacle's corner is detected despite rounding (1e-9 m).
  double touch_tol_m = 1e-9;
  /// Consecutive vertices closer than this (m) are one vertex (zero-length segments).
  double duplicate_tol_m = kDefaultDuplicateTolM;
  /// Size (m) of the corner zones of a square: a touch of the path whose contact
  /// lies only within this distance of a square's vertex (along both edges) is a
  /// corner touch. NB: a path meeting a corner at less than
  /// touch_tol_m / corner_margin_m rad to an edge (running along it) is an edge touch.
  double corner_margin_m = 1e-6;
  CurvatureFormula curvature = CurvatureFormula::menger;
  /// Whether the region beyond the map's edge counts as an obstacle for the
  /// clearance and collision metrics (it never counts in the cell counts).
  OutsideMap outside = OutsideMap::ignored;
};

/// The collision figures of one path (see docs/metrics.md for each definition).
struct CollisionStats {
  // Sampled (the "CR" of the tables).
  std::size_t samples = 0;            ///< arc-length samples, both endpoints included
  std::size_t colliding_samples = 0;  ///< samples whose disc touches an obstacle
  double collision_rate = 0.0;        ///< colliding_samples / samples (0 for an empty path)
  double sample_step_m = 0.0;         ///< step actually used
  // Exact length measure (what collision_rate converges to as the step -> 0).
  double colliding_length_m = 0.0;      ///< length of the path whose disc touches an obstacle
  double collision_length_share = 0.0;  ///< colliding_length_m / length (0/1 for a single point)
  // Paper-like k/N variants.
  std::size_t segments = 0;            ///< non-zero-length segments between consecutive vertices
  std::size_t colliding_segments = 0;  ///< segments within radius + tol of an obstacle
  double segment_collision_rate = 0.0;
  std::size_t runs = 0;            ///< straight runs between turning points
  std::size_t colliding_runs = 0;  ///< runs containing a colliding segment
  double run_collision_rate = 0.0;
  // Contacts with obstacle cells (in-map cells only).
  std::size_t obstacle_cells_touched = 0;   ///< distinct obstacle cells the path itself touches (distance <= tol)
  std::size_t corner_touches = 0;           ///< of those, the ones touched only at a corner (grazing a vertex)
  std::size_t footprint_cells_touched = 0;  ///< distinct obstacle cells within robot radius + tol of the path
};

/// Everything measure_path() reports, in one struct for the CLI and the reports.
struct PathMetrics {
  std::size_t vertices = 0;  ///< vertices as given (before de-duplication)
  // Geometry (metrics/polyline.hpp).
  double length_m = 0.0;
  int turning_points = 0;  ///< count_turns(): corners (>= corner_rad) and bends (>= min_turn_rad)
  double max_curvature = 0.0;         ///< 1/m
  double smoothness = 0.0;            ///< OMPL PathGeometric::smoothness(), 1/m^2
  double max_tangent_jump_rad = 0.0;  ///< rad in [0, pi]
  // Clearance (m), minus the robot radius; +inf for an empty path or a map without obstacles.
  double min_clearance_m = std::numeric_limits<double>::infinity();           ///< continuous path
  double min_clearance_vertices_m = std::numeric_limits<double>::infinity();  ///< vertices only
  /// Mean clearance (m) of the robot's disc along the path: the distance from the
  /// path line to the nearest obstacle square minus the radius, weighted by arc
  /// length (mean_clearance()).
  double mean_clearance_m = std::numeric_limits<double>::infinity();
  // Collisions.
  CollisionStats collisions;
  double collision_rate = 0.0;          ///< = collisions.collision_rate (the tables' "CR")
  double segment_collision_rate = 0.0;  ///< = collisions.segment_collision_rate
  std::size_t corner_touches = 0;       ///< = collisions.corner_touches
  std::size_t obstacle_cells_touched = 0;  ///< = collisions.obstacle_cells_touched
  bool collision_free = true;  ///< no point of the path within radius + tol of an obstacle
  double robot_radius_m = 0.0;  ///< the radius these figures were measured with
  // Planner statistics: not measured here (metrics does not depend on search);
  // the caller copies them from PlanResult::stats so one struct is printed.
  double search_time_s = 0.0;
  std::uint64_t expanded = 0;
};

/// The reported fields of `m` (core/result_fields.hpp): the CLI's `plan --json`
/// `metrics`, Python's `metrics` dict.
template <class V>
void for_each_field(const PathMetrics& m, V&& v) {
  v("length_m", m.length_m);
  v("turning_points", m.turning_points);
  v("max_curvature", OrNull{m.max_curvature});
  v("smoothness", OrNull{m.smoothness});
  v("max_tangent_jump_rad", m.max_tangent_jump_rad);
  v("min_clearance_m", OrNull{m.min_clearance_m});
  v("mean_clearance_m", OrNull{m.mean_clearance_m});
  v("min_clearance_vertices_m", OrNull{m.min_clearance_vertices_m});
  v("collision_rate", m.collision_rate);
  v("segment_collision_rate", m.segment_collision_rate);
  v("collision_length_share", m.collisions.collision_length_share);
  v("corner_touches", m.corner_touches);
  v("obstacle_cells_touched", m.obstacle_cells_touched);
  v("collision_free", m.collision_free);
  v("robot_radius_m", m.robot_radius_m);
}

/// Every metric of `path` on `map`. `field` must be DistanceField::compute(map).
/// Throws InvalidInput for a non-finite vertex, invalid options, or a field that
/// does not belong to the map. An empty path yields length 0, clearances +inf,
/// rates 0 and collision_free = true; a single point is measured as a point.
PathMetrics measure_path(const GridMap& map, const DistanceField& field, std::span<const Vec2> path,
                         const MetricOptions& opt = {});

/// The sample step measure_path() uses: opt.sample_step_m, or resolution / 10 when it is 0.
double effective_sample_step(const GridMap& map, const MetricOptions& opt);

/// Throws InvalidInput naming the first option that is NaN, negative or out of range.
void validate_metric_options(const MetricOptions& opt);

/// min over segments [p_i, p_{i+1}] of ClearanceQuery::segment, minus the robot
/// radius (a single point: ClearanceQuery::point). +inf for an empty path.
double min_clearance(const GridMap& map, const DistanceField& field, std::span<const Vec2> path,
                     const MetricOptions& opt = {});

/// min over vertices of ClearanceQuery::point, minus the robot radius (+inf when empty).
double min_clearance_vertices(const GridMap& map, const DistanceField& field,
                              std::span<const Vec2> path, const MetricOptions& opt = {});

/// Arc-length mean of the distance from the path line to the nearest obstacle
/// square (edge counted as opt.outside says), minus the robot radius (like every
/// *_clearance_m: the free space beyond the robot's disc): the
/// trapezoid rule over arc-length samples max(effective_sample_step(), res / 2)
/// apart. A single point:
/// its clearance. +inf on a map without obstacles (and no blocked edge), NaN for
/// an empty path.
double mean_clearance(const GridMap& map, const DistanceField& field, std::span<const Vec2> path,
                      const MetricOptions& opt = {});

/// A rectangular footprint (m) centred on the path, its length along the
/// direction of travel.
struct RectFootprint {
  double length_m = 0.0;
  double width_m = 0.0;
};

/// Smallest distance (m) between the oriented rectangle and any obstacle square
/// over the path's arc-length samples (effective_sample_step()), the rectangle
/// centred on each sample and aligned with the direction of the segment it lies
/// on; 0 where they overlap (edge counted as opt.outside says). The rectangle
/// the planner's circumscribed disc stands for, checked as it is.
double min_footprint_clearance(const GridMap& map, const DistanceField& field, std::span<const Vec2> path,
                               const RectFootprint& fp, const MetricOptions& opt = {});

/// All collision figures (CollisionStats) of `path`.
CollisionStats collision_stats(const GridMap& map, const DistanceField& field,
                               std::span<const Vec2> path, const MetricOptions& opt = {});

/// Shortcut: collision_stats(...).collision_rate.
double collision_rate(const GridMap& map, const DistanceField& field, std::span<const Vec2> path,
                      const MetricOptions& opt = {});

/// Shortcut: collision_stats(...).segment_collision_rate.
double segment_collision_rate(const GridMap& map, const DistanceField& field,
                              std::span<const Vec2> path, const MetricOptions& opt = {});

}  // namespace chargenav
