/// FusedController's scan matching against the static map (FusionOptions::localisation,
/// perception/scan_matcher.hpp, docs/perception.md "Scan matching").
#include "chargenav/fusion/fused_controller.hpp"

namespace chargenav {

Pose2 FusedController::localise_(const Pose2& pose, const Perception& p) {
  const ScanMatchOptions& o = opt_.localisation;
  Pose2 corrected{pose.x + loc_.x, pose.y + loc_.y, wrap_angle(pose.theta + loc_.theta)};
  if (!o.enabled || p.scan == nullptr) return corrected;
  // NB: the static map is the DWA's copy before the first scan marked anything (the map
  // the controller was given, at the DWA's finer resolution).
  if (matcher_.empty()) matcher_ = ScanMatcher(map_.dwa_grid());
  ++loc_scans_;
  // NB: the returns of tracked obstacles (last cycle's tracks, predicted to the scan)
  // are not the map's; beside a wall they would pull the pose along it.
  loc_exclude_.clear();
  if (tracking_on_)
    for (const MovingObstacle& t : tracking_.obstacles(p.scan->stamp))
      loc_exclude_.push_back(ExclusionDisc{t.position, t.bounding_radius() + o.inlier_m});
  const ScanMatch m = matcher_.match(*p.scan, corrected, o, &pose, loc_exclude_);
  if (!m.ok) return corrected;
  ++loc_matches_;
  // The correction moves by `gain` of this match's: one noisy match moves it part way.
  loc_.x += o.gain * (m.pose.x - corrected.x);
  loc_.y += o.gain * (m.pose.y - corrected.y);
  loc_.theta = wrap_angle(loc_.theta + o.gain * wrap_angle(m.pose.theta - corrected.theta));
  return Pose2{pose.x + loc_.x, pose.y + loc_.y, wrap_angle(pose.theta + loc_.theta)};
}

}  // namespace chargenav
