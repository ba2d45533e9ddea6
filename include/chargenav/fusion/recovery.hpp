#pragma once
/// Recovery behaviours of the fused controller (docs/simulation.md, "Recovery"; Nav2's
/// recovery behaviours and its navigate-with-recovery behaviour tree are the model).
///
/// A robot that stops getting anywhere while the DWA and the re-plan triggers of
/// ReplanOptions cannot help it (the DWA keeps choosing zero velocity, or nothing is
/// admissible, or it makes no progress along the path) runs a fixed sequence of
/// actions, then tracks its path again:
///   1. clear    ask the sensor to forget the remembered obstacles within clear_radius_m
///               and sense again (ControlStep::clear_radius_m; one cycle);
///   2. back_up  drive a straight segment of back_up_m in the body direction that
///               ends with the most clearance among those whose whole segment is safe
///               (DwaPlanner::check: the DWA's rollout, footprint discs and stopping test);
///   3. rotate   turn in place toward the path direction (the current key point) while
///               the check admits the turn;
///   4. replan   block, in the planner's copy of the known map (never in the known map
///               itself or the truth), the free cells within block_radius_m of the
///               narrowest point of the path ahead, and plan again (PlanReason::recovery).
/// A trigger firing again after max_attempts full sequences gives up (the episode ends
/// `stuck`, its message naming the attempts, the trigger and the last action). The
/// count is reset once the robot has made reset_progress_m of progress along its paths.
///
/// Off by default: the presets (and so the paper's reproduction) never recover; one
/// option (`fusion.recovery.enabled`) turns it on.
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "chargenav/core/geometry.hpp"
#include "chargenav/core/options.hpp"
#include "chargenav/grid/fields.hpp"
#include "chargenav/grid/grid_map.hpp"
#include "chargenav/local/global_path.hpp"
#include "chargenav/robot/kinematics.hpp"

