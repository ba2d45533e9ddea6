#include "chargenav/sim/scenario.hpp"

#include <cmath>
#include <string>

#include "chargenav/core/error.hpp"
#include "chargenav/core/format.hpp"
#include "chargenav/grid/clearance.hpp"

namespace chargenav {

// ---------------------------------------------------------------------------
// Scenario basics

std::string_view to_string(CollisionPolicy p) noexcept { return p == CollisionPolicy::stop ? "stop" : "count"; }
std::string_view to_string(Actuation a) noexcept { return a == Actuation::ramp ? "ramp" : "immediate"; }

double EpisodeOptions::max_cycle_count() const noexcept {
  return std::ceil(time_limit_s / control_period_s - 1e-9);
}

GridMap Scenario::truth() const {
  GridMap t = known;
  for (const Cell& c : unknown_cells) t.set_blocked(c, true);
  return t;
}

void Scenario::validate(bool check_start_footprint) const {
  if (known.empty()) throw InvalidInput("scenario: the map is empty");
  robot.validate();
  episode.validate();
  traditional.validate();
  improved.validate();
  for (const Cell& c : unknown_cells)
    if (!known.in_bounds(c))
      throw InvalidInput("scenario: unknown obstacle cell (" + std::to_string(c.x) + "," + std::to_string(c.y) +
                         ") is off the map");
  for (const MovingObstacleSpec& m : moving) m.validate();
  const GridMap t = truth();
  auto check_pose = [&](const Pose2& p, const char* what) {
    if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta)))
      throw InvalidInput(std::string("scenario: the ") + what + " pose is not finite");
    const Cell c = t.world_to_cell(p.position());
    if (!t.in_bounds(c))
      throw InvalidInput(std::string("scenario: the ") + what + " " + point_and_cell(p.position(), c) + " lies off the map");
    if (t.blocked(c))
      throw InvalidInput(std::string("scenario: the ") + what + " " + point_and_cell(p.position(), c) +
                         " lies in an obstacle cell");
  };
  check_pose(start, "start");
  check_pose(goal, "goal");
  if (!check_start_footprint) return;
  const DistanceField f = DistanceField::compute(t);
  const ClearanceQuery q(t, f, episode.world.outside);
  const PlacedFootprint fp = place_footprint(robot.footprint, start);
  if (footprint_static_distance(q, t, fp, 1.0) <= episode.contact_tolerance_m)
    throw InvalidInput("scenario: the robot's footprint at the start touches an obstacle or the map edge");
}

}  // namespace chargenav
