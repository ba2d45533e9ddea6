#include "chargenav/local/dwa.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "chargenav/core/error.hpp"

namespace chargenav {

namespace {

void finite(double v, const std::string& what) {
  if (!std::isfinite(v)) throw InvalidInput("dwa context: " + what + " is not finite");
}

int rollout_steps(const RolloutOptions& r) {
  const double q = r.horizon_s / r.dt_s;
  const double steps = std::round(q);
  if (std::abs(q - steps) > 1e-9 * std::max(1.0, q))
    throw InvalidInput("dwa.horizon_s: expected a multiple of dt_s (" + std::to_string(r.dt_s) +
                       "), got " + std::to_string(r.horizon_s));
  return static_cast<int>(steps);
}

/// Largest translational speed of any twist in the window (bounds the reach).
double max_window_speed(const DynamicWindow& w) noexcept {
  const double vx = std::max(std::abs(w.vx.lo), std::abs(w.vx.hi));
  const double vy = std::max(std::abs(w.vy.lo), std::abs(w.vy.hi));
  return std::hypot(vx, vy);
}

}  // namespace

DwaOptions traditional_dwa() {
  DwaOptions o;
  o.weights = DwaWeights{0.05, 0.2, 0.1, 0.0};
  return o;
}

DwaOptions improved_dwa() {
  DwaOptions o = traditional_dwa();
  o.weights.delta = 0.2;
  o.dynamic_heading.enabled = true;
  o.guidance.enabled = true;
  o.predict_moving_obstacles = true;
  // NB: when nothing is admissible, the sample that keeps the most clearance instead of
  // the brake (a Mecanum base strafes or backs away from what keeps coming; issue 9).
  o.escape.enabled = true;
  return o;
}

double heading_weight(double alpha0, const DynamicHeadingOptions& opt, double d) noexcept {
  if (!opt.enabled) return alpha0;
  return alpha0 * (1.0 + opt.gain * std::exp(-std::max(0.0, d) / opt.decay_m));
}

std::string_view to_string(DwaStatus s) noexcept {
  switch (s) {
    case DwaStatus::ok: return "ok";
    case DwaStatus::no_admissible: return "no_admissible";
    case DwaStatus::start_in_collision: return "start_in_collision";
  }
  return "?";
}

DwaPlanner::DwaPlanner(RobotModel robot, DwaOptions options)
    : robot_(std::move(robot)), options_(std::move(options)) {
  robot_.validate();
  options_.validate();
  critics_.head.reference = options_.heading_reference;
  critics_.vel.measure = options_.velocity_measure;
  critics_.goal.progress_weight = options_.guidance.progress_weight;
  critics_.goal.deviation_weight = options_.guidance.deviation_weight;
  critics_.align.lookahead_m = options_.align.lookahead_m;
  critics_.align.step_m = options_.align.step_m;
  critics_.align.cap_m = options_.align.cap_m;
  footprint_ = covering_circles(robot_.footprint);
  // NB: alignment means something only for a base that can choose its heading
  // independently of its motion and a footprint whose extent depends on the heading.
  align_active_ = options_.align.enabled && robot_.holonomic() &&
                  !(footprint_.size() == 1 && footprint_[0].center == Vec2{});
  steps_ = rollout_steps(options_.rollout);
  const auto max_samples = static_cast<std::size_t>(max_sample_count(robot_, options_.sampling));
  // NB: + 1 for the escape manoeuvre, appended after the samples.
  samples_.reserve(max_samples);
  turn_trig_.reserve(max_samples);
  candidates_.reserve(max_samples + 1);
  poses_.resize((max_samples + 1) * static_cast<std::size_t>(steps_ + 1));
  if (options_.escape.enabled) {
    // The target grid over Vs (the zero twist first, so that it wins ties), feasible only.
    const VelocityLimits& v = robot_.velocity;
    auto axis = [](double lo, double hi, int n, int i) { return n == 1 ? 0.5 * (lo + hi) : lo + (hi - lo) * i / (n - 1); };
    const EscapeOptions& e = options_.escape;
    const int ny = robot_.holonomic() ? e.vy_targets : 1;
    escape_targets_.push_back(Twist2{});
    for (int i = 0; i < e.vx_targets; ++i)
      for (int j = 0; j < ny; ++j)
        for (int k = 0; k < e.wz_targets; ++k) {
          const Twist2 t{axis(v.vx_min, v.vx_max, e.vx_targets, i),
                         robot_.holonomic() ? axis(-v.vy_max, v.vy_max, e.vy_targets, j) : 0.0,
                         axis(-v.wz_max, v.wz_max, e.wz_targets, k)};
          if (robot_.feasible(t) && !(t == Twist2{})) escape_targets_.push_back(t);
        }
    escape_poses_.resize(static_cast<std::size_t>(steps_ + 1));
  }
}

CriticContext DwaPlanner::critic_context(const DwaContext& ctx, double& path_s0) {
  const SafetyOptions& so = options_.safety;
  CriticContext c;
  c.target = ctx.local_target;
  c.static_clearance = StaticClearance(ctx.obstacles.map, ctx.obstacles.field, so.outside_map_blocked,
                                       so.static_bound);
  c.footprint = footprint_;
  c.predict_moving = options_.predict_moving_obstacles;
  c.clearance_cap_m = so.clearance_cap_m;
  c.safety_margin_m = so.safety_margin_m;
  c.sweep_margin = so.sweep_margin;

  // Broad phase over the whole window: keep the moving obstacles any sample can reach.
  const DynamicWindow w = dynamic_window(robot_, ctx.velocity, options_.control_period_s);
  const double horizon = options_.rollout.horizon_s;
  const double vmax = max_window_speed(w);
  const double reach = vmax * horizon + bounding_radius(footprint_);
  const double rot_step = std::max(std::abs(w.wz.lo), std::abs(w.wz.hi)) * bounding_radius(footprint_);
  moving_.clear();
  for (const MovingObstacle& o : ctx.obstacles.moving) {
    const double o_speed = norm(o.velocity);
    const double o_reach = c.predict_moving ? o_speed * horizon : 0.0;
    const double need = std::max(so.clearance_cap_m,
                                 so.safety_margin_m + (vmax + rot_step + o_speed) * options_.rollout.dt_s);
    if (distance(o.position, ctx.pose.position()) - reach - o_reach - o.bounding_radius() > need) continue;
    moving_.push_back(o);
  }
  c.moving = moving_;
  fill_start_cache(c, ctx.pose, start_static_, start_moving_, c.start_cache);

  // Guidance window on the path.
  path_s0 = 0.0;
  if (ctx.path != nullptr && !ctx.path->empty()) {
    const GuidanceOptions& g = options_.guidance;
    const PathProjection pr =
        ctx.path_hint_s >= 0.0
            ? ctx.path->project(ctx.pose.position(), ctx.path_hint_s - g.hint_window_m, ctx.path_hint_s + g.hint_window_m)
            : ctx.path->project(ctx.pose.position());
    path_s0 = pr.s;
    c.path = ctx.path;
    c.path_s0 = pr.s;
    c.path_s_lo = pr.s - g.lookback_m;
    c.path_s_hi = pr.s + vmax * horizon + g.lookahead_margin_m;
    ctx.path->window_segments(c.path_s_lo, c.path_s_hi, path_window_);
    c.path_window = path_window_;
    GlobalPath::block_segments(path_window_, 4, path_blocks_);
    c.path_blocks = path_blocks_;
  }
  return c;
}

DwaResult DwaPlanner::plan(const DwaContext& ctx) {
  finite(ctx.pose.x, "pose.x");
  finite(ctx.pose.y, "pose.y");
  finite(ctx.pose.theta, "pose.theta");
  finite(ctx.velocity.vx, "velocity.vx");
  finite(ctx.velocity.vy, "velocity.vy");
  finite(ctx.velocity.wz, "velocity.wz");
  finite(ctx.local_target.x, "local_target.x");
  finite(ctx.local_target.y, "local_target.y");
  if (ctx.goal) {
    finite(ctx.goal->x, "goal.x");
    finite(ctx.goal->y, "goal.y");
  }
  for (std::size_t i = 0; i < ctx.obstacles.moving.size(); ++i) {
    const MovingObstacle& o = ctx.obstacles.moving[i];
    const std::string name = "moving obstacle " + std::to_string(i);
    if (!std::isfinite(o.position.x) || !std::isfinite(o.position.y) || !std::isfinite(o.velocity.x) ||
        !std::isfinite(o.velocity.y) || !(std::isfinite(o.size) && o.size >= 0.0))
      throw InvalidInput("dwa context: " + name + " has a non-finite position/velocity or a negative size");
  }

  DwaResult res;
  const CriticContext cc = critic_context(ctx, res.path_s0);
  const double dt = options_.rollout.dt_s;
  const auto n_pose = static_cast<std::size_t>(steps_ + 1);
  const Vec2 goal = ctx.goal.value_or(ctx.local_target);
  const Vec2 alpha_ref = options_.dynamic_heading.distance_to == HeadingDistanceTo::goal ? goal : ctx.local_target;
  const double alpha = heading_weight(options_.weights.alpha, options_.dynamic_heading,
                                      distance(ctx.pose.position(), alpha_ref));
  const bool use_goal = options_.guidance.enabled && cc.path != nullptr;
  const bool use_align = align_active_ && cc.path != nullptr;
  const std::array<double, kCriticCount> weight{alpha, options_.weights.beta, options_.weights.gamma,
                                                use_goal ? options_.weights.delta : 0.0,
                                                use_align ? options_.weights.epsilon : 0.0};

  // 1. Is the current pose already unsafe? (Then every sample is inadmissible.)
  const bool unsafe_now = start_unsafe(ctx, cc);

  // 2. Sample the dynamic window.
  const DynamicWindow window = dynamic_window(robot_, ctx.velocity, options_.control_period_s);
  generate_samples(robot_, window, options_.sampling, ctx.velocity, options_.control_period_s, samples_);
  const Twist2 brake = brake_proportional(robot_, ctx.velocity, options_.control_period_s);

  // 3. Roll out, evaluate clearance/admissibility and the raw critic scores.
  candidates_.resize(samples_.size());
  ClearanceHint hint;  // NB: consecutive samples are neighbours in the window
  // NB: Euler rollouts from one pose share cos/sin of the start heading, and samples of
  // one turn rate those of its step and end heading (bit for bit the same values).
  const bool euler = options_.rollout.integrator == Integrator::euler;
  turn_trig_.clear();
  turn_last_ = 0;
  cos_start_ = std::cos(ctx.pose.theta);
  sin_start_ = std::sin(ctx.pose.theta);
  // NB: the batch needs the shared headings (Euler) and pose 0 from the start cache.
  // NB: the batch does not model growing obstacles (MovingObstacle::growth_mps): with
  // any under prediction, every sample takes the reference evaluation (the same values).
  const bool batch = euler && cc.start_cache.valid &&
                     cc.start_cache.moving_clearance.size() == cc.moving.size() * cc.footprint.size() &&
                     !(cc.predict_moving && std::any_of(cc.moving.begin(), cc.moving.end(),
                                                        [](const MovingObstacle& o) { return o.growth_mps > 0.0; }));
  int path_hint = -1;
  if (batch) evaluate_batch(ctx, cc, unsafe_now, use_goal, use_align);
  for (std::size_t i = 0; i < samples_.size(); ++i) {
    const Twist2 tw = samples_[i];
    DwaCandidate& cand = candidates_[i];
    if (!batch)
      evaluate(cand, tw, std::span<Pose2>(poses_.data() + i * n_pose, n_pose), ctx, cc, unsafe_now, use_goal,
               use_align, &hint, euler ? &turn_trig(tw.wz) : nullptr, &path_hint);
    cand.brake_sample = options_.sampling.include_brake_sample && i + 1 == samples_.size() && tw == brake;
  }

  // 4. Normalise (sigma) over the admissible samples and weight. NB: every critic's
  //    range and sum in one pass (each sum in sample order), the normalised scores
  //    with the totals below.
  std::array<double, kCriticCount> lo, hi, sum;
  lo.fill(1e300);
  hi.fill(-1e300);
  sum.fill(0.0);
  int count = 0;
  for (const DwaCandidate& cand : candidates_) {
    if (!cand.admissible) continue;
    for (int k = 0; k < kCriticCount; ++k) {
      lo[k] = std::min(lo[k], cand.raw[k]);
      hi[k] = std::max(hi[k], cand.raw[k]);
      sum[k] += cand.raw[k];
    }
    ++count;
  }
  std::array<bool, kCriticCount> shift{};
  for (int k = 0; k < kCriticCount; ++k) {
    shift[k] = options_.normalisation == Normalisation::sum && critic_is_signed(static_cast<CriticId>(k));
    if (shift[k] && count > 0) sum[k] -= lo[k] * count;
  }
  auto normalise = [&](int k, double x) {
    switch (options_.normalisation) {
      case Normalisation::sum: return sum[k] > 0.0 ? (shift[k] ? x - lo[k] : x) / sum[k] : 0.0;
      case Normalisation::min_max: return hi[k] > lo[k] ? (x - lo[k]) / (hi[k] - lo[k]) : 0.0;
      case Normalisation::none: break;
    }
    return x;
  };
  // NB: a sample "progresses" when it translates and its goal critic (progress along
  // the path minus deviation) exceeds min_progress_m; the way is free when an admissible
  // one does, and then only those are selected (standing, turning on the spot or
  // backing off win only when the robot is blocked).
  constexpr double kStill = 1e-9;
  const double min_progress = options_.stand_still.min_progress_m;
  auto progresses = [&](const DwaCandidate& cand) {
    return std::hypot(cand.twist.vx, cand.twist.vy) > kStill && cand.raw[static_cast<int>(CriticId::goal)] > min_progress;
  };
  bool way_free = false;
  if (options_.stand_still.only_when_blocked && use_goal)
    for (const DwaCandidate& cand : candidates_)
      if (cand.admissible && progresses(cand)) {
        way_free = true;
        break;
      }
  int best = -1;
  double best_total = -1e300;
  for (std::size_t i = 0; i < candidates_.size(); ++i) {
    DwaCandidate& cand = candidates_[i];
    for (int k = 0; k < kCriticCount; ++k) cand.normalised[k] = normalise(k, cand.raw[k]);
    double g = 0.0;
    for (int k = 0; k < kCriticCount; ++k) g += weight[k] * cand.normalised[k];
    cand.total = g;
    if (cand.admissible && g > best_total && (!way_free || progresses(cand))) {
      best_total = g;
      best = static_cast<int>(i);
    }
  }

  // 5. Result.
  res.chosen = best;
  res.heading_weight = alpha;
  if (best >= 0) {
    res.status = DwaStatus::ok;
    res.command = candidates_[static_cast<std::size_t>(best)].twist;
  } else {
    res.status = unsafe_now ? DwaStatus::start_in_collision : DwaStatus::no_admissible;
    res.command = stop_command(ctx);
    if (options_.escape.enabled) {
      // NB: each manoeuvre is judged on poses 1..m (pose 0, today's, is shared), with
      // the moving obstacles one step on as well: first the time to its first unsafe
      // pose, then its smallest clearance. The zero target comes first (ties: stop).
      const auto m = static_cast<std::size_t>(std::min(options_.escape.steps, steps_));
      CriticContext shifted = cc;
      shifted.start_cache.valid = false;
      shifted.sweep_margin = false;
      escape_moving_.assign(cc.moving.begin(), cc.moving.end());
      if (cc.predict_moving)
        for (MovingObstacle& o : escape_moving_) {
          o.position = o.position_at(dt);
          o.size += o.growth_mps * dt;  // NB: grown by one step (conservative for a square)
        }
      shifted.moving = escape_moving_;
      const std::span<Pose2> buf(escape_poses_.data(), m + 1);
      CriticContext statics = shifted;
      statics.moving = {};
      const bool static_first = options_.escape.static_first && !shifted.moving.empty();
      int best_static = -1, best_safe = -1;
      double best_cl = -1e300;
      const Twist2* best_target = nullptr;
      for (const Twist2& target : escape_targets_) {
        manoeuvre(ctx.pose, ctx.velocity, target, buf);
        const Trajectory tr{target, dt, std::span<const Pose2>(buf.data() + 1, m)};
        const ClearanceEval ev = critics_.dist.evaluate(tr, shifted);
        // NB: without moving obstacles the static ranking is the overall one.
        const int st = static_first ? critics_.dist.evaluate(tr, statics).first_unsafe : 0;
        if (st > best_static ||
            (st == best_static && (ev.first_unsafe > best_safe ||
                                   (ev.first_unsafe == best_safe && ev.min_clearance > best_cl + 1e-12)))) {
          best_static = st;
          best_safe = ev.first_unsafe;
          best_cl = ev.min_clearance;
          best_target = &target;
        }
      }
      if (best_target != nullptr) {
        // The manoeuvre becomes the last candidate (its whole horizon, for drawing).
        const std::size_t i = candidates_.size();
        candidates_.emplace_back();
        const std::span<Pose2> all(poses_.data() + i * n_pose, n_pose);
        manoeuvre(ctx.pose, ctx.velocity, *best_target, all);
        DwaCandidate& cand = candidates_.back();
        cand.twist = accelerate_toward(robot_, ctx.velocity, *best_target, options_.control_period_s);
        if (!robot_.holonomic()) cand.twist.vy = 0.0;
        cand.escape_manoeuvre = true;
        cand.min_clearance = best_cl;
        cand.safe_time = dt * (best_safe - 1);
        res.escape = static_cast<int>(i);
        res.escape_target = *best_target;
        res.command = cand.twist;
      }
    }
  }
  res.candidates = candidates_;
  res.poses_per_trajectory = static_cast<int>(n_pose);
  res.dt = dt;
  res.source_ = this;
  lazy_poses_ = batch;
  start_pose_ = ctx.pose;
  return res;
}

DwaResult DwaPlanner::check(const DwaContext& ctx, const Twist2& twist) {
  finite(ctx.pose.x, "pose.x");
  finite(ctx.pose.y, "pose.y");
  finite(ctx.pose.theta, "pose.theta");
  finite(twist.vx, "twist.vx");
  finite(twist.vy, "twist.vy");
  finite(twist.wz, "twist.wz");
  DwaResult res;
  const CriticContext cc = critic_context(ctx, res.path_s0);
  const auto n_pose = static_cast<std::size_t>(steps_ + 1);
  const bool unsafe_now = start_unsafe(ctx, cc);
  candidates_.resize(1);
  DwaCandidate& cand = candidates_[0];
  const bool use_goal = options_.guidance.enabled && cc.path != nullptr;
  const bool use_align = align_active_ && cc.path != nullptr;
  evaluate(cand, twist, std::span<Pose2>(poses_.data(), n_pose), ctx, cc, unsafe_now, use_goal, use_align);
  // NB: a sampled twist is feasible by construction; a given one must be checked.
  cand.admissible = cand.admissible && robot_.feasible(twist);
  cand.normalised = cand.raw;
  res.heading_weight = options_.weights.alpha;
  if (cand.admissible) {
    res.status = DwaStatus::ok;
    res.chosen = 0;
    res.command = twist;
  } else {
    res.status = unsafe_now ? DwaStatus::start_in_collision : DwaStatus::no_admissible;
    res.command = stop_command(ctx);
  }
  res.candidates = candidates_;
  res.poses_per_trajectory = static_cast<int>(n_pose);
  res.dt = options_.rollout.dt_s;
  res.source_ = this;
  lazy_poses_ = false;
  return res;
}

Trajectory DwaResult::trajectory(int i) const {
  if (source_ == nullptr) throw std::logic_error("DwaResult::trajectory: a result not made by DwaPlanner");
  return source_->trajectory(i);
}

Trajectory DwaPlanner::trajectory(int i) {
  if (i < 0 || static_cast<std::size_t>(i) >= candidates_.size())
    throw std::out_of_range("DwaResult::trajectory: candidate " + std::to_string(i) + " of " +
                            std::to_string(candidates_.size()));
  const auto n_pose = static_cast<std::size_t>(steps_ + 1);
  const auto idx = static_cast<std::size_t>(i);
  const DwaCandidate& c = candidates_[idx];
  const double dt = options_.rollout.dt_s;
  const std::span<Pose2> slot(poses_.data() + idx * n_pose, n_pose);
  // NB: the batch's rows follow rollout_euler operation for operation from the same
  // start, twist and sines and cosines, so this gives the poses it judged bit for bit
  // (the escape manoeuvre, the last candidate, is stored).
  if (lazy_poses_ && !c.escape_manoeuvre) {
    const TurnTrig& trig = turn_trig_[static_cast<std::size_t>(batch_.turn_of[idx])];
    rollout_euler(start_pose_, c.twist, dt, cos_start_, sin_start_, trig.cos_step, trig.sin_step, slot);
  }
  return {c.twist, dt, slot};
}

bool DwaPlanner::start_unsafe(const DwaContext& ctx, const CriticContext& cc) const {
  const Pose2 here = ctx.pose;
  const Trajectory start_only{Twist2{}, options_.rollout.dt_s, std::span<const Pose2>(&here, 1)};
  return critics_.dist.evaluate(start_only, cc).first_unsafe == 0;
}

void DwaPlanner::evaluate(DwaCandidate& cand, const Twist2& tw, std::span<Pose2> buf, const DwaContext& ctx,
                          const CriticContext& cc, bool unsafe_now, bool use_goal, bool use_align,
                          ClearanceHint* hint, TurnTrig* trig, int* path_hint) const {
  const double dt = options_.rollout.dt_s;
  if (trig != nullptr) {
    rollout_euler(ctx.pose, tw, dt, cos_start_, sin_start_, trig->cos_step, trig->sin_step, buf);
    if (!trig->end_known) {
      trig->cos_end = std::cos(buf.back().theta);
      trig->sin_end = std::sin(buf.back().theta);
      trig->end_known = true;
    }
  } else {
    rollout(ctx.pose, tw, dt, buf, options_.rollout.integrator);
  }
  const Trajectory tr{tw, dt, buf};
  const ClearanceEval ce = hint != nullptr ? critics_.dist.evaluate(tr, cc, *hint) : critics_.dist.evaluate(tr, cc);
  score(cand, tr, ce, cc, unsafe_now, use_goal, use_align, trig, path_hint);
}

void DwaPlanner::score(DwaCandidate& cand, const Trajectory& tr, const ClearanceEval& ce, const CriticContext& cc,
                       bool unsafe_now, bool use_goal, bool use_align, const TurnTrig* trig, int* path_hint) const {
  // NB: every field but `normalised` set here (no zeroing of the whole candidate first,
  // 2001 a cycle); plan() and check() set `normalised` for every candidate.
  cand.total = 0.0;
  cand.brake_sample = false;
  cand.escape_manoeuvre = false;
  cand.twist = tr.twist;
  cand.min_clearance = ce.min_clearance;
  cand.safe_time = ce.safe_time;
  cand.stop_time = stopping_time_on_rollout(robot_, tr.twist, options_.control_period_s);
  // NB: admissible = it can stop (on its own curve) before the first unsafe pose.
  cand.admissible = !unsafe_now && ce.safe_time >= 0.0 && cand.stop_time <= ce.safe_time + 1e-12;
  cand.raw[static_cast<int>(CriticId::head)] =
      trig != nullptr ? critics_.head.score(tr, cc, trig->cos_end, trig->sin_end) : critics_.head.score(tr, cc);
  cand.raw[static_cast<int>(CriticId::dist)] = std::clamp(ce.min_clearance, 0.0, cc.clearance_cap_m);
  cand.raw[static_cast<int>(CriticId::vel)] = critics_.vel.score(tr, cc);
  cand.raw[static_cast<int>(CriticId::goal)] =
      !use_goal ? 0.0 : path_hint != nullptr ? critics_.goal.score(tr, cc, *path_hint) : critics_.goal.score(tr, cc);
  cand.raw[static_cast<int>(CriticId::align)] = use_align ? critics_.align.score(tr, cc) : 0.0;
}

void DwaPlanner::evaluate_batch(const DwaContext& ctx, const CriticContext& cc, bool unsafe_now, bool use_goal,
                                bool use_align) {
  const double dt = options_.rollout.dt_s;
  const auto n_pose = static_cast<std::size_t>(steps_ + 1);
  const std::size_t n_samples = samples_.size();
  detail::BatchBuffers& b = batch_;
  // 1. Each sample's turn rate, and the members of each (a counting sort keeps the
  //    sample order within a group).
  b.turn_of.resize(n_samples);
  for (std::size_t i = 0; i < n_samples; ++i) {
    turn_trig(samples_[i].wz);
    b.turn_of[i] = static_cast<int>(turn_last_);
  }
  const std::size_t n_turns = turn_trig_.size();
  b.group_start.assign(n_turns + 1, 0);
  for (int t : b.turn_of) ++b.group_start[static_cast<std::size_t>(t) + 1];
  for (std::size_t t = 0; t < n_turns; ++t) b.group_start[t + 1] += b.group_start[t];
  b.members.resize(n_samples);
  {
    std::vector<int>& fill = b.group_first;  // NB: scratch cursor per turn
    fill.assign(b.group_start.begin(), b.group_start.end() - 1);
    for (std::size_t i = 0; i < n_samples; ++i)
      b.members[static_cast<std::size_t>(fill[static_cast<std::size_t>(b.turn_of[i])]++)] = static_cast<int>(i);
  }
  const bool single = cc.footprint.size() == 1 && cc.footprint[0].center == Vec2{};
  int path_hint = -1;  // NB: the group's members come in neighbouring order (vx, then vy)
  for (std::size_t t = 0; t < n_turns; ++t) {
    const int first = b.group_start[t], count = b.group_start[t + 1] - first;
    if (count == 0) continue;
    const auto cnt = static_cast<std::size_t>(count);
    const int* mem = b.members.data() + first;
    TurnTrig& trig = turn_trig_[t];
    // 2. The group's Euler rollouts as structure-of-arrays rows. NB: rollout_euler's
    //    recurrence, operation for operation: the heading's cos/sin (and theta_k, taken
    //    from the first member's rollout) depend on the turn rate only, and x/y of
    //    every member then advance by vxdt c - vydt s, vxdt s + vydt c.
    const std::span<Pose2> buf0(poses_.data() + static_cast<std::size_t>(mem[0]) * n_pose, n_pose);
    rollout_euler(ctx.pose, samples_[static_cast<std::size_t>(mem[0])], dt, cos_start_, sin_start_, trig.cos_step,
                  trig.sin_step, buf0);
    if (!trig.end_known) {
      trig.cos_end = std::cos(buf0.back().theta);
      trig.sin_end = std::sin(buf0.back().theta);
      trig.end_known = true;
    }
    // NB: rows padded to whole tiles with copies of the last member (clearance_batch.hpp).
    const auto str = static_cast<std::size_t>(detail::batch_stride(count));
    b.x.resize(n_pose * str);
    b.y.resize(n_pose * str);
    b.speed.resize(str);
    b.cos_k.resize(n_pose);
    b.sin_k.resize(n_pose);
    b.rot_c.resize(n_pose);
    b.rot_s.resize(n_pose);
    b.vxdt.resize(str);
    b.vydt.resize(str);
    b.step2.resize(str);
    for (std::size_t m = 0; m < str; ++m) {
      const Twist2& tw = samples_[static_cast<std::size_t>(mem[std::min(m, cnt - 1)])];
      b.vxdt[m] = tw.vx * dt;
      b.vydt[m] = tw.vy * dt;
      b.speed[m] = std::sqrt(tw.vx * tw.vx + tw.vy * tw.vy);
      b.x[m] = ctx.pose.x;
      b.y[m] = ctx.pose.y;
      // NB: a bound of every step |p_k - p_k-1| of the computed rollout: |v| dt times
      // the rotations' norm (1 up to ~1e-14) plus the additions' round-off (relative
      // to the coordinates), both covered many times over by the 1e-9 terms.
      const double step = b.speed[m] * dt;
      const double bound = step * (1.0 + 1e-9) + 1e-9 * (1.0 + std::abs(ctx.pose.x) + std::abs(ctx.pose.y) + steps_ * step);
      b.step2[m] = bound * bound;
    }
    double cr = cos_start_, sr = sin_start_;
    const double* vxdt = b.vxdt.data();
    const double* vydt = b.vydt.data();
    for (std::size_t k = 1; k < n_pose; ++k) {
      const double* px = b.x.data() + (k - 1) * str;
      const double* py = b.y.data() + (k - 1) * str;
      double* qx = b.x.data() + k * str;
      double* qy = b.y.data() + k * str;
      // NB: plain pointers and two loops, so that GCC vectorises both.
      for (std::size_t m = 0; m < str; ++m) {
        qx[m] = px[m] + (vxdt[m] * cr - vydt[m] * sr);
        qy[m] = py[m] + (vxdt[m] * sr + vydt[m] * cr);
      }
      b.rot_c[k] = cr;
      b.rot_s[k] = sr;
      const double c2 = cr * trig.cos_step - sr * trig.sin_step;
      sr = sr * trig.cos_step + cr * trig.sin_step;
      cr = c2;
    }
    // The group's headings. NB: the members' poses stay in the rows (DwaResult::
    // trajectory() rolls one out again on request).
    double max_turn = 0.0;
    b.theta.resize(n_pose);
    for (std::size_t k = 0; k < n_pose; ++k) b.theta[k] = buf0[k].theta;
    for (std::size_t k = 0; k < n_pose; ++k) {
      const double th = b.theta[k];
      if (!single) {
        b.cos_k[k] = std::cos(th);
        b.sin_k[k] = std::sin(th);
      }
      if (k == 0) continue;
      double dth = std::abs(th - b.theta[k - 1]);
      if (dth > std::numbers::pi) dth = std::abs(dth - 2.0 * std::numbers::pi);
      max_turn = std::max(max_turn, dth);
    }
    // 3. The clearance of the whole group: the moving obstacles', then the static ones'.
    const detail::HeadingGroup g{count, static_cast<int>(str), static_cast<int>(n_pose), b.x.data(), b.y.data(), b.cos_k.data(),
                                 b.sin_k.data(), b.speed.data(), b.vxdt.data(), b.vydt.data(), b.rot_c.data(),
                                 b.rot_s.data(), std::abs(trig.wz), dt};
    b.group_min.resize(cnt);
    b.group_first.resize(cnt);
    detail::moving_clearance_batch(cc, g, b.scratch, b.group_min, b.group_first);
    detail::static_clearance_batch(cc, g, b.step2, max_turn, b.group_min, b.group_first);
    // 4. The rest of each member's evaluation (the critics). NB: safe_time as
    //    ClearanceCritic::evaluate's; score() reads only the end pose of a trajectory.
    const int n = static_cast<int>(n_pose);
    const double* end_x = b.x.data() + (n_pose - 1) * str;
    const double* end_y = b.y.data() + (n_pose - 1) * str;
    for (std::size_t m = 0; m < cnt; ++m) {
      const auto i = static_cast<std::size_t>(mem[m]);
      ClearanceEval ce;
      ce.min_clearance = b.group_min[m];
      ce.first_unsafe = b.group_first[m];
      ce.safe_time = ce.first_unsafe == n ? dt * (n - 1) : dt * (ce.first_unsafe - 1);
      const Pose2 end{end_x[m], end_y[m], b.theta[n_pose - 1]};
      const Trajectory tr{samples_[i], dt, std::span<const Pose2>(&end, 1)};
      score(candidates_[i], tr, ce, cc, unsafe_now, use_goal, use_align, &trig, &path_hint);
    }
  }
}

DwaPlanner::TurnTrig& DwaPlanner::turn_trig(double wz) {
  // NB: the samples cycle through the window's turn rates, so the entry after the last
  // hit is nearly always the one. Keyed on the exact value (sin(-0) is -0).
  const std::size_t n = turn_trig_.size();
  for (std::size_t j = 0; j < n; ++j) {
    const std::size_t i = (turn_last_ + 1 + j) % n;
    if (turn_trig_[i].wz == wz && std::signbit(turn_trig_[i].wz) == std::signbit(wz)) {  // -0 is another rate
      turn_last_ = i;
      return turn_trig_[i];
    }
  }
  const double dth = wz * options_.rollout.dt_s;
  TurnTrig t;
  t.wz = wz;
  t.cos_step = std::cos(dth);
  t.sin_step = std::sin(dth);
  turn_trig_.push_back(t);
  turn_last_ = n;
  return turn_trig_.back();
}

void DwaPlanner::manoeuvre(const Pose2& pose, const Twist2& v0, const Twist2& target, std::span<Pose2> out) const {
  if (out.empty()) return;
  const double dt = options_.rollout.dt_s;
  const double period = options_.control_period_s;
  out[0] = pose;
  Twist2 v = v0;
  double t = 0.0, next_change = 0.0;
  for (std::size_t k = 1; k < out.size(); ++k) {
    // NB: the twist changes once per control period (as the command is executed), by
    // at most a_i T per axis.
    if (t >= next_change - 1e-12) {
      v = accelerate_toward(robot_, v, target, period);
      if (!robot_.holonomic()) v.vy = 0.0;
      next_change += period;
    }
    out[k] = integrate_twist(out[k - 1], v, dt);
    t += dt;
  }
}

Twist2 DwaPlanner::stop_command(const DwaContext& ctx) const {
  Twist2 c = options_.stop_mode == StopMode::proportional
                 ? brake_proportional(robot_, ctx.velocity, options_.control_period_s)
                 : brake_per_axis(robot_, ctx.velocity, options_.control_period_s);
  if (!robot_.holonomic()) c.vy = 0.0;
  return c;
}

}  // namespace chargenav
