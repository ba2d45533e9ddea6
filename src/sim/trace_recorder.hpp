#pragma once
/// Records an EpisodeTrace through the FusedController's observer (run_episode's
/// tracing; private to the sim module).
#include <optional>
#include <span>
#include <vector>

#include "chargenav/sim/episode.hpp"
#include "chargenav/fusion/fused_controller.hpp"

namespace chargenav::detail {

class TraceRecorder final : public FusedControllerObserver {
 public:
  /// Fills `trace` (its scenario, options and header are set by the caller).
  explicit TraceRecorder(EpisodeTrace& trace) : trace_(trace) {}

  /// What the episode knows about the coming step and the controller does not: every
  /// moving obstacle's true state, the indices of those seen, the cells sensed.
  void set_world(std::span<const MovingObstacle> moving, std::span<const int> seen, std::span<const Cell> revealed) {
    moving_ = moving;
    seen_ = seen;
    revealed_ = revealed;
  }
  /// Records, per step, the obstacles the controller's DWA judged (TraceStep::tracked):
  /// set when they are the tracker's and not the truth (lidar perception).
  void record_tracked(bool on) { record_tracked_ = on; }
  /// The true pose of the coming step (the controller is told an estimate).
  void set_truth(const Pose2& pose) { truth_ = pose; }
  /// The wall time of the last recorded step.
  void set_cycle_time(double seconds) {
    if (!trace_.steps.empty()) trace_.steps.back().cycle_time_s = seconds;
  }
  void on_plan(double t, PlanReason reason, const GlobalPlan& plan) override;
  void on_step(double t, const Pose2& pose, const Twist2& twist, const ControlStep& step,
               const DwaResult& dwa) override;
  void on_recovery(double t, const RecoveryEvent& event) override;
  void on_collision(double t, bool with_static, const ContactCause& cause, const Twist2& twist, const Pose2& pose);

 private:
  EpisodeTrace& trace_;
  std::span<const MovingObstacle> moving_{};
  std::span<const int> seen_{};
  std::span<const Cell> revealed_{};
  std::optional<Pose2> truth_;
  bool record_tracked_ = false;
};

/// The candidates kept in a trace step: the chosen one, the best admissible ones, then
/// evenly spread others (the shape of the window), up to `max`.
std::vector<int> pick_candidates(const DwaResult& d, int max);

}  // namespace chargenav::detail
