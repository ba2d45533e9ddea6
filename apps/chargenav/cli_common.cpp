#include "cli_common.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <sstream>

#include "chargenav/core/error.hpp"

namespace chargenav::cli {

void MetricArgs::add(CLI::App& app) {
  app.add_option("--cr-radius", cr_radius,
                 "Disc radius (m) of the collision rate; default a quarter of the map resolution");
  app.add_option("--sample-step", sample_step,
                 "Arc-length step (m) of the sampled collision rate; 0 = resolution/10")
      ->capture_default_str();
}

nlohmann::json metric_settings_json(const MetricPolicy& p, const GridMap& map) {
  return {{"clearance_radius_m", p.clearance_radius_m},
          {"collision_radius_m", p.collision_radius(map)},
          {"sample_step_m", effective_sample_step(map, p.clearance_options())}};
}

nlohmann::json smooth_json(const SmoothResult& r) {
  return {{"status", std::string(to_string(r.status))},
          {"message", r.message},
          {"input_length_m", r.input_length_m},
          {"length_m", r.length_m},
          {"kappa_max", r.kappa_max},
          {"min_turning_radius_m", r.kappa_max > 0.0 ? 1.0 / r.kappa_max : 0.0},
          {"fine_grid", r.fine_grid},
          {"max_curvature", r.max_curvature},
          {"max_tangent_jump_rad", r.max_tangent_jump_rad},
          {"min_clearance_m", num(r.min_clearance_m)},
          {"min_centre_distance_m", num(r.min_centre_distance_m)},
          {"robot_radius_m", r.robot_radius_m},
          {"curves", r.curve_count},
          {"max_order", r.max_order},
          {"time_s", r.time_s}};
}

std::string describe_robot(double robot_radius_m, const std::optional<RectFootprint>& rect) {
  std::string s;
  if (rect)
    s = "footprint " + fmt(rect->length_m) + " x " + fmt(rect->width_m) + " m, planned for its circumscribed disc R " +
        fmt(robot_radius_m) + " m";
  else if (robot_radius_m > 0.0)
    s = "disc R " + fmt(robot_radius_m) + " m";
  else
    s = "point (R 0 m)";
  return s + "; every *_clearance_m is the free space beyond the robot" + (rect ? "'s disc (footprint_*: the rectangle)" : "");
}

nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json path_json(const std::vector<Vec2>& path) {
  nlohmann::json a = nlohmann::json::array();
  for (const Vec2& p : path) a.push_back({p.x, p.y});
  return a;
}

nlohmann::json metrics_json(const PathMetrics& m) {
  return {{"length_m", m.length_m},
          {"turning_points", m.turning_points},
          {"max_curvature", num(m.max_curvature)},
          {"smoothness", num(m.smoothness)},
          {"max_tangent_jump_rad", m.max_tangent_jump_rad},
          {"min_clearance_m", num(m.min_clearance_m)},
          {"mean_clearance_m", num(m.mean_clearance_m)},
          {"min_clearance_vertices_m", num(m.min_clearance_vertices_m)},
          {"collision_rate", m.collision_rate},
          {"segment_collision_rate", m.segment_collision_rate},
          {"collision_length_share", m.collisions.collision_length_share},
          {"corner_touches", m.corner_touches},
          {"obstacle_cells_touched", m.obstacle_cells_touched},
          {"collision_free", m.collision_free},
          {"robot_radius_m", m.robot_radius_m}};
}

}  // namespace chargenav::cli
