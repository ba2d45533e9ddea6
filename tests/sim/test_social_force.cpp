// Pedestrians that react (sim/social_force.hpp, World with social_pedestrians): each
// force term against hand-computed values, the total with the field-of-view weight,
// walkers avoiding the robot and each other, never entering a wall, bit-identical
// scripted motion when the switch is off, determinism, and the YAML `kind` field.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "chargenav/core/error.hpp"
#include "chargenav/core/random.hpp"
#include "chargenav/sim/scenario.hpp"
#include "chargenav/sim/social_force.hpp"
#include "chargenav/sim/world.hpp"
#include "sim_test_util.hpp"

namespace chargenav {
namespace {

constexpr double kEps = 1e-12;

// ---------------------------------------------------------------------------
// The force terms, by hand (defaults: tau 0.5 s, V0 2.1, sigma 0.3 m, dt 2 s, U0 10,
// R 0.2 m, V_R 4.2, sigma_R 0.6 m, 2 phi = 200 deg, c 0.5, v_max = 1.3 v0).

TEST(SocialForce, DrivingTerm) {
  const SocialForceOptions o;
  // (v0 e - v) / tau = (1.0 * (0, 1) - (0.2, 0)) / 0.5 = (-0.4, 2.0).
  const Vec2 f = driving_force({0.2, 0.0}, {0.0, 1.0}, 1.0, o);
  EXPECT_NEAR(f.x, -0.4, kEps);
  EXPECT_NEAR(f.y, 2.0, kEps);
  // At the desired velocity there is no drive: (0.8 (1, 0) - (0.8, 0)) / 0.5 = 0.
  const Vec2 g = driving_force({0.8, 0.0}, {1.0, 0.0}, 0.8, o);
  EXPECT_EQ(g.x, 0.0);
  EXPECT_EQ(g.y, 0.0);
}

TEST(SocialForce, EllipseSemiMinorAxis) {
  // r = (3, 0), s = (2, 0): |r| = 3, |r - s| = 1, 2b = sqrt(4^2 - 2^2) = sqrt(12), b = sqrt(3).
  EXPECT_NEAR(ellipse_semi_minor_axis({3.0, 0.0}, {2.0, 0.0}), std::sqrt(3.0), kEps);
  // A standing walker (s = 0): 2b = sqrt((2|r|)^2) = 2|r|, b = |r| = 5 for r = (3, 4).
  EXPECT_NEAR(ellipse_semi_minor_axis({3.0, 4.0}, {0.0, 0.0}), 5.0, kEps);
  // x_a on the segment from x_b to x_b + s: the ellipse degenerates, b = 0.
  EXPECT_NEAR(ellipse_semi_minor_axis({1.0, 0.0}, {2.0, 0.0}), 0.0, 1e-7);
}

TEST(SocialForce, PedestrianRepulsionStandingOther) {
  const SocialForceOptions o;
  // b stands 0.6 m behind a along x: r = (0.6, 0), s = 0, b = 0.6;
  // V0/sigma exp(-b/sigma) = 7 e^-2 = 0.9473469826562889; db/dr = (1.2 / 2.4) (1 + 1, 0) = (1, 0).
  const Vec2 f = pedestrian_repulsion({0.6, 0.0}, {0.0, 0.0}, o);
  EXPECT_NEAR(f.x, 0.9473469826562889, 1e-12);
  EXPECT_NEAR(f.y, 0.0, kEps);
}

TEST(SocialForce, PedestrianRepulsionMovingOther) {
  const SocialForceOptions o;
  // r = (1, 1), v_b = (0.5, 0), s = v_b dt = (1, 0): |r| = sqrt 2 = 1.414213562, r - s = (0, 1),
  // |r - s| = 1; 2b = sqrt(2.414213562^2 - 1) = 2.197368227, b = 1.098684113.
  // V0/sigma exp(-b/sigma) = 7 exp(-3.662280378) = 0.179717298;
  // (|r| + |r - s|) / (4b) = 2.414213562 / 4.394736454 = 0.549342057;
  // r/|r| + (r - s)/|r - s| = (0.707106781, 1.707106781);
  // f = 0.179717298 * 0.549342057 * (0.707106781, 1.707106781) = (0.069810015, 0.168536285).
  const Vec2 f = pedestrian_repulsion({1.0, 1.0}, {0.5, 0.0}, o);
  EXPECT_NEAR(f.x, 0.06981001509424915, 1e-12);
  EXPECT_NEAR(f.y, 0.1685362852300068, 1e-12);
  // And it is minus the gradient of V0 exp(-b/sigma) (central differences).
  auto V = [&](Vec2 r) { return o.pedestrian_strength * std::exp(-ellipse_semi_minor_axis(r, {1.0, 0.0}) / 0.3); };
  const double h = 1e-6;
  EXPECT_NEAR(f.x, -(V({1.0 + h, 1.0}) - V({1.0 - h, 1.0})) / (2 * h), 1e-7);
  EXPECT_NEAR(f.y, -(V({1.0, 1.0 + h}) - V({1.0, 1.0 - h})) / (2 * h), 1e-7);
  // Walking toward a (s toward x_a) repels more than walking away (the anticipation).
  const Vec2 toward = pedestrian_repulsion({2.0, 0.2}, {1.0, 0.0}, o);
  const Vec2 away = pedestrian_repulsion({2.0, 0.2}, {-1.0, 0.0}, o);
  EXPECT_GT(norm(toward), 2.0 * norm(away));
}

TEST(SocialForce, WallAndRobotRepulsion) {
  const SocialForceOptions o;
  // Wall 0.5 m below: (U0/R) exp(-d/R) n = 50 e^-2.5 (0, 1) = (0, 4.10424993119494).
  const Vec2 w = wall_repulsion(BorderPoint{{0.0, 0.0}, {0.0, 1.0}, 0.5}, o);
  EXPECT_NEAR(w.x, 0.0, kEps);
  EXPECT_NEAR(w.y, 4.10424993119494, 1e-12);
  // Robot 0.3 m to the left: (V_R/sigma_R) exp(-d/sigma_R) n = 7 e^-0.5 (1, 0) = (4.245714617988434, 0).
  const Vec2 r = robot_repulsion(BorderPoint{{0.0, 0.0}, {1.0, 0.0}, 0.3}, o);
  EXPECT_NEAR(r.x, 4.245714617988434, 1e-12);
  EXPECT_NEAR(r.y, 0.0, kEps);
  // At the same distance the robot pushes harder than another person (0.6 m centre to
  // centre: 7 e^-2 = 0.947 < 7 e^-0.5 = 4.246 at 0.3 m from the robot's boundary).
  EXPECT_GT(norm(r), norm(pedestrian_repulsion({0.6, 0.0}, {}, o)));
}

TEST(SocialForce, FieldOfViewWeight) {
  const SocialForceOptions o;
  const Vec2 e{1.0, 0.0};
  // The source is where -f points: ahead (-f = e) weight 1, behind (-f = -e) c = 0.5.
  EXPECT_EQ(fov_weight(e, {-1.0, 0.0}, o), 1.0);
  EXPECT_EQ(fov_weight(e, {1.0, 0.0}, o), 0.5);
  // phi = 100 deg: a source at 95 deg from e is seen (cos 95 = -0.087 >= cos 100 = -0.174),
  // at 105 deg it is not (cos 105 = -0.259).
  auto at = [](double deg) {
    const double a = deg * std::numbers::pi / 180.0;
    return Vec2{-std::cos(a), -std::sin(a)} * 3.0;  // f = -(unit toward the source) * 3
  };
  EXPECT_EQ(fov_weight(e, at(95.0), o), 1.0);
  EXPECT_EQ(fov_weight(e, at(-95.0), o), 1.0);
  EXPECT_EQ(fov_weight(e, at(105.0), o), 0.5);
  EXPECT_EQ(fov_weight(e, at(-105.0), o), 0.5);
  // No force or no desired direction: 1.
  EXPECT_EQ(fov_weight(e, {0.0, 0.0}, o), 1.0);
  EXPECT_EQ(fov_weight({0.0, 0.0}, {1.0, 0.0}, o), 1.0);
}

TEST(SocialForce, TotalWithFieldOfViewAndCap) {
  const SocialForceOptions o;
  // a at rest at the origin, heading +x at v0 = 1: drive (1 (1, 0) - 0) / 0.5 = (2, 0).
  // b stands 0.6 m ahead: f = (-0.947346983, 0), source ahead, weight 1.
  // c stands 0.6 m behind: f = (+0.947346983, 0), source behind, weight 0.5: (0.473673491, 0).
  // A wall 0.5 m below: (0, 4.104249931), never weighted.
  // The robot 1.0 m above (nearest point (0, 1), normal (0, -1)):
  //   (V_R/sigma_R) exp(-1/0.6) (0, -1) = 7 * 0.188875603 (0, -1) = (0, -1.322129220); its source
  //   is 90 deg from e, within phi = 100 deg: weight 1.
  // Total: (2 - 0.947346983 + 0.473673491, 4.104249931 - 1.322129220) = (1.526326509, 2.782120711).
  PedestrianState a;
  a.desired_dir = {1.0, 0.0};
  a.desired_speed = 1.0;
  std::vector<PedestrianState> others(2);
  others[0].position = {0.6, 0.0};
  others[1].position = {-0.6, 0.0};
  const std::vector<BorderPoint> borders{BorderPoint{{0.0, -0.5}, {0.0, 1.0}, 0.5}};
  SocialSurroundings around;
  around.others = others;
  around.borders = borders;
  around.robot = BorderPoint{{0.0, 1.0}, {0.0, -1.0}, 1.0};
  const Vec2 f = social_force(a, around, o);
  const double robot = 7.0 * std::exp(-1.0 / 0.6);
  EXPECT_NEAR(robot, 1.3221292199, 1e-9);
  EXPECT_NEAR(f.x, 1.5263265086718556, 1e-12);
  EXPECT_NEAR(f.y, 2.7821207113, 1e-9);
  // Semi-implicit Euler: v' = cap(0 + f h) with h = 1 s: |f| = 3.17 > v_max = 1.3 * 1 =
  // 1.3, so v' = f * 1.3 / |f|.
  const Vec2 v = social_velocity_step(a, f, 1.0, o);
  EXPECT_NEAR(norm(v), 1.3, 1e-12);
  EXPECT_NEAR(v.x * f.y - v.y * f.x, 0.0, 1e-12);
  // cap_speed: (3, 4) has |w| = 5; capped at 1.3: (0.78, 1.04); below the cap unchanged.
  const Vec2 c = cap_speed({3.0, 4.0}, 1.3);
  EXPECT_NEAR(c.x, 0.78, kEps);
  EXPECT_NEAR(c.y, 1.04, kEps);
  EXPECT_EQ(cap_speed({0.3, 0.4}, 1.3), (Vec2{0.3, 0.4}));
}

TEST(SocialForce, OptionsValidateNameTheField) {
  SocialForceOptions o;
  EXPECT_NO_THROW(o.validate());
  o.relaxation_time_s = 0.0;
  try {
    o.validate();
    ADD_FAILURE() << "no error";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("social.relaxation_time_s"), std::string::npos) << e.what();
  }
  o = {};
  o.fov_outside_weight = 1.5;
  EXPECT_THROW(o.validate(), InvalidInput);
  o = {};
  o.max_speed_factor = 0.9;
  EXPECT_THROW(o.validate(), InvalidInput);
}

// ---------------------------------------------------------------------------
// Nearest points

TEST(SocialForce, NearestStaticPointByHand) {
  // 10 x 10 cells of 0.1 m; cell (5, 5) covers [0.5, 0.6]^2.
  GridMap m(10, 10, 0.1);
  m.set_blocked(Cell{5, 5});
  const DistanceField f = DistanceField::compute(m);
  // Left of the cell: nearest point (0.5, 0.55), d = 0.2, n = (-1, 0).
  auto b = nearest_static_point(m, f, OutsideMap::ignored, {0.3, 0.55}, 1.5);
  ASSERT_TRUE(b);
  EXPECT_NEAR(b->point.x, 0.5, kEps);
  EXPECT_NEAR(b->point.y, 0.55, kEps);
  EXPECT_NEAR(b->distance, 0.2, kEps);
  EXPECT_NEAR(b->normal.x, -1.0, kEps);
  // Up-right: the corner (0.6, 0.6), d = sqrt(0.1^2 + 0.2^2) = 0.223606798.
  b = nearest_static_point(m, f, OutsideMap::ignored, {0.7, 0.8}, 1.5);
  ASSERT_TRUE(b);
  EXPECT_NEAR(b->distance, std::sqrt(0.05), 1e-12);
  EXPECT_NEAR(b->point.x, 0.6, kEps);
  EXPECT_NEAR(b->point.y, 0.6, kEps);
  // The map edge (blocked) 0.05 m to the left is nearer than the cell: n = (1, 0).
  b = nearest_static_point(m, f, OutsideMap::blocked, {0.05, 0.55}, 1.5);
  ASSERT_TRUE(b);
  EXPECT_NEAR(b->distance, 0.05, kEps);
  EXPECT_NEAR(b->normal.x, 1.0, kEps);
  // Beyond the search distance: nothing.
  EXPECT_FALSE(nearest_static_point(m, f, OutsideMap::ignored, {0.05, 0.05}, 0.2));
}

TEST(SocialForce, NearestStaticPointMatchesBruteForce) {
  Rng rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const GridMap m = test::random_map(rng, 40, 30, 0.1, 0.05, {-1.0, 2.0});
    const DistanceField f = DistanceField::compute(m);
    for (int k = 0; k < 50; ++k) {
      const Vec2 p{rng.uniform(-1.2, 3.2), rng.uniform(1.8, 5.2)};
      double best = std::numeric_limits<double>::infinity();
      for (int y = 0; y < m.height(); ++y)
        for (int x = 0; x < m.width(); ++x) {
          if (!m.blocked(Cell{x, y})) continue;
          const Vec2 lo{-1.0 + x * 0.1, 2.0 + y * 0.1};
          const double dx = std::max({lo.x - p.x, 0.0, p.x - lo.x - 0.1});
          const double dy = std::max({lo.y - p.y, 0.0, p.y - lo.y - 0.1});
          best = std::min(best, std::hypot(dx, dy));
        }
      const auto b = nearest_static_point(m, f, OutsideMap::ignored, p, 1.5);
      if (best > 1.5) {
        EXPECT_FALSE(b);
        continue;
      }
      ASSERT_TRUE(b) << trial << " " << k;
      EXPECT_NEAR(b->distance, best, 1e-12) << trial << " " << k;
      // Inside an obstacle square the distance is 0 and the point is on its boundary.
      if (best > 0.0) EXPECT_NEAR(distance(b->point, p), b->distance, 1e-12);
      EXPECT_NEAR(norm(b->normal), 1.0, 1e-12);
    }
  }
}

