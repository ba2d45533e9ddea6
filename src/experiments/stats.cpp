/// Statistics of the experiments (include/chargenav/experiments/stats.hpp).
#include "chargenav/experiments/stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "chargenav/core/error.hpp"
#include "chargenav/core/options.hpp"
#include "chargenav/core/format.hpp"

namespace chargenav {

namespace detail {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

/// Stirling-series remainder S(x) of ln Gamma(x) = (x - 1/2) ln x - x + ln(2 pi)/2 + S(x),
/// four terms; for x >= 30 the truncation error is below 1e-16.
double stirling_tail(double x) noexcept {
  const double r = 1.0 / x;
  const double r2 = r * r;
  return r * (1.0 / 12.0 - r2 * (1.0 / 360.0 - r2 * (1.0 / 1260.0 - r2 / 1680.0)));
}

/// ln B(a, b) = ln Gamma(a) + ln Gamma(b) - ln Gamma(a + b), computed without the
/// cancellation of two huge ln Gamma values when one argument is large (the t
/// distribution's a = dof/2 with b = 1/2): for big = max(a, b) >= 30,
/// ln Gamma(big) - ln Gamma(big + small)
///   = -small ln big - (big + small - 1/2) log1p(small / big) + small + S(big) - S(big + small).
double log_beta(double a, double b) noexcept {
  const double big = std::max(a, b);
  const double small = std::min(a, b);
  if (big < 30.0) return log_gamma(a) + log_gamma(b) - log_gamma(a + b);
  const double diff = -small * std::log(big) - (big + small - 0.5) * std::log1p(small / big) + small +
                      stirling_tail(big) - stirling_tail(big + small);
  return log_gamma(small) + diff;
}

/// The continued fraction of I_x(a, b) (Numerical Recipes 3rd ed., Beta::betacf),
/// evaluated with the modified Lentz method. Converges fast for x < (a+1)/(a+b+2).
double beta_continued_fraction(double a, double b, double x) noexcept {
  constexpr double kEps = 1e-16;
  constexpr double kTiny = 1e-300;
  constexpr int kMaxIter = 100000;  // ~sqrt(max(a, b)) iterations are needed
  const double qab = a + b;
  const double qap = a + 1.0;
  const double qam = a - 1.0;
  double c = 1.0;
  double d = 1.0 - qab * x / qap;
  if (std::fabs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= kMaxIter; ++m) {
    const double md = m;
    const double m2 = 2.0 * md;
    // 1. The even step.
    double aa = md * (b - md) * x / ((qam + m2) * (a + m2));
    d = 1.0 + aa * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    h *= d * c;
    // 2. The odd step.
    aa = -(a + md) * (qab + md) * x / ((a + m2) * (qap + m2));
    d = 1.0 + aa * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::fabs(del - 1.0) < kEps) break;
  }
  return h;
}

/// I_x(a, b) given both x and y = 1 - x (each accurate on its own, so neither tail
/// loses digits to 1 - x).
double incomplete_beta_xy(double a, double b, double x, double y) noexcept {
  if (x <= 0.0) return 0.0;
  if (y <= 0.0) return 1.0;
  const double ln_x = x < 0.5 ? std::log(x) : std::log1p(-y);
  const double ln_y = y < 0.5 ? std::log(y) : std::log1p(-x);
  const double front = std::exp(a * ln_x + b * ln_y - log_beta(a, b));
  if (x < (a + 1.0) / (a + b + 2.0)) return front * beta_continued_fraction(a, b, x) / a;
  return 1.0 - front * beta_continued_fraction(b, a, y) / b;
}

/// Upper tail P(T > t) of Student's t for t >= 0: I_{v/(v+t^2)}(v/2, 1/2) / 2.
double student_t_upper_tail(double t, double dof) noexcept {
  double x = 0.0;
  double y = 0.0;
  if (t > 1e150) {  // t^2 would overflow
    x = dof / t / t;
    y = 1.0;
  } else {
    const double t2 = t * t;
    x = dof / (dof + t2);
    y = t2 / (dof + t2);
  }
  return 0.5 * incomplete_beta_xy(0.5 * dof, 0.5, x, y);
}

/// Cornish-Fisher expansion of t_{p, v} around z = Phi^-1(p) (Abramowitz & Stegun 26.7.5).
double cornish_fisher_t(double z, double dof) noexcept {
  const double z2 = z * z;
  const double z3 = z2 * z, z5 = z3 * z2, z7 = z5 * z2, z9 = z7 * z2;
  const double g1 = (z3 + z) / 4.0;
  const double g2 = (5.0 * z5 + 16.0 * z3 + 3.0 * z) / 96.0;
  const double g3 = (3.0 * z7 + 19.0 * z5 + 17.0 * z3 - 15.0 * z) / 384.0;
  const double g4 = (79.0 * z9 + 776.0 * z7 + 1482.0 * z5 - 1920.0 * z3 - 945.0 * z) / 92160.0;
  const double r = 1.0 / dof;
  return z + r * (g1 + r * (g2 + r * (g3 + r * g4)));
}

}  // namespace
}  // namespace detail

