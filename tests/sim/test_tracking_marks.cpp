// Which returns the known map explains (KnownMap::explains) and what that does to the
// tracker (ObstacleTracking::process with a KnownMap): the static map always explains,
// a scan's mark only once it is old enough; a walker whose first returns were marked
// (no track yet) is still tracked, with the right velocity, where explaining by every
// mark (explain_mark_age_s = 0, the old behaviour) never made a track of it; a standing
// box is marked into the map and not given to the DWA a second time; an object creeping
// slower than moving_speed_mps leaves no trail of marks behind it (tracks own marks).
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

/// The room with a standing 0.25 m box at (5, 4), seen once from (2, 4) by an exact
/// lidar at `stamp` and integrated into a known map of the room.
struct BoxSeen {
  GridMap m = room();
  KnownMap km{m};
  SimulatedLidar lidar{exact_lidar(), 2};
  Pose2 robot{2.0, 4.0, 0.0};
  LaserScan s;
  explicit BoxSeen(double stamp) {
    const World w(m, {disc({5.0, 4.0}, 0.25, 0.0, 0.0)}, 1);
    lidar.scan(w, robot, stamp, s);
    (void)km.integrate_scan(s, robot);
  }
};

TEST(MarkExplanation, TheStaticMapAlwaysExplainsAScansMarkOnlyOnceItIsOld) {
  BoxSeen b(3.0);  // stamped t = 3 s
  const GridMap& m = b.m;
  KnownMap& km = b.km;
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
  b.lidar.scan(empty, b.robot, 5.0, b.s);
  (void)km.integrate_scan(b.s, b.robot);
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

struct CreepRun {
  double trail_m = 0.0;  ///< the farthest scan mark from the creeper's centre at the end (m)
  bool marked_near = false;  ///< some mark within 0.2 m of its face at the end
  int marks = 0;             ///< scan-marked cells at the end
  bool tracked = false;      ///< a confirmed track within 0.3 m of it at the end
};

/// A 0.1 m robot creeping at 0.12 m/s straight at a standing lidar for 12 s (slower than
/// moving_speed_mps: its track reads "standing" and its returns are marked), through
/// ObstacleTracking, clear_cells(released_marks()) and integrate_scan as
/// FusedController does. The marks behind it are hidden from the beams by its body.
struct CreepSetup {
  GridMap map = room();
  Vec2 from{5.0, 5.5};
  double heading = -std::numbers::pi / 2;
  Pose2 robot{5.0, 1.0, std::numbers::pi / 2};
};

CreepRun creep(bool own_marks, double mark_tolerance_m, int premarked_scans = 0, const CreepSetup& setup = {}) {
  const GridMap& m = setup.map;
  KnownMap km(m);
  World w(m, {disc(setup.from, 0.1, 0.12, setup.heading)}, 1);
  SimulatedLidar lidar(LidarOptions{}, 2);
  const Pose2 robot = setup.robot;
  ObstacleTrackingOptions opt;
  opt.tracks_own_marks = own_marks;
  opt.explained_mark_tolerance_m = mark_tolerance_m;
  ObstacleTracking tracking(opt);
  LaserScan s;
  for (int k = 0; k < 120; ++k) {
    lidar.scan(w, robot, w.time(), s);
    if (k < premarked_scans) {  // NB: marked before any track could be made of it
      (void)km.integrate_scan(s, robot, opt.marking);
      w.step(0.1);
      continue;
    }
    tracking.process(s, robot, km);
    (void)km.clear_cells(tracking.released_marks());
    (void)km.integrate_scan(s, robot, opt.marking, tracking.no_mark());
    w.step(0.1);
  }
  const Vec2 at = w.moving()[0].position;
  CreepRun out;
  for (const Track& t : tracking.tracker().tracks()) out.tracked = out.tracked || (t.confirmed && distance(t.position, at) < 0.3);
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x) {
      if (!km.scan_marked(Cell{x, y})) continue;
      const double d = distance(m.cell_center(Cell{x, y}), at);
      out.trail_m = std::max(out.trail_m, d);
      ++out.marks;
      out.marked_near = out.marked_near || d < 0.1 + 0.2;
    }
  return out;
}

TEST(MarkExplanation, ASlowObjectLeavesNoTrailOfMarks) {
  // Tracks own their marks: what is marked is where the creeper is (its track's radius
  // + association margin + a cell of it), nothing behind.
  const CreepRun now = creep(true, ObstacleTrackingOptions{}.explained_mark_tolerance_m);
  EXPECT_TRUE(now.marked_near) << "the creeper is not in the map at all: the check below saw nothing";
  EXPECT_LT(now.trail_m, 0.1 + ObstacleTrackingOptions{}.association_margin_m + 0.2) << now.trail_m;
  // Before 0.15: its old marks explained its returns (0.15 m at 0.12 m/s in 1 s), the
  // track starved, and 1.4 m of trail stood in the aisle behind it.
  const CreepRun old = creep(false, 0.15);
  EXPECT_GT(old.trail_m, 0.8) << old.trail_m;
}

