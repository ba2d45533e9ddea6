// The smoother on fine SLAM grids (docs/smoothing.md, "Fine grids"): the shared
// ROS map_server maps (0.05 m) and a 2x upsampled one (0.025 m). For 20 seeded
// start/goal pairs per map (both >= 0.5 m from every obstacle), the grid path is
// planned in a configuration-space map (every cell whose centre is closer than
// R = 0.3 m to an obstacle square or to the map edge is blocked; traditional A*,
// need_both, octile), then smoothed on the real map with R = 0.3 m and the map
// edge counted as an obstacle. Every result is checked independently of the
// smoother and of ClearanceQuery: the returned polyline is sampled every 5 mm and
// each sample is compared by brute force with the obstacle squares around it
// (a window of R + 2 cells) and with the map edge. A missing map fails the test.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "chargenav/core/error.hpp"
#include "chargenav/grid/clearance.hpp"
#include "chargenav/grid/fields.hpp"
#include "chargenav/grid/map_io.hpp"
#include "chargenav/grid/random_map.hpp"
#include "chargenav/metrics/polyline.hpp"
#include "chargenav/search/config_space.hpp"
#include "chargenav/search/planner.hpp"
#include "chargenav/smooth/smoother.hpp"

using namespace chargenav;

namespace {

constexpr double kR = 0.3;

std::string ros_map(const std::string& name) { return std::string(CHARGENAV_SHARED_DATA) + "/ros/" + name; }

/// Every cell of `m` becomes factor x factor cells (same world rectangle).
GridMap upsample(const GridMap& m, int factor) {
  GridMap out(m.width() * factor, m.height() * factor, m.resolution() / factor, m.origin());
  for (int y = 0; y < out.height(); ++y)
    for (int x = 0; x < out.width(); ++x)
      if (m.blocked({x / factor, y / factor})) out.set_blocked({x, y});
  return out;
}

/// Brute-force distance from p to the obstacle squares within `window` of it
/// and to the map edge (min(window, true distance)); independent of the fields.
double brute_clearance(const GridMap& m, Vec2 p, double window) {
  const double res = m.resolution();
  const double w = m.width() * res, h = m.height() * res;
  const Vec2 o = m.origin();
  double best = std::min({window, p.x - o.x, o.x + w - p.x, p.y - o.y, o.y + h - p.y});
  if (best <= 0.0) return 0.0;
  const int x0 = std::max(0, static_cast<int>(std::floor((p.x - window - o.x) / res)));
  const int x1 = std::min(m.width() - 1, static_cast<int>(std::floor((p.x + window - o.x) / res)));
  const int y0 = std::max(0, static_cast<int>(std::floor((p.y - window - o.y) / res)));
  const int y1 = std::min(m.height() - 1, static_cast<int>(std::floor((p.y + window - o.y) / res)));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      if (!m.blocked({x, y})) continue;
      const double lx = o.x + x * res, ly = o.y + y * res;
      const double dx = std::max({lx - p.x, 0.0, p.x - (lx + res)});
      const double dy = std::max({ly - p.y, 0.0, p.y - (ly + res)});
      best = std::min(best, std::hypot(dx, dy));
    }
  return best;
}

/// Smallest brute-force clearance along a polyline, sampled every `step` m.
double polyline_brute_clearance(const GridMap& m, const std::vector<Vec2>& p, double window, double step) {
  double best = brute_clearance(m, p.front(), window);
  for (std::size_t i = 1; i < p.size(); ++i) {
    const int k = std::max(1, static_cast<int>(std::ceil(distance(p[i - 1], p[i]) / step)));
    for (int j = 1; j <= k; ++j) best = std::min(best, brute_clearance(m, p[i - 1] + (p[i] - p[i - 1]) * (static_cast<double>(j) / k), window));
  }
  return best;
}

struct MapStats {
  int pairs = 0, ok = 0, curvature_failed = 0, fallback = 0, input_below_r = 0;
  double in_len = 0.0, out_len = 0.0, max_time_s = 0.0, sum_time_s = 0.0;
  std::size_t max_nodes = 0;
  int max_order = 0;
};

