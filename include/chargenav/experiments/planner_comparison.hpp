#pragma once
/// Every planner on one map, measured with one metric policy: the paper's static
/// experiments (Tables 1-4, Figures 2 and 4-7) and `chargenav compare`.
///
/// The planners share one MapFields (computed once with the improved planner's
/// options, a superset of what the others need); the "bezier" row is the segmented
/// Bezier smoothing of the improved path (Tables 2 and 4). Every search and the
/// smoothing can be repeated for timing; the paths and metrics come from the first
/// run (they do not depend on the repetition).
#include <optional>
#include <string>
#include <vector>

#include "chargenav/experiments/stats.hpp"
#include "chargenav/grid/grid_map.hpp"
#include "chargenav/metrics/metric_policy.hpp"
#include "chargenav/render/figure.hpp"
#include "chargenav/search/planner.hpp"
#include "chargenav/smooth/smoother.hpp"

namespace chargenav {

/// The planners of the paper's comparison, in the order of its tables.
inline constexpr PlannerKind kComparedPlanners[] = {PlannerKind::reference8, PlannerKind::traditional,
                                                    PlannerKind::improved, PlannerKind::dijkstra};

/// One row of a comparison: a planner (or "bezier") on one map.
struct PlannerRun {
  std::string name;  ///< to_string(PlannerKind), or "bezier"
  bool found = false;
  std::string message;
  std::vector<Vec2> path;
  PathMetrics metrics;
  double time_s = 0.0;  ///< search time: timing.median_s (bezier: improved search + smoothing)
  /// The search (bezier: the smoothing) repeated `reps` times: median, min, max.
  TimingSummary timing;
  /// Planners that need Ob and E (improved): MapFields computed and the search run, repeated.
  std::optional<TimingSummary> timing_with_fields;
  std::uint64_t expanded = 0;
  std::optional<SmoothResult> smooth;  ///< bezier only
};

struct PlannerComparison {
  LoadedMap map;
  MapFields fields;
  Cell start, goal;
  std::vector<PlannerRun> rows;
  /// The row named `name`, or null.
  const PlannerRun* find(const std::string& name) const;
  /// The row named `name`, which must have found a path (InvalidInput naming the map otherwise).
  const PlannerRun& found_row(const std::string& name) const;
};

struct ComparisonOptions {
  /// The searches, in row order (each row named by its SearchOptions::planner);
  /// at most one per kind. Empty = not valid.
  std::vector<SearchOptions> planners;
  MetricPolicy metrics;
  /// The smoother's options for the "bezier" row (a row only when an improved
  /// planner is listed and finds a path).
  SmoothOptions smooth;
  int reps = 1;  ///< repetitions of every timed search and smoothing, >= 1
};

/// Runs every planner of `opt` on `map` between `start` and `goal` (default: the
/// map's S and G marks), then the Bezier smoothing of the improved path. Throws
/// InvalidInput when the map marks no start or goal and none is given, or for
/// invalid options.
PlannerComparison run_planner_comparison(LoadedMap map, const ComparisonOptions& opt,
                                         std::optional<Cell> start = {}, std::optional<Cell> goal = {});

/// The whole cost of a planner that needs Ob and E (needs_obstacle_fields): its
/// MapFields::compute_for_search() and then the search, timed `reps` >= 1 times.
TimingSummary time_fields_and_search(const GridMap& map, const SearchOptions& opt, Cell start, Cell goal, int reps);

/// A figure of the map with the named rows' paths (empty `names`: every row of the
/// table, in its order) in the paper's colours (traditional yellow, improved purple,
/// Bezier red, Reference [8] blue, Dijkstra green and dashed so that a path it shares
/// with another planner shows both), a start triangle and a goal circle; rows without
/// a path are left out. With `robot_radius_m` > 0 the no-go band (no_go_band) is
/// shaded grey. Axes: the paper's 1-based cells on maps up to 64 cells a side ("x
/// [cell]"), else metres ("x [m]"). The figure points at `runs.map.grid`, which must
/// outlive it.
Figure comparison_figure(const PlannerComparison& runs, const std::vector<std::string>& names,
                         const std::string& title, double robot_radius_m = 0.0);

/// The free cells a robot's centre may not enter when it is a disc of radius
/// `robot_radius_m` (closer than R to an obstacle or the map's edge: the planner's
/// configuration space, search/config_space.hpp), as a heat layer of one value shaded
/// light grey with the legend entry "no-go for R = ... m" (no entry when no cell is
/// shaded; R <= 0: an empty layer). The same band `chargenav plan --figure` draws.
HeatLayer no_go_band(const GridMap& map, const DistanceField& clearance, double robot_radius_m);

/// The cells the map file marks as unknown space (LoadedMap::unknown: a ROS map's
/// pixels between free_thresh and occupied_thresh), filled in colors::unknown_space
/// with the legend entry "unknown space (in the map file)", so that unexplored space
/// is not mistaken for a wall. Empty (and no legend entry) when the file has none.
CellLayer unknown_space_layer(const LoadedMap& map);

}  // namespace chargenav
