#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "chargenav/core/error.hpp"
#include "chargenav/core/random.hpp"
#include "chargenav/perception/ray_cast.hpp"
#include "chargenav/perception/scan_matcher.hpp"
#include "scan_test_util.hpp"

namespace chargenav {
namespace {

/// A 10 x 8 m room of 0.05 m cells: the map's edge is its wall, with two boxes and a
/// pillar inside (enough structure to fix x, y and the heading).
GridMap room() {
  GridMap m(200, 160, 0.05);
  auto box = [&](int x0, int y0, int x1, int y1) {
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) m.set_blocked(Cell{x, y});
  };
  box(40, 40, 59, 59);
  box(130, 100, 149, 109);
  box(100, 20, 103, 23);
  return m;
}

LaserScan scan_of(const GridMap& world, const Pose2& pose, Rng* noise = nullptr, double sigma = 0.0) {
  return test::grid_scan(world, pose, 0.0, noise, sigma);
}

void expect_same(const Pose2& a, const Pose2& b) {
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.theta, b.theta);
}

ScanMatchOptions exact() {
  ScanMatchOptions o;
  o.beam_stride = 1;
  o.iterations = 20;
  return o;
}

TEST(ScanMatcher, DistanceIsTheFieldBetweenCellCentres) {
  const GridMap m = room();
  const ScanMatcher sm(m);
  // At a cell centre the value is the field's: the distance to the nearest obstacle square.
  const Vec2 c = m.cell_center(Cell{70, 50});  // 10 cells right of the first box (edge at x = 3.0 m)
  Vec2 g;
  EXPECT_NEAR(sm.distance(c, &g), c.x - 3.0, 1e-9);
  EXPECT_NEAR(g.x, 1.0, 1e-9);  // away from the box along +x
  EXPECT_NEAR(g.y, 0.0, 1e-9);
  // Signed: 0 on the box's edge (x = 3.0 m), negative inside it.
  EXPECT_NEAR(sm.distance(Vec2{3.0, c.y}), 0.0, 1e-9);
  EXPECT_NEAR(sm.distance(m.cell_center(Cell{57, 50})), -(3.0 - m.cell_center(Cell{57, 50}).x), 1e-9);
  // The map's edge counts as a wall.
  EXPECT_NEAR(sm.distance(m.cell_center(Cell{5, 80})), 5 * 0.05 + 0.025, 1e-9);
  // Off the map: no value.
  EXPECT_FALSE(std::isfinite(sm.distance(Vec2{-1.0, 2.0})));
}

TEST(ScanMatcher, FindsTheTruePoseFromOffsetGuesses) {
  const GridMap m = room();
  ScanMatcher sm(m);
  Rng rng(7);
  const ScanMatchOptions o = exact();
  int tried = 0;
  for (int k = 0; k < 100; ++k) {
    const Pose2 truth{rng.uniform(1.5, 8.5), rng.uniform(1.2, 6.8), rng.uniform(-3.1, 3.1)};
    if (m.blocked_world(truth.position()) || cast_ray_grid(m, truth.position(), Vec2{1, 0}, 0.5) < 0.5) continue;
    const LaserScan s = scan_of(m, truth, &rng, 0.01);
    const Pose2 guess{truth.x + rng.uniform(-0.15, 0.15), truth.y + rng.uniform(-0.15, 0.15),
                      truth.theta + rng.uniform(-0.05, 0.05)};
    const ScanMatch r = sm.match(s, guess, o);
    ASSERT_TRUE(r.ok) << "draw " << k;
    ++tried;
    const double before = distance(guess.position(), truth.position());
    const double after = distance(r.pose.position(), truth.position());
    // NB: the priors pull toward the guess; the error shrinks to a few centimetres.
    EXPECT_LT(after, 0.04) << "draw " << k << " (guess " << before << " m off)";
    EXPECT_LT(std::abs(wrap_angle(r.pose.theta - truth.theta)), 0.01) << "draw " << k;
    EXPECT_LT(after, before) << "draw " << k;
  }
  EXPECT_GT(tried, 60);
}

