/// SearchOptions: names, the planners' defaults, the declared options and validate().
#include <cmath>
#include <limits>
#include <string>

#include "core/option_member.hpp"
#include "chargenav/core/error.hpp"
#include "chargenav/core/options.hpp"
#include "chargenav/search/planner.hpp"
#include "chargenav/search/planner_registry.hpp"

namespace chargenav {

// ------------------------------------------------------------------ names ---

std::string_view to_string(PlannerKind kind) {
  switch (kind) {
    case PlannerKind::traditional: return "traditional";
    case PlannerKind::improved: return "improved";
    case PlannerKind::dijkstra: return "dijkstra";
    case PlannerKind::reference8: return "reference8";
    case PlannerKind::jps: return "jps";
  }
  return "?";
}
std::string_view to_string(Connectivity c) { return c == Connectivity::four ? "4" : "8"; }
std::string_view to_string(CornerRule r) {
  switch (r) {
    case CornerRule::allow: return "allow";
    case CornerRule::need_both: return "need_both";
    case CornerRule::need_one: return "need_one";
  }
  return "?";
}
std::string_view to_string(Heuristic h) {
  switch (h) {
    case Heuristic::manhattan: return "manhattan";
    case Heuristic::octile: return "octile";
    case Heuristic::euclidean: return "euclidean";
    case Heuristic::chebyshev: return "chebyshev";
    case Heuristic::zero: return "zero";
  }
  return "?";
}
std::string_view to_string(ObPlacement p) { return p == ObPlacement::heuristic ? "heuristic" : "cost"; }
std::string_view to_string(ProgressReading p) {
  return p == ProgressReading::remaining_ratio ? "remaining_ratio" : "one_minus_remaining";
}
std::string_view to_string(EndpointPolicy p) { return p == EndpointPolicy::reject ? "reject" : "escape"; }

CornerRule effective_corner_rule(const SearchOptions& opt) noexcept {
  return opt.robot_radius_m > 0.0 ? CornerRule::need_both : opt.corner_rule;
}

namespace {

/// The enum value named `name` among `values` (spelled by to_string), else InvalidInput.
template <class E>
E parse_named(std::string_view what, std::string_view name, std::initializer_list<E> values) {
  std::string list;
  for (const E e : values) {
    if (name == to_string(e)) return e;
    list += (list.empty() ? "" : ", ") + std::string(to_string(e));
  }
  option_error(what, "one of " + list, "'" + std::string(name) + "'");
}

}  // namespace

PlannerKind parse_planner_kind(std::string_view name) {
  return parse_named("planner", name, {PlannerKind::traditional, PlannerKind::improved, PlannerKind::dijkstra,
                                       PlannerKind::reference8, PlannerKind::jps});
}
Connectivity parse_connectivity(std::string_view name) {
  return parse_named("connectivity", name, {Connectivity::four, Connectivity::eight});
}
CornerRule parse_corner_rule(std::string_view name) {
  return parse_named("corner_rule", name, {CornerRule::allow, CornerRule::need_both, CornerRule::need_one});
}
Heuristic parse_heuristic(std::string_view name) {
  return parse_named("heuristic", name,
                     {Heuristic::manhattan, Heuristic::octile, Heuristic::euclidean, Heuristic::chebyshev, Heuristic::zero});
}
ObPlacement parse_ob_placement(std::string_view name) {
  return parse_named("ob_placement", name, {ObPlacement::heuristic, ObPlacement::cost});
}
EndpointPolicy parse_endpoint_policy(std::string_view name) {
  return parse_named("endpoints", name, {EndpointPolicy::reject, EndpointPolicy::escape});
}
ProgressReading parse_progress_reading(std::string_view name) {
  return parse_named("progress", name, {ProgressReading::remaining_ratio, ProgressReading::one_minus_remaining});
}

// --------------------------------------------------------------- defaults ---

// NB: each planner's defaults are its registry row's (planner_rows.cpp).
SearchOptions default_options(PlannerKind kind) { return PlannerRegistry::builtin(kind).defaults(false); }
SearchOptions paper_options(PlannerKind kind) { return PlannerRegistry::builtin(kind).defaults(true); }

SearchOptions movingai_options() {
  SearchOptions o = default_options(PlannerKind::traditional);
  o.heuristic = Heuristic::octile;
  o.corner_rule = CornerRule::need_both;
  return o;
}

// ------------------------------------------------------- declared options ---

namespace {

/// The improved planner's options (SPEC Eq. 3-8), in the order of the docs' tables.
template <class O>
void visit_improved(OptionVisitor& v, O& o) {
  const OptionBounds nonneg = OptionBounds::non_negative();
  v.real(CHARGENAV_MEMBER(o, improved.w_base1), nonneg, "w_base1 (Eq. 5)");
  v.real(CHARGENAV_MEMBER(o, improved.w_base2), nonneg, "w_base2 (Eq. 5)");
  v.real(CHARGENAV_MEMBER(o, improved.delta_w), nonneg, "delta w (Eq. 5)");
  v.real(CHARGENAV_MEMBER(o, improved.w1_min), nonneg, "lower bound of w1");
  v.real(CHARGENAV_MEMBER(o, improved.w1_max), nonneg, "upper bound of w1");
  v.real(CHARGENAV_MEMBER(o, improved.w2_min), nonneg, "lower bound of w2");
  v.real(CHARGENAV_MEMBER(o, improved.w2_max), nonneg, "upper bound of w2");
  v.real(CHARGENAV_MEMBER(o, improved.density_radius_m), OptionBounds::positive(),
         "radius r (m) of the obstacle density E (Eq. 7)");
  // NB: Ob's three options' old flat names (improved.ob_*) are aliases; the CLI flags
  // keep their spelling (--ob-radius-m, OptionSpec::flag_leaf).
  v.real(CHARGENAV_MEMBER(o, improved.ob.truncation_radius_m), nonneg.or_infinity(),
         "Ob (Eq. 3) counts the obstacle cells within this radius (m); 0 or inf: all",
         {.alias = "improved.ob_radius_m"});
  v.choice(CHARGENAV_MEMBER(o, improved.ob.scaling),
           std::vector<std::pair<std::string, ObScaling>>{{"per_cell", ObScaling::per_cell},
                                                          {"area_fraction", ObScaling::area_fraction}},
           "Ob per obstacle cell (literal Eq. 3) or as the weighted share of the disc's area",
           {.alias = "improved.ob_scaling"});
  v.flag(CHARGENAV_MEMBER(o, improved.ob.outside_is_obstacle),
         "the cells beyond the map edge count as obstacles in Ob and E", {.alias = "improved.ob_outside_is_obstacle"});
  v.choice(CHARGENAV_MEMBER(o, improved.ob_placement), choice_names({ObPlacement::heuristic, ObPlacement::cost}),
           "Ob in the heuristic (literal Eq. 4) or accumulated as a cost along G");
  v.real(CHARGENAV_MEMBER(o, improved.ob_scale), nonneg, "lambda: Ob enters as lambda Ob");
  v.choice(CHARGENAV_MEMBER(o, improved.progress),
           choice_names({ProgressReading::remaining_ratio, ProgressReading::one_minus_remaining}),
           "the progress P of Eq. 8: d(n,goal)/d(start,goal) or 1 minus it");
}

/// The preset (OptionSet::apply_preset): a planner or a reading selected, the options
/// start from that planner's defaults (default_options: physical units; paper_options:
/// the literal Eq. 3-8); the other options apply on top (OptionSet::apply). The
/// robot's radius, the endpoint policy and the cut-offs are kept.
void select_planner_defaults(SearchOptions& o, const std::vector<OptionAssignment>& sel) {
  PlannerKind kind = o.planner;
  bool paper = false;
  for (const auto& [name, v] : sel) {
    if (name == "planner") kind = parse_planner_kind(std::get<std::string>(v));
    if (name == "reading") paper = std::get<std::string>(v) == "paper";
  }
  const SearchOptions keep = o;
  o = paper ? paper_options(kind) : default_options(kind);
  o.robot_radius_m = keep.robot_radius_m;
  o.endpoints = keep.endpoints;
  o.max_expansions = keep.max_expansions;
  o.timeout_s = keep.timeout_s;
  o.measure_time = keep.measure_time;
}

}  // namespace

namespace {

template <class O>
void visit_search(OptionVisitor& v, O& o) {
  constexpr long long kMax = std::numeric_limits<long long>::max();
  const OptionBounds nonneg = OptionBounds::non_negative();
  v.choice(CHARGENAV_MEMBER(o, planner),
           choice_names({PlannerKind::traditional, PlannerKind::improved, PlannerKind::dijkstra,
                         PlannerKind::reference8, PlannerKind::jps}),
           "the grid planner; every option below starts from its defaults (docs/search.md)", {.selects = true});
  v.selector("reading", {"physical", "paper"},
             "improved: the physical-units reading of Eq. 3-8 (default) or the paper's literal one; chooses the "
             "defaults like planner",
             {.surfaces = kOptionYaml | kOptionCli});
  v.choice(CHARGENAV_MEMBER(o, heuristic),
           choice_names(
               {Heuristic::manhattan, Heuristic::octile, Heuristic::euclidean, Heuristic::chebyshev, Heuristic::zero}),
           "H(n) to the goal");
  v.choice(CHARGENAV_MEMBER(o, connectivity), choice_names({Connectivity::four, Connectivity::eight}),
           "4 or 8 neighbours");
  v.choice(CHARGENAV_MEMBER(o, corner_rule),
           choice_names({CornerRule::allow, CornerRule::need_both, CornerRule::need_one}),
           "when a diagonal move may pass next to obstacles");
  v.real(CHARGENAV_MEMBER(o, heuristic_weight), nonneg, "multiplier w on H (traditional, dijkstra, reference8)");
  // NB: the old top-level name guideline_weight is the alias (and the CLI flag --guideline-weight).
  v.real(CHARGENAV_MEMBER(o, reference8.guideline_weight), nonneg,
         "reference8: weight k of the distance to the guideline", {.alias = "guideline_weight"});
  visit_improved(v, o);
  v.real(CHARGENAV_MEMBER(o, robot_radius_m), nonneg,
         "plan for a disc of this radius (m): the path keeps it from obstacles, unknown cells and the map edge",
         {.surfaces = kOptionCli | kOptionJson});
  v.choice(CHARGENAV_MEMBER(o, endpoints), choice_names({EndpointPolicy::reject, EndpointPolicy::escape}),
           "a start or goal closer than the radius: reject (error) or escape (plan out of it)",
           {.surfaces = kOptionCli | kOptionJson});
  v.integer(CHARGENAV_MEMBER(o, max_expansions), 0, kMax, "stop the search after this many expansions (0 = no limit)");
  v.real(CHARGENAV_MEMBER(o, timeout_s), nonneg, "stop the search after this many seconds (0 = no limit)");
}

}  // namespace

const OptionSet<SearchOptions>& search_option_set() {
  static const OptionSet<SearchOptions> set(default_options(PlannerKind::improved), visit_search<SearchOptions>,
                                            visit_search<const SearchOptions>, select_planner_defaults);
  return set;
}

// ------------------------------------------------------------- validation ---

void validate(const SearchOptions& opt) {
  // 1. Every declared field within its constraint.
  search_option_set().validate(opt, "search");
  // 2. What one field cannot say alone.
  const ImprovedOptions& im = opt.improved;
  require_ordered(im.w1_min, im.w1_max, "search.improved.w1_min", "improved.w1_max");
  require_ordered(im.w2_min, im.w2_max, "search.improved.w2_min", "improved.w2_max");
  const auto& gl = opt.reference8.guideline;
  if (gl.size() == 1) option_error("search.reference8.guideline", "at least 2 points (or none)", "1");
  for (std::size_t i = 0; i < gl.size(); ++i)
    if (!std::isfinite(gl[i].x) || !std::isfinite(gl[i].y))
      option_error("search.reference8.guideline[" + std::to_string(i) + "]", "a finite point", "a non-finite one");
  // 3. What the planner's row checks (e.g. JPS's one move rule).
  if (const PlannerRow& row = planner_row(opt); row.validate) row.validate(opt);
}

}  // namespace chargenav
