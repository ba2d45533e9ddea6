// The facility scenario (include/chargenav/sim/facility_scenario.hpp): the trolley
// on the robot's own route, the traffic from the seed, the YAML read back as a
// scenario, and the files written.
#include <gtest/gtest.h>

#include <stdlib.h>

#include <filesystem>
#include <string>

#include "chargenav/core/error.hpp"
#include "chargenav/grid/fields.hpp"
#include "chargenav/sim/facility_scenario.hpp"
#include "chargenav/sim/scenario.hpp"

using namespace chargenav;
namespace fs = std::filesystem;

namespace {

/// A small facility (two main aisles), so the three route resolutions plan fast.
FacilityOptions small_facility(std::uint64_t seed) {
  FacilityOptions o;
  o.width_m = 48.0;
  o.height_m = 36.0;
  o.bay_rows = 4;
  o.resolution_m = 0.2;
  o.seed = seed;
  return o;
}

struct Tmp {
  fs::path path;
  Tmp() {
    std::string t = (fs::temp_directory_path() / "chargenav_facility_XXXXXX").string();
    if (::mkdtemp(t.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path = t;
  }
  ~Tmp() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

}  // namespace

TEST(FacilityScenario, TheYamlReadsBackWithTheFacilityAndItsTraffic) {
  const Tmp dir;
  const Facility fac = generate_parking_facility(small_facility(4));
  FacilityTrafficOptions t;
  t.cars = 2;
  t.pedestrians = 1;
  const FacilityScenarioFiles files = write_facility_scenario(dir.path.string(), fac, t);
  EXPECT_TRUE(fs::exists(dir.path / "facility.yaml"));
  EXPECT_TRUE(fs::exists(dir.path / "facility.pgm"));
  const Scenario sc = load_scenario(files.scenario_path);
  EXPECT_EQ(sc.world->known.width(), fac.grid.width());
  EXPECT_NEAR(sc.task.start.x, fac.start.x, 1e-3);
  EXPECT_NEAR(sc.task.goal.y, fac.goal.y, 1e-3);
  // The trolley is an unknown obstacle: in the true map, not in the known one.
  const FacilityTraffic& tr = files.traffic;
  ASSERT_TRUE(tr.has_trolley);
  const Cell c = sc.world->known.world_to_cell(tr.trolley.center());
  EXPECT_FALSE(sc.world->known.blocked(c));
  EXPECT_TRUE(sc.truth().blocked(c));
  // One spec per car (a train of three squares), then per pedestrian (as many as
  // free bays face each other across an aisle away from the start, trolley and goal).
  ASSERT_GE(tr.moving.size(), 2u);
  ASSERT_LE(tr.moving.size(), 3u);
  ASSERT_EQ(sc.world->moving.size(), tr.moving.size());
  EXPECT_EQ(sc.world->moving[0].name, "car1");
  EXPECT_EQ(sc.world->moving[1].name, "car2");
  if (sc.world->moving.size() == 3) EXPECT_EQ(sc.world->moving[2].name, "pedestrian1");
  EXPECT_GT(tr.route_length_m, 10.0);
}

TEST(FacilityScenario, TheTrolleyStandsOnTheRouteClearOfTheStartGoalAndWalls) {
  const Tmp dir;
  const Facility fac = generate_parking_facility(small_facility(2));
  (void)write_facility_scenario(dir.path.string(), fac, {});  // the map file the scenario names
  const Scenario bare = parse_scenario(facility_scenario_yaml(fac, FacilityTraffic{}), "bare", dir.path.string());
  const FusionOptions fo = bare.variant(bare.default_variant).options;
  const DistanceField df = DistanceField::compute(fac.grid);
  const GlobalPlan route = plan_global(fac.grid, df, fac.start.position(), fac.goal.position(), bare.robot, fo);
  ASSERT_TRUE(route.found);
  for (const double at : {0.3, 0.5, 0.7}) {
    FacilityTrafficOptions t;
    t.trolley_at = at;
    const FacilityTraffic tr = make_facility_traffic(fac, bare.robot, fo, t);
    ASSERT_TRUE(tr.has_trolley);
    const Vec2 p = tr.trolley.center();
    EXPECT_GE(distance(p, fac.start.position()), 8.0 - 0.2);
    EXPECT_GE(distance(p, fac.goal.position()), 8.0 - 0.2);
    EXPECT_GE(df.clearance(fac.grid.world_to_cell(p)), 1.5 - 0.2);
    EXPECT_NEAR(tr.route_length_m, route.length_m, 1e-9);
    double nearest = 1e9;
    for (const Vec2& q : route.path) nearest = std::min(nearest, distance(p, q));
    EXPECT_LE(nearest, 0.2);  // on the route, up to the 0.2 m lattice
    // Same options, same traffic.
    EXPECT_EQ(make_facility_traffic(fac, bare.robot, fo, t).moving, tr.moving);
  }
}

TEST(FacilityScenario, BadTrafficOptionsAreRejected) {
  FacilityTrafficOptions t;
  t.trolley_at = 1.5;
  EXPECT_THROW(t.validate(), InvalidInput);
  t = {};
  t.cars = -1;
  EXPECT_THROW(t.validate(), InvalidInput);
  t = {};
  t.pedestrians = -2;
  EXPECT_THROW(t.validate(), InvalidInput);
  EXPECT_NO_THROW(FacilityTrafficOptions{}.validate());
}
