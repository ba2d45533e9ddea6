#include "chargenav/metrics/metric_policy.hpp"

namespace chargenav {

MetricOptions MetricPolicy::clearance_options() const {
  MetricOptions o;
  o.robot_radius_m = clearance_radius_m;
  // NB: a path planned for a disc keeps it from the map edge too (SearchOptions::robot_radius_m).
  if (clearance_radius_m > 0.0) o.outside = OutsideMap::blocked;
  o.sample_step_m = sample_step_m;
  validate_metric_options(o);
  return o;
}

double MetricPolicy::collision_radius(const GridMap& map) const {
  if (collision_radius_m) return *collision_radius_m;
  return clearance_radius_m > 0.0 ? clearance_radius_m : 0.25 * map.resolution();
}

MetricOptions MetricPolicy::collision_options(const GridMap& map) const {
  MetricOptions o = clearance_options();
  o.robot_radius_m = collision_radius(map);
  validate_metric_options(o);
  return o;
}

PathMetrics measure_path(const GridMap& map, const DistanceField& field, std::span<const Vec2> path,
                         const MetricOptions& clearance, const MetricOptions& collision) {
  PathMetrics m = measure_path(map, field, path, clearance);
  const CollisionStats c = collision_stats(map, field, path, collision);
  m.collisions = c;
  m.collision_rate = c.collision_rate;
  m.segment_collision_rate = c.segment_collision_rate;
  m.collision_free = c.colliding_samples == 0 && c.colliding_segments == 0;
  return m;
}

PathMetrics MetricPolicy::measure(const GridMap& map, const DistanceField& field, std::span<const Vec2> path) const {
  return measure_path(map, field, path, clearance_options(), collision_options(map));
}

}  // namespace chargenav
