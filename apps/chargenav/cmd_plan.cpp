/// `chargenav plan MAP --start X,Y --goal X,Y --planner NAME [options]`
#include <CLI/CLI.hpp>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>

#include "chargenav/core/error.hpp"
#include "chargenav/experiments/planner_comparison.hpp"
#include "chargenav/render/figure.hpp"
#include "chargenav/pipeline/plan_pipeline.hpp"
#include "chargenav/search/config_space.hpp"
#include "chargenav/search/planner_registry.hpp"
#include "cli_common.hpp"

namespace chargenav::cli {

namespace {
struct PlanArgs {
  MapArgs map;
  PlannerArgs planner;
  MetricArgs metrics;
  SmoothArgs smooth;
  EndpointArgs ends;
  bool json = false;
  bool accept_curvature_violation = false;
  std::optional<std::string> figure;
};

/// Whether the smoothing result is a path the robot can follow at the curvature
/// limit (ok or trivial); curvature_limited_failed and fallback_input are not.
bool meets_curvature_limit(const SmoothResult& r) {
  return r.status == SmoothStatus::ok || r.status == SmoothStatus::trivial;
}

/// The plan's figures beside its PathMetrics (the search's, the run's): the table's rows
/// and the JSON's top-level keys, from this one list (core/result_fields.hpp).
struct PlanFigures {
  double cost = 0.0;
  std::uint64_t expanded = 0, generated = 0;
  double search_time_s = 0.0, fields_time_s = 0.0, load_time_s = 0.0;
  double grid_min_cell_centre_distance_m = 0.0;  ///< +inf: the path touches no cell centre's neighbour
};

template <class V>
void for_each_field(const PlanFigures& f, V&& v) {
  v("cost", f.cost);
  v("expanded", f.expanded);
  v("generated", f.generated);
  v("search_time_s", f.search_time_s);
  v("fields_time_s", f.fields_time_s);
  v("load_time_s", f.load_time_s);
  v("grid_min_cell_centre_distance_m", OrNull{f.grid_min_cell_centre_distance_m});
}

/// The smoothing's fields (SmoothResult's list) and whether the curvature limit holds
/// (the JSON's `smoothing`, the table's smoothing rows).
struct SmoothingReport {
  const SmoothResult& result;
  bool meets_curvature_limit = true;
  bool curvature_violation_accepted = false;
};

template <class V>
void for_each_field(const SmoothingReport& s, V&& v) {
  for_each_field(s.result, v);
  v("meets_curvature_limit", s.meets_curvature_limit);
  v("curvature_violation_accepted", s.curvature_violation_accepted);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int run_plan(const PlanArgs& a) {
  using Clock = std::chrono::steady_clock;
  const auto t_load = Clock::now();
  const LoadedMap map = a.map.load();
  const double load_time_s = seconds_since(t_load);
  const PlannerKind kind = parse_planner_kind(a.planner.planner);
  const SearchOptions opt = a.planner.options_for(kind);
  MetricArgs metric_args = a.metrics;
  metric_args.robot_radius = opt.robot_radius_m;
  (void)metric_args.options();  // validate before planning
  const std::optional<RectFootprint> rect = a.planner.rect_footprint();
  note_point_robot(map.grid, opt.robot_radius_m);
  const auto [start, goal] = a.ends.resolve(map);

  // 1. Fields, once per map (the clearance every query and metric reads; Ob and E
  //    for improved), then the plan -> smooth -> measure pipeline (pipeline/plan_pipeline.hpp).
  const auto t_fields = Clock::now();
  PlanPipeline pipeline;
  pipeline.bind_and_prepare(map.grid, opt);
  const double fields_time_s = seconds_since(t_fields);
  const DistanceField& clearance = pipeline.clearance();
  // 2. The search.
  PipelineResult res;
  pipeline.search(start, goal, opt, res.plan);
  const PlanResult& r = res.plan;
  if (r.status == PlanStatus::endpoint_rejected) throw InvalidInput(r.message);
  if (!r.found) {
    std::cerr << "chargenav: no path (" << to_string(r.status) << "): " << r.message << "\n";
    if (a.json) {
      nlohmann::json j;
      j["map"] = map.source;
      j["found"] = false;
      j["status"] = std::string(to_string(r.status));
      j["message"] = r.message;
      j["options"] = options_json(opt);
      j["expanded"] = r.stats.expanded;
      j["search_time_s"] = r.stats.search_time_s;
      j["fields_time_s"] = fields_time_s;
      if (r.bottleneck.reachable)
        j["bottleneck"] = {{"clearance_m", r.bottleneck.clearance_m},
                           {"width_m", r.bottleneck.width_m},
                           {"point", {r.bottleneck.point.x, r.bottleneck.point.y}}};
      std::cout << j.dump() << "\n";
    }
    return kExitNoPath;
  }
  // 3. Smoothing and the metrics. The path returned is the smoothed one when smoothing
  //    is on (its status says whether it is smooth or the grid path returned as a fallback).
  PipelineSteps steps;
  if (a.smooth.enabled()) steps.smooth = a.smooth.options_for_radius(opt.robot_radius_m);
  steps.measure = MeasureStep::of(metric_args.policy(), map.grid);
  if (rect) steps.footprint = FootprintStep{*rect, metric_args.options()};
  pipeline.complete(res, steps);
  const std::optional<SmoothResult>& sm = res.smoothing;
  const std::vector<Vec2>& path = res.path;
  // A path the robot cannot follow is not a success unless the user accepts it
  // (the output is still printed, so the failure can be inspected).
  const bool curvature_failed = sm && !meets_curvature_limit(*sm);
  const int exit_code = curvature_failed && !a.accept_curvature_violation ? kExitCurvature : kExitOk;
  if (curvature_failed) {
    std::cerr << "chargenav: " << (a.accept_curvature_violation ? "warning" : "error")
              << ": the smoothed path does not keep the curvature limit " << fmt(sm->kappa_max) << " 1/m (minimum turning radius "
              << fmt(1.0 / sm->kappa_max) << " m; status " << to_string(sm->status) << "): " << sm->message
              << (a.accept_curvature_violation ? " (accepted: --accept-curvature-violation)"
                                               : "; pass --accept-curvature-violation to accept it (exit 4)")
              << "\n";
  }
  const PathMetrics& m = *res.metrics;
  const std::optional<double>& rect_clearance = res.footprint_min_clearance_m;
  const PlanFigures figures{r.cost,          r.stats.expanded, r.stats.generated,
                            r.stats.search_time_s, fields_time_s, load_time_s,
                            r.path_min_cell_centre_distance_m};

  if (a.figure) {
    Figure f;
    f.map = &map.grid;
    // NB: what the figure's reader calls the planner (its registry row's label and colour).
    const PlannerRow& row = planner_row(opt);
    const std::string planner_label = row.label.empty() ? row.name : row.label;
    f.title = std::filesystem::path(map.source).filename().string() + ": " + planner_label + (sm ? " + Bezier" : "");
    if (opt.robot_radius_m > 0.0) f.title += ", R " + fmt(opt.robot_radius_m, 2) + " m (grey: no-go)";
    const Rgb color{row.colour[0], row.colour[1], row.colour[2]};
    f.paths.push_back({r.path, color, 2.5, false, planner_label});
    if (sm) f.paths.push_back({sm->path, colors::red, 2.5, false, "Bezier smoothing"});
    f.markers.push_back(start_marker(map.grid.cell_center(start)));
    f.markers.push_back(goal_marker(map.grid.cell_center(goal)));
    if (map.grid.width() > 64 || map.grid.height() > 64) f.opt.axis_units = AxisUnits::metres;
    // The free cells the robot's centre may not enter, shaded grey, with a legend entry.
    if (opt.robot_radius_m > 0.0) f.heat = no_go_band(map.grid, clearance, opt.robot_radius_m);
    if (CellLayer u = unknown_space_layer(map); !u.cells.empty()) f.cells.push_back(std::move(u));
    f.opt.obstacle_label = "obstacle";
    if (f.opt.axis_units == AxisUnits::metres) {
      f.opt.x_label = "x [m]";
      f.opt.y_label = "y [m]";
    } else {
      f.opt.x_label = "x [cell]";
      f.opt.y_label = "y [cell]";
    }
    std::vector<Vec2> drawn = r.path;
    if (sm) drawn.insert(drawn.end(), sm->path.begin(), sm->path.end());
    f.opt.view = content_view(map.grid, drawn);  // the mapped area, not the unknown around it
    render_figure(f, *a.figure);
  }
  if (a.json) {
    nlohmann::json j = metrics_json(m);
    j["map"] = map.source;
    j["found"] = true;
    j["status"] = std::string(to_string(r.status));
    j["options"] = options_json(opt);
    j["metrics"] = metric_settings_json(metric_args.policy(), map.grid);
    j["start_cell"] = {start.x, start.y};
    j["goal_cell"] = {goal.x, goal.y};
    j["path"] = path_json(path);
    j["grid_path"] = path_json(r.path);
    if (sm) j["smoothing"] = fields_json(SmoothingReport{*sm, !curvature_failed, curvature_failed && a.accept_curvature_violation});
    j["cells"] = nlohmann::json::array();
    for (const Cell& c : r.cells) j["cells"].push_back({c.x, c.y});
    j.update(fields_json(figures));
    j["robot_radius_m"] = opt.robot_radius_m;
    if (rect) {
      j["footprint"] = {{"length_m", rect->length_m}, {"width_m", rect->width_m}};
      j["footprint_min_clearance_m"] = num(*rect_clearance);
    }
    std::cout << j.dump() << "\n";
    return exit_code;
  }
  std::cout << "map:      " << describe_map(map) << "\n"
            << "planner:  " << describe_options(opt) << "\n"
            << "robot:    " << describe_robot(opt.robot_radius_m, rect) << "\n"
            << "start:    cell (" << start.x << "," << start.y << ")  goal: cell (" << goal.x << "," << goal.y
            << ")\n";
  // NB: the rows are the JSON's fields under its names (add_field_rows walks the same
  // lists as fields_json): the metrics, the plan's figures, then the smoothing's.
  Table t({"metric", "value"});
  add_field_rows(t, m, true);
  add_field_rows(t, figures, true);
  if (rect_clearance) t.row({"footprint_min_clearance_m", fmt_g(*rect_clearance, 6)});
  std::cout << t.str();
  if (sm) {
    Table st({"smoothing (bezier)", "value"});
    add_field_rows(st, SmoothingReport{*sm, !curvature_failed, curvature_failed && a.accept_curvature_violation}, true);
    std::cout << st.str();
  }
  return exit_code;
}
}  // namespace

Action add_plan_command(CLI::App& app) {
  auto a = std::make_shared<PlanArgs>();
  CLI::App* sub = app.add_subcommand("plan", "Plan one global path and print its metrics");
  a->map.add(*sub);
  a->ends.add(*sub);
  a->planner.add(*sub);
  a->metrics.add(*sub);
  a->smooth.add(*sub);
  sub->add_flag("--json", a->json, "Print one JSON object instead of the table");
  sub->add_flag("--accept-curvature-violation", a->accept_curvature_violation,
                "With --smooth bezier: exit 0 even when the smoothed path breaks the curvature limit "
                "(status curvature_limited_failed or fallback_input; otherwise exit 4)");
  sub->add_option("--figure", a->figure, "Also draw the map and the path (PNG or SVG by extension)");
  return [a] { return run_plan(*a); };
}

}  // namespace chargenav::cli