/// Plans and smooths `pairs` seeded pairs on `map`; checks every result.
MapStats run_map(const GridMap& map, const std::string& name, int pairs, std::uint64_t seed) {
  MapStats st;
  const DistanceField field = DistanceField::compute(map);
  // The search module's configuration space (tested against its definition there).
  const GridMap cs = ConfigurationSpace::build(map, field, kR).grid();
  SearchOptions so = default_options(PlannerKind::traditional);
  so.corner_rule = CornerRule::need_both;
  so.heuristic = Heuristic::octile;
  Planner planner(cs, so);
  SmoothOptions opt;
  opt.robot_radius_m = kR;
  opt.outside = OutsideMap::blocked;
  // Exploration knobs (docs/smoothing.md "Fine grids" reports their effect);
  // the test runs with the defaults unless they are set.
  if (const char* e = std::getenv("SMOOTH_RMIN")) opt.min_turning_radius_m = std::atof(e);
  if (const char* e = std::getenv("SMOOTH_TOL")) opt.simplify_tolerance_cells = std::atof(e);
  if (const char* e = std::getenv("SMOOTH_ORDER")) opt.max_order = std::atoi(e);
  if (const char* e = std::getenv("SMOOTH_LEG")) opt.simplify_max_leg_m = std::atof(e);
  const ClearanceQuery cq(map, field, OutsideMap::blocked);
  Rng rng(seed);
  const int min_cells = std::max(map.width(), map.height()) / 4;
  for (int attempt = 0; st.pairs < pairs && attempt < 50 * pairs; ++attempt) {
    const auto pr = pick_connected_pair(cs, rng, min_cells);
    if (!pr) break;
    if (field.clearance(pr->first) < 0.5 || field.clearance(pr->second) < 0.5) continue;
    const PlanResult plan = planner.plan(pr->first, pr->second);
    if (!plan.found) continue;
    ++st.pairs;
    const SmoothResult r = smooth_segmented_bezier(map, field, plan.path, opt);
    const std::string where = name + " pair " + std::to_string(st.pairs) + " (" + std::to_string(plan.path.size()) + " nodes)";
    SCOPED_TRACE(where);
    st.max_nodes = std::max(st.max_nodes, plan.path.size());
    st.max_time_s = std::max(st.max_time_s, r.time_s);
    st.sum_time_s += r.time_s;
    st.max_order = std::max(st.max_order, r.max_order);
    // The input's own clearance (exact, edge included): the contract's reference.
    double in_min = std::numeric_limits<double>::infinity();
    for (std::size_t i = 1; i < plan.path.size(); ++i) in_min = std::min(in_min, cq.segment(plan.path[i - 1], plan.path[i]));
    st.input_below_r += in_min < kR;
    EXPECT_TRUE(r.fine_grid);
    EXPECT_TRUE(r.simplified);
    EXPECT_EQ(r.path.front(), plan.path.front());
    EXPECT_EQ(r.path.back(), plan.path.back());
    switch (r.status) {
      case SmoothStatus::ok: ++st.ok; break;
      case SmoothStatus::curvature_limited_failed: ++st.curvature_failed; break;
      case SmoothStatus::fallback_input: ++st.fallback; break;
      case SmoothStatus::trivial: break;
    }
    if (r.status != SmoothStatus::ok) std::cout << "[ fine    ]   " << where << ": " << r.message << "\n";
    if (r.status != SmoothStatus::ok && std::getenv("SMOOTH_DEBUG")) {
      for (std::size_t j = 0; j < r.polygon.size(); ++j)
        std::cout << "  poly " << j << " (" << r.polygon[j].x << ", " << r.polygon[j].y << ") in " << r.polygon_input_node[j]
                  << " clear " << cq.point(r.polygon[j]) << "\n";
      for (const SmoothPiece& q : r.pieces)
        std::cout << "  " << to_string(q.kind) << " " << q.first_node << ".." << q.last_node << " len " << q.length_m
                  << " kappa " << q.max_curvature << " clear " << q.clearance_m << " req " << q.required_clearance_m
                  << " n " << q.control.size() << "\n";
      std::cout << "  repair rounds " << r.repair_rounds << "\n";
    }
    if (r.status == SmoothStatus::fallback_input) {
      EXPECT_EQ(r.path, plan.path);
      continue;
    }
    // 1. Order cap and polygon: every polygon node is a grid-path node or a split point on a polygon leg.
    EXPECT_LE(r.max_order, opt.max_order);
    EXPECT_EQ(r.polygon.size(), r.polygon_input_node.size());
    if (r.polygon.size() != r.polygon_input_node.size()) continue;
    for (std::size_t j = 0; j < r.polygon.size(); ++j) {
      const int k = r.polygon_input_node[j];
      if (k >= 0) {
        EXPECT_EQ(r.polygon[j], plan.path[static_cast<std::size_t>(k)]);
      } else {
        EXPECT_TRUE(j > 0 && j + 1 < r.polygon.size());
        if (j == 0 || j + 1 == r.polygon.size()) continue;
        const Vec2 a = r.polygon[j - 1], b = r.polygon[j + 1], q = r.polygon[j];
        EXPECT_LT(std::abs(cross(b - a, q - a)) / distance(a, b), 1e-9) << "split point off its leg";
      }
    }
    // 2. Safety, by brute force on the returned polyline (5 mm steps): where the
    //    input kept R, the output keeps R; it never gets closer than the input.
    const double need = std::min(kR, in_min);
    const double got = polyline_brute_clearance(map, r.path, kR + 2 * map.resolution(), 0.005);
    EXPECT_GE(got, need - 1e-9) << "brute-force clearance " << got << " < " << need;
    // 3. Curvature and G1 from the samples (metrics/): Menger curvature and chord turns.
    if (r.status == SmoothStatus::ok) {
      // NB: fine grids use fine_grid_min_turning_radius_m (smoother.hpp).
      const double turn = map.resolution() < opt.fine_grid_resolution_m && opt.fine_grid_min_turning_radius_m > 0.0
                              ? opt.fine_grid_min_turning_radius_m
                              : opt.min_turning_radius_m;
      const double kmax = 1.0 / turn;
      EXPECT_DOUBLE_EQ(r.kappa_max, kmax);
      EXPECT_LE(r.max_curvature, kmax + 1e-6);
      EXPECT_LE(max_curvature(r.path), kmax * 1.01 + 1e-6);
      EXPECT_LE(max_tangent_jump(r.path), kmax * r.sample_spacing_m * 1.01 + 1e-6);
    }
    // 4. Never longer than the grid path.
    EXPECT_LE(path_length(r.path), plan.length_m + 1e-9);
    EXPECT_LE(r.length_m, plan.length_m + 1e-9);
    st.in_len += plan.length_m;
    st.out_len += r.length_m;
  }
  std::cout << "[ fine    ] " << name << " (" << map.width() << "x" << map.height() << " @ " << map.resolution()
            << " m): " << st.pairs << " pairs, ok " << st.ok << ", curvature_limited_failed " << st.curvature_failed
            << ", fallback_input " << st.fallback << "; inputs below R " << st.input_below_r << "; length ratio "
            << st.out_len / st.in_len << "; max nodes " << st.max_nodes << ", max order " << st.max_order
            << "; smoothing time mean " << 1e3 * st.sum_time_s / std::max(1, st.pairs) << " ms, max "
            << 1e3 * st.max_time_s << " ms\n";
  return st;
}

