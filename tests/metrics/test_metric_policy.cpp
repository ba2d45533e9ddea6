// The metric policy (include/chargenav/metrics/metric_policy.hpp): which disc each
// metric uses, cross-checked against measure_path() and collision_stats() called
// directly with the options the policy documents.
#include <gtest/gtest.h>

#include <vector>

#include "chargenav/core/error.hpp"
#include "chargenav/core/random.hpp"
#include "chargenav/grid/random_map.hpp"
#include "chargenav/metrics/metric_policy.hpp"

using namespace chargenav;

namespace {

struct World {
  GridMap map;
  DistanceField field;
  explicit World(GridMap m) : map(std::move(m)), field(DistanceField::compute(map)) {}
};

World random_world(std::uint64_t seed, double resolution) {
  RandomMapOptions o;
  o.width = 20;
  o.height = 16;
  o.obstacle_ratio = 0.25;
  o.seed = seed;
  o.resolution = resolution;
  return World(make_random_map(o));
}

std::vector<Vec2> random_path(const GridMap& m, Rng& rng) {
  std::vector<Vec2> p;
  const double w = m.width() * m.resolution(), h = m.height() * m.resolution();
  for (int i = 0; i < 6; ++i) p.push_back({rng.uniform(0.0, w), rng.uniform(0.0, h)});
  return p;
}

}  // namespace

TEST(MetricPolicy, CollisionRadiusDefaultsToThePlanningDiscElseAQuarterCell) {
  const GridMap m(10, 10, 0.4);
  EXPECT_DOUBLE_EQ(MetricPolicy{}.collision_radius(m), 0.1);
  EXPECT_DOUBLE_EQ((MetricPolicy{0.3, std::nullopt, 0.0}).collision_radius(m), 0.3);
  EXPECT_DOUBLE_EQ((MetricPolicy{0.3, 0.05, 0.0}).collision_radius(m), 0.05);
  EXPECT_DOUBLE_EQ((MetricPolicy{0.0, 0.0, 0.0}).collision_radius(m), 0.0);  // an explicit point
}

TEST(MetricPolicy, OptionsCarryTheRadiiStepAndMapEdge) {
  const GridMap m(10, 10, 1.0);
  const MetricPolicy point{0.0, std::nullopt, 0.05};
  EXPECT_EQ(point.clearance_options().outside, OutsideMap::ignored);
  EXPECT_DOUBLE_EQ(point.clearance_options().sample_step_m, 0.05);
  const MetricPolicy disc{0.4, 0.2, 0.0};
  const MetricOptions c = disc.clearance_options(), k = disc.collision_options(m);
  EXPECT_EQ(c.outside, OutsideMap::blocked);  // a disc keeps off the map edge too
  EXPECT_EQ(k.outside, OutsideMap::blocked);
  EXPECT_DOUBLE_EQ(c.robot_radius_m, 0.4);
  EXPECT_DOUBLE_EQ(k.robot_radius_m, 0.2);
}

TEST(MetricPolicy, InvalidRadiiAreRejectedNamingTheField) {
  const GridMap m(4, 4, 1.0);
  EXPECT_THROW((MetricPolicy{-0.1, std::nullopt, 0.0}).clearance_options(), InvalidInput);
  EXPECT_THROW((MetricPolicy{0.0, -0.1, 0.0}).collision_options(m), InvalidInput);
  EXPECT_THROW((MetricPolicy{0.0, std::nullopt, -1.0}).clearance_options(), InvalidInput);
  try {
    (void)MetricPolicy{0.0, -0.1, 0.0}.collision_options(m);
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("robot_radius_m"), std::string::npos) << e.what();
  }
}

TEST(MetricPolicy, MeasureIsClearanceFromOneDiscAndCollisionsFromTheOther) {
  Rng rng(5);
  for (int k = 0; k < 40; ++k) {
    const World w = random_world(100 + static_cast<std::uint64_t>(k), k % 2 ? 0.5 : 1.0);
    const std::vector<Vec2> path = random_path(w.map, rng);
    const MetricPolicy p{k % 3 == 0 ? 0.0 : rng.uniform(0.05, 0.6),
                         k % 4 == 0 ? std::optional<double>{} : std::optional<double>{rng.uniform(0.0, 0.5)},
                         k % 5 == 0 ? 0.0 : rng.uniform(0.02, 0.2)};
    const PathMetrics m = p.measure(w.map, w.field, path);
    const PathMetrics clear = measure_path(w.map, w.field, path, p.clearance_options());
    const CollisionStats col = collision_stats(w.map, w.field, path, p.collision_options(w.map));
    // Clearance, geometry and corner touches: the clearance disc.
    EXPECT_DOUBLE_EQ(m.min_clearance_m, clear.min_clearance_m);
    EXPECT_DOUBLE_EQ(m.mean_clearance_m, clear.mean_clearance_m);
    EXPECT_DOUBLE_EQ(m.length_m, clear.length_m);
    EXPECT_EQ(m.turning_points, clear.turning_points);
    EXPECT_EQ(m.corner_touches, clear.corner_touches);
    EXPECT_DOUBLE_EQ(m.robot_radius_m, p.clearance_radius_m);
    // Collisions: the collision disc.
    EXPECT_DOUBLE_EQ(m.collision_rate, col.collision_rate);
    EXPECT_DOUBLE_EQ(m.segment_collision_rate, col.segment_collision_rate);
    EXPECT_EQ(m.collisions.colliding_samples, col.colliding_samples);
    EXPECT_EQ(m.collision_free, col.colliding_samples == 0 && col.colliding_segments == 0);
    // A larger collision disc never collides less.
    MetricPolicy wider = p;
    wider.collision_radius_m = p.collision_radius(w.map) + 0.3;
    EXPECT_GE(wider.measure(w.map, w.field, path).collision_rate, m.collision_rate);
  }
}
