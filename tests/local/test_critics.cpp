#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "chargenav/core/error.hpp"
#include "chargenav/core/random.hpp"
#include "chargenav/grid/fields.hpp"
#include "chargenav/local/critics.hpp"
#include "chargenav/local/global_path.hpp"
#include "chargenav/local/obstacles.hpp"
#include "chargenav/robot/motion.hpp"

using namespace chargenav;

namespace {

/// Exact distance from p to the axis-aligned box [lo, hi] (0 inside).
double box_distance(Vec2 p, Vec2 lo, Vec2 hi) {
  const double dx = std::max({lo.x - p.x, 0.0, p.x - hi.x});
  const double dy = std::max({lo.y - p.y, 0.0, p.y - hi.y});
  return std::hypot(dx, dy);
}

/// Brute force: distance to every obstacle square of the map (and the map edge).
double brute_static(const GridMap& m, Vec2 p, bool edge) {
  double best = 1e300;
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x)
      if (m.blocked({x, y})) {
        const Vec2 lo{m.origin().x + x * m.resolution(), m.origin().y + y * m.resolution()};
        best = std::min(best, box_distance(p, lo, lo + Vec2{m.resolution(), m.resolution()}));
      }
  if (edge) {
    const Vec2 o = m.origin();
    const double w = m.width() * m.resolution(), h = m.height() * m.resolution();
    if (m.contains(p)) best = std::min({best, p.x - o.x, o.x + w - p.x, p.y - o.y, o.y + h - p.y});
    else best = 0.0;
  }
  return best;
}

GridMap random_map(Rng& rng, int w, int h, double res, double density) {
  GridMap m(w, h, res, {rng.uniform(-3, 3), rng.uniform(-3, 3)});
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (rng.bernoulli(density)) m.set_blocked({x, y});
  return m;
}

Trajectory make_trajectory(const Pose2& start, const Twist2& t, double dt, int steps, std::vector<Pose2>& buf) {
  buf.resize(static_cast<std::size_t>(steps + 1));
  rollout(start, t, dt, buf);
  return {t, dt, buf};
}

const Circle kUnitDisc[] = {Circle{{0.0, 0.0}, 0.5}};

}  // namespace

TEST(StaticClearance, IsALowerBoundWithinOneCellDiagonal) {
  Rng rng(41);
  for (int trial = 0; trial < 20; ++trial) {
    const double res = rng.bernoulli(0.5) ? 0.1 : 0.5;
    const GridMap m = random_map(rng, 25, 20, res, 0.08);
    const DistanceField f = DistanceField::compute(m);
    for (bool edge : {false, true}) {
      const StaticClearance hd(&m, &f, edge, StaticBound::half_diagonal);
      const StaticClearance co(&m, &f, edge, StaticBound::centre_offset);
      for (int i = 0; i < 400; ++i) {
        // Mostly inside the map, some outside.
        const Vec2 p{m.origin().x + rng.uniform(-0.1, 1.1) * m.width() * res,
                     m.origin().y + rng.uniform(-0.1, 1.1) * m.height() * res};
        const double exact = brute_static(m, p, edge);
        const double b1 = hd.lower_bound(p);
        const double b2 = co.lower_bound(p);
        EXPECT_LE(b1, exact + 1e-9);
        EXPECT_LE(b2, exact + 1e-9);
        EXPECT_LE(b1, b2 + 1e-12);  // centre offset is the tighter bound
        if (m.contains(p)) {
          // d(centre) >= d(p) - |p - centre| twice over: within one cell diagonal.
          EXPECT_GE(b1, std::min(exact, 1e200) - res * std::numbers::sqrt2 - 1e-9);
          EXPECT_GE(b2, std::min(exact, 1e200) - res * std::numbers::sqrt2 - 1e-9);
        } else if (edge) {
          EXPECT_LE(b1, 0.0);
        }
      }
    }
  }
  const StaticClearance none;
  EXPECT_GT(none.lower_bound({1e6, -1e6}), 1e200);
}

