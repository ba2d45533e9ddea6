#include "chargenav/smooth/bezier.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "chargenav/core/error.hpp"

namespace chargenav {

namespace {

constexpr int kStackOrder = 64;     // de Casteljau buffer size on the stack
constexpr int kHornerOrder = detail::kHornerMaxOrder;  // point(): Bernstein-Horner up to this order (O(n))
constexpr int kBernsteinOrder = 1000;  // the end-started recurrence is exact to this order

/// Binomial coefficients C(n, i) for n <= kHornerOrder (exact in double to n = 56,
/// relative error <= 1 ulp beyond).
struct BinomialTable {
  std::array<std::array<double, kHornerOrder + 1>, kHornerOrder + 1> c{};
  BinomialTable() {
    for (int n = 0; n <= kHornerOrder; ++n) {
      c[static_cast<std::size_t>(n)][0] = 1.0;
      for (int i = 1; i <= n; ++i)
        c[static_cast<std::size_t>(n)][static_cast<std::size_t>(i)] =
            c[static_cast<std::size_t>(n) - 1][static_cast<std::size_t>(i) - 1] +
            (i < n ? c[static_cast<std::size_t>(n) - 1][static_cast<std::size_t>(i)] : 0.0);
    }
  }
};
const BinomialTable& binomials() {
  static const BinomialTable t;
  return t;
}

// 8-point Gauss-Legendre nodes and weights on [-1, 1].
constexpr std::array<double, 8> kGlX = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                                        -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                                        0.7966664774136267,  0.9602898564975363};
constexpr std::array<double, 8> kGlW = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                                        0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                                        0.2223810344533745, 0.1012285362903763};

double clamp01(double t) noexcept { return t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t); }

Vec2 eval_points(std::span<const Vec2> p, double t) noexcept {
  if (p.empty()) return {};
  const int n = static_cast<int>(p.size()) - 1;
  if (n <= kHornerOrder) return detail::bernstein_horner(p, t);
  if (n > kBernsteinOrder) return detail::de_casteljau(p, t);
  return detail::bernstein_sum(p, t);
}

}  // namespace

double signed_curvature(Vec2 d1, Vec2 d2) noexcept {
  const double c = cross(d1, d2);
  const double s2 = dot(d1, d1);
  if (s2 == 0.0) return c < 0.0 ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
  const double s = std::sqrt(s2);
  return c / (s2 * s);
}

