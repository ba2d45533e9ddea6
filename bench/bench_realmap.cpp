// Planning and driving on a real-size facility map (docs/performance.md, "Real maps"):
// the generated 100 x 60 m parking facility at 0.05 m (2.4 M cells,
// data/scenarios/facility/res_0.05), the parking robot (0.6 x 0.5 m, planned for its
// 0.39 m circumscribed disc), the scenario's start and goal (~100 m of path).
//
//   build/bench/bench_realmap
//
// - BM_PlanProcess: one `chargenav plan ... --smooth bezier --json` process, wall time
//   (load + fields + search + Bezier + JSON), target <= 0.3 s.
// - BM_LoadFieldsSearchSmooth: the same work in-process.
// - BM_Fields: distance field + Ob + E (the improved planner's MapFields), wall time
//   (the distance field runs on a second thread); BM_FieldsOneCore: the same on one core.
// - BM_SearchSmooth: one query with the fields computed once, target <= 50 ms.
// - BM_Episode: the facility scenario, improved preset; realtime_x target >= 50.
// - BM_Replan: a re-plan after a sensed obstacle, as FusedController does it (issue 24:
//   <= 60 ms including smoothing): a 1 x 1 m pallet appears on the path 10 m ahead of the
//   robot; the timed work is KnownMap::add_obstacles (the field updated locally) and
//   plan_global through the controller's kept PlanPipeline (fallback ladder,
//   configuration space, improved A*, Bezier smoothing, key points); /smooth:0 the
//   same without the smoothing, to show its share. Counters: sense_ms (add_obstacles
//   and the field), plan_ms (plan_global), search_ms (the A* of the ladder).
// - BM_ReplanCycle/mode: the control cycle that triggers that re-plan, through a
//   FusedController, under ReplanOptions::mode sync, next_cycle and background.
// No number here is asserted anywhere.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "chargenav/fusion/fused_controller.hpp"
#include "chargenav/fusion/fusion.hpp"
#include "chargenav/fusion/sensing.hpp"
#include "chargenav/grid/map_io.hpp"
#include "chargenav/pipeline/plan_pipeline.hpp"
#include "chargenav/search/planner.hpp"
#include "chargenav/sim/episode.hpp"
#include "chargenav/sim/scenario.hpp"
#include "chargenav/smooth/smoother.hpp"

namespace {

using namespace chargenav;

const std::string kDir = std::string(CHARGENAV_SOURCE_DIR) + "/data/scenarios/facility/res_0.05/";
constexpr double kRadius = 0.39;  // hypot(0.6, 0.5) / 2, rounded down to the cm

Scenario scenario() {
  ScenarioLoadOptions o;
  o.shared_data_dir = CHARGENAV_SHARED_DATA;
  return load_scenario(kDir + "facility_scenario.yaml", o);
}

SearchOptions options() {
  SearchOptions o = default_options(PlannerKind::improved);
  o.robot_radius_m = kRadius;
  return o;
}

SmoothOptions smooth_options() {
  SmoothOptions s;
  s.robot_radius_m = kRadius;
  s.outside = OutsideMap::blocked;
  return s;
}

void BM_PlanProcess(benchmark::State& state) {
  const Scenario sc = scenario();
  const std::string cmd = std::string("'") + CHARGENAV_BINARY_DIR + "/chargenav' plan '" + kDir +
                          "facility.yaml' --start " + std::to_string(sc.task.start.x) + "," + std::to_string(sc.task.start.y) +
                          " --goal " + std::to_string(sc.task.goal.x) + "," + std::to_string(sc.task.goal.y) +
                          " --robot-radius-m " + std::to_string(kRadius) + " --smooth bezier --json > /dev/null";
  for (auto _ : state) {
    if (std::system(cmd.c_str()) != 0) {
      state.SkipWithError(("failed: " + cmd).c_str());
      break;
    }
  }
}

void BM_LoadFieldsSearchSmooth(benchmark::State& state) {
  const Scenario sc = scenario();
  double length = 0.0;
  for (auto _ : state) {
    const LoadedMap m = load_map(kDir + "facility.yaml");
    const MapFields f = MapFields::compute(m.grid, options());
    Planner p(m.grid, options(), &f);
    const PlanResult r = p.plan_world(sc.task.start.position(), sc.task.goal.position());
    const SmoothResult s = smooth_segmented_bezier(m.grid, f.clearance, r.path, smooth_options());
    length = s.length_m;
    benchmark::DoNotOptimize(s);
  }
  state.counters["length_m"] = length;
}

/// MapFields::compute as `plan` calls it: the distance field on a second thread.
void BM_Fields(benchmark::State& state) {
  const LoadedMap m = load_map(kDir + "facility.yaml");
  for (auto _ : state) benchmark::DoNotOptimize(MapFields::compute(m.grid, options()));
  state.counters["cells"] = static_cast<double>(m.grid.cell_count());
}

/// The same work on one core: Ob, E and the improved terms, then the distance field.
void BM_FieldsOneCore(benchmark::State& state) {
  const LoadedMap m = load_map(kDir + "facility.yaml");
  for (auto _ : state) {
    MapFields f = MapFields::compute_for_search(m.grid, options());
    f.clearance = DistanceField::compute(m.grid);
    benchmark::DoNotOptimize(f);
  }
  state.counters["bytes_per_cell"] =
      static_cast<double>(sizeof(double) * 2 + sizeof(std::uint32_t) + sizeof(MapFields::ImprovedTerms));
}

void BM_SearchSmooth(benchmark::State& state) {
  const Scenario sc = scenario();
  const LoadedMap m = load_map(kDir + "facility.yaml");
  const MapFields f = MapFields::compute(m.grid, options());
  Planner p(m.grid, options(), &f);
  double length = 0.0, grid_len = 0.0, exp = 0.0, search = 0.0, smooth = 0.0;
  int n = 0;
  for (auto _ : state) {
    const PlanResult r = p.plan_world(sc.task.start.position(), sc.task.goal.position());
    const SmoothResult s = smooth_segmented_bezier(m.grid, f.clearance, r.path, smooth_options());
    length = s.length_m;
    grid_len = r.length_m;
    exp = static_cast<double>(r.stats.expanded);
    search += r.stats.search_time_s;
    smooth += s.time_s;
    ++n;
    benchmark::DoNotOptimize(s);
  }
  state.counters["length_m"] = length;
  state.counters["grid_length_m"] = grid_len;
  state.counters["expanded"] = exp;
  state.counters["search_ms"] = 1e3 * search / n;
  state.counters["smooth_ms"] = 1e3 * smooth / n;
}

void BM_Episode(benchmark::State& state) {
  const Scenario sc = scenario();
  double sim = 0.0, wall = 0.0, plan = 0.0;
  bool ok = true;
  int n = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const EpisodeResult r = run_episode(sc, sc.options(Preset::improved), sc.seed);
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    sim += r.travel_time_s;
    plan += r.initial_plan_time_s;
    ok = ok && r.success;
    ++n;
  }
  state.counters["sim_s"] = sim / n;
  state.counters["realtime_x"] = sim / wall;
  state.counters["initial_plan_ms"] = 1e3 * plan / n;
  state.counters["success"] = ok ? 1.0 : 0.0;
}

