#pragma once
/// The static-planning experiments of the paper (Tables 1-4, Figures 2, 4-7) as
/// reusable runs: every planner plus the Bezier row on one map, measured with the
/// one metrics module. Used by `reproduce`; `compare` prints the same rows.
#include <optional>
#include <string>
#include <vector>

#include "chargenav/experiments/stats.hpp"
#include "chargenav/render/figure.hpp"
#include "cli_common.hpp"

namespace chargenav::cli {

/// One row of a comparison: a planner (or "bezier") on one map.
struct RunRow {
  std::string name;  ///< reference8, traditional, improved, dijkstra, bezier
  bool found = false;
  std::string message;
  std::vector<Vec2> path;
  PathMetrics metrics;
  double time_s = 0.0;  ///< search time: timing.median_s (bezier: improved search + smoothing)
  /// The search (bezier: smoothing) repeated `reps` times: median, min, max.
  TimingSummary timing;
  /// Improved only: MapFields (Ob, E and the terms) computed and the search run, repeated.
  std::optional<TimingSummary> timing_with_fields;
  std::uint64_t expanded = 0;
  std::optional<SmoothResult> smooth;
};

struct MapRuns {
  LoadedMap map;
  MapFields fields;
  Cell start, goal;
  std::vector<RunRow> rows;
  const RunRow* find(const std::string& name) const;
};

/// Runs reference8, traditional, improved, dijkstra and the Bezier smoothing of the
/// improved path on `map` between its S and G marks (or the given cells). Every
/// search (and the smoothing) runs `reps` >= 1 times; times are their medians.
MapRuns run_all_planners(LoadedMap map, const PlannerArgs& planner, const MetricArgs& metrics,
                         const SmoothArgs& smooth, std::optional<Cell> start = {}, std::optional<Cell> goal = {},
                         int reps = 1);

/// A figure of the map with the given rows' paths in the paper's colours
/// (traditional yellow, improved purple, Bezier red, ...), start triangle, goal circle.
Figure paths_figure(const MapRuns& runs, const std::vector<std::string>& names, const std::string& title);
/// Renders `fig` to PNG and SVG: `stem`.png and `stem`.svg.
void render_png_svg(const Figure& fig, const std::string& stem);

}  // namespace chargenav::cli
