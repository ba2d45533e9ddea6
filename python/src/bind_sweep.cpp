/// The seeded sweep (docs/python.md, "Sweeps"; docs/sweep.md): run_sweep with its
/// configuration as keywords, the rows as lists of dicts.
#include "chargenav/core/error.hpp"
#include "chargenav/experiments/sweep.hpp"
#include "chargenav/experiments/sweep_report.hpp"
#include "options.hpp"

namespace chargenav::python {

namespace {

py::dict mean_ci(const MeanCi& c) {
  return py::dict(py::arg("n") = c.n, py::arg("mean") = c.mean, py::arg("stddev") = c.stddev, py::arg("lo") = c.lo,
                  py::arg("hi") = c.hi);
}
py::dict proportion(const ProportionCi& c) {
  return py::dict(py::arg("successes") = c.successes, py::arg("n") = c.n, py::arg("p") = c.p, py::arg("lo") = c.lo,
                  py::arg("hi") = c.hi);
}

py::dict map_row(const SweepMapRow& r) {
  py::dict d;
  d["size"] = r.size;
  d["density"] = r.density;
  d["map_index"] = r.map_index;
  d["map_seed"] = r.map_seed;
  d["attempts"] = r.attempts;
  d["obstacle_ratio"] = r.obstacle_ratio;
  d["start"] = py::make_tuple(r.start.x, r.start.y);
  d["goal"] = py::make_tuple(r.goal.x, r.goal.y);
  d["optimal_length_m"] = r.optimal_length_m;
  d["planner"] = r.planner;
  d["found"] = r.found;
  d["message"] = r.message;
  d["length_m"] = r.length_m;
  d["length_ratio"] = r.length_ratio;
  d["search_time_s"] = r.search_time_s;
  d["expanded"] = r.expanded;
  d["min_clearance_m"] = r.min_clearance_m;
  d["collision_rate"] = r.collision_rate;
  d["collision_free"] = r.collision_free;
  d["turning_points"] = r.turning_points;
  d["max_curvature"] = r.max_curvature;
  d["smoothed"] = r.smoothed;
  d["smooth_status"] = r.smooth_status;
  d["smooth_time_s"] = r.smooth_time_s;
  return d;
}

py::dict summary_row(const SweepSummaryRow& r) {
  py::dict d(py::arg("size") = r.size, py::arg("density") = r.density, py::arg("planner") = r.planner,
             py::arg("maps") = r.maps, py::arg("maps_skipped") = r.maps_skipped);
  d["found"] = proportion(r.found);
  d["collision_free"] = proportion(r.collision_free);
  const std::pair<const char*, const MeanCi*> means[] = {
      {"length_m", &r.length_m},           {"length_ratio", &r.length_ratio},
      {"search_time_s", &r.search_time_s}, {"expanded", &r.expanded},
      {"min_clearance_m", &r.min_clearance_m}, {"collision_rate", &r.collision_rate},
      {"turning_points", &r.turning_points},   {"max_curvature", &r.max_curvature}};
  for (const auto& [k, v] : means) d[k] = mean_ci(*v);
  return d;
}

py::dict paired_row(const SweepPairedRow& r) {
  py::dict d(py::arg("size") = r.size, py::arg("density") = r.density, py::arg("a") = r.a, py::arg("b") = r.b,
             py::arg("n") = r.n);
  d["clearance_ge"] = proportion(r.clearance_ge);
  d["collision_le"] = proportion(r.collision_le);
  d["shorter_or_equal"] = proportion(r.shorter_or_equal);
  const std::pair<const char*, const MeanCi*> means[] = {{"d_min_clearance_m", &r.d_min_clearance_m},
                                                         {"d_collision_rate", &r.d_collision_rate},
                                                         {"d_length_ratio", &r.d_length_ratio},
                                                         {"d_search_time_s", &r.d_search_time_s},
                                                         {"d_expanded", &r.d_expanded}};
  for (const auto& [k, v] : means) d[k] = mean_ci(*v);
  return d;
}

py::dict episode_row(const SweepEpisodeRow& r) {
  py::dict d(py::arg("scenario") = r.scenario, py::arg("preset") = std::string(to_string(r.preset)),
             py::arg("episode") = r.episode, py::arg("seed") = r.seed,
             py::arg("outcome") = std::string(to_string(r.outcome)), py::arg("success") = r.success);
  d["collisions"] = r.collisions;
  d["travel_length_m"] = r.travel_length_m;
  d["travel_time_s"] = r.travel_time_s;
  d["min_clearance_m"] = r.min_clearance_m;
  d["replans"] = r.replans;
  d["wall_time_s"] = r.wall_time_s;
  return d;
}

py::dict episode_summary_row(const SweepEpisodeSummaryRow& r) {
  py::dict d(py::arg("scenario") = r.scenario, py::arg("preset") = std::string(to_string(r.preset)),
             py::arg("n") = r.n, py::arg("success") = proportion(r.success), py::arg("collided") = proportion(r.collided));
  d["collisions"] = mean_ci(r.collisions);
  d["travel_length_m"] = mean_ci(r.travel_length_m);
  d["travel_time_s"] = mean_ci(r.travel_time_s);
  d["min_clearance_m"] = mean_ci(r.min_clearance_m);
  return d;
}

template <class Row, class F>
py::list rows(const std::vector<Row>& v, F&& f) {
  py::list l;
  for (const Row& r : v) l.append(f(r));
  return l;
}

}  // namespace

void bind_sweep(py::module_& m) {
  m.def(
      "sweep",
      [](py::object sizes, py::object densities, std::optional<int> maps_per_cell, std::uint64_t seed,
         py::object planners, py::object scenarios, std::optional<int> episodes_per_scenario, int threads,
         bool quick, py::kwargs kwargs) {
        SweepConfig c = quick ? quick_sweep_config() : SweepConfig{};
        if (!sizes.is_none()) c.sizes = sizes.cast<std::vector<int>>();
        if (!densities.is_none()) c.densities = densities.cast<std::vector<double>>();
        if (maps_per_cell) c.maps_per_cell = *maps_per_cell;
        c.seed = seed;
        if (!planners.is_none()) {
          c.planners.clear();
          for (const auto& n : planners.cast<std::vector<std::string>>()) c.planners.push_back(sweep_planner(n));
        }
        if (!scenarios.is_none()) {
          c.scenarios.clear();
          for (py::handle s : scenarios)
            c.scenarios.push_back(py::isinstance<py::str>(s) ? load_scenario(s.cast<std::string>())
                                                             : s.cast<Scenario>());
        }
        if (episodes_per_scenario) c.episodes_per_scenario = *episodes_per_scenario;
        else if (!quick && !c.scenarios.empty()) c.episodes_per_scenario = 10;
        c.threads = threads;
        Kwargs kw(kwargs, "sweep");
        kw.get("resolution_m", c.resolution_m);
        kw.get("min_pair_share", c.min_pair_share);
        kw.get("max_map_attempts", c.max_map_attempts);
        kw.get("confidence", c.confidence);
        kw.get("timing_repetitions", c.timing_repetitions);
        kw.get("collision_radius_m", c.collision_radius_m);
        if (auto p = kw.opt<std::vector<std::string>>("presets")) {
          c.presets.clear();
          for (const auto& n : *p) c.presets.push_back(parse_preset(n));
        }
        kw.finish();
        SweepResult r;
        {
          py::gil_scoped_release nogil;
          r = run_sweep(c);
        }
        py::dict d;
        d["maps"] = rows(r.maps, map_row);
        d["summary"] = rows(r.summary, summary_row);
        d["paired"] = rows(r.paired, paired_row);
        d["episodes"] = rows(r.episodes, episode_row);
        d["episode_summary"] = rows(r.episode_summary, episode_summary_row);
        d["warnings"] = py::cast(r.warnings);
        d["threads_used"] = r.threads_used;
        d["wall_time_s"] = r.wall_time_s;
        d["maps_csv"] = sweep_maps_csv(r);
        return make_record(d);
      },
      py::arg("sizes") = py::none(), py::arg("densities") = py::none(), py::arg("maps_per_cell") = py::none(),
      py::arg("seed") = SweepConfig{}.seed, py::arg("planners") = py::none(), py::arg("scenarios") = py::none(),
      py::arg("episodes_per_scenario") = py::none(), py::arg("threads") = 0, py::arg("quick") = false,
      R"doc(
sweep(sizes=None, densities=None, maps_per_cell=None, seed=1, planners=None,
      scenarios=None, episodes_per_scenario=None, threads=0, quick=False, **options) -> Record

The seeded sweep of `chargenav sweep` (docs/sweep.md): every planner over many random maps
per (size, density) cell, and the fused presets over seeds of the given scenarios (paths or
Scenario objects), in parallel (threads=0: one per core; the GIL is released). None keeps
the library's defaults (sizes 20, 50, 100; densities 0.1-0.4; 20 maps; quick=True: the
seconds-long CI sweep), episodes_per_scenario 10 when scenarios are given (as the CLI).
planners: names among traditional, improved, bezier, dijkstra, reference8.
Options: resolution_m, min_pair_share, max_map_attempts, confidence, timing_repetitions,
collision_radius_m, presets.
Returns a Record of lists of dicts: maps (one per planner and map), summary, paired,
episodes, episode_summary; warnings, threads_used, wall_time_s and maps_csv (the CLI's
sweep_maps.csv text). Every field but the timings is the same for any thread count.
)doc");
}

}  // namespace chargenav::python
