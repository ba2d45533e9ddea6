#pragma once
/// Pure geometry of a polyline path: length, turns, discrete curvature,
/// smoothness, and arc-length resampling. No map is involved; the map-dependent
/// metrics (clearance, collisions) are in metrics/path_metrics.hpp.
///
/// Every definition here is stated exactly, with its formula and its source, in
/// docs/metrics.md. All functions validate their input: a non-finite coordinate
/// (NaN, +-inf) throws InvalidInput naming the vertex index; an empty path or a
/// single point is valid and yields the documented neutral values (0 length,
/// 0 turns, 0 curvature, 0 smoothness).
///
/// NB: "consecutive duplicates" are consecutive vertices closer than
/// `duplicate_tol_m` (default 1e-9 m). The angle-based metrics (turns, curvature,
/// tangent jump) first drop them, so a repeated vertex never hides or invents a turn.
#include <cstddef>
#include <span>
#include <vector>

#include "chargenav/core/geometry.hpp"

namespace chargenav {

/// Default tolerance below which two consecutive vertices are the same vertex.
inline constexpr double kDefaultDuplicateTolM = 1e-9;
/// Default turn threshold (rad) of turning_points(): anything above rounding noise.
inline constexpr double kDefaultTurnThresholdRad = 1e-6;

/// How the discrete curvature at an interior vertex is computed (docs/metrics.md, "max_curvature").
enum class CurvatureFormula {
  /// Menger curvature of the three consecutive (de-duplicated) vertices a, b, c:
  /// kappa = 4 * area(abc) / (|ab| |bc| |ca|) = 1 / circumradius. This is the
  /// circumscribed-circle curvature of Bench-MR's MaxCurvatureMetric::evMetric
  /// (Heiden et al. 2021), without its 0.3 m point skipping. Default.
  menger,
  /// Bench-MR's CurvatureMetric / MaxCurvatureMetric::evaluateMetric(x, y): both arms
  /// b->a and b->c are first rescaled to their mean length (|ba| + |bc|) / 2, then
  /// the Menger formula is applied. Equal to `menger` when the arms are equal.
  bench_mr_equal_arms,
};

/// Throws InvalidInput naming the first vertex with a non-finite coordinate.
/// `what` prefixes the message (e.g. "measure_path").
void validate_path(std::span<const Vec2> path, const char* what = "path");

/// Sum of segment lengths |p_{i+1} - p_i| (m). 0 for fewer than two vertices.
double path_length(std::span<const Vec2> path);

/// The path without consecutive duplicates: vertex i is dropped when it lies
/// within `tol_m` of the last kept vertex. Keeps the first vertex; when the last
/// vertex is a duplicate, the kept vertex is replaced by the true endpoint, so
/// the endpoints of the path are preserved exactly. A path whose vertices all lie
/// within `tol_m` of the first collapses to that first vertex.
std::vector<Vec2> remove_consecutive_duplicates(std::span<const Vec2> path,
                                                double tol_m = kDefaultDuplicateTolM);

/// Unsigned direction change (rad, in [0, pi]) at b between segment a->b and
/// b->c: atan2(|u x v|, u . v). 0 when either segment has zero length.
double turn_angle(Vec2 a, Vec2 b, Vec2 c) noexcept;

/// Number of interior vertices (corners) of the de-duplicated path whose turn_angle
/// exceeds `threshold_rad` (default 1e-6 rad). Collinear repeats (turn 0) and
/// zero-length segments never count; a reversal (turn pi) counts. NB: a densely
/// sampled curve turns at every sample; the `turning_points` metric is
/// count_turns(), which this equals on polylines whose turning vertices all turn
/// by at least its corner_rad (grid paths).
int turning_points(std::span<const Vec2> path, double threshold_rad = kDefaultTurnThresholdRad,
                   double duplicate_tol_m = kDefaultDuplicateTolM);

/// Default smallest turn (rad) that count_turns() counts: 10 degrees.
inline constexpr double kDefaultMinTurnRad = 10.0 * 3.14159265358979323846 / 180.0;
/// Default smallest turn (rad) of one vertex that count_turns() counts as a corner of
/// its own: 40 degrees (every 8-connected grid turn is >= 45 deg; a smoothed path's
/// samples turn by kappa * step, 11.5 deg at the fine-grid defaults).
inline constexpr double kDefaultCornerRad = 40.0 * 3.14159265358979323846 / 180.0;

/// The turns a robot following the path makes (the `turning_points` metric,
/// docs/metrics.md): meaningful on grid paths and on densely sampled smooth curves
/// alike. The interior vertices of the de-duplicated path whose direction change
/// exceeds `noise_rad` are grouped into runs of consecutive vertices turning the
/// same way (a vertex turning by at most noise_rad, or the other way, ends a run).
/// A run counts as many turns as it has corners (vertices turning by at least
/// `corner_rad`: the corners of a polyline); a run without a corner counts one
/// when its total turn is at least `min_turn_rad` (a curve's bend), else nothing
/// (gentle drift). So an L is 1 whether its corner is sharp or a sampled fillet, a
/// grid path counts each of its turning vertices, and a smooth S-bend is 2.
/// Throws InvalidInput for a negative or non-finite angle.
int count_turns(std::span<const Vec2> path, double min_turn_rad = kDefaultMinTurnRad,
                double corner_rad = kDefaultCornerRad, double noise_rad = kDefaultTurnThresholdRad,
                double duplicate_tol_m = kDefaultDuplicateTolM);

/// The largest turn_angle over the interior vertices of the de-duplicated path
/// (rad, in [0, pi]); for a densely sampled curve, its largest G1 break. 0 for
/// fewer than three distinct vertices.
double max_tangent_jump(std::span<const Vec2> path, double duplicate_tol_m = kDefaultDuplicateTolM);

/// Menger curvature (1/m) of three points: 4 * area / (|ab| |bc| |ca|)
/// = 2 |(b - a) x (c - a)| / (|ab| |bc| |ca|). 0 when two points coincide.
double menger_curvature(Vec2 a, Vec2 b, Vec2 c) noexcept;

/// Discrete curvature (1/m) at every interior vertex of the de-duplicated path
/// (size = distinct vertices - 2, or 0). A back-step (a == c within the duplicate
/// tolerance) has no defined circle; like Bench-MR it is skipped, reported as 0
/// (the cusp shows in max_tangent_jump = pi instead).
std::vector<double> vertex_curvatures(std::span<const Vec2> path,
                                      CurvatureFormula formula = CurvatureFormula::menger,
                                      double duplicate_tol_m = kDefaultDuplicateTolM);

/// max over vertex_curvatures (1/m); 0 for fewer than three distinct vertices.
double max_curvature(std::span<const Vec2> path, CurvatureFormula formula = CurvatureFormula::menger,
                     double duplicate_tol_m = kDefaultDuplicateTolM);

/// OMPL's ompl::geometric::PathGeometric::smoothness(), exactly: for every
/// interior vertex i with a = |p_{i-1} p_i|, b = |p_i p_{i+1}|, c = |p_{i-1} p_{i+1}|
/// and cos = (a^2 + b^2 - c^2) / (2ab), when -1 < cos < 1 (strictly):
///   s += (2 (pi - acos(cos)) / (a + b))^2      [units 1/m^2]
/// It is evaluated on the vertices *as given* (OMPL's behaviour, including its
/// quirks: a vertex next to a zero-length segment, and an exact reversal
/// (cos == 1), add nothing). measure_path() applies it to the de-duplicated path.
double ompl_smoothness(std::span<const Vec2> path);

/// Points along the path at arc lengths s_k = k * step (k = 0, 1, ...) while
/// s_k < L - 1e-9 * step, followed by the exact final vertex, so both endpoints
/// are always included and no two samples are closer than ~step apart except
/// possibly the last two. The point at s lies on the segment i with
/// cum_i <= s <= cum_{i+1}: p_i + (p_{i+1} - p_i) (s - cum_i) / len_i.
/// Empty path -> empty; a zero-length path -> its first vertex only.
/// Throws InvalidInput for a step that is not positive and finite, for a
/// non-finite vertex, or when more than 10^7 samples would be produced.
std::vector<Vec2> resample_by_arclength(std::span<const Vec2> path, double step);

}  // namespace chargenav
