// The realism block's cost (docs/performance.md, "Realism"): realism level `realistic`
// (lidar perception, pose noise, drift, latency, slip, social pedestrians, recovery).
//
//   build/bench/bench_realism                 # every benchmark below
//
// - BM_Cycle/<scenario>: one control cycle, measured in a closed loop driven by hand
//   through the public API exactly as run_episode() drives it (sim/episode.cpp): the
//   lidar scan (ray casting, when due) and FusedController::step (marking and clearing,
//   clustering, tracking, the growing DWA obstacles, re-plans, the DWA). Only the cycle
//   is timed, in thread CPU time (CLOCK_THREAD_CPUTIME_ID); the physics and the end
//   checks are not. Counters: cycle_med_ms (the median over the steady-state cycles:
//   every cycle after the first second), cycle_p90_ms, cycle_max_ms, cycle_mean_ms,
//   scan_med_ms and step_med_ms (the scan's and the step's medians alone), cycles
//   (steady-state cycles per episode), same_as_episode (1 when the hand-driven loop
//   ended like run_episode: same outcome and cycle count, so it timed the same
//   episode), target_met (cycle_med_ms <= the target: 1 ms parking_garage, 2 ms the
//   0.05 m facility).
// - BM_RosEpisode/<scenario>: whole run_episode() calls on the ROS scenarios (maps in
//   data/third_party/ros), wall time. Counters: sim_s, realtime_x (simulated /
//   wall time, target >= 50), realtime_cpu_x (simulated / the thread's CPU time: what
//   realtime_x would be on an idle core), cycle_ms (run_episode's mean cycle wall time),
//   goal (1: reached it), target_met (realtime_x >= 50).
//
// - BM_ScanMatch/<scenario>: one scan matched against the static map (FusionOptions::
//   localisation), microseconds; counters inliers, error_m.
//
// No number here is asserted anywhere; tests never time anything.
#include <benchmark/benchmark.h>

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "chargenav/robot/motion.hpp"
#include "chargenav/sim/episode.hpp"
#include "chargenav/fusion/fused_controller.hpp"
#include "chargenav/sim/lidar.hpp"
#include "chargenav/sim/realism.hpp"
#include "chargenav/sim/scenario.hpp"
#include "chargenav/fusion/sensing.hpp"
#include "chargenav/sim/world.hpp"
#include "chargenav/perception/ray_cast.hpp"
#include "chargenav/perception/scan_matcher.hpp"