TEST(MovingObstacle, SignedDistanceIsExactForCirclesAndSquares) {
  Rng rng(42);
  for (int i = 0; i < 2000; ++i) {
    MovingObstacle o;
    o.shape = rng.bernoulli(0.5) ? ObstacleShape::circle : ObstacleShape::square;
    o.size = rng.uniform(0.05, 1.0);
    const Vec2 c{rng.uniform(-2, 2), rng.uniform(-2, 2)};
    const Vec2 p{rng.uniform(-3, 3), rng.uniform(-3, 3)};
    const double d = signed_distance(o, c, p);
    if (o.shape == ObstacleShape::circle) {
      EXPECT_NEAR(d, distance(p, c) - o.size, 1e-12);
    } else {
      const double outside = box_distance(p, c - Vec2{o.size, o.size}, c + Vec2{o.size, o.size});
      if (outside > 0.0) {
        EXPECT_NEAR(d, outside, 1e-12);
      } else {
        const double depth = std::min({p.x - (c.x - o.size), c.x + o.size - p.x, p.y - (c.y - o.size), c.y + o.size - p.y});
        EXPECT_NEAR(d, -depth, 1e-12);
      }
    }
  }
}

TEST(HeadingCritic, ScoresTheAngleToTheTargetAtTheTrajectoryEnd) {
  std::vector<Pose2> buf;
  CriticContext c;
  HeadingCritic h;
  // Driving along +x for 1 s at 1 m/s ends at (1, 0) facing +x.
  const Trajectory t = make_trajectory({0, 0, 0}, {1.0, 0.0, 0.0}, 0.1, 10, buf);
  c.target = {5, 0};
  EXPECT_NEAR(h.score(t, c), 1.0, 1e-12);
  c.target = {-5, 0};
  EXPECT_NEAR(h.score(t, c), 0.0, 1e-12);
  c.target = {1, 3};  // 90 deg to the left of the end point
  EXPECT_NEAR(h.score(t, c), 0.5, 1e-12);
  c.target = {1, 0};  // on the target
  EXPECT_EQ(h.score(t, c), 1.0);
  // Strafing left while facing +x: the velocity direction points at a target on the left.
  const Trajectory s = make_trajectory({0, 0, 0}, {0.0, 0.5, 0.0}, 0.1, 10, buf);
  c.target = {0, 5};
  EXPECT_NEAR(h.score(s, c), 1.0, 1e-12);
  HeadingCritic body{HeadingReference::body_heading};
  EXPECT_NEAR(body.score(s, c), 0.5, 1e-12);
  // A turning trajectory is judged by its end heading: a quarter turn CCW in 1 s.
  const Trajectory turn = make_trajectory({0, 0, 0}, {0.0, 0.0, std::numbers::pi / 2}, 0.1, 10, buf);
  c.target = {0, 5};
  EXPECT_NEAR(body.score(turn, c), 1.0, 1e-9);
}

TEST(ClearanceCritic, MovingObstacleNowVersusPredicted) {
  std::vector<Pose2> buf;
  const Trajectory t = make_trajectory({0, 0, 0}, {1.0, 0.0, 0.0}, 0.1, 20, buf);  // (0,0) -> (2,0)
  // A disc of radius 0.3 at (1, 2) moving down at 1 m/s: at t = 1 s it is at (1, 1),
  // at t = 2 s at (1, 0) while the robot is at (2, 0).
  const MovingObstacle o{{1.0, 2.0}, {0.0, -1.0}, ObstacleShape::circle, 0.3};
  CriticContext c;
  c.footprint = kUnitDisc;
  c.moving = std::span<const MovingObstacle>(&o, 1);
  c.clearance_cap_m = 10.0;
  c.sweep_margin = false;
  ClearanceCritic dist;
  // Now: closest approach to (1, 2) from the segment is at (1, 0): 2 - 0.3 - 0.5.
  ClearanceEval e = dist.evaluate(t, c);
  EXPECT_NEAR(e.min_clearance, 1.2, 1e-9);
  EXPECT_EQ(e.first_unsafe, 21);
  EXPECT_NEAR(e.safe_time, 2.0, 1e-12);
  // Predicted: min over k of |(0.1k, 0) - (1, 2 - 0.1k)| - 0.8, brute force.
  c.predict_moving = true;
  double expect = 1e300;
  int first = 21;
  for (int k = 0; k <= 20; ++k) {
    const double d = distance({0.1 * k, 0.0}, {1.0, 2.0 - 0.1 * k}) - 0.8;
    expect = std::min(expect, d);
    if (d < 0.0 && first == 21) first = k;
  }
  e = dist.evaluate(t, c);
  EXPECT_NEAR(e.min_clearance, expect, 1e-9);
  EXPECT_LT(e.min_clearance, 0.0);
  EXPECT_EQ(e.first_unsafe, first);
  EXPECT_NEAR(e.safe_time, 0.1 * (first - 1), 1e-12);
  EXPECT_EQ(dist.score(t, c), 0.0);  // clamped at 0
  // The cap: far away obstacle -> the score is the cap.
  const MovingObstacle far{{50.0, 50.0}, {0.0, 0.0}, ObstacleShape::square, 0.3};
  c.moving = std::span<const MovingObstacle>(&far, 1);
  c.clearance_cap_m = 1.5;
  EXPECT_EQ(dist.score(t, c), 1.5);
}

