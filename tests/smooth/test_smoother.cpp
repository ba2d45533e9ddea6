// smooth_segmented_bezier: hand-made paths (exact expectations) and the
// property test over >= 200 seeded random maps for every planner. Every check
// is made independently of the smoother's own bookkeeping: clearances by brute
// force over all obstacle squares (or ClearanceQuery), curvature and tangent
// jumps by metrics/ (Menger curvature, chord turn angles) on the returned samples.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>
#include <vector>

#include "chargenav/core/error.hpp"
#include "chargenav/grid/clearance.hpp"
#include "chargenav/grid/fields.hpp"
#include "chargenav/grid/random_map.hpp"
#include "chargenav/metrics/polyline.hpp"
#include "chargenav/search/planner.hpp"
#include "chargenav/smooth/smoother.hpp"

using namespace chargenav;

namespace {

/// Exact distance from p to the nearest obstacle square, by brute force.
double brute_clearance(const GridMap& map, Vec2 p) {
  double best = std::numeric_limits<double>::infinity();
  const double r = map.resolution();
  for (int y = 0; y < map.height(); ++y)
    for (int x = 0; x < map.width(); ++x) {
      if (!map.blocked({x, y})) continue;
      const Vec2 lo{map.origin().x + x * r, map.origin().y + y * r};
      const double dx = std::max({lo.x - p.x, 0.0, p.x - (lo.x + r)});
      const double dy = std::max({lo.y - p.y, 0.0, p.y - (lo.y + r)});
      best = std::min(best, std::hypot(dx, dy));
    }
  return best;
}

/// The input polyline's point at arc length s.
Vec2 point_at(const std::vector<Vec2>& p, double s) {
  for (std::size_t i = 1; i < p.size(); ++i) {
    const double l = distance(p[i - 1], p[i]);
    if (s <= l || i + 1 == p.size()) return p[i - 1] + (p[i] - p[i - 1]) * (l > 0 ? std::clamp(s / l, 0.0, 1.0) : 0.0);
    s -= l;
  }
  return p.back();
}

/// Exact clearance of the input polyline restricted to arc lengths [s0, s1].
double stretch_clearance(const ClearanceQuery& cq, const std::vector<Vec2>& p, double s0, double s1) {
  std::vector<Vec2> pts{point_at(p, s0)};
  double acc = 0.0;
  for (std::size_t i = 1; i < p.size(); ++i) {
    acc += distance(p[i - 1], p[i]);
    if (acc > s0 && acc < s1) pts.push_back(p[i]);
  }
  pts.push_back(point_at(p, s1));
  double c = cq.point(pts[0]);
  for (std::size_t i = 1; i < pts.size(); ++i) c = std::min(c, cq.segment(pts[i - 1], pts[i]));
  return c;
}

std::vector<Vec2> moves(Vec2 start, std::initializer_list<int> codes) {
  std::vector<Vec2> p{start};
  for (int c : codes) {
    const double a = c * std::numbers::pi / 4.0;
    p.push_back(p.back() + Vec2{std::round(std::cos(a)), std::round(std::sin(a))});
  }
  return p;
}

/// Exact clearance of the whole input legs that the stretch [s0, s1] lies on
/// (ClearanceReference::legs): every leg overlapping it with positive length, or
/// the leg holding s0 for an empty stretch.
double legs_clearance(const ClearanceQuery& cq, const std::vector<Vec2>& p, double s0, double s1) {
  double c = std::numeric_limits<double>::infinity(), acc = 0.0;
  for (std::size_t i = 1; i < p.size(); ++i) {
    const double a = acc, b = acc + distance(p[i - 1], p[i]);
    acc = b;
    if (b <= a) continue;
    const bool overlaps = s1 > s0 ? (std::min(b, s1) - std::max(a, s0) > 1e-12) : (s0 >= a - 1e-12 && s0 <= b + 1e-12);
    if (overlaps) c = std::min(c, cq.segment(p[i - 1], p[i]));
  }
  return c;
}

/// Is p strictly inside an obstacle square (deeper than 1e-9 m)?
bool inside_obstacle(const GridMap& map, Vec2 p) {
  const Cell c = map.world_to_cell(p);
  if (!map.in_bounds(c) || !map.blocked(c)) return false;
  const Vec2 lo{map.origin().x + c.x * map.resolution(), map.origin().y + c.y * map.resolution()};
  const double depth = std::min({p.x - lo.x, lo.x + map.resolution() - p.x, p.y - lo.y, lo.y + map.resolution() - p.y});
  return depth > 1e-9;
}

struct Counts {
  int ok = 0, curvature_failed = 0, fallback = 0, trivial = 0, total = 0;
};

/// Every invariant of a smoothing result (see docs/smoothing.md "Verification").
void check_result(const GridMap& map, const DistanceField& field, const std::vector<Vec2>& input, const SmoothOptions& opt,
                  const SmoothResult& r, bool brute, const std::string& where) {
  SCOPED_TRACE(where);
  ASSERT_FALSE(r.path.empty());
  EXPECT_EQ(r.path.front(), input.front());
  EXPECT_EQ(r.path.back(), input.back());
  const ClearanceQuery cq(map, field);
  if (r.status == SmoothStatus::fallback_input) {
    EXPECT_EQ(r.path, input);
    EXPECT_FALSE(r.message.empty());
    return;
  }
  if (r.status == SmoothStatus::trivial) return;
  // NB: fine grids use fine_grid_min_turning_radius_m (smoother.hpp).
  const bool fine = map.resolution() < opt.fine_grid_resolution_m && opt.fine_grid_min_turning_radius_m > 0.0;
  const double kmax = 1.0 / (fine ? opt.fine_grid_min_turning_radius_m : opt.min_turning_radius_m);
  EXPECT_DOUBLE_EQ(r.kappa_max, kmax);
  // 1. Spacing and the curvature limit.
  for (std::size_t i = 1; i < r.path.size(); ++i) ASSERT_LE(distance(r.path[i - 1], r.path[i]), opt.sample_step_m + 1e-9);
  const double h = r.sample_spacing_m;
  if (r.status == SmoothStatus::ok) {
    EXPECT_LE(r.max_curvature, kmax + 1e-6);
    EXPECT_TRUE(r.message.empty());
  } else {
    EXPECT_EQ(r.status, SmoothStatus::curvature_limited_failed);
    EXPECT_FALSE(r.message.empty());
    EXPECT_GT(r.max_curvature, kmax);
  }
  // Independent: Menger curvature of the samples and the chord turn angles (metrics/).
  // NB: for samples h apart on a curve of curvature <= k both are <= k (resp. k h)
  // up to second-order terms; 1 % covers those at h = 5 cm.
  const double k_eff = r.status == SmoothStatus::ok ? kmax : r.max_curvature;
  if (std::isfinite(k_eff)) {
    EXPECT_LE(max_curvature(r.path), k_eff * 1.01 + 1e-6);
    EXPECT_LE(max_tangent_jump(r.path), k_eff * h * 1.01 + 1e-6);
    EXPECT_LE(r.max_tangent_jump_rad, k_eff * h + 1e-6);
  }
  // 2. Pieces tile the input in order; joins are continuous and G1.
  ASSERT_FALSE(r.pieces.empty());
  EXPECT_NEAR(r.pieces.front().input_s_begin, 0.0, 1e-9);
  EXPECT_NEAR(r.pieces.back().input_s_end, r.input_length_m, 1e-9);
  for (std::size_t i = 0; i + 1 < r.pieces.size(); ++i) {
    const SmoothPiece &a = r.pieces[i], &b = r.pieces[i + 1];
    EXPECT_NEAR(a.input_s_end, b.input_s_begin, 1e-9);
    EXPECT_LT(distance(piece_point(a, 1.0), piece_point(b, 0.0)), 1e-9);
    if (a.length_m > 1e-12 && b.length_m > 1e-12 && std::isfinite(r.max_curvature)) {
      EXPECT_LT(distance(piece_tangent(a, 1.0), piece_tangent(b, 0.0)), 1e-7) << "G1 break after piece " << i;
    }
  }
  // 3. Safety contract, per piece, from the input polyline itself.
  for (const SmoothPiece& p : r.pieces) {
    const double ref = opt.clearance_reference == ClearanceReference::legs
                           ? legs_clearance(cq, input, p.input_s_begin, p.input_s_end)
                           : stretch_clearance(cq, input, p.input_s_begin, p.input_s_end);
    const double need = std::min(opt.robot_radius_m, ref);
    EXPECT_NEAR(p.required_clearance_m, need, 1e-9);
    const int m = std::max(8, static_cast<int>(p.length_m / 0.02));
    for (int j = 0; j <= m; ++j) {
      const Vec2 q = piece_point(p, static_cast<double>(j) / m);
      ASSERT_GE(cq.point(q), need - 1e-9) << to_string(p.kind) << " nodes " << p.first_node << ".." << p.last_node;
    }
  }
  // 4. Wherever the whole input kept the radius, so does the returned polyline.
  double in_min = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < input.size(); ++i) in_min = std::min(in_min, cq.segment(input[i - 1], input[i]));
  if (in_min >= opt.robot_radius_m) {
    for (std::size_t i = 1; i < r.path.size(); ++i) ASSERT_GE(cq.segment(r.path[i - 1], r.path[i]), opt.robot_radius_m - 1e-9);
    if (brute) {
      for (const Vec2& q : r.path) ASSERT_GE(brute_clearance(map, q), opt.robot_radius_m - 1e-9);
    }
  }
  // 5. Never inside an obstacle when the input never touched one.
  if (in_min > 0.0) {
    for (const Vec2& q : r.path) ASSERT_FALSE(inside_obstacle(map, q)) << q.x << " " << q.y;
  }
  // 6. The reported length is the continuous curve's; the polyline's is a hair shorter.
  double sum = 0.0;
  for (const SmoothPiece& p : r.pieces) sum += p.length_m;
  EXPECT_NEAR(r.length_m, sum, 1e-9);
  EXPECT_LE(path_length(r.path), r.length_m + 1e-9);
  // A chord of an arc of angle phi = k h keeps sin(phi/2)/(phi/2) of its length.
  const double phi = std::min(std::isfinite(k_eff) ? k_eff * h : std::numbers::pi, std::numbers::pi);
  const double keep = phi > 0.0 ? std::sin(0.5 * phi) / (0.5 * phi) : 1.0;
  EXPECT_GE(path_length(r.path), r.length_m * keep * (1.0 - 1e-9) - 1e-9);
}

}  // namespace

