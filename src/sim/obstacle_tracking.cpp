#include "chargenav/sim/obstacle_tracking.hpp"

#include <algorithm>
#include <cmath>

#include "chargenav/core/error.hpp"

namespace chargenav {

namespace {
void require_nonneg(double v, const char* field) {
  if (!(v >= 0.0) || !std::isfinite(v))
    throw InvalidInput(std::string(field) + ": expected a non-negative number, got " + std::to_string(v));
}
}  // namespace

void UncertaintyOptions::validate() const {
  require_nonneg(k_sigma, "tracking.uncertainty.k_sigma");
  require_nonneg(trust_velocity_sigma_mps, "tracking.uncertainty.trust_velocity_sigma_mps");
  require_nonneg(untrusted_growth_mps, "tracking.uncertainty.untrusted_growth_mps");
  require_nonneg(max_growth_mps, "tracking.uncertainty.max_growth_mps");
  require_nonneg(min_size_m, "tracking.uncertainty.min_size_m");
  require_nonneg(size_margin_m, "tracking.uncertainty.size_margin_m");
  require_nonneg(moving_speed_mps, "tracking.uncertainty.moving_speed_mps");
}

void ObstacleTrackingOptions::validate() const {
  cluster.validate();
  tracker.validate();
  uncertainty.validate();
  marking.validate();
  if (!(field_exact_below_m > 0.0) || !std::isfinite(field_exact_below_m))
    throw InvalidInput("tracking.field_exact_below_m: expected a positive number, got " + std::to_string(field_exact_below_m));
  require_nonneg(explained_tolerance_m, "tracking.explained_tolerance_m");
  require_nonneg(association_margin_m, "tracking.association_margin_m");
}

double max_sigma(const std::array<double, 4>& c) noexcept {
  const double a = c[0], b = 0.5 * (c[1] + c[2]), d = c[3];
  const double h = 0.5 * (a - d);
  const double l = 0.5 * (a + d) + std::sqrt(h * h + b * b);
  return std::sqrt(std::max(l, 0.0));
}

MovingObstacle track_obstacle(const Track& tr, const TrackPrediction& at, const UncertaintyOptions& o) noexcept {
  MovingObstacle m;
  m.shape = ObstacleShape::circle;
  m.position = at.position;
  const double sp = max_sigma(at.position_cov), sv = max_sigma(tr.velocity_cov);
  m.size = std::max(tr.radius + o.size_margin_m, o.min_size_m) + o.k_sigma * sp;
  const bool trusted = tr.confirmed && sv <= o.trust_velocity_sigma_mps;
  m.velocity = trusted ? tr.velocity : Vec2{};
  m.growth_mps = std::min(o.k_sigma * sv, trusted ? o.max_growth_mps : std::min(o.untrusted_growth_mps, o.max_growth_mps));
  return m;
}

ObstacleTracking::ObstacleTracking(const ObstacleTrackingOptions& opt) : opt_(opt), tracker_(opt.tracker) {
  opt_.validate();
}

bool ObstacleTracking::moving_or_unknown(const Track& t) const noexcept {
  if (!t.confirmed) return true;
  const double speed = norm(t.velocity);
  return speed > opt_.uncertainty.moving_speed_mps && speed > 2.0 * max_sigma(t.velocity_cov);
}

void ObstacleTracking::process(const LaserScan& scan, const Pose2& pose, const GridMap& known,
                               const DistanceField& field) {
  // 1. The returns the map does not explain, clustered.
  scan_points(scan, pose, points_);
  unexplained_returns(points_, known, field, opt_.explained_tolerance_m, unexplained_);
  cluster_returns(unexplained_, opt_.cluster, scan.stamp, detections_, scan_wraps(scan));
  // 2. Tracking.
  tracker_.update(scan.stamp, detections_);
  // 3. Which returns not to mark: those of the unexplained ones near a track that moves
  //    or is not known to stand (NB: a return the map explains is never marked anyway).
  no_mark_.assign(scan.size(), 0);
  for (const ScanPoint& p : unexplained_) {
    for (const Track& t : tracker_.tracks()) {
      if (!moving_or_unknown(t)) continue;
      const double r = t.radius + opt_.association_margin_m;
      if (distance(p.point, t.position) <= r) {
        no_mark_[p.beam] = 1;
        break;
      }
    }
  }
}

void ObstacleTracking::process(double stamp, std::span<const Detection> detections) {
  detections_.assign(detections.begin(), detections.end());
  tracker_.update(stamp, detections_);
  no_mark_.clear();
  points_.clear();
}

std::span<const MovingObstacle> ObstacleTracking::obstacles(double t) {
  obstacles_.clear();
  const double at = std::max(t, tracker_.stamp());
  for (const Track& tr : tracker_.tracks()) obstacles_.push_back(track_obstacle(tr, tracker_.predict(tr, at), opt_.uncertainty));
  return obstacles_;
}

}  // namespace chargenav
