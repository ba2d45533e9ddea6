#pragma once
/// When a goal is reached and when a robot makes no progress: two small checkers (Nav2's
/// GoalChecker / ProgressChecker split), used by FusedController (goal_reached(), the
/// no_progress re-plan trigger) and by run_episode()'s end checks (goal, stuck).
#include "chargenav/core/geometry.hpp"

namespace chargenav {

/// The goal of a FusedController and when it counts as reached.
struct ControllerGoal {
  Pose2 pose{};
  /// The heading is a goal condition (within heading_tolerance_rad); otherwise only the
  /// position is (Scenario::goal_heading).
  bool heading = false;
  double tolerance_m = 0.3;  ///< EpisodeOptions::goal_tolerance_m
  double heading_tolerance_rad = 10.0 * 3.14159265358979323846 / 180.0;
  /// Throws InvalidInput naming the field (non-finite pose, non-positive tolerance).
  void validate() const;
};

/// Goal reached: the position within ControllerGoal::tolerance_m and, when the goal has
/// a heading, the heading within heading_tolerance_rad.
class GoalChecker {
 public:
  GoalChecker() = default;
  /// Validates the goal (ControllerGoal::validate()).
  explicit GoalChecker(const ControllerGoal& goal);
  bool reached(const Pose2& pose) const noexcept;
  /// |wrap(pose.theta - goal.theta)|.
  double heading_error(const Pose2& pose) const noexcept;
  const ControllerGoal& goal() const noexcept { return goal_; }

 private:
  ControllerGoal goal_{};
};

/// Progress: a measure that should grow (the arc length along the path; minus the
/// distance to the goal) counts as progress when it exceeds its best by more than
/// `min_progress`; stalled() says that none came for `time_s` (0 = never stalled).
class ProgressChecker {
 public:
  ProgressChecker() = default;
  ProgressChecker(double min_progress, double time_s) noexcept : min_(min_progress), time_s_(time_s) {}
  /// Starts again: `best` as the best measure, at time t.
  void reset(double t, double best) noexcept {
    best_ = best;
    t_best_ = t;
  }
  /// Restarts the clock at t (the best measure kept): e.g. after a re-plan or a recovery action.
  void restart(double t) noexcept { t_best_ = t; }
  /// Takes the measure at t; true (and it is the new best, at t) when it is progress.
  bool update(double t, double value) noexcept {
    if (!(value > best_ + min_)) return false;
    best_ = value;
    t_best_ = t;
    return true;
  }
  /// No progress for time_s (> 0) up to t.
  bool stalled(double t) const noexcept { return time_s_ > 0.0 && t - t_best_ >= time_s_; }
  double best() const noexcept { return best_; }
  double best_time() const noexcept { return t_best_; }

 private:
  double min_ = 0.0, time_s_ = 0.0;
  double best_ = 0.0, t_best_ = 0.0;
};

}  // namespace chargenav