TEST(Smoother, RejectsInvalidOptionsAndInput) {
  GridMap map(5, 5);
  const auto field = DistanceField::compute(map);
  const std::vector<Vec2> p{{0.5, 0.5}, {3.5, 0.5}};
  auto bad = [&](auto mutate) {
    SmoothOptions o;
    mutate(o);
    EXPECT_THROW(smooth_segmented_bezier(map, field, p, o), InvalidInput);
  };
  bad([](SmoothOptions& o) { o.min_turning_radius_m = 0; });
  bad([](SmoothOptions& o) { o.min_turning_radius_m = NAN; });
  bad([](SmoothOptions& o) { o.fillet_radius_m = 0.2; });  // below the turning radius
  bad([](SmoothOptions& o) { o.robot_radius_m = -1; });
  bad([](SmoothOptions& o) { o.sample_step_m = 0; });
  bad([](SmoothOptions& o) { o.right_angle_tol_deg = 50; });
  bad([](SmoothOptions& o) { o.max_repair_iterations = -1; });
  EXPECT_THROW(smooth_segmented_bezier(map, field, std::vector<Vec2>{}, {}), InvalidInput);
  EXPECT_THROW(smooth_segmented_bezier(map, field, std::vector<Vec2>{{0, 0}, {NAN, 1}}, {}), InvalidInput);
}