TEST(SocialForce, NearestFootprintPoint) {
  // A 0.6 x 0.5 rectangle turned 90 deg: its body x is world y. p = (1, 0) is at body
  // (0, -1); the nearest body point (0, -0.25), normal (0, -1) -> world (0.25, 0), (1, 0); d = 0.75.
  Footprint fp;
  fp.shape = FootprintShape::rectangle;
  fp.length_m = 0.6;
  fp.width_m = 0.5;
  const PlacedFootprint r = place_footprint(fp, Pose2{0.0, 0.0, std::numbers::pi / 2});
  const BorderPoint b = nearest_footprint_point(r, {1.0, 0.0});
  EXPECT_NEAR(b.point.x, 0.25, 1e-12);
  EXPECT_NEAR(b.point.y, 0.0, 1e-12);
  EXPECT_NEAR(b.normal.x, 1.0, 1e-12);
  EXPECT_NEAR(b.distance, 0.75, 1e-12);
  // The distance agrees with the exact footprint distance to a tiny disc.
  Rng rng(3);
  const PlacedFootprint q = place_footprint(fp, Pose2{1.0, 2.0, 0.7});
  for (int k = 0; k < 200; ++k) {
    const Vec2 p{rng.uniform(-1.0, 3.0), rng.uniform(0.0, 4.0)};
    MovingObstacle dot0;
    dot0.size = 1e-9;
    dot0.position = p;
    const BorderPoint c = nearest_footprint_point(q, p);
    EXPECT_NEAR(c.distance, q.contains(p) ? 0.0 : footprint_obstacle_distance(q, dot0) + 1e-9, 1e-9);
  }
}

