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

TEST(CliRobot, StartTooCloseIsExit2UnlessEscaping) {
  // (5, 0.4) m is 0.175 m from the depot's outer wall.
  const CliRun bad = run_cli("plan " + kDepot + " --start 5,0.4 --goal 28,13 --robot-radius-m 0.3");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("closer than the robot radius 0.300 m"), std::string::npos) << bad.err;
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
