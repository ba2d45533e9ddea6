#include "chargenav/fusion/fused_controller.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "chargenav/core/error.hpp"
#include "chargenav/core/options.hpp"
#include "chargenav/local/goal_approach.hpp"
#include "chargenav/robot/footprint.hpp"
#include "chargenav/robot/motion.hpp"
#include "fusion/replan_worker.hpp"

namespace chargenav {

namespace {

using Clock = std::chrono::steady_clock;

/// The observer of an unobserved controller: every hook is empty and inlined away.
struct NoObserver {
  void on_plan(double, PlanReason, const GlobalPlan&) {}
  void on_step(double, const Pose2&, const Twist2&, const ControlStep&, const DwaResult&) {}
  void on_recovery(double, const RecoveryEvent&) {}
};

/// The action after `a` in the sequence (replan is the last: none).
RecoveryAction next_action(RecoveryAction a) noexcept {
  switch (a) {
    case RecoveryAction::clear: return RecoveryAction::back_up;
    case RecoveryAction::back_up: return RecoveryAction::rotate;
    case RecoveryAction::rotate: return RecoveryAction::replan;
    default: return RecoveryAction::none;
  }
}

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

}  // namespace

std::string_view to_string(PlanReason r) noexcept {
  switch (r) {
    case PlanReason::initial: return "initial";
    case PlanReason::blocked: return "blocked";
    case PlanReason::no_admissible: return "no_admissible";
    case PlanReason::no_progress: return "no_progress";
    case PlanReason::recovery: return "recovery";
  }
  return "?";
}

std::string_view to_string(ControlMode m) noexcept {
  switch (m) {
    case ControlMode::dwa: return "dwa";
    case ControlMode::approach: return "approach";
    case ControlMode::rotate: return "rotate";
    case ControlMode::recovery: return "recovery";
  }
  return "?";
}

void ControllerSetup::validate() const {
  if (std::isnan(control_period_s))
    throw InvalidInput("setup.control_period_s is missing: give the period (s) step() is called at");
  require_positive(control_period_s, "setup.control_period_s");
  if (dwa_factor < 0)
    throw InvalidInput("setup.dwa_factor = " + std::to_string(dwa_factor) +
                       ": expected 0 (derived from the map, dwa_map_factor()) or a factor >= 1");
}

namespace {

/// The options with the setup's control period (validated first: the members below are
/// built from them).
FusionOptions with_period(const FusionOptions& options, const ControllerSetup& setup) {
  setup.validate();
  FusionOptions o = options;
  o.dwa.control_period_s = setup.control_period_s;
  o.validate();
  return o;
}

/// The known map with its DWA copy setup.dwa_factor times finer (0: dwa_map_factor()).
KnownMap known_map_of(GridMap known, const ControllerSetup& setup) {
  const int k = setup.dwa_factor > 0 ? setup.dwa_factor : dwa_map_factor(known, setup.dwa_map);
  return KnownMap(std::move(known), k);
}

}  // namespace

FusedController::FusedController(const RobotModel& robot, const FusionOptions& options, GridMap known,
                                 const ControllerGoal& goal, const ControllerSetup& setup)
    : robot_(robot),
      opt_(with_period(options, setup)),
      goal_(goal),
      goal_check_(goal),
      map_(known_map_of(std::move(known), setup)),
      dwa_(robot, opt_.dwa),
      rec_monitor_(opt_.recovery),
      tracking_(opt_.tracking) {
  goal_.validate();
  inflation_m_ = inflation_radius(robot_, opt_.inflation);
  reach_m_ = opt_.reach_radius_m > 0.0
                 ? opt_.reach_radius_m
                 : std::max(2.0 * map_.grid().resolution(), bounding_radius(covering_circles(robot_.footprint)));
}

void FusedController::set_goal(const ControllerGoal& goal) {
  goal_check_ = GoalChecker(goal);  // validates
  drop_replan_();
  goal_ = goal;
  plan_ = GlobalPlan{};
  path_ = GlobalPath{};
}

void FusedController::journal_begin_() noexcept {
  if (!mark_changes_sent_) return;
  mark_changes_.clear();
  mark_changes_sent_ = false;
}

void FusedController::journal_(std::span<const Cell> cells, bool marked) {
  for (const Cell& c : cells) mark_changes_.push_back(MarkChange{c, marked});
}

std::span<const Cell> FusedController::perceive_(const Perception& p, const Pose2& pose) {
  journal_begin_();
  // NB: the scan is tracked against the known map before its returns are marked in it.
  if (p.odom_pose != nullptr) tracking_.set_frame(pose, *p.odom_pose);
  if (p.scan == nullptr) {
    if (!p.detections.empty()) {
      tracking_.process(p.detections_stamp, p.detections);
      tracking_on_ = true;
    }
    return map_.add_obstacles(p.obstacle_cells);
  }
  if (!tracking_on_ && opt_.tracking.field_exact_below_m < map_.exact_below_m())
    map_.lower_exact_below(opt_.tracking.field_exact_below_m);
  if (opt_.tracking.explain_mark_age_s > 0.0) tracking_.process(*p.scan, pose, map_, p.odom_pose);
  else tracking_.process(*p.scan, pose, map_.dwa_grid(), map_.dwa_field(), p.odom_pose);
  tracking_on_ = true;
  // NB: the marks tracks left behind go first, so that this scan marks what is there.
  if (!tracking_.released_marks().empty()) journal_(map_.clear_cells(tracking_.released_marks()), false);
  // NB: the scan's returns of moving (or not yet known) tracks are not marked.
  const ScanChanges ch = map_.integrate_scan(*p.scan, pose, opt_.tracking.marking, tracking_.no_mark());
  journal_(ch.cleared, false);
  journal_(ch.marked, true);
  perceived_.assign(ch.marked.begin(), ch.marked.end());
  const std::span<const Cell> added = map_.add_obstacles(p.obstacle_cells);
  perceived_.insert(perceived_.end(), added.begin(), added.end());
  return perceived_;
}

std::span<const MovingObstacle> FusedController::moving_(double t, const Perception& p) {
  // NB: with a command latency the DWA plans from the state `ahead` seconds from now:
  // the obstacles are predicted as far (tracks by their filter, exact ones at constant
  // velocity).
  const double ahead = static_cast<double>(in_flight_.size()) * opt_.dwa.control_period_s;
  if (!tracking_on_ && ahead == 0.0) return p.moving;
  moving_buf_.assign(p.moving.begin(), p.moving.end());
  for (MovingObstacle& o : moving_buf_) o.position = o.position_at(ahead);
  if (tracking_on_) {
    const std::span<const MovingObstacle> tracks = tracking_.obstacles(t + ahead);
    moving_buf_.insert(moving_buf_.end(), tracks.begin(), tracks.end());
  }
  return moving_buf_;
}

Pose2 FusedController::smooth_pose_(double t, const Pose2& pose, const Perception& p) {
  if (p.odom_pose == nullptr || !(opt_.pose_smoothing_s > 0.0)) return pose;
  // The measured correction of the odometry pose, taken at the robot (a position and a
  // heading offset: no lever arm from the frame's origin enters it).
  const Pose2& odom = *p.odom_pose;
  const Pose2 e{pose.x - odom.x, pose.y - odom.y, wrap_angle(pose.theta - odom.theta)};
  if (!corr_set_) {
    corr_ = e;
    corr_set_ = true;
  } else {
    // NB: an exponential filter of time constant pose_smoothing_s (per-step weight
    // dt / tau, at most 1): white localisation noise averages out, slow drift is followed.
    const double a = std::min(1.0, std::max(0.0, t - corr_t_) / opt_.pose_smoothing_s);
    corr_.x += a * (e.x - corr_.x);
    corr_.y += a * (e.y - corr_.y);
    corr_.theta = wrap_angle(corr_.theta + a * wrap_angle(e.theta - corr_.theta));
  }
  corr_t_ = t;
  return Pose2{odom.x + corr_.x, odom.y + corr_.y, wrap_angle(odom.theta + corr_.theta)};
}

bool FusedController::start(double t, const Pose2& pose_in, const Perception& perception) {
  corr_set_ = false;
  // NB: the robot stands at the start: nothing is in flight.
  in_flight_.assign(static_cast<std::size_t>(opt_.command_latency_cycles), Twist2{});
  in_flight_next_ = 0;
  const Pose2 pose = localise_(smooth_pose_(t, pose_in, perception), perception);
  if (observer_ != nullptr) return start_(t, pose, perception, *observer_);
  NoObserver none;
  return start_(t, pose, perception, none);
}

ControlStep FusedController::step(double t, const Pose2& pose_in, const Twist2& twist, const Perception& perception) {
  const Pose2 pose = localise_(smooth_pose_(t, pose_in, perception), perception);
  // NB: the scan is integrated through the pose it was taken at; everything else (the
  // path, the DWA, the recovery) works on the state the next command will meet.
  const State ahead = predict_ahead_(pose, twist);
  ControlStep out;
  if (observer_ != nullptr) {
    out = step_(t, pose, ahead.pose, ahead.twist, perception, *observer_);
  } else {
    NoObserver none;
    out = step_(t, pose, ahead.pose, ahead.twist, perception, none);
  }
  out.pose = pose;
  if (!in_flight_.empty()) {
    in_flight_[in_flight_next_] = out.command;
    in_flight_next_ = (in_flight_next_ + 1) % in_flight_.size();
  }
  return out;
}

FusedController::State FusedController::predict_ahead_(const Pose2& pose, const Twist2& twist) const {
  State s{pose, twist};
  const double T = opt_.dwa.control_period_s;
  constexpr int kSub = 4;  // NB: the motors ramp within a period; a few sub-steps follow the ramp
  for (std::size_t k = 0; k < in_flight_.size(); ++k) {
    const Twist2& cmd = in_flight_[(in_flight_next_ + k) % in_flight_.size()];  // oldest first
    for (int i = 0; i < kSub; ++i) {
      s.twist = accelerate_toward(robot_, s.twist, cmd, T / kSub);
      if (!robot_.holonomic()) s.twist.vy = 0.0;
      s.pose = integrate_twist(s.pose, s.twist, T / kSub);
    }
  }
  return s;
}

template <class Observer>
bool FusedController::start_(double t, const Pose2& pose, const Perception& p, Observer& obs) {
  (void)perceive_(p, pose);
  rec_blocks_.clear();
  plan_ = plan_from_(pose.position());
  obs.on_plan(t, PlanReason::initial, plan_);
  reset_tracking_(t);
  return plan_.found;
}

void FusedController::set_plan(double t, GlobalPlan plan) {
  if (!plan.found) throw InvalidInput("set_plan: the plan is not found" + (plan.message.empty() ? std::string() : " (" + plan.message + ")"));
  if (plan.path.size() < 2 || plan.key_points.empty())
    throw InvalidInput("set_plan: the plan has " + std::to_string(plan.path.size()) + " path point(s) and " +
                       std::to_string(plan.key_points.size()) +
                       " key point(s); expected >= 2 and >= 1 (make_global_plan() makes them)");
  drop_replan_();
  rec_blocks_.clear();
  plan_ = std::move(plan);
  if (observer_ != nullptr) observer_->on_plan(t, PlanReason::initial, plan_);
  reset_tracking_(t);
}

void FusedController::reset_tracking_(double t) {
  path_ = GlobalPath(plan_.path);
  key_ = 0;
  path_s_ = 0.0;
  progress_ = ProgressChecker(opt_.replan.progress_min_m, opt_.replan.no_progress_s);
  progress_.reset(t, 0.0);
  no_adm_streak_ = 0;
  last_replan_ = -std::numeric_limits<double>::infinity();
  rotating_ = false;
  rec_monitor_.reset(t);
  rec_pending_ = false;
  rec_action_ = RecoveryAction::none;
  rec_attempts_ = 0;
  rec_progress_ = 0.0;
  rec_gave_up_ = false;
  rec_message_.clear();
  rec_last_ = RecoveryEvent{};
}

GlobalPlan FusedController::plan_from_(Vec2 from) {
  drop_replan_();  // NB: the planner is this thread's again
  const DistanceField& field = map_.update_field();
  return detail::plan_with_blocks(*planner_, map_.grid(), field, rec_blocks_, from, goal_.pose.position(), robot_,
                                  opt_, inflation_m_);
}

void FusedController::adopt_plan_(double t, PlanReason why, GlobalPlan np, ControlStep& out) {
  last_replan_ = t;
  out.replanned = true;
  out.replan_reason = why;
  out.replan_found = np.found;
  if (np.found) {  // NB: otherwise the old path is kept
    plan_ = std::move(np);
    path_ = GlobalPath(plan_.path);
    key_ = 0;
    path_s_ = 0.0;
    progress_.reset(t, 0.0);
  }
  progress_.restart(t);
  no_adm_streak_ = 0;
}

DwaContext FusedController::context_(const Pose2& pose, const Twist2& twist, const Perception& p) const {
  DwaContext ctx;
  ctx.pose = pose;
  ctx.velocity = twist;
  ctx.local_target = plan_.key_points[key_].point;
  ctx.goal = goal_.pose.position();
  ctx.path = &path_;
  ctx.path_hint_s = path_s_;
  (void)p;  // NB: this step's obstacles were taken from it once (step_moving_)
  ctx.obstacles = ObstacleView{&map_.dwa_grid(), &map_.dwa_field(), step_moving_};
  return ctx;
}

double FusedController::path_heading_(const Pose2& pose) const {
  const Vec2 ahead = path_.point_at(std::min(path_.length(), path_s_ + std::max(0.5, reach_m_)));
  const Vec2 d = ahead - pose.position();
  return norm(d) > 1e-6 ? std::atan2(d.y, d.x) : pose.theta;
}

double FusedController::footprint_clearance_(const Pose2& pose) const {
  const GridMap& g = map_.dwa_grid();
  const DistanceField& f = map_.dwa_field();
  const double c = std::cos(pose.theta), sn = std::sin(pose.theta);
  double out = std::numeric_limits<double>::infinity();
  for (const Circle& d : dwa_.footprint_circles()) {
    const Vec2 w{pose.x + c * d.center.x - sn * d.center.y, pose.y + sn * d.center.x + c * d.center.y};
    const Cell cell = g.world_to_cell(w);
    out = std::min(out, (g.in_bounds(cell) ? f.clearance(cell) : 0.0) - d.radius);
  }
  return out;
}

template <class Observer>
bool FusedController::begin_action_(double t, const Pose2& pose, const Twist2& twist, const Perception& p,
                                    Observer& obs, ControlStep& out) {
  const RecoveryOptions& ro = opt_.recovery;
  RecoveryEvent e;
  e.action = rec_action_;
  e.trigger = rec_trigger_;
  e.attempt = rec_attempts_;
  e.pose = pose;
  rec_t0_ = t;
  rec_cycles_ = 0;
  rec_pose0_ = pose;
  const DwaContext ctx = context_(pose, twist, p);
  switch (rec_action_) {
    case RecoveryAction::clear:
      e.ran = ro.clear_radius_m > 0.0;
      if (e.ran) {
        out.clear_radius_m = ro.clear_radius_m;
        // NB: the marks a lidar left near the robot are forgotten here (the next scans
        // mark what is really there); the ideal sensor's cells are the truth and stay.
        journal_(map_.clear_marks(pose.position(), ro.clear_radius_m), false);
      }
      break;
    case RecoveryAction::back_up: {
      // The body directions (8 for a holonomic base, forward and back otherwise) whose
      // whole segment is safe (the rollout of the twist that covers it in the horizon)
      // and whose first command is admissible; the one ending with the most clearance.
      e.ran = ro.back_up_m > 0.0 && choose_back_up_(ctx, pose, twist, e);
      break;
    }
    case RecoveryAction::rotate: {
      rec_theta_ = path_heading_(pose);
      const bool needed = std::abs(wrap_angle(rec_theta_ - pose.theta)) > ro.rotate_tolerance_deg * kDegToRad;
      e.ran = needed && dwa_.check(ctx, rotate_in_place_twist(robot_, pose, twist, rec_theta_,
                                                              opt_.dwa.control_period_s))
                                .status == DwaStatus::ok;
      break;
    }
    case RecoveryAction::replan: {
      // Block the narrowest point of the path ahead (where the footprint did not get
      // through) in the planner's copy, then plan from here.
      const Vec2 at = narrowest_point_ahead(path_, path_s_, ro.block_ahead_m, map_.grid(), map_.update_field());
      const Vec2 keep[] = {pose.position(), goal_.pose.position()};
      for (const Cell& c : cells_to_block(map_.grid(), at, ro.block_radius_m, keep, 0.0))
        if (std::find(rec_blocks_.begin(), rec_blocks_.end(), c) == rec_blocks_.end()) rec_blocks_.push_back(c);
      GlobalPlan np = plan_from_(pose.position());
      e.where = at;
      e.found = np.found;
      e.ran = true;
      rec_last_ = e;
      obs.on_recovery(t, e);
      obs.on_plan(t, PlanReason::recovery, np);
      adopt_plan_(t, PlanReason::recovery, std::move(np), out);
      out.recovery_ran |= 1u << static_cast<unsigned>(RecoveryAction::replan);
      return true;
    }
    default: break;
  }
  rec_last_ = e;
  obs.on_recovery(t, e);
  if (e.ran) out.recovery_ran |= 1u << static_cast<unsigned>(rec_action_);
  return e.ran;
}

bool FusedController::run_action_(double t, const Pose2& pose, const Twist2& twist, const Perception& p,
                                  DwaResult& dr) {
  const RecoveryOptions& ro = opt_.recovery;
  const double T = opt_.dwa.control_period_s;
  const bool late = t - rec_t0_ >= ro.action_timeout_s - 1e-9;
  const DwaContext ctx = context_(pose, twist, p);
  switch (rec_action_) {
    case RecoveryAction::clear:
      if (rec_cycles_ > 0) return false;
      dr = dwa_.check(ctx, accelerate_toward(robot_, twist, Twist2{}, T));  // stand while the sensor looks again
      return true;
    case RecoveryAction::back_up: {
      const double left = ro.back_up_m - distance(pose.position(), rec_pose0_.position());
      if (late || left <= 0.01) return false;
      const double v = std::min(ro.back_up_speed_mps, left / T);
      // NB: the body direction at the heading the action began with (it does not turn).
      const double a = rec_pose0_.theta - pose.theta;
      const Vec2 d{std::cos(a) * rec_dir_.x - std::sin(a) * rec_dir_.y,
                   std::sin(a) * rec_dir_.x + std::cos(a) * rec_dir_.y};
      dr = dwa_.check(ctx, accelerate_toward(robot_, twist, Twist2{d.x * v, d.y * v, 0.0}, T));
      return dr.status == DwaStatus::ok;
    }
    case RecoveryAction::rotate: {
      if (late || std::abs(wrap_angle(rec_theta_ - pose.theta)) <= ro.rotate_tolerance_deg * kDegToRad) return false;
      dr = dwa_.check(ctx, rotate_in_place_twist(robot_, pose, twist, rec_theta_, T));
      return dr.status == DwaStatus::ok;
    }
    default: return false;
  }
}

template <class Observer>
bool FusedController::recovery_step_(double t, const Pose2& pose, const Twist2& twist, const Perception& p,
                                     Observer& obs, ControlStep& out, DwaResult& dr) {
  if (rec_pending_ && rec_action_ == RecoveryAction::none) {
    rec_pending_ = false;
    if (rec_attempts_ >= opt_.recovery.max_attempts) {
      rec_gave_up_ = true;
      RecoveryEvent e;
      e.action = RecoveryAction::give_up;
      e.trigger = rec_trigger_;
      e.attempt = rec_attempts_;
      e.pose = pose;
      e.ran = true;
      rec_message_ = "recovery gave up: still " + std::string(to_string(rec_trigger_)) + " after " +
                     std::to_string(rec_attempts_) + " attempt" + (rec_attempts_ == 1 ? "" : "s") +
                     " of clear, back_up, rotate, replan (last action: " +
                     std::string(to_string(rec_last_.action)) + ")";
      rec_last_ = e;
      obs.on_recovery(t, e);
    } else {
      ++rec_attempts_;
      rec_progress_ = 0.0;
      rec_action_ = RecoveryAction::clear;
      rec_fresh_ = true;
      out.recovery_began = true;
    }
  }
  out.recovery_trigger = rec_trigger_;
  if (rec_gave_up_) {
    out.recovery_gave_up = true;
    out.recovery_action = RecoveryAction::give_up;
    dr = dwa_.check(context_(pose, twist, p), accelerate_toward(robot_, twist, Twist2{}, opt_.dwa.control_period_s));
    return true;
  }
  while (rec_action_ != RecoveryAction::none) {
    if (rec_fresh_) {
      rec_fresh_ = false;
      if (!begin_action_(t, pose, twist, p, obs, out) || rec_action_ == RecoveryAction::replan) {
        rec_action_ = next_action(rec_action_);
        rec_fresh_ = true;
        continue;
      }
    }
    if (run_action_(t, pose, twist, p, dr)) {
      ++rec_cycles_;
      out.recovery_action = rec_action_;
      return true;
    }
    rec_action_ = next_action(rec_action_);
    rec_fresh_ = true;
  }
  // The sequence is over: track the (new) path again, the triggers from now.
  rec_fresh_ = false;
  rec_monitor_.reset(t);
  return false;
}


template <class Observer>
ControlStep FusedController::step_(double t, const Pose2& sensed, const Pose2& pose, const Twist2& twist,
                                   const Perception& p, Observer& obs) {
  if (!plan_.found) throw std::logic_error("FusedController::step: no global plan (start() found no path)");
  ControlStep out;

  // An off-cycle re-plan (ReplanMode) is adopted before anything else.
  const bool adopted = worker_ != nullptr && adopt_replan_(t, pose, out);

  // Sensed obstacles into the known map.
  const std::span<const Cell> revealed = perceive_(p, sensed);
  step_moving_ = moving_(t, p);
  out.moving = step_moving_;
  out.new_obstacle_cells = static_cast<int>(revealed.size());

  // The recovery (recovery.hpp) runs its actions; otherwise the re-plan triggers.
  const bool recovering =
      opt_.recovery.enabled && (rec_pending_ || rec_gave_up_ || rec_action_ != RecoveryAction::none);
  DwaResult dr;
  bool decided = false;
  double rec_time = 0.0;
  if (recovering) {
    const auto r0 = Clock::now();
    decided = recovery_step_(t, pose, twist, p, obs, out, dr);
    rec_time = std::chrono::duration<double>(Clock::now() - r0).count();
  }

  // Re-plan triggers (none while an off-cycle re-plan is pending).
  const std::span<const Cell> cells = trigger_cells_(revealed, adopted);
  const bool busy = worker_ != nullptr && worker_->pending();
  if (const std::optional<PlanReason> why = busy ? std::nullopt : replan_trigger_(t, cells); why && !recovering) {
    if (opt_.replan.mode == ReplanMode::sync) {
      GlobalPlan np = plan_from_(pose.position());
      obs.on_plan(t, *why, np);
      adopt_plan_(t, *why, std::move(np), out);
    } else {
      request_replan_(t, *why, pose, out);
    }
  }

  // Progress along the path and the key point.
  const bool progressed = track_progress_(t, pose);

  // The final approach (local/goal_approach.hpp): rotate in place at the goal position,
  // or (holonomic) translate straight to it when the line is clear; else the DWA.
  const DwaContext ctx = context_(pose, twist, p);
  const auto d0 = Clock::now();
  if (decided) out.mode = ControlMode::recovery;
  else if (opt_.approach.enabled) decided = final_approach_(ctx, pose, twist, out, dr);
  if (!decided) dr = dwa_.plan(ctx);
  out.dwa_time_s = std::chrono::duration<double>(Clock::now() - d0).count() + rec_time;
  out.command = dr.command;
  out.dwa_status = dr.status;
  out.heading_weight = dr.heading_weight;
  if (dr.status != DwaStatus::ok && out.mode != ControlMode::recovery) ++no_adm_streak_;
  else no_adm_streak_ = 0;
  // NB: the triggers watch the DWA only; the final approach and rotation are progress.
  if (opt_.recovery.enabled && out.mode != ControlMode::recovery && rec_action_ == RecoveryAction::none &&
      !rec_gave_up_) {
    const bool zero = out.mode == ControlMode::dwa && zero_command(dr.command, opt_.recovery);
    const bool fine = out.mode != ControlMode::dwa;
    rec_pending_ = rec_monitor_.observe(t, progressed || fine, dr.status == DwaStatus::ok, zero, rec_trigger_);
  }
  out.key_index = key_;
  out.target = plan_.key_points[key_].point;
  out.path_s = path_s_;
  out.mark_changes = mark_changes_;
  mark_changes_sent_ = true;
  obs.on_step(t, pose, twist, out, dr);
  return out;
}

}  // namespace chargenav