// ---------------------------------------------------------------------------
// Worlds with pedestrians

MovingObstacleSpec walker(const std::string& name, std::vector<Vec2> wps, double speed = 1.0) {
  MovingObstacleSpec s;
  s.name = name;
  s.kind = MovingKind::pedestrian;
  s.shape = ObstacleShape::circle;
  s.size = 0.3;
  s.motion = MotionKind::ping_pong;
  s.speed_min = s.speed_max = speed;
  s.waypoints = std::move(wps);
  s.phase = 0.0;
  return s;
}

WorldOptions social_on() {
  WorldOptions o;
  o.social_pedestrians = true;
  return o;
}

TEST(SocialWorld, PedestrianStepsAsideForAStandingRobot) {
  // An open 20 x 10 m hall; a walker from (2, 5) to (18, 5); the robot (a disc, or
  // the 0.6 x 0.5 m rectangle turned 30 deg) stands in its way at (10, 5.1).
  // NB: a flat face met exactly head-on pushes straight back (the model has no
  // tangential term): the walker would stop in front of it, hence the turn.
  for (const bool disc : {true, false}) {
    World w(GridMap(200, 100, 0.1), {walker("p", {{2.0, 5.0}, {18.0, 5.0}})}, 1, social_on());
    Footprint fp;
    if (disc) {
      fp.shape = FootprintShape::circle;
      fp.radius_m = 0.35;
    } else {
      fp.shape = FootprintShape::rectangle;
      fp.length_m = 0.6;
      fp.width_m = 0.5;
    }
    const PlacedFootprint robot = place_footprint(fp, Pose2{10.0, 5.1, disc ? 0.0 : std::numbers::pi / 6});
    double min_gap = 1e9, max_dev = 0.0;
    bool passed = false;
    for (int k = 0; k < 1000 && !passed; ++k) {  // 20 s at 0.02 s
      w.step(0.02, &robot);
      const MovingObstacle& p = w.moving()[0];
      min_gap = std::min(min_gap, footprint_obstacle_distance(robot, p));
      max_dev = std::max(max_dev, std::abs(p.position.y - 5.0));
      passed = p.position.x > 13.0;
    }
    EXPECT_TRUE(passed) << (disc ? "disc" : "rectangle");
    EXPECT_GT(min_gap, 0.1) << "no contact, and some distance from the machine";
    EXPECT_GT(max_dev, 0.5) << "it stepped aside";
  }
}

