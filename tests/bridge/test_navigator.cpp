// The navigation node's logic without ROS (bridge/navigator.hpp): its parameters go
// through the declared options, goals are checked, preempted, cancelled, a new map is
// taken on the next plan, and a Navigator fed by the simulator's lidar reaches the goal.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>

#include "chargenav/bridge/navigator.hpp"
#include "chargenav/core/error.hpp"
#include "chargenav/robot/motion.hpp"
#include "chargenav/sim/lidar.hpp"
#include "chargenav/sim/realism.hpp"
#include "chargenav/sim/scenario.hpp"
#include "chargenav/sim/world.hpp"

using namespace chargenav;

namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return {};
}

/// A 10 x 6 m room of 0.1 m cells with a wall from x = 4 to 5 m, y = 0 to 4 m.
GridMap room() {
  GridMap g(100, 60, 0.1);
  for (int y = 0; y < 40; ++y)
    for (int x = 40; x < 50; ++x) g.set_blocked({x, y});
  return g;
}

NavigatorOptions disc_robot() {
  NavigatorOptions o;
  apply_navigator_settings(o, {{"robot_radius_m", "0.25"}, {"goal_tolerance_m", "0.2"}});
  return o;
}

}  // namespace

TEST(NavigatorOptions, SettingsGoThroughTheDeclaredOptions) {
  NavigatorOptions o;
  apply_navigator_settings(o, {{"dwa.weights.alpha", "0.7"},
                               {"preset", "traditional"},  // a selector: applied first, whatever the order
                               {"robot.footprint.radius_m", "0.3"},
                               {"goal_heading_tolerance_deg", "90"},
                               {"fusion.replan.no_progress_s", "4"},
                               {"control_period_s", "0.05"}});
  EXPECT_EQ(o.preset, Preset::traditional);
  EXPECT_DOUBLE_EQ(o.fusion.dwa.critics.head.weight, 0.7);
  EXPECT_EQ(o.fusion.search.planner, fusion_preset(Preset::traditional).search.planner);
  EXPECT_DOUBLE_EQ(o.robot.footprint.radius_m, 0.3);
  EXPECT_NEAR(o.goal_heading_tolerance_rad, std::acos(0.0), 1e-12);
  EXPECT_DOUBLE_EQ(o.fusion.replan.no_progress_s, 4.0);
  EXPECT_DOUBLE_EQ(o.effective_fusion().dwa.control_period_s, 0.05);
  // The node re-plans off the control cycle (navigator_fusion_preset), the preset's
  // selection included; the parameter chooses another mode.
  EXPECT_EQ(o.fusion.replan.mode, ReplanMode::background);
  EXPECT_EQ(NavigatorOptions{}.fusion.replan.mode, ReplanMode::background);
  apply_navigator_settings(o, {{"fusion.replan.mode", "next_cycle"}});
  EXPECT_EQ(o.effective_fusion().replan.mode, ReplanMode::next_cycle);
  o.validate();
}