TEST(Smoother, TrivialAndTwoPointPaths) {
  GridMap map(5, 5);
  const auto field = DistanceField::compute(map);
  const auto one = smooth_segmented_bezier(map, field, std::vector<Vec2>{{1.5, 1.5}, {1.5, 1.5}});
  EXPECT_EQ(one.status, SmoothStatus::trivial);
  ASSERT_EQ(one.path.size(), 1u);
  const std::vector<Vec2> two{{0.5, 0.5}, {3.5, 2.5}};
  const SmoothOptions opt;
  const auto r = smooth_segmented_bezier(map, field, two, opt);
  EXPECT_EQ(r.status, SmoothStatus::ok);
  check_result(map, field, two, opt, r, true, "two points");
  EXPECT_NEAR(r.length_m, distance(two[0], two[1]), 1e-9);
  EXPECT_EQ(r.max_curvature, 0.0);
}

// A 4-connected staircase: every interior node is a right angle, every leg a
// straight segment, and each corner gets a quarter circle of radius 0.5 m that
// uses exactly half of each unit leg: length = 1 + (N-1) * pi/4 for N legs.
TEST(Smoother, StaircaseBecomesQuarterCirclesAtTheLimit) {
  GridMap map(30, 30);
  const auto field = DistanceField::compute(map);
  std::vector<Vec2> p = moves({0.5, 0.5}, {0, 2, 0, 2, 0, 2, 0, 2, 0, 2, 0, 2, 0, 2, 0, 2, 0, 2, 0, 2});
  const SmoothOptions opt;
  const auto r = smooth_segmented_bezier(map, field, p, opt);
  ASSERT_EQ(r.status, SmoothStatus::ok) << r.message;
  check_result(map, field, p, opt, r, true, "staircase");
  EXPECT_EQ(r.segmentation.right_angle_nodes.size(), 19u);
  EXPECT_EQ(r.curve_count, 0);
  EXPECT_NEAR(r.length_m, 1.0 + 19 * std::numbers::pi / 4.0, 1e-9);
  EXPECT_NEAR(r.max_curvature, 2.0, 1e-9);
  int fillets = 0;
  for (const auto& q : r.pieces)
    if (q.kind == PieceKind::fillet) {
      ++fillets;
      EXPECT_NEAR(q.radius, 0.5, 1e-9);
    }
  EXPECT_EQ(fillets, 19);
}