TEST(ClearanceCritic, StaticObstacleBoundAndSweepMargin) {
  // One obstacle cell [2.0, 2.1] x [-0.05 + k...]: a 0.1 m map with a wall at x in [3, 3.1).
  GridMap m(60, 40, 0.1, {0.0, -2.0});
  for (int y = 0; y < 40; ++y) m.set_blocked({30, y});
  const DistanceField f = DistanceField::compute(m);
  std::vector<Pose2> buf;
  CriticContext c;
  c.footprint = kUnitDisc;
  c.static_clearance = StaticClearance(&m, &f, false, StaticBound::half_diagonal);
  c.clearance_cap_m = 10.0;
  c.sweep_margin = false;
  ClearanceCritic dist;
  // Drive from x = 0.05 toward the wall face at x = 3.0 at 1.25 m/s for 2 s: pose k is
  // at x_k = 0.05 + 0.125 k with exact disc clearance 2.5 - x_k, down to -0.05 at the end.
  const Trajectory t = make_trajectory({0.05, 0.05, 0}, {1.25, 0.0, 0.0}, 0.1, 20, buf);
  const ClearanceEval e = dist.evaluate(t, c);
  const double diag = 0.1 * std::numbers::sqrt2;
  EXPECT_LE(e.min_clearance, -0.05 + 1e-9);
  EXPECT_GE(e.min_clearance, -0.05 - diag - 1e-9);
  ASSERT_GT(e.first_unsafe, 0);
  ASSERT_LT(e.first_unsafe, 21);
  for (int k = 0; k < e.first_unsafe; ++k) EXPECT_GE(2.5 - buf[static_cast<std::size_t>(k)].x, 0.0);
  EXPECT_LT(2.5 - buf[static_cast<std::size_t>(e.first_unsafe)].x, diag);
  EXPECT_NEAR(e.safe_time, 0.1 * (e.first_unsafe - 1), 1e-12);
  // The sweep margin (half a step, 0.05 m here) can only make poses unsafe earlier.
  c.sweep_margin = true;
  const ClearanceEval s = dist.evaluate(t, c);
  EXPECT_LE(s.first_unsafe, e.first_unsafe);
  EXPECT_EQ(s.min_clearance, e.min_clearance);  // the score itself has no margin
  // Standing still has no sweep margin.
  const Trajectory still = make_trajectory({0.05, 0.05, 0}, {0.0, 0.0, 0.0}, 0.1, 20, buf);
  EXPECT_EQ(dist.evaluate(still, c).first_unsafe, 21);
}

/// The footprint of a random trial: a 0.7 x 0.4 m rectangle on odd trials, a disc of
/// radius 0.3 m on even ones.
Footprint trial_footprint(int trial) {
  Footprint fp;
  if (trial % 2 == 1) {
    fp.shape = FootprintShape::rectangle;
    fp.length_m = 0.7;
    fp.width_m = 0.4;
  } else {
    fp.radius_m = 0.3;
  }
  return fp;
}

