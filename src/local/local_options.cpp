/// DwaOptions and GoalApproachOptions: the declared options and validate().
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "chargenav/core/error.hpp"
#include "chargenav/core/options.hpp"
#include "chargenav/local/dwa.hpp"
#include "chargenav/local/goal_approach.hpp"

namespace chargenav {

namespace {

template <class E>
using Names = std::vector<std::pair<std::string, E>>;

/// The period, the built-in critics' weights, the rollout and the sampling.
void declare_weights_and_rollout(OptionSet<DwaOptions>& d) {
  const OptionBounds nonneg = OptionBounds::non_negative();
  const OptionBounds pos = OptionBounds::positive();
  d.real("control_period_s", [](auto& o) -> auto& { return o.control_period_s; }, pos,
         "T of the dynamic window (s); set from the episode's control_period_s")
      .only(kOptionJson);
  d.real("weights.alpha", [](auto& o) -> auto& { return o.weights.alpha; }, nonneg,
         "weight of head (alpha0 when dynamic_heading is on)");
  d.real("weights.beta", [](auto& o) -> auto& { return o.weights.beta; }, nonneg, "weight of dist");
  d.real("weights.gamma", [](auto& o) -> auto& { return o.weights.gamma; }, nonneg, "weight of vel");
  d.real("weights.delta", [](auto& o) -> auto& { return o.weights.delta; }, nonneg,
         "weight of goal (the global guidance; with guidance.enabled)");
  d.real("weights.epsilon", [](auto& o) -> auto& { return o.weights.epsilon; }, nonneg,
         "weight of align (the passage alignment; with align.enabled)");
  d.real("horizon_s", [](auto& o) -> auto& { return o.rollout.horizon_s; }, pos,
         "simulated time per candidate (s), a multiple of dt_s");
  d.real("dt_s", [](auto& o) -> auto& { return o.rollout.dt_s; }, pos, "rollout step (s)");
  d.choice("integrator", [](auto& o) -> auto& { return o.rollout.integrator; },
           Names<Integrator>{{"euler", Integrator::euler}, {"exact", Integrator::exact}},
           "rollout motion model: the SPEC's Euler steps or exact arcs");
  d.integer("samples.vx", [](auto& o) -> auto& { return o.sampling.vx_samples; }, 1, 1000,
            "vx values sampled over the window");
  d.integer("samples.vy", [](auto& o) -> auto& { return o.sampling.vy_samples; }, 1, 1000,
            "vy values (holonomic robots only)");
  d.integer("samples.wz", [](auto& o) -> auto& { return o.sampling.wz_samples; }, 1, 1000, "wz values");
  d.flag("samples.snap_zero", [](auto& o) -> auto& { return o.sampling.snap_zero; },
         "the axis value nearest 0 is exactly 0 when 0 lies in the window");
  d.flag("samples.include_brake_sample", [](auto& o) -> auto& { return o.sampling.include_brake_sample; },
         "the proportional brake is always one sample");
}

/// The clearance and safety options.
void declare_safety(OptionSet<DwaOptions>& d) {
  const OptionBounds nonneg = OptionBounds::non_negative();
  const OptionBounds pos = OptionBounds::positive();
  d.real("clearance_cap_m", [](auto& o) -> auto& { return o.safety.clearance_cap_m; }, pos,
         "cap (m) of the dist critic");
  d.real("safety_margin_m", [](auto& o) -> auto& { return o.safety.safety_margin_m; }, nonneg,
         "extra clearance (m) every rollout pose needs");
  d.flag("sweep_margin", [](auto& o) -> auto& { return o.safety.sweep_margin; },
         "the clearance between rollout poses is bounded too (docs/dwa.md)");
  d.flag("outside_map_blocked", [](auto& o) -> auto& { return o.safety.outside_map_blocked; },
         "the map's outer edge counts as an obstacle");
  d.choice("static_bound", [](auto& o) -> auto& { return o.safety.static_bound; },
           Names<StaticBound>{{"half_diagonal", StaticBound::half_diagonal},
                              {"centre_offset", StaticBound::centre_offset}},
           "the conservative bound of the clearance between cell centres (docs/dwa.md)");
}

/// Improvements 1 and 2: alpha(d) and the global guidance.
void declare_heading_and_guidance(OptionSet<DwaOptions>& d) {
  const OptionBounds nonneg = OptionBounds::non_negative();
  const OptionBounds pos = OptionBounds::positive();
  d.flag("dynamic_heading.enabled", [](auto& o) -> auto& { return o.dynamic_heading.enabled; },
         "improvement 1: alpha(d) = alpha0 (1 + gain exp(-d / decay_m))");
  d.real("dynamic_heading.gain", [](auto& o) -> auto& { return o.dynamic_heading.gain; }, nonneg,
         "k: alpha at the target is (1 + k) alpha0");
  d.real("dynamic_heading.decay_m", [](auto& o) -> auto& { return o.dynamic_heading.decay_m; }, pos,
         "d0 (m): distance scale of the growth");
  d.choice("dynamic_heading.distance_to", [](auto& o) -> auto& { return o.dynamic_heading.distance_to; },
           Names<HeadingDistanceTo>{{"goal", HeadingDistanceTo::goal},
                                    {"local_target", HeadingDistanceTo::local_target}},
           "what d of alpha(d) is measured to");
  d.flag("guidance.enabled", [](auto& o) -> auto& { return o.guidance.enabled; },
         "improvement 2: the global guidance term (weight weights.delta)");
  d.real("guidance.progress_weight", [](auto& o) -> auto& { return o.guidance.progress_weight; }, nonneg,
         "per metre of progress along the path");
  d.real("guidance.deviation_weight", [](auto& o) -> auto& { return o.guidance.deviation_weight; }, nonneg,
         "per metre of distance from the path");
  d.real("guidance.lookback_m", [](auto& o) -> auto& { return o.guidance.lookback_m; }, nonneg,
         "trajectory ends are projected from this far behind the pose's projection (m)");
  d.real("guidance.lookahead_margin_m", [](auto& o) -> auto& { return o.guidance.lookahead_margin_m; }, nonneg,
         "... to this far past the fastest sample's reach (m)");
  d.real("guidance.hint_window_m", [](auto& o) -> auto& { return o.guidance.hint_window_m; }, pos,
         "the pose is projected within this distance (m) of the previous projection");
}

/// Narrow passages (align, stand_still) and the escape.
void declare_passages_and_escape(OptionSet<DwaOptions>& d) {
  const OptionBounds nonneg = OptionBounds::non_negative();
  const OptionBounds pos = OptionBounds::positive();
  d.flag("align.enabled", [](auto& o) -> auto& { return o.align.enabled; },
         "passage alignment of a holonomic non-round base (weight weights.epsilon)");
  d.real("align.lookahead_m", [](auto& o) -> auto& { return o.align.lookahead_m; }, nonneg,
         "how far along the path past the trajectory's end (m)");
  d.real("align.step_m", [](auto& o) -> auto& { return o.align.step_m; }, pos, "path sample spacing (m)");
  d.real("align.cap_m", [](auto& o) -> auto& { return o.align.cap_m; }, pos,
         "clearance (m) above which a heading counts as fitting");
  d.flag("stand_still.only_when_blocked", [](auto& o) -> auto& { return o.stand_still.only_when_blocked; },
         "the zero twist is not chosen while a progressing sample is admissible");
  d.real("stand_still.min_progress_m", [](auto& o) -> auto& { return o.stand_still.min_progress_m; }, nonneg,
         "goal critic (m over the horizon) that counts as progress");
  d.flag("escape.enabled", [](auto& o) -> auto& { return o.escape.enabled; },
         "nothing admissible: the manoeuvre that stays safe longest instead of braking");
  d.integer("escape.steps", [](auto& o) -> auto& { return o.escape.steps; }, 1, 10000,
            "rollout poses a manoeuvre is judged over");
  d.integer("escape.targets.vx", [](auto& o) -> auto& { return o.escape.vx_targets; }, 1, 100,
            "target values of vx over Vs");
  d.integer("escape.targets.vy", [](auto& o) -> auto& { return o.escape.vy_targets; }, 1, 100,
            "target values of vy (holonomic robots)");
  d.flag("escape.static_first", [](auto& o) -> auto& { return o.escape.static_first; },
         "rank manoeuvres by their time clear of the static obstacles first, then of everything");
  d.integer("escape.targets.wz", [](auto& o) -> auto& { return o.escape.wz_targets; }, 1, 100,
            "target values of wz");
}

/// The buffer limits, prediction and the critics' variants.
void declare_limits_and_choices(OptionSet<DwaOptions>& d) {
  constexpr long long kMax = std::numeric_limits<long long>::max();
  d.integer("limits.max_samples", [](auto& o) -> auto& { return o.limits.max_samples; }, 1, kMax,
            "most samples per cycle (docs/scenarios.md, Limits)");
  d.integer("limits.max_rollout_poses", [](auto& o) -> auto& { return o.limits.max_rollout_poses; }, 1, kMax,
            "most rollout poses per cycle");
  d.flag("predict_moving", [](auto& o) -> auto& { return o.predict_moving_obstacles; },
         "improvement 3: moving obstacles at constant velocity along the rollout");
  d.choice("normalisation", [](auto& o) -> auto& { return o.normalisation; },
           Names<Normalisation>{{"sum", Normalisation::sum}, {"min_max", Normalisation::min_max},
                                {"none", Normalisation::none}},
           "sigma, per critic over the admissible samples");
  d.choice("heading_reference", [](auto& o) -> auto& { return o.heading_reference; },
           Names<HeadingReference>{{"velocity_direction", HeadingReference::velocity_direction},
                                   {"body_heading", HeadingReference::body_heading}},
           "what the heading critic measures");
  d.choice("velocity_measure", [](auto& o) -> auto& { return o.velocity_measure; },
           Names<VelocityMeasure>{{"translational_speed", VelocityMeasure::translational_speed},
                                  {"forward_speed", VelocityMeasure::forward_speed}},
           "what the vel critic measures");
  d.choice("stop_mode", [](auto& o) -> auto& { return o.stop_mode; },
           Names<StopMode>{{"proportional", StopMode::proportional}, {"per_axis", StopMode::per_axis}},
           "the brake when nothing is admissible");
}

}  // namespace

const OptionSet<DwaOptions>& dwa_option_set() {
  // NB: declared in this order (the docs tables and --help list them so).
  static const OptionSet<DwaOptions> set = [] {
    OptionSet<DwaOptions> d(improved_dwa());
    declare_weights_and_rollout(d);
    declare_safety(d);
    declare_heading_and_guidance(d);
    declare_passages_and_escape(d);
    declare_limits_and_choices(d);
    return d;
  }();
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
  //    buffers from these).
  const int steps = rollout_steps(rollout);
  require_count(steps, 1, 10000, "dwa.horizon_s / dt_s");
  const long long samples = static_cast<long long>(sampling.vx_samples) * sampling.vy_samples *
                                sampling.wz_samples + (sampling.include_brake_sample ? 1 : 0);
  if (samples > limits.max_samples)
    throw InvalidInput("dwa.sampling: " + std::to_string(sampling.vx_samples) + " x " +
                       std::to_string(sampling.vy_samples) + " x " + std::to_string(sampling.wz_samples) +
                       " samples (vx_samples x vy_samples x wz_samples) is more than the limit of " +
                       std::to_string(limits.max_samples) + " samples (dwa.limits.max_samples)");
  const long long poses = samples * (static_cast<long long>(steps) + 1);
  if (poses > limits.max_rollout_poses)
    throw InvalidInput("dwa.rollout: " + std::to_string(samples) + " samples x " + std::to_string(steps + 1) +
                       " poses (horizon_s / dt_s + 1) = " + std::to_string(poses) + " rollout poses (" +
                       std::to_string(poses * static_cast<long long>(sizeof(Pose2)) >> 20) +
                       " MiB) is more than the limit of " + std::to_string(limits.max_rollout_poses) +
                       " poses (dwa.limits.max_rollout_poses)");
  require_option(align.lookahead_m / align.step_m <= 1000.0, "dwa.align.lookahead_m",
                 "at most 1000 steps of align.step_m", align.lookahead_m);
}

const OptionSet<GoalApproachOptions>& goal_approach_option_set() {
  static const OptionSet<GoalApproachOptions> set = [] {
    OptionSet<GoalApproachOptions> d;
    d.flag("enabled", [](auto& o) -> auto& { return o.enabled; },
           "the final approach and the rotation to the goal heading (docs/simulation.md)");
    d.real("distance_m", [](auto& o) -> auto& { return o.distance_m; }, OptionBounds::non_negative(),
           "holonomic bases translate straight to the goal from this close (m; 0 = never)");
    d.real("settle_share", [](auto& o) -> auto& { return o.settle_share; }, OptionBounds::open_closed(0.0, 1.0),
           "the translation ends within this share of the position tolerance")
        .what("a share in (0, 1]");
    return d;
  }();
  return set;
}

void GoalApproachOptions::validate() const { goal_approach_option_set().validate(*this, "fusion.approach"); }

}  // namespace chargenav
