// Jump Point Search (search/jps.hpp) cross-checked against a textbook Dijkstra
// (search_test_util.hpp, no engine or JPS code) on 500 seeded random maps of
// varied size, density and structure, against the A* engine on the same queries,
// and through the Planner (options, robot radius, cut-offs). Every found path is
// checked cell by cell: connected, legal moves without corner cutting, its
// length equal to the cost.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "chargenav/core/error.hpp"
#include "chargenav/core/random.hpp"
#include "chargenav/search/config_space.hpp"
#include "chargenav/search/jps.hpp"
#include "chargenav/search/planner.hpp"
#include "search_test_util.hpp"

namespace chargenav {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Random map of one of three kinds: scattered cells, rectangles (rooms and
/// walls: long rows and columns that the word scans cross), or both.
GridMap structured_map(Rng& rng, int w, int h, double density, int kind, double res = 1.0) {
  GridMap m = kind == 1 ? GridMap(w, h, res) : test::random_map(rng, w, h, density, res);
  if (kind == 0) return m;
  const int rects = static_cast<int>(rng.uniform_int(1, 3 + (w * h) / 150));
  for (int r = 0; r < rects; ++r) {
    const int x0 = static_cast<int>(rng.uniform_int(0, w - 1)), y0 = static_cast<int>(rng.uniform_int(0, h - 1));
    const bool wall = rng.bernoulli(0.5);
    const int rw = wall ? (rng.bernoulli(0.5) ? 1 : static_cast<int>(rng.uniform_int(1, w)))
                        : static_cast<int>(rng.uniform_int(1, std::max(1, w / 4)));
    const int rh = wall && rw != 1 ? 1 : static_cast<int>(rng.uniform_int(1, std::max(1, wall ? h : h / 4)));
    for (int y = y0; y < std::min(h, y0 + rh); ++y)
      for (int x = x0; x < std::min(w, x0 + rw); ++x)
        if (!wall || !rng.bernoulli(0.08)) m.set_blocked({x, y});  // walls with a few doors
  }
  return m;
}

/// The path is start..goal, every move legal under need_both; returns its length (m).
double checked_length(const GridMap& m, const std::vector<Cell>& cells, Cell s, Cell g, const std::string& what) {
  EXPECT_FALSE(cells.empty()) << what;
  if (cells.empty()) return kInf;
  EXPECT_EQ(cells.front(), s) << what;
  EXPECT_EQ(cells.back(), g) << what;
  double len = 0.0;
  for (std::size_t i = 1; i < cells.size(); ++i) {
    if (!test::legal_move(m, cells[i - 1], cells[i], Connectivity::eight, CornerRule::need_both)) {
      ADD_FAILURE() << what << ": illegal move " << test::cell_str(cells[i - 1]) << " -> " << test::cell_str(cells[i]);
      return kInf;
    }
    len += test::move_length(cells[i - 1], cells[i], m.resolution());
  }
  return len;
}

// 500 maps (1x1 to 200x30, densities 0 to 0.45, three kinds), 4 queries each
// with one workspace reused across every map: JPS's cost equals Dijkstra's (or
// both find nothing), its path is connected and legal and as long as its cost.
TEST(Jps, EqualsDijkstraOn500RandomMaps) {
  Rng rng(13013);
  JpsWorkspace ws;
  std::vector<Cell> cells;
  int found = 0, unreachable = 0, same = 0;
  for (int trial = 0; trial < 500; ++trial) {
    int w, h;
    switch (trial % 5) {
      case 0: w = static_cast<int>(rng.uniform_int(1, 6)), h = static_cast<int>(rng.uniform_int(1, 6)); break;
      case 1: w = static_cast<int>(rng.uniform_int(60, 200)), h = static_cast<int>(rng.uniform_int(3, 12)); break;
      case 2: w = static_cast<int>(rng.uniform_int(3, 12)), h = static_cast<int>(rng.uniform_int(60, 150)); break;
      default: w = static_cast<int>(rng.uniform_int(8, 48)), h = static_cast<int>(rng.uniform_int(8, 48)); break;
    }
    const double density = rng.uniform(0.0, 0.45);
    const int kind = static_cast<int>(rng.uniform_int(0, 2));
    const double res = trial % 7 == 0 ? 0.05 : 1.0;
    const GridMap m = structured_map(rng, w, h, density, kind, res);
    for (int q = 0; q < 4; ++q) {
      const Cell s = test::random_free_cell(rng, m);
      if (s.x < 0) break;
      const Cell g = q == 3 && trial % 10 == 0 ? s : test::random_free_cell(rng, m);
      const std::string what = "trial " + std::to_string(trial) + " (" + std::to_string(w) + "x" +
                               std::to_string(h) + " kind " + std::to_string(kind) + ") " + test::cell_str(s) +
                               " -> " + test::cell_str(g);
      const double ref = test::reference_dijkstra(m, s, g, Connectivity::eight, CornerRule::need_both);
      const JpsOutcome r = jps_search(m, s, g, ws, {}, cells);
      if (!std::isfinite(ref)) {
        EXPECT_FALSE(r.found) << what;
        EXPECT_EQ(r.status, PlanStatus::no_path) << what;
        EXPECT_TRUE(cells.empty()) << what;
        ++unreachable;
        continue;
      }
      ASSERT_TRUE(r.found) << what << " (Dijkstra: " << ref << ")";
      EXPECT_EQ(r.status, PlanStatus::found);
      EXPECT_NEAR(r.cost, ref, 1e-9 * std::max(1.0, ref)) << what;
      EXPECT_NEAR(checked_length(m, cells, s, g, what), r.cost, 1e-9 * std::max(1.0, ref)) << what;
      if (s == g) {
        EXPECT_EQ(cells.size(), 1u) << what;
        EXPECT_EQ(r.cost, 0.0) << what;
        ++same;
      }
      ++found;
    }
  }
  EXPECT_EQ(ws.queries(), static_cast<std::uint64_t>(found + unreachable));
  // The sample covers each outcome many times.
  EXPECT_GT(found, 1000);
  EXPECT_GT(unreachable, 50);
  EXPECT_GT(same, 20);
}

// The two ways of jumping give the same search: a fresh workspace's first query on a
// map scans bit rows, the next ones read the jump table (JPS+). On 200 seeded maps
// both must expand and generate the same jump points and return the same cells; after
// an edit of the map (a path cell blocked) the workspace drops the table, and both
// ways again agree with each other and with Dijkstra.
TEST(Jps, JumpTableEqualsBitRowScans) {
  Rng rng(2014);
  JpsWorkspace warm;
  std::vector<Cell> a, b;
  int compared = 0, edited = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int w = static_cast<int>(rng.uniform_int(2, 70)), h = static_cast<int>(rng.uniform_int(2, 70));
    GridMap m = structured_map(rng, w, h, rng.uniform(0.0, 0.4), trial % 3);
    const Cell s0 = test::random_free_cell(rng, m);
    if (s0.x < 0) continue;
    jps_search(m, s0, s0, warm, {}, b);  // binds the map: the next query builds the table
    for (int q = 0; q < 6; ++q) {
      const bool edit = q == 5 && b.size() > 2;
      const Cell s = test::random_free_cell(rng, m), g = test::random_free_cell(rng, m);
      if (edit) {
        m.set_blocked(b[b.size() / 2]);  // a cell of the previous path
        ++edited;
      }
      if (s.x < 0 || g.x < 0 || m.blocked(s) || m.blocked(g)) continue;
      JpsWorkspace fresh;  // first query: scans
      const JpsOutcome rs = jps_search(m, s, g, fresh, {}, a);
      ASSERT_FALSE(fresh.has_jump_table());
      const JpsOutcome rt = jps_search(m, s, g, warm, {}, b);
      const std::string what = "trial " + std::to_string(trial) + " query " + std::to_string(q);
      ASSERT_EQ(warm.has_jump_table(), !edit) << what;
      ASSERT_EQ(rs.found, rt.found) << what;
      EXPECT_EQ(rs.stats.expanded, rt.stats.expanded) << what;
      EXPECT_EQ(rs.stats.generated, rt.stats.generated) << what;
      EXPECT_EQ(rs.cost, rt.cost) << what;
      EXPECT_EQ(a, b) << what;
      const double ref = test::reference_dijkstra(m, s, g, Connectivity::eight, CornerRule::need_both);
      EXPECT_EQ(rt.found, std::isfinite(ref)) << what;
      if (rt.found) EXPECT_NEAR(rt.cost, ref, 1e-9 * std::max(1.0, ref)) << what;
      ++compared;
    }
  }
  EXPECT_GT(compared, 800);
  EXPECT_GT(edited, 100);
}

// Through the Planner: `jps` gives traditional A*'s (octile, need_both) length on
// the same queries, with fewer expansions on open maps.
TEST(Jps, PlannerMatchesTraditionalAStar) {
  Rng rng(77);
  std::uint64_t exp_jps = 0, exp_astar = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int w = static_cast<int>(rng.uniform_int(20, 90)), h = static_cast<int>(rng.uniform_int(20, 90));
    const GridMap m = structured_map(rng, w, h, rng.uniform(0.0, 0.3), trial % 3);
    Planner jps(m, default_options(PlannerKind::jps));
    Planner astar(m, movingai_options());
    for (int q = 0; q < 5; ++q) {
      const Cell s = test::random_free_cell(rng, m), g = test::random_free_cell(rng, m);
      if (s.x < 0 || g.x < 0) continue;
      const PlanResult a = astar.plan(s, g), j = jps.plan(s, g);
      ASSERT_EQ(a.found, j.found) << trial;
      EXPECT_EQ(a.status, j.status);
      if (!a.found) {
        EXPECT_FALSE(j.message.empty());
        continue;
      }
      EXPECT_NEAR(j.length_m, a.length_m, 1e-9) << trial;
      EXPECT_NEAR(j.cost, j.length_m, 1e-9) << trial;
      ASSERT_EQ(j.path.size(), j.cells.size());
      for (std::size_t i = 0; i < j.cells.size(); ++i) EXPECT_EQ(j.path[i], m.cell_center(j.cells[i]));
      checked_length(m, j.cells, s, g, "planner trial " + std::to_string(trial));
      exp_jps += j.stats.expanded;
      exp_astar += a.stats.expanded;
    }
  }
  EXPECT_LT(exp_jps, exp_astar);
}