namespace {

using namespace chargenav;

/// The scenario at `rel` (under data/scenarios) with `--realism realistic`'s setting.
Scenario load_realistic(const std::string& rel) {
  ScenarioLoadOptions o;
  o.shared_data_dir = CHARGENAV_SHARED_DATA;
  o.settings.push_back("realism.level=realistic");
  return load_scenario(std::string(CHARGENAV_SOURCE_DIR) + "/data/scenarios/" + rel, o);
}

double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

/// One hand-driven episode's per-cycle CPU times (s) and how it ended.
struct HandEpisode {
  std::vector<double> cycle, scan, step;  ///< steady-state cycles only
  int cycles = 0;                         ///< every cycle run
  Outcome outcome = Outcome::timeout;
};

/// run_episode()'s loop (sim/episode.cpp) with the lidar perception, through the public
/// API, timing only steps 2-5 (scan + controller step). NB: the same draws in the same
/// order as run_episode (world, lidar, realism seeds; one estimate per cycle), so it
/// runs the same episode; BM_Cycle checks it (same_as_episode).
HandEpisode drive(const Scenario& sc, const FusionOptions& opt_in, std::uint64_t seed, double steady_from_s) {
  const EpisodeOptions& eo = sc.episode;
  FusionOptions opt = opt_in;
  opt.dwa.control_period_s = eo.control_period_s;
  if (eo.realism.recovery) opt.recovery.enabled = true;
  if (eo.realism.compensate_latency && opt.command_latency_cycles == 0)
    opt.command_latency_cycles = eo.realism.latency_cycles;
  WorldOptions wo = eo.world;
  wo.social_pedestrians = wo.social_pedestrians || eo.realism.social_pedestrians;
  World world(sc.truth(), sc.world->moving, seed, wo);
  FusedController ctl(sc.robot, opt, sc.world->known,
                      ControllerGoal{sc.task.goal, sc.task.goal_heading, eo.goal_tolerance_m, eo.goal_heading_tolerance_rad},
                      ControllerSetup{.control_period_s = eo.control_period_s, .dwa_map = eo.dwa_map});
  RobotRealism real(eo.realism, seed);
  SimulatedLidar lidar(eo.realism.lidar, seed * 0x9E3779B97F4A7C15ull + 0x54);
  LaserScan scan;
  HandEpisode out;

  Pose2 pose = sc.task.start;
  Twist2 twist{};
  double t = 0.0;
  lidar.scan(world, pose, 0.0, scan);
  Perception first;
  first.scan = &scan;
  const Pose2 odom0 = real.odometry(pose);  // NB: as run_episode: the odometry goes with the estimate
  first.odom_pose = &odom0;
  if (!ctl.start(0.0, real.estimate(pose), first)) {
    out.outcome = Outcome::no_path;
    return out;
  }
  double best_goal = distance(pose.position(), sc.task.goal.position()), t_best = 0.0;
  const double T = eo.control_period_s, h = T / eo.physics_substeps;
  for (;;) {
    // 1. End checks (as run_episode's).
    if (ctl.goal_reached(pose)) {
      out.outcome = Outcome::goal;
      break;
    }
    if (t >= eo.time_limit_s - 1e-9) {
      out.outcome = Outcome::timeout;
      break;
    }
    const double dgoal = distance(pose.position(), sc.task.goal.position());
    if (dgoal < best_goal - eo.stuck_min_progress_m) {
      best_goal = dgoal;
      t_best = t;
    } else if (t - t_best >= eo.stuck_time_s) {
      out.outcome = Outcome::stuck;
      break;
    }
    // 2-5. The measured cycle: the scan when due, then the controller.
    const double c0 = thread_cpu_s();
    Perception p;
    const Pose2 odom = real.odometry(pose);
    p.odom_pose = &odom;
    if (lidar.due(t)) {
      lidar.scan(world, pose, t, scan);
      p.scan = &scan;
    }
    const double c1 = thread_cpu_s();
    const ControlStep s = ctl.step(t, real.estimate(pose), twist, p);
    const double c2 = thread_cpu_s();
    ++out.cycles;
    if (t >= steady_from_s - 1e-9) {
      out.cycle.push_back(c2 - c0);
      out.scan.push_back(c1 - c0);
      out.step.push_back(c2 - c1);
    }
    if (s.recovery_gave_up) {
      out.outcome = Outcome::stuck;
      break;
    }
    if (s.recovery_ran != 0) t_best = t;
    // 6. Physics (untimed): as physics_period() in sim/episode.cpp.
    const Twist2 cmd = real.delay(s.command);
    real.draw_slip();
    bool done = false;
    for (int k = 0; k < eo.physics_substeps && !done; ++k) {
      if (eo.actuation == Actuation::ramp) twist = accelerate_toward(sc.robot, twist, cmd, h);
      else if (k == 0) twist = accelerate_toward(sc.robot, twist, cmd, T);
      if (!sc.robot.holonomic()) twist.vy = 0.0;
      const Pose2 next = integrate_twist(pose, real.body(twist), h);
      real.drove(distance(pose.position(), next.position()));
      pose = next;
      if (wo.social_pedestrians) {
        const PlacedFootprint robot_now = place_footprint(sc.robot.footprint, pose);
        world.step(h, &robot_now);
      } else {
        world.step(h);
      }
      t += h;
      const PlacedFootprint fp = place_footprint(sc.robot.footprint, pose);
      const double d = std::min(world.static_distance(fp), world.moving_distance(fp));
      if (d <= eo.contact_tolerance_m && eo.on_collision == CollisionPolicy::stop) {
        out.outcome = Outcome::collision;
        done = true;
      } else if (ctl.goal_reached(pose)) {
        out.outcome = Outcome::goal;
        done = true;
      }
    }
    if (done) break;
  }
  return out;
}

void BM_Cycle(benchmark::State& state, const std::string& rel, double target_ms) {
  const Scenario sc = load_realistic(rel);
  const FusionOptions opt = sc.variant(sc.default_variant).options;
  const EpisodeResult ref = run_episode(sc, opt, sc.seed);
  std::vector<double> cycle, scan, step;
  HandEpisode last;
  for (auto _ : state) {
    last = drive(sc, opt, sc.seed, /*steady_from_s=*/1.0);
    cycle.insert(cycle.end(), last.cycle.begin(), last.cycle.end());
    scan.insert(scan.end(), last.scan.begin(), last.scan.end());
    step.insert(step.end(), last.step.begin(), last.step.end());
  }
  double sum = 0.0;
  for (double c : cycle) sum += c;
  const double med = 1e3 * quantile(cycle, 0.5);
  state.counters["cycle_med_ms"] = med;
  state.counters["cycle_p90_ms"] = 1e3 * quantile(cycle, 0.9);
  state.counters["cycle_max_ms"] = cycle.empty() ? 0.0 : 1e3 * *std::max_element(cycle.begin(), cycle.end());
  state.counters["cycle_mean_ms"] = cycle.empty() ? 0.0 : 1e3 * sum / static_cast<double>(cycle.size());
  state.counters["scan_med_ms"] = 1e3 * quantile(scan, 0.5);
  state.counters["step_med_ms"] = 1e3 * quantile(step, 0.5);
  state.counters["cycles"] = static_cast<double>(last.cycle.size());
  state.counters["same_as_episode"] = last.outcome == ref.outcome && last.cycles == ref.cycles ? 1.0 : 0.0;
  state.counters["goal"] = ref.outcome == Outcome::goal ? 1.0 : 0.0;
  state.counters["target_met"] = med <= target_ms ? 1.0 : 0.0;
  state.SetLabel(std::string(to_string(ref.outcome)) + ", " + std::to_string(ref.cycles) + " cycles");
}

void BM_RosEpisode(benchmark::State& state, const std::string& rel) {
  const Scenario sc = load_realistic(rel);
  const FusionOptions opt = sc.variant(sc.default_variant).options;
  double sim = 0.0, wall = 0.0, cpu = 0.0, cycle = 0.0;
  int n = 0;
  EpisodeResult r;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = thread_cpu_s();
    r = run_episode(sc, opt, sc.seed);
    cpu += thread_cpu_s() - c0;
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    sim += r.travel_time_s;
    cycle += r.cycle_time_mean_s;
    ++n;
    benchmark::DoNotOptimize(r);
  }
  const double x = wall > 0.0 ? sim / wall : 0.0;
  state.counters["sim_s"] = sim / n;
  state.counters["realtime_x"] = x;
  state.counters["realtime_cpu_x"] = cpu > 0.0 ? sim / cpu : 0.0;
  state.counters["cycle_ms"] = 1e3 * cycle / n;
  state.counters["goal"] = r.outcome == Outcome::goal ? 1.0 : 0.0;
  state.counters["target_met"] = x >= 50.0 ? 1.0 : 0.0;
  state.SetLabel(std::string(to_string(r.outcome)) + ", " + std::to_string(r.cycles) + " cycles");
}

