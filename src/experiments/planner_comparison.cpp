#include "chargenav/experiments/planner_comparison.hpp"

#include <chrono>

#include <limits>

#include "chargenav/core/error.hpp"
#include "chargenav/core/format.hpp"
#include "chargenav/core/options.hpp"
#include "chargenav/pipeline/plan_pipeline.hpp"
#include "chargenav/search/config_space.hpp"
#include "chargenav/experiments/ablation.hpp"

namespace chargenav {

const PlannerRun* PlannerComparison::find(const std::string& name) const {
  for (const PlannerRun& r : rows)
    if (r.name == name) return &r;
  return nullptr;
}

const PlannerRun& PlannerComparison::found_row(const std::string& name) const {
  const PlannerRun* x = find(name);
  if (!x || !x->found) throw InvalidInput(map.source + ": planner " + name + " found no path");
  return *x;
}

PlannerComparison run_planner_comparison(LoadedMap map, const ComparisonOptions& opt, std::optional<Cell> start,
                                         std::optional<Cell> goal) {
  if (opt.planners.empty()) throw InvalidInput("planner comparison: no planner to run");
  require_count(opt.reps, 1, std::numeric_limits<int>::max(), "planner_comparison.reps");
  PlannerComparison out;
  out.map = std::move(map);
  const GridMap& g = out.map.grid;
  if (!start) start = out.map.start;
  if (!goal) goal = out.map.goal;
  if (!start || !goal) throw InvalidInput(out.map.source + ": the map marks no start (S) or goal (G)");
  out.start = *start;
  out.goal = *goal;
  // 1. The fields, once, with the improved planner's options (a superset of what the
  //    others need), shared by every planner.
  const SearchOptions* fields_opt = &opt.planners.front();
  for (const SearchOptions& o : opt.planners)
    if (o.planner == PlannerKind::improved) fields_opt = &o;
  out.fields = MapFields::compute(g, *fields_opt);
  // 2. Every search, timed over the repetitions, through the plan pipeline
  //    (pipeline/plan_pipeline.hpp) on those fields.
  PlanPipeline pipeline;
  pipeline.bind(g, out.fields.clearance);
  pipeline.share_fields(out.fields);
  const MeasureStep measure = MeasureStep::of(opt.metrics, g);
  const auto search = [&](const SearchOptions& so) {
    PipelineResult r;
    pipeline.search(out.start, out.goal, so, r.plan);
    if (r.plan.status == PlanStatus::endpoint_rejected) throw InvalidInput(r.plan.message);
    return r;
  };
  for (const SearchOptions& so : opt.planners) {
    PipelineResult res = search(so);
    const PlanResult& r = res.plan;
    PlannerRun row;
    row.name = std::string(to_string(so.planner));
    if (out.find(row.name)) throw InvalidInput("planner comparison: planner " + row.name + " listed twice");
    row.found = r.found;
    row.message = r.message;
    row.timing = time_repeated(opt.reps, [&] { return search(so).plan.stats.search_time_s; });
    row.time_s = row.timing.median_s;
    if (needs_obstacle_fields(so))
      row.timing_with_fields = time_fields_and_search(g, so, out.start, out.goal, opt.reps);
    row.expanded = r.stats.expanded;
    if (r.found) {
      row.path = r.path;
      row.metrics = pipeline.measure(r.path, measure);
    }
    out.rows.push_back(std::move(row));
  }
  // 3. The Bezier smoothing of the improved path.
  const PlannerRun* imp = out.find(std::string(to_string(PlannerKind::improved)));
  if (imp && imp->found) {
    PlannerRun row;
    row.name = "bezier";
    row.smooth = pipeline.smooth(imp->path, opt.smooth);
    row.found = true;
    row.path = row.smooth->path;
    row.timing = time_repeated(opt.reps, [&] { return pipeline.smooth(imp->path, opt.smooth).time_s; });
    row.time_s = imp->time_s + row.timing.median_s;
    row.metrics = pipeline.measure(row.path, measure);
    out.rows.push_back(std::move(row));
  }
  return out;
}

TimingSummary time_fields_and_search(const GridMap& map, const SearchOptions& opt, Cell start, Cell goal, int reps) {
  return time_repeated(reps, [&] {
    const auto t0 = std::chrono::steady_clock::now();
    const MapFields f = MapFields::compute_for_search(map, opt);
    Planner q(map, opt, &f);
    (void)q.plan(start, goal);
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  });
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
  if (name == "dijkstra") return "Dijkstra";
  if (name == "jps") return "JPS";
  return name;
}
}  // namespace

