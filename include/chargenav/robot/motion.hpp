#pragma once
/// Motion of the body under a twist: the SPEC's discrete motion model, the exact
/// constant-twist arc, rollouts into caller-owned buffers, and braking.
#include <algorithm>
#include <cmath>
#include <span>

#include "chargenav/core/geometry.hpp"
#include "chargenav/robot/kinematics.hpp"
#include "chargenav/robot/robot_model.hpp"

namespace chargenav {

/// One step of the SPEC motion model (section 3), explicit Euler with the heading at
/// the start of the step:
///   x' = x + (vx cos th - vy sin th) dt,  y' = y + (vx sin th + vy cos th) dt,
///   th' = th + wz dt  (wrapped to (-pi, pi]).
/// First-order accurate: the global position error over a fixed time is O(dt).
Pose2 step_motion(const Pose2& p, const Twist2& t, double dt) noexcept;

/// The exact pose after holding the body twist t constant for time `duration`
/// (a circular arc, or a line for wz = 0):
///   th(s) = th0 + wz s,  p(s) = p0 + R(th0 + wz s/2) (vx, vy) s sinc(wz s / 2),
/// with sinc(h) = sin(h)/h evaluated by its series near 0 (no cancellation).
Pose2 integrate_twist(const Pose2& p, const Twist2& t, double duration) noexcept;

enum class Integrator {
  euler,  ///< step_motion, as the SPEC's motion model (default)
  exact,  ///< integrate_twist: the reference arc
};

/// Fills out[k] with the pose after k steps of dt from `start` under the constant
/// twist (out[0] = start), so out.size() - 1 steps. Euler uses a rotation recurrence
/// (one sin/cos per call, not per step); it matches repeated step_motion to ~1e-12.
/// NB: no allocation; the caller owns the buffer.
void rollout(const Pose2& start, const Twist2& t, double dt, std::span<Pose2> out,
             Integrator integrator = Integrator::euler) noexcept;
/// rollout()'s Euler recurrence with its four sines and cosines given:
/// cos/sin(start.theta) and cos/sin(t.wz * dt) (a caller rolling out many twists from
/// one pose computes each once). The same poses, bit for bit, as rollout(..., euler).
void rollout_euler(const Pose2& start, const Twist2& t, double dt, double cos_start, double sin_start,
                   double cos_step, double sin_step, std::span<Pose2> out) noexcept;

/// The twist one control period later when braking as hard as the per-axis
/// accelerations allow while keeping the twist's direction (all axes scaled by the
/// same factor, so the robot stays on its current path, and a twist that satisfied
/// the wheel-speed limit still does):
///   s = min(1, min_i a_i dt / |v_i|),  brake = v (1 - s).
Twist2 brake_proportional(const RobotModel& robot, const Twist2& current, double dt) noexcept;
/// Per-axis braking: each component moves toward 0 by a_i dt (stops each axis as
/// fast as possible; the path bends while braking).
Twist2 brake_per_axis(const RobotModel& robot, const Twist2& current, double dt) noexcept;

/// How far along the constant-twist rollout of `t` (expressed as rollout time, s) the
/// robot gets when it holds `t` for one control period and then brakes with
/// brake_proportional() every period (piecewise-constant twists
/// t, t(1-s), t(1-2s), ... with s = min(1, period / T), T = max_i |v_i| / a_i):
///   tau = period * sum_{k>=0} max(0, 1 - k s).
/// Proportional braking stays on the same curve, so "tau <= time of the first
/// collision on the rollout" means "can stop before the obstacle". As period -> 0,
/// tau -> T/2 and, for a pure translation at speed v with deceleration a, the test
/// becomes v * v/(2a) <= dist, i.e. exactly the SPEC's v <= sqrt(2 dist a_brake).
/// Returns 0 for a zero twist.
/// NB: inline: the DWA asks it of every sample.
inline double stopping_time_on_rollout(const RobotModel& robot, const Twist2& t, double control_period) noexcept {
  const double full_stop = std::max({std::abs(t.vx) / robot.accel.ax, std::abs(t.vy) / robot.accel.ay,
                                     std::abs(t.wz) / robot.accel.awz});
  if (full_stop <= 0.0) return 0.0;
  if (!(control_period > 0.0)) return 0.5 * full_stop;
  const double s = std::min(1.0, control_period / full_stop);
  // Terms 1 - k s for k = 0..m stay positive, m = ceil(1/s) - 1.
  const double m = std::ceil(1.0 / s - 1e-12) - 1.0;
  return control_period * ((m + 1.0) - s * m * (m + 1.0) / 2.0);
}

/// Moves `current` toward `desired` by at most a_i dt per axis, then clamps to the
/// body bounds; a helper for simulators applying a commanded twist with acceleration
/// limits. (Does not enforce the wheel-speed limit; DWA commands already satisfy it.)
Twist2 accelerate_toward(const RobotModel& robot, const Twist2& current, const Twist2& desired,
                         double dt) noexcept;

}  // namespace chargenav
