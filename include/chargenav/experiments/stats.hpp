#pragma once
/// Small, exact-enough statistics for the experiments: the Student-t and normal
/// quantiles, the mean with its t confidence interval, and the Wilson score
/// interval of a proportion (docs/sweep.md, "Statistics").
///
/// NB: everything here is a pure function of its arguments (no global state, no
/// std::lgamma, whose `signgam` is shared), so it is safe to call from any thread.
#include <cstddef>
#include <span>
#include <string>

namespace chargenav {

/// ln Gamma(x) for x > 0 (Lanczos, g = 7, 9 terms; relative error ~1e-15).
/// NaN for x <= 0 or NaN.
double log_gamma(double x) noexcept;

/// The regularised incomplete beta function I_x(a, b) for a, b > 0 and x in [0, 1]
/// (continued fraction of Numerical Recipes 6.4, modified Lentz, with the symmetry
/// I_x(a, b) = 1 - I_{1-x}(b, a) so the fraction always converges fast). NaN for
/// arguments outside the domain.
double incomplete_beta(double a, double b, double x) noexcept;

/// Standard normal CDF Phi(z) = erfc(-z / sqrt 2) / 2.
double normal_cdf(double z) noexcept;
/// Standard normal quantile Phi^-1(p), p in (0, 1): Acklam's rational approximation
/// refined by one Halley step on erfc (relative error ~1e-15). -inf / +inf at 0 / 1,
/// NaN outside [0, 1].
double normal_quantile(double p) noexcept;

/// Student-t CDF with `dof` > 0 degrees of freedom (not necessarily whole):
/// F(t) = 1 - I_{dof/(dof+t^2)}(dof/2, 1/2) / 2 for t >= 0, symmetric for t < 0.
/// dof = +inf gives the normal CDF. NaN for dof <= 0 or NaN arguments.
double student_t_cdf(double t, double dof) noexcept;
/// Student-t density.
double student_t_pdf(double t, double dof) noexcept;
/// Student-t quantile t_{p, dof}: the t with student_t_cdf(t, dof) = p, p in (0, 1),
/// found by safeguarded Newton iteration on the upper tail (bracketed bisection
/// fallback) to ~1e-13 relative. E.g. t_{0.975, 4} = 2.7764, t_{0.975, 29} = 2.0452.
/// dof > 1e6 uses the Cornish-Fisher expansion around the normal quantile (error
/// < 1e-12). -inf / +inf at p = 0 / 1; NaN for p outside [0, 1] or dof <= 0.
double student_t_quantile(double p, double dof) noexcept;

/// A sample mean with its two-sided confidence interval from the Student-t
/// distribution: mean +- t_{(1+level)/2, n-1} s / sqrt(n), s the sample standard
/// deviation (n - 1 in the denominator). NB: the interval assumes independent
/// draws; it is the usual large-sample-robust interval for a mean, not a claim
/// that the metric is normal.
struct MeanCi {
  std::size_t n = 0;
  double mean = 0.0;        ///< NaN when n = 0
  double stddev = 0.0;      ///< sample standard deviation; NaN when n < 2
  double half_width = 0.0;  ///< t * s / sqrt(n); NaN when n < 2
  double lo = 0.0;          ///< mean - half_width (NaN when n < 2)
  double hi = 0.0;          ///< mean + half_width (NaN when n < 2)
  double level = 0.95;
};

/// The mean and its t interval at `level` in (0, 1) (default 95 %). Values must be
/// finite (callers drop +inf clearances first and say so). Two-pass (mean, then the
/// squared deviations), so a constant sample has (up to the rounding of the mean) zero spread.
MeanCi mean_ci(std::span<const double> values, double level = 0.95);

/// A proportion k / n with its Wilson score interval (Wilson 1927):
/// (p + z^2/2n +- z sqrt(p(1-p)/n + z^2/4n^2)) / (1 + z^2/n), z = Phi^-1((1+level)/2).
/// Unlike the normal ("Wald") interval it stays inside [0, 1] and is sensible at
/// k = 0 or k = n, which is where the sweep's success and collision rates live.
struct ProportionCi {
  std::size_t successes = 0;
  std::size_t n = 0;
  double p = 0.0;   ///< k / n; NaN when n = 0
  double lo = 0.0;  ///< 0 when n = 0
  double hi = 1.0;  ///< 1 when n = 0
  double level = 0.95;
};

/// Throws InvalidInput when successes > n or level is not in (0, 1).
ProportionCi wilson_ci(std::size_t successes, std::size_t n, double level = 0.95);


/// Repeated wall-clock timings of one operation: the median (the report's figure,
/// robust to the odd preempted run) with the extremes. Times are in seconds.
struct TimingSummary {
  std::size_t n = 0;
  double median_s = 0.0;  ///< the middle value (mean of the two middle ones for even n); NaN when n = 0
  double min_s = 0.0;     ///< NaN when n = 0
  double max_s = 0.0;     ///< NaN when n = 0
};
/// Summarises `times` (any order; NaN entries are an error: InvalidInput).
TimingSummary summarize_times(std::span<const double> times);

/// A proportion as the reports print it: "k/n = p % [lo, hi]" (percent, no
/// decimals; the Wilson interval), "-" for n = 0.
std::string rate_ci_text(const ProportionCi& c);

}  // namespace chargenav
