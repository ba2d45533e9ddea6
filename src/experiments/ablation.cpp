/// Ablations of the improved A* (include/chargenav/experiments/ablation.hpp).
#include "chargenav/experiments/ablation.hpp"

#include <map>

#include "chargenav/core/error.hpp"
#include "chargenav/core/options.hpp"

namespace chargenav {

AblationVariant improved_variant(CornerRule corner, const std::string& ob, bool adaptive_weights) {
  AblationVariant v;
  v.planner = "improved";
  v.corner = corner;
  v.ob = ob;
  v.weights = adaptive_weights ? "adaptive" : "fixed";
  v.search = paper_options(PlannerKind::improved);
  v.search.corner_rule = corner;
  if (ob == "physical") {
    // The physical-units reading's Ob and E (truncated, area fraction, edge counted,
    // in the cost); the heuristic stays the paper's so that only Ob changes.
    v.search.improved = default_options(PlannerKind::improved).improved;
  } else if (ob == "off") {
    v.search.improved.ob_scale = 0.0;
  } else if (ob != "literal") {
    option_error("ablation.ob", "one of off, literal, physical", "'" + ob + "'");
  }
  if (!adaptive_weights) v.search.improved.delta_w = 0.0;  // Eq. 5: w1 = w_base1 = 1, w2 = w_base2 = 1
  v.name = "improved " + std::string(to_string(corner)) + " Ob=" + ob + " w=" + v.weights;
  return v;
}

namespace {
/// A baseline (no Ob, no weights): `planner` with its default options and this corner rule.
AblationVariant baseline(const char* label, SearchOptions opt, CornerRule corner) {
  AblationVariant v;
  v.planner = label;
  v.corner = corner;
  v.ob = "-";
  v.weights = "-";
  v.search = std::move(opt);
  v.search.corner_rule = corner;
  v.name = std::string(label) + " " + std::string(to_string(corner));
  return v;
}
}  // namespace

AblationVariant traditional_variant(CornerRule corner) {
  return baseline("traditional", paper_options(PlannerKind::traditional), corner);
}

AblationVariant shortest_variant(CornerRule corner) {
  return baseline("shortest", default_options(PlannerKind::dijkstra), corner);
}

std::vector<AblationVariant> astar_ablation_variants() {
  constexpr CornerRule kRules[] = {CornerRule::allow, CornerRule::need_one, CornerRule::need_both};
  std::vector<AblationVariant> out;
  for (CornerRule r : kRules) out.push_back(traditional_variant(r));
  for (CornerRule r : kRules)
    for (const char* ob : kAblationObReadings)
      for (bool adaptive : {false, true}) out.push_back(improved_variant(r, ob, adaptive));
  return out;
}

std::vector<AblationRow> run_ablation(const GridMap& map, Cell start, Cell goal,
                                      const std::vector<AblationVariant>& variants, const MetricOptions& clearance,
                                      const MetricOptions& collision) {
  // NB: one MapFields per distinct Ob reading (ob_scale and the Ob options are
  // part of what a planner checks its fields against).
  std::map<std::string, MapFields> fields;
  const MapFields base = MapFields::compute(map, default_options(PlannerKind::dijkstra));
  std::vector<AblationRow> rows;
  rows.reserve(variants.size());
  for (const AblationVariant& v : variants) {
    const MapFields* f = &base;
    if (needs_obstacle_fields(v.search)) {
      auto it = fields.find(v.ob);
      if (it == fields.end()) it = fields.emplace(v.ob, MapFields::compute_for_search(map, v.search)).first;
      f = &it->second;
    }
    Planner p(map, v.search, f);
    const PlanResult r = p.plan(start, goal);
    AblationRow row;
    row.variant = v.name;
    row.found = r.found;
    row.expanded = r.stats.expanded;
    if (r.found) {
      const PathMetrics m = measure_path(map, base.clearance, r.path, clearance);
      const CollisionStats c = collision_stats(map, base.clearance, r.path, collision);
      row.length_m = m.length_m;
      row.min_clearance_m = m.min_clearance_m;
      row.collision_rate = c.collision_rate;
      row.segment_collision_rate = c.segment_collision_rate;
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace chargenav
