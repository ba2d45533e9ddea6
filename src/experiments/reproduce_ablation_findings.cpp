/// `reproduce`: what the improved A*'s ablation shows, computed from its rows.
#include <cmath>
#include <functional>
#include <map>
#include <sstream>
#include <tuple>

#include "reproduce_parts.hpp"

namespace chargenav::reproduce_detail {

namespace {
constexpr CornerRule kRules[] = {CornerRule::allow, CornerRule::need_one, CornerRule::need_both};
}  // namespace

const AblationRow* find_row(const std::vector<AblationRow>& rows, const std::string& name) {
  for (const AblationRow& r : rows)
    if (r.variant == name) return &r;
  return nullptr;
}

MeanCi sweep_mean(const SweepResult& sw, const std::string& planner, const std::function<double(const SweepMapRow&)>& get) {
  std::vector<double> v;
  for (const SweepMapRow& r : sw.maps)
    if (r.planner == planner && r.found && std::isfinite(get(r))) v.push_back(get(r));
  return mean_ci(v, sw.config.confidence);
}

/// The computed findings of the ablation, in words.
std::string ablation_findings(const AblationResults& ab) {
  std::ostringstream s;
  const SweepResult& sw = ab.sweep;
  // Per map of the sweep: planner -> row.
  std::map<std::tuple<int, double, int>, std::map<std::string, const SweepMapRow*>> by_map;
  for (const SweepMapRow& r : sw.maps) by_map[{r.size, r.density, r.map_index}][r.planner] = &r;
  auto count_maps = [&](auto pred) {
    std::size_t k = 0;
    for (const auto& [key, m] : by_map) k += pred(m) ? 1 : 0;
    return k;
  };
  const std::size_t maps = by_map.size();
  const std::string imp = "improved need_both Ob=literal w=adaptive";
  // 1. The corner rule.
  std::size_t nb = 0, nb_half = 0, al = 0, al_zero = 0;
  for (const SweepMapRow& r : sw.maps) {
    if (!r.found) continue;
    const bool need_both = r.planner.find("need_both") != std::string::npos;
    const bool allow = r.planner.find(" allow") != std::string::npos;
    nb += need_both ? 1 : 0;
    nb_half += need_both && r.min_clearance_m >= 0.5 - 1e-9 ? 1 : 0;
    al += allow ? 1 : 0;
    al_zero += allow && r.min_clearance_m < 1e-9 ? 1 : 0;
  }
  std::size_t pm_nb = 0, pm_nb_half = 0;
  for (const auto& [m, rows] : ab.maps)
    for (const AblationRow& r : rows)
      if (r.found && r.variant.find("need_both") != std::string::npos) {
        ++pm_nb;
        pm_nb_half += r.min_clearance_m >= 0.5 - 1e-9 ? 1 : 0;
      }
  s << "**What the ablation shows.**\n\n"
    << "- *The 0.5 m minimum safe distance and the 0 % CR come from the corner rule, not from Eq. 3-8.* Every "
       "need_both path keeps >= 0.5 m (half a cell: a path between cell centres that never cuts a corner cannot come "
       "closer): " << pm_nb_half << " of " << pm_nb << " need_both paths on the paper maps, " << nb_half << " of "
    << nb << " over the sweep, with or without Ob, fixed or adaptive weights, traditional A* included. With corners "
       "allowed, " << al_zero << " of " << al << " paths of the sweep touch an obstacle's corner (min safe distance 0), "
       "Ob or not.\n";
  // 2. Lengths: improved vs the shortest no-corner-cutting path.
  std::string eq;
  for (const auto& [m, rows] : ab.maps) {
    const AblationRow* a = find_row(rows, imp);
    const AblationRow* b = find_row(rows, "shortest need_both");
    if (a && b && a->found && b->found)
      eq += " " + m + " " + fmt(a->length_m, 2) + " vs " + fmt(b->length_m, 2) + (std::abs(a->length_m - b->length_m) < 1e-9 ? " (equal);" : ";");
  }
  const std::size_t same_len = count_maps([&](const auto& m) {
    const auto a = m.find(imp), b = m.find("shortest need_both");
    return a != m.end() && b != m.end() && a->second->found && b->second->found &&
           std::abs(a->second->length_m - b->second->length_m) < 1e-9;
  });
  s << "- *Length.* The reproduction's improved planner against the shortest need_both path on the paper maps:" << eq
    << " over the sweep its path is exactly the shortest no-corner-cutting one on " << same_len << " of " << maps
    << " maps. So most of its extra length over traditional A* is the price of not cutting corners; Ob and the "
       "weights add the rest.\n";
  // 3. Ob and the weights under need_both.
  auto mean_of = [&](const std::string& name, auto get) { return sweep_mean(sw, name, get); };
  const auto ratio = [](const SweepMapRow& r) { return r.length_ratio; };
  const auto expd = [](const SweepMapRow& r) { return double(r.expanded); };
  for (const char* rule : {"allow", "need_both"}) {
    const std::string base = std::string("improved ") + rule + " Ob=";
    s << "- *Ob with " << rule << "* (adaptive weights), length ratio: off " << mean_pm(mean_of(base + "off w=adaptive", ratio), 3)
      << ", literal " << mean_pm(mean_of(base + "literal w=adaptive", ratio), 3) << ", physical "
      << mean_pm(mean_of(base + "physical w=adaptive", ratio), 3) << "; expanded nodes: off "
      << mean_pm(mean_of(base + "off w=adaptive", expd), 0) << ", literal " << mean_pm(mean_of(base + "literal w=adaptive", expd), 0)
      << ", physical " << mean_pm(mean_of(base + "physical w=adaptive", expd), 0) << ". Min safe distance: off "
      << mean_pm(mean_of(base + "off w=adaptive", [](const SweepMapRow& r) { return r.min_clearance_m; }), 3)
      << ", literal " << mean_pm(mean_of(base + "literal w=adaptive", [](const SweepMapRow& r) { return r.min_clearance_m; }), 3)
      << ", physical " << mean_pm(mean_of(base + "physical w=adaptive", [](const SweepMapRow& r) { return r.min_clearance_m; }), 3)
      << " m.\n";
  }
  const std::size_t w_same = count_maps([&](const auto& m) {
    const auto a = m.find("improved need_both Ob=literal w=fixed"), b = m.find(imp);
    return a != m.end() && b != m.end() && a->second->found && b->second->found &&
           std::abs(a->second->length_m - b->second->length_m) < 1e-9;
  });
  s << "- *The adaptive weights (Eq. 5-8)* change the literal need_both path's length on " << maps - w_same << " of "
    << maps << " maps (fixed w1 = w2 = 1 on the rest gives the same length).\n";
  // 4. The ablation's own check: Ob off + fixed weights = traditional.
  std::size_t agree = 0, total = 0;
  for (CornerRule r : kRules) {
    const std::string rule(to_string(r));
    for (const auto& [key, m] : by_map) {
      const auto a = m.find("improved " + rule + " Ob=off w=fixed"), b = m.find("traditional " + rule);
      if (a == m.end() || b == m.end()) continue;
      ++total;
      agree += a->second->found == b->second->found && std::abs(a->second->length_m - b->second->length_m) < 1e-9 ? 1 : 0;
    }
  }
  s << "- *Check:* improved with Ob off and fixed weights gives traditional A*'s length on " << agree << " of " << total
    << " (map, corner rule) pairs of the sweep.\n";
  return s.str();
}

}  // namespace chargenav::reproduce_detail
