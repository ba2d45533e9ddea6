#pragma once
/// One closed-loop episode of the fused planner in the simulated world
/// (docs/simulation.md, "The control loop").
///
/// Every control period T:
///   1. end checks: goal reached (within the tolerance), time limit, stuck;
///   2. sense: reveal unknown obstacle cells within range (the known map and its
///      field are updated), see the moving obstacles within range;
///   3. re-plan the global path when a trigger fires (ReplanOptions);
///   4. advance the key point (reach radius, or passed along the path);
///   5. DWA cycle on the known map and the seen moving obstacles, target = key point;
///   6. physics: `substeps` steps of T/substeps: the twist moves toward the command
///      under the acceleration limits, the pose follows the exact arc, the moving
///      obstacles move, and the footprint is checked exactly against the true world.
/// Steps 2-5 are the measured cycle time (wall clock); nothing else depends on the
/// wall clock, so the same scenario, options and seed give the same episode.
///
/// Steps 3-5 are a FusedController (fused_controller.hpp); run_episode() is the World,
/// the simulated sensor, that controller and the physics. A trace is a typed
/// EpisodeTrace, recorded through the controller's observer and turned into JSON by
/// episode_trace_json() (schema: docs/simulation.md, "Trace schema").
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "chargenav/core/result_fields.hpp"
#include "chargenav/local/critics.hpp"
#include "chargenav/local/dwa.hpp"
#include "chargenav/fusion/fused_controller.hpp"
#include "chargenav/fusion/fusion.hpp"
#include "chargenav/sim/scenario.hpp"

