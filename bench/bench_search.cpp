// Benchmarks of the search module (docs/search.md "Performance"):
// - traditional A* (octile, 8-connected, no corner cutting) and improved A*
//   (default options) on MovingAI random512-10-0 (every problem of the last 50
//   buckets: 500) and maze512-1-0 (the first problem of each of the last 50
//   buckets: 50, each of ~4600 cells), with the fields precomputed once
//   (BM_Fields reports their cost separately);
// - Boost.Graph astar_search on the same problems over an adjacency_list grid
//   graph with the same move rule and heuristic, built once outside the loop;
// - Jump Point Search (planner jps, search/jps.hpp) beside traditional A* on
//   every problem of Berlin_0_256 (city), den520d (game) and arena (room), and on
//   the random512 / maze512 problems above (its "expansions" are jump points);
//   the JPS pairs also untimed (SearchOptions::measure_time = false for both planners:
//   no clock read per query), as a caller planning many tiny queries runs them.
// Our planners run through the reusing door Planner::plan(start, goal, out).
// One iteration = every problem once. Counters: us_per_query, expansions_per_s
// (whole query, path building included), loop_Mexp_per_s (the search loop
// alone, SearchStats::search_time_s), ns_per_expansion. At the end the program
// prints the Boost / ours time ratios.
//
//   build-search/bench/bench_search --benchmark_min_time=2
#include <benchmark/benchmark.h>

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/astar_search.hpp>

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "chargenav/grid/map_io.hpp"
#include "chargenav/search/movingai_scen.hpp"
#include "chargenav/search/engine.hpp"
#include "chargenav/search/planner.hpp"

using namespace chargenav;

