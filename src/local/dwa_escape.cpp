/// DwaPlanner's fallback when nothing is admissible: the escape manoeuvre
/// (EscapeOptions; docs/dwa.md, "Escape").
#include <algorithm>
#include <limits>

#include "chargenav/local/dwa.hpp"

namespace chargenav {

void DwaPlanner::make_escape_targets() {
  // The target grid over Vs (the zero twist first, so that it wins ties), feasible only.
  const VelocityLimits& v = robot_.velocity;
  auto axis = [](double lo, double hi, int n, int i) { return n == 1 ? 0.5 * (lo + hi) : lo + (hi - lo) * i / (n - 1); };
  const EscapeOptions& e = options_.escape;
  const int ny = robot_.holonomic() ? e.targets.vy : 1;
  escape_targets_.push_back(Twist2{});
  for (int i = 0; i < e.targets.vx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < e.targets.wz; ++k) {
        const Twist2 t{axis(v.vx_min, v.vx_max, e.targets.vx, i),
                       robot_.holonomic() ? axis(-v.vy_max, v.vy_max, e.targets.vy, j) : 0.0,
                       axis(-v.wz_max, v.wz_max, e.targets.wz, k)};
        if (robot_.feasible(t) && !(t == Twist2{})) escape_targets_.push_back(t);
      }
  escape_poses_.resize(static_cast<std::size_t>(steps_ + 1));
}

int DwaPlanner::exit_index(const Trajectory& tr, const CriticContext& cc) const noexcept {
  const int n = static_cast<int>(tr.poses.size());
  for (int k = n; k >= 1; --k) {
    const Trajectory one{tr.twist, tr.dt, tr.poses.subspan(static_cast<std::size_t>(k - 1), 1)};
    if (critics_.dist.evaluate(one, cc).first_unsafe == 0) return k + 1;
  }
  return 1;
}

void DwaPlanner::escape(const DwaContext& ctx, const CriticContext& cc, bool unsafe_now, DwaResult& res) {
  // NB: each manoeuvre is judged on poses 1..m (pose 0, today's, is shared), with
  // the moving obstacles one step on as well: first the time to its first unsafe
  // pose, then its smallest clearance. The zero target comes first (ties: stop).
  const double dt = options_.rollout.dt_s;
  const auto n_pose = static_cast<std::size_t>(steps_ + 1);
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
  const bool exit_first = options_.escape.exit_first && unsafe_now;
  // NB: every key is "larger is better": exit indices enter negated.
  int best_static = std::numeric_limits<int>::min(), best_safe = std::numeric_limits<int>::min();
  double best_cl = -1e300;
  ClearanceEval best_ev{};
  const Twist2* best_target = nullptr;
  for (const Twist2& target : escape_targets_) {
    manoeuvre(ctx.pose, ctx.velocity, target, buf);
    const Trajectory tr{target, dt, std::span<const Pose2>(buf.data() + 1, m)};
    const ClearanceEval ev = critics_.dist.evaluate(tr, shifted);
    int st = 0, safe = ev.first_unsafe;
    double cl = ev.min_clearance;
    if (exit_first) {
      // Out of the unsafe region soonest, then farthest from everything at the end.
      if (static_first) st = -exit_index(tr, statics);
      safe = -exit_index(tr, shifted);
      cl = critics_.dist.evaluate(Trajectory{target, dt, tr.poses.last(1)}, shifted).min_clearance;
    } else if (static_first) {
      // NB: without moving obstacles the static ranking is the overall one.
      st = critics_.dist.evaluate(tr, statics).first_unsafe;
    }
    if (st > best_static || (st == best_static && (safe > best_safe || (safe == best_safe && cl > best_cl + 1e-12)))) {
      best_static = st;
      best_safe = safe;
      best_cl = cl;
      best_ev = ev;
      best_target = &target;
    }
  }
  if (best_target == nullptr) return;
  // The manoeuvre becomes the last candidate (its whole horizon, for drawing).
  const std::size_t i = candidates_.size();
  candidates_.emplace_back();
  const std::span<Pose2> all(poses_.data() + i * n_pose, n_pose);
  manoeuvre(ctx.pose, ctx.velocity, *best_target, all);
  DwaCandidate& cand = candidates_.back();
  cand.twist = accelerate_toward(robot_, ctx.velocity, *best_target, options_.control_period_s);
  if (!robot_.holonomic()) cand.twist.vy = 0.0;
  cand.escape_manoeuvre = true;
  cand.min_clearance = best_ev.min_clearance;
  cand.safe_time = dt * (best_ev.first_unsafe - 1);
  res.escape = static_cast<int>(i);
  res.escape_target = *best_target;
  res.command = cand.twist;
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

}  // namespace chargenav
