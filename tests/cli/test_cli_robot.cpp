/// `chargenav plan` on a real ROS map for a robot with a size: the JSON keys,
/// the no-path message with the narrowest passage, the endpoint error, cut-offs.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <string>

#include "cli_runner.hpp"

namespace chargenav::test {
namespace {

const std::string kDepot = std::string("'") + CHARGENAV_SHARED_DATA + "/ros/depot.yaml'";

TEST(CliRobot, PlansForTheRobotOnARealMapAndReportsFieldsTime) {
  const CliRun r = run_cli("plan " + kDepot + " --start 2,2 --goal 28,13 --robot-radius-m 0.3 --smooth bezier --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"length_m", "path", "grid_path", "cells", "cost", "expanded", "generated", "search_time_s",
                        "fields_time_s", "mean_clearance_m", "min_clearance_m", "smoothing", "options", "status"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["status"], "found");
  EXPECT_EQ(j["options"]["robot_radius_m"], 0.3);
  EXPECT_EQ(j["options"]["effective_corner_rule"], "need_both");
  // Metrics are measured for the planning disc: clearance minus 0.3 m stays >= 0.
  EXPECT_GE(j["min_clearance_m"].get<double>(), -1e-9);
  EXPECT_GT(j["mean_clearance_m"].get<double>(), 0.3);
  EXPECT_GE(j["fields_time_s"].get<double>(), 0.0);
  EXPECT_EQ(j["metrics"]["clearance_radius_m"], 0.3);
}

TEST(CliRobot, ARenamedFlagNamesItsNewSpelling) {
  const CliRun r = run_cli("plan " + kDepot + " --start 2,2 --goal 28,13 --robot-radius 0.3");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--robot-radius: this flag is now --robot-radius-m"), std::string::npos) << r.err;
  const CliRun t = run_cli("plan " + kDepot + " --start 2,2 --goal 28,13 --timeout=1");
  EXPECT_EQ(t.code, 2);
  EXPECT_NE(t.err.find("--timeout-s"), std::string::npos) << t.err;
}

TEST(CliRobot, CompareJsonEchoesTheClearanceRadiusItMeasuredFor) {
  // NB: compare measures the minimum clearance for the planning disc; its JSON's
  // metrics block must say so (it once echoed the flag's default 0 instead).
  const CliRun r = run_cli("compare " + kDepot + " --start 2,2 --goal 28,13 --robot-radius-m 0.3 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["metrics"]["clearance_radius_m"], 0.3);
  for (const auto& row : j["rows"]) {
    if (row["found"] && row["planner"] != "bezier") EXPECT_GE(row["min_clearance_m"].get<double>(), -1e-9) << row.dump();
  }
}

TEST(CliRobot, FootprintIsPlannedForItsCircumscribedDiscAndCheckedAsARectangle) {
  const CliRun r = run_cli("plan " + kDepot + " --start 2,2 --goal 28,13 --footprint 0.6,0.5 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["options"]["robot_radius_m"].get<double>(), 0.5 * std::hypot(0.6, 0.5), 1e-12);
  ASSERT_TRUE(j.contains("footprint_min_clearance_m"));
  // The rectangle lies inside its circumscribed disc, so it keeps at least as much.
  EXPECT_GE(j["footprint_min_clearance_m"].get<double>(), j["min_clearance_m"].get<double>() - 1e-9);
}

TEST(CliRobot, TooBigARobotExits3NamingTheNarrowestPassage) {
  // The depot's side rooms open through ~1 m doors: a 1.2 m robot cannot pass.
  const CliRun r = run_cli("plan " + kDepot + " --start 2,2 --goal 28,13 --robot-radius-m 1.5");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("narrowest passage"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("the robot needs 3.000 m"), std::string::npos) << r.err;
}

// Issue 23: one clearance convention in the table, the JSON and the smoothing, and R printed.
TEST(CliRobot, EveryClearanceIsBeyondTheRadiusAndRIsPrinted) {
  const CliRun r = run_cli("plan " + kDepot + " --start 2,2 --goal 28,13 --robot-radius-m 0.3 --smooth bezier --json "
                           "--accept-curvature-violation");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["robot_radius_m"].get<double>(), 0.3);
  const auto& s = j["smoothing"];
  EXPECT_NEAR(s["min_clearance_m"].get<double>(), s["min_centre_distance_m"].get<double>() - 0.3, 1e-12);
  // The smoother's own figure and the metrics' exact one measure the same polyline.
  EXPECT_NEAR(s["min_clearance_m"].get<double>(), j["min_clearance_m"].get<double>(), 1e-6);
  EXPECT_GE(j["mean_clearance_m"].get<double>(), j["min_clearance_m"].get<double>());
  // The path keeps R, so beyond R it is >= 0, while the centre is >= R away.
  EXPECT_GE(j["min_clearance_m"].get<double>(), -1e-9);
  EXPECT_GE(s["min_centre_distance_m"].get<double>(), 0.3 - 1e-9);
  const CliRun t = run_cli("plan " + kDepot + " --start 2,2 --goal 28,13 --footprint 0.5,0.3");
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_NE(t.out.find("robot:    footprint 0.500 x 0.300 m, planned for its circumscribed disc R 0.292 m"),
            std::string::npos)
      << t.out;
  EXPECT_NE(t.out.find("robot_radius_m"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("footprint_min_clearance_m"), std::string::npos) << t.out;
}

// Issue 23: a path the robot cannot follow is exit 4 unless accepted, and an explicit
// --smooth-min-turning-radius-m is not replaced by the fine-grid default on a SLAM map.
TEST(CliRobot, CurvatureLimitThatCannotBeMetIsExit4UnlessAccepted) {
  const std::string base = "plan " + kDepot + " --start 2,2 --goal 28,13 --robot-radius-m 0.3 --smooth bezier --json";
  const CliRun def = run_cli(base);
  const auto jd = nlohmann::json::parse(def.out);
  EXPECT_EQ(jd["smoothing"]["kappa_max"].get<double>(), 4.0);  // the documented fine-grid default, 0.25 m
  EXPECT_EQ(def.code, jd["smoothing"]["meets_curvature_limit"].get<bool>() ? 0 : 4) << def.err;
  const CliRun big = run_cli(base + " --smooth-min-turning-radius-m 2.0");
  ASSERT_FALSE(big.out.empty()) << big.err;
  const auto jb = nlohmann::json::parse(big.out);
  EXPECT_EQ(jb["smoothing"]["kappa_max"].get<double>(), 0.5);  // 1 / 2.0 m: the user's value holds
  EXPECT_EQ(jb["smoothing"]["min_turning_radius_m"].get<double>(), 2.0);
  // A 2 m turning radius cannot be met between the depot's racks.
  EXPECT_FALSE(jb["smoothing"]["meets_curvature_limit"].get<bool>()) << jb["smoothing"].dump();
  EXPECT_EQ(big.code, 4) << big.err;
  EXPECT_NE(big.err.find("does not keep the curvature limit 0.500 1/m"), std::string::npos) << big.err;
  EXPECT_NE(big.err.find("--accept-curvature-violation"), std::string::npos) << big.err;
  const CliRun ok = run_cli(base + " --smooth-min-turning-radius-m 2.0 --accept-curvature-violation");
  EXPECT_EQ(ok.code, 0) << ok.err;
  EXPECT_TRUE(nlohmann::json::parse(ok.out)["smoothing"]["curvature_violation_accepted"].get<bool>());
  EXPECT_NE(ok.err.find("warning"), std::string::npos) << ok.err;
  // Both flags given: the fine-grid one applies on the fine grid, as documented.
  const CliRun both = run_cli(base + " --smooth-min-turning-radius-m 2.0 --smooth-fine-grid-min-turning-radius-m 0.3 "
                              "--accept-curvature-violation");
  EXPECT_NEAR(nlohmann::json::parse(both.out)["smoothing"]["kappa_max"].get<double>(), 1.0 / 0.3, 1e-12);
}

TEST(CliRobot, StartTooCloseIsExit2UnlessEscaping) {
  // (5, 0.4) m is 0.175 m from the depot's outer wall.
  const CliRun bad = run_cli("plan " + kDepot + " --start 5,0.4 --goal 28,13 --robot-radius-m 0.3");
  EXPECT_EQ(bad.code, 2);
  // Where (world and cell), what (too close) and by how much.
  EXPECT_NE(bad.err.find("start (5.025, 0.425) m = cell ("), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("is too close to an obstacle or the map edge (0.175 m < robot radius 0.300 m)"),
            std::string::npos)
      << bad.err;
  const CliRun ok = run_cli("plan " + kDepot + " --start 5,0.4 --goal 28,13 --robot-radius-m 0.3 --endpoints escape");
  EXPECT_EQ(ok.code, 0) << ok.err;
  const CliRun neg = run_cli("plan " + kDepot + " --start 2,2 --goal 28,13 --robot-radius-m -1");
  EXPECT_EQ(neg.code, 2);
  EXPECT_NE(neg.err.find("--robot-radius-m"), std::string::npos) << neg.err;
  const CliRun both = run_cli("plan " + kDepot + " --start 2,2 --goal 28,13 --robot-radius-m 0.3 --footprint 1,1");
  EXPECT_EQ(both.code, 2);
  EXPECT_NE(both.err.find("pass one"), std::string::npos) << both.err;
  const CliRun fp = run_cli("plan " + kDepot + " --start 2,2 --goal 28,13 --footprint 0.6,-1");
  EXPECT_EQ(fp.code, 2);
  EXPECT_NE(fp.err.find("--footprint: length and width must be positive"), std::string::npos) << fp.err;
  // Without a robot size on a fine map the user is told what the path keeps.
  const CliRun point = run_cli("plan " + kDepot + " --start 2,2 --goal 28,13 --json");
  EXPECT_EQ(point.code, 0) << point.err;
  EXPECT_NE(point.err.find("planning for a point robot"), std::string::npos) << point.err;
  EXPECT_NO_THROW({
    const nlohmann::json parsed = nlohmann::json::parse(point.out);
    EXPECT_TRUE(parsed.is_object());
  });
}

TEST(CliRobot, CutoffsGiveAClearResult) {
  const CliRun r = run_cli("plan " + kDepot + " --start 2,2 --goal 28,13 --planner dijkstra --max-expansions 100 --json");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("max_expansions = 100"), std::string::npos) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "max_expansions");
  EXPECT_EQ(j["expanded"], 100);
  const CliRun t = run_cli("plan " + kDepot + " --start 2,2 --goal 28,13 --planner dijkstra --timeout-s 1e-12");
  EXPECT_EQ(t.code, 3);
  EXPECT_NE(t.err.find("timeout"), std::string::npos) << t.err;
  const CliRun bad = run_cli("plan " + kDepot + " --start 2,2 --goal 28,13 --timeout-s -3");
  EXPECT_EQ(bad.code, 2);
}

}  // namespace
}  // namespace chargenav::test
