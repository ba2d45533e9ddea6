// Cross-checks every per-map field (grid/fields.hpp) against its brute-force
// definition on many seeded random maps, plus hand-computed values and errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include "chargenav/core/error.hpp"
#include "chargenav/core/random.hpp"
#include "chargenav/grid/fields.hpp"
#include "chargenav/grid/grid_map.hpp"

using namespace chargenav;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kRelTol = 1e-9;

/// Our own seeded generator (grid/random_map is another engineer's module):
/// each cell is an obstacle with probability `density`.
GridMap random_map(Rng& rng, int w, int h, double res, double density) {
  GridMap m(w, h, res, {rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0)});
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (rng.bernoulli(density)) m.set_blocked({x, y});
  return m;
}

struct Case {
  GridMap map;
  std::string name;
};

/// >= 100 maps: random sizes 1..64 (non-square), densities 0..1, resolutions
/// 1.0 / 0.15 / 0.5, plus empty, full, single-obstacle and thin maps.
std::vector<Case> test_maps() {
  std::vector<Case> cases;
  Rng rng(20250917);
  const double resolutions[] = {1.0, 0.15, 0.5};
  const double densities[] = {0.0, 0.02, 0.1, 0.3, 0.5, 0.8, 1.0};
  for (int i = 0; i < 120; ++i) {
    const int w = static_cast<int>(rng.uniform_int(1, 64));
    const int h = static_cast<int>(rng.uniform_int(1, 64));
    const double res = resolutions[i % 3];
    const double dens = densities[rng.uniform_int(0, 6)];
    cases.push_back({random_map(rng, w, h, res, dens),
                     "random#" + std::to_string(i) + " " + std::to_string(w) + "x" + std::to_string(h) +
                         " res " + std::to_string(res) + " p " + std::to_string(dens)});
  }
  for (double res : resolutions) {
    const std::string rs = " res " + std::to_string(res);
    cases.push_back({GridMap(1, 1, res), "1x1 empty" + rs});
    GridMap one(1, 1, res);
    one.set_blocked({0, 0});
    cases.push_back({one, "1x1 full" + rs});
    cases.push_back({random_map(rng, 64, 64, res, 0.0), "64x64 empty" + rs});
    cases.push_back({random_map(rng, 64, 64, res, 1.0), "64x64 full" + rs});
    cases.push_back({random_map(rng, 64, 17, res, 0.3), "64x17" + rs});
    cases.push_back({random_map(rng, 1, 64, res, 0.2), "1x64" + rs});
    cases.push_back({random_map(rng, 64, 1, res, 0.2), "64x1" + rs});
    GridMap single(50, 31, res);
    single.set_blocked({static_cast<int>(rng.uniform_int(0, 49)), static_cast<int>(rng.uniform_int(0, 30))});
    cases.push_back({single, "single obstacle 50x31" + rs});
    GridMap corner(40, 40, res);
    corner.set_blocked({0, 0});
    cases.push_back({corner, "corner obstacle 40x40" + rs});
  }
  return cases;
}

std::vector<Cell> obstacles_of(const GridMap& m) {
  std::vector<Cell> obs;
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x)
      if (m.blocked({x, y})) obs.push_back({x, y});
  return obs;
}

/// Brute force clearance: min over obstacle squares of the distance from the cell
/// centre, via the centre-to-centre offsets (|d| - res/2, clamped at 0).
double brute_clearance(const GridMap& m, const std::vector<Cell>& obs, Cell c) {
  double best = kInf;
  const double r = m.resolution();
  for (Cell o : obs) {
    const double dx = std::max(0.0, std::abs(c.x - o.x) * r - 0.5 * r);
    const double dy = std::max(0.0, std::abs(c.y - o.y) * r - 0.5 * r);
    best = std::min(best, std::hypot(dx, dy));
  }
  return best;
}

/// The documented "within r" test: res * hypot(dx, dy) <= r * (1 + 1e-9).
bool within(double res, double dx, double dy, double r) {
  return res * std::sqrt(dx * dx + dy * dy) <= r * (1.0 + 1e-9);
}

/// The term of one obstacle at offset (|dx|, |dy|) cells, tabulated from the
/// definition (the table only saves re-evaluating it per pair).
template <class Term>
std::vector<double> offset_table(const GridMap& m, Term term) {
  std::vector<double> t(m.cell_count());
  for (int dy = 0; dy < m.height(); ++dy)
    for (int dx = 0; dx < m.width(); ++dx) t[static_cast<std::size_t>(dy) * m.width() + dx] = term(dx, dy);
  return t;
}

/// Sum over obstacles of the tabulated term, for every cell (row-major, unpadded).
std::vector<double> brute_sum(const GridMap& m, const std::vector<Cell>& obs, const std::vector<double>& table) {
  std::vector<double> out(m.cell_count(), 0.0);
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x) {
      double s = 0.0;
      for (Cell o : obs) s += table[static_cast<std::size_t>(std::abs(y - o.y)) * m.width() + std::abs(x - o.x)];
      out[static_cast<std::size_t>(y) * m.width() + x] = s;
    }
  return out;
}

