// Bezier primitives: evaluation, derivatives, curvature, arc length, sampling and
// the curvature limiter, each against an independent reference (closed forms,
// long double Bernstein sums, brute-force sampling).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "chargenav/core/error.hpp"
#include "chargenav/core/random.hpp"
#include "chargenav/smooth/bezier.hpp"
#include "chargenav/smooth/curvature_limit.hpp"

using namespace chargenav;

namespace {

std::vector<Vec2> random_polygon(Rng& rng, int n_plus_1, double scale = 10.0) {
  std::vector<Vec2> p;
  for (int i = 0; i < n_plus_1; ++i) p.push_back({rng.uniform(-scale, scale), rng.uniform(-scale, scale)});
  return p;
}

// Reference: the Bernstein sum in long double with binomials built by Pascal's rule.
struct LongVec {
  long double x = 0, y = 0;
};
LongVec bernstein_ref(const std::vector<Vec2>& p, long double t) {
  const int n = static_cast<int>(p.size()) - 1;
  std::vector<long double> c(static_cast<std::size_t>(n) + 1, 0.0L);
  c[0] = 1.0L;
  for (int k = 1; k <= n; ++k)
    for (int i = k; i > 0; --i) c[static_cast<std::size_t>(i)] += c[static_cast<std::size_t>(i) - 1];
  LongVec acc;
  for (int i = 0; i <= n; ++i) {
    const long double b = c[static_cast<std::size_t>(i)] * std::pow(t, static_cast<long double>(i)) *
                          std::pow(1.0L - t, static_cast<long double>(n - i));
    acc.x += b * p[static_cast<std::size_t>(i)].x;
    acc.y += b * p[static_cast<std::size_t>(i)].y;
  }
  return acc;
}
// Reference derivative: n sum (P_{i+1} - P_i) b_{n-1,i}(t), in long double.
LongVec derivative_ref(const std::vector<Vec2>& p, long double t) {
  const int n = static_cast<int>(p.size()) - 1;
  std::vector<Vec2> d;
  for (int i = 0; i < n; ++i) d.push_back((p[static_cast<std::size_t>(i) + 1] - p[static_cast<std::size_t>(i)]) * n);
  return bernstein_ref(d, t);
}

double brute_max_curvature(const Bezier& b, int samples) {
  double m = 0.0;
  for (int j = 0; j <= samples; ++j) m = std::max(m, std::abs(b.curvature(static_cast<double>(j) / samples)));
  return m;
}

}  // namespace

TEST(Bezier, RejectsBadControlPoints) {
  EXPECT_THROW(Bezier(std::vector<Vec2>{}), InvalidInput);
  EXPECT_THROW(Bezier(std::vector<Vec2>{{0, 0}, {NAN, 1}}), InvalidInput);
  EXPECT_THROW(sample_by_arc_length(Bezier({{0, 0}, {1, 0}}), 0.0), InvalidInput);
}

TEST(Bezier, EndpointsAndLinearCase) {
  const Bezier b({{1, 2}, {4, 6}});
  EXPECT_EQ(b.order(), 1);
  EXPECT_EQ(b.point(0.0), (Vec2{1, 2}));
  EXPECT_EQ(b.point(1.0), (Vec2{4, 6}));
  EXPECT_NEAR(b.arc_length(), 5.0, 1e-13);
  EXPECT_EQ(b.curvature(0.3), 0.0);
}

// Quadratic: B(t) = P0 + 2t(P1-P0) + t^2 (P0 - 2P1 + P2), differentiated by hand.
TEST(Bezier, QuadraticCurvatureMatchesClosedForm) {
  Rng rng(7);
  for (int rep = 0; rep < 50; ++rep) {
    const auto p = random_polygon(rng, 3);
    const Bezier b(p);
    const Vec2 a1 = (p[1] - p[0]) * 2.0, a2 = p[0] - p[1] * 2.0 + p[2];
    for (int j = 0; j <= 20; ++j) {
      const double t = j / 20.0;
      const Vec2 x = p[0] + a1 * t + a2 * (t * t);
      const Vec2 dx = a1 + a2 * (2.0 * t), ddx = a2 * 2.0;
      const double k = (dx.x * ddx.y - dx.y * ddx.x) / std::pow(dx.x * dx.x + dx.y * dx.y, 1.5);
      EXPECT_NEAR(b.point(t).x, x.x, 1e-12);
      EXPECT_NEAR(b.point(t).y, x.y, 1e-12);
      EXPECT_NEAR(b.curvature(t), k, 1e-10 * std::max(1.0, std::abs(k)));
    }
  }
}

