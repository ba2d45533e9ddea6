// The lean front door Planner::plan(start, goal, out) (a caller's PlanResult reused,
// its buffers kept) against plan(start, goal) (a fresh result) on seeded maps, for
// every planner and the failure kinds (unreachable, max_expansions, a robot that
// does not fit); a throw leaves `out` as it was. And the O(1) map identity JPS's
// cached tables rely on (GridMap::revision()): edits, copies, moves and another
// map passed to the same workspace are never served stale tables.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "chargenav/core/error.hpp"
#include "chargenav/core/random.hpp"
#include "chargenav/search/engine.hpp"  // detail::kClockCheckInterval
#include "chargenav/search/jps.hpp"
#include "chargenav/search/planner.hpp"
#include "search_test_util.hpp"

namespace chargenav {
namespace {

/// Every field of two results, but the wall time (SearchStats::search_time_s).
void expect_same(const PlanResult& a, const PlanResult& b, const std::string& what) {
  EXPECT_EQ(a.found, b.found) << what;
  EXPECT_EQ(a.status, b.status) << what;
  EXPECT_EQ(a.message, b.message) << what;
  EXPECT_EQ(a.bottleneck.reachable, b.bottleneck.reachable) << what;
  EXPECT_EQ(a.bottleneck.clearance_m, b.bottleneck.clearance_m) << what;
  EXPECT_EQ(a.bottleneck.point, b.bottleneck.point) << what;
  EXPECT_EQ(a.bottleneck.width_m, b.bottleneck.width_m) << what;
  EXPECT_EQ(a.path_min_cell_centre_distance_m, b.path_min_cell_centre_distance_m) << what;
  EXPECT_EQ(a.start_centre_distance_m, b.start_centre_distance_m) << what;
  EXPECT_EQ(a.goal_centre_distance_m, b.goal_centre_distance_m) << what;
  EXPECT_EQ(a.cells, b.cells) << what;
  EXPECT_EQ(a.path, b.path) << what;
  EXPECT_EQ(a.cost, b.cost) << what;
  EXPECT_EQ(a.length_m, b.length_m) << what;
  EXPECT_EQ(a.stats.expanded, b.stats.expanded) << what;
  EXPECT_EQ(a.stats.generated, b.stats.generated) << what;
}

struct Config {
  std::string name;
  SearchOptions opt;
};

std::vector<Config> configs() {
  std::vector<Config> c;
  for (PlannerKind k : {PlannerKind::traditional, PlannerKind::improved, PlannerKind::dijkstra,
                        PlannerKind::reference8, PlannerKind::jps})
    c.push_back({std::string(to_string(k)), default_options(k)});
  c.push_back({"movingai", movingai_options()});
  SearchOptions capped = default_options(PlannerKind::jps);
  capped.max_expansions = 3;
  c.push_back({"jps max_expansions 3", capped});
  SearchOptions capped_a = movingai_options();
  capped_a.max_expansions = 20;
  c.push_back({"traditional max_expansions 20", capped_a});
  SearchOptions robot = default_options(PlannerKind::jps);
  robot.robot_radius_m = 0.6;
  robot.endpoints = EndpointPolicy::escape;
  c.push_back({"jps R 0.6 escape", robot});
  SearchOptions robot_a = movingai_options();
  robot_a.robot_radius_m = 0.6;
  robot_a.endpoints = EndpointPolicy::escape;
  c.push_back({"traditional R 0.6 escape", robot_a});
  return c;
}

// SearchOptions::measure_time = false: every planner gives, field by field, the timed
// query's result, with search_time_s left at 0; a timeout still stops the search (the
// clock is read for it regardless).
TEST(PlanInto, UntimedQueriesGiveTheTimedResultWithoutATime) {
  Rng rng(2718);
  int compared = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const GridMap m = test::random_map(rng, 30, 30, rng.uniform(0.05, 0.3), 0.5);
    for (const Config& cfg : configs()) {
      SearchOptions untimed = cfg.opt;
      untimed.measure_time = false;
      Planner timed_p(m, cfg.opt), untimed_p(m, untimed);
      for (int q = 0; q < 6; ++q) {
        const Cell s = test::random_free_cell(rng, m), g = test::random_free_cell(rng, m);
        if (s.x < 0 || g.x < 0) continue;
        const std::string what = cfg.name + ", trial " + std::to_string(trial) + ", query " + std::to_string(q);
        PlanResult a, b;
        try {
          timed_p.plan(s, g, a);
        } catch (const InvalidInput&) {
          EXPECT_THROW(untimed_p.plan(s, g, b), InvalidInput) << what;
          continue;
        }
        untimed_p.plan(s, g, b);
        expect_same(a, b, what);
        EXPECT_EQ(b.stats.search_time_s, 0.0) << what;
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 500);
  // A timeout is enforced without timing the query: A* stops at its first clock check.
  GridMap wall(400, 400, 0.5);
  for (int y = 0; y < 390; ++y) wall.set_blocked({200, y});  // a long detour
  SearchOptions o = movingai_options();
  o.measure_time = false;
  o.timeout_s = 1e-12;  // over before the first clock read
  const PlanResult r = plan_path(wall, {10, 10}, {390, 10}, o);
  EXPECT_EQ(r.status, PlanStatus::timeout);
  EXPECT_EQ(r.stats.expanded, detail::kClockCheckInterval);
  EXPECT_EQ(r.stats.search_time_s, 0.0);
}

// 24 seeded maps x 10 configurations x 8 queries: one PlanResult reused across
// every planner and map gives, field by field, what a fresh plan() gives; the
// failures (unreachable, cut off, too narrow for the robot) with their messages.
TEST(PlanInto, SameAsPlanOnSeededMaps) {
  Rng rng(1313);
  PlanResult reused;
  int found = 0, no_path = 0, capped = 0, bottleneck = 0, compared = 0;
  for (int trial = 0; trial < 24; ++trial) {
    const int w = static_cast<int>(rng.uniform_int(6, 40)), h = static_cast<int>(rng.uniform_int(6, 40));
    const GridMap m = test::random_map(rng, w, h, rng.uniform(0.05, 0.4), 0.5);
    for (const Config& cfg : configs()) {
      Planner p(m, cfg.opt);
      for (int q = 0; q < 8; ++q) {
        const Cell s = test::random_free_cell(rng, m), g = test::random_free_cell(rng, m);
        if (s.x < 0 || g.x < 0) continue;
        const std::string what = cfg.name + ", trial " + std::to_string(trial) + ", query " + std::to_string(q);
        PlanResult fresh;
        try {
          fresh = p.plan(s, g);
        } catch (const InvalidInput& e) {  // an endpoint too close to an obstacle: both doors throw
          EXPECT_THROW(p.plan(s, g, reused), InvalidInput) << what;
          continue;
        }
        p.plan(s, g, reused);
        expect_same(fresh, reused, what);
        PlanResult into_fresh;  // the door with a never-used result, too
        p.plan(s, g, into_fresh);
        expect_same(fresh, into_fresh, what + " (fresh object)");
        ++compared;
        found += fresh.found;
        no_path += fresh.status == PlanStatus::no_path;
        capped += fresh.status == PlanStatus::max_expansions;
        bottleneck += fresh.status == PlanStatus::no_path && fresh.bottleneck.reachable;
      }
    }
  }
  EXPECT_GT(compared, 1500);
  EXPECT_GT(found, 500);
  EXPECT_GT(no_path, 50);
  EXPECT_GT(capped, 50);
  EXPECT_GT(bottleneck, 5);
}

// plan_world into a reused result; a throw (endpoint blocked or off the map) leaves
// the result exactly as the previous query left it.
TEST(PlanInto, WorldPointsAndThrowsLeaveTheResult) {
  Rng rng(77);
  const GridMap m = test::random_map(rng, 30, 20, 0.2, 0.25);
  for (PlannerKind k : {PlannerKind::traditional, PlannerKind::jps}) {
    Planner p(m, default_options(k));
    PlanResult out;
    Cell s{}, g{};
    do {
      s = test::random_free_cell(rng, m);
      g = test::random_free_cell(rng, m);
      p.plan(s, g, out);
    } while (!out.found || out.cells.size() < 4);
    const PlanResult before = out;
    Cell blocked{-1, -1};
    for (int y = 0; y < m.height() && blocked.x < 0; ++y)
      for (int x = 0; x < m.width() && blocked.x < 0; ++x)
        if (m.blocked({x, y})) blocked = {x, y};
    ASSERT_GE(blocked.x, 0);
    EXPECT_THROW(p.plan(s, blocked, out), InvalidInput);
    expect_same(before, out, "blocked goal");
    EXPECT_THROW(p.plan({-1, 0}, g, out), InvalidInput);
    expect_same(before, out, "start off the map");
    EXPECT_THROW(p.plan_world({1e6, 0.0}, m.cell_center(g), out), InvalidInput);
    expect_same(before, out, "world start off the map");
    p.plan_world(m.cell_center(g), m.cell_center(s), out);
    expect_same(p.plan_world(m.cell_center(g), m.cell_center(s)), out, "plan_world");
    EXPECT_EQ(out.cells.front(), g);
  }
}

TEST(GridRevision, EditsCopiesAndMoves) {
  GridMap a(5, 4);
  const GridMap::Revision r0 = a.revision();
  a.set_blocked({1, 1});
  EXPECT_NE(a.revision(), r0);
  const GridMap::Revision r1 = a.revision();
  GridMap b = a;  // same cells, another identity: its edits cannot alias a's
  EXPECT_EQ(b, a);
  EXPECT_NE(b.revision(), a.revision());
  b.set_blocked({2, 2});
  a.set_blocked({3, 3});
  EXPECT_NE(a.revision(), b.revision());
  const GridMap::Revision ra = a.revision();
  GridMap c = std::move(a);  // the identity travels with the cells
  EXPECT_EQ(c.revision(), ra);
  EXPECT_NE(a.revision(), ra);  // NOLINT(bugprone-use-after-move): the moved-from map's new identity
  GridMap d(5, 4);
  d = c;
  EXPECT_NE(d.revision(), c.revision());
  EXPECT_NE(r1, c.revision());
}

/// JPS on m, checked against the textbook Dijkstra; returns whether it found a path.
bool jps_agrees(const GridMap& m, Cell s, Cell g, JpsWorkspace& ws, const std::string& what) {
  std::vector<Cell> cells;
  const JpsOutcome r = jps_search(m, s, g, ws, {}, cells);
  const double ref = test::reference_dijkstra(m, s, g, Connectivity::eight, CornerRule::need_both);
  EXPECT_EQ(r.found, std::isfinite(ref)) << what;
  if (r.found) {
    EXPECT_NEAR(r.cost, ref, 1e-9 * std::max(1.0, ref)) << what;
    double len = 0.0;
    for (std::size_t i = 1; i < cells.size(); ++i) {
      EXPECT_TRUE(test::legal_move(m, cells[i - 1], cells[i], Connectivity::eight, CornerRule::need_both)) << what;
      len += test::move_length(cells[i - 1], cells[i], m.resolution());
    }
    EXPECT_NEAR(len, ref, 1e-9 * std::max(1.0, ref)) << what;
    EXPECT_EQ(r.length_m, len) << what;  // summed per move in path order, bit for bit
  }
  return r.found;
}

// One workspace, its table built for map a, then: a copy (same bytes, new revision:
// the table is kept), an edit of a (dropped), a cell blocked and freed again (same
// bytes: kept), another map of the same size, and a moved map; every answer equals
// Dijkstra's on the map passed.
TEST(GridRevision, JpsTablesFollowTheMapPassed) {
  Rng rng(99);
  int checked = 0;
  for (int trial = 0; trial < 40; ++trial) {
    GridMap a = test::random_map(rng, 24, 18, 0.2);
    const Cell s = test::random_free_cell(rng, a), g = test::random_free_cell(rng, a);
    if (s.x < 0 || g.x < 0 || s == g) continue;
    JpsWorkspace ws;
    std::vector<Cell> path;
    jps_search(a, s, g, ws, {}, path);
    jps_search(a, s, g, ws, {}, path);
    ASSERT_TRUE(ws.has_jump_table());
    const std::string what = "trial " + std::to_string(trial);
    const GridMap copy = a;
    jps_agrees(copy, s, g, ws, what + " copy");
    EXPECT_TRUE(ws.has_jump_table()) << what;
    if (path.size() > 2) {
      const Cell mid = path[path.size() / 2];
      a.set_blocked(mid);
      jps_agrees(a, s, g, ws, what + " edited");
      EXPECT_FALSE(ws.has_jump_table()) << what;
      jps_agrees(a, s, g, ws, what + " edited, second query");
      EXPECT_TRUE(ws.has_jump_table()) << what;
      Cell other = test::random_free_cell(rng, a);
      if (other != s && other != g) {
        a.set_blocked(other);
        a.set_blocked(other, false);  // the same bytes under a new revision
        jps_agrees(a, s, g, ws, what + " blocked and freed");
        EXPECT_TRUE(ws.has_jump_table()) << what;
      }
    }
    GridMap b = test::random_map(rng, 24, 18, 0.2);
    if (b.is_free(s) && b.is_free(g)) {
      jps_agrees(b, s, g, ws, what + " another map");
      jps_agrees(b, s, g, ws, what + " another map, table");
      GridMap moved = std::move(b);
      jps_agrees(moved, s, g, ws, what + " moved");
      moved.set_blocked(s.x == 0 ? Cell{1, 0} : Cell{0, 0});
      if (moved.is_free(s) && moved.is_free(g)) jps_agrees(moved, s, g, ws, what + " moved, edited");
    }
    ++checked;
  }
  EXPECT_GT(checked, 30);
}

}  // namespace
}  // namespace chargenav