// An L: two straight runs kept exactly (the samples on them lie on the input
// lines), one fillet of the minimum radius at the corner.
TEST(Smoother, LShapeKeepsStraightRunsAndFilletsTheCorner) {
  GridMap map(12, 12);
  map.set_blocked({3, 6});  // inside the corner, diagonal to it
  const auto field = DistanceField::compute(map);
  const std::vector<Vec2> p = moves({0.5, 5.5}, {0, 0, 0, 0, 2, 2, 2, 2});  // corner at (4.5, 5.5)
  SmoothOptions opt;
  const auto r = smooth_segmented_bezier(map, field, p, opt);
  ASSERT_EQ(r.status, SmoothStatus::ok) << r.message;
  check_result(map, field, p, opt, r, true, "L");
  ASSERT_EQ(r.pieces.size(), 3u);
  EXPECT_EQ(r.pieces[0].kind, PieceKind::line);
  EXPECT_EQ(r.pieces[1].kind, PieceKind::fillet);
  EXPECT_EQ(r.pieces[2].kind, PieceKind::line);
  EXPECT_NEAR(r.pieces[1].radius, 0.5, 1e-12);
  EXPECT_NEAR(distance(r.pieces[1].center, {4.0, 6.0}), 0.0, 1e-12);
  for (const Vec2& q : r.path) {
    const bool on_first = std::abs(q.y - 5.5) < 1e-12 && q.x <= 4.0 + 1e-12;
    const bool on_second = std::abs(q.x - 4.5) < 1e-12 && q.y >= 6.0 - 1e-12;
    const bool on_arc = std::abs(distance(q, {4.0, 6.0}) - 0.5) < 1e-9;
    EXPECT_TRUE(on_first || on_second || on_arc) << q.x << " " << q.y;
  }
  // The arc is centred on the obstacle's corner: clearance exactly 0.5 m; the
  // sampled polyline's chords cut inside the arc by at most a sagitta.
  EXPECT_LE(r.min_centre_distance_m, 0.5);
  EXPECT_GE(r.min_centre_distance_m, 0.5 - 0.5 * (1 - std::cos(0.5 * opt.sample_step_m / 0.5)) - 1e-12);
}

// 45 deg turns only: one Bezier whose control points are the nodes (dynamic order).
TEST(Smoother, FortyFiveDegreePathIsOneBezierOfDynamicOrder) {
  GridMap map(20, 20);
  const auto field = DistanceField::compute(map);
  const std::vector<Vec2> p = moves({0.5, 0.5}, {0, 0, 1, 1, 1, 2, 2, 1, 0});
  const SmoothOptions opt;
  const auto r = smooth_segmented_bezier(map, field, p, opt);
  ASSERT_EQ(r.status, SmoothStatus::ok) << r.message;
  check_result(map, field, p, opt, r, true, "45");
  ASSERT_EQ(r.pieces.size(), 1u);
  EXPECT_EQ(r.pieces[0].kind, PieceKind::bezier);
  EXPECT_EQ(r.max_order, static_cast<int>(p.size()) - 1);
  EXPECT_EQ(r.pieces[0].control.front(), p.front());
  EXPECT_EQ(r.pieces[0].control.back(), p.back());
  EXPECT_LT(r.length_m, r.input_length_m);
  // CollinearNodes::merge keeps only the ends and the turning nodes.
  SmoothOptions merge = opt;
  merge.collinear_nodes = CollinearNodes::merge;
  const auto rm = smooth_segmented_bezier(map, field, p, merge);
  ASSERT_EQ(rm.pieces.size(), 1u);
  int turning = 0;
  for (std::size_t k = 1; k + 1 < p.size(); ++k) turning += turn_angle(p[k - 1], p[k], p[k + 1]) > 1e-9;
  EXPECT_EQ(rm.pieces[0].control.size(), static_cast<std::size_t>(turning) + 2);
  check_result(map, field, p, merge, rm, true, "45 merge");
}

// A Bezier and a straight run joined at a right angle: fillet between them, the
// Bezier's end control point moved back along its last leg (G1 kept).
TEST(Smoother, CurveToLineJoinAtRightAngleIsG1) {
  GridMap map(20, 20);
  const auto field = DistanceField::compute(map);
  const std::vector<Vec2> p = moves({0.5, 0.5}, {0, 0, 1, 1, 2, 0, 0, 0});  // N then E: right angle
  const SmoothOptions opt;
  const auto r = smooth_segmented_bezier(map, field, p, opt);
  ASSERT_NE(r.status, SmoothStatus::fallback_input) << r.message;
  check_result(map, field, p, opt, r, true, "curve-line");
  bool saw_fillet = false;
  for (const auto& q : r.pieces) saw_fillet = saw_fillet || q.kind == PieceKind::fillet;
  EXPECT_TRUE(saw_fillet);
}

