/// The parts of FusedController::step (fused_controller.cpp) that need no observer:
/// the re-plan triggers, the progress and the key point, the final approach, and the
/// recovery's back_up direction. Split from step_() and begin_action_() to keep each
/// function short (tests/style/size_limits.py).
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <span>

#include "chargenav/fusion/fused_controller.hpp"
#include "chargenav/local/goal_approach.hpp"
#include "chargenav/robot/motion.hpp"

namespace chargenav {

namespace {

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

std::optional<PlanReason> FusedController::replan_trigger_(double t, std::span<const Cell> revealed) const {
  const ReplanOptions& rp = opt_.replan;
  const bool may = t - last_replan_ >= rp.min_interval_s;
  // NB: a lidar marks (and clears) cells every scan, many of them transient (a slow
  // obstacle standing for a moment, a return through a noisy pose): its blocked trigger
  // keeps the re-plan interval too. The ideal sensor reveals each cell once.
  const bool may_block = !tracking_on_ || may;
  if (rp.on_blocked && may_block && !revealed.empty() &&
      path_blocked(path_, path_s_, revealed, map_.grid(), inflation_m_))
    return PlanReason::blocked;
  if (may && rp.no_admissible_cycles > 0 && no_adm_streak_ >= rp.no_admissible_cycles) return PlanReason::no_admissible;
  if (may && progress_.stalled(t)) return PlanReason::no_progress;
  return std::nullopt;
}

bool FusedController::track_progress_(double t, const Pose2& pose) {
  const PathProjection pr = path_.project(pose.position(), path_s_ - 1.0, path_s_ + std::max(2.0, 3.0 * reach_m_));
  path_s_ = pr.s;
  bool progressed = false;
  if (const double best = progress_.best(); progress_.update(t, path_s_)) {
    rec_progress_ += path_s_ - best;
    progressed = true;
  }
  if (rec_progress_ >= opt_.recovery.reset_progress_m && rec_action_ == RecoveryAction::none) {
    rec_attempts_ = 0;  // got on: the next recovery starts the count again
    rec_progress_ = 0.0;
  }
  const auto& kps = plan_.key_points;
  while (key_ + 1 < kps.size() && (distance(pose.position(), kps[key_].point) <= reach_m_ || path_s_ >= kps[key_].s))
    ++key_;
  return progressed;
}

bool FusedController::final_approach_(const DwaContext& ctx, const Pose2& pose, const Twist2& twist, ControlStep& out,
                                      DwaResult& dr) {
  const GoalApproachOptions& ap = opt_.approach;
  const Vec2 goal = goal_.pose.position();
  const double dgoal = distance(pose.position(), goal);
  const double T = opt_.dwa.control_period_s;
  const double settle = robot_.holonomic() ? ap.settle_share * goal_.tolerance_m : goal_.tolerance_m;
  if (rotating_ && dgoal > goal_.tolerance_m) rotating_ = false;  // pushed away: approach again
  if (!rotating_ && goal_.heading && dgoal <= settle && heading_error(pose) > goal_.heading_tolerance_rad)
    rotating_ = true;
  if (rotating_) {
    dr = dwa_.check(ctx, rotate_in_place_twist(robot_, pose, twist, goal_.pose.theta, T));
    if (dr.status != DwaStatus::ok) return false;
    out.mode = ControlMode::rotate;
    return true;
  }
  if (!(robot_.holonomic() && dgoal <= ap.distance_m && dgoal > settle)) return false;
  // The whole segment to the goal must be safe (the footprint swept along it at the
  // current heading: a rollout of the twist that ends at the goal), and the command
  // admissible.
  const double hz = opt_.dwa.rollout.horizon_s;
  const double c = std::cos(pose.theta), sn = std::sin(pose.theta);
  const Vec2 dw = goal - pose.position();
  const Twist2 line{(c * dw.x + sn * dw.y) / hz, (-sn * dw.x + c * dw.y) / hz, 0.0};
  const DwaResult lr = dwa_.check(ctx, line);
  if (lr.candidates[0].safe_time < hz - 1e-9) return false;
  dr = dwa_.check(ctx, straight_line_twist(robot_, pose, twist, goal, T));
  if (dr.status != DwaStatus::ok) return false;
  out.mode = ControlMode::approach;
  return true;
}

bool FusedController::choose_back_up_(const DwaContext& ctx, const Pose2& pose, const Twist2& twist,
                                      RecoveryEvent& e) {
  // The body directions (8 for a holonomic base, forward and back otherwise) whose
  // whole segment is safe (the rollout of the twist that covers it in the horizon)
  // and whose first command is admissible; the one ending with the most clearance.
  const RecoveryOptions& ro = opt_.recovery;
  const double hz = opt_.dwa.rollout.horizon_s;
  const int n = robot_.holonomic() ? 8 : 2;
  double best = -std::numeric_limits<double>::infinity();
  bool found = false;
  const double c = std::cos(pose.theta), sn = std::sin(pose.theta);
  for (int k = 0; k < n; ++k) {
    // Backwards first, so that a tie prefers backing up.
    const double a = 3.14159265358979323846 * (1.0 + 2.0 * k / n);
    const Vec2 dir{std::cos(a), std::sin(a)};
    const Twist2 seg{dir.x * ro.back_up_m / hz, dir.y * ro.back_up_m / hz, 0.0};
    if (!robot_.within_velocity_limits(seg)) continue;
    if (dwa_.check(ctx, seg).candidates[0].safe_time < hz - 1e-9) continue;
    const Twist2 cmd = accelerate_toward(robot_, twist, Twist2{dir.x * ro.back_up_speed_mps,
                                                               dir.y * ro.back_up_speed_mps, 0.0},
                                         opt_.dwa.control_period_s);
    if (dwa_.check(ctx, cmd).status != DwaStatus::ok) continue;
    const Pose2 end{pose.x + ro.back_up_m * (c * dir.x - sn * dir.y),
                    pose.y + ro.back_up_m * (sn * dir.x + c * dir.y), pose.theta};
    const double cl = footprint_clearance_(end);
    if (cl > best + 1e-9) {
      best = cl;
      rec_dir_ = dir;
      e.where = Vec2{c * dir.x - sn * dir.y, sn * dir.x + c * dir.y};
      found = true;
    }
  }
  return found;
}

}  // namespace chargenav
