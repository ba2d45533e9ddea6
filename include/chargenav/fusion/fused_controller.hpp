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
///   FusedController ctl(robot, options, known_map, goal, {.control_period_s = 0.1});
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
/// Recovery (recovery.hpp, FusionOptions::recovery; off by default): when the robot gets
/// stuck the controller runs clear, back up, rotate and a re-plan with the stuck passage
/// blocked in the planner's copy of the map (ControlMode::recovery), and gives up after
/// RecoveryOptions::max_attempts sequences (ControlStep::recovery_gave_up).
///
/// Re-planning off the cycle (ReplanOptions::mode, fusion.hpp ReplanMode): with
/// next_cycle or background a triggered re-plan runs on the controller's worker thread
/// from a snapshot of the known map and the pose; the step returns a command on the
/// current path at once (ControlStep::replan_started) and a later step adopts the new
/// path (ControlStep::replanned): next_cycle the very next one (it waits for the plan),
/// background the first one that finds it done. The plan starts where the robot was at
/// the trigger; the adopting step finds the robot's projection on it as far along as the
/// robot may have come. The first plan (start()) and the recovery's replan action stay
/// inside the call; they (and set_plan(), set_goal(), set_global_planner()) first wait
/// for a running re-plan and drop it. The thread is started by the first off-cycle
/// re-plan (none in sync mode) and joined by the destructor.
///
/// Observing: set_observer() attaches a FusedControllerObserver that sees every plan
/// and every step with the DWA's full result (traces, logging, visualisation). Without
/// one, step() runs an instantiation with no observer calls at all.
#include <cstddef>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "chargenav/core/geometry.hpp"
#include "chargenav/grid/grid_map.hpp"
#include "chargenav/local/dwa.hpp"
#include "chargenav/local/global_path.hpp"
#include "chargenav/local/obstacles.hpp"
#include "chargenav/robot/robot_model.hpp"
#include "chargenav/perception/clustering.hpp"
#include "chargenav/perception/scan.hpp"
#include "chargenav/pipeline/plan_pipeline.hpp"
#include "chargenav/fusion/checkers.hpp"
#include "chargenav/fusion/fusion.hpp"
#include "chargenav/fusion/global_planner.hpp"
#include "chargenav/fusion/obstacle_tracking.hpp"
#include "chargenav/perception/scan_matcher.hpp"
#include "chargenav/fusion/recovery.hpp"
#include "chargenav/fusion/sensing.hpp"

