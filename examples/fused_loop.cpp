// A minimal robot loop around a FusedController (docs/embedding.md): a 12 x 8 m room
// the robot knows, a wall in it, and a box it does not know about until its "sensor"
// (here: a list of cells, reported when within 3 m) sees it. The loop is what a real
// robot does at 10 Hz: perceive, step the controller, send the command; here the
// "robot" follows the command exactly (accelerate_toward, integrate_twist).
// Exit 0 when the goal is reached.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "chargenav/robot/motion.hpp"
#include "chargenav/fusion/fused_controller.hpp"
#include "chargenav/fusion/sensing.hpp"

int main() {
  try {
    using namespace chargenav;
    GridMap known(120, 80, 0.1);  // 12 x 8 m
    for (int y = 20; y < 60; ++y) known.set_blocked(Cell{60, y});  // a wall at x = 6 m
    std::vector<Cell> unseen;                                       // a box at (9, 2) the map lacks
    for (int y = 15; y < 25; ++y)
      for (int x = 85; x < 95; ++x) unseen.push_back(Cell{x, y});

    const RobotModel robot = default_mecanum_robot();
    const double T = 0.1;  // control period (s)
    FusionOptions opt = fusion_preset(Preset::improved, T);
    ControllerGoal goal;
    goal.pose = Pose2{11.0, 1.5, 0.0};
    goal.tolerance_m = 0.2;
    FusedController ctl(robot, opt, known, goal, {.control_period_s = T});

    // The robot's sensor: the unseen cells within range, once.
    auto perceive = [&](const Pose2& at) {
      std::vector<Cell> seen, rest;
      for (const Cell& c : unseen) (cell_in_range(known, c, at.position(), 3.0) ? seen : rest).push_back(c);
      unseen = rest;
      return seen;
    };

    Pose2 pose{1.0, 1.5, 0.0};
    Twist2 twist{};
    std::vector<Cell> cells = perceive(pose);
    if (!ctl.start(0.0, pose, Perception{cells, {}})) {
      std::printf("no path: %s\n", ctl.plan().message.c_str());
      return 3;
    }
    std::printf("planned %.2f m with %zu key points\n", ctl.plan().length_m, ctl.plan().key_points.size());
    int replans = 0;
    double t = 0.0;
    for (int cycle = 0; cycle < 600; ++cycle, t += T) {
      if (ctl.goal_reached(pose)) {
        std::printf("goal reached at t = %.1f s after %d re-plans, at (%.2f, %.2f)\n", t, replans, pose.x, pose.y);
        return 0;
      }
      cells = perceive(pose);
      const ControlStep s = ctl.step(t, pose, twist, Perception{cells, {}});
      if (s.replanned) {
        ++replans;
        std::printf("t = %.1f s: re-planned (%s), %s\n", t, std::string(to_string(s.replan_reason)).c_str(),
                    s.replan_found ? "new path" : "kept the old path");
      }
      // The robot: reach the command under the acceleration limits, drive one period.
      twist = accelerate_toward(robot, twist, s.command, T);
      pose = integrate_twist(pose, twist, T);
    }
    std::printf("time out at (%.2f, %.2f)\n", pose.x, pose.y);
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}