/// One ScanMatcher::match() of a noiseless 360-beam, 8 m scan taken at the start of the
/// scenario, from a guess 0.1 m and 0.02 rad off, on the static map at the DWA's
/// resolution (what FusedController matches against). Counters: inliers, error_m (the
/// matched pose's distance to the truth).
void BM_ScanMatch(benchmark::State& state, const std::string& rel) {
  const Scenario sc = load_realistic(rel);
  const GridMap& known = sc.world->known;
  const GridMap fine = upsample_map(known, dwa_map_factor(known, sc.episode.dwa_map));
  const GridMap truth = upsample_map(sc.truth(), dwa_map_factor(known, sc.episode.dwa_map));
  ScanMatcher sm(fine);
  const Pose2 at = sc.task.start;
  LaserScan scan;
  scan.angle_min = -3.14159265358979;
  scan.angle_increment = 2.0 * 3.14159265358979 / 360.0;
  scan.range_max = 8.0;
  for (int i = 0; i < 360; ++i) {
    const double a = at.theta + scan.angle(static_cast<std::size_t>(i));
    scan.ranges.push_back(cast_ray_grid(truth, at.position(), Vec2{std::cos(a), std::sin(a)}, 8.0));
  }
  const Pose2 guess{at.x + 0.08, at.y - 0.06, at.theta + 0.02};
  const FusionOptions& opt = sc.variant(sc.default_variant).options;
  ScanMatch m;
  for (auto _ : state) {
    m = sm.match(scan, guess, opt.localisation);
    benchmark::DoNotOptimize(m);
  }
  state.counters["inliers"] = m.inliers;
  state.counters["error_m"] = distance(m.pose.position(), at.position());
}

BENCHMARK_CAPTURE(BM_ScanMatch, parking_garage, std::string("parking_garage.yaml"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ScanMatch, facility_0_05, std::string("facility/res_0.05/facility_scenario.yaml"))->Unit(benchmark::kMicrosecond);

BENCHMARK_CAPTURE(BM_Cycle, parking_garage, std::string("parking_garage.yaml"), 1.0)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_Cycle, facility_0_05, std::string("facility/res_0.05/facility_scenario.yaml"), 2.0)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_RosEpisode, depot, std::string("ros/depot.yaml"))->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_RosEpisode, tb3_sandbox, std::string("ros/tb3_sandbox.yaml"))
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_RosEpisode, smoothers_world, std::string("ros/smoothers_world.yaml"))
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_RosEpisode, map_circular, std::string("ros/map_circular.yaml"))
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
