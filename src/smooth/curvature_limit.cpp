#include "chargenav/smooth/curvature_limit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "chargenav/core/error.hpp"

namespace chargenav {

int verification_samples(int order) noexcept { return std::clamp(32 * order, 256, 8192); }

namespace {

/// The free coordinates of a control polygon under the end-tangent constraints.
struct Param {
  int n = 0;
  Vec2 e0{}, e1{};            // unit start / end tangents
  bool slide0 = false, slide1 = false;  // P_1 / P_{n-1} free along their tangent
  double lmin0 = 0.0, lmin1 = 0.0;      // minimum leg lengths
  int count = 0;              // number of scalar variables

  // Layout: [lambda_1] [P_2.x P_2.y ... P_{n-2}.x P_{n-2}.y] [lambda_{n-1}]
  void to_points(std::span<const double> x, std::vector<Vec2>& p) const {
    std::size_t k = 0;
    if (slide0) p[1] = p[0] + e0 * x[k++];
    for (int i = 2; i <= n - 2; ++i) {
      p[static_cast<std::size_t>(i)] = {x[k], x[k + 1]};
      k += 2;
    }
    if (slide1) p[static_cast<std::size_t>(n) - 1] = p[static_cast<std::size_t>(n)] - e1 * x[k++];
  }
  void from_points(const std::vector<Vec2>& p, std::vector<double>& x) const {
    x.clear();
    if (slide0) x.push_back(dot(p[1] - p[0], e0));
    for (int i = 2; i <= n - 2; ++i) {
      x.push_back(p[static_cast<std::size_t>(i)].x);
      x.push_back(p[static_cast<std::size_t>(i)].y);
    }
    if (slide1) x.push_back(dot(p[static_cast<std::size_t>(n)] - p[static_cast<std::size_t>(n) - 1], e1));
  }
  void project(std::vector<double>& x) const {
    if (slide0) x.front() = std::max(x.front(), lmin0);
    if (slide1) x.back() = std::max(x.back(), lmin1);
  }
};

/// Penalty and (optionally) its gradient with respect to the control points.
class Penalty {
 public:
  Penalty(int n, double target, const ClearanceTerm* clear = nullptr)
      : n_(n), target_(target), clear_(clear), b0_(static_cast<std::size_t>(n) + 1), b1_(static_cast<std::size_t>(n) + 1), b2_(static_cast<std::size_t>(n) + 1) {}

  double value(const std::vector<Vec2>& p, std::span<const double> ts, std::vector<Vec2>* grad) {
    if (grad) std::fill(grad->begin(), grad->end(), Vec2{});
    double phi = 0.0;
    const double n = n_;
    for (double t : ts) {
      // 1. Basis of orders n-1 and n-2, and the derivative weights of every P_i.
      detail::bernstein_basis(n_ - 1, t, b1_);
      detail::bernstein_basis(n_ - 2, t, b2_);
      if (clear_) {
        // The clearance hinge at B(t): d/dP_i d(B(t)) = b_{n,i}(t) grad d.
        detail::bernstein_basis(n_, t, b0_);
        Vec2 q{};
        for (int i = 0; i <= n_; ++i) q += p[static_cast<std::size_t>(i)] * b0_[static_cast<std::size_t>(i)];
        Vec2 g{};
        const double d = clear_->distance(q, grad ? &g : nullptr);
        const double h = clear_->target - d;
        if (h > 0.0) {
          phi += clear_->weight * h * h;
          if (grad)
            for (int i = 0; i <= n_; ++i)
              (*grad)[static_cast<std::size_t>(i)] -= g * (2.0 * clear_->weight * h * b0_[static_cast<std::size_t>(i)]);
        }
      }
      Vec2 a{}, b{};
      for (int i = 0; i <= n_; ++i) {
        const double db = n * (w1(i - 1) - w1(i));
        const double ddb = n * (n - 1.0) * (w2(i - 2) - 2.0 * w2(i - 1) + w2(i));
        a += p[static_cast<std::size_t>(i)] * db;
        b += p[static_cast<std::size_t>(i)] * ddb;
      }
      // 2. The hinge on |kappa|.
      const double s2 = dot(a, a);
      if (s2 < 1e-24) {  // a cusp: a large constant penalty, no usable gradient
        phi += 1e12;
        continue;
      }
      const double s = std::sqrt(s2), s3 = s2 * s;
      const double c = cross(a, b), kappa = c / s3;
      const double r = std::abs(kappa) - target_;
      if (r <= 0.0) continue;
      phi += r * r;
      if (!grad) continue;
      // 3. d|kappa|/dB' and d|kappa|/dB'' (chain rule), weighted by 2 r.
      const double sg = kappa < 0.0 ? -1.0 : 1.0, w = 2.0 * r * sg;
      const Vec2 dka = Vec2{b.y, -b.x} / s3 - a * (3.0 * c / (s3 * s2));
      const Vec2 dkb = Vec2{-a.y, a.x} / s3;
      for (int i = 0; i <= n_; ++i) {
        const double db = n * (w1(i - 1) - w1(i));
        const double ddb = n * (n - 1.0) * (w2(i - 2) - 2.0 * w2(i - 1) + w2(i));
        (*grad)[static_cast<std::size_t>(i)] += (dka * db + dkb * ddb) * w;
      }
    }
    return phi;
  }