namespace chargenav {

namespace detail {
class ReplanWorker;  // fusion/replan_worker.hpp
}

/// Why a global plan was made.
enum class PlanReason {
  initial,        ///< start()
  blocked,        ///< a newly sensed obstacle lies within the inflation radius of the remaining path
  no_admissible,  ///< ReplanOptions::no_admissible_cycles cycles without an admissible DWA sample
  no_progress,    ///< no progress along the path for ReplanOptions::no_progress_s
  recovery,       ///< the recovery's replan action (RecoveryAction::replan)
};
/// "initial", "blocked", "no_admissible", "no_progress", "recovery" (the trace's names).
std::string_view to_string(PlanReason r) noexcept;

/// What drove the command of a step.
enum class ControlMode {
  dwa,       ///< the DWA (DwaPlanner::plan)
  approach,  ///< the straight final approach (holonomic robots, clear line to the goal)
  rotate,    ///< rotation in place to the goal heading at the goal position
  recovery,  ///< a recovery action (ControlStep::recovery_action; recovery.hpp)
};
/// "dwa", "approach", "rotate", "recovery".
std::string_view to_string(ControlMode m) noexcept;

/// What a FusedController needs besides the robot, the options, the map and the goal,
/// stated once here (run_episode() passes the episode's; a robot passes its loop's).
struct ControllerSetup {
  /// Required: the period (s) the caller runs step() at. The controller copies it into
  /// its DWA's options (the dynamic window and the hold of a command); NaN = missing.
  double control_period_s = std::numeric_limits<double>::quiet_NaN();
  /// How many times finer the DWA's copy of the known map is; 0 (the default) derives
  /// it as dwa_map_factor(known, dwa_map) (20 on paper_moving's 1 m map), 1 = the map itself.
  int dwa_factor = 0;
  DwaMapOptions dwa_map{};
  /// Throws InvalidInput naming the field (a missing or non-positive period, a negative factor).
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
  /// returns are clustered and tracked (fusion/obstacle_tracking.hpp). Null: none this cycle.
  const LaserScan* scan = nullptr;
  /// Detections made elsewhere (cluster centroids, positions only) at time
  /// `detections_stamp`, tracked like a scan's.
  std::span<const Detection> detections{};
  double detections_stamp = 0.0;
  /// The robot's pose in its odometry frame now (smooth, drifting wheel odometry), when
  /// the pose given to step() is a map-frame estimate that jitters (localisation): the
  /// tracks then live in the odometry frame (ObstacleTracking::process), and the pose
  /// the controller works with is the odometry pose through a smoothed map <- odom
  /// correction (FusionOptions::pose_smoothing_s). Null: the two frames are one.
  const Pose2* odom_pose = nullptr;
};

/// A cell whose scan mark changed (ControlStep::mark_changes).
struct MarkChange {
  Cell cell{};
  bool marked = false;
};

/// The result of one control step.
struct ControlStep {
  Twist2 command{};  ///< body twist to apply for the next control period
  /// The pose the step worked with: the given one after the odometry smoothing
  /// (FusionOptions::pose_smoothing_s) and the scan matching (FusionOptions::localisation).
  Pose2 pose{};
  ControlMode mode = ControlMode::dwa;
  DwaStatus dwa_status = DwaStatus::ok;  ///< of the command (ok: admissible)
  /// This step re-planned the global path (reason: replan_reason); replan_found: the
  /// new path replaced the old one (otherwise the old one is kept).
  bool replanned = false;
  PlanReason replan_reason = PlanReason::initial;
  bool replan_found = false;
  /// This step handed a re-plan (reason: replan_reason) to the worker thread
  /// (ReplanMode::next_cycle, background); the step that adopts it says `replanned`.
  bool replan_started = false;
  int new_obstacle_cells = 0;  ///< cells of the perception that entered the known map
  std::size_t key_index = 0;   ///< the key point tracked (index into plan().key_points)
  Vec2 target{};               ///< that key point
  double path_s = 0.0;         ///< the pose's projection on the global path (arc length, m)
  double heading_weight = 0.0; ///< the DWA's alpha (or alpha(d)) this step
  double dwa_time_s = 0.0;     ///< wall time of the approach checks and the DWA (the only clock read)
  /// The recovery action that chose the command (mode == recovery), else none; and
  /// the trigger of the running (or last) recovery sequence.
  RecoveryAction recovery_action = RecoveryAction::none;
  RecoveryTrigger recovery_trigger = RecoveryTrigger::no_progress;
  bool recovery_began = false;  ///< a recovery sequence (attempt) began this step
  /// Bit (1 << action) for every recovery action that began and ran this step
  /// (FusedControllerObserver::on_recovery sees skipped ones too).
  unsigned recovery_ran = 0;
  /// > 0: the clear action asks the caller's sensor to forget the remembered obstacles
  /// within this radius (m) of the pose and to sense again. NB: the integration point
  /// for a map built from scans; the ideal sensor's known map holds only true
  /// obstacles, so run_episode() has nothing to forget and the action is a no-op there.
  double clear_radius_m = 0.0;
  /// The recovery gave up (RecoveryOptions::max_attempts): the command brakes, and
  /// FusedController::recovery_message() says why. Every later step says so too.
  bool recovery_gave_up = false;
  /// The known map's scan marks that changed since the previous step() returned (the
  /// first step's include start()'s), in order: `marked` true for a cell a scan marked,
  /// false for a mark cleared (by a beam, by a track that moved on, by the recovery's
  /// clear). Replayed from none, they give known_map().scan_marked() after the step: what
  /// the controller believes stands there. Empty for the ideal sensor. Valid until the
  /// next step().
  std::span<const MarkChange> mark_changes{};
  /// The moving obstacles the DWA judged this step, at time t: the perception's exact
  /// ones, or the tracker's predicted discs (fusion/obstacle_tracking.hpp: grown by their
  /// uncertainty; a track known to stand is the map's and is not among them). Valid
  /// until the next step().
  std::span<const MovingObstacle> moving{};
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
  /// When a recovery action begins (ran or skipped) or the recovery gives up, before the
  /// step's on_step (and, for replan, before its on_plan).
  virtual void on_recovery(double /*t*/, const RecoveryEvent& /*event*/) {}
};

/// The fused planner's per-cycle controller (see the file comment).
class FusedController {
 public:
  /// `setup.control_period_s` is the control period the caller runs step() at (it
  /// replaces options.dwa.control_period_s). `known`: the map the robot knows at the
  /// start; its DWA copy is ControllerSetup::dwa_factor times finer (by default derived
  /// from the map, dwa_map_factor()) and its fields are updated as obstacles are
  /// perceived (KnownMap). Validates the setup, the options and the goal; throws
  /// InvalidInput naming the field (e.g. "setup.control_period_s" when it is missing).
  FusedController(const RobotModel& robot, const FusionOptions& options, GridMap known, const ControllerGoal& goal,
                  const ControllerSetup& setup);
  /// NB: neither copyable nor movable: planner_ may point at the member builtin_, which
  /// the worker thread may be calling (hold a controller by std::unique_ptr to move it).
  FusedController(const FusedController&) = delete;
  FusedController& operator=(const FusedController&) = delete;
  /// Joins the worker thread (after a running re-plan returns; its plan is dropped).
  ~FusedController();

