// The final approach (local/goal_approach.hpp): the straight-line and in-place rotation
// twists respect every limit, converge to the goal pose in a closed loop, and
// DwaPlanner::check() agrees with plan()'s admissibility test.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "chargenav/core/random.hpp"
#include "chargenav/local/dwa.hpp"
#include "chargenav/local/goal_approach.hpp"
#include "chargenav/robot/motion.hpp"

namespace chargenav {
namespace {

RobotModel mecanum_rect() {
  RobotModel r = default_mecanum_robot();
  r.footprint.shape = FootprintShape::rectangle;
  r.footprint.length_m = 0.6;
  r.footprint.width_m = 0.5;
  return r;
}

bool within_window(const RobotModel& r, const Twist2& from, const Twist2& to, double T) {
  const double e = 1e-9;
  return std::abs(to.vx - from.vx) <= r.accel.ax * T + e && std::abs(to.vy - from.vy) <= r.accel.ay * T + e &&
         std::abs(to.wz - from.wz) <= r.accel.awz * T + e;
}

TEST(GoalApproach, StraightLineTwistRespectsLimitsAndReachesTheGoal) {
  const RobotModel robot = mecanum_rect();
  const double T = 0.1;
  Rng rng(5);
  for (int trial = 0; trial < 200; ++trial) {
    Pose2 pose{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-3, 3)};
    const Vec2 goal{rng.uniform(-1, 1), rng.uniform(-1, 1)};
    Twist2 v{};
    const double theta0 = pose.theta;
    const Vec2 p0 = pose.position();
    double max_off_line = 0.0;
    for (int k = 0; k < 100; ++k) {
      const Twist2 cmd = straight_line_twist(robot, pose, v, goal, T);
      ASSERT_TRUE(robot.feasible(cmd)) << trial;
      ASSERT_TRUE(within_window(robot, v, cmd, T)) << trial;
      ASSERT_EQ(cmd.wz, 0.0);
      v = cmd;
      pose = integrate_twist(pose, v, T);
      // The centre stays on the segment p0 -> goal (from rest it starts along it).
      const Vec2 d = goal - p0;
      const double len = norm(d);
      if (len > 1e-9) max_off_line = std::max(max_off_line, std::abs(cross(d / len, pose.position() - p0)));
    }
    EXPECT_LT(distance(pose.position(), goal), 1e-3) << trial;
    EXPECT_LT(norm(Vec2{v.vx, v.vy}), 1e-2) << trial;
    EXPECT_EQ(pose.theta, theta0);
    EXPECT_LT(max_off_line, 1e-9) << trial;  // from rest every command points along the line
  }
}

TEST(GoalApproach, NeverOvershootsTheGoalFromFullSpeed) {
  const RobotModel robot = mecanum_rect();
  const double T = 0.1;
  // Driving at 1 m/s straight at a goal 0.8 m ahead: braking starts in time.
  Pose2 pose{0.0, 0.0, 0.0};
  Twist2 v{1.0, 0.0, 0.0};
  double max_x = 0.0;
  for (int k = 0; k < 60; ++k) {
    v = straight_line_twist(robot, pose, v, Vec2{0.8, 0.0}, T);
    pose = integrate_twist(pose, v, T);
    max_x = std::max(max_x, pose.x);
  }
  EXPECT_LE(max_x, 0.8 + 0.5 * robot.accel.ax * T * T + 1e-9);
  EXPECT_NEAR(pose.x, 0.8, 1e-3);
}

TEST(GoalApproach, RotationReachesTheHeadingWithoutOvershoot) {
  for (const RobotModel& robot : {mecanum_rect(), default_diff_drive_robot()}) {
    const double T = 0.1;
    for (const double target : {3.0, -2.2, 0.3, std::numbers::pi}) {
      Pose2 pose{1.0, 2.0, 0.0};
      Twist2 v{};
      double worst = 0.0;
      for (int k = 0; k < 80; ++k) {
        const Twist2 cmd = rotate_in_place_twist(robot, pose, v, target, T);
        ASSERT_TRUE(robot.feasible(cmd));
        ASSERT_TRUE(within_window(robot, v, cmd, T));
        ASSERT_EQ(cmd.vx, 0.0);
        ASSERT_EQ(cmd.vy, 0.0);
        v = cmd;
        pose = integrate_twist(pose, v, T);
        worst = std::max(worst, std::abs(wrap_angle(pose.theta - target)) - std::abs(wrap_angle(0.0 - target)));
      }
      EXPECT_LT(std::abs(wrap_angle(pose.theta - target)), 1e-3) << target;
      EXPECT_LE(worst, 1e-9);  // never farther from the heading than at the start
      EXPECT_EQ(pose.x, 1.0);
      EXPECT_EQ(pose.y, 2.0);
    }
  }
}

TEST(GoalApproach, CheckMatchesPlanAdmissibility) {
  // A wall 0.3 m ahead of the front at 0.8 m/s: check() of every sample plan() scored
  // gives the same verdict.
  GridMap m(80, 80, 0.05);
  for (int y = 0; y < 80; ++y) m.set_blocked(Cell{60, y}, true);
  const DistanceField f = DistanceField::compute(m);
  RobotModel robot = mecanum_rect();
  DwaOptions o = improved_dwa();
  o.samples.vx = 7;
  o.samples.vy = 3;
  o.samples.wz = 5;
  DwaPlanner dwa(robot, o);
  DwaContext ctx;
  ctx.pose = Pose2{2.2, 2.0, 0.0};
  ctx.velocity = Twist2{0.8, 0.0, 0.0};
  ctx.local_target = Vec2{3.5, 2.0};
  ctx.obstacles = ObstacleView{&m, &f, {}};
  const DwaResult r = dwa.plan(ctx);
  std::vector<std::pair<Twist2, bool>> verdicts;
  for (const DwaCandidate& c : r.candidates) verdicts.push_back({c.twist, c.admissible});
  int admissible = 0;
  for (const auto& [tw, adm] : verdicts) {
    const DwaResult c = dwa.check(ctx, tw);
    ASSERT_EQ(c.candidates.size(), 1u);
    EXPECT_EQ(c.candidates[0].admissible, adm);
    EXPECT_EQ(c.status == DwaStatus::ok, adm);
    if (adm) EXPECT_EQ(c.command, tw);
    admissible += adm;
  }
  EXPECT_GT(admissible, 0);
  EXPECT_LT(admissible, static_cast<int>(verdicts.size()));
  // Straight into the wall at full speed: not admissible, brakes.
  const DwaResult bad = dwa.check(ctx, Twist2{0.9, 0.0, 0.0});
  EXPECT_NE(bad.status, DwaStatus::ok);
  EXPECT_LT(bad.command.vx, ctx.velocity.vx);
}

}  // namespace
}  // namespace chargenav
