// The planner comparison (include/chargenav/experiments/planner_comparison.hpp):
// every row cross-checked against the planner, the smoother and the metric policy
// called directly.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "chargenav/core/error.hpp"
#include "chargenav/experiments/planner_comparison.hpp"
#include "chargenav/grid/fields.hpp"
#include "chargenav/grid/map_io.hpp"

using namespace chargenav;

namespace {

LoadedMap paper_map(const std::string& name) {
  return load_map(std::string(CHARGENAV_SOURCE_DIR) + "/data/maps/paper_" + name + ".txt");
}

ComparisonOptions paper_options(int reps = 1) {
  ComparisonOptions o;
  for (const PlannerKind k : kComparedPlanners) o.planners.push_back(default_options(k));
  o.reps = reps;
  return o;
}

/// Largest per-channel difference (0..255) between the rendered pixel at world point
/// `world` and `col` (px: render_to_pixels' raster of width w, L its layout).
int pixel_diff(const std::vector<std::uint32_t>& px, int w, const FigureLayout& L, Vec2 world, Rgb col) {
  const Vec2 p = L.to_pixel(world);
  const std::uint32_t v = px[static_cast<std::size_t>(std::floor(p.y)) * static_cast<std::size_t>(w) +
                             static_cast<std::size_t>(std::floor(p.x))];
  const auto ch = [](double x) { return static_cast<int>(std::lround(255.0 * x)); };
  return std::max({std::abs(static_cast<int>((v >> 16) & 0xFF) - ch(col.r)),
                   std::abs(static_cast<int>((v >> 8) & 0xFF) - ch(col.g)),
                   std::abs(static_cast<int>(v & 0xFF) - ch(col.b))});
}

}  // namespace

TEST(PlannerComparison, RowsAreThePlannersThenBezierEachAsIfRunAlone) {
  const ComparisonOptions opt = paper_options(3);
  const PlannerComparison c = run_planner_comparison(paper_map("20x20"), opt);
  ASSERT_EQ(c.rows.size(), 5u);
  const char* names[] = {"reference8", "traditional", "improved", "dijkstra", "bezier"};
  for (std::size_t i = 0; i < 5; ++i) EXPECT_EQ(c.rows[i].name, names[i]);
  ASSERT_TRUE(c.map.start && c.map.goal);
  EXPECT_EQ(c.start, *c.map.start);
  EXPECT_EQ(c.goal, *c.map.goal);
  const DistanceField field = DistanceField::compute(c.map.grid);
  for (std::size_t i = 0; i < 4; ++i) {
    const PlannerRun& r = c.rows[i];
    // The same search without the shared fields gives the same path and count.
    Planner p(c.map.grid, opt.planners[i]);
    const PlanResult direct = p.plan(c.start, c.goal);
    ASSERT_EQ(r.found, direct.found) << r.name;
    EXPECT_EQ(r.path, direct.path) << r.name;
    EXPECT_EQ(r.expanded, direct.stats.expanded) << r.name;
    const PathMetrics m = opt.metrics.measure(c.map.grid, field, direct.path);
    EXPECT_DOUBLE_EQ(r.metrics.length_m, m.length_m) << r.name;
    EXPECT_DOUBLE_EQ(r.metrics.collision_rate, m.collision_rate) << r.name;
    EXPECT_DOUBLE_EQ(r.metrics.min_clearance_m, m.min_clearance_m) << r.name;
    EXPECT_EQ(r.timing.n, 3u);
    EXPECT_DOUBLE_EQ(r.time_s, r.timing.median_s);
    EXPECT_EQ(r.timing_with_fields.has_value(), needs_obstacle_fields(opt.planners[i])) << r.name;
  }
  // Dijkstra is the optimum of its own move set: no planner on the same moves is shorter.
  const PlannerRun& dij = c.found_row("dijkstra");
  EXPECT_LE(dij.metrics.length_m, c.found_row("traditional").metrics.length_m + 1e-9);
  // Bezier: the smoothing of the improved path, timed on top of its search.
  const PlannerRun& bez = c.found_row("bezier");
  ASSERT_TRUE(bez.smooth);
  const SmoothResult s = smooth_segmented_bezier(c.map.grid, field, c.found_row("improved").path, opt.smooth);
  EXPECT_EQ(bez.path, s.path);
  EXPECT_DOUBLE_EQ(bez.time_s, c.found_row("improved").time_s + bez.timing.median_s);
  EXPECT_LT(bez.metrics.length_m, c.found_row("improved").metrics.length_m);
}

TEST(PlannerComparison, TheMetricPolicyDecidesTheCollisionDisc) {
  ComparisonOptions point = paper_options(), wide = paper_options();
  wide.metrics.collision_radius_m = 0.45;
  const PlannerComparison a = run_planner_comparison(paper_map("10x10"), point);
  const PlannerComparison b = run_planner_comparison(paper_map("10x10"), wide);
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    EXPECT_EQ(a.rows[i].path, b.rows[i].path);
    EXPECT_DOUBLE_EQ(a.rows[i].metrics.min_clearance_m, b.rows[i].metrics.min_clearance_m);
    EXPECT_GE(b.rows[i].metrics.collision_rate, a.rows[i].metrics.collision_rate);
  }
}

