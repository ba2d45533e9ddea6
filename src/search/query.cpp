/// One query's checks, messages and result (search/query.hpp), shared by every planner row.
#include "query.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "chargenav/core/error.hpp"
#include "chargenav/search/config_space.hpp"

namespace chargenav::detail {

std::string cell_str(Cell c) {
  std::string s(1, '(');  // NB: not "(" + std::string: GCC 12 -Wrestrict false positive
  s += std::to_string(c.x);
  s += ',';
  s += std::to_string(c.y);
  s += ')';
  return s;
}

namespace {

std::string xy_str(Vec2 p) { return "(" + fmt(p.x) + ", " + fmt(p.y) + ") m"; }
std::string m_str(double v) { return fmt(v) + " m"; }

[[noreturn]] void throw_bad_endpoint(const GridMap& map, Cell c, const char* which) {
  if (!map.in_bounds(c))
    throw InvalidInput(std::string(which) + " cell " + cell_str(c) + " is outside the " +
                       std::to_string(map.width()) + "x" + std::to_string(map.height()) + " map");
  // NB: the GridMap alone cannot tell an obstacle from unknown space (LoadedMap::unknown can:
  //     endpoint_cell_problem(), which the CLI and Python check first).
  throw InvalidInput(std::string(which) + " " + point_and_cell(map.cell_center(c), c) +
                     " is blocked (an obstacle or unknown space)");
}

/// Throws InvalidInput naming the endpoint when it is off the map or blocked.
inline void check_endpoint(const GridMap& map, Cell c, const char* which) {
  if (map.blocked(c)) throw_bad_endpoint(map, c, which);  // NB: blocked() is true off the map too
}

/// The clearance rule for a robot of radius R at one endpoint (R > 0): the endpoint's
/// clearance into `clearance_out`, and why it is refused (empty: accepted).
std::string endpoint_clearance_problem(const QueryContext& q, const SearchOptions& opt, Cell c, const char* which,
                                       double& clearance_out) {
  clearance_out = cell_clearance_with_edge(*q.map, *q.clearance, c);
  if (opt.endpoints == EndpointPolicy::escape) return {};
  if (clearance_out + kClearanceSlackM >= opt.robot_radius_m) return {};
  return std::string(which) + " " + point_and_cell(q.map->cell_center(c), c) +
         " is too close to an obstacle or the map edge (" + m_str(clearance_out) + " < robot radius " +
         m_str(opt.robot_radius_m) +
         "): move it, plan for a smaller robot, or let the planner drive out of it (endpoints escape)";
}

/// Resets `r` for a new query, keeping the capacity of its vectors and message.
void reset_result(PlanResult& r, double start_clearance, double goal_clearance) {
  r.found = false;
  r.status = PlanStatus::no_path;
  r.message.clear();
  r.bottleneck = Bottleneck{};
  r.path_min_cell_centre_distance_m = std::numeric_limits<double>::infinity();
  r.start_centre_distance_m = start_clearance;
  r.goal_centre_distance_m = goal_clearance;
  // NB: cells and path keep their size here: the query sizes them (a resize that
  // does not shrink value-initialises only the new elements) or clears them.
  r.cost = 0.0;
  r.length_m = 0.0;
  r.stats = SearchStats{};
}

/// r.message of a query that found nothing.
void failure_message(const QueryContext& q, const SearchOptions& opt, CornerRule corner, Cell start, Cell goal,
                     const PlannerOutput& out, PlanResult& r) {
  const std::string where = "from start " + cell_str(start) + " to goal " + cell_str(goal) + " (" +
                            std::to_string(out.stats.expanded) + " cells expanded)";
  if (out.status == PlanStatus::max_expansions) {
    r.message = "stopped at max_expansions = " + std::to_string(opt.max_expansions) + " before reaching the goal " +
                where;
    return;
  }
  if (out.status == PlanStatus::timeout) {
    r.message = "stopped at timeout_s = " + num(opt.timeout_s) + " s before reaching the goal " + where;
    return;
  }
  if (opt.robot_radius_m > 0.0) {
    r.bottleneck = find_bottleneck(*q.map, *q.clearance, start, goal);
    if (!r.bottleneck.reachable) {
      r.message = "goal " + cell_str(goal) + " is unreachable from start " + cell_str(start) +
                  " even for a point robot (no free 8-connected route without corner cutting)";
    } else {
      r.message = "no path keeps the robot radius " + m_str(opt.robot_radius_m) + " " + where +
                  ": the widest route's narrowest passage is about " + m_str(r.bottleneck.width_m) +
                  " wide (cell-centre clearance " + m_str(r.bottleneck.clearance_m) + " at " +
                  xy_str(r.bottleneck.point) + "); the robot needs " + m_str(2.0 * opt.robot_radius_m);
    }
    return;
  }
  r.message = "goal " + cell_str(goal) + " is unreachable from start " + cell_str(start) + " (" +
              std::to_string(out.stats.expanded) + " cells expanded, connectivity " +
              std::string(to_string(opt.connectivity)) + ", corner rule " + std::string(to_string(corner)) + ")";
}

/// Fills r from the row's output: the failure message, or the path's world points and length.
void finish_result(const QueryContext& q, const SearchOptions& opt, CornerRule corner, Cell start, Cell goal,
                   const PlannerOutput& out, PlanResult& r) {
  const GridMap& map = *q.map;
  r.stats = out.stats;
  r.status = out.status;
  if (!out.found) {
    r.cells.clear();
    r.path.clear();
    failure_message(q, opt, corner, start, goal, out, r);
    return;
  }
  r.found = true;
  r.cost = out.cost;
  const std::size_t n = r.cells.size();
  r.path.resize(n);
  const Cell* c = r.cells.data();
  Vec2* p = r.path.data();
  // NB: GridMap::cell_center's formula, spelled out on locals so the loop vectorises.
  const double ox = map.origin().x, oy = map.origin().y, cres = map.resolution();
  for (std::size_t i = 0; i < n; ++i) {
    p[i].x = ox + (c[i].x + 0.5) * cres;
    p[i].y = oy + (c[i].y + 0.5) * cres;
  }
  if (!std::isnan(out.length_m)) {
    r.length_m = out.length_m;
  } else {
    double sum = 0.0;
    for (std::size_t i = 1; i < n; ++i) sum += distance(p[i - 1], p[i]);
    r.length_m = sum;
  }
  if (q.clearance != nullptr)
    for (Cell cc : r.cells)
      r.path_min_cell_centre_distance_m =
          std::min(r.path_min_cell_centre_distance_m, cell_clearance_with_edge(map, *q.clearance, cc));
}

}  // namespace

double move_length_sum(const GridMap& map, const std::vector<Cell>& cells) noexcept {
  const double res = map.resolution(), diag_len = res * std::numbers::sqrt2;
  const Cell* c = cells.data();
  double sum = 0.0;
  for (std::size_t i = 1; i < cells.size(); ++i) sum += (c[i].x != c[i - 1].x && c[i].y != c[i - 1].y) ? diag_len : res;
  return sum;
}

void check_fields(const GridMap& map, const MapFields* fields, const SearchOptions& opt, bool needs) {
  if (!needs) return;
  if (fields == nullptr || !fields->has_obstacle_fields())
    throw InvalidInput("the improved planner needs MapFields with Ob and E (MapFields::compute with planner = improved)");
  if (fields->padded_size != map.padded_size() || fields->improved_terms.size() != map.padded_size() ||
      fields->influence.values().size() != map.padded_size())
    throw InvalidInput("MapFields were computed for another map (padded size " + std::to_string(fields->padded_size) +
                       ", this map's is " + std::to_string(map.padded_size()) + ")");
  if (fields->density.radius_m() != opt.improved.density_radius_m)
    throw InvalidInput("MapFields density radius " + num(fields->density.radius_m()) +
                       " m differs from improved.density_radius_m = " + num(opt.improved.density_radius_m));
  const ObstacleInfluenceOptions& a = fields->influence_options;
  const ObstacleInfluenceOptions& b = opt.improved.ob;
  const auto literal = [](double r) { return r == 0.0 || std::isinf(r); };
  if (a.truncation_radius_m != b.truncation_radius_m &&
      !(literal(a.truncation_radius_m) && literal(b.truncation_radius_m)))
    throw InvalidInput("MapFields Ob truncation radius differs from improved.ob.truncation_radius_m");
  if (a.scaling != b.scaling || a.outside_is_obstacle != b.outside_is_obstacle)
    throw InvalidInput("MapFields Ob were computed with another scaling or edge rule than improved.ob");
  if (fields->ob_scale != opt.improved.ob_scale)
    throw InvalidInput("MapFields were computed with improved.ob_scale = " + num(fields->ob_scale) + ", the options say " +
                       num(opt.improved.ob_scale));
}

void check_fields_belong(const GridMap& map, const MapFields* fields) {
  if (fields == nullptr || fields->map_fingerprint == 0) return;
  if (fields->padded_size != map.padded_size() || fields->map_fingerprint != map.fingerprint())
    throw InvalidInput("MapFields were computed for another map (a map of " +
                       std::to_string(fields->padded_size) + " padded cells with other contents or geometry); "
                       "compute them for this map (MapFields::compute)");
}

const DistanceField* clearance_for(const GridMap& map, const MapFields* fields, const SearchOptions& opt,
                                   std::optional<DistanceField>& own) {
  if (opt.robot_radius_m <= 0.0) return nullptr;
  if (fields != nullptr && fields->clearance.values().size() == map.padded_size()) return &fields->clearance;
  own = DistanceField::compute(map);
  return &*own;
}

void plan_checked(const QueryContext& q, const SearchOptions& opt, Cell start, Cell goal, SearchWorkspace& ws,
                  PlanResult& r) {
  const GridMap& map = *q.map;
  check_endpoint(map, start, "start");
  check_endpoint(map, goal, "goal");
  check_fields(map, q.fields, opt, q.row->needs_fields);
  double start_clearance = std::numeric_limits<double>::infinity(), goal_clearance = start_clearance;
  if (opt.robot_radius_m > 0.0) {
    std::string problem = endpoint_clearance_problem(q, opt, start, "start", start_clearance);
    if (problem.empty()) problem = endpoint_clearance_problem(q, opt, goal, "goal", goal_clearance);
    if (!problem.empty()) {
      if (!q.endpoint_errors_as_results) throw InvalidInput(problem);
      reset_result(r, std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity());
      r.cells.clear();
      r.path.clear();
      r.status = PlanStatus::endpoint_rejected;
      r.message = std::move(problem);
      return;
    }
  }
  const CornerRule corner = effective_corner_rule(opt);
  const PlannerQuery pq{q.map, q.search_grid, q.fields, &opt, start, goal, corner, &ws};
  if (q.row->check && q.search_grid != q.map) q.row->check(pq);
  reset_result(r, start_clearance, goal_clearance);
  const PlannerOutput out = q.row->run(pq, r.cells);
  finish_result(q, opt, corner, start, goal, out, r);
}

CarveGuard::CarveGuard(GridMap& cspace, const GridMap& map, const SearchOptions& opt, Cell start, Cell goal)
    : cs_(cspace) {
  if (opt.robot_radius_m <= 0.0 || opt.endpoints != EndpointPolicy::escape) return;
  const double zone = opt.robot_radius_m + 2.0 * map.resolution();
  for (Cell e : {start, goal}) {
    if (!map.in_bounds(e)) continue;
    for (Cell c : escape_zone(map, e, zone))
      if (cs_.blocked(c)) {
        cs_.set_blocked(c, false);
        carved_.push_back(c);
      }
  }
}

CarveGuard::~CarveGuard() {
  for (Cell c : carved_) cs_.set_blocked(c, true);
}

}  // namespace chargenav::detail
