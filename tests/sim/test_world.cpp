// World geometry and moving obstacles: exact collision distances cross-checked against
// independent brute force, and the motion invariants of every motion kind.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "chargenav/core/error.hpp"
#include "chargenav/core/random.hpp"
#include "chargenav/sim/world.hpp"
#include "sim_test_util.hpp"

namespace chargenav {
namespace {

// ---------------------------------------------------------------------------
// Independent brute-force geometry (no code shared with the library).

double pt_seg(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 d = b - a;
  const double l2 = dot(d, d);
  double t = l2 > 0 ? dot(p - a, d) / l2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return distance(p, a + d * t);
}

std::vector<Vec2> polygon_of(const PlacedFootprint& f) {
  return {f.corners[0], f.corners[1], f.corners[2], f.corners[3]};
}

bool sat_overlap(const std::vector<Vec2>& A, const std::vector<Vec2>& B) {
  auto axes = [](const std::vector<Vec2>& P, std::vector<Vec2>& out) {
    for (std::size_t i = 0; i < P.size(); ++i) {
      const Vec2 e = P[(i + 1) % P.size()] - P[i];
      out.push_back({-e.y, e.x});
    }
  };
  std::vector<Vec2> ax;
  axes(A, ax);
  axes(B, ax);
  for (const Vec2& n : ax) {
    double a0 = 1e300, a1 = -1e300, b0 = 1e300, b1 = -1e300;
    for (const Vec2& p : A) a0 = std::min(a0, dot(p, n)), a1 = std::max(a1, dot(p, n));
    for (const Vec2& p : B) b0 = std::min(b0, dot(p, n)), b1 = std::max(b1, dot(p, n));
    if (a1 < b0 || b1 < a0) return false;
  }
  return true;
}

double poly_poly(const std::vector<Vec2>& A, const std::vector<Vec2>& B) {
  if (sat_overlap(A, B)) return 0.0;
  double d = 1e300;
  for (std::size_t i = 0; i < A.size(); ++i)
    for (std::size_t j = 0; j < B.size(); ++j) {
      d = std::min(d, pt_seg(A[i], B[j], B[(j + 1) % B.size()]));
      d = std::min(d, pt_seg(B[j], A[i], A[(i + 1) % A.size()]));
    }
  return d;
}

std::vector<Vec2> box_poly(Vec2 lo, Vec2 hi) { return {lo, {hi.x, lo.y}, hi, {lo.x, hi.y}}; }

double brute_box(const PlacedFootprint& f, Vec2 lo, Vec2 hi) {
  if (f.shape == FootprintShape::circle) {
    const double dx = std::max({lo.x - f.center.x, 0.0, f.center.x - hi.x});
    const double dy = std::max({lo.y - f.center.y, 0.0, f.center.y - hi.y});
    return std::max(0.0, std::hypot(dx, dy) - f.radius);
  }
  return poly_poly(polygon_of(f), box_poly(lo, hi));
}

/// Distance from the footprint to everything outside the map rectangle.
double brute_edge(const PlacedFootprint& f, const GridMap& m) {
  const double x0 = m.origin().x, y0 = m.origin().y;
  const double x1 = x0 + m.width() * m.resolution(), y1 = y0 + m.height() * m.resolution();
  auto inner = [&](Vec2 p) { return std::min({p.x - x0, x1 - p.x, p.y - y0, y1 - p.y}); };
  if (f.shape == FootprintShape::circle) return std::max(0.0, inner(f.center) - f.radius);
  double d = 1e300;
  for (const Vec2& c : f.corners) d = std::min(d, inner(c));
  return std::max(0.0, d);
}

double brute_static(const PlacedFootprint& f, const GridMap& m) {
  double d = brute_edge(f, m);
  const double r = m.resolution();
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x)
      if (m.blocked(Cell{x, y})) {
        const Vec2 lo{m.origin().x + x * r, m.origin().y + y * r};
        d = std::min(d, brute_box(f, lo, lo + Vec2{r, r}));
      }
  return d;
}

Footprint random_footprint(Rng& rng) {
  Footprint f;
  if (rng.bernoulli(0.5)) {
    f.shape = FootprintShape::circle;
    f.radius_m = rng.uniform(0.05, 0.6);
  } else {
    f.shape = FootprintShape::rectangle;
    f.length_m = rng.uniform(0.1, 1.2);
    f.width_m = rng.uniform(0.1, 1.0);
  }
  return f;
}

TEST(FootprintGeometry, BoxDistanceMatchesBruteForce) {
  Rng rng(11);
  for (int k = 0; k < 4000; ++k) {
    const Footprint f = random_footprint(rng);
    const Pose2 p{rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-4, 4)};
    const PlacedFootprint pf = place_footprint(f, p);
    const Vec2 lo{rng.uniform(-2, 1.5), rng.uniform(-2, 1.5)};
    const Vec2 hi = lo + Vec2{rng.uniform(0.01, 1.5), rng.uniform(0.01, 1.5)};
    EXPECT_NEAR(footprint_box_distance(pf, lo, hi), brute_box(pf, lo, hi), 1e-9) << "case " << k;
  }
}

