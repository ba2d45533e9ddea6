/// The declared options of the sim module (the whole override block of a scenario,
/// EpisodeOptions) and their validate(). FusionOptions' are src/fusion/fusion_options.cpp.
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "core/option_member.hpp"
#include "chargenav/core/error.hpp"
#include "chargenav/core/options.hpp"
#include "chargenav/fusion/fusion.hpp"
#include "chargenav/sim/scenario.hpp"

namespace chargenav {

// ------------------------------------------------------------- episode ---

namespace {

template <class O>
void visit_episode(OptionVisitor& v, O& o) {
  constexpr long long kMax = std::numeric_limits<long long>::max();
  const OptionBounds pos = OptionBounds::positive();
  const OptionBounds nonneg = OptionBounds::non_negative();
  v.real(CHARGENAV_MEMBER(o, control_period_s), OptionBounds::closed(EpisodeOptions::kMinControlPeriod, 10.0),
         "the DWA's period T (s); its command is held for the period",
         {.what = "a period in [" + format_option_number(EpisodeOptions::kMinControlPeriod) +
                  ", 10] s (the limit: " + format_option_number(EpisodeOptions::kMinControlPeriod) + " s)"});
  v.integer(CHARGENAV_MEMBER(o, physics_substeps), 1, 1000, "physics steps per control period");
  v.choice(CHARGENAV_MEMBER(o, actuation), choice_names({Actuation::ramp, Actuation::immediate}),
           "how a command is executed (docs/simulation.md, Actuation)");
  v.real(CHARGENAV_MEMBER(o, time_limit_s), pos, "simulated seconds; outcome timeout after it");
  v.real(CHARGENAV_MEMBER(o, goal_tolerance_m), pos, "success radius around the goal (m)");
  // NB: written in deg, kept in rad (the name says the file's unit).
  v.real(CHARGENAV_MEMBER(o, goal_heading_tolerance_rad), OptionBounds::open_closed(0.0, 180.0),
         "success band around the goal heading (deg; goals with theta_deg)",
         {.what = "an angle in (0, 180] deg",
          .scale_num = 180.0,
          .scale_den = std::numbers::pi,
          .name = "goal_heading_tolerance_deg"});
  v.choice(CHARGENAV_MEMBER(o, on_collision), choice_names({CollisionPolicy::stop, CollisionPolicy::count}),
           "stop at the first contact, or count contacts and go on");
  // NB: the old stuck.* and dwa_map_* names of the scenario files are aliases.
  v.real(CHARGENAV_MEMBER(o, stuck_time_s), pos,
         "outcome stuck when the goal distance has not improved by min_progress_m for this long (s)",
         {.alias = "stuck.time_s"});
  v.real(CHARGENAV_MEMBER(o, stuck_min_progress_m), nonneg, "the improvement (m) that counts",
         {.alias = "stuck.min_progress_m"});
  v.real(CHARGENAV_MEMBER(o, contact_tolerance_m), nonneg, "a footprint-obstacle distance <= this (m) is a contact");
  v.real(CHARGENAV_MEMBER(o, sensor.range_m), pos, "sensing radius (m; docs/simulation.md, Sensing)");
  v.choice(CHARGENAV_MEMBER(o, world.outside),
           std::vector<std::pair<std::string, OutsideMap>>{{"blocked", OutsideMap::blocked},
                                                           {"ignored", OutsideMap::ignored}},
           "the region beyond the map edge is a wall (blocked) or not");
  v.real(CHARGENAV_MEMBER(o, world.clearance_cap_m), pos, "clearances are exact up to this distance (m)");
  v.real(CHARGENAV_MEMBER(o, dwa_map.resolution_m), nonneg,
         "the DWA reads a coarse known map split to about this resolution (m; 0 = the map's own)",
         {.alias = "dwa_map_resolution_m"});
  v.real(CHARGENAV_MEMBER(o, dwa_map.native_below_m), nonneg,
         "maps with cells this small or smaller are read as they are (m)", {.alias = "dwa_map_native_below_m"});
  v.integer(CHARGENAV_MEMBER(o, dwa_map.max_cells), 1, kMax,
            "cell budget of the DWA's finer copy (never past GridMap's 2^30 cells)", {.alias = "dwa_map_max_cells"});
  v.integer(CHARGENAV_MEMBER(o, limits.max_cycles), 1, kMax, "most control cycles (docs/scenarios.md, Limits)");
  v.integer(CHARGENAV_MEMBER(o, limits.max_physics_steps), 1, kMax, "most physics steps");
  v.include(realism_option_set(), CHARGENAV_MEMBER(o, realism));
}

}  // namespace

const OptionSet<EpisodeOptions>& episode_option_set() {
  static const OptionSet<EpisodeOptions> set(EpisodeOptions{}, visit_episode<EpisodeOptions>,
                                             visit_episode<const EpisodeOptions>);
  return set;
}

void EpisodeOptions::validate() const {
  // 1. Every declared field within its constraint.
  episode_option_set().validate(*this, "episode");
  // 2. The episode's length before it runs (double: no overflow whatever the values),
  //    in the one message form, naming the field to change.
  const double cycles = max_cycle_count();
  const std::string g = format_option_number(cycles);
  if (cycles > static_cast<double>(limits.max_cycles))
    option_error("episode.time_limit_s",
                 "at most limits.max_cycles (" + std::to_string(limits.max_cycles) +
                     ") control cycles (time_limit_s / control_period_s)",
                 format_option_number(time_limit_s) + " s / " + format_option_number(control_period_s) + " s = " + g);
  if (cycles * physics_substeps > static_cast<double>(limits.max_physics_steps))
    option_error(
        "episode.physics_substeps",
        "at most limits.max_physics_steps (" + std::to_string(limits.max_physics_steps) +
            ") physics steps (control cycles x physics_substeps)",
        g + " x " + std::to_string(physics_substeps) + " = " + format_option_number(cycles * physics_substeps));
}

}  // namespace chargenav
