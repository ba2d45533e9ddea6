#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "chargenav/core/error.hpp"
#include "chargenav/grid/grid_map.hpp"

using namespace chargenav;

TEST(GridMap, BorderIsBlockedAndCellsStartFree) {
  GridMap m(4, 3, 0.5, {1.0, -2.0});
  for (int y = -1; y <= 3; ++y)
    for (int x = -1; x <= 4; ++x) {
      const bool inside = x >= 0 && y >= 0 && x < 4 && y < 3;
      EXPECT_EQ(m.blocked({x, y}), !inside) << x << "," << y;
      EXPECT_EQ(m.blocked_at(m.index({x, y})), !inside);
    }
  m.set_blocked({2, 1});
  EXPECT_TRUE(m.blocked({2, 1}));
  EXPECT_EQ(m.obstacle_count(), 1u);
  EXPECT_EQ(m.cell_of(m.index({2, 1})), (Cell{2, 1}));
}

TEST(GridMap, WorldCellRoundTrip) {
  GridMap m(10, 8, 0.25, {-1.0, 2.0});
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 10; ++x) {
      const Cell c{x, y};
      EXPECT_EQ(m.world_to_cell(m.cell_center(c)), c);
      EXPECT_TRUE(m.contains(m.cell_center(c)));
    }
  EXPECT_FALSE(m.contains({-1.0001, 2.1}));
  EXPECT_TRUE(m.blocked_world({100.0, 100.0}));
  EXPECT_TRUE(m.blocked_world({-1e300, 0.0}));
}

TEST(GridMap, RejectsBadSizeAndResolution) {
  EXPECT_THROW(GridMap(0, 5), InvalidInput);
  EXPECT_THROW(GridMap(5, -1), InvalidInput);
  EXPECT_THROW(GridMap(5, 5, 0.0), InvalidInput);
  EXPECT_THROW(GridMap(5, 5, -1.0), InvalidInput);
  EXPECT_THROW(GridMap(5, 5, std::numeric_limits<double>::quiet_NaN()), InvalidInput);
  GridMap m(3, 3);
  EXPECT_THROW(m.set_blocked({3, 0}), InvalidInput);
}

namespace chargenav {
namespace {

// Issue 9 review faults: a NaN or infinite world point must map to a cell off the
// map (std::clamp passes NaN through, and casting NaN to int is undefined).
TEST(GridMap, NonFiniteWorldPointsMapOffTheMap) {
  const GridMap m(10, 10, 0.5, {-1.0, 2.0});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const Vec2 p : {Vec2{nan, 0.0}, Vec2{0.0, nan}, Vec2{inf, 3.0}, Vec2{-inf, 3.0}, Vec2{0.0, 1e300}}) {
    const Cell c = m.world_to_cell(p);
    EXPECT_FALSE(m.in_bounds(c)) << p.x << "," << p.y;
    EXPECT_FALSE(m.contains(p));
  }
  EXPECT_EQ(m.world_to_cell({nan, nan}).x, -1'000'000'000);
}

// width + 2 must not overflow int before the size check.
TEST(GridMap, HugeSizesAreRefusedWithoutOverflow) {
  const int big = std::numeric_limits<int>::max();
  EXPECT_THROW(GridMap(big, 1), InvalidInput);
  EXPECT_THROW(GridMap(1, big), InvalidInput);
  EXPECT_THROW(GridMap(big - 1, big - 1), InvalidInput);
  EXPECT_THROW(GridMap(40000, 40000), InvalidInput);  // 1.6e9 > 2^30
}

// The fingerprint tells maps apart by contents and geometry, and copies agree.
TEST(GridMap, FingerprintSeesEveryCellAndTheGeometry) {
  GridMap a(37, 23, 0.05, {1.0, 2.0});
  a.set_blocked({5, 5});
  const GridMap copy = a;
  EXPECT_EQ(a.fingerprint(), copy.fingerprint());
  for (const Cell c : {Cell{0, 0}, Cell{36, 22}, Cell{17, 11}, Cell{5, 5}}) {
    GridMap b = a;
    b.set_blocked(c, !b.blocked(c));
    EXPECT_NE(a.fingerprint(), b.fingerprint()) << c.x << "," << c.y;
  }
  EXPECT_NE(a.fingerprint(), GridMap(37, 23, 0.1, {1.0, 2.0}).fingerprint());
  EXPECT_NE(GridMap(37, 23, 0.05, {1.0, 2.0}).fingerprint(), GridMap(37, 23, 0.05, {1.0, 2.5}).fingerprint());
  EXPECT_NE(GridMap(23, 37).fingerprint(), GridMap(37, 23).fingerprint());
  (void)GridMap().fingerprint();  // empty map: no read
}

}  // namespace
}  // namespace chargenav