TEST(FootprintGeometry, BoxDistanceBracketsBoundarySampling) {
  // Sampled boundaries: the sampled distance is >= the exact one (when disjoint) and
  // exceeds it by at most the sampling step; overlap is seen by interior samples.
  Rng rng(12);
  constexpr int n = 100;
  for (int k = 0; k < 300; ++k) {
    Footprint f;
    f.shape = FootprintShape::rectangle;
    f.length_m = rng.uniform(0.2, 1.0);
    f.width_m = rng.uniform(0.2, 0.8);
    const PlacedFootprint pf = place_footprint(f, Pose2{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-4, 4)});
    const Vec2 lo{rng.uniform(-1.5, 1), rng.uniform(-1.5, 1)};
    const Vec2 hi = lo + Vec2{rng.uniform(0.1, 1), rng.uniform(0.1, 1)};
    const double exact = footprint_box_distance(pf, lo, hi);
    // Interior sampling of the rectangle: any sample in the box means overlap.
    bool overlap = false;
    for (int i = 0; i <= 40 && !overlap; ++i)
      for (int j = 0; j <= 40 && !overlap; ++j) {
        const Vec2 q = pf.corners[2] + (pf.corners[3] - pf.corners[2]) * (i / 40.0) +
                       (pf.corners[1] - pf.corners[2]) * (j / 40.0);
        overlap = q.x >= lo.x && q.x <= hi.x && q.y >= lo.y && q.y <= hi.y;
      }
    if (overlap) {
      EXPECT_EQ(exact, 0.0);
      continue;
    }
    std::vector<Vec2> a, b;
    const auto B = box_poly(lo, hi);
    for (int e = 0; e < 4; ++e)
      for (int i = 0; i < n; ++i) {
        a.push_back(pf.corners[e] + (pf.corners[(e + 1) % 4] - pf.corners[e]) * (static_cast<double>(i) / n));
        b.push_back(B[e] + (B[(e + 1) % 4] - B[e]) * (static_cast<double>(i) / n));
      }
    double sampled = 1e300;
    for (const Vec2& p : a)
      for (const Vec2& q : b) sampled = std::min(sampled, distance(p, q));
    const double step = std::max(f.length_m, std::max(hi.x - lo.x, hi.y - lo.y)) / n;
    if (exact > 0.0) EXPECT_GE(sampled + 1e-12, exact) << "case " << k;
    EXPECT_LE(sampled, exact + 2.0 * step) << "case " << k;
  }
}

TEST(FootprintGeometry, MovingObstacleDistanceMatchesBruteForce) {
  Rng rng(13);
  for (int k = 0; k < 4000; ++k) {
    const Footprint f = random_footprint(rng);
    const PlacedFootprint pf = place_footprint(f, Pose2{rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-4, 4)});
    MovingObstacle o;
    o.position = {rng.uniform(-2, 2), rng.uniform(-2, 2)};
    o.size = rng.uniform(0.05, 0.8);
    o.shape = rng.bernoulli(0.5) ? ObstacleShape::circle : ObstacleShape::square;
    double brute;
    if (o.shape == ObstacleShape::square) {
      brute = brute_box(pf, o.position - Vec2{o.size, o.size}, o.position + Vec2{o.size, o.size});
    } else if (f.shape == FootprintShape::circle) {
      brute = std::max(0.0, distance(pf.center, o.position) - pf.radius - o.size);
    } else {
      // Point-to-polygon distance (0 inside), minus the radius.
      const auto P = polygon_of(pf);
      double d = 1e300;
      for (int e = 0; e < 4; ++e) d = std::min(d, pt_seg(o.position, P[e], P[(e + 1) % 4]));
      if (pf.contains(o.position)) d = 0.0;
      brute = std::max(0.0, d - o.size);
    }
    EXPECT_NEAR(footprint_obstacle_distance(pf, o), brute, 1e-9) << "case " << k;
  }
}

