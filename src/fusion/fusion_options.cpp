/// The declared options of the fusion module (FusionOptions and its parts) and their
/// validate(). Moved from src/sim/sim_options.cpp with the fusion module (issue 24).
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <string_view>

#include "core/option_member.hpp"
#include "chargenav/core/error.hpp"
#include "chargenav/core/options.hpp"
#include "chargenav/fusion/fusion.hpp"

namespace chargenav {

std::string_view to_string(ReplanMode m) noexcept {
  switch (m) {
    case ReplanMode::sync: return "sync";
    case ReplanMode::next_cycle: return "next_cycle";
    case ReplanMode::background: return "background";
  }
  return "?";
}

namespace {

namespace {

template <class O>
void visit_key_point(OptionVisitor& v, O& o) {
  // NB: the old flat names (key_turn_deg, ...) are aliases (included with flat_alias).
  v.real(CHARGENAV_MEMBER(o, turn_deg), OptionBounds::open_closed(0.0, 180.0),
         "a vertex where the path has turned more than this (deg) since the last key point is one",
         {.what = "an angle in (0, 180] deg", .alias = "key_turn_deg"});
  v.real(CHARGENAV_MEMBER(o, spacing_m), OptionBounds::non_negative(),
         "... and one every this much arc length (m; 0 = never)", {.alias = "key_spacing_m"});
}

}  // namespace

const OptionSet<KeyPointOptions>& key_point_option_set() {
  static const OptionSet<KeyPointOptions> set(KeyPointOptions{}, visit_key_point<KeyPointOptions>,
                                              visit_key_point<const KeyPointOptions>);
  return set;
}

namespace {

template <class O>
void visit_inflation(OptionVisitor& v, O& o) {
  // NB: the old flat names (inflation_radius_m, ...) are aliases (included with flat_alias).
  v.real(CHARGENAV_MEMBER(o, radius_m), OptionBounds::any(),
         "the global path's inflation radius (m); < 0: the footprint discs' radius + inflation.margin_m",
         {.what = "a finite number (m; < 0 = automatic)", .alias = "inflation_radius_m"});
  v.real(CHARGENAV_MEMBER(o, margin_m), OptionBounds::non_negative(), "added to the automatic radius (m)",
         {.alias = "inflation_margin_m"});
  v.flag(CHARGENAV_MEMBER(o, fallback), "nothing found: try half the radius, then none",
         {.alias = "inflation_fallback"});
  v.flag(CHARGENAV_MEMBER(o, carve_endpoints),
         "a start or goal closer than the radius is planned out of (EndpointPolicy::escape)");
}

}  // namespace

const OptionSet<InflationOptions>& inflation_option_set() {
  static const OptionSet<InflationOptions> set(InflationOptions{}, visit_inflation<InflationOptions>,
                                               visit_inflation<const InflationOptions>);
  return set;
}

namespace {

template <class O>
void visit_replan(OptionVisitor& v, O& o) {
  const OptionBounds nonneg = OptionBounds::non_negative();
  v.flag(CHARGENAV_MEMBER(o, on_blocked), "re-plan when a sensed obstacle blocks the remaining global path");
  v.integer(CHARGENAV_MEMBER(o, no_admissible_cycles), 0, 1000000,
            "re-plan after this many cycles without an admissible DWA sample (0 = off)");
  v.real(CHARGENAV_MEMBER(o, no_progress_s), nonneg,
         "re-plan after this long (s) without progress_min_m of progress along the path (0 = off)");
  v.real(CHARGENAV_MEMBER(o, progress_min_m), nonneg, "progress (m) that counts for no_progress_s");
  v.real(CHARGENAV_MEMBER(o, min_interval_s), nonneg,
         "at most one re-plan per this interval (s) for the two last triggers");
  v.choice(CHARGENAV_MEMBER(o, mode),
           choice_names({ReplanMode::sync, ReplanMode::next_cycle, ReplanMode::background}),
           "where a triggered re-plan runs: sync (inside the step), next_cycle (a worker thread, adopted by the "
           "next step: deterministic), background (adopted when done: a robot's)");
}

}  // namespace

const OptionSet<ReplanOptions>& replan_option_set() {
  static const OptionSet<ReplanOptions> set(ReplanOptions{}, visit_replan<ReplanOptions>,
                                            visit_replan<const ReplanOptions>);
  return set;
}

/// FusionOptions' own keys (the override block's `fusion:`).
namespace {

template <class O>
void visit_localisation(OptionVisitor& v, O& o) {
  const OptionBounds pos = OptionBounds::positive();
  v.flag(CHARGENAV_MEMBER(o, enabled), "match each scan to the static map and drive on the corrected pose");
  v.real(CHARGENAV_MEMBER(o, inlier_m), pos, "returns farther than this from the static map (m) take no part");
  v.real(CHARGENAV_MEMBER(o, huber_m), pos, "Huber threshold on a return's distance to the map (m)");
  v.real(CHARGENAV_MEMBER(o, sigma_range_m), pos, "standard deviation of a return's distance to the map (m)");
  v.real(CHARGENAV_MEMBER(o, prior_sigma_m), pos, "standard deviation of the given pose's position (m): the prior");
  v.real(CHARGENAV_MEMBER(o, prior_sigma_rad), pos, "standard deviation of the given pose's heading (rad): the prior");
  v.integer(CHARGENAV_MEMBER(o, iterations), 1, 100, "Gauss-Newton iterations per scan");
  v.integer(CHARGENAV_MEMBER(o, min_inliers), 3, 100000, "fewer returns on the map than this: no correction");
  v.integer(CHARGENAV_MEMBER(o, beam_stride), 1, 100000, "every N-th beam is matched");
  v.real(CHARGENAV_MEMBER(o, max_correction_m), pos, "a match moving the pose farther than this (m) is refused");
  v.real(CHARGENAV_MEMBER(o, max_correction_rad), pos, "a match turning the pose more than this (rad) is refused");
  v.real(CHARGENAV_MEMBER(o, gain), OptionBounds::open_closed(0.0, 1.0), "fraction of each match's correction taken");
}

}  // namespace

const OptionSet<ScanMatchOptions>& localisation_option_set() {
  static const OptionSet<ScanMatchOptions> set(ScanMatchOptions{}, visit_localisation<ScanMatchOptions>,
                                               visit_localisation<const ScanMatchOptions>);
  return set;
}

namespace {

template <class O>
void visit_fusion_own(OptionVisitor& v, O& o) {
  v.include(key_point_option_set(), CHARGENAV_MEMBER(o, key_points), {.flat_alias = true});
  v.real(CHARGENAV_MEMBER(o, reach_radius_m), OptionBounds::non_negative(),
         "advance to the next key point within this distance (m; 0 = automatic)");
  v.include(inflation_option_set(), CHARGENAV_MEMBER(o, inflation), {.flat_alias = true});
  v.include(replan_option_set(), CHARGENAV_MEMBER(o, replan));
  v.include(goal_approach_option_set(), CHARGENAV_MEMBER(o, approach));
  v.include(recovery_option_set(), CHARGENAV_MEMBER(o, recovery));
  v.include(tracking_option_set(), CHARGENAV_MEMBER(o, tracking));
  v.include(localisation_option_set(), CHARGENAV_MEMBER(o, localisation));
  v.real(CHARGENAV_MEMBER(o, pose_smoothing_s), OptionBounds::non_negative(),
         "time constant (s) of the map <- odom correction filter when the odometry pose is given (0 = off)");
  v.integer(CHARGENAV_MEMBER(o, command_latency_cycles), 0, 100,
            "control periods a command takes to reach the motors: the controller plans from its pose and twist "
            "predicted that far through the commands in flight (0 = off)");
}

}  // namespace

const OptionSet<FusionOptions>& fusion_own_option_set() {
  static const OptionSet<FusionOptions> set(fusion_preset(Preset::improved), visit_fusion_own<FusionOptions>,
                                            visit_fusion_own<const FusionOptions>);
  return set;
}

}  // namespace

void KeyPointOptions::validate() const { key_point_option_set().validate(*this, "fusion"); }
void InflationOptions::validate() const { inflation_option_set().validate(*this, "fusion"); }
void ReplanOptions::validate() const { replan_option_set().validate(*this, "fusion.replan"); }

namespace {

template <class O>
void visit_fusion(OptionVisitor& v, O& o) {
  v.choice(CHARGENAV_MEMBER(o, preset), choice_names({Preset::traditional, Preset::improved}),
           "the preset these options started from", {.surfaces = kOptionJson});
  // NB: the override block's groups: global (search), smoothing (the flag smoothing.enabled
  // and smooth's options), and fusion (FusionOptions' own fields). The flag cannot be
  // named by its member (`smoothing`): that is the group holding smooth's options.
  v.include(search_option_set(), CHARGENAV_MEMBER(o, search), {.name = "global"});
  v.flag(CHARGENAV_MEMBER(o, smoothing), "smooth the global path (segmented Bezier, docs/smoothing.md)",
         {.name = "smoothing.enabled"});
  v.include(smooth_option_set(), CHARGENAV_MEMBER(o, smooth), {.name = "smoothing"});
  v.include(dwa_option_set(), CHARGENAV_MEMBER(o, dwa));
  v.include(fusion_own_option_set(), o, "", {.name = "fusion"});
}

}  // namespace

const OptionSet<FusionOptions>& fusion_option_set() {
  static const OptionSet<FusionOptions> set(fusion_preset(Preset::improved), visit_fusion<FusionOptions>,
                                            visit_fusion<const FusionOptions>);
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
