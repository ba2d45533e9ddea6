// `chargenav scen MAP SCEN --planner NAME`: every optimal planner (traditional,
// dijkstra, jps) agrees with a MovingAI scenario file, a wrong optimal length is
// reported as a mismatch (exit 3), and a planner whose lengths are not optimal is
// refused (exit 2).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <string>

#include "cli_runner.hpp"

using chargenav::test::run_cli;
using chargenav::test::TempDir;

namespace {

const std::string kDir = std::string(CHARGENAV_SHARED_DATA) + "/movingai/";

TEST(CliScen, EveryOptimalPlannerMatchesTheFile) {
  for (const char* planner : {"traditional", "dijkstra", "jps"}) {
    // NB: dijkstra is slow on den312d's long problems: every 8th for all three.
    const auto r = run_cli("scen '" + kDir + "den312d.map' '" + kDir + "den312d.map.scen' --stride 8 --planner " +
                           planner + " --json");
    ASSERT_EQ(r.code, 0) << planner << "\n" << r.out << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["planner"], planner);
    EXPECT_EQ(j["problems"], 40);  // 320 problems, every 8th
    EXPECT_EQ(j["mismatches"], 0);
    EXPECT_GT(j["expanded_total"].get<double>(), 0.0);
  }
}

TEST(CliScen, AWrongLengthIsAMismatchForJps) {
  TempDir d;
  // (3,1) -> (6,2) on arena (file coordinates, free open floor): the optimal length
  // is 2 + sqrt 2 = 3.41421, not 3.5.
  const auto scen = d.write("bad.scen", "version 1\n0\tarena.map\t49\t49\t3\t1\t6\t2\t3.5\n");
  const auto r = run_cli("scen '" + kDir + "arena.map' '" + scen.string() + "' --planner jps");
  EXPECT_EQ(r.code, 3) << r.out << r.err;
  EXPECT_NE(r.out.find("planner: jps"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("mismatch: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("bad.scen:2"), std::string::npos) << r.out;
}

TEST(CliScen, RefusesPlannersThatAreNotOptimal) {
  for (const char* planner : {"improved", "reference8", "astar"}) {
    const auto r = run_cli("scen '" + kDir + "arena.map' '" + kDir + "arena.map.scen' --planner " + planner);
    EXPECT_EQ(r.code, 2) << planner << "\n" << r.out << r.err;
    EXPECT_NE(r.err.find("--planner"), std::string::npos) << r.err;
  }
}

}  // namespace
