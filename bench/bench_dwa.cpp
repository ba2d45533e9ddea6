/// DWA cycle time (docs/dwa.md, "Performance").
///
/// Setup: a 200 x 200 map of 0.1 m cells (20 m x 20 m; arg cell=1: 0.5 m cells, 100 m x
/// 100 m) with 60 random rectangular obstacles (seeded), the default Mecanum robot at a
/// free pose near the centre, 10 moving obstacles (|v| <= 1.4 m/s) placed within 4 m of
/// it (arg near=1, the hard case: all of them matter) or uniformly over the map
/// (near=0), a 2 s horizon at 0.1 s, 20 x 5 x 20 = 2000 samples (+ the brake sample),
/// a global path for the improved preset. One iteration = one DwaPlanner::plan().
///
///   bench_dwa --benchmark_repetitions=15 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <string_view>
#include <vector>

#include "chargenav/core/random.hpp"
#include "chargenav/grid/fields.hpp"
#include "chargenav/local/dwa.hpp"
#include "chargenav/local/user_critic.hpp"

using namespace chargenav;

namespace {

struct Scene {
  GridMap map;
  DistanceField field;
  std::vector<MovingObstacle> moving;
  GlobalPath path;
  Pose2 pose;
  Vec2 goal;
};

Scene make_scene(double res, bool near) {
  Scene s;
  s.map = GridMap(200, 200, res);
  Rng rng(7);
  const double size = 200 * res;
  for (int r = 0; r < 60; ++r) {
    const double x0 = rng.uniform(0, size), y0 = rng.uniform(0, size);
    const double w = rng.uniform(3, 15) * res, h = rng.uniform(3, 15) * res;
    for (int y = 0; y < 200; ++y)
      for (int x = 0; x < 200; ++x) {
        const Vec2 c = s.map.cell_center({x, y});
        if (c.x > x0 && c.x < x0 + w && c.y > y0 && c.y < y0 + h) s.map.set_blocked({x, y});
      }
  }
  s.field = DistanceField::compute(s.map);
  // A free pose near the centre with at least 1 m of clearance.
  for (;;) {
    const Vec2 p{rng.uniform(0.4, 0.6) * size, rng.uniform(0.4, 0.6) * size};
    const Cell c = s.map.world_to_cell(p);
    if (s.field.clearance(c) > 1.0) {
      s.pose = {p.x, p.y, rng.uniform(-3, 3)};
      break;
    }
  }
  s.goal = {s.pose.x + 6.0, s.pose.y + 3.0};
  for (int i = 0; i < 10; ++i) {
    const double a = rng.uniform(0, 2 * std::numbers::pi), d = rng.uniform(1.0, 4.0);
    const Vec2 at = near ? Vec2{s.pose.x + d * std::cos(a), s.pose.y + d * std::sin(a)}
                         : Vec2{rng.uniform(0, size), rng.uniform(0, size)};
    s.moving.push_back({at,
                        {rng.uniform(-1, 1), rng.uniform(-1, 1)},
                        i % 2 ? ObstacleShape::circle : ObstacleShape::square, rng.uniform(0.2, 0.4)});
  }
  std::vector<Vec2> pts;
  for (int k = 0; k <= 70; ++k) pts.push_back(s.pose.position() + (s.goal - s.pose.position()) * (k / 70.0));
  s.path = GlobalPath(pts);
  return s;
}

DwaContext context_of(const Scene& s) {
  DwaContext ctx;
  ctx.pose = s.pose;
  ctx.velocity = {0.5, 0.1, 0.2};
  ctx.local_target = s.goal;
  ctx.goal = s.goal;
  ctx.path = &s.path;
  ctx.obstacles = ObstacleView{&s.map, &s.field, s.moving};
  return ctx;
}

/// A user critic (local/user_critic.hpp) penalising lateral speed, as in
/// examples/custom_critic.cpp: what a user critic costs (the batch then stores every
/// rollout pose, and the critic is called once per cycle).
struct LateralSpeedCritic {
  void score(const CriticBatch& b, const CriticContext&, std::span<double> raw) const {
    for (std::size_t i = 0; i < b.size(); ++i) raw[i] = -std::abs(b.twists[i].vy);
  }
};

void run(benchmark::State& state, const DwaOptions& opt, bool user_critic = false) {
  const double res = state.range(0) == 0 ? 0.1 : 0.5;
  const Scene s = make_scene(res, state.range(1) != 0);
  DwaPlanner dwa(default_mecanum_robot(), opt);
  if (user_critic) dwa.add_critic(UserCritic({"lateral_speed", 0.05, true}, LateralSpeedCritic{}));
  const DwaContext ctx = context_of(s);
  std::size_t samples = 0;
  int admissible = 0, chosen = -1;
  double checksum = 0.0;
  for (auto _ : state) {
    const DwaResult r = dwa.plan(ctx);
    benchmark::DoNotOptimize(r.command);
    samples = r.candidates.size();
    chosen = r.chosen;
    admissible = 0;
    checksum = 0.0;
    // NB: the totals, safe times and capped clearances of every sample: a change that
    // keeps the behaviour keeps the checksum (to the last digit printed).
    for (const DwaCandidate& c : r.candidates) {
      admissible += c.admissible ? 1 : 0;
      checksum += c.total + c.safe_time + std::min(c.min_clearance, opt.safety.clearance_cap_m);
    }
  }
  state.counters["samples"] = static_cast<double>(samples);
  state.counters["admissible"] = admissible;
  state.counters["chosen"] = chosen;
  state.counters["checksum"] = checksum;
  state.counters["cell_m"] = res;
}

void BM_DwaTraditional(benchmark::State& state) { run(state, traditional_dwa()); }
void BM_DwaImproved(benchmark::State& state) { run(state, improved_dwa()); }
void BM_DwaImprovedUserCritic(benchmark::State& state) { run(state, improved_dwa(), true); }

}  // namespace