TEST(NavigatorOptions, UnknownNamesAndBadValuesNameTheParameter) {
  NavigatorOptions o;
  const std::string unknown = error_of([&] { apply_navigator_settings(o, {{"dwa.weights.alpah", "1"}}); });
  EXPECT_NE(unknown.find("dwa.weights.alpah"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("unknown name"), std::string::npos) << unknown;
  const std::string bad = error_of([&] { apply_navigator_settings(o, {{"goal_tolerance_m", "-1"}}); });
  EXPECT_NE(bad.find("goal_tolerance_m"), std::string::npos) << bad;
  const std::string text = error_of([&] { apply_navigator_settings(o, {{"robot.footprint.radius_m", "big"}}); });
  EXPECT_NE(text.find("robot.footprint.radius_m"), std::string::npos) << text;
  // The JSON-only `preset` of the fusion set is not a second name for the node's.
  EXPECT_TRUE(error_of([&] { apply_navigator_settings(o, {{"preset", "improved"}}); }).empty());
}

TEST(Navigator, GoalsOffTheMapInAnObstacleOrWithoutAMapAreAbortedSayingWhy) {
  Navigator nav(disc_robot());
  EXPECT_EQ(nav.begin_goal(0.0, Pose2{1, 1, 0}, Pose2{0.5, 0.5, 0}), GoalState::aborted);
  EXPECT_NE(nav.goal_message().find("no map"), std::string::npos) << nav.goal_message();
  nav.set_map(room());
  EXPECT_EQ(nav.begin_goal(0.0, Pose2{30, 2, 0}, Pose2{1, 1, 0}), GoalState::aborted);
  EXPECT_NE(nav.goal_message().find("outside"), std::string::npos) << nav.goal_message();
  EXPECT_EQ(nav.begin_goal(0.0, Pose2{4.5, 2, 0}, Pose2{1, 1, 0}), GoalState::aborted);
  EXPECT_NE(nav.goal_message().find("occupied"), std::string::npos) << nav.goal_message();
  EXPECT_NE(nav.status_line().find("ABORTED"), std::string::npos) << nav.status_line();
  EXPECT_EQ(nav.cycle(0.1, Pose2{1, 1, 0}, Twist2{}).command, Twist2{});
  EXPECT_EQ(nav.begin_goal(0.0, Pose2{8, 1, 0}, Pose2{1, 1, 0}), GoalState::active);
}

TEST(Navigator, ANewGoalPreemptsAndACancelStopsAtOnce) {
  Navigator nav(disc_robot());
  nav.set_map(room());
  ASSERT_EQ(nav.begin_goal(0.0, Pose2{8, 1, 0}, Pose2{1, 1, 0}), GoalState::active);
  NavigatorCycle c = nav.cycle(0.1, Pose2{1, 1, 0}, Twist2{});
  EXPECT_TRUE(c.active);
  bool preempted = false;
  ASSERT_EQ(nav.begin_goal(0.2, Pose2{2, 5, 0}, Pose2{1, 1, 0}, nullptr, &preempted), GoalState::active);
  EXPECT_TRUE(preempted);
  EXPECT_EQ(nav.goal_count(), 2);
  c = nav.cycle(0.3, Pose2{1, 1, 0}, Twist2{0.2, 0, 0});
  EXPECT_TRUE(c.active);
  EXPECT_TRUE(nav.cancel());
  EXPECT_EQ(nav.goal_state(), GoalState::preempted);
  c = nav.cycle(0.4, Pose2{1, 1, 0}, Twist2{0.3, 0, 0});
  EXPECT_FALSE(c.active);
  EXPECT_EQ(c.command, Twist2{});
  EXPECT_FALSE(nav.cancel());
}

TEST(Navigator, AChangedMapIsTakenOnTheNextPlan) {
  Navigator nav(disc_robot());
  nav.set_map(GridMap(100, 60, 0.1));  // empty: the plan goes straight
  ASSERT_EQ(nav.begin_goal(0.0, Pose2{8, 1, 0}, Pose2{1, 1, 0}), GoalState::active);
  const GridMap wall = room();
  auto crosses = [&](const GlobalPlan& p) {
    for (const Vec2& v : p.path)
      if (wall.blocked_world(v)) return true;
    return false;
  };
  EXPECT_TRUE(crosses(nav.controller()->plan()));
  nav.set_map(wall);
  const NavigatorCycle c = nav.cycle(0.1, Pose2{1, 1, 0}, Twist2{});
  EXPECT_TRUE(c.replanned);
  EXPECT_EQ(nav.plans(), 2);  // the first map's, then the new one's
  EXPECT_FALSE(crosses(nav.controller()->plan()));
  EXPECT_TRUE(nav.controller()->known_map().grid().blocked_world(Vec2{4.5, 1.0}));
}

namespace {
/// paper_moving's map and robot, the realistic lidar, a hand-written loop like the ROS
/// nodes' (the robot executes each command for a period); with `rotated_odom`, the odom
/// pose is given in a frame whose origin is the start pose (a ROS odom frame, rotated
/// 135 degrees against the map here). Returns the navigator's state at the end.
GoalState drive_paper_moving(bool with_moving, bool rotated_odom, double& final_distance, std::string& status) {
  Scenario sc = load_scenario(std::string(CHARGENAV_SOURCE_DIR) + "/data/scenarios/paper_moving.yaml");
  if (!with_moving) {
    WorldSpec still = *sc.world;
    still.moving.clear();
    sc.set_world(std::move(still));
  }
  NavigatorOptions o;
  o.robot = sc.robot;
  o.fusion = sc.options(Preset::improved);
  o.goal_tolerance_m = sc.episode.goal_tolerance_m;
  Navigator nav(o);
  nav.set_map(sc.world->known);
  World world(sc.truth(), sc.world->moving, sc.seed);
  SimulatedLidar lidar(realism_level(RealismLevel::realistic).lidar, 7);
  LaserScan scan;
  Pose2 pose = sc.task.start;
  Twist2 twist{};
  lidar.scan(world, pose, 0.0, scan);
  if (nav.begin_goal(0.0, sc.task.goal, pose, &scan) != GoalState::active) {
    status = nav.status_line();
    return nav.goal_state();
  }
  const double T = o.control_period_s;
  for (double t = T; t < sc.episode.time_limit_s && nav.goal_active(); t += T) {
    const bool fresh = lidar.due(t);
    if (fresh) lidar.scan(world, pose, t, scan);
    const Pose2 odom = rotated_odom ? compose(inverse(sc.task.start), pose) : pose;
    const NavigatorCycle c = nav.cycle(t, pose, twist, fresh ? &scan : nullptr, &odom);
    twist = accelerate_toward(sc.robot, twist, c.command, T);
    for (int k = 0; k < 5; ++k) {
      pose = integrate_twist(pose, twist, T / 5);
      world.step(T / 5);
    }
  }
  final_distance = distance(pose.position(), sc.task.goal.position());
  status = nav.status_line();
  return nav.goal_state();
}
}  // namespace

TEST(Navigator, FedByTheSimulatorsLidarItReachesTheGoal) {
  double d = 0.0;
  std::string status;
  EXPECT_EQ(drive_paper_moving(false, false, d, status), GoalState::succeeded) << status;
  EXPECT_LE(d, 0.5);
  EXPECT_NE(status.find("SUCCEEDED"), std::string::npos);
}

TEST(Navigator, AnOdomFrameRotatedAgainstTheMapDrivesAsWell) {
  // The moving obstacles and an odom frame that starts at the start pose: without the
  // anchor of Navigator::cycle the controller's smoothed pose lags the robot's turns and
  // the robot does not reach the goal within the time limit (checked); with it, it does,
  // as in the map frame.
  double d = 0.0;
  std::string status;
  EXPECT_EQ(drive_paper_moving(true, true, d, status), GoalState::succeeded) << status;
  EXPECT_LE(d, 0.5);
  double d_map = 0.0;
  EXPECT_EQ(drive_paper_moving(true, false, d_map, status), GoalState::succeeded) << status;
}

TEST(NavigatorOptions, DocsRosMdListsEveryOwnParameterWithItsDefault) {
  // docs/ros.md's table of the node's own parameters: one row per declared option, its
  // default as the declaration gives it.
  std::ifstream f(std::string(CHARGENAV_SOURCE_DIR) + "/docs/ros.md");
  ASSERT_TRUE(f) << "docs/ros.md";
  const std::string doc((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const OptionSet<NavigatorOptions>& set = navigator_option_set();
  int rows = 0;
  for (const auto& field : set.fields()) {
    if (field.name == "preset") continue;  // a selector, described in the text
    const std::string def = format_option_value(set.value(set.reference(), field.name), true);
    const std::string row = "| `" + field.name + "` | " + field.expectation() + " | " + def + " |";
    EXPECT_NE(doc.find(row), std::string::npos) << "docs/ros.md has no row " << row;
    ++rows;
  }
  EXPECT_GE(rows, 10);
  // And every scenario option whose node default differs from the scenario's (the
  // fusion options of navigator_fusion_preset()), with the node's default.
  const OptionSet<FusionOptions>& fs = fusion_option_set();
  const FusionOptions node = NavigatorOptions{}.fusion;
  int differ = 0;
  for (const auto& field : fs.fields()) {
    if (!field.on(kOptionYaml) || !field.has_member) continue;
    const std::string def = format_option_value(fs.value(node, field.name), true);
    if (def == format_option_value(fs.value(fs.reference(), field.name), true)) continue;
    const std::string row = "| `" + field.name + "` | " + field.expectation() + " | " + def + " |";
    EXPECT_NE(doc.find(row), std::string::npos) << "docs/ros.md has no row " << row;
    ++differ;
  }
  EXPECT_GE(differ, 1);  // fusion.replan.mode
}
