// Geometry-only path metrics: hand-computed answers, convergence on curves with
// known curvature, OMPL's smoothness formula, resampling invariants, edge cases.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "brute_force.hpp"
#include "chargenav/core/error.hpp"
#include "chargenav/core/random.hpp"
#include "chargenav/metrics/polyline.hpp"

using namespace chargenav;
using std::numbers::pi;

namespace {

std::vector<Vec2> circle(double r, int n, Rng* jitter = nullptr, Vec2 c = {1.0, -2.0}) {
  std::vector<Vec2> p;
  for (int i = 0; i < n; ++i) {
    double t = 2.0 * pi * i / n;
    if (jitter) t += (jitter->uniform() - 0.5) * (pi / n);  // non-uniform spacing
    p.push_back(c + Vec2{r * std::cos(t), r * std::sin(t)});
  }
  return p;
}

std::vector<Vec2> ellipse(double a, double b, int n) {
  std::vector<Vec2> p;
  for (int i = 0; i <= n; ++i) {
    const double t = -pi / 2 + pi * i / n;  // right half, through t = 0 (max curvature a/b^2)
    p.push_back({a * std::cos(t), b * std::sin(t)});
  }
  return p;
}

}  // namespace

TEST(Polyline, StraightPath) {
  const std::vector<Vec2> p{{0, 0}, {1, 1}, {2, 2}, {3.5, 3.5}};
  EXPECT_NEAR(path_length(p), 3.5 * std::sqrt(2.0), 1e-12);
  EXPECT_EQ(turning_points(p), 0);
  EXPECT_NEAR(max_curvature(p), 0.0, 1e-12);
  EXPECT_NEAR(ompl_smoothness(p), 0.0, 1e-12);
  EXPECT_NEAR(max_tangent_jump(p), 0.0, 1e-12);
}