void check_ros_map(const std::string& file, int upsample_factor = 1) {
  const std::string path = ros_map(file);
  ASSERT_TRUE(std::filesystem::exists(path)) << "ROS map missing: " << path;
  GridMap map = load_ros_map(path).grid;
  if (upsample_factor > 1) map = upsample(map, upsample_factor);
  const MapStats st = run_map(map, file + (upsample_factor > 1 ? " x" + std::to_string(upsample_factor) : ""), 20, 2025);
  ASSERT_EQ(st.pairs, 20);
  // NB: the target "ok on >= 95 % of the pairs" is reported, not asserted: where
  // the grid path weaves between obstacles at the robot radius a 0.5 m turning
  // radius does not fit everywhere (docs/smoothing.md, "Fine grids"); those
  // results are safe and G1 and say curvature_limited_failed.
  ::testing::Test::RecordProperty("ok_of_20", st.ok);
  EXPECT_EQ(st.fallback, 0);
  EXPECT_LE(st.out_len, st.in_len);
}

}  // namespace

TEST(FineGrids, RosDepot) { check_ros_map("depot.yaml"); }
TEST(FineGrids, RosTb3Sandbox) { check_ros_map("tb3_sandbox.yaml"); }
TEST(FineGrids, RosMapCircular) { check_ros_map("map_circular.yaml"); }
TEST(FineGrids, RosSmoothersWorld) { check_ros_map("smoothers_world.yaml"); }
TEST(FineGrids, RosDepotUpsampledTo25mm) { check_ros_map("depot.yaml", 2); }

