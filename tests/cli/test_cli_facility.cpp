// `chargenav facility`: the map and scenario it writes round-trip through the
// loaders, the shipped data/scenarios/facility files are what it generates, and bad
// flags give one clear error line and exit 2.
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <filesystem>
#include <sstream>
#include <nlohmann/json.hpp>

#include "chargenav/grid/facility.hpp"
#include "chargenav/grid/map_io.hpp"
#include "chargenav/sim/scenario.hpp"
#include "cli_runner.hpp"

using chargenav::test::read_all;
using chargenav::test::run_cli;
using chargenav::test::TempDir;
namespace fs = std::filesystem;

TEST(CliFacility, WritesAMapAndAScenarioThatLoad) {
  TempDir dir;
  const auto out = dir.path / "fac";
  const auto r = run_cli("facility --out '" + out.string() + "' --resolution 0.2 --seed 3 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["width_cells"], 500);
  EXPECT_EQ(j["height_cells"], 300);
  EXPECT_EQ(j["moving_obstacles"], 6);
  for (const char* f : {"facility.yaml", "facility.pgm", "facility_scenario.yaml"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  // The map is the library's facility.
  chargenav::FacilityOptions o;
  o.resolution_m = 0.2;
  o.seed = 3;
  const chargenav::Facility fac = chargenav::generate_parking_facility(o);
  EXPECT_EQ(chargenav::load_ros_map((out / "facility.yaml").string()).grid, fac.grid);
  // The scenario: the facility's start and goal (with the goal heading), the trolley,
  // the moving obstacles and the Mecanum robot.
  const chargenav::Scenario sc = chargenav::load_scenario((out / "facility_scenario.yaml").string());
  EXPECT_EQ(sc.world->known, fac.grid);
  EXPECT_NEAR(sc.task.start.x, fac.start.x, 1e-3);
  EXPECT_NEAR(sc.task.start.y, fac.start.y, 1e-3);
  EXPECT_NEAR(sc.task.goal.x, fac.goal.x, 1e-3);
  EXPECT_NEAR(sc.task.goal.y, fac.goal.y, 1e-3);
  EXPECT_NEAR(std::cos(sc.task.goal.theta), std::cos(fac.goal.theta), 1e-6);
  EXPECT_FALSE(sc.world->unknown_cells.empty());
  EXPECT_EQ(sc.world->moving.size(), 6u);
  EXPECT_NO_THROW(sc.validate());
}

TEST(CliFacility, TheSameFlagsGiveTheSameBytes) {
  TempDir dir;
  const auto a = dir.path / "a", b = dir.path / "b";
  ASSERT_EQ(run_cli("facility --out '" + a.string() + "' --resolution 0.1 --seed 9 --cars 2 --pedestrians 4").code, 0);
  ASSERT_EQ(run_cli("facility --out '" + b.string() + "' --resolution 0.1 --seed 9 --cars 2 --pedestrians 4").code, 0);
  for (const char* f : {"facility.yaml", "facility.pgm", "facility_scenario.yaml"}) {
    EXPECT_EQ(read_all(a / f), read_all(b / f)) << f;
  }
}

/// The scenario's lines without the ones that follow the planned route (the trolley
/// and the time limit), which move when the search module's planner changes.
std::string without_route_lines(const std::string& text) {
  std::istringstream in(text);
  std::string line, out;
  while (std::getline(in, line)) {
    if (line.rfind("  - {name: trolley", 0) == 0 || line.rfind("time_limit_s:", 0) == 0) continue;
    out += line + "\n";
  }
  return out;
}

TEST(CliFacility, ShippedFilesAreUpToDate) {
  // data/scenarios/facility/res_R is `chargenav facility --out DIR --resolution R --seed 1`.
  for (const char* res : {"0.2", "0.1", "0.05"}) {
    TempDir dir;
    const auto r = run_cli("facility --out '" + dir.path.string() + "' --resolution " + res + " --seed 1");
    ASSERT_EQ(r.code, 0) << r.err;
    const fs::path shipped = fs::path(CHARGENAV_SOURCE_DIR) / "data/scenarios/facility" / (std::string("res_") + res);
    for (const char* f : {"facility.yaml", "facility.pgm"}) {
      ASSERT_TRUE(fs::exists(shipped / f)) << shipped / f;
      EXPECT_TRUE(read_all(shipped / f) == read_all(dir.path / f)) << shipped / f << " differs: regenerate it";
    }
    EXPECT_EQ(without_route_lines(read_all(shipped / "facility_scenario.yaml")),
              without_route_lines(read_all(dir.path / "facility_scenario.yaml")))
        << shipped << ": regenerate it";
    // The shipped trolley stands in an aisle, clear of every static obstacle.
    const chargenav::Scenario sc = chargenav::load_scenario((shipped / "facility_scenario.yaml").string());
    ASSERT_FALSE(sc.world->unknown_cells.empty());
    const chargenav::Facility fac = [&] {
      chargenav::FacilityOptions o;
      o.resolution_m = std::stod(res);
      return chargenav::generate_parking_facility(o);
    }();
    const chargenav::Vec2 t = sc.world->known.cell_center(sc.world->unknown_cells[sc.world->unknown_cells.size() / 2]);
    bool in_aisle = false;
    for (const auto& a : fac.aisles) in_aisle = in_aisle || a.area.contains(t);
    EXPECT_TRUE(in_aisle) << res;
    for (const auto* list : {&fac.cars, &fac.pillars, &fac.walls})
      for (const auto& b : *list) {
        const double dx = std::max({b.x0 - t.x, 0.0, t.x - b.x1}), dy = std::max({b.y0 - t.y, 0.0, t.y - b.y1});
        EXPECT_GE(std::hypot(dx, dy), 1.0) << res;
      }
  }
}

TEST(CliFacility, BadFlagsGiveAClearErrorAndExit2) {
  TempDir dir;
  const std::string out = " --out '" + (dir.path / "x").string() + "'";
  struct Case {
    std::string args, expect;
  };
  for (const Case& c : {Case{"--resolution -1", "resolution_m"}, Case{"--resolution 0.3", "width_m"},
                        Case{"--bay-rows 3", "bay_rows"}, Case{"--lane-width-m 4", "lane_width_m"},
                        Case{"--height-m 30", "height_m"}, Case{"--fill-ratio 2", "fill_ratio"},
                        Case{"--entrance north:0", "west"}, Case{"--entrance west", "SIDE:AISLE"},
                        Case{"--entrance east:7", "aisle"}, Case{"--cars 20", "--cars"},
                        Case{"--trolley-at 1.5", "--trolley-at"}, Case{"--resolution abc", "--resolution"}}) {
    const auto r = run_cli("facility" + out + " " + c.args);
    EXPECT_EQ(r.code, 2) << c.args;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.args << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << c.args;
  }
  const auto r = run_cli("facility --resolution 0.2");  // --out is required
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir.path / "x")) << "nothing is written on bad input";
}