TEST(SocialWorld, HeadOnPedestriansAvoidEachOther) {
  // Two walkers on the same line in opposite directions, 0.1 m apart sideways.
  World w(GridMap(200, 100, 0.1),
          {walker("a", {{2.0, 5.0}, {18.0, 5.0}}), walker("b", {{18.0, 5.1}, {2.0, 5.1}}, 1.2)}, 1, social_on());
  double min_gap = 1e9;
  bool crossed = false;
  for (int k = 0; k < 1000 && !crossed; ++k) {
    w.step(0.02);
    const MovingObstacle& a = w.moving()[0];
    const MovingObstacle& b = w.moving()[1];
    min_gap = std::min(min_gap, distance(a.position, b.position) - 0.6);
    crossed = a.position.x > b.position.x + 2.0;
  }
  EXPECT_TRUE(crossed) << "they passed each other";
  EXPECT_GT(min_gap, 0.0) << "without touching";
}

/// A 30 x 3 m corridor (walls 0.2 m thick, free y in [0.2, 3.2]) with `pillars`
/// random 0.5 m pillars, at 0.1 m.
GridMap corridor(Rng& rng, int pillars = 8) {
  GridMap m(300, 34, 0.1);
  for (int x = 0; x < 300; ++x)
    for (int y : {0, 1, 32, 33}) m.set_blocked(Cell{x, y});
  for (int k = 0; k < pillars; ++k) {
    const int cx = static_cast<int>(rng.uniform_int(20, 280)), cy = static_cast<int>(rng.uniform_int(6, 27));
    for (int y = cy - 2; y <= cy + 2; ++y)
      for (int x = cx - 2; x <= cx + 2; ++x) m.set_blocked(Cell{x, y});
  }
  return m;
}

