#pragma once
/// From lidar returns to the DWA's moving obstacles (docs/perception.md, "From scans to
/// obstacles"; docs/dwa.md, "Uncertain obstacles"): the controller's side of perception.
///
/// Per scan, through the robot's *estimated* pose:
///   1. the returns the known map does not explain (perception/clustering.hpp) are
///      clustered into detections (positions only, time-stamped);
///   2. the multi-object tracker (perception/tracker.hpp) associates them with its tracks
///      and estimates each track's velocity and covariance;
///   3. each beam whose return belongs to a track that moves, or whose motion is not yet
///      known (a tentative track), is flagged not to be marked into the static map;
///   4. every track becomes a predicted, growing obstacle for the DWA (track_obstacle()).
#include <cstdint>
#include <span>
#include <vector>

#include "chargenav/core/options.hpp"
#include "chargenav/grid/fields.hpp"
#include "chargenav/grid/grid_map.hpp"
#include "chargenav/local/obstacles.hpp"
#include "chargenav/perception/clustering.hpp"
#include "chargenav/perception/scan.hpp"
#include "chargenav/perception/tracker.hpp"
#include "chargenav/fusion/sensing.hpp"

namespace chargenav {

/// How a track becomes an obstacle for the DWA (docs/dwa.md, "Uncertain obstacles").
/// With sigma_p = sqrt(lambda_max(P_pos)) and sigma_v = sqrt(lambda_max(P_vel)) of the
/// track's covariance, the obstacle is a disc of radius r + k sigma_p (r: the track's
/// smoothed cluster radius plus size_margin_m, at least min_size_m) that grows by
/// k sigma_v per second of prediction: the standard deviation of u . (e_p + t e_v)
/// along any direction u is at most sigma_p + t sigma_v, so the grown disc holds the
/// k-sigma region of the obstacle's position at every rollout time.
struct UncertaintyOptions {
  double k_sigma = 2.0;  ///< how many standard deviations the obstacle claims
  /// A track whose sigma_v exceeds this (m/s), or that is not yet confirmed, is
  /// predicted standing (velocity 0) with its growth capped at untrusted_growth_mps.
  double trust_velocity_sigma_mps = 0.4;
  double untrusted_growth_mps = 0.15;
  /// Cap of any growth (m/s). NB: the k-sigma region of a track whose velocity is known
  /// to 0.4 m/s grows by 0.8 m/s, 1.6 m over the DWA's 2 s horizon: that bound is true
  /// but claims every trajectory, and the robot stood in the obstacles' lanes unable to
  /// choose (paper_moving under realistic: 41/50 with a 1 m/s cap, 46-48/50 with 0.2-0.25).
  double max_growth_mps = 0.25;
  double min_size_m = 0.15;     ///< smallest radius of a tracked obstacle (m)
  /// Added to the cluster radius: a lidar sees one side of a shape, so the cluster is
  /// smaller than the obstacle (m).
  double size_margin_m = 0.1;
  /// Speed (m/s) above which a confirmed track counts as moving: its returns are not
  /// marked into the static map.
  double moving_speed_mps = 0.2;
  void validate() const;
};

/// The obstacle of a track predicted to time t (see UncertaintyOptions).
MovingObstacle track_obstacle(const Track& track, const TrackPrediction& at, const UncertaintyOptions& opt) noexcept;
/// sqrt of the largest eigenvalue of a row-major symmetric 2x2 matrix.
double max_sigma(const std::array<double, 4>& cov) noexcept;

struct ObstacleTrackingOptions {
  ClusterOptions cluster{};
  TrackerOptions tracker{};
  UncertaintyOptions uncertainty{};
  /// A return within this distance (m) of a known obstacle cell is explained by the map.
  double explained_tolerance_m = 0.15;
  /// A scan's mark explains the returns near it once it is this old (s): younger
  /// marks may be something moving that no track explains yet (KnownMap::explains).
  /// 0: every mark explains at once (before 0.13). NB: then an obstacle whose first
  /// returns were marked (too few for a cluster far away, or before a track was born)
  /// explained its own next returns: no track was ever made, its marks trailed it as it
  /// walked, and the DWA saw a static blob that closed in on the robot (smoothers_world
  /// under the lidar: 8 of 50 seeds hit a walker that was never tracked). With an age a
  /// walker is tracked; an unknown box is tracked standing, its returns are marked, and
  /// once the marks are old it is the map's.
  double explain_mark_age_s = 1.0;
  /// A return within this distance (m) of an old enough scan mark is explained by it
  /// (the starting map's cells explain within explained_tolerance_m). NB: an object
  /// slower than this over explain_mark_age_s is explained by its own marks and leaves a
  /// trail; with the 0.15 m of the static map (before 0.15), everything below 0.15 m/s did.
  double explained_mark_tolerance_m = 0.05;
  /// A return within a track's radius plus this (m) belongs to it (step 3).
  double association_margin_m = 0.2;
  /// Tracks own the marks their returns leave (step 4; with a KnownMap, process()'s
  /// overload for explain_mark_age_s > 0): a confirmed track's returns are
  /// explained by the starting map only, never by scan marks, and the marks it left are
  /// cleared once it is farther than its radius + association_margin_m + a cell from
  /// them. NB: without it (before 0.15) an object creeping slower than moving_speed_mps
  /// was "standing", its returns were marked, the marks explained its next returns
  /// within a second (explain_mark_age_s), the track starved, and the object drew a
  /// trail of marks behind it that its own body hid from the beams that would clear it:
  /// on map_circular the 0.1 m robots walled the robot in an aisle.
  bool tracks_own_marks = true;
  /// How the scan marks and clears the known map (KnownMap::integrate_scan).
  ScanMarkingOptions marking{};
  /// With scans, the known map's fields are kept exact only below this distance (m;
  /// KnownMap::lower_exact_below): above the DWA's 1.5 m clearance cap and the
  /// planner's inflation radii, so each scan's local updates stay small.
  double field_exact_below_m = 2.0;
  void validate() const;
};

/// A rigid transform of the plane: p -> R(theta) p + t (here: from the odometry frame,
/// in which tracks live, to the map frame, in which the controller plans).
struct Frame2 {
  double c = 1.0, s = 0.0;  ///< cos, sin of the rotation
  Vec2 t{};
  /// The transform that takes the pose `from` (in its frame) onto `to` (in the other):
  /// to = T(from). NB: the identity when the two poses are equal.
  static Frame2 between(const Pose2& from, const Pose2& to) noexcept;
  Vec2 apply(Vec2 p) const noexcept { return Vec2{c * p.x - s * p.y + t.x, s * p.x + c * p.y + t.y}; }
  Vec2 rotate(Vec2 v) const noexcept { return Vec2{c * v.x - s * v.y, s * v.x + c * v.y}; }
  Frame2 inverse() const noexcept;
  bool identity() const noexcept { return c == 1.0 && s == 0.0 && t == Vec2{}; }
};

/// The declared options (the override block's `fusion.tracking.*`, docs/scenarios.md):
/// `tracker.*`, `cluster.*`, `uncertainty.*`, `marking.*` and the pipeline's own.
const OptionSet<ObstacleTrackingOptions>& tracking_option_set();

/// The perception pipeline of the file comment. Reuses its buffers: no allocation once
/// warmed up, for scans of the same size.
class ObstacleTracking {
 public:
  explicit ObstacleTracking(const ObstacleTrackingOptions& opt = {});
  const ObstacleTrackingOptions& options() const noexcept { return opt_; }

