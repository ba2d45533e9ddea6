// The middleware-free message conversions (bridge/messages.hpp): grids round-trip,
// scans cross-checked against a brute-force placement, odometry, commands, paths.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "chargenav/bridge/messages.hpp"
#include "chargenav/core/error.hpp"
#include "chargenav/core/random.hpp"
#include "chargenav/grid/map_io.hpp"

using namespace chargenav;

namespace {

GridMap random_grid(int w, int h, double res, Vec2 origin, std::uint64_t seed) {
  GridMap g(w, h, res, origin);
  Rng rng(seed);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (rng.uniform() < 0.3) g.set_blocked({x, y});
  return g;
}

}  // namespace

TEST(BridgeGrid, RoundTripsEveryCellOriginAndResolution) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const GridMap g = random_grid(13 + static_cast<int>(seed), 7, 0.05 * static_cast<double>(seed), {-1.5, 2.25}, seed);
    const OccupancyGridMsg m = grid_to_message(g);
    EXPECT_EQ(m.width, g.width());
    EXPECT_EQ(m.height, g.height());
    const ConvertedGrid back = grid_from_message(m);
    EXPECT_EQ(back.grid, g);
    EXPECT_TRUE(back.unknown.empty());
  }
}

TEST(BridgeGrid, RowZeroIsTheBottomRowAtOriginY) {
  // One occupied value at data index width * 1 + 2: column 2 of the second row from the bottom.
  OccupancyGridMsg m;
  m.width = 4;
  m.height = 3;
  m.resolution = 0.5;
  m.origin = Pose2{10.0, 20.0, 0.0};
  m.data.assign(12, 0);
  m.data[4 * 1 + 2] = 100;
  const GridMap g = grid_from_message(m).grid;
  EXPECT_EQ(g.obstacle_count(), 1u);
  EXPECT_TRUE(g.blocked(Cell{2, 1}));
  // Its world centre: origin + (col + 0.5, row + 0.5) * res.
  EXPECT_TRUE(g.blocked_world(Vec2{10.0 + 2.5 * 0.5, 20.0 + 1.5 * 0.5}));
}

TEST(BridgeGrid, ThresholdsAsMapServerAndUnknownCells) {
  OccupancyGridMsg m;
  m.width = 6;
  m.height = 1;
  m.resolution = 1.0;
  m.data = {0, 19, 20, 65, 66, -1};  // free, free (0.19 < 0.196), unknown, unknown (not > 0.65), occupied, unknown
  const ConvertedGrid b = grid_from_message(m);
  const bool blocked[] = {false, false, true, true, true, true};
  const std::uint8_t unknown[] = {0, 0, 1, 1, 0, 1};
  ASSERT_EQ(b.unknown.size(), 6u);
  for (int x = 0; x < 6; ++x) {
    EXPECT_EQ(b.grid.blocked({x, 0}), blocked[x]) << x;
    EXPECT_EQ(b.unknown[static_cast<std::size_t>(x)], unknown[x]) << x;
  }
  GridConversionOptions free_unknown;
  free_unknown.unknown = UnknownCells::free;
  const ConvertedGrid f = grid_from_message(m, free_unknown);
  EXPECT_EQ(f.grid.obstacle_count(), 1u);
  // Back to a message: unknown stays -1, blocked 100, free 0.
  const OccupancyGridMsg again = grid_to_message(b.grid, b.unknown);
  const std::int8_t expected[] = {0, 0, -1, -1, 100, -1};
  for (int x = 0; x < 6; ++x) EXPECT_EQ(again.data[static_cast<std::size_t>(x)], expected[x]);
}

TEST(BridgeGrid, AgreesWithTheMapServerLoaderOnAShippedMap) {
  // The same image through load_ros_map and through a message built from its pixels'
  // occupancy as map_server publishes it (0, 100, -1) gives the same grid.
  const LoadedMap lm = load_ros_map(std::string(CHARGENAV_SHARED_DATA) + "/ros/tb3_sandbox.yaml");
  const OccupancyGridMsg m = grid_to_message(lm.grid, lm.unknown);
  const ConvertedGrid b = grid_from_message(m);
  EXPECT_EQ(b.grid, lm.grid);
  EXPECT_EQ(b.unknown, lm.unknown);
}

