#pragma once
/// Global planners: one A* engine (search/engine.hpp) configured by policies.
///
/// `traditional`, `improved`, `dijkstra` and `reference8` are *configurations*
/// of the same loop (cost, heuristic and evaluation policies), not copies of it.
/// docs/search.md gives every planner's definition, defaults and provenance.
///
/// Units: every cost, heuristic and length is in world metres; a cardinal move
/// costs `res` and a diagonal `res * sqrt(2)` (res = GridMap::resolution()).
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "chargenav/core/geometry.hpp"
#include "chargenav/core/options.hpp"
#include "chargenav/grid/fields.hpp"
#include "chargenav/grid/grid_map.hpp"

namespace chargenav {

enum class Connectivity { four, eight };

/// When a diagonal move is allowed next to obstacles.
enum class CornerRule {
  allow,      ///< always (a diagonal may graze an obstacle's corner)
  need_both,  ///< both adjacent cardinal cells free (MovingAI's "no corner cutting")
  need_one,   ///< at least one adjacent cardinal cell free (no squeezing between two diagonal obstacles)
};

/// Heuristic H(n) to the goal, in metres (cell distances times the resolution).
enum class Heuristic {
  manhattan,  ///< |dx| + |dy| (SPEC Eq. 2; over-estimates on 8-connected grids)
  octile,     ///< max + (sqrt2 - 1) min: exact 8-connected free-space distance (admissible)
  euclidean,  ///< sqrt(dx^2 + dy^2) (admissible, less informed than octile)
  chebyshev,  ///< max(|dx|, |dy|) (admissible)
  zero,       ///< 0 (Dijkstra)
};

/// The built-in planners, each a row of the planner registry (search/planner_registry.hpp,
/// src/search/planner_rows.cpp); a program adds its own rows there.
/// `jps`: Jump Point Search (search/jps.hpp), the uniform-cost octile grid without
/// corner cutting only (8-connected, need_both, octile H): the same optimal lengths as
/// traditional A* with those options, expanding only jump points.
enum class PlannerKind { traditional, improved, dijkstra, reference8, jps };

/// Where the obstacle influence of Eq. 4 enters (SPEC Reading).
enum class ObPlacement {
  heuristic,  ///< literal Eq. 4: F = G + w1 H + w2 Ob (biases expansion order only)
  cost,       ///< w2 Ob accumulated along G: a move of length l into v costs l (1 + w2(v) Ob(v))
};

/// Which reading of the progress P (SPEC Eq. 8).
enum class ProgressReading {
  remaining_ratio,      ///< P = d(n,goal)/d(start,goal) (default; matches the prose)
  one_minus_remaining,  ///< P = 1 - d(n,goal)/d(start,goal) (the typeset formula)
};

/// Options of the improved evaluation function (SPEC Eq. 3-8). Defaults follow the SPEC.
struct ImprovedOptions {
  double w_base1 = 1.0;   ///< Eq. 5
  double w_base2 = 1.0;   ///< Eq. 5
  double delta_w = 0.2;   ///< Eq. 5
  double w1_min = 0.5, w1_max = 2.0;  ///< bounds on w1 (the paper gives none)
  double w2_min = 0.0, w2_max = 2.0;  ///< bounds on w2 (the paper gives none)
  double density_radius_m = 2.0;      ///< r of Eq. 7 (the paper gives none)
  /// How Ob is computed (Eq. 3): the struct's defaults are the literal all-cells
  /// sum; default_options(improved) sets the physical-units reading (area_fraction,
  /// 1 m truncation, the edge counted). E (Eq. 7) counts the cells outside the map
  /// as obstacles exactly when ob.outside_is_obstacle does.
  ObstacleInfluenceOptions ob;
  ObPlacement ob_placement = ObPlacement::heuristic;
  ProgressReading progress = ProgressReading::remaining_ratio;
  /// lambda: Ob enters as lambda * Ob. Placement cost: dimensionless, a move of
  /// length l into n costs l (1 + w2 lambda Ob(n)); placement heuristic: metres
  /// added to F per unit of Ob. 1 (the literal Eq. 4) by default.
  double ob_scale = 1.0;
};

/// Options of `reference8`, our reading of Erke et al. (2020), "An improved
/// A-Star based path planning algorithm for autonomous land vehicles", Int. J.
/// Adv. Robotic Systems 17(5), doi:10.1177/1729881420962263: a guideline-based
/// heuristic, F = G + w H + k D(n, guideline) (docs/search.md says what it is and
/// is not).
struct Reference8Options {
  /// k: weight (per metre of distance) of the node's distance to the guideline.
  double guideline_weight = 1.0;
  /// The guideline as a world polyline (>= 2 points). Empty (default): the
  /// straight segment from the start cell's centre to the goal cell's centre,
  /// the guideline a global plan without human input gives.
  std::vector<Vec2> guideline;
};

/// What a planner does with a start or goal that is free but closer than the
/// robot radius to an obstacle or the map edge (robot_radius_m > 0).
enum class EndpointPolicy {
  /// InvalidInput naming the point and its clearance (default: a robot placed
  /// there already overlaps an obstacle, or the goal pose cannot be reached safely).
  reject,
  /// Plan out of it, as Nav2's planners do: the free cells within
  /// robot_radius_m + 2 cells of that endpoint are let into the configuration
  /// space, so the path leaves the tight spot by the shortest way. The part of
  /// the path inside that carved zone keeps less than the radius (reported as
  /// PlanResult::endpoint_clearance_m).
  escape,
};

struct SearchOptions {
  PlannerKind planner = PlannerKind::traditional;
  /// The name of a planner registered from outside the library (PlannerRegistry::add,
  /// search/planner_registry.hpp); empty (default): the built-in `planner`. Not a
  /// declared option: a program that registers a planner selects it in code
  /// (registered_options()).
  std::string registered_planner;
  Connectivity connectivity = Connectivity::eight;
  CornerRule corner_rule = CornerRule::allow;
  Heuristic heuristic = Heuristic::manhattan;
  double heuristic_weight = 1.0;  ///< plain multiplier w on H (traditional, dijkstra, reference8)
  ImprovedOptions improved;       ///< used by `improved` only
  Reference8Options reference8;   ///< used by `reference8` only
  /// Radius R (m) of the disc robot the path is planned for. 0 (default): a point
  /// (the paper's grids). R > 0: the search runs on the configuration space: a
  /// free cell is usable only when its centre keeps >= R from every obstacle
  /// square (the exact DistanceField) and from the map's edge; unknown cells are
  /// obstacles or not as the map was loaded (`--unknown`). NB: on the
  /// configuration space every diagonal needs both side cells usable (the
  /// corner rule is raised to need_both), which makes every segment of the grid
  /// path keep R exactly (docs/search.md "Planning for the robot's size").
  double robot_radius_m = 0.0;
  EndpointPolicy endpoints = EndpointPolicy::reject;
  /// Cut-offs (Nav2's max_iterations / max_planning_time): stop after this many
  /// expansions (0 = unlimited) or this much wall time (s; 0 = unlimited). A
  /// search that stops returns found = false with status max_expansions / timeout.
  std::uint64_t max_expansions = 0;
  double timeout_s = 0.0;
  /// Time each query into SearchStats::search_time_s (two steady_clock reads, ~28 ns
  /// each on this machine: about 18 % of a 0.3 us JPS query on a small map, 2 % of a
  /// 3 us A* query). false: search_time_s stays 0, for callers that plan many tiny
  /// queries and time them as a batch. A timeout reads the clock regardless. NB: a
  /// setting of the program, not of the plan: not a declared option (no flag, no
  /// scenario key, not in the JSON), and a planner or reading selection keeps it.
  bool measure_time = true;
};

/// The corner rule a search actually uses: `opt.corner_rule`, raised to need_both
/// when robot_radius_m > 0 (see SearchOptions::robot_radius_m).
CornerRule effective_corner_rule(const SearchOptions& opt) noexcept;

/// Search statistics.
struct SearchStats {
  std::uint64_t expanded = 0;   ///< nodes popped and expanded
  std::uint64_t generated = 0;  ///< successors pushed (new or improved)
  double search_time_s = 0.0;   ///< wall time of the search loop only (steady_clock)
};

/// How a query ended.
enum class PlanStatus {
  found,           ///< a path was found
  no_path,         ///< the open list emptied: the goal is unreachable for this robot
  max_expansions,  ///< SearchOptions::max_expansions reached first
  timeout,         ///< SearchOptions::timeout_s reached first
  /// The start or goal keeps less than the robot radius (EndpointPolicy::reject):
  /// only from queries that report it as a result (QueryInputs::endpoint_errors_as_results);
  /// the others throw InvalidInput with the same message.
  endpoint_rejected,
};
std::string_view to_string(PlanStatus s);

/// Where a path for the robot's disc cannot pass (filled when status is no_path
/// with robot_radius_m > 0): the route from start to goal over free cells that
/// keeps the most clearance (a widest-path search), and its narrowest point.
struct Bottleneck {
  bool reachable = false;   ///< the goal is reachable at all for a point robot
  double clearance_m = 0.0; ///< the narrowest point's clearance (cell centre to obstacle or edge)
  Vec2 point{};             ///< that cell's centre (world m)
  /// Approximate width (m) of that passage: 2 * clearance_m + one cell (the cell
  /// centre can lie up to half a cell off the passage's middle on each side).
  double width_m = 0.0;
};

struct PlanResult {
  bool found = false;
  PlanStatus status = PlanStatus::no_path;
  std::string message;           ///< why not found (empty when found)
  Bottleneck bottleneck;         ///< where the robot does not fit (status no_path, R > 0)
  /// Smallest distance (m) from a path cell's centre to the nearest obstacle or the map
  /// edge: >= R except inside the zones carved by EndpointPolicy::escape; +inf when
  /// unknown (R = 0). NB: a centre distance, not a clearance (docs/metrics.md: every
  /// `*_clearance_m` is measured beyond the robot).
  double path_min_cell_centre_distance_m = std::numeric_limits<double>::infinity();
  /// The start and goal cells' centre distances (m, edge counted; R > 0 only, else +inf).
  double start_centre_distance_m = std::numeric_limits<double>::infinity();
  double goal_centre_distance_m = std::numeric_limits<double>::infinity();
  std::vector<Cell> cells;       ///< start..goal inclusive
  std::vector<Vec2> path;        ///< cell centres in world metres
  double cost = 0.0;             ///< G(goal): the path cost the search minimised
  double length_m = 0.0;         ///< geometric length of `path`
  SearchStats stats;
};

// --- names (for the CLI and configuration files) ---
std::string_view to_string(PlannerKind kind);
std::string_view to_string(Connectivity c);
std::string_view to_string(CornerRule r);
std::string_view to_string(Heuristic h);
std::string_view to_string(ObPlacement p);
std::string_view to_string(ProgressReading p);
/// Parses "traditional", "improved", "dijkstra", "reference8", "jps"; throws InvalidInput.
PlannerKind parse_planner_kind(std::string_view name);
/// "4"/"four", "8"/"eight".
Connectivity parse_connectivity(std::string_view name);
/// "allow", "need_both", "need_one".
CornerRule parse_corner_rule(std::string_view name);
/// "manhattan", "octile", "euclidean", "chebyshev", "zero".
Heuristic parse_heuristic(std::string_view name);
/// "heuristic", "cost".
ObPlacement parse_ob_placement(std::string_view name);
/// "reject", "escape".
EndpointPolicy parse_endpoint_policy(std::string_view name);
std::string_view to_string(EndpointPolicy p);
/// "remaining_ratio", "one_minus_remaining".
ProgressReading parse_progress_reading(std::string_view name);

/// The defaults of each planner (docs/search.md):
/// - traditional: 8-connected, corner rule allow, Manhattan, w = 1 (SPEC Eq. 1-2).
/// - improved: Eq. 3-8 in physical units (docs/search.md "The physical-units
///   reading"): 8-connected, need_both, octile H; Ob = the area_fraction reading
///   truncated at kPhysicalRadiusM with the map edge counted, placed in the cost
///   with lambda = kPhysicalObScale; E with r = kPhysicalRadiusM, edge counted. Means the same on a
///   0.03 m SLAM map as on the paper's 1 m grid. paper_options() has the literal form.
/// - dijkstra: 8-connected, allow, zero heuristic.
/// - reference8: 8-connected, allow, Manhattan, guideline weight 1.
/// - jps: 8-connected, need_both, octile, w = 1 (the only move rule and H it supports).
SearchOptions default_options(PlannerKind kind);
/// The paper's literal configuration of each planner, as the reproduction of its
/// Tables 1-5 uses it. Today identical to default_options() except for `improved`,
/// whose literal Eq. 3-8 (Ob summed over every obstacle cell, per cell, in F) is
/// kept here while default_options() gives the physical-units reading.
SearchOptions paper_options(PlannerKind kind);

/// lambda of the physical-units reading (ImprovedOptions::ob_scale): a metre driven
/// where the weighted obstacle share of the surrounding disc is Ob costs
/// 1 + w2 lambda Ob metres (docs/search.md says how it was chosen).
inline constexpr double kPhysicalObScale = 6.0;
/// Ob's truncation radius and E's r (m) in the physical-units reading.
inline constexpr double kPhysicalRadiusM = 1.5;
/// The MovingAI benchmark rule: traditional A*, octile, 8-connected, need_both.
SearchOptions movingai_options();

/// Checks every option and throws InvalidInput naming the field
/// ("search.improved.w1_min: expected a non-negative number, got -1") and the value: NaN/infinite/negative weights, min > max
/// bounds, a non-positive density radius, a guideline with fewer than 2 points;
/// for `jps`, any connectivity but 8, corner rule but need_both (when R = 0) or H but octile.
void validate(const SearchOptions& opt);

/// The declared options of SearchOptions (core/options.hpp): one spelling for the
/// scenario files' `global:` keys, the CLI flags (`--w1-min`, `--density-radius-m`, ...)
/// and the JSON of `plan --json` and traces; defaults read from
/// default_options(improved). `planner` and `reading` are selectors: they reset the
/// other options to that planner's defaults first (keeping robot_radius_m, endpoints
/// and the cut-offs).
const OptionSet<SearchOptions>& search_option_set();

/// True when the planner reads Ob and E (its registry row's needs_fields: the improved planner).
bool needs_obstacle_fields(const SearchOptions& opt);

}  // namespace chargenav