TEST(Polyline, LShape) {
  const std::vector<Vec2> p{{0, 0}, {1, 0}, {1, 1}};
  EXPECT_DOUBLE_EQ(path_length(p), 2.0);
  EXPECT_EQ(turning_points(p), 1);
  // Menger: 4 * (1/2) / (1 * 1 * sqrt 2) = sqrt 2.
  EXPECT_NEAR(max_curvature(p), std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(max_curvature(p, CurvatureFormula::bench_mr_equal_arms), std::sqrt(2.0), 1e-12);
  // OMPL: a = b = 1, c = sqrt 2, cos = 0, angle = pi/2, k = 2 (pi/2) / 2.
  EXPECT_NEAR(ompl_smoothness(p), pi * pi / 4.0, 1e-12);
  EXPECT_NEAR(max_tangent_jump(p), pi / 2.0, 1e-12);
}

TEST(Polyline, OmplSmoothnessByHand) {
  // Unequal arms: a = 1, b = 2, turn pi/2: k = 2 (pi/2) / 3 = pi/3.
  const std::vector<Vec2> p1{{0, 0}, {1, 0}, {1, 2}};
  EXPECT_NEAR(ompl_smoothness(p1), pi * pi / 9.0, 1e-12);
  // Two 45-degree turns with arms 2, sqrt 2, 2: both k = 2 (pi/4) / (2 + sqrt 2).
  const std::vector<Vec2> p2{{0, 0}, {2, 0}, {3, 1}, {3, 3}};
  const double k = 2.0 * (pi / 4.0) / (2.0 + std::sqrt(2.0));
  EXPECT_NEAR(ompl_smoothness(p2), 2.0 * k * k, 1e-12);
  // Menger at (2,0): a=(0,0), b=(2,0), c=(3,1): 2*|cross((2,0),(3,1))| / (2 * sqrt2 * sqrt10).
  EXPECT_NEAR(vertex_curvatures(p2)[0], 2.0 * 2.0 / (2.0 * std::sqrt(2.0) * std::sqrt(10.0)), 1e-12);
}

TEST(Polyline, OmplSmoothnessQuirksAreKept) {
  // OMPL skips a vertex next to a zero-length segment and an exact reversal
  // (cos == 1); ompl_smoothness() reproduces that on the raw vertices.
  const std::vector<Vec2> dup{{0, 0}, {1, 0}, {1, 0}, {1, 1}};
  EXPECT_EQ(ompl_smoothness(dup), 0.0);
  EXPECT_NEAR(ompl_smoothness(remove_consecutive_duplicates(dup)), pi * pi / 4.0, 1e-12);
  const std::vector<Vec2> back{{0, 0}, {2, 0}, {1, 0}};
  EXPECT_EQ(ompl_smoothness(back), 0.0);
  EXPECT_NEAR(max_tangent_jump(back), pi, 1e-12);  // the cusp shows here instead
  EXPECT_EQ(turning_points(back), 1);
}

TEST(Polyline, TurningPointsIgnoreRepeatsAndZeroSegments) {
  const std::vector<Vec2> collinear{{0, 0}, {1, 0}, {2, 0}, {2, 0}, {3, 0}};
  EXPECT_EQ(turning_points(collinear), 0);
  EXPECT_EQ(max_tangent_jump(collinear), 0.0);
  const std::vector<Vec2> hidden{{0, 0}, {1, 0}, {1, 0}, {1, 0}, {1, 1}};
  EXPECT_EQ(turning_points(hidden), 1);  // a repeated vertex does not hide the turn
  EXPECT_NEAR(max_curvature(hidden), std::sqrt(2.0), 1e-12);
  // The threshold: a bend of 1e-7 rad is below 1e-6 rad, 1e-5 rad is above.
  const auto bend = [](double ang) {
    return std::vector<Vec2>{{0, 0}, {1, 0}, {1 + std::cos(ang), std::sin(ang)}};
  };
  EXPECT_EQ(turning_points(bend(1e-7)), 0);
  EXPECT_EQ(turning_points(bend(1e-5)), 1);
  EXPECT_EQ(turning_points(bend(0.3), 0.4), 0);
  EXPECT_EQ(turning_points(bend(0.5), 0.4), 1);
  // A grid staircase: every vertex turns.
  const std::vector<Vec2> stairs{{0, 0}, {1, 0}, {1, 1}, {2, 1}, {2, 2}};
  EXPECT_EQ(turning_points(stairs), 3);
}

TEST(Polyline, CurvatureOfSampledCircleIsOneOverRadius) {
  // Any three points of a circle have that circle as circumcircle, so the Menger
  // curvature is 1/R at every vertex, even with non-uniform spacing.
  Rng rng(7);
  for (const double r : {0.3, 1.0, 2.5, 40.0}) {
    for (const int n : {12, 100, 1000}) {
      const auto p = circle(r, n, &rng);
      for (const double k : vertex_curvatures(p)) ASSERT_NEAR(k * r, 1.0, 1e-6) << r << " " << n;
      EXPECT_NEAR(max_curvature(p) * r, 1.0, 1e-6);
      // The turn at each vertex of a uniform n-gon is 2 pi / n.
      EXPECT_NEAR(max_tangent_jump(circle(r, n)), 2.0 * pi / n, 1e-9);
    }
  }
  // Bench-MR's equal-arms variant moves the points off the circle when the spacing
  // is uneven; it converges to 1/R as the sampling gets denser.
  double prev_err = std::numeric_limits<double>::infinity();
  for (const int n : {50, 500, 5000}) {
    Rng jr(11);
    const double err = std::abs(max_curvature(circle(2.0, n, &jr), CurvatureFormula::bench_mr_equal_arms) * 2.0 - 1.0);
    EXPECT_LT(err, prev_err);
    prev_err = err;
  }
  EXPECT_LT(prev_err, 1e-3);
}

TEST(Polyline, CurvatureConvergesOnEllipse) {
  // x = a cos t, y = b sin t: kappa(t) = a b / (a^2 sin^2 t + b^2 cos^2 t)^{3/2}; max a/b^2 at t = 0.
  const double a = 3.0, b = 1.0;
  double prev = std::numeric_limits<double>::infinity();
  for (const int n : {40, 400, 4000}) {
    const double err = std::abs(max_curvature(ellipse(a, b, n)) - a / (b * b));
    EXPECT_LT(err, prev) << n;
    prev = err;
  }
  EXPECT_LT(prev, 1e-3);
  // Every vertex, not only the max.
  const auto p = ellipse(a, b, 4000);
  const auto k = vertex_curvatures(p);
  for (std::size_t i = 0; i < k.size(); ++i) {
    const double t = -pi / 2 + pi * static_cast<double>(i + 1) / 4000;
    const double s = std::sin(t), c = std::cos(t);
    const double exact = a * b / std::pow(a * a * s * s + b * b * c * c, 1.5);
    ASSERT_NEAR(k[i], exact, 1e-3 * exact) << i;
  }
}

TEST(Polyline, CurvatureOfBackStepIsSkipped) {
  const std::vector<Vec2> p{{0, 0}, {1, 0}, {0, 0}};
  EXPECT_EQ(max_curvature(p), 0.0);
  EXPECT_NEAR(max_tangent_jump(p), pi, 1e-12);
}

TEST(Polyline, RemoveConsecutiveDuplicatesKeepsEndpoints) {
  const std::vector<Vec2> p{{0, 0}, {0, 0}, {1, 0}, {1, 1e-12}, {2, 0}, {2, 1e-12}};
  const auto q = remove_consecutive_duplicates(p);
  ASSERT_EQ(q.size(), 3u);
  EXPECT_EQ(q.front(), p.front());
  EXPECT_EQ(q.back(), p.back());
  EXPECT_EQ(q[1], (Vec2{1, 0}));
  const std::vector<Vec2> same{{3, 4}, {3, 4}, {3, 4}};
  EXPECT_EQ(remove_consecutive_duplicates(same).size(), 1u);
  EXPECT_TRUE(remove_consecutive_duplicates(std::vector<Vec2>{}).empty());
}

TEST(Polyline, ResampleInvariantsOnRandomPolylines) {
  Rng rng(2024);
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<Vec2> p;
    const int n = static_cast<int>(rng.uniform_int(2, 8));
    for (int i = 0; i < n; ++i) {
      p.push_back({rng.uniform(-5, 5), rng.uniform(-5, 5)});
      if (rng.bernoulli(0.2)) p.push_back(p.back());  // zero-length segments
    }
    const double step = rng.uniform(0.01, 2.0);
    const auto s = resample_by_arclength(p, step);
    const double L = path_length(p);
    ASSERT_GE(s.size(), 2u);
    EXPECT_EQ(s.front(), p.front());
    EXPECT_EQ(s.back(), p.back());
    // Count: the k with k*step < L - 1e-9 step, plus the endpoint.
    const std::size_t expected = static_cast<std::size_t>(std::ceil(L / step - 1e-9)) + 1;
    EXPECT_NEAR(static_cast<double>(s.size()), static_cast<double>(expected), 1.0);
    EXPECT_EQ(s, brute::reference_samples(p, step));
    // Every sample lies on the polyline, and arc length grows by step per sample:
    // straight-line spacing is <= step, and == step on one segment.
    for (std::size_t i = 0; i < s.size(); ++i) {
      double d = std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j + 1 < p.size(); ++j) d = std::min(d, brute::point_seg(s[i], p[j], p[j + 1]));
      ASSERT_LT(d, 1e-9);
      if (i + 1 < s.size()) {
        ASSERT_LE(distance(s[i], s[i + 1]), step * (1 + 1e-9));
      }
    }
  }
  // A single straight segment: exact spacing.
  const std::vector<Vec2> seg{{0, 0}, {1, 0}};
  const auto s = resample_by_arclength(seg, 0.25);
  ASSERT_EQ(s.size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(s[static_cast<std::size_t>(i)].x, 0.25 * i, 1e-15);
  const auto s2 = resample_by_arclength(seg, 0.3);  // 0, .3, .6, .9, then 1
  ASSERT_EQ(s2.size(), 5u);
  EXPECT_EQ(s2.back(), (Vec2{1, 0}));
}