  /// Takes `perception` into the known map and plans from `pose` (PlanReason::initial);
  /// resets the key point, the progress and the re-plan state. Returns plan().found. May
  /// be called again (e.g. after a failed plan, or for a new goal with set_goal()).
  bool start(double t, const Pose2& pose, const Perception& perception = {});
  /// One control cycle at time `t` (s, non-decreasing), the robot at `pose` with body
  /// twist `twist`. Requires a found plan (start() returned true): std::logic_error
  /// otherwise. Does not check the goal: call goal_reached() first.
  ControlStep step(double t, const Pose2& pose, const Twist2& twist, const Perception& perception = {});

  /// The position (and, when ControllerGoal::heading, the heading) is within tolerance
  /// (goal_checker()).
  bool goal_reached(const Pose2& pose) const noexcept { return goal_check_.reached(pose); }
  /// |wrap(pose.theta - goal.theta)|.
  double heading_error(const Pose2& pose) const noexcept { return goal_check_.heading_error(pose); }
  const GoalChecker& goal_checker() const noexcept { return goal_check_; }
  /// The progress along the path (arc length; ReplanOptions::progress_min_m and
  /// no_progress_s: the no_progress re-plan trigger).
  const ProgressChecker& progress_checker() const noexcept { return progress_; }
  /// A new goal; call start() before the next step().
  void set_goal(const ControllerGoal& goal);

  /// Plans with `planner` from now on (start(), the re-plan triggers, the recovery's
  /// replan); nullptr: the built-in PipelineGlobalPlanner again. It must outlive its use.
  /// Under next_cycle and background the worker thread calls it (one call at a time);
  /// a running re-plan is waited for and dropped first.
  void set_global_planner(GlobalPlanner* planner);
  /// Tracks `plan`, made elsewhere, from time `t` on, as start() does with its own plan:
  /// resets the key point, the progress and the re-plan and recovery state. A later
  /// re-plan trigger plans with the controller's GlobalPlanner. Throws InvalidInput
  /// when the plan is not found or has fewer than 2 points or no key points
  /// (make_global_plan() makes one from a polyline).
  void set_plan(double t, GlobalPlan plan);

  /// Attaches (or, with nullptr, detaches) an observer; it must outlive its use.
  void set_observer(FusedControllerObserver* observer) noexcept { observer_ = observer; }

  const GlobalPlan& plan() const noexcept { return plan_; }
  bool has_plan() const noexcept { return plan_.found; }
  /// An off-cycle re-plan is running, or done and not yet adopted (ReplanMode).
  bool replan_pending() const;
  const GlobalPath& path() const noexcept { return path_; }
  const KnownMap& known_map() const noexcept { return map_; }
  const ControllerGoal& goal() const noexcept { return goal_; }
  const FusionOptions& options() const noexcept { return opt_; }
  const RobotModel& robot() const noexcept { return robot_; }
  double inflation_radius_m() const noexcept { return inflation_m_; }
  /// The key-point reach radius in use (FusionOptions::reach_radius_m, or the automatic one).
  double reach_radius_m() const noexcept { return reach_m_; }
  std::size_t key_index() const noexcept { return key_; }
  /// The scan matching's correction of the given pose (FusionOptions::localisation):
  /// offsets at the robot (m, m, rad), zero before the first match.
  const Pose2& localisation_correction() const noexcept { return loc_; }
  /// Scans matched (a correction taken) and scans seen, since construction.
  long long localisation_matches() const noexcept { return loc_matches_; }
  long long localisation_scans() const noexcept { return loc_scans_; }

  /// Recovery sequences begun since start() or the last reset of the count.
  int recovery_attempts() const noexcept { return rec_attempts_; }
  /// The running recovery action (none when tracking the path).
  RecoveryAction recovery_action() const noexcept { return rec_action_; }
  /// The last recovery event (action none before the first).
  const RecoveryEvent& last_recovery() const noexcept { return rec_last_; }
  bool recovery_gave_up() const noexcept { return rec_gave_up_; }
  /// Why the recovery gave up (empty before), naming the attempts, the trigger and the last action.
  const std::string& recovery_message() const noexcept { return rec_message_; }
  /// The cells the recovery blocked in the planner's copy of the known map (never in
  /// known_map() itself); every plan after the first replan action reads them.
  std::span<const Cell> recovery_blocks() const noexcept { return rec_blocks_; }