TEST(FootprintGeometry, StaticDistanceMatchesBruteForceOverAllCells) {
  Rng rng(14);
  for (int m = 0; m < 12; ++m) {
    const double res = m % 3 == 0 ? 1.0 : (m % 3 == 1 ? 0.15 : 0.1);
    const GridMap map = test::random_map(rng, 24, 20, res, 0.12, Vec2{rng.uniform(-1, 1), rng.uniform(-1, 1)});
    const DistanceField field = DistanceField::compute(map);
    const ClearanceQuery q(map, field, OutsideMap::blocked);
    for (int k = 0; k < 150; ++k) {
      Footprint f = random_footprint(rng);
      if (f.shape == FootprintShape::circle) f.radius_m *= res * 4;
      else f.length_m *= res * 4, f.width_m *= res * 4;
      const Pose2 p{map.origin().x + rng.uniform(0, 24 * res), map.origin().y + rng.uniform(0, 20 * res),
                    rng.uniform(-4, 4)};
      const PlacedFootprint pf = place_footprint(f, p);
      const double fast = footprint_static_distance(q, map, pf);
      EXPECT_NEAR(fast, brute_static(pf, map), 1e-9) << "map " << m << " case " << k;
      // Capped: min(cap, exact).
      EXPECT_NEAR(footprint_static_distance(q, map, pf, 0.05), std::min(0.05, fast), 1e-12);
    }
  }
}

TEST(FootprintGeometry, ObstacleWhollyInsideTheRectangleIsACollision) {
  GridMap map(20, 20, 0.1);
  map.set_blocked(Cell{10, 10}, true);  // a 0.1 m square at [1.0, 1.1]^2
  const DistanceField field = DistanceField::compute(map);
  const ClearanceQuery q(map, field, OutsideMap::blocked);
  Footprint f;
  f.shape = FootprintShape::rectangle;
  f.length_m = 0.8;
  f.width_m = 0.6;
  EXPECT_EQ(footprint_static_distance(q, map, place_footprint(f, Pose2{1.05, 1.05, 0.3})), 0.0);
  EXPECT_GT(footprint_static_distance(q, map, place_footprint(f, Pose2{1.05, 1.6, 0.0})), 0.0);
}

// ---------------------------------------------------------------------------
// Moving obstacles

double dist_to_polyline(Vec2 p, const std::vector<Vec2>& w, bool closed) {
  double d = 1e300;
  const std::size_t n = closed ? w.size() : w.size() - 1;
  for (std::size_t i = 0; i < n; ++i) d = std::min(d, pt_seg(p, w[i], w[(i + 1) % w.size()]));
  return d;
}

TEST(MovingObstacles, BounceNeverEntersStaticObstaclesAndKeepsItsSpeed) {
  Rng rng(21);
  for (int m = 0; m < 6; ++m) {
    const GridMap map = test::random_map(rng, 30, 30, 0.5, 0.1);
    std::vector<MovingObstacleSpec> specs;
    for (int k = 0; k < 4; ++k) {
      MovingObstacleSpec s;
      s.shape = k % 2 == 0 ? ObstacleShape::circle : ObstacleShape::square;
      s.size = rng.uniform(0.1, 0.3);
      s.motion = MotionKind::bounce;
      s.speed_min = 0.3;
      s.speed_max = 1.2;
      // A free spot: a cell whose 3x3 neighbourhood is free.
      for (;;) {
        const Cell c{static_cast<int>(rng.uniform_int(1, 28)), static_cast<int>(rng.uniform_int(1, 28))};
        bool ok = true;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) ok = ok && map.is_free(Cell{c.x + dx, c.y + dy});
        if (ok) {
          s.position = map.cell_center(c);
          break;
        }
      }
      specs.push_back(s);
    }
    World w(map, specs, 100 + static_cast<std::uint64_t>(m));
    std::vector<double> speed;
    for (const MovingObstacle& o : w.moving()) speed.push_back(norm(o.velocity));
    for (int step = 0; step < 3000; ++step) {
      w.step(0.02);
      for (std::size_t i = 0; i < w.moving().size(); ++i) {
        const MovingObstacle& o = w.moving()[i];
        ASSERT_FALSE(w.shape_overlaps_static(o, o.position)) << "map " << m << " obstacle " << i << " step " << step;
        ASSERT_NEAR(norm(o.velocity), speed[i], 1e-12);
      }
    }
  }
}

