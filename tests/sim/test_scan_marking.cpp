// Marking and clearing the known map from lidar scans (KnownMap::integrate_scan): a
// marked cell is cleared when a later beam passes through it, a static-map cell never
// is; a hidden obstacle is not marked until seen; static-map returns are not marked
// under pose noise; the fine copy and both fields equal a from-scratch build after
// random sequences of scans; the change lists are the net change.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "chargenav/core/error.hpp"
#include "chargenav/core/random.hpp"
#include "chargenav/sim/lidar.hpp"
#include "sim_test_util.hpp"
#include "chargenav/fusion/sensing.hpp"
#include "chargenav/sim/world.hpp"

namespace chargenav {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

using test::block_rect;

/// A 10 m x 8 m room with walls, at `res`.
GridMap room(double res) {
  GridMap m(static_cast<int>(std::lround(10.0 / res)), static_cast<int>(std::lround(8.0 / res)), res);
  block_rect(m, {0.0, 0.0}, {10.0, 0.2});
  block_rect(m, {0.0, 7.8}, {10.0, 8.0});
  block_rect(m, {0.0, 0.0}, {0.2, 8.0});
  block_rect(m, {9.8, 0.0}, {10.0, 8.0});
  return m;
}

MovingObstacleSpec parked(Vec2 at, double half, ObstacleShape shape = ObstacleShape::square) {
  MovingObstacleSpec s;
  s.shape = shape;
  s.size = half;
  s.speed_min = s.speed_max = 0.0;
  s.heading_rad = 0.0;
  s.position = at;
  return s;
}

LidarOptions exact_lidar() {
  LidarOptions o;
  o.range_noise_m = 0.0;
  return o;
}

std::size_t count_marked(const KnownMap& km) {
  std::size_t n = 0;
  for (int y = 0; y < km.grid().height(); ++y)
    for (int x = 0; x < km.grid().width(); ++x) n += km.scan_marked(Cell{x, y});
  return n;
}

TEST(ScanMarking, MarkedCellsAreClearedByLaterBeamsStaticOnesNever) {
  const GridMap map = room(0.05);
  KnownMap km(map);
  SimulatedLidar lidar(exact_lidar(), 1);
  LaserScan s;
  const Pose2 robot{2.0, 4.0, 0.0};
  {
    World w(map, {parked({5.0, 4.0}, 0.5)}, 1);  // a parked car the map does not know
    lidar.scan(w, robot, 0.0, s);
    const auto v0 = km.version();
    const ScanChanges ch = km.integrate_scan(s, robot);
    EXPECT_FALSE(ch.marked.empty());
    EXPECT_TRUE(ch.cleared.empty());
    EXPECT_EQ(km.version(), v0 + 1);
    for (const Cell& c : ch.marked) {
      EXPECT_TRUE(km.grid().blocked(c));
      EXPECT_TRUE(km.scan_marked(c));
      // The car's near face: cells at x in [4.5, 4.55).
      EXPECT_NEAR(km.grid().cell_center(c).x, 4.525, 0.051);
    }
    // The walls are explained by the static map: nothing else is marked.
    EXPECT_EQ(count_marked(km), ch.marked.size());
  }
  const std::size_t marked = count_marked(km);
  // The car leaves: the beams now pass through its cells to the wall and clear them.
  World empty(map, {}, 1);
  lidar.scan(empty, robot, 0.1, s);
  const ScanChanges ch = km.integrate_scan(s, robot);
  EXPECT_TRUE(ch.marked.empty());
  EXPECT_EQ(ch.cleared.size(), marked);
  EXPECT_EQ(count_marked(km), 0u);
  EXPECT_EQ(km.grid(), map);
  // A beam of a hand-made scan crossing a static-map cell does not clear it: from a
  // (wrong) pose outside the room, every beam runs through the wall.
  LaserScan fake;
  fake.range_max = 8.0;
  fake.angle_increment = 0.01;
  fake.ranges.assign(20, kInf);
  km.integrate_scan(fake, Pose2{-1.0, 4.0, -0.1});
  EXPECT_EQ(km.grid(), map);
}

TEST(ScanMarking, HiddenObstacleIsNotMarkedUntilSeen) {
  const GridMap known = room(0.05);
  GridMap truth = known;
  block_rect(truth, {6.0, 3.0}, {6.2, 5.0});  // an unknown wall...
  block_rect(truth, {7.5, 3.8}, {7.9, 4.2});  // ...with an unknown box behind it
  World w(truth, {}, 1);
  KnownMap km(known);
  SimulatedLidar lidar(exact_lidar(), 2);
  LaserScan s;
  auto box_marked = [&]() {
    int n = 0;
    for (int y = 0; y < km.grid().height(); ++y)
      for (int x = 0; x < km.grid().width(); ++x) {
        const Vec2 c = km.grid().cell_center(Cell{x, y});
        if (c.x >= 7.5 && c.x <= 7.9 && c.y >= 3.8 && c.y <= 4.2) n += km.grid().blocked(Cell{x, y});
      }
    return n;
  };
  const Pose2 behind_wall{2.0, 4.0, 0.0};
  lidar.scan(w, behind_wall, 0.0, s);
  const ScanChanges ch = km.integrate_scan(s, behind_wall);
  EXPECT_FALSE(ch.marked.empty());  // the unknown wall's face
  EXPECT_EQ(box_marked(), 0);
  const Pose2 beside{7.7, 6.5, 0.0};  // above the box: in line of sight
  lidar.scan(w, beside, 0.1, s);
  km.integrate_scan(s, beside);
  EXPECT_GT(box_marked(), 0);
}

TEST(ScanMarking, StaticReturnsAreNotMarkedUnderPoseNoise) {
  GridMap map = room(0.05);
  block_rect(map, {4.0, 2.0}, {6.0, 2.4});  // a known pillar row
  World w(map, {}, 1);
  LidarOptions lo;  // 1 cm range noise
  SimulatedLidar lidar(lo, 3);
  Rng rng(8);
  KnownMap tolerant(map), strict(map);
  ScanMarkingOptions zero;
  zero.static_tolerance_m = 0.0;
  LaserScan s;
  for (int k = 0; k < 50; ++k) {
    const Pose2 truth{rng.uniform(1.5, 8.5), rng.uniform(3.0, 6.5), rng.uniform(-3, 3)};
    // Localisation error: 3 cm and 0.3 degrees (sigma).
    const Pose2 est{truth.x + rng.normal(0, 0.03), truth.y + rng.normal(0, 0.03), truth.theta + rng.normal(0, 0.005)};
    lidar.scan(w, truth, 0.1 * k, s);
    EXPECT_TRUE(tolerant.integrate_scan(s, est).marked.empty()) << "scan " << k;
    strict.integrate_scan(s, est, zero);
  }
  EXPECT_EQ(tolerant.grid(), map);
  EXPECT_GT(count_marked(strict), 0u);  // without the tolerance the walls speckle
}

TEST(ScanMarking, NoMarkBeamsAndMarkMax) {
  const GridMap map = room(0.1);
  World w(map, {parked({5.0, 4.0}, 0.4, ObstacleShape::circle)}, 1);
  SimulatedLidar lidar(exact_lidar(), 4);
  LaserScan s;
  const Pose2 robot{2.0, 4.0, 0.0};
  lidar.scan(w, robot, 0.0, s);
  // The tracker owns every return closer than 3 m (the circle): none is marked.
  std::vector<std::uint8_t> no_mark(s.size(), 0);
  for (std::size_t i = 0; i < s.size(); ++i) no_mark[i] = s.ranges[i] < 3.0;
  KnownMap a(map);
  EXPECT_TRUE(a.integrate_scan(s, robot, {}, no_mark).marked.empty());
  // Marking only within 2 m: the circle at 2.6 m is not marked either.
  KnownMap b(map);
  ScanMarkingOptions near;
  near.mark_max_m = 2.0;
  EXPECT_TRUE(b.integrate_scan(s, robot, near).marked.empty());
  KnownMap c(map);
  EXPECT_FALSE(c.integrate_scan(s, robot).marked.empty());
  std::vector<std::uint8_t> short_mask(3, 0);
  EXPECT_THROW(c.integrate_scan(s, robot, {}, short_mask), InvalidInput);
  ScanMarkingOptions bad;
  bad.static_tolerance_m = -1.0;
  try {
    c.integrate_scan(s, robot, bad);
    ADD_FAILURE() << "no error";
  } catch (const InvalidInput& e) {
    EXPECT_EQ(std::string(e.what()).rfind("scan_marking.static_tolerance_m: expected", 0), 0u) << e.what();
  }
  bad = {};
  bad.raytrace_max_m = 0.0;
  EXPECT_THROW(c.integrate_scan(s, robot, bad), InvalidInput);
}

TEST(ScanMarking, RaytraceMaxLimitsClearing) {
  const GridMap map = room(0.1);
  KnownMap km(map);
  SimulatedLidar lidar(exact_lidar(), 5);
  LaserScan s;
  const Pose2 robot{2.0, 4.0, 0.0};
  World car(map, {parked({6.0, 4.0}, 0.4)}, 1);
  lidar.scan(car, robot, 0.0, s);
  ASSERT_FALSE(km.integrate_scan(s, robot).marked.empty());
  World empty(map, {}, 1);
  lidar.scan(empty, robot, 0.1, s);
  ScanMarkingOptions shortr;
  shortr.raytrace_max_m = 3.0;  // the car's cells at 3.6 m are out of clearing range
  EXPECT_TRUE(km.integrate_scan(s, robot, shortr).cleared.empty());
  EXPECT_FALSE(km.integrate_scan(s, robot).cleared.empty());
}

/// Every value of `f` below cap equals `ref`; the others are >= cap.
void expect_field(const DistanceField& f, const GridMap& g, double cap, const std::string& what) {
  const DistanceField ref = DistanceField::compute(g);
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x) {
      const double r = ref.clearance(Cell{x, y}), v = f.clearance(Cell{x, y});
      if (r < cap) ASSERT_EQ(v, r) << what << " cell " << x << "," << y;
      else ASSERT_GE(v, cap) << what << " cell " << x << "," << y;
    }
}