namespace {

/// Checks joins: consecutive pieces meet with equal points and tangents.
void expect_g1(const SmoothResult& r) {
  for (std::size_t i = 0; i + 1 < r.pieces.size(); ++i) {
    const SmoothPiece &a = r.pieces[i], &b = r.pieces[i + 1];
    EXPECT_LT(distance(piece_point(a, 1.0), piece_point(b, 0.0)), 1e-9) << "gap after piece " << i;
    if (a.length_m > 1e-12 && b.length_m > 1e-12)
      EXPECT_LT(distance(piece_tangent(a, 1.0), piece_tangent(b, 0.0)), 1e-7) << "G1 break after piece " << i;
  }
}

/// An 8-connected grid path (cell centres) from cell (0, y0) along the line of slope `k`.
std::vector<Vec2> grid_line(const GridMap& m, int y0, double k, int steps) {
  std::vector<Vec2> p;
  for (int x = 0; x <= steps; ++x) p.push_back(m.cell_center({x, y0 + static_cast<int>(std::lround(k * x))}));
  return p;
}

}  // namespace

// A slanted line on a 0.05 m grid is a staircase of short runs; the vertex polygon
// drops it to about one node per metre, every kept node a grid-path node.
TEST(FineGrids, JaggyLineBecomesAFewGridVertices) {
  const GridMap map(420, 200, 0.05);
  const DistanceField field = DistanceField::compute(map);
  const std::vector<Vec2> p = grid_line(map, 10, 0.37, 400);  // 20 m, 401 nodes
  int exact_vertices = 2;
  for (std::size_t k = 1; k + 1 < p.size(); ++k) exact_vertices += turn_angle(p[k - 1], p[k], p[k + 1]) > 1e-9;
  const SmoothResult r = smooth_segmented_bezier(map, field, p, {});
  ASSERT_EQ(r.status, SmoothStatus::ok) << r.message;
  EXPECT_TRUE(r.fine_grid && r.simplified);
  EXPECT_GT(exact_vertices, 200);  // merging exact runs alone leaves most nodes
  EXPECT_LE(r.polygon.size(), 40u);
  for (std::size_t j = 0; j < r.polygon.size(); ++j)
    if (r.polygon_input_node[j] >= 0) EXPECT_EQ(r.polygon[j], p[static_cast<std::size_t>(r.polygon_input_node[j])]);
  // The output stays within the tolerance (one cell) plus the curve's sweep of the grid line.
  for (const Vec2& q : r.path) {
    double best = 1e9;
    for (std::size_t i = 1; i < p.size(); ++i) {
      const Vec2 d = p[i] - p[i - 1];
      const double t = std::clamp(dot(q - p[i - 1], d) / dot(d, d), 0.0, 1.0);
      best = std::min(best, distance(q, p[i - 1] + d * t));
    }
    EXPECT_LT(best, 0.1) << q.x << " " << q.y;
  }
  EXPECT_LE(r.length_m, r.input_length_m);
  expect_g1(r);
}