// End curvature of any Bezier: kappa(0) = (n-1)/n cross(P1-P0, P2-P1)/|P1-P0|^3.
TEST(Bezier, EndCurvatureClosedFormAllOrders) {
  Rng rng(11);
  for (int n = 2; n <= 40; ++n) {
    const auto p = random_polygon(rng, n + 1);
    const Bezier b(p);
    const double nn = n;
    const double k0 = (nn - 1) / nn * cross(p[1] - p[0], p[2] - p[1]) / std::pow(norm(p[1] - p[0]), 3);
    const std::size_t e = p.size() - 1;
    const double k1 = (nn - 1) / nn * cross(p[e - 1] - p[e - 2], p[e] - p[e - 1]) / std::pow(norm(p[e] - p[e - 1]), 3);
    EXPECT_NEAR(b.curvature(0.0), k0, 1e-9 * std::max(1.0, std::abs(k0))) << "order " << n;
    EXPECT_NEAR(b.curvature(1.0), k1, 1e-9 * std::max(1.0, std::abs(k1))) << "order " << n;
  }
}

// The standard cubic approximation of a circular arc (k = 4/3 tan(theta/4)): its
// end curvature has the closed form 2/3 (1 - k cos..)...; here checked against the
// circle it approximates, with an error that must shrink like theta^2 or faster.
TEST(Bezier, CubicCircleArcCurvatureApproachesOneOverR) {
  const double R = 2.5;
  double prev_err = 1e9;
  for (double theta_deg : {90.0, 45.0, 20.0, 10.0}) {
    const double th = theta_deg * std::numbers::pi / 180.0, k = 4.0 / 3.0 * std::tan(th / 4.0);
    const Vec2 p0{R, 0}, p3{R * std::cos(th), R * std::sin(th)};
    const Vec2 p1 = p0 + Vec2{0, 1} * (k * R), p2 = p3 + Vec2{std::sin(th), -std::cos(th)} * (k * R);
    const Bezier b({p0, p1, p2, p3});
    double err = 0.0;
    for (int j = 0; j <= 100; ++j) {
      const double t = j / 100.0;
      err = std::max(err, std::abs(b.curvature(t) * R - 1.0));
      EXPECT_NEAR(norm(b.point(t)), R, 3e-4 * R);  // the classic radial error bound
    }
    EXPECT_LT(err, theta_deg == 90.0 ? 0.03 : prev_err / 3.0) << theta_deg;
    prev_err = err;
    // Closed form at t = 0 for this cubic: (2/3) * dist(P2, tangent line) / |P1 - P0|^2.
    const double h = std::abs(cross(Vec2{0, 1}, p2 - p0));
    EXPECT_NEAR(b.curvature(0.0), 2.0 / 3.0 * h / (k * R * k * R), 1e-12);
  }
}

TEST(Bezier, HighOrderEvaluationMatchesLongDoubleReference) {
  Rng rng(3);
  for (int n : {20, 50, 64, 65, 100, 200}) {
    const auto p = random_polygon(rng, n + 1, 100.0);
    const Bezier b(p);
    for (int j = 0; j <= 64; ++j) {
      const double t = j / 64.0;
      const LongVec r = bernstein_ref(p, t);
      const Vec2 dc = detail::de_casteljau(p, t), bs = detail::bernstein_sum(p, t), pt = b.point(t);
      const double tol = 1e-13 * 100.0 * std::max(1, n / 10);
      EXPECT_NEAR(dc.x, static_cast<double>(r.x), tol) << n << " " << t;
      EXPECT_NEAR(dc.y, static_cast<double>(r.y), tol) << n << " " << t;
      EXPECT_NEAR(bs.x, static_cast<double>(r.x), tol) << n << " " << t;
      EXPECT_NEAR(bs.y, static_cast<double>(r.y), tol) << n << " " << t;
      EXPECT_NEAR(pt.x, static_cast<double>(r.x), tol);
      const LongVec dr = derivative_ref(p, t);
      const Vec2 d = b.derivative(t);
      const double dtol = tol * n * 4;
      EXPECT_NEAR(d.x, static_cast<double>(dr.x), dtol) << n << " " << t;
      EXPECT_NEAR(d.y, static_cast<double>(dr.y), dtol) << n << " " << t;
    }
  }
}

// The Horner form used for capped orders (<= 64) against the long double reference.
TEST(Bezier, HornerEvaluationMatchesLongDoubleReference) {
  Rng rng(11);
  for (int n = 1; n <= detail::kHornerMaxOrder; ++n) {
    const auto p = random_polygon(rng, n + 1, 100.0);
    double worst = 0.0;
    for (int j = 0; j <= 200; ++j) {
      const double t = j / 200.0;
      const LongVec r = bernstein_ref(p, t);
      const Vec2 h = detail::bernstein_horner(p, t);
      worst = std::max({worst, std::abs(h.x - static_cast<double>(r.x)), std::abs(h.y - static_cast<double>(r.y))});
    }
    // O(n eps) of the control points' size (100 m).
    EXPECT_LE(worst, 4e-16 * 100.0 * (n + 1)) << "order " << n;
  }
  // Exact at the ends and for a single point.
  const std::vector<Vec2> q{{1, 2}, {3, -1}, {5, 7}};
  EXPECT_EQ(detail::bernstein_horner(q, 0.0), q.front());
  EXPECT_EQ(detail::bernstein_horner(q, 1.0), q.back());
  EXPECT_EQ(detail::bernstein_horner(std::vector<Vec2>{{4, 4}}, 0.3), (Vec2{4, 4}));
}

