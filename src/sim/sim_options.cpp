/// The declared options of the sim module (the whole override block of a scenario,
/// EpisodeOptions) and their validate(). FusionOptions' are src/fusion/fusion_options.cpp.
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "chargenav/core/error.hpp"
#include "chargenav/core/options.hpp"
#include "chargenav/fusion/fusion.hpp"
#include "chargenav/sim/scenario.hpp"

namespace chargenav {

// ------------------------------------------------------------- episode ---

const OptionSet<EpisodeOptions>& episode_option_set() {
  static const OptionSet<EpisodeOptions> set = [] {
    constexpr long long kMax = std::numeric_limits<long long>::max();
    const OptionBounds pos = OptionBounds::positive();
    const OptionBounds nonneg = OptionBounds::non_negative();
    OptionSet<EpisodeOptions> d;
    d.real("control_period_s", [](auto& o) -> auto& { return o.control_period_s; },
           OptionBounds::closed(EpisodeOptions::kMinControlPeriod, 10.0),
           "the DWA's period T (s); its command is held for the period")
        .what("a period in [" + format_option_number(EpisodeOptions::kMinControlPeriod) + ", 10] s (the limit: " +
              format_option_number(EpisodeOptions::kMinControlPeriod) + " s)");
    d.integer("physics_substeps", [](auto& o) -> auto& { return o.physics_substeps; }, 1, 1000,
              "physics steps per control period");
    d.choice("actuation", [](auto& o) -> auto& { return o.actuation; },
             choice_names({Actuation::ramp, Actuation::immediate}),
             "how a command is executed (docs/simulation.md, Actuation)");
    d.real("time_limit_s", [](auto& o) -> auto& { return o.time_limit_s; }, pos,
           "simulated seconds; outcome timeout after it");
    d.real("goal_tolerance_m", [](auto& o) -> auto& { return o.goal_tolerance_m; }, pos,
           "success radius around the goal (m)");
    d.real("goal_heading_tolerance_deg", [](auto& o) -> auto& { return o.goal_heading_tolerance_rad; },
           OptionBounds::open_closed(0.0, 180.0), "success band around the goal heading (deg; goals with theta_deg)")
        .what("an angle in (0, 180] deg")
        .scaled(180.0, std::numbers::pi);
    d.choice("on_collision", [](auto& o) -> auto& { return o.on_collision; },
             choice_names({CollisionPolicy::stop, CollisionPolicy::count}),
             "stop at the first contact, or count contacts and go on");
    d.real("stuck.time_s", [](auto& o) -> auto& { return o.stuck_time_s; }, pos,
           "outcome stuck when the goal distance has not improved by min_progress_m for this long (s)");
    d.real("stuck.min_progress_m", [](auto& o) -> auto& { return o.stuck_min_progress_m; }, nonneg,
           "the improvement (m) that counts");
    d.real("contact_tolerance_m", [](auto& o) -> auto& { return o.contact_tolerance_m; }, nonneg,
           "a footprint-obstacle distance <= this (m) is a contact");
    d.real("sensor.range_m", [](auto& o) -> auto& { return o.sensor.range_m; }, pos,
           "sensing radius (m; docs/simulation.md, Sensing)");
    d.choice("world.outside", [](auto& o) -> auto& { return o.world.outside; },
             std::vector<std::pair<std::string, OutsideMap>>{{"blocked", OutsideMap::blocked},
                                                             {"ignored", OutsideMap::ignored}},
             "the region beyond the map edge is a wall (blocked) or not");
    d.real("world.clearance_cap_m", [](auto& o) -> auto& { return o.world.clearance_cap_m; }, pos,
           "clearances are exact up to this distance (m)");
    d.real("dwa_map_resolution_m", [](auto& o) -> auto& { return o.dwa_map.resolution_m; }, nonneg,
           "the DWA reads a coarse known map split to about this resolution (m; 0 = the map's own)");
    d.real("dwa_map_native_below_m", [](auto& o) -> auto& { return o.dwa_map.native_below_m; }, nonneg,
           "maps with cells this small or smaller are read as they are (m)");
    d.integer("dwa_map_max_cells", [](auto& o) -> auto& { return o.dwa_map.max_cells; }, 1, kMax,
              "cell budget of the DWA's finer copy (never past GridMap's 2^30 cells)");
    d.integer("limits.max_cycles", [](auto& o) -> auto& { return o.limits.max_cycles; }, 1, kMax,
              "most control cycles (docs/scenarios.md, Limits)");
    d.integer("limits.max_physics_steps", [](auto& o) -> auto& { return o.limits.max_physics_steps; }, 1, kMax,
              "most physics steps");
    d.include("realism", realism_option_set(), [](auto& o) -> auto& { return o.realism; });
    return d;
  }();
  return set;
}

void EpisodeOptions::validate() const {
  // 1. Every declared field within its constraint.
  episode_option_set().validate(*this, "episode");
  // 2. The episode's length before it runs (double: no overflow whatever the values).
  const double cycles = max_cycle_count();
  const std::string g = format_option_number(cycles);
  if (cycles > static_cast<double>(limits.max_cycles))
    throw InvalidInput("episode.time_limit_s: " + format_option_number(time_limit_s) + " s / control_period_s " +
                       format_option_number(control_period_s) + " s = " + g +
                       " control cycles is more than the limit of " + std::to_string(limits.max_cycles) +
                       " cycles (limits.max_cycles)");
  if (cycles * physics_substeps > static_cast<double>(limits.max_physics_steps))
    throw InvalidInput("episode.physics_substeps: " + g + " cycles x " + std::to_string(physics_substeps) +
                       " physics_substeps = " + format_option_number(cycles * physics_substeps) +
                       " physics steps is more than the limit of " + std::to_string(limits.max_physics_steps) +
                       " steps (limits.max_physics_steps)");
}

}  // namespace chargenav