void BM_Replan(benchmark::State& state) {
  const Scenario sc = scenario();
  FusionOptions opt = sc.options(Preset::improved);
  opt.smoothing = state.range(0) != 0;  // /1: as the controller plans; /0: its share without smoothing
  // The field exact below 2 m, as the lidar pipeline keeps it (field_exact_below_m).
  const KnownMap base(sc.world->known, 1, 2.0);
  PlanPipeline pipeline;
  const GlobalPlan first = plan_global(pipeline, base.grid(), base.field(), sc.task.start.position(), sc.task.goal.position(),
                                       sc.robot, opt);
  if (!first.found) {
    state.SkipWithError("no initial plan");
    return;
  }
  // The robot 10 m along the first plan, the pallet 10 m further on.
  auto along = [&](double s) {
    for (std::size_t i = 1; i < first.path.size(); ++i) {
      const double d = distance(first.path[i - 1], first.path[i]);
      if (s <= d) return first.path[i - 1] + (first.path[i] - first.path[i - 1]) * (s / d);
      s -= d;
    }
    return first.path.back();
  };
  const Vec2 robot = along(10.0), pallet = along(20.0);
  std::vector<Cell> cells;
  const GridMap& g = base.grid();
  const Cell lo = g.world_to_cell(pallet - Vec2{0.5, 0.5}), hi = g.world_to_cell(pallet + Vec2{0.5, 0.5});
  for (int y = lo.y; y <= hi.y; ++y)
    for (int x = lo.x; x <= hi.x; ++x) cells.push_back(Cell{x, y});
  double length = 0.0, radius = 0.0, search_s = 0.0, add_s = 0.0, plan_s = 0.0;
  int n = 0;
  bool found = true;
  for (auto _ : state) {
    state.PauseTiming();
    KnownMap map = base;  // NB: a fresh copy each time (not timed): the pallet is new
    // The pipeline as the controller left it: Ob and E of the map before the pallet.
    pipeline.bind(base.grid(), base.field());
    benchmark::DoNotOptimize(pipeline.fields_for(opt.search));
    state.ResumeTiming();
    const auto t0 = std::chrono::steady_clock::now();
    map.add_obstacles(cells);
    const DistanceField& field = map.update_field();
    add_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const GlobalPlan gp = plan_global(pipeline, map.grid(), field, robot, sc.task.goal.position(), sc.robot, opt);
    plan_s += gp.plan_time_s;
    found = found && gp.found;
    search_s += gp.stats.search_time_s;
    ++n;
    length = gp.length_m;
    radius = gp.inflation_m;
    benchmark::DoNotOptimize(gp);
  }
  state.counters["found"] = found ? 1.0 : 0.0;
  state.counters["length_m"] = length;
  state.counters["first_length_m"] = first.length_m;
  state.counters["inflation_m"] = radius;
  state.counters["pallet_cells"] = static_cast<double>(cells.size());
  state.counters["search_ms"] = 1e3 * search_s / std::max(n, 1);
  state.counters["sense_ms"] = 1e3 * add_s / std::max(n, 1);
  state.counters["plan_ms"] = 1e3 * plan_s / std::max(n, 1);
}