namespace detail {

Vec2 de_casteljau(std::span<const Vec2> p, double t) noexcept {
  if (p.empty()) return {};
  const std::size_t m = p.size();
  if (m == 1) return p[0];
  const double s = 1.0 - t;
  auto run = [&](Vec2* w) {
    std::copy(p.begin(), p.end(), w);
    // NB: each level is a convex combination of the previous one (t in [0, 1]),
    // so no intermediate value leaves the control points' hull.
    for (std::size_t level = m - 1; level > 0; --level)
      for (std::size_t i = 0; i < level; ++i) w[i] = w[i] * s + w[i + 1] * t;
    return w[0];
  };
  if (m <= kStackOrder + 1) {
    std::array<Vec2, kStackOrder + 1> buf;
    return run(buf.data());
  }
  std::vector<Vec2> buf(m);  // orders > 64 only: the allocation is negligible next to O(n^2) work
  return run(buf.data());
}

void bernstein_basis(int n, double t, std::span<double> out) noexcept {
  if (n < 0 || out.size() < static_cast<std::size_t>(n) + 1) return;
  const double s = 1.0 - t;
  if (n > kBernsteinOrder) {
    // The triangular recurrence b^{k+1}_i = s b^k_i + t b^k_{i-1}: O(n^2) but stable for any n.
    std::fill(out.begin(), out.begin() + n + 1, 0.0);
    out[0] = 1.0;
    for (int k = 1; k <= n; ++k) {
      for (int i = k; i > 0; --i) out[i] = s * out[i] + t * out[i - 1];
      out[0] *= s;
    }
    return;
  }
  if (t <= 0.5) {
    // b_0 = s^n >= 2^-1000 for n <= 1000: no underflow; ratio t/s <= 1.
    double b = std::pow(s, n);
    const double r = t / s;
    out[0] = b;
    for (int i = 0; i < n; ++i) {
      b *= r * static_cast<double>(n - i) / static_cast<double>(i + 1);
      out[i + 1] = b;
    }
  } else {
    double b = std::pow(t, n);
    const double r = s / t;
    out[n] = b;
    for (int i = n; i > 0; --i) {
      b *= r * static_cast<double>(i) / static_cast<double>(n - i + 1);
      out[i - 1] = b;
    }
  }
}

Vec2 bernstein_horner(std::span<const Vec2> p, double t) noexcept {
  if (p.empty()) return {};
  const int n = static_cast<int>(p.size()) - 1;
  if (n == 0) return p[0];
  if (n > kHornerOrder) return bernstein_sum(p, t);
  const auto& c = binomials().c[static_cast<std::size_t>(n)];
  const double s = 1.0 - t;
  const auto pt = [&](int i) { return p[static_cast<std::size_t>(i)]; };
  // NB: B(t) = s^n sum_i C(n,i) u^i P_i with u = t/s <= 1 for t <= 1/2 (and the
  // mirror image for t > 1/2), summed by Horner's rule in u. Every term is a
  // non-negative multiple of a control point, so the rounding error stays at
  // O(n eps) max|P_i| like the ratio recurrence (no cancellation); the power
  // s^n >= 2^-n cannot underflow for n <= kHornerMaxOrder.
  double scale = 1.0;
  Vec2 acc;
  if (t <= 0.5) {
    const double u = t / s;
    acc = pt(n) * c[static_cast<std::size_t>(n)];
    for (int i = n - 1; i >= 0; --i) acc = acc * u + pt(i) * c[static_cast<std::size_t>(i)];
    for (int i = 0; i < n; ++i) scale *= s;
  } else {
    const double u = s / t;
    acc = pt(0) * c[0];
    for (int i = 1; i <= n; ++i) acc = acc * u + pt(i) * c[static_cast<std::size_t>(i)];
    for (int i = 0; i < n; ++i) scale *= t;
  }
  return acc * scale;
}

Vec2 bernstein_sum(std::span<const Vec2> p, double t) noexcept {
  if (p.empty()) return {};
  const int n = static_cast<int>(p.size()) - 1;
  if (n == 0) return p[0];
  if (n > kBernsteinOrder) return de_casteljau(p, t);
  // 1/(i+1), so the recurrence below multiplies only (the hot loop of every
  // evaluation above order 12: a division per term would dominate it).
  static const std::array<double, kBernsteinOrder + 1> inv = [] {
    std::array<double, kBernsteinOrder + 1> a{};
    for (std::size_t i = 0; i < a.size(); ++i) a[i] = 1.0 / static_cast<double>(i + 1);
    return a;
  }();
  const double s = 1.0 - t;
  // Same recurrence as bernstein_basis, fused with the sum (no scratch array);
  // unrolled by two with two accumulators to halve the dependency chain.
  Vec2 acc0{}, acc1{};
  const auto pt = [&](int i) { return p[static_cast<std::size_t>(i)]; };
  if (t <= 0.5) {
    double b = std::pow(s, n);
    const double r = t / s;
    acc0 = pt(0) * b;
    int i = 0;
    for (; i + 1 < n; i += 2) {
      b *= r * static_cast<double>(n - i) * inv[static_cast<std::size_t>(i)];
      acc1 += pt(i + 1) * b;
      b *= r * static_cast<double>(n - i - 1) * inv[static_cast<std::size_t>(i) + 1];
      acc0 += pt(i + 2) * b;
    }
    if (i < n) {
      b *= r * static_cast<double>(n - i) * inv[static_cast<std::size_t>(i)];
      acc1 += pt(i + 1) * b;
    }
  } else {
    double b = std::pow(t, n);
    const double r = s / t;
    acc0 = pt(n) * b;
    int i = n;
    for (; i > 1; i -= 2) {
      b *= r * static_cast<double>(i) * inv[static_cast<std::size_t>(n - i)];
      acc1 += pt(i - 1) * b;
      b *= r * static_cast<double>(i - 1) * inv[static_cast<std::size_t>(n - i) + 1];
      acc0 += pt(i - 2) * b;
    }
    if (i > 0) {
      b *= r * static_cast<double>(i) * inv[static_cast<std::size_t>(n - i)];
      acc1 += pt(i - 1) * b;
    }
  }
  return acc0 + acc1;
}

}  // namespace detail

