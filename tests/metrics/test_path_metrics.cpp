// Map-dependent path metrics: hand-made paths with known answers (free path,
// corner graze, path through an obstacle, edge run), edge cases, and brute-force
// cross-checks on many seeded random maps and polylines.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>
#include <utility>
#include <vector>

#include "brute_force.hpp"
#include "chargenav/core/error.hpp"
#include "chargenav/core/random.hpp"
#include "chargenav/metrics/path_metrics.hpp"

using namespace chargenav;
using chargenav::brute::obstacle_squares;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct World {
  GridMap map;
  DistanceField field;
  explicit World(GridMap m) : map(std::move(m)), field(DistanceField::compute(map)) {}
};

World world(int w, int h, std::initializer_list<Cell> blocked, double res = 1.0, Vec2 origin = {}) {
  GridMap m(w, h, res, origin);
  for (const Cell c : blocked) m.set_blocked(c);
  return World(std::move(m));
}

}  // namespace

TEST(PathMetrics, StraightPathInFreeSpace) {
  const World w = world(5, 3, {{2, 2}});  // square [2,3] x [2,3]
  const std::vector<Vec2> p{{0.5, 0.5}, {4.5, 0.5}};
  const PathMetrics m = measure_path(w.map, w.field, p);
  EXPECT_EQ(m.vertices, 2u);
  EXPECT_DOUBLE_EQ(m.length_m, 4.0);
  EXPECT_EQ(m.turning_points, 0);
  EXPECT_NEAR(m.min_clearance_m, 1.5, 1e-12);
  EXPECT_NEAR(m.min_clearance_vertices_m, std::hypot(1.5, 1.5), 1e-12);
  EXPECT_EQ(m.collision_rate, 0.0);
  EXPECT_EQ(m.segment_collision_rate, 0.0);
  EXPECT_EQ(m.obstacle_cells_touched, 0u);
  EXPECT_EQ(m.corner_touches, 0u);
  EXPECT_TRUE(m.collision_free);
  EXPECT_EQ(m.collisions.samples, 41u);  // 0, 0.1, ..., 3.9, then 4.0
  EXPECT_DOUBLE_EQ(m.collisions.sample_step_m, 0.1);
  // A disc of radius 1 still clears; clearance is reported minus the radius.
  MetricOptions o;
  o.robot_radius_m = 1.0;
  EXPECT_NEAR(measure_path(w.map, w.field, p, o).min_clearance_m, 0.5, 1e-12);
  // The continuous clearance can be far below the vertices' clearance.
  const std::vector<Vec2> under{{0.5, 2.5}, {4.5, 2.5}};  // passes through the obstacle
  EXPECT_EQ(min_clearance(w.map, w.field, under), 0.0);
  EXPECT_NEAR(min_clearance_vertices(w.map, w.field, under), 1.5, 1e-12);
}

// Issue 23: one clearance convention. Every *_clearance_m is beyond the robot's disc:
// the mean too (it was the raw centre distance while the minimum was beyond R).
TEST(PathMetrics, MeanClearanceIsBeyondTheRadiusLikeTheMinimum) {
  const World w = world(5, 3, {{0, 2}, {1, 2}, {2, 2}, {3, 2}, {4, 2}});  // a wall along y in [2, 3]
  const std::vector<Vec2> p{{0.5, 0.5}, {4.5, 0.5}};                   // 1.5 m below it all along
  for (const double r : {0.0, 0.4, 1.0}) {
    MetricOptions o;
    o.robot_radius_m = r;
    const PathMetrics m = measure_path(w.map, w.field, p, o);
    EXPECT_NEAR(m.mean_clearance_m, 1.5 - r, 1e-12) << r;
    EXPECT_NEAR(m.min_clearance_m, 1.5 - r, 1e-12) << r;
    EXPECT_NEAR(mean_clearance(w.map, w.field, p, o), 1.5 - r, 1e-12) << r;
  }
  // A path with varying clearance: mean - min is the same for every radius, and the
  // mean is never below the minimum.
  const World b = world(6, 4, {{2, 2}});
  const std::vector<Vec2> q{{0.5, 0.5}, {5.5, 3.5}};
  MetricOptions o0, o3;
  o3.robot_radius_m = 0.3;
  const PathMetrics a0 = measure_path(b.map, b.field, q, o0), a3 = measure_path(b.map, b.field, q, o3);
  EXPECT_NEAR(a0.mean_clearance_m - a3.mean_clearance_m, 0.3, 1e-12);
  EXPECT_GE(a3.mean_clearance_m, a3.min_clearance_m);
}