 private:
  template <class Observer>
  bool start_(double t, const Pose2& pose, const Perception& p, Observer& obs);
  /// The tracking, re-plan and recovery state of a new plan_ (start_(), set_plan()).
  void reset_tracking_(double t);
  /// `sensed`: the pose the perception was taken at; `pose`, `twist`: the state the
  /// command will meet (predict_ahead_).
  template <class Observer>
  ControlStep step_(double t, const Pose2& sensed, const Pose2& pose, const Twist2& twist, const Perception& p,
                    Observer& obs);
  struct State {
    Pose2 pose{};
    Twist2 twist{};
  };
  /// The pose and twist after the commands in flight (FusionOptions::command_latency_cycles),
  /// oldest first, under the acceleration limits; the given ones without latency.
  State predict_ahead_(const Pose2& pose, const Twist2& twist) const;
  /// The perception's obstacle cells into the known map; returns the cells that were new.
  std::span<const Cell> perceive_(const Perception& p, const Pose2& pose);
  /// The moving obstacles the DWA sees at time t: the perception's exact ones, and
  /// (once a scan or detections were given) every track, predicted and grown.
  std::span<const MovingObstacle> moving_(double t, const Perception& p);
  /// The global plan from `from` on the known map, with the recovery's blocks when
  /// there are some (and, should they cut every way, without them).
  GlobalPlan plan_from_(Vec2 from);
  /// A re-plan's result into the step and the controller's state (the path when found).
  void adopt_plan_(double t, PlanReason why, GlobalPlan np, ControlStep& out);
  // Off-cycle re-plans (replan_worker.cpp).
  /// Hands a snapshot of the known map, the recovery's blocks and `pose` to the worker.
  void request_replan_(double t, PlanReason why, const Pose2& pose, ControlStep& out);
  /// Adopts the worker's plan when the mode says so (next_cycle: waits for it); true
  /// when adopted. `pose`: where the robot is now (the splice onto the new path).
  bool adopt_replan_(double t, const Pose2& pose, ControlStep& out);
  /// Waits for a running re-plan and drops it (before a plan made inside the call).
  void drop_replan_();
  /// The cells the re-plan triggers look at this step: `revealed`, and in the step that
  /// adopts an off-cycle plan every cell sensed since its snapshot.
  std::span<const Cell> trigger_cells_(std::span<const Cell> revealed, bool adopted);
  /// The DWA context of the current key point and path.
  DwaContext context_(const Pose2& pose, const Twist2& twist, const Perception& p) const;
  /// Runs the recovery actions of this step; true when one of them chose the command
  /// (in `dr`). Advances through skipped and finished actions.
  template <class Observer>
  bool recovery_step_(double t, const Pose2& pose, const Twist2& twist, const Perception& p, Observer& obs,
                      ControlStep& out, DwaResult& dr);
  /// Begins rec_action_ (event, state); false when it is skipped.
  template <class Observer>
  bool begin_action_(double t, const Pose2& pose, const Twist2& twist, const Perception& p, Observer& obs,
                     ControlStep& out);
  /// One cycle of rec_action_; false when it is done (no command).
  bool run_action_(double t, const Pose2& pose, const Twist2& twist, const Perception& p, DwaResult& dr);
  /// The re-plan trigger that fires at t, if any (ReplanOptions; `revealed`: this
  /// step's new obstacle cells).
  std::optional<PlanReason> replan_trigger_(double t, std::span<const Cell> revealed) const;
  /// The pose's projection on the path, the progress (true: this step made some; the
  /// recovery's attempt count) and the key point.
  bool track_progress_(double t, const Pose2& pose);
  /// The final approach: true when it gives the command (in `dr`, out.mode rotate or
  /// approach); false: the DWA decides.
  bool final_approach_(const DwaContext& ctx, const Pose2& pose, const Twist2& twist, ControlStep& out,
                       DwaResult& dr);
  /// back_up: the body direction whose segment ends with the most clearance (rec_dir_,
  /// e.where); false when none is safe and admissible.
  bool choose_back_up_(const DwaContext& ctx, const Pose2& pose, const Twist2& twist, RecoveryEvent& e);
  /// The heading toward the path ahead (the rotate action's target).
  double path_heading_(const Pose2& pose) const;
  /// The footprint discs' clearance at `pose` on the DWA's map (m; the comparison of back_up).
  double footprint_clearance_(const Pose2& pose) const;

