/// Keyword options (options.hpp).
#include "options.hpp"

#include <cmath>

#include "chargenav/core/error.hpp"

namespace chargenav::python {

py::object num(double v) { return std::isfinite(v) ? py::object(py::float_(v)) : py::object(py::none()); }

RobotSize robot_size(double robot_radius, py::handle footprint) {
  RobotSize s;
  if (!footprint.is_none()) {
    if (robot_radius != 0.0) throw InvalidInput("robot_radius and footprint both give the robot's size: pass one");
    const Vec2 v = to_vec2(footprint, "footprint");
    if (!(v.x > 0.0 && v.y > 0.0 && std::isfinite(v.x) && std::isfinite(v.y)))
      throw InvalidInput("footprint: length and width must be positive metres, got (" + fmt(v.x) + ", " +
                         fmt(v.y) + ")");
    s.rect = RectFootprint{v.x, v.y};
    // NB: the disc that holds the rectangle at every heading (half its diagonal).
    s.radius = 0.5 * std::hypot(v.x, v.y);
    return s;
  }
  if (!std::isfinite(robot_radius) || robot_radius < 0.0)
    throw InvalidInput("robot_radius must be a finite radius >= 0 in metres, got " + fmt(robot_radius));
  s.radius = robot_radius;
  return s;
}

SearchOptions search_options(PlannerKind kind, const std::string& reading, double robot_radius, Kwargs& kw) {
  if (reading != "physical" && reading != "paper")
    throw InvalidInput("reading: expected 'physical' or 'paper', got '" + reading + "'");
  SearchOptions o = reading == "paper" ? paper_options(kind) : default_options(kind);
  o.robot_radius_m = robot_radius;
  if (auto s = kw.opt<std::string>("heuristic")) o.heuristic = parse_heuristic(*s);
  if (kw.has("connectivity")) o.connectivity = parse_connectivity(std::string(py::str(kw.raw("connectivity"))));
  if (auto s = kw.opt<std::string>("corner_rule")) o.corner_rule = parse_corner_rule(*s);
  if (auto s = kw.opt<std::string>("endpoints")) o.endpoints = parse_endpoint_policy(*s);
  kw.get("heuristic_weight", o.heuristic_weight);
  kw.get("max_expansions", o.max_expansions);
  kw.get("timeout_s", o.timeout_s);
  ImprovedOptions& i = o.improved;
  kw.get("w_base1", i.w_base1);
  kw.get("w_base2", i.w_base2);
  kw.get("delta_w", i.delta_w);
  kw.get("w1_min", i.w1_min);
  kw.get("w1_max", i.w1_max);
  kw.get("w2_min", i.w2_min);
  kw.get("w2_max", i.w2_max);
  kw.get("density_radius_m", i.density_radius_m);
  kw.get("ob_truncation_radius_m", i.ob.truncation_radius_m);
  kw.get("ob_outside_is_obstacle", i.ob.outside_is_obstacle);
  kw.get("ob_scale", i.ob_scale);
  if (auto s = kw.opt<std::string>("ob_scaling")) {
    if (*s != "per_cell" && *s != "area_fraction")
      throw InvalidInput("ob_scaling: expected 'per_cell' or 'area_fraction', got '" + *s + "'");
    i.ob.scaling = *s == "per_cell" ? ObScaling::per_cell : ObScaling::area_fraction;
  }
  if (auto s = kw.opt<std::string>("ob_placement")) i.ob_placement = parse_ob_placement(*s);
  if (auto s = kw.opt<std::string>("progress")) i.progress = parse_progress_reading(*s);
  kw.get("guideline_weight", o.reference8.guideline_weight);
  if (kw.has("guideline")) o.reference8.guideline = to_points(kw.raw("guideline"), "guideline");
  validate(o);
  return o;
}

SmoothOptions smooth_options(py::handle dict) {
  SmoothOptions o;
  if (dict.is_none()) return o;
  if (!py::isinstance<py::dict>(dict)) throw py::type_error("smooth_options: expected a dict of SmoothOptions fields");
  const py::kwargs kwd = py::reinterpret_borrow<py::kwargs>(dict);
  Kwargs kw(kwd, "smooth_options");
  kw.get("right_angle_tol_deg", o.right_angle_tol_deg);
  kw.get("straight_tol_deg", o.straight_tol_deg);
  kw.get("fine_grid_resolution_m", o.fine_grid_resolution_m);
  kw.get("simplify_tolerance_cells", o.simplify_tolerance_cells);
  kw.get("simplify_max_span", o.simplify_max_span);
  kw.get("simplify_max_leg_m", o.simplify_max_leg_m);
  kw.get("max_order", o.max_order);
  kw.get("cap_order_on_coarse_grids", o.cap_order_on_coarse_grids);
  kw.get("clearance_push", o.clearance_push);
  kw.get("min_turning_radius_m", o.min_turning_radius_m);
  kw.get("fine_grid_min_turning_radius_m", o.fine_grid_min_turning_radius_m);
  kw.get("fillet_radius_m", o.fillet_radius_m);
  kw.get("robot_radius_m", o.robot_radius_m);
  kw.get("max_curvature_iterations", o.max_curvature_iterations);
  kw.get("max_repair_iterations", o.max_repair_iterations);
  kw.get("split_on_curvature_failure", o.split_on_curvature_failure);
  kw.get("sample_step_m", o.sample_step_m);
  kw.get("clearance_tol_m", o.clearance_tol_m);
  if (auto s = kw.opt<std::string>("collinear_nodes")) {
    const std::string& v = *s;
    o.collinear_nodes = v == "keep"       ? CollinearNodes::keep
                        : v == "merge"    ? CollinearNodes::merge
                        : v == "simplify" ? CollinearNodes::simplify
                        : v == "automatic"
                            ? CollinearNodes::automatic
                            : throw InvalidInput("collinear_nodes: expected keep, merge, simplify or automatic, got '" +
                                                 v + "'");
  }
  if (auto s = kw.opt<std::string>("outside")) {
    if (*s != "ignored" && *s != "blocked") throw InvalidInput("outside: expected 'ignored' or 'blocked', got '" + *s + "'");
    o.outside = *s == "blocked" ? OutsideMap::blocked : OutsideMap::ignored;
  }
  kw.finish();
  validate_smooth_options(o);
  return o;
}

SmoothOptions smooth_for_radius(SmoothOptions o, double robot_radius) {
  if (robot_radius > 0.0) {
    o.robot_radius_m = robot_radius;
    o.outside = OutsideMap::blocked;
  }
  return o;
}

MetricSettings metric_settings(const GridMap& map, double robot_radius, std::optional<double> cr_radius,
                               double sample_step) {
  MetricSettings s;
  s.clearance.robot_radius_m = robot_radius;
  // NB: a path planned for a disc keeps it from the map edge too (SearchOptions::robot_radius_m).
  if (robot_radius > 0.0) s.clearance.outside = OutsideMap::blocked;
  s.clearance.sample_step_m = sample_step;
  validate_metric_options(s.clearance);
  s.collision = s.clearance;
  s.collision.robot_radius_m = cr_radius ? *cr_radius : robot_radius > 0.0 ? robot_radius : 0.25 * map.resolution();
  validate_metric_options(s.collision);
  return s;
}

PathMetrics measure(const GridMap& map, const DistanceField& field, const std::vector<Vec2>& path,
                    const MetricSettings& s) {
  PathMetrics m = measure_path(map, field, path, s.clearance);
  const CollisionStats c = collision_stats(map, field, path, s.collision);
  m.collisions = c;
  m.collision_rate = c.collision_rate;
  m.segment_collision_rate = c.segment_collision_rate;
  m.collision_free = c.colliding_samples == 0 && c.colliding_segments == 0;
  // NB: corner touches stay those of the path line (radius 0), from measure_path.
  return m;
}

py::dict metrics_dict(const PathMetrics& m) {
  py::dict d;
  d["length_m"] = m.length_m;
  d["turning_points"] = m.turning_points;
  d["max_curvature"] = num(m.max_curvature);
  d["smoothness"] = num(m.smoothness);
  d["max_tangent_jump_rad"] = m.max_tangent_jump_rad;
  d["min_clearance_m"] = num(m.min_clearance_m);
  d["mean_clearance_m"] = num(m.mean_clearance_m);
  d["min_clearance_vertices_m"] = num(m.min_clearance_vertices_m);
  d["collision_rate"] = m.collision_rate;
  d["segment_collision_rate"] = m.segment_collision_rate;
  d["collision_length_share"] = m.collisions.collision_length_share;
  d["corner_touches"] = m.corner_touches;
  d["obstacle_cells_touched"] = m.obstacle_cells_touched;
  d["collision_free"] = m.collision_free;
  d["robot_radius_m"] = m.robot_radius_m;
  return d;
}

py::dict smooth_dict(const SmoothResult& r) {
  py::dict d;
  d["status"] = std::string(to_string(r.status));
  d["message"] = r.message;
  d["input_length_m"] = r.input_length_m;
  d["length_m"] = r.length_m;
  d["kappa_max"] = r.kappa_max;
  d["max_curvature"] = r.max_curvature;
  d["max_tangent_jump_rad"] = r.max_tangent_jump_rad;
  d["min_clearance_m"] = num(r.min_clearance_m);
  d["curves"] = r.curve_count;
  d["max_order"] = r.max_order;
  d["time_s"] = r.time_s;
  return d;
}

py::dict options_dict(const SearchOptions& o) {
  py::dict d;
  d["planner"] = std::string(to_string(o.planner));
  d["connectivity"] = o.connectivity == Connectivity::eight ? 8 : 4;
  d["corner_rule"] = std::string(to_string(o.corner_rule));
  d["heuristic"] = std::string(to_string(o.heuristic));
  d["heuristic_weight"] = o.heuristic_weight;
  d["robot_radius_m"] = o.robot_radius_m;
  d["effective_corner_rule"] = std::string(to_string(effective_corner_rule(o)));
  d["endpoints"] = std::string(to_string(o.endpoints));
  d["max_expansions"] = o.max_expansions;
  d["timeout_s"] = o.timeout_s;
  if (o.planner == PlannerKind::improved) {
    const ImprovedOptions& i = o.improved;
    py::dict im;
    im["w_base1"] = i.w_base1;
    im["w_base2"] = i.w_base2;
    im["delta_w"] = i.delta_w;
    im["w1_bounds"] = py::make_tuple(i.w1_min, i.w1_max);
    im["w2_bounds"] = py::make_tuple(i.w2_min, i.w2_max);
    im["density_radius_m"] = i.density_radius_m;
    im["ob_truncation_radius_m"] = i.ob.truncation_radius_m;
    im["ob_scaling"] = i.ob.scaling == ObScaling::per_cell ? "per_cell" : "area_fraction";
    im["ob_outside_is_obstacle"] = i.ob.outside_is_obstacle;
    im["ob_scale"] = i.ob_scale;
    im["ob_placement"] = std::string(to_string(i.ob_placement));
    im["progress"] = std::string(to_string(i.progress));
    d["improved"] = im;
  }
  if (o.planner == PlannerKind::reference8)
    d["reference8"] = py::dict(py::arg("guideline_weight") = o.reference8.guideline_weight);
  return d;
}

}  // namespace chargenav::python