namespace {

struct Dataset {
  GridMap map;
  std::vector<ScenProblem> problems;
};

/// Loads a MovingAI map and the problems of its last `buckets` buckets (0: every
/// bucket; `per_bucket` problems of each, in file order).
const Dataset& dataset(const std::string& name, int per_bucket, int buckets = 50, const std::string& scen = "") {
  static std::map<std::string, Dataset> cache;
  const std::string key = name + "/" + std::to_string(per_bucket) + "/" + std::to_string(buckets) + "/" + scen;
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  const std::string dir = std::string(CHARGENAV_SHARED_DATA) + "/movingai/";
  Dataset d;
  d.map = load_movingai_map(dir + name + ".map").grid;
  const auto all = load_scenarios(dir + (scen.empty() ? name + ".map.scen" : scen));
  int max_bucket = 0;
  for (const auto& p : all) max_bucket = std::max(max_bucket, p.bucket);
  std::map<int, int> taken;
  for (const auto& p : all)
    if ((buckets == 0 || p.bucket > max_bucket - buckets) && taken[p.bucket]++ < per_bucket) d.problems.push_back(p);
  return cache.emplace(key, std::move(d)).first->second;
}

const Dataset& random512() { return dataset("random512-10-0", 10); }
const Dataset& maze512() { return dataset("maze512-1-0", 1); }
/// Every problem of the file (the JPS comparison maps); `scen` names a scenario
/// file that is not MAP.map.scen (the 32x32 maps' "-random-1.scen").
const Dataset& whole(const char* name, const std::string& scen = "") {
  return dataset(name, std::numeric_limits<int>::max(), 0, scen);
}

void set_counters(benchmark::State& state, double queries, double expanded, double loop_s) {
  using C = benchmark::Counter;
  state.counters["us_per_query"] = C(queries * 1e-6, C::kIsRate | C::kInvert);
  state.counters["expansions_per_s"] = C(expanded, C::kIsRate);
  state.counters["ns_per_expansion"] = C(expanded * 1e-9, C::kIsRate | C::kInvert);
  state.counters["loop_Mexp_per_s"] = loop_s > 0 ? expanded / loop_s * 1e-6 : 0.0;
  state.counters["exp_per_query"] = queries > 0 ? expanded / queries : 0.0;
}

/// Every problem through one Planner and the reusing door Planner::plan(s, g, out)
/// (one PlanResult for the whole run: no allocation once its buffers have grown),
/// the same door for every planner, ours and JPS alike.
void run_ours(benchmark::State& state, const Dataset& d, const SearchOptions& opt) {
  const MapFields fields = MapFields::compute_for_search(d.map, opt);  // once, not timed
  Planner planner(d.map, opt, &fields);
  PlanResult r;
  double queries = 0, expanded = 0, loop_s = 0, length = 0;
  for (auto _ : state) {
    for (const auto& p : d.problems) {
      planner.plan(p.start, p.goal, r);
      if (!r.found) state.SkipWithError("a problem had no path");
      expanded += static_cast<double>(r.stats.expanded);
      loop_s += r.stats.search_time_s;
      length += r.length_m;
      benchmark::DoNotOptimize(r.cells.data());
    }
    queries += static_cast<double>(d.problems.size());
  }
  set_counters(state, queries, expanded, loop_s);
  state.counters["mean_length"] = length / queries;
}

void BM_Traditional_Random512(benchmark::State& s) { run_ours(s, random512(), movingai_options()); }
void BM_Traditional_Maze512(benchmark::State& s) { run_ours(s, maze512(), movingai_options()); }
void BM_Improved_Random512(benchmark::State& s) { run_ours(s, random512(), default_options(PlannerKind::improved)); }
void BM_Improved_Maze512(benchmark::State& s) { run_ours(s, maze512(), default_options(PlannerKind::improved)); }
/// The improved evaluation with the traditional run's heuristic (octile): the
/// same kind of search front, so its time per expansion isolates the Eq. 4-8 cost.
void BM_ImprovedOctile_Random512(benchmark::State& s) {
  SearchOptions o = default_options(PlannerKind::improved);
  o.heuristic = Heuristic::octile;
  run_ours(s, random512(), o);
}

// Jump Point Search beside traditional A* (same problems, same move rule).
void BM_Jps_Random512(benchmark::State& s) { run_ours(s, random512(), default_options(PlannerKind::jps)); }
void BM_Jps_Maze512(benchmark::State& s) { run_ours(s, maze512(), default_options(PlannerKind::jps)); }
void BM_Traditional_Berlin256(benchmark::State& s) { run_ours(s, whole("Berlin_0_256"), movingai_options()); }
void BM_Jps_Berlin256(benchmark::State& s) { run_ours(s, whole("Berlin_0_256"), default_options(PlannerKind::jps)); }
void BM_Traditional_Den520d(benchmark::State& s) { run_ours(s, whole("den520d"), movingai_options()); }
void BM_Jps_Den520d(benchmark::State& s) { run_ours(s, whole("den520d"), default_options(PlannerKind::jps)); }
void BM_Traditional_Arena(benchmark::State& s) { run_ours(s, whole("arena"), movingai_options()); }
void BM_Jps_Arena(benchmark::State& s) { run_ours(s, whole("arena"), default_options(PlannerKind::jps)); }
// The same pairs untimed (SearchOptions::measure_time = false, both planners): without
// the two clock reads a query (~55 ns here), which are ~18 % of a JPS query on arena.
SearchOptions untimed(SearchOptions o) {
  o.measure_time = false;
  return o;
}
void BM_TraditionalUntimed_Berlin256(benchmark::State& s) { run_ours(s, whole("Berlin_0_256"), untimed(movingai_options())); }
void BM_JpsUntimed_Berlin256(benchmark::State& s) { run_ours(s, whole("Berlin_0_256"), untimed(default_options(PlannerKind::jps))); }
void BM_TraditionalUntimed_Den520d(benchmark::State& s) { run_ours(s, whole("den520d"), untimed(movingai_options())); }
void BM_JpsUntimed_Den520d(benchmark::State& s) { run_ours(s, whole("den520d"), untimed(default_options(PlannerKind::jps))); }
void BM_TraditionalUntimed_Arena(benchmark::State& s) { run_ours(s, whole("arena"), untimed(movingai_options())); }
void BM_JpsUntimed_Arena(benchmark::State& s) { run_ours(s, whole("arena"), untimed(default_options(PlannerKind::jps))); }
// The other MovingAI maps of data/third_party (issue 13: >= 8 M expansions/s on every one).
void BM_Traditional_Den312d(benchmark::State& s) { run_ours(s, whole("den312d"), movingai_options()); }
void BM_Traditional_Random32(benchmark::State& s) {
  run_ours(s, whole("random-32-32-10", "random-32-32-10-random-1.scen"), movingai_options());
}
void BM_Traditional_Maze32(benchmark::State& s) {
  run_ours(s, whole("maze-32-32-2", "maze-32-32-2-random-1.scen"), movingai_options());
}
void BM_Traditional_Room32(benchmark::State& s) {
  run_ours(s, whole("room-32-32-4", "room-32-32-4-random-1.scen"), movingai_options());
}

void BM_Fields_Random512(benchmark::State& state) {
  const Dataset& d = random512();
  for (auto _ : state) benchmark::DoNotOptimize(MapFields::compute_for_search(d.map, default_options(PlannerKind::improved)));
}

// ------------------------------------------------------------- Boost.Graph ---

using BoostGraph = boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS, boost::no_property,
                                         boost::property<boost::edge_weight_t, double>>;
using BVertex = boost::graph_traits<BoostGraph>::vertex_descriptor;

struct BoostGrid {
  BoostGraph g;
  std::vector<int> vertex_of;  ///< padded index -> vertex (-1 blocked)
  std::vector<Cell> cell_of;   ///< vertex -> cell
};

/// The grid graph with the MovingAI move rule: 8-connected, diagonals only when
/// both cardinal neighbours are free, costs 1 and sqrt 2.
BoostGrid build_boost(const GridMap& m) {
  BoostGrid b;
  b.vertex_of.assign(m.padded_size(), -1);
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x)
      if (m.is_free({x, y})) {
        b.vertex_of[static_cast<std::size_t>(m.index({x, y}))] = static_cast<int>(b.cell_of.size());
        b.cell_of.push_back({x, y});
      }
  b.g = BoostGraph(b.cell_of.size());
  for (std::size_t v = 0; v < b.cell_of.size(); ++v) {
    const Cell c = b.cell_of[v];
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        const Cell n{c.x + dx, c.y + dy};
        if (m.blocked(n)) continue;
        if (dx != 0 && dy != 0 && (m.blocked({c.x + dx, c.y}) || m.blocked({c.x, c.y + dy}))) continue;
        boost::add_edge(v, static_cast<BVertex>(b.vertex_of[static_cast<std::size_t>(m.index(n))]),
                        (dx != 0 && dy != 0) ? std::numbers::sqrt2 : 1.0, b.g);
      }
  }
  return b;
}

