#include "chargenav/sim/fused_controller.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "chargenav/core/error.hpp"
#include "chargenav/core/options.hpp"
#include "chargenav/local/goal_approach.hpp"
#include "chargenav/robot/footprint.hpp"

namespace chargenav {

namespace {

using Clock = std::chrono::steady_clock;

/// The observer of an unobserved controller: every hook is empty and inlined away.
struct NoObserver {
  void on_plan(double, PlanReason, const GlobalPlan&) {}
  void on_step(double, const Pose2&, const Twist2&, const ControlStep&, const DwaResult&) {}
};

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

}  // namespace

std::string_view to_string(PlanReason r) noexcept {
  switch (r) {
    case PlanReason::initial: return "initial";
    case PlanReason::blocked: return "blocked";
    case PlanReason::no_admissible: return "no_admissible";
    case PlanReason::no_progress: return "no_progress";
  }
  return "?";
}

std::string_view to_string(ControlMode m) noexcept {
  switch (m) {
    case ControlMode::dwa: return "dwa";
    case ControlMode::approach: return "approach";
    case ControlMode::rotate: return "rotate";
  }
  return "?";
}

void ControllerGoal::validate() const {
  require_finite(pose.x, "goal.pose.x");
  require_finite(pose.y, "goal.pose.y");
  require_finite(pose.theta, "goal.pose.theta");
  require_positive(tolerance_m, "goal.tolerance_m");
  require_positive(heading_tolerance_rad, "goal.heading_tolerance_rad");
}

FusedController::FusedController(const RobotModel& robot, const FusionOptions& options, GridMap known,
                                 const ControllerGoal& goal, int dwa_factor)
    : robot_(robot),
      opt_(options),
      goal_(goal),
      map_(std::move(known), dwa_factor),
      dwa_(robot, options.dwa),
      tracking_(options.tracking) {
  opt_.validate();
  goal_.validate();
  inflation_m_ = inflation_radius(robot_, opt_.inflation);
  reach_m_ = opt_.reach_radius_m > 0.0
                 ? opt_.reach_radius_m
                 : std::max(2.0 * map_.grid().resolution(), bounding_radius(covering_circles(robot_.footprint)));
}

double FusedController::heading_error(const Pose2& p) const noexcept {
  return std::abs(wrap_angle(p.theta - goal_.pose.theta));
}

bool FusedController::goal_reached(const Pose2& p) const noexcept {
  // NB: the position within tolerance and, if the goal has a heading, the heading too.
  return distance(p.position(), goal_.pose.position()) <= goal_.tolerance_m &&
         (!goal_.heading || heading_error(p) <= goal_.heading_tolerance_rad);
}

void FusedController::set_goal(const ControllerGoal& goal) {
  goal.validate();
  goal_ = goal;
  plan_ = GlobalPlan{};
  path_ = GlobalPath{};
}

std::span<const Cell> FusedController::perceive_(const Perception& p, const Pose2& pose) {
  // NB: the scan is tracked against the known map before its returns are marked in it.
  if (p.scan != nullptr) {
    tracking_.process(*p.scan, pose, map_.dwa_grid(), map_.dwa_field());
    tracking_on_ = true;
  } else if (!p.detections.empty()) {
    tracking_.process(p.detections_stamp, p.detections);
    tracking_on_ = true;
  }
  return map_.add_obstacles(p.obstacle_cells);
}

std::span<const MovingObstacle> FusedController::moving_(double t, const Perception& p) {
  if (!tracking_on_) return p.moving;
  const std::span<const MovingObstacle> tracks = tracking_.obstacles(t);
  moving_buf_.assign(p.moving.begin(), p.moving.end());
  moving_buf_.insert(moving_buf_.end(), tracks.begin(), tracks.end());
  return moving_buf_;
}

bool FusedController::start(double t, const Pose2& pose, const Perception& perception) {
  if (observer_ != nullptr) return start_(t, pose, perception, *observer_);
  NoObserver none;
  return start_(t, pose, perception, none);
}

ControlStep FusedController::step(double t, const Pose2& pose, const Twist2& twist, const Perception& perception) {
  if (observer_ != nullptr) return step_(t, pose, twist, perception, *observer_);
  NoObserver none;
  return step_(t, pose, twist, perception, none);
}

template <class Observer>
bool FusedController::start_(double t, const Pose2& pose, const Perception& p, Observer& obs) {
  (void)perceive_(p, pose);
  plan_ = plan_global(map_.grid(), map_.update_field(), pose.position(), goal_.pose.position(), robot_, opt_);
  obs.on_plan(t, PlanReason::initial, plan_);
  path_ = GlobalPath(plan_.path);
  key_ = 0;
  path_s_ = best_s_ = 0.0;
  t_best_s_ = t;
  no_adm_streak_ = 0;
  last_replan_ = -std::numeric_limits<double>::infinity();
  rotating_ = false;
  return plan_.found;
}

template <class Observer>
ControlStep FusedController::step_(double t, const Pose2& pose, const Twist2& twist, const Perception& p,
                                   Observer& obs) {
  if (!plan_.found) throw std::logic_error("FusedController::step: no global plan (start() found no path)");
  ControlStep out;
  const Vec2 goal = goal_.pose.position();
  const double dgoal = distance(pose.position(), goal);
  const double T = opt_.dwa.control_period_s;

  // Sensed obstacles into the known map.
  const std::span<const Cell> revealed = perceive_(p, pose);
  out.new_obstacle_cells = static_cast<int>(revealed.size());

  // Re-plan triggers.
  const ReplanOptions& rp = opt_.replan;
  bool replan = false;
  PlanReason why = PlanReason::initial;
  const bool may = t - last_replan_ >= rp.min_interval_s;
  if (rp.on_blocked && !revealed.empty() && path_blocked(path_, path_s_, revealed, map_.grid(), inflation_m_)) {
    replan = true;
    why = PlanReason::blocked;
  } else if (may && rp.no_admissible_cycles > 0 && no_adm_streak_ >= rp.no_admissible_cycles) {
    replan = true;
    why = PlanReason::no_admissible;
  } else if (may && rp.no_progress_s > 0.0 && t - t_best_s_ >= rp.no_progress_s) {
    replan = true;
    why = PlanReason::no_progress;
  }
  if (replan) {
    GlobalPlan np = plan_global(map_.grid(), map_.update_field(), pose.position(), goal, robot_, opt_);
    obs.on_plan(t, why, np);
    last_replan_ = t;
    out.replanned = true;
    out.replan_reason = why;
    out.replan_found = np.found;
    if (np.found) {
      plan_ = std::move(np);
      path_ = GlobalPath(plan_.path);
      key_ = 0;
      path_s_ = 0.0;
      best_s_ = 0.0;
    }
    t_best_s_ = t;
    no_adm_streak_ = 0;
  }

  // Progress along the path and the key point.
  const PathProjection pr = path_.project(pose.position(), path_s_ - 1.0, path_s_ + std::max(2.0, 3.0 * reach_m_));
  path_s_ = pr.s;
  if (path_s_ > best_s_ + rp.progress_min_m) {
    best_s_ = path_s_;
    t_best_s_ = t;
  }
  const auto& kps = plan_.key_points;
  while (key_ + 1 < kps.size() && (distance(pose.position(), kps[key_].point) <= reach_m_ || path_s_ >= kps[key_].s))
    ++key_;

  // The final approach (local/goal_approach.hpp): rotate in place at the goal position,
  // or (holonomic) translate straight to it when the line is clear; else the DWA.
  DwaContext ctx;
  ctx.pose = pose;
  ctx.velocity = twist;
  ctx.local_target = kps[key_].point;
  ctx.goal = goal;
  ctx.path = &path_;
  ctx.path_hint_s = path_s_;
  ctx.obstacles = ObstacleView{&map_.dwa_grid(), &map_.dwa_field(), moving_(t, p)};
  const auto d0 = Clock::now();
  const GoalApproachOptions& ap = opt_.approach;
  const double settle = robot_.holonomic() ? ap.settle_share * goal_.tolerance_m : goal_.tolerance_m;
  DwaResult dr;
  bool decided = false;
  if (ap.enabled) {
    if (rotating_ && dgoal > goal_.tolerance_m) rotating_ = false;  // pushed away: approach again
    if (!rotating_ && goal_.heading && dgoal <= settle && heading_error(pose) > goal_.heading_tolerance_rad)
      rotating_ = true;
    if (rotating_) {
      dr = dwa_.check(ctx, rotate_in_place_twist(robot_, pose, twist, goal_.pose.theta, T));
      if (dr.status == DwaStatus::ok) {
        decided = true;
        out.mode = ControlMode::rotate;
      }
    } else if (robot_.holonomic() && dgoal <= ap.distance_m && dgoal > settle) {
      // The whole segment to the goal must be safe (the footprint swept along it at
      // the current heading: a rollout of the twist that ends at the goal), and the
      // command admissible.
      const double hz = opt_.dwa.rollout.horizon_s;
      const double c = std::cos(pose.theta), sn = std::sin(pose.theta);
      const Vec2 dw = goal - pose.position();
      const Twist2 line{(c * dw.x + sn * dw.y) / hz, (-sn * dw.x + c * dw.y) / hz, 0.0};
      const DwaResult lr = dwa_.check(ctx, line);
      if (lr.candidates[0].safe_time >= hz - 1e-9) {
        dr = dwa_.check(ctx, straight_line_twist(robot_, pose, twist, goal, T));
        if (dr.status == DwaStatus::ok) {
          decided = true;
          out.mode = ControlMode::approach;
        }
      }
    }
  }
  if (!decided) dr = dwa_.plan(ctx);
  out.dwa_time_s = std::chrono::duration<double>(Clock::now() - d0).count();
  out.command = dr.command;
  out.dwa_status = dr.status;
  out.heading_weight = dr.heading_weight;
  if (dr.status != DwaStatus::ok) ++no_adm_streak_;
  else no_adm_streak_ = 0;
  out.key_index = key_;
  out.target = kps[key_].point;
  out.path_s = path_s_;
  obs.on_step(t, pose, twist, out, dr);
  return out;
}

}  // namespace chargenav
