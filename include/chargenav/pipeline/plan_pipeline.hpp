#pragma once
/// The one plan -> smooth -> measure pipeline (docs/search.md, "The plan pipeline"):
/// what `chargenav plan`, Python's Planner, the sweeps, the planner comparison and the
/// fused planner's global plan (fusion/fusion.hpp plan_global) all run.
///
/// A PlanPipeline is bound to one map and its clearance field and keeps, across
/// queries and re-bindings, its search workspace, the configuration space's storage
/// and the obstacle fields (Ob and E) it computed, so a re-plan allocates nothing
/// once they have grown. Every query goes through the planner's registry row
/// (search/planner_registry.hpp), a user's planner included. "No path" and an
/// endpoint too close for the radius are results (PlanResult::status), not throws.
#include <memory>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "chargenav/core/geometry.hpp"
#include "chargenav/grid/fields.hpp"
#include "chargenav/grid/grid_map.hpp"
#include "chargenav/metrics/metric_policy.hpp"
#include "chargenav/metrics/path_metrics.hpp"
#include "chargenav/search/planner.hpp"
#include "chargenav/smooth/smoother.hpp"

namespace chargenav {

class SearchWorkspace;  // search/workspace.hpp

/// The measure step: measure_path() with `clearance`, its collision figures
/// replaced by collision_stats() with `collision` (what MetricPolicy::measure does).
struct MeasureStep {
  MetricOptions clearance;
  MetricOptions collision;
  /// The step of a MetricPolicy on `map` (its clearance and collision options).
  static MeasureStep of(const MetricPolicy& policy, const GridMap& map);
};

/// A rectangle's smallest clearance along the path (min_footprint_clearance()).
struct FootprintStep {
  RectFootprint rect;
  MetricOptions options;
};

/// What a run does after the search (each step off unless set).
struct PipelineSteps {
  /// The exact start and goal (world m) put at the ends of the grid path, which
  /// otherwise runs between cell centres; a path of fewer than two points becomes
  /// {start, goal} (the fused planner: from the robot's pose to the goal).
  std::optional<std::pair<Vec2, Vec2>> exact_ends;
  std::optional<SmoothOptions> smooth;  ///< segmented Bezier smoothing of the grid path
  std::optional<MeasureStep> measure;   ///< metrics of the path returned
  std::optional<FootprintStep> footprint;
};

struct PipelineResult {
  PlanResult plan;              ///< the search; when not found nothing below is filled
  std::vector<Vec2> grid_path;  ///< plan.path, with PipelineSteps::exact_ends applied
  std::optional<SmoothResult> smoothing;
  /// The path to follow: smoothing->path when smoothed (the input itself for
  /// status fallback_input), else grid_path.
  std::vector<Vec2> path;
  /// Metrics of `path`, with the search's search_time_s and expanded.
  std::optional<PathMetrics> metrics;
  std::optional<double> footprint_min_clearance_m;
};

class PlanPipeline {
 public:
  /// `workspace`: a caller's search workspace to use (e.g. one per sweep thread;
  /// must outlive the pipeline); null: the pipeline owns one.
  explicit PlanPipeline(SearchWorkspace* workspace = nullptr);
  ~PlanPipeline();
  PlanPipeline(PlanPipeline&&) noexcept;
  PlanPipeline& operator=(PlanPipeline&&) noexcept;

  /// Plans on `map` with its DistanceField `clearance` (both borrowed: they must
  /// outlive the queries; a map changed in place is bound again). The obstacle fields
  /// computed for the previous binding are kept and updated locally when the map has
  /// the same size and origin and only gained obstacle cells since, fewer than 1 % of
  /// its cells (a re-plan after a sensed obstacle: MapFields::update); otherwise they
  /// are dropped and computed again when next needed. Shared ones are dropped. The workspace and the configuration space's
  /// storage are kept.
  void bind(const GridMap& map, const DistanceField& clearance);
  /// How many bind()s kept the obstacle fields and updated them in place (tests,
  /// diagnostics: a re-plan after a sensed obstacle should count one).
  std::size_t obstacle_field_updates() const noexcept;
  /// Binds `map` and computes what `opt` reads: the clearance (owned) and, when the
  /// planner needs them, Ob and E, while another thread reserves the workspace for
  /// the map's size (on a large map both cost about as much as the EDT).
  void bind_and_prepare(const GridMap& map, const SearchOptions& opt);
  /// Uses `fields` (borrowed, computed for the bound map) for the queries whose
  /// obstacle options they match instead of computing them. Valid until the next bind.
  void share_fields(const MapFields& fields);

  const GridMap& map() const;
  const DistanceField& clearance() const;
  /// The obstacle fields a query with `opt` reads (computed now when none match),
  /// or null when its planner reads none. Valid until the next bind.
  const MapFields* fields_for(const SearchOptions& opt);

  /// The search alone into `out` (plan_query(): reset, then filled). InvalidInput for
  /// bad options, endpoints off the map or blocked; an endpoint too close for the
  /// radius is status endpoint_rejected.
  void search(Cell start, Cell goal, const SearchOptions& opt, PlanResult& out);
  /// search(), then the steps.
  PipelineResult run(Cell start, Cell goal, const SearchOptions& opt, const PipelineSteps& steps);
  /// The steps on a result whose search has run (r.plan); nothing when not found.
  void complete(PipelineResult& r, const PipelineSteps& steps) const;

  /// The smoothing step alone, on the bound map and clearance.
  SmoothResult smooth(std::span<const Vec2> path, const SmoothOptions& opt) const;
  /// The measure step alone.
  PathMetrics measure(std::span<const Vec2> path, const MeasureStep& step) const;

 private:
  /// bind()'s: keeps the owned Ob and E (updated by MapFields::update) when `map` has
  /// their map's geometry and differs from it only by a few new obstacle cells;
  /// otherwise drops them (computed again when next needed).
  void keep_or_drop_owned_(const GridMap& map);
  /// Adds `fields` (computed for the bound map) to the owned ones; the first records
  /// the map they belong to.
  const MapFields& own_(MapFields&& fields);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace chargenav
