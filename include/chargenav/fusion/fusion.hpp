#pragma once
/// The fused planner (SPEC section 4; paper section 4; docs/simulation.md, "Fusion"):
/// a global path from a grid planner (+ optional Bezier smoothing) on the robot's
/// *known* map, inflated by the robot's size; key points extracted from it; the DWA
/// tracking them one after another; and the rules for when to re-plan.
///
/// Presets (fusion_preset()):
/// - traditional: traditional A* (SPEC Eq. 1-2) + traditional DWA, no smoothing;
/// - improved: improved A* (SPEC Eq. 3-8) + segmented Bezier smoothing + improved DWA.
/// Both share the same inflation, key-point rule and re-planning rules, so a
/// comparison isolates the planners.
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "chargenav/core/geometry.hpp"
#include "chargenav/grid/fields.hpp"
#include "chargenav/grid/grid_map.hpp"
#include "chargenav/local/dwa.hpp"
#include "chargenav/local/goal_approach.hpp"
#include "chargenav/pipeline/plan_pipeline.hpp"
#include "chargenav/robot/robot_model.hpp"
#include "chargenav/search/planner.hpp"
#include "chargenav/fusion/obstacle_tracking.hpp"
#include "chargenav/perception/scan_matcher.hpp"
#include "chargenav/fusion/recovery.hpp"
#include "chargenav/smooth/smoother.hpp"