namespace chargenav {

/// The fields a planner reads, computed once per map and shared read-only
/// between planners and queries.
struct MapFields {
  DistanceField clearance;      ///< exact clearance (filled by compute())
  ObstacleInfluence influence;  ///< Ob of Eq. 3 (improved only)
  ObstacleDensity density;      ///< E of Eq. 7 (improved only)
  /// The per-cell constants of the improved F, interleaved so the hot loop reads
  /// one 16-byte record per successor instead of two arrays (improved only).
  struct ImprovedTerms {
    double exp_neg_e2;  ///< exp(-E^2): the E factor of Eq. 6 (border entries 1)
    double ob;          ///< ob_scale * Ob of Eq. 3 (border entries 0)
  };
  /// ImprovedTerms per padded index.
  std::vector<ImprovedTerms> improved_terms;
  /// The options Ob was computed with, so a Planner can refuse mismatched fields.
  ObstacleInfluenceOptions influence_options;
  double ob_scale = 1.0;  ///< ImprovedOptions::ob_scale folded into improved_terms
  std::size_t padded_size = 0;  ///< GridMap::padded_size() of the map they belong to
  /// GridMap::fingerprint() of the map they were computed for (0: not recorded, e.g.
  /// fields assembled by hand). A Planner refuses fields whose fingerprint is set and
  /// differs from its map's: same-size fields of another map would be read silently.
  std::uint64_t map_fingerprint = 0;

