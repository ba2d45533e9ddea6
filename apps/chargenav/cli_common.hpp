#pragma once
/// Shared pieces of the chargenav command-line program: option groups that several
/// subcommands use, map loading, coordinate parsing, and output helpers. The CLI
/// only parses, calls the library and prints; no algorithm lives here.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "chargenav/grid/map_io.hpp"
#include "chargenav/metrics/path_metrics.hpp"
#include "chargenav/search/planner.hpp"
#include "chargenav/smooth/smoother.hpp"
#include "sim/sim_json.hpp"  // the JSON of scenarios, results and traces (not installed)

namespace chargenav::cli {

/// A subcommand's action, run after parsing. Returns the process exit code.
using Action = std::function<int()>;

/// Exit codes (documented in docs/cli.md).
inline constexpr int kExitOk = 0;
inline constexpr int kExitError = 2;   ///< bad input: file, option or value
inline constexpr int kExitNoPath = 3;  ///< valid input, but the goal is unreachable / the run failed

/// Map-loading flags shared by every command that reads a map.
struct MapArgs {
  std::string path;
  std::string unknown = "blocked";
  double npy_resolution = 0.15;
  void add(CLI::App& app);
  LoadedMap load() const;
};

/// Planner flags: --planner plus every option of SearchOptions/ImprovedOptions.
/// Unset flags keep default_options(planner).
struct PlannerArgs {
  std::string planner = "improved";
  /// Which defaults: "physical" (default_options: what a real map needs) or
  /// "paper" (paper_options: the literal Eq. 3-8 of the paper's tables).
  std::string reading = "physical";
  std::optional<double> robot_radius;     ///< --robot-radius R: plan for a disc of radius R
  std::optional<std::string> footprint;   ///< --footprint L,W: plan for its circumscribed disc
  std::string endpoints = "reject";
  std::uint64_t max_expansions = 0;
  double timeout_s = 0.0;
  std::optional<std::string> heuristic, connectivity, corners, ob_placement, progress;
  std::optional<double> heuristic_weight, density_radius, ob_radius, w1_min, w1_max, w2_min, w2_max,
      w_base1, w_base2, delta_w, guideline_weight;
  void add(CLI::App& app, bool with_planner_flag = true);
  /// default_options(kind) (or paper_options) with the flags given on top (throws InvalidInput).
  SearchOptions options_for(PlannerKind kind) const;
  /// The disc radius planned for: --robot-radius, else the circumscribed radius of
  /// --footprint (half its diagonal: the disc that holds the rectangle at every
  /// heading, so a Mecanum base may turn anywhere on the path), else 0.
  double planning_radius() const;
  /// The --footprint rectangle, when given.
  std::optional<RectFootprint> rect_footprint() const;
};

/// Metric flags. Two radii, because the paper reports both a minimum safety
/// distance of the path line (0.5 m on 1 m cells for its improved A*) and a
/// non-zero collision rate, which a point robot cannot have (docs/metrics.md):
/// clearance is measured for the planning disc (--robot-radius / --footprint, default 0: the path line),
/// collisions for a disc of --cr-radius (default a quarter cell).
struct MetricArgs {
  /// The disc the clearance is measured for: set by the command to the planning
  /// radius (PlannerArgs::planning_radius), so a path is judged for the robot it
  /// was planned for. With a radius > 0 the map edge counts as an obstacle.
  double robot_radius = 0.0;
  std::optional<double> cr_radius;
  double sample_step = 0.0;
  void add(CLI::App& app);
  /// Options for the clearance metrics.
  MetricOptions options() const;
  /// Options for the collision metrics on `map` (radius: --cr-radius or res / 4).
  MetricOptions collision_options(const GridMap& map) const;
  /// measure_path() with the clearance radius, its collision figures replaced by
  /// those measured with the collision radius.
  PathMetrics measure(const GridMap& map, const DistanceField& field, const std::vector<Vec2>& path) const;
};

/// Smoothing flags (docs/smoothing.md).
struct SmoothArgs {
  std::string mode = "none";  ///< "none" or "bezier"
  SmoothOptions opt{};
  void add(CLI::App& app, bool with_mode_flag = true);
  bool enabled() const { return mode == "bezier"; }
  /// The smoother's options for a path planned for a disc of radius R: with R > 0
  /// it keeps R (not --smooth-clearance) and the map edge counts as an obstacle.
  SmoothOptions options_for_radius(double robot_radius_m) const;
};
nlohmann::json smooth_json(const SmoothResult& r);

/// On a fine map (< 0.5 m cells) without a robot size, tells the user on stderr that
/// the path is planned for a point (it may pass half a cell from walls).
void note_point_robot(const GridMap& map, double robot_radius_m);

/// Parses "X,Y" into two doubles; throws InvalidInput naming `what`.
Vec2 parse_xy(const std::string& text, const std::string& what);
/// Start/goal from flags: world metres, or with `cells` 0-based column,row;
/// falls back to the map file's own marks. Throws InvalidInput when neither exists.
Cell resolve_cell(const LoadedMap& map, const std::optional<std::string>& flag, bool cells,
                  const std::optional<Cell>& from_file, const std::string& what);

std::string describe_map(const LoadedMap& map);
std::string describe_options(const SearchOptions& opt);
nlohmann::json options_json(const SearchOptions& opt);
nlohmann::json path_json(const std::vector<Vec2>& path);
nlohmann::json metrics_json(const PathMetrics& m);
/// The metric settings echoed into JSON output.
nlohmann::json metric_settings_json(const MetricArgs& a, const GridMap& map);
/// A finite double, or null for +-inf/NaN (JSON has no infinity).
nlohmann::json num(double v);

/// Formats a double with `prec` decimals ("inf" for infinity).
std::string fmt(double v, int prec = 3);

/// A duration in seconds with 3 significant digits (search times span 1e-6..1 s).
std::string fmt_time(double seconds);

/// A plain aligned text table.
class Table {
 public:
  explicit Table(std::vector<std::string> header) : header_(std::move(header)) {}
  void row(std::vector<std::string> cells) { rows_.push_back(std::move(cells)); }
  std::string str() const;
  /// GitHub-flavoured Markdown.
  std::string markdown() const;

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

// Subcommand registration: each returns the action to run when chosen.
Action add_plan_command(CLI::App& app);
Action add_compare_command(CLI::App& app);
Action add_scen_command(CLI::App& app);
Action add_sweep_command(CLI::App& app);
Action add_reproduce_command(CLI::App& app);
Action add_simulate_command(CLI::App& app);
Action add_facility_command(CLI::App& app);

}  // namespace chargenav::cli
