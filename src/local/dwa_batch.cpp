/// DwaPlanner's batch evaluation (Euler rollouts): the samples grouped by turn rate,
/// each group's rollouts as structure-of-arrays rows, the group's clearance
/// (local/clearance_batch.hpp), then each member's scores (docs/dwa.md, "Performance").
#include <algorithm>
#include <cmath>
#include <numbers>

#include "chargenav/local/dwa.hpp"

namespace chargenav {

void DwaPlanner::evaluate_batch(const DwaContext& ctx, const CriticContext& cc, const Cycle& cy) {
  const double dt = options_.rollout.dt_s;
  const auto n_pose = static_cast<std::size_t>(steps_ + 1);
  detail::BatchBuffers& b = batch_;
  group_by_turn_rate();
  const bool single = cc.footprint.size() == 1 && cc.footprint[0].center == Vec2{};
  int path_hint = -1;  // NB: the group's members come in neighbouring order (vx, then vy)
  for (std::size_t t = 0; t < turn_trig_.size(); ++t) {
    const int first = b.group_start[t], count = b.group_start[t + 1] - first;
    if (count == 0) continue;
    const std::span<const int> members(b.members.data() + first, static_cast<std::size_t>(count));
    TurnTrig& trig = turn_trig_[t];
    const double max_turn = roll_group(ctx, members, trig, single);
    // The clearance of the whole group: the moving obstacles', then the static ones'.
    const auto str = static_cast<std::size_t>(detail::batch_stride(count));
    const detail::HeadingGroup g{count, static_cast<int>(str), static_cast<int>(n_pose), b.x.data(), b.y.data(), b.cos_k.data(),
                                 b.sin_k.data(), b.speed.data(), b.vxdt.data(), b.vydt.data(), b.rot_c.data(),
                                 b.rot_s.data(), std::abs(trig.wz), dt};
    b.group_min.resize(members.size());
    b.group_first.resize(members.size());
    detail::moving_clearance_batch(cc, g, b.scratch, b.group_min, b.group_first);
    detail::static_clearance_batch(cc, g, b.step2, max_turn, b.group_min, b.group_first);
    score_group(cc, cy, members, trig, path_hint);
  }
}

void DwaPlanner::group_by_turn_rate() {
  // Each sample's turn rate, and the members of each (a counting sort keeps the sample
  // order within a group).
  const std::size_t n_samples = samples_.size();
  detail::BatchBuffers& b = batch_;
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
  std::vector<int>& fill = b.group_first;  // NB: scratch cursor per turn
  fill.assign(b.group_start.begin(), b.group_start.end() - 1);
  for (std::size_t i = 0; i < n_samples; ++i)
    b.members[static_cast<std::size_t>(fill[static_cast<std::size_t>(b.turn_of[i])]++)] = static_cast<int>(i);
}

double DwaPlanner::roll_group(const DwaContext& ctx, std::span<const int> mem, TurnTrig& trig, bool single) {
  // NB: rollout_euler's recurrence, operation for operation: the heading's cos/sin (and
  // theta_k, taken from the first member's rollout) depend on the turn rate only, and
  // x/y of every member then advance by vxdt c - vydt s, vxdt s + vydt c.
  const double dt = options_.rollout.dt_s;
  const auto n_pose = static_cast<std::size_t>(steps_ + 1);
  const std::size_t cnt = mem.size();
  detail::BatchBuffers& b = batch_;
  const std::span<Pose2> buf0(poses_.data() + static_cast<std::size_t>(mem[0]) * n_pose, n_pose);
  rollout_euler(ctx.pose, samples_[static_cast<std::size_t>(mem[0])], dt, cos_start_, sin_start_, trig.cos_step,
                trig.sin_step, buf0);
  if (!trig.end_known) {
    trig.cos_end = std::cos(buf0.back().theta);
    trig.sin_end = std::sin(buf0.back().theta);
    trig.end_known = true;
  }
  // NB: rows padded to whole tiles with copies of the last member (clearance_batch.hpp).
  const auto str = static_cast<std::size_t>(detail::batch_stride(static_cast<int>(cnt)));
  for (auto* v : {&b.x, &b.y}) v->resize(n_pose * str);
  for (auto* v : {&b.speed, &b.vxdt, &b.vydt, &b.step2}) v->resize(str);
  for (auto* v : {&b.cos_k, &b.sin_k, &b.rot_c, &b.rot_s, &b.theta}) v->resize(n_pose);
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
  // The group's headings, and the largest heading step (the static skipping's).
  double max_turn = 0.0;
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
  return max_turn;
}

void DwaPlanner::score_group(const CriticContext& cc, const Cycle& cy, std::span<const int> mem, TurnTrig& trig,
                             int& path_hint) {
  // NB: safe_time as ClearanceCritic::evaluate's. The members' poses stay in the rows
  // unless whole_rollouts(): then each rollout is stored in its poses_ slot (the rows'
  // values, bit for bit what DwaResult::trajectory() would roll out again) and the
  // critics get it whole; otherwise they get the end pose alone.
  const double dt = options_.rollout.dt_s;
  const auto n_pose = static_cast<std::size_t>(steps_ + 1);
  const int n = static_cast<int>(n_pose);
  const detail::BatchBuffers& b = batch_;
  const auto str = static_cast<std::size_t>(detail::batch_stride(static_cast<int>(mem.size())));
  const bool whole = whole_rollouts();
  for (std::size_t m = 0; m < mem.size(); ++m) {
    const auto i = static_cast<std::size_t>(mem[m]);
    ClearanceEval ce;
    ce.min_clearance = b.group_min[m];
    ce.first_unsafe = b.group_first[m];
    ce.safe_time = ce.first_unsafe == n ? dt * (n - 1) : dt * (ce.first_unsafe - 1);
    Pose2 end{b.x[(n_pose - 1) * str + m], b.y[(n_pose - 1) * str + m], b.theta[n_pose - 1]};
    std::span<const Pose2> poses(&end, 1);
    if (whole) {
      Pose2* slot = poses_.data() + i * n_pose;
      for (std::size_t k = 0; k < n_pose; ++k) slot[k] = Pose2{b.x[k * str + m], b.y[k * str + m], b.theta[k]};
      poses = std::span<const Pose2>(slot, n_pose);
    }
    score(candidates_[i], Trajectory{samples_[i], dt, poses}, ce, cc, cy, &trig, &path_hint);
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

}  // namespace chargenav
