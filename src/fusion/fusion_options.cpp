/// The declared options of the fusion module (FusionOptions and its parts) and their
/// validate(). Moved from src/sim/sim_options.cpp with the fusion module (issue 24).
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "chargenav/core/error.hpp"
#include "chargenav/core/options.hpp"
#include "chargenav/fusion/fusion.hpp"

namespace chargenav {

namespace {

const OptionSet<KeyPointOptions>& key_point_option_set() {
  static const OptionSet<KeyPointOptions> set = [] {
    OptionSet<KeyPointOptions> d;
    d.real("key_turn_deg", [](auto& o) -> auto& { return o.turn_deg; }, OptionBounds::open_closed(0.0, 180.0),
           "a vertex where the path has turned more than this (deg) since the last key point is one")
        .what("an angle in (0, 180] deg");
    d.real("key_spacing_m", [](auto& o) -> auto& { return o.spacing_m; }, OptionBounds::non_negative(),
           "... and one every this much arc length (m; 0 = never)");
    return d;
  }();
  return set;
}

const OptionSet<InflationOptions>& inflation_option_set() {
  static const OptionSet<InflationOptions> set = [] {
    OptionSet<InflationOptions> d;
    d.real("inflation_radius_m", [](auto& o) -> auto& { return o.radius_m; }, OptionBounds::any(),
           "the global path's inflation radius (m); < 0: the footprint discs' radius + inflation_margin_m")
        .what("a finite number (m; < 0 = automatic)");
    d.real("inflation_margin_m", [](auto& o) -> auto& { return o.margin_m; }, OptionBounds::non_negative(),
           "added to the automatic radius (m)");
    d.flag("inflation_fallback", [](auto& o) -> auto& { return o.fallback; },
           "nothing found: try half the radius, then none");
    d.flag("carve_endpoints", [](auto& o) -> auto& { return o.carve_endpoints; },
           "a start or goal closer than the radius is planned out of (EndpointPolicy::escape)");
    return d;
  }();
  return set;
}

const OptionSet<ReplanOptions>& replan_option_set() {
  static const OptionSet<ReplanOptions> set = [] {
    const OptionBounds nonneg = OptionBounds::non_negative();
    OptionSet<ReplanOptions> d;
    d.flag("on_blocked", [](auto& o) -> auto& { return o.on_blocked; },
           "re-plan when a sensed obstacle blocks the remaining global path");
    d.integer("no_admissible_cycles", [](auto& o) -> auto& { return o.no_admissible_cycles; }, 0, 1000000,
              "re-plan after this many cycles without an admissible DWA sample (0 = off)");
    d.real("no_progress_s", [](auto& o) -> auto& { return o.no_progress_s; }, nonneg,
           "re-plan after this long (s) without progress_min_m of progress along the path (0 = off)");
    d.real("progress_min_m", [](auto& o) -> auto& { return o.progress_min_m; }, nonneg,
           "progress (m) that counts for no_progress_s");
    d.real("min_interval_s", [](auto& o) -> auto& { return o.min_interval_s; }, nonneg,
           "at most one re-plan per this interval (s) for the two last triggers");
    return d;
  }();
  return set;
}

/// FusionOptions' own keys (the override block's `fusion:`).
const OptionSet<FusionOptions>& fusion_own_option_set() {
  static const OptionSet<FusionOptions> set = [] {
    OptionSet<FusionOptions> d(fusion_preset(Preset::improved));
    d.include("", key_point_option_set(), [](FusionOptions& f) -> KeyPointOptions& { return f.key_points; });
    d.real("reach_radius_m", [](auto& o) -> auto& { return o.reach_radius_m; }, OptionBounds::non_negative(),
           "advance to the next key point within this distance (m; 0 = automatic)");
    d.include("", inflation_option_set(), [](FusionOptions& f) -> InflationOptions& { return f.inflation; });
    d.include("replan", replan_option_set(), [](FusionOptions& f) -> ReplanOptions& { return f.replan; });
    d.include("approach", goal_approach_option_set(),
              [](FusionOptions& f) -> GoalApproachOptions& { return f.approach; });
    d.include("recovery", recovery_option_set(), [](FusionOptions& f) -> RecoveryOptions& { return f.recovery; });
    d.include("tracking", tracking_option_set(), [](FusionOptions& f) -> ObstacleTrackingOptions& { return f.tracking; });
    d.real("pose_smoothing_s", [](auto& o) -> auto& { return o.pose_smoothing_s; }, OptionBounds::non_negative(),
           "time constant (s) of the map <- odom correction filter when the odometry pose is given (0 = off)");
    d.integer("command_latency_cycles", [](auto& o) -> auto& { return o.command_latency_cycles; }, 0, 100,
              "control periods a command takes to reach the motors: the controller plans from its pose and twist "
              "predicted that far through the commands in flight (0 = off)");
    return d;
  }();
  return set;
}

}  // namespace

void KeyPointOptions::validate() const { key_point_option_set().validate(*this, "fusion"); }
void InflationOptions::validate() const { inflation_option_set().validate(*this, "fusion"); }
void ReplanOptions::validate() const { replan_option_set().validate(*this, "fusion.replan"); }

const OptionSet<FusionOptions>& fusion_option_set() {
  static const OptionSet<FusionOptions> set = [] {
    OptionSet<FusionOptions> d(fusion_preset(Preset::improved));
    d.choice("preset", [](auto& o) -> auto& { return o.preset; },
             choice_names({Preset::traditional, Preset::improved}), "the preset these options started from")
        .only(kOptionJson);
    d.include("global", search_option_set(), [](FusionOptions& f) -> SearchOptions& { return f.search; });
    d.flag("smoothing.enabled", [](auto& o) -> auto& { return o.smoothing; },
           "smooth the global path (segmented Bezier, docs/smoothing.md)");
    d.include("smoothing", smooth_option_set(), [](FusionOptions& f) -> SmoothOptions& { return f.smooth; });
    d.include("dwa", dwa_option_set(), [](FusionOptions& f) -> DwaOptions& { return f.dwa; });
    d.include("fusion", fusion_own_option_set(), [](FusionOptions& f) -> FusionOptions& { return f; });
    return d;
  }();
  return set;
}

void FusionOptions::validate() const {
  chargenav::validate(search);
  if (smoothing) validate_smooth_options(smooth);
  dwa.validate();
  fusion_own_option_set().validate(*this, "fusion");
  tracking.validate();
}

}  // namespace chargenav
