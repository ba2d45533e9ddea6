#pragma once
// Shared helpers of the sim tests: data locations and small random maps.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "chargenav/core/random.hpp"
#include "chargenav/grid/grid_map.hpp"
#include "chargenav/robot/robot_model.hpp"
#include "chargenav/fusion/sensing.hpp"
#include "chargenav/sim/scenario.hpp"
#include "chargenav/sim/unknown_obstacles.hpp"

namespace chargenav::test {

/// A KnownMap fed by the simulator's ideal sensor, as run_episode feeds the
/// controller's: sense() hands what the sensor reveals to add_obstacles().
struct SensedMap : KnownMap {
  UnknownObstacleSensor sensor;
  SensedMap(const GridMap& known, const GridMap& truth, int dwa_factor = 1, double exact_below_m = 5.0)
      : KnownMap(known, dwa_factor, exact_below_m), sensor(known, truth) {}
  std::span<const Cell> sense(Vec2 from, double range) { return add_obstacles(sensor.sense(from, range)); }
  std::size_t pending() const noexcept { return sensor.pending(); }
};


/// The smallest valid scenario file (six lines, the map beside it as map.txt): the
/// base the bad-scenario tests add their one bad line to.
inline std::string minimal_scenario_yaml() {
  return "map: map.txt\n"               // 1
         "start: {x: 0.5, y: 0.5}\n"    // 2
         "goal: {x: 9.5, y: 4.5}\n"     // 3
         "robot:\n"                     // 4
         "  kind: mecanum\n"            // 5
         "  footprint: {shape: circle, radius_m: 0.3}\n";  // 6
}

inline std::string scenario_dir() { return std::string(CHARGENAV_SOURCE_DIR) + "/data/scenarios"; }

/// The third-party benchmark data folder (CHARGENAV_SHARED_DATA, default the repository's
/// data/third_party); a test that needs it fails (never skips) when it is missing.
inline std::string shared_data_or_fail() {
  const std::string d = CHARGENAV_SHARED_DATA;
  if (!std::filesystem::is_directory(d + "/barn")) {
    ADD_FAILURE() << "the third-party benchmark data is missing: expected " << d
                  << "/barn (the repository's data/third_party, or CHARGENAV_SHARED_DATA; "
                     "data/third_party/README.md)";
    return {};
  }
  return d;
}

inline Scenario load_shipped(const std::string& rel) {
  ScenarioLoadOptions o;
  o.shared_data_dir = CHARGENAV_SHARED_DATA;
  return load_scenario(scenario_dir() + "/" + rel, o);
}

/// Blocks every cell of `m` whose centre lies in the box [lo, hi].
/// An obstacle that moves straight at `speed` from `at` along `heading` (bouncing off
/// walls); speed 0 stands.
inline MovingObstacleSpec bouncing(ObstacleShape shape, double size, Vec2 at, double heading, double speed) {
  MovingObstacleSpec s;
  s.shape = shape;
  s.size = size;
  s.motion = MotionKind::bounce;
  s.speed_min = s.speed_max = speed;
  s.position = at;
  s.heading_rad = heading;
  return s;
}

inline void block_rect(GridMap& m, Vec2 lo, Vec2 hi) {
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x) {
      const Vec2 c = m.cell_center(Cell{x, y});
      if (c.x >= lo.x && c.x <= hi.x && c.y >= lo.y && c.y <= hi.y) m.set_blocked(Cell{x, y}, true);
    }
}

/// A width x height map with each cell blocked with probability p.
inline GridMap random_map(Rng& rng, int width, int height, double res, double p, Vec2 origin = {0.0, 0.0}) {
  GridMap m(width, height, res, origin);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      if (rng.bernoulli(p)) m.set_blocked(Cell{x, y}, true);
  return m;
}

/// A small open scenario built in code: a 12 x 8 m room at 0.25 m with a wall segment
/// (x = 6 m, y 2-6 m) between the start (1.5, 4) and the goal (10.5, 4), for a round
/// Mecanum robot of radius 0.3 m; no moving obstacles.
inline Scenario small_room(double time_limit_s = 60.0) {
  Scenario sc;
  sc.name = "small_room";
  WorldSpec w;
  w.known = GridMap(48, 32, 0.25);
  for (int y = 8; y < 24; ++y) w.known.set_blocked(Cell{24, y}, true);
  sc.set_world(std::move(w));
  sc.robot = default_mecanum_robot();
  sc.robot.footprint.shape = FootprintShape::circle;
  sc.robot.footprint.radius_m = 0.3;
  sc.task.start = Pose2{1.5, 4.0, 0.0};
  sc.task.goal = Pose2{10.5, 4.0, 0.0};
  sc.episode.time_limit_s = time_limit_s;
  return sc;
}

}  // namespace chargenav::test
