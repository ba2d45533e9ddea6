#include "chargenav/sim/episode.hpp"
#include "chargenav/sim/unknown_obstacles.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "chargenav/core/error.hpp"
#include "chargenav/core/options.hpp"
#include "chargenav/robot/motion.hpp"
#include "chargenav/sim/lidar.hpp"
#include "chargenav/sim/realism.hpp"
#include "chargenav/fusion/sensing.hpp"
#include "chargenav/sim/world.hpp"
#include "trace_recorder.hpp"

namespace chargenav {

namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

/// The episode's counters of one controller step.
void count_step(EpisodeResult& res, const ControlStep& s) {
  if (s.replanned) {
    ++res.replans;
    if (s.replan_reason == PlanReason::blocked) ++res.replans_blocked;
    if (s.replan_reason == PlanReason::no_admissible) ++res.replans_no_admissible;
    if (s.replan_reason == PlanReason::no_progress) ++res.replans_no_progress;
    if (s.replan_reason == PlanReason::recovery) ++res.replans_recovery;
    if (!s.replan_found) ++res.replan_failures;
  }
  if (s.mode == ControlMode::rotate) ++res.rotate_cycles;
  if (s.mode == ControlMode::approach) ++res.approach_cycles;
  if (s.dwa_status != DwaStatus::ok) ++res.no_admissible_cycles;
  if (s.recovery_began) ++res.recoveries;
  auto ran = [&](RecoveryAction a) { return (s.recovery_ran >> static_cast<unsigned>(a)) & 1u; };
  res.recovery_clear += static_cast<int>(ran(RecoveryAction::clear));
  res.recovery_back_up += static_cast<int>(ran(RecoveryAction::back_up));
  res.recovery_rotate += static_cast<int>(ran(RecoveryAction::rotate));
  res.recovery_replan += static_cast<int>(ran(RecoveryAction::replan));
}

/// What the episode keeps between control cycles (the controller keeps the rest).
struct EpisodeState {
  Pose2 pose{};    ///< the true pose
  Twist2 twist{};  ///< the wheels' twist (the measured one; the body moves by RobotRealism::body of it)
  double t = 0.0;
  bool in_contact = false;
  /// The stuck check: minus the distance to the goal must grow by stuck_min_progress_m
  /// within stuck_time_s.
  ProgressChecker stuck;
  std::vector<MovingObstacle> prev_moving;    ///< the moving obstacles before a physics step
};

/// Adds the squared velocity error of every confirmed track against the true moving
/// obstacle nearest to it (within 0.5 m) to `sum2` (EpisodeResult::track_velocity_rmse_mps).
void track_velocity_error(const FusedController& ctl, std::span<const MovingObstacle> truth, double& sum2, int& n) {
  for (const Track& tr : ctl.tracking().tracker().tracks()) {
    if (!tr.confirmed) continue;
    double best = 0.5;
    const MovingObstacle* near = nullptr;
    for (const MovingObstacle& o : truth)
      if (distance(o.position, tr.position) < best) {
        best = distance(o.position, tr.position);
        near = &o;
      }
    if (near == nullptr) continue;
    const Vec2 e = tr.velocity - near->velocity;
    sum2 += dot(e, e);
    ++n;
  }
}

void end_with(EpisodeResult& res, Outcome o, std::string msg) {
  res.outcome = o;
  res.message = std::move(msg);
}

/// Step 1, the end checks: goal reached, time limit, stuck. True when the episode ends.
bool end_checks(const Scenario& sc, const FusedController& ctl, EpisodeState& st, EpisodeResult& res) {
  const EpisodeOptions& eo = sc.episode;
  const double dgoal = distance(st.pose.position(), sc.task.goal.position());
  if (ctl.goal_reached(st.pose)) {
    end_with(res, Outcome::goal, "reached the goal");
    return true;
  }
  if (st.t >= eo.time_limit_s - 1e-9) {
    end_with(res, Outcome::timeout, "time limit reached");
    return true;
  }
  if (!st.stuck.update(st.t, -dgoal) && st.stuck.stalled(st.t)) {
    end_with(res, Outcome::stuck, "no progress toward the goal for " + std::to_string(eo.stuck_time_s) + " s");
    return true;
  }
  return false;
}

/// Step 6, the physics of one control period under `cmd`: physics_substeps steps of
/// T / substeps (the twist toward the command under the acceleration limits, the exact
/// arc, the moving obstacles, the exact contact test). True when the episode ends (a
/// collision under CollisionPolicy::stop, or the goal reached).
bool physics_period(const Scenario& sc, World& world, const FusedController& ctl, const Twist2& cmd,
                    RobotRealism& real, EpisodeState& st, EpisodeResult& res, detail::TraceRecorder* rec) {
  const EpisodeOptions& eo = sc.episode;
  const RobotModel& robot = sc.robot;
  const double T = eo.control_period_s, h = T / eo.physics_substeps, tol = eo.contact_tolerance_m;
  bool done = false;
  real.draw_slip();
  for (int k = 0; k < eo.physics_substeps && !done; ++k) {
    const Pose2 prev_pose = st.pose;
    st.prev_moving.assign(world.moving().begin(), world.moving().end());
    if (eo.actuation == Actuation::ramp) st.twist = accelerate_toward(robot, st.twist, cmd, h);
    else if (k == 0) st.twist = accelerate_toward(robot, st.twist, cmd, T);
    if (!robot.holonomic()) st.twist.vy = 0.0;
    const Pose2 next = integrate_twist(st.pose, real.body(st.twist), h);
    const double moved = distance(st.pose.position(), next.position());
    res.travel_length_m += moved;
    real.drove(moved);
    st.pose = next;
    if (world.options().social_pedestrians) {
      const PlacedFootprint robot_now = place_footprint(robot.footprint, st.pose);
      world.step(h, &robot_now);  // NB: pedestrians that react see the robot
    } else {
      world.step(h);
    }
    st.t += h;
    const PlacedFootprint fp = place_footprint(robot.footprint, st.pose);
    // NB: the exact test only runs when the cheap lower bound could lower the
    // minimum or mean a contact; otherwise the bound stands in (it is > both).
    const double lb = world.static_lower_bound(fp);
    const double ds = lb > res.min_static_clearance_m && lb > tol ? lb : world.static_distance(fp);
    const double dm = world.moving_distance(fp);
    res.min_static_clearance_m = std::min(res.min_static_clearance_m, ds);
    res.min_moving_clearance_m = std::min(res.min_moving_clearance_m, dm);
    const bool contact = std::min(ds, dm) <= tol;
    if (contact && !st.in_contact) {
      ++res.collisions;
      // Active or passive (docs/simulation.md): did the robot's own motion over this
      // step bring it closer to an obstacle it now touches?
      const ContactCause why = contact_cause(place_footprint(robot.footprint, prev_pose), fp, ds <= tol,
                                             st.prev_moving, world.moving(), tol);
      if (why.active) ++res.collisions_active;
      else ++res.collisions_passive;
      if (rec) rec->on_collision(st.t, ds <= tol, why, st.twist, st.pose);
      if (eo.on_collision == CollisionPolicy::stop) {
        end_with(res, Outcome::collision,
                 std::string("collision with a ") + (ds <= tol ? "static" : "moving") + " obstacle");
        done = true;
      }
    }
    st.in_contact = contact;
    if (!done && ctl.goal_reached(st.pose)) {
      end_with(res, Outcome::goal, "reached the goal");
      done = true;
    }
  }
  return done;
}

}  // namespace

