// The controller's scan matching (FusionOptions::localisation): a pose estimate that is
// off by a constant error is corrected from the scans; without scans, or with the
// option off, the given pose is used as it is.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "chargenav/fusion/fused_controller.hpp"
#include "chargenav/perception/ray_cast.hpp"
#include "chargenav/robot/motion.hpp"
#include "../perception/scan_test_util.hpp"

namespace chargenav {
namespace {

/// A 12 x 8 m room of 0.1 m cells (its edge a wall) with a pillar and a box.
GridMap room() {
  GridMap g(120, 80, 0.1);
  for (int y = 30; y < 34; ++y)
    for (int x = 40; x < 44; ++x) g.set_blocked(Cell{x, y});
  for (int y = 50; y < 60; ++y)
    for (int x = 80; x < 86; ++x) g.set_blocked(Cell{x, y});
  return g;
}

LaserScan scan_at(const GridMap& world, const Pose2& pose, double stamp) { return test::grid_scan(world, pose, stamp); }

/// Drives 40 cycles from (1.5, 1.5) toward (10, 6) with the estimate off the truth by
/// `offset`, the scans taken at the true pose; returns the largest error of the pose
/// the controller worked with over the last 10 cycles.
double late_error(bool localise, bool scans) {
  const GridMap map = room();
  FusionOptions opt = fusion_preset(Preset::improved, 0.1);
  opt.localisation.enabled = localise;
  FusedController ctl(default_mecanum_robot(), opt, map, ControllerGoal{Pose2{10.0, 6.0, 0.0}, false, 0.3},
                      {.control_period_s = 0.1});
  const Pose2 offset{0.15, -0.12, 0.04};
  Pose2 truth{1.5, 1.5, 0.0};
  Twist2 twist{};
  auto estimate = [&] { return Pose2{truth.x + offset.x, truth.y + offset.y, truth.theta + offset.theta}; };
  LaserScan s = scan_at(map, truth, 0.0);
  Perception p;
  if (scans) p.scan = &s;
  EXPECT_TRUE(ctl.start(0.0, estimate(), p));
  double worst = 0.0;
  for (int k = 1; k <= 40; ++k) {
    const double t = 0.1 * k;
    s = scan_at(map, truth, t);
    const ControlStep st = ctl.step(t, estimate(), twist, p);
    if (k > 30) worst = std::max(worst, distance(st.pose.position(), truth.position()));
    twist = st.command;
    truth = integrate_twist(truth, twist, 0.1);
  }
  return worst;
}

TEST(Localisation, ScansCorrectAConstantPoseError) {
  const double off = std::hypot(0.15, 0.12);
  EXPECT_LT(late_error(true, true), 0.03);                     // corrected from the scans
  EXPECT_NEAR(late_error(false, true), off, 1e-9);             // option off: the estimate as given
  EXPECT_NEAR(late_error(true, false), off, 1e-9);             // no scans: nothing to match
}

}  // namespace
}  // namespace chargenav
