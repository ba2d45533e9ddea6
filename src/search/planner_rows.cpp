/// The built-in planners as registry rows (search/planner_registry.hpp): their
/// names, defaults, checks and the one dispatch of each into the A* engine's
/// policies (search/engine.hpp) or JPS (search/jps.hpp). A new built-in planner is
/// a PlannerKind (planner.hpp) and a row here.
#include <cmath>
#include <string>
#include <vector>

#include "chargenav/core/options.hpp"
#include "chargenav/search/engine.hpp"
#include "chargenav/search/jps.hpp"
#include "chargenav/search/planner_registry.hpp"
#include "query.hpp"

namespace chargenav {

namespace {

// ------------------------------------------------------------ A* dispatch ---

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

/// Calls f with the heuristic policy `h` (5 variants).
template <class F>
detail::SearchOutcome with_heuristic(Heuristic h, Cell goal, double res, F&& f) {
  switch (h) {
    case Heuristic::manhattan: return f(detail::ManhattanH(goal, res));
    case Heuristic::octile: return f(detail::OctileH(goal, res));
    case Heuristic::euclidean: return f(detail::EuclideanH(goal, res));
    case Heuristic::chebyshev: return f(detail::ChebyshevH(goal, res));
    case Heuristic::zero: break;
  }
  return f(detail::ZeroH(goal, res));
}

/// Runs the engine with the moves and heuristic of `q` and the cost and evaluation
/// policies `make(heur)` returns as a pair, then writes the parent cells (one
/// dispatch per query: moves x heuristic x (cost, evaluation)).
template <class Eval>
PlannerOutput run_astar(const PlannerQuery& q, Heuristic h, std::vector<Cell>& cells, Eval&& eval_for) {
  const SearchOptions& opt = *q.options;
  const GridMap& map = *q.map;
  SearchWorkspace& ws = *q.workspace;
  ws.begin(map.padded_size());
  const detail::SearchLimits limits{opt.max_expansions, opt.timeout_s, opt.measure_time};
  const detail::SearchOutcome out = with_moves(opt.connectivity, q.corner, [&](auto moves) {
    using Moves = decltype(moves);
    return with_heuristic(h, q.goal, map.resolution(), [&](const auto& heur) -> detail::SearchOutcome {
      return eval_for([&](const auto& cost, const auto& eval) {
        return detail::run_search<Moves>(*q.grid, q.start, q.goal, ws, heur, cost, eval, limits);
      });
    });
  });
  PlannerOutput r{out.found, out.status, out.goal_g, std::nan(""), out.stats};
  if (out.found) {
    // r.cells from the A* parent moves: one walk to count, one to write back to front,
    // so the vector is sized once (no push_back growth, no reverse).
    const detail::NodeRecord* nodes = ws.nodes();
    const int s_idx = map.index(q.start), g_idx = map.index(q.goal), stride = map.stride();
    std::size_t n = 1;
    for (int i = g_idx; i != s_idx; i = detail::parent_index(nodes[i], i, stride)) ++n;
    cells.resize(n);
    Cell* o = cells.data() + n;
    for (int i = g_idx;; i = detail::parent_index(nodes[i], i, stride)) {
      *--o = map.cell_of(i);
      if (i == s_idx) break;
    }
    // NB: summed in path order with the engine's move lengths, so for length-cost
    // planners length_m == cost exactly (JPS sums the same moves in the same order).
    r.length_m = detail::move_length_sum(map, cells);
  }
  return r;
}

/// F = G + w H with the move length as cost (traditional, dijkstra).
PlannerOutput run_plain(const PlannerQuery& q, Heuristic h, std::vector<Cell>& cells) {
  return run_astar(q, h, cells, [&](auto&& search) {
    return search(detail::LengthCost{}, detail::PlainEval{q.options->heuristic_weight});
  });
}

/// The improved F of Eq. 3-8, Ob in the heuristic or along G.
PlannerOutput run_improved(const PlannerQuery& q, std::vector<Cell>& cells) {
  const ImprovedOptions& im = q.options->improved;
  detail::ImprovedWeights w;
  w.terms = q.fields->improved_terms.data();
  w.gx = q.goal.x;
  w.gy = q.goal.y;
  const double d0 = std::hypot(double(q.start.x - q.goal.x), double(q.start.y - q.goal.y));
  w.inv_d0 = d0 > 0.0 ? 1.0 / d0 : 0.0;
  w.one_minus = im.progress == ProgressReading::one_minus_remaining;
  w.w_base1 = im.w_base1;
  w.w_base2 = im.w_base2;
  w.dw = im.delta_w;
  w.w1_min = im.w1_min;
  w.w1_max = im.w1_max;
  w.w2_min = im.w2_min;
  w.w2_max = im.w2_max;
  return run_astar(q, q.options->heuristic, cells, [&](auto&& search) {
    if (im.ob_placement == ObPlacement::cost) {
      detail::ObstacleCost cost{w};
      return search(cost, detail::ImprovedCostEval{w, &cost});
    }
    return search(detail::LengthCost{}, detail::ImprovedEval{w});
  });
}

/// reference8: F = G + w H + k D(n, guideline), the guideline in cell coordinates
/// (cell centres at integers).
PlannerOutput run_reference8(const PlannerQuery& q, std::vector<Cell>& cells) {
  const SearchOptions& opt = *q.options;
  const GridMap& map = *q.map;
  const double res = map.resolution();
  std::vector<Vec2> pts;
  if (opt.reference8.guideline.empty()) {
    pts = {Vec2{double(q.start.x), double(q.start.y)}, Vec2{double(q.goal.x), double(q.goal.y)}};
  } else {
    for (Vec2 p : opt.reference8.guideline)
      pts.push_back({(p.x - map.origin().x) / res - 0.5, (p.y - map.origin().y) / res - 0.5});
  }
  std::vector<detail::GuideSegment> guide;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const double ux = pts[i + 1].x - pts[i].x, uy = pts[i + 1].y - pts[i].y;
    const double l2 = ux * ux + uy * uy;
    guide.push_back({pts[i].x, pts[i].y, ux, uy, l2 > 0.0 ? 1.0 / l2 : 0.0});
  }
  return run_astar(q, opt.heuristic, cells, [&](auto&& search) {
    return search(detail::LengthCost{}, detail::GuidelineEval{opt.heuristic_weight, opt.reference8.guideline_weight * res,
                                                              guide.data(), static_cast<int>(guide.size())});
  });
}

/// Jump Point Search on the query's grid.
PlannerOutput run_jps(const PlannerQuery& q, std::vector<Cell>& cells) {
  const SearchOptions& opt = *q.options;
  const JpsOutcome j = detail::jps_search_unchecked(
      *q.grid, q.start, q.goal, q.workspace->jps(),
      {opt.heuristic_weight, opt.max_expansions, opt.timeout_s, opt.measure_time}, cells);
  return {j.found, j.status, j.cost, j.length_m, j.stats};
}

// --------------------------------------------------------------- defaults ---

/// The options every built-in starts from: 8-connected, the given corner rule and H.
SearchOptions base_options(PlannerKind kind, CornerRule corner, Heuristic h) {
  SearchOptions o;
  o.planner = kind;
  o.connectivity = Connectivity::eight;
  o.corner_rule = corner;
  o.heuristic = h;
  return o;
}

/// improved: the paper's literal Eq. 3-8, or the physical-units reading (docs/search.md).
SearchOptions improved_defaults(bool paper) {
  // SPEC Eq. 3-8 as printed. need_both: the paper's improved paths never graze a
  // corner and keep >= 0.5 m (half a cell) from every obstacle (Table 1, Fig. 5a);
  // a path of cell centres under need_both keeps exactly that (docs/search.md).
  // Manhattan: Eq. 4's H is Eq. 2's. ImprovedOptions{}: Ob over all cells, in F.
  SearchOptions o = base_options(PlannerKind::improved, CornerRule::need_both, Heuristic::manhattan);
  if (paper) return o;
  // The physical-units reading of Eq. 3-8 (docs/search.md): every quantity in
  // metres or as a share of area, so the planner behaves the same at any cell size.
  // 1. Octile H: admissible for the length, so only w1 in [1, 1.2] (Eq. 5) inflates it.
  o.heuristic = Heuristic::octile;
  ImprovedOptions& im = o.improved;
  // 2. Ob: the 1/(1+d)-weighted obstacle share of the 1.5 m disc, the edge (and the
  //    unknown cells, blocked by default) counted, in [0, 1].
  im.ob.scaling = ObScaling::area_fraction;
  im.ob.truncation_radius_m = kPhysicalRadiusM;
  im.ob.outside_is_obstacle = true;
  // 3. Ob along G: it shapes the path (a cost per metre), not only the expansion order.
  im.ob_placement = ObPlacement::cost;
  im.ob_scale = kPhysicalObScale;
  // 4. E over the same disc (one FFT pass computes both).
  im.density_radius_m = kPhysicalRadiusM;
  return o;
}

/// JPS exists for one move rule and H only (search/jps.hpp).
void validate_jps(const SearchOptions& opt) {
  if (opt.connectivity != Connectivity::eight) option_error("search.connectivity", "8 for planner jps", "4");
  if (effective_corner_rule(opt) != CornerRule::need_both)
    option_error("search.corner_rule", "need_both for planner jps (no corner cutting)",
                 std::string(to_string(opt.corner_rule)));
  if (opt.heuristic != Heuristic::octile)
    option_error("search.heuristic", "octile for planner jps", std::string(to_string(opt.heuristic)));
}

/// The rows, indexed by PlannerKind.
std::vector<PlannerRow> make_builtin_rows() {
  std::vector<PlannerRow> rows(5);
  // SPEC Eq. 1-2; corner rule allow: the paper's traditional paths graze
  // obstacle corners (SPEC "Reading on corners", Fig. 4a).
  PlannerRow& trad = rows[static_cast<int>(PlannerKind::traditional)];
  trad.name = "traditional";
  trad.label = "traditional A*";
  trad.colour = {0.929, 0.694, 0.125};  // render's colors::yellow
  trad.defaults = [](bool) { return base_options(PlannerKind::traditional, CornerRule::allow, Heuristic::manhattan); };
  trad.run = [](const PlannerQuery& q, std::vector<Cell>& c) { return run_plain(q, q.options->heuristic, c); };

  PlannerRow& imp = rows[static_cast<int>(PlannerKind::improved)];
  imp.name = "improved";
  imp.label = "improved A*";
  imp.colour = {0.494, 0.184, 0.556};  // render's colors::purple
  imp.needs_fields = true;
  imp.defaults = improved_defaults;
  imp.run = run_improved;

  PlannerRow& dij = rows[static_cast<int>(PlannerKind::dijkstra)];
  dij.name = "dijkstra";
  dij.label = "Dijkstra";
  dij.defaults = [](bool) { return base_options(PlannerKind::dijkstra, CornerRule::allow, Heuristic::zero); };
  dij.run = [](const PlannerQuery& q, std::vector<Cell>& c) { return run_plain(q, Heuristic::zero, c); };

  // Same base as traditional (Manhattan, allow), so that the guideline term
  // is the only difference; the paper's reference [8] paths also collide.
  PlannerRow& ref = rows[static_cast<int>(PlannerKind::reference8)];
  ref.name = "reference8";
  ref.label = "reference8 A*";
  ref.defaults = [](bool) { return base_options(PlannerKind::reference8, CornerRule::allow, Heuristic::manhattan); };
  ref.run = run_reference8;

  PlannerRow& jps = rows[static_cast<int>(PlannerKind::jps)];
  jps.name = "jps";
  jps.label = "JPS";
  jps.defaults = [](bool) { return base_options(PlannerKind::jps, CornerRule::need_both, Heuristic::octile); };
  jps.validate = validate_jps;
  // NB: the configuration space may block an endpoint the map leaves free (JPS's own message).
  jps.check = [](const PlannerQuery& q) { detail::jps_check_endpoints(*q.grid, q.start, q.goal); };
  jps.run = run_jps;
  return rows;
}

}  // namespace

const PlannerRow& PlannerRegistry::builtin(PlannerKind kind) {
  static const std::vector<PlannerRow> rows = make_builtin_rows();
  return rows[static_cast<std::size_t>(kind)];
}

}  // namespace chargenav
