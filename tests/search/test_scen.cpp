// MovingAI scenarios: the parser, the tolerance rule, and our A* against the
// published optimal lengths of data/third_party/movingai.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "chargenav/core/error.hpp"
#include "chargenav/grid/map_io.hpp"
#include "chargenav/search/movingai_scen.hpp"

using namespace chargenav;

namespace {

std::string movingai_dir() {
  const std::string d = std::string(CHARGENAV_SHARED_DATA) + "/movingai";
  if (!std::filesystem::is_directory(d))
    ADD_FAILURE() << "MovingAI benchmark data missing: expected the folder " << d
                  << " (the repository's data/third_party, or CHARGENAV_SHARED_DATA; data/third_party/README.md)";
  return d;
}

std::string parse_error(const std::string& text) {
  try {
    parse_scenarios(text, "t.scen");
  } catch (const ParseError& e) {
    return e.what();
  }
  return "no throw";
}

void run_file(const std::string& map_file, const std::string& scen_file, std::size_t stride, std::size_t min_problems,
              PlannerKind planner = PlannerKind::traditional) {
  const std::string d = movingai_dir();
  const LoadedMap m = load_movingai_map(d + "/" + map_file);
  const auto problems = load_scenarios(d + "/" + scen_file);
  ASSERT_FALSE(problems.empty());
  for (const auto& p : problems) ASSERT_EQ(scen_map_file_name(p), map_file) << p.line;
  ScenRunOptions o;
  o.search = scen_search_options(planner);
  o.stride = stride;
  const ScenRunResult r = run_scenario(m.grid, problems, o);
  EXPECT_GE(r.problems, min_problems) << scen_file;
  EXPECT_EQ(r.problems, (problems.size() + stride - 1) / stride);
  for (std::size_t i = 0; i < std::min<std::size_t>(r.mismatches.size(), 10); ++i)
    ADD_FAILURE() << r.mismatches[i].detail;
  EXPECT_TRUE(r.mismatches.empty()) << r.mismatches.size() << " of " << r.problems << " problems mismatch in "
                                    << scen_file;
  EXPECT_GT(r.expanded, 0u);
  EXPECT_GT(r.expansions_per_s, 0.0);
  EXPECT_GE(r.total_time_s, r.search_time_s);
}

}  // namespace

TEST(Scen, ParsesLinesFlipsRowsAndKeepsFolders) {
  const std::string text =
      "version 1\n"
      "0\tmaps/dao/arena.map\t49\t49\t1\t11\t1\t12\t1\n"
      "3\tarena.map\t49\t49\t10\t0\t12\t48\t48.82843\r\n"
      "\n";
  const auto p = parse_scenarios(text, "x.scen");
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0].bucket, 0);
  EXPECT_EQ(p[0].map, "maps/dao/arena.map");
  EXPECT_EQ(scen_map_file_name(p[0]), "arena.map");
  EXPECT_EQ(p[0].start_file, (Cell{1, 11}));
  EXPECT_EQ(p[0].start, (Cell{1, 49 - 1 - 11}));
  EXPECT_EQ(p[1].goal, (Cell{12, 0}));
  EXPECT_EQ(p[1].line, 3);
  EXPECT_EQ(p[1].source, "x.scen");
  EXPECT_DOUBLE_EQ(p[1].optimal, 48.82843);
}

// Tolerances follow the printing: "%g" files (6 significant digits, trailing
// zeros dropped) vs fixed-decimal files.
TEST(Scen, ToleranceFollowsThePrintedDigits) {
  const auto g = parse_scenarios(
      "version 1\n0\ta.map\t2000\t2000\t0\t0\t0\t1\t1\n0\ta.map\t2000\t2000\t0\t0\t5\t5\t7.07107\n"
      "0\ta.map\t2000\t2000\t0\t0\t1000\t1000\t1414.21\n");
  // S = 6 significant digits in the file; + one float ulp + the double slack.
  auto ulp32 = [](double v) { return std::ldexp(1.0, std::ilogb(v) - 23); };
  EXPECT_DOUBLE_EQ(g[0].tolerance, 0.5e-5 + ulp32(1.0) + 1e-9);             // "1" = 1.00000
  EXPECT_DOUBLE_EQ(g[1].tolerance, 0.5e-5 + ulp32(7.07107) + 7.07107e-9);   // "7.07107"
  EXPECT_DOUBLE_EQ(g[2].tolerance, 0.5e-2 + ulp32(1414.21) + 1414.21e-9);   // 6th digit of "1414.21" = 0.01
  const auto f = parse_scenarios("version 1\n0\ta.map\t9\t9\t0\t0\t1\t1\t1.41421356\n0\ta.map\t9\t9\t0\t0\t0\t1\t1.00000000\n");
  EXPECT_NEAR(f[0].tolerance, 0.5e-8, 2e-9);
  EXPECT_NEAR(f[1].tolerance, 0.5e-8, 2e-9);
}

