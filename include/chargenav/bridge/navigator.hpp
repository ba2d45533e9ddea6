#pragma once
/// The navigation node's logic without a middleware (docs/ros.md): what move_base does
/// for a ROS robot, over a FusedController (docs/embedding.md). The ROS 1 node
/// (ros1/chargenav_ros1_node.cpp) only copies messages into these calls and the
/// results out; a ROS 2 node would do the same.
///
///   Navigator nav(options);                         // navigator_option_set(): the parameters
///   nav.set_map(grid_from_message(msg));            // /map (or a map file): taken on the next plan
///   nav.begin_goal(t, goal, pose, scan);            // move_base goal: preempts the old one
///   every control period:
///     NavigatorCycle c = nav.cycle(t, pose, twist, scan_or_null, odom_or_null);
///     publish(c.command);                           // zero unless a goal is active
///     if (c.ended) report(nav.goal_state(), nav.goal_message());
///
/// A goal is rejected (ABORTED, with the reason) when it is off the map or in an
/// obstacle or unknown space of the map; aborted when no path is found, when the recovery
/// gives up, or at the time limit; succeeded when the pose is within the goal tolerance;
/// preempted by a new goal or a cancel (the command is zero from that cycle on).
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "chargenav/bridge/goal_state.hpp"
#include "chargenav/bridge/messages.hpp"
#include "chargenav/core/options.hpp"
#include "chargenav/fusion/fused_controller.hpp"
#include "chargenav/fusion/fusion.hpp"
#include "chargenav/robot/robot_model.hpp"

namespace chargenav {

/// The node's fusion options of a preset: fusion_preset(p, control_period_s) with
/// `fusion.replan.mode` background (ReplanMode): a robot's control cycle never waits
/// for a global plan (docs/ros.md; docs/performance.md, BM_ReplanCycle). The parameter
/// `~fusion/replan/mode` sets another (next_cycle: reproducible from a bag).
FusionOptions navigator_fusion_preset(Preset p, double control_period_s);

/// The navigation node's options: its parameters, by the declared names of
/// navigator_option_set() (the scenario files' names: `global.*`, `dwa.*`, `fusion.*`,
/// `robot.*`, and the node's own below).
struct NavigatorOptions {
  /// The preset the fusion options start from (a selector: set first).
  Preset preset = Preset::improved;
  /// The fused planner's options (a scenario's `overrides` block: `global.*`, `smoothing.*`,
  /// `dwa.*`, `fusion.*`); the node's defaults (navigator_fusion_preset()).
  FusionOptions fusion = navigator_fusion_preset(Preset::improved, 0.1);
  /// The robot (a scenario's `robot` block).
  RobotModel robot = default_mecanum_robot();
  /// > 0: the robot is a disc of this radius (m), a shortcut for robot.footprint.shape
  /// circle with radius_m. 0: robot.footprint as given.
  double robot_radius_m = 0.0;
  /// The period of the control loop (s): the node's timer, and the controller's.
  double control_period_s = 0.1;
  /// Success: the pose within this distance of the goal (m) ...
  double goal_tolerance_m = 0.3;
  /// ... and, with goal_heading, the heading within this (rad; the parameter is in deg) ...
  bool goal_heading = false;
  double goal_heading_tolerance_rad = 10.0 * 3.14159265358979323846 / 180.0;
  /// ... and the measured linear speed at most this (m/s), as Nav2's stopped goal
  /// checker: a robot (unlike run_episode, which ends the episode there) has to brake,
  /// and one declared arrived at speed stops beyond the tolerance. 0: no condition.
  double goal_stopped_speed_mps = 0.1;
  /// A goal not reached after this long (s) is aborted; 0: no limit.
  double time_limit_s = 0.0;
  /// How /map's occupancy values become blocked and free cells.
  GridConversionOptions grid{};

  /// The robot with robot_radius_m applied.
  RobotModel effective_robot() const;
  /// The fusion options with the control period copied into the DWA's.
  FusionOptions effective_fusion() const;
  /// Throws InvalidInput naming the field.
  void validate() const;
};

/// The declared options of NavigatorOptions (core/options.hpp): `preset`, every name of
/// fusion_option_set() (the scenario's `overrides` names), `robot.*` (robot_option_set()),
/// and control_period_s, goal_tolerance_m, goal_heading, goal_heading_tolerance_deg,
/// goal_stopped_speed_mps, time_limit_s, robot_radius_m, grid.occupied_thresh,
/// grid.free_thresh, grid.unknown.
const OptionSet<NavigatorOptions>& navigator_option_set();

/// Applies `NAME = text` settings to `o` through the declared options, as
/// `simulate --set NAME=VALUE` and a scenario's overrides do: each text parsed by its
/// option's declaration (OptionSpec::parse), then OptionSet::apply (selectors first,
/// every value checked). A name that is not declared, or a bad value, throws InvalidInput
/// naming it ("dwa.weights.alpah: expected a declared option, got an unknown name").
void apply_navigator_settings(NavigatorOptions& o, const std::vector<std::pair<std::string, std::string>>& settings);

/// What one control cycle did.
struct NavigatorCycle {
  Twist2 command{};           ///< body twist to send now (zero without an active goal)
  bool active = false;        ///< a goal is being driven to
  bool ended = false;         ///< the goal ended in this cycle (goal_state() says how)
  bool replanned = false;     ///< a global plan was made in this cycle (plan() is new)
  std::optional<ControlStep> step;  ///< the controller's step, when it ran
};

class Navigator {
 public:
  /// Validates the options (InvalidInput naming the field).
  explicit Navigator(NavigatorOptions options);
  const NavigatorOptions& options() const noexcept { return opt_; }

