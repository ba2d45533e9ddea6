#include "chargenav/robot/motion.hpp"

#include <algorithm>
#include <cmath>

namespace chargenav {

namespace {
/// sin(h)/h, by its Taylor series where the quotient would lose digits.
double sinc(double h) noexcept {
  const double h2 = h * h;
  if (h2 < 1e-6) return 1.0 - h2 / 6.0 * (1.0 - h2 / 20.0);
  return std::sin(h) / h;
}
/// wrap_angle for |a| < 3 pi without fmod (the rollout's angles stay in that range).
double wrap_near(double a) noexcept {
  constexpr double pi = std::numbers::pi;
  if (a > pi) a -= 2.0 * pi;
  else if (a <= -pi) a += 2.0 * pi;
  return (a > pi || a <= -pi) ? wrap_angle(a) : a;
}
double toward_zero(double v, double step) noexcept {
  return v > 0.0 ? std::max(0.0, v - step) : std::min(0.0, v + step);
}
double toward(double v, double target, double step) noexcept {
  return std::clamp(target, v - step, v + step);
}
}  // namespace

Pose2 step_motion(const Pose2& p, const Twist2& t, double dt) noexcept {
  const double c = std::cos(p.theta);
  const double s = std::sin(p.theta);
  return {p.x + (t.vx * c - t.vy * s) * dt, p.y + (t.vx * s + t.vy * c) * dt,
          wrap_angle(p.theta + t.wz * dt)};
}

Pose2 integrate_twist(const Pose2& p, const Twist2& t, double duration) noexcept {
  const double h = 0.5 * t.wz * duration;
  const double k = duration * sinc(h);
  const double mid = p.theta + h;
  const double c = std::cos(mid);
  const double s = std::sin(mid);
  return {p.x + (t.vx * c - t.vy * s) * k, p.y + (t.vx * s + t.vy * c) * k,
          wrap_angle(p.theta + t.wz * duration)};
}

void rollout(const Pose2& start, const Twist2& t, double dt, std::span<Pose2> out,
             Integrator integrator) noexcept {
  if (out.empty()) return;
  out[0] = start;
  const std::size_t n = out.size();
  if (integrator == Integrator::exact) {
    for (std::size_t k = 1; k < n; ++k) out[k] = integrate_twist(start, t, static_cast<double>(k) * dt);
    return;
  }
  const double dth = t.wz * dt;
  rollout_euler(start, t, dt, std::cos(start.theta), std::sin(start.theta), std::cos(dth), std::sin(dth), out);
}

void rollout_euler(const Pose2& start, const Twist2& t, double dt, double cos_start, double sin_start,
                   double cos_step, double sin_step, std::span<Pose2> out) noexcept {
  if (out.empty()) return;
  out[0] = start;
  const std::size_t n = out.size();
  // Euler (SPEC motion model). NB: heading advances by the same angle each step, so
  // (cos th_k, sin th_k) follows a fixed rotation; th_k itself is recomputed from k
  // to avoid drift in the stored angle.
  const double dth = t.wz * dt;
  const double cr = cos_step;
  const double sr = sin_step;
  double c = cos_start;
  double s = sin_start;
  double x = start.x;
  double y = start.y;
  const double vxdt = t.vx * dt;
  const double vydt = t.vy * dt;
  for (std::size_t k = 1; k < n; ++k) {
    x += vxdt * c - vydt * s;
    y += vxdt * s + vydt * c;
    const double c2 = c * cr - s * sr;
    s = s * cr + c * sr;
    c = c2;
    out[k] = Pose2{x, y, wrap_near(start.theta + static_cast<double>(k) * dth)};
  }
}

Twist2 brake_proportional(const RobotModel& robot, const Twist2& current, double dt) noexcept {
  double s = 1.0;
  const double ax = std::abs(current.vx), ay = std::abs(current.vy), aw = std::abs(current.wz);
  if (ax > 0.0) s = std::min(s, robot.accel.ax * dt / ax);
  if (ay > 0.0) s = std::min(s, robot.accel.ay * dt / ay);
  if (aw > 0.0) s = std::min(s, robot.accel.awz * dt / aw);
  return current * (1.0 - s);
}

Twist2 brake_per_axis(const RobotModel& robot, const Twist2& current, double dt) noexcept {
  return {toward_zero(current.vx, robot.accel.ax * dt), toward_zero(current.vy, robot.accel.ay * dt),
          toward_zero(current.wz, robot.accel.awz * dt)};
}

Twist2 accelerate_toward(const RobotModel& robot, const Twist2& current, const Twist2& desired,
                         double dt) noexcept {
  Twist2 t{toward(current.vx, desired.vx, robot.accel.ax * dt),
           toward(current.vy, desired.vy, robot.accel.ay * dt),
           toward(current.wz, desired.wz, robot.accel.awz * dt)};
  const VelocityLimits& v = robot.velocity;
  const double vy_max = robot.holonomic() ? v.vy_max : 0.0;
  t.vx = std::clamp(t.vx, v.vx_min, v.vx_max);
  t.vy = std::clamp(t.vy, -vy_max, vy_max);
  t.wz = std::clamp(t.wz, -v.wz_max, v.wz_max);
  return t;
}

}  // namespace chargenav