/// SPEC Eq. 3 literally; trunc = 0 for all obstacles.
std::vector<double> brute_influence(const GridMap& m, const std::vector<Cell>& obs, double trunc) {
  const double res = m.resolution();
  return brute_sum(m, obs, offset_table(m, [&](double dx, double dy) {
                     if (trunc > 0.0 && !within(res, dx, dy, trunc)) return 0.0;
                     return 1.0 / (1.0 + res * std::sqrt(dx * dx + dy * dy));
                   }));
}

/// SPEC Eq. 7 with the res^2 area factor.
std::vector<double> brute_density(const GridMap& m, const std::vector<Cell>& obs, double r) {
  const double res = m.resolution();
  std::vector<double> out =
      brute_sum(m, obs, offset_table(m, [&](double dx, double dy) { return within(res, dx, dy, r) ? 1.0 : 0.0; }));
  for (double& v : out) v = v * res * res / (std::numbers::pi * r * r);
  return out;
}

::testing::AssertionResult close_rel(double got, double want) {
  if (got == want) return ::testing::AssertionSuccess();
  if (std::isfinite(got) && std::isfinite(want) && std::abs(got - want) <= kRelTol * std::abs(want))
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "got " << got << " want " << want << " (diff " << got - want << ")";
}

/// Every border entry of a padded field is 0.
template <class F>
void expect_zero_border(const GridMap& m, const F& field, const std::string& what) {
  const auto& v = field.values();
  ASSERT_EQ(v.size(), m.padded_size()) << what;
  const int s = m.stride();
  for (int idx = 0; idx < static_cast<int>(v.size()); ++idx) {
    const int x = idx % s;
    const int y = idx / s;
    if (x == 0 || y == 0 || x == s - 1 || y == m.height() + 1) {
      ASSERT_EQ(v[static_cast<std::size_t>(idx)], 0.0) << what << " border idx " << idx;
    }
  }
}

}  // namespace

TEST(DistanceField, HandComputedValues) {
  GridMap m(5, 4, 1.0);
  m.set_blocked({0, 0});
  const DistanceField df = DistanceField::compute(m);
  EXPECT_TRUE(df.has_obstacles());
  EXPECT_EQ(df.clearance({0, 0}), 0.0);
  EXPECT_DOUBLE_EQ(df.clearance({1, 0}), 0.5);                 // edge midpoint
  EXPECT_DOUBLE_EQ(df.clearance({2, 0}), 1.5);
  EXPECT_DOUBLE_EQ(df.clearance({1, 1}), std::sqrt(0.5));      // corner
  EXPECT_DOUBLE_EQ(df.clearance({4, 3}), std::hypot(3.5, 2.5));
  GridMap half(3, 3, 0.5);
  half.set_blocked({1, 1});
  const DistanceField dh = DistanceField::compute(half);
  EXPECT_DOUBLE_EQ(dh.clearance({1, 0}), 0.25);
  EXPECT_DOUBLE_EQ(dh.clearance({0, 0}), std::sqrt(2.0) * 0.25);
}

TEST(DistanceField, EmptyMapIsInfinite) {
  GridMap m(7, 3, 0.15);
  const DistanceField df = DistanceField::compute(m);
  EXPECT_FALSE(df.has_obstacles());
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 7; ++x) EXPECT_EQ(df.clearance({x, y}), kInf);
  expect_zero_border(m, df, "empty");
}

TEST(DistanceField, MatchesBruteForceOnRandomMaps) {
  const auto cases = test_maps();
  ASSERT_GE(cases.size(), 100u);
  for (const auto& [m, name] : cases) {
    SCOPED_TRACE(name);
    const auto obs = obstacles_of(m);
    const DistanceField df = DistanceField::compute(m);
    EXPECT_EQ(df.stride(), m.stride());
    EXPECT_EQ(df.has_obstacles(), !obs.empty());
    expect_zero_border(m, df, name);
    for (int y = 0; y < m.height(); ++y)
      for (int x = 0; x < m.width(); ++x) {
        const double want = m.blocked({x, y}) ? 0.0 : brute_clearance(m, obs, {x, y});
        ASSERT_TRUE(close_rel(df.clearance({x, y}), want)) << "cell " << x << "," << y;
        ASSERT_EQ(df.at_index(m.index({x, y})), df.clearance({x, y}));
      }
  }
}

TEST(ObstacleInfluence, HandComputedValues) {
  GridMap m(4, 1, 0.5);
  m.set_blocked({0, 0});
  m.set_blocked({3, 0});
  const auto ob = ObstacleInfluence::compute(m);
  EXPECT_NEAR(ob.at({0, 0}), 1.0 + 1.0 / (1.0 + 1.5), 1e-12);
  EXPECT_NEAR(ob.at({1, 0}), 1.0 / 1.5 + 1.0 / 2.0, 1e-12);
  ObstacleInfluenceOptions t;
  t.truncation_radius_m = 1.0;  // (1,0) sees (0,0) at 0.5 m and (3,0) at exactly 1.0 m
  const auto obt = ObstacleInfluence::compute(m, t);
  EXPECT_NEAR(obt.at({1, 0}), 1.0 / 1.5 + 1.0 / 2.0, 1e-12);
  EXPECT_NEAR(obt.at({0, 0}), 1.0, 1e-12);
}