/// The seeded evaluation (ClearanceHint) against the plain one on seeded random
/// trajectories, with hints from the previous trajectory (as plan() passes them), from
/// an unrelated one, and out of range: the same first_unsafe and safe_time, the same
/// min_clearance below the cap, >= cap in both otherwise.
TEST(ClearanceCritic, SeededEvaluationMatchesThePlainOne) {
  Rng rng(77);
  int below = 0, unsafe = 0;
  for (int trial = 0; trial < 300; ++trial) {
    GridMap m = random_map(rng, 40, 40, 0.1, 0.03);
    const DistanceField f = DistanceField::compute(m);
    const std::vector<Circle> discs = covering_circles(trial_footprint(trial));
    std::vector<MovingObstacle> moving;
    const Vec2 o = m.origin();
    for (int i = 0; i < static_cast<int>(rng.uniform_int(0, 8)); ++i)
      moving.push_back({{o.x + rng.uniform(0, 4), o.y + rng.uniform(0, 4)}, {rng.uniform(-1, 1), rng.uniform(-1, 1)},
                        rng.bernoulli(0.5) ? ObstacleShape::circle : ObstacleShape::square, rng.uniform(0.1, 0.3)});
    CriticContext c;
    c.footprint = discs;
    c.moving = moving;
    c.static_clearance = StaticClearance(&m, &f, true, StaticBound::half_diagonal);
    c.predict_moving = trial % 3 != 0;
    c.safety_margin_m = trial % 4 == 0 ? 0.05 : 0.0;
    const Pose2 start{o.x + rng.uniform(1, 3), o.y + rng.uniform(1, 3), rng.uniform(-3, 3)};
    ClearanceHint chained, fixed{static_cast<int>(rng.uniform_int(-2, 9)), static_cast<int>(rng.uniform_int(0, 3)),
                                 static_cast<int>(rng.uniform_int(0, 30))};
    std::vector<Pose2> buf;
    for (int s = 0; s < 12; ++s) {
      const Twist2 tw{rng.uniform(-0.5, 1.0), rng.uniform(-0.5, 0.5), rng.uniform(-1.5, 1.5)};
      const Trajectory t = make_trajectory(start, tw, 0.1, 20, buf);
      const ClearanceEval plain = ClearanceCritic{}.evaluate(t, c);
      ClearanceHint bogus = fixed;
      for (ClearanceHint* h : {&chained, &bogus}) {
        const ClearanceEval seeded = ClearanceCritic{}.evaluate(t, c, *h);
        EXPECT_EQ(seeded.first_unsafe, plain.first_unsafe) << "trial " << trial;
        EXPECT_EQ(seeded.safe_time, plain.safe_time) << "trial " << trial;
        EXPECT_EQ(std::min(seeded.min_clearance, c.clearance_cap_m), std::min(plain.min_clearance, c.clearance_cap_m))
            << "trial " << trial;
      }
      below += plain.min_clearance < c.clearance_cap_m ? 1 : 0;
      unsafe += plain.first_unsafe < 21 ? 1 : 0;
    }
  }
  EXPECT_GT(below, 1000);
  EXPECT_GT(unsafe, 300);
}

