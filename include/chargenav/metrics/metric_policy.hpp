#pragma once
/// Which disc each path metric is measured for: the metric policy of the CLI's
/// `plan`, `compare` and `reproduce` and of the planner comparison
/// (experiments/planner_comparison.hpp), defined once (docs/metrics.md).
///
/// Two radii, because the paper reports both a minimum safety distance of the path
/// line (0.5 m on its 1 m cells for its improved A*) and a non-zero collision rate,
/// which a point robot cannot have: the clearance is measured for the planning disc
/// (0 = the path line), the collisions for a disc of the collision radius (default:
/// the planning disc when there is one, else a quarter cell, the paper-map tables).
#include <optional>
#include <span>

#include "chargenav/core/geometry.hpp"
#include "chargenav/grid/fields.hpp"
#include "chargenav/grid/grid_map.hpp"
#include "chargenav/metrics/path_metrics.hpp"

namespace chargenav {

/// measure_path() with `clearance`, its collision figures replaced by collision_stats()
/// with `collision` (MetricPolicy::measure for any pair of options). NB: corner touches
/// stay those of the clearance measure: they are a property of the path line.
PathMetrics measure_path(const GridMap& map, const DistanceField& field, std::span<const Vec2> path,
                         const MetricOptions& clearance, const MetricOptions& collision);

struct MetricPolicy {
  /// The disc (m) the clearance metrics are measured for: the radius the path was
  /// planned for (SearchOptions::robot_radius_m), so a path is judged for its robot.
  /// NB: with a radius > 0 the map edge counts as an obstacle (as in the search).
  double clearance_radius_m = 0.0;
  /// The disc (m) of the collision metrics; unset = clearance_radius_m when it is
  /// > 0, else a quarter of the map resolution.
  std::optional<double> collision_radius_m;
  /// Arc-length step (m) of the sampled collision rate; 0 = resolution / 10.
  double sample_step_m = 0.0;

  /// Options of the clearance metrics (validated: InvalidInput naming the field).
  MetricOptions clearance_options() const;
  /// Options of the collision metrics on `map` (validated).
  MetricOptions collision_options(const GridMap& map) const;
  /// The collision disc's radius on `map` (see collision_radius_m).
  double collision_radius(const GridMap& map) const;
  /// measure_path() with the clearance options, its collision figures replaced by
  /// collision_stats() with the collision options. NB: corner touches stay those of
  /// the clearance measure: they are a property of the path line.
  PathMetrics measure(const GridMap& map, const DistanceField& field, std::span<const Vec2> path) const;
};

}  // namespace chargenav
