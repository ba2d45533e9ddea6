// The snippet of docs/embedding.md ("Driving a FusedController"), in a loop that a
// simulated world feeds: paper_moving (a 20 x 20 m map of 1 m cells, four moving
// squares), seeds 1-50. The robot's model and the fusion options come from the scenario
// file, as a robot's would come from its configuration; everything else is the
// snippet: a FusedController given the control period (ControllerSetup), which derives
// its DWA map (20 times finer here) itself; start(), then goal_reached() / step() /
// send the command every period. The "robot" follows the command under the
// acceleration limits; the world moves the squares; a contact counts as a failure.
// Prints each seed's outcome beside run_episode()'s and exits 0 when every seed
// reached the goal. Usage: embedding_loop [paper_moving.yaml] [seeds]
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "chargenav/fusion/fused_controller.hpp"
#include "chargenav/robot/footprint.hpp"
#include "chargenav/robot/motion.hpp"
#include "chargenav/sim/episode.hpp"
#include "chargenav/sim/scenario.hpp"
#include "chargenav/sim/world.hpp"

namespace {

using namespace chargenav;

enum class End { goal, collision, timeout, no_path };

const char* name(End e) {
  switch (e) {
    case End::goal: return "goal";
    case End::collision: return "collision";
    case End::timeout: return "timeout";
    case End::no_path: return "no_path";
  }
  return "?";
}

/// One episode of the snippet's loop on `sc` with the world's seed `seed`.
End snippet_episode(const Scenario& sc, std::uint64_t seed) {
  const WorldSpec& w = *sc.world;  // what exists (the task: sc.task)
  World world(w.truth(), w.moving, seed);
  const double T = 0.1;  // the robot's control period (s)

  // --- the snippet (docs/embedding.md) ---
  const RobotModel robot = sc.robot;                         // or your own
  FusionOptions opt = sc.options(Preset::improved);          // or fusion_preset(Preset::improved)
  ControllerGoal goal;
  goal.pose = sc.task.goal;
  goal.tolerance_m = sc.episode.goal_tolerance_m;
  FusedController ctl(robot, opt, w.known, goal, {.control_period_s = T});  // the map you know now
  // ---

  std::vector<Cell> unseen(w.unknown_cells.begin(), w.unknown_cells.end());
  std::vector<MovingObstacle> seen;
  const double range = sc.episode.sensor.range_m;
  auto perceive = [&](const Pose2& at) {  // the robot's sensor: what lies within range
    std::vector<Cell> cells, rest;
    for (const Cell& c : unseen) (cell_in_range(w.known, c, at.position(), range) ? cells : rest).push_back(c);
    unseen = rest;
    sense_moving(world.moving(), at.position(), range, seen);
    return cells;
  };
  Pose2 pose = sc.task.start;
  Twist2 twist{};
  double t = 0.0;
  std::vector<Cell> cells = perceive(pose);
  if (!ctl.start(t, pose, Perception{cells, seen})) return End::no_path;
  const int sub = 10;
  const double h = T / sub;
  while (!ctl.goal_reached(pose)) {  // every 0.1 s
    if (t >= sc.episode.time_limit_s) return End::timeout;
    cells = perceive(pose);
    const ControlStep s = ctl.step(t, pose, twist, Perception{cells, seen});
    for (int k = 0; k < sub; ++k) {  // send_body_twist(s.command): the robot drives one period
      twist = accelerate_toward(robot, twist, s.command, h);
      pose = integrate_twist(pose, twist, h);
      world.step(h);
      t += h;
      const PlacedFootprint fp = place_footprint(robot.footprint, pose);
      if (std::min(world.static_distance(fp), world.moving_distance(fp)) <= 1e-9) return End::collision;
    }
  }
  return End::goal;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string path = argc > 1 ? argv[1] : CHARGENAV_EXAMPLE_SCENARIO;
    const int seeds = argc > 2 ? std::atoi(argv[2]) : 50;
    const Scenario sc = load_scenario(path);
    int snippet_goals = 0, episode_goals = 0;
    for (int seed = 1; seed <= seeds; ++seed) {
      const End e = snippet_episode(sc, static_cast<std::uint64_t>(seed));
      const EpisodeResult r = run_episode(sc, sc.options(Preset::improved), static_cast<std::uint64_t>(seed));
      snippet_goals += e == End::goal;
      episode_goals += r.outcome == Outcome::goal;
      std::printf("seed %2d: snippet %-9s run_episode %s\n", seed, name(e), std::string(to_string(r.outcome)).c_str());
    }
    std::printf("goal reached: snippet %d/%d, run_episode %d/%d\n", snippet_goals, seeds, episode_goals, seeds);
    return snippet_goals == seeds ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}