TEST(ScanMarking, GridsAndFieldsMatchAFromScratchBuildAfterRandomScans) {
  Rng rng(99);
  std::size_t total_marked = 0, total_cleared = 0;
  for (int trial = 0; trial < 6; ++trial) {
    const int factor = 1 + trial % 3;
    const double res = 0.2;
    GridMap known = room(res);
    for (int k = 0; k < 6; ++k) {
      const Vec2 p{rng.uniform(1, 9), rng.uniform(1, 7)};
      block_rect(known, p, p + Vec2{0.4, 0.4});
    }
    GridMap truth = known;
    for (int k = 0; k < 8; ++k) {
      const Vec2 p{rng.uniform(1, 9), rng.uniform(1, 7)};
      block_rect(truth, p, p + Vec2{0.6, 0.2});
    }
    const double cap = trial % 2 ? 1.0 : kInf;
    test::SensedMap km(known, truth, factor, cap);
    std::vector<MovingObstacleSpec> specs;
    for (int k = 0; k < 4; ++k) {
      MovingObstacleSpec sp;
      sp.shape = k % 2 ? ObstacleShape::square : ObstacleShape::circle;
      sp.size = 0.3;
      sp.motion = MotionKind::loop;
      sp.waypoints = {{2.0, 2.0}, {8.0, 2.0}, {8.0, 6.0}, {2.0, 6.0}};
      sp.speed_min = sp.speed_max = 1.5;
      sp.phase = 0.25 * k;
      specs.push_back(sp);
    }
    World w(truth, specs, 3);
    LidarOptions lo;
    lo.dropout = 0.05;
    lo.beams = 180;
    SimulatedLidar lidar(lo, 10 + trial);
    LaserScan s;
    std::vector<std::uint8_t> no_mark;
    for (int step = 0; step < 25; ++step) {
      Cell rc;
      do {
        rc = Cell{static_cast<int>(rng.uniform_int(0, truth.width() - 1)), static_cast<int>(rng.uniform_int(0, truth.height() - 1))};
      } while (truth.blocked(rc));
      const Pose2 tp{truth.cell_center(rc).x, truth.cell_center(rc).y, rng.uniform(-3, 3)};
      const Pose2 est{tp.x + rng.normal(0, 0.02), tp.y + rng.normal(0, 0.02), tp.theta + rng.normal(0, 0.003)};
      lidar.scan(w, tp, w.time(), s);
      no_mark.assign(s.size(), 0);
      if (step % 3 == 0)
        for (auto& f : no_mark) f = rng.bernoulli(0.3);
      if (step % 7 == 3) km.sense(tp.position(), 2.0);  // the ideal sensor in between
      const GridMap before = km.grid();
      const auto v0 = km.version();
      const ScanChanges ch = km.integrate_scan(s, est, {}, step % 3 == 0 ? std::span<const std::uint8_t>(no_mark)
                                                                         : std::span<const std::uint8_t>{});
      // The lists are the net change: marked were free, cleared were blocked.
      std::size_t diff = 0;
      for (int y = 0; y < before.height(); ++y)
        for (int x = 0; x < before.width(); ++x) diff += before.blocked(Cell{x, y}) != km.grid().blocked(Cell{x, y});
      EXPECT_EQ(diff, ch.marked.size() + ch.cleared.size());
      total_marked += ch.marked.size();
      total_cleared += ch.cleared.size();
      for (const Cell& c : ch.marked) EXPECT_TRUE(before.is_free(c) && km.grid().blocked(c));
      for (const Cell& c : ch.cleared) EXPECT_TRUE(before.blocked(c) && km.grid().is_free(c));
      EXPECT_EQ(km.version(), v0 + (ch.empty() ? 0 : 1));
      // The static map stays.
      for (int y = 0; y < known.height(); ++y)
        for (int x = 0; x < known.width(); ++x)
          if (known.blocked(Cell{x, y})) ASSERT_TRUE(km.grid().blocked(Cell{x, y}));
      // Both resolutions hold the same obstacles; both fields are exact below the cap.
      ASSERT_TRUE(km.field_current());
      if (factor > 1) ASSERT_EQ(km.dwa_grid(), upsample_map(km.grid(), factor)) << "trial " << trial << " step " << step;
      expect_field(km.field(), km.grid(), cap, "planning field, trial " + std::to_string(trial));
      expect_field(km.dwa_field(), km.dwa_grid(), cap, "dwa field, trial " + std::to_string(trial));
      w.step(0.3);
    }
  }
  // The sequences really mark (unknown walls, passing shapes) and clear (shapes gone).
  EXPECT_GT(total_marked, 200u);
  EXPECT_GT(total_cleared, 50u);
}

