// Benchmarks of the per-map fields (grid/fields.hpp) and the exact clearance
// queries (grid/clearance.hpp) on random 30 % maps of 256, 1024 and 4096 cells a
// side. Figures and the command that produced them: docs/fields.md.
//
// Counters: cells = W*H; cells_per_s = throughput (per CPU second); MB_out = the field's own storage; MB_peak_rss = the
// process's peak resident set so far (run one size per process for a clean
// per-size figure, e.g. --benchmark_filter='/4096').
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <algorithm>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "chargenav/core/random.hpp"
#include "chargenav/grid/clearance.hpp"
#include "chargenav/grid/fields.hpp"
#include "chargenav/grid/grid_map.hpp"
#include "chargenav/grid/map_io.hpp"

using namespace chargenav;

namespace {

constexpr double kRatio = 0.3;
constexpr double kRes = 1.0;  // the paper's 1 m cells

/// A seeded random map: every cell an obstacle with probability kRatio. Cached
/// per size so the generation is not timed.
const GridMap& random_map(int n) {
  static std::map<int, GridMap> cache;
  auto it = cache.find(n);
  if (it != cache.end()) return it->second;
  GridMap m(n, n, kRes);
  Rng rng(static_cast<std::uint64_t>(n) * 7919u + 1u);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
      if (rng.bernoulli(kRatio)) m.set_blocked({x, y});
  return cache.emplace(n, std::move(m)).first->second;
}

double peak_rss_mb() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_maxrss) / 1024.0;  // Linux: KiB
}