TEST(PlannerComparison, StartAndGoalCanBeGivenAndAreRequired) {
  LoadedMap m = paper_map("10x10");
  const Cell s{0, 0}, g{9, 9};
  ASSERT_FALSE(m.grid.blocked(s));
  ASSERT_FALSE(m.grid.blocked(g));
  const PlannerComparison c = run_planner_comparison(m, paper_options(), s, g);
  EXPECT_EQ(c.start, s);
  EXPECT_EQ(c.found_row("traditional").path.front(), m.grid.cell_center(s));
  m.start.reset();
  EXPECT_THROW(run_planner_comparison(m, paper_options()), InvalidInput);
  EXPECT_THROW(run_planner_comparison(paper_map("10x10"), ComparisonOptions{}), InvalidInput);
  ComparisonOptions twice = paper_options();
  twice.planners.push_back(twice.planners.front());
  EXPECT_THROW(run_planner_comparison(paper_map("10x10"), twice), InvalidInput);
}

TEST(PlannerComparison, FoundRowNamesTheMapAndTheMissingRow) {
  ComparisonOptions o;
  o.planners = {default_options(PlannerKind::traditional)};  // no improved: no bezier row
  const PlannerComparison c = run_planner_comparison(paper_map("15x15"), o);
  ASSERT_EQ(c.rows.size(), 1u);
  EXPECT_EQ(c.find("bezier"), nullptr);
  try {
    (void)c.found_row("bezier");
    FAIL() << "no bezier row";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("paper_15x15"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bezier"), std::string::npos) << e.what();
  }
}

TEST(PlannerComparison, FigureDrawsTheFoundRowsInThePaperColours) {
  const PlannerComparison c = run_planner_comparison(paper_map("20x20"), paper_options());
  const Figure f = comparison_figure(c, {"traditional", "improved", "bezier", "nonexistent"}, "t");
  EXPECT_EQ(f.map, &c.map.grid);
  ASSERT_EQ(f.paths.size(), 3u);
  EXPECT_EQ(f.paths[0].color, colors::yellow);
  EXPECT_EQ(f.paths[1].color, colors::purple);
  EXPECT_EQ(f.paths[2].color, colors::red);
  EXPECT_EQ(f.paths[1].points, c.found_row("improved").path);
  ASSERT_EQ(f.markers.size(), 2u);
  EXPECT_EQ(f.markers[0].at, c.map.grid.cell_center(c.start));
  EXPECT_EQ(f.markers[1].at, c.map.grid.cell_center(c.goal));
  EXPECT_EQ(f.opt.axis_units, AxisUnits::cells);  // a paper grid: its 1-based cells
  EXPECT_NO_THROW(figure_layout(f));
}

// Issue 23: `compare --figure` (comparison_figure with no names and the planning radius)
// draws every row of the table, Dijkstra included, the no-go band with a legend entry,
// and axis captions. Read back from the pixels: free cells closer than R to an obstacle
// show the band's grey, free cells well clear of every obstacle and of the edge are white.
TEST(PlannerComparison, CompareFigureDrawsEveryRowAndTheNoGoBand) {
  // A 6 x 4 m hall of 0.1 m cells with two blocks between start and goal.
  LoadedMap m;
  m.grid = GridMap(60, 40, 0.1);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 60; ++x)
      if ((x >= 18 && x < 24 && y < 26) || (x >= 36 && x < 42 && y >= 14)) m.grid.set_blocked({x, y});
  m.start = Cell{6, 6};
  m.goal = Cell{54, 34};
  m.source = "hall";
  const double R = 0.35;
  ComparisonOptions opt = paper_options();
  for (SearchOptions& o : opt.planners) o.robot_radius_m = R;
  const PlannerComparison c = run_planner_comparison(m, opt);
  const Figure f = comparison_figure(c, {}, "t", R);
  std::vector<std::string> want;
  for (const PlannerRun& r : c.rows)
    if (r.found) want.push_back(r.name);
  ASSERT_GE(want.size(), 4u);
  ASSERT_EQ(f.paths.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_EQ(f.paths[i].points, c.found_row(want[i]).path) << want[i];
  const std::vector<LegendEntry> legend = figure_legend(f);
  auto label = [&](const std::string& l) {
    for (const LegendEntry& e : legend)
      if (e.label == l) return true;
    return false;
  };
  EXPECT_TRUE(label("Dijkstra"));
  for (const PathLayer& p : f.paths) EXPECT_TRUE(label(p.label)) << p.label;
  ASSERT_TRUE(f.heat.has_value());
  EXPECT_TRUE(label("no-go for R = 0.35 m"));
  EXPECT_EQ(f.opt.x_label, "x [cell]");  // a small map: the paper's cell axes, captioned
  // The pixels.
  const FigureLayout L = figure_layout(f);
  int w = 0, h = 0;
  const std::vector<std::uint32_t> px = render_to_pixels(f, w, h);
  Rgb band{};
  for (const LegendEntry& e : legend)
    if (e.kind == "heat") band = e.color;
  auto diff = [&](Vec2 world, Rgb col) { return pixel_diff(px, w, L, world, col); };
  auto on_a_path = [&](Cell q) {
    const Vec2 cc = c.map.grid.cell_center(q);
    for (const PathLayer& p : f.paths)
      for (Vec2 v : p.points)
        if (std::hypot(v.x - cc.x, v.y - cc.y) < 0.15) return true;
    return std::hypot(cc.x - c.map.grid.cell_center(c.start).x, cc.y - c.map.grid.cell_center(c.start).y) < 0.4 ||
           std::hypot(cc.x - c.map.grid.cell_center(c.goal).x, cc.y - c.map.grid.cell_center(c.goal).y) < 0.4;
  };
  const GridMap& g = c.map.grid;
  const DistanceField field = DistanceField::compute(g);
  int shaded = 0, white = 0;
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x) {
      const Cell q{x, y};
      if (!g.is_free(q) || on_a_path(q)) continue;
      const double cl = field.clearance(q);
      const Vec2 at = g.cell_center(q);
      const bool inner = at.x > R + 0.3 && at.y > R + 0.3 && at.x < 6.0 - R - 0.3 && at.y < 4.0 - R - 0.3;
      if (cl < R - 0.1) {
        EXPECT_LE(diff(at, band), 3) << "cell " << x << "," << y << " (clearance " << cl << ") not shaded";
        ++shaded;
      } else if (cl > R + 0.3 && inner) {
        EXPECT_LE(diff(at, colors::white), 3) << "cell " << x << "," << y << " (clearance " << cl << ") shaded";
        ++white;
      }
    }
  EXPECT_GT(shaded, 20);
  EXPECT_GT(white, 3);
}

