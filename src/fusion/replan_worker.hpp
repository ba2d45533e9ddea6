#pragma once
/// The worker thread of FusedController's off-cycle re-plans (ReplanMode::next_cycle
/// and background; docs/embedding.md, "Re-planning off the control cycle").
///
/// One job at a time. The controller's thread fills the job's snapshot (the known map,
/// its distance field, the recovery's blocks, the pose) while the worker is idle, then
/// submit()s it; the worker plans on the snapshot alone, so step() may change the
/// KnownMap meanwhile. The snapshot's storage is reused by every job (an assignment
/// into the same vectors), and the GlobalPlanner, a PipelineGlobalPlanner with its kept
/// PlanPipeline included, sees the same map object changed in place every time, so
/// the pipeline's obstacle fields are still updated locally (MapFields::update).
/// Destruction stops the thread and joins it (after the running plan returns; its
/// result is dropped).
#include <condition_variable>
#include <exception>
#include <mutex>
#include <span>
#include <stop_token>
#include <thread>
#include <vector>

#include "chargenav/fusion/fused_controller.hpp"

namespace chargenav::detail {

/// The plan from `from` to `goal` on `known` (with `field` its DistanceField) by
/// `planner`, with the cells `blocks` blocked in a copy of the map (except those within
/// inflation_m + one cell of `from` or `goal`, so the plan can leave and end); should the
/// blocks cut every way, the plan without them. What FusedController::plan_from_ does
/// on its own thread and the worker on the snapshot.
GlobalPlan plan_with_blocks(GlobalPlanner& planner, const GridMap& known, const DistanceField& field,
                            std::span<const Cell> blocks, Vec2 from, Vec2 goal, const RobotModel& robot,
                            const FusionOptions& opt, double inflation_m);

/// What a job plans from: a copy of the controller's state at the trigger.
struct ReplanJob {
  GridMap map;
  DistanceField field;
  std::vector<Cell> blocks;
  Vec2 goal{};
  Pose2 pose{};      ///< the pose at the trigger (the plan starts at its position)
  double t = 0.0;    ///< the time of the trigger
  PlanReason reason = PlanReason::blocked;
};

class ReplanWorker {
 public:
  /// Starts the thread; `robot` and `opt` are copied (the controller's never change).
  ReplanWorker(const RobotModel& robot, const FusionOptions& opt, double inflation_m);
  /// Stops and joins the thread (a running plan is finished first and dropped).
  ~ReplanWorker();
  ReplanWorker(const ReplanWorker&) = delete;
  ReplanWorker& operator=(const ReplanWorker&) = delete;

  /// The job to fill before submit(). Only while !pending() (the worker reads it then).
  ReplanJob& job() noexcept { return job_; }
  /// Plans job() with `planner` on the worker thread (which calls planner.plan()
  /// until it returns; the planner must not be called elsewhere meanwhile).
  void submit(GlobalPlanner& planner);
  /// A job was submitted and its result not yet taken.
  bool pending() const;
  /// The pending job's plan is done (take() will not wait).
  bool done() const;
  /// Waits for the pending job and returns its plan; rethrows what the planner threw.
  GlobalPlan take();
  /// Waits for the pending job, if any, and drops its result (a plan made inside a call
  /// replaces it).
  void discard();

 private:
  enum class State { idle, queued, done };
  void run_(std::stop_token stop);

  RobotModel robot_;
  FusionOptions opt_;
  double inflation_m_ = 0.0;
  ReplanJob job_;
  GlobalPlanner* planner_ = nullptr;
  GlobalPlan result_;
  std::exception_ptr error_;
  mutable std::mutex m_;
  std::condition_variable_any cv_;
  State state_ = State::idle;
  /// Last: started after the members above exist, stopped and joined before they go.
  std::jthread thread_;
};

}  // namespace chargenav::detail
