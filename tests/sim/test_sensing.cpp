// Sensing: only obstacles within range are revealed, the known map and its field stay
// consistent, the DWA's finer copy holds the same obstacles.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <stdexcept>
#include <thread>
#include <type_traits>
#include <utility>

#include "chargenav/core/error.hpp"
#include "chargenav/core/random.hpp"
#include "chargenav/fusion/sensing.hpp"
#include "sim_test_util.hpp"

namespace chargenav {
namespace {

/// Brute-force distance from p to cell c's square (nearest point by clamping).
double cell_distance(const GridMap& m, Cell c, Vec2 p) {
  const double r = m.resolution();
  const double x0 = m.origin().x + c.x * r, y0 = m.origin().y + c.y * r;
  const double dx = std::max({x0 - p.x, 0.0, p.x - (x0 + r)});
  const double dy = std::max({y0 - p.y, 0.0, p.y - (y0 + r)});
  return std::hypot(dx, dy);
}

TEST(Sensing, RevealsExactlyTheUnknownCellsWithinRange) {
  Rng rng(31);
  for (int m = 0; m < 8; ++m) {
    const double res = m % 2 == 0 ? 1.0 : 0.15;
    const GridMap known = test::random_map(rng, 40, 30, res, 0.1);
    GridMap truth = known;
    std::set<std::pair<int, int>> unknown;
    for (int k = 0; k < 120; ++k) {
      const Cell c{static_cast<int>(rng.uniform_int(0, 39)), static_cast<int>(rng.uniform_int(0, 29))};
      if (known.blocked(c)) continue;
      truth.set_blocked(c, true);
      unknown.insert({c.x, c.y});
    }
    test::SensedMap km(known, truth, m % 3 + 1);
    EXPECT_EQ(km.pending(), unknown.size());
    std::set<std::pair<int, int>> seen;
    for (int step = 0; step < 25; ++step) {
      const Vec2 p{rng.uniform(0, 40 * res), rng.uniform(0, 30 * res)};
      const double range = rng.uniform(0.5, 8.0) * res;
      const auto rev = km.sense(p, range);
      std::set<std::pair<int, int>> now;
      for (const Cell& c : rev) {
        // Every revealed cell is an unknown obstacle within range, revealed only once.
        EXPECT_TRUE(unknown.count({c.x, c.y}));
        EXPECT_LE(cell_distance(known, c, p), range + 1e-12);
        EXPECT_FALSE(seen.count({c.x, c.y}));
        now.insert({c.x, c.y});
      }
      // Every unknown cell within range is now known; the others are not.
      for (const auto& [x, y] : unknown) {
        const bool in = cell_distance(known, Cell{x, y}, p) <= range;
        if (in) EXPECT_TRUE(seen.count({x, y}) || now.count({x, y})) << "missed cell " << x << "," << y;
      }
      seen.insert(now.begin(), now.end());
      for (const auto& [x, y] : unknown) EXPECT_EQ(km.grid().blocked(Cell{x, y}), seen.count({x, y}) == 1);
      EXPECT_EQ(km.pending(), unknown.size() - seen.size());
    }
    // The field is the field of the current known map below the exactness cap (locally
    // updated fields may keep stale values above it, never below), and the DWA copy agrees.
    const double cap = 5.0;
    auto same_below_cap = [&](const std::vector<double>& got, const std::vector<double>& want) {
      ASSERT_EQ(got.size(), want.size());
      for (std::size_t i = 0; i < got.size(); ++i) {
        if (want[i] < cap) ASSERT_EQ(got[i], want[i]) << i;
        else ASSERT_GE(got[i], cap) << i;
      }
    };
    const DistanceField ref = DistanceField::compute(km.grid());
    same_below_cap(km.update_field().values(), ref.values());
    EXPECT_TRUE(km.dwa_grid() == upsample_map(km.grid(), km.dwa_factor()));
    const DistanceField fine_ref = DistanceField::compute(km.dwa_grid());
    same_below_cap(km.dwa_field().values(), fine_ref.values());
  }
}

TEST(Sensing, UpsampledMapHasTheSameObstacleRegion) {
  Rng rng(32);
  const GridMap m = test::random_map(rng, 13, 9, 0.3, 0.3, Vec2{-1.0, 2.0});
  const GridMap f = upsample_map(m, 3);
  ASSERT_EQ(f.width(), 39);
  ASSERT_NEAR(f.resolution(), 0.1, 1e-15);
  for (int k = 0; k < 5000; ++k) {
    const Vec2 p{rng.uniform(-1.0, -1.0 + 13 * 0.3), rng.uniform(2.0, 2.0 + 9 * 0.3)};
    EXPECT_EQ(m.blocked_world(p), f.blocked_world(p));
  }
  EXPECT_THROW(upsample_map(m, 0), InvalidInput);
}

TEST(Sensing, DwaMapFactorIsNativeOnFineMapsAndFitsTheCellBudget) {
  const DwaMapOptions def{};
  // Coarse maps are split to about 0.05 m; fine maps are read as they are.
  EXPECT_EQ(dwa_map_factor(GridMap(20, 20, 1.0), def), 20);
  EXPECT_EQ(dwa_map_factor(GridMap(38, 30, 0.15), def), 3);
  EXPECT_EQ(dwa_map_factor(GridMap(200, 138, 0.2), def), 4);
  EXPECT_EQ(dwa_map_factor(GridMap(100, 100, 0.1), def), 1);
  EXPECT_EQ(dwa_map_factor(GridMap(604, 307, 0.05), def), 1);
  DwaMapOptions own = def;
  own.resolution_m = 0.0;
  EXPECT_EQ(dwa_map_factor(GridMap(20, 20, 1.0), own), 1);
  // A 1 m map wider than 1638 cells: 20 x would pass GridMap's 2^30 cells (and the
  // default budget long before); the factor is the largest one that fits.
  for (const int w : {1639, 2000, 4096}) {
    const GridMap m(w, 64, 1.0);
    const int k = dwa_map_factor(m, def);
    auto cells = [&](int f) { return (static_cast<double>(w) * f + 2) * (64.0 * f + 2); };
    EXPECT_GE(k, 1);
    EXPECT_LT(k, 20);
    EXPECT_LE(cells(k), static_cast<double>(def.max_cells)) << w;
    EXPECT_GT(cells(k + 1), static_cast<double>(def.max_cells)) << w;
  }
  // A 4096 x 4096 map at 1 m: no finer copy fits; at 0.05 m it is native anyway.
  EXPECT_EQ(dwa_map_factor(GridMap(4096, 4096, 1.0), def), 1);
  EXPECT_EQ(dwa_map_factor(GridMap(4096, 4096, 0.05), def), 1);
  // With an unlimited budget the factor still never passes GridMap's limit.
  DwaMapOptions big = def;
  big.max_cells = std::size_t{1} << 40;
  const GridMap wide(1639, 1639, 1.0);
  const int kb = dwa_map_factor(wide, big);
  EXPECT_LE((1639.0 * kb + 2) * (1639.0 * kb + 2), static_cast<double>(1LL << 30));
  EXPECT_EQ(kb, 19);
}

TEST(Sensing, KnownMapOnLargeMapsStaysWithinTheLimit) {
  // 4096 x 4096 cells of 0.05 m: the DWA reads the map itself (no copy), and sensing
  // keeps the field exact.
  {
    GridMap known(4096, 4096, 0.05);
    for (int y = 100; y < 4000; y += 97) known.set_blocked(Cell{2048, y}, true);
    GridMap truth = known;
    for (int x = 10; x < 20; ++x) truth.set_blocked(Cell{x, 10}, true);
    const int k = dwa_map_factor(known, DwaMapOptions{});
    ASSERT_EQ(k, 1);
    test::SensedMap km(known, truth, k);
    EXPECT_EQ(&km.dwa_grid(), &km.grid());
    EXPECT_EQ(km.pending(), 10u);
    const auto rev = km.sense(Vec2{0.75, 0.75}, 0.5);
    EXPECT_EQ(rev.size(), 10u);
    EXPECT_EQ(km.dwa_field().clearance(Cell{15, 12}), DistanceField::compute(km.grid()).clearance(Cell{15, 12}));
    EXPECT_DOUBLE_EQ(km.dwa_field().clearance(Cell{15, 12}), 0.05 * 1.5);
  }
  // A 1 m map 2000 cells wide: the copy is as fine as the budget allows.
  {
    GridMap known(2000, 16, 1.0);
    known.set_blocked(Cell{1000, 8}, true);
    const int k = dwa_map_factor(known, DwaMapOptions{});
    ASSERT_GT(k, 1);
    test::SensedMap km(known, known, k);
    EXPECT_EQ(km.dwa_grid().width(), 2000 * k);
    EXPECT_LE(km.dwa_grid().padded_size(), DwaMapOptions{}.max_cells);
    EXPECT_TRUE(km.dwa_grid().blocked_world(Vec2{1000.5, 8.5}));
    EXPECT_FALSE(km.dwa_grid().blocked_world(Vec2{999.5, 8.5}));
  }
}

// Issue 9: KnownMap::field() was const but recomputed the planning field lazily through
// mutable members, so two threads reading one const KnownMap raced (both writing the
// field). Now the state is explicit: add_obstacles() marks the planning field stale,
// update_field() (non-const) brings it up to date, and the const API only reads: on a
// stale map field() refuses (and changes nothing) instead of computing.
TEST(Sensing, KnownMapConstApiNeverMutates) {
  static_assert(!std::is_invocable_v<decltype(&KnownMap::update_field), const KnownMap&>,
                "update_field() writes: it must not be callable on a const KnownMap");
  Rng rng(35);
  const GridMap known = test::random_map(rng, 30, 20, 1.0, 0.1);
  GridMap truth = known;
  for (int x = 5; x < 25; ++x)
    if (known.is_free(Cell{x, 10})) truth.set_blocked(Cell{x, 10}, true);
  test::SensedMap km(known, truth, /*dwa_factor=*/4);
  ASSERT_TRUE(km.field_current());
  ASSERT_FALSE(km.sense(Vec2{15.5, 10.5}, 6.0).empty());
  // The DWA's copy is current at once; the planning field is stale until update_field().
  EXPECT_FALSE(km.field_current());
  const KnownMap& view = km;
  EXPECT_THROW((void)view.field(), std::logic_error);
  EXPECT_FALSE(km.field_current());  // the const call changed nothing
  const DistanceField& updated = km.update_field();
  EXPECT_TRUE(km.field_current());
  EXPECT_EQ(&updated, &view.field());
  const DistanceField ref = DistanceField::compute(km.grid());
  // Two threads read the same const KnownMap at once: each sees the up-to-date field at
  // the same address, and nothing changes under them (the field's values are compared
  // against the reference after both ran, and the version did not move).
  const std::uint64_t version = km.version();
  const DistanceField* seen[2] = {nullptr, nullptr};
  bool equal[2] = {false, false};
  auto reader = [&](int i) {
    for (int k = 0; k < 200; ++k) {
      const DistanceField& f = view.field();
      seen[i] = &f;
      equal[i] = view.field_current() && !view.dwa_field().values().empty() && f.values().size() == ref.values().size();
    }
  };
  std::thread a(reader, 0), b(reader, 1);
  a.join();
  b.join();
  EXPECT_EQ(seen[0], &updated);
  EXPECT_EQ(seen[1], &updated);
  EXPECT_TRUE(equal[0] && equal[1]);
  EXPECT_EQ(km.version(), version);
  for (std::size_t i = 0; i < ref.values().size(); ++i)
    if (ref.values()[i] < 5.0) ASSERT_EQ(updated.values()[i], ref.values()[i]) << i;
  // dwa_factor 1: the planning field is the DWA's and always current.
  test::SensedMap one(known, truth, 1);
  ASSERT_FALSE(one.sense(Vec2{15.5, 10.5}, 6.0).empty());
  EXPECT_TRUE(one.field_current());
  EXPECT_NO_THROW((void)static_cast<const KnownMap&>(one).field());
}

// Issue 9: upsample_map multiplied width * k in int before GridMap's size check (a
// 3 * 10^6-cell-wide map split 1000 times overflowed); the fine grid's size is checked in
// 64 bits first, naming the limit.
TEST(Sensing, UpsampleRefusesAFineGridPastGridMapsLimit) {
  const GridMap wide(3000000, 1, 1.0);  // 3 * 10^9 fine columns: past INT_MAX
  try {
    (void)upsample_map(wide, 1000);
    FAIL() << "no exception";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("2^30"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("3000000000 x 1000"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)upsample_map(GridMap(1639, 1639, 1.0), 20), InvalidInput);  // 32782^2 > 2^30
  EXPECT_EQ(upsample_map(GridMap(1639, 16, 1.0), 20).width(), 32780);
}

TEST(Sensing, MovingObstaclesOnlyWithinRange) {
  Rng rng(33);
  std::vector<MovingObstacle> truth;
  for (int i = 0; i < 200; ++i) {
    MovingObstacle o;
    o.position = {rng.uniform(-10, 10), rng.uniform(-10, 10)};
    o.velocity = {rng.uniform(-1, 1), rng.uniform(-1, 1)};
    o.shape = i % 2 ? ObstacleShape::circle : ObstacleShape::square;
    o.size = rng.uniform(0.1, 1.0);
    truth.push_back(o);
  }
  std::vector<MovingObstacle> seen;
  sense_moving(truth, {0.5, -0.5}, 4.0, seen);
  std::size_t expect = 0;
  for (const MovingObstacle& o : truth) {
    // Nearest point of the shape (independent computation).
    double d;
    if (o.shape == ObstacleShape::circle) {
      d = std::max(0.0, distance(o.position, {0.5, -0.5}) - o.size);
    } else {
      const double dx = std::max(0.0, std::abs(0.5 - o.position.x) - o.size);
      const double dy = std::max(0.0, std::abs(-0.5 - o.position.y) - o.size);
      d = std::hypot(dx, dy);
    }
    if (d <= 4.0) ++expect;
  }
  EXPECT_EQ(seen.size(), expect);
  for (const MovingObstacle& o : seen) EXPECT_LE(signed_distance(o, o.position, {0.5, -0.5}), 4.0);
  EXPECT_GT(expect, 0u);
  EXPECT_LT(expect, truth.size());
}

TEST(Sensing, MismatchedMapsAreRejected) {
  EXPECT_THROW(UnknownObstacleSensor(GridMap(10, 10, 1.0), GridMap(10, 11, 1.0)), InvalidInput);
  EXPECT_THROW(UnknownObstacleSensor(GridMap(10, 10, 1.0), GridMap(10, 10, 0.5)), InvalidInput);
  EXPECT_THROW(SensorOptions{-1.0}.validate(), InvalidInput);
}

}  // namespace
}  // namespace chargenav
