// Plans a path for a round robot on a ROS map with the improved A* (SPEC Eq. 3-8) and
// smooths it with the segmented Bezier smoother:
//   plan_ros_map MAP.yaml START_X START_Y GOAL_X GOAL_Y ROBOT_RADIUS_M
// Prints the grid path's and the smoothed path's length; exit 0 when a path was found
// and smoothed (not handed back unsmoothed: SmoothStatus::fallback_input).
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "chargenav/grid/fields.hpp"
#include "chargenav/grid/map_io.hpp"
#include "chargenav/search/planner.hpp"
#include "chargenav/smooth/smoother.hpp"

int main(int argc, char** argv) {
  if (argc != 7) {
    std::fprintf(stderr, "usage: %s MAP.yaml START_X START_Y GOAL_X GOAL_Y ROBOT_RADIUS_M\n", argv[0]);
    return 2;
  }
  try {
    using namespace chargenav;
    const LoadedMap map = load_map(argv[1]);
    const Vec2 start{std::atof(argv[2]), std::atof(argv[3])}, goal{std::atof(argv[4]), std::atof(argv[5])};
    const double radius = std::atof(argv[6]);

    SearchOptions search = default_options(PlannerKind::improved);
    search.robot_radius_m = radius;  // plan in the configuration space of the robot's disc
    Planner planner(map.grid, search);
    const PlanResult plan = planner.plan_world(start, goal);
    if (!plan.found) {
      std::printf("no path: %s\n", plan.message.c_str());
      return 3;
    }
    const DistanceField field = DistanceField::compute(map.grid);
    SmoothOptions smooth;
    smooth.robot_radius_m = radius;  // the smoothed curve keeps the same clearance
    if (radius > 0.0) smooth.outside = OutsideMap::blocked;  // and keeps it from the map edge, as `chargenav plan` does
    const SmoothResult s = smooth_segmented_bezier(map.grid, field, plan.path, smooth);
    std::printf("%s: %d x %d cells of %.3f m\n", argv[1], map.grid.width(), map.grid.height(), map.grid.resolution());
    std::printf("grid path: %zu cells, %.2f m, %llu nodes expanded\n", plan.cells.size(), plan.length_m,
                static_cast<unsigned long long>(plan.stats.expanded));
    std::printf("smoothed: %s, %.2f m, %d Bezier pieces, max curvature %.3f 1/m, min clearance %.3f m beyond R\n",
                std::string(to_string(s.status)).c_str(), s.length_m, s.curve_count, s.max_curvature,
                s.min_clearance_m);
    return s.status == SmoothStatus::fallback_input ? 1 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}
