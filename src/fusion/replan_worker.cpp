/// FusedController's off-cycle re-plans (ReplanMode::next_cycle and background): the
/// worker thread (replan_worker.hpp) and the controller's side of it (hand a snapshot
/// to the worker, adopt its plan, drop it before a plan made inside a call).
#include "fusion/replan_worker.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace chargenav {

namespace detail {

GlobalPlan plan_with_blocks(GlobalPlanner& planner, const GridMap& known, const DistanceField& field,
                            std::span<const Cell> blocks, Vec2 from, Vec2 goal, const RobotModel& robot,
                            const FusionOptions& opt, double inflation_m) {
  if (blocks.empty()) return planner.plan({known, field, from, goal, robot, opt});
  // NB: the blocks go into a copy; the known map (and the truth) never see them. The
  // robot's and the goal's surroundings stay as known, so the plan can leave and end.
  GridMap g = known;
  const double keep = inflation_m + g.resolution();
  for (const Cell& c : blocks) {
    const Vec2 cc = g.cell_center(c);
    if (distance(cc, from) > keep && distance(cc, goal) > keep) g.set_blocked(c, true);
  }
  const DistanceField blocked_field = DistanceField::compute(g);
  GlobalPlan gp = planner.plan({g, blocked_field, from, goal, robot, opt});
  if (!gp.found) gp = planner.plan({known, field, from, goal, robot, opt});
  return gp;
}

ReplanWorker::ReplanWorker(const RobotModel& robot, const FusionOptions& opt, double inflation_m)
    : robot_(robot), opt_(opt), inflation_m_(inflation_m), thread_([this](std::stop_token st) { run_(st); }) {}

// NB: thread_ is the last member: its destructor requests the stop (which wakes the
// wait in run_) and joins before anything the thread reads goes.
ReplanWorker::~ReplanWorker() = default;

void ReplanWorker::submit(GlobalPlanner& planner) {
  {
    const std::lock_guard lk(m_);
    if (state_ != State::idle) throw std::logic_error("ReplanWorker::submit: a job is pending");
    planner_ = &planner;
    state_ = State::queued;
  }
  cv_.notify_all();
}

bool ReplanWorker::pending() const {
  const std::lock_guard lk(m_);
  return state_ != State::idle;
}

bool ReplanWorker::done() const {
  const std::lock_guard lk(m_);
  return state_ == State::done;
}

GlobalPlan ReplanWorker::take() {
  std::unique_lock lk(m_);
  if (state_ == State::idle) throw std::logic_error("ReplanWorker::take: no job pending");
  cv_.wait(lk, [&] { return state_ == State::done; });
  state_ = State::idle;
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
  return std::move(result_);
}

void ReplanWorker::discard() {
  std::unique_lock lk(m_);
  if (state_ == State::idle) return;
  cv_.wait(lk, [&] { return state_ == State::done; });
  state_ = State::idle;
  error_ = nullptr;
  result_ = GlobalPlan{};
}

void ReplanWorker::run_(std::stop_token stop) {
  std::unique_lock lk(m_);
  for (;;) {
    if (!cv_.wait(lk, stop, [&] { return state_ == State::queued; })) return;  // stopped
    // NB: the job and the planner are the worker's until state_ is done: the
    // controller's thread touches neither meanwhile (job() only while !pending()).
    lk.unlock();
    GlobalPlan r;
    std::exception_ptr e;
    try {
      r = plan_with_blocks(*planner_, job_.map, job_.field, job_.blocks, job_.pose.position(), job_.goal, robot_, opt_,
                           inflation_m_);
    } catch (...) {
      e = std::current_exception();
    }
    lk.lock();
    result_ = std::move(r);
    error_ = e;
    state_ = State::done;
    cv_.notify_all();
  }
}

}  // namespace detail

FusedController::~FusedController() { worker_.reset(); }  // joins a running plan first

void FusedController::set_global_planner(GlobalPlanner* planner) {
  drop_replan_();
  planner_ = planner != nullptr ? planner : &builtin_;
}

bool FusedController::replan_pending() const { return worker_ != nullptr && worker_->pending(); }

void FusedController::drop_replan_() {
  if (worker_ != nullptr) worker_->discard();
}

void FusedController::request_replan_(double t, PlanReason why, const Pose2& pose, ControlStep& out) {
  if (worker_ == nullptr) worker_ = std::make_unique<detail::ReplanWorker>(robot_, opt_, inflation_m_);
  // The snapshot: assigned into the job's storage (no allocation once it has grown);
  // the worker reads nothing of the controller's.
  detail::ReplanJob& j = worker_->job();
  j.map = map_.grid();
  j.field = map_.update_field();
  j.blocks = rec_blocks_;
  j.goal = goal_.pose.position();
  j.pose = pose;
  j.t = t;
  j.reason = why;
  worker_->submit(*planner_);
  last_replan_ = t;
  revealed_since_.clear();
  out.replan_started = true;
  if (!out.replanned) out.replan_reason = why;  // NB: a step that adopts one keeps its reason
}

bool FusedController::adopt_replan_(double t, const Pose2& pose, ControlStep& out) {
  if (!worker_->pending()) return false;
  if (opt_.replan.mode == ReplanMode::background && !worker_->done()) return false;
  GlobalPlan np = worker_->take();  // next_cycle: waits for it
  const detail::ReplanJob& j = worker_->job();
  if (observer_ != nullptr) observer_->on_plan(t, j.reason, np);
  const bool found = np.found;
  adopt_plan_(t, j.reason, std::move(np), out);
  if (found) {
    // NB: the plan starts where the robot was at the trigger, a cycle or more ago: the
    // robot's projection on it is searched as far along as it may have come since, so
    // tracking (and the key point, advanced by track_progress_) starts where it is.
    const double moved = distance(pose.position(), j.pose.position());
    path_s_ = path_.project(pose.position(), 0.0, moved + std::max(2.0, 3.0 * reach_m_)).s;
    progress_.reset(t, path_s_);
  }
  return true;
}

std::span<const Cell> FusedController::trigger_cells_(std::span<const Cell> revealed, bool adopted) {
  if (worker_ == nullptr || (!adopted && !worker_->pending())) return revealed;
  // NB: the cells sensed after the snapshot are not in the adopted plan's map: its
  // blocked trigger looks at them all, once, in the step that adopts it.
  revealed_since_.insert(revealed_since_.end(), revealed.begin(), revealed.end());
  return adopted ? std::span<const Cell>(revealed_since_) : revealed;
}

}  // namespace chargenav