// The paper's step 3 on that join: the trimmed end leg makes the raw curve too
// sharp; the adjustment fixes it (reported per curve), and without adjustment or
// splitting the failure is reported instead of hidden.
TEST(Smoother, CurvatureAdjustmentIsReportedPerCurve) {
  GridMap map(20, 20);
  const auto field = DistanceField::compute(map);
  const std::vector<Vec2> p = moves({0.5, 0.5}, {0, 0, 1, 1, 2, 0, 0, 0});
  SmoothOptions opt;
  const auto r = smooth_segmented_bezier(map, field, p, opt);
  ASSERT_EQ(r.status, SmoothStatus::ok) << r.message;
  int adjusted = 0;
  for (const auto& q : r.pieces)
    if (q.kind == PieceKind::bezier) {
      EXPECT_TRUE(q.curvature_ok);
      adjusted += q.curvature_iterations > 0;
    }
  EXPECT_GE(adjusted, 1);
  SmoothOptions none = opt;
  none.max_curvature_iterations = 0;
  none.split_on_curvature_failure = false;
  const auto f = smooth_segmented_bezier(map, field, p, none);
  ASSERT_EQ(f.status, SmoothStatus::curvature_limited_failed);
  EXPECT_NE(f.message.find("bezier"), std::string::npos) << f.message;
  check_result(map, field, p, none, f, true, "no adjustment");
  bool failed_curve = false;
  for (const auto& q : f.pieces) failed_curve = failed_curve || (q.kind == PieceKind::bezier && !q.curvature_ok);
  EXPECT_TRUE(failed_curve);
}

// The literal straight test keeps a jog (E NE E) as its own polygon, filleted.
TEST(Smoother, EndDirectionsReadingKeepsTheJogAsFilletedPolygon) {
  GridMap map(20, 20);
  const auto field = DistanceField::compute(map);
  const std::vector<Vec2> p = moves({0.5, 0.5}, {0, 0, 1, 0, 0});
  SmoothOptions opt;
  opt.straight_test = StraightTest::end_directions;
  const auto r = smooth_segmented_bezier(map, field, p, opt);
  ASSERT_EQ(r.status, SmoothStatus::ok) << r.message;
  check_result(map, field, p, opt, r, true, "jog");
  EXPECT_EQ(r.curve_count, 0);
  int fillets = 0;
  for (const auto& q : r.pieces) fillets += q.kind == PieceKind::fillet;
  EXPECT_EQ(fillets, 2);
}

// A long curve around an obstacle block: the single Bezier of all nodes cuts
// through the block, so the repair must split it until every piece is safe.
TEST(Smoother, UnsafeCurveIsSplitUntilSafe) {
  GridMap map(20, 20);
  for (int x = 5; x <= 8; ++x)
    for (int y = 2; y <= 7; ++y) map.set_blocked({x, y});
  const auto field = DistanceField::compute(map);
  // Around the block's left side and top: N N N N NE NE E E E SE SE S S S (no right angles).
  const std::vector<Vec2> p = moves({3.5, 1.5}, {2, 2, 2, 2, 2, 2, 1, 1, 0, 0, 0, 7, 7, 6, 6, 6, 6});
  const SmoothOptions opt;
  const auto raw = Bezier(p);
  double raw_min = 1e9;
  const ClearanceQuery cq(map, field);
  for (int j = 0; j <= 400; ++j) raw_min = std::min(raw_min, cq.point(raw.point(j / 400.0)));
  ASSERT_LT(raw_min, opt.robot_radius_m);  // the test's premise: the paper's single curve is unsafe
  const auto r = smooth_segmented_bezier(map, field, p, opt);
  ASSERT_NE(r.status, SmoothStatus::fallback_input) << r.message;
  check_result(map, field, p, opt, r, true, "around block");
  EXPECT_GT(r.repair_rounds, 0);
  EXPECT_GE(r.min_centre_distance_m, opt.robot_radius_m - 1e-9);
}

// A corner whose inner side holds the obstacle nearest to the corner node and
// to both legs. Under the strict reference any fillet comes closer than the input
// did there, so no safe smooth path exists and the input must come back
// unchanged. Under the default (whole legs, 0.2 m each) a small fillet is safe,
// but only below the turning radius: reported as a curvature failure.
TEST(Smoother, ImpossibleCornerFallsBackToTheInput) {
  GridMap map(6, 6);
  map.set_blocked({2, 2});
  const auto field = DistanceField::compute(map);
  const std::vector<Vec2> p{{4.5, 1.8}, {1.8, 1.8}, {1.8, 4.5}};
  SmoothOptions strict;
  strict.clearance_reference = ClearanceReference::stretch;
  const auto r = smooth_segmented_bezier(map, field, p, strict);
  EXPECT_EQ(r.status, SmoothStatus::fallback_input) << r.message;
  EXPECT_EQ(r.path, p);
  EXPECT_NE(r.message.find("fallback_input"), std::string::npos);
  check_result(map, field, p, strict, r, true, "impossible");
  const SmoothOptions legs;
  const auto l = smooth_segmented_bezier(map, field, p, legs);
  EXPECT_EQ(l.status, SmoothStatus::curvature_limited_failed) << l.message;
  EXPECT_GE(l.min_centre_distance_m, 0.2 - 1e-9);
  check_result(map, field, p, legs, l, true, "impossible, legs");
}