TEST(PlannerComparison, CompareFigureDrawsUnknownSpaceApartFromWalls) {
  // A ROS map of 40 x 20 cells of 0.1 m: unexplored space (grey 205, between the
  // thresholds) on the left eighth, a wall (0) across the middle with a gap, free
  // (254) elsewhere. Issue 23: unknown and occupied cells were the same black.
  namespace fs = std::filesystem;
  const fs::path d = fs::temp_directory_path() / ("chargenav_unknown_space_" + std::to_string(::getpid()));
  fs::create_directories(d);
  const int W = 40, H = 20;
  std::string pgm = "P5\n" + std::to_string(W) + " " + std::to_string(H) + "\n255\n";
  for (int r = 0; r < H; ++r)
    for (int x = 0; x < W; ++x) pgm.push_back(static_cast<char>(x < 5 ? 205 : (x == 20 && r > 6) ? 0 : 254));
  { std::ofstream(d / "m.pgm", std::ios::binary) << pgm; }
  {
    std::ofstream(d / "m.yaml") << "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\n"
                                   "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
  }
  LoadedMap m = load_ros_map((d / "m.yaml").string());
  fs::remove_all(d);
  m.start = Cell{10, 10};
  m.goal = Cell{32, 10};
  const PlannerComparison c = run_planner_comparison(m, paper_options());
  const Figure f = comparison_figure(c, {}, "t");
  const std::vector<LegendEntry> legend = figure_legend(f);
  bool entry = false;
  for (const LegendEntry& e : legend) entry = entry || (e.kind == "cells" && e.color == colors::unknown_space);
  EXPECT_TRUE(entry) << "no legend entry for the map's unknown space";
  int w = 0, h = 0;
  const std::vector<std::uint32_t> px = render_to_pixels(f, w, h);
  const FigureLayout L = figure_layout(f);
  auto diff = [&](Cell q, Rgb col) { return pixel_diff(px, w, L, m.grid.cell_center(q), col); };
  int unknown = 0, wall = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      if (m.is_unknown({x, y})) {
        EXPECT_LE(diff({x, y}, colors::unknown_space), 3) << "unknown cell " << x << "," << y;
        ++unknown;
      } else if (m.grid.blocked({x, y})) {
        EXPECT_LE(diff({x, y}, colors::black), 3) << "wall cell " << x << "," << y;
        ++wall;
      }
    }
  EXPECT_EQ(unknown, 5 * H);
  EXPECT_EQ(wall, H - 7);
}

TEST(PlannerComparison, FieldsAndSearchAreTimedTogetherReps) {
  const LoadedMap m = paper_map("20x20");
  const TimingSummary t = time_fields_and_search(m.grid, default_options(PlannerKind::improved), *m.start, *m.goal, 4);
  EXPECT_EQ(t.n, 4u);
  EXPECT_GT(t.min_s, 0.0);
  EXPECT_LE(t.min_s, t.median_s);
  EXPECT_LE(t.median_s, t.max_s);
}
