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

GridMap WorldSpec::truth() const {
  GridMap t = known;
  for (const Cell& c : unknown_cells) t.set_blocked(c, true);
  return t;
}

void WorldSpec::validate() const {
  if (known.empty()) throw InvalidInput("scenario: the map is empty");
  for (const Cell& c : unknown_cells)
    if (!known.in_bounds(c))
      throw InvalidInput("scenario: unknown obstacle cell (" + std::to_string(c.x) + "," + std::to_string(c.y) +
                         ") is off the map");
  for (const MovingObstacleSpec& m : moving) m.validate();
}

std::vector<FusionVariant> preset_variants(double control_period_s) {
  return {{"traditional", fusion_preset(Preset::traditional, control_period_s)},
          {"improved", fusion_preset(Preset::improved, control_period_s)}};
}

namespace {

/// "traditional, improved, ..." for messages.
std::string variant_names(const std::vector<FusionVariant>& vs) {
  std::string s;
  for (const FusionVariant& v : vs) s += (s.empty() ? "" : ", ") + v.name;
  return s;
}

template <class S>
auto& find_variant(S& sc, std::string_view name) {
  for (auto& v : sc.variants)
    if (v.name == name) return v;
  throw InvalidInput("scenario: unknown variant '" + std::string(name) + "': the scenario has " +
                     (sc.variants.empty() ? std::string("none") : variant_names(sc.variants)));
}

/// The variants: names non-empty and unique, traditional and improved among them, the
/// default one of them, every one's options valid.
void validate_variants(const Scenario& sc) {
  for (std::size_t i = 0; i < sc.variants.size(); ++i) {
    const FusionVariant& v = sc.variants[i];
    if (v.name.empty()) throw InvalidInput("scenario: variant " + std::to_string(i) + " has no name");
    for (std::size_t k = 0; k < i; ++k)
      if (sc.variants[k].name == v.name) throw InvalidInput("scenario: two variants are called '" + v.name + "'");
    try {
      v.options.validate();
    } catch (const InvalidInput& e) {
      throw InvalidInput("scenario: variant '" + v.name + "': " + e.what());
    }
  }
  for (const char* p : {"traditional", "improved"}) (void)find_variant(sc, p);
  (void)find_variant(sc, sc.default_variant);
}

}  // namespace

const FusionVariant& Scenario::variant(std::string_view name) const { return find_variant(*this, name); }
FusionVariant& Scenario::variant(std::string_view name) { return find_variant(*this, name); }

void Scenario::validate(bool check_start_footprint) const {
  if (!world) throw InvalidInput("scenario: no world (Scenario::world is null)");
  world->validate();
  robot.validate();
  episode.validate();
  validate_variants(*this);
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
  check_pose(task.start, "start");
  check_pose(task.goal, "goal");
  if (!check_start_footprint) return;
  const DistanceField f = DistanceField::compute(t);
  const ClearanceQuery q(t, f, episode.world.outside);
  const PlacedFootprint fp = place_footprint(robot.footprint, task.start);
  if (footprint_static_distance(q, t, fp, 1.0) <= episode.contact_tolerance_m)
    throw InvalidInput("scenario: the robot's footprint at the start touches an obstacle or the map edge");
}

}  // namespace chargenav
