#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "chargenav/core/error.hpp"
#include "chargenav/core/random.hpp"
#include "chargenav/local/trajectory.hpp"
#include "chargenav/robot/motion.hpp"

using namespace chargenav;

namespace {
Twist2 random_feasible(Rng& rng, const RobotModel& m) {
  for (;;) {
    const Twist2 t{rng.uniform(m.velocity.vx_min, m.velocity.vx_max),
                   m.holonomic() ? rng.uniform(-m.velocity.vy_max, m.velocity.vy_max) : 0.0,
                   rng.uniform(-m.velocity.wz_max, m.velocity.wz_max)};
    if (m.feasible(t)) return t;
  }
}
}  // namespace

TEST(DynamicWindow, SamplesRespectAccelerationVelocityAndWheelLimits) {
  Rng rng(31);
  std::vector<Twist2> out;
  for (const RobotModel& m : {default_mecanum_robot(), default_diff_drive_robot()}) {
    SamplingOptions opt;
    int filtered_somewhere = 0;
    for (int trial = 0; trial < 300; ++trial) {
      const Twist2 cur = random_feasible(rng, m);
      const double period = rng.uniform(0.05, 0.3);
      const DynamicWindow w = dynamic_window(m, cur, period);
      generate_samples(m, w, opt, cur, period, out);
      ASSERT_FALSE(out.empty());
      EXPECT_LE(static_cast<int>(out.size()), max_sample_count(m, opt));
      const Twist2 brake = brake_proportional(m, cur, period);
      EXPECT_NE(std::find(out.begin(), out.end(), brake), out.end()) << "brake sample missing";
      for (const Twist2& s : out) {
        EXPECT_LE(std::abs(s.vx - cur.vx), m.accel.ax * period + 1e-9);
        EXPECT_LE(std::abs(s.vy - cur.vy), m.accel.ay * period + 1e-9);
        EXPECT_LE(std::abs(s.wz - cur.wz), m.accel.awz * period + 1e-9);
        EXPECT_TRUE(m.feasible(s)) << s.vx << " " << s.vy << " " << s.wz;
        if (!m.holonomic()) EXPECT_EQ(s.vy, 0.0);
      }
      if (static_cast<int>(out.size()) < max_sample_count(m, opt) - 1) ++filtered_somewhere;
      // Deterministic.
      std::vector<Twist2> again;
      generate_samples(m, w, opt, cur, period, again);
      EXPECT_EQ(out, again);
    }
    // Near the wheel-speed limit the grid loses corners: the limit is really applied.
    if (m.holonomic()) EXPECT_GT(filtered_somewhere, 10);
  }
}

TEST(DynamicWindow, WindowIsVsIntersectVdAndZeroIsRepresentable) {
  const RobotModel m = default_mecanum_robot();
  const DynamicWindow w = dynamic_window(m, {0.95, 0.0, -1.45}, 0.1);
  EXPECT_NEAR(w.vx.lo, 0.85, 1e-12);
  EXPECT_NEAR(w.vx.hi, 1.0, 1e-12);  // clipped by vx_max
  EXPECT_NEAR(w.vy.lo, -0.1, 1e-12);
  EXPECT_NEAR(w.vy.hi, 0.1, 1e-12);
  EXPECT_NEAR(w.wz.lo, -1.5, 1e-12);  // clipped by -wz_max
  EXPECT_NEAR(w.wz.hi, -1.25, 1e-12);
  std::vector<Twist2> out;
  SamplingOptions opt;
  opt.vx = 4;  // even counts have no centre value: snap_zero supplies 0
  opt.vy = 4;
  opt.wz = 4;
  const Twist2 still{};
  generate_samples(m, dynamic_window(m, still, 0.1), opt, still, 0.1, out);
  EXPECT_NE(std::find(out.begin(), out.end(), Twist2{}), out.end());
  opt.snap_zero = false;
  opt.include_brake_sample = false;
  generate_samples(m, dynamic_window(m, still, 0.1), opt, still, 0.1, out);
  EXPECT_EQ(std::find(out.begin(), out.end(), Twist2{}), out.end());
  EXPECT_EQ(out.size(), 64u);
  // A current speed far outside the (changed) limits: the range collapses to the
  // reachable value nearest Vs instead of becoming empty.
  const DynamicWindow far = dynamic_window(m, {2.0, 0.0, 0.0}, 0.1);
  EXPECT_NEAR(far.vx.lo, 1.9, 1e-12);
  EXPECT_NEAR(far.vx.hi, 1.9, 1e-12);
}

TEST(DynamicWindow, DiffDriveNeverStrafes) {
  const RobotModel m = default_diff_drive_robot();
  const DynamicWindow w = dynamic_window(m, {0.5, 0.3, 0.0}, 0.1);  // bogus vy in the state
  EXPECT_EQ(w.vy.lo, 0.0);
  EXPECT_EQ(w.vy.hi, 0.0);
  std::vector<Twist2> out;
  SamplingOptions opt;
  generate_samples(m, w, opt, {0.5, 0.0, 0.0}, 0.1, out);
  EXPECT_EQ(static_cast<int>(out.size()), opt.vx * opt.wz);  // no vy axis (+brake dup)
  for (const Twist2& s : out) EXPECT_EQ(s.vy, 0.0);
}

TEST(DynamicWindow, SamplingOptionsValidate) {
  SamplingOptions opt;
  EXPECT_NO_THROW(opt.validate());
  opt.wz = 0;
  EXPECT_THROW(opt.validate(), InvalidInput);
}