std::string_view to_string(Outcome o) noexcept {
  switch (o) {
    case Outcome::goal: return "goal";
    case Outcome::collision: return "collision";
    case Outcome::timeout: return "timeout";
    case Outcome::stuck: return "stuck";
    case Outcome::no_path: return "no_path";
  }
  return "?";
}

void TraceOptions::validate() const {
  require_count(max_candidates, 0, 100000, "trace.max_candidates");
  require_count(pose_stride, 1, std::numeric_limits<int>::max(), "trace.pose_stride");
  require_count(decimals, 0, 12, "trace.decimals");
  require_count(static_cast<long long>(max_steps), 1, std::numeric_limits<long long>::max(), "trace.max_steps");
}

EpisodeResult run_episode(const Scenario& sc, Preset preset) { return run_episode(sc, to_string(preset)); }

EpisodeResult run_episode(const Scenario& sc, std::string_view variant) {
  return run_episode(sc, sc.variant(variant), sc.seed);
}

EpisodeResult run_episode(const Scenario& sc, const FusionOptions& opt, std::uint64_t seed, EpisodeTrace* trace,
                          const TraceOptions& topt) {
  return run_episode(sc, FusionVariant{std::string(to_string(opt.preset)), opt}, seed, trace, topt);
}

EpisodeResult run_episode(const Scenario& sc, const FusionVariant& variant, std::uint64_t seed, EpisodeTrace* trace,
                          const TraceOptions& topt) {
  const auto wall0 = Clock::now();
  sc.validate(/*check_start_footprint=*/false);  // checked below against the World's own field
  const EpisodeOptions& eo = sc.episode;
  // NB: the control period is the episode's, given to the controller once (ControllerSetup),
  // which copies it into its DWA's options and validates them.
  FusionOptions opt = variant.options;
  topt.validate();
  if (trace != nullptr && eo.max_cycle_count() > static_cast<double>(topt.max_steps))
    throw InvalidInput("trace: time_limit_s / control_period_s = " + std::to_string(std::llround(eo.max_cycle_count())) +
                       " cycles is more than the limit of " + std::to_string(topt.max_steps) +
                       " trace steps (TraceOptions::max_steps); shorten time_limit_s to trace this episode");
  const RobotModel& robot = sc.robot;
  WorldOptions wo = eo.world;
  wo.social_pedestrians = wo.social_pedestrians || eo.realism.social_pedestrians;
  if (eo.realism.recovery) opt.recovery.enabled = true;
  if (eo.realism.compensate_latency && opt.command_latency_cycles == 0)
    opt.command_latency_cycles = eo.realism.latency_cycles;
  const WorldSpec& ws = *sc.world;
  const Task& task = sc.task;
  World world(ws.truth(), ws.moving, seed, wo);
  if (world.static_distance(place_footprint(robot.footprint, task.start)) <= eo.contact_tolerance_m)
    throw InvalidInput("scenario: the robot's footprint at the start touches an obstacle or the map edge");
  UnknownObstacleSensor sensor(ws.known, world.grid());
  FusedController ctl(robot, opt, ws.known,
                      ControllerGoal{task.goal, task.goal_heading, eo.goal_tolerance_m, eo.goal_heading_tolerance_rad},
                      ControllerSetup{.control_period_s = eo.control_period_s, .dwa_map = eo.dwa_map});
  const int dwa_factor = ctl.known_map().dwa_factor();
  std::optional<detail::TraceRecorder> rec;
  if (trace != nullptr) {
    *trace = EpisodeTrace{};
    trace->options = topt;
    trace->scenario_name = sc.name;
    trace->scenario_description = sc.description;
    trace->scenario_source = sc.source;
    trace->scenario_seed = sc.seed;
    trace->scenario_default_variant = sc.default_variant;
    trace->world = sc.world;  // NB: shared, not copied
    trace->task = task;
    trace->robot = robot;
    trace->episode = eo;
    trace->variant = variant.name;
    trace->fusion = ctl.options();
    trace->seed = seed;
    trace->moving_spec.assign(world.moving_spec().begin(), world.moving_spec().end());
    trace->inflation_radius_m = ctl.inflation_radius_m();
    trace->reach_radius_m = ctl.reach_radius_m();
    trace->dwa_map_factor = dwa_factor;
    rec.emplace(*trace);
    rec->record_tracked(eo.realism.perception == PerceptionMode::lidar);
    ctl.set_observer(&*rec);
  }
  const double range = eo.sensor.range_m;
  const Vec2 goal = task.goal.position();
  RobotRealism real(eo.realism, seed);

  EpisodeResult res;
  res.variant = variant.name;
  res.seed = seed;
  res.goal_heading_checked = task.goal_heading;
  res.min_static_clearance_m = res.min_moving_clearance_m = eo.world.clearance_cap_m;
  EpisodeState st;
  st.pose = task.start;
  double cycle_sum = 0.0, dwa_sum = 0.0, vel_err2 = 0.0, pose_err2 = 0.0;
  std::vector<MovingObstacle> seen;
  std::vector<int> seen_idx;
  bool done = false;

  // 0. Look around, then plan. NB: with the lidar, what the robot learns of its world
  // comes from its scans only (through its estimated pose), and the controller tracks
  // the moving obstacles itself (fusion/obstacle_tracking.hpp).
  const bool lidar_mode = eo.realism.perception == PerceptionMode::lidar;
  std::optional<SimulatedLidar> lidar;
  LaserScan scan;
  if (lidar_mode) lidar.emplace(eo.realism.lidar, seed * 0x9E3779B97F4A7C15ull + 0x54);
  std::span<const Cell> revealed;
  Perception first;
  const Pose2 odom0 = real.odometry(st.pose);
  if (lidar_mode) {
    lidar->scan(world, st.pose, 0.0, scan);
    first.scan = &scan;
    first.odom_pose = &odom0;
  } else {
    revealed = sensor.sense(st.pose.position(), range);
    res.revealed_cells += static_cast<int>(revealed.size());
    first.obstacle_cells = revealed;
    if (eo.realism.active()) first.odom_pose = &odom0;
  }
  if (ctl.start(0.0, real.estimate(st.pose), first)) {
    res.global_path_length_m = ctl.plan().length_m;
    res.key_points = static_cast<int>(ctl.plan().key_points.size());
  } else {
    end_with(res, Outcome::no_path, "no initial global path: " + ctl.plan().message);
    done = true;
  }
  res.initial_plan_time_s = ctl.plan().plan_time_s;
  st.stuck = ProgressChecker(eo.stuck_min_progress_m, eo.stuck_time_s);
  st.stuck.reset(st.t, -distance(st.pose.position(), goal));

  while (!done && !end_checks(sc, ctl, st, res)) {  // 1. End checks.
    // 2. Sense; 3-5. the controller: re-plan, key point, final approach or DWA.
    const auto c0 = Clock::now();
    seen.clear();
    seen_idx.clear();
    const auto truth_moving = world.moving();
    Perception perception;
    const Pose2 odom = real.odometry(st.pose);
    if (lidar_mode) {
      perception.odom_pose = &odom;  // NB: tracks live in the smooth odometry frame
      revealed = {};
      if (lidar->due(st.t)) {
        lidar->scan(world, st.pose, st.t, scan);
        perception.scan = &scan;
      }
    } else {
      revealed = sensor.sense(st.pose.position(), range);
      res.revealed_cells += static_cast<int>(revealed.size());
      for (std::size_t i = 0; i < truth_moving.size(); ++i)
        if (moving_in_range(truth_moving[i], st.pose.position(), range)) {
          seen.push_back(truth_moving[i]);
          seen_idx.push_back(static_cast<int>(i));
        }
      perception = Perception{revealed, seen};
      // NB: the odometry pose goes with every realism: ideal gives none (the same path).
      if (eo.realism.active()) perception.odom_pose = &odom;
    }
    if (rec) {
      rec->set_world(truth_moving, seen_idx, revealed);
      rec->set_truth(st.pose);
    }
    const ControlStep step = ctl.step(st.t, real.estimate(st.pose), st.twist, perception);
    if (lidar_mode) {
      res.revealed_cells += step.new_obstacle_cells;
      track_velocity_error(ctl, truth_moving, vel_err2, res.track_velocity_samples);
    }
    const double pose_err = distance(step.pose.position(), st.pose.position());
    pose_err2 += pose_err * pose_err;
    res.pose_error_max_m = std::max(res.pose_error_max_m, pose_err);
    const double ct = seconds(c0, Clock::now());
    count_step(res, step);
    cycle_sum += ct;
    dwa_sum += step.dwa_time_s;
    res.cycle_time_max_s = std::max(res.cycle_time_max_s, ct);
    ++res.cycles;
    if (rec) rec->set_cycle_time(ct);
    // The recovery gave up (outcome stuck, the controller says why); a recovery action
    // that begins is something tried, so the stuck check's clock starts again.
    if (step.recovery_gave_up) {
      res.recovery_gave_up = true;
      end_with(res, Outcome::stuck, ctl.recovery_message());
      break;
    }
    if (step.recovery_ran != 0) st.stuck.restart(st.t);
    // 6. Physics.
    done = physics_period(sc, world, ctl, real.delay(step.command), real, st, res, rec ? &*rec : nullptr);
  }

  res.success = res.outcome == Outcome::goal && res.collisions == 0;
  if (res.cycles > 0) res.pose_error_rms_m = std::sqrt(pose_err2 / res.cycles);
  if (res.track_velocity_samples > 0) res.track_velocity_rmse_mps = std::sqrt(vel_err2 / res.track_velocity_samples);
  res.travel_time_s = st.t;
  res.min_clearance_m = std::min(res.min_static_clearance_m, res.min_moving_clearance_m);
  res.cycle_time_mean_s = res.cycles > 0 ? cycle_sum / res.cycles : 0.0;
  res.dwa_time_mean_s = res.cycles > 0 ? dwa_sum / res.cycles : 0.0;
  res.final_goal_distance_m = distance(st.pose.position(), goal);
  res.final_heading_error_rad = ctl.heading_error(st.pose);
  res.mean_speed_mps = st.t > 0.0 ? res.travel_length_m / st.t : 0.0;
  res.wall_time_s = seconds(wall0, Clock::now());
  if (trace != nullptr) {
    trace->final_t = st.t;
    trace->final_pose = st.pose;
    trace->final_twist = st.twist;
    trace->result = res;
  }
  return res;
}

}  // namespace chargenav
