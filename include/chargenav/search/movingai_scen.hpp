#pragma once
/// MovingAI scenario files (`.scen`, N. Sturtevant, "Benchmarks for Grid-Based
/// Pathfinding", IEEE TCIAIG 2012) and a runner that checks our A* against them.
///
/// Part of the search library (link chargenav::search): the runner plans.
///
/// Format: a `version 1` line, then one tab-separated line per problem:
/// bucket, map, map width, map height, start x, start y, goal x, goal y, optimal
/// length. x = column, y = row counted from the TOP (MovingAI); the map field may
/// carry a folder (`maps/dao/arena.map`). Lines need not be sorted by bucket.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "chargenav/grid/grid_map.hpp"
#include "chargenav/search/planner.hpp"

namespace chargenav {

struct ScenProblem {
  int bucket = 0;
  std::string map;        ///< the map field as written (may carry a folder)
  int map_width = 0;      ///< the map size the problem was made for
  int map_height = 0;
  Cell start;             ///< in GridMap cells (row 0 at the bottom): y = map_height - 1 - y_file
  Cell goal;
  Cell start_file;        ///< as written (row 0 at the top)
  Cell goal_file;
  double optimal = 0.0;   ///< optimal length in cells (8-connected, sqrt 2 diagonals, no corner cutting)
  /// How far a correct length may differ from `optimal`: half a unit in the last
  /// place the file's printing keeps (see parse_scenarios), plus float slack.
  double tolerance = 0.0;
  std::string source;     ///< the file it came from
  int line = 0;           ///< 1-based line in that file
};

/// Reads a `.scen` file. Throws ParseError(file, line, what) on a missing or
/// unknown version line, a line without 9 tab-separated fields, a field that is
/// not a number (naming the field), a non-positive map size, a start/goal outside
/// the stated map size, or a negative/non-finite optimal length.
std::vector<ScenProblem> load_scenarios(const std::string& path);
/// The same from text (`name` is used in error messages).
///
/// The tolerance of each optimal length is derived from how the file prints
/// numbers. With d = digits printed after the point:
/// - fixed-decimal files (every value printed with the same d > 0, e.g. the
///   MAPF-set's "%.8f"): tol = 0.5 * 10^-d;
/// - "%g"-style files (the 2011 sets: trailing zeros dropped, so d varies; S =
///   the most significant digits any value in the file shows): tol =
///   0.5 * 10^(e - S + 1), e = the decimal exponent of the value's leading
///   digit: half a unit in the S-th significant digit, plus one 32-bit float
///   ulp of the value (2^(floor(log2 v) - 23)): these files' lengths were stored
///   as floats before printing (den520d.map.scen line 588 prints 235.764 for the
///   true 235.764502, because float(235.764502) = 235.764496);
/// then + 1e-9 * max(1, optimal) of double slack for all files.
std::vector<ScenProblem> parse_scenarios(const std::string& text, const std::string& name = "<string>");

/// The file-name part of a scenario's map field ("maps/dao/arena.map" -> "arena.map").
std::string scen_map_file_name(const ScenProblem& p);

/// The MovingAI rule (8-connected, no corner cutting) for a planner whose lengths
/// are optimal: traditional (octile A*: movingai_options()), dijkstra, jps. Throws
/// InvalidInput naming the planner for improved and reference8 (their lengths are
/// not meant to be optimal, so a scenario check would only report mismatches).
SearchOptions scen_search_options(PlannerKind kind);

struct ScenRunOptions {
  /// The search every problem is run with; the MovingAI rule by default
  /// (traditional A*, octile, 8-connected, need_both; scen_search_options() for
  /// dijkstra or jps).
  SearchOptions search = movingai_options();
  /// Run problems first, first + stride, ... (stride >= 1) and at most max_problems (0 = all).
  std::size_t first = 0;
  std::size_t stride = 1;
  std::size_t max_problems = 0;
};

struct ScenMismatch {
  std::size_t index = 0;  ///< index into the problem vector
  std::string source;
  int line = 0;
  double expected = 0.0;
  double got = 0.0;  ///< our length in cells (length_m / res); NaN when no path was found
  double tolerance = 0.0;
  std::string detail;  ///< one readable sentence
};

struct ScenRunResult {
  std::size_t problems = 0;  ///< problems run
  std::vector<ScenMismatch> mismatches;
  double search_time_s = 0.0;  ///< sum of the searches' loop times (SearchStats::search_time_s)
  double total_time_s = 0.0;   ///< wall time of the whole run (path building, checks included)
  std::uint64_t expanded = 0;  ///< total expansions (jps: jump points expanded)
  double expansions_per_s = 0.0;  ///< expanded / search_time_s
};

/// Runs the selected problems on `map` with one Planner (one workspace) and
/// compares each path length, in cells, with the file's optimal within its
/// tolerance. Throws InvalidInput (naming file and line) when a problem's map
/// size differs from `map`'s, and lets Planner's InvalidInput through for a
/// start/goal that is blocked on this map.
ScenRunResult run_scenario(const GridMap& map, const std::vector<ScenProblem>& problems,
                           const ScenRunOptions& opt = {});

}  // namespace chargenav