/// The median of `v` (sorted in place).
double median(std::vector<double>& v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

/// BM_ReplanCycle/mode: the control cycle that triggers a re-plan, as a robot sees it: a
/// FusedController on the facility (improved, as run_episode builds it) at the pose of
/// BM_Replan, and one step() whose perception reveals BM_Replan's pallet on the path.
/// mode 0 = sync (the step plans), 1 = next_cycle, 2 = background (ReplanOptions::mode:
/// the step hands the plan to the worker thread and returns). The timed work is that one
/// step (manual time); not timed: the controller, its start(), a plain step before, and
/// the steps until the new path is adopted (background: one per control period, slept).
/// Counters: trigger_ms (median of the triggering steps), plain_ms (median of a step
/// without a re-plan), adopt_ms (median of the step that adopts: next_cycle waits there),
/// adopted_after (steps after the trigger until adopted, mean), found.
void BM_ReplanCycle(benchmark::State& state) {
  const Scenario sc = scenario();
  FusionOptions opt = sc.options(Preset::improved);
  opt.replan.mode = static_cast<ReplanMode>(state.range(0));
  const double T = sc.episode.control_period_s;
  const ControllerGoal goal{sc.task.goal, false, sc.episode.goal_tolerance_m};
  const GridMap& known = sc.world->known;
  const GlobalPlan first = plan_global(known, DistanceField::compute(known), sc.task.start.position(),
                                       sc.task.goal.position(), sc.robot, opt);
  if (!first.found) {
    state.SkipWithError("no initial plan");
    return;
  }
  auto along = [&](double s) {  // the point at arc length s of the first plan, and its heading
    for (std::size_t i = 1; i < first.path.size(); ++i) {
      const Vec2 d = first.path[i] - first.path[i - 1];
      if (s <= norm(d)) return Pose2{first.path[i - 1].x + d.x * s / norm(d), first.path[i - 1].y + d.y * s / norm(d),
                                     std::atan2(d.y, d.x)};
      s -= norm(d);
    }
    return Pose2{first.path.back().x, first.path.back().y, 0.0};
  };
  const Pose2 robot = along(10.0), pallet = along(20.0);
  std::vector<Cell> cells;
  const Cell lo = known.world_to_cell(pallet.position() - Vec2{0.5, 0.5});
  const Cell hi = known.world_to_cell(pallet.position() + Vec2{0.5, 0.5});
  for (int y = lo.y; y <= hi.y; ++y)
    for (int x = lo.x; x <= hi.x; ++x) cells.push_back(Cell{x, y});
  using Clock = std::chrono::steady_clock;
  std::vector<double> trigger, plain, adopt;
  double after = 0.0;
  bool found = true;
  for (auto _ : state) {
    FusedController ctl(sc.robot, opt, known, goal, {.control_period_s = T});
    if (!ctl.start(0.0, robot)) {
      state.SkipWithError("start found no plan");
      return;
    }
    double t = T;
    auto t0 = Clock::now();
    (void)ctl.step(t, robot, Twist2{});
    plain.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    t += T;
    t0 = Clock::now();
    ControlStep s = ctl.step(t, robot, Twist2{}, Perception{.obstacle_cells = cells});
    const double dt = std::chrono::duration<double>(Clock::now() - t0).count();
    state.SetIterationTime(dt);
    trigger.push_back(dt);
    int n = 0;
    while (!s.replanned && n < 1000) {
      if (opt.replan.mode == ReplanMode::background) std::this_thread::sleep_for(std::chrono::duration<double>(T));
      t += T;
      ++n;
      t0 = Clock::now();
      s = ctl.step(t, robot, Twist2{});
      if (s.replanned) adopt.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    }
    found = found && s.replan_found;
    after += n;
  }
  state.counters["trigger_ms"] = 1e3 * median(trigger);
  state.counters["plain_ms"] = 1e3 * median(plain);
  state.counters["adopt_ms"] = 1e3 * median(adopt);
  state.counters["adopted_after"] = after / static_cast<double>(std::max<std::size_t>(trigger.size(), 1));
  state.counters["found"] = found ? 1.0 : 0.0;
}

BENCHMARK(BM_ReplanCycle)->ArgName("mode")->Arg(0)->Arg(1)->Arg(2)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(7);
BENCHMARK(BM_Replan)->ArgName("smooth")->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->Iterations(10);
BENCHMARK(BM_PlanProcess)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);
BENCHMARK(BM_LoadFieldsSearchSmooth)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);
BENCHMARK(BM_Fields)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);
BENCHMARK(BM_FieldsOneCore)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_SearchSmooth)->Unit(benchmark::kMillisecond)->Iterations(10);
BENCHMARK(BM_Episode)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
