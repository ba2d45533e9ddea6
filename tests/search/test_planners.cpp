// The four planners: path validity on random maps, costs, unreachable goals, bad
// inputs, workspace reuse, and what distinguishes improved and reference8.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "chargenav/core/error.hpp"
#include "chargenav/grid/clearance.hpp"
#include "chargenav/search/planner.hpp"
#include "chargenav/search/workspace.hpp"
#include "search_test_util.hpp"

using namespace chargenav;
using chargenav::test::cell_str;

namespace {

const PlannerKind kKinds[] = {PlannerKind::traditional, PlannerKind::improved, PlannerKind::dijkstra,
                              PlannerKind::reference8};

/// w2 of SPEC Eq. 5-8 at cell c, written out independently of the engine.
double independent_w2(const MapFields& f, const ImprovedOptions& im, Cell c, Cell s, Cell g) {
  const double e = f.density.at(c);
  const double d0 = std::hypot(s.x - g.x, s.y - g.y);
  double p = d0 > 0 ? std::hypot(c.x - g.x, c.y - g.y) / d0 : 0.0;
  p = std::min(p, 1.0);
  if (im.progress == ProgressReading::one_minus_remaining) p = 1.0 - p;
  const double sv = std::exp(-e * e) / (1.0 + p);
  return std::clamp(im.w_base2 - im.delta_w * sv, im.w2_min, im.w2_max);
}

/// Every invariant of a returned path.
void expect_valid_path(const GridMap& m, const PlanResult& r, Cell s, Cell g, const SearchOptions& o,
                       const MapFields* fields, const std::string& what) {
  ASSERT_TRUE(r.found) << what;
  ASSERT_FALSE(r.cells.empty()) << what;
  EXPECT_TRUE(r.message.empty()) << what;
  EXPECT_EQ(r.cells.front(), s) << what;
  EXPECT_EQ(r.cells.back(), g) << what;
  ASSERT_EQ(r.path.size(), r.cells.size()) << what;
  double len = 0.0, cost = 0.0;
  for (std::size_t i = 0; i < r.cells.size(); ++i) {
    EXPECT_TRUE(m.is_free(r.cells[i])) << what << " cell " << cell_str(r.cells[i]);
    EXPECT_EQ(r.path[i], m.cell_center(r.cells[i])) << what;
    if (i == 0) continue;
    const Cell a = r.cells[i - 1], b = r.cells[i];
    ASSERT_TRUE(test::legal_move(m, a, b, o.connectivity, o.corner_rule))
        << what << ": illegal move " << cell_str(a) << "->" << cell_str(b);
    const double l = test::move_length(a, b, m.resolution());
    len += l;
    if (o.planner == PlannerKind::improved && o.improved.ob_placement == ObPlacement::cost)
      cost += l * (1.0 + independent_w2(*fields, o.improved, b, s, g) * o.improved.ob_scale * fields->influence.at(b));
    else
      cost += l;
  }
  EXPECT_NEAR(r.length_m, len, 1e-9) << what;
  EXPECT_NEAR(r.cost, cost, 1e-9 * std::max(1.0, cost)) << what;
  EXPECT_GE(r.stats.search_time_s, 0.0);
}

SearchOptions variant(PlannerKind k, Connectivity c, CornerRule rule, int flavour) {
  SearchOptions o = default_options(k);
  o.connectivity = c;
  o.corner_rule = rule;
  if (k == PlannerKind::improved) {
    o.improved.ob_placement = flavour % 2 ? ObPlacement::cost : ObPlacement::heuristic;
    o.improved.progress = flavour / 2 % 2 ? ProgressReading::one_minus_remaining : ProgressReading::remaining_ratio;
    if (flavour >= 4) o.improved.ob.truncation_radius_m = 3.0;
  }
  return o;
}

}  // namespace