TEST(Polyline, EdgeCases) {
  const std::vector<Vec2> empty;
  const std::vector<Vec2> one{{1, 2}};
  const std::vector<Vec2> same{{1, 2}, {1, 2}, {1, 2}};
  for (const auto* p : {&empty, &one, &same}) {
    EXPECT_EQ(path_length(*p), 0.0);
    EXPECT_EQ(turning_points(*p), 0);
    EXPECT_EQ(max_curvature(*p), 0.0);
    EXPECT_EQ(ompl_smoothness(*p), 0.0);
    EXPECT_EQ(max_tangent_jump(*p), 0.0);
  }
  EXPECT_TRUE(resample_by_arclength(empty, 0.1).empty());
  EXPECT_EQ(resample_by_arclength(one, 0.1), one);
  EXPECT_EQ(resample_by_arclength(same, 0.1), one);
}

TEST(Polyline, RejectsBadInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<Vec2> bad{{0, 0}, {nan, 1}, {2, 2}};
  const std::vector<Vec2> bad_inf{{0, 0}, {1, inf}};
  EXPECT_THROW(path_length(bad), InvalidInput);
  EXPECT_THROW(path_length(bad_inf), InvalidInput);
  EXPECT_THROW(turning_points(bad), InvalidInput);
  EXPECT_THROW(max_curvature(bad), InvalidInput);
  EXPECT_THROW(ompl_smoothness(bad), InvalidInput);
  EXPECT_THROW(max_tangent_jump(bad), InvalidInput);
  EXPECT_THROW(resample_by_arclength(bad, 0.1), InvalidInput);
  const std::vector<Vec2> ok{{0, 0}, {1, 0}};
  EXPECT_THROW(resample_by_arclength(ok, 0.0), InvalidInput);
  EXPECT_THROW(resample_by_arclength(ok, -1.0), InvalidInput);
  EXPECT_THROW(resample_by_arclength(ok, nan), InvalidInput);
  EXPECT_THROW(resample_by_arclength(ok, 1e-9), InvalidInput);  // 1e9 samples
  EXPECT_THROW(turning_points(ok, nan), InvalidInput);
  EXPECT_THROW(turning_points(ok, -1.0), InvalidInput);
  EXPECT_THROW(remove_consecutive_duplicates(ok, -1.0), InvalidInput);
  try {
    path_length(bad);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 1"), std::string::npos) << e.what();
  }
}