TEST(ObstacleInfluence, MatchesBruteForceOnRandomMaps) {
  const auto cases = test_maps();
  for (const auto& [m, name] : cases) {
    SCOPED_TRACE(name);
    const auto obs = obstacles_of(m);
    const double res = m.resolution();
    // Exact, and truncated at 1.5, 3 and 12.3 cells (3 * res is an exact lattice
    // distance, to exercise the tolerance), each with every algorithm.
    for (double trunc : {0.0, 1.5 * res, 3.0 * res, 12.3 * res}) {
      const std::vector<double> want = brute_influence(m, obs, trunc);
      for (FieldMethod fm : {FieldMethod::automatic, FieldMethod::direct, FieldMethod::fft}) {
        SCOPED_TRACE("trunc " + std::to_string(trunc) + " method " + std::to_string(static_cast<int>(fm)));
        ObstacleInfluenceOptions opt;
        opt.truncation_radius_m = trunc;
        opt.method = fm;
        const auto ob = ObstacleInfluence::compute(m, opt);
        EXPECT_EQ(ob.stride(), m.stride());
        expect_zero_border(m, ob, name);
        for (int y = 0; y < m.height(); ++y)
          for (int x = 0; x < m.width(); ++x)
            ASSERT_TRUE(close_rel(ob.at({x, y}), want[static_cast<std::size_t>(y) * m.width() + x]))
                << "cell " << x << "," << y;
      }
    }
  }
}

TEST(ObstacleInfluence, HugeTruncationEqualsExact) {
  Rng rng(7);
  const GridMap m = random_map(rng, 33, 20, 0.5, 0.25);
  ObstacleInfluenceOptions big;
  big.truncation_radius_m = 1e6;
  ObstacleInfluenceOptions inf;
  inf.truncation_radius_m = kInf;
  const auto a = ObstacleInfluence::compute(m);
  const auto b = ObstacleInfluence::compute(m, big);
  const auto c = ObstacleInfluence::compute(m, inf);
  for (std::size_t i = 0; i < a.values().size(); ++i) {
    ASSERT_TRUE(close_rel(b.values()[i], a.values()[i]));
    ASSERT_TRUE(close_rel(c.values()[i], a.values()[i]));
  }
}

TEST(ObstacleInfluence, RejectsBadTruncation) {
  GridMap m(3, 3);
  ObstacleInfluenceOptions o;
  o.truncation_radius_m = -1.0;
  EXPECT_THROW(ObstacleInfluence::compute(m, o), InvalidInput);
  o.truncation_radius_m = std::nan("");
  EXPECT_THROW(ObstacleInfluence::compute(m, o), InvalidInput);
}

TEST(ObstacleInfluence, ConcurrentComputeIsSafe) {
  // FFTW planning is not thread-safe; compute() must serialise it.
  Rng rng(99);
  std::vector<GridMap> maps;
  for (int i = 0; i < 8; ++i) maps.push_back(random_map(rng, 20 + 5 * i, 30 - 2 * i, 0.5, 0.3));
  std::vector<std::vector<double>> want;
  ObstacleInfluenceOptions fft;
  fft.method = FieldMethod::fft;
  for (const auto& m : maps) want.push_back(ObstacleInfluence::compute(m, fft).values());
  std::vector<std::vector<double>> got(maps.size());
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int rep = 0; rep < 10; ++rep)
        for (std::size_t i = static_cast<std::size_t>(t); i < maps.size(); i += 4)
          got[i] = ObstacleInfluence::compute(maps[i], fft).values();
    });
  for (auto& th : threads) th.join();
  for (std::size_t i = 0; i < maps.size(); ++i) EXPECT_EQ(got[i], want[i]) << "map " << i;
}

TEST(ObstacleDensity, HandComputedValues) {
  GridMap m(5, 5, 1.0);
  m.set_blocked({2, 2});
  m.set_blocked({3, 2});
  m.set_blocked({3, 3});
  const auto e = ObstacleDensity::compute(m, 1.0);
  EXPECT_DOUBLE_EQ(e.radius_m(), 1.0);
  EXPECT_DOUBLE_EQ(e.at({2, 2}), 2.0 / std::numbers::pi);  // itself and (3,2); (3,3) is sqrt(2) away
  EXPECT_DOUBLE_EQ(e.at({3, 2}), 3.0 / std::numbers::pi);
  EXPECT_DOUBLE_EQ(e.at({0, 0}), 0.0);
}

TEST(ObstacleDensity, MatchesBruteForceOnRandomMaps) {
  const auto cases = test_maps();
  for (const auto& [m, name] : cases) {
    SCOPED_TRACE(name);
    const auto obs = obstacles_of(m);
    const double res = m.resolution();
    for (double rc : {0.4, 1.0, 2.0, 3.0, 5.5, 17.0}) {
      const double r = rc * res;
      const std::vector<double> want = brute_density(m, obs, r);
      for (FieldMethod fm : {FieldMethod::automatic, FieldMethod::direct, FieldMethod::fft}) {
        SCOPED_TRACE("r " + std::to_string(r) + " method " + std::to_string(static_cast<int>(fm)));
        const auto e = ObstacleDensity::compute(m, r, fm);
        EXPECT_EQ(e.stride(), m.stride());
        expect_zero_border(m, e, name);
        for (int y = 0; y < m.height(); ++y)
          for (int x = 0; x < m.width(); ++x)
            ASSERT_TRUE(close_rel(e.at({x, y}), want[static_cast<std::size_t>(y) * m.width() + x]))
                << "cell " << x << "," << y;
      }
    }
  }
}

