#pragma once
/// The final approach to a goal pose (docs/dwa.md, "Final approach"), modelled on
/// Nav2's goal checker and its "rotate to goal" behaviour: the DWA brings the robot
/// near the goal; then
///   - a holonomic base translates straight toward the goal position
///     (straight_line_twist: the fastest twist along the line that can still stop at
///     the goal, within the velocity, acceleration and wheel-speed limits), and a
///     differential drive keeps using the DWA until it is within the position tolerance;
///   - both rotate in place to the goal heading (rotate_in_place_twist).
/// Every such twist is checked with the DWA's own footprint and admissibility test
/// (DwaPlanner::check) before it is used; the caller falls back to the DWA's choice
/// when it is not admissible.
#include "chargenav/core/geometry.hpp"
#include "chargenav/core/options.hpp"
#include "chargenav/robot/robot_model.hpp"

namespace chargenav {

/// When the final approach takes over from the DWA.
struct GoalApproachOptions {
  bool enabled = true;
  /// Holonomic bases translate straight to the goal when it is this close (m) and the
  /// straight twist is admissible. 0 = never (the DWA drives until the position is
  /// within tolerance, as for a differential drive).
  double distance_m = 1.0;
  /// The translation phase ends (and the rotation starts) when the centre is within
  /// this share of the position tolerance of the goal (holonomic). In (0, 1].
  double settle_share = 0.5;
  /// Throws InvalidInput naming the field.
  void validate() const;
};

/// The declared options of GoalApproachOptions (the scenario files' `fusion.approach`).
const OptionSet<GoalApproachOptions>& goal_approach_option_set();

/// A body twist that moves the robot along the straight line from `pose` toward
/// `goal` (world point), wz = 0: speed s = min(the largest speed along the line
/// within the body and wheel-speed limits, sqrt(2 a d) (it can still stop at the goal
/// with a = the deceleration the per-axis limits allow along the line), d / T (no
/// overshoot within one period)), then moved toward from `current` within the
/// dynamic window (the change scaled as a whole to a_i T per axis, so from rest it
/// starts exactly along the line) and scaled down if needed to stay feasible.
/// For a differential drive the line is only followed when it lies ahead
/// (vy is 0): the result is then (s, 0, 0) projected onto the body x axis.
Twist2 straight_line_twist(const RobotModel& robot, const Pose2& pose, const Twist2& current, Vec2 goal,
                           double control_period_s) noexcept;

/// An in-place rotation toward heading `goal_theta`: wz = sign(e) min(wz_max,
/// sqrt(2 awz |e|), |e| / T) (e = wrap(goal_theta - theta)), vx = vy = 0, moved toward
/// from `current` within the dynamic window and clamped to the wheel-speed limit.
Twist2 rotate_in_place_twist(const RobotModel& robot, const Pose2& pose, const Twist2& current, double goal_theta,
                             double control_period_s) noexcept;

}  // namespace chargenav