TEST(BridgeGrid, BadMessagesNameTheField) {
  OccupancyGridMsg m;
  m.width = 2;
  m.height = 2;
  m.resolution = 0.1;
  m.data = {0, 0, 0};
  EXPECT_THROW(
      {
        try {
          grid_from_message(m);
        } catch (const InvalidInput& e) {
          EXPECT_NE(std::string(e.what()).find("map.data"), std::string::npos) << e.what();
          throw;
        }
      },
      InvalidInput);
  m.data = {0, 0, 0, 101};
  EXPECT_THROW(grid_from_message(m), InvalidInput);
  m.data = {0, 0, 0, 0};
  m.origin.theta = 0.3;
  try {
    grid_from_message(m);
    ADD_FAILURE() << "a rotated map was accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("map.info.origin.yaw"), std::string::npos) << e.what();
  }
  m.origin.theta = 0.0;
  m.resolution = 0.0;
  EXPECT_THROW(grid_from_message(m), InvalidInput);
}

TEST(BridgeQuaternion, YawRoundTripsAndIgnoresScale) {
  for (double yaw = -3.1; yaw < 3.15; yaw += 0.37) {
    const Quaternion q = quaternion_from_yaw(yaw);
    EXPECT_NEAR(std::hypot(std::hypot(q.x, q.y), std::hypot(q.z, q.w)), 1.0, 1e-12);
    EXPECT_NEAR(wrap_angle(yaw_from_quaternion(q) - yaw), 0.0, 1e-12);
    // A roll of pi flips the body y axis but not where x points: the same yaw.
    const Quaternion roll{std::cos(0.5 * yaw), std::sin(0.5 * yaw), 0.0, 0.0};  // q_yaw * q_roll(pi)
    EXPECT_NEAR(wrap_angle(yaw_from_quaternion(roll) - yaw), 0.0, 1e-9) << yaw;
    const Quaternion s{q.x * 3.0, q.y * 3.0, q.z * 3.0, q.w * 3.0};
    EXPECT_NEAR(wrap_angle(yaw_from_quaternion(s) - yaw), 0.0, 1e-12) << yaw;
  }
}

TEST(BridgeScan, DetectionsMatchABruteForcePlacementAndClustering) {
  // Two small objects and an empty rest, seen from a rotated, translated pose.
  LaserScanMsg msg;
  msg.stamp = 4.5;
  msg.angle_min = -std::numbers::pi;
  msg.angle_increment = 2.0 * std::numbers::pi / 360.0;
  msg.angle_max = msg.angle_min + 359 * msg.angle_increment;
  msg.range_min = 0.05;
  msg.range_max = 8.0;
  msg.ranges.assign(360, std::numeric_limits<float>::infinity());
  for (int i = 10; i < 16; ++i) msg.ranges[static_cast<std::size_t>(i)] = 2.0f;
  for (int i = 200; i < 204; ++i) msg.ranges[static_cast<std::size_t>(i)] = 3.0f;
  msg.ranges[300] = std::numeric_limits<float>::quiet_NaN();
  msg.ranges[301] = 0.01f;  // below range_min: no return
  const LaserScan scan = scan_from_message(msg);
  const Pose2 pose{1.0, -2.0, 0.7};
  std::vector<ScanPoint> pts;
  std::vector<Detection> dets;
  scan_detections(scan, pose, ClusterOptions{}, pts, dets);
  // Brute force: every valid beam through the pose.
  std::vector<Vec2> expect;
  for (std::size_t i = 0; i < msg.ranges.size(); ++i) {
    const double r = msg.ranges[i];
    if (!std::isfinite(r) || r < msg.range_min || r > msg.range_max) continue;
    const double a = pose.theta + msg.angle_min + static_cast<double>(i) * msg.angle_increment;
    expect.push_back(Vec2{pose.x + r * std::cos(a), pose.y + r * std::sin(a)});
  }
  ASSERT_EQ(pts.size(), expect.size());
  for (std::size_t k = 0; k < pts.size(); ++k) {
    EXPECT_NEAR(pts[k].point.x, expect[k].x, 1e-6);
    EXPECT_NEAR(pts[k].point.y, expect[k].y, 1e-6);
  }
  ASSERT_EQ(dets.size(), 2u);
  // Each detection is its cluster's centroid (6 and 4 returns).
  Vec2 c0{}, c1{};
  for (int k = 0; k < 6; ++k) c0 += expect[static_cast<std::size_t>(k)];
  for (int k = 6; k < 10; ++k) c1 += expect[static_cast<std::size_t>(k)];
  EXPECT_EQ(dets[0].points, 6);
  EXPECT_EQ(dets[1].points, 4);
  EXPECT_NEAR(distance(dets[0].position, c0 / 6.0), 0.0, 1e-6);
  EXPECT_NEAR(distance(dets[1].position, c1 / 4.0), 0.0, 1e-6);
  EXPECT_DOUBLE_EQ(dets[0].stamp, 4.5);
}

