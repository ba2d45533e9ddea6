#include "chargenav/fusion/global_planner.hpp"

#include <utility>

#include "chargenav/core/error.hpp"
#include "chargenav/core/options.hpp"

namespace chargenav {

GlobalPlan PipelineGlobalPlanner::plan(const GlobalPlanRequest& r) {
  return plan_global(pipeline_, r.map, r.field, r.start, r.goal, r.robot, r.options);
}

GlobalPlan make_global_plan(std::vector<Vec2> path, const KeyPointOptions& key_points, double inflation_m,
                            const std::string& what) {
  if (path.size() < 2)
    throw InvalidInput(what + ": a path of " + std::to_string(path.size()) +
                       " point(s); expected at least 2 (the start and the goal)");
  for (std::size_t i = 0; i < path.size(); ++i) {
    require_finite(path[i].x, what + ".path[" + std::to_string(i) + "].x");
    require_finite(path[i].y, what + ".path[" + std::to_string(i) + "].y");
  }
  require_finite(inflation_m, what + ".inflation_m");
  GlobalPlan gp;
  gp.found = true;
  gp.inflation_m = inflation_m;
  for (std::size_t i = 1; i < path.size(); ++i) gp.length_m += distance(path[i - 1], path[i]);
  gp.raw_length_m = gp.length_m;
  gp.key_points = extract_key_points(path, key_points);
  gp.raw = path;
  gp.path = std::move(path);
  return gp;
}

}  // namespace chargenav