  RobotModel robot_;
  FusionOptions opt_;
  ControllerGoal goal_;
  GoalChecker goal_check_;
  KnownMap map_;
  DwaPlanner dwa_;
  double inflation_m_ = 0.0;
  double reach_m_ = 0.0;
  FusedControllerObserver* observer_ = nullptr;

  /// The built-in global planner (its PlanPipeline: workspace and configuration-space
  /// storage kept across re-plans) and the one in use (set_global_planner()).
  PipelineGlobalPlanner builtin_;
  GlobalPlanner* planner_ = &builtin_;
  GlobalPlan plan_;
  GlobalPath path_;
  std::size_t key_ = 0;
  double path_s_ = 0.0;
  ProgressChecker progress_;
  int no_adm_streak_ = 0;
  double last_replan_ = 0.0;
  bool rotating_ = false;

  // Recovery (recovery.hpp).
  RecoveryMonitor rec_monitor_;
  bool rec_pending_ = false;  ///< a trigger fired last step: begin a sequence
  RecoveryTrigger rec_trigger_ = RecoveryTrigger::no_progress;
  RecoveryAction rec_action_ = RecoveryAction::none;
  bool rec_fresh_ = false;    ///< rec_action_ has not begun yet
  double rec_t0_ = 0.0;       ///< when rec_action_ began
  int rec_cycles_ = 0;        ///< cycles rec_action_ has run
  Pose2 rec_pose0_{};         ///< the pose when rec_action_ began
  Vec2 rec_dir_{};            ///< back_up: the body-frame direction
  double rec_theta_ = 0.0;    ///< rotate: the target heading
  int rec_attempts_ = 0;
  double rec_progress_ = 0.0;  ///< progress along the paths since the last sequence began
  bool rec_gave_up_ = false;
  std::string rec_message_;
  RecoveryEvent rec_last_{};
  std::vector<Cell> rec_blocks_;

  ObstacleTracking tracking_;
  bool tracking_on_ = false;  ///< a scan or detections were given once
  std::vector<MovingObstacle> moving_buf_;
  /// The commands computed but not yet at the motors (a ring, command_latency_cycles
  /// long; in_flight_next_ is the oldest, overwritten by this step's command).
  std::vector<Twist2> in_flight_;
  std::size_t in_flight_next_ = 0;
  /// The smoothed correction of the odometry pose into the map frame, taken at the
  /// robot (position and heading offsets), and when it was last updated (smooth_pose_).
  Pose2 corr_{};
  double corr_t_ = 0.0;
  bool corr_set_ = false;
  /// The pose the controller works with: `pose` itself, or, with Perception::odom_pose
  /// and FusionOptions::pose_smoothing_s > 0, the odometry pose through the smoothed
  /// correction (a robot's map -> odom transform).
  Pose2 smooth_pose_(double t, const Pose2& pose, const Perception& p);
  /// Scan matching (FusionOptions::localisation, src/fusion/localisation.cpp): the
  /// correction loc_ (position and heading offsets at the robot, like corr_) learnt from
  /// the scans is applied to `pose`; a scan then refines it by `gain` of its match.
  Pose2 localise_(const Pose2& pose, const Perception& p);
  ScanMatcher matcher_;  ///< built from the static map at the first scan
  Pose2 loc_{};
  long long loc_matches_ = 0, loc_scans_ = 0;
  std::vector<ExclusionDisc> loc_exclude_;
  std::vector<MarkChange> mark_changes_;  ///< since the previous step() returned
  bool mark_changes_sent_ = false;        ///< mark_changes_ went out with a step: clear on the next
  void journal_(std::span<const Cell> cells, bool marked);
  void journal_begin_() noexcept;
  std::vector<Cell> perceived_;  ///< perceive_()'s cells: the perception's new ones and the scan's marks
  /// This step's moving obstacles for the DWA (moving_(), set once per step).
  std::span<const MovingObstacle> step_moving_{};

 public:
  /// The tracker and its last scan (observers, traces).
  const ObstacleTracking& tracking() const noexcept { return tracking_; }
  bool tracking_on() const noexcept { return tracking_on_; }

 private:
  std::vector<Cell> revealed_since_;  ///< cells sensed since the running re-plan's snapshot
  /// The worker of off-cycle re-plans (null until the first one). NB: the last member,
  /// and reset first by the destructor: its thread may call builtin_.
  std::unique_ptr<detail::ReplanWorker> worker_;
};

}  // namespace chargenav
