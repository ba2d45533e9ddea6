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

nlohmann::json smooth_json(const SmoothResult& r) { return fields_json(r); }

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

nlohmann::json metrics_json(const PathMetrics& m) { return fields_json(m); }

}  // namespace chargenav::cli