/// A growing obstacle (MovingObstacle::growth_mps, docs/dwa.md "Uncertain obstacles")
/// against its definition, pose by pose: the clearance of disc j at pose k is the
/// signed distance from the disc centre to the shape at position + velocity t_k, minus
/// the disc radius and growth * t_k; the evaluation (with its Lipschitz skipping and
/// broad phase) must find the same minimum below the cap and the same first unsafe pose.
TEST(ClearanceCritic, GrowingObstaclesMatchTheirDefinition) {
  Rng rng(2207);
  // The world position of covering disc d at pose p (the critic's disc_at).
  auto at = [](const Pose2& p, const Circle& d) {
    return Vec2{p.x + std::cos(p.theta) * d.center.x - std::sin(p.theta) * d.center.y,
                p.y + std::sin(p.theta) * d.center.x + std::cos(p.theta) * d.center.y};
  };
  int grown_matters = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const std::vector<Circle> discs = covering_circles(trial_footprint(trial));
    std::vector<MovingObstacle> moving;
    for (int i = 0; i < static_cast<int>(rng.uniform_int(1, 6)); ++i) {
      MovingObstacle o{{rng.uniform(-1, 4), rng.uniform(-2, 2)}, {rng.uniform(-1, 1), rng.uniform(-1, 1)},
                       rng.bernoulli(0.5) ? ObstacleShape::circle : ObstacleShape::square, rng.uniform(0.1, 0.4)};
      o.growth_mps = rng.bernoulli(0.2) ? 0.0 : rng.uniform(0.0, 0.6);
      moving.push_back(o);
    }
    CriticContext c;
    c.footprint = discs;
    c.moving = moving;
    c.predict_moving = true;
    c.sweep_margin = false;
    c.clearance_cap_m = 1.5;
    c.safety_margin_m = trial % 3 == 0 ? 0.05 : 0.0;
    std::vector<Pose2> buf;
    const Twist2 tw{rng.uniform(-0.5, 1.0), rng.uniform(-0.5, 0.5), rng.uniform(-1.5, 1.5)};
    const Trajectory t = make_trajectory({0, 0, rng.uniform(-3, 3)}, tw, 0.1, 20, buf);
    double expect = 1e300, without = 1e300;
    int first = 21;
    for (int k = 0; k <= 20; ++k) {
      const Pose2& p = buf[static_cast<std::size_t>(k)];
      for (const Circle& d : discs) {
        const Vec2 q = at(p, d);
        for (const MovingObstacle& o : moving) {
          const double base = signed_distance(o, o.position_at(0.1 * k), q) - d.radius;
          const double cl = base - o.growth_mps * 0.1 * k;
          expect = std::min(expect, cl);
          without = std::min(without, base);
          if (cl < c.safety_margin_m) first = std::min(first, k);
        }
      }
    }
    const ClearanceEval e = ClearanceCritic{}.evaluate(t, c);
    EXPECT_EQ(e.first_unsafe, first) << "trial " << trial;
    if (expect < c.clearance_cap_m) {
      EXPECT_NEAR(e.min_clearance, expect, 1e-9) << "trial " << trial;
    } else {
      EXPECT_GE(e.min_clearance, c.clearance_cap_m - 1e-9) << "trial " << trial;
    }
    grown_matters += std::min(expect, 1.5) < std::min(without, 1.5) - 1e-3 ? 1 : 0;
    // Without prediction the growth is not read: the obstacles stay as they are now.
    c.predict_moving = false;
    double now = 1e300;
    for (const Circle& d : discs)
      for (const MovingObstacle& o : moving)
        for (int k = 0; k <= 20; ++k) {
          const Pose2& p = buf[static_cast<std::size_t>(k)];
          const Vec2 q = at(p, d);
          now = std::min(now, signed_distance(o, o.position, q) - d.radius);
        }
    if (now < c.clearance_cap_m) EXPECT_NEAR(ClearanceCritic{}.evaluate(t, c).min_clearance, now, 1e-9);
  }
  EXPECT_GT(grown_matters, 100);  // the growth changed the answer in many trials
}

TEST(ClearanceCritic, RectangleFootprintUsesEveryCoveringDisc) {
  Footprint fp;
  fp.shape = FootprintShape::rectangle;
  fp.length_m = 1.2;
  fp.width_m = 0.4;
  const std::vector<Circle> discs = covering_circles(fp);
  ASSERT_EQ(discs.size(), 3u);
  // Obstacle 1 m straight ahead of the body origin: the front disc is closest.
  const MovingObstacle o{{1.0, 0.0}, {0.0, 0.0}, ObstacleShape::circle, 0.1};
  CriticContext c;
  c.footprint = discs;
  c.moving = std::span<const MovingObstacle>(&o, 1);
  c.clearance_cap_m = 10.0;
  std::vector<Pose2> buf;
  const Trajectory t = make_trajectory({0, 0, 0}, {}, 0.1, 2, buf);
  const double front = distance(discs[2].center, o.position) - discs[2].radius - 0.1;
  EXPECT_NEAR(ClearanceCritic{}.evaluate(t, c).min_clearance, front, 1e-12);
  // Rotated by 90 deg the rectangle points along +y and the obstacle is beside it.
  const Trajectory r = make_trajectory({0, 0, std::numbers::pi / 2}, {}, 0.1, 2, buf);
  const double side = distance(Vec2{0, 0}, o.position) - discs[1].radius - 0.1;
  EXPECT_NEAR(ClearanceCritic{}.evaluate(r, c).min_clearance, side, 1e-12);
}

