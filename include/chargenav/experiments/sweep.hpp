#pragma once
/// Statistics beyond the paper (docs/sweep.md): the paper draws its conclusions
/// from one map per size; a sweep runs every planner over many seeded random maps
/// per (size, obstacle density) cell, and the fused presets over many seeds of the
/// moving-obstacle scenarios, in parallel, and reports each metric's mean with a
/// 95 % confidence interval, success and collision rates, and per-map paired
/// comparisons (improved vs traditional), so the paper's claims can be checked
/// across maps rather than on one.
///
/// Determinism (NB): map i of cell (size, density) is generated from
/// sweep_map_seed(seed, size, density, i, attempt) and episode j of a scenario
/// from sweep_episode_seed(seed, scenario name, j); each task writes only its own
/// pre-sized slot, and rows are ordered by (cell, map, planner), so every field of
/// the result except the wall-clock timings (search_time_s, smooth_time_s,
/// wall_time_s) is identical for any thread count and scheduling.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "chargenav/experiments/stats.hpp"
#include "chargenav/grid/grid_map.hpp"
#include "chargenav/metrics/path_metrics.hpp"
#include "chargenav/search/planner.hpp"
#include "chargenav/sim/episode.hpp"
#include "chargenav/fusion/fusion.hpp"
#include "chargenav/sim/scenario.hpp"
#include "chargenav/smooth/smoother.hpp"

namespace chargenav {

/// One planner row of the sweep.
struct SweepPlanner {
  std::string name;       ///< unique label (CSV, tables, chart legends)
  SearchOptions search;   ///< the grid planner
  /// Smooth its grid path with smooth_segmented_bezier (SweepConfig::smooth) and
  /// measure the smoothed path: the "bezier" row is improved A* + smoothing (SPEC 2).
  bool smooth = false;
};

/// "traditional", "improved", "dijkstra", "reference8" (paper_options of that
/// planner), or "bezier" (improved defaults + smoothing). Throws InvalidInput otherwise.
SweepPlanner sweep_planner(std::string_view name);
/// traditional, improved, bezier, dijkstra, reference8 (the order of every table).
std::vector<SweepPlanner> default_sweep_planners();

/// Progress of a running sweep, reported after each finished task (map or episode).
struct SweepProgress {
  std::size_t done = 0;   ///< tasks finished
  std::size_t total = 0;  ///< tasks in the sweep
  std::string item;       ///< the task just finished, e.g. "map 50x50 d=0.20 #7" or "paper_moving improved #3"
  double elapsed_s = 0.0; ///< wall time since run_sweep() started
};

struct SweepConfig {
  // --- random maps (grid/random_map.hpp) ---
  std::vector<int> sizes = {20, 50, 100};                  ///< square maps, side in cells, each >= 4
  std::vector<double> densities = {0.1, 0.2, 0.3, 0.4};    ///< obstacle share of all cells, each in [0, 0.9)
  int maps_per_cell = 20;                                  ///< maps per (size, density), >= 1 (0 = no map sweep)
  std::uint64_t seed = 1;                                  ///< master seed of every map and episode
  double resolution_m = 1.0;                               ///< metres per cell (the paper's 1 m)
  /// Start and goal are at least this share of the largest Manhattan distance
  /// (W - 1) + (H - 1) apart ("about half the map apart"), in [0, 1].
  double min_pair_share = 0.5;
  /// A map without such a pair is redrawn (attempt + 1) up to this many times,
  /// then skipped and counted in SweepSummaryRow::maps_skipped (>= 1).
  int max_map_attempts = 50;