Bezier::Bezier(std::vector<Vec2> control_points) : ctrl_(std::move(control_points)) {
  if (ctrl_.empty()) throw InvalidInput("Bezier: at least one control point is required");
  for (std::size_t i = 0; i < ctrl_.size(); ++i)
    if (!std::isfinite(ctrl_[i].x) || !std::isfinite(ctrl_[i].y))
      throw InvalidInput("Bezier: control point " + std::to_string(i) + " is not finite");
  const int n = order();
  if (n >= 1) {
    d1_.resize(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i)
      d1_[static_cast<std::size_t>(i)] = (ctrl_[static_cast<std::size_t>(i) + 1] - ctrl_[static_cast<std::size_t>(i)]) * n;
  }
  if (n >= 2) {
    d2_.resize(static_cast<std::size_t>(n) - 1);
    for (int i = 0; i + 1 < n; ++i)
      d2_[static_cast<std::size_t>(i)] = (d1_[static_cast<std::size_t>(i) + 1] - d1_[static_cast<std::size_t>(i)]) * (n - 1);
  }
}

Vec2 Bezier::point(double t) const noexcept { return eval_points(ctrl_, clamp01(t)); }
Vec2 Bezier::derivative(double t) const noexcept { return eval_points(d1_, clamp01(t)); }
Vec2 Bezier::second_derivative(double t) const noexcept { return eval_points(d2_, clamp01(t)); }

CurvePoint Bezier::evaluate(double t) const noexcept {
  t = clamp01(t);
  return {eval_points(ctrl_, t), eval_points(d1_, t), eval_points(d2_, t)};
}

double Bezier::curvature(double t) const noexcept {
  t = clamp01(t);
  return signed_curvature(eval_points(d1_, t), eval_points(d2_, t));
}

Vec2 Bezier::tangent(double t) const noexcept {
  t = clamp01(t);
  Vec2 d = eval_points(d1_, t);
  double len = norm(d);
  if (len == 0.0) {
    d = eval_points(d2_, t);
    if (t >= 1.0) d = d * -1.0;  // approaching the end from the inside
    len = norm(d);
    if (len == 0.0) return {1.0, 0.0};
  }
  return d / len;
}

double Bezier::control_polygon_length() const noexcept {
  double l = 0.0;
  for (std::size_t i = 1; i < ctrl_.size(); ++i) l += distance(ctrl_[i - 1], ctrl_[i]);
  return l;
}

namespace {

double gl_speed(const std::vector<Vec2>& d1, double a, double b) noexcept {
  const double h = 0.5 * (b - a), m = 0.5 * (a + b);
  double sum = 0.0;
  for (std::size_t k = 0; k < kGlX.size(); ++k) {
    const Vec2 d = eval_points(d1, m + h * kGlX[k]);
    sum += kGlW[k] * std::sqrt(dot(d, d));  // not hypot: no overflow risk here, and 5x cheaper
  }
  return sum * h;
}

double adaptive_length(const std::vector<Vec2>& d1, double a, double b, double whole, double tol, int depth) {
  const double m = 0.5 * (a + b);
  const double left = gl_speed(d1, a, m), right = gl_speed(d1, m, b);
  if (depth <= 0 || std::abs(left + right - whole) <= tol) return left + right;
  return adaptive_length(d1, a, m, left, 0.5 * tol, depth - 1) + adaptive_length(d1, m, b, right, 0.5 * tol, depth - 1);
}

}  // namespace

double Bezier::arc_length(double t0, double t1, double rel_tol) const {
  t0 = clamp01(t0);
  t1 = clamp01(t1);
  if (t1 <= t0 || order() < 1) return 0.0;
  const double tol = std::max(rel_tol * control_polygon_length(), 1e-300);
  // NB: the speed is the root of a polynomial of degree 2(n-1); starting from
  // about one interval per order keeps each piece nearly polynomial of low degree.
  const int pieces = std::clamp(order(), 1, 256);
  double total = 0.0;
  const double h = (t1 - t0) / pieces;
  for (int k = 0; k < pieces; ++k) {
    const double a = t0 + h * k, b = (k + 1 == pieces) ? t1 : t0 + h * (k + 1);
    total += adaptive_length(d1_, a, b, gl_speed(d1_, a, b), tol / pieces, 30);
  }
  return total;
}

std::pair<Bezier, Bezier> Bezier::split(double t) const {
  t = clamp01(t);
  const std::size_t m = ctrl_.size();
  std::vector<Vec2> w = ctrl_, left(m), right(m);
  left[0] = w[0];
  right[m - 1] = w[m - 1];
  for (std::size_t level = 1; level < m; ++level) {
    for (std::size_t i = 0; i + level < m; ++i) w[i] = w[i] * (1.0 - t) + w[i + 1] * t;
    left[level] = w[0];
    right[m - 1 - level] = w[m - 1 - level];
  }
  return {Bezier(std::move(left)), Bezier(std::move(right))};
}

