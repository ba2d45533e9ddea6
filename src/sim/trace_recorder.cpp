#include "trace_recorder.hpp"

#include <algorithm>

#include "chargenav/robot/kinematics.hpp"

namespace chargenav::detail {

namespace {

/// Every `stride`-th rollout position of `tr`, and its last one.
std::vector<Vec2> kept_positions(const Trajectory& tr, int stride) {
  std::vector<Vec2> out;
  const std::size_t n = tr.poses.size();
  for (std::size_t k = 0; k < n; k += static_cast<std::size_t>(stride)) out.push_back(tr.poses[k].position());
  if (n > 0 && (n - 1) % static_cast<std::size_t>(stride) != 0) out.push_back(tr.poses[n - 1].position());
  return out;
}

}  // namespace

std::vector<int> pick_candidates(const DwaResult& d, int max) {
  std::vector<int> out;
  const int n = static_cast<int>(d.candidates.size());
  if (max <= 0 || n == 0) return out;
  std::vector<char> taken(static_cast<std::size_t>(n), 0);
  auto take = [&](int i) {
    if (static_cast<int>(out.size()) < max && !taken[static_cast<std::size_t>(i)]) {
      taken[static_cast<std::size_t>(i)] = 1;
      out.push_back(i);
    }
  };
  if (d.chosen >= 0) take(d.chosen);
  std::vector<int> adm;
  for (int i = 0; i < n; ++i)
    if (d.candidates[static_cast<std::size_t>(i)].admissible) adm.push_back(i);
  std::sort(adm.begin(), adm.end(), [&](int a, int b) {
    return d.candidates[static_cast<std::size_t>(a)].total > d.candidates[static_cast<std::size_t>(b)].total;
  });
  for (std::size_t k = 0; k < adm.size() && static_cast<int>(out.size()) < (max + 1) / 2; ++k) take(adm[k]);
  const int rest = max - static_cast<int>(out.size());
  if (rest > 0) {
    const double stride = static_cast<double>(n) / rest;
    for (int k = 0; k < rest; ++k) take(std::min(n - 1, static_cast<int>(k * stride)));
  }
  return out;
}

void TraceRecorder::on_plan(double t, PlanReason reason, const GlobalPlan& plan) {
  trace_.plans.push_back(TracePlan{t, reason, plan});
  if (reason != PlanReason::initial) {
    TraceEvent e;
    e.type = TraceEvent::Type::replan;
    e.t = t;
    e.reason = reason;
    e.found = plan.found;
    trace_.events.push_back(e);
  }
}

void TraceRecorder::on_step(double t, const Pose2& pose, const Twist2& twist, const ControlStep& step,
                            const DwaResult& dr) {
  const RobotModel& robot = trace_.robot;
  TraceStep s;
  s.t = t;
  s.pose = truth_.value_or(pose);
  if (truth_ && (truth_->x != pose.x || truth_->y != pose.y || truth_->theta != pose.theta)) s.estimate = pose;
  truth_.reset();
  s.twist = twist;
  s.command = step.command;
  if (robot.kind == DriveKind::mecanum) {
    const MecanumWheels w = mecanum_inverse(robot.mecanum, step.command);
    s.wheels = {w[0], w[1], w[2], w[3]};
  } else {
    const DiffWheels w = diff_inverse(robot.diff, step.command);
    s.wheels = {w.left, w.right};
  }
  s.target = step.target;
  s.key_index = step.key_index;
  s.plan_index = trace_.plans.size() - 1;
  s.path_s = step.path_s;
  s.dwa_status = step.dwa_status;
  s.mode = step.mode;
  s.recovery_action = step.recovery_action;
  s.heading_error = std::abs(wrap_angle(pose.theta - trace_.task.goal.theta));
  s.heading_weight = step.heading_weight;
  s.moving.assign(moving_.begin(), moving_.end());
  s.seen.assign(seen_.begin(), seen_.end());
  if (record_tracked_) s.tracked.assign(step.moving.begin(), step.moving.end());
  s.revealed.assign(revealed_.begin(), revealed_.end());
  s.marks.assign(step.mark_changes.begin(), step.mark_changes.end());
  if (dr.chosen >= 0) s.chosen = kept_positions(dr.trajectory(dr.chosen), 1);
  for (const int i : pick_candidates(dr, trace_.options.max_candidates)) {
    const DwaCandidate& c = dr.candidates[static_cast<std::size_t>(i)];
    s.candidates.push_back(TraceCandidate{c.twist, c.total, c.admissible, c.raw, c.normalised, c.min_clearance,
                                          kept_positions(dr.trajectory(i), trace_.options.pose_stride)});
  }
  s.candidate_count = dr.candidates.size();
  trace_.steps.push_back(std::move(s));
}

void TraceRecorder::on_recovery(double t, const RecoveryEvent& event) {
  TraceEvent e;
  e.type = TraceEvent::Type::recovery;
  e.t = t;
  e.recovery = event;
  e.pose = event.pose;
  trace_.events.push_back(e);
}

void TraceRecorder::on_collision(double t, bool with_static, const ContactCause& cause, const Twist2& twist,
                                 const Pose2& pose) {
  TraceEvent e;
  e.type = TraceEvent::Type::collision;
  e.t = t;
  e.with_static = with_static;
  e.active = cause.active;
  e.robot_closing_m = cause.closing_m;
  e.twist = twist;
  e.pose = pose;
  trace_.events.push_back(e);
}

}  // namespace chargenav::detail
