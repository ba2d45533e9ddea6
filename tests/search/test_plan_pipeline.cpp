// The plan -> smooth -> measure pipeline (pipeline/plan_pipeline.hpp) against its
// parts run by hand (Planner, smooth_segmented_bezier, MetricPolicy::measure) for every
// planner, with and without a robot radius; its reuse across queries, radii and
// re-bindings never changes a result; an endpoint too close for the radius is a
// result carrying the message a Planner throws.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "chargenav/core/error.hpp"
#include "chargenav/core/random.hpp"
#include "chargenav/metrics/metric_policy.hpp"
#include "chargenav/pipeline/plan_pipeline.hpp"
#include "chargenav/search/planner.hpp"
#include "search_test_util.hpp"

namespace chargenav {
namespace {

void expect_same_plan(const PlanResult& a, const PlanResult& b, const std::string& what) {
  EXPECT_EQ(a.found, b.found) << what;
  EXPECT_EQ(a.status, b.status) << what;
  EXPECT_EQ(a.message, b.message) << what;
  EXPECT_EQ(a.cells, b.cells) << what;
  EXPECT_EQ(a.path, b.path) << what;
  EXPECT_EQ(a.cost, b.cost) << what;
  EXPECT_EQ(a.length_m, b.length_m) << what;
  EXPECT_EQ(a.stats.expanded, b.stats.expanded) << what;
  EXPECT_EQ(a.path_min_cell_centre_distance_m, b.path_min_cell_centre_distance_m) << what;
}

std::vector<SearchOptions> all_planners(double radius) {
  std::vector<SearchOptions> v;
  for (PlannerKind k : {PlannerKind::traditional, PlannerKind::improved, PlannerKind::dijkstra,
                        PlannerKind::reference8, PlannerKind::jps}) {
    SearchOptions o = default_options(k);
    o.robot_radius_m = radius;
    o.endpoints = EndpointPolicy::escape;
    v.push_back(o);
  }
  return v;
}

TEST(PlanPipeline, GivesWhatItsPartsGiveForEveryPlanner) {
  Rng rng(424242);
  int found = 0;
  for (int trial = 0; trial < 6; ++trial) {
    const GridMap map = test::random_map(rng, 40, 30, 0.15, 0.25);
    const DistanceField field = DistanceField::compute(map);
    const Cell s = test::random_free_cell(rng, map), g = test::random_free_cell(rng, map);
    PlanPipeline pipeline;  // one for the whole trial: reused across planners and radii
    pipeline.bind(map, field);
    for (double radius : {0.0, 0.3, 0.0, 0.3}) {
      for (const SearchOptions& o : all_planners(radius)) {
        const std::string what = std::string(to_string(o.planner)) + " R " + std::to_string(radius) + " trial " +
                                 std::to_string(trial);
        MapFields fields = MapFields::compute(map, o);
        Planner planner(map, o, &fields);
        const PlanResult want = planner.plan(s, g);
        const MetricPolicy policy{radius};
        PipelineSteps steps;
        steps.smooth = SmoothOptions{};
        steps.smooth->robot_radius_m = std::max(radius, 1e-3);
        steps.measure = MeasureStep::of(policy, map);
        const PipelineResult got = pipeline.run(s, g, o, steps);
        expect_same_plan(got.plan, want, what);
        if (!want.found) continue;
        ++found;
        const SmoothResult sm = smooth_segmented_bezier(map, field, want.path, *steps.smooth);
        ASSERT_TRUE(got.smoothing.has_value()) << what;
        EXPECT_EQ(got.smoothing->status, sm.status) << what;
        EXPECT_EQ(got.path, sm.path) << what;
        const PathMetrics m = policy.measure(map, field, sm.path);
        ASSERT_TRUE(got.metrics.has_value()) << what;
        EXPECT_EQ(got.metrics->length_m, m.length_m) << what;
        EXPECT_EQ(got.metrics->min_clearance_m, m.min_clearance_m) << what;
        EXPECT_EQ(got.metrics->collision_rate, m.collision_rate) << what;
        EXPECT_EQ(got.metrics->turning_points, m.turning_points) << what;
        EXPECT_EQ(got.metrics->expanded, want.stats.expanded) << what;
      }
    }
  }
  EXPECT_GT(found, 20);  // the comparison compared paths, not only failures
}

// The fused planner's use: the map changes in place between re-plans and is bound
// again; the fields computed for the old map must not be served.
TEST(PlanPipeline, ABoundAgainMapIsPlannedAfresh) {
  Rng rng(99);
  GridMap map = test::random_map(rng, 30, 30, 0.1, 0.25);
  const Cell s = test::random_free_cell(rng, map), g = test::random_free_cell(rng, map);
  SearchOptions o = default_options(PlannerKind::improved);
  o.robot_radius_m = 0.3;
  o.endpoints = EndpointPolicy::escape;
  PlanPipeline pipeline;
  DistanceField field = DistanceField::compute(map);
  pipeline.bind(map, field);
  PlanResult first;
  pipeline.search(s, g, o, first);
  // Obstacles appear along the first path (not on the endpoints).
  for (std::size_t i = first.cells.size() / 3; i < first.cells.size() / 2; ++i) map.set_blocked(first.cells[i], true);
  field = DistanceField::compute(map);
  pipeline.bind(map, field);
  PlanResult second;
  pipeline.search(s, g, o, second);
  MapFields fresh = MapFields::compute(map, o);
  expect_same_plan(second, Planner(map, o, &fresh).plan(s, g), "after the change");
}

TEST(PlanPipeline, AnEndpointTooCloseIsAResultWithThePlannersMessage) {
  GridMap map(20, 10, 0.25);
  for (int y = 0; y < 10; ++y) map.set_blocked({5, y}, y != 5);
  const DistanceField field = DistanceField::compute(map);
  SearchOptions o = default_options(PlannerKind::traditional);
  o.robot_radius_m = 0.5;
  o.endpoints = EndpointPolicy::reject;
  const Cell s{4, 5}, g{15, 5};  // the start next to the wall
  std::string thrown;
  try {
    MapFields f = MapFields::compute(map, o);
    (void)Planner(map, o, &f).plan(s, g);
  } catch (const InvalidInput& e) {
    thrown = e.what();
  }
  ASSERT_FALSE(thrown.empty());
  PlanPipeline pipeline;
  pipeline.bind(map, field);
  PlanResult r;
  r.path = {Vec2{1.0, 1.0}};  // stale content is cleared
  pipeline.search(s, g, o, r);
  EXPECT_FALSE(r.found);
  EXPECT_EQ(r.status, PlanStatus::endpoint_rejected);
  EXPECT_EQ(r.message, thrown);
  EXPECT_TRUE(r.path.empty());
  EXPECT_EQ(to_string(r.status), "endpoint_rejected");
}


/// Ob, E and the improved terms of `got` against `want` (computed from scratch): E
/// exactly, Ob within the area_fraction FFT's documented 1e-6 (both sides) .
void expect_same_obstacle_fields(const MapFields& got, const MapFields& want, const std::string& what) {
  ASSERT_EQ(got.improved_terms.size(), want.improved_terms.size()) << what;
  EXPECT_EQ(got.density.counts(), want.density.counts()) << what;
  EXPECT_EQ(got.map_fingerprint, want.map_fingerprint) << what;
  double worst_ob = 0.0;
  int exp_diff = 0;
  for (std::size_t i = 0; i < want.improved_terms.size(); ++i) {
    worst_ob = std::max(worst_ob, std::abs(got.influence.values()[i] - want.influence.values()[i]));
    worst_ob = std::max(worst_ob, std::abs(got.improved_terms[i].ob - want.improved_terms[i].ob) / want.ob_scale);
    exp_diff += got.improved_terms[i].exp_neg_e2 != want.improved_terms[i].exp_neg_e2;
  }
  EXPECT_LE(worst_ob, 2e-6) << what;
  EXPECT_EQ(exp_diff, 0) << what;
}

TEST(MapFields, UpdateAfterNewObstaclesEqualsComputeOnTheChangedMap) {
  Rng rng(5150);
  for (int trial = 0; trial < 12; ++trial) {
    // 0.15 m cells: the physical reading's 1.5 m radii reach 10 cells.
    GridMap map = test::random_map(rng, 50 + trial, 40, 0.12, 0.15);
    const SearchOptions o = trial % 4 == 3 ? paper_options(PlannerKind::improved) : default_options(PlannerKind::improved);
    MapFields f = MapFields::compute_for_search(map, o);
    // A few scattered cells and a block, as a sensed pallet and lidar marks.
    std::vector<Cell> added;
    const int scattered = 1 + trial * 3;
    for (int k = 0; k < scattered; ++k) {
      const Cell c = test::random_free_cell(rng, map);
      map.set_blocked(c, true);
      added.push_back(c);
    }
    const Cell b = test::random_free_cell(rng, map);
    for (int y = b.y; y < std::min(b.y + 3, map.height()); ++y)
      for (int x = b.x; x < std::min(b.x + 4, map.width()); ++x)
        if (!map.blocked({x, y})) {
          map.set_blocked({x, y}, true);
          added.push_back({x, y});
        }
    f.update(map, added);
    expect_same_obstacle_fields(f, MapFields::compute_for_search(map, o), "trial " + std::to_string(trial));
  }
}

TEST(PlanPipeline, AMapThatGainedObstaclesKeepsItsFieldsAndPlansAsAFreshPipeline) {
  Rng rng(777);
  int kept = 0, found = 0;
  for (int trial = 0; trial < 8; ++trial) {
    GridMap map = test::random_map(rng, 60, 40, 0.04, 0.15);
    DistanceField field = DistanceField::compute(map);
    SearchOptions o = default_options(PlannerKind::improved);
    o.robot_radius_m = 0.2;
    o.endpoints = EndpointPolicy::escape;
    const Cell s = test::random_free_cell(rng, map), g = test::random_free_cell(rng, map);
    PlanPipeline pipeline;
    pipeline.bind(map, field);
    PlanResult before;
    pipeline.search(s, g, o, before);
    // The map changes in place: obstacles appear on the path (or anywhere), or, on odd
    // trials, one obstacle cell is also freed (a cleared mark: the fields are dropped).
    for (int k = 0; k < 6; ++k) {
      Cell c = test::random_free_cell(rng, map);
      if (before.found && before.cells.size() > 4) c = before.cells[before.cells.size() / 2 + k % 3];
      if (c == s || c == g || map.blocked(c)) continue;
      map.set_blocked(c, true);
    }
    bool freed = false;
    if (trial % 2 == 1)
      for (int y = 0; y < map.height() && !freed; ++y)
        for (int x = 0; x < map.width() && !freed; ++x)
          if (map.blocked({x, y})) {
            map.set_blocked({x, y}, false);
            freed = true;
          }
    field = DistanceField::compute(map);
    const std::size_t updates = pipeline.obstacle_field_updates();
    pipeline.bind(map, field);
    EXPECT_EQ(pipeline.obstacle_field_updates(), updates + (freed ? 0u : 1u)) << "trial " << trial;
    kept += pipeline.obstacle_field_updates() > updates;
    PlanResult got;
    pipeline.search(s, g, o, got);
    PlanPipeline fresh;
    fresh.bind(map, field);
    PlanResult want;
    fresh.search(s, g, o, want);
    ASSERT_EQ(got.found, want.found) << "trial " << trial;
    if (!want.found) continue;
    ++found;
    // NB: Ob updated locally differs from the FFT's by <= 2e-6, so equal-cost ties may
    // break the other way: the costs agree, the paths need not.
    EXPECT_NEAR(got.cost, want.cost, 1e-6 * want.cost) << "trial " << trial;
    if (freed) expect_same_plan(got, want, "trial " + std::to_string(trial));
    MapFields direct = MapFields::compute_for_search(map, o);
    expect_same_obstacle_fields(*pipeline.fields_for(o), direct, "trial " + std::to_string(trial));
  }
  EXPECT_GE(kept, 3);
  EXPECT_GE(found, 4);
}

// The fields bind_and_prepare() computes are kept like fields_for()'s: a re-bind after
// new obstacles updates them against the map they were computed for (compared with an
// earlier binding's cells they looked changed everywhere and were recomputed).
TEST(PlanPipeline, FieldsFromBindAndPrepareAreUpdatedAgainstTheirOwnMap) {
  Rng rng(4242);
  const SearchOptions o = default_options(PlannerKind::improved);
  GridMap first = test::random_map(rng, 50, 40, 0.05, 0.15);
  GridMap map = test::random_map(rng, 50, 40, 0.05, 0.15);  // same geometry, other cells
  PlanPipeline pipeline;
  const DistanceField f1 = DistanceField::compute(first);
  pipeline.bind(first, f1);
  (void)pipeline.fields_for(o);
  pipeline.bind_and_prepare(map, o);  // the first map's fields dropped, this map's computed
  for (int k = 0; k < 5; ++k) map.set_blocked(test::random_free_cell(rng, map), true);
  const DistanceField f2 = DistanceField::compute(map);
  const std::size_t updates = pipeline.obstacle_field_updates();
  pipeline.bind(map, f2);
  EXPECT_EQ(pipeline.obstacle_field_updates(), updates + 1);
  expect_same_obstacle_fields(*pipeline.fields_for(o), MapFields::compute_for_search(map, o), "bind_and_prepare");
}

}  // namespace
}  // namespace chargenav