TEST(MovingObstacles, WaypointMotionsStayOnTheirPathAndArePeriodic) {
  const GridMap map(40, 40, 0.5);
  Rng rng(22);
  for (int k = 0; k < 20; ++k) {
    MovingObstacleSpec s;
    s.motion = k % 2 == 0 ? MotionKind::ping_pong : MotionKind::loop;
    s.speed_min = s.speed_max = rng.uniform(0.2, 1.5);
    const int n = static_cast<int>(rng.uniform_int(2, 6));
    for (int i = 0; i < n; ++i) s.waypoints.push_back({rng.uniform(1, 19), rng.uniform(1, 19)});
    s.phase = rng.uniform();
    World w(map, {s}, 5);
    double len = 0.0;
    for (int i = 1; i < n; ++i) len += distance(s.waypoints[i - 1], s.waypoints[i]);
    const bool closed = s.motion == MotionKind::loop;
    if (closed) len += distance(s.waypoints.back(), s.waypoints.front());
    const double period = (closed ? len : 2.0 * len) / s.speed_min;
    const Vec2 p0 = w.moving()[0].position;
    const int steps = 1000;
    for (int i = 0; i < steps; ++i) {
      w.step(period / steps);
      const MovingObstacle& o = w.moving()[0];
      ASSERT_LT(dist_to_polyline(o.position, s.waypoints, closed), 1e-9);
      const double v = norm(o.velocity);
      ASSERT_TRUE(std::abs(v - s.speed_min) < 1e-9 || v == 0.0) << v;
    }
    EXPECT_LT(distance(w.moving()[0].position, p0), 1e-6) << "case " << k;
  }
}

TEST(MovingObstacles, TrainMembersKeepTheirSpacing) {
  const GridMap map(40, 10, 0.5);
  MovingObstacleSpec s;
  s.shape = ObstacleShape::square;
  s.size = 0.4;
  s.motion = MotionKind::ping_pong;
  s.waypoints = {{1.0, 2.5}, {19.0, 2.5}};
  s.speed_min = s.speed_max = 0.8;
  s.phase = 0.25;
  s.train_count = 3;
  s.train_spacing_m = 1.2;
  World w(map, {s}, 1);
  ASSERT_EQ(w.moving().size(), 3u);
  for (int i = 0; i < 20; ++i) {
    w.step(0.1);
    // Away from the turning points the members are 1.2 m apart along the line.
    const double x0 = w.moving()[0].position.x;
    if (x0 < 4.0 || x0 > 16.0) continue;
    EXPECT_NEAR(std::abs(w.moving()[0].position.x - w.moving()[1].position.x), 1.2, 1e-9);
    EXPECT_NEAR(std::abs(w.moving()[1].position.x - w.moving()[2].position.x), 1.2, 1e-9);
  }
}

TEST(MovingObstacles, SameSeedSameMotionOtherSeedOtherMotion) {
  Rng rng(23);
  const GridMap map = test::random_map(rng, 30, 30, 0.5, 0.0);
  MovingObstacleSpec a;
  a.motion = MotionKind::bounce;
  a.position = {7.0, 7.0};
  a.speed_min = 0.2;
  a.speed_max = 0.9;
  MovingObstacleSpec b;
  b.motion = MotionKind::ping_pong;
  b.waypoints = {{1, 1}, {10, 12}, {3, 9}};
  b.speed_min = 0.1;
  b.speed_max = 0.5;
  auto run = [&](std::uint64_t seed) {
    World w(map, {a, b}, seed);
    for (int i = 0; i < 500; ++i) w.step(0.05);
    return std::vector<MovingObstacle>(w.moving().begin(), w.moving().end());
  };
  const auto r1 = run(42), r2 = run(42), r3 = run(43);
  for (std::size_t i = 0; i < r1.size(); ++i) {
    EXPECT_EQ(r1[i].position, r2[i].position);
    EXPECT_EQ(r1[i].velocity, r2[i].velocity);
  }
  EXPECT_FALSE(r1[0].position == r3[0].position && r1[1].position == r3[1].position);
}

