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
#include <cstdint>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "chargenav/sim/fusion.hpp"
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
  Preset preset = Preset::improved;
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
  int replan_failures = 0;      ///< re-plans that found no path (the old path is kept)
  int cycles = 0;               ///< control cycles run
  double cycle_time_mean_s = 0.0;  ///< wall time of steps 2-5, mean over cycles
  double cycle_time_max_s = 0.0;
  double dwa_time_mean_s = 0.0;    ///< wall time of the DWA alone, mean
  double initial_plan_time_s = 0.0;  ///< wall time of the first global plan (not a cycle)
  double global_path_length_m = 0.0;  ///< of the initial global path (smoothed or raw)
  int key_points = 0;                 ///< of the initial global path
  int no_admissible_cycles = 0;       ///< cycles whose DWA found no admissible sample
  int revealed_cells = 0;             ///< unknown obstacle cells sensed
  double final_goal_distance_m = 0.0;
  double final_heading_error_rad = 0.0;  ///< |wrap(theta - goal.theta)| at the end
  bool goal_heading_checked = false;     ///< the heading was a goal condition (Scenario::goal_heading)
  int approach_cycles = 0;  ///< cycles driven by the straight final approach (local/goal_approach.hpp)
  int rotate_cycles = 0;    ///< cycles rotating in place to the goal heading
  double mean_speed_mps = 0.0;           ///< travel_length / travel_time
  double wall_time_s = 0.0;              ///< wall time of the whole episode
};

/// Runs one episode of `sc` with the given preset options and seed (the seed draws
/// the moving obstacles' randomised parameters). When `trace` is non-null it is filled
/// with the whole episode (schema: docs/simulation.md). Throws InvalidInput for an
/// invalid scenario or options.
EpisodeResult run_episode(const Scenario& sc, const FusionOptions& opt, std::uint64_t seed,
                          nlohmann::json* trace = nullptr, const TraceOptions& trace_opt = {});
/// Shortcut: the scenario's options of `preset` and its own seed.
EpisodeResult run_episode(const Scenario& sc, Preset preset);

nlohmann::json episode_result_json(const EpisodeResult& r);

/// Writes `j` to `path` atomically (a temporary file beside it, then rename); throws
/// ParseError(path, 0, reason) on failure, leaving no partial file behind.
void write_json_atomic(const std::string& path, const nlohmann::json& j);

}  // namespace chargenav