// ---------------------------------------------------------------------------

ArcLengthTable::ArcLengthTable(const Bezier& curve) : curve_(&curve) {
  const int k = std::max(16, 4 * std::max(curve.order(), 1));
  t_.resize(static_cast<std::size_t>(k) + 1);
  s_.resize(static_cast<std::size_t>(k) + 1);
  t_[0] = 0.0;
  s_[0] = 0.0;
  v_.resize(static_cast<std::size_t>(k) + 1);
  for (int i = 0; i <= k; ++i) {
    const Vec2 d = curve.derivative(static_cast<double>(i) / k);
    v_[static_cast<std::size_t>(i)] = std::sqrt(dot(d, d));
  }
  const double tol = std::max(1e-13 * curve.control_polygon_length(), 1e-300) / k;
  for (int i = 1; i <= k; ++i) {
    t_[static_cast<std::size_t>(i)] = (i == k) ? 1.0 : static_cast<double>(i) / k;
    const double a = t_[static_cast<std::size_t>(i) - 1], b = t_[static_cast<std::size_t>(i)];
    s_[static_cast<std::size_t>(i)] =
        s_[static_cast<std::size_t>(i) - 1] + adaptive_length(curve.hodograph1(), a, b, gl_speed(curve.hodograph1(), a, b), tol, 30);
  }
}

double ArcLengthTable::length_at(double t) const {
  t = clamp01(t);
  const auto it = std::upper_bound(t_.begin(), t_.end(), t);
  const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(it - t_.begin()), t_.size() - 1) - 1;
  if (t <= t_[i]) return s_[i];
  const double tol = std::max(1e-13 * total_length(), 1e-300);
  const auto& d1 = curve_->hodograph1();
  return s_[i] + adaptive_length(d1, t_[i], t, gl_speed(d1, t_[i], t), tol, 30);
}

double ArcLengthTable::parameter_at(double s) const {
  const double total = total_length();
  if (s <= 0.0 || total <= 0.0) return 0.0;
  if (s >= total) return 1.0;
  // 1. Locate the breakpoint interval holding s.
  const auto it = std::upper_bound(s_.begin(), s_.end(), s);
  std::size_t i = static_cast<std::size_t>(it - s_.begin());
  i = std::clamp<std::size_t>(i, 1, s_.size() - 1) - 1;
  double lo = t_[i], hi = t_[i + 1];
  const double s_lo = s_[i], s_hi = s_[i + 1];
  if (s_hi <= s_lo) return lo;
  // 2. Newton from the cubic Hermite interpolate of t(s) (slopes dt/ds = 1/speed at
  //    the breakpoints; linear where a speed vanishes), bracketed by [lo, hi]
  //    (bisection when a step leaves the bracket or the speed vanishes).
  const double ds = s_hi - s_lo, x = (s - s_lo) / ds;
  double t = lo + (hi - lo) * x;
  if (v_[i] > 0.0 && v_[i + 1] > 0.0) {
    const double m0 = ds / v_[i], m1 = ds / v_[i + 1];
    const double x2 = x * x, x3 = x2 * x;
    const double h = (2 * x3 - 3 * x2 + 1) * lo + (x3 - 2 * x2 + x) * m0 + (-2 * x3 + 3 * x2) * hi + (x3 - x2) * m1;
    if (h > lo && h < hi) t = h;
  }
  const auto& d1 = curve_->hodograph1();
  const double tol = 1e-11 * total;
  for (int iter = 0; iter < 60; ++iter) {
    const double f = s_lo + gl_speed(d1, t_[i], t) - s;  // s(t) - s (8-point GL on a 1/(4n)-wide piece)
    if (std::abs(f) <= tol) break;
    if (f > 0.0) hi = t; else lo = std::max(lo, t);
    const Vec2 dv = eval_points(d1, t);
    const double speed = std::sqrt(dot(dv, dv));
    double next = speed > 0.0 ? t - f / speed : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (hi - lo < 1e-16) break;
    t = next;
  }
  return t;
}