TEST(MovingObstacles, InvalidSpecsAreRejected) {
  const GridMap map(10, 10, 1.0);
  MovingObstacleSpec s;
  s.motion = MotionKind::ping_pong;
  s.waypoints = {{1, 1}};
  EXPECT_THROW(World(map, {s}, 1), InvalidInput);
  s.waypoints = {{1, 1}, {1, 1}};
  EXPECT_THROW(World(map, {s}, 1), InvalidInput);
  s.waypoints = {{1, 1}, {3, 1}};
  s.size = -1;
  EXPECT_THROW(World(map, {s}, 1), InvalidInput);
  GridMap walls(10, 10, 1.0);
  walls.set_blocked(Cell{5, 5}, true);
  MovingObstacleSpec in_wall;
  in_wall.motion = MotionKind::bounce;
  in_wall.position = {5.5, 5.5};
  EXPECT_THROW(World(walls, {in_wall}, 1), InvalidInput);
}

}  // namespace
}  // namespace chargenav

namespace chargenav {
namespace {

// Issue 9: contacts are active (the robot's own motion over the step brought it closer
// to what it touches) or passive (only the obstacle moved in: the robot at rest, moving
// away or along it).
TEST(World, ContactCauseActiveOrPassive) {
  Footprint rect;
  rect.shape = FootprintShape::rectangle;
  rect.length_m = 0.6;
  rect.width_m = 0.5;
  const double tol = 1e-9;
  auto disc = [](Vec2 p, Vec2 v) { return MovingObstacle{p, v, ObstacleShape::circle, 0.3}; };
  const PlacedFootprint at0 = place_footprint(rect, Pose2{0.0, 0.0, 0.0});
  // The robot front is at x = 0.3; a disc of radius 0.3 touches it with its centre at 0.6.
  {  // robot at rest, the disc walks into it: passive
    const std::vector<MovingObstacle> b{disc({0.62, 0.0}, {-1.0, 0.0})}, a{disc({0.6, 0.0}, {-1.0, 0.0})};
    const ContactCause c = contact_cause(at0, at0, false, b, a, tol);
    EXPECT_FALSE(c.active);
    EXPECT_EQ(c.closing_m, 0.0);
  }
  {  // the robot drives 2 cm into a standing disc: active
    const std::vector<MovingObstacle> o{disc({0.62, 0.0}, {0.0, 0.0})};
    const ContactCause c = contact_cause(place_footprint(rect, Pose2{0.0, 0.0, 0.0}),
                                         place_footprint(rect, Pose2{0.02, 0.0, 0.0}), false, o, o, tol);
    EXPECT_TRUE(c.active);
    EXPECT_NEAR(c.closing_m, 0.02, 1e-12);
  }
  {  // both toward each other: active (the robot's share alone closes the gap)
    const std::vector<MovingObstacle> b{disc({0.64, 0.0}, {-1.0, 0.0})}, a{disc({0.62, 0.0}, {-1.0, 0.0})};
    EXPECT_TRUE(contact_cause(at0, place_footprint(rect, Pose2{0.02, 0.0, 0.0}), false, b, a, tol).active);
  }
  {  // the robot flees at 0.5 m/s, the disc overtakes it at 1 m/s: passive
    const std::vector<MovingObstacle> b{disc({-0.62, 0.0}, {1.0, 0.0})}, a{disc({-0.59, 0.0}, {1.0, 0.0})};
    const ContactCause c = contact_cause(at0, place_footprint(rect, Pose2{0.01, 0.0, 0.0}), false, b, a, tol);
    EXPECT_FALSE(c.active);
    EXPECT_LE(c.closing_m, 0.0);
  }
  {  // moving along the obstacle (sideways, at constant distance): passive
    const std::vector<MovingObstacle> b{disc({0.61, 0.0}, {-1.0, 0.0})}, a{disc({0.6, 0.02}, {-1.0, 0.0})};
    EXPECT_FALSE(contact_cause(at0, place_footprint(rect, Pose2{0.0, 0.02, 0.0}), false, b, a, tol).active);
  }
  {  // turning on the spot (clockwise) swings the front-left corner into the disc: active
    const std::vector<MovingObstacle> o{disc({0.65, 0.15}, {0.0, 0.0})};
    const ContactCause c = contact_cause(at0, place_footprint(rect, Pose2{0.0, 0.0, -0.3}), false, o, o, tol);
    EXPECT_TRUE(c.active);
    EXPECT_NEAR(c.closing_m, 0.05, 1e-9);
  }
  // A static contact is always active; an untouched obstacle plays no part.
  const std::vector<MovingObstacle> far{disc({5.0, 0.0}, {-1.0, 0.0})};
  EXPECT_TRUE(contact_cause(at0, at0, true, far, far, tol).active);
  EXPECT_FALSE(contact_cause(at0, at0, false, far, far, tol).active);
}

}  // namespace
}  // namespace chargenav
