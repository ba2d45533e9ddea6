#include "chargenav/sim/episode.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <numeric>
#include <span>
#include <cstring>
#include <string>
#include <vector>

#include <sys/stat.h>
#include <unistd.h>

#include "chargenav/core/atomic_file.hpp"
#include "chargenav/core/error.hpp"
#include "chargenav/local/global_path.hpp"
#include "chargenav/local/goal_approach.hpp"
#include "chargenav/robot/kinematics.hpp"
#include "chargenav/robot/motion.hpp"
#include "chargenav/sim/sensing.hpp"
#include "chargenav/sim/world.hpp"

namespace chargenav {

namespace {

using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

enum class ReplanReason { none, blocked, no_admissible, no_progress };
const char* reason_name(ReplanReason r) {
  switch (r) {
    case ReplanReason::none: return "initial";
    case ReplanReason::blocked: return "blocked";
    case ReplanReason::no_admissible: return "no_admissible";
    case ReplanReason::no_progress: return "no_progress";
  }
  return "?";
}

/// Rounds for the trace (keeps it a few MB).
struct Rounder {
  double scale = 1e4;
  double operator()(double v) const {
    if (!std::isfinite(v)) return v;
    return std::round(v * scale) / scale;
  }
};

json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

/// True when the path, from arc length s_from on, passes within `radius` of one of
/// the newly revealed cells (the way is blocked: SPEC section 4's re-planning trigger).
bool path_blocked(const GlobalPath& path, double s_from, std::span<const Cell> cells, const GridMap& map,
                  double radius) {
  const auto pts = path.points();
  const auto s = path.arc_lengths();
  const double res = map.resolution();
  for (const Cell& c : cells) {
    const Vec2 lo{map.origin().x + c.x * res, map.origin().y + c.y * res};
    const Vec2 hi = lo + Vec2{res, res};
    const Vec2 mid = (lo + hi) * 0.5;
    for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
      if (s[i + 1] < s_from) continue;
      // Broad phase: the segment's midpoint is far from the cell.
      const double half = 0.5 * (s[i + 1] - s[i]);
      if (distance((pts[i] + pts[i + 1]) * 0.5, mid) > half + radius + res) continue;
      if (segment_box_distance(pts[i], pts[i + 1], lo, hi) < radius) return true;
    }
  }
  return false;
}

json xy(Vec2 p, const Rounder& r) { return json::array({r(p.x), r(p.y)}); }
json pose_json(const Pose2& p, const Rounder& r) { return json::array({r(p.x), r(p.y), r(p.theta)}); }
json twist_json(const Twist2& t, const Rounder& r) { return json::array({r(t.vx), r(t.vy), r(t.wz)}); }

json points_json(std::span<const Vec2> pts, const Rounder& r) {
  json a = json::array();
  for (const Vec2& p : pts) a.push_back(xy(p, r));
  return a;
}

json plan_json(const GlobalPlan& gp, double t, ReplanReason why, const Rounder& r) {
  json j;
  j["t"] = r(t);
  j["reason"] = reason_name(why);
  j["found"] = gp.found;
  j["message"] = gp.message;
  j["inflation_m"] = gp.inflation_m;
  j["smoothed"] = gp.smoothed;
  j["smooth_status"] = std::string(to_string(gp.smooth_status));
  j["smooth_message"] = gp.smooth_message;
  j["length_m"] = r(gp.length_m);
  j["raw_length_m"] = r(gp.raw_length_m);
  j["plan_time_s"] = gp.plan_time_s;
  j["expanded"] = gp.stats.expanded;
  j["raw"] = points_json(gp.raw, r);
  j["path"] = points_json(gp.path, r);
  json k = json::array();
  for (const KeyPoint& kp : gp.key_points) k.push_back(json::array({r(kp.point.x), r(kp.point.y), r(kp.s)}));
  j["key_points"] = k;
  return j;
}

json map_json(const GridMap& m) {
  json j;
  j["width"] = m.width();
  j["height"] = m.height();
  j["resolution"] = m.resolution();
  j["origin"] = json::array({m.origin().x, m.origin().y});
  json rows = json::array();
  for (int y = m.height() - 1; y >= 0; --y) {
    std::string row(static_cast<std::size_t>(m.width()), '.');
    for (int x = 0; x < m.width(); ++x)
      if (m.blocked(Cell{x, y})) row[static_cast<std::size_t>(x)] = '#';
    rows.push_back(row);
  }
  j["rows"] = rows;
  return j;
}

json trajectory_json(const Trajectory& tr, int stride, const Rounder& r) {
  json a = json::array();
  const std::size_t n = tr.poses.size();
  for (std::size_t k = 0; k < n; k += static_cast<std::size_t>(stride)) a.push_back(xy(tr.poses[k].position(), r));
  if (n > 0 && (n - 1) % static_cast<std::size_t>(stride) != 0) a.push_back(xy(tr.poses[n - 1].position(), r));
  return a;
}

/// The candidates kept in a trace step: the chosen one, the best admissible ones, then
/// evenly spread others (the shape of the window), up to `max`.
std::vector<int> pick_candidates(const DwaResult& d, int max) {
  std::vector<int> out;
  const int n = static_cast<int>(d.candidates.size());
  if (max <= 0 || n == 0) return out;
  std::vector<char> taken(static_cast<std::size_t>(n), 0);
  auto take = [&](int i) {
    if (static_cast<int>(out.size()) < max && !taken[static_cast<std::size_t>(i)]) {
      taken[static_cast<std::size_t>(i)] = 1;
      out.push_back(i);
    }
  };
  if (d.chosen >= 0) take(d.chosen);
  std::vector<int> adm;
  for (int i = 0; i < n; ++i)
    if (d.candidates[static_cast<std::size_t>(i)].admissible) adm.push_back(i);
  std::sort(adm.begin(), adm.end(), [&](int a, int b) {
    return d.candidates[static_cast<std::size_t>(a)].total > d.candidates[static_cast<std::size_t>(b)].total;
  });
  for (std::size_t k = 0; k < adm.size() && static_cast<int>(out.size()) < (max + 1) / 2; ++k) take(adm[k]);
  const int rest = max - static_cast<int>(out.size());
  if (rest > 0) {
    const double stride = static_cast<double>(n) / rest;
    for (int k = 0; k < rest; ++k) take(std::min(n - 1, static_cast<int>(k * stride)));
  }
  return out;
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
  if (max_candidates < 0 || max_candidates > 100000) throw InvalidInput("trace.max_candidates: expected 0..100000");
  if (pose_stride < 1) throw InvalidInput("trace.pose_stride: expected >= 1");
  if (decimals < 0 || decimals > 12) throw InvalidInput("trace.decimals: expected 0..12");
  if (max_steps < 1) throw InvalidInput("trace.max_steps: expected >= 1");
}

EpisodeResult run_episode(const Scenario& sc, Preset preset) {
  return run_episode(sc, sc.options(preset), sc.seed);
}

EpisodeResult run_episode(const Scenario& sc, const FusionOptions& opt_in, std::uint64_t seed, json* trace,
                          const TraceOptions& topt) {
  const auto wall0 = Clock::now();
  sc.validate(/*check_start_footprint=*/false);  // checked below against the World's own field
  const EpisodeOptions& eo = sc.episode;
  FusionOptions opt = opt_in;
  opt.dwa.control_period_s = eo.control_period_s;  // NB: the DWA's window is the episode's period
  opt.validate();
  topt.validate();
  if (trace != nullptr && eo.max_cycle_count() > static_cast<double>(topt.max_steps))
    throw InvalidInput("trace: time_limit_s / control_period_s = " + std::to_string(std::llround(eo.max_cycle_count())) +
                       " cycles is more than the limit of " + std::to_string(topt.max_steps) +
                       " trace steps (TraceOptions::max_steps); shorten time_limit_s to trace this episode");
  const Rounder rd{std::pow(10.0, topt.decimals)};
  const RobotModel& robot = sc.robot;

  World world(sc.truth(), sc.moving, seed, eo.world);
  if (world.static_distance(place_footprint(robot.footprint, sc.start)) <= eo.contact_tolerance_m)
    throw InvalidInput("scenario: the robot's footprint at the start touches an obstacle or the map edge");
  const int dwa_factor = dwa_map_factor(sc.known, eo.dwa_map);
  KnownMap known(sc.known, world.grid(), dwa_factor);
  DwaPlanner dwa(robot, opt.dwa);
  const double r_infl = inflation_radius(robot, opt.inflation);
  const double reach = opt.reach_radius_m > 0.0
                           ? opt.reach_radius_m
                           : std::max(2.0 * sc.known.resolution(), bounding_radius(covering_circles(robot.footprint)));
  const Vec2 goal = sc.goal.position();
  // NB: the goal is reached when the position is within tolerance and, if the
  // scenario's goal has a heading, the heading too.
  auto heading_error = [&](const Pose2& p) { return std::abs(wrap_angle(p.theta - sc.goal.theta)); };
  auto at_goal = [&](const Pose2& p) {
    return distance(p.position(), goal) <= eo.goal_tolerance_m &&
           (!sc.goal_heading || heading_error(p) <= eo.goal_heading_tolerance_rad);
  };
  const GoalApproachOptions& ap = opt.approach;
  const double settle = robot.holonomic() ? ap.settle_share * eo.goal_tolerance_m : eo.goal_tolerance_m;
  bool rotating = false;
  const double range = eo.sensor.range_m;
  const double T = eo.control_period_s;
  const double h = T / eo.physics_substeps;

  EpisodeResult res;
  res.preset = opt.preset;
  res.seed = seed;
  res.goal_heading_checked = sc.goal_heading;
  const double cap = eo.world.clearance_cap_m;
  res.min_static_clearance_m = cap;
  res.min_moving_clearance_m = cap;

  json steps = json::array(), plans = json::array(), events = json::array();

  Pose2 pose = sc.start;
  Twist2 twist{};
  double t = 0.0;
  std::vector<MovingObstacle> seen;
  std::vector<int> seen_idx;
  std::vector<MovingObstacle> prev_moving;  // the moving obstacles before a physics step

  // 0. Look around, then plan.
  {
    const auto rev = known.sense(pose.position(), range);
    res.revealed_cells += static_cast<int>(rev.size());
  }
  GlobalPlan plan = plan_global(known.grid(), known.update_field(), pose.position(), goal, robot, opt);
  res.initial_plan_time_s = plan.plan_time_s;
  if (trace) plans.push_back(plan_json(plan, 0.0, ReplanReason::none, rd));
  bool done = false;
  if (!plan.found) {
    res.outcome = Outcome::no_path;
    res.message = "no initial global path: " + plan.message;
    done = true;
  } else {
    res.global_path_length_m = plan.length_m;
    res.key_points = static_cast<int>(plan.key_points.size());
  }
  GlobalPath gpath(plan.path);
  std::size_t key = 0;
  double path_s = 0.0, best_s = 0.0, t_best_s = 0.0;
  double best_goal = distance(pose.position(), goal), t_best_goal = 0.0;
  int no_adm_streak = 0;
  double last_replan = -std::numeric_limits<double>::infinity();
  bool in_contact = false;
  double cycle_sum = 0.0, dwa_sum = 0.0;

  auto end_with = [&](Outcome o, std::string msg) {
    res.outcome = o;
    res.message = std::move(msg);
    done = true;
  };

  while (!done) {
    // 1. End checks.
    const double dgoal = distance(pose.position(), goal);
    if (at_goal(pose)) {
      end_with(Outcome::goal, "reached the goal");
      break;
    }
    if (t >= eo.time_limit_s - 1e-9) {
      end_with(Outcome::timeout, "time limit reached");
      break;
    }
    if (dgoal < best_goal - eo.stuck_min_progress_m) {
      best_goal = dgoal;
      t_best_goal = t;
    } else if (t - t_best_goal >= eo.stuck_time_s) {
      end_with(Outcome::stuck, "no progress toward the goal for " + std::to_string(eo.stuck_time_s) + " s");
      break;
    }

    const auto c0 = Clock::now();
    // 2. Sense.
    const std::span<const Cell> revealed = known.sense(pose.position(), range);
    res.revealed_cells += static_cast<int>(revealed.size());
    seen.clear();
    seen_idx.clear();
    const auto truth_moving = world.moving();
    for (std::size_t i = 0; i < truth_moving.size(); ++i)
      if (moving_in_range(truth_moving[i], pose.position(), range)) {
        seen.push_back(truth_moving[i]);
        seen_idx.push_back(static_cast<int>(i));
      }

    // 3. Re-plan triggers.
    ReplanReason why = ReplanReason::none;
    const bool may = t - last_replan >= opt.replan.min_interval_s;
    if (opt.replan.on_blocked && !revealed.empty() &&
        path_blocked(gpath, path_s, revealed, known.grid(), r_infl))
      why = ReplanReason::blocked;
    else if (may && opt.replan.no_admissible_cycles > 0 && no_adm_streak >= opt.replan.no_admissible_cycles)
      why = ReplanReason::no_admissible;
    else if (may && opt.replan.no_progress_s > 0.0 && t - t_best_s >= opt.replan.no_progress_s)
      why = ReplanReason::no_progress;
    if (why != ReplanReason::none) {
      GlobalPlan np = plan_global(known.grid(), known.update_field(), pose.position(), goal, robot, opt);
      last_replan = t;
      ++res.replans;
      if (why == ReplanReason::blocked) ++res.replans_blocked;
      if (why == ReplanReason::no_admissible) ++res.replans_no_admissible;
      if (why == ReplanReason::no_progress) ++res.replans_no_progress;
      if (trace) {
        plans.push_back(plan_json(np, t, why, rd));
        events.push_back({{"t", rd(t)}, {"type", "replan"}, {"reason", reason_name(why)}, {"found", np.found}});
      }
      if (np.found) {
        plan = std::move(np);
        gpath = GlobalPath(plan.path);
        key = 0;
        path_s = 0.0;
        best_s = 0.0;
      } else {
        ++res.replan_failures;
      }
      t_best_s = t;
      no_adm_streak = 0;
    }

    // 4. Progress along the path and the key point.
    const PathProjection pr = gpath.project(pose.position(), path_s - 1.0, path_s + std::max(2.0, 3.0 * reach));
    path_s = pr.s;
    if (path_s > best_s + opt.replan.progress_min_m) {
      best_s = path_s;
      t_best_s = t;
    }
    const auto& kps = plan.key_points;
    while (key + 1 < kps.size() && (distance(pose.position(), kps[key].point) <= reach || path_s >= kps[key].s)) ++key;

    // 5. DWA.
    DwaContext ctx;
    ctx.pose = pose;
    ctx.velocity = twist;
    ctx.local_target = kps[key].point;
    ctx.goal = goal;
    ctx.path = &gpath;
    ctx.path_hint_s = path_s;
    ctx.obstacles = ObstacleView{&known.dwa_grid(), &known.dwa_field(), seen};
    const auto d0 = Clock::now();
    // Final approach (local/goal_approach.hpp): rotate in place at the goal position,
    // or (holonomic) translate straight to it when the line is clear; else the DWA.
    const char* mode = "dwa";
    DwaResult dr;
    bool decided = false;
    if (ap.enabled) {
      if (rotating && dgoal > eo.goal_tolerance_m) rotating = false;  // pushed away: approach again
      if (!rotating && sc.goal_heading && dgoal <= settle && heading_error(pose) > eo.goal_heading_tolerance_rad)
        rotating = true;
      if (rotating) {
        dr = dwa.check(ctx, rotate_in_place_twist(robot, pose, twist, sc.goal.theta, T));
        if (dr.status == DwaStatus::ok) {
          decided = true;
          mode = "rotate";
          ++res.rotate_cycles;
        }
      } else if (robot.holonomic() && dgoal <= ap.distance_m && dgoal > settle) {
        // The whole segment to the goal must be safe (the footprint swept along it at
        // the current heading: a rollout of the twist that ends at the goal), and the
        // command admissible.
        const double hz = opt.dwa.rollout.horizon_s;
        const double c = std::cos(pose.theta), sn = std::sin(pose.theta);
        const Vec2 dw = goal - pose.position();
        const Twist2 line{(c * dw.x + sn * dw.y) / hz, (-sn * dw.x + c * dw.y) / hz, 0.0};
        const DwaResult lr = dwa.check(ctx, line);
        if (lr.candidates[0].safe_time >= hz - 1e-9) {
          dr = dwa.check(ctx, straight_line_twist(robot, pose, twist, goal, T));
          if (dr.status == DwaStatus::ok) {
            decided = true;
            mode = "approach";
            ++res.approach_cycles;
          }
        }
      }
    }
    if (!decided) dr = dwa.plan(ctx);
    const auto c1 = Clock::now();
    const Twist2 cmd = dr.command;
    if (dr.status != DwaStatus::ok) {
      ++no_adm_streak;
      ++res.no_admissible_cycles;
    } else {
      no_adm_streak = 0;
    }
    const double ct = seconds(c0, c1);
    cycle_sum += ct;
    dwa_sum += seconds(d0, c1);
    res.cycle_time_max_s = std::max(res.cycle_time_max_s, ct);
    ++res.cycles;

    if (trace) {
      json s;
      s["t"] = rd(t);
      s["pose"] = pose_json(pose, rd);
      s["twist"] = twist_json(twist, rd);
      s["command"] = twist_json(cmd, rd);
      if (robot.kind == DriveKind::mecanum) {
        const MecanumWheels w = mecanum_inverse(robot.mecanum, cmd);
        s["wheels"] = json::array({rd(w[0]), rd(w[1]), rd(w[2]), rd(w[3])});
      } else {
        const DiffWheels w = diff_inverse(robot.diff, cmd);
        s["wheels"] = json::array({rd(w.left), rd(w.right)});
      }
      s["target"] = xy(kps[key].point, rd);
      s["key_index"] = key;
      s["plan_index"] = plans.size() - 1;
      s["path_s"] = rd(path_s);
      s["dwa_status"] = std::string(to_string(dr.status));
      s["mode"] = mode;
      s["heading_error"] = rd(heading_error(pose));
      s["heading_weight"] = rd(dr.heading_weight);
      json mv = json::array();
      for (const MovingObstacle& o : truth_moving)
        mv.push_back(json::array({rd(o.position.x), rd(o.position.y), rd(o.velocity.x), rd(o.velocity.y)}));
      s["moving"] = mv;
      s["seen"] = seen_idx;
      if (!revealed.empty()) {
        json rc = json::array();
        for (const Cell& c : revealed) rc.push_back(json::array({c.x, c.y}));
        s["revealed"] = rc;
      }
      s["chosen"] = dr.chosen >= 0 ? trajectory_json(dr.trajectory(dr.chosen), 1, rd) : json(nullptr);
      json cands = json::array();
      for (const int i : pick_candidates(dr, topt.max_candidates)) {
        const DwaCandidate& c = dr.candidates[static_cast<std::size_t>(i)];
        json raw = json::array(), nrm = json::array();
        for (int k = 0; k < kCriticCount; ++k) {
          raw.push_back(rd(c.raw[static_cast<std::size_t>(k)]));
          nrm.push_back(rd(c.normalised[static_cast<std::size_t>(k)]));
        }
        cands.push_back({{"twist", twist_json(c.twist, rd)},
                         {"total", rd(c.total)},
                         {"admissible", c.admissible},
                         {"raw", std::move(raw)},
                         {"normalised", std::move(nrm)},
                         {"clearance", num(rd(std::min(c.min_clearance, 1e6)))},
                         {"poses", trajectory_json(dr.trajectory(i), topt.pose_stride, rd)}});
      }
      s["candidates"] = cands;
      s["candidate_count"] = dr.candidates.size();
      s["cycle_time_s"] = ct;
      steps.push_back(std::move(s));
    }

    // 6. Physics.
    for (int k = 0; k < eo.physics_substeps && !done; ++k) {
      const Pose2 prev_pose = pose;
      prev_moving.assign(world.moving().begin(), world.moving().end());
      if (eo.actuation == Actuation::ramp) twist = accelerate_toward(robot, twist, cmd, h);
      else if (k == 0) twist = accelerate_toward(robot, twist, cmd, T);
      if (!robot.holonomic()) twist.vy = 0.0;
      const Pose2 next = integrate_twist(pose, twist, h);
      res.travel_length_m += distance(pose.position(), next.position());
      pose = next;
      world.step(h);
      t += h;
      const PlacedFootprint fp = place_footprint(robot.footprint, pose);
      // NB: the exact test only runs when the cheap lower bound could lower the
      // minimum or mean a contact; otherwise the bound stands in (it is > both).
      const double lb = world.static_lower_bound(fp);
      const double ds = lb > res.min_static_clearance_m && lb > eo.contact_tolerance_m ? lb : world.static_distance(fp);
      const double dm = world.moving_distance(fp);
      res.min_static_clearance_m = std::min(res.min_static_clearance_m, ds);
      res.min_moving_clearance_m = std::min(res.min_moving_clearance_m, dm);
      const bool contact = std::min(ds, dm) <= eo.contact_tolerance_m;
      if (contact && !in_contact) {
        ++res.collisions;
        // Active or passive (docs/simulation.md): did the robot's own motion over this
        // step bring it closer to an obstacle it now touches?
        const ContactCause why_hit = contact_cause(place_footprint(robot.footprint, prev_pose), fp,
                                                   ds <= eo.contact_tolerance_m, prev_moving, world.moving(),
                                                   eo.contact_tolerance_m);
        const bool active = why_hit.active;
        const double closing = why_hit.closing_m;
        if (active) ++res.collisions_active;
        else ++res.collisions_passive;
        if (trace)
          events.push_back({{"t", rd(t)},
                            {"type", "collision"},
                            {"with", ds <= eo.contact_tolerance_m ? "static" : "moving"},
                            {"kind", active ? "active" : "passive"},
                            {"robot_closing_m", rd(closing)},
                            {"twist", twist_json(twist, rd)},
                            {"pose", pose_json(pose, rd)}});
        if (eo.on_collision == CollisionPolicy::stop)
          end_with(Outcome::collision, std::string("collision with a ") +
                                           (ds <= eo.contact_tolerance_m ? "static" : "moving") + " obstacle");
      }
      in_contact = contact;
      if (!done && at_goal(pose)) end_with(Outcome::goal, "reached the goal");
    }
  }

  res.success = res.outcome == Outcome::goal && res.collisions == 0;
  res.travel_time_s = t;
  res.min_clearance_m = std::min(res.min_static_clearance_m, res.min_moving_clearance_m);
  res.cycle_time_mean_s = res.cycles > 0 ? cycle_sum / res.cycles : 0.0;
  res.dwa_time_mean_s = res.cycles > 0 ? dwa_sum / res.cycles : 0.0;
  res.final_goal_distance_m = distance(pose.position(), goal);
  res.final_heading_error_rad = heading_error(pose);
  res.mean_speed_mps = t > 0.0 ? res.travel_length_m / t : 0.0;
  res.wall_time_s = seconds(wall0, Clock::now());

  if (trace) {
    json& j = *trace;
    j = json::object();
    j["schema"] = "chargenav-trace/1";
    j["scenario"] = scenario_json(sc);
    j["preset"] = std::string(to_string(opt.preset));
    j["seed"] = seed;
    j["options"] = fusion_options_json(opt);
    j["trace_options"] = {{"max_candidates", topt.max_candidates}, {"pose_stride", topt.pose_stride},
                          {"decimals", topt.decimals}};
    json critic_names = json::array();
    for (int k = 0; k < kCriticCount; ++k) critic_names.push_back(std::string(critic_name(static_cast<CriticId>(k))));
    j["critics"] = std::move(critic_names);
    j["map"] = map_json(sc.known);
    json uc = json::array();
    for (const Cell& c : sc.unknown_cells) uc.push_back(json::array({c.x, c.y}));
    j["unknown_cells"] = uc;
    json mo = json::array();
    const auto specs = world.moving_spec();
    for (std::size_t i = 0; i < specs.size(); ++i) {
      const MovingObstacleSpec& sp = sc.moving[static_cast<std::size_t>(specs[i])];
      mo.push_back({{"name", sp.name},
                    {"spec", specs[i]},
                    {"shape", sp.shape == ObstacleShape::circle ? "circle" : "square"},
                    {"size", sp.size},
                    {"motion", std::string(to_string(sp.motion))}});
    }
    j["moving_obstacles"] = mo;
    j["control_period_s"] = T;
    j["inflation_radius_m"] = r_infl;
    j["reach_radius_m"] = reach;
    j["dwa_map_factor"] = dwa_factor;
    j["goal_tolerance_m"] = eo.goal_tolerance_m;
    j["goal_heading"] = sc.goal_heading;
    j["goal_heading_tolerance_rad"] = eo.goal_heading_tolerance_rad;
    j["global_paths"] = std::move(plans);
    j["events"] = std::move(events);
    j["steps"] = std::move(steps);
    j["final"] = {{"t", rd(t)}, {"pose", pose_json(pose, rd)}, {"twist", twist_json(twist, rd)}};
    j["result"] = episode_result_json(res);
  }
  return res;
}

json episode_result_json(const EpisodeResult& r) {
  json j;
  j["success"] = r.success;
  j["outcome"] = std::string(to_string(r.outcome));
  j["message"] = r.message;
  j["preset"] = std::string(to_string(r.preset));
  j["seed"] = r.seed;
  j["collisions"] = r.collisions;
  j["collisions_active"] = r.collisions_active;
  j["collisions_passive"] = r.collisions_passive;
  j["travel_length_m"] = r.travel_length_m;
  j["travel_time_s"] = r.travel_time_s;
  j["min_clearance_m"] = num(r.min_clearance_m);
  j["min_static_clearance_m"] = num(r.min_static_clearance_m);
  j["min_moving_clearance_m"] = num(r.min_moving_clearance_m);
  j["replans"] = r.replans;
  j["replans_blocked"] = r.replans_blocked;
  j["replans_no_admissible"] = r.replans_no_admissible;
  j["replans_no_progress"] = r.replans_no_progress;
  j["replan_failures"] = r.replan_failures;
  j["cycles"] = r.cycles;
  j["cycle_time_mean_s"] = r.cycle_time_mean_s;
  j["cycle_time_max_s"] = r.cycle_time_max_s;
  j["dwa_time_mean_s"] = r.dwa_time_mean_s;
  j["initial_plan_time_s"] = r.initial_plan_time_s;
  j["global_path_length_m"] = r.global_path_length_m;
  j["key_points"] = r.key_points;
  j["no_admissible_cycles"] = r.no_admissible_cycles;
  j["revealed_cells"] = r.revealed_cells;
  j["final_goal_distance_m"] = r.final_goal_distance_m;
  j["final_heading_error_rad"] = r.final_heading_error_rad;
  j["goal_heading_checked"] = r.goal_heading_checked;
  j["approach_cycles"] = r.approach_cycles;
  j["rotate_cycles"] = r.rotate_cycles;
  j["mean_speed_mps"] = r.mean_speed_mps;
  j["wall_time_s"] = r.wall_time_s;
  j["realtime_factor"] = r.wall_time_s > 0.0 ? json(r.travel_time_s / r.wall_time_s) : json(nullptr);
  return j;
}

void write_json_atomic(const std::string& path, const json& j) { write_file_atomic(path, j.dump() + "\n"); }

}  // namespace chargenav
