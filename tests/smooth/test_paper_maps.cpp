// Paper Tables 2 and 4: on the paper maps, the Bezier-smoothed improved-A* path
// is shorter than the improved-A* path itself. The maps are text grids in
// data/maps (start S, goal G); a missing map fails the test with its path.
#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>
#include <string>

#include "chargenav/grid/fields.hpp"
#include "chargenav/grid/map_io.hpp"
#include "chargenav/metrics/polyline.hpp"
#include "chargenav/search/planner.hpp"
#include "chargenav/smooth/smoother.hpp"

using namespace chargenav;

namespace {

void check_paper_map(const std::string& name) {
  const std::string path = std::string(CHARGENAV_SOURCE_DIR) + "/data/maps/" + name;
  ASSERT_TRUE(std::filesystem::exists(path)) << "paper map missing: " << path
                                             << " (written by the data task; this test needs it)";
  const LoadedMap lm = load_text_grid(path);
  ASSERT_TRUE(lm.start && lm.goal) << path << " must mark a start S and a goal G";
  const PlanResult plan = plan_path(lm.grid, *lm.start, *lm.goal, paper_options(PlannerKind::improved));
  ASSERT_TRUE(plan.found) << name << ": " << plan.message;
  const DistanceField field = DistanceField::compute(lm.grid);
  const SmoothOptions opt;
  const SmoothResult r = smooth_segmented_bezier(lm.grid, field, plan.path, opt);
  std::cout << "[ paper   ] " << name << ": improved A* " << plan.length_m << " m (" << plan.path.size()
            << " nodes) -> Bezier " << r.length_m << " m (polyline " << path_length(r.path) << " m), status "
            << to_string(r.status) << ", max curvature " << r.max_curvature << " 1/m, max tangent jump "
            << r.max_tangent_jump_rad << " rad, min clearance " << r.min_centre_distance_m << " m (input "
            << r.input_min_centre_distance_m << "), " << r.curve_count << " curves (max order " << r.max_order << "), "
            << r.time_s * 1e3 << " ms\n";
  ASSERT_NE(r.status, SmoothStatus::fallback_input) << r.message;
  EXPECT_EQ(r.path.front(), plan.path.front());
  EXPECT_EQ(r.path.back(), plan.path.back());
  // Tables 2 and 4: the smoothed path is shorter than the improved path.
  EXPECT_LT(r.length_m, plan.length_m) << name;
  EXPECT_LT(path_length(r.path), plan.length_m) << name;
  if (r.input_min_centre_distance_m >= opt.robot_radius_m) {
    EXPECT_GE(r.min_centre_distance_m, opt.robot_radius_m - 1e-9);
  }
  if (r.status == SmoothStatus::ok) {
    EXPECT_LE(r.max_curvature, 1.0 / opt.min_turning_radius_m + 1e-6);
  }
}

}  // namespace

TEST(PaperMaps, BezierShorterThanImproved10x10) { check_paper_map("paper_10x10.txt"); }
TEST(PaperMaps, BezierShorterThanImproved15x15) { check_paper_map("paper_15x15.txt"); }
TEST(PaperMaps, BezierShorterThanImproved20x20) { check_paper_map("paper_20x20.txt"); }
TEST(PaperMaps, BezierShorterThanImproved45x45) { check_paper_map("paper_45x45.txt"); }