TEST(VelocityCritic, TranslationalOrForwardSpeed) {
  std::vector<Pose2> buf;
  CriticContext c;
  const Trajectory t = make_trajectory({0, 0, 0}, {0.3, -0.4, 1.0}, 0.1, 5, buf);
  EXPECT_NEAR(VelocityCritic{}.score(t, c), 0.5, 1e-12);
  EXPECT_NEAR(VelocityCritic{VelocityMeasure::forward_speed}.score(t, c), 0.3, 1e-12);
  const Trajectory back = make_trajectory({0, 0, 0}, {-0.3, 0.0, 0.0}, 0.1, 5, buf);
  EXPECT_EQ(VelocityCritic{VelocityMeasure::forward_speed}.score(back, c), 0.0);
}

TEST(GuidanceCritic, ProgressAlongThePathMinusDeviation) {
  // An L-shaped path: (0,0) -> (4,0) -> (4,4).
  const GlobalPath path({{0, 0}, {4, 0}, {4, 4}});
  ASSERT_NEAR(path.length(), 8.0, 1e-12);
  std::vector<Pose2> buf;
  CriticContext c;
  c.path = &path;
  c.path_s0 = 1.0;
  c.path_s_lo = 0.5;
  c.path_s_hi = 6.0;
  GuidanceCritic g{1.0, 2.0};
  // End at (3, 0.5): projection s = 3, distance 0.5 -> (3 - 1) - 2 * 0.5 = 1.
  const Trajectory t = make_trajectory({1, 0.5, 0}, {1.0, 0.0, 0.0}, 0.1, 20, buf);
  EXPECT_NEAR(g.score(t, c), 1.0, 1e-9);
  // Backwards: end at (0, 0.5) is outside the window [0.5, 6]: projects to s = 0.5.
  std::vector<Pose2> buf2;
  const Trajectory b = make_trajectory({1, 0.5, 0}, {-0.5, 0.0, 0.0}, 0.1, 20, buf2);
  EXPECT_NEAR(g.score(b, c), (0.5 - 1.0) - 2.0 * std::hypot(0.5, 0.5), 1e-9);
  // The planner's precomputed window gives the same scores.
  std::vector<PathSegment> window;
  path.window_segments(c.path_s_lo, c.path_s_hi, window);
  c.path_window = window;
  EXPECT_NEAR(g.score(t, c), 1.0, 1e-9);
  EXPECT_NEAR(g.score(b, c), (0.5 - 1.0) - 2.0 * std::hypot(0.5, 0.5), 1e-9);
  c.path_window = {};
  // No path: 0.
  c.path = nullptr;
  EXPECT_EQ(g.score(t, c), 0.0);
}

TEST(GlobalPath, WindowedProjectionMatchesDenseSampling) {
  Rng rng(43);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<Vec2> pts;
    Vec2 p{0, 0};
    for (int i = 0; i < 12; ++i) {
      pts.push_back(p);
      p += Vec2{rng.uniform(-1, 1), rng.uniform(-1, 1)};
      if (rng.bernoulli(0.1)) pts.push_back(pts.back());  // duplicates are dropped
    }
    const GlobalPath path(pts);
    for (int q = 0; q < 50; ++q) {
      const Vec2 x{rng.uniform(-4, 4), rng.uniform(-4, 4)};
      double lo = rng.uniform(-1, path.length()), hi = lo + rng.uniform(0, 4);
      const PathProjection pr = path.project(x, lo, hi);
      std::vector<PathSegment> window;
      path.window_segments(lo, hi, window);
      const PathProjection pw = GlobalPath::project_onto(window, x);
      EXPECT_NEAR(pw.distance, pr.distance, 1e-9);
      EXPECT_NEAR(pw.s, pr.s, 1e-6);
      lo = std::clamp(lo, 0.0, path.length());
      hi = std::clamp(hi, lo, path.length());
      EXPECT_GE(pr.s, lo - 1e-9);
      EXPECT_LE(pr.s, hi + 1e-9);
      EXPECT_NEAR(distance(path.point_at(pr.s), pr.point), 0.0, 1e-9);
      double best = 1e300;
      for (int k = 0; k <= 4000; ++k) best = std::min(best, distance(x, path.point_at(lo + (hi - lo) * k / 4000.0)));
      EXPECT_LE(pr.distance, best + 1e-12);
      EXPECT_GE(pr.distance, best - 4.0 / 4000.0);
    }
  }
  EXPECT_THROW(GlobalPath({{0, 0}, {std::nan(""), 1}}), InvalidInput);
}