TEST(SocialWorld, NeverEntersAStaticObstacleOverLongRuns) {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    Rng rng(seed);
    const GridMap m = corridor(rng);
    std::vector<MovingObstacleSpec> specs;
    // Walkers with random waypoints (some through pillars and into walls: the forces
    // and the projection must keep them out), bounce walkers, and a cart.
    for (int k = 0; k < 6; ++k) {
      std::vector<Vec2> wps;
      for (int j = 0; j < 3; ++j) wps.push_back({rng.uniform(1.0, 29.0), rng.uniform(0.0, 3.4)});
      MovingObstacleSpec s = walker("w" + std::to_string(k), wps);
      s.motion = k % 2 ? MotionKind::loop : MotionKind::ping_pong;
      s.speed_min = 0.5;
      s.speed_max = 1.6;
      s.phase = rng.uniform();  // fixed here, so the probe below starts it where the world does
      specs.push_back(s);
    }
    for (int k = 0; k < 3; ++k) {
      MovingObstacleSpec s;
      s.name = "b" + std::to_string(k);
      s.kind = MovingKind::pedestrian;
      s.size = 0.25;
      s.position = {2.0 + 9.0 * k, 1.7};
      s.speed_min = 0.5;
      s.speed_max = 1.5;
      specs.push_back(s);
    }
    MovingObstacleSpec cart;
    cart.name = "cart";
    cart.shape = ObstacleShape::square;
    cart.size = 0.4;
    cart.motion = MotionKind::ping_pong;
    cart.waypoints = {{1.0, 1.0}, {29.0, 2.4}};
    cart.speed_min = cart.speed_max = 0.8;
    specs.push_back(cart);
    // Pedestrians whose scripted start overlaps a pillar are dropped (they must start clear).
    {
      std::vector<MovingObstacleSpec> kept;
      for (const auto& s : specs) {
        try {
          const World probe(m, {s}, seed, social_on());
          kept.push_back(s);
        } catch (const InvalidInput&) {
        }
      }
      specs = kept;
    }
    ASSERT_GE(specs.size(), 5u) << seed;
    World w(m, specs, seed, social_on());
    Footprint fp;
    fp.shape = FootprintShape::rectangle;
    fp.length_m = 0.6;
    fp.width_m = 0.5;
    for (int k = 0; k < 6000; ++k) {  // 300 s at 0.05 s
      const PlacedFootprint robot = place_footprint(fp, Pose2{15.0 + 10.0 * std::sin(0.01 * k), 1.7, 0.3});
      w.step(0.05, &robot);
      for (std::size_t i = 0; i < w.moving().size(); ++i) {
        const MovingObstacle& o = w.moving()[i];
        if (o.shape != ObstacleShape::circle) continue;
        ASSERT_FALSE(w.shape_overlaps_static(o, o.position)) << "seed " << seed << " step " << k << " obstacle " << i;
        ASSERT_GE(w.query().point(o.position, 1.0), o.size - 1e-9) << "seed " << seed << " step " << k;
        ASSERT_TRUE(std::isfinite(o.velocity.x) && std::isfinite(o.velocity.y));
      }
    }
  }
}