// Robot radius > 0: JPS runs on the configuration space (corner rule need_both
// there anyway) and equals a textbook Dijkstra on that space; the path keeps R.
TEST(Jps, RobotRadiusEqualsDijkstraOnTheConfigurationSpace) {
  Rng rng(4242);
  int found = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int w = static_cast<int>(rng.uniform_int(15, 45)), h = static_cast<int>(rng.uniform_int(15, 45));
    const double res = 0.1;
    const GridMap m = structured_map(rng, w, h, rng.uniform(0.01, 0.08), trial % 3, res);
    const DistanceField f = DistanceField::compute(m);
    const double radius = rng.uniform(0.5, 2.5) * res;
    const ConfigurationSpace cs = ConfigurationSpace::build(m, f, radius);
    SearchOptions o = default_options(PlannerKind::jps);
    o.robot_radius_m = radius;
    Planner p(m, o);
    for (int q = 0; q < 3; ++q) {
      const Cell s = test::random_free_cell(rng, cs.grid()), g = test::random_free_cell(rng, cs.grid());
      if (s.x < 0 || g.x < 0) continue;
      const double ref = test::reference_dijkstra(cs.grid(), s, g, Connectivity::eight, CornerRule::need_both);
      const PlanResult r = p.plan(s, g);
      ASSERT_EQ(r.found, std::isfinite(ref)) << trial;
      if (!r.found) {
        EXPECT_TRUE(r.bottleneck.reachable || !r.message.empty());
        continue;
      }
      ++found;
      EXPECT_NEAR(r.length_m, ref, 1e-9) << trial;
      checked_length(cs.grid(), r.cells, s, g, "radius trial " + std::to_string(trial));
      EXPECT_GE(r.path_min_cell_centre_distance_m + kClearanceSlackM, radius) << trial;
    }
  }
  EXPECT_GT(found, 60);
}