// The pruned projection (blocks) is the full scan's result bit for bit, from any hint: on wiggly and on straight, densely sampled paths (the
// DWA's case: many collinear segments, equal distances at shared vertices), with points
// on the path, near it and far off.
TEST(GlobalPath, PrunedProjectionsEqualTheFullScanBitForBit) {
  Rng rng(97);
  int checked = 0;
  for (int trial = 0; trial < 120; ++trial) {
    std::vector<Vec2> pts;
    const bool straight = trial % 3 == 0;
    const int n = 2 + static_cast<int>(rng.uniform(0, 90));
    Vec2 p{rng.uniform(-50, 50), rng.uniform(-50, 50)};
    const Vec2 dir{rng.uniform(-1, 1), rng.uniform(-1, 1)};
    for (int i = 0; i < n; ++i) {
      pts.push_back(p);
      p += straight ? dir * 0.1 : Vec2{rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3)};
    }
    const GlobalPath path(pts);
    std::vector<PathSegment> window;
    path.window_segments(rng.uniform(-1, path.length()), path.length() + 1, window);
    if (window.empty()) continue;
    std::vector<PathBlock> blocks;
    GlobalPath::block_segments(window, 1 + static_cast<int>(rng.uniform(0, 6)), blocks);
    ASSERT_EQ(blocks.front().begin, 0);
    ASSERT_EQ(blocks.back().end, static_cast<int>(window.size()));
    int hint = -1;
    for (int q = 0; q < 60; ++q) {
      const PathSegment& on = window[static_cast<std::size_t>(rng.uniform(0, static_cast<double>(window.size()) - 1e-9))];
      const double off = q % 3 == 0 ? 0.0 : q % 3 == 1 ? rng.uniform(-0.2, 0.2) : rng.uniform(-5, 5);
      const Vec2 x = on.a + on.ab * (q % 5 == 0 ? 1.0 : rng.uniform(0, 1)) + Vec2{off, rng.uniform(-1, 1) * off};
      if (q % 7 == 0) hint = static_cast<int>(rng.uniform(-3, static_cast<double>(window.size()) + 3));
      const PathProjection full = GlobalPath::project_onto(window, x);
      const PathProjection pruned = GlobalPath::project_onto(window, blocks, x, hint);
      ASSERT_EQ(pruned.segment, full.segment);
      ASSERT_EQ(pruned.s, full.s);
      ASSERT_EQ(pruned.distance, full.distance);
      ASSERT_EQ(pruned.point, full.point);
      ++checked;
    }
  }
  EXPECT_GT(checked, 5000);
}

// Issue 9: project() and window_segments() on an empty path read s_.back() of an empty
// vector. An empty path has nothing to project onto: distance +inf, segment -1, s 0; no
// window segments; project_onto of no segments says the same.
TEST(GlobalPath, EmptyPathProjectsOntoNothing) {
  for (const GlobalPath& path : {GlobalPath(), GlobalPath(std::vector<Vec2>{})}) {
    ASSERT_TRUE(path.empty());
    EXPECT_EQ(path.length(), 0.0);
    for (const PathProjection& pr : {path.project(Vec2{1, 2}), path.project(Vec2{1, 2}, -1.0, 5.0),
                                     path.project(Vec2{0, 0}, 3.0, 1.0)}) {
      EXPECT_TRUE(std::isinf(pr.distance));
      EXPECT_GT(pr.distance, 0.0);
      EXPECT_EQ(pr.segment, -1);
      EXPECT_EQ(pr.s, 0.0);
    }
    std::vector<PathSegment> window(3);  // cleared
    path.window_segments(-1.0, 10.0, window);
    EXPECT_TRUE(window.empty());
    const PathProjection none = GlobalPath::project_onto(window, Vec2{1, 1});
    EXPECT_TRUE(std::isinf(none.distance));
    EXPECT_EQ(none.segment, -1);
    EXPECT_EQ(path.point_at(1.0), (Vec2{0, 0}));
  }
  // A one-point path (all duplicates) still projects onto its point.
  const GlobalPath one({{2, 3}, {2, 3}});
  EXPECT_EQ(one.points().size(), 1u);
  EXPECT_DOUBLE_EQ(one.project(Vec2{5, 7}).distance, 5.0);
  EXPECT_EQ(one.project(Vec2{5, 7}).segment, 0);
}

