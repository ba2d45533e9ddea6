/// The shared ROS facility maps (Nav2's depot, tb3_sandbox, map_circular,
/// smoothers_world; 0.05 m): 20 seeded start/goal pairs each, robot radius 0.3 m.
/// Every planner's path keeps R (independent brute force); improved + Bezier stays
/// close to the shortest path on the same configuration space; the smoother
/// succeeds; the improved planner keeps more clearance than the traditional one.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "chargenav/core/random.hpp"
#include "chargenav/grid/map_io.hpp"
#include "chargenav/metrics/path_metrics.hpp"
#include "chargenav/search/config_space.hpp"
#include "chargenav/search/planner.hpp"
#include "chargenav/smooth/smoother.hpp"
#include "robot_size_util.hpp"

namespace chargenav {
namespace {

constexpr double kR = 0.3;

std::string ros_map(const std::string& name) {
  const std::string p = std::string(CHARGENAV_SHARED_DATA) + "/ros/" + name + ".yaml";
  if (!std::filesystem::exists(p))
    throw std::runtime_error("third-party data missing: " + p + " (the repository's data/third_party)");
  return p;
}

struct Pair {
  Cell s, g;
};

/// 20 seeded pairs, both with clearance >= R + 0.2 (edge counted), >= 3 m apart,
/// connected on the configuration space of R.
std::vector<Pair> seeded_pairs(const GridMap& m, const DistanceField& f, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Cell> good;
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x)
      if (m.is_free({x, y}) && cell_clearance_with_edge(m, f, {x, y}) >= kR + 0.2) good.push_back({x, y});
  // NB: jps (optimal, need_both, as every R > 0 search) only answers "connected?" here, fast.
  SearchOptions o = default_options(PlannerKind::jps);
  o.robot_radius_m = kR;
  MapFields fields;
  fields.clearance = f;
  fields.padded_size = m.padded_size();
  Planner check(m, o, &fields);
  std::vector<Pair> out;
  for (int tries = 0; out.size() < 20 && tries < 20000; ++tries) {
    const Cell s = good[static_cast<std::size_t>(rng.uniform_int(0, static_cast<std::int64_t>(good.size()) - 1))];
    const Cell g = good[static_cast<std::size_t>(rng.uniform_int(0, static_cast<std::int64_t>(good.size()) - 1))];
    if (distance(m.cell_center(s), m.cell_center(g)) < 3.0) continue;
    if (!check.plan(s, g).found) continue;
    out.push_back({s, g});
  }
  return out;
}

class RealMap : public ::testing::TestWithParam<std::string> {};

TEST_P(RealMap, PlansForTheRobotAndStaysNearTheShortestPath) {
  const LoadedMap lm = load_map(ros_map(GetParam()));
  const GridMap& m = lm.grid;
  SearchOptions imp = default_options(PlannerKind::improved);
  imp.robot_radius_m = kR;
  const MapFields fields = MapFields::compute(m, imp);
  const std::vector<Pair> pairs = seeded_pairs(m, fields.clearance, 7);
  ASSERT_EQ(pairs.size(), 20u) << GetParam();

  std::vector<Planner> planners;
  const PlannerKind kinds[] = {PlannerKind::traditional, PlannerKind::improved, PlannerKind::dijkstra,
                               PlannerKind::reference8};
  for (PlannerKind k : kinds) {
    SearchOptions o = default_options(k);
    o.robot_radius_m = kR;
    if (k == PlannerKind::improved) o = imp;
    planners.emplace_back(m, o, &fields);
  }
  SmoothOptions so;
  so.robot_radius_m = kR;
  so.outside = OutsideMap::blocked;
  MetricOptions mo;
  mo.outside = OutsideMap::blocked;

  int smooth_ok = 0;
  double ratio_sum = 0.0, ratio_max = 0.0, clear_trad = 0.0, clear_imp = 0.0;
  for (const Pair& p : pairs) {
    double dijkstra_len = 0.0;
    std::vector<Vec2> improved_path;
    for (std::size_t k = 0; k < planners.size(); ++k) {
      const PlanResult r = planners[k].plan(p.s, p.g);
      ASSERT_TRUE(r.found) << GetParam() << " " << to_string(kinds[k]) << ": " << r.message;
      // 1. The grid path keeps R from every obstacle square and the edge.
      const double c = test::brute_force_min_clearance(m, r.path, kR + 0.5);
      ASSERT_GE(c, kR - 1e-9) << GetParam() << " " << to_string(kinds[k]);
      if (kinds[k] == PlannerKind::dijkstra) dijkstra_len = r.length_m;
      if (kinds[k] == PlannerKind::improved) {
        improved_path = r.path;
        clear_imp += mean_clearance(m, fields.clearance, r.path, mo);
      }
      if (kinds[k] == PlannerKind::traditional) clear_trad += mean_clearance(m, fields.clearance, r.path, mo);
    }
    // 2. improved + Bezier: safe, and close to the shortest length on the space.
    const SmoothResult sm = smooth_segmented_bezier(m, fields.clearance, improved_path, so);
    if (sm.status == SmoothStatus::ok) ++smooth_ok;
    const double c = test::brute_force_min_clearance(m, sm.path, kR + 0.5);
    ASSERT_GE(c, kR - 1e-6) << GetParam() << " smoothed, status " << to_string(sm.status);
    const double ratio = sm.length_m / dijkstra_len;
    ratio_sum += ratio;
    ratio_max = std::max(ratio_max, ratio);
  }
  const double n = static_cast<double>(pairs.size());
  std::printf("%s: improved+Bezier / Dijkstra mean %.4f max %.4f; smoothing ok %d/20; mean clearance "
              "traditional %.3f m, improved %.3f m\n",
              GetParam().c_str(), ratio_sum / n, ratio_max, smooth_ok, clear_trad / n, clear_imp / n);
  EXPECT_LE(ratio_max, 1.15) << GetParam();
  EXPECT_LE(ratio_sum / n, 1.08) << GetParam();
  EXPECT_GE(smooth_ok, 19) << GetParam();  // >= 95 %
  EXPECT_GT(clear_imp, clear_trad) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(Ros, RealMap, ::testing::Values("depot", "tb3_sandbox", "map_circular", "smoothers_world"));

}  // namespace
}  // namespace chargenav
