#include "chargenav/search/planner.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <numbers>
#include <thread>
#include <sstream>
#include <string>
#include <utility>

#include "chargenav/core/error.hpp"
#include "chargenav/core/format.hpp"
#include "chargenav/core/memory.hpp"
#include "chargenav/core/options.hpp"
#include "chargenav/search/config_space.hpp"
#include "chargenav/search/engine.hpp"
#include "chargenav/search/jps.hpp"

namespace chargenav {

namespace {
std::string num(double v) { return fmt_g(v, 17); }  // the one number formatter: core/format.hpp
}  // namespace

std::string_view to_string(PlanStatus s) {
  switch (s) {
    case PlanStatus::found: return "found";
    case PlanStatus::no_path: return "no_path";
    case PlanStatus::max_expansions: return "max_expansions";
    case PlanStatus::timeout: return "timeout";
  }
  return "?";
}

bool needs_obstacle_fields(const SearchOptions& opt) { return opt.planner == PlannerKind::improved; }

// ----------------------------------------------------------------- fields ---

namespace {

/// Ob and E of `opt.improved` into `f`.
void compute_obstacle_fields(const GridMap& map, const SearchOptions& opt, MapFields& f) {
  const ImprovedOptions& im = opt.improved;
  DensityOptions dopt;
  dopt.radius_m = im.density_radius_m;
  dopt.outside_is_obstacle = im.ob.outside_is_obstacle;
  InfluenceAndDensity both = compute_influence_and_density(map, im.ob, dopt);
  f.influence = std::move(both.influence);
  f.density = std::move(both.density);
  f.influence_options = im.ob;
  f.ob_scale = im.ob_scale;
}

/// f's Ob and E folded into f.improved_terms. `terms` is the storage to use (empty,
/// or already populated for this map's padded size on another thread:
/// MapFields::compute), moved into f.
void fold_improved_terms(const GridMap& map, const SearchOptions& opt, MapFields& f,
                         std::vector<MapFields::ImprovedTerms>&& terms) {
  const ImprovedOptions& im = opt.improved;
  f.improved_terms = std::move(terms);
  detail::assign_filled(f.improved_terms, map.padded_size(), MapFields::ImprovedTerms{1.0, 0.0});
  // NB: E = count * scale with an integer count (grid/fields.hpp), so exp(-E^2) is
  // a table over the counts that occur: no exp() per cell.
  std::uint32_t max_count = 0;
  for (int y = 0; y < map.height(); ++y)
    for (int x = 0; x < map.width(); ++x) max_count = std::max(max_count, f.density.count_at_index(map.index({x, y})));
  std::vector<double> exp_table(static_cast<std::size_t>(max_count) + 1);
  for (std::uint32_t k = 0; k <= max_count; ++k) {
    const double e = static_cast<double>(k) * f.density.scale();
    exp_table[k] = std::exp(-e * e);
  }
  for (int y = 0; y < map.height(); ++y)
    for (int x = 0; x < map.width(); ++x) {
      const int i = map.index({x, y});
      f.improved_terms[static_cast<std::size_t>(i)] = {exp_table[f.density.count_at_index(i)],
                                                       im.ob_scale * f.influence.at_index(i)};
    }
}

}  // namespace

MapFields MapFields::compute_for_search(const GridMap& map, const SearchOptions& opt) {
  validate(opt);
  MapFields f;
  f.padded_size = map.padded_size();
  f.map_fingerprint = map.fingerprint();
  if (needs_obstacle_fields(opt)) {
    compute_obstacle_fields(map, opt, f);
    fold_improved_terms(map, opt, f, {});
  }
  return f;
}

MapFields MapFields::compute(const GridMap& map, const SearchOptions& opt) {
  // NB: on large maps the distance field is computed on a second thread while Ob and
  // E are (both read the map only), and that thread then populates the storage of
  // the improved terms (first-touching 16 B per cell costs about as much as the EDT
  // on the VMs measured, docs/performance.md); below 2^20 cells a thread costs more
  // than it saves.
  if (needs_obstacle_fields(opt) && map.cell_count() >= (std::size_t{1} << 20)) {
    validate(opt);
    DistanceField clearance;
    std::vector<ImprovedTerms> terms;
    std::exception_ptr error;
    std::thread t([&] {
      try {
        clearance = DistanceField::compute(map);
        detail::assign_filled(terms, map.padded_size(), ImprovedTerms{1.0, 0.0});
      } catch (...) {
        error = std::current_exception();
      }
    });
    MapFields f;
    f.padded_size = map.padded_size();
    f.map_fingerprint = map.fingerprint();
    try {
      compute_obstacle_fields(map, opt, f);
    } catch (...) {
      t.join();
      throw;
    }
    t.join();
    if (error) std::rethrow_exception(error);
    fold_improved_terms(map, opt, f, std::move(terms));
    f.clearance = std::move(clearance);
    return f;
  }
  MapFields f = compute_for_search(map, opt);
  f.clearance = DistanceField::compute(map);
  return f;
}

// ------------------------------------------------------------- the query ---

namespace {

std::string cell_str(Cell c) {
  std::string s(1, '(');  // NB: not "(" + std::string: GCC 12 -Wrestrict false positive
  s += std::to_string(c.x);
  s += ',';
  s += std::to_string(c.y);
  s += ')';
  return s;
}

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

void check_fields(const GridMap& map, const MapFields* fields, const SearchOptions& opt) {
  if (!needs_obstacle_fields(opt)) return;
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

/// Refuses fields recorded for another map (MapFields::map_fingerprint), once per
/// Planner or one-shot query (O(W*H)).
void check_fields_belong(const GridMap& map, const MapFields* fields) {
  if (fields == nullptr || fields->map_fingerprint == 0) return;
  if (fields->padded_size != map.padded_size() || fields->map_fingerprint != map.fingerprint())
    throw InvalidInput("MapFields were computed for another map (a map of " +
                       std::to_string(fields->padded_size) + " padded cells with other contents or geometry); "
                       "compute them for this map (MapFields::compute)");
}

/// Calls f with the move policy (4 variants).
template <class F>
detail::SearchOutcome with_moves(Connectivity connectivity, CornerRule corner, F&& f) {
  if (connectivity == Connectivity::four) return f(detail::FourMoves{});
  switch (corner) {
    case CornerRule::need_both: return f(detail::EightMoves<CornerRule::need_both>{});
    case CornerRule::need_one: return f(detail::EightMoves<CornerRule::need_one>{});
    case CornerRule::allow: break;
  }
  return f(detail::EightMoves<CornerRule::allow>{});
}

/// Calls f with the heuristic policy (5 variants); dijkstra always uses zero.
template <class F>
detail::SearchOutcome with_heuristic(const SearchOptions& o, Cell goal, double res, F&& f) {
  const Heuristic h = o.planner == PlannerKind::dijkstra ? Heuristic::zero : o.heuristic;
  switch (h) {
    case Heuristic::manhattan: return f(detail::ManhattanH(goal, res));
    case Heuristic::octile: return f(detail::OctileH(goal, res));
    case Heuristic::euclidean: return f(detail::EuclideanH(goal, res));
    case Heuristic::chebyshev: return f(detail::ChebyshevH(goal, res));
    case Heuristic::zero: break;
  }
  return f(detail::ZeroH(goal, res));
}

detail::ImprovedWeights make_weights(const GridMap& map, const MapFields& fields, const ImprovedOptions& im,
                                     Cell start, Cell goal) {
  detail::ImprovedWeights w;
  w.terms = fields.improved_terms.data();
  w.gx = goal.x;
  w.gy = goal.y;
  const double d0 = std::hypot(double(start.x - goal.x), double(start.y - goal.y));
  w.inv_d0 = d0 > 0.0 ? 1.0 / d0 : 0.0;
  w.one_minus = im.progress == ProgressReading::one_minus_remaining;
  w.w_base1 = im.w_base1;
  w.w_base2 = im.w_base2;
  w.dw = im.delta_w;
  w.w1_min = im.w1_min;
  w.w1_max = im.w1_max;
  w.w2_min = im.w2_min;
  w.w2_max = im.w2_max;
  (void)map;
  return w;
}

/// The parts of a query that do not depend on the policies.
struct QueryContext {
  const GridMap* map = nullptr;           ///< the map as given (endpoint checks, cell centres)
  const GridMap* search_grid = nullptr;   ///< what the engine searches: the map or its configuration space
  const MapFields* fields = nullptr;      ///< Ob and E (improved)
  const DistanceField* clearance = nullptr;  ///< R > 0 only
};

std::string xy_str(Vec2 p) { return "(" + fmt(p.x) + ", " + fmt(p.y) + ") m"; }
std::string m_str(double v) { return fmt(v) + " m"; }

/// The clearance rule for a robot of radius R at one endpoint (R > 0).
void check_endpoint_clearance(const QueryContext& q, const SearchOptions& opt, Cell c, const char* which,
                              double& clearance_out) {
  clearance_out = cell_clearance_with_edge(*q.map, *q.clearance, c);
  if (opt.endpoints == EndpointPolicy::escape) return;
  if (clearance_out + kClearanceSlackM < opt.robot_radius_m)
    throw InvalidInput(std::string(which) + " " + point_and_cell(q.map->cell_center(c), c) +
                       " is too close to an obstacle or the map edge (" + m_str(clearance_out) + " < robot radius " +
                       m_str(opt.robot_radius_m) +
                       "): move it, plan for a smaller robot, or let the planner drive out of it (endpoints escape)");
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

/// r.cells from the A* parent moves: one walk to count, one to write back to front,
/// so the vector is sized once (no push_back growth, no reverse).
void write_parent_cells(const GridMap& map, const detail::NodeRecord* nodes, Cell start, Cell goal,
                        std::vector<Cell>& cells) {
  const int s_idx = map.index(start), g_idx = map.index(goal), stride = map.stride();
  std::size_t n = 1;
  for (int i = g_idx; i != s_idx; i = detail::parent_index(nodes[i], i, stride)) ++n;
  cells.resize(n);
  Cell* out = cells.data() + n;
  for (int i = g_idx;; i = detail::parent_index(nodes[i], i, stride)) {
    *--out = map.cell_of(i);
    if (i == s_idx) break;
  }
}

/// Fills r from the outcome: the failure message, or the path's world points and length.
/// `length`: the path's length when the search summed it (JPS), else null.
void finish_result(const QueryContext& q, const SearchOptions& opt, CornerRule corner, Cell start, Cell goal,
                   const detail::SearchOutcome& out, const double* length, PlanResult& r) {
  const GridMap& map = *q.map;
  r.stats = out.stats;
  r.status = out.status;
  if (!out.found) {
    r.cells.clear();
    r.path.clear();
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
      r.bottleneck = find_bottleneck(map, *q.clearance, start, goal);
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
    return;
  }
  r.found = true;
  r.cost = out.goal_g;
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
  // NB: summed in path order with the engine's move lengths, so for length-cost
  // planners length_m == cost exactly (JPS sums the same moves in the same order).
  if (length != nullptr) {
    r.length_m = *length;
  } else {
    const double res = map.resolution(), diag_len = res * std::numbers::sqrt2;
    double sum = 0.0;
    for (std::size_t i = 1; i < n; ++i) sum += (c[i].x != c[i - 1].x && c[i].y != c[i - 1].y) ? diag_len : res;
    r.length_m = sum;
  }
  if (q.clearance != nullptr)
    for (Cell cc : r.cells)
      r.path_min_cell_centre_distance_m = std::min(r.path_min_cell_centre_distance_m, cell_clearance_with_edge(map, *q.clearance, cc));
}

/// One query into `r` (reset here, after every check that can throw: a throw leaves r as it was).
void plan_checked(const QueryContext& q, const SearchOptions& opt, Cell start, Cell goal, SearchWorkspace& ws,
                  PlanResult& r) {
  const GridMap& map = *q.map;
  const GridMap& grid = *q.search_grid;
  const MapFields* fields = q.fields;
  check_endpoint(map, start, "start");
  check_endpoint(map, goal, "goal");
  check_fields(map, fields, opt);
  double start_clearance = std::numeric_limits<double>::infinity(), goal_clearance = start_clearance;
  if (opt.robot_radius_m > 0.0) {
    check_endpoint_clearance(q, opt, start, "start", start_clearance);
    check_endpoint_clearance(q, opt, goal, "goal", goal_clearance);
  }
  const bool jps = opt.planner == PlannerKind::jps;
  if (jps) {
    // NB: the configuration space may block an endpoint the map leaves free (JPS's own message).
    if (&grid != &map) detail::jps_check_endpoints(grid, start, goal);
    reset_result(r, start_clearance, goal_clearance);
    const JpsOutcome j = detail::jps_search_unchecked(grid, start, goal, ws.jps(),
                                                      {opt.heuristic_weight, opt.max_expansions, opt.timeout_s, opt.measure_time},
                                                      r.cells);
    finish_result(q, opt, CornerRule::need_both, start, goal, {j.found, j.status, j.cost, j.stats}, &j.length_m, r);
    return;
  }
  reset_result(r, start_clearance, goal_clearance);
  const double res = map.resolution();
  ws.begin(map.padded_size());
  const detail::SearchLimits limits{opt.max_expansions, opt.timeout_s, opt.measure_time};
  const CornerRule corner = effective_corner_rule(opt);

  // Guideline of reference8 in cell coordinates (cell centres at integers).
  std::vector<detail::GuideSegment> guide;
  if (opt.planner == PlannerKind::reference8) {
    std::vector<Vec2> pts;
    if (opt.reference8.guideline.empty()) {
      pts = {Vec2{double(start.x), double(start.y)}, Vec2{double(goal.x), double(goal.y)}};
    } else {
      for (Vec2 p : opt.reference8.guideline)
        pts.push_back({(p.x - map.origin().x) / res - 0.5, (p.y - map.origin().y) / res - 0.5});
    }
    for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
      const double ux = pts[i + 1].x - pts[i].x, uy = pts[i + 1].y - pts[i].y;
      const double l2 = ux * ux + uy * uy;
      guide.push_back({pts[i].x, pts[i].y, ux, uy, l2 > 0.0 ? 1.0 / l2 : 0.0});
    }
  }

  // One dispatch per query: moves x heuristic x (cost, evaluation).
  const detail::SearchOutcome out = with_moves(opt.connectivity, corner, [&](auto moves) {
    using Moves = decltype(moves);
    return with_heuristic(opt, goal, res, [&](const auto& heur) -> detail::SearchOutcome {
      switch (opt.planner) {
        case PlannerKind::improved: {
          const detail::ImprovedWeights w = make_weights(map, *fields, opt.improved, start, goal);
          if (opt.improved.ob_placement == ObPlacement::cost) {
            detail::ObstacleCost cost{w};
            return detail::run_search<Moves>(grid, start, goal, ws, heur, cost, detail::ImprovedCostEval{w, &cost},
                                             limits);
          }
          detail::ImprovedEval eval{w};
          return detail::run_search<Moves>(grid, start, goal, ws, heur, detail::LengthCost{}, eval, limits);
        }
        case PlannerKind::reference8: {
          detail::GuidelineEval eval{opt.heuristic_weight, opt.reference8.guideline_weight * res, guide.data(),
                                     static_cast<int>(guide.size())};
          return detail::run_search<Moves>(grid, start, goal, ws, heur, detail::LengthCost{}, eval, limits);
        }
        case PlannerKind::traditional:
        case PlannerKind::dijkstra:
        case PlannerKind::jps:  // NB: not reached (jps above)
          break;
      }
      return detail::run_search<Moves>(grid, start, goal, ws, heur, detail::LengthCost{},
                                       detail::PlainEval{opt.heuristic_weight}, limits);
    });
  });
  if (out.found) write_parent_cells(map, ws.nodes(), start, goal, r.cells);
  finish_result(q, opt, corner, start, goal, out, nullptr, r);
}

/// Lets the escape zones of start and goal into a configuration space for one
/// query and blocks them again afterwards (RAII), so a Planner's space is reused.
class CarveGuard {
 public:
  CarveGuard(GridMap& cspace, const GridMap& map, const SearchOptions& opt, Cell start, Cell goal) : cs_(cspace) {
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
  ~CarveGuard() {
    for (Cell c : carved_) cs_.set_blocked(c, true);
  }
  CarveGuard(const CarveGuard&) = delete;
  CarveGuard& operator=(const CarveGuard&) = delete;

 private:
  GridMap& cs_;
  std::vector<Cell> carved_;
};

}  // namespace

namespace {
/// The clearance field a radius-R query reads: the caller's (MapFields::compute
/// fills it) or, when absent, one computed into `own`.
const DistanceField* clearance_for(const GridMap& map, const MapFields* fields, const SearchOptions& opt,
                                   std::optional<DistanceField>& own) {
  if (opt.robot_radius_m <= 0.0) return nullptr;
  if (fields != nullptr && fields->clearance.values().size() == map.padded_size()) return &fields->clearance;
  own = DistanceField::compute(map);
  return &*own;
}
}  // namespace

PlanResult plan_with_workspace(const GridMap& map, const MapFields* fields, const SearchOptions& opt, Cell start,
                               Cell goal, SearchWorkspace& ws) {
  validate(opt);
  check_fields_belong(map, fields);
  QueryContext q{&map, &map, fields, nullptr};
  std::optional<DistanceField> own;
  q.clearance = clearance_for(map, fields, opt, own);
  PlanResult r;
  if (q.clearance == nullptr) {
    plan_checked(q, opt, start, goal, ws, r);
    return r;
  }
  ConfigurationSpace cs = ConfigurationSpace::build(map, *q.clearance, opt.robot_radius_m);
  GridMap grid = cs.grid();
  CarveGuard carve(grid, map, opt, start, goal);
  q.search_grid = &grid;
  plan_checked(q, opt, start, goal, ws, r);
  return r;
}

// ---------------------------------------------------------------- Planner ---

struct Planner::Impl {
  const GridMap* map = nullptr;
  SearchOptions opt;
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
  if (fields == nullptr && needs_obstacle_fields(opt)) {
    impl_->owned = MapFields::compute_for_search(map, opt);
    impl_->fields = &*impl_->owned;
  } else {
    impl_->fields = fields;
  }
  check_fields(map, impl_->fields, opt);
  check_fields_belong(map, impl_->fields);
  impl_->clearance = clearance_for(map, impl_->fields, opt, impl_->own_clearance);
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
  QueryContext q{im.map, im.map, im.fields, im.clearance};
  if (im.clearance == nullptr) {
    plan_checked(q, im.opt, start, goal, im.ws, out);
    return;
  }
  CarveGuard carve(im.cspace, *im.map, im.opt, start, goal);
  q.search_grid = &im.cspace;
  plan_checked(q, im.opt, start, goal, im.ws, out);
}

namespace {
Cell world_endpoint(const GridMap& m, Vec2 p, const char* which) {
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !m.contains(p))
    throw InvalidInput(std::string(which) + " point (" + num(p.x) + ", " + num(p.y) + ") m is outside the map");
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