// --- turning_points = count_turns (issue 23: 1016 "turning points" on a smooth path) --

namespace {

/// Straight leg a -> b sampled every h (a included, b excluded).
void append_line(std::vector<Vec2>& p, Vec2 a, Vec2 b, double h) {
  const double l = distance(a, b);
  const int n = std::max(1, static_cast<int>(std::round(l / h)));
  for (int i = 0; i < n; ++i) p.push_back(a + (b - a) * (static_cast<double>(i) / n));
}

/// Arc of radius r around c from angle t0 to t1 (rad), sampled every h of arc length.
void append_arc(std::vector<Vec2>& p, Vec2 c, double r, double t0, double t1, double h) {
  const int n = std::max(2, static_cast<int>(std::ceil(std::abs(t1 - t0) * r / h)));
  for (int i = 0; i < n; ++i) {
    const double t = t0 + (t1 - t0) * i / n;
    p.push_back(c + Vec2{r * std::cos(t), r * std::sin(t)});
  }
}

}  // namespace

TEST(Turns, AnLIsOneTurnSharpOrFilleted) {
  const std::vector<Vec2> sharp{{0, 0}, {1, 0}, {2, 0}, {2, 1}, {2, 2}};
  EXPECT_EQ(count_turns(sharp), 1);
  EXPECT_EQ(turning_points(sharp), 1);
  // The same L with a 0.5 m fillet sampled every 2 cm: ~40 vertices turning ~2.3 deg each.
  std::vector<Vec2> fil;
  append_line(fil, {0, 0}, {1.5, 0}, 0.02);
  append_arc(fil, {1.5, 0.5}, 0.5, -pi / 2, 0.0, 0.02);
  append_line(fil, {2, 0.5}, {2, 2}, 0.02);
  fil.push_back({2, 2});
  EXPECT_GT(turning_points(fil), 30);  // the vertex count counts every sample of the arc
  EXPECT_EQ(count_turns(fil), 1);
  // Finer sampling changes nothing.
  std::vector<Vec2> fine;
  append_line(fine, {0, 0}, {1.5, 0}, 0.002);
  append_arc(fine, {1.5, 0.5}, 0.5, -pi / 2, 0.0, 0.002);
  append_line(fine, {2, 0.5}, {2, 2}, 0.002);
  fine.push_back({2, 2});
  EXPECT_EQ(count_turns(fine), 1);
  // A tight fillet sampled coarsely (0.25 m radius every 5 cm, the smoother's fine-grid
  // limit): every sample turns 11.5 deg, above the 10 deg bend minimum but no corner.
  std::vector<Vec2> tight;
  append_line(tight, {0, 0}, {1.75, 0}, 0.05);
  append_arc(tight, {1.75, 0.25}, 0.25, -pi / 2, 0.0, 0.05);
  append_line(tight, {2, 0.25}, {2, 2}, 0.05);
  tight.push_back({2, 2});
  EXPECT_EQ(count_turns(tight), 1);
  EXPECT_GE(turning_points(tight), 6);
}

