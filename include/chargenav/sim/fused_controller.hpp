#pragma once
/// The fused planner as a controller a robot's loop calls (SPEC section 4; paper
/// section 4; docs/simulation.md, "Fusion"; docs/embedding.md).
///
/// Nav2's split: a planner called per plan (plan_global(), fusion.hpp) and a controller
/// called per control cycle. A FusedController owns everything the fusion keeps between
/// cycles: the robot's known map (and its DWA copy), the global plan, its GlobalPath and
/// key points, the progress along it, the re-plan triggers' state and the final
/// approach's state. The caller owns time, the pose estimate and the actuators:
///
///   FusedController ctl(robot, options, known_map, goal);
///   if (!ctl.start(0.0, pose, perception)) ...;          // initial plan
///   for (;;) {                                            // every control period
///     if (ctl.goal_reached(pose)) break;
///     const ControlStep s = ctl.step(t, pose, twist, perception);
///     send(s.command);                                    // body twist for one period
///   }
///
/// One step (docs/simulation.md, "The control loop", steps 2-5): the perception's
/// obstacle cells enter the known map; the global path is re-planned when a trigger of
/// ReplanOptions fires; the key point advances (reach radius, or passed along the path);
/// then the final approach (local/goal_approach.hpp) or the DWA gives the command.
/// Nothing reads the wall clock except the reported DWA time, so the same inputs give
/// the same commands. run_episode() (episode.hpp) is a World + this controller + physics.
///
/// Observing: set_observer() attaches a FusedControllerObserver that sees every plan
/// and every step with the DWA's full result (traces, logging, visualisation). Without
/// one, step() runs an instantiation with no observer calls at all.
#include <cstddef>
#include <span>
#include <string_view>

#include "chargenav/core/geometry.hpp"
#include "chargenav/grid/grid_map.hpp"
#include "chargenav/local/dwa.hpp"
#include "chargenav/local/global_path.hpp"
#include "chargenav/local/obstacles.hpp"
#include "chargenav/robot/robot_model.hpp"
#include "chargenav/perception/clustering.hpp"
#include "chargenav/perception/scan.hpp"
#include "chargenav/sim/fusion.hpp"
#include "chargenav/sim/obstacle_tracking.hpp"
#include "chargenav/sim/sensing.hpp"

namespace chargenav {

/// Why a global plan was made.
enum class PlanReason {
  initial,        ///< start()
  blocked,        ///< a newly sensed obstacle lies within the inflation radius of the remaining path
  no_admissible,  ///< ReplanOptions::no_admissible_cycles cycles without an admissible DWA sample
  no_progress,    ///< no progress along the path for ReplanOptions::no_progress_s
};
/// "initial", "blocked", "no_admissible", "no_progress" (the trace's names).
std::string_view to_string(PlanReason r) noexcept;

/// What drove the command of a step.
enum class ControlMode {
  dwa,       ///< the DWA (DwaPlanner::plan)
  approach,  ///< the straight final approach (holonomic robots, clear line to the goal)
  rotate,    ///< rotation in place to the goal heading at the goal position
};
/// "dwa", "approach", "rotate".
std::string_view to_string(ControlMode m) noexcept;

/// The goal of a FusedController and when it counts as reached.
struct ControllerGoal {
  Pose2 pose{};
  /// The heading is a goal condition (within heading_tolerance_rad); otherwise only the
  /// position is (Scenario::goal_heading).
  bool heading = false;
  double tolerance_m = 0.3;  ///< EpisodeOptions::goal_tolerance_m
  double heading_tolerance_rad = 10.0 * 3.14159265358979323846 / 180.0;
  /// Throws InvalidInput naming the field (non-finite pose, non-positive tolerance).
  void validate() const;
};

/// What the robot perceived since the last call.
struct Perception {
  /// Map cells newly observed to be obstacles (any order). Cells already blocked in the
  /// known map are ignored; a cell off the map is an error (InvalidInput).
  std::span<const Cell> obstacle_cells{};
  /// The moving obstacles seen now (world frame: position, velocity, shape), when the
  /// robot knows them exactly (the paper's ideal sensor). A real robot gives `scan` or
  /// `detections` instead and the controller tracks them itself.
  std::span<const MovingObstacle> moving{};
  /// A lidar scan taken at the pose given to step() (the estimate; its stamp is the
  /// scan's time): its returns mark and clear the known map and its unexplained
  /// returns are clustered and tracked (sim/obstacle_tracking.hpp). Null: none this cycle.
  const LaserScan* scan = nullptr;
  /// Detections made elsewhere (cluster centroids, positions only) at time
  /// `detections_stamp`, tracked like a scan's.
  std::span<const Detection> detections{};
  double detections_stamp = 0.0;
};

/// The result of one control step.
struct ControlStep {
  Twist2 command{};  ///< body twist to apply for the next control period
  ControlMode mode = ControlMode::dwa;
  DwaStatus dwa_status = DwaStatus::ok;  ///< of the command (ok: admissible)
  /// This step re-planned the global path (reason: replan_reason); replan_found: the
  /// new path replaced the old one (otherwise the old one is kept).
  bool replanned = false;
  PlanReason replan_reason = PlanReason::initial;
  bool replan_found = false;
  int new_obstacle_cells = 0;  ///< cells of the perception that entered the known map
  std::size_t key_index = 0;   ///< the key point tracked (index into plan().key_points)
  Vec2 target{};               ///< that key point
  double path_s = 0.0;         ///< the pose's projection on the global path (arc length, m)
  double heading_weight = 0.0; ///< the DWA's alpha (or alpha(d)) this step
  double dwa_time_s = 0.0;     ///< wall time of the approach checks and the DWA (the only clock read)
};

/// Sees what a FusedController does (traces, logs). Every hook has an empty default.
class FusedControllerObserver {
 public:
  virtual ~FusedControllerObserver() = default;
  /// After every global plan (the initial one and every re-plan), found or not. `t`: the
  /// time passed to start() or step().
  virtual void on_plan(double /*t*/, PlanReason /*reason*/, const GlobalPlan& /*plan*/) {}
  /// After every step: its inputs, its result and the DWA's full result for the command
  /// (candidates and rollouts; valid until the next step).
  virtual void on_step(double /*t*/, const Pose2& /*pose*/, const Twist2& /*twist*/, const ControlStep& /*step*/,
                       const DwaResult& /*dwa*/) {}
};

/// The fused planner's per-cycle controller (see the file comment).
class FusedController {
 public:
  /// `options.dwa.control_period_s` is the control period the caller runs step() at.
  /// `known`: the map the robot knows at the start; its DWA copy is `dwa_factor` times
  /// finer (dwa_map_factor(), 1 = the map itself) and its fields are updated as
  /// obstacles are perceived (KnownMap). Validates the options and the goal; throws
  /// InvalidInput.
  FusedController(const RobotModel& robot, const FusionOptions& options, GridMap known, const ControllerGoal& goal,
                  int dwa_factor = 1);
  FusedController(const FusedController&) = delete;
  FusedController& operator=(const FusedController&) = delete;

