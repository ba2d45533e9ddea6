#include "chargenav/robot/robot_model.hpp"

#include <algorithm>
#include <cmath>

#include "chargenav/core/error.hpp"

namespace chargenav {

double RobotModel::max_wheel_speed(const Twist2& t) const noexcept {
  if (kind == DriveKind::mecanum) {
    const MecanumWheels w = mecanum_inverse(mecanum, t);
    return std::max({std::abs(w[0]), std::abs(w[1]), std::abs(w[2]), std::abs(w[3])});
  }
  const DiffWheels w = diff_inverse(diff, t);
  return std::max(std::abs(w.left), std::abs(w.right));
}

bool RobotModel::within_velocity_limits(const Twist2& t, double tol) const noexcept {
  if (!(t.vx >= velocity.vx_min - tol && t.vx <= velocity.vx_max + tol)) return false;
  const double vy_max = holonomic() ? velocity.vy_max : 0.0;
  if (!(std::abs(t.vy) <= vy_max + tol)) return false;
  return std::abs(t.wz) <= velocity.wz_max + tol;
}

bool RobotModel::feasible(const Twist2& t, double tol) const noexcept {
  if (!within_velocity_limits(t, tol)) return false;
  if (std::isinf(wheel_speed_max)) return true;
  return max_wheel_speed(t) <= wheel_speed_max * (1.0 + 1e-12) + tol;
}

RobotModel default_mecanum_robot() {
  RobotModel m;
  m.kind = DriveKind::mecanum;
  return m;
}

RobotModel default_diff_drive_robot() {
  RobotModel m;
  m.kind = DriveKind::differential;
  m.velocity.vx_min = 0.0;
  m.velocity.vy_max = 0.0;
  m.wheel_speed_max = 12.0;
  return m;
}

std::string to_string(DriveKind k) { return k == DriveKind::mecanum ? "mecanum" : "differential"; }

}  // namespace chargenav
