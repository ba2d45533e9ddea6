#include "chargenav/local/dwa.hpp"

#include <algorithm>
#include <type_traits>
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

/// plan()'s input checks: a non-finite pose, velocity, target or goal, or a bad moving obstacle.
void check_plan_context(const DwaContext& ctx) {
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
  o.critics.head.weight = 0.05;  // alpha
  o.critics.dist.weight = 0.2;   // beta
  o.critics.vel.weight = 0.1;    // gamma
  o.critics.goal.weight = 0.0;   // delta
  o.critics.align.weight = 0.0;  // epsilon
  return o;
}

DwaOptions improved_dwa() {
  DwaOptions o = traditional_dwa();
  o.critics.goal.weight = 0.2;  // delta
  o.dynamic_heading.enabled = true;
  o.guidance.enabled = true;
  o.predict_moving = true;
  // NB: when nothing is admissible, the sample that keeps the most clearance instead of
  // the brake (a Mecanum base strafes or backs away from what keeps coming; issue 9).
  o.escape.enabled = true;
  // NB: a static contact is certain, a predicted (tracked, grown) moving disc is not: the
  // escape keeps clear of the walls first (0.14; under realistic, paper_moving 194 ->
  // 200/200 and no active contact; the ideal results unchanged).
  o.escape.static_first = true;
  // NB: a start the robot's cover calls unsafe is tried again with two rows of discs
  // (0.15; under realistic: map_circular 18 -> 24/50, tb3_sandbox 49 -> 50/50; no ideal
  // episode changed: none starts a cycle unsafe).
  o.safety.fine_rows = 2;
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
  // The built-in critic set, each critic with its weight and options.
  critics_ = options_.critics;
  footprint_ = covering_circles(robot_.footprint);
  if (options_.safety.fine_rows > 0 && robot_.footprint.shape == FootprintShape::rectangle) {
    Footprint fine = robot_.footprint;
    fine.covering_rows = options_.safety.fine_rows;
    fine.covering_circles = 0;
    fine_footprint_ = covering_circles(fine);
  }
  // NB: alignment means something only for a base that can choose its heading
  // independently of its motion and a footprint whose extent depends on the heading.
  align_active_ = options_.align.enabled && robot_.holonomic() &&
                  !(footprint_.size() == 1 && footprint_[0].center == Vec2{});
  steps_ = rollout_steps(options_.rollout);
  const auto max_samples = static_cast<std::size_t>(max_sample_count(robot_, options_.samples));
  // NB: + 1 for the escape manoeuvre, appended after the samples.
  samples_.reserve(max_samples);
  turn_trig_.reserve(max_samples);
  candidates_.reserve(max_samples + 1);
  poses_.resize((max_samples + 1) * static_cast<std::size_t>(steps_ + 1));
  if (options_.escape.enabled) make_escape_targets();
}

