/// Global planning (docs/python.md, "Planning"): Planner (one map, repeated queries),
/// plan() (what `chargenav plan` does: fields, search, optional Bezier smoothing,
/// metrics), compare() (what `chargenav compare` does) and smooth() on any polyline.
#include <chrono>
#include <ctime>
#include <cmath>
#include <memory>

#include "chargenav/core/error.hpp"
#include "chargenav/experiments/planner_comparison.hpp"
#include "chargenav/grid/map_io.hpp"
#include "chargenav/pipeline/plan_pipeline.hpp"
#include "chargenav/search/planner.hpp"
#include "options.hpp"

namespace chargenav::python {

namespace {

/// chargenav.NoPathError, set up by bind_plan.
PyObject* g_no_path_error = nullptr;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// What a plan query returns (PlanResult, its metrics and smoothing), owned by the
/// Python object so that `path` and `grid_path` are views of these vectors.
struct PyPlanResult {
  PlanResult r;
  std::vector<Vec2> path;  ///< the smoothed path when smoothing ran, else r.path
  Cell start{}, goal{};
  SearchOptions options;
  std::optional<PathMetrics> metrics;
  std::optional<SmoothResult> smoothing;
  std::optional<double> footprint_clearance;
  double fields_time_s = 0.0;
  double clearance_radius = 0.0, collision_radius = 0.0;
};

/// The start or goal cell: the map's mark when None, world metres, or with `cells` column,row.
Cell resolve(const LoadedMap& lm, py::handle p, bool cells, const std::optional<Cell>& mark, const char* what) {
  if (p.is_none()) {
    if (mark) return *mark;
    throw InvalidInput(std::string("no ") + what + " given: pass " + what + "=(x, y) (the map '" + lm.source +
                       "' marks none)");
  }
  const Vec2 v = to_vec2(p, what);
  if (!std::isfinite(v.x) || !std::isfinite(v.y))
    throw InvalidInput(std::string(what) + " (" + fmt(v.x) + ", " + fmt(v.y) + ") is not a finite number (expected x, y" +
                       (cells ? " cell indices)" : " in metres)"));
  Cell c;
  if (cells) {
    if (v.x != std::floor(v.x) || v.y != std::floor(v.y) || std::abs(v.x) > 1e9 || std::abs(v.y) > 1e9)
      throw InvalidInput(std::string(what) + " with cells=True takes whole column,row indices, got (" + fmt(v.x) +
                         ", " + fmt(v.y) + ")");
    c = {static_cast<int>(v.x), static_cast<int>(v.y)};
  } else {
    c = lm.grid.world_to_cell(v);
  }
  if (!lm.grid.in_bounds(c)) {
    const GridMap& g = lm.grid;
    throw InvalidInput(std::string(what) + " (" + fmt(v.x) + ", " + fmt(v.y) + ")" + (cells ? " (cell)" : " (m)") +
                       " is off the map (" + std::to_string(g.width()) + "x" + std::to_string(g.height()) +
                       " cells, x in [" + fmt(g.origin().x) + ", " + fmt(g.origin().x + g.width() * g.resolution()) +
                       "), y in [" + fmt(g.origin().y) + ", " + fmt(g.origin().y + g.height() * g.resolution()) +
                       ") m)");
  }
  // A blocked endpoint: where (world and cell) and what the cell is (occupied, unknown space).
  if (const std::string why = endpoint_cell_problem(lm, c); !why.empty())
    throw InvalidInput(std::string(what) + " " + point_and_cell(cells ? lm.grid.cell_center(c) : v, c) + " " + why);
  return c;
}

/// Raises NoPathError carrying the result (status, message, bottleneck).
[[noreturn]] void raise_no_path(PyPlanResult&& res) {
  const std::string msg = "no path (" + std::string(to_string(res.r.status)) + "): " + res.r.message;
  py::object err = py::reinterpret_borrow<py::object>(g_no_path_error)(msg);
  err.attr("status") = std::string(to_string(res.r.status));
  err.attr("result") = py::cast(std::move(res));
  PyErr_SetObject(g_no_path_error, err.ptr());
  throw py::error_already_set();
}

/// A planner over one map with its fields, for repeated queries (Planner of the library).
struct PyPlanner {
  py::object map_owner;  ///< keeps the GridMap alive (the library's Planner references it)
  const LoadedMap* map = nullptr;
  SearchOptions opt;
  RobotSize size;
  MetricPolicy metrics;
  PlanPipeline pipeline;  ///< plan -> smooth -> measure (pipeline/plan_pipeline.hpp)
  double fields_time_s = 0.0;
  std::mutex busy;
};

std::unique_ptr<PyPlanner> make_planner(py::object map_obj, const std::string& planner, double robot_radius,
                                        py::handle footprint, const std::string& reading,
                                        std::optional<double> cr_radius, double sample_step, Kwargs& kw) {
  auto p = std::make_unique<PyPlanner>();
  p->map_owner = map_obj;
  p->map = &map_obj.cast<const LoadedMap&>();
  p->size = robot_size(robot_radius, footprint);
  p->opt = search_options(parse_planner_kind(planner), reading, p->size.radius, kw);
  p->metrics = metric_policy(p->map->grid, p->size.radius, cr_radius, sample_step);
  {
    py::gil_scoped_release nogil;
    const auto t0 = std::chrono::steady_clock::now();
    p->pipeline.bind_and_prepare(p->map->grid, p->opt);
    p->fields_time_s = seconds_since(t0);
  }
  return p;
}

/// One query of `p` (the GIL released for the search, the smoothing and the metrics).
PyPlanResult run_query(PyPlanner& p, Cell start, Cell goal, const std::optional<SmoothOptions>& smooth,
                       bool with_metrics) {
  PyPlanResult res;
  res.start = start;
  res.goal = goal;
  res.options = p.opt;
  res.fields_time_s = p.fields_time_s;
  res.clearance_radius = p.metrics.clearance_radius_m;
  res.collision_radius = p.metrics.collision_radius(p.map->grid);
  BusyGuard guard(p.busy, "this Planner");
  py::gil_scoped_release nogil;
  PipelineResult out;
  p.pipeline.search(start, goal, p.opt, out.plan);
  // NB: the library's Planner throws for an endpoint too close for the radius.
  if (out.plan.status == PlanStatus::endpoint_rejected) throw InvalidInput(out.plan.message);
  if (!out.plan.found) {
    res.r = std::move(out.plan);
    return res;
  }
  PipelineSteps steps;
  steps.smooth = smooth;
  if (with_metrics) {
    steps.measure = MeasureStep::of(p.metrics, p.map->grid);
    if (p.size.rect) steps.footprint = FootprintStep{*p.size.rect, p.metrics.clearance_options()};
  }
  p.pipeline.complete(out, steps);
  res.r = std::move(out.plan);
  res.smoothing = std::move(out.smoothing);
  res.path = std::move(out.path);
  res.metrics = std::move(out.metrics);
  res.footprint_clearance = out.footprint_min_clearance_m;
  return res;
}

std::optional<SmoothOptions> smoothing_for(const std::string& smooth, py::handle smooth_opts, double radius) {
  if (smooth != "none" && smooth != "bezier") throw InvalidInput("smooth: expected 'none' or 'bezier', got '" + smooth + "'");
  // NB: checked whether or not it is used, so a typo is never silently ignored.
  SmoothOptions o = smooth_options(smooth_opts);
  if (smooth == "none") return std::nullopt;
  return smooth_for_radius(o, radius);
}

py::dict result_dict(const PyPlanResult& res, py::handle self) {
  py::dict d;
  d["found"] = res.r.found;
  d["status"] = std::string(to_string(res.r.status));
  d["message"] = res.r.message;
  d["options"] = options_dict(res.options);
  d["start_cell"] = py::make_tuple(res.start.x, res.start.y);
  d["goal_cell"] = py::make_tuple(res.goal.x, res.goal.y);
  d["expanded"] = res.r.stats.expanded;
  d["generated"] = res.r.stats.generated;
  d["search_time_s"] = res.r.stats.search_time_s;
  d["fields_time_s"] = res.fields_time_s;
  if (res.r.found) {
    if (res.metrics) d.attr("update")(metrics_dict(*res.metrics));
    d["path"] = points_view(res.path, self);
    d["grid_path"] = points_view(res.r.path, self);
    d["cells"] = cells_array(res.r.cells);
    d["cost"] = res.r.cost;
    d["robot_radius_m"] = res.options.robot_radius_m;
    d["grid_min_cell_centre_distance_m"] = num(res.r.path_min_cell_centre_distance_m);
    if (res.smoothing) d["smoothing"] = smooth_dict(*res.smoothing);
    if (res.footprint_clearance) d["footprint_min_clearance_m"] = num(*res.footprint_clearance);
  } else if (res.r.bottleneck.reachable) {
    const Bottleneck& b = res.r.bottleneck;
    d["bottleneck"] = py::dict(py::arg("clearance_m") = b.clearance_m, py::arg("width_m") = b.width_m,
                               py::arg("point") = py::make_tuple(b.point.x, b.point.y));
  }
  return d;
}

constexpr const char* kOptionsDoc = R"doc(
Planner options (keywords, the library's defaults when omitted; the declared options of
docs/cli.md, named as the CLI flags with underscores):
  reading='physical' (default_options) or 'paper' (the literal Eq. 3-8, paper_options);
  heuristic ('manhattan', 'octile', 'euclidean', 'chebyshev', 'zero'), connectivity (4, 8),
  corner_rule ('allow', 'need_both', 'need_one'), heuristic_weight, endpoints ('reject',
  'escape'), max_expansions, timeout_s; improved: w_base1, w_base2, delta_w, w1_min,
  w1_max, w2_min, w2_max, density_radius_m, ob_radius_m, ob_scaling,
  ob_outside_is_obstacle, ob_scale, ob_placement ('heuristic', 'cost'), progress
  ('remaining_ratio', 'one_minus_remaining'); reference8: guideline_weight, guideline.
Robot: robot_radius_m (m) or footprint=(length, width) (planned for its circumscribed disc).
Metrics (as `chargenav plan`): clearance for the planning disc, collisions for cr_radius
(default: the planning disc, else a quarter cell); sample_step (0: resolution / 10).
)doc";

}  // namespace

