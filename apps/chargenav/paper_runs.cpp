#include "paper_runs.hpp"

#include <chrono>

#include "chargenav/core/error.hpp"
#include "chargenav/experiments/ablation.hpp"

namespace chargenav::cli {

const RunRow* MapRuns::find(const std::string& name) const {
  for (const RunRow& r : rows)
    if (r.name == name) return &r;
  return nullptr;
}

MapRuns run_all_planners(LoadedMap map, const PlannerArgs& planner, const MetricArgs& metrics,
                         const SmoothArgs& smooth, std::optional<Cell> start, std::optional<Cell> goal, int reps) {
  MapRuns out;
  out.map = std::move(map);
  const GridMap& g = out.map.grid;
  if (!start) start = out.map.start;
  if (!goal) goal = out.map.goal;
  if (!start || !goal) throw InvalidInput(out.map.source + ": the map marks no start (S) or goal (G)");
  out.start = *start;
  out.goal = *goal;
  // NB: fields computed once with the improved planner's options (a superset of
  // what the others need) and shared by every planner.
  out.fields = MapFields::compute(g, planner.options_for(PlannerKind::improved));
  constexpr PlannerKind kOrder[] = {PlannerKind::reference8, PlannerKind::traditional, PlannerKind::improved,
                                    PlannerKind::dijkstra};
  for (PlannerKind kind : kOrder) {
    const SearchOptions opt = planner.options_for(kind);
    Planner p(g, opt, &out.fields);
    const PlanResult r = p.plan(out.start, out.goal);
    RunRow row;
    row.name = std::string(to_string(kind));
    row.found = r.found;
    row.message = r.message;
    row.timing = time_repeated(reps, [&] { return p.plan(out.start, out.goal).stats.search_time_s; });
    row.time_s = row.timing.median_s;
    if (needs_obstacle_fields(opt)) {
      // NB: the whole cost of the improved planner: its Ob and E fields, then the search.
      row.timing_with_fields = time_repeated(reps, [&] {
        const auto t0 = std::chrono::steady_clock::now();
        const MapFields f = MapFields::compute_for_search(g, opt);
        Planner q(g, opt, &f);
        (void)q.plan(out.start, out.goal);
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      });
    }
    row.expanded = r.stats.expanded;
    if (r.found) {
      row.path = r.path;
      row.metrics = metrics.measure(g, out.fields.clearance, r.path);
    }
    out.rows.push_back(std::move(row));
  }
  const RunRow* imp = out.find("improved");
  if (imp && imp->found) {
    RunRow row;
    row.name = "bezier";
    row.smooth = smooth_segmented_bezier(g, out.fields.clearance, imp->path,
                                         smooth.options_for_radius(metrics.robot_radius));
    row.found = true;
    row.path = row.smooth->path;
    row.timing = time_repeated(reps, [&] {
      return smooth_segmented_bezier(g, out.fields.clearance, imp->path, smooth.options_for_radius(metrics.robot_radius))
          .time_s;
    });
    row.time_s = imp->time_s + row.timing.median_s;
    row.metrics = metrics.measure(g, out.fields.clearance, row.path);
    out.rows.push_back(std::move(row));
  }
  return out;
}

namespace {
Rgb color_of(const std::string& name) {
  if (name == "traditional") return colors::yellow;
  if (name == "improved") return colors::purple;
  if (name == "bezier") return colors::red;
  if (name == "reference8") return colors::blue;
  return colors::green;
}
std::string label_of(const std::string& name) {
  if (name == "traditional") return "traditional A*";
  if (name == "improved") return "improved A*";
  if (name == "bezier") return "Bezier smoothing";
  if (name == "reference8") return "Reference [8]";
  return name;
}
}  // namespace

Figure paths_figure(const MapRuns& runs, const std::vector<std::string>& names, const std::string& title) {
  Figure f;
  f.map = &runs.map.grid;
  f.title = title;
  for (const std::string& n : names) {
    const RunRow* r = runs.find(n);
    if (!r || !r->found) continue;
    PathLayer l;
    l.points = r->path;
    l.color = color_of(n);
    l.width_px = 2.5;
    l.label = label_of(n);
    f.paths.push_back(std::move(l));
  }
  f.markers.push_back(start_marker(runs.map.grid.cell_center(runs.start)));
  f.markers.push_back(goal_marker(runs.map.grid.cell_center(runs.goal)));
  // NB: the paper's 1-based cell axes for its small grids, metres for real maps.
  if (runs.map.grid.width() > 64 || runs.map.grid.height() > 64) f.opt.axis_units = AxisUnits::metres;
  return f;
}

void render_png_svg(const Figure& fig, const std::string& stem) {
  render_figure(fig, stem + ".png");
  render_figure(fig, stem + ".svg");
}

}  // namespace chargenav::cli