namespace chargenav {

/// Why a recovery began.
enum class RecoveryTrigger {
  no_progress,    ///< no progress along the path for RecoveryOptions::no_progress_s
  no_admissible,  ///< RecoveryOptions::no_admissible_cycles cycles without an admissible DWA sample
  zero_command,   ///< the DWA said ok but commanded ~zero velocity for RecoveryOptions::zero_command_s
};
/// "no_progress", "no_admissible", "zero_command" (the trace's names).
std::string_view to_string(RecoveryTrigger t) noexcept;

/// What a recovery step does (in this order).
enum class RecoveryAction {
  none,     ///< no recovery running
  clear,    ///< clear remembered obstacles near the robot and sense again
  back_up,  ///< a short straight segment away from the obstacles
  rotate,   ///< rotation in place toward the path direction
  replan,   ///< re-plan with the stuck passage blocked in the planner's copy of the map
  give_up,  ///< max_attempts sequences did not help
};
/// "none", "clear", "back_up", "rotate", "replan", "give_up".
std::string_view to_string(RecoveryAction a) noexcept;

/// The recovery supervisor's options (`fusion.recovery.*`; docs/simulation.md, "Recovery").
struct RecoveryOptions {
  /// NB: false by default, so the presets behave as without recovery.
  bool enabled = false;
  /// Trigger: no progress (ReplanOptions::progress_min_m) along the path for this long
  /// (s; 0 = off). Unlike the re-plan trigger it is not reset by re-plans.
  double no_progress_s = 5.0;
  /// Trigger: this many consecutive cycles without an admissible DWA sample (0 = off).
  int no_admissible_cycles = 20;
  /// Trigger: the DWA's status is ok but its command stays below zero_speed_mps and
  /// zero_turn_rps for this long while the goal is not reached (s; 0 = off).
  double zero_command_s = 3.0;
  double zero_speed_mps = 0.01;  ///< |(vx, vy)| below this counts as zero (m/s)
  double zero_turn_rps = 0.02;   ///< |wz| below this counts as zero (rad/s)
  /// clear: radius around the robot of the obstacles to forget (m; 0 = skip the action).
  double clear_radius_m = 1.0;
  /// back_up: length of the straight segment (m; 0 = skip the action) and its speed (m/s).
  double back_up_m = 0.3;
  double back_up_speed_mps = 0.15;
  /// rotate: done within this heading error of the path direction (deg).
  double rotate_tolerance_deg = 10.0;
  /// back_up and rotate end after this long even when not done (s).
  double action_timeout_s = 5.0;
  /// replan: radius of the blocked disc around the narrowest point of the path ahead
  /// (m), looked for within block_ahead_m of the robot along the path (m).
  double block_radius_m = 0.4;
  double block_ahead_m = 1.5;
  /// Full sequences before giving up (K).
  int max_attempts = 3;
  /// Progress along the paths (m) after which the attempt count starts again.
  double reset_progress_m = 2.0;
  /// Throws InvalidInput naming the field ("fusion.recovery.<name>").
  void validate() const;
};

/// The declared options of RecoveryOptions (core/options.hpp): `fusion.recovery.*` of a
/// scenario's override block and of `simulate --set`.
const OptionSet<RecoveryOptions>& recovery_option_set();

/// One recovery event: an action begins (or the supervisor gives up).
struct RecoveryEvent {
  RecoveryAction action = RecoveryAction::none;
  RecoveryTrigger trigger = RecoveryTrigger::no_progress;
  int attempt = 0;       ///< 1-based sequence number since the last reset
  Pose2 pose{};          ///< the robot's pose when the action began
  /// back_up: the direction (world frame, unit); replan: the blocked point; else 0.
  Vec2 where{};
  /// replan: the plan was found (with the blocks, or without them when they cut every way).
  bool found = false;
  /// false when the action could not run (back_up: no safe direction; rotate: the turn
  /// is not admissible; clear: radius 0) and was skipped.
  bool ran = true;
};

/// The trigger monitor: when a recovery should begin. Pure bookkeeping on what the
/// controller saw each cycle (deterministic; no clock).
class RecoveryMonitor {
 public:
  explicit RecoveryMonitor(const RecoveryOptions& opt = {}) : opt_(opt) {}
  /// Starts every timer and streak at `t` (a new plan toward a new goal, or the end of a recovery).
  void reset(double t) noexcept;
  /// One cycle at `t`: `progressed` = the path projection grew by the progress step this
  /// cycle; `admissible` = the DWA's status was ok; `zero` = its command was ~zero.
  /// Returns true and sets `why` when a trigger fires (no_admissible, then zero_command,
  /// then no_progress).
  bool observe(double t, bool progressed, bool admissible, bool zero, RecoveryTrigger& why) noexcept;
  const RecoveryOptions& options() const noexcept { return opt_; }

 private:
  RecoveryOptions opt_;
  double t_progress_ = 0.0;  ///< last progress
  double t_zero_ = -1.0;     ///< start of the current zero-command run (< 0: none)
  int no_adm_ = 0;
};

/// The command counts as zero under `opt` (zero_speed_mps, zero_turn_rps).
bool zero_command(const Twist2& cmd, const RecoveryOptions& opt) noexcept;

/// The point of `path` between arc lengths s_from and s_from + ahead_m (sampled every
/// half cell) whose cell of `map` has the least clearance in `field` (ties: the first):
/// where the passage ahead is narrowest. The point at s_from on a one-point window.
Vec2 narrowest_point_ahead(const GlobalPath& path, double s_from, double ahead_m, const GridMap& map,
                           const DistanceField& field);

/// The free cells of `map` within `radius_m` of `center`, except those within
/// `keep_radius_m` of any of `keep` (the robot, the goal), row-major.
std::vector<Cell> cells_to_block(const GridMap& map, Vec2 center, double radius_m, std::span<const Vec2> keep,
                                 double keep_radius_m);

}  // namespace chargenav