  // --- planners and measurement ---
  std::vector<SweepPlanner> planners = default_sweep_planners();  ///< unique names, >= 1
  /// The optimum the length ratio refers to: Dijkstra, 8-connected, corners allowed
  /// (the shortest 8-connected cell path under the most permissive move rule, so
  /// every grid planner's ratio is >= 1; a smoothed path may be below 1).
  SearchOptions reference = default_options(PlannerKind::dijkstra);
  /// Options of the clearance and geometry metrics; robot_radius_m 0 (default):
  /// the minimum safe distance of the path line itself, as `chargenav compare`.
  MetricOptions metrics{};
  /// Disc radius (m) of the collision metrics; < 0 (default): a quarter of the
  /// resolution, as `chargenav compare` (a point robot never "collides", docs/metrics.md).
  double collision_radius_m = -1.0;
  SmoothOptions smooth{};  ///< the smoother of the `smooth` rows
  /// Turning points of a *smoothed* path: its vertices are dense arc-length samples
  /// that each turn a little (at most kappa_max * sample step: 0.1 rad = 5.7 deg at
  /// the smoother's defaults), so the grid paths' threshold (1e-6 rad) would count
  /// every sample. For smoothed rows a turning point is a vertex turning by more
  /// than max(metrics.turn_threshold_rad, this): 10 deg by default, i.e. a kink.
  double smoothed_turn_threshold_rad = 0.17453292519943295;
  /// Paired comparisons (a, b) by planner name, per map: a vs b. A comparison naming
  /// a planner that is not in `planners` is skipped with a warning (SweepResult::warnings).
  std::vector<std::pair<std::string, std::string>> comparisons = {{"improved", "traditional"},
                                                                   {"bezier", "traditional"}};
  double confidence = 0.95;  ///< level of every interval, in (0, 1)
  /// Each planner's search is run this many times per map and its search_time_s is
  /// the median (>= 1; 1 = one run). The paths and counts do not depend on it.
  int timing_repetitions = 1;

  // --- fused presets in the moving-obstacle scenarios (sim/) ---
  std::vector<Scenario> scenarios;  ///< e.g. load_scenario("data/scenarios/paper_moving.yaml")
  std::vector<Preset> presets = {Preset::traditional, Preset::improved};
  int episodes_per_scenario = 0;    ///< seeds per scenario (each run with every preset), >= 0

  // --- execution ---
  int threads = 0;  ///< worker threads; 0 = std::thread::hardware_concurrency(); < 0 invalid
  /// Called after each finished task, from the worker that finished it, one call
  /// at a time (serialised by run_sweep). May be empty.
  std::function<void(const SweepProgress&)> progress;