void set_counters(benchmark::State& state, const GridMap& m, std::size_t out_bytes) {
  state.counters["cells"] = static_cast<double>(m.cell_count());
  state.counters["MB_out"] = static_cast<double>(out_bytes) / (1024.0 * 1024.0);
  state.counters["MB_peak_rss"] = peak_rss_mb();
  state.counters["cells_per_s"] =
      benchmark::Counter(static_cast<double>(m.cell_count()), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_DistanceField(benchmark::State& state) {
  const GridMap& m = random_map(static_cast<int>(state.range(0)));
  std::size_t bytes = 0;
  for (auto _ : state) {
    DistanceField f = DistanceField::compute(m);
    bytes = f.values().size() * sizeof(double);
    benchmark::DoNotOptimize(f.values().data());
  }
  set_counters(state, m, bytes);
}

/// range(1): truncation radius in cells (0 = exact Eq. 3); range(2): FieldMethod.
void BM_ObstacleInfluence(benchmark::State& state) {
  const GridMap& m = random_map(static_cast<int>(state.range(0)));
  ObstacleInfluenceOptions opt;
  opt.truncation_radius_m = static_cast<double>(state.range(1)) * kRes;
  opt.method = static_cast<FieldMethod>(state.range(2));
  std::size_t bytes = 0;
  for (auto _ : state) {
    ObstacleInfluence f = ObstacleInfluence::compute(m, opt);
    bytes = f.values().size() * sizeof(double);
    benchmark::DoNotOptimize(f.values().data());
  }
  set_counters(state, m, bytes);
}

/// range(1): radius r of Eq. 7 in cells; range(2): FieldMethod.
void BM_ObstacleDensity(benchmark::State& state) {
  const GridMap& m = random_map(static_cast<int>(state.range(0)));
  const double r = static_cast<double>(state.range(1)) * kRes;
  const auto method = static_cast<FieldMethod>(state.range(2));
  std::size_t bytes = 0;
  for (auto _ : state) {
    ObstacleDensity f = ObstacleDensity::compute(m, r, method);
    bytes = f.counts().size() * sizeof(std::uint32_t);
    benchmark::DoNotOptimize(f.counts().data());
  }
  set_counters(state, m, bytes);
}

/// Uniform random points over the map (query throughput, items/s).
void BM_ClearancePoint(benchmark::State& state) {
  const GridMap& m = random_map(static_cast<int>(state.range(0)));
  static std::map<int, DistanceField> fields;
  const DistanceField& f = fields.try_emplace(static_cast<int>(state.range(0)), DistanceField::compute(m)).first->second;
  const ClearanceQuery q(m, f, OutsideMap::blocked);
  Rng rng(5);
  std::vector<Vec2> pts(4096);
  const double size = m.width() * kRes;
  for (auto& p : pts) p = {rng.uniform(0.0, size), rng.uniform(0.0, size)};
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(q.point(pts[i]));
    i = (i + 1) & 4095u;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

/// Random segments of length up to range(1) cells (a path's polyline pieces).
void BM_ClearanceSegment(benchmark::State& state) {
  const GridMap& m = random_map(static_cast<int>(state.range(0)));
  static std::map<int, DistanceField> fields;
  const DistanceField& f = fields.try_emplace(static_cast<int>(state.range(0)), DistanceField::compute(m)).first->second;
  const ClearanceQuery q(m, f, OutsideMap::blocked);
  Rng rng(6);
  std::vector<std::pair<Vec2, Vec2>> segs(4096);
  const double size = m.width() * kRes;
  const double len = static_cast<double>(state.range(1)) * kRes;
  for (auto& s : segs) {
    s.first = {rng.uniform(0.0, size), rng.uniform(0.0, size)};
    s.second = s.first + Vec2{rng.uniform(-len, len), rng.uniform(-len, len)};
  }
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(q.segment(segs[i].first, segs[i].second));
    i = (i + 1) & 4095u;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

/// The same on an almost empty map (1 % obstacles): clearances are large, so the
/// annulus search does real work.
void BM_ClearancePointSparse(benchmark::State& state) {
  static GridMap m = [] {
    GridMap g(1024, 1024, 0.1);
    Rng rng(11);
    for (int y = 0; y < 1024; ++y)
      for (int x = 0; x < 1024; ++x)
        if (rng.bernoulli(0.01)) g.set_blocked({x, y});
    return g;
  }();
  static const DistanceField f = DistanceField::compute(m);
  const ClearanceQuery q(m, f);
  Rng rng(7);
  std::vector<Vec2> pts(4096);
  for (auto& p : pts) p = {rng.uniform(0.0, 102.4), rng.uniform(0.0, 102.4)};
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(q.point(pts[i]));
    i = (i + 1) & 4095u;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

// --- Fields at scale: a synthetic warehouse, 1000 x 1700 cells at 0.03 m (1.7 M cells) ---

constexpr double kWarehouseRes = 0.03;

/// 30 x 51 m: a 2-cell outer wall, three halls split by 1-cell walls with 1-pixel
/// gaps and 1.2 m doors, racks 0.6 m x 9 m with 1.8 m aisles, seeded pallets.
const GridMap& warehouse_map() {
  static const GridMap m = [] {
    const int w = 1000;
    const int h = 1700;
    GridMap g(w, h, kWarehouseRes);
    auto box = [&](int x0, int y0, int x1, int y1) {
      for (int y = std::max(0, y0); y < std::min(h, y1); ++y)
        for (int x = std::max(0, x0); x < std::min(w, x1); ++x) g.set_blocked({x, y});
    };
    box(0, 0, w, 2);
    box(0, h - 2, w, h);
    box(0, 0, 2, h);
    box(w - 2, 0, w, h);
    for (int wy : {560, 1130}) {  // hall walls, 1 cell thick
      box(0, wy, w, wy + 1);
      for (int x = 37; x < w; x += 61) g.set_blocked({x, wy}, false);  // 1-pixel gaps
      box(470, wy, 510, wy + 1);
      for (int x = 470; x < 510; ++x) g.set_blocked({x, wy}, false);  // 1.2 m door
    }
    for (int hall = 0; hall < 3; ++hall) {
      const int y0 = 40 + hall * 570;
      for (int x = 60; x + 20 < w - 60; x += 80) box(x, y0, x + 20, y0 + 300);  // racks
      for (int x = 60; x + 20 < w - 60; x += 80) box(x, y0 + 360, x + 20, y0 + 480);
    }
    Rng rng(2025);
    for (int i = 0; i < 400; ++i) {  // pallets 0.3..0.9 m
      const int x = static_cast<int>(rng.uniform_int(2, w - 40));
      const int y = static_cast<int>(rng.uniform_int(2, h - 40));
      const int sx = static_cast<int>(rng.uniform_int(10, 30));
      const int sy = static_cast<int>(rng.uniform_int(10, 30));
      box(x, y, x + sx, y + sy);
    }
    return g;
  }();
  return m;
}

ObstacleInfluenceOptions warehouse_ob() {
  ObstacleInfluenceOptions o;
  o.truncation_radius_m = 1.0;
  o.scaling = ObScaling::area_fraction;
  o.outside_is_obstacle = true;
  return o;
}

DensityOptions warehouse_density() { return DensityOptions{1.0, FieldMethod::automatic, true}; }

void BM_WarehouseDistanceField(benchmark::State& state) {
  const GridMap& m = warehouse_map();
  for (auto _ : state) {
    DistanceField f = DistanceField::compute(m);
    benchmark::DoNotOptimize(f.values().data());
  }
  set_counters(state, m, m.padded_size() * sizeof(double));
}

/// Ob area_fraction, r_t = 1 m, outside_is_obstacle; range(0): FieldMethod.
void BM_WarehouseInfluence(benchmark::State& state) {
  const GridMap& m = warehouse_map();
  ObstacleInfluenceOptions o = warehouse_ob();
  o.method = static_cast<FieldMethod>(state.range(0));
  for (auto _ : state) {
    ObstacleInfluence f = ObstacleInfluence::compute(m, o);
    benchmark::DoNotOptimize(f.values().data());
  }
  set_counters(state, m, m.padded_size() * sizeof(double));
}

/// E, r = 1 m, outside_is_obstacle; range(0): FieldMethod.
void BM_WarehouseDensity(benchmark::State& state) {
  const GridMap& m = warehouse_map();
  DensityOptions o = warehouse_density();
  o.method = static_cast<FieldMethod>(state.range(0));
  for (auto _ : state) {
    ObstacleDensity f = ObstacleDensity::compute(m, o);
    benchmark::DoNotOptimize(f.counts().data());
  }
  set_counters(state, m, m.padded_size() * sizeof(std::uint32_t));
}

/// Ob + E sharing one forward FFT.
void BM_WarehouseInfluenceAndDensity(benchmark::State& state) {
  const GridMap& m = warehouse_map();
  for (auto _ : state) {
    InfluenceAndDensity f = compute_influence_and_density(m, warehouse_ob(), warehouse_density());
    benchmark::DoNotOptimize(f.influence.values().data());
  }
  set_counters(state, m, m.padded_size() * (sizeof(double) + sizeof(std::uint32_t)));
}

/// The goal: DistanceField + Ob + E of the 1.7 M-cell map.
void BM_WarehouseAllFields(benchmark::State& state) {
  const GridMap& m = warehouse_map();
  for (auto _ : state) {
    DistanceField d = DistanceField::compute(m);
    InfluenceAndDensity f = compute_influence_and_density(m, warehouse_ob(), warehouse_density());
    benchmark::DoNotOptimize(d.values().data());
    benchmark::DoNotOptimize(f.influence.values().data());
  }
  set_counters(state, m, m.padded_size() * (2 * sizeof(double) + sizeof(std::uint32_t)));
}

/// Local update of all three fields after range(0) cells (in one batch) became
/// obstacles: DistanceField exact below cap 1 m, Ob (1 m), E (1 m). The same cells
/// are re-applied every iteration (the cost does not depend on the values).
void BM_WarehouseUpdate(benchmark::State& state) {
  const GridMap& base = warehouse_map();
  static const DistanceField d0 = DistanceField::compute(base);
  static const InfluenceAndDensity f0 = compute_influence_and_density(base, warehouse_ob(), warehouse_density());
  GridMap after = base;
  Rng rng(77);
  std::vector<Cell> cells;
  while (cells.size() < static_cast<std::size_t>(state.range(0))) {
    const Cell c{static_cast<int>(rng.uniform_int(0, base.width() - 1)), static_cast<int>(rng.uniform_int(0, base.height() - 1))};
    if (after.blocked(c)) continue;
    after.set_blocked(c);
    cells.push_back(c);
  }
  DistanceField d = d0;
  ObstacleInfluence ob = f0.influence;
  ObstacleDensity e = f0.density;
  for (auto _ : state) {
    d.update(after, cells, 1.0);
    ob.update(after, cells);
    e.update(after, cells);
    benchmark::DoNotOptimize(d.values().data());
  }
  state.counters["cells_changed"] = static_cast<double>(cells.size());
  state.counters["changed_cells_per_s"] =
      benchmark::Counter(static_cast<double>(cells.size()), benchmark::Counter::kIsIterationInvariantRate);
}

/// data/third_party/ros/depot.yaml (604 x 307 at 0.05 m, unknown = blocked) upsampled 3x:
/// 1812 x 921 = 1.67 M cells at 1/60 m. Null when the data is missing.
const GridMap* depot_map() {
  static const std::optional<GridMap> m = []() -> std::optional<GridMap> {
    try {
      const LoadedMap src = load_ros_map(std::string(CHARGENAV_SHARED_DATA) + "/ros/depot.yaml");
      const GridMap& g = src.grid;
      GridMap up(3 * g.width(), 3 * g.height(), g.resolution() / 3.0, g.origin());
      for (int y = 0; y < up.height(); ++y)
        for (int x = 0; x < up.width(); ++x)
          if (g.blocked({x / 3, y / 3})) up.set_blocked({x, y});
      return up;
    } catch (const std::exception&) {
      return std::nullopt;
    }
  }();
  return m ? &*m : nullptr;
}

/// DistanceField + Ob (area_fraction, 1 m = 60 cells, outside) + E (1 m, outside) of the depot.
void BM_DepotAllFields(benchmark::State& state) {
  const GridMap* m = depot_map();
  if (m == nullptr) {
    state.SkipWithError(CHARGENAV_SHARED_DATA "/ros/depot.yaml not found");
    return;
  }
  for (auto _ : state) {
    DistanceField d = DistanceField::compute(*m);
    InfluenceAndDensity f = compute_influence_and_density(*m, warehouse_ob(), warehouse_density());
    benchmark::DoNotOptimize(d.values().data());
    benchmark::DoNotOptimize(f.influence.values().data());
  }
  set_counters(state, *m, m->padded_size() * (2 * sizeof(double) + sizeof(std::uint32_t)));
}

constexpr auto kAuto = static_cast<std::int64_t>(FieldMethod::automatic);
constexpr auto kDirect = static_cast<std::int64_t>(FieldMethod::direct);
constexpr auto kFft = static_cast<std::int64_t>(FieldMethod::fft);

}  // namespace

BENCHMARK(BM_DistanceField)->Arg(256)->Arg(1024)->Arg(4096)->Unit(benchmark::kMillisecond);
// Exact Eq. 3 (FFT); truncated at 5 cells (direct) and 40 cells (direct and FFT).
BENCHMARK(BM_ObstacleInfluence)
    ->ArgNames({"n", "trunc", "method"})
    ->Args({256, 0, kFft})->Args({1024, 0, kFft})->Args({4096, 0, kFft})
    ->Args({256, 5, kAuto})->Args({1024, 5, kAuto})->Args({4096, 5, kAuto})
    ->Args({256, 40, kDirect})->Args({256, 40, kFft})->Args({1024, 40, kDirect})->Args({1024, 40, kFft})
    ->Unit(benchmark::kMillisecond);
// Eq. 7 density at r = 2 cells (the planner's default) and r = 40 cells, both methods.
BENCHMARK(BM_ObstacleDensity)
    ->ArgNames({"n", "r", "method"})
    ->Args({256, 2, kAuto})->Args({1024, 2, kAuto})->Args({4096, 2, kAuto})
    ->Args({1024, 40, kDirect})->Args({1024, 40, kFft})->Args({4096, 40, kAuto})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WarehouseDistanceField)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WarehouseInfluence)->ArgNames({"method"})->Arg(kAuto)->Arg(kDirect)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WarehouseDensity)->ArgNames({"method"})->Arg(kAuto)->Arg(kDirect)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WarehouseInfluenceAndDensity)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WarehouseAllFields)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DepotAllFields)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WarehouseUpdate)->ArgNames({"cells"})->Arg(1)->Arg(100)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ClearancePoint)->Arg(256)->Arg(1024)->Arg(4096);
BENCHMARK(BM_ClearanceSegment)->ArgNames({"n", "len"})->Args({1024, 2})->Args({1024, 10})->Args({4096, 10})->Args({1024, 50});
BENCHMARK(BM_ClearancePointSparse);

BENCHMARK_MAIN();