TEST(Bezier, BernsteinBasisIsAPartitionOfUnity) {
  for (int n : {0, 1, 5, 50, 999, 1500}) {
    std::vector<double> b(static_cast<std::size_t>(n) + 1);
    for (double t : {0.0, 1e-9, 0.3, 0.5, 0.77, 1.0}) {
      detail::bernstein_basis(n, t, b);
      double sum = 0.0;
      for (double v : b) {
        EXPECT_GE(v, 0.0);
        sum += v;
      }
      EXPECT_NEAR(sum, 1.0, 1e-12 * std::max(1, n)) << n << " " << t;
    }
  }
}

TEST(Bezier, DerivativesMatchFiniteDifferences) {
  Rng rng(5);
  for (int n : {2, 3, 7, 30}) {
    const Bezier b(random_polygon(rng, n + 1));
    for (double t : {0.1, 0.5, 0.9}) {
      const double h = 1e-5;
      const Vec2 fd1 = (b.point(t + h) - b.point(t - h)) / (2 * h);
      const Vec2 fd2 = (b.derivative(t + h) - b.derivative(t - h)) / (2 * h);
      EXPECT_NEAR(b.derivative(t).x, fd1.x, 1e-5 * std::max(1.0, norm(fd1)));
      EXPECT_NEAR(b.derivative(t).y, fd1.y, 1e-5 * std::max(1.0, norm(fd1)));
      EXPECT_NEAR(b.second_derivative(t).x, fd2.x, 1e-4 * std::max(1.0, norm(fd2)));
      EXPECT_NEAR(b.second_derivative(t).y, fd2.y, 1e-4 * std::max(1.0, norm(fd2)));
    }
  }
}

// y = x^2 on [0, 1] is the quadratic (0,0), (0.5,0), (1,1); its length is
// sqrt(5)/2 + asinh(2)/4.
TEST(Bezier, ArcLengthOfParabolaMatchesClosedForm) {
  const Bezier b({{0, 0}, {0.5, 0}, {1, 1}});
  const double exact = std::sqrt(5.0) / 2.0 + std::asinh(2.0) / 4.0;
  EXPECT_NEAR(b.arc_length(), exact, 1e-12);
  // Partial: integral of sqrt(1+4x^2) from 0 to 0.5.
  const double half = 0.5 / 2.0 * std::sqrt(2.0) + std::asinh(1.0) / 4.0;
  EXPECT_NEAR(b.arc_length(0.0, 0.5), half, 1e-12);
  const ArcLengthTable table(b);
  EXPECT_NEAR(table.total_length(), exact, 1e-12);
  EXPECT_NEAR(table.length_at(0.5), half, 1e-12);
  EXPECT_NEAR(table.parameter_at(half), 0.5, 1e-10);
}

TEST(Bezier, ArcLengthMatchesFinePolylineAndIsBelowControlPolygon) {
  Rng rng(9);
  for (int n : {3, 10, 40}) {
    const Bezier b(random_polygon(rng, n + 1));
    // Richardson-extrapolated polyline length (error O(h^2) -> O(h^4)).
    auto poly = [&](int m) {
      double l = 0.0;
      Vec2 prev = b.point(0.0);
      for (int j = 1; j <= m; ++j) {
        const Vec2 q = b.point(static_cast<double>(j) / m);
        l += distance(prev, q);
        prev = q;
      }
      return l;
    };
    const double l1 = poly(20000), l2 = poly(40000), extrap = (4.0 * l2 - l1) / 3.0;
    EXPECT_NEAR(b.arc_length(), extrap, 1e-7 * extrap) << n;
    EXPECT_LE(b.arc_length(), b.control_polygon_length() + 1e-12);
  }
}

TEST(Bezier, ArcLengthSamplingIsUniform) {
  Rng rng(13);
  for (int n : {2, 5, 25, 80}) {
    const Bezier b(random_polygon(rng, n + 1));
    const ArcLengthTable table(b);
    const int segs = 200;
    const auto ts = table.uniform_parameters(segs);
    ASSERT_EQ(ts.size(), 201u);
    const double ds = table.total_length() / segs;
    for (int k = 0; k < segs; ++k) {
      EXPECT_LT(ts[static_cast<std::size_t>(k)], ts[static_cast<std::size_t>(k) + 1]);
      EXPECT_NEAR(b.arc_length(ts[static_cast<std::size_t>(k)], ts[static_cast<std::size_t>(k) + 1]), ds, 1e-8 * ds) << n << " " << k;
    }
    const auto pts = sample_by_arc_length(b, 0.1);
    EXPECT_EQ(pts.front(), b.start());
    EXPECT_EQ(pts.back(), b.end());
    for (std::size_t k = 1; k < pts.size(); ++k) EXPECT_LE(distance(pts[k - 1], pts[k]), 0.1 + 1e-9);
  }
}

