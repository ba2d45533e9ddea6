/// The seeded sweep (docs/python.md, "Sweeps"; docs/sweep.md): run_sweep with its
/// configuration as keywords; its tables as the CLI's CSV texts, which the package's
/// sweep() (chargenav/__init__.py) turns into lists of dicts.
#include "chargenav/core/error.hpp"
#include "chargenav/experiments/sweep.hpp"
#include "chargenav/experiments/sweep_report.hpp"
#include "options.hpp"

namespace chargenav::python {


void bind_sweep(py::module_& m) {
  m.def(
      "_sweep",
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
        // NB: the tables as the CLI writes them (sweep_report.hpp); the package's sweep()
        // turns each into a list of dicts with typed values.
        py::dict d;
        d["maps_csv"] = sweep_maps_csv(r);
        d["summary_csv"] = sweep_summary_csv(r);
        d["paired_csv"] = sweep_paired_csv(r);
        d["episodes_csv"] = sweep_episodes_csv(r);
        d["episode_summary_csv"] = sweep_episode_summary_csv(r);
        d["warnings"] = py::cast(r.warnings);
        d["threads_used"] = r.threads_used;
        d["wall_time_s"] = r.wall_time_s;
        return d;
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
Returns a Record of lists of dicts, the rows of the CLI's CSV files (docs/sweep.md) with
their columns as keys and typed values (integers, floats; booleans as 0/1; '' for empty):
maps (sweep_maps.csv: one row per planner and map), summary, paired, episodes,
episode_summary; the CSV texts themselves (maps_csv, ...), warnings, threads_used and
wall_time_s. Every value but the timings is the same for any thread count.
)doc");
}

}  // namespace chargenav::python