TEST(SocialWorld, ReportedVelocityIsTheTrueVelocity) {
  Rng rng(2);
  World w(corridor(rng, 0), {walker("a", {{1.0, 1.0}, {29.0, 2.2}}), walker("b", {{29.0, 1.0}, {1.0, 2.5}})}, 4,
          social_on());
  for (int k = 0; k < 2000; ++k) {
    const std::vector<MovingObstacle> before(w.moving().begin(), w.moving().end());
    w.step(0.05);
    for (std::size_t i = 0; i < before.size(); ++i) {
      const Vec2 v = (w.moving()[i].position - before[i].position) / 0.05;
      EXPECT_NEAR(v.x, w.moving()[i].velocity.x, 1e-9);
      EXPECT_NEAR(v.y, w.moving()[i].velocity.y, 1e-9);
      EXPECT_LE(norm(w.moving()[i].velocity), 1.3 * 1.0 + 1e-12) << "speed cap 1.3 v0";
    }
  }
}

/// The scripted ping_pong position at arc length u (independent of World).
Vec2 scripted(const std::vector<Vec2>& wps, double u) {
  double len = 0.0;
  for (std::size_t i = 1; i < wps.size(); ++i) len += distance(wps[i - 1], wps[i]);
  u = std::fmod(u, 2.0 * len);
  double s = u > len ? 2.0 * len - u : u;
  for (std::size_t i = 1; i < wps.size(); ++i) {
    const double l = distance(wps[i - 1], wps[i]);
    if (s <= l) return wps[i - 1] + (wps[i] - wps[i - 1]) * (s / l);
    s -= l;
  }
  return wps.back();
}

TEST(SocialWorld, OffLeavesEveryTrajectoryIdentical) {
  Rng rng(5);
  const GridMap m = corridor(rng);
  const std::vector<Vec2> wps{{1.0, 1.0}, {10.0, 1.0}, {10.0, 2.5}};
  std::vector<MovingObstacleSpec> as_vehicles{walker("a", wps, 0.7), walker("b", {{20.0, 1.5}, {28.0, 2.5}})};
  as_vehicles[1].motion = MotionKind::loop;
  as_vehicles[1].speed_max = 1.5;
  as_vehicles[1].phase.reset();
  MovingObstacleSpec bouncer;
  bouncer.position = {15.5, 0.9};
  bouncer.size = 0.2;
  bouncer.speed_min = 0.3;
  bouncer.speed_max = 0.9;
  as_vehicles.push_back(bouncer);
  std::vector<MovingObstacleSpec> as_pedestrians = as_vehicles;
  for (auto& s : as_vehicles) s.kind = MovingKind::vehicle;
  for (auto& s : as_pedestrians) s.kind = MovingKind::pedestrian;
  World v(m, as_vehicles, 9, WorldOptions{});
  World p(m, as_pedestrians, 9, WorldOptions{});
  Footprint fp;
  fp.radius_m = 0.3;
  const PlacedFootprint robot = place_footprint(fp, Pose2{10.0, 1.6, 0.0});
  for (int k = 0; k < 3000; ++k) {
    v.step(0.05);
    p.step(0.05, &robot);  // the robot is ignored: nothing reacts
    ASSERT_EQ(v.moving().size(), p.moving().size());
    for (std::size_t i = 0; i < v.moving().size(); ++i) {
      // Bit for bit.
      ASSERT_EQ(v.moving()[i].position, p.moving()[i].position) << k << " " << i;
      ASSERT_EQ(v.moving()[i].velocity, p.moving()[i].velocity) << k << " " << i;
    }
    // And the ping_pong walker is on its scripted path at 0.7 m/s from phase 0.
    const Vec2 s = scripted(wps, 0.7 * 0.05 * (k + 1));
    ASSERT_NEAR(p.moving()[0].position.x, s.x, 1e-9) << k;
    ASSERT_NEAR(p.moving()[0].position.y, s.y, 1e-9) << k;
  }
}