// A sharp (135 deg) turn on unit legs has no room for a 0.5 m fillet: reported.
TEST(Smoother, SharpTurnReportsCurvatureFailure) {
  GridMap map(10, 10);
  const auto field = DistanceField::compute(map);
  const std::vector<Vec2> p = moves({2.5, 2.5}, {0, 3, 0});  // E then NW then E
  const SmoothOptions opt;
  const auto r = smooth_segmented_bezier(map, field, p, opt);
  ASSERT_EQ(r.status, SmoothStatus::curvature_limited_failed) << r.message;
  EXPECT_NE(r.message.find("fillet"), std::string::npos);
  check_result(map, field, p, opt, r, true, "sharp");
}

TEST(Smoother, ReversalIsReportedNotHidden) {
  GridMap map(10, 10);
  const auto field = DistanceField::compute(map);
  const std::vector<Vec2> p{{1.5, 1.5}, {4.5, 1.5}, {2.5, 1.5}};
  const auto r = smooth_segmented_bezier(map, field, p, {});
  EXPECT_EQ(r.status, SmoothStatus::curvature_limited_failed);
  EXPECT_NE(r.message.find("revers"), std::string::npos);
  EXPECT_EQ(r.path.front(), p.front());
  EXPECT_EQ(r.path.back(), p.back());
  EXPECT_FALSE(std::isfinite(r.max_curvature));
}

namespace {
/// Smooths the paths of `kind` on `count` seeded random maps (sizes 16-26,
/// obstacle ratios 10-30 %) and checks every result.
void random_maps(PlannerKind kind, const SmoothOptions& opt, int count, const char* label) {
  {
    Counts c;
    double in_len = 0.0, out_len = 0.0;
    int seeds = 0;
    for (std::uint64_t seed = 1; seeds < count; ++seed) {
      ASSERT_LT(seed, 2000u) << "too few solvable random maps";
      RandomMapOptions mo;
      mo.width = 16 + static_cast<int>(seed % 3) * 5;
      mo.height = 16 + static_cast<int>((seed / 3) % 3) * 5;
      mo.obstacle_ratio = 0.10 + 0.05 * static_cast<double>(seed % 5);
      mo.seed = seed;
      const GridMap map = make_random_map(mo);
      Rng rng(seed * 7919u + 1u);
      const auto pair = pick_connected_pair(map, rng, 8);
      if (!pair) continue;
      const PlanResult plan = plan_path(map, pair->first, pair->second, default_options(kind));
      if (!plan.found) continue;
      ++seeds;
      const auto field = DistanceField::compute(map);
      const SmoothResult r = smooth_segmented_bezier(map, field, plan.path, opt);
      const std::string where = std::string(to_string(kind)) + " seed " + std::to_string(seed);
      check_result(map, field, plan.path, opt, r, seed % 10 == 0, where);
      if (::testing::Test::HasFatalFailure()) return;
      ++c.total;
      switch (r.status) {
        case SmoothStatus::ok: ++c.ok; break;
        case SmoothStatus::curvature_limited_failed: ++c.curvature_failed; break;
        case SmoothStatus::fallback_input: ++c.fallback; break;
        case SmoothStatus::trivial: ++c.trivial; break;
      }
      in_len += r.input_length_m;
      out_len += r.length_m;
    }
    std::cout << "[ smooth  ] " << label << " " << to_string(kind) << ": " << c.total << " paths, ok " << c.ok
              << ", curvature_limited_failed " << c.curvature_failed << ", fallback_input " << c.fallback
              << "; total length ratio " << out_len / in_len << "\n";
    EXPECT_EQ(c.total, count);
    // Fallback is the last resort, not the norm.
    EXPECT_LE(c.fallback, c.total / 20) << to_string(kind);
    EXPECT_LT(out_len, in_len) << to_string(kind);
  }
}
}  // namespace

// The property test: 200 seeded random maps for every planner (default options).
TEST(Smoother, RandomMapsTraditional) { random_maps(PlannerKind::traditional, {}, 200, "legs"); }
TEST(Smoother, RandomMapsImproved) { random_maps(PlannerKind::improved, {}, 200, "legs"); }
TEST(Smoother, RandomMapsDijkstra) { random_maps(PlannerKind::dijkstra, {}, 200, "legs"); }
TEST(Smoother, RandomMapsReference8) { random_maps(PlannerKind::reference8, {}, 200, "legs"); }

