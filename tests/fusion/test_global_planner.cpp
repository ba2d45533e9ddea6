// The fusion module's seams (issue 24): a user's GlobalPlanner and set_plan() change the
// route the controller drives; the controller derives its DWA map factor and takes the
// control period once, refusing to start without it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "chargenav/core/error.hpp"
#include "chargenav/fusion/fused_controller.hpp"
#include "chargenav/fusion/global_planner.hpp"
#include "chargenav/robot/motion.hpp"
#include "chargenav/sim/scenario.hpp"

namespace chargenav {
namespace {

/// A 12 x 8 m room, a wall at x = 6 m from y = 2 to 6 m; start (1, 1.5), goal (11, 1.5).
GridMap room() {
  GridMap g(120, 80, 0.1);
  for (int y = 20; y < 60; ++y) g.set_blocked(Cell{60, y});
  return g;
}

/// Straight lines start -> (3, 7) -> (9, 7) -> goal, above the wall: a detour the
/// built-in planner does not take. Counts its calls.
class AboveTheWall final : public GlobalPlanner {
 public:
  int calls = 0;
  GlobalPlan plan(const GlobalPlanRequest& r) override {
    ++calls;
    std::vector<Vec2> pts{r.start};
    if (r.start.y < 6.5 && r.start.x < 6.0) pts.push_back(Vec2{3.0, 7.0});
    if (r.start.x < 9.0) pts.push_back(Vec2{9.0, 7.0});
    pts.push_back(r.goal);
    return make_global_plan(densify(pts), r.options.key_points, 0.5, "AboveTheWall");
  }
  static std::vector<Vec2> densify(const std::vector<Vec2>& pts) {
    std::vector<Vec2> out{pts.front()};
    for (std::size_t i = 1; i < pts.size(); ++i) {
      const int n = std::max(1, static_cast<int>(distance(pts[i - 1], pts[i]) / 0.1));
      for (int k = 1; k <= n; ++k) out.push_back(pts[i - 1] + (pts[i] - pts[i - 1]) * (static_cast<double>(k) / n));
    }
    return out;
  }
};

struct Drive {
  bool reached = false;
  double max_y = 0.0;
};

/// The loop of examples/fused_loop.cpp (the robot follows the command exactly).
Drive drive(FusedController& ctl, bool start) {
  const double T = ctl.options().dwa.control_period_s;
  Drive d;
  Pose2 pose{1.0, 1.5, 0.0};
  Twist2 twist{};
  if (start) EXPECT_TRUE(ctl.start(0.0, pose)) << ctl.plan().message;
  double t = 0.0;
  for (int cycle = 0; cycle < 1200 && !d.reached; ++cycle, t += T) {
    d.max_y = std::max(d.max_y, pose.y);
    if (ctl.goal_reached(pose)) {
      d.reached = true;
      break;
    }
    const ControlStep s = ctl.step(t, pose, twist);
    twist = accelerate_toward(ctl.robot(), twist, s.command, T);
    pose = integrate_twist(pose, twist, T);
  }
  return d;
}

ControllerGoal room_goal() {
  ControllerGoal g;
  g.pose = Pose2{11.0, 1.5, 0.0};
  g.tolerance_m = 0.2;
  return g;
}

TEST(GlobalPlanner, AUserPlannerChangesTheRouteTheControllerDrives) {
  const RobotModel robot = default_mecanum_robot();
  const FusionOptions opt = fusion_preset(Preset::improved, 0.1);
  FusedController builtin(robot, opt, room(), room_goal(), {.control_period_s = 0.1});
  const Drive a = drive(builtin, true);
  ASSERT_TRUE(a.reached);
  EXPECT_LT(a.max_y, 6.0);  // below the wall: the short way

  AboveTheWall user;
  FusedController ctl(robot, opt, room(), room_goal(), {.control_period_s = 0.1});
  ctl.set_global_planner(&user);
  const Drive b = drive(ctl, true);
  EXPECT_GE(user.calls, 1);
  ASSERT_TRUE(b.reached);
  EXPECT_GT(b.max_y, 6.5);  // above the wall: the user's route
  // Back to the built-in planner: the short way again.
  ctl.set_global_planner(nullptr);
  EXPECT_LT(drive(ctl, true).max_y, 6.0);
}

TEST(GlobalPlanner, TheBuiltInPlannerIsPlanGlobal) {
  const RobotModel robot = default_mecanum_robot();
  const FusionOptions opt = fusion_preset(Preset::improved, 0.1);
  const GridMap g = room();
  FusedController ctl(robot, opt, g, room_goal(), {.control_period_s = 0.1, .dwa_factor = 1});
  ASSERT_TRUE(ctl.start(0.0, Pose2{1.0, 1.5, 0.0}));
  const GlobalPlan ref = plan_global(g, DistanceField::compute(g), Vec2{1.0, 1.5}, Vec2{11.0, 1.5}, robot, opt);
  ASSERT_TRUE(ref.found);
  ASSERT_EQ(ctl.plan().path.size(), ref.path.size());
  for (std::size_t i = 0; i < ref.path.size(); ++i) {
    EXPECT_EQ(ctl.plan().path[i].x, ref.path[i].x);
    EXPECT_EQ(ctl.plan().path[i].y, ref.path[i].y);
  }
}

TEST(GlobalPlanner, SetPlanTracksAPlanMadeElsewhere) {
  const RobotModel robot = default_mecanum_robot();
  const FusionOptions opt = fusion_preset(Preset::improved, 0.1);
  FusedController ctl(robot, opt, room(), room_goal(), {.control_period_s = 0.1});
  EXPECT_THROW(ctl.set_plan(0.0, GlobalPlan{}), InvalidInput);  // not found
  EXPECT_THROW((void)make_global_plan({Vec2{1.0, 1.5}}, opt.key_points), InvalidInput);
  const std::vector<Vec2> pts =
      AboveTheWall::densify({Vec2{1.0, 1.5}, Vec2{3.0, 7.0}, Vec2{9.0, 7.0}, Vec2{11.0, 1.5}});
  ctl.set_plan(0.0, make_global_plan(pts, opt.key_points, 0.5));
  EXPECT_TRUE(ctl.has_plan());
  const Drive d = drive(ctl, false);  // no start(): the given plan is tracked
  ASSERT_TRUE(d.reached);
  EXPECT_GT(d.max_y, 6.5);
}

TEST(ControllerSetup, RefusesAMissingControlPeriodNamingTheField) {
  const RobotModel robot = default_mecanum_robot();
  const FusionOptions opt = fusion_preset(Preset::improved, 0.1);
  for (const double bad : {std::nan(""), 0.0, -0.1}) {
    try {
      FusedController ctl(robot, opt, room(), room_goal(), ControllerSetup{.control_period_s = bad});
      ADD_FAILURE() << "period " << bad << " accepted";
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find("setup.control_period_s"), std::string::npos) << e.what();
    }
  }
  try {
    FusedController ctl(robot, opt, room(), room_goal(), ControllerSetup{.control_period_s = 0.1, .dwa_factor = -1});
    ADD_FAILURE() << "a negative factor accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("setup.dwa_factor"), std::string::npos) << e.what();
  }
}

TEST(ControllerSetup, ThePeriodIsTheSetupsAndTheDwaFactorIsDerived) {
  // docs/embedding.md's snippet on paper_moving: the preset, the period, no factor. The
  // controller is the one run_episode builds (its factor is dwa_map_factor(), 20 there).
  const Scenario sc = load_scenario(std::string(CHARGENAV_SOURCE_DIR) + "/data/scenarios/paper_moving.yaml");
  const EpisodeOptions& eo = sc.episode;
  FusionOptions opt = fusion_preset(Preset::improved, 0.1);
  opt.dwa.control_period_s = 0.5;  // replaced by the setup's
  FusedController ctl(sc.robot, opt, sc.world->known, ControllerGoal{sc.task.goal, false, eo.goal_tolerance_m},
                      {.control_period_s = eo.control_period_s});
  EXPECT_EQ(ctl.options().dwa.control_period_s, eo.control_period_s);
  EXPECT_EQ(ctl.known_map().dwa_factor(), dwa_map_factor(sc.world->known, eo.dwa_map));
  EXPECT_GT(ctl.known_map().dwa_factor(), 1);
  FusedController one(sc.robot, opt, sc.world->known, ControllerGoal{sc.task.goal, false, eo.goal_tolerance_m},
                      {.control_period_s = eo.control_period_s, .dwa_factor = 1});
  EXPECT_EQ(one.known_map().dwa_factor(), 1);
}

}  // namespace
}  // namespace chargenav