struct OctileBoost : boost::astar_heuristic<BoostGraph, double> {
  const std::vector<Cell>* cells;
  Cell goal;
  OctileBoost(const std::vector<Cell>* c, Cell g) : cells(c), goal(g) {}
  double operator()(BVertex v) const {
    const Cell c = (*cells)[v];
    const int dx = std::abs(c.x - goal.x), dy = std::abs(c.y - goal.y);
    return std::max(dx, dy) + (std::numbers::sqrt2 - 1.0) * std::min(dx, dy);
  }
};

struct FoundGoal {};
struct GoalVisitor : boost::default_astar_visitor {
  BVertex goal;
  std::uint64_t* expanded;
  GoalVisitor(BVertex g, std::uint64_t* e) : goal(g), expanded(e) {}
  void examine_vertex(BVertex u, const BoostGraph&) {
    if (u == goal) throw FoundGoal{};
    ++*expanded;
  }
};

void run_boost(benchmark::State& state, const Dataset& d) {
  const BoostGrid b = build_boost(d.map);  // once, not timed
  const std::size_t n = b.cell_of.size();
  std::vector<BVertex> pred(n);
  std::vector<double> dist(n), rank(n);
  std::vector<boost::default_color_type> color(n);
  double queries = 0, expanded = 0, length = 0;
  std::uint64_t exp_count = 0;
  for (auto _ : state) {
    for (const auto& p : d.problems) {
      const auto s = static_cast<BVertex>(b.vertex_of[static_cast<std::size_t>(d.map.index(p.start))]);
      const auto g = static_cast<BVertex>(b.vertex_of[static_cast<std::size_t>(d.map.index(p.goal))]);
      exp_count = 0;
      try {
        boost::astar_search(b.g, s, OctileBoost(&b.cell_of, b.cell_of[g]),
                            boost::predecessor_map(boost::make_iterator_property_map(pred.begin(), boost::get(boost::vertex_index, b.g)))
                                .distance_map(boost::make_iterator_property_map(dist.begin(), boost::get(boost::vertex_index, b.g)))
                                .rank_map(boost::make_iterator_property_map(rank.begin(), boost::get(boost::vertex_index, b.g)))
                                .color_map(boost::make_iterator_property_map(color.begin(), boost::get(boost::vertex_index, b.g)))
                                .visitor(GoalVisitor(g, &exp_count)));
        state.SkipWithError("Boost: goal not reached");
      } catch (const FoundGoal&) {
      }
      // Walk the predecessors, as our planner builds its path.
      std::vector<Cell> path;
      for (BVertex v = g;; v = pred[v]) {
        path.push_back(b.cell_of[v]);
        if (v == s) break;
      }
      benchmark::DoNotOptimize(path.data());
      length += dist[g];
      expanded += static_cast<double>(exp_count);
    }
    queries += static_cast<double>(d.problems.size());
  }
  set_counters(state, queries, expanded, 0.0);
  state.counters["mean_length"] = length / queries;
}