void bind_plan(py::module_& m) {
  g_no_path_error = PyErr_NewExceptionWithDoc(
      "chargenav.NoPathError",
      "The goal cannot be reached (or the search stopped at max_expansions / timeout_s). `status` is "
      "'no_path', 'max_expansions' or 'timeout'; `result` is the PlanResult (message, bottleneck, expanded).",
      PyExc_RuntimeError, nullptr);
  m.attr("NoPathError") = py::reinterpret_borrow<py::object>(g_no_path_error);

  py::class_<PyPlanResult> pr(m, "PlanResult", R"doc(
One planned path. `path` (the smoothed path when smoothing ran, else the grid path) and
`grid_path` (cell centres) are read-only (N, 2) float64 arrays of world metres, views of
the result's own buffers; `cells` is (N, 2) int32. `metrics` has the keys `chargenav plan
--json` prints; to_dict() gives that whole object.
)doc");
  pr.def_property_readonly("found", [](const PyPlanResult& r) { return r.r.found; });
  pr.def_property_readonly("status", [](const PyPlanResult& r) { return std::string(to_string(r.r.status)); });
  pr.def_property_readonly("message", [](const PyPlanResult& r) { return r.r.message; });
  pr.def_property_readonly("path", [](py::object self) { return points_view(self.cast<const PyPlanResult&>().path, self); });
  pr.def_property_readonly("grid_path",
                           [](py::object self) { return points_view(self.cast<const PyPlanResult&>().r.path, self); });
  pr.def_property_readonly("cells", [](const PyPlanResult& r) { return cells_array(r.r.cells); });
  pr.def_property_readonly("start_cell", [](const PyPlanResult& r) { return py::make_tuple(r.start.x, r.start.y); });
  pr.def_property_readonly("goal_cell", [](const PyPlanResult& r) { return py::make_tuple(r.goal.x, r.goal.y); });
  pr.def_property_readonly("cost", [](const PyPlanResult& r) { return r.r.cost; });
  pr.def_property_readonly("length_m", [](const PyPlanResult& r) { return r.metrics ? r.metrics->length_m : r.r.length_m; },
                           "Length of `path` (m).");
  pr.def_property_readonly("grid_length_m", [](const PyPlanResult& r) { return r.r.length_m; });
  pr.def_property_readonly("expanded", [](const PyPlanResult& r) { return r.r.stats.expanded; });
  pr.def_property_readonly("generated", [](const PyPlanResult& r) { return r.r.stats.generated; });
  pr.def_property_readonly("search_time_s", [](const PyPlanResult& r) { return r.r.stats.search_time_s; });
  pr.def_property_readonly("fields_time_s", [](const PyPlanResult& r) { return r.fields_time_s; });
  pr.def_property_readonly("metrics", [](const PyPlanResult& r) -> py::object {
    if (!r.metrics) return py::none();
    py::dict d = metrics_dict(*r.metrics);
    // NB: the same keys as to_dict() and `plan --json` (the rectangle's clearance with a footprint).
    if (r.footprint_clearance) d["footprint_min_clearance_m"] = num(*r.footprint_clearance);
    return d;
  });
  pr.def_property_readonly("smoothing", [](const PyPlanResult& r) -> py::object {
    if (!r.smoothing) return py::none();
    return smooth_dict(*r.smoothing);
  });
  pr.def_property_readonly("min_clearance_m", [](const PyPlanResult& r) -> py::object {
    return r.metrics ? num(r.metrics->min_clearance_m) : py::none();
  });
  pr.def_property_readonly("collision_rate", [](const PyPlanResult& r) -> py::object {
    return r.metrics ? py::object(py::float_(r.metrics->collision_rate)) : py::none();
  });
  pr.def_property_readonly("bottleneck", [](const PyPlanResult& r) -> py::object {
    if (!r.r.bottleneck.reachable) return py::none();
    const Bottleneck& b = r.r.bottleneck;
    return py::dict(py::arg("clearance_m") = b.clearance_m, py::arg("width_m") = b.width_m,
                    py::arg("point") = py::make_tuple(b.point.x, b.point.y));
  });
  pr.def_property_readonly("options", [](const PyPlanResult& r) { return options_dict(r.options); });
  pr.def("to_dict", [](py::object self) { return result_dict(self.cast<const PyPlanResult&>(), self); },
         "The keys of `chargenav plan --json` (without the map and metric settings).");
  pr.def("__repr__", [](const PyPlanResult& r) {
    if (!r.r.found) return "PlanResult(found=False, status='" + std::string(to_string(r.r.status)) + "')";
    return "PlanResult(" + std::string(to_string(r.options.planner)) + ", " + std::to_string(r.path.size()) +
           " points, length " + fmt(r.metrics ? r.metrics->length_m : r.r.length_m) + " m, " +
           std::to_string(r.r.stats.expanded) + " expanded" + (r.smoothing ? ", smoothed" : "") + ")";
  });

  py::class_<PyPlanner> pl(m, "Planner", (std::string(R"doc(
A planner bound to one map: computes the fields once (the clearance, and Ob and E for the
improved planner), then answers queries without reallocating (the library's Planner).
Not thread-safe: use one Planner per thread over a shared GridMap (a second thread calling
the same Planner while it runs gets RuntimeError).

Planner(map, planner='improved', robot_radius_m=0.0, *, footprint=None, reading='physical',
        cr_radius=None, sample_step=0.0, **options)
)doc") + kOptionsDoc).c_str());
  pl.def(py::init([](py::object map, const std::string& planner, double robot_radius, py::object footprint,
                     const std::string& reading, std::optional<double> cr_radius, double sample_step,
                     py::kwargs kwargs) {
           Kwargs kw(kwargs, "Planner");
           auto p = make_planner(map, planner, robot_radius, footprint, reading, cr_radius, sample_step, kw);
           kw.finish();
           return p;
         }),
         py::arg("map"), py::arg("planner") = "improved", py::arg("robot_radius_m") = 0.0, py::kw_only(),
         py::arg("footprint") = py::none(), py::arg("reading") = "physical", py::arg("cr_radius") = py::none(),
         py::arg("sample_step") = 0.0);
  pl.def(
      "plan",
      [](PyPlanner& p, py::object start, py::object goal, bool cells, const std::string& smooth,
         py::object smooth_opts, bool metrics, bool check) {
        const Cell s = resolve(*p.map, start, cells, p.map->start, "start");
        const Cell g = resolve(*p.map, goal, cells, p.map->goal, "goal");
        const auto sm = smoothing_for(smooth, smooth_opts, p.size.radius);
        PyPlanResult res = run_query(p, s, g, sm, metrics);
        if (check && !res.r.found) raise_no_path(std::move(res));
        return res;
      },
      py::arg("start") = py::none(), py::arg("goal") = py::none(), py::kw_only(), py::arg("cells") = false,
      py::arg("smooth") = "none", py::arg("smooth_options") = py::none(), py::arg("metrics") = true,
      py::arg("check") = true,
      R"doc(
Plans from start to goal: world (x, y) metres, or with cells=True (column, row); None: the
map's S / G marks. smooth='bezier' smooths the grid path (smooth_options: a dict of
SmoothOptions fields). metrics=False skips measuring the path. Raises NoPathError when
nothing is found (check=False returns the PlanResult with found=False instead), ValueError
for a start or goal off the map or blocked. The GIL is released while it runs.
)doc");
  pl.def_property_readonly("options", [](const PyPlanner& p) { return options_dict(p.opt); });
  pl.def_property_readonly("map", [](const PyPlanner& p) { return p.map_owner; });
  pl.def_property_readonly("fields_time_s", [](const PyPlanner& p) { return p.fields_time_s; });
  pl.def("__repr__", [](const PyPlanner& p) {
    return "Planner(" + std::string(to_string(p.opt.planner)) + ", robot_radius_m=" + fmt(p.opt.robot_radius_m) +
           ", map " + std::to_string(p.map->grid.width()) + "x" + std::to_string(p.map->grid.height()) + ")";
  });
  // For bench/python_plan.py: `reps` searches of the plan pipeline timed in C++
  // (steady_clock around each call), the reference a Python call is compared with.
  pl.def(
      "_time_cpp_plan",
      [](PyPlanner& p, std::pair<int, int> start, std::pair<int, int> goal, int reps, bool cpu) {
        // NB: cpu: this thread's CPU time (CLOCK_THREAD_CPUTIME_ID; Python's time.thread_time),
        // which a loaded machine's preemptions do not inflate; else the steady clock.
        const auto now = [cpu] {
          timespec ts{};
          clock_gettime(cpu ? CLOCK_THREAD_CPUTIME_ID : CLOCK_MONOTONIC, &ts);
          return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
        };
        std::vector<double> times;
        BusyGuard guard(p.busy, "this Planner");
        py::gil_scoped_release nogil;
        for (int i = 0; i < reps; ++i) {
          const double t0 = now();
          PlanResult r;  // NB: a fresh result per call, as a Python call gets
          p.pipeline.search(Cell{start.first, start.second}, Cell{goal.first, goal.second}, p.opt, r);
          times.push_back(now() - t0);
          if (!r.found) throw InvalidInput("_time_cpp_plan: no path");
        }
        return times;
      },
      py::arg("start"), py::arg("goal"), py::arg("reps") = 1, py::arg("cpu") = false);

  m.def(
      "plan",
      [](py::object map, py::object start, py::object goal, const std::string& planner, double robot_radius,
         const std::string& smooth, bool cells, py::object footprint, const std::string& reading,
         std::optional<double> cr_radius, double sample_step, py::object smooth_opts, bool check, py::kwargs kwargs) {
        Kwargs kw(kwargs, "plan");
        const auto& lm = map.cast<const LoadedMap&>();
        // NB: the endpoints are checked before the fields are computed (the CLI's order).
        const Cell s = resolve(lm, start, cells, lm.start, "start");
        const Cell g = resolve(lm, goal, cells, lm.goal, "goal");
        auto p = make_planner(map, planner, robot_radius, footprint, reading, cr_radius, sample_step, kw);
        kw.finish();
        const auto sm = smoothing_for(smooth, smooth_opts, p->size.radius);
        PyPlanResult res = run_query(*p, s, g, sm, true);
        if (check && !res.r.found) raise_no_path(std::move(res));
        return res;
      },
      py::arg("map"), py::arg("start") = py::none(), py::arg("goal") = py::none(), py::arg("planner") = "improved",
      py::arg("robot_radius_m") = 0.0, py::arg("smooth") = "none", py::kw_only(), py::arg("cells") = false,
      py::arg("footprint") = py::none(), py::arg("reading") = "physical", py::arg("cr_radius") = py::none(),
      py::arg("sample_step") = 0.0, py::arg("smooth_options") = py::none(), py::arg("check") = true,
      (std::string(R"doc(
plan(map, start=None, goal=None, planner='improved', robot_radius_m=0.0, smooth='none', **options)

What `chargenav plan` does: the fields, the search, the Bezier smoothing when
smooth='bezier', and the path's metrics, in one call (the GIL released throughout).
start, goal: world (x, y) metres (cells=True: column, row), None: the map's marks.
planner: 'traditional', 'improved', 'dijkstra', 'reference8', 'jps'.
Returns a PlanResult; raises NoPathError (check=False: returns found=False), ValueError
for bad options or endpoints (the library's message, naming the field).
)doc") + kOptionsDoc).c_str());

  m.def(
      "compare",
      [](py::object map, py::object start, py::object goal, double robot_radius, bool cells, py::object smooth_opts,
         const std::string& reading, std::optional<double> cr_radius, double sample_step, py::kwargs kwargs) {
        Kwargs kw(kwargs, "compare");
        const auto& lm = map.cast<const LoadedMap&>();
        const Cell s = resolve(lm, start, cells, lm.start, "start");
        const Cell g = resolve(lm, goal, cells, lm.goal, "goal");
        // NB: the library's comparison (`chargenav compare`): the same planners, shared
        // fields, one metric policy and the Bezier row of the improved path.
        ComparisonOptions o;
        for (const PlannerKind kind : kComparedPlanners) o.planners.push_back(search_options(kind, reading, robot_radius, kw));
        kw.finish();
        o.metrics = metric_policy(lm.grid, robot_radius, cr_radius, sample_step);
        o.smooth = smooth_for_radius(smooth_options(smooth_opts), robot_radius);
        PlannerComparison runs;
        {
          py::gil_scoped_release nogil;
          runs = run_planner_comparison(lm, o, s, g);
        }
        py::list rows;
        for (PlannerRun& r : runs.rows) {
          py::dict d;
          d["planner"] = r.name;
          d["found"] = r.found;
          if (r.found) {
            d.attr("update")(metrics_dict(r.metrics));
            d["path"] = points_array(std::move(r.path));
            d["search_time_s"] = r.time_s;
            d["expanded"] = r.expanded;
            if (r.smooth) d["smoothing"] = smooth_dict(*r.smooth);
          } else {
            d["message"] = r.message;
          }
          rows.append(make_record(d));
        }
        return rows;
      },
      py::arg("map"), py::arg("start") = py::none(), py::arg("goal") = py::none(), py::arg("robot_radius_m") = 0.0,
      py::kw_only(), py::arg("cells") = false, py::arg("smooth_options") = py::none(), py::arg("reading") = "physical",
      py::arg("cr_radius") = py::none(), py::arg("sample_step") = 0.0,
      (std::string(R"doc(
compare(map, start=None, goal=None, robot_radius_m=0.0, *, cells=False, smooth_options=None, **options)

What `chargenav compare` does (the library's run_planner_comparison): every planner
(reference8, traditional, improved, dijkstra) on one map with shared fields, and the Bezier
smoothing of the improved path, between start and goal (None: the map's S and G marks).
Returns a list of Records with the keys of `compare --json`'s rows: planner, found,
message or the metrics, path ((N, 2) array), search_time_s (bezier: the improved search
plus the smoothing), expanded (bezier: 0), smoothing. The GIL is released while it runs.
)doc") + kOptionsDoc).c_str());

  m.def(
      "smooth",
      [](const LoadedMap& lm, py::object path, py::object field, py::kwargs kwargs) {
        const std::vector<Vec2> pts = to_points(path, "path");
        const SmoothOptions o = smooth_options(kwargs);
        std::optional<DistanceField> own;
        const DistanceField* f = nullptr;
        if (field.is_none()) {
          py::gil_scoped_release nogil;
          own = DistanceField::compute(lm.grid);
          f = &*own;
        } else {
          f = &field.cast<const DistanceField&>();
        }
        SmoothResult r;
        {
          py::gil_scoped_release nogil;
          r = smooth_segmented_bezier(lm.grid, *f, pts, o);
        }
        py::dict d = smooth_dict(r);
        d["path"] = points_array(std::move(r.path));
        d["polygon"] = points_array(std::move(r.polygon));
        d["pieces"] = r.pieces.size();
        return make_record(d);
      },
      py::arg("map"), py::arg("path"), py::arg("field") = py::none(),
      R"doc(
smooth(map, path, field=None, **options) -> dict

The segmented dynamic-order Bezier smoother (docs/smoothing.md) on any polyline `path`
((N, 2) world metres, e.g. a PlanResult's grid_path). field: the map's DistanceField
(computed when None). Keyword options: the SmoothOptions fields (min_turning_radius_m,
robot_radius_m, sample_step_m, max_order, right_angle_tol_deg, ...), the library's
defaults when omitted. Returns the status, message, the smoothed `path` ((M, 2) float64),
the `polygon` worked on, lengths, max_curvature, min_clearance_m, curves and max_order (a Record).
)doc");
}

}  // namespace chargenav::python
