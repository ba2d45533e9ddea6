#pragma once
/// Bezier curves of any order (SPEC section 2, paper section 2.3, Eq. 9):
/// `B(t) = sum_{i=0..n} C(n,i) (1-t)^(n-i) t^i P_i`, t in [0, 1].
///
/// The smoother builds one Bezier per curved path segment, whose order is the
/// segment's node count - 1 ("dynamic order"), so orders of 50 and more occur.
/// Everything here is numerically stable at such orders:
/// - evaluation, O(n) per point: up to order 64 the Bernstein form summed by
///   Horner's rule in u = t/(1-t) (or (1-t)/t for t > 1/2, so u <= 1) with
///   tabulated binomials; above, the Bernstein sum with the basis computed by a
///   ratio recurrence started at the end nearer to t (every basis value stays in
///   [0, 1], no binomial ever overflows), up to order 1000; de Casteljau
///   (O(n^2), convex combinations only) beyond. All keep the error at O(n eps)
///   times the control points' size (tested against a long double reference at
///   orders 1 to 200). The smoother caps the order on fine grids (max_order,
///   default 12), so its inner loops run the Horner form.
/// - derivatives through the hodographs (the derivative curves' control points,
///   computed once per curve), never by finite differences;
/// - arc length by adaptive 8-point Gauss-Legendre quadrature of |B'(t)|;
/// - sampling uniform in arc length by Newton's method on s(t) with bisection
///   as a safeguard.
#include <span>
#include <utility>
#include <vector>

#include "chargenav/core/geometry.hpp"

namespace chargenav {

/// Position and first two derivatives (with respect to the curve parameter).
struct CurvePoint {
  Vec2 p;
  Vec2 d1;
  Vec2 d2;
};

/// Signed curvature cross(d1, d2) / |d1|^3 (1/m, positive = turning left).
/// NB: at a cusp (d1 = 0) it returns +-infinity (the sign of cross, + if both
/// vanish), so a curvature limit check can never pass over a cusp.
double signed_curvature(Vec2 d1, Vec2 d2) noexcept;

class Bezier {
 public:
  Bezier() = default;
  /// Throws InvalidInput when `control_points` is empty or holds a non-finite value.
  explicit Bezier(std::vector<Vec2> control_points);

  /// n, the curve's order (degree): control point count - 1.
  int order() const noexcept { return static_cast<int>(ctrl_.size()) - 1; }
  std::span<const Vec2> control_points() const noexcept { return ctrl_; }
  Vec2 start() const noexcept { return ctrl_.front(); }
  Vec2 end() const noexcept { return ctrl_.back(); }

  /// B(t). t outside [0, 1] is clamped.
  Vec2 point(double t) const noexcept;
  /// B'(t) (the first hodograph); zero for order 0.
  Vec2 derivative(double t) const noexcept;
  /// B''(t) (the second hodograph); zero for order < 2.
  Vec2 second_derivative(double t) const noexcept;
  CurvePoint evaluate(double t) const noexcept;
  /// Signed curvature kappa(t) = cross(B', B'') / |B'|^3.
  double curvature(double t) const noexcept;
  /// Unit tangent B'/|B'|; at a cusp the direction of B'' (the limit of the tangent).
  Vec2 tangent(double t) const noexcept;

  /// The first hodograph as a Bezier of order n-1 (control points n (P_{i+1} - P_i)).
  const std::vector<Vec2>& hodograph1() const noexcept { return d1_; }
  /// The second hodograph, order n-2 (control points (n-1) (Q_{i+1} - Q_i)).
  const std::vector<Vec2>& hodograph2() const noexcept { return d2_; }

  /// Arc length over [t0, t1] (0 <= t0 <= t1 <= 1), adaptive Gauss-Legendre with
  /// an absolute error target of `rel_tol` times the control polygon's length.
  double arc_length(double t0 = 0.0, double t1 = 1.0, double rel_tol = 1e-12) const;
  /// The de Casteljau subdivision at t: two Beziers of the same order.
  std::pair<Bezier, Bezier> split(double t) const;
  /// Length of the control polygon (an upper bound of the arc length).
  double control_polygon_length() const noexcept;

 private:
  std::vector<Vec2> ctrl_;
  std::vector<Vec2> d1_;
  std::vector<Vec2> d2_;
};

/// The inverse of the arc-length function s(t) of one Bezier: a table of s at
/// breakpoints (uniform in t, 4 per order, at least 16) refined by Newton's
/// method on each query. Build once per curve, query many times.
class ArcLengthTable {
 public:
  explicit ArcLengthTable(const Bezier& curve);
  double total_length() const noexcept { return s_.back(); }
  /// s(t), accurate to about 1e-12 relative.
  double length_at(double t) const;
  /// The t with s(t) = s (s clamped to [0, total]); |s(t) - s| <= 1e-10 * total.
  double parameter_at(double s) const;
  /// `segments` + 1 parameters with s(t_k) = k * total / segments (t_0 = 0, t_last = 1).
  std::vector<double> uniform_parameters(int segments) const;

 private:
  const Bezier* curve_;
  std::vector<double> t_;
  std::vector<double> s_;
  std::vector<double> v_;  // speed |B'| at each breakpoint
};

/// Points along the curve uniform in arc length, consecutive points at most
/// `max_step` apart along the curve (the count is rounded up so the spacing is
/// equal); the first and last points are exactly P_0 and P_n. Throws InvalidInput
/// unless max_step is positive and finite.
std::vector<Vec2> sample_by_arc_length(const Bezier& curve, double max_step);

/// The largest |kappa(t)| of a curve: `samples` + 1 uniform parameters, then each
/// sampled local maximum among the largest refined by golden-section search.
/// A cusp (B' = 0, e.g. a reversal on collinear control points, where kappa is 0
/// on both sides) is caught by the tangent turning between samples and reported
/// as a large value (a proven lower bound of the true maximum).
struct CurvatureMax {
  double value = 0.0;  ///< max |kappa| (1/m); +infinity at a cusp
  double t = 0.0;      ///< where it occurs
};
CurvatureMax max_abs_curvature(const Bezier& curve, int samples);

namespace detail {
/// de Casteljau evaluation of the Bezier with control points `p` (any size >= 1).
Vec2 de_casteljau(std::span<const Vec2> p, double t) noexcept;
/// Bernstein-sum evaluation (O(n)); valid for order <= 1000 (see bezier.hpp).
Vec2 bernstein_sum(std::span<const Vec2> p, double t) noexcept;
/// The highest order evaluated by bernstein_horner (above it falls back to bernstein_sum).
inline constexpr int kHornerMaxOrder = 64;
/// Bernstein form by Horner's rule (O(n), no allocation, no pow); order <= kHornerMaxOrder.
Vec2 bernstein_horner(std::span<const Vec2> p, double t) noexcept;
/// The Bernstein basis values b_{n,i}(t), i = 0..n, into `out` (size n + 1).
void bernstein_basis(int n, double t, std::span<double> out) noexcept;
}  // namespace detail

}  // namespace chargenav
