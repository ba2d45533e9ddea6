#include "cli_common.hpp"

#include <cmath>
#include <sstream>

#include "chargenav/core/error.hpp"

namespace chargenav::cli {

void PlannerArgs::add(CLI::App& app, bool with_planner_flag) {
  if (with_planner_flag) {
    app.add_option("--planner", planner, "traditional | improved | dijkstra | reference8 | jps")
        ->check(CLI::IsMember({"traditional", "improved", "dijkstra", "reference8", "jps"}))
        ->capture_default_str();
  }
  auto* g = app.add_option_group("planner options", "Override the planner's defaults (docs/search.md)");
  g->add_option("--heuristic", heuristic, "manhattan | octile | euclidean | chebyshev | zero")
      ->check(CLI::IsMember({"manhattan", "octile", "euclidean", "chebyshev", "zero"}));
  g->add_option("--connectivity", connectivity, "4 | 8")->check(CLI::IsMember({"4", "8"}));
  g->add_option("--corners", corners, "Diagonal moves next to obstacles: allow | need_both | need_one")
      ->check(CLI::IsMember({"allow", "need_both", "need_one"}));
  g->add_option("--heuristic-weight", heuristic_weight, "Multiplier on H (traditional, dijkstra, reference8)");
  g->add_option("--ob-placement", ob_placement, "improved: Ob in the 'heuristic' (literal Eq. 4) or as a 'cost'")
      ->check(CLI::IsMember({"heuristic", "cost"}));
  g->add_option("--progress", progress, "improved: P as 'remaining' ratio or 'one-minus' (Eq. 8)")
      ->check(CLI::IsMember({"remaining", "one-minus"}));
  g->add_option("--density-radius", density_radius, "improved: radius r (m) of the density E (Eq. 7)");
  g->add_option("--ob-radius", ob_radius, "improved: truncate Ob (Eq. 3) at this radius (m); 0 = exact");
  g->add_option("--w-base1", w_base1, "improved: w_base1 (Eq. 5)");
  g->add_option("--w-base2", w_base2, "improved: w_base2 (Eq. 5)");
  g->add_option("--delta-w", delta_w, "improved: delta w (Eq. 5)");
  g->add_option("--w1-min", w1_min, "improved: lower bound of w1");
  g->add_option("--w1-max", w1_max, "improved: upper bound of w1");
  g->add_option("--w2-min", w2_min, "improved: lower bound of w2");
  g->add_option("--w2-max", w2_max, "improved: upper bound of w2");
  g->add_option("--guideline-weight", guideline_weight, "reference8: weight k of the guideline distance");
  g->add_option("--reading", reading,
                "improved: 'physical' (default: Eq. 3-8 in physical units, docs/search.md) or 'paper' (the literal Eq. 3-8)")
      ->check(CLI::IsMember({"physical", "paper"}))
      ->capture_default_str();
  auto* r = app.add_option_group("robot", "The robot the path is planned for (docs/real_maps.md)");
  r->add_option("--robot-radius", robot_radius,
                "Plan for a disc of this radius (m): the path keeps it from every obstacle, unknown cell (as --unknown "
                "says) and the map edge; metrics are measured for it");
  r->add_option("--footprint", footprint,
                "Rectangular robot L,W (m): planned for its circumscribed disc, the rectangle checked by the metrics");
  r->add_option("--endpoints", endpoints,
                "A start/goal closer than the radius: 'reject' (error) or 'escape' (plan out of it)")
      ->check(CLI::IsMember({"reject", "escape"}))
      ->capture_default_str();
  r->add_option("--max-expansions", max_expansions, "Stop the search after this many expansions (0 = no limit)")
      ->capture_default_str();
  r->add_option("--timeout", timeout_s, "Stop the search after this many seconds (0 = no limit)")
      ->capture_default_str();
}

std::optional<RectFootprint> PlannerArgs::rect_footprint() const {
  if (!footprint) return std::nullopt;
  const Vec2 v = parse_xy(*footprint, "--footprint");
  if (!(v.x > 0.0 && v.y > 0.0))
    throw InvalidInput("--footprint: length and width must be positive metres, got '" + *footprint + "'");
  return RectFootprint{v.x, v.y};
}

double PlannerArgs::planning_radius() const {
  if (robot_radius && footprint)
    throw InvalidInput("--robot-radius and --footprint both give the robot's size: pass one");
  if (robot_radius) {
    if (!std::isfinite(*robot_radius) || *robot_radius < 0.0)
      throw InvalidInput("--robot-radius must be a finite radius >= 0 in metres, got " + fmt(*robot_radius, 6));
    return *robot_radius;
  }
  if (const auto fp = rect_footprint()) return 0.5 * std::hypot(fp->length_m, fp->width_m);
  return 0.0;
}

SearchOptions PlannerArgs::options_for(PlannerKind kind) const {
  SearchOptions o = reading == "paper" ? paper_options(kind) : default_options(kind);
  o.robot_radius_m = planning_radius();
  o.endpoints = parse_endpoint_policy(endpoints);
  o.max_expansions = max_expansions;
  if (!std::isfinite(timeout_s) || timeout_s < 0.0)
    throw InvalidInput("--timeout must be a finite number of seconds >= 0, got " + fmt(timeout_s, 6));
  o.timeout_s = timeout_s;
  if (heuristic) {
    const std::string& h = *heuristic;
    o.heuristic = h == "manhattan" ? Heuristic::manhattan
                  : h == "octile"  ? Heuristic::octile
                  : h == "euclidean" ? Heuristic::euclidean
                  : h == "chebyshev" ? Heuristic::chebyshev
                                     : Heuristic::zero;
  }
  if (connectivity) o.connectivity = *connectivity == "4" ? Connectivity::four : Connectivity::eight;
  if (corners) {
    o.corner_rule = *corners == "allow"       ? CornerRule::allow
                    : *corners == "need_both" ? CornerRule::need_both
                                              : CornerRule::need_one;
  }
  if (heuristic_weight) o.heuristic_weight = *heuristic_weight;
  if (ob_placement) o.improved.ob_placement = *ob_placement == "cost" ? ObPlacement::cost : ObPlacement::heuristic;
  if (progress) {
    o.improved.progress = *progress == "remaining" ? ProgressReading::remaining_ratio
                                                   : ProgressReading::one_minus_remaining;
  }
  if (density_radius) o.improved.density_radius_m = *density_radius;
  if (ob_radius) o.improved.ob.truncation_radius_m = *ob_radius;
  if (w_base1) o.improved.w_base1 = *w_base1;
  if (w_base2) o.improved.w_base2 = *w_base2;
  if (delta_w) o.improved.delta_w = *delta_w;
  if (w1_min) o.improved.w1_min = *w1_min;
  if (w1_max) o.improved.w1_max = *w1_max;
  if (w2_min) o.improved.w2_min = *w2_min;
  if (w2_max) o.improved.w2_max = *w2_max;
  if (guideline_weight) o.reference8.guideline_weight = *guideline_weight;
  return o;
}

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

void SmoothArgs::add(CLI::App& app, bool with_mode_flag) {
  if (with_mode_flag) {
    app.add_option("--smooth", mode, "Path smoothing: none | bezier (segmented dynamic-order Bezier)")
        ->check(CLI::IsMember({"none", "bezier"}))
        ->capture_default_str();
  }
  auto* g = app.add_option_group("smoothing options", "Bezier smoother (docs/smoothing.md)");
  g->add_option("--min-turn-radius", opt.min_turning_radius_m, "Minimum turning radius (m); kappa_max = 1/radius")
      ->capture_default_str();
  g->add_option("--fine-min-turn-radius", opt.fine_grid_min_turning_radius_m,
                "Minimum turning radius (m) on fine grids (< 0.5 m cells); 0 = --min-turn-radius")
      ->capture_default_str();
  g->add_option("--smooth-clearance", opt.robot_radius_m,
                "Clearance (m) the smoothed path keeps wherever the grid path had it")
      ->capture_default_str();
  g->add_option("--smooth-step", opt.sample_step_m, "Sample spacing (m) of the smoothed path")->capture_default_str();
  g->add_option("--right-angle-tol", opt.right_angle_tol_deg, "Right-angle detection tolerance (deg)")
      ->capture_default_str();
}

SmoothOptions SmoothArgs::options_for_radius(double robot_radius_m) const {
  SmoothOptions o = opt;
  if (robot_radius_m > 0.0) {
    o.robot_radius_m = robot_radius_m;
    o.outside = OutsideMap::blocked;
  }
  return o;
}

nlohmann::json smooth_json(const SmoothResult& r) {
  return {{"status", std::string(to_string(r.status))},
          {"message", r.message},
          {"input_length_m", r.input_length_m},
          {"length_m", r.length_m},
          {"kappa_max", r.kappa_max},
          {"max_curvature", r.max_curvature},
          {"max_tangent_jump_rad", r.max_tangent_jump_rad},
          {"min_clearance_m", num(r.min_clearance_m)},
          {"curves", r.curve_count},
          {"max_order", r.max_order},
          {"time_s", r.time_s}};
}

namespace {
// The search module's names, as std::string for JSON and streams.
std::string heuristic_name(Heuristic h) { return std::string(to_string(h)); }
std::string corner_name(CornerRule c) { return std::string(to_string(c)); }
}  // namespace

std::string describe_options(const SearchOptions& o) {
  std::ostringstream s;
  s << to_string(o.planner) << " (" << (o.connectivity == Connectivity::eight ? 8 : 4)
    << "-connected, corners " << corner_name(o.corner_rule) << ", heuristic " << heuristic_name(o.heuristic);
  if (o.planner == PlannerKind::improved) {
    s << ", Ob in " << (o.improved.ob_placement == ObPlacement::cost ? "cost" : "heuristic") << ", P "
      << (o.improved.progress == ProgressReading::remaining_ratio ? "remaining" : "one-minus") << ", r "
      << o.improved.density_radius_m << " m";
    if (o.improved.ob.truncation_radius_m > 0) s << ", Ob within " << o.improved.ob.truncation_radius_m << " m";
  }
  s << ")";
  return s.str();
}

nlohmann::json options_json(const SearchOptions& o) {
  nlohmann::json j;
  j["planner"] = std::string(to_string(o.planner));
  j["connectivity"] = o.connectivity == Connectivity::eight ? 8 : 4;
  j["corner_rule"] = corner_name(o.corner_rule);
  j["heuristic"] = heuristic_name(o.heuristic);
  j["heuristic_weight"] = o.heuristic_weight;
  j["robot_radius_m"] = o.robot_radius_m;
  j["effective_corner_rule"] = corner_name(effective_corner_rule(o));
  j["endpoints"] = std::string(to_string(o.endpoints));
  j["max_expansions"] = o.max_expansions;
  j["timeout_s"] = o.timeout_s;
  if (o.planner == PlannerKind::improved) {
    const auto& i = o.improved;
    j["improved"] = {{"w_base1", i.w_base1},         {"w_base2", i.w_base2},
                     {"delta_w", i.delta_w},         {"w1_bounds", {i.w1_min, i.w1_max}},
                     {"w2_bounds", {i.w2_min, i.w2_max}}, {"density_radius_m", i.density_radius_m},
                     {"ob_truncation_radius_m", i.ob.truncation_radius_m},
                     {"ob_placement", i.ob_placement == ObPlacement::cost ? "cost" : "heuristic"},
                     {"progress", i.progress == ProgressReading::remaining_ratio ? "remaining" : "one-minus"}};
  }
  if (o.planner == PlannerKind::reference8) {
    j["reference8"] = {{"guideline_weight", o.reference8.guideline_weight}};
  }
  return j;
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
