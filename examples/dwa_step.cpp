// One cycle of the improved DWA (docs/dwa.md) for the default Mecanum robot: a 10 x 6 m
// room at 0.05 m with a box between the robot and its target. Prints the command and
// the best candidates; exit 0 when an admissible command was found.
#include <cstdio>
#include <exception>
#include <string>

#include "chargenav/grid/fields.hpp"
#include "chargenav/grid/grid_map.hpp"
#include "chargenav/local/dwa.hpp"
#include "chargenav/robot/robot_model.hpp"

int main() {
  try {
    using namespace chargenav;
    GridMap map(200, 120, 0.05);  // 10 x 6 m, origin (0, 0)
    for (int y = 50; y < 70; ++y)
      for (int x = 80; x < 100; ++x) map.set_blocked(Cell{x, y});  // a 1 x 1 m box at (4..5, 2.5..3.5)
    const DistanceField field = DistanceField::compute(map);

    DwaPlanner dwa(default_mecanum_robot(), improved_dwa());
    DwaContext ctx;
    ctx.pose = Pose2{2.0, 3.0, 0.0};    // facing the box, 2 m before it
    ctx.velocity = Twist2{0.3, 0.0, 0.0};
    ctx.local_target = Vec2{8.0, 3.0};  // behind the box
    ctx.obstacles = ObstacleView{&map, &field, {}};
    const DwaResult r = dwa.plan(ctx);

    std::printf("status %s, command vx %.3f m/s, vy %.3f m/s, wz %.3f rad/s (heading weight %.3f)\n",
                std::string(to_string(r.status)).c_str(), r.command.vx, r.command.vy, r.command.wz,
                r.heading_weight);
    std::printf("%zu candidates scored\n", r.candidates.size());
    return r.status == DwaStatus::ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}
