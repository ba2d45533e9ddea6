// The fused planner's pieces: key points (the documented rule as invariants),
// inflation, and the global plan's drivability.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "chargenav/core/error.hpp"
#include "chargenav/core/random.hpp"
#include "chargenav/grid/clearance.hpp"
#include "chargenav/fusion/fusion.hpp"
#include "sim_test_util.hpp"

namespace chargenav {
namespace {

double angle_between(Vec2 a, Vec2 b) { return std::atan2(std::abs(cross(a, b)), dot(a, b)); }
Vec2 unit(Vec2 v) { return v / norm(v); }

TEST(KeyPoints, CornersOfAGridPathAndTheGoal) {
  const std::vector<Vec2> path{{0, 0}, {1, 0}, {2, 0}, {3, 1}, {4, 2}, {4, 3}, {4, 4}};
  KeyPointOptions o;
  o.turn_deg = 30.0;
  o.spacing_m = 0.0;
  const auto k = extract_key_points(path, o);
  // 45 deg at (2,0) and at (4,2); the goal.
  ASSERT_EQ(k.size(), 3u);
  EXPECT_EQ(k[0].index, 2u);
  EXPECT_EQ(k[1].index, 4u);
  EXPECT_EQ(k[2].index, 6u);
  EXPECT_NEAR(k[2].s, 4.0 + 2 * std::numbers::sqrt2, 1e-12);
  o.turn_deg = 50.0;  // no single corner turns that much, but the second one has turned 90 since the start
  const auto k2 = extract_key_points(path, o);
  ASSERT_EQ(k2.size(), 2u);
  EXPECT_EQ(k2[0].index, 4u);
}

TEST(KeyPoints, RuleHoldsOnRandomPaths) {
  Rng rng(41);
  for (int c = 0; c < 300; ++c) {
    std::vector<Vec2> path{{0, 0}};
    double th = rng.uniform(-3, 3);
    const int n = static_cast<int>(rng.uniform_int(2, 200));
    for (int i = 0; i < n; ++i) {
      th += rng.uniform(-0.4, 0.4);
      path.push_back(path.back() + Vec2{std::cos(th), std::sin(th)} * rng.uniform(0.01, 0.5));
    }
    KeyPointOptions o;
    o.turn_deg = rng.uniform(5, 90);
    o.spacing_m = rng.bernoulli(0.5) ? rng.uniform(0.3, 3.0) : 0.0;
    const auto k = extract_key_points(path, o);
    ASSERT_FALSE(k.empty());
    EXPECT_EQ(k.back().index, path.size() - 1);
    const double turn = o.turn_deg * std::numbers::pi / 180.0;
    // Between key points (from the start, leaving direction d_i):
    // (a) every vertex's leaving direction is within turn of the last key's;
    // (b) no arc stretch reaches spacing without a key point;
    // (c) each key point fires by (a) or (b).
    std::size_t last = 0, ki = 0;
    double s = 0.0, last_s = 0.0;
    Vec2 last_dir = unit(path[1] - path[0]);
    for (std::size_t i = 1; i + 1 < path.size(); ++i) {
      s += distance(path[i - 1], path[i]);
      const Vec2 d = unit(path[i + 1] - path[i]);
      const bool is_key = ki + 1 < k.size() && k[ki].index == i;
      const bool by_turn = angle_between(last_dir, d) > turn;
      const bool by_spacing = o.spacing_m > 0 && s - last_s >= o.spacing_m;
      ASSERT_EQ(is_key, by_turn || by_spacing) << "case " << c << " vertex " << i;
      if (is_key) {
        EXPECT_NEAR(k[ki].s, s, 1e-9);
        last = i;
        last_dir = d;
        last_s = s;
        ++ki;
      }
    }
    (void)last;
    EXPECT_EQ(ki + 1, k.size());
  }
}

TEST(Inflation, BlocksExactlyTheCellsCloserThanTheRadius) {
  Rng rng(42);
  for (int m = 0; m < 6; ++m) {
    const GridMap map = test::random_map(rng, 30, 25, 0.2, 0.08);
    const DistanceField f = DistanceField::compute(map);
    const double r = rng.uniform(0.1, 0.6);
    const GridMap inf = inflate_map(map, f, r);
    const ClearanceQuery q(map, f, OutsideMap::blocked);
    for (int y = 0; y < 25; ++y)
      for (int x = 0; x < 30; ++x) {
        const Cell c{x, y};
        if (map.blocked(c)) {
          EXPECT_TRUE(inf.blocked(c));
          continue;
        }
        // The exact clearance of the centre, the map edge included.
        EXPECT_EQ(inf.blocked(c), q.point(map.cell_center(c)) < r) << x << "," << y;
      }
    // Carving frees known-free cells around the kept points only.
    const Vec2 keep{3.0, 2.5};
    const GridMap carved = inflate_map(map, f, r, std::span<const Vec2>(&keep, 1), 0.5);
    for (int y = 0; y < 25; ++y)
      for (int x = 0; x < 30; ++x) {
        const Cell c{x, y};
        const bool near = distance(map.cell_center(c), keep) <= 0.5;
        if (map.blocked(c)) EXPECT_TRUE(carved.blocked(c));
        else if (near) EXPECT_FALSE(carved.blocked(c));
        else EXPECT_EQ(carved.blocked(c), inf.blocked(c));
      }
  }
}

TEST(GlobalPlan, PathIsDrivableAndEndsExactly) {
  Rng rng(43);
  RobotModel robot = default_mecanum_robot();
  robot.footprint.shape = FootprintShape::circle;
  robot.footprint.radius_m = 0.3;
  int found = 0;
  for (const Preset p : {Preset::traditional, Preset::improved}) {
    const FusionOptions o = fusion_preset(p);
    for (int m = 0; m < 10; ++m) {
      const GridMap map = test::random_map(rng, 40, 40, 0.25, 0.06);
      const DistanceField f = DistanceField::compute(map);
      const Vec2 a{1.1, 1.2}, b{8.9, 8.7};
      if (map.blocked_world(a) || map.blocked_world(b)) continue;
      const GlobalPlan gp = plan_global(map, f, a, b, robot, o);
      if (!gp.found) continue;
      ++found;
      EXPECT_EQ(gp.path.front(), a);
      EXPECT_EQ(gp.path.back(), b);
      EXPECT_EQ(gp.key_points.back().point, b);
      EXPECT_EQ(gp.smoothed, p == Preset::improved && gp.smooth_status != SmoothStatus::fallback_input);
      // Every raw vertex but the endpoints' escape zones (EndpointPolicy::escape: radius
      // + 2 cells) keeps the inflation radius actually used.
      const ClearanceQuery q(map, f, OutsideMap::blocked);
      const double zone = gp.inflation_m + 2 * 0.25 + 0.25 * std::sqrt(0.5) + 1e-9;  // + half a cell diagonal
      for (std::size_t i = 0; i < gp.raw.size(); ++i) {
        const Vec2 v = gp.raw[i];
        if (distance(v, a) <= zone || distance(v, b) <= zone) continue;
        EXPECT_GE(q.point(v) + 1e-9, gp.inflation_m) << "vertex " << i;
      }
    }
  }
  EXPECT_GT(found, 5);
}

TEST(GlobalPlan, FallbackLadderThroughANarrowPassage) {
  // A wall with a 2-cell gap (0.5 m) that a 0.3 m robot cannot pass when inflated by
  // 0.35 m: the ladder falls back to half the radius.
  GridMap map(40, 20, 0.25);
  for (int y = 0; y < 20; ++y)
    if (y != 9 && y != 10) map.set_blocked(Cell{20, y}, true);
  const DistanceField f = DistanceField::compute(map);
  RobotModel robot = default_mecanum_robot();
  robot.footprint.shape = FootprintShape::circle;
  robot.footprint.radius_m = 0.3;
  FusionOptions o = fusion_preset(Preset::traditional);
  const GlobalPlan gp = plan_global(map, f, {1.0, 2.5}, {9.0, 2.5}, robot, o);
  ASSERT_TRUE(gp.found) << gp.message;
  EXPECT_LT(gp.inflation_m, inflation_radius(robot, o.inflation));
  o.inflation.fallback = false;
  EXPECT_FALSE(plan_global(map, f, {1.0, 2.5}, {9.0, 2.5}, robot, o).found);
}

TEST(Fusion, PresetsAndValidation) {
  const FusionOptions t = fusion_preset(Preset::traditional, 0.2);
  const FusionOptions i = fusion_preset(Preset::improved, 0.2);
  EXPECT_EQ(t.search.planner, PlannerKind::traditional);
  EXPECT_FALSE(t.smoothing);
  EXPECT_FALSE(t.dwa.guidance.enabled);
  EXPECT_EQ(i.search.planner, PlannerKind::improved);
  EXPECT_TRUE(i.smoothing);
  EXPECT_TRUE(i.dwa.guidance.enabled && i.dwa.dynamic_heading.enabled && i.dwa.predict_moving);
  EXPECT_EQ(t.dwa.control_period_s, 0.2);
  FusionOptions bad = i;
  bad.key_points.turn_deg = 0.0;
  EXPECT_THROW(bad.validate(), InvalidInput);
  bad = i;
  bad.replan.no_progress_s = -1.0;
  EXPECT_THROW(bad.validate(), InvalidInput);
  EXPECT_EQ(parse_preset("traditional"), Preset::traditional);
  EXPECT_THROW(parse_preset("fast"), InvalidInput);
}

}  // namespace
}  // namespace chargenav
