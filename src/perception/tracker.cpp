#include "chargenav/perception/tracker.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "chargenav/core/error.hpp"
#include "chargenav/core/options.hpp"

namespace chargenav {

void TrackerOptions::validate() const {
  require_positive(measurement_sigma_m, "tracker.measurement_sigma_m");
  require_non_negative(accel_sigma, "tracker.accel_sigma");
  require_positive(initial_velocity_sigma, "tracker.initial_velocity_sigma");
  require_positive(gate_chi2, "tracker.gate_chi2");
  require_positive(gate_distance_m, "tracker.gate_distance_m");
  require_count(confirm_hits, 1, 1'000'000, "tracker.confirm_hits");
  require_count(max_misses, 1, 1'000'000, "tracker.max_misses");
  require_count(tentative_max_misses, 1, max_misses, "tracker.tentative_max_misses");
  require_count(max_tracks, 1, 4096, "tracker.max_tracks");
  require_bounds(radius_smoothing, OptionBounds::open_closed(0.0, 1.0), "tracker.radius_smoothing");
}

namespace {

using Mat4 = Eigen::Matrix<double, 4, 4, Eigen::RowMajor>;
using Mat2 = Eigen::Matrix2d;
using Vec4 = Eigen::Vector4d;

Eigen::Map<Mat4> cov_of(Track& t) { return Eigen::Map<Mat4>(t.cov.data()); }
Eigen::Map<const Mat4> cov_of(const Track& t) { return Eigen::Map<const Mat4>(t.cov.data()); }

/// F P F^T + Q of the constant-velocity model over dt with white acceleration of
/// spectral density q per axis (state order x, y, vx, vy).
Mat4 propagate(const Mat4& p, double dt, double q) {
  Mat4 f = Mat4::Identity();
  f(0, 2) = dt;
  f(1, 3) = dt;
  Mat4 out = f * p * f.transpose();
  const double q11 = q * dt * dt * dt / 3.0, q12 = q * dt * dt / 2.0, q22 = q * dt;
  for (int a = 0; a < 2; ++a) {
    out(a, a) += q11;
    out(a, a + 2) += q12;
    out(a + 2, a) += q12;
    out(a + 2, a + 2) += q22;
  }
  return 0.5 * (out + out.transpose());  // NB: kept exactly symmetric
}

/// Writes the derived fields (position_cov, velocity_cov) from cov.
void sync_blocks(Track& t) {
  t.position_cov = {t.cov[0], t.cov[1], t.cov[4], t.cov[5]};
  t.velocity_cov = {t.cov[10], t.cov[11], t.cov[14], t.cov[15]};
}

}  // namespace

MultiObjectTracker::MultiObjectTracker(const TrackerOptions& opt)
    : options_(opt), stamp_(-std::numeric_limits<double>::infinity()) {
  options_.validate();
  // NB: the track list never grows past max_tracks, so it never reallocates.
  tracks_.reserve(static_cast<std::size_t>(options_.max_tracks));
}

void MultiObjectTracker::clear() noexcept { tracks_.clear(); }

void MultiObjectTracker::update(double stamp, std::span<const Detection> detections) {
  if (!std::isfinite(stamp))
    throw InvalidInput("tracker.update: stamp: expected a finite number, got " + format_option_number(stamp));
  if (stamp < stamp_)
    throw InvalidInput("tracker.update: stamp: expected >= the previous stamp (" + format_option_number(stamp_) +
                       "), got " + format_option_number(stamp));
  for (std::size_t j = 0; j < detections.size(); ++j) {
    const Detection& d = detections[j];
    if (!std::isfinite(d.position.x) || !std::isfinite(d.position.y) || !std::isfinite(d.radius))
      throw InvalidInput("tracker.update: detections[" + std::to_string(j) +
                         "]: expected a finite position and radius");
  }
  const double dt = std::isfinite(stamp_) ? stamp - stamp_ : 0.0;
  stamp_ = stamp;
  const double q = options_.accel_sigma * options_.accel_sigma;
  const double r = options_.measurement_sigma_m * options_.measurement_sigma_m;

  // 1. Predict every track to the stamp.
  for (Track& t : tracks_) {
    if (dt > 0.0) {
      t.position += t.velocity * dt;
      cov_of(t) = propagate(Mat4(cov_of(t)), dt, q);
      sync_blocks(t);
    }
  }

  // 2. The gated cost: squared Mahalanobis distance of the innovation, +inf outside
  //    either gate (solve_assignment never assigns those).
  const int nt = static_cast<int>(tracks_.size()), nd = static_cast<int>(detections.size());
  cost_.resize(tracks_.size() * detections.size());
  constexpr double inf = std::numeric_limits<double>::infinity();
  const double gate_d2 = options_.gate_distance_m * options_.gate_distance_m;
  for (int i = 0; i < nt; ++i) {
    const Track& t = tracks_[static_cast<std::size_t>(i)];
    Mat2 s;
    s << t.position_cov[0] + r, t.position_cov[1], t.position_cov[2], t.position_cov[3] + r;
    const Mat2 s_inv = s.inverse();
    for (int j = 0; j < nd; ++j) {
      const Vec2 y = detections[static_cast<std::size_t>(j)].position - t.position;
      const Eigen::Vector2d e(y.x, y.y);
      const double m2 = e.dot(s_inv * e);
      const double e2 = dot(y, y);
      cost_[static_cast<std::size_t>(i) * detections.size() + static_cast<std::size_t>(j)] =
          (e2 <= gate_d2 && m2 <= options_.gate_chi2) ? m2 : inf;
    }
  }
  // Matching cascade: the confirmed tracks first, then the tentative ones on the
  // detections left over. NB: a tentative track's wider covariance gives it a lower
  // Mahalanobis cost, so in one joint assignment a tentative duplicate (started where
  // a confirmed track's detection fell outside its gate) could take the detections
  // from the confirmed track and both would end up confirmed.
  match_.assign(tracks_.size(), -1);
  detection_used_.assign(detections.size(), 0);
  for (const bool stage_confirmed : {true, false}) {
    stage_rows_.clear();
    for (int i = 0; i < nt; ++i)
      if (tracks_[static_cast<std::size_t>(i)].confirmed == stage_confirmed) stage_rows_.push_back(i);
    if (stage_rows_.empty() || nd == 0) continue;
    stage_cost_.resize(stage_rows_.size() * detections.size());
    for (std::size_t a = 0; a < stage_rows_.size(); ++a)
      for (std::size_t j = 0; j < detections.size(); ++j)
        stage_cost_[a * detections.size() + j] =
            detection_used_[j] ? inf : cost_[static_cast<std::size_t>(stage_rows_[a]) * detections.size() + j];
    const std::span<const int> m =
        solve_assignment(stage_cost_, static_cast<int>(stage_rows_.size()), nd, options_.gate_chi2, assignment_);
    for (std::size_t a = 0; a < stage_rows_.size(); ++a) {
      const int j = m[a];
      if (j < 0) continue;
      match_[static_cast<std::size_t>(stage_rows_[a])] = j;
      detection_used_[static_cast<std::size_t>(j)] = 1;
    }
  }

  // 3. Update the associated tracks (Joseph form), count misses on the others.
  const Mat2 rm = Mat2::Identity() * r;
  for (int i = 0; i < nt; ++i) {
    Track& t = tracks_[static_cast<std::size_t>(i)];
    const int j = match_[static_cast<std::size_t>(i)];
    if (j < 0) {
      ++t.misses;
      continue;
    }
    const Detection& d = detections[static_cast<std::size_t>(j)];
    const Mat4 p = cov_of(t);
    const Mat2 s = p.topLeftCorner<2, 2>() + rm;
    const Eigen::Matrix<double, 4, 2> k = p.leftCols<2>() * s.inverse();
    const Eigen::Vector2d innov(d.position.x - t.position.x, d.position.y - t.position.y);
    const Vec4 dx = k * innov;
    t.position += Vec2{dx(0), dx(1)};
    t.velocity += Vec2{dx(2), dx(3)};
    Mat4 ikh = Mat4::Identity();
    ikh.leftCols<2>() -= k;
    const Mat4 pn = ikh * p * ikh.transpose() + k * rm * k.transpose();
    cov_of(t) = 0.5 * (pn + pn.transpose());
    sync_blocks(t);
    t.radius += options_.radius_smoothing * (d.radius - t.radius);
    ++t.hits;
    t.misses = 0;
    t.last_stamp = stamp;
    if (t.hits >= options_.confirm_hits) t.confirmed = true;
  }

  // 4. Delete the tracks past their miss limit (order kept; no allocation).
  std::erase_if(tracks_, [&](const Track& t) {
    return t.misses >= (t.confirmed ? options_.max_misses : options_.tentative_max_misses);
  });

  // 5. A tentative track at each detection left over, at rest, while there is room.
  const double pv = options_.initial_velocity_sigma * options_.initial_velocity_sigma;
  for (int j = 0; j < nd; ++j) {
    if (detection_used_[static_cast<std::size_t>(j)]) continue;
    if (tracks_.size() >= static_cast<std::size_t>(options_.max_tracks)) break;
    const Detection& d = detections[static_cast<std::size_t>(j)];
    Track t;
    t.id = next_id_++;
    t.position = d.position;
    t.cov = {r, 0, 0, 0,  //
             0, r, 0, 0,  //
             0, 0, pv, 0,  //
             0, 0, 0, pv};
    sync_blocks(t);
    t.radius = d.radius;
    t.hits = 1;
    t.confirmed = options_.confirm_hits <= 1;
    t.first_stamp = stamp;
    t.last_stamp = stamp;
    tracks_.push_back(t);
  }
}

TrackPrediction MultiObjectTracker::predict(const Track& track, double t) const {
  if (!std::isfinite(t) || t < stamp_)
    throw InvalidInput("tracker.predict: t: expected a finite time >= the tracker's stamp (" +
                       format_option_number(stamp_) + "), got " + format_option_number(t));
  const double dt = std::isfinite(stamp_) ? t - stamp_ : 0.0;
  const Mat4 p = propagate(Mat4(cov_of(track)), dt, options_.accel_sigma * options_.accel_sigma);
  TrackPrediction out;
  out.position = track.position + track.velocity * dt;
  out.position_cov = {p(0, 0), p(0, 1), p(1, 0), p(1, 1)};
  return out;
}

}  // namespace chargenav
