#pragma once
/// Shared pieces of the chargenav command-line program: option groups that several
/// subcommands use, map loading, coordinate parsing, and output helpers. The CLI
/// only parses, calls the library and prints; no algorithm lives here.
#include <nlohmann/json.hpp>

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "chargenav/core/format.hpp"  // fmt, fmt_g: the one number formatter
#include "chargenav/core/table.hpp"   // Table: plain text and Markdown
#include "chargenav/experiments/planner_comparison.hpp"
#include "chargenav/grid/map_io.hpp"
#include "chargenav/metrics/metric_policy.hpp"
#include "chargenav/search/planner.hpp"
#include "chargenav/smooth/smoother.hpp"
#include "cli_options.hpp"  // also declares CLI::App (files that add flags include <CLI/CLI.hpp>)

namespace chargenav::cli {

/// A subcommand's action, run after parsing. Returns the process exit code.
using Action = std::function<int()>;

/// Exit codes (documented in docs/cli.md).
inline constexpr int kExitOk = 0;
inline constexpr int kExitError = 2;   ///< bad input: file, option or value
inline constexpr int kExitNoPath = 3;  ///< valid input, but the goal is unreachable / the run failed
/// `plan --smooth bezier`: a path was found, but the smoothed path breaks the
/// curvature limit (status curvature_limited_failed, or the grid path returned as
/// fallback_input) and --accept-curvature-violation was not given.
inline constexpr int kExitCurvature = 4;

/// Map-loading flags shared by every command that reads a map.
struct MapArgs {
  std::string path;
  std::string unknown = "blocked";
  double npy_resolution = 0.15;
  void add(CLI::App& app);
  /// Loads the map; for a ROS map, prints near_threshold_notes() to stderr as notes
  /// (pixels a grey level or two inside a threshold: why unexplored space may be free).
  LoadedMap load() const;
};

/// Planner flags: --planner, --reading and every SearchOptions option declared for the
/// CLI (search_option_set(): `--heuristic`, `--w1-min`, `--density-radius-m`,
/// `--robot-radius-m`, `--timeout-s`, ...), plus --footprint. Unset flags keep
/// default_options(planner) (paper_options with --reading paper).
struct PlannerArgs {
  std::string planner = "improved";
  /// Which defaults: "physical" (default_options: what a real map needs) or
  /// "paper" (paper_options: the literal Eq. 3-8 of the paper's tables).
  std::string reading = "physical";
  std::optional<std::string> footprint;   ///< --footprint L,W: plan for its circumscribed disc
  DeclaredFlags flags;                    ///< the declared options given
  void add(CLI::App& app, bool with_planner_flag = true);
  /// default_options(kind) (or paper_options) with the flags given on top (throws InvalidInput).
  SearchOptions options_for(PlannerKind kind) const;
  /// The disc radius planned for: --robot-radius-m, else the circumscribed radius of
  /// --footprint (half its diagonal: the disc that holds the rectangle at every
  /// heading, so a Mecanum base may turn anywhere on the path), else 0.
  double planning_radius() const;
  /// The --footprint rectangle, when given.
  std::optional<RectFootprint> rect_footprint() const;
};

/// Metric flags (--cr-radius, --sample-step) of the library's MetricPolicy
/// (metrics/metric_policy.hpp: the clearance for the planning disc, the collisions
/// for the collision disc).
struct MetricArgs {
  /// The clearance disc: set by the command to the planning radius
  /// (PlannerArgs::planning_radius), so a path is judged for the robot it was planned for.
  double robot_radius = 0.0;
  std::optional<double> cr_radius;
  double sample_step = 0.0;
  void add(CLI::App& app);
  MetricPolicy policy() const { return {robot_radius, cr_radius, sample_step}; }
  /// Options for the clearance metrics (validated).
  MetricOptions options() const { return policy().clearance_options(); }
};

/// Smoothing flags (docs/smoothing.md): --smooth none|bezier and every SmoothOptions
/// option declared for the CLI, as `--smooth-` + its name (smooth_option_set():
/// `--smooth-min-turning-radius-m`, `--smooth-sample-step-m`, ...).
struct SmoothArgs {
  std::string mode = "none";  ///< "none" or "bezier"
  SmoothOptions opt{};        ///< SmoothOptions{} with the flags given
  DeclaredFlags flags;
  void add(CLI::App& app, bool with_mode_flag = true);
  bool enabled() const { return mode == "bezier"; }
  /// The smoother's options for a path planned for a disc of radius R: with R > 0
  /// it keeps R (not --smooth-robot-radius-m) and the map edge counts as an obstacle.
  SmoothOptions options_for_radius(double robot_radius_m) const;
};
nlohmann::json smooth_json(const SmoothResult& r);

/// The planner comparison's options (experiments/planner_comparison.hpp) from the flags:
/// every planner of kComparedPlanners with the flags on top, the metric policy, and
/// the smoother's options for the planning radius. Used by `compare` and `reproduce`.
ComparisonOptions comparison_options(const PlannerArgs& planner, const MetricPolicy& metrics,
                                     const SmoothArgs& smooth, int reps = 1);

/// On a fine map (< 0.5 m cells) without a robot size, tells the user on stderr that
/// the path is planned for a point (it may pass half a cell from walls).
void note_point_robot(const GridMap& map, double robot_radius_m);

/// --start, --goal and --cells of the commands that plan between two cells.
struct EndpointArgs {
  std::optional<std::string> start, goal;
  bool cells = false;
  void add(CLI::App& app);
  /// The start and goal cells on `map` (resolve_cell; the map's S and G marks by default).
  std::pair<Cell, Cell> resolve(const LoadedMap& map) const;
};

/// Parses "X,Y" into two doubles; throws InvalidInput naming `what`.
Vec2 parse_xy(const std::string& text, const std::string& what);
/// Start/goal from flags: world metres, or with `cells` 0-based column,row;
/// falls back to the map file's own marks. Throws InvalidInput when neither exists.
Cell resolve_cell(const LoadedMap& map, const std::optional<std::string>& flag, bool cells,
                  const std::optional<Cell>& from_file, const std::string& what);

/// The map's file, size, resolution and obstacle share; for a ROS map also its image's
/// free / occupied / unknown pixel counts and how the unknown ones were read.
std::string describe_map(const LoadedMap& map);
/// One line: the robot the clearances are measured for (R, or the --footprint
/// rectangle and its circumscribed disc) and the clearance convention.
std::string describe_robot(double robot_radius_m, const std::optional<RectFootprint>& rect);
/// One line: the planner and its main options, by their declared names.
std::string describe_options(const SearchOptions& opt);
/// Every declared SearchOptions option (search_option_set(), the scenario files' spelling)
/// and effective_corner_rule: the library's search_options_json() text, parsed.
nlohmann::json options_json(const SearchOptions& opt);
nlohmann::json path_json(const std::vector<Vec2>& path);
nlohmann::json metrics_json(const PathMetrics& m);
/// The metric settings echoed into JSON output.
nlohmann::json metric_settings_json(const MetricPolicy& p, const GridMap& map);
/// A finite double, or null for +-inf/NaN (JSON has no infinity).
nlohmann::json num(double v);
/// A result as a JSON object, from its one field list (core/result_fields.hpp).
template <class T>
nlohmann::json fields_json(const T& r) {
  nlohmann::json j = nlohmann::json::object();
  for_each_field(r, [&](std::string_view name, const auto& v) {
    using V = std::decay_t<decltype(v)>;
    if constexpr (std::is_same_v<V, OrNull>) j[std::string(name)] = num(v.value);
    else if constexpr (std::is_same_v<V, std::string_view>) j[std::string(name)] = std::string(v);
    else j[std::string(name)] = v;
  });
  return j;
}

/// The rows {name, value} of `r`'s field list (for_each_field), for the text tables:
/// the same fields under the same names as fields_json. Reals with 6 significant
/// digits, flags yes/no, a non-finite OrNull as "-". `fixed_time_s`: a real whose name
/// ends in `time_s` (wall clock) with 6 decimals instead, so that the column's width does
/// not change from run to run with the clock (`plan`'s tables).
template <class T>
void add_field_rows(Table& t, const T& r, bool fixed_time_s = false) {
  for_each_field(r, [&](std::string_view name, const auto& v) {
    using V = std::decay_t<decltype(v)>;
    std::string text;
    if constexpr (std::is_same_v<V, OrNull>) text = v.finite() ? fmt_g(v.value, 6) : "-";
    else if constexpr (std::is_same_v<V, std::string_view>) text = std::string(v);
    else if constexpr (std::is_same_v<V, bool>) text = v ? "yes" : "no";
    else if constexpr (std::is_floating_point_v<V>)
      text = fixed_time_s && name.ends_with("time_s") ? fmt(v, 6) : fmt_g(v, 6);
    else text = std::to_string(v);
    t.row({std::string(name), text});
  });
}

// Subcommand registration: each returns the action to run when chosen.
Action add_plan_command(CLI::App& app);
Action add_compare_command(CLI::App& app);
Action add_scen_command(CLI::App& app);
Action add_sweep_command(CLI::App& app);
Action add_reproduce_command(CLI::App& app);
Action add_simulate_command(CLI::App& app);
Action add_facility_command(CLI::App& app);
Action add_viewer_command(CLI::App& app);

}  // namespace chargenav::cli