// The same contract under the stricter clearance reference and other options.
TEST(Smoother, RandomMapsStrictStretchReference) {
  SmoothOptions strict;
  strict.clearance_reference = ClearanceReference::stretch;
  for (PlannerKind k : {PlannerKind::traditional, PlannerKind::improved, PlannerKind::dijkstra, PlannerKind::reference8})
    random_maps(k, strict, 50, "stretch");
}

TEST(Smoother, RandomMapsOtherOptions) {
  SmoothOptions o;
  o.collinear_nodes = CollinearNodes::merge;
  o.straight_test = StraightTest::end_directions;
  o.robot_radius_m = 0.45;
  o.min_turning_radius_m = 0.4;
  o.fillet_radius_m = 0.7;
  o.sample_step_m = 0.1;
  for (PlannerKind k : {PlannerKind::traditional, PlannerKind::improved}) random_maps(k, o, 50, "other");
}

// Arbitrary (non-grid) polylines: random turns of any angle (sharp turns, near
// reversals), legs from 1 cm to 3 m, through obstacles or not. Nothing may crash
// or hang, and every invariant must hold whatever the status.
TEST(Smoother, ArbitraryPolylinesKeepTheContract) {
  Counts c;
  for (std::uint64_t seed = 1; seed <= 150; ++seed) {
    const GridMap map = make_random_map({.width = 20, .height = 20, .obstacle_ratio = 0.15, .seed = seed});
    const auto field = DistanceField::compute(map);
    Rng rng(seed);
    std::vector<Vec2> p{{rng.uniform(2, 18), rng.uniform(2, 18)}};
    double heading = rng.uniform(-3.14, 3.14);
    const int n = 2 + static_cast<int>(rng.uniform_int(0, 25));
    for (int i = 0; i < n; ++i) {
      heading += rng.bernoulli(0.3) ? rng.uniform(-3.1, 3.1) : rng.uniform(-0.8, 0.8);
      const double len = rng.bernoulli(0.2) ? rng.uniform(0.01, 0.2) : rng.uniform(0.3, 3.0);
      p.push_back(p.back() + Vec2{std::cos(heading), std::sin(heading)} * len);
    }
    SmoothOptions opt;
    opt.max_repair_iterations = 16;
    const SmoothResult r = smooth_segmented_bezier(map, field, p, opt);
    check_result(map, field, p, opt, r, false, "polyline seed " + std::to_string(seed));
    if (::testing::Test::HasFatalFailure()) return;
    ++c.total;
    c.ok += r.status == SmoothStatus::ok;
    c.curvature_failed += r.status == SmoothStatus::curvature_limited_failed;
    c.fallback += r.status == SmoothStatus::fallback_input;
  }
  std::cout << "[ smooth  ] arbitrary polylines: " << c.total << ", ok " << c.ok << ", curvature_limited_failed "
            << c.curvature_failed << ", fallback_input " << c.fallback << "\n";
}

// The fine-grid mode (vertex polygon, order cap, clearance push) under the same
// independent checks: planned grid paths on seeded 0.05 m maps with blocky
// obstacles, and arbitrary polylines over them. Every piece's requirement is
// recomputed from the input polyline, so the chord-to-input stretch mapping is
// checked too. NB: these grid paths are planned in the map itself, not in a
// configuration space, so they run half a cell from walls; a corner of such a
// path cannot be cut by any curve or output chord without coming closer than the
// input, so about half of them end fallback_input (the contract, not a defect;
// the ROS-map tests plan in the configuration space as the grid planner will).
TEST(Smoother, FineGridPathsAndPolylinesKeepTheContract) {
  Counts c;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    // 12 x 12 m at 0.05 m: a coarse random map upsampled 10x (obstacles 0.5 m squares).
    const GridMap coarse = make_random_map({.width = 24, .height = 24, .obstacle_ratio = 0.12, .seed = seed});
    GridMap map(240, 240, 0.05);
    for (int y = 0; y < 240; ++y)
      for (int x = 0; x < 240; ++x)
        if (coarse.blocked({x / 10, y / 10})) map.set_blocked({x, y});
    const auto field = DistanceField::compute(map);
    Rng rng(seed * 31u + 7u);
    std::vector<Vec2> input;
    if (seed % 2 == 0) {
      const auto pair = pick_connected_pair(map, rng, 80);
      if (!pair) continue;
      SearchOptions so = default_options(PlannerKind::traditional);
      so.corner_rule = CornerRule::need_both;
      so.heuristic = Heuristic::octile;
      const PlanResult plan = plan_path(map, pair->first, pair->second, so);
      if (!plan.found) continue;
      input = plan.path;
    } else {
      input.push_back({rng.uniform(1, 11), rng.uniform(1, 11)});
      double heading = rng.uniform(-3.14, 3.14);
      const int n = 2 + static_cast<int>(rng.uniform_int(0, 40));
      for (int i = 0; i < n; ++i) {
        heading += rng.bernoulli(0.3) ? rng.uniform(-3.1, 3.1) : rng.uniform(-0.5, 0.5);
        input.push_back(input.back() + Vec2{std::cos(heading), std::sin(heading)} * rng.uniform(0.02, 1.5));
      }
    }
    SmoothOptions opt;  // grid paths: the defaults; polylines: fewer rounds (as above)
    if (seed % 2 == 1) opt.max_repair_iterations = 16;
    const SmoothResult r = smooth_segmented_bezier(map, field, input, opt);
    EXPECT_TRUE(r.fine_grid);
    if (r.status != SmoothStatus::fallback_input && r.status != SmoothStatus::trivial) {
      EXPECT_TRUE(r.simplified);
      EXPECT_LE(r.max_order, opt.max_order);
    }
    check_result(map, field, input, opt, r, seed % 8 == 0, "fine seed " + std::to_string(seed));
    if (::testing::Test::HasFatalFailure()) return;
    ++c.total;
    c.ok += r.status == SmoothStatus::ok;
    c.curvature_failed += r.status == SmoothStatus::curvature_limited_failed;
    c.fallback += r.status == SmoothStatus::fallback_input;
  }
  std::cout << "[ smooth  ] fine-grid paths and polylines: " << c.total << ", ok " << c.ok
            << ", curvature_limited_failed " << c.curvature_failed << ", fallback_input " << c.fallback << "\n";
  EXPECT_GE(c.total, 30);
}