TEST(ObstacleDensity, RejectsBadRadius) {
  GridMap m(3, 3);
  for (double r : {0.0, -1.0, kInf, std::nan("")}) {
    EXPECT_THROW(ObstacleDensity::compute(m, r), InvalidInput) << r;
    EXPECT_THROW(ObstacleDensity::compute(m, r, FieldMethod::fft), InvalidInput) << r;
  }
}

TEST(ObstacleDensity, RadiusToleranceKeepsLatticeDistancesOnTheCircle) {
  // 0.1 * 3 = 0.30000000000000004 > 0.3 in doubles: the documented 1e-9 relative
  // tolerance must still count the obstacle 3 cells away (and the one at (3, 4) cells
  // for r = 0.5, 0.7 * 5 cells for r = 3.5 at res 0.7).
  struct Probe {
    double res, r;
    int dx, dy;
  };
  for (const Probe& p : {Probe{0.1, 0.3, 3, 0}, Probe{0.1, 0.5, 3, 4}, Probe{0.7, 3.5, 0, 5}, Probe{0.15, 0.45, 3, 0}}) {
    GridMap m(12, 12, p.res);
    m.set_blocked({1 + p.dx, 1 + p.dy});
    for (FieldMethod fm : {FieldMethod::direct, FieldMethod::fft}) {
      const auto e = ObstacleDensity::compute(m, p.r, fm);
      EXPECT_DOUBLE_EQ(e.at({1, 1}), p.res * p.res / (std::numbers::pi * p.r * p.r)) << p.res << " " << p.r;
      ObstacleInfluenceOptions o;
      o.truncation_radius_m = p.r;
      o.method = fm;
      const auto ob = ObstacleInfluence::compute(m, o);
      EXPECT_NEAR(ob.at({1, 1}), 1.0 / (1.0 + p.res * std::hypot(p.dx, p.dy)), 1e-12) << p.res << " " << p.r;
      // One lattice step further is outside.
      GridMap far(12, 12, p.res);
      far.set_blocked({2 + p.dx, 1 + p.dy});
      EXPECT_EQ(ObstacleDensity::compute(far, p.r, fm).at({1, 1}), 0.0);
      EXPECT_EQ(ObstacleInfluence::compute(far, o).at({1, 1}), 0.0);
    }
  }
}

// ---------------------------------------------------------------------------
// Physical-units options, the combined compute, local updates
// ---------------------------------------------------------------------------

namespace {

/// Documented tolerance of single-precision (FFT) area_fraction Ob: absolute.
constexpr double kAreaAbsTol = 1e-6;

/// Brute force over the *full* lattice disc of every cell: obstacle cells of the
/// map, plus (outside) every lattice cell off the map. Returns Ob (per_cell: the sum
/// of 1/(1+d); area_fraction: that sum over the sum Z over every lattice cell of the
/// disc) for every cell, row-major.
std::vector<double> brute_influence_opts(const GridMap& m, double trunc, ObScaling scaling, bool outside) {
  const double res = m.resolution();
  const int r = static_cast<int>(std::floor(trunc / res * (1.0 + 1e-9))) + 1;
  std::vector<double> out(m.cell_count(), 0.0);
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x) {
      double s = 0.0;
      double z = 0.0;
      for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx) {
          if (!within(res, dx, dy, trunc)) continue;
          const double k = 1.0 / (1.0 + res * std::sqrt(static_cast<double>(dx * dx + dy * dy)));
          z += k;
          const Cell c{x + dx, y + dy};
          if (m.in_bounds(c) ? m.blocked(c) : outside) s += k;
        }
      out[static_cast<std::size_t>(y) * m.width() + x] = scaling == ObScaling::area_fraction ? s / z : s;
    }
  return out;
}

/// Brute-force N_obs over the full disc (outside cells count when `outside`).
std::vector<std::int64_t> brute_counts(const GridMap& m, double radius, bool outside) {
  const double res = m.resolution();
  const int r = static_cast<int>(std::floor(radius / res * (1.0 + 1e-9))) + 1;
  std::vector<std::int64_t> out(m.cell_count(), 0);
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x) {
      std::int64_t n = 0;
      for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx) {
          if (!within(res, dx, dy, radius)) continue;
          const Cell c{x + dx, y + dy};
          if (m.in_bounds(c) ? m.blocked(c) : outside) ++n;
        }
      out[static_cast<std::size_t>(y) * m.width() + x] = n;
    }
  return out;
}

/// got vs want for Ob: exact zeros (and ones for area_fraction); per_cell and
/// double-precision paths 1e-9 relative; single-precision area_fraction 1e-6 absolute.
::testing::AssertionResult ob_close(double got, double want, bool single, bool area) {
  if (want == 0.0 || (area && want == 1.0)) {
    if (got == want) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "got " << got << " want exactly " << want;
  }
  if (single) {
    if (std::abs(got - want) <= kAreaAbsTol) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "got " << got << " want " << want << " (diff " << got - want << ")";
  }
  return close_rel(got, want);
}

