/// Planning for the robot's size (SearchOptions::robot_radius_m): the
/// configuration space equals its definition, every planner's path keeps R by an
/// independent brute force, endpoint policies, the bottleneck report, cut-offs.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "chargenav/core/error.hpp"
#include "chargenav/core/random.hpp"
#include "chargenav/search/config_space.hpp"
#include "chargenav/search/engine.hpp"
#include "chargenav/search/planner.hpp"
#include "robot_size_util.hpp"
#include "search_test_util.hpp"

namespace chargenav {
namespace {

/// Is cell c usable by a disc of radius r? By brute force over every obstacle square.
bool usable_brute_force(const GridMap& m, Cell c, double r) {
  if (m.blocked(c)) return false;
  const Vec2 p = m.cell_center(c);
  const double res = m.resolution();
  const Vec2 o = m.origin();
  const double edge = std::min({p.x - o.x, o.x + m.width() * res - p.x, p.y - o.y, o.y + m.height() * res - p.y});
  if (edge < r - 1e-9) return false;
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x) {
      if (!m.blocked({x, y})) continue;
      const Vec2 lo{o.x + x * res, o.y + y * res};
      if (point_box_distance(p, lo, lo + Vec2{res, res}) < r - 1e-9) return false;
    }
  return true;
}

TEST(ConfigurationSpace, EqualsItsDefinitionOnRandomMaps) {
  Rng rng(11);
  for (int trial = 0; trial < 40; ++trial) {
    const int w = static_cast<int>(rng.uniform_int(8, 30)), h = static_cast<int>(rng.uniform_int(8, 30));
    const double res = trial % 2 ? 0.1 : 0.05;
    GridMap m = test::random_map(rng, w, h, rng.uniform(0.02, 0.2), res);
    const DistanceField f = DistanceField::compute(m);
    const double r = rng.uniform(0.0, 6.0) * res;
    const ConfigurationSpace cs = ConfigurationSpace::build(m, f, r);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        ASSERT_EQ(cs.grid().is_free({x, y}), usable_brute_force(m, {x, y}, r))
            << "trial " << trial << " cell " << x << "," << y << " r " << r;
  }
}

TEST(RobotRadius, EveryPlannerKeepsTheRadiusAndDijkstraIsOptimalOnTheSpace) {
  Rng rng(2024);
  int found = 0;
  for (int trial = 0; trial < 150; ++trial) {
    const int w = static_cast<int>(rng.uniform_int(20, 50)), h = static_cast<int>(rng.uniform_int(20, 50));
    const double res = 0.1;
    const GridMap m = test::random_map(rng, w, h, rng.uniform(0.02, 0.12), res);
    const DistanceField f = DistanceField::compute(m);
    const double r = rng.uniform(0.05, 0.35);
    const ConfigurationSpace cs = ConfigurationSpace::build(m, f, r);
    const Cell s = test::random_free_cell(rng, cs.grid()), g = test::random_free_cell(rng, cs.grid());
    if (s.x < 0 || g.x < 0) continue;
    // Reference: textbook Dijkstra on the space, 8-connected, no corner cutting.
    const double ref = test::reference_dijkstra(cs.grid(), s, g, Connectivity::eight, CornerRule::need_both);
    for (PlannerKind k : {PlannerKind::traditional, PlannerKind::improved, PlannerKind::dijkstra,
                          PlannerKind::reference8}) {
      for (bool paper : {false, true}) {
        SearchOptions o = paper ? paper_options(k) : default_options(k);
        o.robot_radius_m = r;
        const PlanResult pr = plan_path(m, s, g, o);
        ASSERT_EQ(pr.found, std::isfinite(ref)) << "trial " << trial << " " << to_string(k);
        if (!pr.found) {
          EXPECT_EQ(pr.status, PlanStatus::no_path);
          continue;
        }
        ++found;
        for (std::size_t i = 1; i < pr.cells.size(); ++i)
          ASSERT_TRUE(test::legal_move(cs.grid(), pr.cells[i - 1], pr.cells[i], Connectivity::eight,
                                       CornerRule::need_both));
        const double c = test::brute_force_min_clearance(m, pr.path, r + 1.0);
        ASSERT_GE(c, r - 1e-9) << "trial " << trial << " planner " << to_string(k);
        EXPECT_GE(pr.path_min_cell_centre_distance_m, r - 1e-9);
        if (k == PlannerKind::dijkstra) EXPECT_NEAR(pr.length_m, ref, 1e-9);
        if (k != PlannerKind::dijkstra) EXPECT_GE(pr.length_m, ref - 1e-9);
      }
    }
  }
  EXPECT_GT(found, 400);  // the maps are not all disconnected
}

/// A 6 x 3 m room at 0.05 m, split by a wall at x = 3 m with a gap of `gap_cells`.
GridMap room_with_gap(int gap_cells) {
  GridMap m(120, 60, 0.05);
  for (int y = 0; y < 60; ++y)
    if (y < 30 - gap_cells / 2 || y >= 30 - gap_cells / 2 + gap_cells) m.set_blocked({60, y});
  return m;
}

TEST(RobotRadius, NoPathNamesTheNarrowestPassage) {
  const GridMap m = room_with_gap(10);  // a 0.5 m gap
  SearchOptions o = default_options(PlannerKind::improved);
  o.robot_radius_m = 0.3;
  const PlanResult r = plan_path(m, {20, 30}, {100, 30}, o);
  ASSERT_FALSE(r.found);
  EXPECT_EQ(r.status, PlanStatus::no_path);
  ASSERT_TRUE(r.bottleneck.reachable);
  EXPECT_NEAR(r.bottleneck.width_m, 0.5, 0.05 + 1e-9);
  EXPECT_NEAR(r.bottleneck.point.x, 3.0, 0.1);
  EXPECT_NE(r.message.find("narrowest passage"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("0.600 m"), std::string::npos) << r.message;  // what the robot needs
  // A gap of 0.7 m lets it through, keeping 0.3 m.
  const GridMap wide = room_with_gap(14);
  const PlanResult ok = plan_path(wide, {20, 30}, {100, 30}, o);
  ASSERT_TRUE(ok.found) << ok.message;
  EXPECT_GE(test::brute_force_min_clearance(wide, ok.path, 1.0), 0.3 - 1e-9);
  // A closed wall: unreachable even for a point.
  const GridMap closed = room_with_gap(0);
  const PlanResult none = plan_path(closed, {20, 30}, {100, 30}, o);
  ASSERT_FALSE(none.found);
  EXPECT_FALSE(none.bottleneck.reachable);
  EXPECT_NE(none.message.find("even for a point robot"), std::string::npos) << none.message;
}

TEST(RobotRadius, EndpointTooCloseIsRejectedOrEscaped) {
  const GridMap m = room_with_gap(20);
  SearchOptions o = default_options(PlannerKind::traditional);
  o.robot_radius_m = 0.3;
  // (58, 10) is 0.1 m from the wall at x = 60 (cell centre 2.925 m, wall face 3.0 m).
  try {
    (void)plan_path(m, {58, 10}, {100, 30}, o);
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("start (2.925, 0.525) m"), std::string::npos) << msg;
    EXPECT_NE(msg.find("is too close to an obstacle or the map edge (0.075 m < robot radius 0.300 m)"), std::string::npos) << msg;
    EXPECT_NE(msg.find("escape"), std::string::npos) << msg;
  }
  // The goal too, and the map edge counts: (100, 1) is 0.075 m from the bottom edge.
  EXPECT_THROW((void)plan_path(m, {20, 30}, {100, 1}, o), InvalidInput);
  o.endpoints = EndpointPolicy::escape;
  const PlanResult r = plan_path(m, {58, 10}, {100, 1}, o);
  ASSERT_TRUE(r.found) << r.message;
  EXPECT_LT(r.start_centre_distance_m, 0.3);
  EXPECT_LT(r.goal_centre_distance_m, 0.3);
  // Away from the two escape zones the path keeps the radius.
  const double zone = 0.3 + 2 * 0.05 + 1e-9;
  for (Vec2 p : r.path) {
    if (distance(p, m.cell_center({58, 10})) <= zone || distance(p, m.cell_center({100, 1})) <= zone) continue;
    EXPECT_GE(test::brute_force_min_clearance(m, std::span<const Vec2>(&p, 1), 1.0), 0.3 - 1e-9);
  }
}

TEST(RobotRadius, MismatchedInputsAreRejected) {
  const GridMap m = room_with_gap(20);
  const DistanceField f = DistanceField::compute(m);
  EXPECT_THROW((void)ConfigurationSpace::build(m, f, -0.1), InvalidInput);
  EXPECT_THROW((void)ConfigurationSpace::build(m, f, std::numeric_limits<double>::infinity()), InvalidInput);
  const GridMap other(30, 30, 0.05);
  EXPECT_THROW((void)ConfigurationSpace::build(other, f, 0.3), InvalidInput);
  // Fields of the literal reading do not serve the physical one (and vice versa).
  const MapFields lit = MapFields::compute(m, paper_options(PlannerKind::improved));
  EXPECT_THROW(Planner(m, default_options(PlannerKind::improved), &lit), InvalidInput);
  SearchOptions scaled = default_options(PlannerKind::improved);
  const MapFields phys = MapFields::compute(m, scaled);
  scaled.improved.ob_scale = 2.0;
  EXPECT_THROW(Planner(m, scaled, &phys), InvalidInput);
  EXPECT_NO_THROW(Planner(m, default_options(PlannerKind::improved), &phys));
}

TEST(Cutoffs, MaxExpansionsAndTimeoutStopTheSearch) {
  GridMap m(400, 400, 0.05);
  for (int y = 0; y < 390; ++y) m.set_blocked({200, y});  // a long detour
  SearchOptions o = default_options(PlannerKind::traditional);
  const PlanResult full = plan_path(m, {10, 10}, {390, 10}, o);
  ASSERT_TRUE(full.found);
  ASSERT_GT(full.stats.expanded, 20000u);
  o.max_expansions = 1000;
  const PlanResult a = plan_path(m, {10, 10}, {390, 10}, o);
  EXPECT_FALSE(a.found);
  EXPECT_EQ(a.status, PlanStatus::max_expansions);
  EXPECT_EQ(a.stats.expanded, 1000u);
  EXPECT_NE(a.message.find("max_expansions = 1000"), std::string::npos) << a.message;
  o.max_expansions = 0;
  o.timeout_s = 1e-12;  // over before the first clock read
  const PlanResult b = plan_path(m, {10, 10}, {390, 10}, o);
  EXPECT_FALSE(b.found);
  EXPECT_EQ(b.status, PlanStatus::timeout);
  EXPECT_EQ(b.stats.expanded, detail::kClockCheckInterval);
  // A limit above what the query needs changes nothing.
  o.timeout_s = 0.0;
  o.max_expansions = full.stats.expanded + 1;
  const PlanResult c = plan_path(m, {10, 10}, {390, 10}, o);
  ASSERT_TRUE(c.found);
  EXPECT_EQ(c.cells, full.cells);
  o.max_expansions = 0;
  o.timeout_s = -1.0;
  EXPECT_THROW(validate(o), InvalidInput);
  o.timeout_s = 0.0;
  o.robot_radius_m = std::nan("");
  EXPECT_THROW(validate(o), InvalidInput);
}

}  // namespace
}  // namespace chargenav
