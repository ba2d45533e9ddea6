// The simulated lidar: occlusion (a pallet behind a passing car, a box behind a wall),
// ranges equal to brute force on random layouts, noise statistics, dropout rate,
// determinism, the beam layout and the scan schedule; Rng::normal.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "chargenav/core/error.hpp"
#include "chargenav/core/random.hpp"
#include "chargenav/perception/ray_cast.hpp"
#include "chargenav/sim/lidar.hpp"
#include "sim_test_util.hpp"
#include "chargenav/sim/world.hpp"

namespace chargenav {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

using test::block_rect;

MovingObstacleSpec car(Vec2 at, double heading, double speed, double half = 0.4) {
  MovingObstacleSpec s = test::bouncing(ObstacleShape::square, half, at, heading, speed);
  s.name = "car";
  return s;
}

LidarOptions noiseless() {
  LidarOptions o;
  o.range_noise_m = 0.0;
  return o;
}

/// Index of the beam of a full-circle scan pointing closest to world angle a.
std::size_t beam_at(const LaserScan& s, double theta, double a) {
  const double rel = wrap_angle(a - theta) - s.angle_min;
  const auto n = static_cast<long>(s.size());
  long i = std::lround(rel / s.angle_increment);
  i = ((i % n) + n) % n;
  return static_cast<std::size_t>(i);
}

TEST(Lidar, OptionsAreValidatedByName) {
  EXPECT_NO_THROW(LidarOptions{}.validate());
  auto msg = [](auto edit) {
    LidarOptions o;
    edit(o);
    try {
      o.validate();
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(msg([](LidarOptions& o) { o.beams = 0; }).rfind("lidar.beams: expected", 0), 0u) << msg([](LidarOptions& o) { o.beams = 0; });
  EXPECT_NE(msg([](LidarOptions& o) { o.beams = 0; }).find("got 0"), std::string::npos);
  EXPECT_EQ(msg([](LidarOptions& o) { o.fov_rad = 7.0; }).rfind("lidar.fov_rad:", 0), 0u);
  EXPECT_EQ(msg([](LidarOptions& o) { o.range_max_m = kInf; }).rfind("lidar.range_max_m:", 0), 0u);
  EXPECT_EQ(msg([](LidarOptions& o) { o.range_min_m = 9.0; }).rfind("lidar.range_min_m:", 0), 0u);
  EXPECT_EQ(msg([](LidarOptions& o) { o.rate_hz = 0.0; }).rfind("lidar.rate_hz:", 0), 0u);
  EXPECT_EQ(msg([](LidarOptions& o) { o.range_noise_m = -0.1; }).rfind("lidar.range_noise_m:", 0), 0u);
  EXPECT_EQ(msg([](LidarOptions& o) { o.dropout = 1.5; }).rfind("lidar.dropout:", 0), 0u);
  EXPECT_THROW(SimulatedLidar(LidarOptions{.beams = -3}, 1), InvalidInput);
}

TEST(Lidar, BeamLayout) {
  GridMap m(20, 20, 0.5);
  World w(m, {}, 1);
  LaserScan s;
  SimulatedLidar full(noiseless(), 1);
  full.scan(w, Pose2{5, 5, 0}, 0.0, s);
  ASSERT_EQ(s.size(), 360u);
  EXPECT_DOUBLE_EQ(s.angle_increment, 2 * std::numbers::pi / 360);
  EXPECT_DOUBLE_EQ(s.angle_min, -std::numbers::pi);
  EXPECT_LT(s.angle(359), std::numbers::pi - 1e-6);  // no duplicate of beam 0
  EXPECT_EQ(s.range_min, 0.05);
  EXPECT_EQ(s.range_max, 8.0);
  LidarOptions part = noiseless();
  part.beams = 181;
  part.fov_rad = std::numbers::pi;
  SimulatedLidar front(part, 1);
  front.scan(w, Pose2{5, 5, 0}, 0.0, s);
  EXPECT_DOUBLE_EQ(s.angle_min, -std::numbers::pi / 2);
  EXPECT_NEAR(s.angle(180), std::numbers::pi / 2, 1e-12);
  // Beam 90 looks straight ahead (+x) to the map edge at x = 10.
  EXPECT_NEAR(s.ranges[90], 5.0, 1e-12);
}

TEST(Lidar, PalletBehindAPassingCarIsHiddenUntilInLineOfSight) {
  // 12 m x 6 m at 5 cm; a pallet (0.8 m) at x = 8; a car crossing x = 4 upwards.
  GridMap m(240, 120, 0.05);
  block_rect(m, {8.0, 2.6}, {8.8, 3.4});
  World w(m, {car({4.0, 3.0}, std::numbers::pi / 2, 1.0)}, 7);
  SimulatedLidar lidar(noiseless(), 3);
  const Pose2 robot{1.0, 3.0, 0.0};
  LaserScan s;
  int hidden = 0, seen = 0;
  for (int k = 0; k < 30; ++k) {
    lidar.scan(w, robot, w.time(), s);
    const MovingObstacle& c = w.moving()[0];
    // Every beam aimed at the pallet's face returns the car while the car covers it.
    for (double y = 2.62; y <= 3.38; y += 0.04) {
      const double a = std::atan2(y - 3.0, 8.0 - 1.0);
      const std::size_t i = beam_at(s, robot.theta, a);
      const double to_pallet = cast_ray_grid(m, robot.position(), {std::cos(s.angle(i)), std::sin(s.angle(i))}, 100);
      const bool car_in_way = ray_box(robot.position(), {std::cos(s.angle(i)), std::sin(s.angle(i))},
                                      c.position - Vec2{c.size, c.size}, c.position + Vec2{c.size, c.size}) < to_pallet;
      if (car_in_way) {
        EXPECT_LT(s.ranges[i], 3.0) << "beam " << i << " sees through the car";
        ++hidden;
      } else {
        EXPECT_DOUBLE_EQ(s.ranges[i], to_pallet) << "beam " << i << " at step " << k;
        ++seen;
      }
    }
    w.step(0.1);
  }
  EXPECT_GT(hidden, 20);
  EXPECT_GT(seen, 100);
}

TEST(Lidar, BoxBehindAWallGivesNoReturn) {
  GridMap m(200, 100, 0.05);
  block_rect(m, {4.0, 1.0}, {4.2, 4.0});   // wall
  block_rect(m, {7.0, 2.2}, {7.6, 2.8});   // box behind it
  World w(m, {}, 1);
  SimulatedLidar lidar(noiseless(), 5);
  LaserScan s;
  lidar.scan(w, Pose2{1.0, 2.5, 0.3}, 0.0, s);
  int aimed = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double a = 0.3 + s.angle(i);
    const Vec2 d{std::cos(a), std::sin(a)};
    const double box = ray_box({1.0, 2.5}, d, {6.975, 2.175}, {7.625, 2.825});
    if (box == kInf) continue;
    ++aimed;
    EXPECT_LT(s.ranges[i], 3.3) << "beam " << i << " reaches the box";
  }
  EXPECT_GT(aimed, 5);
}

TEST(Lidar, NoiselessRangesEqualBruteForceOnRandomLayouts) {
  Rng rng(2024);
  for (int trial = 0; trial < 40; ++trial) {
    const double res = trial % 2 ? 0.05 : 0.2;
    const int wc = static_cast<int>(rng.uniform_int(60, 160)), hc = static_cast<int>(rng.uniform_int(60, 160));
    GridMap m(wc, hc, res, Vec2{rng.uniform(-3, 3), rng.uniform(-3, 3)});
    for (int y = 0; y < hc; ++y)
      for (int x = 0; x < wc; ++x)
        if (rng.bernoulli(0.04)) m.set_blocked(Cell{x, y}, true);
    std::vector<MovingObstacleSpec> specs;
    const Vec2 o = m.origin();
    const double W = wc * res, H = hc * res;
    for (int k = 0; k < 6; ++k) {
      MovingObstacleSpec sp = car({o.x + rng.uniform(0.1 * W, 0.9 * W), o.y + rng.uniform(0.1 * H, 0.9 * H)}, 0.0, 0.0,
                                  rng.uniform(0.05, 0.08 * std::min(W, H)));
      if (k % 2) sp.shape = ObstacleShape::circle;
      // Free the shape's cells so it starts clear of the static obstacles.
      const double r = sp.size + res;
      for (int y = 0; y < hc; ++y)
        for (int x = 0; x < wc; ++x) {
          const Vec2 c = m.cell_center(Cell{x, y});
          if (std::abs(c.x - sp.position.x) <= r && std::abs(c.y - sp.position.y) <= r) m.set_blocked(Cell{x, y}, false);
        }
      specs.push_back(sp);
    }
    WorldOptions wo;
    wo.outside = trial % 3 ? OutsideMap::blocked : OutsideMap::ignored;
    World w(m, specs, 11, wo);
    Cell rc;
    do {
      rc = Cell{static_cast<int>(rng.uniform_int(0, wc - 1)), static_cast<int>(rng.uniform_int(0, hc - 1))};
    } while (m.blocked(rc));
    const Pose2 pose{m.cell_center(rc).x, m.cell_center(rc).y, rng.uniform(-3, 3)};
    LidarOptions lo = noiseless();
    lo.range_max_m = rng.uniform(2.0, 8.0);
    lo.beams = 90;
    SimulatedLidar lidar(lo, 1);
    LaserScan s;
    lidar.scan(w, pose, 0.0, s);
    for (std::size_t i = 0; i < s.size(); ++i) {
      const double a = pose.theta + s.angle(i);
      const Vec2 d{std::cos(a), std::sin(a)};
      double best = kInf;
      const int ring = wo.outside == OutsideMap::blocked ? 1 : 0;
      for (int y = -ring; y < hc + ring; ++y)
        for (int x = -ring; x < wc + ring; ++x)
          if (m.blocked(Cell{x, y}))
            best = std::min(best, ray_box(pose.position(), d, {o.x + x * res, o.y + y * res},
                                          {o.x + (x + 1) * res, o.y + (y + 1) * res}));
      for (const MovingObstacle& mo : w.moving())
        best = std::min(best, mo.shape == ObstacleShape::circle
                                  ? ray_circle(pose.position(), d, mo.position, mo.size)
                                  : ray_box(pose.position(), d, mo.position - Vec2{mo.size, mo.size},
                                            mo.position + Vec2{mo.size, mo.size}));
      if (best > lo.range_max_m) best = kInf;
      ASSERT_EQ(s.ranges[i], best) << "trial " << trial << " beam " << i;
    }
  }
}

/// A 10 m x 10 m room at 5 cm with its walls, the robot in the middle.
GridMap room() {
  GridMap m(200, 200, 0.05);
  block_rect(m, {0.0, 0.0}, {10.0, 0.2});
  block_rect(m, {0.0, 9.8}, {10.0, 10.0});
  block_rect(m, {0.0, 0.0}, {0.2, 10.0});
  block_rect(m, {9.8, 0.0}, {10.0, 10.0});
  return m;
}

TEST(Lidar, NoiseHasTheRequestedMeanAndSigma) {
  World w(room(), {}, 1);
  LidarOptions o;
  o.range_noise_m = 0.03;
  o.range_max_m = 15.0;  // every beam hits a wall
  SimulatedLidar noisy(o, 77);
  o.range_noise_m = 0.0;
  SimulatedLidar exact(o, 77);
  LaserScan s, t;
  double sum = 0, sum2 = 0;
  int n = 0;
  Rng rng(5);
  for (int k = 0; k < 100; ++k) {
    const Pose2 p{rng.uniform(3, 7), rng.uniform(3, 7), rng.uniform(-3, 3)};
    noisy.scan(w, p, k * 0.1, s);
    exact.scan(w, p, k * 0.1, t);
    for (std::size_t i = 0; i < s.size(); ++i) {
      ASSERT_TRUE(std::isfinite(t.ranges[i]));
      const double e = s.ranges[i] - t.ranges[i];
      sum += e;
      sum2 += e * e;
      ++n;
    }
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_LT(std::abs(mean), 4 * 0.03 / std::sqrt(n));  // 36000 beams
  EXPECT_NEAR(sd, 0.03, 0.03 * 0.03);
}

TEST(Lidar, DropoutRateAndClamping) {
  World w(room(), {}, 1);
  LidarOptions o;
  o.dropout = 0.2;
  o.range_noise_m = 0.5;  // large: clamping to [range_min, range_max] shows
  o.range_max_m = 5.5;
  SimulatedLidar lidar(o, 9);
  LaserScan s;
  int dropped = 0, n = 0;
  for (int k = 0; k < 100; ++k) {
    lidar.scan(w, Pose2{5.0, 5.0, 0.01 * k}, 0.1 * k, s);
    for (double r : s.ranges) {
      ++n;
      if (std::isnan(r)) ++dropped;
      else if (std::isfinite(r)) {
        EXPECT_GE(r, o.range_min_m);
        EXPECT_LE(r, o.range_max_m);
      }
    }
  }
  EXPECT_NEAR(static_cast<double>(dropped) / n, 0.2, 0.01);
  o.dropout = 1.0;
  SimulatedLidar dead(o, 9);
  dead.scan(w, Pose2{5.0, 5.0, 0.0}, 0.0, s);
  for (double r : s.ranges) EXPECT_TRUE(std::isnan(r));
}

TEST(Lidar, NothingWithinRangeIsInfinityAndTooCloseIsInvalid) {
  GridMap m(400, 400, 0.05);
  m.set_blocked(Cell{200, 200}, true);
  WorldOptions wo;
  wo.outside = OutsideMap::ignored;  // no walls at the map's edge
  World w(m, {}, 1, wo);
  SimulatedLidar lidar(noiseless(), 1);
  LaserScan s;
  lidar.scan(w, Pose2{7.0, 10.025, 0.0}, 0.0, s);  // 3 m left of the cell
  int inf = 0;
  for (std::size_t i = 0; i < s.size(); ++i) inf += s.ranges[i] == kInf;
  EXPECT_EQ(inf, 359);
  EXPECT_DOUBLE_EQ(s.ranges[180], 3.0);
  lidar.scan(w, Pose2{9.98, 10.025, 0.0}, 0.1, s);  // 2 cm from it: below range_min
  EXPECT_NEAR(s.ranges[180], 0.02, 1e-12);
  EXPECT_FALSE(s.valid(180));
}

TEST(Lidar, DeterministicForASeed) {
  GridMap m = room();
  block_rect(m, {6.0, 6.0}, {6.5, 7.0});
  World w(m, {car({3.0, 3.0}, 0.5, 0.8)}, 2);
  LidarOptions o;
  o.dropout = 0.1;
  SimulatedLidar a(o, 1234), b(o, 1234), c(o, 1235);
  LaserScan sa, sb, sc;
  bool differs = false;
  for (int k = 0; k < 5; ++k) {
    const Pose2 p{5.0, 5.0, 0.2 * k};
    a.scan(w, p, 0.1 * k, sa);
    b.scan(w, p, 0.1 * k, sb);
    c.scan(w, p, 0.1 * k, sc);
    ASSERT_EQ(sa.size(), sb.size());
    EXPECT_EQ(std::memcmp(sa.ranges.data(), sb.ranges.data(), sa.size() * sizeof(double)), 0);
    differs = differs || std::memcmp(sa.ranges.data(), sc.ranges.data(), sa.size() * sizeof(double)) != 0;
    w.step(0.1);
  }
  EXPECT_TRUE(differs);
}

TEST(Lidar, DueSchedulesAtTheRate) {
  World w(room(), {}, 1);
  SimulatedLidar lidar(noiseless(), 1);  // 10 Hz
  LaserScan s;
  int scans = 0;
  double t = 0.0;
  for (int k = 0; k < 200; ++k, t += 0.05) {  // a 20 Hz loop for 10 s
    if (lidar.due(t)) {
      lidar.scan(w, Pose2{5, 5, 0}, t, s);
      ++scans;
      EXPECT_EQ(k % 2, 0) << "scan on tick " << k;
    }
  }
  EXPECT_EQ(scans, 100);
  // A loop at 30 ms: scans on the first tick at or after each 0.1 s mark.
  SimulatedLidar l2(noiseless(), 1);
  scans = 0;
  t = 0.0;
  for (int k = 0; k < 334; ++k, t += 0.03)
    if (l2.due(t)) {
      l2.scan(w, Pose2{5, 5, 0}, t, s);
      ++scans;
    }
  EXPECT_EQ(scans, 100);  // 0 .. 9.99 s
}

TEST(Lidar, RngNormalStatistics) {
  Rng rng(42);
  double sum = 0, sum2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double z = rng.normal(1.5, 2.0);
    ASSERT_TRUE(std::isfinite(z));
    sum += z;
    sum2 += z * z;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 1.5, 4 * 2.0 / std::sqrt(n));
  EXPECT_NEAR(sd, 2.0, 0.02);
  Rng a(1), b(1);
  EXPECT_EQ(a.normal(3.0, 0.0), 3.0);
  b.uniform();
  b.uniform();
  EXPECT_EQ(a.uniform(), b.uniform());  // exactly two uniforms per normal
}

}  // namespace
}  // namespace chargenav