/// The recovery's clear: the marks within the radius are forgotten (and only they),
/// the static map stays, both fields equal a recompute of the map below the cap, and
/// the next scan marks what is really there again.
TEST(ScanMarking, ClearMarksForgetsTheMarksNearAPointOnly) {
  for (int factor : {1, 2}) {
    const GridMap map = room(0.1);
    KnownMap km(map, factor, 1.0);
    SimulatedLidar lidar(exact_lidar(), 2);
    LaserScan s;
    const Pose2 robot{2.0, 4.0, 0.0};
    World w(map, {parked({4.0, 4.0}, 0.3), parked({2.0, 6.5}, 0.3)}, 1);
    lidar.scan(w, robot, 0.0, s);
    (void)km.integrate_scan(s, robot);
    const std::size_t before = count_marked(km);
    ASSERT_GT(before, 2u);
    const auto v0 = km.version();
    const std::span<const Cell> freed = km.clear_marks({4.0, 4.0}, 0.6);
    ASSERT_FALSE(freed.empty());
    EXPECT_EQ(km.version(), v0 + 1);
    EXPECT_EQ(count_marked(km) + freed.size(), before);
    for (const Cell& c : freed) {
      EXPECT_FALSE(km.grid().blocked(c));
      EXPECT_LE(distance(km.grid().cell_center(c), {4.0, 4.0}), 0.6 + 0.1);
    }
    EXPECT_GT(count_marked(km), 0u);  // the other car's marks stay
    for (int y = 0; y < map.height(); ++y)
      for (int x = 0; x < map.width(); ++x)
        if (map.blocked(Cell{x, y})) EXPECT_TRUE(km.grid().blocked(Cell{x, y}));  // the static layer stays
    const DistanceField ref = DistanceField::compute(km.grid());
    const DistanceField fine_ref = DistanceField::compute(km.dwa_grid());
    for (int y = 0; y < km.grid().height(); ++y)
      for (int x = 0; x < km.grid().width(); ++x)
        if (ref.clearance(Cell{x, y}) < 1.0) EXPECT_EQ(km.field().clearance(Cell{x, y}), ref.clearance(Cell{x, y}));
    for (int y = 0; y < km.dwa_grid().height(); ++y)
      for (int x = 0; x < km.dwa_grid().width(); ++x)
        if (fine_ref.clearance(Cell{x, y}) < 1.0)
          EXPECT_EQ(km.dwa_field().clearance(Cell{x, y}), fine_ref.clearance(Cell{x, y}));
    // Nothing marked there any more: a second clear frees nothing; a scan marks again.
    EXPECT_TRUE(km.clear_marks({4.0, 4.0}, 0.6).empty());
    EXPECT_EQ(km.version(), v0 + 1);
    lidar.scan(w, robot, 0.1, s);
    EXPECT_FALSE(km.integrate_scan(s, robot).marked.empty());
    EXPECT_THROW((void)km.clear_marks({4.0, 4.0}, -1.0), InvalidInput);
  }
}

}  // namespace
}  // namespace chargenav
