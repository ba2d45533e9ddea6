/// core/segment_clip.hpp: the Liang-Barsky clip (used by grid/clearance.cpp and
/// metrics/path_metrics.cpp) against brute force: dense samples of the segment
/// tested point by point against the closed box.
#include <gtest/gtest.h>

#include <cmath>

#include "chargenav/core/geometry.hpp"
#include "chargenav/core/random.hpp"
#include "core/segment_clip.hpp"

using namespace chargenav;
using detail::clip_segment_to_box;

namespace {

/// A point is "clearly" inside / outside when it is so by more than kEps: the
/// samples a + t d carry rounding, the clip does not decide on those.
constexpr double kEps = 1e-9;

bool clearly_inside(Vec2 p, Vec2 lo, Vec2 hi) {
  return p.x > lo.x + kEps && p.x < hi.x - kEps && p.y > lo.y + kEps && p.y < hi.y - kEps;
}
bool clearly_outside(Vec2 p, Vec2 lo, Vec2 hi) {
  return p.x < lo.x - kEps || p.x > hi.x + kEps || p.y < lo.y - kEps || p.y > hi.y + kEps;
}

/// A coordinate, half of the time on a 0.5 m lattice (so segments run along box
/// sides, through corners and are axis-parallel or degenerate), else continuous.
double coord(Rng& rng, double lo, double hi, bool lattice) {
  if (lattice) return 0.5 * static_cast<double>(rng.uniform_int(static_cast<std::int64_t>(2 * lo), static_cast<std::int64_t>(2 * hi)));
  return rng.uniform(lo, hi);
}

}  // namespace

// Every sample clearly inside the box lies in [t0, t1]; no sample of [t0, t1] is
// clearly outside it; a miss has no sample clearly inside. 20,000 seeded cases.
TEST(SegmentClip, AgreesWithDenseSampling) {
  Rng rng(20250611);
  constexpr int kSamples = 2000;
  int hits = 0, misses = 0, lattice_hits = 0;
  for (int c = 0; c < 20000; ++c) {
    const bool lattice = c % 2 == 0;
    const Vec2 lo{coord(rng, -4.0, 3.0, lattice), coord(rng, -4.0, 3.0, lattice)};
    const Vec2 hi{lo.x + (lattice ? 0.5 * static_cast<double>(rng.uniform_int(0, 6)) : rng.uniform(0.0, 3.0)),
                  lo.y + (lattice ? 0.5 * static_cast<double>(rng.uniform_int(0, 6)) : rng.uniform(0.0, 3.0))};
    const Vec2 a{coord(rng, -6.0, 6.0, lattice), coord(rng, -6.0, 6.0, lattice)};
    const Vec2 b{coord(rng, -6.0, 6.0, lattice), coord(rng, -6.0, 6.0, lattice)};
    const Vec2 d = b - a;
    double t0 = -1.0, t1 = -1.0;
    const bool hit = clip_segment_to_box(a, d, lo, hi, t0, t1);
    const std::string what = "case " + std::to_string(c) + ": a (" + std::to_string(a.x) + ", " +
                             std::to_string(a.y) + ") b (" + std::to_string(b.x) + ", " + std::to_string(b.y) +
                             ") box [" + std::to_string(lo.x) + ", " + std::to_string(hi.x) + "] x [" +
                             std::to_string(lo.y) + ", " + std::to_string(hi.y) + "]";
    if (hit) {
      ++hits;
      lattice_hits += lattice ? 1 : 0;
      ASSERT_LE(0.0, t0) << what;
      ASSERT_LE(t0, t1) << what;
      ASSERT_LE(t1, 1.0) << what;
      ASSERT_FALSE(clearly_outside(a + d * t0, lo, hi)) << what << " t0 " << t0;
      ASSERT_FALSE(clearly_outside(a + d * t1, lo, hi)) << what << " t1 " << t1;
    } else {
      ++misses;
    }
    for (int k = 0; k <= kSamples; ++k) {
      const double t = static_cast<double>(k) / kSamples;
      const Vec2 p = a + d * t;
      if (clearly_inside(p, lo, hi)) {
        ASSERT_TRUE(hit) << what << ": sample t = " << t << " is inside";
        ASSERT_GE(t, t0 - kEps) << what;
        ASSERT_LE(t, t1 + kEps) << what;
      }
      if (hit && t >= t0 && t <= t1) ASSERT_FALSE(clearly_outside(p, lo, hi)) << what << ": sample t = " << t;
    }
  }
  // Both outcomes occur often, also on the lattice (sides, corners, degenerate boxes).
  EXPECT_GT(hits, 2000);
  EXPECT_GT(misses, 2000);
  EXPECT_GT(lattice_hits, 800);
}

// The cases sampling cannot see: the closed box keeps its boundary.
TEST(SegmentClip, BoundaryCasesOfTheClosedBox) {
  const Vec2 lo{0.0, 0.0}, hi{1.0, 1.0};
  double t0 = 0.0, t1 = 0.0;
  // A point (d = 0): inside, on a side, outside.
  EXPECT_TRUE(clip_segment_to_box({0.5, 0.5}, {0.0, 0.0}, lo, hi, t0, t1));
  EXPECT_EQ(t0, 0.0);
  EXPECT_EQ(t1, 1.0);
  EXPECT_TRUE(clip_segment_to_box({1.0, 0.3}, {0.0, 0.0}, lo, hi, t0, t1));
  EXPECT_FALSE(clip_segment_to_box({1.0 + 1e-12, 0.3}, {0.0, 0.0}, lo, hi, t0, t1));
  // Along a side (parallel, q = 0): the part over the side.
  EXPECT_TRUE(clip_segment_to_box({-1.0, 1.0}, {4.0, 0.0}, lo, hi, t0, t1));
  EXPECT_EQ(t0, 0.25);
  EXPECT_EQ(t1, 0.5);
  // Through a corner only: y = x - 1 touches (1, 0) at t = 0.5.
  EXPECT_TRUE(clip_segment_to_box({0.0, -1.0}, {2.0, 2.0}, lo, hi, t0, t1));
  EXPECT_EQ(t0, 0.5);
  EXPECT_EQ(t1, 0.5);
  // Ending exactly on a side, and stopping just short of it.
  EXPECT_TRUE(clip_segment_to_box({-1.0, 0.5}, {1.0, 0.0}, lo, hi, t0, t1));
  EXPECT_EQ(t0, 1.0);
  EXPECT_EQ(t1, 1.0);
  EXPECT_FALSE(clip_segment_to_box({-1.0, 0.5}, {1.0 - 1e-12, 0.0}, lo, hi, t0, t1));
  // A zero-size box is a point.
  EXPECT_TRUE(clip_segment_to_box({-1.0, -1.0}, {2.0, 2.0}, {0.0, 0.0}, {0.0, 0.0}, t0, t1));
  EXPECT_EQ(t0, 0.5);
  EXPECT_EQ(t1, 0.5);
  // Crossing the whole box: entry and exit.
  EXPECT_TRUE(clip_segment_to_box({-1.0, 0.5}, {4.0, 0.0}, lo, hi, t0, t1));
  EXPECT_EQ(t0, 0.25);
  EXPECT_EQ(t1, 0.5);
}