  /// Computes clearance always, and Ob, E and the improved terms with the options of
  /// `opt.improved` when `opt.planner` needs them. Throws InvalidInput for bad options.
  static MapFields compute(const GridMap& map, const SearchOptions& opt);
  /// Only what the planner reads (no clearance); what Planner does with fields = null.
  static MapFields compute_for_search(const GridMap& map, const SearchOptions& opt);
  bool has_obstacle_fields() const noexcept { return !improved_terms.empty(); }
  /// Local update of Ob, E and the improved terms after `new_obstacles` became obstacle
  /// cells of `map` (the map after the change; every listed cell free before): Ob and E
  /// by their own update()s, the improved terms refolded in the box the two radii reach
  /// around the new cells, the fingerprint taken again. Equal to compute_for_search() on
  /// the changed map within Ob's documented tolerance (E and so exp(-E^2) exactly): a
  /// re-plan after a sensed obstacle costs the new cells' discs, not the map's FFT
  /// (issue 24; bench_realmap BM_Replan). The clearance is not touched (the caller's
  /// KnownMap keeps its own). Throws InvalidInput as ObstacleInfluence::update, or when
  /// the fields have no obstacle fields.
  void update(const GridMap& map, std::span<const Cell> new_obstacles);
};

class SearchWorkspace;  // search/workspace.hpp

/// Plans one query with a caller-owned workspace (reused across queries and maps,
/// so nothing is reallocated once it has grown). `fields` must be non-null and
/// computed for this map when `needs_obstacle_fields(opt)`. Same contract as
/// Planner::plan(); validates `opt` first.
PlanResult plan_with_workspace(const GridMap& map, const MapFields* fields, const SearchOptions& opt,
                               Cell start, Cell goal, SearchWorkspace& ws);

/// Everything one query reads besides its options, for callers that keep their own
/// state across queries and maps (the plan pipeline, pipeline/plan_pipeline.hpp).
struct QueryInputs {
  const GridMap* map = nullptr;           ///< required
  const MapFields* fields = nullptr;      ///< required when needs_obstacle_fields(opt); trusted to be this map's
  const DistanceField* clearance = nullptr;  ///< this map's DistanceField; required when robot_radius_m > 0
  SearchWorkspace* workspace = nullptr;   ///< required
  /// Storage for the configuration space (robot_radius_m > 0), reused across queries;
  /// null: a temporary.
  GridMap* cspace = nullptr;
  /// *cspace already is the configuration space of this map for opt.robot_radius_m
  /// (a query carves its escape zones and restores them); false: it is rebuilt.
  bool cspace_ready = false;
  /// A start or goal too close for the radius (EndpointPolicy::reject) ends the query
  /// with status endpoint_rejected and the message plan() would throw, instead of the throw.
  bool endpoint_errors_as_results = false;
};

/// One query into `out` (reset as Planner::plan(start, goal, out) does). Validates
/// `opt`; throws InvalidInput for endpoints off the map or blocked (and, unless
/// in.endpoint_errors_as_results, too close for the radius).
void plan_query(const QueryInputs& in, const SearchOptions& opt, Cell start, Cell goal, PlanResult& out);

/// A planner bound to one map: owns its search workspace, so repeated queries do
/// not reallocate. Not thread-safe; use one Planner per thread over a shared map.
/// NB: the map (and `fields`, when given) must outlive the Planner.
class Planner {
 public:
  /// `fields` may be null, in which case the planner computes and owns what it needs.
  /// Validates the options (NaN or negative weights, bad bounds) and throws InvalidInput;
  /// also when given fields that belong to another map or lack what the planner needs.
  Planner(const GridMap& map, const SearchOptions& opt, const MapFields* fields = nullptr);
  ~Planner();
  Planner(Planner&&) noexcept;
  Planner& operator=(Planner&&) noexcept;

