// The generated parking facility (grid/facility.hpp) is drivable: its start and goal
// are connected for a 0.35 m disc (cells with clearance < 0.35 m blocked) at every
// resolution, for several seeds, with the project's own planner.
#include <gtest/gtest.h>

#include "chargenav/grid/facility.hpp"
#include "chargenav/grid/fields.hpp"
#include "chargenav/search/planner.hpp"

using namespace chargenav;

namespace {

/// `map` with every cell closer than `radius` to an obstacle blocked.
GridMap inflate(const GridMap& map, double radius) {
  const DistanceField df = DistanceField::compute(map);
  GridMap out = map;
  for (int y = 0; y < map.height(); ++y)
    for (int x = 0; x < map.width(); ++x)
      if (df.clearance({x, y}) < radius) out.set_blocked({x, y});
  return out;
}

}  // namespace

TEST(FacilityConnectivity, StartAndGoalAreConnectedForA35cmDisc) {
  struct Case {
    double res;
    std::uint64_t seed;
  };
  for (const Case c : {Case{0.2, 1}, Case{0.2, 2}, Case{0.2, 3}, Case{0.2, 4}, Case{0.1, 1}, Case{0.1, 7},
                       Case{0.05, 1}}) {
    FacilityOptions o;
    o.resolution_m = c.res;
    o.seed = c.seed;
    const Facility f = generate_parking_facility(o);
    const GridMap inflated = inflate(f.grid, 0.35);
    const Cell s = inflated.world_to_cell(f.start.position());
    const Cell g = inflated.world_to_cell(f.goal.position());
    ASSERT_TRUE(inflated.is_free(s)) << c.res << " seed " << c.seed;
    ASSERT_TRUE(inflated.is_free(g)) << c.res << " seed " << c.seed;
    const PlanResult r = plan_path(inflated, s, g, movingai_options());
    ASSERT_TRUE(r.found) << c.res << " seed " << c.seed << ": " << r.message;
    // At least the straight-line distance, and no absurd detour in an open car park.
    const double straight = distance(f.start.position(), f.goal.position());
    EXPECT_GE(r.length_m, straight - 0.5);
    EXPECT_LE(r.length_m, 2.0 * straight + 60.0);
  }
}

TEST(FacilityConnectivity, FullCarParkIsStillConnected) {
  FacilityOptions o;
  o.resolution_m = 0.2;
  o.fill_ratio = 1.0;
  o.seed = 11;
  const Facility f = generate_parking_facility(o);
  const GridMap inflated = inflate(f.grid, 0.35);
  const PlanResult r = plan_path(inflated, inflated.world_to_cell(f.start.position()),
                                 inflated.world_to_cell(f.goal.position()), movingai_options());
  EXPECT_TRUE(r.found) << r.message;
}
