#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <map>
#include <sstream>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

using chargenav::test::run_cli;
using chargenav::test::TempDir;

namespace {
const std::string kMap20 = "data/maps/paper_20x20.txt";

// A 5x3 map with a wall splitting it: the goal is unreachable.
const char* kSplit =
    "..#..\n"
    "S.#.G\n"
    "..#..\n";
}  // namespace

TEST(CliPlan, JsonHasTheDocumentedKeysAndAConnectedPath) {
  for (const char* planner : {"traditional", "improved", "dijkstra", "reference8"}) {
    const auto r = run_cli("plan " + kMap20 + " --planner " + planner + " --json");
    ASSERT_EQ(r.code, 0) << planner << ": " << r.err;
    const auto j = nlohmann::json::parse(r.out);
    for (const char* key : {"path", "length_m", "expanded", "generated", "search_time_s", "min_clearance_m",
                            "collision_rate", "turning_points"}) {
      EXPECT_TRUE(j.contains(key)) << planner << " lacks " << key;
    }
    const auto& path = j["path"];
    ASSERT_GE(path.size(), 2u);
    double len = 0.0;
    for (std::size_t i = 1; i < path.size(); ++i) {
      const double dx = path[i][0].get<double>() - path[i - 1][0].get<double>();
      const double dy = path[i][1].get<double>() - path[i - 1][1].get<double>();
      const double step = std::hypot(dx, dy);
      EXPECT_LE(step, std::sqrt(2.0) + 1e-9) << planner << ": path jumps at " << i;
      len += step;
    }
    EXPECT_NEAR(len, j["length_m"].get<double>(), 1e-6) << planner;
    EXPECT_GT(j["expanded"].get<long>(), 0);
  }
}

TEST(CliPlan, StartAndGoalInWorldMetresAndCellsAgreeWithTheMapMarks) {
  // Paper 20x20: start (18,19) and goal (3,1) in the paper's 1-based coordinates
  // are cells (17,18) and (2,0); the file marks them with S and G.
  const auto a = run_cli("plan " + kMap20 + " --planner traditional --cells --start 17,18 --goal 2,0 --json");
  const auto b = run_cli("plan " + kMap20 + " --planner traditional --start 17.9,18.1 --goal 2.5,0.5 --json");
  const auto c = run_cli("plan " + kMap20 + " --planner traditional --json");
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(b.code, 0) << b.err;
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_EQ(nlohmann::json::parse(a.out)["path"], nlohmann::json::parse(b.out)["path"]);
  EXPECT_EQ(nlohmann::json::parse(a.out)["path"], nlohmann::json::parse(c.out)["path"]);
}

TEST(CliPlan, BadInputGivesAClearMessageAndNonZeroExit) {
  TempDir dir;
  const auto split = dir.write("split.txt", kSplit);
  const auto blocked_start = dir.write("blocked.txt", "S#\n.G\n");
  const auto empty = dir.write("empty.txt", "");
  const auto zero_res = dir.write("zero.txt", "# resolution: 0\nS.G\n");
  const auto neg_res = dir.write("neg.txt", "# resolution: -1\nS.G\n");
  // A ROS map whose top-left cell is unknown space (205), the rest free.
  dir.write("u.pgm", "P2\n2 2\n255\n205 254\n254 254\n");
  const auto unknown = dir.write("u.yaml", "image: u.pgm\nresolution: 0.5\norigin: [0, 0, 0]\nnegate: 0\n"
                                           "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  struct Case {
    std::string args;
    int code;
    std::string needle;
  };
  const Case cases[] = {
      {"plan " + split.string() + " --planner improved", 3, "no path"},
      {"plan " + kMap20 + " --start 100,100 --goal 1,1", 2, "off the map"},
      {"plan " + kMap20 + " --cells --start -1,0 --goal 1,1", 2, "off the map"},
      // Issue 23: where (world metres and cell) and what the cell is.
      {"plan " + blocked_start.string() + " --cells --start 1,1", 2, "--start (1.500, 1.500) m = cell (1, 1) is occupied"},
      {"plan " + blocked_start.string() + " --start 1.2,1.9", 2, "--start (1.200, 1.900) m = cell (1, 1) is occupied"},
      {"plan " + unknown.string() + " --start 0.25,0.75 --goal 0.75,0.25", 2,
       "--start (0.250, 0.750) m = cell (0, 1) is unknown space"},
      {"plan " + unknown.string() + " --start 0.75,0.25 --goal 0.1,0.9", 2, "--goal (0.100, 0.900) m = cell (0, 1) is unknown"},
      {"plan " + kMap20 + " --start nan,1 --goal 1,1", 2, "is not a finite number"},
      {"plan " + empty.string(), 2, empty.filename().string()},
      {"plan " + zero_res.string(), 2, "resolution"},
      {"plan " + neg_res.string(), 2, "resolution"},
      // The flag and what it accepts (the declared option's constraint, docs/cli.md).
      {"plan " + kMap20 + " --delta-w nan", 2, "--delta-w: expected a finite number, got 'nan'"},
      {"plan " + kMap20 + " --w-base1 -1", 2, "--w-base1: expected a non-negative number, got -1"},
      {"plan " + kMap20 + " --heuristic-weight -2 --planner traditional", 2, "--heuristic-weight: expected a non-negative"},
      {"plan " + kMap20 + " --progress one-minus", 2, "--progress: expected one of remaining_ratio, one_minus_remaining"},
      {"plan " + kMap20 + " --start '1;2'", 2, "X,Y"},
      {"plan no/such/file.map", 2, "no/such/file.map"},
      {"plan " + kMap20 + " --planner magic", 2, "planner"},
  };
  for (const Case& c : cases) {
    const auto r = run_cli(c.args);
    EXPECT_EQ(r.code, c.code) << c.args << "\nstderr: " << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.args << "\nstderr: " << r.err;
    EXPECT_TRUE(r.out.empty() || c.code == 0) << c.args << " printed to stdout: " << r.out;
  }
}