// Every planner, every move rule, every improved reading: valid paths on random maps.
TEST(Planners, PathsAreValidOnRandomMaps) {
  Rng rng(99);
  int checked = 0;
  for (int map_i = 0; map_i < 60; ++map_i) {
    const int w = static_cast<int>(rng.uniform_int(8, 48)), h = static_cast<int>(rng.uniform_int(8, 48));
    const GridMap m = test::random_map(rng, w, h, rng.uniform(0.0, 0.35), map_i % 2 ? 1.0 : 0.5);
    const Cell s = test::random_free_cell(rng, m), g = test::random_free_cell(rng, m);
    if (s.x < 0 || g.x < 0) continue;
    for (PlannerKind k : kKinds)
      for (auto [c, rule] : {std::pair{Connectivity::four, CornerRule::allow}, {Connectivity::eight, CornerRule::allow},
                             {Connectivity::eight, CornerRule::need_both}, {Connectivity::eight, CornerRule::need_one}})
        for (int flavour = 0; flavour < (k == PlannerKind::improved ? 6 : 1); ++flavour) {
          const SearchOptions o = variant(k, c, rule, flavour);
          const MapFields f = MapFields::compute_for_search(m, o);
          Planner p(m, o, &f);
          const PlanResult r = p.plan(s, g);
          const double ref = test::reference_dijkstra(m, s, g, c, rule);
          const std::string what = std::string(to_string(k)) + " map " + std::to_string(map_i) + " conn " +
                                   std::string(to_string(c)) + " rule " + std::string(to_string(rule)) +
                                   " flavour " + std::to_string(flavour);
          ASSERT_EQ(r.found, std::isfinite(ref)) << what;
          if (!r.found) continue;
          expect_valid_path(m, r, s, g, o, &f, what);
          EXPECT_GE(r.length_m, ref - 1e-9) << what;  // nobody beats the shortest path
          if (k == PlannerKind::dijkstra) EXPECT_NEAR(r.cost, ref, 1e-9) << what;
          ++checked;
        }
  }
  EXPECT_GT(checked, 1000);
}

// With w1 pinned to 1 and an admissible heuristic, the cost placement is plain A*
// on the graph with move costs l (1 + w2 Ob): its cost equals a reference Dijkstra's
// on that graph.
TEST(Planners, ImprovedCostPlacementIsOptimalForItsCost) {
  Rng rng(5);
  for (int map_i = 0; map_i < 30; ++map_i) {
    const GridMap m = test::random_map(rng, 24, 24, rng.uniform(0.05, 0.35));
    const Cell s = test::random_free_cell(rng, m), g = test::random_free_cell(rng, m);
    SearchOptions o = default_options(PlannerKind::improved);
    o.improved.ob_placement = ObPlacement::cost;
    o.improved.w1_min = o.improved.w1_max = 1.0;
    o.heuristic = Heuristic::octile;
    const MapFields f = MapFields::compute_for_search(m, o);
    const PlanResult r = Planner(m, o, &f).plan(s, g);
    const double ref = test::reference_dijkstra(m, s, g, o.connectivity, o.corner_rule, [&](Cell a, Cell b) {
      return test::move_length(a, b, 1.0) *
             (1.0 + independent_w2(f, o.improved, b, s, g) * o.improved.ob_scale * f.influence.at(b));
    });
    ASSERT_EQ(r.found, std::isfinite(ref));
    if (r.found) EXPECT_NEAR(r.cost, ref, 1e-9 * ref) << map_i;
  }
}

TEST(Planners, StartEqualsGoal) {
  GridMap m(5, 5);
  for (PlannerKind k : kKinds) {
    const PlanResult r = plan_path(m, {2, 3}, {2, 3}, default_options(k));
    ASSERT_TRUE(r.found);
    EXPECT_EQ(r.cells.size(), 1u);
    EXPECT_EQ(r.cost, 0.0);
    EXPECT_EQ(r.length_m, 0.0);
  }
}

// A full wall: every planner and rule reports found = false with a message.
TEST(Planners, UnreachableGoalIsNotAnError) {
  GridMap m(30, 20);
  for (int y = 0; y < 20; ++y) m.set_blocked({15, y});
  for (PlannerKind k : kKinds)
    for (Connectivity c : {Connectivity::four, Connectivity::eight})
      for (CornerRule rule : {CornerRule::allow, CornerRule::need_both, CornerRule::need_one}) {
        SearchOptions o = default_options(k);
        o.connectivity = c;
        o.corner_rule = rule;
        const PlanResult r = plan_path(m, {2, 2}, {28, 17}, o);
        EXPECT_FALSE(r.found);
        EXPECT_NE(r.message.find("unreachable"), std::string::npos) << r.message;
        EXPECT_TRUE(r.cells.empty());
        EXPECT_GT(r.stats.expanded, 200u);  // it searched its whole side
      }
}