/// A few maps of the seeded set (every 4th, plus the special ones): the brute force
/// over full discs is O(cells * disc).
std::vector<Case> option_maps() {
  std::vector<Case> all = test_maps();
  std::vector<Case> out;
  for (std::size_t i = 0; i < all.size(); ++i)
    if (i % 4 == 0 || i >= 120) out.push_back(std::move(all[i]));
  return out;
}

GridMap with_walls(Rng& rng, int w, int h, double res, double density) {
  GridMap m = random_map(rng, w, h, res, density);
  for (int x = 0; x < w; ++x) m.set_blocked({x, h / 3});
  for (int y = 0; y < h; ++y) m.set_blocked({w / 2, y});
  m.set_blocked({w / 4, h / 3}, false);  // a 1-pixel gap
  return m;
}

}  // namespace

TEST(ObstacleInfluence, OptionsMatchBruteForce) {
  const auto cases = option_maps();
  ASSERT_GE(cases.size(), 50u);
  for (const auto& [m, name] : cases) {
    SCOPED_TRACE(name);
    const double res = m.resolution();
    for (double trunc : {1.5 * res, 3.0 * res, 12.3 * res}) {
      for (ObScaling sc : {ObScaling::per_cell, ObScaling::area_fraction}) {
        for (bool outside : {false, true}) {
          if (sc == ObScaling::per_cell && !outside) continue;  // the original test covers it
          const std::vector<double> want = brute_influence_opts(m, trunc, sc, outside);
          for (FieldMethod fm : {FieldMethod::automatic, FieldMethod::direct, FieldMethod::fft}) {
            SCOPED_TRACE("trunc " + std::to_string(trunc) + " area " + std::to_string(sc == ObScaling::area_fraction) +
                         " outside " + std::to_string(outside) + " method " + std::to_string(static_cast<int>(fm)));
            ObstacleInfluenceOptions opt;
            opt.truncation_radius_m = trunc;
            opt.method = fm;
            opt.scaling = sc;
            opt.outside_is_obstacle = outside;
            const auto ob = ObstacleInfluence::compute(m, opt);
            EXPECT_EQ(ob.size(), m.padded_size());
            EXPECT_EQ(ob.options().scaling, sc);
            expect_zero_border(m, ob, name);
            // NB: automatic may pick either; single precision only for area_fraction by FFT.
            const bool single = sc == ObScaling::area_fraction && fm != FieldMethod::direct;
            for (int y = 0; y < m.height(); ++y)
              for (int x = 0; x < m.width(); ++x) {
                const double got = ob.at({x, y});
                ASSERT_TRUE(ob_close(got, want[static_cast<std::size_t>(y) * m.width() + x], single,
                                     sc == ObScaling::area_fraction))
                    << "cell " << x << "," << y;
                if (sc == ObScaling::area_fraction) ASSERT_TRUE(got >= 0.0 && got <= 1.0);
              }
          }
        }
      }
    }
  }
}

TEST(ObstacleInfluence, AreaFractionMeansTheSameAtAnyResolution) {
  // A half-plane wall: Ob at the same point in metres agrees across resolutions
  // (up to the lattice discretisation of the disc), while per_cell grows as 1/res^2.
  std::vector<double> area, literal;
  for (double res : {0.1, 0.05, 0.025}) {
    const int n = static_cast<int>(std::lround(4.0 / res));
    GridMap m(n, n, res);
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n / 2; ++x) m.set_blocked({x, y});
    ObstacleInfluenceOptions o;
    o.truncation_radius_m = 1.0;
    o.scaling = ObScaling::area_fraction;
    const Cell c{n / 2 + static_cast<int>(std::lround(0.3 / res)), n / 2};
    area.push_back(ObstacleInfluence::compute(m, o).at(c));
    o.scaling = ObScaling::per_cell;
    literal.push_back(ObstacleInfluence::compute(m, o).at(c));
  }
  EXPECT_NEAR(area[0], area[2], 0.03);
  EXPECT_NEAR(area[1], area[2], 0.015);
  EXPECT_GT(literal[2], 10.0 * literal[0]);  // 16x the cells per m^2
  // A cell deep inside obstacles is exactly 1; outside_is_obstacle makes the map
  // edge count like a wall.
  GridMap full(20, 20, 0.1);
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 20; ++x) full.set_blocked({x, y});
  ObstacleInfluenceOptions o;
  o.truncation_radius_m = 0.5;
  o.scaling = ObScaling::area_fraction;
  EXPECT_EQ(ObstacleInfluence::compute(full, o).at({10, 10}), 1.0);
  EXPECT_LT(ObstacleInfluence::compute(full, o).at({0, 0}), 0.5);
  o.outside_is_obstacle = true;
  for (FieldMethod fm : {FieldMethod::direct, FieldMethod::fft}) {
    o.method = fm;
    EXPECT_EQ(ObstacleInfluence::compute(full, o).at({0, 0}), 1.0);
    EXPECT_GT(ObstacleInfluence::compute(GridMap(20, 20, 0.1), o).at({0, 0}), 0.2);
    EXPECT_EQ(ObstacleInfluence::compute(GridMap(20, 20, 0.1), o).at({10, 10}), 0.0);
  }
}