  /// Steps 1-3 for one scan taken at `pose` (the estimate), against the known map
  /// `known` and its field (exact below at least explained_tolerance_m + a cell).
  /// `odom`: the robot's pose in its odometry frame at the scan (smooth, drifting: a
  /// robot's wheel odometry), when it differs from `pose` (map frame: localisation,
  /// which jitters). Tracks then live in the odometry frame, as Nav2's do, so the
  /// localisation's jitter does not enter their velocities; obstacles() brings them
  /// into the map frame through the latest set_frame().
  void process(const LaserScan& scan, const Pose2& pose, const GridMap& known, const DistanceField& field,
               const Pose2* odom = nullptr);
  /// Steps 1-3 with the returns explained by `known` itself (KnownMap::explains with
  /// explained_tolerance_m and explain_mark_age_s at the scan's stamp).
  void process(const LaserScan& scan, const Pose2& pose, const KnownMap& known, const Pose2* odom = nullptr);
  /// The transform from the odometry frame to the map frame for this cycle (the same
  /// robot at `odom` there and at `pose` here).
  void set_frame(const Pose2& pose, const Pose2& odom) noexcept { map_from_odom_ = Frame2::between(odom, pose); }
  /// Step 2 alone, for detections made elsewhere (a robot's own clustering).
  void process(double stamp, std::span<const Detection> detections);
  /// Per beam of the last scan: 1 = do not mark (a moving or tentative track's return).
  std::span<const std::uint8_t> no_mark() const noexcept { return no_mark_; }
  /// Step 4: every track as an obstacle predicted to time t (>= the last stamp).
  std::span<const MovingObstacle> obstacles(double t);
  const MultiObjectTracker& tracker() const noexcept { return tracker_; }
  /// The last scan's detections.
  std::span<const Detection> detections() const noexcept { return detections_; }
  /// The last scan's returns (world frame, through the pose given).
  std::span<const ScanPoint> returns() const noexcept { return points_; }
  /// True when the track moves, or its motion is not known yet (step 3).
  bool moving_or_unknown(const Track& t) const noexcept;
  /// Step 4: the marked cells the last scan's tracks left behind, to be cleared from the
  /// known map before this scan is integrated (empty unless tracks_own_marks).
  std::span<const Cell> released_marks() const noexcept { return released_; }

 private:
  /// Steps 1 (clustering of unexplained_) to 4 for one scan, the frame already set;
  /// step 4 (marks owned) only with `mark_grid`, the KnownMap's planning grid.
  void track_(const LaserScan& scan, const GridMap* mark_grid);
  /// Step 4: releases the marks live tracks left behind, and owns this scan's marks.
  void own_marks_(const GridMap& grid);
  /// The confirmed tracks' positions (map frame) predicted to `stamp`, with their gates.
  void predict_gates_(double stamp);
  bool in_gate_(Vec2 p) const noexcept;

  ObstacleTrackingOptions opt_;
  MultiObjectTracker tracker_;
  std::vector<ScanPoint> points_, unexplained_;
  std::vector<Detection> detections_;
  std::vector<std::uint8_t> no_mark_;
  struct Gate {
    Vec2 centre;
    double radius;
  };
  std::vector<Gate> gates_;
  std::vector<int> owner_;          ///< per padded cell of the grid: the owning track's id, -1: none
  int owner_w_ = 0, owner_h_ = 0;   ///< the grid owner_ is for
  std::vector<Cell> owned_, released_;
  std::vector<MovingObstacle> obstacles_;
  Frame2 map_from_odom_{};
};

}  // namespace chargenav
