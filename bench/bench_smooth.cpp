// Benchmarks of the smooth module (docs/smoothing.md "Performance"): the whole
// smooth_segmented_bezier() call (segmentation, fillets, curvature adjustment,
// clearance checks and repairs, dense output) on 500-node paths:
// - Staircase500: a 4-connected staircase of 500 nodes in a free map (every
//   node a right angle: 498 fillets, no curve);
// - Wave500: a 500-node 8-connected path with 45 deg turns only, in a free map:
//   one segment, so ONE Bezier of order 499 (the dynamic-order worst case);
// - ImprovedRandom / TraditionalRandom: the improved / traditional A* path
//   across a seeded 10 % random 420x420 map (about 500 nodes), field
//   precomputed; the repairs (splits) run here.
// - Maze: the improved A* path of the first problem of maze512-1-0's last bucket.
// - RosDepot / RosDepotUpsampled25mm: fine grids (docs/smoothing.md "Fine grids"):
//   the longest of 40 seeded grid paths on the ROS map depot.yaml (0.05 m)
//   and on its 2x upsampled copy (0.025 m), planned in the configuration space of
//   R = 0.3 m (cells closer than R to an obstacle or the edge blocked; traditional
//   A*, need_both, octile), smoothed with R = 0.3 m and the edge blocked.
// - RosDepotTour: a ~100 m patrol on depot.yaml (0.05 m, ~2000 nodes): the grid
//   paths between the free cells (>= 0.5 m clearance) nearest to the four map
//   corners, in order and back to the first, concatenated.
// Counters: nodes (input), pieces, curves, max_order, repair_rounds, status (0 = ok).
//
//   build-smooth/bench/bench_smooth --benchmark_min_time=1
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "chargenav/grid/fields.hpp"
#include "chargenav/grid/map_io.hpp"
#include "chargenav/search/movingai_scen.hpp"
#include "chargenav/grid/random_map.hpp"
#include "chargenav/search/config_space.hpp"
#include "chargenav/search/planner.hpp"
#include "chargenav/smooth/smoother.hpp"

using namespace chargenav;