namespace chargenav {

enum class Preset { traditional, improved };
std::string_view to_string(Preset p) noexcept;
/// "traditional" or "improved"; throws InvalidInput otherwise.
Preset parse_preset(std::string_view s);

/// The key-point rule (docs/simulation.md, "Key points"). Walking the global path from
/// its start, vertex i becomes a key point when
///   (a) the direction of the path leaving vertex i differs by more than turn_deg from
///       the direction the path had when it left the last key point, or
///   (b) the arc length since the last key point reaches spacing_m (0 = never);
/// the goal (last vertex) is always the final key point. A smoothed path turns
/// gradually, so (a) fires every turn_deg of accumulated turning; a grid path fires
/// at every corner of more than turn_deg.
struct KeyPointOptions {
  double turn_deg = 30.0;
  double spacing_m = 3.0;
  /// Throws InvalidInput for a turn outside (0, 180] or a negative spacing.
  void validate() const;
};

struct KeyPoint {
  Vec2 point{};
  double s = 0.0;          ///< arc length along the global path (m)
  std::size_t index = 0;   ///< vertex index in the global path
};

/// The key points of `path` (at least one, the last vertex, for a non-empty path).
std::vector<KeyPoint> extract_key_points(std::span<const Vec2> path, const KeyPointOptions& opt);

/// How the global path keeps the robot's size: the grid planner searches the
/// configuration space of a disc of the inflation radius (SearchOptions::robot_radius_m:
/// every cell centre, and every segment, keeps that clearance from the known obstacles
/// and the map edge).
struct InflationOptions {
  /// Inflation radius (m); < 0 (default): the radius of the DWA's footprint discs
  /// (robot/footprint.hpp covering_circles: the disc radius for a circle, the slice
  /// disc radius for a rectangle, which bounds its half width) plus margin_m.
  double radius_m = -1.0;
  double margin_m = 0.05;  ///< added to the automatic radius (m)
  /// When nothing is found with the full radius, try half of it, then no inflation
  /// (a narrow passage the DWA may still be able to drive, slowly).
  bool fallback = true;
  /// A start or goal closer than the radius to an obstacle is planned out of
  /// (EndpointPolicy::escape, like Nav2), so a robot that stands close to an obstacle
  /// can still leave; false: such an endpoint fails that radius (EndpointPolicy::reject).
  bool carve_endpoints = true;
  void validate() const;
};

/// The automatic or explicit inflation radius for `robot` (m).
double inflation_radius(const RobotModel& robot, const InflationOptions& opt);

/// `known` with every free cell of clearance < radius_m (field = the known map's
/// DistanceField; the map edge counts as an obstacle) blocked, except the cells
/// within `carve_radius_m` of each of `keep` that are free in `known`.
GridMap inflate_map(const GridMap& known, const DistanceField& field, double radius_m,
                    std::span<const Vec2> keep = {}, double carve_radius_m = 0.0);

/// Where a triggered re-plan runs (ReplanOptions::mode; docs/embedding.md, "Re-planning
/// off the control cycle"). The first plan (FusedController::start()) and the
/// recovery's replan action are always made inside the call, in every mode.
enum class ReplanMode {
  /// Inside the step that triggers it, which returns with the new path (the paper's
  /// loop; a re-plan cycle on the 0.05 m facility takes ~50 ms instead of ~1 ms).
  sync,
  /// On the controller's worker thread from a snapshot of the known map and the pose at
  /// the trigger: that step returns at once with a command on the current path, and the
  /// next step adopts the new path first (waiting for it if it is not done). The same
  /// inputs give the same results, so simulations may use it.
  next_cycle,
  /// As next_cycle, but adopted by the first step that finds it done (none waits): a
  /// robot's mode; what the robot does depends on how long the plan took.
  background,
};
/// "sync", "next_cycle", "background".
std::string_view to_string(ReplanMode m) noexcept;

/// When the fused planner re-plans its global path (from the current pose, on the
/// current known map; moving obstacles are never put into the planning map).
struct ReplanOptions {
  /// A newly sensed obstacle cell lies within the inflation radius of the remaining
  /// global path (the way is blocked).
  bool on_blocked = true;
  /// This many consecutive control cycles without an admissible DWA trajectory (0 = off).
  int no_admissible_cycles = 10;
  /// No progress along the global path (its arc-length projection did not grow by
  /// progress_min_m) for this long (s; 0 = off).
  double no_progress_s = 8.0;
  double progress_min_m = 0.2;
  /// At most one re-plan per this interval (s) for the two last triggers.
  double min_interval_s = 2.0;
  /// Where a triggered re-plan runs (ReplanMode). sync (the default): the paper's
  /// reproduction and every test are unchanged; the ROS node uses background.
  ReplanMode mode = ReplanMode::sync;
  void validate() const;
};

struct FusionOptions {
  Preset preset = Preset::improved;
  SearchOptions search = default_options(PlannerKind::improved);
  bool smoothing = true;
  /// Smoother options; robot_radius_m is replaced by the inflation radius actually used.
  SmoothOptions smooth{};
  DwaOptions dwa = improved_dwa();
  KeyPointOptions key_points{};
  /// Advance to the next key point when the robot is within this distance of the
  /// current one (0 = automatic: max(2 cells, the footprint's bounding radius)), or
  /// when its projection on the global path has passed the key point.
  double reach_radius_m = 0.0;
  InflationOptions inflation{};
  ReplanOptions replan{};
  /// The final approach and the rotation to the goal heading (docs/simulation.md,
  /// "Final approach"); the same for both presets.
  GoalApproachOptions approach{};
  /// From scans or detections to tracked, growing obstacles (fusion/obstacle_tracking.hpp);
  /// used only when the perception gives scans or detections.
  ObstacleTrackingOptions tracking{};
  /// With Perception::odom_pose, the controller drives on the odometry pose corrected
  /// into the map frame by an exponential filter (this time constant, s) of the
  /// measured corrections, as a robot composes AMCL's map -> odom with its odometry: the
  /// localisation's white noise averages out, the odometry's slow drift is followed.
  /// 0: the given pose as it is. Without odom_pose it is not used.
  double pose_smoothing_s = 1.0;
  /// Scan matching against the static map (perception/scan_matcher.hpp, docs/perception.md
  /// "Scan matching"): with scans, the pose is corrected by matching each scan to the map
  /// the controller was given, before the scan marks the map or the DWA runs, so that the
  /// known walls and the robot's own returns agree (a drifting estimate otherwise puts a
  /// wall's returns beside the wall, and the DWA sees the gap narrower by the error and the
  /// robot nearer to the map's walls than it believes). On by default; without scans it
  /// is not used (the ideal world and the paper's results are unchanged).
  ScanMatchOptions localisation{};
  /// Control periods between computing a command and the motors receiving it, as
  /// measured on the robot (0: commands act at once, the paper's assumption). With N > 0
  /// the controller predicts its pose and twist N periods ahead through the N commands
  /// still in flight (under the acceleration limits), and plans from there, with the
  /// moving obstacles predicted as far (a Smith predictor): without it the dynamic window
  /// is built around a twist the robot will no longer have when the command lands.
  int command_latency_cycles = 0;
  /// The recovery behaviours (recovery.hpp, docs/simulation.md "Recovery"): off in both
  /// presets; `fusion.recovery.enabled: true` turns them on.
  RecoveryOptions recovery{};
  /// Throws InvalidInput naming the first bad field (search, smooth, dwa, ...).
  void validate() const;
};

/// The declared options of a scenario's override block (core/options.hpp, docs/scenarios.md):
/// `preset` (JSON only), `global.*` (search_option_set()), `smoothing.enabled` and
/// `smoothing.*` (smooth_option_set()), `dwa.*` (dwa_option_set()) and `fusion.*`
/// (key points, reach radius, inflation, `replan.*`, `approach.*`, `recovery.*`). The same names are the
/// JSON keys of traces (fusion_options_json) and the `--set` names of `simulate`.
const OptionSet<FusionOptions>& fusion_option_set();

/// The options of a preset (see the file comment). `control_period_s` is copied
/// into the DWA's options.
FusionOptions fusion_preset(Preset p, double control_period_s = 0.1);

/// One global plan.
struct GlobalPlan {
  bool found = false;
  std::string message;          ///< why not found
  std::vector<Vec2> raw;        ///< grid path (cell centres; first/last = the exact start/goal)
  std::vector<Vec2> path;       ///< what the DWA tracks: smoothed (improved) or raw
  std::vector<KeyPoint> key_points;
  bool smoothed = false;
  SmoothStatus smooth_status = SmoothStatus::trivial;
  std::string smooth_message;
  double inflation_m = 0.0;     ///< inflation radius that produced the path
  double length_m = 0.0;        ///< of `path`
  double raw_length_m = 0.0;
  SearchStats stats{};
  double plan_time_s = 0.0;     ///< wall time of the whole call (inflation, fields, search, smoothing)
};

/// Plans from `start` to `goal` (world points) on the known map: the configured grid
/// planner on the configuration space of the inflation radius (with the fallback
/// ladder of smaller radii), smoothing, key points. `field` must be the known map's
/// DistanceField (exact at least below the inflation radius).
/// Returns found = false when no radius of the ladder gives a path (or when the
/// start or goal lies in a known obstacle or off the map).
GlobalPlan plan_global(const GridMap& known, const DistanceField& field, Vec2 start, Vec2 goal,
                       const RobotModel& robot, const FusionOptions& opt);
/// The same with a caller's pipeline (pipeline/plan_pipeline.hpp), kept across
/// re-plans: its search workspace and configuration-space storage are reused, `field`
/// is read in place (bound to `known` for this call), and "no path" or an endpoint
/// too close for a radius of the ladder is a result, never an exception.
GlobalPlan plan_global(PlanPipeline& pipeline, const GridMap& known, const DistanceField& field, Vec2 start,
                       Vec2 goal, const RobotModel& robot, const FusionOptions& opt);

}  // namespace chargenav
