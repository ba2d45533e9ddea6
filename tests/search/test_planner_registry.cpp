// Planners as registry rows (search/planner_registry.hpp): a planner registered from
// outside the library runs through the plan pipeline the CLI uses and its path is
// the one used (smoothed and measured); the built-in rows say what the enum-based
// API says; bad rows and unknown names are refused with a message naming them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "chargenav/core/error.hpp"
#include "chargenav/core/random.hpp"
#include "chargenav/metrics/metric_policy.hpp"
#include "chargenav/pipeline/plan_pipeline.hpp"
#include "chargenav/search/planner_registry.hpp"
#include "search_test_util.hpp"

namespace chargenav {
namespace {

/// A user's planner: the L-shaped route along the start's row, then the goal's
/// column, cell by cell (no search), or "no path" when a cell of it is blocked.
PlannerOutput l_route(const PlannerQuery& q, std::vector<Cell>& cells) {
  cells.clear();
  Cell c = q.start;
  cells.push_back(c);
  while (c.x != q.goal.x) {
    c.x += q.goal.x > c.x ? 1 : -1;
    cells.push_back(c);
  }
  while (c.y != q.goal.y) {
    c.y += q.goal.y > c.y ? 1 : -1;
    cells.push_back(c);
  }
  PlannerOutput out;
  out.stats.expanded = cells.size();
  for (Cell x : cells)
    if (q.grid->blocked(x)) return out;  // not found
  out.found = true;
  out.status = PlanStatus::found;
  out.cost = 1000.0;  // whatever the planner minimised: reported as it is
  return out;
}

const PlannerRow& l_row() {
  static const PlannerRow& row = [] () -> const PlannerRow& {
    PlannerRow r;
    r.name = "test_l_route";
    r.label = "L route";
    r.defaults = [](bool) {
      SearchOptions o;
      o.connectivity = Connectivity::four;
      return o;
    };
    r.run = l_route;
    return PlannerRegistry::instance().add(std::move(r));
  }();
  return row;
}

GridMap open_room() {
  GridMap m(20, 12, 0.5);
  for (int y = 3; y < 9; ++y) m.set_blocked({10, y}, true);  // a wall the L route misses below it
  return m;
}

TEST(PlannerRegistry, AUserPlannerRunsThroughThePipelineAndItsPathIsUsed) {
  (void)l_row();
  const GridMap map = open_room();
  const DistanceField field = DistanceField::compute(map);
  const Cell start{2, 1}, goal{17, 10};
  SearchOptions opt = registered_options("test_l_route");
  EXPECT_EQ(opt.registered_planner, "test_l_route");
  EXPECT_EQ(opt.connectivity, Connectivity::four);  // the row's defaults
  EXPECT_FALSE(needs_obstacle_fields(opt));

  PlanPipeline pipeline;
  pipeline.bind(map, field);
  PipelineSteps steps;
  steps.smooth = SmoothOptions{};
  const MetricPolicy policy;
  steps.measure = MeasureStep::of(policy, map);
  const PipelineResult r = pipeline.run(start, goal, opt, steps);
  ASSERT_TRUE(r.plan.found) << r.plan.message;
  // The route is the user's: 15 cells right, then 9 up, not the A* diagonal.
  ASSERT_EQ(r.plan.cells.size(), 25u);
  EXPECT_EQ(r.plan.cells[15], (Cell{17, 1}));
  EXPECT_EQ(r.plan.cost, 1000.0);
  EXPECT_DOUBLE_EQ(r.plan.length_m, 24 * 0.5);  // the segments between the cells' centres
  EXPECT_EQ(r.grid_path, r.plan.path);
  // ... and it is what was smoothed and measured.
  ASSERT_TRUE(r.smoothing.has_value());
  const SmoothResult again = smooth_segmented_bezier(map, field, r.plan.path, SmoothOptions{});
  EXPECT_EQ(r.smoothing->path, again.path);
  EXPECT_EQ(r.path, again.path);
  ASSERT_TRUE(r.metrics.has_value());
  EXPECT_EQ(r.metrics->length_m, policy.measure(map, field, again.path).length_m);

  // The traditional planner on the same query takes another route (a cross-check
  // that the user's row, not a built-in, ran).
  const PipelineResult t = pipeline.run(start, goal, default_options(PlannerKind::traditional), {});
  ASSERT_TRUE(t.plan.found);
  EXPECT_NE(t.plan.cells, r.plan.cells);
  EXPECT_LT(t.plan.length_m, r.plan.length_m);

  // A Planner selects it the same way.
  Planner p(map, opt);
  EXPECT_EQ(p.plan(start, goal).cells, r.plan.cells);

  // Its "no path": the L route through the wall.
  const PlanResult blocked = p.plan({2, 5}, {17, 5});
  EXPECT_FALSE(blocked.found);
  EXPECT_EQ(blocked.status, PlanStatus::no_path);
  EXPECT_NE(blocked.message.find("unreachable"), std::string::npos) << blocked.message;
}

TEST(PlannerRegistry, BuiltinRowsAreTheEnumsPlanners) {
  const std::vector<std::string> names = PlannerRegistry::instance().names();
  for (PlannerKind k : {PlannerKind::traditional, PlannerKind::improved, PlannerKind::dijkstra,
                        PlannerKind::reference8, PlannerKind::jps}) {
    const PlannerRow& row = PlannerRegistry::builtin(k);
    SCOPED_TRACE(row.name);
    EXPECT_EQ(row.name, to_string(k));
    EXPECT_EQ(PlannerRegistry::instance().find(row.name), &row);
    EXPECT_EQ(&planner_row(default_options(k)), &row);
    EXPECT_EQ(row.needs_fields, k == PlannerKind::improved);
    EXPECT_NE(std::find(names.begin(), names.end(), row.name), names.end());
    // A built-in selected by name is the enum's planner, not a registered one.
    const SearchOptions o = registered_options(row.name);
    EXPECT_TRUE(o.registered_planner.empty());
    EXPECT_EQ(o.planner, k);
    EXPECT_EQ(o.heuristic, default_options(k).heuristic);
    EXPECT_EQ(registered_options(row.name, true).heuristic, paper_options(k).heuristic);
  }
}

TEST(PlannerRegistry, BadRowsAndUnknownNamesAreRefused) {
  (void)l_row();
  PlannerRow nameless;
  nameless.run = l_route;
  EXPECT_THROW(PlannerRegistry::instance().add(nameless), InvalidInput);
  PlannerRow no_run;
  no_run.name = "test_no_run";
  EXPECT_THROW(PlannerRegistry::instance().add(no_run), InvalidInput);
  PlannerRow twice;
  twice.name = "jps";
  twice.run = l_route;
  EXPECT_THROW(PlannerRegistry::instance().add(twice), InvalidInput);
  twice.name = "test_l_route";
  EXPECT_THROW(PlannerRegistry::instance().add(twice), InvalidInput);

  SearchOptions o;
  o.registered_planner = "no_such_planner";
  try {
    validate(o);
    FAIL() << "an unknown planner name was accepted";
  } catch (const InvalidInput& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("search.registered_planner"), std::string::npos) << msg;
    EXPECT_NE(msg.find("no_such_planner"), std::string::npos) << msg;
    EXPECT_NE(msg.find("test_l_route"), std::string::npos) << msg;  // the names there are
  }
  EXPECT_THROW(registered_options("no_such_planner"), InvalidInput);
}

}  // namespace
}  // namespace chargenav