BENCHMARK(BM_DwaTraditional)->ArgNames({"cell", "near"})->ArgsProduct({{0, 1}, {1, 0}})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DwaImproved)->ArgNames({"cell", "near"})->ArgsProduct({{0, 1}, {1, 0}})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DwaImprovedUserCritic)->ArgNames({"cell", "near"})->Args({0, 1})->Unit(benchmark::kMicrosecond);

/// `bench_dwa --cycles N traditional|improved CELL NEAR` (CELL, NEAR: 0 or 1 as the
/// benchmark arguments): N plan() calls of that scene and nothing else, for counting
/// instructions per cycle under callgrind (docs/performance.md): run it with N = 8 and
/// N = 3 and take the difference / 5, so the first call's allocations cancel.
int main(int argc, char** argv) {
  if (argc > 1 && std::string_view(argv[1]) == "--cycles") {
    const std::string_view preset = argc == 6 ? argv[3] : "";
    const auto bit = [&](int i) { return argc == 6 && (std::string_view(argv[i]) == "0" || std::string_view(argv[i]) == "1"); };
    if ((preset != "traditional" && preset != "improved") || !bit(4) || !bit(5) || std::atoi(argv[2]) < 1) {
      std::fprintf(stderr, "usage: bench_dwa --cycles N traditional|improved CELL NEAR (N >= 1; CELL, NEAR: 0 or 1)\n");
      return 2;
    }
    const int n = std::atoi(argv[2]);
    const Scene s = make_scene(std::atoi(argv[4]) == 0 ? 0.1 : 0.5, std::atoi(argv[5]) != 0);
    DwaPlanner dwa(default_mecanum_robot(), preset == "improved" ? improved_dwa() : traditional_dwa());
    const DwaContext ctx = context_of(s);
    int chosen = -1;
    for (int i = 0; i < n; ++i) chosen = dwa.plan(ctx).chosen;
    std::printf("chosen %d after %d cycles\n", chosen, n);
    return 0;
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