CriticContext DwaPlanner::critic_context(const DwaContext& ctx, double& path_s0) {
  const SafetyOptions& so = options_.safety;
  CriticContext c;
  c.target = ctx.local_target;
  c.static_clearance = StaticClearance(ctx.obstacles.map, ctx.obstacles.field, so.outside_map_blocked,
                                       so.static_bound);
  c.footprint = footprint_;
  c.predict_moving = options_.predict_moving;
  c.clearance_cap_m = so.clearance_cap_m;
  c.safety_margin_m = so.safety_margin_m;
  c.sweep_margin = so.sweep_margin;

  // Broad phase over the whole window: keep the moving obstacles any sample can reach.
  const DynamicWindow w = dynamic_window(robot_, ctx.velocity, options_.control_period_s);
  const double horizon = options_.rollout.horizon_s;
  const double vmax = max_window_speed(w);
  // NB: the larger of both covers' bounds, so the fine cover's cycles see the same obstacles.
  const double fp_reach = std::max(bounding_radius(footprint_), bounding_radius(fine_footprint_));
  const double reach = vmax * horizon + fp_reach;
  const double rot_step = std::max(std::abs(w.wz.lo), std::abs(w.wz.hi)) * fp_reach;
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

void DwaPlanner::add_critic(UserCritic critic) {
  if (critic.name().empty()) throw InvalidInput("dwa critic: expected a non-empty name");
  if (!std::isfinite(critic.weight()) || critic.weight() < 0.0)
    throw InvalidInput("dwa critic '" + critic.name() + "': weight expected finite and >= 0, got " +
                       std::to_string(critic.weight()));
  user_critics_.push_back(std::move(critic));
}

DwaPlanner::Cycle DwaPlanner::cycle(const DwaContext& ctx, const CriticContext& cc) const {
  Cycle cy;
  cy.use_goal = options_.guidance.enabled && cc.path != nullptr;
  cy.use_align = align_active_ && cc.path != nullptr;
  const Vec2 goal = ctx.goal.value_or(ctx.local_target);
  const Vec2 alpha_ref = options_.dynamic_heading.distance_to == HeadingDistanceTo::goal ? goal : ctx.local_target;
  cy.alpha = heading_weight(critics_.head.weight, options_.dynamic_heading, distance(ctx.pose.position(), alpha_ref));
  cy.weight = critics_.weights();
  cy.weight[static_cast<int>(CriticId::head)] = cy.alpha;
  if (!cy.use_goal) cy.weight[static_cast<int>(CriticId::goal)] = 0.0;
  if (!cy.use_align) cy.weight[static_cast<int>(CriticId::align)] = 0.0;
  cy.unsafe_now = start_unsafe(ctx, cc);
  return cy;
}

DwaResult DwaPlanner::plan(const DwaContext& ctx) {
  check_plan_context(ctx);
  DwaResult res;
  const CriticContext cc = critic_context(ctx, res.path_s0);
  Cycle cy = cycle(ctx, cc);
  // NB: an unsafe start is tried again with the fine cover (SafetyOptions::fine_rows);
  // the escape, when nothing is admissible, still judges with the robot's own cover.
  const bool unsafe_now = cy.unsafe_now;
  CriticContext fine;
  if (unsafe_now && !fine_footprint_.empty()) {
    fine = cc;
    fine.footprint = fine_footprint_;
    fill_start_cache(fine, ctx.pose, fine_static_, fine_moving_, fine.start_cache);
    if (!start_unsafe(ctx, fine)) {
      cy.unsafe_now = false;
      res.fine_cover = true;
    }
  }
  const CriticContext& judged = res.fine_cover ? fine : cc;
  sample(ctx);
  const bool batch = evaluate_samples(ctx, judged, cy);
  score_user_critics(judged);
  const int best = normalise_and_select(cy);
  res.chosen = best;
  res.heading_weight = cy.alpha;
  if (best >= 0) {
    res.status = DwaStatus::ok;
    res.command = candidates_[static_cast<std::size_t>(best)].twist;
  } else {
    fallback(ctx, cc, unsafe_now, res);
  }
  res.candidates = candidates_;
  res.user_raw = user_raw_;
  res.user_normalised = user_normalised_;
  res.poses_per_trajectory = steps_ + 1;
  res.dt = options_.rollout.dt_s;
  res.source_ = this;
  lazy_poses_ = batch && !whole_rollouts();
  start_pose_ = ctx.pose;
  return res;
}

void DwaPlanner::sample(const DwaContext& ctx) {
  const DynamicWindow window = dynamic_window(robot_, ctx.velocity, options_.control_period_s);
  generate_samples(robot_, window, options_.samples, ctx.velocity, options_.control_period_s, samples_);
}

bool DwaPlanner::evaluate_samples(const DwaContext& ctx, const CriticContext& cc, const Cycle& cy) {
  const auto n_pose = static_cast<std::size_t>(steps_ + 1);
  const Twist2 brake = brake_proportional(robot_, ctx.velocity, options_.control_period_s);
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
  if (batch) evaluate_batch(ctx, cc, cy);
  for (std::size_t i = 0; i < samples_.size(); ++i) {
    const Twist2 tw = samples_[i];
    DwaCandidate& cand = candidates_[i];
    if (!batch)
      evaluate(cand, tw, std::span<Pose2>(poses_.data() + i * n_pose, n_pose), ctx, cc, cy, &hint,
               euler ? &turn_trig(tw.wz) : nullptr, &path_hint);
    cand.brake_sample = options_.samples.include_brake_sample && i + 1 == samples_.size() && tw == brake;
  }
  return batch;
}

void DwaPlanner::score_user_critics(const CriticContext& cc) {
  const std::size_t n = samples_.size();
  user_raw_.assign(user_critics_.size() * n, 0.0);
  if (user_critics_.empty()) return;
  const auto n_pose = static_cast<std::size_t>(steps_ + 1);
  // NB: whole_rollouts() is true, so poses_ holds every sample's rollout (batch or not).
  const CriticBatch view{samples_, std::span<const Pose2>(poses_.data(), n * n_pose), steps_ + 1,
                         options_.rollout.dt_s};
  for (std::size_t u = 0; u < user_critics_.size(); ++u) {
    UserCritic& critic = user_critics_[u];
    const std::span<double> raw(user_raw_.data() + u * n, n);
    critic.prepare(cc);
    critic.score(view, cc, raw);
    for (std::size_t i = 0; i < n; ++i)
      if (!std::isfinite(raw[i]))
        throw InvalidInput("dwa critic '" + critic.name() + "': raw score of candidate " + std::to_string(i) +
                           " is not finite (expected a finite number)");
  }
}

namespace {

/// sigma of one critic: its range and sum over the admissible samples (each sum in
/// sample order), then the normalised value of a raw score.
struct Sigma {
  double lo = 1e300, hi = -1e300, sum = 0.0;
  bool shift = false;
  void add(double x) noexcept {
    lo = std::min(lo, x);
    hi = std::max(hi, x);
    sum += x;
  }
  /// After the last add(): a signed critic under the sum normalisation is shifted by its minimum.
  void finish(Normalisation n, bool is_signed, int count) noexcept {
    shift = n == Normalisation::sum && is_signed;
    if (shift && count > 0) sum -= lo * count;
  }
  double operator()(Normalisation n, double x) const noexcept {
    switch (n) {
      case Normalisation::sum: return sum > 0.0 ? (shift ? x - lo : x) / sum : 0.0;
      case Normalisation::min_max: return hi > lo ? (x - lo) / (hi - lo) : 0.0;
      case Normalisation::none: break;
    }
    return x;
  }
};

}  // namespace

int DwaPlanner::normalise_and_select(const Cycle& cy) {
  const Normalisation norm = options_.normalisation;
  const std::size_t n = samples_.size(), n_user = user_critics_.size();
  // 1. Every critic's range and sum over the admissible samples, in one pass.
  std::array<Sigma, kCriticCount> sigma{};
  std::vector<Sigma> user_sigma(n_user);  // NB: allocates only with user critics
  int count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const DwaCandidate& cand = candidates_[i];
    if (!cand.admissible) continue;
    for (int k = 0; k < kCriticCount; ++k) sigma[k].add(cand.raw[k]);
    for (std::size_t u = 0; u < n_user; ++u) user_sigma[u].add(user_raw_[u * n + i]);
    ++count;
  }
  for (int k = 0; k < kCriticCount; ++k) sigma[k].finish(norm, critic_is_signed(static_cast<CriticId>(k)), count);
  for (std::size_t u = 0; u < n_user; ++u) user_sigma[u].finish(norm, user_critics_[u].is_signed(), count);
  // 2. NB: a sample "progresses" when it translates and its goal critic (progress along
  //    the path minus deviation) exceeds min_progress_m; the way is free when an
  //    admissible one does, and then only those are selected (standing, turning on the
  //    spot or backing off win only when the robot is blocked).
  constexpr double kStill = 1e-9;
  const double min_progress = options_.stand_still.min_progress_m;
  auto progresses = [&](const DwaCandidate& cand) {
    return std::hypot(cand.twist.vx, cand.twist.vy) > kStill && cand.raw[static_cast<int>(CriticId::goal)] > min_progress;
  };
  bool way_free = false;
  if (options_.stand_still.only_when_blocked && cy.use_goal)
    way_free = std::any_of(candidates_.begin(), candidates_.end(),
                           [&](const DwaCandidate& cand) { return cand.admissible && progresses(cand); });
  // 3. The normalised scores, the weighted totals and the best admissible sample (ties: lowest index).
  user_normalised_.resize(user_raw_.size());
  int best = -1;
  double best_total = -1e300;
  for (std::size_t i = 0; i < n; ++i) {
    DwaCandidate& cand = candidates_[i];
    for (int k = 0; k < kCriticCount; ++k) cand.normalised[k] = sigma[k](norm, cand.raw[k]);
    double g = 0.0;
    for (int k = 0; k < kCriticCount; ++k) g += cy.weight[k] * cand.normalised[k];
    for (std::size_t u = 0; u < n_user; ++u) {
      user_normalised_[u * n + i] = user_sigma[u](norm, user_raw_[u * n + i]);
      g += user_critics_[u].weight() * user_normalised_[u * n + i];
    }
    cand.total = g;
    if (cand.admissible && g > best_total && (!way_free || progresses(cand))) {
      best_total = g;
      best = static_cast<int>(i);
    }
  }
  return best;
}