std::vector<double> ArcLengthTable::uniform_parameters(int segments) const {
  segments = std::max(segments, 1);
  std::vector<double> out(static_cast<std::size_t>(segments) + 1);
  const double total = total_length();
  for (int k = 0; k <= segments; ++k)
    out[static_cast<std::size_t>(k)] = (k == 0) ? 0.0 : (k == segments ? 1.0 : parameter_at(total * k / segments));
  return out;
}

std::vector<Vec2> sample_by_arc_length(const Bezier& curve, double max_step) {
  if (!(max_step > 0.0) || !std::isfinite(max_step))
    throw InvalidInput("sample_by_arc_length: max_step must be positive and finite, got " + std::to_string(max_step));
  const ArcLengthTable table(curve);
  const int segments = std::max(1, static_cast<int>(std::ceil(table.total_length() / max_step - 1e-12)));
  const std::vector<double> ts = table.uniform_parameters(segments);
  std::vector<Vec2> out;
  out.reserve(ts.size());
  for (double t : ts) out.push_back(curve.point(t));
  out.front() = curve.start();
  out.back() = curve.end();
  return out;
}

CurvatureMax max_abs_curvature(const Bezier& curve, int samples) {
  CurvatureMax best;
  if (curve.order() < 2) return best;
  samples = std::max(samples, 8);
  std::vector<double> k(static_cast<std::size_t>(samples) + 1);
  // NB: a cusp (B' = 0 between two samples) hides from pointwise |kappa| when the
  // control points are collinear (kappa = 0 on both sides). The tangent turning
  // between consecutive samples catches it: the arc between t_j and t_j+1 is at
  // most dt * max_i |Q_i| long (the hodograph's hull), so max |kappa| >=
  // dtheta_j / (dt * max_i |Q_i|), a true lower bound that flags every reversal.
  double dmax = 0.0;
  for (const Vec2& q : curve.hodograph1()) dmax = std::max(dmax, norm(q));
  const double dt = 1.0 / samples;
  Vec2 prev_d{};
  for (int j = 0; j <= samples; ++j) {
    const double t = static_cast<double>(j) / samples;
    const Vec2 d1 = curve.derivative(t);
    k[static_cast<std::size_t>(j)] = std::abs(signed_curvature(d1, curve.second_derivative(t)));
    if (j > 0 && dmax > 0.0) {
      const double turn = std::abs(std::atan2(cross(prev_d, d1), dot(prev_d, d1)));
      const double bound = turn / (dt * dmax);
      if (bound > best.value) best = {bound, t - 0.5 * dt};
    }
    prev_d = d1;
  }
  // 1. The sampled local maxima, largest first (at most 8 are refined).
  std::vector<std::pair<double, int>> peaks;
  for (int j = 0; j <= samples; ++j) {
    const double v = k[static_cast<std::size_t>(j)];
    const bool left_ok = j == 0 || v >= k[static_cast<std::size_t>(j) - 1];
    const bool right_ok = j == samples || v >= k[static_cast<std::size_t>(j) + 1];
    if (left_ok && right_ok) peaks.emplace_back(v, j);
  }
  std::sort(peaks.begin(), peaks.end(), [](auto a, auto b) { return a.first > b.first; });
  if (peaks.size() > 8) peaks.resize(8);
  for (auto [v, j] : peaks) {
    if (v > best.value) best = {v, static_cast<double>(j) / samples};
    if (!std::isfinite(v)) return {v, static_cast<double>(j) / samples};
    // 2. Golden-section search for the maximum of |kappa| on the neighbouring interval.
    double a = static_cast<double>(std::max(j - 1, 0)) / samples;
    double b = static_cast<double>(std::min(j + 1, samples)) / samples;
    constexpr double g = 0.6180339887498949;
    double x1 = b - g * (b - a), x2 = a + g * (b - a);
    double f1 = std::abs(curve.curvature(x1)), f2 = std::abs(curve.curvature(x2));
    for (int it = 0; it < 48 && b - a > 1e-13; ++it) {
      if (f1 > f2) { b = x2; x2 = x1; f2 = f1; x1 = b - g * (b - a); f1 = std::abs(curve.curvature(x1)); }
      else { a = x1; x1 = x2; f1 = f2; x2 = a + g * (b - a); f2 = std::abs(curve.curvature(x2)); }
    }
    const double tm = 0.5 * (a + b), fm = std::abs(curve.curvature(tm));
    if (fm > best.value) best = {fm, tm};
    if (f1 > best.value) best = {f1, x1};
    if (f2 > best.value) best = {f2, x2};
  }
  return best;
}

}  // namespace chargenav