TEST(Scen, BadLinesThrowParseErrorWithLineAndField) {
  EXPECT_NE(parse_error("").find("version 1"), std::string::npos);
  EXPECT_NE(parse_error("version 2\n").find("version"), std::string::npos);
  EXPECT_NE(parse_error("0\ta.map\t9\t9\t0\t0\t1\t1\t1\n").find("t.scen:1"), std::string::npos);
  const std::string few = parse_error("version 1\n0\ta.map\t9\t9\t0\t0\t1\t1\n");
  EXPECT_NE(few.find("t.scen:2"), std::string::npos) << few;
  EXPECT_NE(few.find("9 tab-separated fields"), std::string::npos) << few;
  const std::string bad_x = parse_error("version 1\n0\ta.map\t9\t9\tx\t0\t1\t1\t1\n");
  EXPECT_NE(bad_x.find("start x"), std::string::npos) << bad_x;
  const std::string bad_len = parse_error("version 1\n0\ta.map\t9\t9\t0\t0\t1\t1\tlong\n");
  EXPECT_NE(bad_len.find("optimal length"), std::string::npos) << bad_len;
  EXPECT_NE(parse_error("version 1\n0\ta.map\t9\t9\t0\t0\t1\t1\t-1\n").find("optimal length"), std::string::npos);
  const std::string outside = parse_error("version 1\n0\ta.map\t9\t9\t0\t9\t1\t1\t1\n");
  EXPECT_NE(outside.find("outside the 9x9 map"), std::string::npos) << outside;
  EXPECT_NE(parse_error("version 1\n0\ta.map\t0\t9\t0\t0\t1\t1\t1\n").find("positive size"), std::string::npos);
  EXPECT_THROW(load_scenarios("/nonexistent/x.scen"), ParseError);
}

TEST(Scen, MapSizeMustMatch) {
  GridMap m(10, 10);
  const auto p = parse_scenarios("version 1\n0\ta.map\t10\t11\t0\t0\t1\t1\t1.41421\n", "s.scen");
  try {
    run_scenario(m, p);
    FAIL() << "no throw";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("s.scen:2"), std::string::npos) << e.what();
  }
}

// A wrong move rule is caught (the check can fail).
TEST(Scen, CornerCuttingIsReportedAsMismatch) {
  const std::string d = movingai_dir();
  const LoadedMap m = load_movingai_map(d + "/arena.map");
  const auto problems = load_scenarios(d + "/arena.map.scen");
  ScenRunOptions o;
  o.search.corner_rule = CornerRule::allow;
  const ScenRunResult r = run_scenario(m.grid, problems, o);
  EXPECT_GT(r.mismatches.size(), 0u);
  ASSERT_FALSE(r.mismatches.empty());
  EXPECT_LT(r.mismatches[0].got, r.mismatches[0].expected);  // cutting corners is shorter
  EXPECT_NE(r.mismatches[0].detail.find("arena.map.scen"), std::string::npos);
}

TEST(Scen, Arena) { run_file("arena.map", "arena.map.scen", 1, 100); }
TEST(Scen, Den312d) { run_file("den312d.map", "den312d.map.scen", 1, 300); }
TEST(Scen, Room32) { run_file("room-32-32-4.map", "room-32-32-4-random-1.scen", 1, 300); }
TEST(Scen, Maze32) { run_file("maze-32-32-2.map", "maze-32-32-2-random-1.scen", 1, 300); }
TEST(Scen, Random32) { run_file("random-32-32-10.map", "random-32-32-10-random-1.scen", 1, 400); }
TEST(Scen, Berlin256) { run_file("Berlin_0_256.map", "Berlin_0_256.map.scen", 1, 900); }
TEST(Scen, Den520d) { run_file("den520d.map", "den520d.map.scen", 1, 800); }
TEST(Scen, Random512Sample) { run_file("random512-10-0.map", "random512-10-0.map.scen", 20, 80); }
TEST(Scen, Maze512Sample) { run_file("maze512-1-0.map", "maze512-1-0.map.scen", 20, 500); }

// Jump Point Search (search/jps.hpp) on every problem of every shared file, except
// random512 (every 20th, as for A*) and maze512 (every 60th): JPS has no advantage on
// their scattered obstacles and one-cell corridors, and all their problems take ~30 s CPU.
TEST(ScenJps, Arena) { run_file("arena.map", "arena.map.scen", 1, 100, PlannerKind::jps); }
TEST(ScenJps, Den312d) { run_file("den312d.map", "den312d.map.scen", 1, 300, PlannerKind::jps); }
TEST(ScenJps, Room32) { run_file("room-32-32-4.map", "room-32-32-4-random-1.scen", 1, 300, PlannerKind::jps); }
TEST(ScenJps, Maze32) { run_file("maze-32-32-2.map", "maze-32-32-2-random-1.scen", 1, 300, PlannerKind::jps); }
TEST(ScenJps, Random32) { run_file("random-32-32-10.map", "random-32-32-10-random-1.scen", 1, 400, PlannerKind::jps); }
TEST(ScenJps, Berlin256) { run_file("Berlin_0_256.map", "Berlin_0_256.map.scen", 1, 900, PlannerKind::jps); }
TEST(ScenJps, Den520d) { run_file("den520d.map", "den520d.map.scen", 1, 800, PlannerKind::jps); }
TEST(ScenJps, Random512Sample) { run_file("random512-10-0.map", "random512-10-0.map.scen", 20, 80, PlannerKind::jps); }
TEST(ScenJps, Maze512Sample) { run_file("maze512-1-0.map", "maze512-1-0.map.scen", 60, 195, PlannerKind::jps); }

// The scenario check runs only planners whose lengths are meant to be optimal.
TEST(ScenJps, OnlyOptimalPlannersAreAccepted) {
  EXPECT_THROW(scen_search_options(PlannerKind::improved), InvalidInput);
  EXPECT_THROW(scen_search_options(PlannerKind::reference8), InvalidInput);
  EXPECT_EQ(scen_search_options(PlannerKind::dijkstra).corner_rule, CornerRule::need_both);
  EXPECT_EQ(scen_search_options(PlannerKind::jps).planner, PlannerKind::jps);
}

// Dijkstra under the same rule agrees with the file too (a sample: it is slow).
TEST(ScenJps, DijkstraSample) { run_file("den312d.map", "den312d.map.scen", 10, 30, PlannerKind::dijkstra); }
