#pragma once
/// Multi-object tracking of detections (docs/perception.md, "Tracking"), after Nav2's
/// kf_hungarian_tracker (navigation2_dynamic): one constant-velocity Kalman filter per
/// track, detections associated to tracks by the Hungarian algorithm on a gated
/// squared Mahalanobis cost, tracks confirmed after a few hits and deleted after a few
/// misses.
///
/// Model per track: state s = (x, y, vx, vy) in the world frame, continuous white
/// acceleration noise of spectral density q = accel_sigma^2 per axis, measurement
/// z = (x, y) + noise of std measurement_sigma_m per axis. Equations: docs/perception.md.
///
/// NB: the filter runs in Eigen inside the sources; this header does not include it.
#include <array>
#include <span>
#include <vector>

#include "chargenav/core/geometry.hpp"
#include "chargenav/perception/assignment.hpp"
#include "chargenav/perception/clustering.hpp"

namespace chargenav {

struct TrackerOptions {
  /// Std of a detection's position per axis (m): lidar range noise plus the scatter
  /// of a cluster's centroid as the object turns. > 0.
  double measurement_sigma_m = 0.05;
  /// sqrt of the white acceleration's spectral density q (m/s^(3/2)): over dt the
  /// velocity random-walks by accel_sigma * sqrt(dt) per axis. 1.0 follows people and
  /// carts that start, stop and turn within a second; a smaller value smooths
  /// velocity better for objects that move straight. >= 0.
  double accel_sigma = 1.0;
  /// Std of a new track's velocity per axis (m/s): a new track starts at rest, and
  /// walking speed is ~1 m/s. > 0.
  double initial_velocity_sigma = 1.0;
  /// Gate on the squared Mahalanobis distance of the innovation: 9.21 is the chi-square
  /// 99 % quantile for 2 dof (Bar-Shalom's validation region). > 0.
  double gate_chi2 = 9.21;
  /// Gate on the Euclidean innovation (m): keeps a coasting track whose covariance has
  /// grown from reaching across the room. > 0.
  double gate_distance_m = 1.0;
  /// A track is confirmed at this many hits (the detection that starts it is hit 1). >= 1.
  int confirm_hits = 3;
  /// A confirmed track is deleted at this many consecutive misses (5 = 0.5 s at 10 Hz). >= 1.
  int max_misses = 5;
  /// A tentative (not yet confirmed) track is deleted at this many consecutive misses:
  /// 1 (default) drops clutter at once; confirmation then needs confirm_hits
  /// consecutive hits. 1..max_misses.
  int tentative_max_misses = 1;
  /// At most this many tracks at once; detections that would start more are ignored
  /// (in their order). 1..4096 (the track list is reserved at this size up front, so
  /// it never reallocates: ~300 bytes per track).
  int max_tracks = 64;
  /// Weight of a new detection's radius in the track's smoothed radius (exponential
  /// smoothing). In (0, 1].
  double radius_smoothing = 0.3;
  /// Throws InvalidInput naming the field ("tracker.confirm_hits: expected ...").
  void validate() const;
};

/// One tracked object. NB: position, velocity and the covariances are the filter's
/// estimate at the tracker's stamp() (every track is predicted to each update's stamp);
/// position_cov and velocity_cov are the 2x2 diagonal blocks of cov.
struct Track {
  int id = 0;                            ///< unique, increasing, never reused
  Vec2 position{};                       ///< estimated position (m)
  Vec2 velocity{};                       ///< estimated velocity (m/s)
  std::array<double, 4> position_cov{};  ///< row-major 2x2 (m^2)
  std::array<double, 4> velocity_cov{};  ///< row-major 2x2 ((m/s)^2)
  std::array<double, 16> cov{};          ///< row-major 4x4 of (x, y, vx, vy)
  double radius = 0.0;                   ///< smoothed detection radius (m)
  int hits = 0;                          ///< detections associated so far
  int misses = 0;                        ///< consecutive updates without a detection
  bool confirmed = false;                ///< reached confirm_hits (stays true)
  double first_stamp = 0.0;              ///< stamp of the detection that started it (s)
  double last_stamp = 0.0;               ///< stamp of its last associated detection (s)
};

/// A track's position extrapolated to a later time under the motion model.
struct TrackPrediction {
  Vec2 position{};                       ///< (m)
  std::array<double, 4> position_cov{};  ///< row-major 2x2 (m^2), process noise included
};

class MultiObjectTracker {
 public:
  /// Throws InvalidInput when `opt` does not validate().
  explicit MultiObjectTracker(const TrackerOptions& opt = {});

  /// One cycle at `stamp` (s): predicts every track to `stamp`, associates
  /// `detections` to tracks (Hungarian on the gated squared Mahalanobis cost, the
  /// confirmed tracks first, then the tentative ones on the detections left over),
  /// updates the associated tracks, counts a miss on the others, deletes the tracks
  /// past their miss limit, and starts a tentative track at each detection left over.
  /// Deterministic. NB: after warm-up (tracks and detections no more than seen
  /// before) it does not allocate. Throws InvalidInput for a stamp that is not finite
  /// or is before the previous update's, or a detection whose position or radius is
  /// not finite; the tracker is unchanged then.
  void update(double stamp, std::span<const Detection> detections);

  /// Live tracks (tentative and confirmed), in creation order (increasing id); valid
  /// until the next update().
  std::span<const Track> tracks() const noexcept { return tracks_; }
  /// The stamp of the last update() (-infinity before the first).
  double stamp() const noexcept { return stamp_; }
  const TrackerOptions& options() const noexcept { return options_; }

  /// `track` (one of tracks()) extrapolated to time t >= stamp() under the constant
  /// velocity model: what a planner should avoid at t. Throws InvalidInput for a t
  /// before stamp() or not finite.
  TrackPrediction predict(const Track& track, double t) const;

  /// Drops every track; ids keep counting (never reused).
  void clear() noexcept;

 private:
  TrackerOptions options_;
  std::vector<Track> tracks_;
  double stamp_;
  int next_id_ = 1;
  std::vector<double> cost_;        ///< tracks x detections, row-major
  std::vector<double> stage_cost_;  ///< one cascade stage's rows of cost_
  std::vector<int> stage_rows_;     ///< the tracks of that stage
  std::vector<int> match_;          ///< per track: its detection or -1
  std::vector<char> detection_used_;
  AssignmentWorkspace assignment_;
};

}  // namespace chargenav