TEST(BridgeScan, BadScansAreRefused) {
  LaserScanMsg msg;
  msg.angle_increment = 0.0;
  msg.range_max = 1.0;
  EXPECT_THROW(scan_from_message(msg), InvalidInput);
  msg.angle_increment = 0.01;
  msg.range_min = 2.0;
  EXPECT_THROW(scan_from_message(msg), InvalidInput);
}

TEST(BridgeOdometry, PoseAndBodyTwistRoundTrip) {
  const Pose2 p{3.0, -1.0, -2.5};
  const Twist2 v{0.4, -0.2, 0.9};
  const OdometryState s = odometry_from_message(odometry_to_message(1.0, p, v));
  EXPECT_NEAR(s.pose.x, p.x, 1e-12);
  EXPECT_NEAR(s.pose.y, p.y, 1e-12);
  EXPECT_NEAR(wrap_angle(s.pose.theta - p.theta), 0.0, 1e-12);
  EXPECT_EQ(s.twist, v);
}

TEST(BridgeCommand, LateralSpeedGoesToLinearYAndNaNNeverReachesTheMotors) {
  const TwistMsg m = twist_to_command(Twist2{0.5, -0.3, 0.2});
  EXPECT_EQ(m.linear_x, 0.5);
  EXPECT_EQ(m.linear_y, -0.3);
  EXPECT_EQ(m.angular_z, 0.2);
  EXPECT_EQ(m.linear_z, 0.0);
  EXPECT_EQ(m.angular_x, 0.0);
  EXPECT_EQ(command_to_twist(m), (Twist2{0.5, -0.3, 0.2}));
  const TwistMsg n = twist_to_command(Twist2{std::nan(""), std::numeric_limits<double>::infinity(), 0.1});
  EXPECT_EQ(n.linear_x, 0.0);
  EXPECT_EQ(n.linear_y, 0.0);
  EXPECT_EQ(n.angular_z, 0.1);
}

TEST(BridgePath, PosesFollowTheTangent) {
  const std::vector<Vec2> path{{0, 0}, {1, 0}, {1, 0}, {1, 2}, {0, 2}};
  const PathPoses p = path_poses(path);
  ASSERT_EQ(p.size(), path.size());
  for (std::size_t i = 0; i < path.size(); ++i) {
    EXPECT_EQ(p[i].x, path[i].x);
    EXPECT_EQ(p[i].y, path[i].y);
  }
  EXPECT_NEAR(p[0].theta, 0.0, 1e-12);
  EXPECT_NEAR(p[1].theta, std::numbers::pi / 2, 1e-12);  // the repeated point: the next distinct segment
  EXPECT_NEAR(p[2].theta, std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(p[3].theta, std::numbers::pi, 1e-12);
  EXPECT_NEAR(p[4].theta, std::numbers::pi, 1e-12);  // the last: the segment reaching it
  EXPECT_TRUE(path_poses(std::vector<Vec2>{}).empty());
}

TEST(BridgeFrames, ComposeAndInverseAgreeWithPointTransforms) {
  const Pose2 a{1.0, 2.0, 0.8}, b{-0.5, 0.3, -2.0};
  const Pose2 ab = compose(a, b);
  // b's origin seen from a's frame, by hand.
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  EXPECT_NEAR(ab.x, a.x + c * b.x - s * b.y, 1e-12);
  EXPECT_NEAR(ab.y, a.y + s * b.x + c * b.y, 1e-12);
  const Pose2 id = compose(a, inverse(a));
  EXPECT_NEAR(id.x, 0.0, 1e-12);
  EXPECT_NEAR(id.y, 0.0, 1e-12);
  EXPECT_NEAR(id.theta, 0.0, 1e-12);
  const Pose2 back = compose(inverse(a), ab);
  EXPECT_NEAR(back.x, b.x, 1e-12);
  EXPECT_NEAR(back.y, b.y, 1e-12);
  EXPECT_NEAR(wrap_angle(back.theta - b.theta), 0.0, 1e-12);
}