namespace chargenav {

enum class Outcome { goal, collision, timeout, stuck, no_path };
std::string_view to_string(Outcome o) noexcept;

/// What a trace records (docs/simulation.md, "Trace schema").
struct TraceOptions {
  /// Candidate trajectories kept per step: the chosen one, then the best admissible
  /// ones by score, then evenly spread others, up to this many (0 = none).
  int max_candidates = 12;
  /// Every pose_stride-th rollout pose of a candidate is kept (its last pose always).
  int pose_stride = 4;
  /// Numbers are rounded to this many decimals (the trace stays a few MB).
  int decimals = 4;
  /// Longest episode a trace is recorded for, in control cycles (EpisodeOptions::
  /// max_cycle_count(): time_limit_s / control_period_s); run_episode refuses a longer
  /// one before it starts (a step takes a few kB of JSON). Default 100000.
  long long max_steps = 100000;
  void validate() const;
};

/// The episode's figures (every definition: docs/simulation.md, "Metrics").
struct EpisodeResult {
  Outcome outcome = Outcome::timeout;
  bool success = false;
  std::string message;          ///< human-readable reason of the outcome
  /// The name of the fusion variant run (FusionVariant::name; JSON key `preset`):
  /// "traditional", "improved" or one of the scenario's own.
  std::string variant = "improved";
  std::uint64_t seed = 0;
  /// Contact events (a contact lasting several steps is one): collisions_active +
  /// collisions_passive (docs/simulation.md, "Collisions: active and passive").
  int collisions = 0;
  /// Events in which the robot's own motion over the physics step where the contact
  /// began brought it closer to an obstacle it touches (every static contact is one).
  int collisions_active = 0;
  /// Events in which only moving obstacles closed the gap: the robot was at rest or
  /// moving away from (or along) every obstacle it touches.
  int collisions_passive = 0;
  double travel_length_m = 0.0; ///< length of the robot centre's trajectory
  double travel_time_s = 0.0;   ///< simulated time at the end of the episode
  /// Smallest exact distance from the footprint to any true obstacle (static or
  /// moving) over all physics steps (m; 0 on contact; capped at WorldOptions' cap).
  double min_clearance_m = 0.0;
  double min_static_clearance_m = 0.0;
  double min_moving_clearance_m = 0.0;
  int replans = 0;              ///< global re-plans after the initial plan
  int replans_blocked = 0, replans_no_admissible = 0, replans_no_progress = 0;
  int replans_recovery = 0;     ///< re-plans of the recovery's replan action (also in replans)
  int replan_failures = 0;      ///< re-plans that found no path (the old path is kept)
  int cycles = 0;               ///< control cycles run
  double cycle_time_mean_s = 0.0;  ///< wall time of steps 2-5, mean over cycles
  double cycle_time_max_s = 0.0;
  double dwa_time_mean_s = 0.0;    ///< wall time of the DWA alone, mean
  double initial_plan_time_s = 0.0;  ///< wall time of the first global plan (not a cycle)
  double global_path_length_m = 0.0;  ///< of the initial global path (smoothed or raw)
  int key_points = 0;                 ///< of the initial global path
  int no_admissible_cycles = 0;       ///< cycles whose DWA found no admissible sample
  int revealed_cells = 0;             ///< unknown obstacle cells sensed (lidar: cells marked)
  /// Lidar perception: the RMS error (m/s) of every confirmed track's velocity against
  /// the true velocity of the moving obstacle nearest to it (within 0.5 m), over every
  /// such (track, cycle) pair; 0 when there were none (track_velocity_samples).
  double track_velocity_rmse_mps = 0.0;
  int track_velocity_samples = 0;
  /// The distance (m) between the pose the controller worked with (ControlStep::pose:
  /// the estimate after smoothing and scan matching) and the true pose, RMS and largest
  /// over the cycles: what the localisation leaves of the pose error (0 in the ideal world).
  double pose_error_rms_m = 0.0;
  double pose_error_max_m = 0.0;
  double final_goal_distance_m = 0.0;
  double final_heading_error_rad = 0.0;  ///< |wrap(theta - goal.theta)| at the end
  bool goal_heading_checked = false;     ///< the heading was a goal condition (Task::goal_heading)
  int approach_cycles = 0;  ///< cycles driven by the straight final approach (local/goal_approach.hpp)
  int rotate_cycles = 0;    ///< cycles rotating in place to the goal heading
  /// Recovery sequences begun (FusionOptions::recovery; docs/simulation.md, "Recovery"),
  /// and the actions that ran, by action (skipped ones are not counted).
  int recoveries = 0;
  int recovery_clear = 0, recovery_back_up = 0, recovery_rotate = 0, recovery_replan = 0;
  /// The recovery gave up after max_attempts sequences: outcome stuck, the message says why.
  bool recovery_gave_up = false;
  double mean_speed_mps = 0.0;           ///< travel_length / travel_time
  double wall_time_s = 0.0;              ///< wall time of the whole episode
};

/// The reported fields of `r` (core/result_fields.hpp): `simulate --json`'s runs, a
/// trace's `result`, Python's `result` dict.
template <class V>
void for_each_field(const EpisodeResult& r, V&& v) {
  v("success", r.success);
  v("outcome", to_string(r.outcome));
  v("message", std::string_view(r.message));
  v("preset", std::string_view(r.variant));
  v("seed", r.seed);
  v("collisions", r.collisions);
  v("collisions_active", r.collisions_active);
  v("collisions_passive", r.collisions_passive);
  v("travel_length_m", r.travel_length_m);
  v("travel_time_s", r.travel_time_s);
  v("min_clearance_m", OrNull{r.min_clearance_m});
  v("min_static_clearance_m", OrNull{r.min_static_clearance_m});
  v("min_moving_clearance_m", OrNull{r.min_moving_clearance_m});
  v("replans", r.replans);
  v("replans_blocked", r.replans_blocked);
  v("replans_no_admissible", r.replans_no_admissible);
  v("replans_no_progress", r.replans_no_progress);
  v("replans_recovery", r.replans_recovery);
  v("replan_failures", r.replan_failures);
  v("recoveries", r.recoveries);
  v("recovery_clear", r.recovery_clear);
  v("recovery_back_up", r.recovery_back_up);
  v("recovery_rotate", r.recovery_rotate);
  v("recovery_replan", r.recovery_replan);
  v("recovery_gave_up", r.recovery_gave_up);
  v("cycles", r.cycles);
  v("cycle_time_mean_s", r.cycle_time_mean_s);
  v("cycle_time_max_s", r.cycle_time_max_s);
  v("dwa_time_mean_s", r.dwa_time_mean_s);
  v("initial_plan_time_s", r.initial_plan_time_s);
  v("global_path_length_m", r.global_path_length_m);
  v("key_points", r.key_points);
  v("no_admissible_cycles", r.no_admissible_cycles);
  v("revealed_cells", r.revealed_cells);
  v("track_velocity_rmse_mps", r.track_velocity_rmse_mps);
  v("track_velocity_samples", r.track_velocity_samples);
  v("pose_error_rms_m", r.pose_error_rms_m);
  v("pose_error_max_m", r.pose_error_max_m);
  v("final_goal_distance_m", r.final_goal_distance_m);
  v("final_heading_error_rad", r.final_heading_error_rad);
  v("goal_heading_checked", r.goal_heading_checked);
  v("approach_cycles", r.approach_cycles);
  v("rotate_cycles", r.rotate_cycles);
  v("mean_speed_mps", r.mean_speed_mps);
  v("wall_time_s", r.wall_time_s);
  v("realtime_factor", OrNull{r.wall_time_s > 0.0 ? r.travel_time_s / r.wall_time_s : std::nan("")});
}

/// One global plan of a trace (the initial one, then every re-plan, found or not).
struct TracePlan {
  double t = 0.0;
  PlanReason reason = PlanReason::initial;
  GlobalPlan plan;
};

/// Something that happened between two steps: a re-plan, a recovery action beginning
/// (or the recovery giving up) or the start of a contact.
struct TraceEvent {
  enum class Type { replan, collision, recovery };
  Type type = Type::replan;
  double t = 0.0;
  // --- replan ---
  PlanReason reason = PlanReason::initial;
  bool found = false;
  // --- recovery (also pose: where the action began) ---
  RecoveryEvent recovery{};
  // --- collision ---
  bool with_static = false;  ///< a static obstacle (or the map edge), else a moving one
  bool active = false;       ///< ContactCause::active
  double robot_closing_m = 0.0;
  Twist2 twist{};
  Pose2 pose{};
};

/// One DWA candidate kept in a trace step (TraceOptions::max_candidates).
struct TraceCandidate {
  Twist2 twist{};
  double total = 0.0;
  bool admissible = false;
  std::array<double, kCriticCount> raw{}, normalised{};
  double min_clearance = 0.0;
  std::vector<Vec2> poses;  ///< every TraceOptions::pose_stride-th rollout position, and the last
};

/// One control cycle of a trace.
struct TraceStep {
  double t = 0.0;
  Pose2 pose{};  ///< the true pose (what happened; the viewer and figures draw it)
  /// The pose the controller worked with, when it differs from the truth (realism:
  /// localisation noise, drift, smoothing); unset in the ideal world.
  std::optional<Pose2> estimate;
  Twist2 twist{};
  Twist2 command{};
  std::vector<double> wheels;  ///< the command's wheel speeds (rad/s): 4 Mecanum, 2 differential
  Vec2 target{};
  std::size_t key_index = 0;
  std::size_t plan_index = 0;  ///< into EpisodeTrace::plans: the plan tracked
  double path_s = 0.0;
  DwaStatus dwa_status = DwaStatus::ok;
  ControlMode mode = ControlMode::dwa;
  RecoveryAction recovery_action = RecoveryAction::none;  ///< when mode == recovery
  double heading_error = 0.0;
  double heading_weight = 0.0;
  std::vector<MovingObstacle> moving;  ///< every moving obstacle, true state
  std::vector<int> seen;               ///< indices into `moving` of those within sensor range
  /// Lidar perception: the tracker's obstacles the DWA judged (ControlStep::moving:
  /// position, velocity, radius and growth as predicted); empty otherwise.
  std::vector<MovingObstacle> tracked;
  std::vector<Cell> revealed;          ///< unknown obstacle cells sensed this cycle
  /// Lidar perception: the known map's scan marks that changed this cycle, in order
  /// (ControlStep::mark_changes; JSON `marks`: [x, y, 1 marked | 0 cleared]).
  std::vector<MarkChange> marks;
  std::optional<std::vector<Vec2>> chosen;  ///< the chosen candidate's rollout positions (none: braking/escape)
  std::vector<TraceCandidate> candidates;
  std::size_t candidate_count = 0;  ///< candidates the DWA scored
  double cycle_time_s = 0.0;        ///< wall time of steps 2-5
};

/// A whole episode (docs/simulation.md, "Trace schema"): run_episode() fills it, and
/// episode_trace_json() writes it. Values are exact; the JSON rounds them to
/// options.decimals. It keeps what the run used, not the Scenario: the one variant run
/// and the scenario's world by pointer (never a copy of its map).
struct EpisodeTrace {
  TraceOptions options{};
  // --- the scenario run (the JSON's `scenario` block) ---
  std::string scenario_name, scenario_description, scenario_source;
  std::uint64_t scenario_seed = 1;       ///< Scenario::seed (the episode's is `seed`)
  std::string scenario_default_variant;  ///< Scenario::default_variant
  /// The world the episode ran in: the Scenario's own (Scenario::world), shared and not
  /// copied. NB: a shared_ptr because a trace outlives the call and often the Scenario
  /// (the CLI writes it afterwards, Python keeps it in a Record) and the world is an
  /// immutable input shared read-only (docs/architecture.md), so sharing it is safe; its
  /// known map is the trace's `map`.
  std::shared_ptr<const WorldSpec> world;
  Task task{};
  RobotModel robot = default_mecanum_robot();
  EpisodeOptions episode{};
  // --- the run ---
  std::string variant;      ///< the name of the variant run (the JSON's `preset`)
  FusionOptions fusion{};   ///< the options run (the DWA's control period is the episode's)
  std::uint64_t seed = 0;
  std::vector<int> moving_spec;  ///< per moving obstacle: the index of its spec in world->moving
  double inflation_radius_m = 0.0;
  double reach_radius_m = 0.0;
  int dwa_map_factor = 1;
  std::vector<TracePlan> plans;
  std::vector<TraceEvent> events;
  std::vector<TraceStep> steps;
  double final_t = 0.0;
  Pose2 final_pose{};
  Twist2 final_twist{};
  EpisodeResult result{};
};

/// Runs one episode of `sc` with the given variant and seed (the seed draws the moving
/// obstacles' randomised parameters). When `trace` is non-null it is filled with the
/// whole episode. Throws InvalidInput for an invalid scenario or options.
EpisodeResult run_episode(const Scenario& sc, const FusionVariant& variant, std::uint64_t seed,
                          EpisodeTrace* trace = nullptr, const TraceOptions& trace_opt = {});
/// The same with options of one's own, reported under the name of their preset
/// (`to_string(opt.preset)`).
EpisodeResult run_episode(const Scenario& sc, const FusionOptions& opt, std::uint64_t seed,
                          EpisodeTrace* trace = nullptr, const TraceOptions& trace_opt = {});
/// Shortcut: the scenario's variant `name` (Scenario::variant()) and its own seed.
EpisodeResult run_episode(const Scenario& sc, std::string_view variant);
/// Shortcut: the scenario's variant of `preset` and its own seed.
EpisodeResult run_episode(const Scenario& sc, Preset preset);

/// The trace as JSON text (one line; schema: docs/simulation.md, "Trace schema").
std::string episode_trace_json(const EpisodeTrace& trace);
/// The result as JSON text (one line; the keys of `simulate --json`).
std::string episode_result_json_text(const EpisodeResult& result);
/// Writes episode_trace_json(trace) and a newline to `path` atomically (a temporary file
/// beside it, then rename); throws ParseError(path, 0, reason) on failure, leaving no
/// partial file behind.
void write_episode_trace(const std::string& path, const EpisodeTrace& trace);

}  // namespace chargenav