TEST(ScanMatcher, ADirectionNoWallConstrainsStaysAtTheGuess) {
  // A long corridor 1 m wide, its ends out of range: y and the heading are fixed by the
  // walls, x only by the priors.
  GridMap m(800, 60, 0.05);
  for (int x = 0; x < 800; ++x)
    for (int y = 0; y < 60; ++y)
      if (y < 20 || y >= 40) m.set_blocked(Cell{x, y});
  ScanMatcher sm(m);
  const Pose2 truth{20.0, 1.5, 0.0};
  const LaserScan s = scan_of(m, truth);
  const Pose2 guess{20.2, 1.62, 0.02};
  const ScanMatch r = sm.match(s, guess, exact());
  ASSERT_TRUE(r.ok);
  EXPECT_NEAR(r.pose.y, truth.y, 0.01);
  EXPECT_NEAR(r.pose.theta, truth.theta, 0.005);
  EXPECT_NEAR(r.pose.x, guess.x, 1e-3);  // nothing says where along it the robot is
}

TEST(ScanMatcher, ReturnsOfObjectsNotInTheMapAreLeftOut) {
  const GridMap m = room();
  GridMap world = m;  // a 0.6 m crate and a person-sized post the map does not have
  for (int y = 70; y < 82; ++y)
    for (int x = 120; x < 132; ++x) world.set_blocked(Cell{x, y});
  for (int y = 30; y < 36; ++y)
    for (int x = 150; x < 156; ++x) world.set_blocked(Cell{x, y});
  ScanMatcher sm(m);
  const Pose2 truth{5.0, 3.5, 0.3};
  const LaserScan s = scan_of(world, truth);
  const Pose2 guess{5.1, 3.4, 0.33};
  const ScanMatch r = sm.match(s, guess, exact());
  ASSERT_TRUE(r.ok);
  EXPECT_LT(distance(r.pose.position(), truth.position()), 0.03);
  EXPECT_LT(std::abs(r.pose.theta - truth.theta), 0.01);
}

TEST(ScanMatcher, ExclusionDiscsAndTooFewReturnsAndBounds) {
  const GridMap m = room();
  ScanMatcher sm(m);
  const Pose2 truth{5.0, 3.5, 0.0};
  const LaserScan s = scan_of(m, truth);
  ScanMatchOptions o = exact();
  // Every return excluded: no match, the guess is kept.
  const Pose2 guess{5.05, 3.45, 0.0};
  const ExclusionDisc all{guess.position(), 20.0};
  ScanMatch r = sm.match(s, guess, o, nullptr, std::span<const ExclusionDisc>(&all, 1));
  EXPECT_FALSE(r.ok);
  expect_same(r.pose, guess);
  // Too few returns for min_inliers.
  o.min_inliers = 1000;
  r = sm.match(s, guess, o);
  EXPECT_FALSE(r.ok);
  expect_same(r.pose, guess);
  // A correction beyond max_correction_m is refused.
  o = exact();
  o.max_correction_m = 0.01;
  r = sm.match(s, guess, o);
  EXPECT_FALSE(r.ok);
  expect_same(r.pose, guess);
  // An anchor far from the guess pulls the match toward it (the weak prior).
  o = exact();
  const Pose2 anchor{5.5, 3.5, 0.0};
  const ScanMatch free_match = sm.match(s, guess, o);
  const ScanMatch anchored = sm.match(s, guess, o, &anchor);
  ASSERT_TRUE(free_match.ok && anchored.ok);
  EXPECT_GT(anchored.pose.x, free_match.pose.x);
}

TEST(ScanMatcher, BadOptionsNameTheField) {
  ScanMatchOptions o;
  o.inlier_m = 0.0;
  try {
    o.validate();
    FAIL() << "no error";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("localisation.inlier_m"), std::string::npos) << e.what();
  }
  o = ScanMatchOptions{};
  o.gain = 1.5;
  EXPECT_THROW(o.validate(), InvalidInput);
  o = ScanMatchOptions{};
  o.min_inliers = 2;
  EXPECT_THROW(o.validate(), InvalidInput);
  EXPECT_NO_THROW(ScanMatchOptions{}.validate());
}

}  // namespace
}  // namespace chargenav