TEST(ObstacleInfluence, SinglePrecisionErrorOnALargerMap) {
  // 300 x 450 cells, walls and 25 % clutter, r_t = 20 cells: the single-precision FFT
  // against the double direct sums, every cell.
  Rng rng(4242);
  const GridMap m = with_walls(rng, 300, 450, 0.05, 0.25);
  for (bool outside : {false, true}) {
    ObstacleInfluenceOptions o;
    o.truncation_radius_m = 1.0;
    o.scaling = ObScaling::area_fraction;
    o.outside_is_obstacle = outside;
    o.method = FieldMethod::direct;
    const auto exact = ObstacleInfluence::compute(m, o);
    o.method = FieldMethod::fft;
    const auto fft = ObstacleInfluence::compute(m, o);
    double worst = 0.0;
    for (std::size_t i = 0; i < exact.size(); ++i) {
      const double want = exact.values()[i];
      ASSERT_TRUE(ob_close(fft.values()[i], want, true, true)) << i;
      worst = std::max(worst, std::abs(fft.values()[i] - want));
    }
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", worst);
    RecordProperty(outside ? "max_abs_error_outside" : "max_abs_error", buf);
    EXPECT_LT(worst, 1e-6);
  }
}

TEST(ObstacleInfluence, RejectsOptionsWithoutFiniteTruncation) {
  GridMap m(3, 3);
  ObstacleInfluenceOptions o;
  o.scaling = ObScaling::area_fraction;
  for (double r : {0.0, kInf}) {
    o.truncation_radius_m = r;
    EXPECT_THROW(ObstacleInfluence::compute(m, o), InvalidInput) << r;
  }
  o.scaling = ObScaling::per_cell;
  o.outside_is_obstacle = true;
  for (double r : {0.0, kInf}) {
    o.truncation_radius_m = r;
    EXPECT_THROW(ObstacleInfluence::compute(m, o), InvalidInput) << r;
  }
  o.outside_is_obstacle = false;
  o.truncation_radius_m = kInf;  // the literal sum: accepted
  EXPECT_NO_THROW(ObstacleInfluence::compute(m, o));
  try {
    ObstacleInfluenceOptions a;
    a.scaling = ObScaling::area_fraction;
    ObstacleInfluence::compute(m, a);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("truncation_radius_m"), std::string::npos) << e.what();
  }
}

TEST(ObstacleDensity, OptionsMatchBruteForce) {
  const auto cases = option_maps();
  for (const auto& [m, name] : cases) {
    SCOPED_TRACE(name);
    const double res = m.resolution();
    for (double rc : {0.4, 2.0, 5.5, 17.0}) {
      const double r = rc * res;
      for (bool outside : {false, true}) {
        const std::vector<std::int64_t> want = brute_counts(m, r, outside);
        for (FieldMethod fm : {FieldMethod::automatic, FieldMethod::direct, FieldMethod::fft}) {
          SCOPED_TRACE("r " + std::to_string(r) + " outside " + std::to_string(outside) + " method " +
                       std::to_string(static_cast<int>(fm)));
          const auto e = ObstacleDensity::compute(m, DensityOptions{r, fm, outside});
          EXPECT_EQ(e.size(), m.padded_size());
          EXPECT_DOUBLE_EQ(e.radius_m(), r);
          const auto vals = e.values();
          ASSERT_EQ(vals.size(), m.padded_size());
          for (int y = 0; y < m.height(); ++y)
            for (int x = 0; x < m.width(); ++x) {
              const int idx = m.index({x, y});
              const std::int64_t n = want[static_cast<std::size_t>(y) * m.width() + x];
              ASSERT_EQ(static_cast<std::int64_t>(e.count_at_index(idx)), n) << "cell " << x << "," << y;
              ASSERT_EQ(e.at_index(idx), static_cast<double>(n) * e.scale());
              ASSERT_EQ(vals[static_cast<std::size_t>(idx)], e.at_index(idx));
            }
          for (std::size_t i = 0; i < vals.size(); ++i)
            if (!m.in_bounds(m.cell_of(static_cast<int>(i)))) ASSERT_EQ(e.counts()[i], 0u);
        }
      }
    }
  }
}

TEST(ObstacleDensity, ExactCountsOnALargerMapWithEveryMethod) {
  Rng rng(977);
  const GridMap m = with_walls(rng, 400, 500, 0.03, 0.3);
  for (bool outside : {false, true}) {
    const auto direct = ObstacleDensity::compute(m, DensityOptions{1.0, FieldMethod::direct, outside});
    const auto fft = ObstacleDensity::compute(m, DensityOptions{1.0, FieldMethod::fft, outside});
    EXPECT_EQ(direct.counts(), fft.counts()) << outside;
  }
  EXPECT_THROW(ObstacleDensity::compute(m, DensityOptions{}), InvalidInput);  // radius_m is required
}

