/// The plan -> smooth -> measure pipeline (pipeline/plan_pipeline.hpp).
#include "chargenav/pipeline/plan_pipeline.hpp"

#include <deque>
#include <exception>
#include <thread>
#include <utility>

#include "chargenav/core/error.hpp"
#include "chargenav/search/workspace.hpp"

namespace chargenav {

namespace {

/// Whether `f` holds the Ob and E that `opt` reads (every option they were computed with equal).
bool fields_match(const MapFields& f, const SearchOptions& opt) {
  const ImprovedOptions& im = opt.improved;
  const ObstacleInfluenceOptions& a = f.influence_options;
  return f.has_obstacle_fields() && f.density.radius_m() == im.density_radius_m && f.ob_scale == im.ob_scale &&
         a.truncation_radius_m == im.ob.truncation_radius_m && a.method == im.ob.method &&
         a.scaling == im.ob.scaling && a.outside_is_obstacle == im.ob.outside_is_obstacle;
}

/// True when `a` and `b` have the same size, resolution and origin (not the same cells).
bool same_geometry(const GridMap& a, const GridMap& b) {
  return a.width() == b.width() && a.height() == b.height() && a.resolution() == b.resolution() &&
         a.origin() == b.origin();
}

}  // namespace

MeasureStep MeasureStep::of(const MetricPolicy& policy, const GridMap& map) {
  return {policy.clearance_options(), policy.collision_options(map)};
}

struct PlanPipeline::Impl {
  const GridMap* map = nullptr;
  const DistanceField* clearance = nullptr;
  DistanceField own_clearance;            ///< bind_and_prepare()'s
  std::vector<const MapFields*> shared;   ///< share_fields()
  std::deque<MapFields> owned;            ///< computed for the bound map (a deque: pointers stay valid)
  /// The map `owned` was computed for, as it was then (its cells and geometry; set by
  /// own() when `owned` gets its first entry), so a map changed in place and bound again
  /// updates them instead of recomputing (bind()).
  GridMap owned_map;
  std::vector<Cell> added;  ///< bind()'s scratch
  std::size_t updates = 0;  ///< obstacle_field_updates()
  SearchWorkspace own_ws;
  SearchWorkspace* ws = nullptr;
  GridMap cspace;  ///< the configuration space of cspace_radius for the bound map
  double cspace_radius = -1.0;  ///< < 0: none built
};

PlanPipeline::PlanPipeline(SearchWorkspace* workspace) : impl_(std::make_unique<Impl>()) {
  impl_->ws = workspace != nullptr ? workspace : &impl_->own_ws;
}
PlanPipeline::~PlanPipeline() = default;
PlanPipeline::PlanPipeline(PlanPipeline&& o) noexcept : impl_(std::move(o.impl_)) {
  // NB: the Impl moved as a whole, so a pointer to its own workspace stays valid.
}
PlanPipeline& PlanPipeline::operator=(PlanPipeline&& o) noexcept {
  impl_ = std::move(o.impl_);
  return *this;
}

void PlanPipeline::bind(const GridMap& map, const DistanceField& clearance) {
  if (map.empty()) throw InvalidInput("cannot plan on an empty (0x0) map");
  if (clearance.values().size() != map.padded_size())
    throw InvalidInput("PlanPipeline::bind: the clearance field was computed for another map (padded size " +
                       std::to_string(clearance.values().size()) + ", the map's is " +
                       std::to_string(map.padded_size()) + ")");
  impl_->map = &map;
  impl_->clearance = &clearance;
  impl_->shared.clear();
  impl_->cspace_radius = -1.0;
  keep_or_drop_owned_(map);
}

std::size_t PlanPipeline::obstacle_field_updates() const noexcept { return impl_->updates; }

void PlanPipeline::keep_or_drop_owned_(const GridMap& map) {
  Impl& m = *impl_;
  if (m.owned.empty()) return;
  // The same geometry: the cells that became obstacles since, when that is all that
  // changed and they are few (a sensed obstacle), update the fields locally.
  bool keep = same_geometry(m.owned_map, map);
  if (keep) {
    m.added.clear();
    const std::uint8_t* occ = map.occupancy();
    const std::uint8_t* was = m.owned_map.occupancy();
    const std::size_t limit = map.cell_count() / 100;  // NB: past 1 % a full compute is about as cheap
    const int stride = map.stride();
    for (std::size_t i = 0; i < map.padded_size(); ++i) {
      if (occ[i] == was[i]) continue;
      if (occ[i] == 0 || m.added.size() >= limit) {
        keep = false;  // a freed cell (Ob's update only adds) or too many
        break;
      }
      const int idx = static_cast<int>(i);
      m.added.push_back(Cell{idx % stride - 1, idx / stride - 1});
    }
    if (keep && !m.added.empty()) {
      for (MapFields& f : m.owned) f.update(map, m.added);
      for (const Cell& c : m.added) m.owned_map.set_blocked(c, true);
      ++m.updates;
    }
  }
  if (!keep) m.owned.clear();
}

void PlanPipeline::bind_and_prepare(const GridMap& map, const SearchOptions& opt) {
  if (map.empty()) throw InvalidInput("cannot plan on an empty (0x0) map");
  // NB: meanwhile another thread populates the search's node records (16 B per
  // cell: on a 2.4 M-cell map their first touch costs as much as the EDT), so the
  // search does not start by faulting them in (docs/performance.md, "Real maps").
  SearchWorkspace& ws = *impl_->ws;
  std::exception_ptr ws_error;
  std::thread warm([&] {
    try {
      ws.reserve(map.padded_size());
    } catch (...) {
      ws_error = std::current_exception();
    }
  });
  MapFields fields;
  try {
    fields = MapFields::compute(map, opt);
  } catch (...) {
    warm.join();
    throw;
  }
  warm.join();
  if (ws_error) std::rethrow_exception(ws_error);
  impl_->own_clearance = std::move(fields.clearance);
  fields.clearance = DistanceField{};
  bind(map, impl_->own_clearance);
  if (fields.has_obstacle_fields()) own_(std::move(fields));
}

void PlanPipeline::share_fields(const MapFields& fields) { impl_->shared.push_back(&fields); }

const GridMap& PlanPipeline::map() const {
  if (impl_->map == nullptr) throw InvalidInput("PlanPipeline: no map bound (bind())");
  return *impl_->map;
}
const DistanceField& PlanPipeline::clearance() const {
  (void)map();
  return *impl_->clearance;
}

const MapFields* PlanPipeline::fields_for(const SearchOptions& opt) {
  if (!needs_obstacle_fields(opt)) return nullptr;
  for (const MapFields* f : impl_->shared)
    if (fields_match(*f, opt)) return f;
  for (const MapFields& f : impl_->owned)
    if (fields_match(f, opt)) return &f;
  return &own_(MapFields::compute_for_search(map(), opt));
}

const MapFields& PlanPipeline::own_(MapFields&& fields) {
  // NB: the first owned entry records the map they all belong to (bind() diffs against it).
  if (impl_->owned.empty()) impl_->owned_map = map();
  return impl_->owned.emplace_back(std::move(fields));
}

void PlanPipeline::search(Cell start, Cell goal, const SearchOptions& opt, PlanResult& out) {
  QueryInputs in;
  in.map = &map();
  in.fields = fields_for(opt);
  in.clearance = impl_->clearance;
  in.workspace = impl_->ws;
  in.cspace = &impl_->cspace;
  in.cspace_ready = opt.robot_radius_m > 0.0 && opt.robot_radius_m == impl_->cspace_radius;
  in.endpoint_errors_as_results = true;
  if (opt.robot_radius_m > 0.0) impl_->cspace_radius = -1.0;  // NB: until the query has (re)built it
  plan_query(in, opt, start, goal, out);
  if (opt.robot_radius_m > 0.0) impl_->cspace_radius = opt.robot_radius_m;
}

PipelineResult PlanPipeline::run(Cell start, Cell goal, const SearchOptions& opt, const PipelineSteps& steps) {
  PipelineResult r;
  search(start, goal, opt, r.plan);
  complete(r, steps);
  return r;
}

void PlanPipeline::complete(PipelineResult& r, const PipelineSteps& steps) const {
  if (!r.plan.found) return;
  r.grid_path = r.plan.path;
  if (steps.exact_ends) {
    const auto [s, g] = *steps.exact_ends;
    if (r.grid_path.size() < 2) r.grid_path = {s, g};
    r.grid_path.front() = s;
    r.grid_path.back() = g;
  }
  if (steps.smooth) r.smoothing = smooth(r.grid_path, *steps.smooth);
  r.path = r.smoothing ? r.smoothing->path : r.grid_path;
  if (steps.measure) {
    r.metrics = measure(r.path, *steps.measure);
    r.metrics->search_time_s = r.plan.stats.search_time_s;
    r.metrics->expanded = r.plan.stats.expanded;
  }
  if (steps.footprint)
    r.footprint_min_clearance_m =
        min_footprint_clearance(map(), clearance(), r.path, steps.footprint->rect, steps.footprint->options);
}

SmoothResult PlanPipeline::smooth(std::span<const Vec2> path, const SmoothOptions& opt) const {
  return smooth_segmented_bezier(map(), clearance(), path, opt);
}

PathMetrics PlanPipeline::measure(std::span<const Vec2> path, const MeasureStep& step) const {
  return measure_path(map(), clearance(), path, step.clearance, step.collision);
}

}  // namespace chargenav
