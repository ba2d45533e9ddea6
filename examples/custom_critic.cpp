// A DWA critic written outside the library (docs/dwa.md, "Writing a critic"): it
// penalises lateral speed |vy|, so that a Mecanum base strafes less, and is added to
// the improved critic set. One cycle in a 10 x 6 m room with a box between the robot
// and its target, with the built-in set and then with the critic at rising weights.
// Prints the chosen twist of each; exit 0 when every cycle found an admissible command
// and the penalty did not raise the lateral speed chosen.
#include <cmath>
#include <cstdio>
#include <exception>
#include <span>
#include <string>

#include "chargenav/grid/fields.hpp"
#include "chargenav/grid/grid_map.hpp"
#include "chargenav/local/dwa.hpp"
#include "chargenav/local/user_critic.hpp"
#include "chargenav/robot/robot_model.hpp"

namespace {

/// The critic: raw score -|vy| per candidate (higher = better, so less strafing wins).
/// It scores the whole batch in one call; CriticBatch also holds every rollout pose
/// (batch.rollout(i)) for a critic that judges the path, not only the twist.
struct LateralSpeedCritic {
  void prepare(const chargenav::CriticContext&) {}  // optional: once per cycle
  void score(const chargenav::CriticBatch& batch, const chargenav::CriticContext&, std::span<double> raw) const {
    for (std::size_t i = 0; i < batch.size(); ++i) raw[i] = -std::abs(batch.twists[i].vy);
  }
};

}  // namespace

int main() {
  try {
    using namespace chargenav;
    GridMap map(200, 120, 0.05);  // 10 x 6 m, origin (0, 0)
    for (int y = 50; y < 70; ++y)
      for (int x = 80; x < 100; ++x) map.set_blocked(Cell{x, y});  // a 1 x 1 m box at (4..5, 2.5..3.5)
    const DistanceField field = DistanceField::compute(map);
    DwaContext ctx;
    ctx.pose = Pose2{2.8, 3.0, 0.0};  // facing the box, 1.2 m before it
    ctx.velocity = Twist2{0.3, 0.2, 0.0};
    ctx.local_target = Vec2{8.0, 3.0};  // behind the box
    ctx.obstacles = ObstacleView{&map, &field, {}};

    bool ok = true;
    double previous = 1e300;
    for (double weight : {0.0, 0.2, 1.0, 5.0}) {
      DwaPlanner dwa(default_mecanum_robot(), improved_dwa());
      // signed: the raw score is negative, so the sum normalisation shifts it by its minimum.
      if (weight > 0.0) dwa.add_critic(UserCritic({"lateral_speed", weight, true}, LateralSpeedCritic{}));
      const DwaResult r = dwa.plan(ctx);
      std::printf("lateral_speed weight %.2f: status %s, command vx %.3f vy %.3f wz %.3f\n", weight,
                  std::string(to_string(r.status)).c_str(), r.command.vx, r.command.vy, r.command.wz);
      ok = ok && r.status == DwaStatus::ok && std::abs(r.command.vy) <= previous + 1e-12;
      previous = std::abs(r.command.vy);
    }
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}