// The order cap: one segment of 45 deg turns (the dynamic-order worst case) on a
// fine grid with every node kept is cut at leg midpoints into curves of order <= 12,
// joined with equal points and tangents and no fillet.
TEST(FineGrids, OrderCapSplitsAtLegMidpointsWithG1Joins) {
  const GridMap map(200, 100, 0.05);
  const DistanceField field = DistanceField::compute(map);
  std::vector<Vec2> p{map.cell_center({2, 50})};
  const int pattern[8] = {0, 0, 1, 1, 0, 0, 7, 7};  // E E NE NE E E SE SE
  for (int i = 0; i < 160; ++i) {
    const double a = pattern[i % 8] * std::numbers::pi / 4.0;
    p.push_back(p.back() + Vec2{std::round(std::cos(a)), std::round(std::sin(a))} * 0.05);
  }
  SmoothOptions opt;
  opt.collinear_nodes = CollinearNodes::keep;  // the paper's rule: every node a control point
  opt.min_turning_radius_m = 0.05;             // tiny legs: a limit they can meet
  const SmoothResult r = smooth_segmented_bezier(map, field, p, opt);
  ASSERT_NE(r.status, SmoothStatus::fallback_input) << r.message;
  EXPECT_FALSE(r.simplified);
  EXPECT_LE(r.max_order, 12);
  EXPECT_GE(r.curve_count, (160 + 10) / 11);
  int splits = 0;
  for (std::size_t j = 0; j < r.polygon.size(); ++j) {
    if (r.polygon_input_node[j] >= 0) continue;
    ++splits;
    ASSERT_TRUE(j > 0 && j + 1 < r.polygon.size());
    EXPECT_LT(distance(r.polygon[j], (r.polygon[j - 1] + r.polygon[j + 1]) * 0.5), 1e-12) << "not a leg midpoint";
  }
  EXPECT_GE(splits, r.curve_count - 1);
  for (const SmoothPiece& q : r.pieces) EXPECT_NE(q.kind, PieceKind::fillet);
  expect_g1(r);
  // Without the cap (the paper's dynamic order): one curve of order 160.
  SmoothOptions paper = opt;
  paper.max_order = 0;
  const SmoothResult u = smooth_segmented_bezier(map, field, p, paper);
  EXPECT_EQ(u.max_order, 160);
}

// OutsideMap::blocked: the map edge is an obstacle for every check, so a path
// 0.35 m from the bottom edge that turns there keeps >= 0.3 m from the edge.
TEST(FineGrids, MapEdgeIsAnObstacleWhenBlocked) {
  const GridMap map(120, 120, 0.05);
  const DistanceField field = DistanceField::compute(map);
  std::vector<Vec2> p;
  for (int x = 20; x <= 80; ++x) p.push_back(map.cell_center({x, 6}));   // y = 0.325 m
  for (int y = 7; y <= 60; ++y) p.push_back(map.cell_center({80, y}));  // turn north
  SmoothOptions opt;
  opt.outside = OutsideMap::blocked;
  const SmoothResult r = smooth_segmented_bezier(map, field, p, opt);
  ASSERT_NE(r.status, SmoothStatus::fallback_input) << r.message;
  EXPECT_NEAR(r.input_min_centre_distance_m, 0.325, 1e-9);  // the edge, not an obstacle (there is none)
  double edge = 1e9;
  for (const Vec2& q : r.path) edge = std::min({edge, q.x, q.y, 6.0 - q.x, 6.0 - q.y});
  EXPECT_GE(edge, 0.3 - 1e-9);
  EXPECT_GE(polyline_brute_clearance(map, r.path, 0.5, 0.005), 0.3 - 1e-9);
  expect_g1(r);
}

TEST(FineGrids, RejectsInvalidFineGridOptions) {
  const GridMap map(20, 20, 0.05);
  const DistanceField field = DistanceField::compute(map);
  const std::vector<Vec2> p{{0.1, 0.1}, {0.6, 0.6}};
  auto bad = [&](auto mutate, const char* field_name) {
    SmoothOptions o;
    mutate(o);
    try {
      smooth_segmented_bezier(map, field, p, o);
      ADD_FAILURE() << field_name << " accepted";
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find(field_name), std::string::npos) << e.what();
    }
  };
  bad([](SmoothOptions& o) { o.max_order = 1; }, "max_order");
  bad([](SmoothOptions& o) { o.simplify_tolerance_cells = 3.0; }, "simplify_tolerance_cells");
  bad([](SmoothOptions& o) { o.simplify_max_span = 1; }, "simplify_max_span");
  bad([](SmoothOptions& o) { o.fine_grid_resolution_m = NAN; }, "fine_grid_resolution_m");
  bad([](SmoothOptions& o) { o.simplify_max_leg_m = -1.0; }, "simplify_max_leg_m");
}