TEST(Fields, CombinedEqualsSeparate) {
  Rng rng(31337);
  for (int i = 0; i < 24; ++i) {
    const int w = static_cast<int>(rng.uniform_int(1, 80));
    const int h = static_cast<int>(rng.uniform_int(1, 80));
    const double res = i % 2 == 0 ? 0.05 : 0.5;
    const GridMap m = random_map(rng, w, h, res, rng.uniform(0.0, 0.6));
    for (ObScaling sc : {ObScaling::per_cell, ObScaling::area_fraction}) {
      for (bool outside : {false, true}) {
        for (double tr : {0.0, 4.0 * res, 11.0 * res}) {
          if (tr == 0.0 && (outside || sc == ObScaling::area_fraction)) continue;
          SCOPED_TRACE(std::to_string(i) + " sc " + std::to_string(static_cast<int>(sc)) + " outside " +
                       std::to_string(outside) + " tr " + std::to_string(tr));
          ObstacleInfluenceOptions o;
          o.truncation_radius_m = tr;
          o.scaling = sc;
          o.outside_is_obstacle = outside;
          o.method = FieldMethod::fft;
          const DensityOptions d{7.0 * res, FieldMethod::fft, outside};
          const InfluenceAndDensity both = compute_influence_and_density(m, o, d);
          const auto ob = ObstacleInfluence::compute(m, o);
          const auto e = ObstacleDensity::compute(m, d);
          ASSERT_EQ(both.density.counts(), e.counts());
          ASSERT_EQ(both.density.radius_m(), d.radius_m);
          ASSERT_EQ(both.influence.size(), m.padded_size());
          const bool single = sc == ObScaling::area_fraction;
          for (std::size_t k = 0; k < ob.size(); ++k) ASSERT_TRUE(ob_close(both.influence.values()[k], ob.values()[k], single, single)) << k;
          if (tr == 0.0) ASSERT_EQ(both.influence.values(), ob.values());  // the literal path, bit for bit
        }
      }
    }
  }
}

TEST(Fields, LocalUpdatesEqualFullRecompute) {
  Rng rng(8080);
  for (int i = 0; i < 30; ++i) {
    const int w = static_cast<int>(rng.uniform_int(1, 70));
    const int h = static_cast<int>(rng.uniform_int(1, 70));
    const double res = i % 3 == 0 ? 1.0 : 0.1;
    GridMap m = random_map(rng, w, h, res, i % 5 == 0 ? 0.0 : rng.uniform(0.0, 0.3));
    SCOPED_TRACE("map " + std::to_string(i) + " " + std::to_string(w) + "x" + std::to_string(h));
    const double cap = (i % 4 == 0 ? kInf : rng.uniform(1.0, 8.0) * res);
    std::vector<ObstacleInfluenceOptions> obo(5);
    obo[1].truncation_radius_m = 3.0 * res;
    obo[2].truncation_radius_m = 6.5 * res;
    obo[2].scaling = ObScaling::area_fraction;
    obo[3].truncation_radius_m = 4.0 * res;
    obo[3].scaling = ObScaling::area_fraction;
    obo[3].outside_is_obstacle = true;
    obo[3].method = FieldMethod::fft;
    obo[4].truncation_radius_m = 2.0 * res;
    obo[4].outside_is_obstacle = true;
    obo[4].method = FieldMethod::direct;
    const std::vector<DensityOptions> eo = {{2.0 * res, FieldMethod::automatic, false},
                                            {5.0 * res, FieldMethod::fft, true}};
    DistanceField df = DistanceField::compute(m);
    std::vector<ObstacleInfluence> obs;
    for (const auto& o : obo) obs.push_back(ObstacleInfluence::compute(m, o));
    std::vector<ObstacleDensity> es;
    for (const auto& o : eo) es.push_back(ObstacleDensity::compute(m, o));
    for (int batch = 0; batch < 4; ++batch) {
      std::vector<Cell> added;
      const int n = static_cast<int>(rng.uniform_int(0, 12));
      for (int k = 0; k < n; ++k) {
        const Cell c{static_cast<int>(rng.uniform_int(0, w - 1)), static_cast<int>(rng.uniform_int(0, h - 1))};
        if (m.blocked(c)) continue;
        m.set_blocked(c);
        added.push_back(c);
        if (k % 3 == 0) added.push_back(c);  // duplicates are ignored
      }
      df.update(m, added, cap);
      for (auto& o : obs) o.update(m, added);
      for (auto& e : es) e.update(m, added);
      // DistanceField: exact below the cap, >= cap elsewhere.
      const DistanceField want_df = DistanceField::compute(m);
      EXPECT_EQ(df.has_obstacles(), want_df.has_obstacles());
      for (std::size_t k = 0; k < m.padded_size(); ++k) {
        const double want = want_df.values()[k];
        if (want < cap) {
          ASSERT_EQ(df.values()[k], want) << "batch " << batch << " idx " << k;
        } else {
          ASSERT_GE(df.values()[k], cap) << "batch " << batch << " idx " << k;
        }
      }
      for (std::size_t j = 0; j < obo.size(); ++j) {
        SCOPED_TRACE("ob options " + std::to_string(j));
        const auto want = obo[j].truncation_radius_m == 0.0
                              ? brute_influence(m, obstacles_of(m), 0.0)
                              : brute_influence_opts(m, obo[j].truncation_radius_m, obo[j].scaling,
                                                     obo[j].outside_is_obstacle);
        const bool single = obo[j].scaling == ObScaling::area_fraction;
        for (int y = 0; y < h; ++y)
          for (int x = 0; x < w; ++x) {
            const double wv = want[static_cast<std::size_t>(y) * w + x];
            const double got = obs[j].at({x, y});
            // NB: after increments a 0 or 1 is only approximately so.
            if (single) {
              ASSERT_NEAR(got, wv, kAreaAbsTol) << x << "," << y;
            } else {
              ASSERT_TRUE(close_rel(got, wv) || std::abs(got - wv) <= 1e-12) << x << "," << y;
            }
          }
        const auto full = ObstacleInfluence::compute(m, obo[j]);
        for (std::size_t k = 0; k < full.size(); ++k)
          ASSERT_NEAR(obs[j].values()[k], full.values()[k], single ? 2 * kAreaAbsTol : 1e-9 * std::max(1.0, full.values()[k]));
      }
      for (std::size_t j = 0; j < eo.size(); ++j) ASSERT_EQ(es[j].counts(), ObstacleDensity::compute(m, eo[j]).counts()) << j;
    }
  }
}

