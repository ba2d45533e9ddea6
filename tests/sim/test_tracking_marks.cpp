// Which returns the known map explains (KnownMap::explains) and what that does to the
// tracker (ObstacleTracking::process with a KnownMap): the static map always explains,
// a scan's mark only once it is old enough; a walker whose first returns were marked
// (no track yet) is still tracked, with the right velocity, where explaining by every
// mark (explain_mark_age_s = 0, the old behaviour) never made a track of it; a standing
// box is marked into the map and not given to the DWA a second time.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "chargenav/sim/lidar.hpp"
#include "chargenav/fusion/obstacle_tracking.hpp"
#include "chargenav/fusion/sensing.hpp"
#include "chargenav/sim/world.hpp"
#include "sim_test_util.hpp"

namespace chargenav {
namespace {

using test::block_rect;

/// A 10 m x 8 m room with walls, 5 cm cells.
GridMap room() {
  GridMap m(200, 160, 0.05);
  block_rect(m, {0.0, 0.0}, {10.0, 0.2});
  block_rect(m, {0.0, 7.8}, {10.0, 8.0});
  block_rect(m, {0.0, 0.0}, {0.2, 8.0});
  block_rect(m, {9.8, 0.0}, {10.0, 8.0});
  return m;
}

MovingObstacleSpec disc(Vec2 at, double radius, double speed, double heading) {
  return test::bouncing(ObstacleShape::circle, radius, at, heading, speed);
}

LidarOptions exact_lidar() {
  LidarOptions o;
  o.range_noise_m = 0.0;
  o.dropout = 0.0;
  return o;
}

TEST(MarkExplanation, TheStaticMapAlwaysExplainsAScansMarkOnlyOnceItIsOld) {
  const GridMap m = room();
  KnownMap km(m);
  World w(m, {disc({5.0, 4.0}, 0.25, 0.0, 0.0)}, 1);
  SimulatedLidar lidar(exact_lidar(), 2);
  const Pose2 robot{2.0, 4.0, 0.0};
  LaserScan s;
  lidar.scan(w, robot, 3.0, s);  // stamped t = 3 s
  (void)km.integrate_scan(s, robot);
  const Vec2 face{4.74, 4.0};  // just in front of the box's face, 1 cm off its mark
  ASSERT_TRUE(km.scan_marked(m.world_to_cell({4.76, 4.0})));
  EXPECT_FALSE(km.explains(face, 0.15, 3.0, 1.0)) << "a mark of this scan is not old enough";
  EXPECT_FALSE(km.explains(face, 0.15, 3.9, 1.0));
  EXPECT_TRUE(km.explains(face, 0.15, 4.0, 1.0)) << "one second later it is";
  EXPECT_TRUE(km.explains(face, 0.15, 3.0, 0.0)) << "age 0: every mark explains at once";
  // The static map explains at any age; off the map counts as explained; free space never.
  EXPECT_TRUE(km.explains({0.3, 4.0}, 0.15, 3.0, 1e9));
  EXPECT_TRUE(km.explains({-1.0, 4.0}, 0.15, 3.0, 1.0));
  EXPECT_FALSE(km.explains({3.0, 2.0}, 0.15, 100.0, 0.0));
  // Beyond the tolerance nothing explains.
  EXPECT_FALSE(km.explains({4.5, 4.0}, 0.15, 100.0, 0.0));
  // The box leaves: a later scan clears its marks, which explain nothing after that.
  World empty(m, {}, 1);
  lidar.scan(empty, robot, 5.0, s);
  (void)km.integrate_scan(s, robot);
  EXPECT_FALSE(km.scan_marked(m.world_to_cell({4.76, 4.0})));
  EXPECT_FALSE(km.explains(face, 0.15, 100.0, 0.0));
}

struct WalkerRun {
  bool tracked = false;   ///< a confirmed track within 0.3 m of the walker at the end
  double speed_error = 1e9;
};

/// A walker crossing 3 m in front of a standing robot at 0.4 m/s, its first scan
/// integrated without any no-mark (nothing is tracked yet, so it is marked), then 3 s
/// of scans through ObstacleTracking and integrate_scan as FusedController does.
WalkerRun walk(double explain_mark_age_s) {
  const GridMap m = room();
  KnownMap km(m);
  World w(m, {disc({3.0, 5.0}, 0.3, 0.4, 0.0)}, 1);
  SimulatedLidar lidar(exact_lidar(), 2);
  const Pose2 robot{5.0, 2.0, std::numbers::pi / 2};
  ObstacleTrackingOptions opt;
  opt.explain_mark_age_s = explain_mark_age_s;
  ObstacleTracking tracking(opt);
  LaserScan s;
  lidar.scan(w, robot, w.time(), s);
  (void)km.integrate_scan(s, robot, opt.marking);  // NB: its returns are marked
  for (int k = 0; k < 30; ++k) {
    w.step(0.1);
    lidar.scan(w, robot, w.time(), s);
    if (explain_mark_age_s > 0.0) tracking.process(s, robot, km);
    else tracking.process(s, robot, km.dwa_grid(), km.dwa_field());
    (void)km.integrate_scan(s, robot, opt.marking, tracking.no_mark());
  }
  const MovingObstacle& truth = w.moving()[0];
  WalkerRun out;
  for (const Track& t : tracking.tracker().tracks()) {
    if (!t.confirmed || distance(t.position, truth.position) > 0.3) continue;
    out.tracked = true;
    out.speed_error = std::min(out.speed_error, norm(t.velocity - truth.velocity));
  }
  return out;
}

TEST(MarkExplanation, AWalkerWhoseFirstReturnsWereMarkedIsStillTracked) {
  const WalkerRun now = walk(ObstacleTrackingOptions{}.explain_mark_age_s);
  EXPECT_TRUE(now.tracked);
  EXPECT_LT(now.speed_error, 0.15) << "the track's velocity against the walker's 0.4 m/s";
  // Explained by every mark, the walker's returns were its own marks' from the second
  // scan on: no track was ever made (smoothers_world under the lidar).
  const WalkerRun old = walk(0.0);
  EXPECT_FALSE(old.tracked);
}

TEST(MarkExplanation, AStandingBoxIsMarkedAndNotGivenToTheDwaTwice) {
  const GridMap m = room();
  KnownMap km(m);
  World w(m, {disc({5.0, 5.0}, 0.25, 0.0, 0.0)}, 1);
  SimulatedLidar lidar(exact_lidar(), 2);
  const Pose2 robot{5.0, 2.0, std::numbers::pi / 2};
  ObstacleTracking tracking;
  LaserScan s;
  int confirmed_scans = 0;  // scans with a confirmed track of the box
  for (int k = 0; k < 30; ++k) {
    const double t = 0.1 * k;
    lidar.scan(w, robot, t, s);
    tracking.process(s, robot, km);
    (void)km.integrate_scan(s, robot, ObstacleTrackingOptions{}.marking, tracking.no_mark());
    bool tracked = false;
    for (const Track& tr : tracking.tracker().tracks())
      tracked = tracked || (tr.confirmed && distance(tr.position, Vec2{5.0, 5.0}) < 0.5);
    if (!tracked) continue;
    ++confirmed_scans;
    for (const MovingObstacle& o : tracking.obstacles(t))
      EXPECT_GT(distance(o.position, Vec2{5.0, 5.0}), 0.5) << "the box is also a DWA obstacle at t = " << t;
  }
  EXPECT_GT(confirmed_scans, 0) << "the box was never tracked: the check above saw nothing";
  EXPECT_TRUE(km.scan_marked(m.world_to_cell({5.0, 4.76}))) << "the box's face is in the map";
}

// The map's edge is an obstacle (the planner and the DWA keep off it), and a beam that
// leaves a map without walls returns from it: those returns are the map's, not objects
// (before 0.15 they became standing tracks along the border, most of the discs the DWA
// saw on paper_moving under realistic).
TEST(MarkExplanation, ReturnsFromTheMapEdgeAreExplained) {
  const GridMap m(80, 60, 0.05);  // 4 x 3 m, no walls
  KnownMap km(m);
  World w(m, {}, 1);
  LidarOptions lo = exact_lidar();
  lo.range_noise_m = 0.01;
  SimulatedLidar lidar(lo, 2);
  const Pose2 robot{2.0, 1.5, 0.3};
  ObstacleTracking tracking;
  LaserScan s;
  int returns = 0;
  for (int k = 0; k < 20; ++k) {
    lidar.scan(w, robot, 0.1 * k, s);
    for (const double r : s.ranges) returns += std::isfinite(r) ? 1 : 0;
    tracking.process(s, robot, km);
    (void)km.integrate_scan(s, robot, ObstacleTrackingOptions{}.marking, tracking.no_mark());
    EXPECT_TRUE(tracking.tracker().tracks().empty()) << "a track at the map's edge at scan " << k;
  }
  ASSERT_GT(returns, 20 * 300) << "the lidar saw no edge: the check above saw nothing";
  // Just inside the edge, within the tolerance: explained; farther in: not.
  EXPECT_TRUE(km.explains({3.99, 1.5}, 0.15, 100.0, 0.0));
  EXPECT_TRUE(km.explains({1.0, 0.1}, 0.15, 100.0, 0.0));
  EXPECT_FALSE(km.explains({3.8, 1.5}, 0.15, 100.0, 0.0));
}

}  // namespace
}  // namespace chargenav
