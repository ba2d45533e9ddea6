#pragma once
/// Wheel kinematics of the two drive types chargenav models (docs/robot.md).
///
/// Body frame: x forward, y to the left, z up (REP 103); a twist is the body's
/// velocity expressed in its own frame. Wheel speeds are angular (rad/s), positive
/// when the wheel turns so as to drive the robot forward.
#include <array>

namespace chargenav {

/// Body-frame velocity: vx forward (m/s), vy to the left (m/s), wz counter-clockwise (rad/s).
struct Twist2 {
  double vx = 0.0;
  double vy = 0.0;
  double wz = 0.0;

  constexpr Twist2 operator+(Twist2 o) const noexcept { return {vx + o.vx, vy + o.vy, wz + o.wz}; }
  constexpr Twist2 operator-(Twist2 o) const noexcept { return {vx - o.vx, vy - o.vy, wz - o.wz}; }
  constexpr Twist2 operator*(double s) const noexcept { return {vx * s, vy * s, wz * s}; }
  constexpr bool operator==(const Twist2&) const noexcept = default;
};

/// Four Mecanum wheel speeds (rad/s) in the order front-left, front-right,
/// rear-left, rear-right (w1..w4 of SPEC section 3).
using MecanumWheels = std::array<double, 4>;

/// Indices into MecanumWheels.
enum MecanumWheel : int { front_left = 0, front_right = 1, rear_left = 2, rear_right = 3 };

/// Geometry of a four-wheel Mecanum base with rollers in the usual "X" layout
/// (seen from above the rollers of the four wheels form an X).
struct MecanumGeometry {
  double wheel_radius_m = 0.076;  ///< r (a common 152 mm Mecanum wheel)
  double half_length_m = 0.30;    ///< lx: centre to the front/rear axle
  double half_width_m = 0.25;     ///< ly: centre to the wheel contact line, sideways
  /// l = lx + ly, the lever arm of the yaw term (SPEC's "distance from wheel to centre").
  constexpr double lever_m() const noexcept { return half_length_m + half_width_m; }
};

/// Forward kinematics (SPEC section 3, standard form):
///   vx = r/4 ( w1 + w2 + w3 + w4)
///   vy = r/4 (-w1 + w2 + w3 - w4)
///   wz = r/(4l) (-w1 + w2 - w3 + w4)
Twist2 mecanum_forward(const MecanumGeometry& g, const MecanumWheels& w) noexcept;

/// Inverse kinematics, the exact inverse of mecanum_forward (docs/robot.md derives it):
///   w1 = (vx - vy - l wz) / r    w2 = (vx + vy + l wz) / r
///   w3 = (vx + vy - l wz) / r    w4 = (vx - vy + l wz) / r
/// NB: inline (with RobotModel::feasible): the DWA checks every sample with it.
inline MecanumWheels mecanum_inverse(const MecanumGeometry& g, const Twist2& t) noexcept {
  const double inv_r = 1.0 / g.wheel_radius_m;
  const double lw = g.lever_m() * t.wz;
  return {(t.vx - t.vy - lw) * inv_r, (t.vx + t.vy + lw) * inv_r, (t.vx + t.vy - lw) * inv_r,
          (t.vx - t.vy + lw) * inv_r};
}

/// Two wheel speeds (rad/s) of a differential drive: left, right.
struct DiffWheels {
  double left = 0.0;
  double right = 0.0;
};

/// Geometry of a differential (unicycle) drive.
struct DiffDriveGeometry {
  double wheel_radius_m = 0.10;
  double half_track_m = 0.25;  ///< b: centre to each wheel
};

/// vx = r (wl + wr) / 2, wz = r (wr - wl) / (2 b); vy is always 0.
Twist2 diff_forward(const DiffDriveGeometry& g, const DiffWheels& w) noexcept;
/// wl = (vx - b wz) / r, wr = (vx + b wz) / r. NB: ignores t.vy (a unicycle cannot strafe).
inline DiffWheels diff_inverse(const DiffDriveGeometry& g, const Twist2& t) noexcept {
  const double bw = g.half_track_m * t.wz;
  return {(t.vx - bw) / g.wheel_radius_m, (t.vx + bw) / g.wheel_radius_m};
}

}  // namespace chargenav