TEST(Fields, DistanceFieldUpdatesOneCellAtATime) {
  Rng rng(1357);
  for (int i = 0; i < 6; ++i) {
    GridMap m = random_map(rng, 30 + 5 * i, 41 - 3 * i, 0.2, 0.05);
    DistanceField exact = DistanceField::compute(m);
    DistanceField capped = exact;
    const double cap = 1.1;
    for (int k = 0; k < 25; ++k) {
      const Cell c{static_cast<int>(rng.uniform_int(0, m.width() - 1)), static_cast<int>(rng.uniform_int(0, m.height() - 1))};
      if (m.blocked(c)) continue;
      m.set_blocked(c);
      const std::vector<Cell> one = {c};
      exact.update(m, one, kInf);
      capped.update(m, one, cap);
      const DistanceField want = DistanceField::compute(m);
      ASSERT_EQ(exact.values(), want.values()) << i << " " << k;
      for (std::size_t j = 0; j < want.values().size(); ++j) {
        if (want.values()[j] < cap) {
          ASSERT_EQ(capped.values()[j], want.values()[j]);
        } else {
          ASSERT_GE(capped.values()[j], cap);
        }
      }
    }
  }
}

TEST(Fields, UpdateRejectsBadInput) {
  GridMap m(6, 5, 0.5);
  m.set_blocked({2, 2});
  DistanceField df = DistanceField::compute(m);
  ObstacleInfluenceOptions o;
  o.truncation_radius_m = 1.0;
  ObstacleInfluence ob = ObstacleInfluence::compute(m, o);
  ObstacleDensity e = ObstacleDensity::compute(m, 1.0);
  const std::vector<Cell> free_cell = {{0, 0}};
  const std::vector<Cell> off_map = {{6, 0}};
  EXPECT_THROW(df.update(m, free_cell, 1.0), InvalidInput);
  EXPECT_THROW(ob.update(m, off_map), InvalidInput);
  EXPECT_THROW(e.update(m, free_cell), InvalidInput);
  const std::vector<Cell> ok = {{2, 2}};
  EXPECT_THROW(df.update(m, ok, std::nan("")), InvalidInput);
  EXPECT_THROW(df.update(m, ok, 0.0), InvalidInput);
  GridMap other(7, 5, 0.5);
  other.set_blocked({2, 2});
  EXPECT_THROW(df.update(other, ok, 1.0), InvalidInput);
  EXPECT_THROW(ob.update(other, ok), InvalidInput);
  EXPECT_THROW(e.update(other, ok), InvalidInput);
}

TEST(Fields, ConcurrentEngineComputesAreSafe) {
  // The compact-kernel engine caches FFTW plans process-wide: concurrent first uses
  // of new sizes must plan safely and give the serial results.
  Rng rng(2468);
  std::vector<GridMap> maps;
  for (int i = 0; i < 8; ++i) maps.push_back(random_map(rng, 40 + 7 * i, 60 - 3 * i, 0.05, 0.3));
  ObstacleInfluenceOptions o;
  o.truncation_radius_m = 0.4;
  o.scaling = ObScaling::area_fraction;
  o.outside_is_obstacle = true;
  o.method = FieldMethod::fft;
  const DensityOptions d{0.3, FieldMethod::fft, true};
  std::vector<std::vector<double>> got_ob(maps.size());
  std::vector<std::vector<std::uint32_t>> got_e(maps.size());
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int rep = 0; rep < 5; ++rep)
        for (std::size_t i = static_cast<std::size_t>(t); i < maps.size(); i += 4) {
          const InfluenceAndDensity f = compute_influence_and_density(maps[i], o, d);
          got_ob[i] = f.influence.values();
          got_e[i] = f.density.counts();
        }
    });
  for (auto& th : threads) th.join();
  for (std::size_t i = 0; i < maps.size(); ++i) {
    const InfluenceAndDensity want = compute_influence_and_density(maps[i], o, d);
    EXPECT_EQ(got_ob[i], want.influence.values()) << "map " << i;
    EXPECT_EQ(got_e[i], want.density.counts()) << "map " << i;
  }
}