TEST(PathMetrics, LPathWithKnownAnswers) {
  const World w = world(4, 4, {{2, 1}});  // square [2,3] x [1,2]
  // (0.5,0.5) -> (3.5,0.5) -> (3.5,3.5): passes 0.5 below and 0.5 right of the square.
  const std::vector<Vec2> p{{0.5, 0.5}, {3.5, 0.5}, {3.5, 3.5}};
  const PathMetrics m = measure_path(w.map, w.field, p);
  EXPECT_DOUBLE_EQ(m.length_m, 6.0);
  EXPECT_EQ(m.turning_points, 1);
  EXPECT_NEAR(m.max_curvature, 4.0 * 4.5 / (3.0 * 3.0 * std::sqrt(18.0)), 1e-12);
  EXPECT_NEAR(m.smoothness, std::pow(2.0 * (std::numbers::pi / 2) / 6.0, 2), 1e-12);
  EXPECT_NEAR(m.max_tangent_jump_rad, std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(m.min_clearance_m, 0.5, 1e-12);
  EXPECT_TRUE(m.collision_free);
  MetricOptions o;
  o.robot_radius_m = 0.5;  // exactly touching counts (distance <= radius + 1e-9)
  const PathMetrics t = measure_path(w.map, w.field, p, o);
  EXPECT_FALSE(t.collision_free);
  EXPECT_NEAR(t.min_clearance_m, 0.0, 1e-12);
  EXPECT_EQ(t.collisions.segments, 2u);
  EXPECT_EQ(t.collisions.colliding_segments, 2u);
  EXPECT_EQ(t.collisions.runs, 2u);
  EXPECT_EQ(t.collisions.footprint_cells_touched, 1u);  // the disc touches the square
  EXPECT_EQ(t.obstacle_cells_touched, 0u);  // the path itself stays 0.5 m away
  EXPECT_EQ(t.corner_touches, 0u);
  // Touching along x in [2, 3] on the first leg and y in [1, 2] on the second: 2 m of 6.
  EXPECT_NEAR(t.collisions.colliding_length_m, 2.0, 1e-3);  // + ~6e-5 m where the 1e-9 m tolerance reaches past the corners
  o.robot_radius_m = 0.49;
  EXPECT_TRUE(measure_path(w.map, w.field, p, o).collision_free);
}

TEST(PathMetrics, CornerGrazeIsOneCornerTouch) {
  // A diagonal move from cell (0,0) to (1,1) passes exactly through the top-left
  // corner (1,1) of the obstacle square of cell (1,0).
  const World w = world(3, 3, {{1, 0}});
  const std::vector<Vec2> p{{0.5, 0.5}, {1.5, 1.5}};
  const PathMetrics m = measure_path(w.map, w.field, p);
  EXPECT_NEAR(m.min_clearance_m, 0.0, 1e-12);
  EXPECT_NEAR(m.min_clearance_vertices_m, 0.5, 1e-12);
  EXPECT_EQ(m.obstacle_cells_touched, 1u);
  EXPECT_EQ(m.corner_touches, 1u);
  EXPECT_FALSE(m.collision_free);
  EXPECT_EQ(m.segment_collision_rate, 1.0);
  // The sampled rate cannot see a single grazed point (measure zero); neither does
  // the length share.
  EXPECT_EQ(m.collision_rate, 0.0);
  EXPECT_NEAR(m.collisions.colliding_length_m, 0.0, 1e-8);
  // Squeezing between two diagonal obstacles: two corner touches.
  const World w2 = world(3, 3, {{1, 0}, {0, 1}});
  const PathMetrics m2 = measure_path(w2.map, w2.field, p);
  EXPECT_EQ(m2.obstacle_cells_touched, 2u);
  EXPECT_EQ(m2.corner_touches, 2u);
  // A vertex exactly at the corner, leaving along the edge's line away from it.
  const std::vector<Vec2> p3{{1.0, 1.0}, {1.0, 2.5}};
  const PathMetrics m3 = measure_path(w.map, w.field, p3);
  EXPECT_EQ(m3.obstacle_cells_touched, 1u);
  EXPECT_EQ(m3.corner_touches, 1u);
  // A shallow graze of the corner (about 0.1 rad to the edge) is still a corner touch.
  const std::vector<Vec2> p4{{0.0, 1.0 - 0.1}, {2.0, 1.0 + 0.1}};
  const PathMetrics m4 = measure_path(w.map, w.field, p4);
  EXPECT_EQ(m4.obstacle_cells_touched, 1u);
  EXPECT_EQ(m4.corner_touches, 1u);
}

TEST(PathMetrics, PathAlongAnEdgeIsAnEdgeTouch) {
  const World w = world(3, 2, {{1, 0}});  // square [1,2] x [0,1]
  const std::vector<Vec2> p{{0.0, 1.0}, {3.0, 1.0}};
  const PathMetrics m = measure_path(w.map, w.field, p);
  EXPECT_EQ(m.obstacle_cells_touched, 1u);
  EXPECT_EQ(m.corner_touches, 0u);
  EXPECT_NEAR(m.min_clearance_m, 0.0, 1e-12);
  // Touching counts: the 1 m along the top edge collides.
  EXPECT_NEAR(m.collisions.colliding_length_m, 1.0, 1e-6);
  EXPECT_NEAR(m.collisions.collision_length_share, 1.0 / 3.0, 1e-6);
  // Along a vertical edge (the right edge of the square of cell (0,1)).
  const World v = world(2, 3, {{0, 1}});
  const std::vector<Vec2> pv{{1.0, 0.0}, {1.0, 3.0}};
  const PathMetrics mv = measure_path(v.map, v.field, pv);
  EXPECT_EQ(mv.obstacle_cells_touched, 1u);
  EXPECT_EQ(mv.corner_touches, 0u);
  // Crossing only a corner zone diagonally through it is still a corner touch:
  // (0.5, 2.5) -> (1.5, 1.5) grazes the top-right corner (1, 2) of that square.
  const PathMetrics mc = measure_path(v.map, v.field, std::vector<Vec2>{{0.5, 2.5}, {1.5, 1.5}});
  EXPECT_EQ(mc.corner_touches, 1u);
}

TEST(PathMetrics, PathThroughAnObstacle) {
  const World w = world(3, 1, {{1, 0}});  // square [1,2] x [0,1]
  const std::vector<Vec2> p{{0.5, 0.5}, {2.5, 0.5}};
  const PathMetrics m = measure_path(w.map, w.field, p);
  EXPECT_EQ(m.min_clearance_m, 0.0);
  EXPECT_EQ(m.obstacle_cells_touched, 1u);
  EXPECT_EQ(m.corner_touches, 0u);
  EXPECT_FALSE(m.collision_free);
  // Samples s = 0, 0.1, ..., 2.0 (21); x = 0.5 + s collides for s in [0.5, 1.5]: 11.
  EXPECT_EQ(m.collisions.samples, 21u);
  EXPECT_EQ(m.collisions.colliding_samples, 11u);
  EXPECT_DOUBLE_EQ(m.collision_rate, 11.0 / 21.0);
  EXPECT_NEAR(m.collisions.collision_length_share, 0.5, 1e-8);
  EXPECT_EQ(m.segment_collision_rate, 1.0);
  MetricOptions o;
  o.robot_radius_m = 0.25;
  const PathMetrics r = measure_path(w.map, w.field, p, o);
  EXPECT_EQ(r.min_clearance_m, -0.25);  // distance 0 minus the radius
  EXPECT_NEAR(r.collisions.collision_length_share, 0.75, 1e-8);
  // The sampled rate converges to the length share as the step shrinks.
  o.sample_step_m = 1e-4;
  EXPECT_NEAR(measure_path(w.map, w.field, p, o).collision_rate, 0.75, 1e-4);
}

TEST(PathMetrics, SegmentAndRunRates) {
  // Staircase through a map where one leg passes through an obstacle.
  const World w = world(5, 5, {{2, 0}});
  // Legs: (0.5,0.5)->(3.5,0.5) hits; ->(3.5,2.5) clear; ->(4.5,2.5) clear; -> (4.5,4.5) clear.
  // The first leg is given as three collinear vertex-to-vertex segments.
  const std::vector<Vec2> p{{0.5, 0.5}, {1.5, 0.5}, {2.5, 0.5}, {3.5, 0.5},
                            {3.5, 2.5}, {4.5, 2.5}, {4.5, 4.5}};
  const CollisionStats c = collision_stats(w.map, w.field, p);
  EXPECT_EQ(c.segments, 6u);
  EXPECT_EQ(c.colliding_segments, 2u);  // (1.5->2.5) and (2.5->3.5)
  EXPECT_DOUBLE_EQ(c.segment_collision_rate, 2.0 / 6.0);
  EXPECT_EQ(c.runs, 4u);
  EXPECT_EQ(c.colliding_runs, 1u);
  EXPECT_DOUBLE_EQ(c.run_collision_rate, 0.25);
  EXPECT_DOUBLE_EQ(segment_collision_rate(w.map, w.field, p), 2.0 / 6.0);
  EXPECT_DOUBLE_EQ(collision_rate(w.map, w.field, p), c.collision_rate);
}

TEST(PathMetrics, OutsideTheMap) {
  const World w = world(3, 3, {});
  const std::vector<Vec2> p{{0.5, 0.5}, {2.5, 0.5}};
  EXPECT_EQ(min_clearance(w.map, w.field, p), kInf);  // no obstacles, edge ignored
  MetricOptions o;
  o.outside = OutsideMap::blocked;
  EXPECT_NEAR(min_clearance(w.map, w.field, p, o), 0.5, 1e-12);
  // Half of this path lies beyond the left edge.
  const std::vector<Vec2> out{{-1.0, 1.5}, {1.0, 1.5}};
  const PathMetrics m = measure_path(w.map, w.field, out, o);
  EXPECT_EQ(m.min_clearance_m, 0.0);
  EXPECT_FALSE(m.collision_free);
  EXPECT_NEAR(m.collisions.collision_length_share, 0.5, 1e-6);
  EXPECT_EQ(m.obstacle_cells_touched, 0u);  // the outside is not a cell
  EXPECT_TRUE(measure_path(w.map, w.field, out).collision_free);
}

TEST(PathMetrics, EmptyOnePointAndRepeatedPoints) {
  const World w = world(3, 3, {{1, 1}});
  const PathMetrics e = measure_path(w.map, w.field, std::vector<Vec2>{});
  EXPECT_EQ(e.vertices, 0u);
  EXPECT_EQ(e.length_m, 0.0);
  EXPECT_EQ(e.min_clearance_m, kInf);
  EXPECT_EQ(e.min_clearance_vertices_m, kInf);
  EXPECT_EQ(e.collision_rate, 0.0);
  EXPECT_EQ(e.collisions.samples, 0u);
  EXPECT_TRUE(e.collision_free);

  const PathMetrics free1 = measure_path(w.map, w.field, std::vector<Vec2>{{0.5, 0.5}});
  EXPECT_NEAR(free1.min_clearance_m, std::sqrt(0.5), 1e-12);
  EXPECT_EQ(free1.min_clearance_m, free1.min_clearance_vertices_m);
  EXPECT_EQ(free1.collisions.samples, 1u);
  EXPECT_EQ(free1.collision_rate, 0.0);
  EXPECT_TRUE(free1.collision_free);

  const std::vector<Vec2> inside{{1.5, 1.5}, {1.5, 1.5}, {1.5, 1.5}};
  const PathMetrics in = measure_path(w.map, w.field, inside);
  EXPECT_EQ(in.vertices, 3u);
  EXPECT_EQ(in.length_m, 0.0);
  EXPECT_EQ(in.min_clearance_m, 0.0);
  EXPECT_EQ(in.collision_rate, 1.0);
  EXPECT_EQ(in.collisions.collision_length_share, 1.0);
  EXPECT_EQ(in.collisions.segments, 0u);
  EXPECT_EQ(in.obstacle_cells_touched, 1u);
  EXPECT_FALSE(in.collision_free);

  // Duplicated vertices change nothing but the vertex count.
  const std::vector<Vec2> p{{0.5, 0.5}, {2.5, 0.5}, {2.5, 2.5}};
  const std::vector<Vec2> pd{{0.5, 0.5}, {0.5, 0.5}, {2.5, 0.5}, {2.5, 0.5}, {2.5, 0.5}, {2.5, 2.5}};
  const PathMetrics a = measure_path(w.map, w.field, p);
  const PathMetrics b = measure_path(w.map, w.field, pd);
  EXPECT_EQ(a.length_m, b.length_m);
  EXPECT_EQ(a.turning_points, b.turning_points);
  EXPECT_EQ(a.max_curvature, b.max_curvature);
  EXPECT_EQ(a.smoothness, b.smoothness);
  EXPECT_EQ(a.max_tangent_jump_rad, b.max_tangent_jump_rad);
  EXPECT_EQ(a.min_clearance_m, b.min_clearance_m);
  EXPECT_EQ(a.collisions.samples, b.collisions.samples);
  EXPECT_EQ(a.collisions.segments, b.collisions.segments);
  EXPECT_EQ(a.corner_touches, b.corner_touches);
}

TEST(PathMetrics, RejectsBadInput) {
  const World w = world(3, 3, {{1, 1}});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Vec2> bad{{0.5, 0.5}, {nan, 0.5}};
  EXPECT_THROW(measure_path(w.map, w.field, bad), InvalidInput);
  EXPECT_THROW(min_clearance(w.map, w.field, bad), InvalidInput);
  EXPECT_THROW(collision_stats(w.map, w.field, bad), InvalidInput);
  const std::vector<Vec2> ok{{0.5, 0.5}, {2.5, 0.5}};
  for (double MetricOptions::*field :
       {&MetricOptions::robot_radius_m, &MetricOptions::sample_step_m, &MetricOptions::turn_threshold_rad,
        &MetricOptions::touch_tol_m, &MetricOptions::duplicate_tol_m, &MetricOptions::corner_margin_m}) {
    for (const double v : {-1.0, nan, std::numeric_limits<double>::infinity()}) {
      MetricOptions o;
      o.*field = v;
      EXPECT_THROW(measure_path(w.map, w.field, ok, o), InvalidInput) << v;
    }
  }
  MetricOptions tiny;
  tiny.sample_step_m = 1e-9;  // 2e9 samples
  EXPECT_THROW(measure_path(w.map, w.field, ok, tiny), InvalidInput);
  // A field of another map.
  const World other = world(4, 3, {});
  EXPECT_THROW(measure_path(w.map, other.field, ok), InvalidInput);
  EXPECT_THROW(measure_path(w.map, DistanceField{}, ok), InvalidInput);
}

// ---------------------------------------------------------------------------
// Brute-force cross-checks on seeded random maps and polylines.
// ---------------------------------------------------------------------------

TEST(PathMetricsCrossCheck, ClearanceAndCollisionsOnRandomPolylines) {
  Rng rng(20250612);
  int cases = 0, with_collisions = 0, corner_cases = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int wd = static_cast<int>(rng.uniform_int(3, 16));
    const int ht = static_cast<int>(rng.uniform_int(3, 16));
    const double res = std::array<double, 3>{1.0, 0.5, 0.15}[rng.uniform_int(0, 2)];
    const Vec2 org{rng.uniform(-3, 3), rng.uniform(-3, 3)};
    const GridMap map = brute::random_map(rng, wd, ht, rng.uniform(0.0, 0.3), res, org);
    const DistanceField field = DistanceField::compute(map);
    const auto sq = obstacle_squares(map);
    // Vertices: anywhere, or snapped to cell corners or cell centres (grid-like
    // paths that graze corners and run along edges exactly).
    const int snap = static_cast<int>(rng.uniform_int(0, 2));
    std::vector<Vec2> p;
    const int n = static_cast<int>(rng.uniform_int(1, 7));
    for (int i = 0; i < n; ++i) {
      Vec2 v{rng.uniform(0, wd * res), rng.uniform(0, ht * res)};
      if (snap == 1) v = {std::round(v.x / res) * res, std::round(v.y / res) * res};
      if (snap == 2) v = {(std::floor(v.x / res) + 0.5) * res, (std::floor(v.y / res) + 0.5) * res};
      p.push_back(org + v);
      if (rng.bernoulli(0.1)) p.push_back(p.back());
    }
    MetricOptions o;
    o.robot_radius_m = rng.bernoulli(0.4) ? 0.0 : rng.uniform(0.0, 0.6) * res;
    const bool edge_blocks = rng.bernoulli(0.25);
    if (edge_blocks) o.outside = OutsideMap::blocked;
    const double rho = o.robot_radius_m + o.touch_tol_m;
    const PathMetrics m = measure_path(map, field, p, o);
    ++cases;
    // With a blocked outside, the map edge is an obstacle too: the distance to the
    // complement of the (convex) map rectangle; for a segment, the smaller at its ends.
    const Vec2 rlo = org, rhi = org + Vec2{wd * res, ht * res};
    const auto edge_dist = [&](Vec2 v) {
      if (!edge_blocks) return kInf;
      return std::max(0.0, std::min({v.x - rlo.x, rhi.x - v.x, v.y - rlo.y, rhi.y - v.y}));
    };
    const auto point_d = [&](Vec2 v) { return std::min(brute::point_clearance(sq, v), edge_dist(v)); };
    const auto seg_d = [&](Vec2 a, Vec2 b) {
      return std::min({brute::segment_clearance(sq, a, b), edge_dist(a), edge_dist(b)});
    };
    const bool no_obstacle = sq.empty() && !edge_blocks;

    // 1. Exact min clearance == brute force over all squares (a different formulation).
    double exact = kInf;
    if (p.size() == 1) exact = point_d(p[0]);
    for (std::size_t i = 0; i + 1 < p.size(); ++i) exact = std::min(exact, seg_d(p[i], p[i + 1]));
    if (no_obstacle) {
      EXPECT_EQ(m.min_clearance_m, kInf);
    } else {
      ASSERT_NEAR(m.min_clearance_m + o.robot_radius_m, exact, 1e-9) << trial;
    }
    double exact_v = kInf;
    for (const Vec2 v : p) exact_v = std::min(exact_v, point_d(v));
    if (!no_obstacle) {
      ASSERT_NEAR(m.min_clearance_vertices_m + o.robot_radius_m, exact_v, 1e-9);
    }
    EXPECT_LE(m.min_clearance_m, m.min_clearance_vertices_m + 1e-12);

    // 2. Dense sampling gives an upper bound within the sampling error (h/2: the
    //    distance is 1-Lipschitz along the path).
    const double h = res / 50.0;
    const auto dense = brute::reference_samples(p, h);
    double upper = kInf;
    std::size_t dense_hits = 0, transitions = 0;
    bool prev_hit = false;
    for (std::size_t k = 0; k < dense.size(); ++k) {
      const double d = point_d(dense[k]);
      upper = std::min(upper, d);
      const bool hit = d <= rho;
      dense_hits += hit ? 1 : 0;
      if (k > 0 && hit != prev_hit) ++transitions;
      prev_hit = hit;
    }
    if (!no_obstacle) {
      ASSERT_LE(exact, upper + 1e-12);
      ASSERT_LE(upper - exact, h / 2 + 1e-9) << trial;
    }

    // 3. Sampled collision rate == the same samples checked by brute force.
    const auto samples = brute::reference_samples(p, effective_sample_step(map, o));
    std::size_t hits = 0;
    for (const Vec2 s : samples) hits += point_d(s) <= rho ? 1 : 0;
    ASSERT_EQ(m.collisions.samples, samples.size());
    ASSERT_EQ(m.collisions.colliding_samples, hits) << trial;

    // 4. The exact colliding length agrees with the dense sampled share within
    //    one sample step per boundary crossing.
    const double L = m.length_m;
    if (L > 0) {
      const double dense_len = static_cast<double>(dense_hits) / static_cast<double>(dense.size()) * L;
      ASSERT_NEAR(m.collisions.colliding_length_m, dense_len, h * static_cast<double>(transitions + 2) + 1e-9)
          << trial;
    }

    // 5. Segments and touched cells by brute force.
    const auto q = remove_consecutive_duplicates(p);
    std::size_t seg_hits = 0;
    std::set<std::pair<int, int>> touched, footprint;
    const double tol = o.touch_tol_m;
    for (std::size_t i = 0; i + 1 < q.size(); ++i) {
      seg_hits += seg_d(q[i], q[i + 1]) <= rho ? 1 : 0;
      for (const auto& s : sq) {
        const double d = brute::segment_square(q[i], q[i + 1], s);
        if (d <= tol) touched.insert({s.cell.x, s.cell.y});
        if (d <= rho) footprint.insert({s.cell.x, s.cell.y});
      }
    }
    if (q.size() == 1)
      for (const auto& s : sq) {
        const double d = brute::point_square(q[0], s);
        if (d <= tol) touched.insert({s.cell.x, s.cell.y});
        if (d <= rho) footprint.insert({s.cell.x, s.cell.y});
      }
    ASSERT_EQ(m.collisions.segments, q.size() - 1);
    ASSERT_EQ(m.collisions.colliding_segments, seg_hits);
    // Straight runs: split at the vertices turning by more than the threshold.
    std::size_t runs = q.size() > 1 ? 1 : 0, run_hits = 0;
    bool run_hit = false;
    for (std::size_t i = 0; i + 1 < q.size(); ++i) {
      if (i > 0) {
        const Vec2 u = q[i] - q[i - 1], v = q[i + 1] - q[i];
        if (std::atan2(std::abs(cross(u, v)), dot(u, v)) > o.turn_threshold_rad) {
          run_hits += run_hit ? 1 : 0;
          run_hit = false;
          ++runs;
        }
      }
      run_hit = run_hit || seg_d(q[i], q[i + 1]) <= rho;
    }
    run_hits += run_hit ? 1 : 0;
    ASSERT_EQ(m.collisions.runs, runs);
    ASSERT_EQ(m.collisions.colliding_runs, run_hits);
    // The straight runs are the turning vertices + 1; turning_points counts turns
    // (count_turns), at most one per turning vertex.
    const int turning_vertices = turning_points(q, o.turn_threshold_rad, 0.0);
    ASSERT_EQ(turning_vertices + (q.size() > 1 ? 1 : 0), static_cast<int>(runs));
    ASSERT_EQ(m.turning_points, count_turns(q, o.min_turn_rad, o.corner_rad, o.turn_threshold_rad, 0.0));
    ASSERT_LE(m.turning_points, turning_vertices);
    ASSERT_EQ(m.obstacle_cells_touched, touched.size()) << trial;
    ASSERT_EQ(m.collisions.footprint_cells_touched, footprint.size()) << trial;
    // Corner touch by its definition: no path point within tol of the square
    // without its delta-corner zones (the two slabs).
    std::size_t corners = 0;
    const double delta = o.corner_margin_m;
    for (const auto& s : sq) {
      if (!touched.count({s.cell.x, s.cell.y})) continue;
      const brute::Square sx{{s.lo.x + delta, s.lo.y}, {s.hi.x - delta, s.hi.y}, s.cell};
      const brute::Square sy{{s.lo.x, s.lo.y + delta}, {s.hi.x, s.hi.y - delta}, s.cell};
      bool edge = false;
      if (q.size() == 1) edge = brute::point_square(q[0], sx) <= tol || brute::point_square(q[0], sy) <= tol;
      for (std::size_t i = 0; i + 1 < q.size(); ++i)
        edge = edge || brute::segment_square(q[i], q[i + 1], sx) <= tol ||
               brute::segment_square(q[i], q[i + 1], sy) <= tol;
      corners += edge ? 0 : 1;
    }
    ASSERT_EQ(m.corner_touches, corners) << trial;
    corner_cases += corners > 0 ? 1 : 0;

    // 6. Invariants between the figures.
    const bool any = !no_obstacle && exact <= rho;
    ASSERT_EQ(m.collision_free, !any);
    if (m.collisions.colliding_samples > 0 || m.collisions.colliding_length_m > 0) {
      ASSERT_FALSE(m.collision_free);
    }
    ASSERT_GE(m.collision_rate, 0.0);
    ASSERT_LE(m.collision_rate, 1.0);
    ASSERT_LE(m.collisions.collision_length_share, 1.0 + 1e-12);
    with_collisions += any ? 1 : 0;
  }
  EXPECT_GT(with_collisions, cases / 5);  // the check exercised collisions
  EXPECT_LT(with_collisions, cases);      // and collision-free paths
  EXPECT_GT(corner_cases, 10);            // and corner touches
}