// A diagonal gap: passable only when corner cutting is allowed.
TEST(Planners, CornerRulesDecideDiagonalGaps) {
  GridMap m(9, 9);
  // A wall along x = 4 whose only free cell (4,4) has blocked cells west (3,4)
  // and east (5,4): it is reachable only by diagonals that squeeze between two
  // blocked cells, e.g. (3,3)->(4,4) between (4,3) and (3,4).
  for (int y = 0; y < 9; ++y) m.set_blocked({4, y});
  m.set_blocked({4, 4}, false);
  m.set_blocked({3, 4});
  m.set_blocked({5, 4});
  auto run = [&](CornerRule rule) {
    SearchOptions o = default_options(PlannerKind::traditional);
    o.corner_rule = rule;
    return plan_path(m, {0, 0}, {8, 8}, o);
  };
  EXPECT_TRUE(run(CornerRule::allow).found);
  EXPECT_FALSE(run(CornerRule::need_one).found);
  EXPECT_FALSE(run(CornerRule::need_both).found);
  m.set_blocked({3, 4}, false);  // the west side opens; the east side still needs a squeeze
  EXPECT_TRUE(run(CornerRule::allow).found);
  EXPECT_FALSE(run(CornerRule::need_one).found);
  EXPECT_FALSE(run(CornerRule::need_both).found);
  m.set_blocked({5, 4}, false);  // both open: every rule passes
  EXPECT_TRUE(run(CornerRule::need_both).found);
}