  /// Throws InvalidInput naming the first bad field: empty sizes or densities, a
  /// size < 4 or > 4096 or listed twice, a density outside [0, 0.9) or listed twice,
  /// maps_per_cell < 0, threads < 0, empty or duplicate planner names, a bad confidence,
  /// invalid search/metric/smooth options, a scenario that does not validate,
  /// episodes_per_scenario < 0, nothing to run.
  void validate() const;
};

/// The moderate default for the reproduce report: sizes 20, 50, 100, 200,
/// densities 0.1 .. 0.4, 20 maps per cell, every default planner, and 10 episodes
/// per scenario for the scenarios the caller adds (docs/sweep.md gives its measured
/// run time: well under 2 min on 2 cores with data/scenarios/paper_moving.yaml).
SweepConfig moderate_sweep_config();
/// A seconds-long sweep for CI and smoke tests: sizes 10, 20, densities 0.1, 0.3,
/// 3 maps, 2 episodes per scenario.
SweepConfig quick_sweep_config();

/// Seed of map `index` (0-based) of cell (size, density), draw `attempt` (0 first):
/// splitmix64 chained over (seed, size, round(density * 1e6), index, attempt).
/// The start/goal pair is drawn from Rng(splitmix64(map seed ^ 0x9e3779b97f4a7c15)).
std::uint64_t sweep_map_seed(std::uint64_t seed, int size, double density, int index, int attempt);
/// Seed of episode `index` of the scenario named `scenario`: splitmix64 chained over
/// (seed, FNV-1a(scenario), index). Both presets get the same seed (paired episodes).
std::uint64_t sweep_episode_seed(std::uint64_t seed, std::string_view scenario, int index);
/// The splitmix64 finaliser (Steele et al. 2014) the seeds are built from.
std::uint64_t splitmix64(std::uint64_t x) noexcept;

/// One planner on one map.
struct SweepMapRow {
  int size = 0;
  double density = 0.0;
  int map_index = 0;
  std::uint64_t map_seed = 0;  ///< seed of the map actually used (after redraws)
  int attempts = 1;            ///< draws needed to get a map with a far-apart connected pair
  double obstacle_ratio = 0.0; ///< actual share of obstacle cells
  Cell start{};
  Cell goal{};
  double optimal_length_m = 0.0;  ///< reference (Dijkstra) path length
  std::string planner;
  bool found = false;
  std::string message;            ///< why not found, or the smoother's status when not ok
  // Path figures (0 when not found). NB: clearances +inf on a map without obstacles.
  double length_m = 0.0;
  double length_ratio = 0.0;      ///< length_m / optimal_length_m
  double search_time_s = 0.0;     ///< wall clock: varies run to run
  std::uint64_t expanded = 0;
  double min_clearance_m = 0.0;   ///< continuous path, minus SweepConfig::metrics.robot_radius_m
  double collision_rate = 0.0;    ///< sampled CR for the collision disc
  bool collision_free = true;     ///< no sample or segment of the path within the collision disc
  int turning_points = 0;
  double max_curvature = 0.0;     ///< Menger curvature of the measured polyline (1/m)
  bool smoothed = false;          ///< the planner row smooths
  std::string smooth_status;      ///< to_string(SmoothStatus) of smoothed rows, else ""
  double smooth_time_s = 0.0;     ///< wall clock
};

/// A wall-clock figure of a row (it varies run to run): the CSV writes it with 6
/// significant digits instead of the shortest exact text.
template <class D>
struct WallClock {
  D& value;
};
template <class D>
WallClock<D> wall_clock(D& v) noexcept {
  return {v};
}

/// The fields of a SweepMapRow in the order and under the names of sweep_maps.csv's
/// columns (docs/sweep.md), as `v(name, member)`: the one list the CSV writer
/// (sweep_maps_csv) and the shard merge's reader (merge_sweep_shards) both walk, so a
/// column added here is written and read back under one name. `Row` is SweepMapRow or
/// const SweepMapRow.
template <class Row, class V>
  requires std::is_same_v<std::remove_const_t<Row>, SweepMapRow>
void visit_fields(Row& m, V&& v) {
  v("size", m.size);
  v("density", m.density);
  v("map_index", m.map_index);
  v("map_seed", m.map_seed);
  v("attempts", m.attempts);
  v("obstacle_ratio", m.obstacle_ratio);
  v("start_x", m.start.x);
  v("start_y", m.start.y);
  v("goal_x", m.goal.x);
  v("goal_y", m.goal.y);
  v("optimal_length_m", m.optimal_length_m);
  v("planner", m.planner);
  v("found", m.found);
  v("length_m", m.length_m);
  v("length_ratio", m.length_ratio);
  v("search_time_s", wall_clock(m.search_time_s));
  v("expanded", m.expanded);
  v("min_clearance_m", m.min_clearance_m);
  v("collision_rate", m.collision_rate);
  v("collision_free", m.collision_free);
  v("turning_points", m.turning_points);
  v("max_curvature", m.max_curvature);
  v("smoothed", m.smoothed);
  v("smooth_status", m.smooth_status);
  v("smooth_time_s", wall_clock(m.smooth_time_s));
  v("message", m.message);
}

/// One (size, density, planner) cell. Means are over the maps where the planner
/// found a path (and, for min_clearance_m, the finite values).
struct SweepSummaryRow {
  int size = 0;
  double density = 0.0;
  std::string planner;
  std::size_t maps = 0;          ///< maps run (with a connected pair)
  std::size_t maps_skipped = 0;  ///< maps without a far-apart connected pair after every redraw
  ProportionCi found;            ///< found / maps
  ProportionCi collision_free;   ///< collision-free paths / found
  MeanCi length_m, length_ratio, search_time_s, expanded, min_clearance_m, collision_rate, turning_points,
      max_curvature;
};

/// Paired comparison of planner a vs b over the maps where both found a path.
/// size == 0 (and density NaN) is the pooled row over every cell.
struct SweepPairedRow {
  int size = 0;
  double density = 0.0;
  std::string a, b;
  std::size_t n = 0;            ///< maps where both found a path
  ProportionCi clearance_ge;    ///< maps with a.min_clearance >= b.min_clearance (1e-9 m slack)
  ProportionCi collision_le;    ///< maps with a.collision_rate <= b.collision_rate (1e-12 slack)
  ProportionCi shorter_or_equal;  ///< maps with a.length <= b.length (1e-9 m slack)
  /// Mean paired differences a - b with their t intervals (min clearance over the
  /// maps where both are finite).
  MeanCi d_min_clearance_m, d_collision_rate, d_length_ratio, d_search_time_s, d_expanded;
};

/// One fused-planner episode.
struct SweepEpisodeRow {
  std::string scenario;
  Preset preset = Preset::improved;
  int episode = 0;
  std::uint64_t seed = 0;
  Outcome outcome = Outcome::timeout;
  bool success = false;
  int collisions = 0;
  double travel_length_m = 0.0;
  double travel_time_s = 0.0;
  double min_clearance_m = 0.0;
  int replans = 0;
  double wall_time_s = 0.0;  ///< wall clock
};

/// The fields of a SweepEpisodeRow as sweep_episodes.csv's columns (see the
/// SweepMapRow overload).
template <class Row, class V>
  requires std::is_same_v<std::remove_const_t<Row>, SweepEpisodeRow>
void visit_fields(Row& e, V&& v) {
  v("scenario", e.scenario);
  v("preset", e.preset);
  v("episode", e.episode);
  v("seed", e.seed);
  v("outcome", e.outcome);
  v("success", e.success);
  v("collisions", e.collisions);
  v("travel_length_m", e.travel_length_m);
  v("travel_time_s", e.travel_time_s);
  v("min_clearance_m", e.min_clearance_m);
  v("replans", e.replans);
  v("wall_time_s", wall_clock(e.wall_time_s));
}

/// One (scenario, preset).
struct SweepEpisodeSummaryRow {
  std::string scenario;
  Preset preset = Preset::improved;
  std::size_t n = 0;
  ProportionCi success;   ///< reached the goal
  ProportionCi collided;  ///< at least one collision (the episode collision rate)
  MeanCi collisions;      ///< contact events per episode
  MeanCi travel_length_m, travel_time_s;  ///< successful episodes only
  MeanCi min_clearance_m;                 ///< every episode
};

struct SweepResult {
  SweepConfig config;  ///< as run (without the progress callback)
  int threads_used = 0;
  std::vector<SweepMapRow> maps;  ///< ordered by (size, density) as configured, map index, planner
  std::vector<SweepSummaryRow> summary;
  std::vector<SweepPairedRow> paired;  ///< per cell, then the pooled rows (size 0)
  std::vector<SweepEpisodeRow> episodes;  ///< ordered by scenario, episode, preset
  std::vector<SweepEpisodeSummaryRow> episode_summary;
  std::vector<std::string> warnings;  ///< e.g. skipped maps
  double wall_time_s = 0.0;
};

/// Runs the sweep (validates first). Exceptions thrown inside a task stop the
/// sweep and are rethrown here (the first one).
SweepResult run_sweep(const SweepConfig& cfg);

// --- aggregation (pure functions of the rows; run_sweep uses them) ---

/// Summary rows per (size, density, planner) in the order of `sizes` x `densities` x
/// `planners`; `skipped[i]` = maps skipped in cell i (sizes-major), may be empty.
std::vector<SweepSummaryRow> summarize_sweep_maps(const std::vector<SweepMapRow>& rows,
                                                  const std::vector<int>& sizes,
                                                  const std::vector<double>& densities,
                                                  const std::vector<std::string>& planners,
                                                  const std::vector<std::size_t>& skipped, double confidence);
std::vector<SweepPairedRow> pair_sweep_maps(const std::vector<SweepMapRow>& rows, const std::vector<int>& sizes,
                                            const std::vector<double>& densities,
                                            const std::vector<std::pair<std::string, std::string>>& comparisons,
                                            double confidence);
std::vector<SweepEpisodeSummaryRow> summarize_sweep_episodes(const std::vector<SweepEpisodeRow>& rows,
                                                             double confidence);

}  // namespace chargenav