  /// Plans from start to goal (cells). Throws InvalidInput when start or goal is
  /// off the map or blocked; returns found = false (with a message) when the goal
  /// is unreachable. Never hangs: the search ends when the open list empties.
  PlanResult plan(Cell start, Cell goal);
  /// The same query into a caller's result, for repeated queries: `out` is reset
  /// (every field as a fresh PlanResult has it) and its vectors and message keep
  /// their capacity, so once they have grown to the longest path a query allocates
  /// nothing (the lean door: plan() above is this with a fresh result). The cells
  /// are written in place (one sizing, no growth), the world points and the length
  /// in one pass. Same result, field by field, as plan(). When it throws (the
  /// InvalidInput cases of plan()), `out` is left as it was.
  void plan(Cell start, Cell goal, PlanResult& out);
  /// The same from world points (each must lie inside the map; the cell containing it is used).
  PlanResult plan_world(Vec2 start, Vec2 goal);
  /// plan_world() into a caller's result (as plan(start, goal, out)).
  void plan_world(Vec2 start, Vec2 goal, PlanResult& out);
  const SearchOptions& options() const noexcept;
  const GridMap& map() const noexcept;
  /// Replaces the planner's scratch state by `ws` (e.g. one reserved for this map on
  /// another thread: SearchWorkspace::reserve). Results never depend on it.
  void set_workspace(SearchWorkspace&& ws);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One-shot convenience: builds a Planner and plans once.
PlanResult plan_path(const GridMap& map, Cell start, Cell goal, const SearchOptions& opt);

}  // namespace chargenav