HeatLayer no_go_band(const GridMap& map, const DistanceField& clearance, double robot_radius_m) {
  HeatLayer h;
  h.values.assign(map.cell_count(), std::numeric_limits<double>::quiet_NaN());
  h.lo = 0.0;
  h.hi = 1.0;
  h.ramp = ColorRamp::greys;
  h.alpha = 0.35;
  h.show_scale = false;
  if (!(robot_radius_m > 0.0)) return h;
  // Shade the free cells the robot's centre may not enter (closer than R to an
  // obstacle, an unknown cell or the edge), so the figure shows where it fits.
  const ConfigurationSpace cs = ConfigurationSpace::build(map, clearance, robot_radius_m);
  bool any = false;
  for (int y = 0; y < map.height(); ++y)
    for (int x = 0; x < map.width(); ++x)
      if (map.is_free({x, y}) && cs.grid().blocked({x, y})) {
        h.values[static_cast<std::size_t>(y) * static_cast<std::size_t>(map.width()) + static_cast<std::size_t>(x)] = 1.0;
        any = true;
      }
  // NB: a legend entry only for a band that is drawn (R below half a cell shades nothing).
  if (any) h.legend = "no-go for R = " + fmt_g(robot_radius_m, 3) + " m";
  return h;
}

CellLayer unknown_space_layer(const LoadedMap& map) {
  CellLayer l;
  l.color = colors::unknown_space;
  for (int y = 0; y < map.grid.height(); ++y)
    for (int x = 0; x < map.grid.width(); ++x)
      if (map.is_unknown({x, y})) l.cells.push_back({x, y});
  if (!l.cells.empty()) l.label = "unknown space (in the map file)";
  return l;
}

Figure comparison_figure(const PlannerComparison& runs, const std::vector<std::string>& names,
                         const std::string& title, double robot_radius_m) {
  Figure f;
  f.map = &runs.map.grid;
  f.title = title;
  std::vector<std::string> wanted = names;
  if (wanted.empty())
    for (const PlannerRun& r : runs.rows) wanted.push_back(r.name);
  for (const std::string& n : wanted) {
    const PlannerRun* r = runs.find(n);
    if (!r || !r->found) continue;
    PathLayer l;
    l.points = r->path;
    l.color = color_of(n);
    l.width_px = 2.5;
    // NB: Dijkstra often finds the traditional planner's path; dashed, both show.
    if (n == "dijkstra") {
      l.dashed = true;
      l.width_px = 2.0;
    }
    l.label = label_of(n);
    f.paths.push_back(std::move(l));
  }
  f.markers.push_back(start_marker(runs.map.grid.cell_center(runs.start)));
  f.markers.push_back(goal_marker(runs.map.grid.cell_center(runs.goal)));
  if (robot_radius_m > 0.0) f.heat = no_go_band(runs.map.grid, runs.fields.clearance, robot_radius_m);
  if (CellLayer u = unknown_space_layer(runs.map); !u.cells.empty()) f.cells.push_back(std::move(u));
  f.opt.obstacle_label = "obstacle";
  // NB: the paper's 1-based cell axes for its small grids, metres for real maps.
  if (runs.map.grid.width() > 64 || runs.map.grid.height() > 64) {
    f.opt.axis_units = AxisUnits::metres;
    f.opt.x_label = "x [m]";
    f.opt.y_label = "y [m]";
  } else {
    f.opt.x_label = "x [cell]";
    f.opt.y_label = "y [cell]";
  }
  return f;
}

}  // namespace chargenav
