#pragma once
/// The sweep's outputs (docs/sweep.md, "Outputs"): CSV tables, a Markdown
/// summary, and metric-vs-density charts (render/chart.hpp), each written
/// atomically (core/atomic_file.hpp: a temporary file beside the target, then rename).
///
/// CSV conventions (RFC 4180): comma separated, one header row, a field is quoted
/// when it holds a comma, quote or line break; numbers in the shortest form that
/// reads back exactly (std::to_chars; wall-clock timings with 6 significant digits),
/// `inf` for infinity, an empty field for "no value" (NaN, e.g.
/// a CI of fewer than two values); booleans 0/1.
#include <string>
#include <string_view>
#include <vector>

#include "chargenav/experiments/sweep.hpp"
#include "chargenav/render/chart.hpp"

namespace chargenav {

/// One row per map x planner (SweepMapRow, same field names).
std::string sweep_maps_csv(const SweepResult& r);
/// One row per (size, density, planner): counts, rates with their Wilson bounds,
/// and per metric `<m>_n, <m>_mean, <m>_sd, <m>_lo, <m>_hi`.
std::string sweep_summary_csv(const SweepResult& r);
/// One row per (cell, comparison), then the pooled rows (size and density "all").
std::string sweep_paired_csv(const SweepResult& r);
/// One row per episode (SweepEpisodeRow); the header only when no episode ran.
std::string sweep_episodes_csv(const SweepResult& r);
/// One row per (scenario, preset).
std::string sweep_episode_summary_csv(const SweepResult& r);
/// Markdown: the configuration, the pooled paired comparisons, per-size tables of
/// every planner's means +- CI half-widths, the per-cell comparisons, episodes, warnings.
std::string sweep_summary_markdown(const SweepResult& r);

/// The metrics a chart can show against the obstacle density.
enum class SweepMetric {
  length_ratio,    ///< length / Dijkstra optimum
  length,          ///< m
  min_clearance,   ///< m
  collision_rate,  ///< %
  search_time,     ///< ms
  expanded,        ///< nodes
  turning_points,
  max_curvature,   ///< 1/m
  found_rate,      ///< % with Wilson bounds
};
/// "length_ratio", "length", "min_clearance", "collision_rate", "search_time",
/// "expanded", "turning_points", "max_curvature", "found_rate" (the file-name part).
std::string_view to_string(SweepMetric m) noexcept;
/// Parses those names; throws InvalidInput.
SweepMetric parse_sweep_metric(std::string_view name);

/// The chart of one metric: one line per planner (its paper colour: traditional
/// yellow, improved purple, bezier red, dijkstra blue, reference8 green), x =
/// obstacle density (%), y = the mean with its CI as error bars; one panel per map
/// size, or only `size` when it is > 0. Throws InvalidInput for a size not in the sweep
/// or a sweep without map rows.
Chart sweep_metric_chart(const SweepResult& r, SweepMetric metric, int size = 0);

/// The colour of a planner row in every chart.
Rgb sweep_planner_color(std::string_view planner, std::size_t index);

struct SweepOutputOptions {
  bool png = true;
  bool svg = true;
  std::vector<SweepMetric> charts = {SweepMetric::length_ratio, SweepMetric::min_clearance,
                                     SweepMetric::collision_rate, SweepMetric::search_time,
                                     SweepMetric::expanded, SweepMetric::max_curvature};
  int chart_size = 0;  ///< 0 = one panel per size; else only that size
};

/// Writes into `dir` (created if missing): sweep_maps.csv, sweep_summary.csv,
/// sweep_paired.csv, sweep_episodes.csv, sweep_episode_summary.csv, sweep_summary.md
/// and sweep_<metric>_vs_density.png/.svg (no charts without map rows). Every
/// text is built in memory before the first file is written; each file is written
/// atomically. Returns the paths written. Throws ParseError(path, 0, why) when a
/// file cannot be written.
std::vector<std::string> write_sweep_outputs(const SweepResult& r, const std::string& dir,
                                             const SweepOutputOptions& opt = {});

}  // namespace chargenav