TEST(MarkExplanation, ACreeperInTheMapsTopRowsLeavesNoTrailEither) {
  // NB: the top rows have the largest padded cell indices (GridMap::index): the marks'
  // owners are kept per padded cell (a buffer of width x height overflowed here).
  // A 2 x 10 m corridor of 0.1 m cells: its top ten rows' padded indices lie past
  // width x height, and the creeper starts there.
  CreepSetup top;
  top.map = GridMap(20, 100, 0.1);
  block_rect(top.map, {0.0, 0.0}, {2.0, 0.1});
  block_rect(top.map, {0.0, 9.9}, {2.0, 10.0});
  block_rect(top.map, {0.0, 0.0}, {0.1, 10.0});
  block_rect(top.map, {1.9, 0.0}, {2.0, 10.0});
  top.from = {1.0, 9.5};
  top.robot = Pose2{1.0, 6.0, std::numbers::pi / 2};
  const CreepRun now = creep(true, ObstacleTrackingOptions{}.explained_mark_tolerance_m, 0, top);
  EXPECT_TRUE(now.marked_near);
  EXPECT_LT(now.trail_m, 0.1 + ObstacleTrackingOptions{}.association_margin_m + 0.2) << now.trail_m;
  const CreepRun old = creep(false, 0.15, 0, top);
  EXPECT_GT(old.trail_m, 0.8) << old.trail_m;
}

TEST(MarkExplanation, ACreeperMarkedBeforeItWasTrackedIsStillTracked) {
  // Its first second of returns is marked with no track to own them (say, too far for a
  // cluster). A mark explains only within explained_mark_tolerance_m: the creeper, 0.12 m
  // on after a second, is not its own old marks', and is tracked from then on.
  const CreepRun now = creep(true, ObstacleTrackingOptions{}.explained_mark_tolerance_m, 10);
  EXPECT_TRUE(now.tracked);
  // With the static map's 0.15 m its returns stayed explained by its own marks: never
  // tracked, and the marks chained behind it the whole way (three times as many cells).
  const CreepRun old = creep(true, 0.15, 10);
  EXPECT_FALSE(old.tracked);
  EXPECT_GT(old.marks, 2 * now.marks) << old.marks << " vs " << now.marks;
}

TEST(MarkExplanation, AMarkExplainsOnlyWithinItsOwnTolerance) {
  BoxSeen b(0.0);
  const GridMap& m = b.m;
  KnownMap& km = b.km;
  ASSERT_TRUE(km.scan_marked(m.world_to_cell({4.76, 4.0})));
  // 0.1 m in front of the marked face: within the static tolerance, beyond the mark's.
  const Vec2 p{4.65, 4.0};
  EXPECT_TRUE(km.explains(p, 0.15, 10.0, 1.0));
  EXPECT_FALSE(km.explains(p, 0.15, 10.0, 1.0, 0.05));
  EXPECT_TRUE(km.explains({4.73, 4.0}, 0.15, 10.0, 1.0, 0.05));
  // The static map's cells keep the full tolerance: 0.1 m off the west wall.
  EXPECT_TRUE(km.explains({0.3, 4.0}, 0.15, 10.0, 1.0, 0.05));
  // clear_cells forgets exactly the marks given (a free cell, a wall cell and cells off
  // the map are skipped).
  const Cell face = m.world_to_cell({4.76, 4.0}), wall = m.world_to_cell({0.1, 4.0});
  const std::vector<Cell> cells{face, Cell{40, 80}, wall, Cell{-1, 5}, Cell{m.width(), 5}};
  const std::span<const Cell> freed = km.clear_cells(cells);
  ASSERT_EQ(freed.size(), 1u);
  EXPECT_EQ(freed[0], face);
  EXPECT_FALSE(km.scan_marked(face));
  EXPECT_FALSE(km.grid().blocked(face));
  EXPECT_TRUE(km.grid().blocked(wall));
  // ... and the field knows: around it (below the exact cap) it equals a full compute.
  const DistanceField fresh = DistanceField::compute(km.grid());
  for (int y = face.y - 20; y <= face.y + 20; ++y)
    for (int x = face.x - 20; x <= face.x + 20; ++x)
      if (fresh.clearance(Cell{x, y}) < km.exact_below_m())
        ASSERT_EQ(km.field().clearance(Cell{x, y}), fresh.clearance(Cell{x, y})) << x << "," << y;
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