TEST(Planners, BadEndpointsThrowNamingTheCell) {
  GridMap m(10, 8);
  m.set_blocked({3, 3});
  Planner p(m, default_options(PlannerKind::traditional));
  auto msg = [&](Cell s, Cell g) {
    try {
      p.plan(s, g);
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string("no throw");
  };
  EXPECT_NE(msg({-1, 0}, {5, 5}).find("start cell (-1,0) is outside the 10x8 map"), std::string::npos);
  EXPECT_NE(msg({0, 0}, {10, 5}).find("goal cell (10,5) is outside"), std::string::npos);
  EXPECT_NE(msg({3, 3}, {5, 5}).find("= cell (3, 3) is blocked"), std::string::npos);
  EXPECT_NE(msg({0, 0}, {3, 3}).find("= cell (3, 3) is blocked"), std::string::npos);
  EXPECT_THROW(p.plan_world({-0.1, 2.0}, {5.0, 5.0}), InvalidInput);
  EXPECT_THROW(p.plan_world({1.0, 2.0}, {5.0, std::nan("")}), InvalidInput);
  const PlanResult r = p.plan_world({0.5, 0.5}, {9.9, 7.9});
  ASSERT_TRUE(r.found);
  EXPECT_EQ(r.cells.back(), (Cell{9, 7}));
  EXPECT_THROW(Planner(GridMap(), default_options(PlannerKind::traditional)), InvalidInput);
}

TEST(Planners, BadOptionsThrowNamingTheField) {
  GridMap m(10, 10);
  auto msg = [&](SearchOptions o) {
    try {
      Planner p(m, o);
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string("no throw");
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  SearchOptions o = default_options(PlannerKind::improved);
  o.heuristic_weight = nan;
  EXPECT_NE(msg(o).find("heuristic_weight"), std::string::npos);
  o = default_options(PlannerKind::improved);
  o.heuristic_weight = -1;
  EXPECT_NE(msg(o).find("heuristic_weight"), std::string::npos);
  o = default_options(PlannerKind::improved);
  o.improved.w1_min = 3.0;
  EXPECT_NE(msg(o).find("improved.w1_min"), std::string::npos);
  o = default_options(PlannerKind::improved);
  o.improved.w2_max = -0.5;
  EXPECT_NE(msg(o).find("improved.w2_max"), std::string::npos);
  o = default_options(PlannerKind::improved);
  o.improved.delta_w = nan;
  EXPECT_NE(msg(o).find("improved.delta_w"), std::string::npos);
  o = default_options(PlannerKind::improved);
  o.improved.w_base1 = std::numeric_limits<double>::infinity();
  EXPECT_NE(msg(o).find("improved.w_base1"), std::string::npos);
  o = default_options(PlannerKind::improved);
  o.improved.density_radius_m = 0.0;
  EXPECT_NE(msg(o).find("improved.density_radius_m"), std::string::npos);
  o = default_options(PlannerKind::improved);
  o.improved.ob.truncation_radius_m = -1.0;
  EXPECT_NE(msg(o).find("search.improved.ob.truncation_radius_m: expected a non-negative number or inf, got -1"), std::string::npos)
      << msg(o);  // the declared name (the scenario key), not the member path
  o = default_options(PlannerKind::reference8);
  o.reference8.guideline_weight = nan;
  EXPECT_NE(msg(o).find("search.reference8.guideline_weight: expected a non-negative number, got nan"), std::string::npos) << msg(o);
  o = default_options(PlannerKind::reference8);
  o.reference8.guideline = {{1.0, 1.0}};
  EXPECT_NE(msg(o).find("reference8.guideline"), std::string::npos);
  EXPECT_EQ(msg(default_options(PlannerKind::improved)), "no throw");
  // Fields of another map, or without Ob, are refused.
  GridMap other(11, 10);
  const MapFields fo = MapFields::compute_for_search(other, default_options(PlannerKind::improved));
  EXPECT_THROW(Planner(m, default_options(PlannerKind::improved), &fo), InvalidInput);
  const MapFields plain = MapFields::compute_for_search(m, default_options(PlannerKind::traditional));
  EXPECT_THROW(Planner(m, default_options(PlannerKind::improved), &plain), InvalidInput);
  SearchOptions r3 = default_options(PlannerKind::improved);
  r3.improved.density_radius_m = 3.0;
  const MapFields f2 = MapFields::compute_for_search(m, default_options(PlannerKind::improved));
  EXPECT_THROW(Planner(m, r3, &f2), InvalidInput);
  SearchWorkspace ws;
  EXPECT_THROW(plan_with_workspace(m, nullptr, default_options(PlannerKind::improved), {0, 0}, {1, 1}, ws),
               InvalidInput);
}

TEST(Planners, NamesRoundTrip) {
  for (PlannerKind k : kKinds) EXPECT_EQ(parse_planner_kind(to_string(k)), k);
  for (Heuristic h : {Heuristic::manhattan, Heuristic::octile, Heuristic::euclidean, Heuristic::chebyshev, Heuristic::zero})
    EXPECT_EQ(parse_heuristic(to_string(h)), h);
  for (CornerRule r : {CornerRule::allow, CornerRule::need_both, CornerRule::need_one})
    EXPECT_EQ(parse_corner_rule(to_string(r)), r);
  EXPECT_EQ(parse_connectivity("4"), Connectivity::four);
  EXPECT_EQ(parse_connectivity("8"), Connectivity::eight);
  EXPECT_THROW(parse_connectivity("eight"), InvalidInput);  // one spelling (issue 11): "4" or "8"
  EXPECT_EQ(parse_ob_placement("cost"), ObPlacement::cost);
  EXPECT_EQ(parse_progress_reading("one_minus_remaining"), ProgressReading::one_minus_remaining);
  EXPECT_THROW(parse_planner_kind("astar"), InvalidInput);
  EXPECT_THROW(parse_heuristic(""), InvalidInput);
  EXPECT_THROW(parse_corner_rule("both"), InvalidInput);
  EXPECT_THROW(parse_connectivity("6"), InvalidInput);
  try {
    parse_planner_kind("astar");
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("traditional"), std::string::npos);
  }
}

// One workspace across maps of different sizes (growing and shrinking) and many
// queries gives exactly what fresh planners give.
TEST(Planners, WorkspaceReuseMatchesFreshPlanners) {
  Rng rng(1234);
  SearchWorkspace ws;
  for (int i = 0; i < 40; ++i) {
    const int w = static_cast<int>(rng.uniform_int(5, 60)), h = static_cast<int>(rng.uniform_int(5, 60));
    const GridMap m = test::random_map(rng, w, h, rng.uniform(0.0, 0.4));
    const PlannerKind k = kKinds[i % 4];
    const SearchOptions o = default_options(k);
    const MapFields f = MapFields::compute_for_search(m, o);
    Planner reused(m, o, &f);
    // A workspace reserved beforehand (bigger or smaller than this map) and handed over.
    Planner adopted(m, o, &f);
    SearchWorkspace given;
    given.reserve(static_cast<std::size_t>(rng.uniform_int(1, 4000)));
    adopted.set_workspace(std::move(given));
    for (int q = 0; q < 4; ++q) {
      const Cell s = test::random_free_cell(rng, m), g = test::random_free_cell(rng, m);
      if (s.x < 0 || g.x < 0) continue;
      const PlanResult a = plan_with_workspace(m, &f, o, s, g, ws);
      const PlanResult b = Planner(m, o).plan(s, g);
      const PlanResult c = reused.plan(s, g);
      const PlanResult d = adopted.plan(s, g);
      for (const PlanResult* x : {&b, &c, &d}) {
        EXPECT_EQ(a.found, x->found);
        EXPECT_EQ(a.cells, x->cells);
        EXPECT_EQ(a.cost, x->cost);
        EXPECT_EQ(a.stats.expanded, x->stats.expanded);
        EXPECT_EQ(a.stats.generated, x->stats.generated);
      }
    }
  }
  EXPECT_GE(ws.queries(), 100u);
}

// JPS keeps its state in the SearchWorkspace it is given (SearchWorkspace::jps()),
// not in a per-thread one: every plan_with_workspace query of planner jps runs on
// that workspace's JpsWorkspace, leaves the A* state alone, and gives what fresh
// planners give, also with a radius (the configuration space) and across maps.
TEST(Planners, JpsStateLivesInTheSearchWorkspace) {
  Rng rng(2718);
  SearchWorkspace ws;
  std::uint64_t jps_queries = 0;
  for (int i = 0; i < 30; ++i) {
    const int w = static_cast<int>(rng.uniform_int(5, 50)), h = static_cast<int>(rng.uniform_int(5, 50));
    const GridMap m = test::random_map(rng, w, h, rng.uniform(0.0, 0.35), 0.1);
    SearchOptions o = default_options(PlannerKind::jps);
    o.robot_radius_m = i % 3 == 0 ? 0.05 : 0.0;
    for (int q = 0; q < 3; ++q) {
      const Cell s = test::random_free_cell(rng, m), g = test::random_free_cell(rng, m);
      if (s.x < 0 || g.x < 0) continue;
      PlanResult a;
      try {
        a = plan_with_workspace(m, nullptr, o, s, g, ws);
      } catch (const InvalidInput&) {
        continue;  // an endpoint closer to an obstacle than the radius
      }
      ++jps_queries;
      const PlanResult b = Planner(m, o).plan(s, g);
      EXPECT_EQ(a.found, b.found);
      EXPECT_EQ(a.cells, b.cells);
      EXPECT_EQ(a.cost, b.cost);
      EXPECT_EQ(a.stats.expanded, b.stats.expanded);
    }
  }
  EXPECT_GT(jps_queries, 40u);
  EXPECT_EQ(ws.jps().queries(), jps_queries);
  EXPECT_EQ(ws.queries(), 0u);  // the A* state was not touched
}

// The default improved planner (need_both) keeps half a cell from every obstacle
// along its whole continuous path; with cutting allowed, paths can touch corners.
TEST(Planners, ImprovedKeepsHalfACellClearance) {
  Rng rng(77);
  int touched_traditional = 0, runs = 0;
  for (int i = 0; i < 40; ++i) {
    const double res = i % 2 ? 1.0 : 0.2;
    const GridMap m = test::random_map(rng, 30, 30, rng.uniform(0.1, 0.35), res);
    const Cell s = test::random_free_cell(rng, m), g = test::random_free_cell(rng, m);
    const PlanResult im = plan_path(m, s, g, default_options(PlannerKind::improved));
    const PlanResult tr = plan_path(m, s, g, default_options(PlannerKind::traditional));
    if (!im.found || !tr.found || im.cells.size() < 2) continue;
    const DistanceField df = DistanceField::compute(m);
    const ClearanceQuery cq(m, df);
    auto min_clear = [&](const PlanResult& r) {
      double c = std::numeric_limits<double>::infinity();
      for (std::size_t k = 1; k < r.path.size(); ++k) c = std::min(c, cq.segment(r.path[k - 1], r.path[k]));
      return c;
    };
    EXPECT_GE(min_clear(im), 0.5 * res - 1e-12) << i;
    touched_traditional += min_clear(tr) <= 1e-12;
    ++runs;
  }
  EXPECT_GT(runs, 20);
  EXPECT_GT(touched_traditional, 0);  // the comparison is not vacuous
}

// The improved evaluation actually uses Ob: in a corridor with an obstacle cluster
// on one side, the improved path stays farther from it on average than traditional.
TEST(Planners, ImprovedMovesAwayFromObstacleMass) {
  GridMap m(40, 21);
  for (int x = 10; x < 30; ++x)
    for (int y = 0; y < 8; ++y) m.set_blocked({x, y});  // a block below the straight line
  const Cell s{0, 9}, g{39, 9};
  const PlanResult tr = plan_path(m, s, g, default_options(PlannerKind::traditional));
  // NB: the literal Eq. 3 (paper_options): on 1 m cells the physical reading's 1.5 m
  // disc does not reach the block from the straight line.
  const PlanResult im = plan_path(m, s, g, paper_options(PlannerKind::improved));
  ASSERT_TRUE(tr.found && im.found);
  auto mean_y = [](const PlanResult& r) {
    double sy = 0;
    for (Cell c : r.cells) sy += c.y;
    return sy / static_cast<double>(r.cells.size());
  };
  EXPECT_GT(mean_y(im), mean_y(tr));
  SearchOptions oc = paper_options(PlannerKind::improved);
  oc.improved.ob_placement = ObPlacement::cost;
  const PlanResult ic = plan_path(m, s, g, oc);
  ASSERT_TRUE(ic.found);
  EXPECT_GT(mean_y(ic), mean_y(tr));
}

// reference8 follows its guideline: the default (start-goal segment) on an open
// map, and a bent polyline when one is given.
TEST(Planners, Reference8FollowsItsGuideline) {
  GridMap m(41, 41);
  const Cell s{0, 0}, g{40, 15};
  const PlanResult r = plan_path(m, s, g, default_options(PlannerKind::reference8));
  ASSERT_TRUE(r.found);
  double worst = 0.0;
  for (Cell c : r.cells) {
    // distance of the cell centre to the segment s-g (cells)
    const double ux = g.x - s.x, uy = g.y - s.y;
    const double t = std::clamp(((c.x - s.x) * ux + (c.y - s.y) * uy) / (ux * ux + uy * uy), 0.0, 1.0);
    worst = std::max(worst, std::hypot(c.x - s.x - t * ux, c.y - s.y - t * uy));
  }
  EXPECT_LE(worst, 1.0);
  const PlanResult tr = plan_path(m, s, g, default_options(PlannerKind::traditional));
  ASSERT_TRUE(tr.found);
  SearchOptions o = default_options(PlannerKind::reference8);
  o.reference8.guideline = {m.cell_center({0, 0}), m.cell_center({20, 35}), m.cell_center({40, 0})};
  o.reference8.guideline_weight = 3.0;
  const PlanResult bent = plan_path(m, {0, 0}, {40, 0}, o);
  ASSERT_TRUE(bent.found);
  int max_y = 0;
  for (Cell c : bent.cells) max_y = std::max(max_y, c.y);
  EXPECT_GE(max_y, 25);
}

// On maps of >= 2^20 cells MapFields::compute runs the distance field (and populates
// the improved terms' storage) on a second thread: the fields equal the one-thread
// compute_for_search + DistanceField::compute bit for bit.
TEST(Planners, ThreadedFieldsEqualSequentialOnes) {
  Rng rng(77);
  const GridMap m = test::random_map(rng, 1030, 1030, 0.2);
  ASSERT_GE(m.cell_count(), std::size_t{1} << 20);
  const SearchOptions o = default_options(PlannerKind::improved);
  const MapFields threaded = MapFields::compute(m, o);
  const MapFields one = MapFields::compute_for_search(m, o);
  const DistanceField edt = DistanceField::compute(m);
  ASSERT_EQ(threaded.improved_terms.size(), one.improved_terms.size());
  for (std::size_t i = 0; i < one.improved_terms.size(); ++i) {
    ASSERT_EQ(threaded.improved_terms[i].exp_neg_e2, one.improved_terms[i].exp_neg_e2) << i;
    ASSERT_EQ(threaded.improved_terms[i].ob, one.improved_terms[i].ob) << i;
  }
  EXPECT_EQ(threaded.clearance.values(), edt.values());
  EXPECT_EQ(threaded.influence.values(), one.influence.values());
}