TEST(SocialWorld, DeterministicForASeed) {
  auto run = [](std::uint64_t seed) {
    Rng rng(11);
    std::vector<MovingObstacleSpec> specs{walker("a", {{1.0, 1.0}, {29.0, 2.2}}), walker("b", {{29.0, 1.0}, {1.0, 2.5}}),
                                          walker("c", {{5.0, 1.7}, {25.0, 1.7}})};
    for (auto& s : specs) {
      s.speed_min = 0.5;
      s.speed_max = 1.5;
      s.phase.reset();
    }
    World w(corridor(rng, 0), specs, seed, social_on());
    std::vector<Vec2> out;
    for (int k = 0; k < 1500; ++k) {
      w.step(0.05);
      for (const MovingObstacle& o : w.moving()) out.push_back(o.position);
    }
    return out;
  };
  const auto a = run(21), b = run(21), c = run(22);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << i;
  EXPECT_NE(a, c);
}

TEST(SocialWorld, SquarePedestrianAndBadStartAreErrors) {
  MovingObstacleSpec s = walker("cart_person", {{1.0, 1.0}, {5.0, 1.0}});
  s.shape = ObstacleShape::square;
  try {
    s.validate();
    ADD_FAILURE() << "no error";
  } catch (const InvalidInput& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("'cart_person'"), std::string::npos) << m;
    EXPECT_NE(m.find("kind"), std::string::npos) << m;
  }
  // A social pedestrian whose drawn start lies in a wall starts at the first clear point
  // along its path (a scripted walker may cross a rack); with no clear point: named.
  GridMap g(20, 20, 0.1);
  g.set_blocked(Cell{10, 10});
  EXPECT_NO_THROW(World(g, {walker("in_wall", {{1.05, 1.05}, {1.5, 1.5}})}, 1, WorldOptions{}));
  {
    const World w(g, {walker("through_wall", {{1.05, 1.05}, {1.9, 1.9}})}, 1, social_on());
    EXPECT_FALSE(w.shape_overlaps_static(w.moving()[0], w.moving()[0].position));
  }
  try {
    const World w(g, {walker("in_wall", {{1.05, 1.05}, {1.1, 1.1}})}, 1, social_on());
    ADD_FAILURE() << "no error";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("'in_wall'"), std::string::npos) << e.what();
  }
  // Bad social options are checked only when the switch is on.
  WorldOptions bad = social_on();
  bad.social.relaxation_time_s = -1.0;
  EXPECT_THROW(World(GridMap(5, 5, 0.1), {}, 1, bad), InvalidInput);
  bad.social_pedestrians = false;
  EXPECT_NO_THROW(World(GridMap(5, 5, 0.1), {}, 1, bad));
  EXPECT_EQ(parse_moving_kind("pedestrian"), MovingKind::pedestrian);
  EXPECT_EQ(to_string(MovingKind::vehicle), "vehicle");
  EXPECT_THROW(parse_moving_kind("person"), InvalidInput);
}

// ---------------------------------------------------------------------------
// Scenario files

class SocialYaml : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("chargenav_social_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    std::ofstream(dir_ / "map.txt") << "# resolution: 1\n"
                                       "..........\n"
                                       "..........\n"
                                       "....##....\n"
                                       "....##....\n"
                                       "..........\n";
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string write(const std::string& moving) {
    const std::string path = (dir_ / "s.yaml").string();
    std::ofstream(path) << "map: map.txt\n"                                    // 1
                           "start: {x: 0.5, y: 0.5}\n"                         // 2
                           "goal: {x: 9.5, y: 4.5}\n"                          // 3
                           "robot:\n"                                          // 4
                           "  kind: mecanum\n"                                 // 5
                           "  footprint: {shape: circle, radius_m: 0.3}\n"     // 6
                           "moving_obstacles:\n"                               // 7
                        << moving;                                             // 8...
    return path;
  }
  void expect_error(const std::string& moving, int line, const std::string& what) {
    const std::string path = write(moving);
    try {
      load_scenario(path);
      ADD_FAILURE() << "no error for:\n" << moving;
    } catch (const ParseError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(e.line(), line) << msg;
      EXPECT_NE(msg.find(path + ":" + std::to_string(line)), std::string::npos) << msg;
      EXPECT_NE(msg.find(what), std::string::npos) << "expected '" << what << "' in: " << msg;
    }
  }
  std::filesystem::path dir_;
};

