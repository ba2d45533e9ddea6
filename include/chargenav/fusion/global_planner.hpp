#pragma once
/// The global planner a FusedController calls (issue 24; docs/embedding.md, "Your own
/// global planner").
///
/// Nav2's split: the controller owns when to plan (start(), the re-plan triggers, the
/// recovery's replan action); a GlobalPlanner owns how. It plans on the known map from a
/// point to the goal and gives a GlobalPlan (the path the DWA tracks and its key points).
/// The default, PipelineGlobalPlanner, is the fusion's own pipeline (plan_global():
/// inflated configuration space with the fallback ladder, the configured grid planner,
/// smoothing, key points), its PlanPipeline kept across re-plans (search workspace and
/// configuration-space storage reused, the known map's distance field read in place).
/// A user's planner derives from GlobalPlanner and is attached with
/// FusedController::set_global_planner(); make_global_plan() turns its polyline into a
/// GlobalPlan (lengths, key points) the way the built-in pipeline does.
#include <span>
#include <string>
#include <vector>

#include "chargenav/core/geometry.hpp"
#include "chargenav/fusion/fusion.hpp"
#include "chargenav/grid/fields.hpp"
#include "chargenav/grid/grid_map.hpp"
#include "chargenav/pipeline/plan_pipeline.hpp"
#include "chargenav/robot/robot_model.hpp"

namespace chargenav {

/// What a global planner is asked: a plan from `start` to `goal` (world points) on
/// `map`, the robot's known map (with the recovery's blocks, when there are some).
/// `field` is that map's DistanceField (exact at least below the inflation radius).
/// The references are valid for the call only.
struct GlobalPlanRequest {
  const GridMap& map;
  const DistanceField& field;
  Vec2 start{};
  Vec2 goal{};
  const RobotModel& robot;
  const FusionOptions& options;
};

/// Plans on the known map (see the file comment). Called by the controller's thread,
/// inside FusedController::start() and step(), or, for the re-plan triggers under
/// ReplanMode::next_cycle and background, by the controller's worker thread (on a
/// snapshot of the known map); never by two threads at once.
class GlobalPlanner {
 public:
  virtual ~GlobalPlanner() = default;
  /// A plan from request.start to request.goal: found with a path of >= 2 points from
  /// the start to the goal and its key points (make_global_plan()), or found = false
  /// with a message saying why (the controller then keeps its old path).
  virtual GlobalPlan plan(const GlobalPlanRequest& request) = 0;
};

/// The built-in planner: plan_global() with one PlanPipeline kept across calls.
class PipelineGlobalPlanner final : public GlobalPlanner {
 public:
  GlobalPlan plan(const GlobalPlanRequest& request) override;

 private:
  PlanPipeline pipeline_;
};

/// A found GlobalPlan of `path` (raw = path, not smoothed): its length and its key
/// points (extract_key_points with `key_points`); `inflation_m` is recorded as the
/// radius the path keeps. Throws InvalidInput naming `what` when the path has fewer
/// than 2 points or a non-finite coordinate.
GlobalPlan make_global_plan(std::vector<Vec2> path, const KeyPointOptions& key_points, double inflation_m = 0.0,
                            const std::string& what = "plan");

}  // namespace chargenav
