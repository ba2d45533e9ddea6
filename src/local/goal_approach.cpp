#include "chargenav/local/goal_approach.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "chargenav/core/error.hpp"
#include "chargenav/robot/motion.hpp"

namespace chargenav {

namespace {

/// Largest speed v with v T / 2 + v^2 / (2 a) <= d: the robot holding v for one period
/// and then braking by a T per period still stops within d.
double stoppable_speed(double d, double a, double T) noexcept {
  if (!(d > 0.0) || !(a > 0.0)) return 0.0;
  return a * (-0.5 * T + std::sqrt(0.25 * T * T + 2.0 * d / a));
}

/// `t` scaled by the largest factor in [0, 1] that keeps it feasible (the feasible set
/// is convex and contains 0, so feasibility is monotone along the ray).
Twist2 scale_to_feasible(const RobotModel& robot, const Twist2& t) noexcept {
  if (robot.feasible(t)) return t;
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 50; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (robot.feasible(Twist2{t.vx * mid, t.vy * mid, t.wz * mid})) lo = mid;
    else hi = mid;
  }
  return Twist2{t.vx * lo, t.vy * lo, t.wz * lo};
}

}  // namespace

Twist2 straight_line_twist(const RobotModel& robot, const Pose2& pose, const Twist2& current, Vec2 goal,
                           double T) noexcept {
  const Vec2 dw = goal - pose.position();
  const double d = norm(dw);
  if (!(d > 1e-12)) return scale_to_feasible(robot, accelerate_toward(robot, current, Twist2{}, T));
  // The line's direction in the body frame.
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  Vec2 b{(c * dw.x + s * dw.y) / d, (-s * dw.x + c * dw.y) / d};
  if (!robot.holonomic()) b = Vec2{std::max(0.0, b.x), 0.0};
  const double bx = std::abs(b.x), by = std::abs(b.y);
  // Body bounds along the line.
  double v = 1e300;
  if (b.x > 0.0) v = std::min(v, robot.velocity.vx_max / bx);
  if (b.x < 0.0) v = std::min(v, std::max(0.0, -robot.velocity.vx_min) / bx);
  if (by > 0.0) v = std::min(v, robot.velocity.vy_max / by);
  if (!(v < 1e300)) v = 0.0;  // no direction (differential drive facing away)
  // Deceleration along the line, stopping at the goal, no overshoot within a period.
  double a = 1e300;
  if (bx > 0.0) a = std::min(a, robot.accel.ax / bx);
  if (by > 0.0) a = std::min(a, robot.accel.ay / by);
  const double proj = norm(b) * d;  // distance covered along b (the differential drive: projected)
  v = std::min({v, stoppable_speed(proj, a, T), proj / T});
  Twist2 want{v * b.x, v * b.y, 0.0};
  want = scale_to_feasible(robot, want);  // the wheel-speed limit
  // NB: the change is scaled as a whole into the window (not clamped per axis), so a
  // robot at rest starts exactly along the line; a convex combination of two feasible
  // twists is feasible.
  const Twist2 dlt{want.vx - current.vx, want.vy - current.vy, want.wz - current.wz};
  double k = 1.0;
  if (std::abs(dlt.vx) > 0.0) k = std::min(k, robot.accel.ax * T / std::abs(dlt.vx));
  if (std::abs(dlt.vy) > 0.0) k = std::min(k, robot.accel.ay * T / std::abs(dlt.vy));
  if (std::abs(dlt.wz) > 0.0) k = std::min(k, robot.accel.awz * T / std::abs(dlt.wz));
  Twist2 cmd{current.vx + k * dlt.vx, current.vy + k * dlt.vy, current.wz + k * dlt.wz};
  if (k >= 1.0) cmd = want;
  if (!robot.holonomic()) cmd.vy = 0.0;
  return scale_to_feasible(robot, cmd);
}

Twist2 rotate_in_place_twist(const RobotModel& robot, const Pose2& pose, const Twist2& current, double goal_theta,
                             double T) noexcept {
  const double e = wrap_angle(goal_theta - pose.theta);
  const double m = std::min({robot.velocity.wz_max, stoppable_speed(std::abs(e), robot.accel.awz, T), std::abs(e) / T});
  const Twist2 want = scale_to_feasible(robot, Twist2{0.0, 0.0, e >= 0.0 ? m : -m});
  Twist2 cmd = accelerate_toward(robot, current, want, T);
  if (!robot.holonomic()) cmd.vy = 0.0;
  return scale_to_feasible(robot, cmd);
}

}  // namespace chargenav