TEST(CliCompare, PrintsEveryPlannerAndImprovedIsAtLeastAsSafe) {
  for (const char* m : {"paper_10x10", "paper_15x15", "paper_20x20", "paper_45x45"}) {
    const auto r = run_cli(std::string("compare data/maps/") + m + ".txt --json");
    ASSERT_EQ(r.code, 0) << m << ": " << r.err;
    const auto j = nlohmann::json::parse(r.out);
    std::map<std::string, nlohmann::json> rows;
    for (const auto& row : j["rows"]) rows[row["planner"].get<std::string>()] = row;
    for (const char* p : {"traditional", "improved", "dijkstra", "reference8"}) {
      ASSERT_TRUE(rows.count(p)) << m << " lacks " << p;
      ASSERT_TRUE(rows[p]["found"].get<bool>()) << m << " " << p;
    }
    // The paper's Table 1-4 claims, as the issue requires them of the paper maps.
    auto clearance = [](const nlohmann::json& row) {
      return row["min_clearance_m"].is_null() ? 1e9 : row["min_clearance_m"].get<double>();
    };
    EXPECT_GE(clearance(rows["improved"]), clearance(rows["traditional"])) << m;
    EXPECT_LE(rows["improved"]["collision_rate"].get<double>(), rows["traditional"]["collision_rate"].get<double>())
        << m;
  }
  const auto text = run_cli("compare " + kMap20);
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_NE(text.out.find("min safe dist"), std::string::npos);
  EXPECT_NE(text.out.find("reference8"), std::string::npos);
}

TEST(CliHelp, EveryCommandHasHelp) {
  for (const char* c : {"", "plan", "compare", "scen"}) {
    const auto r = run_cli(std::string(c) + " --help");
    EXPECT_EQ(r.code, 0) << c;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << c << ": " << r.out;
  }
}

namespace {

/// The rows `name value` of the text tables of `plan`, by table: the metric table, then
/// the smoothing's (a header line, a dashed line, then rows until the next header).
std::vector<std::map<std::string, std::string>> plan_tables(const std::string& out) {
  std::vector<std::map<std::string, std::string>> tables;
  std::istringstream in(out);
  std::string line, prev;
  while (std::getline(in, line)) {
    if (!line.empty() && line.find_first_not_of('-') == std::string::npos) {
      tables.emplace_back();  // the dashes under a header
    } else if (!tables.empty() && !line.empty()) {
      std::istringstream words(line);
      std::string name, value, w;
      words >> name;
      while (words >> w) value = w;  // the last column
      if (name == "smoothing") continue;  // the next table's header ("smoothing (bezier)  value")
      tables.back()[name] = value;
    }
    prev = line;
  }
  return tables;
}

/// Every scalar of `j` (numbers, flags and, with `strings`, one-word strings) is a row of
/// `table` with the same value (6 significant digits; times only exist: the two runs
/// differ there). The top level's strings (map, status) and `found` are the header's.
void expect_rows(const nlohmann::json& j, const std::map<std::string, std::string>& table, const std::string& what,
                 bool strings) {
  int n = 0;
  for (const auto& [key, v] : j.items()) {
    if (v.is_array() || v.is_object() || key == "found") continue;
    if (v.is_string() && (!strings || v.get<std::string>().find(' ') != std::string::npos)) continue;
    ++n;
    const auto row = table.find(key);
    ASSERT_NE(row, table.end()) << what << ": the table has no row " << key;
    if (key.size() >= 6 && key.compare(key.size() - 6, 6, "time_s") == 0) continue;
    if (v.is_null()) EXPECT_EQ(row->second, "-") << what << " " << key;
    else if (v.is_boolean()) EXPECT_EQ(row->second, v.get<bool>() ? "yes" : "no") << what << " " << key;
    else if (v.is_string()) EXPECT_EQ(row->second, v.get<std::string>()) << what << " " << key;
    else {
      const double x = v.get<double>();
      EXPECT_NEAR(std::stod(row->second), x, 1e-5 * std::max(1.0, std::abs(x))) << what << " " << key;
    }
  }
  EXPECT_GE(n, 10) << what;
}

}  // namespace

TEST(CliPlan, TheTextTableHasEveryFieldOfTheJson) {
  // The table is written from the JSON's field lists (PathMetrics, the plan's figures,
  // SmoothResult): every metric of `plan --json` and every key of its `smoothing`
  // appears as a row with the same value.
  const std::string args = "plan " + kMap20 + " --planner improved --smooth bezier --footprint 0.6,0.5";
  const auto text = run_cli(args);
  const auto json = run_cli(args + " --json");
  ASSERT_EQ(text.code, 0) << text.err;
  ASSERT_EQ(json.code, 0) << json.err;
  const auto j = nlohmann::json::parse(json.out);
  const auto tables = plan_tables(text.out);
  ASSERT_EQ(tables.size(), 2u) << text.out;
  expect_rows(j, tables[0], "metrics", false);
  expect_rows(j["smoothing"], tables[1], "smoothing", true);
  for (const char* key : {"length_m", "min_clearance_vertices_m", "collision_free", "cost", "expanded",
                          "footprint_min_clearance_m", "grid_min_cell_centre_distance_m"})
    EXPECT_EQ(tables[0].count(key), 1u) << key;  // the list is not empty by accident
}
