#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "chargenav/perception/scan.hpp"

namespace chargenav {
namespace {

TEST(Scan, ValidityFollowsRosConventions) {
  LaserScan s;
  s.range_min = 0.1;
  s.range_max = 5.0;
  s.ranges = {1.0, std::numeric_limits<double>::infinity(), std::nan(""), 0.05, 5.0, 5.01};
  EXPECT_TRUE(s.valid(0));
  EXPECT_FALSE(s.valid(1));  // nothing within range
  EXPECT_FALSE(s.valid(2));  // dropped
  EXPECT_FALSE(s.valid(3));  // below range_min
  EXPECT_TRUE(s.valid(4));   // range_max itself is a return
  EXPECT_FALSE(s.valid(5));
  EXPECT_FALSE(s.valid(6));  // no such beam
}

TEST(Scan, PointsArePlacedThroughThePose) {
  LaserScan s;
  s.angle_min = -std::numbers::pi / 2;
  s.angle_increment = std::numbers::pi / 2;
  s.range_max = 10.0;
  s.ranges = {2.0, 1.0, std::numeric_limits<double>::infinity()};
  std::vector<ScanPoint> pts{{{9, 9}, 7}};  // cleared first
  const Pose2 pose{1.0, 2.0, std::numbers::pi / 2};  // facing +y
  scan_points(s, pose, pts);
  ASSERT_EQ(pts.size(), 2u);
  // Beam 0 looks to the robot's right: +x in the world.
  EXPECT_NEAR(pts[0].point.x, 3.0, 1e-12);
  EXPECT_NEAR(pts[0].point.y, 2.0, 1e-12);
  EXPECT_EQ(pts[0].beam, 0u);
  // Beam 1 looks ahead: +y.
  EXPECT_NEAR(pts[1].point.x, 1.0, 1e-12);
  EXPECT_NEAR(pts[1].point.y, 3.0, 1e-12);
  EXPECT_EQ(pts[1].beam, 1u);
}

}  // namespace
}  // namespace chargenav