void BM_Boost_Random512(benchmark::State& s) { run_boost(s, random512()); }
void BM_Boost_Maze512(benchmark::State& s) { run_boost(s, maze512()); }

BENCHMARK(BM_Fields_Random512)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Traditional_Random512)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Improved_Random512)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ImprovedOctile_Random512)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Boost_Random512)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Traditional_Maze512)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Improved_Maze512)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Boost_Maze512)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Jps_Random512)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Jps_Maze512)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Traditional_Berlin256)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Jps_Berlin256)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Traditional_Den520d)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Jps_Den520d)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Traditional_Arena)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Jps_Arena)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TraditionalUntimed_Berlin256)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_JpsUntimed_Berlin256)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TraditionalUntimed_Den520d)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_JpsUntimed_Den520d)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TraditionalUntimed_Arena)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_JpsUntimed_Arena)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Traditional_Den312d)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Traditional_Random32)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Traditional_Maze32)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Traditional_Room32)->Unit(benchmark::kMillisecond);

/// Console output plus the per-query times, for the ratios printed at the end.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      // Single runs, or the median of --benchmark_repetitions.
      if (r.error_occurred) continue;
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name != "median") continue;
      const std::string name = r.run_name.function_name;
      auto it = r.counters.find("us_per_query");
      if (it != r.counters.end()) us_[name] = it->second.value;
      auto e = r.counters.find("ns_per_expansion");
      if (e != r.counters.end()) ns_[name] = e->second.value;
    }
    ConsoleReporter::ReportRuns(runs);
  }
  void print_ratios() const {
    auto ratio = [&](const char* what, const std::map<std::string, double>& m, const std::string& a,
                     const std::string& b) {
      auto ia = m.find(a), ib = m.find(b);
      if (ia != m.end() && ib != m.end() && ib->second > 0)
        std::printf("%-52s %8.2f\n", (a + " / " + b + " " + what).c_str(), ia->second / ib->second);
    };
    std::printf("\nRatios\n");
    ratio("(time per query)", us_, "BM_Boost_Random512", "BM_Traditional_Random512");
    ratio("(time per query)", us_, "BM_Boost_Maze512", "BM_Traditional_Maze512");
    ratio("(ns per expansion)", ns_, "BM_Improved_Random512", "BM_Traditional_Random512");
    ratio("(ns per expansion)", ns_, "BM_ImprovedOctile_Random512", "BM_Traditional_Random512");
    ratio("(ns per expansion)", ns_, "BM_Improved_Maze512", "BM_Traditional_Maze512");
    for (const char* m : {"Berlin256", "Den520d", "Arena", "Random512", "Maze512"})
      ratio("(time per query)", us_, std::string("BM_Traditional_") + m, std::string("BM_Jps_") + m);
    for (const char* m : {"Berlin256", "Den520d", "Arena"})
      ratio("(time per query, untimed)", us_, std::string("BM_TraditionalUntimed_") + m, std::string("BM_JpsUntimed_") + m);
  }

 private:
  std::map<std::string, double> us_, ns_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RatioReporter rep;
  benchmark::RunSpecifiedBenchmarks(&rep);
  rep.print_ratios();
  benchmark::Shutdown();
  return 0;
}