void DwaPlanner::fallback(const DwaContext& ctx, const CriticContext& cc, bool unsafe_now, DwaResult& res) {
  res.status = unsafe_now ? DwaStatus::start_in_collision : DwaStatus::no_admissible;
  res.command = stop_command(ctx);
  if (options_.escape.enabled) escape(ctx, cc, unsafe_now, res);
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
  const Cycle cy = cycle(ctx, cc);
  const bool unsafe_now = cy.unsafe_now;
  candidates_.resize(1);
  DwaCandidate& cand = candidates_[0];
  evaluate(cand, twist, std::span<Pose2>(poses_.data(), n_pose), ctx, cc, cy);
  // NB: a sampled twist is feasible by construction; a given one must be checked.
  cand.admissible = cand.admissible && robot_.feasible(twist);
  cand.normalised = cand.raw;
  res.heading_weight = options_.critics.head.weight;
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
  user_raw_.clear();
  user_normalised_.clear();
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
                          const CriticContext& cc, const Cycle& cy, ClearanceHint* hint, TurnTrig* trig,
                          int* path_hint) const {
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
  score(cand, tr, ce, cc, cy, trig, path_hint);
}

void DwaPlanner::score(DwaCandidate& cand, const Trajectory& tr, const ClearanceEval& ce, const CriticContext& cc,
                       const Cycle& cy, const TurnTrig* trig, int* path_hint) const {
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
  cand.admissible = !cy.unsafe_now && ce.safe_time >= 0.0 && cand.stop_time <= ce.safe_time + 1e-12;
  // Each built-in critic's raw score (DwaCritics::for_each, statically dispatched): its
  // score(), but for the fast paths of four: head with the cycle's end-heading trig,
  // dist from the clearance evaluated above, goal (with guidance) from the segment hint,
  // align only when active. A new built-in critic takes the plain branch.
  critics_.for_each([&](const auto& c) {
    using C = std::remove_cvref_t<decltype(c)>;
    double raw = 0.0;
    if constexpr (std::is_same_v<C, HeadingCritic>) {
      raw = trig != nullptr ? c.score(tr, cc, trig->cos_end, trig->sin_end) : c.score(tr, cc);
    } else if constexpr (std::is_same_v<C, ClearanceCritic>) {
      raw = std::clamp(ce.min_clearance, 0.0, cc.clearance_cap_m);
    } else if constexpr (std::is_same_v<C, GuidanceCritic>) {
      raw = !cy.use_goal ? 0.0 : path_hint != nullptr ? c.score(tr, cc, *path_hint) : c.score(tr, cc);
    } else if constexpr (std::is_same_v<C, PassageAlignCritic>) {
      raw = cy.use_align ? c.score(tr, cc) : 0.0;
    } else {
      raw = c.score(tr, cc);
    }
    cand.raw[static_cast<int>(C::kId)] = raw;
  });
}

Twist2 DwaPlanner::stop_command(const DwaContext& ctx) const {
  Twist2 c = options_.stop_mode == StopMode::proportional
                 ? brake_proportional(robot_, ctx.velocity, options_.control_period_s)
                 : brake_per_axis(robot_, ctx.velocity, options_.control_period_s);
  if (!robot_.holonomic()) c.vy = 0.0;
  return c;
}

}  // namespace chargenav
