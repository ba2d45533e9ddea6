// Scenario files: every shipped scenario loads; malformed files give a ParseError naming
// the file, the line and the field.
#include <gtest/gtest.h>

#include <numbers>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>

#include "chargenav/core/error.hpp"
#include "chargenav/sim/scenario.hpp"
#include "sim_test_util.hpp"

namespace chargenav {
namespace {

namespace fs = std::filesystem;

TEST(Scenario, EveryShippedScenarioLoads) {
  ASSERT_FALSE(test::shared_data_or_fail().empty());
  std::vector<std::string> files{"paper_moving.yaml", "paper_unknown.yaml", "parking_garage.yaml"};
  for (const int i : {0, 15, 30, 45, 60, 75, 90, 105, 120, 135}) {
    char b[64];
    std::snprintf(b, sizeof b, "barn/barn_%03d.yaml", i);
    files.push_back(b);
  }
  for (const char* m : {"depot", "smoothers_world", "tb3_sandbox", "map_circular"}) files.push_back(std::string("ros/") + m + ".yaml");
  for (const std::string& f : files) {
    SCOPED_TRACE(f);
    Scenario sc;
    ASSERT_NO_THROW(sc = test::load_shipped(f));
    EXPECT_NO_THROW(sc.validate());
    EXPECT_FALSE(sc.world->known.empty());
  }
  const Scenario pm = test::load_shipped("paper_moving.yaml");
  EXPECT_EQ(pm.world->known.width(), 22);  // the 20 x 20 grid padded by one free cell
  EXPECT_EQ(pm.world->known.origin(), (Vec2{-1.0, -1.0}));
  EXPECT_EQ(pm.world->moving.size(), 4u);
  EXPECT_EQ(pm.task.start.position(), (Vec2{17.5, 18.5}));
  EXPECT_EQ(pm.task.goal.position(), (Vec2{2.5, 0.5}));
  for (const MovingObstacleSpec& m : pm.world->moving) EXPECT_LT(m.speed_max, pm.robot.velocity.vx_max);
  const Scenario pu = test::load_shipped("paper_unknown.yaml");
  EXPECT_EQ(pu.world->unknown_cells.size(), 7u);
  const Scenario pk = test::load_shipped("parking_garage.yaml");
  EXPECT_EQ(pk.robot.kind, DriveKind::mecanum);
  EXPECT_NEAR(pk.world->known.resolution(), 0.2, 1e-12);
  EXPECT_EQ(pk.world->moving.size(), 4u);
  EXPECT_FALSE(pk.world->unknown_cells.empty());
  // BARN: padded by 4 free columns each side, start/goal from the path file.
  const Scenario b0 = test::load_shipped("barn/barn_000.yaml");
  EXPECT_EQ(b0.world->known.width(), 38);
  EXPECT_EQ(b0.world->known.height(), 30);
  EXPECT_EQ(b0.robot.kind, DriveKind::differential);
  EXPECT_NEAR(b0.task.start.x, 0.075, 1e-12);           // column 0 of the BARN grid
  EXPECT_NEAR(b0.task.start.y, (29 - 26 + 0.5) * 0.15, 1e-12);  // path row 26 (top-down)
  EXPECT_NEAR(b0.task.goal.x, 29.5 * 0.15, 1e-12);
  EXPECT_NEAR(b0.task.goal.y, (29 - 18 + 0.5) * 0.15, 1e-12);
}

/// Unsets an environment variable for the scope and restores it after.
class EnvGuard {
 public:
  explicit EnvGuard(const char* name) : name_(name) {
    if (const char* v = std::getenv(name)) old_ = v;
    ::unsetenv(name);
  }
  ~EnvGuard() {
    if (old_) ::setenv(name_, old_->c_str(), 1);
    else ::unsetenv(name_);
  }
  EnvGuard(const EnvGuard&) = delete;
  EnvGuard& operator=(const EnvGuard&) = delete;

