#pragma once
/// The planners as rows of one registry (docs/search.md, "Adding a planner").
///
/// A row says what a planner is called, its defaults, whether it reads the
/// precomputed obstacle fields (Ob and E), its own option checks and how it runs
/// one query. The built-in planners (traditional, improved, dijkstra, reference8,
/// jps) are rows of src/search/planner_rows.cpp; a user adds a row from outside the
/// library with PlannerRegistry::add() and selects it with
/// SearchOptions::registered_planner. Every query, the CLI's and Python's included,
/// goes through the row: Planner, plan_with_workspace() and the plan pipeline
/// (pipeline/plan_pipeline.hpp) look it up once and call its `run` once per query,
/// never per expansion (the built-in rows pick a statically dispatched
/// instantiation of the A* engine inside `run`, search/engine.hpp).
#include <array>
#include <functional>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "chargenav/grid/grid_map.hpp"
#include "chargenav/search/planner.hpp"

namespace chargenav {

class SearchWorkspace;  // search/workspace.hpp

/// What a row's `run` gets for one query. The endpoints have been checked (on the
/// map, free; for R > 0 their clearance, unless escaped) and `fields` is non-null
/// when the row needs them.
struct PlannerQuery {
  const GridMap* map = nullptr;   ///< the map as given (cell centres, the resolution)
  /// What to search: the map, or for robot_radius_m > 0 its configuration space
  /// (search/config_space.hpp), where a blocked cell is one the robot's centre may not enter.
  const GridMap* grid = nullptr;
  const MapFields* fields = nullptr;  ///< Ob and E (rows with needs_fields), else possibly null
  const SearchOptions* options = nullptr;
  Cell start{}, goal{};
  CornerRule corner = CornerRule::allow;  ///< effective_corner_rule(*options)
  SearchWorkspace* workspace = nullptr;   ///< scratch state reused across queries
};

/// What a row's `run` returns; the path itself goes into the `cells` argument
/// (start..goal inclusive, neighbouring cells of `grid` or any free cells joined
/// by straight segments).
struct PlannerOutput {
  bool found = false;
  PlanStatus status = PlanStatus::no_path;
  double cost = 0.0;  ///< the cost the planner minimised (PlanResult::cost)
  /// The path's length (m) when the planner summed it; NaN (default): the sum of the
  /// straight segments between the cells' centres.
  double length_m = std::numeric_limits<double>::quiet_NaN();
  SearchStats stats;
};

/// One planner. Only `name` and `run` are required.
struct PlannerRow {
  std::string name;   ///< registry key (the built-ins: to_string(PlannerKind))
  std::string label;  ///< what a figure's legend calls it ("traditional A*", "JPS"); empty: name
  /// Colour of its path in figures, red, green, blue in [0, 1] (render/figure.hpp's
  /// Rgb; the default is colors::blue).
  std::array<double, 3> colour{0.000, 0.447, 0.741};
  /// Whether `run` reads MapFields' Ob and E (the improved planner): MapFields::compute
  /// then computes them, and a Planner refuses fields without them.
  bool needs_fields = false;
  /// The planner's defaults: `paper` true for the paper's literal reading
  /// (paper_options), false for the default one (default_options). Null: SearchOptions{}
  /// with `planner` kept as the registry has it.
  std::function<SearchOptions(bool paper)> defaults;
  /// Checks what the declared options cannot say alone (e.g. JPS's one move rule);
  /// throws InvalidInput in the one message form (option_error). May be null.
  std::function<void(const SearchOptions&)> validate;
  /// Checks the endpoints on `q.grid` when it is a configuration space (robot_radius_m
  /// > 0: it may block an endpoint the map leaves free), before the result is reset (a
  /// throw leaves a caller's result as it was). May be null.
  std::function<void(const PlannerQuery& q)> check;
  /// One query: writes the path into `cells` when found.
  std::function<PlannerOutput(const PlannerQuery& q, std::vector<Cell>& cells)> run;
};

/// The planners by name. The built-in rows are there from the start; add() takes
/// more. Register before planning on other threads: add() is locked, but a
/// Planner keeps a pointer to its row (rows are never removed or moved).
class PlannerRegistry {
 public:
  static PlannerRegistry& instance();
  /// Adds a row; throws InvalidInput for an empty name, a missing `run`, or a name
  /// already registered (the built-ins included).
  const PlannerRow& add(PlannerRow row);
  /// The row named `name`, or null.
  const PlannerRow* find(std::string_view name) const;
  /// The row of a built-in planner (no lookup by name).
  static const PlannerRow& builtin(PlannerKind kind);
  /// The row `opt` selects: opt.registered_planner when set (InvalidInput naming it
  /// and the registered names when unknown), else the built-in opt.planner.
  const PlannerRow& row_for(const SearchOptions& opt) const;
  /// Every name, built-ins first, in registration order.
  std::vector<std::string> names() const;

 private:
  PlannerRegistry() = default;
};

/// PlannerRegistry::instance().row_for(opt).
const PlannerRow& planner_row(const SearchOptions& opt);

/// The options a registered planner starts from: its row's defaults (paper or
/// default reading) with registered_planner set to its name. InvalidInput when unknown.
SearchOptions registered_options(std::string_view name, bool paper = false);

}  // namespace chargenav