TEST_F(SocialYaml, KindParses) {
  const Scenario sc = load_scenario(write(
      "  - {name: car, shape: square, size: 0.3, motion: bounce, speed: 0.5, position: [1.5, 1.5]}\n"
      "  - {name: person, kind: pedestrian, shape: circle, size: 0.3, motion: ping_pong, speed: 0.5,\n"
      "     waypoints: [[0.5, 4.5], [9.5, 4.5]]}\n"
      "  - {name: truck, kind: vehicle, shape: circle, size: 0.3, motion: bounce, speed: 0.5, position: [8.5, 0.5]}\n"));
  ASSERT_EQ(sc.world->moving.size(), 3u);
  EXPECT_EQ(sc.world->moving[0].kind, MovingKind::vehicle);
  EXPECT_EQ(sc.world->moving[1].kind, MovingKind::pedestrian);
  EXPECT_EQ(sc.world->moving[2].kind, MovingKind::vehicle);
}

TEST_F(SocialYaml, KindErrorsNameFileAndLine) {
  expect_error("  - {name: car, shape: circle, size: 0.3, motion: bounce, speed: 0.5, position: [1.5, 1.5]}\n"
               "  - {name: p, kind: person, shape: circle, size: 0.3, motion: bounce, speed: 0.5, position: [8.5, 0.5]}\n",
               9, "moving_obstacles[1].kind");
  expect_error("  - name: p\n"
               "    kind: 3\n"
               "    shape: circle\n"
               "    size: 0.3\n"
               "    motion: bounce\n"
               "    speed: 0.5\n"
               "    position: [8.5, 0.5]\n",
               9, "expected one of vehicle, pedestrian");
  expect_error("  - {name: box_person, kind: pedestrian, shape: square, size: 0.3, motion: bounce, speed: 0.5,\n"
               "     position: [8.5, 0.5]}\n",
               8, "'box_person'.kind: a pedestrian must be a circle");
}

TEST(SocialScenarios, ShippedPedestriansAreMarkedAndWalkClearOfWalls) {
  struct Case {
    const char* file;
    std::vector<std::string> pedestrians;
  };
  const std::vector<Case> cases{
      {"parking_garage.yaml", {"pedestrian1", "pedestrian2"}},
      {"ros/depot.yaml", {"walker1", "walker2"}},
      {"facility/res_0.2/facility_scenario.yaml", {"pedestrian1", "pedestrian2", "pedestrian3"}},
      {"facility/res_0.1/facility_scenario.yaml", {"pedestrian1", "pedestrian2", "pedestrian3"}},
      {"facility/res_0.05/facility_scenario.yaml", {"pedestrian1", "pedestrian2", "pedestrian3"}},
  };
  for (const Case& c : cases) {
    const Scenario sc = test::load_shipped(c.file);
    std::vector<std::string> marked;
    for (const MovingObstacleSpec& s : sc.world->moving)
      if (s.kind == MovingKind::pedestrian) marked.push_back(s.name);
    EXPECT_EQ(marked, c.pedestrians) << c.file;
    WorldOptions o = sc.episode.world;
    o.social_pedestrians = true;
    World w(sc.truth(), sc.world->moving, sc.seed, o);
    const PlacedFootprint robot = place_footprint(sc.robot.footprint, sc.task.start);
    for (int k = 0; k < 1200; ++k) {  // 60 s at 0.05 s
      w.step(0.05, &robot);
      for (std::size_t i = 0; i < w.moving().size(); ++i) {
        const MovingObstacleSpec& s = sc.world->moving[static_cast<std::size_t>(w.moving_spec()[i])];
        if (s.kind != MovingKind::pedestrian) continue;
        ASSERT_FALSE(w.shape_overlaps_static(w.moving()[i], w.moving()[i].position)) << c.file << " " << s.name;
      }
    }
  }
}

}  // namespace
}  // namespace chargenav
