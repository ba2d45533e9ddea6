/// The Planner, plan_with_workspace() and plan_query(): a query bound to its map,
/// configuration space and registry row (the query itself: query.cpp).
#include "chargenav/search/planner.hpp"

#include <cmath>
#include <optional>
#include <string>
#include <utility>

#include "chargenav/core/error.hpp"
#include "chargenav/search/config_space.hpp"
#include "chargenav/search/planner_registry.hpp"
#include "chargenav/search/workspace.hpp"
#include "query.hpp"

namespace chargenav {

std::string_view to_string(PlanStatus s) {
  switch (s) {
    case PlanStatus::found: return "found";
    case PlanStatus::no_path: return "no_path";
    case PlanStatus::max_expansions: return "max_expansions";
    case PlanStatus::timeout: return "timeout";
    case PlanStatus::endpoint_rejected: return "endpoint_rejected";
  }
  return "?";
}

namespace {

/// plan_query() after validate(opt).
void plan_validated(const QueryInputs& in, const SearchOptions& opt, Cell start, Cell goal, PlanResult& out) {
  const GridMap& map = *in.map;
  detail::QueryContext q{&map, &map, in.fields, nullptr, &planner_row(opt), in.endpoint_errors_as_results};
  if (opt.robot_radius_m <= 0.0) {
    detail::plan_checked(q, opt, start, goal, *in.workspace, out);
    return;
  }
  if (in.clearance == nullptr) throw InvalidInput("plan_query: robot_radius_m > 0 needs the map's clearance field");
  q.clearance = in.clearance;
  GridMap temporary;
  GridMap& grid = in.cspace != nullptr ? *in.cspace : temporary;
  if (!in.cspace_ready || in.cspace == nullptr)
    grid = ConfigurationSpace::build(map, *q.clearance, opt.robot_radius_m).grid();
  detail::CarveGuard carve(grid, map, opt, start, goal);
  q.search_grid = &grid;
  detail::plan_checked(q, opt, start, goal, *in.workspace, out);
}

}  // namespace

void plan_query(const QueryInputs& in, const SearchOptions& opt, Cell start, Cell goal, PlanResult& out) {
  validate(opt);
  plan_validated(in, opt, start, goal, out);
}

PlanResult plan_with_workspace(const GridMap& map, const MapFields* fields, const SearchOptions& opt, Cell start,
                               Cell goal, SearchWorkspace& ws) {
  validate(opt);
  detail::check_fields_belong(map, fields);
  std::optional<DistanceField> own;
  QueryInputs in;
  in.map = &map;
  in.fields = fields;
  in.clearance = detail::clearance_for(map, fields, opt, own);
  in.workspace = &ws;
  PlanResult r;
  plan_validated(in, opt, start, goal, r);
  return r;
}

// ---------------------------------------------------------------- Planner ---

struct Planner::Impl {
  const GridMap* map = nullptr;
  SearchOptions opt;
  const PlannerRow* row = nullptr;
  std::optional<MapFields> owned;
  const MapFields* fields = nullptr;
  std::optional<DistanceField> own_clearance;
  const DistanceField* clearance = nullptr;
  GridMap cspace;  ///< the configuration space (R > 0), built once
  SearchWorkspace ws;  ///< A* state, and JPS's (SearchWorkspace::jps())
};

Planner::Planner(const GridMap& map, const SearchOptions& opt, const MapFields* fields)
    : impl_(std::make_unique<Impl>()) {
  validate(opt);
  if (map.empty()) throw InvalidInput("cannot plan on an empty (0x0) map");
  impl_->map = &map;
  impl_->opt = opt;
  impl_->row = &planner_row(opt);
  if (fields == nullptr && impl_->row->needs_fields) {
    impl_->owned = MapFields::compute_for_search(map, opt);
    impl_->fields = &*impl_->owned;
  } else {
    impl_->fields = fields;
  }
  detail::check_fields(map, impl_->fields, opt, impl_->row->needs_fields);
  detail::check_fields_belong(map, impl_->fields);
  impl_->clearance = detail::clearance_for(map, impl_->fields, opt, impl_->own_clearance);
  if (impl_->clearance != nullptr)
    impl_->cspace = ConfigurationSpace::build(map, *impl_->clearance, opt.robot_radius_m).grid();
}

Planner::~Planner() = default;
Planner::Planner(Planner&&) noexcept = default;
Planner& Planner::operator=(Planner&&) noexcept = default;

PlanResult Planner::plan(Cell start, Cell goal) {
  PlanResult r;
  plan(start, goal, r);
  return r;
}

void Planner::plan(Cell start, Cell goal, PlanResult& out) {
  Impl& im = *impl_;
  const detail::QueryContext q{im.map, im.map, im.fields, im.clearance, im.row, false};
  if (im.clearance == nullptr) {
    detail::plan_checked(q, im.opt, start, goal, im.ws, out);
    return;
  }
  detail::CarveGuard carve(im.cspace, *im.map, im.opt, start, goal);
  detail::QueryContext qc = q;
  qc.search_grid = &im.cspace;
  detail::plan_checked(qc, im.opt, start, goal, im.ws, out);
}

namespace {
Cell world_endpoint(const GridMap& m, Vec2 p, const char* which) {
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !m.contains(p))
    throw InvalidInput(std::string(which) + " point (" + detail::num(p.x) + ", " + detail::num(p.y) +
                       ") m is outside the map");
  return m.world_to_cell(p);
}
}  // namespace

PlanResult Planner::plan_world(Vec2 start, Vec2 goal) {
  PlanResult r;
  plan_world(start, goal, r);
  return r;
}

void Planner::plan_world(Vec2 start, Vec2 goal, PlanResult& out) {
  const GridMap& m = *impl_->map;
  const Cell s = world_endpoint(m, start, "start");
  plan(s, world_endpoint(m, goal, "goal"), out);
}

const SearchOptions& Planner::options() const noexcept { return impl_->opt; }
void Planner::set_workspace(SearchWorkspace&& ws) { impl_->ws = std::move(ws); }
const GridMap& Planner::map() const noexcept { return *impl_->map; }

PlanResult plan_path(const GridMap& map, Cell start, Cell goal, const SearchOptions& opt) {
  Planner p(map, opt);
  return p.plan(start, goal);
}

}  // namespace chargenav