double log_gamma(double x) noexcept {
  if (!(x > 0.0)) return detail::kNaN;
  if (x == detail::kInf) return detail::kInf;
  if (x < 0.5) {
    // Reflection: Gamma(x) Gamma(1 - x) = pi / sin(pi x).
    return std::log(std::numbers::pi / std::fabs(std::sin(std::numbers::pi * x))) - log_gamma(1.0 - x);
  }
  static constexpr double kC[9] = {0.99999999999980993,     676.5203681218851,     -1259.1392167224028,
                                   771.32342877765313,      -176.61502916214059,   12.507343278686905,
                                   -0.13857109526572012,    9.9843695780195716e-6, 1.5056327351493116e-7};
  const double xm = x - 1.0;
  double a = kC[0];
  for (int i = 1; i < 9; ++i) a += kC[i] / (xm + i);
  const double t = xm + 7.5;
  return 0.5 * std::log(2.0 * std::numbers::pi) + (xm + 0.5) * std::log(t) - t + std::log(a);
}

double incomplete_beta(double a, double b, double x) noexcept {
  if (!(a > 0.0) || !(b > 0.0) || !(x >= 0.0 && x <= 1.0) || std::isinf(a) || std::isinf(b)) {
    return detail::kNaN;
  }
  return detail::incomplete_beta_xy(a, b, x, 1.0 - x);
}

double normal_cdf(double z) noexcept { return 0.5 * std::erfc(-z / std::numbers::sqrt2); }

double normal_quantile(double p) noexcept {
  if (!(p >= 0.0 && p <= 1.0)) return detail::kNaN;
  if (p == 0.0) return -detail::kInf;
  if (p == 1.0) return detail::kInf;
  // 1. Acklam's rational approximation (relative error < 1.15e-9).
  static constexpr double a[6] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                                  1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[5] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                                  6.680131188771972e+01,  -1.328068155288572e+01};
  static constexpr double c[6] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                                  -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[4] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                                  3.754408661907416e+00};
  constexpr double kLow = 0.02425;
  double x = 0.0;
  if (p < kLow) {
    const double q = std::sqrt(-2.0 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  } else if (p <= 1.0 - kLow) {
    const double q = p - 0.5;
    const double r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  } else {
    const double q = std::sqrt(-2.0 * std::log1p(-p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  }
  // 2. One Halley step on the exact CDF. In the upper region the error is taken
  // on the upper tail, so p close to 1 does not lose digits.
  const double e = p > 0.5 ? (1.0 - p) - 0.5 * std::erfc(x / std::numbers::sqrt2)
                           : 0.5 * std::erfc(-x / std::numbers::sqrt2) - p;
  // NB: both forms of e are Phi(x) - p.
  const double u = e * std::sqrt(2.0 * std::numbers::pi) * std::exp(0.5 * x * x);
  return x - u / (1.0 + 0.5 * x * u);
}

double student_t_pdf(double t, double dof) noexcept {
  if (!(dof > 0.0) || std::isnan(t)) return detail::kNaN;
  if (std::isinf(dof)) return std::exp(-0.5 * t * t) / std::sqrt(2.0 * std::numbers::pi);
  const double ln = -0.5 * std::log(dof) - detail::log_beta(0.5 * dof, 0.5) -
                    0.5 * (dof + 1.0) * std::log1p(t * t / dof);
  return std::exp(ln);
}

double student_t_cdf(double t, double dof) noexcept {
  if (!(dof > 0.0) || std::isnan(t)) return detail::kNaN;
  if (std::isinf(dof)) return normal_cdf(t);
  if (std::isinf(t)) return t > 0 ? 1.0 : 0.0;
  const double tail = detail::student_t_upper_tail(std::fabs(t), dof);
  return t >= 0.0 ? 1.0 - tail : tail;
}

double student_t_quantile(double p, double dof) noexcept {
  if (!(p >= 0.0 && p <= 1.0) || !(dof > 0.0)) return detail::kNaN;
  if (p == 0.0) return -detail::kInf;
  if (p == 1.0) return detail::kInf;
  if (p == 0.5) return 0.0;
  const bool upper = p > 0.5;
  const double q = upper ? 1.0 - p : p;  // target upper-tail probability of |t|
  const double z = normal_quantile(1.0 - q);
  if (dof > 1e5) {
    const double t = detail::cornish_fisher_t(z, dof);
    return upper ? t : -t;
  }
  // 1. Bracket [lo, hi] with tail(lo) >= q >= tail(hi); the tail decreases in t.
  double lo = 0.0;
  double hi = std::max(1.0, detail::cornish_fisher_t(z, std::max(dof, 1.0)));
  for (int k = 0; k < 2100 && detail::student_t_upper_tail(hi, dof) > q; ++k) {
    lo = hi;
    hi *= 2.0;
  }
  // 2. Safeguarded Newton on tail(t) - q from the Cornish-Fisher guess, bisecting
  // whenever a step leaves the bracket.
  double t = std::clamp(detail::cornish_fisher_t(z, dof), lo, hi);
  if (!(t > lo && t < hi)) t = 0.5 * (lo + hi);
  for (int it = 0; it < 400; ++it) {
    const double f = detail::student_t_upper_tail(t, dof) - q;
    if (f == 0.0) break;
    if (f > 0.0) {
      lo = t;
    } else {
      hi = t;
    }
    const double dens = student_t_pdf(t, dof);
    double next = dens > 0.0 ? t + f / dens : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const double step = std::fabs(next - t);
    t = next;
    if (step <= 1e-15 * std::max(1.0, t) || hi - lo <= 1e-15 * std::max(1.0, t)) break;
  }
  return upper ? t : -t;
}

MeanCi mean_ci(std::span<const double> values, double level) {
  require_bounds(level, OptionBounds{0.0, 1.0, true, true}, "mean_ci.level", "a confidence level in (0, 1)");
  MeanCi r;
  r.level = level;
  r.n = values.size();
  if (r.n == 0) {
    r.mean = r.stddev = r.half_width = r.lo = r.hi = detail::kNaN;
    return r;
  }
  double sum = 0.0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      throw InvalidInput("mean_ci: value " + std::to_string(i) + " is not finite");
    }
    sum += values[i];
  }
  r.mean = sum / static_cast<double>(r.n);
  if (r.n < 2) {
    r.stddev = r.half_width = r.lo = r.hi = detail::kNaN;
    return r;
  }
  double ss = 0.0;
  for (double v : values) ss += (v - r.mean) * (v - r.mean);
  r.stddev = std::sqrt(ss / static_cast<double>(r.n - 1));
  const double t = student_t_quantile(0.5 * (1.0 + level), static_cast<double>(r.n - 1));
  r.half_width = t * r.stddev / std::sqrt(static_cast<double>(r.n));
  r.lo = r.mean - r.half_width;
  r.hi = r.mean + r.half_width;
  return r;
}

