#include "core/option_member.hpp"
#include "chargenav/fusion/obstacle_tracking.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "chargenav/core/error.hpp"

namespace chargenav {

namespace {

template <class O>
void visit_tracking(OptionVisitor& v, O& o) {
  const OptionBounds nonneg = OptionBounds::non_negative(), pos = OptionBounds::positive();
  v.real(CHARGENAV_MEMBER(o, tracker.measurement_sigma_m), pos, "standard deviation of a detection's position (m)");
  v.real(CHARGENAV_MEMBER(o, tracker.accel_sigma), nonneg,
         "white-acceleration spectral density's square root (m/s^2): how fast tracked things change speed");
  v.real(CHARGENAV_MEMBER(o, tracker.initial_velocity_sigma), pos, "a new track's velocity standard deviation (m/s)");
  v.real(CHARGENAV_MEMBER(o, tracker.gate_chi2), pos,
         "association gate on the squared Mahalanobis distance (9.21: 99 % in 2 dof)");
  v.real(CHARGENAV_MEMBER(o, tracker.gate_distance_m), pos, "association gate in metres");
  v.integer(CHARGENAV_MEMBER(o, tracker.confirm_hits), 1, 1000000, "a track is confirmed after this many detections");
  v.integer(CHARGENAV_MEMBER(o, tracker.max_misses), 1, 1000000,
            "a confirmed track is dropped after this many updates without a detection");
  v.integer(CHARGENAV_MEMBER(o, tracker.tentative_max_misses), 1, 1000000,
            "a tentative track is dropped after this many updates without a detection (<= max_misses)");
  v.real(CHARGENAV_MEMBER(o, cluster.max_gap_m), pos,
         "consecutive returns farther apart than this (m) start a new cluster");
  v.integer(CHARGENAV_MEMBER(o, cluster.min_points), 1, 1000000000, "smaller clusters are dropped");
  v.real(CHARGENAV_MEMBER(o, cluster.max_radius_m), pos, "larger clusters (walls, not objects) are dropped (m)");
  v.real(CHARGENAV_MEMBER(o, uncertainty.k_sigma), nonneg,
         "standard deviations a tracked obstacle claims (docs/dwa.md, Uncertain obstacles)");
  v.real(CHARGENAV_MEMBER(o, uncertainty.trust_velocity_sigma_mps), nonneg,
         "a track with a larger velocity sigma (m/s) is predicted standing");
  v.real(CHARGENAV_MEMBER(o, uncertainty.untrusted_growth_mps), nonneg,
         "growth cap of a track predicted standing (m/s)");
  v.real(CHARGENAV_MEMBER(o, uncertainty.max_growth_mps), nonneg, "growth cap of every track (m/s)");
  v.real(CHARGENAV_MEMBER(o, uncertainty.min_size_m), nonneg, "smallest radius of a tracked obstacle (m)");
  v.real(CHARGENAV_MEMBER(o, uncertainty.size_margin_m), nonneg,
         "added to the cluster radius (m): a lidar sees one side of a shape");
  v.real(CHARGENAV_MEMBER(o, uncertainty.moving_speed_mps), nonneg,
         "a confirmed track faster than this (m/s) counts as moving (its returns are not marked)");
  v.real(CHARGENAV_MEMBER(o, explained_tolerance_m), nonneg,
         "a return this close (m) to a known obstacle cell is explained by the map");
  v.real(CHARGENAV_MEMBER(o, explained_mark_tolerance_m), nonneg,
         "a return this close (m) to an old enough scan mark is explained by it");
  v.real(CHARGENAV_MEMBER(o, explain_mark_age_s), nonneg.or_infinity(),
         "a scan's mark explains the returns near it once it is this old (s; 0: at once)");
  v.real(CHARGENAV_MEMBER(o, association_margin_m), nonneg,
         "a return within a track's radius plus this (m) belongs to it");
  v.flag(CHARGENAV_MEMBER(o, tracks_own_marks),
         "a confirmed track's returns are not explained by scan marks, and the marks it leaves behind are cleared");
  v.real(CHARGENAV_MEMBER(o, field_exact_below_m), pos,
         "with scans the known map's fields are exact below this distance (m)");
  v.real(CHARGENAV_MEMBER(o, marking.static_tolerance_m), nonneg,
         "returns this close (m) to the starting map's obstacles are not marked");
  v.real(CHARGENAV_MEMBER(o, marking.mark_max_m), pos.or_infinity(),
         "returns farther than this (m) are not marked (inf: the scan's range_max)");
  v.real(CHARGENAV_MEMBER(o, marking.raytrace_max_m), pos.or_infinity(),
         "beams clear at most this far (m; inf: the scan's range_max)");
}

}  // namespace

const OptionSet<ObstacleTrackingOptions>& tracking_option_set() {
  static const OptionSet<ObstacleTrackingOptions> set(ObstacleTrackingOptions{},
                                                      visit_tracking<ObstacleTrackingOptions>,
                                                      visit_tracking<const ObstacleTrackingOptions>);
  return set;
}

void UncertaintyOptions::validate() const {
  ObstacleTrackingOptions o;
  o.uncertainty = *this;
  tracking_option_set().validate(o, "fusion.tracking");
}

void ObstacleTrackingOptions::validate() const {
  tracking_option_set().validate(*this, "fusion.tracking");
  cluster.validate();
  tracker.validate();
  marking.validate();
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
  // NB: not "faster than 2 sigma_v": the filter's sigma_v depends on its noise model
  // only (about 0.4 m/s at the defaults), so that test called every walker standing and
  // marked it into the map, scan after scan. A standing obstacle whose estimate is
  // noisy is still marked on the scans where it reads slow, and a mark stays until a
  // beam passes through the cell, which a standing obstacle's returns never do.
  return norm(t.velocity) > opt_.uncertainty.moving_speed_mps;
}

Frame2 Frame2::between(const Pose2& from, const Pose2& to) noexcept {
  Frame2 f;
  const double d = to.theta - from.theta;
  if (d != 0.0) {
    f.c = std::cos(d);
    f.s = std::sin(d);
  }
  const Vec2 r = f.rotate(from.position());
  f.t = Vec2{to.x - r.x, to.y - r.y};
  return f;
}

Frame2 Frame2::inverse() const noexcept {
  Frame2 i;
  i.c = c;
  i.s = -s;
  const Vec2 r = i.rotate(t);
  i.t = Vec2{-r.x, -r.y};
  return i;
}

void ObstacleTracking::process(const LaserScan& scan, const Pose2& pose, const GridMap& known,
                               const DistanceField& field, const Pose2* odom) {
  // 1. The returns the map does not explain, clustered (map frame).
  if (odom != nullptr) set_frame(pose, *odom);
  scan_points(scan, pose, points_);
  unexplained_returns(points_, known, field, opt_.explained_tolerance_m, unexplained_);
  // NB: no marks to own: they live in a KnownMap's planning grid, which this overload
  // is not given (`known` may be its finer DWA copy).
  track_(scan, nullptr);
}

void ObstacleTracking::process(const LaserScan& scan, const Pose2& pose, const KnownMap& known, const Pose2* odom) {
  // 1. The returns the map does not explain (its young marks do not count).
  //    NB: a return in a confirmed track's gate is explained by the starting map only
  //    (tracks_own_marks): the track's own marks must not starve it.
  if (odom != nullptr) set_frame(pose, *odom);
  scan_points(scan, pose, points_);
  predict_gates_(scan.stamp);
  unexplained_.clear();
  constexpr double kNever = std::numeric_limits<double>::infinity();
  for (const ScanPoint& p : points_) {
    const double age = in_gate_(p.point) ? kNever : opt_.explain_mark_age_s;
    if (!known.explains(p.point, opt_.explained_tolerance_m, scan.stamp, age, opt_.explained_mark_tolerance_m))
      unexplained_.push_back(p);
  }
  track_(scan, &known.grid());
}

void ObstacleTracking::predict_gates_(double stamp) {
  gates_.clear();
  if (!opt_.tracks_own_marks) return;
  for (const Track& t : tracker_.tracks())
    if (t.confirmed)
      gates_.push_back(Gate{map_from_odom_.apply(tracker_.predict(t, std::max(stamp, tracker_.stamp())).position),
                            t.radius + opt_.association_margin_m});
}

bool ObstacleTracking::in_gate_(Vec2 p) const noexcept {
  for (const Gate& g : gates_)
    if (distance(p, g.centre) <= g.radius) return true;
  return false;
}

void ObstacleTracking::own_marks_(const GridMap& grid) {
  released_.clear();
  // NB: GridMap::index is the padded index (GridMap::padded_size entries).
  if (owner_.size() != grid.padded_size() || owner_w_ != grid.width() || owner_h_ != grid.height()) {
    owner_.assign(grid.padded_size(), -1);  // the first scan, or a new map
    owner_w_ = grid.width();
    owner_h_ = grid.height();
    owned_.clear();
  }
  auto find = [&](int id) -> const Track* {
    for (const Track& t : tracker_.tracks())
      if (t.id == id) return &t;
    return nullptr;
  };
  // a. A mark whose track is gone is the map's now; one a live track left behind is
  //    released (the caller clears it before this scan marks).
  std::size_t k = 0;
  for (const Cell& c : owned_) {
    int& o = owner_[static_cast<std::size_t>(grid.index(c))];
    const Track* t = find(o);
    if (t == nullptr) {
      o = -1;
      continue;
    }
    const double r = t->radius + opt_.association_margin_m + grid.resolution();
    if (distance(grid.cell_center(c), map_from_odom_.apply(t->position)) > r) {
      o = -1;
      released_.push_back(c);
      continue;
    }
    owned_[k++] = c;
  }
  owned_.resize(k);
  // b. The returns this scan marks that lie in a confirmed track's gate are its.
  for (const ScanPoint& p : unexplained_) {
    if (!no_mark_.empty() && no_mark_[p.beam]) continue;
    const Cell c = grid.world_to_cell(p.point);
    if (!grid.in_bounds(c)) continue;
    for (const Track& t : tracker_.tracks()) {
      if (!t.confirmed || distance(p.point, map_from_odom_.apply(t.position)) > t.radius + opt_.association_margin_m)
        continue;
      int& o = owner_[static_cast<std::size_t>(grid.index(c))];
      if (o < 0) owned_.push_back(c);
      o = t.id;
      break;
    }
  }
}

void ObstacleTracking::track_(const LaserScan& scan, const GridMap* mark_grid) {
  cluster_returns(unexplained_, opt_.cluster, scan.stamp, detections_, scan_wraps(scan));
  // 2. Tracking (odometry frame when given: the clusters through the odometry pose,
  //    set_frame() by the caller).
  if (!map_from_odom_.identity()) {
    const Frame2 to_odom = map_from_odom_.inverse();
    for (Detection& d : detections_) d.position = to_odom.apply(d.position);
  }
  tracker_.update(scan.stamp, detections_);
  // 3. Which returns not to mark: those of the unexplained ones near a track that moves
  //    or is not known to stand (NB: a return the map explains is never marked anyway).
  no_mark_.assign(scan.size(), 0);
  for (const ScanPoint& p : unexplained_) {
    for (const Track& t : tracker_.tracks()) {
      if (!moving_or_unknown(t)) continue;
      const double r = t.radius + opt_.association_margin_m;
      if (distance(p.point, map_from_odom_.apply(t.position)) <= r) {
        no_mark_[p.beam] = 1;
        break;
      }
    }
  }
  if (opt_.tracks_own_marks && mark_grid != nullptr) own_marks_(*mark_grid);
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
  const bool frame = !map_from_odom_.identity();
  for (const Track& tr : tracker_.tracks()) {
    // NB: a track known to stand has its returns marked: the map holds it. Given to the
    // DWA as well it counted twice, and its growth claimed narrow aisles (tb3_sandbox).
    if (opt_.explain_mark_age_s > 0.0 && !moving_or_unknown(tr)) continue;
    MovingObstacle o = track_obstacle(tr, tracker_.predict(tr, at), opt_.uncertainty);
    if (frame) {
      // NB: a disc: its radius and growth do not depend on the frame.
      o.position = map_from_odom_.apply(o.position);
      o.velocity = map_from_odom_.rotate(o.velocity);
    }
    obstacles_.push_back(o);
  }
  return obstacles_;
}

}  // namespace chargenav