TEST(Jps, RefusesOtherMoveRulesAndHeuristics) {
  const GridMap m(5, 5);
  SearchOptions o = default_options(PlannerKind::jps);
  EXPECT_EQ(o.corner_rule, CornerRule::need_both);
  EXPECT_EQ(o.heuristic, Heuristic::octile);
  EXPECT_EQ(parse_planner_kind("jps"), PlannerKind::jps);
  EXPECT_EQ(to_string(PlannerKind::jps), "jps");
  auto message = [&](const SearchOptions& bad) -> std::string {
    try {
      Planner p(m, bad);
    } catch (const InvalidInput& e) {
      return e.what();
    }
    return "no throw";
  };
  SearchOptions a = o;
  a.corner_rule = CornerRule::allow;
  EXPECT_NE(message(a).find("corner_rule"), std::string::npos) << message(a);
  a.robot_radius_m = 0.3;  // the configuration space raises the rule to need_both
  EXPECT_EQ(message(a), "no throw");
  SearchOptions c = o;
  c.connectivity = Connectivity::four;
  EXPECT_NE(message(c).find("connectivity"), std::string::npos) << message(c);
  SearchOptions h = o;
  h.heuristic = Heuristic::manhattan;
  EXPECT_NE(message(h).find("heuristic"), std::string::npos) << message(h);
}

