#include "chargenav/local/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "chargenav/core/error.hpp"
#include "chargenav/core/options.hpp"
#include "chargenav/robot/motion.hpp"

namespace chargenav {

namespace {

AxisRange axis_window(double v, double a, double period, double lo, double hi) noexcept {
  AxisRange r{std::max(lo, v - a * period), std::min(hi, v + a * period)};
  if (r.lo > r.hi) {  // v is more than a*period outside [lo, hi]: nearest reachable value
    const double x = v > hi ? v - a * period : v + a * period;
    r.lo = r.hi = x;
  }
  return r;
}

/// Value i of n evenly spaced values over [lo, hi] (n == 1: the midpoint).
double axis_value(const AxisRange& r, int i, int n, int zero_index) noexcept {
  if (i == zero_index) return 0.0;
  if (n == 1) return 0.5 * (r.lo + r.hi);
  if (i == n - 1) return r.hi;
  return r.lo + (r.hi - r.lo) * static_cast<double>(i) / static_cast<double>(n - 1);
}

/// The index snapped to 0, or -1.
int zero_index(const AxisRange& r, int n, bool snap) noexcept {
  if (!snap || !(r.lo <= 0.0 && r.hi >= 0.0)) return -1;
  if (n == 1) return 0;
  const double span = r.hi - r.lo;
  if (span <= 0.0) return 0;
  const double f = -r.lo / span * static_cast<double>(n - 1);
  return std::clamp(static_cast<int>(std::lround(f)), 0, n - 1);
}

void check_count(int n, const char* field) { require_count(n, 1, 1000, std::string("dwa.samples.") + field); }

}  // namespace

void SamplingOptions::validate() const {
  check_count(vx, "vx");
  check_count(vy, "vy");
  check_count(wz, "wz");
}

DynamicWindow dynamic_window(const RobotModel& robot, const Twist2& current, double control_period_s) noexcept {
  const VelocityLimits& v = robot.velocity;
  DynamicWindow w;
  w.vx = axis_window(current.vx, robot.accel.ax, control_period_s, v.vx_min, v.vx_max);
  if (robot.holonomic())
    w.vy = axis_window(current.vy, robot.accel.ay, control_period_s, -v.vy_max, v.vy_max);
  else
    w.vy = {0.0, 0.0};
  w.wz = axis_window(current.wz, robot.accel.awz, control_period_s, -v.wz_max, v.wz_max);
  return w;
}

int max_sample_count(const RobotModel& robot, const SamplingOptions& opt) noexcept {
  const int ny = robot.holonomic() ? opt.vy : 1;
  return opt.vx * ny * opt.wz + (opt.include_brake_sample ? 1 : 0);
}

void generate_samples(const RobotModel& robot, const DynamicWindow& window, const SamplingOptions& opt,
                      const Twist2& current, double control_period_s, std::vector<Twist2>& out) {
  out.clear();
  const int nx = opt.vx;
  const int ny = robot.holonomic() ? opt.vy : 1;
  const int nw = opt.wz;
  const int zx = zero_index(window.vx, nx, opt.snap_zero);
  const int zy = robot.holonomic() ? zero_index(window.vy, ny, opt.snap_zero) : 0;
  const int zw = zero_index(window.wz, nw, opt.snap_zero);
  for (int ix = 0; ix < nx; ++ix) {
    const double vx = axis_value(window.vx, ix, nx, zx);
    for (int iy = 0; iy < ny; ++iy) {
      const double vy = robot.holonomic() ? axis_value(window.vy, iy, ny, zy) : 0.0;
      for (int iw = 0; iw < nw; ++iw) {
        const Twist2 t{vx, vy, axis_value(window.wz, iw, nw, zw)};
        if (robot.feasible(t)) out.push_back(t);
      }
    }
  }
  if (opt.include_brake_sample) {
    Twist2 b = brake_proportional(robot, current, control_period_s);
    if (!robot.holonomic()) b.vy = 0.0;
    if (std::find(out.begin(), out.end(), b) == out.end()) out.push_back(b);
  }
}

}  // namespace chargenav
