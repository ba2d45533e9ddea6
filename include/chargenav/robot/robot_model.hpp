#pragma once
/// RobotModel: drive kind, velocity/acceleration limits and footprint, as one value
/// type every local planner and the simulator share (docs/robot.md).
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "chargenav/core/options.hpp"

#include "chargenav/robot/footprint.hpp"
#include "chargenav/robot/kinematics.hpp"

namespace chargenav {

enum class DriveKind {
  differential,  ///< unicycle: vy == 0 always
  mecanum,       ///< holonomic: vx, vy, wz independent up to the wheel-speed limit
};

/// Body velocity bounds Vs (SPEC section 3). NB: vy and wz are symmetric.
struct VelocityLimits {
  double vx_min = -0.5;  ///< m/s (negative: reversing allowed)
  double vx_max = 1.0;   ///< m/s
  double vy_max = 0.6;   ///< m/s, |vy| <= vy_max (ignored, i.e. 0, for a differential drive)
  double wz_max = 1.5;   ///< rad/s, |wz| <= wz_max
};

/// Per-axis acceleration bounds (m/s^2, rad/s^2), used both ways: the dynamic window
/// Vd = [v - a dt, v + a dt] and the braking deceleration a_brake of the
/// admissibility test (SPEC section 3).
struct AccelLimits {
  double ax = 1.0;
  double ay = 1.0;
  double awz = 2.0;
};

/// A robot, as a value. Build one with default_mecanum_robot() /
/// default_diff_drive_robot() and edit the fields; call validate() after editing
/// (the planners do).
struct RobotModel {
  DriveKind kind = DriveKind::mecanum;
  MecanumGeometry mecanum{};   ///< used when kind == mecanum
  DiffDriveGeometry diff{};    ///< used when kind == differential
  VelocityLimits velocity{};
  AccelLimits accel{};
  /// |w_i| <= wheel_speed_max (rad/s) for every wheel; +infinity disables the limit.
  /// For a Mecanum base this couples vx, vy and wz: |vx| + |vy| + l |wz| <= r w_max.
  double wheel_speed_max = 15.0;
  Footprint footprint{};

  bool holonomic() const noexcept { return kind == DriveKind::mecanum; }

  /// Largest |wheel speed| (rad/s) the twist needs (max over the 2 or 4 wheels).
  double max_wheel_speed(const Twist2& t) const noexcept;
  /// Within the body bounds Vs (vy must be 0 for a differential drive), with an
  /// absolute tolerance tol on every bound.
  bool within_velocity_limits(const Twist2& t, double tol = 1e-9) const noexcept;
  /// Body bounds and the wheel-speed limit (a twist is feasible iff every inverse
  /// wheel speed is within +-wheel_speed_max).
  bool feasible(const Twist2& t, double tol = 1e-9) const noexcept;

  /// Throws InvalidInput naming the offending field (non-finite or out-of-order
  /// limits, non-positive accelerations, geometry or wheel limit, bad footprint).
  void validate() const;
};

/// The project's reference Mecanum charging robot (docs/robot.md gives the values):
/// r = 0.076 m, lx = 0.30 m, ly = 0.25 m, w_max = 15 rad/s, vx in [-0.5, 1.0] m/s,
/// |vy| <= 0.6 m/s, |wz| <= 1.5 rad/s, a = (1.0, 1.0, 2.0), circle footprint r = 0.45 m.
RobotModel default_mecanum_robot();
/// A differential-drive counterpart for comparisons: r = 0.10 m, b = 0.25 m,
/// w_max = 12 rad/s, vx in [0, 1.0] m/s, vy = 0, |wz| <= 1.5 rad/s, same accelerations
/// and footprint.
RobotModel default_diff_drive_robot();

std::string to_string(DriveKind k);

/// The declared options of RobotModel (core/options.hpp): the scenario files' `robot:`
/// keys and the JSON key `robot` of traces; `kind` selects the default robot first.
/// RobotModel::validate() checks every field against it (and vx_min <= 0 <= vx_max).
const OptionSet<RobotModel>& robot_option_set();

// NB: inline: the DWA checks every sample against them.
inline double RobotModel::max_wheel_speed(const Twist2& t) const noexcept {
  if (kind == DriveKind::mecanum) {
    const MecanumWheels w = mecanum_inverse(mecanum, t);
    return std::max({std::abs(w[0]), std::abs(w[1]), std::abs(w[2]), std::abs(w[3])});
  }
  const DiffWheels w = diff_inverse(diff, t);
  return std::max(std::abs(w.left), std::abs(w.right));
}

inline bool RobotModel::within_velocity_limits(const Twist2& t, double tol) const noexcept {
  if (!(t.vx >= velocity.vx_min - tol && t.vx <= velocity.vx_max + tol)) return false;
  const double vy_max = holonomic() ? velocity.vy_max : 0.0;
  if (!(std::abs(t.vy) <= vy_max + tol)) return false;
  return std::abs(t.wz) <= velocity.wz_max + tol;
}

inline bool RobotModel::feasible(const Twist2& t, double tol) const noexcept {
  if (!within_velocity_limits(t, tol)) return false;
  if (std::isinf(wheel_speed_max)) return true;
  return max_wheel_speed(t) <= wheel_speed_max * (1.0 + 1e-12) + tol;
}

}  // namespace chargenav