 private:
  double w1(int i) const noexcept { return (i < 0 || i > n_ - 1) ? 0.0 : b1_[static_cast<std::size_t>(i)]; }
  double w2(int i) const noexcept { return (i < 0 || i > n_ - 2) ? 0.0 : b2_[static_cast<std::size_t>(i)]; }
  int n_;
  double target_;
  const ClearanceTerm* clear_;
  std::vector<double> b0_, b1_, b2_;
};

}  // namespace

CurvatureLimitResult limit_curvature(std::vector<Vec2>& ctrl, const CurvatureLimitOptions& opt, const ClearanceTerm* clearance) {
  if (ctrl.size() < 2) throw InvalidInput("limit_curvature: at least 2 control points are required");
  if (!(opt.kappa_max > 0.0) || !std::isfinite(opt.kappa_max))
    throw InvalidInput("CurvatureLimitOptions.kappa_max must be positive and finite, got " + std::to_string(opt.kappa_max));
  if (opt.max_iterations < 0) throw InvalidInput("CurvatureLimitOptions.max_iterations must be >= 0");
  CurvatureLimitResult res;
  const int n = static_cast<int>(ctrl.size()) - 1;
  const int vsamples = verification_samples(n);
  CurvatureMax cm = max_abs_curvature(Bezier(ctrl), vsamples);
  res.max_curvature = cm.value;
  res.t_at_max = cm.t;
  if (cm.value <= opt.kappa_max && !clearance) {
    res.ok = true;
    return res;
  }
  if (n < 3) {  // nothing can move (see header)
    res.ok = cm.value <= opt.kappa_max && !clearance;
    return res;
  }

  // 1. The free coordinates.
  Param par;
  par.n = n;
  const Vec2 l0 = ctrl[1] - ctrl[0], l1 = ctrl[static_cast<std::size_t>(n)] - ctrl[static_cast<std::size_t>(n) - 1];
  par.slide0 = norm(l0) > 0.0;
  par.slide1 = norm(l1) > 0.0;
  if (par.slide0) { par.e0 = l0 / norm(l0); par.lmin0 = opt.min_end_leg_fraction * norm(l0); }
  if (par.slide1) { par.e1 = l1 / norm(l1); par.lmin1 = opt.min_end_leg_fraction * norm(l1); }
  std::vector<double> x, xt, gx;
  par.from_points(ctrl, x);
  if (x.empty()) return res;

  // 2. Penalty samples: uniform in t plus every refined maximum found on the way.
  const int m = std::clamp(opt.samples_per_order * n, opt.min_samples, opt.max_samples);
  std::vector<double> ts(static_cast<std::size_t>(m) + 1);
  for (int j = 0; j <= m; ++j) ts[static_cast<std::size_t>(j)] = static_cast<double>(j) / m;
  ts.push_back(cm.t);
  const double target = opt.kappa_max * (1.0 - opt.target_margin);
  Penalty pen(n, target, clearance);
  std::vector<Vec2> p = ctrl, grad(ctrl.size());
  double mean_leg = Bezier(ctrl).control_polygon_length() / n;
  double step = 0.05 * mean_leg;
  double phi = pen.value(p, ts, &grad);
  if (clearance && phi <= 0.0 && cm.value <= opt.kappa_max) {
    res.ok = true;
    return res;
  }

  for (int iter = 1; iter <= opt.max_iterations; ++iter) {
    res.iterations = iter;
    // 3. Gradient in the free coordinates.
    gx.assign(x.size(), 0.0);
    {
      std::size_t k = 0;
      if (par.slide0) gx[k++] = dot(grad[1], par.e0);
      for (int i = 2; i <= n - 2; ++i) {
        gx[k] = grad[static_cast<std::size_t>(i)].x;
        gx[k + 1] = grad[static_cast<std::size_t>(i)].y;
        k += 2;
      }
      if (par.slide1) gx[k++] = -dot(grad[static_cast<std::size_t>(n) - 1], par.e1);
    }
    double gnorm = 0.0;
    for (double g : gx) gnorm += g * g;
    gnorm = std::sqrt(gnorm);
    bool moved = false;
    if (phi > 0.0 && gnorm > 0.0 && std::isfinite(gnorm)) {
      // 4. Normalised steepest descent with an adaptive step length (metres).
      for (int half = 0; half < 30; ++half) {
        xt = x;
        for (std::size_t k = 0; k < x.size(); ++k) xt[k] -= step * gx[k] / gnorm;
        par.project(xt);
        par.to_points(xt, p);
        const double phi_t = pen.value(p, ts, nullptr);
        if (phi_t < phi) {
          x = xt;
          phi = pen.value(p, ts, &grad);
          step *= 1.5;
          moved = true;
          break;
        }
        step *= 0.5;
      }
      par.to_points(x, p);
    }
    // 5. Independent check whenever the sampled penalty vanished or no move helped.
    if (phi <= 0.0 || !moved) {
      cm = max_abs_curvature(Bezier(p), vsamples);
      if (cm.value <= opt.kappa_max && (!clearance || phi <= 0.0)) {
        ctrl = p;
        res.ok = true;
        res.max_curvature = cm.value;
        res.t_at_max = cm.t;
        return res;
      }
      if (!moved && phi > 0.0) break;  // stuck in a local minimum of the penalty
      ts.push_back(cm.t);              // a peak between samples: watch it too
      phi = pen.value(p, ts, &grad);
      step = std::max(step, 0.01 * mean_leg);
    }
  }
  // 6. Not reached: return the best polygon found (it never raised the penalty).
  ctrl = p;
  cm = max_abs_curvature(Bezier(ctrl), vsamples);
  res.max_curvature = cm.value;
  res.t_at_max = cm.t;
  res.ok = cm.value <= opt.kappa_max && (!clearance || phi <= 0.0);
  return res;
}

}  // namespace chargenav
