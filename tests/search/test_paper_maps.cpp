// The paper's claim on its own maps (Zhu & Chen 2025, Tables 1-4): with the
// default options, the improved planner's minimum safety distance is >= the
// traditional one's and its collision share is <= it. Measured here with the
// exact segment clearance (grid/clearance.hpp); the metrics module reports the
// same figures with its own definitions (docs/metrics.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "chargenav/grid/clearance.hpp"
#include "chargenav/grid/map_io.hpp"
#include "chargenav/search/planner.hpp"

using namespace chargenav;

namespace {

std::vector<std::string> paper_maps() {
  std::vector<std::string> out;
  const std::filesystem::path dir = std::filesystem::path(CHARGENAV_SOURCE_DIR) / "data" / "maps";
  if (std::filesystem::is_directory(dir))
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
      const std::string name = e.path().filename().string();
      if (name.rfind("paper_", 0) == 0 && e.path().extension() == ".txt") out.push_back(e.path().string());
    }
  std::sort(out.begin(), out.end());
  return out;
}

struct Safety {
  double min_clearance = std::numeric_limits<double>::infinity();  ///< m, over the continuous path
  double touching_share = 0.0;  ///< share of segments within 1e-9 m of an obstacle
};

Safety safety(const GridMap& m, const PlanResult& r) {
  const DistanceField df = DistanceField::compute(m);
  const ClearanceQuery q(m, df);
  Safety s;
  std::size_t touching = 0;
  for (std::size_t i = 1; i < r.path.size(); ++i) {
    const double c = q.segment(r.path[i - 1], r.path[i]);
    s.min_clearance = std::min(s.min_clearance, c);
    touching += c <= 1e-9;
  }
  if (r.path.size() > 1) s.touching_share = static_cast<double>(touching) / static_cast<double>(r.path.size() - 1);
  return s;
}

}  // namespace

TEST(PaperMaps, ImprovedIsAtLeastAsSafeAsTraditional) {
  const auto maps = paper_maps();
  ASSERT_FALSE(maps.empty()) << "no data/maps/paper_*.txt under " << CHARGENAV_SOURCE_DIR;
  for (const std::string& path : maps) {
    const LoadedMap lm = load_text_grid(path);
    ASSERT_TRUE(lm.start && lm.goal) << path << " has no S/G marks";
    const PlanResult tr = plan_path(lm.grid, *lm.start, *lm.goal, paper_options(PlannerKind::traditional));
    const PlanResult im = plan_path(lm.grid, *lm.start, *lm.goal, paper_options(PlannerKind::improved));
    ASSERT_TRUE(tr.found) << path;
    ASSERT_TRUE(im.found) << path;
    const Safety st = safety(lm.grid, tr), si = safety(lm.grid, im);
    EXPECT_GE(si.min_clearance, st.min_clearance) << path;
    EXPECT_GE(si.min_clearance, 0.5 * lm.grid.resolution() - 1e-12) << path;  // half a cell (Table 1: 0.5 m)
    EXPECT_LE(si.touching_share, st.touching_share) << path;
    // The cost placement reading keeps the same guarantees.
    SearchOptions oc = paper_options(PlannerKind::improved);
    oc.improved.ob_placement = ObPlacement::cost;
    const PlanResult ic = plan_path(lm.grid, *lm.start, *lm.goal, oc);
    ASSERT_TRUE(ic.found) << path;
    EXPECT_GE(safety(lm.grid, ic).min_clearance, st.min_clearance) << path;
  }
}