TEST(Bezier, SplitReproducesTheCurve) {
  Rng rng(17);
  const Bezier b(random_polygon(rng, 12));
  const auto [l, r] = b.split(0.3);
  for (int j = 0; j <= 10; ++j) {
    const double u = j / 10.0;
    EXPECT_NEAR(distance(l.point(u), b.point(0.3 * u)), 0.0, 1e-10);
    EXPECT_NEAR(distance(r.point(u), b.point(0.3 + 0.7 * u)), 0.0, 1e-10);
  }
}

TEST(Bezier, MaxCurvatureAgreesWithBruteForce) {
  Rng rng(19);
  for (int rep = 0; rep < 40; ++rep) {
    const int n = 2 + static_cast<int>(rng.uniform_int(0, 20));
    const Bezier b(random_polygon(rng, n + 1));
    const CurvatureMax m = max_abs_curvature(b, verification_samples(n));
    const double brute = brute_max_curvature(b, 50000);
    EXPECT_GE(m.value, brute * (1 - 1e-6)) << n;  // never misses the peak
    EXPECT_NEAR(std::abs(b.curvature(m.t)), m.value, 1e-9 * m.value);
  }
}

TEST(CurvatureLimit, BringsCurvesUnderTheLimitKeepingEndsAndTangents) {
  Rng rng(23);
  int ok = 0, total = 0;
  for (int rep = 0; rep < 60; ++rep) {
    const int n = 3 + static_cast<int>(rng.uniform_int(0, 12));
    // Grid-like control polygons: unit / diagonal legs with 45 deg turns.
    std::vector<Vec2> p{{0, 0}};
    int dir = static_cast<int>(rng.uniform_int(0, 7));
    for (int i = 0; i < n; ++i) {
      dir = (dir + static_cast<int>(rng.uniform_int(-1, 1)) + 8) % 8;
      const double a = dir * std::numbers::pi / 4.0;
      p.push_back(p.back() + Vec2{std::round(std::cos(a)), std::round(std::sin(a))});
    }
    p.front() = p.front() + (p[1] - p[0]) * 0.5;  // a trimmed end leg, as at a fillet
    const double kmax = 2.0;
    const Bezier before(p);
    if (max_abs_curvature(before, verification_samples(n)).value <= kmax) continue;
    ++total;
    std::vector<Vec2> q = p;
    const CurvatureLimitResult r = limit_curvature(q, {.kappa_max = kmax});
    EXPECT_EQ(q.front(), p.front());
    EXPECT_EQ(q.back(), p.back());
    // End tangent directions unchanged (G1 joins are preserved).
    const auto dir_of = [](Vec2 v) { return v / norm(v); };
    EXPECT_NEAR(cross(dir_of(q[1] - q[0]), dir_of(p[1] - p[0])), 0.0, 1e-12);
    EXPECT_GT(dot(q[1] - q[0], p[1] - p[0]), 0.0);
    const std::size_t e = p.size() - 1;
    EXPECT_NEAR(cross(dir_of(q[e] - q[e - 1]), dir_of(p[e] - p[e - 1])), 0.0, 1e-12);
    EXPECT_GT(dot(q[e] - q[e - 1], p[e] - p[e - 1]), 0.0);
    const double brute = brute_max_curvature(Bezier(q), 40000);
    if (r.ok) {
      ++ok;
      EXPECT_LE(brute, kmax * (1 + 1e-9));
    } else {
      EXPECT_GT(r.max_curvature, kmax);
    }
    EXPECT_NEAR(r.max_curvature, std::max(brute, r.max_curvature), 1e-6 * r.max_curvature);
  }
  EXPECT_GT(total, 10);
  // The limiter is a local descent; it must succeed on most grid-like polygons.
  EXPECT_GE(ok, total * 8 / 10) << ok << " of " << total;
}

TEST(CurvatureLimit, QuadraticCannotMoveAndSaysSo) {
  std::vector<Vec2> p{{0, 0}, {0.1, 0}, {0.1, 0.1}};
  const auto r = limit_curvature(p, {.kappa_max = 2.0});
  EXPECT_FALSE(r.ok);
  EXPECT_GT(r.max_curvature, 2.0);
  EXPECT_THROW(limit_curvature(p, {.kappa_max = 0.0}), InvalidInput);
}
