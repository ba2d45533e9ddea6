/// `chargenav compare MAP`: every planner on one map, as a table shaped like the
/// paper's Table 1 (search time, length, searched nodes, minimum safety distance,
/// collision rate), plus the paper's "Bezier" row (Tables 2 and 4), turning points,
/// the paper-like segment rate and corner touches.
#include <CLI/CLI.hpp>

#include <filesystem>
#include <iostream>
#include <memory>

#include "chargenav/core/error.hpp"
#include "cli_common.hpp"

namespace chargenav::cli {

namespace {
struct CompareArgs {
  MapArgs map;
  PlannerArgs planner;
  MetricArgs metrics;
  SmoothArgs smooth;
  EndpointArgs ends;
  bool json = false;
  bool markdown = false;
  std::optional<std::string> figure;
};

int run_compare(const CompareArgs& a) {
  LoadedMap loaded = a.map.load();
  MetricArgs metrics = a.metrics;
  metrics.robot_radius = a.planner.planning_radius();
  (void)metrics.options();  // validate before planning
  note_point_robot(loaded.grid, metrics.robot_radius);
  const auto [start, goal] = a.ends.resolve(loaded);
  const PlannerComparison runs =
      run_planner_comparison(std::move(loaded), comparison_options(a.planner, metrics.policy(), a.smooth), start, goal);
  const LoadedMap& map = runs.map;

  Table t({"planner", "search time s", "length m", "searched nodes", "min safe dist m", "collision rate %",
           "segment CR %", "turning points", "corner touches"});
  nlohmann::json rows = nlohmann::json::array();
  bool any_missing = false;
  for (const PlannerRun& r : runs.rows) {
    nlohmann::json row = {{"planner", r.name}, {"found", r.found}};
    if (r.name != "bezier") row["options"] = options_json(a.planner.options_for(parse_planner_kind(r.name)));
    if (!r.found) {
      any_missing = true;
      t.row({r.name, "-", "no path", "-", "-", "-", "-", "-", "-"});
      row["message"] = r.message;
      rows.push_back(row);
      continue;
    }
    const PathMetrics& m = r.metrics;
    t.row({r.name, fmt_g(r.time_s, 3), fmt(m.length_m, 2), r.name == "bezier" ? "-" : std::to_string(r.expanded),
           fmt(m.min_clearance_m, 3), fmt(100.0 * m.collision_rate, 2), fmt(100.0 * m.segment_collision_rate, 2),
           std::to_string(m.turning_points), std::to_string(m.corner_touches)});
    row.update(metrics_json(m));
    row["path"] = path_json(r.path);
    row["search_time_s"] = r.time_s;
    row["expanded"] = r.expanded;
    if (r.smooth) row["smoothing"] = smooth_json(*r.smooth);
    rows.push_back(row);
  }
  if (a.figure) {
    // Every row of the table, and the no-go band of the radius planned for.
    render_figure(comparison_figure(runs, {}, std::filesystem::path(map.source).filename().string() + ": every planner",
                                    a.planner.planning_radius()),
                  *a.figure);
  }
  if (a.json) {
    std::cout << nlohmann::json{{"map", map.source},
                                {"start_cell", {start.x, start.y}},
                                {"goal_cell", {goal.x, goal.y}},
                                {"metrics", metric_settings_json(metrics.policy(), map.grid)},
                                {"rows", rows}}
                     .dump()
              << "\n";
  } else {
    std::cout << "map: " << describe_map(map) << "\n"
              << "start cell (" << start.x << "," << start.y << "), goal cell (" << goal.x << "," << goal.y
              << "); min safe dist for a disc of " << metrics.robot_radius
              << " m, collision rate for a disc of " << metrics.policy().collision_radius(map.grid)
              << " m\n"
              << (a.markdown ? t.markdown() : t.str());
  }
  return any_missing ? kExitNoPath : kExitOk;
}
}  // namespace

Action add_compare_command(CLI::App& app) {
  auto a = std::make_shared<CompareArgs>();
  CLI::App* sub = app.add_subcommand("compare", "Run every planner on one map and print a Table-1-style comparison");
  a->map.add(*sub);
  a->ends.add(*sub);
  a->planner.add(*sub, /*with_planner_flag=*/false);
  a->metrics.add(*sub);
  a->smooth.add(*sub, /*with_mode_flag=*/false);
  sub->add_flag("--json", a->json, "Print one JSON object");
  sub->add_flag("--markdown", a->markdown, "Print the table as Markdown");
  sub->add_option("--figure", a->figure, "Also draw every path on the map (PNG or SVG by extension)");
  return [a] { return run_compare(*a); };
}

}  // namespace chargenav::cli
