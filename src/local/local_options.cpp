/// DwaOptions and GoalApproachOptions: the declared options and validate().
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/option_member.hpp"
#include "chargenav/core/error.hpp"
#include "chargenav/core/options.hpp"
#include "chargenav/local/dwa.hpp"
#include "chargenav/local/goal_approach.hpp"

namespace chargenav {

namespace {

template <class E>
using Names = std::vector<std::pair<std::string, E>>;

// NB: the declared names are the member paths (CHARGENAV_MEMBER). The rollout's and
// safety options' flat names of issue 11 (horizon_s, dt_s, clearance_cap_m, ...) and the
// critics' (weights.alpha, guidance.progress_weight, align.cap_m, heading_reference, ...)
// are their aliases (OptionMore::alias, issue 24): old scenario files still read.

/// The period, the built-in critics' weights, the rollout and the sampling.
template <class O>
void visit_weights_and_rollout(OptionVisitor& v, O& o) {
  const OptionBounds nonneg = OptionBounds::non_negative();
  const OptionBounds pos = OptionBounds::positive();
  v.real(CHARGENAV_MEMBER(o, control_period_s), pos,
         "T of the dynamic window (s); set from the episode's control_period_s", {.surfaces = kOptionJson});
  v.real(CHARGENAV_MEMBER(o, critics.head.weight), nonneg, "weight of head (alpha0 when dynamic_heading is on)",
         {.alias = "weights.alpha"});
  v.real(CHARGENAV_MEMBER(o, critics.dist.weight), nonneg, "weight of dist", {.alias = "weights.beta"});
  v.real(CHARGENAV_MEMBER(o, critics.vel.weight), nonneg, "weight of vel", {.alias = "weights.gamma"});
  v.real(CHARGENAV_MEMBER(o, critics.goal.weight), nonneg,
         "weight of goal (the global guidance; with guidance.enabled)", {.alias = "weights.delta"});
  v.real(CHARGENAV_MEMBER(o, critics.align.weight), nonneg,
         "weight of align (the passage alignment; with align.enabled)", {.alias = "weights.epsilon"});
  v.real(CHARGENAV_MEMBER(o, rollout.horizon_s), pos, "simulated time per candidate (s), a multiple of rollout.dt_s",
         {.alias = "horizon_s"});
  v.real(CHARGENAV_MEMBER(o, rollout.dt_s), pos, "rollout step (s)", {.alias = "dt_s"});
  v.choice(CHARGENAV_MEMBER(o, rollout.integrator),
           Names<Integrator>{{"euler", Integrator::euler}, {"exact", Integrator::exact}},
           "rollout motion model: the SPEC's Euler steps or exact arcs", {.alias = "integrator"});
  v.integer(CHARGENAV_MEMBER(o, samples.vx), 1, 1000, "vx values sampled over the window");
  v.integer(CHARGENAV_MEMBER(o, samples.vy), 1, 1000, "vy values (holonomic robots only)");
  v.integer(CHARGENAV_MEMBER(o, samples.wz), 1, 1000, "wz values");
  v.flag(CHARGENAV_MEMBER(o, samples.snap_zero), "the axis value nearest 0 is exactly 0 when 0 lies in the window");
  v.flag(CHARGENAV_MEMBER(o, samples.include_brake_sample), "the proportional brake is always one sample");
}

/// The clearance and safety options.
template <class O>
void visit_safety(OptionVisitor& v, O& o) {
  const OptionBounds nonneg = OptionBounds::non_negative();
  const OptionBounds pos = OptionBounds::positive();
  v.real(CHARGENAV_MEMBER(o, safety.clearance_cap_m), pos, "cap (m) of the dist critic", {.alias = "clearance_cap_m"});
  v.real(CHARGENAV_MEMBER(o, safety.safety_margin_m), nonneg, "extra clearance (m) every rollout pose needs",
         {.alias = "safety_margin_m"});
  v.flag(CHARGENAV_MEMBER(o, safety.sweep_margin), "the clearance between rollout poses is bounded too (docs/dwa.md)",
         {.alias = "sweep_margin"});
  v.flag(CHARGENAV_MEMBER(o, safety.outside_map_blocked), "the map's outer edge counts as an obstacle",
         {.alias = "outside_map_blocked"});
  v.choice(CHARGENAV_MEMBER(o, safety.static_bound),
           Names<StaticBound>{{"half_diagonal", StaticBound::half_diagonal},
                              {"centre_offset", StaticBound::centre_offset}},
           "the conservative bound of the clearance between cell centres (docs/dwa.md)", {.alias = "static_bound"});
  v.integer(CHARGENAV_MEMBER(o, safety.fine_rows), 0, 8,
            "rows of a finer cover of a rectangle, tried when the robot's cover calls the start unsafe (0: none)");
}

/// Improvements 1 and 2: alpha(d) and the global guidance.
template <class O>
void visit_heading_and_guidance(OptionVisitor& v, O& o) {
  const OptionBounds nonneg = OptionBounds::non_negative();
  const OptionBounds pos = OptionBounds::positive();
  v.flag(CHARGENAV_MEMBER(o, dynamic_heading.enabled), "improvement 1: alpha(d) = alpha0 (1 + gain exp(-d / decay_m))");
  v.real(CHARGENAV_MEMBER(o, dynamic_heading.gain), nonneg, "k: alpha at the target is (1 + k) alpha0");
  v.real(CHARGENAV_MEMBER(o, dynamic_heading.decay_m), pos, "d0 (m): distance scale of the growth");
  v.choice(CHARGENAV_MEMBER(o, dynamic_heading.distance_to),
           Names<HeadingDistanceTo>{{"goal", HeadingDistanceTo::goal},
                                    {"local_target", HeadingDistanceTo::local_target}},
           "what d of alpha(d) is measured to");
  v.flag(CHARGENAV_MEMBER(o, guidance.enabled), "improvement 2: the global guidance term (weight critics.goal.weight)");
  v.real(CHARGENAV_MEMBER(o, critics.goal.progress_weight), nonneg, "per metre of progress along the path",
         {.alias = "guidance.progress_weight"});
  v.real(CHARGENAV_MEMBER(o, critics.goal.deviation_weight), nonneg, "per metre of distance from the path",
         {.alias = "guidance.deviation_weight"});
  v.real(CHARGENAV_MEMBER(o, guidance.lookback_m), nonneg,
         "trajectory ends are projected from this far behind the pose's projection (m)");
  v.real(CHARGENAV_MEMBER(o, guidance.lookahead_margin_m), nonneg,
         "... to this far past the fastest sample's reach (m)");
  v.real(CHARGENAV_MEMBER(o, guidance.hint_window_m), pos,
         "the pose is projected within this distance (m) of the previous projection");
}

/// Narrow passages (align, stand_still) and the escape.
template <class O>
void visit_passages_and_escape(OptionVisitor& v, O& o) {
  const OptionBounds nonneg = OptionBounds::non_negative();
  const OptionBounds pos = OptionBounds::positive();
  v.flag(CHARGENAV_MEMBER(o, align.enabled),
         "passage alignment of a holonomic non-round base (weight critics.align.weight)");
  v.real(CHARGENAV_MEMBER(o, critics.align.lookahead_m), nonneg,
         "how far along the path past the trajectory's end (m)", {.alias = "align.lookahead_m"});
  v.real(CHARGENAV_MEMBER(o, critics.align.step_m), pos, "path sample spacing (m)", {.alias = "align.step_m"});
  v.real(CHARGENAV_MEMBER(o, critics.align.cap_m), pos, "clearance (m) above which a heading counts as fitting",
         {.alias = "align.cap_m"});
  v.flag(CHARGENAV_MEMBER(o, stand_still.only_when_blocked),
         "the zero twist is not chosen while a progressing sample is admissible");
  v.real(CHARGENAV_MEMBER(o, stand_still.min_progress_m), nonneg,
         "goal critic (m over the horizon) that counts as progress");
  v.flag(CHARGENAV_MEMBER(o, escape.enabled),
         "nothing admissible: the manoeuvre that stays safe longest instead of braking");
  v.integer(CHARGENAV_MEMBER(o, escape.steps), 1, 10000, "rollout poses a manoeuvre is judged over");
  v.integer(CHARGENAV_MEMBER(o, escape.targets.vx), 1, 100, "target values of vx over Vs");
  v.integer(CHARGENAV_MEMBER(o, escape.targets.vy), 1, 100, "target values of vy (holonomic robots)");
  v.flag(CHARGENAV_MEMBER(o, escape.static_first),
         "rank manoeuvres by their time clear of the static obstacles first, then of everything");
  v.integer(CHARGENAV_MEMBER(o, escape.targets.wz), 1, 100, "target values of wz");
  v.flag(CHARGENAV_MEMBER(o, escape.exit_first),
         "start already unsafe: rank manoeuvres by how soon they are safe for good, then by their end clearance");
}

/// The buffer limits, prediction and the critics' variants.
template <class O>
void visit_limits_and_choices(OptionVisitor& v, O& o) {
  constexpr long long kMax = std::numeric_limits<long long>::max();
  v.integer(CHARGENAV_MEMBER(o, limits.max_samples), 1, kMax, "most samples per cycle (docs/scenarios.md, Limits)");
  v.integer(CHARGENAV_MEMBER(o, limits.max_rollout_poses), 1, kMax, "most rollout poses per cycle");
  v.flag(CHARGENAV_MEMBER(o, predict_moving), "improvement 3: moving obstacles at constant velocity along the rollout");
  v.choice(CHARGENAV_MEMBER(o, normalisation),
           Names<Normalisation>{{"sum", Normalisation::sum}, {"min_max", Normalisation::min_max},
                                {"none", Normalisation::none}},
           "sigma, per critic over the admissible samples");
  v.choice(CHARGENAV_MEMBER(o, critics.head.reference),
           Names<HeadingReference>{{"velocity_direction", HeadingReference::velocity_direction},
                                   {"body_heading", HeadingReference::body_heading}},
           "what the heading critic measures", {.alias = "heading_reference"});
  v.choice(CHARGENAV_MEMBER(o, critics.vel.measure),
           Names<VelocityMeasure>{{"translational_speed", VelocityMeasure::translational_speed},
                                  {"forward_speed", VelocityMeasure::forward_speed}},
           "what the vel critic measures", {.alias = "velocity_measure"});
  v.choice(CHARGENAV_MEMBER(o, stop_mode),
           Names<StopMode>{{"proportional", StopMode::proportional}, {"per_axis", StopMode::per_axis}},
           "the brake when nothing is admissible");
}

/// DwaOptions' fields, in the order of the docs tables and --help.
template <class O>
void visit_dwa(OptionVisitor& v, O& o) {
  visit_weights_and_rollout(v, o);
  visit_safety(v, o);
  visit_heading_and_guidance(v, o);
  visit_passages_and_escape(v, o);
  visit_limits_and_choices(v, o);
  // NB: a new built-in critic's own options (critics.<name>.*, src/local/critics.cpp).
  v.include(critic_option_set(), CHARGENAV_MEMBER(o, critics));
}

}  // namespace

const OptionSet<DwaOptions>& dwa_option_set() {
  static const OptionSet<DwaOptions> set(improved_dwa(), visit_dwa<DwaOptions>, visit_dwa<const DwaOptions>);
  return set;
}

namespace {

int rollout_steps(const RolloutOptions& r) {
  const double q = r.horizon_s / r.dt_s;
  const double steps = std::round(q);
  if (std::abs(q - steps) > 1e-9 * std::max(1.0, q))
    option_error("dwa.horizon_s", "a multiple of dt_s (" + format_option_number(r.dt_s) + ")",
                 format_option_number(r.horizon_s));
  return static_cast<int>(steps);
}

}  // namespace

void DwaOptions::validate() const {
  // 1. Every declared field within its constraint.
  dwa_option_set().validate(*this, "dwa");
  // 2. The rollout and the buffer sizes, before any allocation (DwaPlanner sizes its
  //    buffers from these); each in the one message form, naming the field to change.
  const int steps = rollout_steps(rollout);
  if (steps < 1 || steps > 10000)
    option_error("dwa.horizon_s", "1..10000 steps of dt_s (" + format_option_number(rollout.dt_s) + ")",
                 format_option_number(rollout.horizon_s) + " (" + std::to_string(steps) + " steps)");
  const long long brake = samples.include_brake_sample ? 1 : 0;
  const long long n = static_cast<long long>(samples.vx) * samples.vy * samples.wz + brake;
  if (n > limits.max_samples)
    option_error("dwa.samples", "at most limits.max_samples (" + std::to_string(limits.max_samples) +
                                    ") samples (vx x vy x wz + the brake sample)",
                 std::to_string(samples.vx) + " x " + std::to_string(samples.vy) + " x " + std::to_string(samples.wz) +
                     " + " + std::to_string(brake) + " = " + std::to_string(n));
  const long long poses = n * (static_cast<long long>(steps) + 1);
  if (poses > limits.max_rollout_poses)
    option_error("dwa.horizon_s", "at most limits.max_rollout_poses (" + std::to_string(limits.max_rollout_poses) +
                                      ") rollout poses (samples x (horizon_s / dt_s + 1))",
                 std::to_string(n) + " x " + std::to_string(steps + 1) + " = " + std::to_string(poses) + " (" +
                     std::to_string(poses * static_cast<long long>(sizeof(Pose2)) >> 20) + " MiB)");
  require_option(critics.align.lookahead_m / critics.align.step_m <= 1000.0, "dwa.align.lookahead_m",
                 "at most 1000 steps of align.step_m", critics.align.lookahead_m);
}

namespace {

template <class O>
void visit_goal_approach(OptionVisitor& v, O& o) {
  v.flag(CHARGENAV_MEMBER(o, enabled), "the final approach and the rotation to the goal heading (docs/simulation.md)");
  v.real(CHARGENAV_MEMBER(o, distance_m), OptionBounds::non_negative(),
         "holonomic bases translate straight to the goal from this close (m; 0 = never)");
  v.real(CHARGENAV_MEMBER(o, settle_share), OptionBounds::open_closed(0.0, 1.0),
         "the translation ends within this share of the position tolerance", {.what = "a share in (0, 1]"});
}

}  // namespace

const OptionSet<GoalApproachOptions>& goal_approach_option_set() {
  static const OptionSet<GoalApproachOptions> set(GoalApproachOptions{}, visit_goal_approach<GoalApproachOptions>,
                                                  visit_goal_approach<const GoalApproachOptions>);
  return set;
}

void GoalApproachOptions::validate() const { goal_approach_option_set().validate(*this, "fusion.approach"); }

}  // namespace chargenav