namespace chargenav {
namespace {

TEST(Checkers, GoalCheckerIsPositionAndHeadingWithinTolerance) {
  ControllerGoal g;
  g.pose = Pose2{2.0, 1.0, 0.5};
  g.tolerance_m = 0.3;
  g.heading_tolerance_rad = 0.1;
  const GoalChecker pos(g);
  EXPECT_TRUE(pos.reached(Pose2{2.2, 1.0, 3.0}));  // heading not a condition
  EXPECT_FALSE(pos.reached(Pose2{2.31, 1.0, 0.5}));
  g.heading = true;
  const GoalChecker head(g);
  EXPECT_FALSE(head.reached(Pose2{2.2, 1.0, 3.0}));
  EXPECT_TRUE(head.reached(Pose2{2.2, 1.0, 0.45}));
  EXPECT_NEAR(head.heading_error(Pose2{0.0, 0.0, 0.5 + 2.0 * 3.14159265358979323846 - 0.05}), 0.05, 1e-9);
  g.tolerance_m = 0.0;
  EXPECT_THROW(GoalChecker{g}, InvalidInput);
  // The controller answers with its checker.
  FusedController ctl(default_mecanum_robot(), fusion_preset(Preset::improved, 0.1), room(), room_goal(),
                      {.control_period_s = 0.1});
  for (const Pose2& p : {Pose2{11.1, 1.5, 2.0}, Pose2{10.0, 1.5, 0.0}})
    EXPECT_EQ(ctl.goal_reached(p), GoalChecker(room_goal()).reached(p));
}

TEST(Checkers, ProgressCheckerStallsWithoutProgressForItsTime) {
  ProgressChecker pc(0.2, 8.0);
  pc.reset(0.0, 0.0);
  EXPECT_FALSE(pc.update(1.0, 0.2));  // not more than 0.2
  EXPECT_TRUE(pc.update(2.0, 0.25));
  EXPECT_EQ(pc.best_time(), 2.0);
  EXPECT_FALSE(pc.stalled(9.9));
  EXPECT_TRUE(pc.stalled(10.0));
  pc.restart(10.0);
  EXPECT_FALSE(pc.stalled(17.9));
  EXPECT_FALSE(ProgressChecker(0.2, 0.0).stalled(1e9));  // 0 = off
}

}  // namespace
}  // namespace chargenav