namespace {

struct Case {
  GridMap map;
  DistanceField field;
  std::vector<Vec2> path;
};

std::vector<Vec2> path_from_moves(Vec2 start, const std::vector<int>& codes) {
  std::vector<Vec2> p{start};
  for (int c : codes) {
    const double a = c * std::numbers::pi / 4.0;
    p.push_back(p.back() + Vec2{std::round(std::cos(a)), std::round(std::sin(a))});
  }
  return p;
}

const Case& staircase() {
  static const Case c = [] {
    Case k{GridMap(260, 260), {}, {}};
    std::vector<int> codes;
    for (int i = 0; i < 499; ++i) codes.push_back(i % 2 ? 2 : 0);
    k.path = path_from_moves({0.5, 0.5}, codes);
    k.field = DistanceField::compute(k.map);
    return k;
  }();
  return c;
}

const Case& wave() {
  static const Case c = [] {
    Case k{GridMap(520, 120), {}, {}};
    // E E NE NE E E SE SE ... : turns of 45 deg only, never a right angle.
    std::vector<int> codes;
    const int pattern[8] = {0, 0, 1, 1, 0, 0, 7, 7};
    for (int i = 0; i < 499; ++i) codes.push_back(pattern[i % 8]);
    k.path = path_from_moves({0.5, 60.5}, codes);
    k.field = DistanceField::compute(k.map);
    return k;
  }();
  return c;
}

const Case& random_case(PlannerKind kind) {
  static std::map<int, Case> cache;
  auto it = cache.find(static_cast<int>(kind));
  if (it != cache.end()) return it->second;
  Case k;
  k.map = make_random_map({.width = 420, .height = 420, .obstacle_ratio = 0.10, .seed = 42});
  Cell s{2, 2}, g{417, 417};
  k.map.set_blocked(s, false);
  k.map.set_blocked(g, false);
  const PlanResult r = plan_path(k.map, s, g, default_options(kind));
  k.path = r.path;
  k.field = DistanceField::compute(k.map);
  return cache.emplace(static_cast<int>(kind), std::move(k)).first->second;
}

const Case& maze() {
  static const Case c = [] {
    Case k;
    const std::string dir = std::string(CHARGENAV_SHARED_DATA) + "/movingai/";
    k.map = load_movingai_map(dir + "maze512-1-0.map").grid;
    const auto all = load_scenarios(dir + "maze512-1-0.map.scen");
    const ScenProblem* best = &all.front();
    for (const auto& p : all)
      if (p.bucket > best->bucket) best = &p;
    const PlanResult r = plan_path(k.map, best->start, best->goal, default_options(PlannerKind::improved));
    k.path = r.path;
    k.field = DistanceField::compute(k.map);
    return k;
  }();
  return c;
}

GridMap upsample(const GridMap& m, int factor) {
  GridMap out(m.width() * factor, m.height() * factor, m.resolution() / factor, m.origin());
  for (int y = 0; y < out.height(); ++y)
    for (int x = 0; x < out.width(); ++x)
      if (m.blocked({x / factor, y / factor})) out.set_blocked({x, y});
  return out;
}

SmoothOptions ros_options() {
  SmoothOptions o;
  o.robot_radius_m = 0.3;
  o.outside = OutsideMap::blocked;
  return o;
}

/// The configuration space of R = 0.3 m (and the map edge) of k.map.
GridMap ros_cspace(const Case& k) { return ConfigurationSpace::build(k.map, k.field, 0.3).grid(); }

/// The MovingAI rule (traditional, octile, no corner cutting).
SearchOptions ros_search() { return movingai_options(); }

const Case& ros_depot(int factor) {
  static std::map<int, Case> cache;
  auto it = cache.find(factor);
  if (it != cache.end()) return it->second;
  Case k;
  k.map = load_ros_map(std::string(CHARGENAV_SHARED_DATA) + "/ros/depot.yaml").grid;
  if (factor > 1) k.map = upsample(k.map, factor);
  k.field = DistanceField::compute(k.map);
  const GridMap cs = ros_cspace(k);
  Planner planner(cs, ros_search());
  Rng rng(7);
  for (int i = 0; i < 40; ++i) {
    const auto pr = pick_connected_pair(cs, rng, cs.width() / 2);
    if (!pr || k.field.clearance(pr->first) < 0.5 || k.field.clearance(pr->second) < 0.5) continue;
    const PlanResult pl = planner.plan(pr->first, pr->second);
    if (pl.found && pl.path.size() > k.path.size()) k.path = pl.path;
  }
  return cache.emplace(factor, std::move(k)).first->second;
}

const Case& ros_depot_tour() {
  static const Case c = [] {
    Case k;
    k.map = load_ros_map(std::string(CHARGENAV_SHARED_DATA) + "/ros/depot.yaml").grid;
    k.field = DistanceField::compute(k.map);
    const GridMap cs = ros_cspace(k);
    Planner planner(cs, ros_search());
    std::vector<Cell> wp;
    for (Cell corner : {Cell{0, 0}, Cell{cs.width() - 1, 0}, Cell{cs.width() - 1, cs.height() - 1}, Cell{0, cs.height() - 1}}) {
      Cell best{-1, -1};
      long best_d = -1;
      for (int y = 0; y < cs.height(); ++y)
        for (int x = 0; x < cs.width(); ++x) {
          if (cs.blocked({x, y}) || k.field.clearance({x, y}) < 0.5) continue;
          const long d = static_cast<long>(x - corner.x) * (x - corner.x) + static_cast<long>(y - corner.y) * (y - corner.y);
          if (best_d < 0 || d < best_d) best_d = d, best = {x, y};
        }
      wp.push_back(best);
    }
    wp.push_back(wp.front());
    for (std::size_t i = 0; i + 1 < wp.size(); ++i) {
      const PlanResult pl = planner.plan(wp[i], wp[i + 1]);
      if (!pl.found) return Case{};
      k.path.insert(k.path.end(), pl.path.begin() + (k.path.empty() ? 0 : 1), pl.path.end());
    }
    return k;
  }();
  return c;
}

void run(benchmark::State& state, const Case& c, const SmoothOptions& opt = {}) {
  if (c.path.size() < 2) {
    state.SkipWithError("no path");
    return;
  }
  SmoothResult r;
  for (auto _ : state) {
    r = smooth_segmented_bezier(c.map, c.field, c.path, opt);
    benchmark::DoNotOptimize(r.path.data());
  }
  state.counters["nodes"] = static_cast<double>(c.path.size());
  state.counters["pieces"] = static_cast<double>(r.pieces.size());
  state.counters["curves"] = r.curve_count;
  state.counters["max_order"] = r.max_order;
  state.counters["repair_rounds"] = r.repair_rounds;
  state.counters["status"] = static_cast<double>(r.status);
  state.counters["len_ratio"] = r.length_m / r.input_length_m;
  state.counters["length_m"] = r.input_length_m;
  state.counters["polygon"] = static_cast<double>(r.polygon.size());
}

void BM_Staircase500(benchmark::State& s) { run(s, staircase()); }
void BM_Wave500(benchmark::State& s) { run(s, wave()); }
void BM_ImprovedRandom420(benchmark::State& s) { run(s, random_case(PlannerKind::improved)); }
void BM_TraditionalRandom420(benchmark::State& s) { run(s, random_case(PlannerKind::traditional)); }
void BM_ImprovedMaze512(benchmark::State& s) { run(s, maze()); }
void BM_RosDepot(benchmark::State& s) { run(s, ros_depot(1), ros_options()); }
void BM_RosDepotUpsampled25mm(benchmark::State& s) { run(s, ros_depot(2), ros_options()); }
void BM_RosDepotTour(benchmark::State& s) { run(s, ros_depot_tour(), ros_options()); }

}  // namespace

BENCHMARK(BM_Staircase500)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Wave500)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ImprovedRandom420)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TraditionalRandom420)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ImprovedMaze512)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RosDepot)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RosDepotUpsampled25mm)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RosDepotTour)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
