// A user's global planner driving a FusedController (docs/embedding.md, "Your own global
// planner"): a 12 x 8 m room with a wall from y = 2 to 6 m at x = 6 m. The built-in
// planner goes below the wall (the short way); ViaPlanner, the user's, routes through
// waypoints above it (say, a lane the site prefers). The same loop drives both
// controllers; the example prints both routes and exits 0 when both reach the goal and
// only the user's planner took the robot above the wall (y > 6.5 m).
#include <algorithm>
#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "chargenav/fusion/fused_controller.hpp"
#include "chargenav/fusion/global_planner.hpp"
#include "chargenav/robot/motion.hpp"

namespace {

using namespace chargenav;

/// Straight lines from the start through the waypoints not yet reached to the goal,
/// refused (found = false) where a line passes closer than `min_clearance_m` to a known
/// obstacle. A waypoint within 1 m of a request's start counts as reached.
class ViaPlanner final : public GlobalPlanner {
 public:
  ViaPlanner(std::vector<Vec2> via, double min_clearance_m) : via_(std::move(via)), clearance_(min_clearance_m) {}

  GlobalPlan plan(const GlobalPlanRequest& r) override {
    while (!via_.empty() && distance(via_.front(), r.start) < 1.0) via_.erase(via_.begin());
    std::vector<Vec2> line{r.start};
    line.insert(line.end(), via_.begin(), via_.end());
    line.push_back(r.goal);
    std::vector<Vec2> path{r.start};
    for (std::size_t i = 1; i < line.size(); ++i) {
      const double len = distance(line[i - 1], line[i]);
      const int n = std::max(1, static_cast<int>(len / r.map.resolution()));
      for (int k = 1; k <= n; ++k) {
        const Vec2 p = line[i - 1] + (line[i] - line[i - 1]) * (static_cast<double>(k) / n);
        const Cell c = r.map.world_to_cell(p);
        if (!r.map.in_bounds(c) || r.field.clearance(c) < clearance_) {
          GlobalPlan no;
          no.message = "a waypoint line passes too close to a known obstacle";
          return no;
        }
        path.push_back(p);
      }
    }
    return make_global_plan(std::move(path), r.options.key_points, clearance_, "ViaPlanner");
  }

 private:
  std::vector<Vec2> via_;
  double clearance_;
};

struct Drive {
  bool reached = false;
  double max_y = 0.0;
  double t = 0.0;
};

/// The robot loop of examples/fused_loop.cpp, the robot following the command exactly.
Drive drive(FusedController& ctl, const RobotModel& robot, double T) {
  Drive d;
  Pose2 pose{1.0, 1.5, 0.0};
  Twist2 twist{};
  if (!ctl.start(0.0, pose)) throw std::runtime_error("no path: " + ctl.plan().message);
  for (int cycle = 0; cycle < 1200; ++cycle, d.t += T) {
    d.max_y = std::max(d.max_y, pose.y);
    if (ctl.goal_reached(pose)) {
      d.reached = true;
      return d;
    }
    const ControlStep s = ctl.step(d.t, pose, twist);
    twist = accelerate_toward(robot, twist, s.command, T);
    pose = integrate_twist(pose, twist, T);
  }
  return d;
}

}  // namespace

int main() {
  try {
    GridMap known(120, 80, 0.1);                                    // 12 x 8 m
    for (int y = 20; y < 60; ++y) known.set_blocked(Cell{60, y});  // a wall at x = 6 m, y in [2, 6]
    const RobotModel robot = default_mecanum_robot();
    const double T = 0.1;  // control period (s)
    const FusionOptions opt = fusion_preset(Preset::improved, T);
    ControllerGoal goal;
    goal.pose = Pose2{11.0, 1.5, 0.0};
    goal.tolerance_m = 0.2;

    FusedController builtin(robot, opt, known, goal, {.control_period_s = T});
    const Drive a = drive(builtin, robot, T);
    std::printf("built-in planner: %s at t = %.1f s, highest y %.2f m\n", a.reached ? "goal reached" : "time out",
                a.t, a.max_y);

    ViaPlanner via({Vec2{3.0, 7.0}, Vec2{9.0, 7.0}}, 0.5);
    FusedController user(robot, opt, known, goal, {.control_period_s = T});
    user.set_global_planner(&via);
    const Drive b = drive(user, robot, T);
    std::printf("ViaPlanner:       %s at t = %.1f s, highest y %.2f m\n", b.reached ? "goal reached" : "time out",
                b.t, b.max_y);
    return a.reached && b.reached && a.max_y < 6.5 && b.max_y > 6.5 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}
