// DistanceField::update_freed: after cells become free (and, in the same change, others
// become obstacles), the locally updated field equals a fresh compute() bit for bit
// below the cap and stays >= the cap elsewhere, over random sequences of changes.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "chargenav/core/error.hpp"
#include "chargenav/core/random.hpp"
#include "chargenav/grid/fields.hpp"

namespace chargenav {
namespace {

/// Every value below cap equals `ref` bit for bit; every other value is >= cap.
void expect_exact_below(const DistanceField& got, const DistanceField& ref, const GridMap& m, double cap, int step) {
  ASSERT_EQ(got.values().size(), ref.values().size());
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x) {
      const double r = ref.clearance(Cell{x, y}), g = got.clearance(Cell{x, y});
      if (r < cap) {
        ASSERT_EQ(g, r) << "step " << step << " cell " << x << "," << y;
      } else {
        ASSERT_GE(g, cap) << "step " << step << " cell " << x << "," << y;
      }
    }
  EXPECT_EQ(got.has_obstacles(), ref.has_obstacles()) << "step " << step;
}

TEST(FieldFreed, RandomSequencesMatchCompute) {
  Rng rng(515);
  for (int trial = 0; trial < 60; ++trial) {
    const int w = static_cast<int>(rng.uniform_int(5, 90)), h = static_cast<int>(rng.uniform_int(5, 90));
    const double res = trial % 3 == 0 ? 1.0 : (trial % 3 == 1 ? 0.05 : 0.15);
    GridMap m(w, h, res);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (rng.bernoulli(trial % 4 == 0 ? 0.01 : 0.08)) m.set_blocked(Cell{x, y}, true);
    // Caps from a few cells to beyond the map (the full compute fallback), and inf.
    const double caps[5] = {2.5 * res, 6.0 * res, 15.0 * res, 200.0 * res, std::numeric_limits<double>::infinity()};
    const double cap = caps[trial % 5];
    DistanceField f = DistanceField::compute(m);
    for (int step = 0; step < 12; ++step) {
      // Free a clustered handful of obstacle cells (a car leaving) and block a few.
      const Cell centre{static_cast<int>(rng.uniform_int(0, w - 1)), static_cast<int>(rng.uniform_int(0, h - 1))};
      const int spread = static_cast<int>(rng.uniform_int(0, 6));
      std::vector<Cell> freed, added;
      for (int k = 0; k < 12; ++k) {
        const Cell c{centre.x + static_cast<int>(rng.uniform_int(-spread, spread)),
                     centre.y + static_cast<int>(rng.uniform_int(-spread, spread))};
        if (!m.in_bounds(c)) continue;
        if (m.blocked(c) && rng.bernoulli(0.8)) {
          m.set_blocked(c, false);
          freed.push_back(c);
        } else if (!m.blocked(c) && rng.bernoulli(0.3)) {
          m.set_blocked(c, true);
          added.push_back(c);
        }
      }
      // A cell both freed and re-blocked is listed only where it ends.
      std::erase_if(freed, [&](Cell c) { return m.blocked(c); });
      std::erase_if(added, [&](Cell c) { return !m.blocked(c); });
      f.update_freed(m, freed, cap);
      f.update(m, added, cap);
      expect_exact_below(f, DistanceField::compute(m), m, cap, step);
    }
  }
}

TEST(FieldFreed, FreeingTheLastObstacleEmptiesTheField) {
  GridMap m(200, 200, 0.05);
  m.set_blocked(Cell{10, 10}, true);
  DistanceField f = DistanceField::compute(m);
  ASSERT_TRUE(f.has_obstacles());
  m.set_blocked(Cell{10, 10}, false);
  const Cell c{10, 10};
  f.update_freed(m, std::span<const Cell>(&c, 1), 0.5);
  EXPECT_FALSE(f.has_obstacles());
  EXPECT_EQ(f.clearance(Cell{10, 10}), std::numeric_limits<double>::infinity());
  EXPECT_GE(f.clearance(Cell{150, 150}), 0.5);
  // An obstacle far away keeps has_obstacles() and its own values.
  m.set_blocked(Cell{190, 190}, true);
  m.set_blocked(Cell{10, 10}, true);
  f = DistanceField::compute(m);
  m.set_blocked(Cell{10, 10}, false);
  f.update_freed(m, std::span<const Cell>(&c, 1), 0.5);
  EXPECT_TRUE(f.has_obstacles());
  EXPECT_EQ(f.clearance(Cell{189, 190}), DistanceField::compute(m).clearance(Cell{189, 190}));
}

TEST(FieldFreed, RejectsBadInput) {
  GridMap m(10, 10, 1.0);
  m.set_blocked(Cell{3, 3}, true);
  DistanceField f = DistanceField::compute(m);
  const Cell blocked{3, 3}, off{10, 0}, free{4, 4};
  EXPECT_THROW(f.update_freed(m, std::span<const Cell>(&blocked, 1), 2.0), InvalidInput);
  EXPECT_THROW(f.update_freed(m, std::span<const Cell>(&off, 1), 2.0), InvalidInput);
  EXPECT_THROW(f.update_freed(m, std::span<const Cell>(&free, 1), 0.0), InvalidInput);
  EXPECT_THROW(f.update_freed(m, std::span<const Cell>(&free, 1), std::nan("")), InvalidInput);
  EXPECT_THROW(f.update_freed(GridMap(11, 10, 1.0), std::span<const Cell>(&free, 1), 2.0), InvalidInput);
  EXPECT_NO_THROW(f.update_freed(m, {}, 2.0));
}

}  // namespace
}  // namespace chargenav