  /// A new map (and its unknown cells: one byte per cell or empty), taken at the next
  /// plan: at once when a goal is active (the controller is rebuilt on it and re-plans
  /// from the current pose in the next cycle), else by the next goal.
  void set_map(GridMap grid, std::vector<std::uint8_t> unknown = {});
  bool has_map() const noexcept { return map_.has_value() || pending_.has_value(); }
  /// The map plans are made on (after the pending one was taken); null before any map.
  const LoadedMap* map() const noexcept { return map_ ? &*map_ : nullptr; }

  /// A new goal at time t with the robot at `pose` (map frame): preempts the active goal
  /// (goal_state() is then PREEMPTED until this call's outcome replaces it: the caller
  /// reports the old goal first when `preempted_previous` is set), checks the goal
  /// against the map and plans. Returns the new goal's state: ACTIVE, or ABORTED with
  /// goal_message() saying why (off the map, in an obstacle, no map yet, no path).
  GoalState begin_goal(double t, const Pose2& goal, const Pose2& pose, const LaserScan* scan = nullptr,
                       bool* preempted_previous = nullptr);
  /// Cancels the active goal (PREEMPTED); false when there was none.
  bool cancel();
  /// One control cycle (see the file comment). `scan`: a scan new since the last cycle
  /// (null: none); `odom_pose`: the pose in the odom frame (null: the frames are one);
  /// `scan_pose`, `scan_odom_pose`: the poses when the scan was taken, when they differ
  /// from `pose` and `odom_pose` (a scan a few milliseconds old): the controller's step
  /// then works from them (the scan is integrated through the pose it was taken at),
  /// while the goal is checked at `pose`.
  /// NB: a ROS odom frame starts wherever the robot was switched on, rotated against the
  /// map, while the controller's smoothed correction (FusionOptions::pose_smoothing_s) is a
  /// position and heading offset that assumes an odometry frame aligned with the map. So
  /// the odom pose is first brought into the map frame through map <- odom as it was at the
  /// goal's first cycle (an anchor, reset per goal and per new map): what remains is the
  /// localisation's correction since then, small, as the controller expects.
  NavigatorCycle cycle(double t, const Pose2& pose, const Twist2& twist, const LaserScan* scan = nullptr,
                       const Pose2* odom_pose = nullptr, const Pose2* scan_pose = nullptr,
                       const Pose2* scan_odom_pose = nullptr);

  GoalState goal_state() const noexcept { return goal_.state(); }
  bool goal_active() const noexcept { return goal_.state() == GoalState::active; }
  /// Why the goal was aborted, or how it ended ("reached the goal ...").
  const std::string& goal_message() const noexcept { return message_; }
  /// "goal 3 (13.200, 5.700): SUCCEEDED after 21.3 s, 2 plans: reached the goal (0.08 m)".
  std::string status_line() const;
  /// Goals begun so far (the current one's number).
  int goal_count() const noexcept { return goals_; }
  const Pose2& goal_pose() const noexcept { return goal_pose_; }
  /// The controller of the current goal (null before the first accepted goal).
  const FusedController* controller() const noexcept { return ctl_.get(); }
  /// Plans made for the current goal.
  int plans() const noexcept { return plans_; }
  /// The controller's tracks live in the anchored odom frame (an odom pose was given):
  /// the map frame to within the localisation's correction since the goal's first cycle.
  bool tracks_in_odom() const noexcept { return tracks_in_odom_; }

 private:
  /// Takes the pending map and builds the controller for the current goal.
  void build_controller_();
  /// Ends the active goal as aborted with `why`.
  void abort_(double t, std::string why);
  /// Plans from `pose` (start()); aborts the goal when nothing is found.
  bool plan_(double t, const Pose2& pose, const LaserScan* scan, const Pose2* odom_pose);

  NavigatorOptions opt_;
  RobotModel robot_;
  FusionOptions fusion_;
  std::optional<LoadedMap> map_, pending_;
  GoalStateMachine goal_;
  std::string message_;
  Pose2 goal_pose_{};
  int goals_ = 0;
  int plans_ = 0;
  double goal_t0_ = 0.0, goal_t_end_ = 0.0;
  bool rebuild_ = false;  ///< a new map arrived during the active goal
  bool tracks_in_odom_ = false;
  /// map <- odom at the goal's first cycle with an odom pose (see cycle()).
  std::optional<Pose2> odom_anchor_;
  std::unique_ptr<FusedController> ctl_;
};

}  // namespace chargenav