 private:
  const char* name_;
  std::optional<std::string> old_;
};

// A clone needs nothing beside it: every shipped scenario, loaded with no option and no
// CHARGENAV_SHARED_DATA, reads its map from inside the repository (the ROS and BARN
// ones from data/third_party).
TEST(Scenario, ShippedScenariosReadOnlyTheRepository) {
  const EnvGuard env("CHARGENAV_SHARED_DATA");
  const fs::path root = fs::weakly_canonical(fs::path(CHARGENAV_SOURCE_DIR));
  const fs::path third_party = root / "data" / "third_party";
  int scenarios = 0, third_party_maps = 0;
  for (const auto& e : fs::recursive_directory_iterator(test::scenario_dir())) {
    if (e.path().extension() != ".yaml") continue;
    std::ifstream in(e.path());
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (text.find("\nimage:") != std::string::npos || text.rfind("image:", 0) == 0) continue;  // a ROS map, not a scenario
    SCOPED_TRACE(e.path().string());
    Scenario sc;
    ASSERT_NO_THROW(sc = load_scenario(e.path().string()));
    ++scenarios;
    const fs::path map = fs::weakly_canonical(fs::path(sc.world->map_source));
    const auto [r, m] = std::mismatch(root.begin(), root.end(), map.begin(), map.end());
    EXPECT_TRUE(r == root.end()) << "the map " << map << " lies outside the repository " << root;
    const auto [t, m2] = std::mismatch(third_party.begin(), third_party.end(), map.begin(), map.end());
    if (t == third_party.end()) ++third_party_maps;
  }
  // The 3 paper / garage files, 3 facility, 10 BARN and 5 ROS scenarios.
  EXPECT_GE(scenarios, 21);
  EXPECT_GE(third_party_maps, 15);
}

/// A scratch folder with a small map, for malformed scenario files.
class BadScenario : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("chargenav_sim_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    std::ofstream(dir_ / "map.txt") << "# resolution: 1\n"
                                       "..........\n"
                                       "..........\n"
                                       "....##....\n"
                                       "....##....\n"
                                       "..........\n";
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// Writes `text` and expects a ParseError whose message names the file, `line`, and
  /// contains `what`.
  void expect_error(const std::string& text, int line, const std::string& what) {
    const std::string path = (dir_ / "bad.yaml").string();
    std::ofstream(path) << text;
    try {
      load_scenario(path);
      ADD_FAILURE() << "no error for:\n" << text;
    } catch (const ParseError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(e.file(), path) << msg;
      EXPECT_EQ(e.line(), line) << msg;
      EXPECT_NE(msg.find(path), std::string::npos) << msg;
      EXPECT_NE(msg.find(what), std::string::npos) << "expected '" << what << "' in: " << msg;
    }
  }

  static std::string base() {
    return test::minimal_scenario_yaml();
  }
  fs::path dir_;
};

TEST_F(BadScenario, ValidBaseLoads) {
  std::ofstream(dir_ / "ok.yaml") << base();
  const Scenario sc = load_scenario((dir_ / "ok.yaml").string());
  EXPECT_EQ(sc.name, "ok");
  EXPECT_EQ(sc.world->known.width(), 10);
  EXPECT_EQ(sc.robot.footprint.radius_m, 0.3);
}

TEST_F(BadScenario, GoalHeadingAndTheNewFields) {
  // Without goal.theta_deg the heading is not a goal condition.
  std::ofstream(dir_ / "ok.yaml") << base();
  const Scenario a = load_scenario((dir_ / "ok.yaml").string());
  EXPECT_FALSE(a.task.goal_heading);
  EXPECT_NEAR(a.episode.goal_heading_tolerance_rad, 10.0 * std::numbers::pi / 180.0, 1e-15);
  EXPECT_EQ(a.episode.dwa_map.resolution_m, 0.05);
  EXPECT_TRUE(a.options(Preset::improved).approach.enabled);
  // With it, it is; the tolerance, the DWA map and the approach options are read.
  std::string t = base();
  t.replace(t.find("goal: {x: 9.5, y: 4.5}"), 22, "goal: {x: 9.5, y: 4.5, theta_deg: 90}");
  std::ofstream(dir_ / "h.yaml") << t + "goal_heading_tolerance_deg: 4\ndwa_map_native_below_m: 0.2\ndwa_map_max_cells: 1000\n"
                                        "overrides:\n  common:\n    fusion: {approach: {distance_m: 0.5, settle_share: 0.25}}\n";
  const Scenario b = load_scenario((dir_ / "h.yaml").string());
  EXPECT_TRUE(b.task.goal_heading);
  EXPECT_NEAR(b.task.goal.theta, std::numbers::pi / 2, 1e-15);
  EXPECT_NEAR(b.episode.goal_heading_tolerance_rad, 4.0 * std::numbers::pi / 180.0, 1e-15);
  EXPECT_EQ(b.episode.dwa_map.native_below_m, 0.2);
  EXPECT_EQ(b.episode.dwa_map.max_cells, 1000u);
  EXPECT_EQ(b.options(Preset::traditional).approach.distance_m, 0.5);
  EXPECT_EQ(b.options(Preset::improved).approach.settle_share, 0.25);
  expect_error(base() + "goal_heading_tolerance_deg: 0\n", 7, "field 'goal_heading_tolerance_deg': expected an angle in (0, 180] deg");
  expect_error(base() + "overrides:\n  common:\n    fusion: {approach: {settle_share: 2}}\n", 9,
               "field 'overrides.common.fusion.approach.settle_share': expected a share in (0, 1]");
  expect_error(base() + "overrides:\n  common:\n    fusion: {approach: {distanc_m: 2}}\n", 9,
               "field 'overrides.common.fusion.approach.distanc_m': unknown field");
}

// Issue 9: sizes a scenario asks for are refused before anything is allocated or run,
// naming the field and the limit; the limits can be raised in the file.
TEST_F(BadScenario, SizeLimitsAreRefusedBeforeAllocation) {
  // 10^9 DWA samples (a 24 GB pose buffer) and an absurd rollout.
  expect_error(base() + "overrides:\n  common:\n    dwa: {samples: {vx: 1000, vy: 1000, wz: 1000}}\n", 9,
               "field 'overrides.common.dwa': dwa.samples: expected at most limits.max_samples (100000) samples (vx x "
               "vy x wz + the brake sample), got 1000 x 1000 x 1000 + 1 = 1000000001");
  expect_error(base() + "overrides:\n  improved:\n    dwa: {horizon_s: 1000, dt_s: 0.1}\n", 9,
               "field 'overrides.improved.dwa': dwa.horizon_s: expected at most limits.max_rollout_poses (16777216) "
               "rollout poses (samples x (horizon_s / dt_s + 1)), got 2001 x 10001 = 20012001 (458 MiB)");
  // A 10^-9 s control period; a time limit giving 10^10 cycles; too many physics steps.
  expect_error(base() + "control_period_s: 1e-9\n", 7,
               "field 'control_period_s': expected a period in [0.0001, 10] s (the limit: 0.0001 s), got 1e-09");
  expect_error(base() + "time_limit_s: 1e9\n", 7,
               "field 'time_limit_s': expected at most limits.max_cycles (1000000) control cycles (time_limit_s / "
               "control_period_s), got 1e+09 s / 0.1 s = 1e+10");
  expect_error(base() + "physics_substeps: 1000\ntime_limit_s: 3000\n", 7,
               "field 'physics_substeps': expected at most limits.max_physics_steps (20000000) physics steps (control "
               "cycles x physics_substeps), got 30000 x 1000 = 3e+07");
  expect_error(base() + "limits: {max_cycles: 0}\n", 7, "field 'limits.max_cycles': expected an integer >= 1, got 0");
  // Raised where more is really needed.
  std::ofstream(dir_ / "long.yaml") << base() + "time_limit_s: 1e6\nlimits: {max_cycles: 20000000, max_physics_steps: 100000000}\n"
                                              "overrides:\n  common:\n    dwa: {samples: {vx: 200, vy: 5, wz: 200}, "
                                              "limits: {max_samples: 300000}}\n";
  const Scenario sc = load_scenario((dir_ / "long.yaml").string());
  EXPECT_EQ(sc.episode.limits.max_cycles, 20000000);
  EXPECT_EQ(sc.episode.max_cycle_count(), 1e7);
  EXPECT_EQ(sc.options(Preset::improved).dwa.limits.max_samples, 300000);
  EXPECT_EQ(sc.options(Preset::traditional).dwa.samples.vx, 200);
  // The library refuses the same (the exception names the field and the limit).
  EpisodeOptions eo;
  eo.control_period_s = 1e-9;
  try {
    eo.validate();
    ADD_FAILURE();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("episode.control_period_s"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("the limit: 0.0001 s"), std::string::npos) << e.what();
  }
  eo = EpisodeOptions{};
  eo.time_limit_s = 1e12;
  try {
    eo.validate();
    ADD_FAILURE();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("limits.max_cycles"), std::string::npos) << e.what();
  }
}

TEST_F(BadScenario, UnknownFieldNamesTheFieldAndItsLine) {
  expect_error(base() + "sensr: {range_m: 3}\n", 7, "field 'sensr': unknown field");
  expect_error(base() + "sensor: {rang_m: 3}\n", 7, "field 'sensor.rang_m': unknown field");
}

TEST_F(BadScenario, WrongTypes) {
  expect_error(base() + "time_limit_s: soon\n", 7, "field 'time_limit_s': expected a number, got 'soon'");
  expect_error(base() + "seed: 1.5\n", 7, "field 'seed': expected an integer");
  expect_error(base() + "sensor: 3\n", 7, "field 'sensor': expected a mapping");
  expect_error(base() + "physics_substeps: 0\n", 7, "field 'physics_substeps': expected an integer in 1..1000");
}

TEST_F(BadScenario, MissingRequiredFields) {
  expect_error("start: {x: 0.5, y: 0.5}\n", 0, "field 'map': required");
  expect_error("map: map.txt\nstart: {x: 0.5, y: 0.5}\ngoal: {x: 9.5, y: 4.5}\n", 0, "field 'robot': required");
  expect_error("map: map.txt\ngoal: {x: 9.5, y: 4.5}\nrobot: {kind: mecanum}\n", 0, "field 'start': required");
  expect_error("map: map.txt\nstart: {x: 0.5}\ngoal: {x: 9.5, y: 4.5}\nrobot: {kind: mecanum}\n", 2,
               "field 'start': needs both x and y");
}

TEST_F(BadScenario, BadEnumsAndValues) {
  expect_error(base() + "on_collision: ignore\n", 7, "field 'on_collision': expected one of stop, count, got 'ignore'");
  expect_error(base() + "preset: best\n", 7, "field 'preset': expected one of traditional, improved");
  expect_error(base() + "goal_tolerance_m: -1\n", 7, "field 'goal_tolerance_m': expected a positive number");
  expect_error(base() + "robot2: 1\n", 7, "field 'robot2': unknown field");
  // Nested robot field: its own line.
  expect_error("map: map.txt\nstart: {x: 0.5, y: 0.5}\ngoal: {x: 9.5, y: 4.5}\nrobot:\n  kind: tank\n", 5,
               "field 'robot.kind': expected one of mecanum, differential, got 'tank'");
  // A library validation (vx_min > vx_max) is reported at the robot's line.
  expect_error(base() + "  velocity: {vx_min: 2.0, vx_max: 1.0}\n", 5, "field 'robot': robot.");
}

TEST_F(BadScenario, OverridesAreChecked) {
  expect_error(base() + "overrides:\n  improved:\n    dwa: {weights: {alpha: -1}}\n", 9,
               "field 'overrides.improved.dwa.weights.alpha': expected a non-negative number");
  expect_error(base() + "overrides:\n  fancy: {}\n", 8, "field 'overrides.fancy': unknown field");
  expect_error(base() + "overrides:\n  common:\n    global: {heuristic: straight}\n", 9,
               "field 'overrides.common.global.heuristic': expected one of manhattan");
}

TEST_F(BadScenario, PlannerReadingAndSmootherModes) {
  // Default: the physical-units improved planner; `reading: paper` gives the literal one.
  std::ofstream(dir_ / "ok.yaml") << base();
  const Scenario a = load_scenario((dir_ / "ok.yaml").string());
  EXPECT_EQ(a.options(Preset::improved).search.improved.ob.scaling, ObScaling::area_fraction);
  EXPECT_EQ(a.options(Preset::improved).search.improved.ob_placement, ObPlacement::cost);
  std::ofstream(dir_ / "p.yaml") << base() +
                                        "overrides:\n  improved:\n    global: {reading: paper, improved: {ob_scale: 2}}\n"
                                        "    smoothing: {collinear_nodes: simplify}\n";
  const Scenario b = load_scenario((dir_ / "p.yaml").string());
  const SearchOptions lit = paper_options(PlannerKind::improved);
  EXPECT_EQ(b.options(Preset::improved).search.improved.ob.scaling, lit.improved.ob.scaling);
  EXPECT_EQ(b.options(Preset::improved).search.improved.ob_placement, lit.improved.ob_placement);
  EXPECT_EQ(b.options(Preset::improved).search.heuristic, lit.heuristic);
  EXPECT_EQ(b.options(Preset::improved).search.improved.ob_scale, 2.0);
  EXPECT_EQ(b.options(Preset::improved).smooth.collinear_nodes, CollinearNodes::simplify);
  expect_error(base() + "overrides:\n  improved:\n    global: {reading: literal}\n", 9,
               "field 'overrides.improved.global.reading': expected one of physical, paper");
  expect_error(base() + "overrides:\n  improved:\n    smoothing: {collinear_nodes: all}\n", 9,
               "field 'overrides.improved.smoothing.collinear_nodes': expected one of keep, merge, simplify, automatic");
}

TEST_F(BadScenario, StartGoalAndObstacles) {
  // (4.5, 2.5) is inside the 2x2 block.
  expect_error("map: map.txt\nstart: {x: 4.5, y: 2.5}\ngoal: {x: 9.5, y: 4.5}\nrobot: {kind: mecanum, footprint: "
               "{shape: circle, radius_m: 0.3}}\n",
               2, "the start (4.500, 2.500) m = cell (4, 2) lies in an obstacle cell of the map");
  expect_error(base() + "unknown_obstacles:\n  - {cells: [0, 0, 30, 1]}\n", 8,
               "field 'unknown_obstacles[0].cells': the rectangle leaves the map");
  expect_error(base() + "moving_obstacles:\n  - {shape: circle, size: 0.3, motion: bounce, speed: 0.5}\n", 8,
               "field 'moving_obstacles[0].position': required for motion: bounce");
  expect_error(base() + "moving_obstacles:\n  - {shape: circle, size: 0.3, motion: bounce, speed: 0.5, position: [4.5, 2.5]}\n",
               8, "starts overlapping a static obstacle");
  expect_error(base() + "moving_obstacles:\n  - {shape: blob, size: 0.3, motion: loop, speed: 1, waypoints: [[1, 1], [2, 2]]}\n",
               8, "field 'moving_obstacles[0].shape': expected one of circle, square");
  expect_error(base() + "moving_obstacles:\n  - {shape: circle, size: 0.3, motion: loop, speed: 1, waypoints: [[1, 1]]}\n",
               8, "field 'moving_obstacles[0].waypoints': expected at least 2 points");
}

// Issue 23: an obstacle that a scenario copied to another map puts inside a wall or off
// the map, or a walker whose route crosses a wall, is an error naming it, where it is and
// the line; not dropped silently. The same obstacles placed in free space load.
TEST_F(BadScenario, ObstaclesInsideWallsOrOffTheMapAreNamed) {
  // The block is cells x 4..5, y 1..2 (world [4, 6] x [1, 3] m).
  expect_error(base() + "unknown_obstacles:\n  - {name: crate, cells: [4, 1, 5, 2]}\n", 8,
               "field 'unknown_obstacles[0]': unknown_obstacles[0] 'crate' (cells (4, 1) to (5, 2), centres (4.500, "
               "1.500) to (5.500, 2.500) m) lies wholly inside the map's obstacles");
  expect_error(base() + "unknown_obstacles:\n  - {box: [4.2, 1.2, 5.8, 2.8]}\n", 8, "lies wholly inside the map's obstacles");
  expect_error(base() + "unknown_obstacles:\n  - {name: pallet, box: [8.5, 3.5, 11, 4.5]}\n", 8,
               "unknown_obstacles[0] 'pallet', box [8.500, 3.500, 11.000, 4.500] m, reaches off the map");
  // A walker's leg through the block, a waypoint inside it, a loop's closing leg through it.
  const std::string walker = "moving_obstacles:\n  - name: bob\n    shape: circle\n    size: 0.2\n    motion: ping_pong\n"
                             "    speed: 0.5\n    waypoints:\n";
  expect_error(base() + walker + "      - [3.5, 1.5]\n      - [6.5, 1.5]\n", 15,
               "moving_obstacles[0] 'bob': the leg from (3.500, 1.500) to (6.500, 1.500) m crosses an obstacle cell");
  expect_error(base() + walker + "      - [1.5, 1.5]\n      - [4.5, 1.5]\n", 15,
               "moving_obstacles[0] 'bob': waypoint (4.500, 1.500) m = cell (4, 1) lies in an obstacle cell");
  expect_error(base() + "moving_obstacles:\n  - {shape: circle, size: 0.2, motion: loop, speed: 0.5, waypoints: [[3.5, 0.5], "
                        "[6.5, 0.5], [6.5, 3.5]]}\n",
               8, "moving_obstacles[0]: the leg from (6.500, 3.500) to (3.500, 0.500) m crosses");
  // Partly against the block, or beside it: they load, and the free part is kept.
  std::ofstream(dir_ / "ok.yaml") << base() + "unknown_obstacles:\n  - {cells: [3, 1, 4, 1]}\n" + walker +
                                         "      - [1.5, 0.5]\n      - [8.5, 0.5]\n      - [8.5, 3.5]\n";
  const Scenario ok = load_scenario((dir_ / "ok.yaml").string());
  ASSERT_EQ(ok.world->unknown_cells.size(), 1u);
  EXPECT_EQ(ok.world->unknown_cells[0], (Cell{3, 1}));
  EXPECT_EQ(ok.world->moving.size(), 1u);
}

// Issue 23: a turning radius the scenario gives is not replaced by the fine-grid default.
TEST_F(BadScenario, AGivenTurningRadiusHoldsOnFineGrids) {
  std::ofstream(dir_ / "r.yaml") << base() + "overrides:\n  common:\n    smoothing: {min_turning_radius_m: 2.0}\n";
  const Scenario a = load_scenario((dir_ / "r.yaml").string());
  for (const FusionOptions* f : {&a.options(Preset::traditional), &a.options(Preset::improved)}) {
    EXPECT_EQ(effective_min_turning_radius(f->smooth, 0.05), 2.0);
    EXPECT_EQ(effective_min_turning_radius(f->smooth, 1.0), 2.0);
  }
  std::ofstream(dir_ / "b.yaml") << base() + "overrides:\n  common:\n    smoothing: {min_turning_radius_m: 2.0, "
                                              "fine_grid_min_turning_radius_m: 0.3}\n";
  const Scenario b = load_scenario((dir_ / "b.yaml").string());
  EXPECT_EQ(effective_min_turning_radius(b.options(Preset::improved).smooth, 0.05), 0.3);
  EXPECT_EQ(effective_min_turning_radius(b.options(Preset::improved).smooth, 1.0), 2.0);
  // Neither given: the documented defaults (0.25 m on fine grids, 0.5 m otherwise).
  std::ofstream(dir_ / "c.yaml") << base();
  const Scenario c = load_scenario((dir_ / "c.yaml").string());
  EXPECT_EQ(effective_min_turning_radius(c.options(Preset::improved).smooth, 0.05), 0.25);
  EXPECT_EQ(effective_min_turning_radius(c.options(Preset::improved).smooth, 1.0), 0.5);
}

TEST(Scenario, EveryFileUnderDataScenariosLoads) {
  ASSERT_FALSE(test::shared_data_or_fail().empty());
  int n = 0;
  for (const auto& e : fs::recursive_directory_iterator(test::scenario_dir())) {
    if (e.path().extension() != ".yaml") continue;
    // NB: a ROS map YAML beside its scenarios (`image:`) is not a scenario.
    std::ifstream in(e.path());
    std::string line;
    bool is_map = false;
    while (std::getline(in, line)) is_map = is_map || line.rfind("image:", 0) == 0;
    if (is_map) continue;
    SCOPED_TRACE(e.path().string());
    EXPECT_NO_THROW(test::load_shipped(fs::relative(e.path(), test::scenario_dir()).string()));
    ++n;
  }
  EXPECT_GT(n, 10);
}

TEST_F(BadScenario, FilesAndSyntax) {
  expect_error("map: nowhere.txt\nstart: {x: 0.5, y: 0.5}\n", 1, "field 'map': cannot load the map");
  expect_error(base() + "sensor: {range_m: [1, 2}\n", 7, "YAML syntax error");
  expect_error(base() + "seed: 1\nseed: 2\n", 8, "field 'seed': given twice");
  try {
    load_scenario((dir_ / "missing.yaml").string());
    ADD_FAILURE() << "no error for a missing file";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

TEST_F(BadScenario, SharedDataPlaceholder) {
  const fs::path sub = dir_ / "data";
  fs::create_directories(sub);
  fs::copy_file(dir_ / "map.txt", sub / "m.txt");
  std::ofstream(dir_ / "ph.yaml") << "map: ${CHARGENAV_SHARED_DATA}/m.txt\nstart: {x: 0.5, y: 0.5}\n"
                                     "goal: {x: 9.5, y: 4.5}\nrobot: {kind: mecanum}\n";
  ScenarioLoadOptions o;
  o.shared_data_dir = sub.string();
  const Scenario sc = load_scenario((dir_ / "ph.yaml").string(), o);
  EXPECT_EQ(sc.world->map_source, (sub / "m.txt").lexically_normal().string());
}

// Without the option and the environment variable, ${CHARGENAV_SHARED_DATA} is
// A/data/third_party for the nearest ancestor A of the scenario's folder that has one; a
// shared/data folder (the old layout beside the clone) is not looked for; the variable
// beats the search and the option beats the variable.
TEST_F(BadScenario, SharedDataFallsBackToTheNearestThirdPartyFolder) {
  const EnvGuard env("CHARGENAV_SHARED_DATA");
  const std::string text = "map: ${CHARGENAV_SHARED_DATA}/m.txt\nstart: {x: 0.5, y: 0.5}\n"
                           "goal: {x: 9.5, y: 4.5}\nrobot: {kind: mecanum}\n";
  const auto put = [&](const fs::path& dir, const std::string& file) {
    fs::create_directories(dir);
    if (file == "m.txt") fs::copy_file(dir_ / "map.txt", dir / file);
    else std::ofstream(dir / file) << text;
    return (dir / file).lexically_normal();
  };
  const fs::path outer = put(dir_ / "a" / "data" / "third_party", "m.txt");
  const fs::path inner = put(dir_ / "a" / "inner" / "data" / "third_party", "m.txt");
  const fs::path old_layout = put(dir_ / "b" / "shared" / "data", "m.txt");
  const fs::path near_inner = put(dir_ / "a" / "inner" / "data" / "scenarios" / "ros", "s.yaml");
  const fs::path near_outer = put(dir_ / "a" / "other", "s.yaml");
  const fs::path lone = put(dir_ / "b" / "x", "s.yaml");

  EXPECT_EQ(load_scenario(near_inner.string()).world->map_source, inner.string());
  EXPECT_EQ(load_scenario(near_outer.string()).world->map_source, outer.string());
  // No data/third_party above dir_/b/x (temp_directory_path()'s ancestors have none).
  try {
    load_scenario(lone.string());
    ADD_FAILURE() << "no error for ${CHARGENAV_SHARED_DATA} with nothing to resolve it";
  } catch (const ParseError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(e.line(), 1) << msg;
    EXPECT_NE(msg.find("cannot resolve ${CHARGENAV_SHARED_DATA}"), std::string::npos) << msg;
    EXPECT_NE(msg.find("data/third_party"), std::string::npos) << msg;
  }
  ::setenv("CHARGENAV_SHARED_DATA", old_layout.parent_path().c_str(), 1);
  EXPECT_EQ(load_scenario(near_inner.string()).world->map_source, old_layout.string());
  EXPECT_EQ(load_scenario(lone.string()).world->map_source, old_layout.string());
  ScenarioLoadOptions o;
  o.shared_data_dir = outer.parent_path().string();
  EXPECT_EQ(load_scenario(lone.string(), o).world->map_source, outer.string());
}

}  // namespace
}  // namespace chargenav