// Issue 23: the smoother's clearance figures follow the one convention
// (min_clearance_m beyond R, min_centre_distance_m from the centre) and are exact
// even where the whole path is farther than the checks' cap (R + 2 cells).
TEST(Smoother, ReportedClearanceIsExactBeyondTheRadiusAndPastTheCap) {
  GridMap map(200, 200, 0.05);
  map.set_blocked({190, 100});  // one obstacle square, [9.5, 9.55] x [5, 5.05]
  const DistanceField field = DistanceField::compute(map);
  const std::vector<Vec2> p{{1.025, 1.025}, {5.025, 1.025}, {5.025, 5.025}};
  SmoothOptions opt;
  opt.robot_radius_m = 0.3;
  const SmoothResult r = smooth_segmented_bezier(map, field, p, opt);
  ASSERT_EQ(r.status, SmoothStatus::ok) << r.message;
  const ClearanceQuery q(map, field, opt.outside);
  double exact = std::numeric_limits<double>::infinity(), input = exact;
  for (std::size_t i = 1; i < r.path.size(); ++i) exact = std::min(exact, q.segment(r.path[i - 1], r.path[i]));
  for (std::size_t i = 1; i < p.size(); ++i) input = std::min(input, q.segment(p[i - 1], p[i]));
  EXPECT_GT(exact, 4.0);  // far past the cap of 0.4 m
  EXPECT_DOUBLE_EQ(r.min_centre_distance_m, exact);
  EXPECT_DOUBLE_EQ(r.input_min_centre_distance_m, input);
  EXPECT_DOUBLE_EQ(r.robot_radius_m, 0.3);
  EXPECT_DOUBLE_EQ(r.min_clearance_m, exact - 0.3);
  // turning_points (count_turns) means the same on the L and on its smoothing: one
  // turn, where the vertex count counts every sample of the fillet.
  EXPECT_EQ(count_turns(p), 1);
  EXPECT_EQ(count_turns(r.path), 1);
  EXPECT_GT(turning_points(r.path), 5);
}

// Issue 23: a grid staircase corner (8-connected, two 45 deg turns) and its Bezier
// smoothing give similar turn counts, on the paper's 1 m cells.
TEST(Smoother, GridCornerAndItsSmoothingCountSimilarTurns) {
  GridMap map(12, 12, 1.0);
  const DistanceField field = DistanceField::compute(map);
  const std::vector<Vec2> p{{0.5, 0.5}, {1.5, 0.5}, {2.5, 0.5}, {3.5, 0.5}, {4.5, 1.5}, {5.5, 2.5},
                            {5.5, 3.5}, {5.5, 4.5}, {5.5, 5.5}, {5.5, 6.5}};
  const SmoothResult r = smooth_segmented_bezier(map, field, p, SmoothOptions{});
  ASSERT_NE(r.status, SmoothStatus::fallback_input) << r.message;
  const int grid = count_turns(p), smooth = count_turns(r.path);
  EXPECT_EQ(grid, 2);
  EXPECT_GE(smooth, 1);
  EXPECT_LE(std::abs(grid - smooth), 1) << smooth;
  EXPECT_GT(turning_points(r.path), 3 * smooth);  // the samples' vertex count is not a turn count
}