TEST(Jps, BadEndpointsThrowInvalidInput) {
  GridMap m(6, 4);
  m.set_blocked({2, 2});
  JpsWorkspace ws;
  std::vector<Cell> cells;
  EXPECT_THROW(jps_search(m, {2, 2}, {0, 0}, ws, {}, cells), InvalidInput);  // blocked start
  EXPECT_THROW(jps_search(m, {0, 0}, {2, 2}, ws, {}, cells), InvalidInput);  // blocked goal
  EXPECT_THROW(jps_search(m, {0, 0}, {6, 0}, ws, {}, cells), InvalidInput);  // off the map
  EXPECT_THROW(jps_search(m, {0, 0}, {1, 1}, ws, {-1.0, 0, 0.0}, cells), InvalidInput);
  Planner p(m, default_options(PlannerKind::jps));
  // The same checks and messages as every planner.
  try {
    p.plan({2, 2}, {0, 0});
    FAIL() << "no throw";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("start (2.500, 2.500) m = cell (2, 2) is blocked"), std::string::npos) << e.what();
  }
}

// Cut-offs: max_expansions stops the search with its status, as for A*.
TEST(Jps, MaxExpansionsStops) {
  Rng rng(5);
  const GridMap m = structured_map(rng, 80, 80, 0.25, 0);
  SearchOptions o = default_options(PlannerKind::jps);
  Planner full(m, o);
  int stopped = 0;
  for (int q = 0; q < 20; ++q) {
    const Cell s = test::random_free_cell(rng, m), g = test::random_free_cell(rng, m);
    const PlanResult r = full.plan(s, g);
    if (!r.found || r.stats.expanded < 3) continue;
    o.max_expansions = r.stats.expanded - 1;
    Planner cut(m, o);
    const PlanResult c = cut.plan(s, g);
    EXPECT_FALSE(c.found);
    EXPECT_EQ(c.status, PlanStatus::max_expansions);
    EXPECT_EQ(c.stats.expanded, r.stats.expanded - 1);
    EXPECT_NE(c.message.find("max_expansions"), std::string::npos);
    ++stopped;
  }
  EXPECT_GT(stopped, 5);
}

}  // namespace
}  // namespace chargenav