TEST(Turns, SBendIsTwoAndGentleDriftIsNone) {
  std::vector<Vec2> s;
  append_arc(s, {0, 1}, 1.0, -pi / 2, 0.0, 0.01);   // left 90 deg
  append_arc(s, {2, 1}, 1.0, pi, pi / 2, 0.01);     // right 90 deg
  s.push_back({2, 2});
  EXPECT_EQ(count_turns(s), 2);
  // A 5 deg bend (below the 10 deg minimum) spread over 50 samples counts nothing;
  // as one sharp 5 deg corner too. At min_turn_rad = 1 deg both count.
  std::vector<Vec2> drift;
  append_arc(drift, {0, 100}, 100.0, -pi / 2, -pi / 2 + 5.0 * pi / 180.0, 0.2);
  EXPECT_EQ(count_turns(drift), 0);
  EXPECT_EQ(count_turns(drift, pi / 180.0), 1);
  const std::vector<Vec2> kink{{0, 0}, {1, 0}, {2, std::tan(5.0 * pi / 180.0)}};
  EXPECT_EQ(count_turns(kink), 0);
  EXPECT_EQ(count_turns(kink, pi / 180.0), 1);
  EXPECT_THROW(count_turns(kink, -1.0), InvalidInput);
  EXPECT_THROW(count_turns(kink, 0.1, std::numeric_limits<double>::quiet_NaN()), InvalidInput);
}

TEST(Turns, GridCornerAndItsSmoothCurveAgree) {
  // An 8-connected corner east -> north through one diagonal: two 45 deg grid corners,
  // and the 90 deg arc a smoother puts through it: 2 and 1 (within one of each other).
  const std::vector<Vec2> grid{{0.5, 0.5}, {1.5, 0.5}, {2.5, 0.5}, {3.5, 1.5}, {3.5, 2.5}, {3.5, 3.5}};
  EXPECT_EQ(count_turns(grid), 2);
  std::vector<Vec2> smooth;
  append_line(smooth, {0.5, 0.5}, {2.0, 0.5}, 0.05);
  append_arc(smooth, {2.0, 2.0}, 1.5, -pi / 2, 0.0, 0.05);
  append_line(smooth, {3.5, 2.0}, {3.5, 3.5}, 0.05);
  smooth.push_back({3.5, 3.5});
  EXPECT_EQ(count_turns(smooth), 1);
  EXPECT_LE(std::abs(count_turns(grid) - count_turns(smooth)), 1);
}

TEST(Turns, GridWalksCountEveryTurningVertex) {
  // Cross-check: every turn of an 8-connected walk is a multiple of 45 deg, so the
  // turns are exactly the turning vertices (the paper's count is unchanged).
  Rng rng(23);
  const Vec2 moves[8] = {{1, 0}, {1, 1}, {0, 1}, {-1, 1}, {-1, 0}, {-1, -1}, {0, -1}, {1, -1}};
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<Vec2> w{{0.5, 0.5}};
    int dir = static_cast<int>(rng.uniform() * 8) % 8;
    const int n = 2 + static_cast<int>(rng.uniform() * 30);
    for (int i = 0; i < n; ++i) {
      if (rng.uniform() < 0.4) dir = (dir + 8 + static_cast<int>(rng.uniform() * 7) - 3) % 8;
      w.push_back(w.back() + moves[dir]);
    }
    EXPECT_EQ(count_turns(w), turning_points(w)) << "trial " << trial;
  }
}