  /// Takes `perception` into the known map and plans from `pose` (PlanReason::initial);
  /// resets the key point, the progress and the re-plan state. Returns plan().found. May
  /// be called again (e.g. after a failed plan, or for a new goal with set_goal()).
  bool start(double t, const Pose2& pose, const Perception& perception = {});
  /// One control cycle at time `t` (s, non-decreasing), the robot at `pose` with body
  /// twist `twist`. Requires a found plan (start() returned true): std::logic_error
  /// otherwise. Does not check the goal: call goal_reached() first.
  ControlStep step(double t, const Pose2& pose, const Twist2& twist, const Perception& perception = {});

  /// The position (and, when ControllerGoal::heading, the heading) is within tolerance.
  bool goal_reached(const Pose2& pose) const noexcept;
  /// |wrap(pose.theta - goal.theta)|.
  double heading_error(const Pose2& pose) const noexcept;
  /// A new goal; call start() before the next step().
  void set_goal(const ControllerGoal& goal);

  /// Attaches (or, with nullptr, detaches) an observer; it must outlive its use.
  void set_observer(FusedControllerObserver* observer) noexcept { observer_ = observer; }

  const GlobalPlan& plan() const noexcept { return plan_; }
  bool has_plan() const noexcept { return plan_.found; }
  const GlobalPath& path() const noexcept { return path_; }
  const KnownMap& known_map() const noexcept { return map_; }
  const ControllerGoal& goal() const noexcept { return goal_; }
  const FusionOptions& options() const noexcept { return opt_; }
  const RobotModel& robot() const noexcept { return robot_; }
  double inflation_radius_m() const noexcept { return inflation_m_; }
  /// The key-point reach radius in use (FusionOptions::reach_radius_m, or the automatic one).
  double reach_radius_m() const noexcept { return reach_m_; }
  std::size_t key_index() const noexcept { return key_; }

 private:
  template <class Observer>
  bool start_(double t, const Pose2& pose, const Perception& p, Observer& obs);
  template <class Observer>
  ControlStep step_(double t, const Pose2& pose, const Twist2& twist, const Perception& p, Observer& obs);
  /// The perception's obstacle cells into the known map; returns the cells that were new.
  std::span<const Cell> perceive_(const Perception& p, const Pose2& pose);
  /// The moving obstacles the DWA sees at time t: the perception's exact ones, and
  /// (once a scan or detections were given) every track, predicted and grown.
  std::span<const MovingObstacle> moving_(double t, const Perception& p);

  RobotModel robot_;
  FusionOptions opt_;
  ControllerGoal goal_;
  KnownMap map_;
  DwaPlanner dwa_;
  double inflation_m_ = 0.0;
  double reach_m_ = 0.0;
  FusedControllerObserver* observer_ = nullptr;

  GlobalPlan plan_;
  GlobalPath path_;
  std::size_t key_ = 0;
  double path_s_ = 0.0, best_s_ = 0.0, t_best_s_ = 0.0;
  int no_adm_streak_ = 0;
  double last_replan_ = 0.0;
  bool rotating_ = false;
  ObstacleTracking tracking_;
  bool tracking_on_ = false;  ///< a scan or detections were given once
  std::vector<MovingObstacle> moving_buf_;

 public:
  /// The tracker and its last scan (observers, traces).
  const ObstacleTracking& tracking() const noexcept { return tracking_; }
  bool tracking_on() const noexcept { return tracking_on_; }
};

}  // namespace chargenav