ProportionCi wilson_ci(std::size_t successes, std::size_t n, double level) {
  require_bounds(level, OptionBounds{0.0, 1.0, true, true}, "wilson_ci.level", "a confidence level in (0, 1)");
  if (successes > n) {
    throw InvalidInput("wilson_ci: " + std::to_string(successes) + " successes out of " + std::to_string(n) +
                       " trials");
  }
  ProportionCi r;
  r.successes = successes;
  r.n = n;
  r.level = level;
  if (n == 0) {
    r.p = detail::kNaN;
    r.lo = 0.0;
    r.hi = 1.0;
    return r;
  }
  const double nn = static_cast<double>(n);
  const double p = static_cast<double>(successes) / nn;
  const double z = normal_quantile(0.5 * (1.0 + level));
  const double z2 = z * z;
  const double denom = 1.0 + z2 / nn;
  const double centre = (p + z2 / (2.0 * nn)) / denom;
  const double half = z / denom * std::sqrt(p * (1.0 - p) / nn + z2 / (4.0 * nn * nn));
  r.p = p;
  // NB: exact at the ends (k = 0 gives lo = 0, k = n gives hi = 1) up to rounding; clamp it.
  r.lo = successes == 0 ? 0.0 : std::clamp(centre - half, 0.0, 1.0);
  r.hi = successes == n ? 1.0 : std::clamp(centre + half, 0.0, 1.0);
  return r;
}


TimingSummary summarize_times(std::span<const double> times) {
  TimingSummary t;
  t.n = times.size();
  if (times.empty()) {
    t.median_s = t.min_s = t.max_s = std::numeric_limits<double>::quiet_NaN();
    return t;
  }
  std::vector<double> v(times.begin(), times.end());
  for (const double x : v)
    if (std::isnan(x)) throw InvalidInput("summarize_times: a timing is NaN");
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  t.median_s = n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  t.min_s = v.front();
  t.max_s = v.back();
  return t;
}

std::string rate_ci_text(const ProportionCi& c) {
  if (c.n == 0) return "-";
  return std::to_string(c.successes) + "/" + std::to_string(c.n) + " = " + fmt(100 * c.p, 0) + " % [" +
         fmt(100 * c.lo, 0) + ", " + fmt(100 * c.hi, 0) + "]";
}

}  // namespace chargenav