// The passage-alignment critic alone, on a hand-made context: a wall across x in
// [3.0, 3.3] with a 0.75 m gap round y = 2 (0.05 m cells), a straight path through the
// gap, the parking robot's 0.6 x 0.5 m rectangle (two covering discs).
TEST(PassageAlignCritic, PrefersTheHeadingThatFitsTheGapAhead) {
  GridMap m(120, 80, 0.05);  // 6 x 4 m
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x) {
      const Vec2 p = m.cell_center({x, y});
      if (p.x > 3.0 && p.x < 3.3 && std::abs(p.y - 2.0) > 0.375) m.set_blocked({x, y});
    }
  const DistanceField f = DistanceField::compute(m);
  Footprint fp;
  fp.shape = FootprintShape::rectangle;
  fp.length_m = 0.6;
  fp.width_m = 0.5;
  const std::vector<Circle> discs = covering_circles(fp);
  ASSERT_EQ(discs.size(), 2u);
  const GlobalPath path({{0.5, 2.0}, {5.5, 2.0}});
  CriticContext c;
  c.static_clearance = StaticClearance(&m, &f, true);
  c.footprint = discs;
  c.path = &path;
  c.path_s_lo = 0.0;
  c.path_s_hi = path.length();
  const PassageAlignCritic a{1.0, 0.1, 0.1};
  std::vector<Pose2> buf;
  auto at = [&](double x, double theta) { return a.score(make_trajectory({x, 2.0, theta}, {}, 0.1, 2, buf), c); };
  // 0.5 m before the gap: along the path the footprint fits (the discs' half width
  // 0.29 + the bound's 0.035 leave ~0.05 m), 32 deg across it does not.
  const double along = at(2.7, 0.0), across = at(2.7, 0.5585);
  EXPECT_GT(along, 0.0);
  EXPECT_LE(along, 0.1);
  EXPECT_GT(along, across + 0.02);
  EXPECT_NEAR(at(2.7, std::numbers::pi), along, 1e-12);  // the rectangle is symmetric
  for (const double th : {0.4, 0.8, 1.2, 1.5708}) EXPECT_GT(along, at(2.7, th) + 0.02) << th;
  // By hand: the mean over the 11 path points of clamp(min disc clearance, 0, cap).
  {
    const double th = 0.3;
    double sum = 0.0;
    for (int k = 0; k <= 10; ++k) {
      const Vec2 q{2.7 + 0.1 * k, 2.0};
      double cl = 1e300;
      for (const Circle& d : discs) {
        const Vec2 p{q.x + std::cos(th) * d.center.x - std::sin(th) * d.center.y,
                     q.y + std::sin(th) * d.center.x + std::cos(th) * d.center.y};
        cl = std::min(cl, c.static_clearance.lower_bound(p) - d.radius);
      }
      sum += std::clamp(cl, 0.0, 0.1);
    }
    EXPECT_NEAR(at(2.7, th), sum / 11.0, 1e-12);
  }
  // Far from the wall (the lookahead ends 1 m before it) every heading fits: cap.
  EXPECT_NEAR(at(1.0, 0.0), 0.1, 1e-12);
  EXPECT_NEAR(at(1.0, 1.2), 0.1, 1e-12);
  // It judges the path ahead of the trajectory's END: a rollout that ends before the gap
  // turned into line scores like the pose it ends at.
  std::vector<Pose2> buf2;
  const Trajectory turn = make_trajectory({2.7, 2.0, 0.6}, {0.0, 0.0, -0.3}, 0.1, 20, buf2);
  const double end_theta = turn.poses.back().theta;
  EXPECT_NEAR(a.score(turn, c), at(2.7, end_theta), 1e-12);
  // A centred disc is the same at every heading.
  const Circle disc{{0, 0}, 0.25};
  c.footprint = std::span<const Circle>(&disc, 1);
  EXPECT_NEAR(at(2.7, 0.0), at(2.7, 1.0), 1e-12);
  // No path, or no map: cap.
  c.footprint = discs;
  c.path = nullptr;
  EXPECT_EQ(at(2.7, 0.5585), 0.1);
}
