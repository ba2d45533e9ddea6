// Tests of the improved A*'s ablation (include/chargenav/experiments/ablation.hpp)
// and of summarize_times (stats.hpp): cross-checks on seeded random maps.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "chargenav/core/error.hpp"
#include "chargenav/core/random.hpp"
#include "chargenav/experiments/ablation.hpp"
#include "chargenav/grid/random_map.hpp"

using namespace chargenav;

namespace {

struct Case {
  GridMap map;
  Cell start, goal;
};

std::vector<Case> random_cases(int n, std::uint64_t seed) {
  std::vector<Case> out;
  Rng rng(seed);
  while (static_cast<int>(out.size()) < n) {
    RandomMapOptions o;
    o.width = static_cast<int>(rng.uniform_int(6, 24));
    o.height = static_cast<int>(rng.uniform_int(6, 24));
    o.obstacle_ratio = rng.uniform(0.05, 0.4);
    o.seed = rng.uniform_int(1, 1 << 30);
    GridMap m = make_random_map(o);
    const auto pair = pick_connected_pair(m, rng, (o.width + o.height) / 3);
    if (pair) out.push_back({std::move(m), pair->first, pair->second});
  }
  return out;
}

MetricOptions collision_disc(const GridMap& m) {
  MetricOptions c;
  c.robot_radius_m = 0.25 * m.resolution();
  return c;
}

}  // namespace

TEST(Ablation, VariantsAreTheFullFactorialWithUniqueNames) {
  const auto v = astar_ablation_variants();
  ASSERT_EQ(v.size(), 3u + 3u * 3u * 2u);
  std::set<std::string> names;
  for (const auto& x : v) names.insert(x.name);
  EXPECT_EQ(names.size(), v.size());
  for (const auto& x : v) EXPECT_NO_THROW(validate(x.search)) << x.name;
  EXPECT_THROW(improved_variant(CornerRule::allow, "bogus", true), InvalidInput);
}

// Improved with Ob off and fixed weights is F = G + H: traditional A* with the same
// corner rule, on every map (same length and node count).
TEST(Ablation, ObOffFixedWeightsIsTraditionalAStar) {
  for (const Case& c : random_cases(120, 7)) {
    for (CornerRule r : {CornerRule::allow, CornerRule::need_one, CornerRule::need_both}) {
      const std::vector<AblationVariant> v = {traditional_variant(r), improved_variant(r, "off", false)};
      const auto rows = run_ablation(c.map, c.start, c.goal, v, {}, collision_disc(c.map));
      ASSERT_EQ(rows.size(), 2u);
      EXPECT_EQ(rows[0].found, rows[1].found);
      EXPECT_NEAR(rows[0].length_m, rows[1].length_m, 1e-9) << to_string(r);
      EXPECT_EQ(rows[0].expanded, rows[1].expanded) << to_string(r);
    }
  }
}

// Every variant's path is at least the shortest one under its corner rule, and every
// need_both path keeps half a cell from the obstacles (the 0.5 m of the paper maps).
TEST(Ablation, NoVariantBeatsTheShortestAndNeedBothKeepsHalfACell) {
  std::vector<AblationVariant> v = astar_ablation_variants();
  for (CornerRule r : {CornerRule::allow, CornerRule::need_one, CornerRule::need_both}) v.push_back(shortest_variant(r));
  for (const Case& c : random_cases(40, 11)) {
    const auto rows = run_ablation(c.map, c.start, c.goal, v, {}, collision_disc(c.map));
    ASSERT_EQ(rows.size(), v.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
      ASSERT_TRUE(rows[i].found) << v[i].name;  // 4-connected pair: reachable under every rule
      const std::string shortest = "shortest " + std::string(to_string(v[i].corner));
      const auto it = std::find_if(rows.begin(), rows.end(), [&](const AblationRow& r) { return r.variant == shortest; });
      ASSERT_NE(it, rows.end());
      EXPECT_GE(rows[i].length_m, it->length_m - 1e-9) << v[i].name;
      if (v[i].corner == CornerRule::need_both) {
        EXPECT_GE(rows[i].min_clearance_m, 0.5 * c.map.resolution() - 1e-9) << v[i].name;
        EXPECT_EQ(rows[i].collision_rate, 0.0) << v[i].name;
      }
    }
  }
}

TEST(Stats, SummarizeTimesAgreesWithSortingByHand) {
  Rng rng(3);
  for (int k = 0; k < 300; ++k) {
    const int n = static_cast<int>(rng.uniform_int(1, 40));
    std::vector<double> t;
    for (int i = 0; i < n; ++i) t.push_back(rng.uniform(0.0, 1.0));
    const TimingSummary s = summarize_times(t);
    std::vector<double> sorted = t;
    std::sort(sorted.begin(), sorted.end());
    // The median: at least half the values are <= it and at least half >= it.
    const auto le = std::count_if(t.begin(), t.end(), [&](double x) { return x <= s.median_s + 1e-15; });
    const auto ge = std::count_if(t.begin(), t.end(), [&](double x) { return x >= s.median_s - 1e-15; });
    EXPECT_GE(2 * le, n);
    EXPECT_GE(2 * ge, n);
    EXPECT_EQ(s.min_s, sorted.front());
    EXPECT_EQ(s.max_s, sorted.back());
    EXPECT_EQ(s.n, static_cast<std::size_t>(n));
  }
  EXPECT_TRUE(std::isnan(summarize_times({}).median_s));
  const std::vector<double> bad{1.0, std::nan("")};
  EXPECT_THROW(summarize_times(bad), InvalidInput);
  int calls = 0;
  const TimingSummary r = time_repeated(21, [&] { return double(++calls); });
  EXPECT_EQ(calls, 21);
  EXPECT_EQ(r.median_s, 11.0);
}