TEST(PathMetricsCrossCheck, CornerTouchesOfRandomGridWalks) {
  // 8-connected walks through cell centres: a cell is entered (edge touch) when a
  // walk vertex lies in it; a diagonal move from c to c + (dx, dy) grazes exactly
  // the corners of c + (dx, 0) and c + (0, dy); nothing else is within 1e-9.
  Rng rng(99);
  int total_corner = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int n = static_cast<int>(rng.uniform_int(4, 14));
    const double res = rng.bernoulli(0.5) ? 1.0 : 0.15;
    const GridMap map = brute::random_map(rng, n, n, rng.uniform(0.1, 0.5), res, {0.0, 0.0});
    const DistanceField field = DistanceField::compute(map);
    std::vector<Cell> walk{{static_cast<int>(rng.uniform_int(0, n - 1)), static_cast<int>(rng.uniform_int(0, n - 1))}};
    const int steps = static_cast<int>(rng.uniform_int(1, 20));
    for (int s = 0; s < steps; ++s) {
      Cell c = walk.back();
      for (int tries = 0; tries < 20; ++tries) {
        const int dx = static_cast<int>(rng.uniform_int(-1, 1)), dy = static_cast<int>(rng.uniform_int(-1, 1));
        const Cell nx{c.x + dx, c.y + dy};
        if ((dx != 0 || dy != 0) && map.in_bounds(nx)) {
          c = nx;
          break;
        }
      }
      if (!(c == walk.back())) walk.push_back(c);
    }
    std::vector<Vec2> path;
    for (const Cell c : walk) path.push_back(map.cell_center(c));
    std::set<std::pair<int, int>> entered, grazed;
    for (const Cell c : walk)
      if (map.blocked(c)) entered.insert({c.x, c.y});
    for (std::size_t i = 0; i + 1 < walk.size(); ++i) {
      const int dx = walk[i + 1].x - walk[i].x, dy = walk[i + 1].y - walk[i].y;
      if (dx != 0 && dy != 0) {
        for (const Cell c : {Cell{walk[i].x + dx, walk[i].y}, Cell{walk[i].x, walk[i].y + dy}})
          if (map.blocked(c)) grazed.insert({c.x, c.y});
      }
    }
    std::set<std::pair<int, int>> all = entered;
    all.insert(grazed.begin(), grazed.end());
    std::size_t corner_only = 0;
    for (const auto& c : grazed) corner_only += entered.count(c) ? 0 : 1;
    const PathMetrics m = measure_path(map, field, path);
    ASSERT_EQ(m.obstacle_cells_touched, all.size()) << trial;
    ASSERT_EQ(m.corner_touches, corner_only) << trial;
    ASSERT_EQ(m.collision_free, all.empty());
    total_corner += static_cast<int>(corner_only);
  }
  EXPECT_GT(total_corner, 20);  // the walks did graze corners
}
