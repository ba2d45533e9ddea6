#pragma once
/// The DWA's trajectory generator: the dynamic window (SPEC section 3: Vs ∩ Vd) and
/// its deterministic sampling (docs/dwa.md, "Sampling").
#include <span>
#include <vector>

#include "chargenav/core/geometry.hpp"
#include "chargenav/robot/kinematics.hpp"
#include "chargenav/robot/robot_model.hpp"

namespace chargenav {

/// A rolled-out candidate: a constant body twist and the poses it visits.
struct Trajectory {
  Twist2 twist{};
  double dt = 0.1;                ///< time between consecutive poses (s)
  std::span<const Pose2> poses{};  ///< poses[k] at time k * dt; poses[0] is the start pose
  double duration() const noexcept {
    return poses.empty() ? 0.0 : dt * static_cast<double>(poses.size() - 1);
  }
};

struct AxisRange {
  double lo = 0.0;
  double hi = 0.0;
};

/// Vs ∩ Vd per axis: [max(v_min, v - a T), min(v_max, v + a T)] with T the control
/// period. NB: when the current value lies outside Vs by more than a T (limits changed
/// under a moving robot) the range collapses to the reachable value nearest to Vs.
/// A differential drive's vy range is [0, 0].
struct DynamicWindow {
  AxisRange vx, vy, wz;
};

DynamicWindow dynamic_window(const RobotModel& robot, const Twist2& current, double control_period_s) noexcept;

/// Options of the sample grid over the window.
struct SamplingOptions {
  int vx = 20;  ///< values per axis, evenly spaced including both ends (Nav2 DWB defaults)
  int vy = 5;   ///< holonomic robots only; a differential drive always uses vy = 0
  int wz = 20;
  /// Replace the axis value nearest to 0 by exactly 0 when 0 lies inside the window,
  /// so "no strafing" / "no turning" / "stop" are always representable.
  bool snap_zero = true;
  /// Append brake_proportional(current) as an extra sample (if not already present),
  /// so the twist that keeps the previous cycle's stopping promise is always
  /// available (docs/dwa.md, "Admissibility").
  bool include_brake_sample = true;
  /// Throws InvalidInput for a count < 1 or > 1000 (naming the field).
  void validate() const;
};

/// Clears `out` and fills it with the grid samples of the window that are feasible
/// for the robot (RobotModel::feasible: body bounds and wheel-speed limit), in the
/// deterministic order vx-major, then vy, then wz, and then the brake sample.
/// NB: no allocation once `out` has the capacity (vx * vy * wz + 1).
void generate_samples(const RobotModel& robot, const DynamicWindow& window, const SamplingOptions& opt,
                      const Twist2& current, double control_period_s, std::vector<Twist2>& out);

/// Upper bound on the number of samples generate_samples() can produce.
int max_sample_count(const RobotModel& robot, const SamplingOptions& opt) noexcept;

}  // namespace chargenav
