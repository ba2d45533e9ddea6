#include "chargenav/perception/scan_matcher.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "chargenav/core/options.hpp"

namespace chargenav {

void ScanMatchOptions::validate() const {
  // NB: the one set of validation helpers (core/options.hpp), the one message form.
  require_positive(inlier_m, "localisation.inlier_m");
  require_positive(huber_m, "localisation.huber_m");
  require_positive(sigma_range_m, "localisation.sigma_range_m");
  require_positive(prior_sigma_m, "localisation.prior_sigma_m");
  require_positive(prior_sigma_rad, "localisation.prior_sigma_rad");
  require_positive(anchor_sigma_m, "localisation.anchor_sigma_m");
  require_positive(anchor_sigma_rad, "localisation.anchor_sigma_rad");
  require_positive(max_correction_m, "localisation.max_correction_m");
  require_positive(max_correction_rad, "localisation.max_correction_rad");
  require_count(iterations, 1, 100, "localisation.iterations");
  require_count(min_inliers, 3, 100000, "localisation.min_inliers");
  require_count(beam_stride, 1, 100000, "localisation.beam_stride");
  require_bounds(gain, OptionBounds::open_closed(0.0, 1.0), "localisation.gain");
}

namespace {

/// `map` inside a one-cell ring of obstacle cells: the map edge is a wall to a lidar
/// (GridMap::blocked is true off the map), so its returns are explained by it.
GridMap walled(const GridMap& map) {
  const double res = map.resolution();
  GridMap out(map.width() + 2, map.height() + 2, res, Vec2{map.origin().x - res, map.origin().y - res});
  for (int y = -1; y <= map.height(); ++y)
    for (int x = -1; x <= map.width(); ++x)
      if (map.blocked(Cell{x, y})) out.set_blocked(Cell{x + 1, y + 1});
  return out;
}

}  // namespace

ScanMatcher::ScanMatcher(const GridMap& map) : map_(walled(map)) {
  // NB: signed: + the distance of a free cell's centre to the nearest obstacle square,
  // - that of an obstacle cell's centre to the nearest free square. Between two cells
  // either side of a wall's edge it interpolates to 0 on the edge itself, where the
  // returns lie (an unsigned field, 0 across the obstacle cell, would pull every
  // return half a cell into its wall).
  const DistanceField out = DistanceField::compute(map_);
  GridMap inverse(map_.width(), map_.height(), map_.resolution(), map_.origin());
  for (int y = 0; y < map_.height(); ++y)
    for (int x = 0; x < map_.width(); ++x)
      if (!map_.blocked(Cell{x, y})) inverse.set_blocked(Cell{x, y});
  const DistanceField in = DistanceField::compute(inverse);
  has_obstacles_ = out.has_obstacles();
  sdf_.resize(static_cast<std::size_t>(map_.width()) * static_cast<std::size_t>(map_.height()));
  for (int y = 0; y < map_.height(); ++y)
    for (int x = 0; x < map_.width(); ++x) {
      const Cell c{x, y};
      sdf_[static_cast<std::size_t>(y) * static_cast<std::size_t>(map_.width()) + static_cast<std::size_t>(x)] =
          map_.blocked(c) ? -in.clearance(c) : out.clearance(c);
    }
}

double ScanMatcher::distance(Vec2 p, Vec2* gradient) const noexcept {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (gradient != nullptr) *gradient = Vec2{};
  if (map_.empty() || !has_obstacles_) return kInf;
  // NB: bilinear between the four cell centres around p (the signed field, see the
  // constructor).
  const double res = map_.resolution();
  const double u = (p.x - map_.origin().x) / res - 0.5, v = (p.y - map_.origin().y) / res - 0.5;
  if (!(u >= 0.0 && v >= 0.0 && u < map_.width() - 1 && v < map_.height() - 1)) return kInf;
  const int x0 = static_cast<int>(u), y0 = static_cast<int>(v);
  const double fx = u - x0, fy = v - y0;
  const std::size_t w = static_cast<std::size_t>(map_.width());
  const std::size_t i00 = static_cast<std::size_t>(y0) * w + static_cast<std::size_t>(x0);
  const double d00 = sdf_[i00], d10 = sdf_[i00 + 1], d01 = sdf_[i00 + w], d11 = sdf_[i00 + w + 1];
  if (!std::isfinite(d00 + d10 + d01 + d11)) return kInf;
  if (gradient != nullptr)
    *gradient = Vec2{((d10 - d00) * (1.0 - fy) + (d11 - d01) * fy) / res, ((d01 - d00) * (1.0 - fx) + (d11 - d10) * fx) / res};
  return (d00 * (1.0 - fx) + d10 * fx) * (1.0 - fy) + (d01 * (1.0 - fx) + d11 * fx) * fy;
}

ScanMatch ScanMatcher::match(const LaserScan& scan, const Pose2& guess, const ScanMatchOptions& opt, const Pose2* anchor,
                             std::span<const ExclusionDisc> exclude) {
  ScanMatch out;
  out.pose = guess;
  if (empty()) return out;
  // 1. The returns in the body frame (every beam_stride-th valid one, none inside an
  //    exclusion disc).
  body_.clear();
  const double gc = std::cos(guess.theta), gs = std::sin(guess.theta);
  for (std::size_t i = 0; i < scan.size(); i += static_cast<std::size_t>(opt.beam_stride)) {
    if (!scan.valid(i)) continue;
    const Vec2 b{scan.ranges[i] * std::cos(scan.angle(i)), scan.ranges[i] * std::sin(scan.angle(i))};
    const Vec2 w{guess.x + gc * b.x - gs * b.y, guess.y + gs * b.x + gc * b.y};
    bool out_of_it = false;
    for (const ExclusionDisc& e : exclude) out_of_it |= chargenav::distance(w, e.centre) <= e.radius;
    if (!out_of_it) body_.push_back(b);
  }
  if (static_cast<int>(body_.size()) < opt.min_inliers) return out;
  const double wr = 1.0 / (opt.sigma_range_m * opt.sigma_range_m);
  auto weights = [](double m, double rad) { return Eigen::Vector3d(1.0 / (m * m), 1.0 / (m * m), 1.0 / (rad * rad)); };
  const Eigen::Vector3d prior_w = weights(opt.prior_sigma_m, opt.prior_sigma_rad);
  const Eigen::Vector3d anchor_w = weights(opt.anchor_sigma_m, opt.anchor_sigma_rad);
  Eigen::Vector3d x(guess.x, guess.y, guess.theta);
  const Eigen::Vector3d x0 = x;
  const Pose2& a = anchor != nullptr ? *anchor : guess;
  // NB: the anchor's heading is unwrapped next to the guess's.
  const Eigen::Vector3d xa(a.x, a.y, guess.theta + wrap_angle(a.theta - guess.theta));
  for (int it = 0; it < opt.iterations; ++it) {
    // 2. Normal equations of the weighted residuals at the current pose, plus the priors.
    Eigen::Matrix3d H = Eigen::Matrix3d((prior_w + anchor_w).asDiagonal());
    Eigen::Vector3d g = prior_w.cwiseProduct(x - x0) + anchor_w.cwiseProduct(x - xa);
    const double c = std::cos(x[2]), s = std::sin(x[2]);
    int n = 0;
    double sq = 0.0;
    for (const Vec2& b : body_) {
      const Vec2 q{x[0] + c * b.x - s * b.y, x[1] + s * b.x + c * b.y};
      Vec2 grad;
      const double d = distance(q, &grad);
      const double ad = std::abs(d);
      if (!(ad <= opt.inlier_m)) continue;
      // NB: Huber weight: quadratic within huber_m, linear beyond.
      const double w = wr * (ad <= opt.huber_m ? 1.0 : opt.huber_m / ad);
      // dq/dtheta = (-(q_y - y), q_x - x).
      const Eigen::Vector3d J(grad.x, grad.y, grad.x * -(q.y - x[1]) + grad.y * (q.x - x[0]));
      H.noalias() += w * J * J.transpose();
      g.noalias() += w * d * J;
      ++n;
      sq += d * d;
    }
    out.inliers = n;
    out.rms_m = n > 0 ? std::sqrt(sq / n) : 0.0;
    out.iterations = it + 1;
    if (n < opt.min_inliers) return out;
    // 3. The Gauss-Newton step (H is positive definite: the prior's diagonal).
    const Eigen::Vector3d step = H.ldlt().solve(-g);
    x += step;
    if (std::hypot(step[0], step[1]) < 1e-3 && std::abs(step[2]) < 1e-3) break;
  }
  // 4. Bounds: a correction larger than the pose's plausible error is a wrong match.
  const double dtheta = wrap_angle(x[2] - guess.theta);
  if (std::hypot(x[0] - guess.x, x[1] - guess.y) > opt.max_correction_m || std::abs(dtheta) > opt.max_correction_rad) return out;
  out.ok = true;
  out.pose = Pose2{x[0], x[1], wrap_angle(guess.theta + dtheta)};
  return out;
}

}  // namespace chargenav
