#include "chargenav/robot/kinematics.hpp"

namespace chargenav {

Twist2 mecanum_forward(const MecanumGeometry& g, const MecanumWheels& w) noexcept {
  const double r = g.wheel_radius_m;
  const double l = g.lever_m();
  return {r / 4.0 * (w[0] + w[1] + w[2] + w[3]),
          r / 4.0 * (-w[0] + w[1] + w[2] - w[3]),
          r / (4.0 * l) * (-w[0] + w[1] - w[2] + w[3])};
}


Twist2 diff_forward(const DiffDriveGeometry& g, const DiffWheels& w) noexcept {
  const double r = g.wheel_radius_m;
  return {r * (w.left + w.right) / 2.0, 0.0, r * (w.right - w.left) / (2.0 * g.half_track_m)};
}


}  // namespace chargenav
