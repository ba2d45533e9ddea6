#include "chargenav/robot/robot_model.hpp"

#include <algorithm>
#include <cmath>

#include "chargenav/core/error.hpp"

namespace chargenav {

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
