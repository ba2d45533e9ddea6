/// `reproduce`: the improved A*'s ablation (corner rule x Ob x weights, and
/// traditional with each corner rule) on the paper maps and over a sweep.
#include <cmath>
#include <functional>
#include <map>
#include <tuple>
#include <filesystem>
#include <sstream>

#include "chargenav/core/error.hpp"
#include "chargenav/experiments/report_check.hpp"
#include "chargenav/render/chart.hpp"
#include "reproduce_parts.hpp"

namespace chargenav::cli {

namespace {
namespace fs = std::filesystem;

constexpr CornerRule kRules[] = {CornerRule::allow, CornerRule::need_one, CornerRule::need_both};

std::vector<AblationVariant> with_shortest(std::vector<AblationVariant> v) {
  for (CornerRule r : kRules) v.push_back(shortest_variant(r));
  return v;
}

const AblationRow* find_row(const std::vector<AblationRow>& rows, const std::string& name) {
  for (const AblationRow& r : rows)
    if (r.variant == name) return &r;
  return nullptr;
}

/// Mean with interval of `get` over the sweep's found rows of `planner`.
template <class F>
MeanCi sweep_mean(const SweepResult& sw, const std::string& planner, F get) {
  std::vector<double> v;
  for (const SweepMapRow& r : sw.maps)
    if (r.planner == planner && r.found && std::isfinite(get(r))) v.push_back(get(r));
  return mean_ci(v, sw.config.confidence);
}

}  // namespace

AblationResults run_astar_ablation(const ReportContext& ctx, const StaticResults& st, Progress& progress) {
  AblationResults ab;
  ab.variants = astar_ablation_variants();
  const std::vector<AblationVariant> all = with_shortest(ab.variants);
  for (const char* m : kPaperMaps) {
    const MapRuns& r = st.maps.at(m);
    const GridMap& g = r.map.grid;
    ab.maps[m] = run_ablation(g, r.start, r.goal, all, ctx.metrics.options(), ctx.metrics.collision_options(g));
  }
  SweepConfig cfg;
  cfg.sizes = ctx.quick ? std::vector<int>{20} : std::vector<int>{20, 50, 100};
  cfg.densities = ctx.quick ? std::vector<double>{0.3} : std::vector<double>{0.2, 0.4};
  cfg.maps_per_cell = ctx.quick ? 3 : 20;
  cfg.planners.clear();
  for (const AblationVariant& v : all) cfg.planners.push_back({v.name, v.search, false});
  cfg.comparisons.clear();
  ab.sweep = run_sweep(cfg);
  progress.step("ablation of the improved A*");
  return ab;
}

namespace {

std::string paper_map_tables(const AblationResults& ab) {
  std::ostringstream s;
  for (const auto& [m, rows] : ab.maps) {
    s << "### Ablation on the " << m << " paper map\n\n";
    Table t({"variant", "length m", "/ shortest (same corner rule)", "min safe dist m", "CR %", "segment CR %",
             "expanded"});
    for (const AblationRow& r : rows) {
      if (!r.found) {
        t.row({r.variant, "no path", "-", "-", "-", "-", std::to_string(r.expanded)});
        continue;
      }
      // The variant's corner rule is the second word of its name.
      const std::string rule = r.variant.substr(r.variant.find(' ') + 1, r.variant.find(' ', r.variant.find(' ') + 1) -
                                                                              r.variant.find(' ') - 1);
      const AblationRow* sh = find_row(rows, "shortest " + rule);
      t.row({r.variant, fmt(r.length_m, 2), sh && sh->found ? fmt(r.length_m / sh->length_m, 3) : "-",
             fmt(r.min_clearance_m, 3), fmt(100 * r.collision_rate, 2), fmt(100 * r.segment_collision_rate, 2),
             std::to_string(r.expanded)});
    }
    s << checked_table(t, {"length m", "/ shortest (same corner rule)", "min safe dist m", "CR %", "segment CR %",
                           "expanded"})
      << "\n";
  }
  return s.str();
}

void draw_chart(const AblationResults& ab, const std::string& stem) {
  Chart c;
  c.title = "Ablation of the improved A* over the sweep (mean, 95 % CI)";
  c.opt.columns = 2;
  c.opt.width_px = 1200;
  c.opt.dodge_px = 8;
  const std::pair<const char*, std::function<double(const SweepMapRow&)>> metrics[] = {
      {"length / shortest (8-connected, corners allowed)", [](const SweepMapRow& r) { return r.length_ratio; }},
      {"min safe distance (m)", [](const SweepMapRow& r) { return r.min_clearance_m; }}};
  const Rgb cols[] = {colors::blue, colors::orange, colors::purple};
  for (const auto& [label, get] : metrics) {
    ChartPanel p;
    p.y.label = label;
    p.x.label = "0 traditional; Ob off 1 fixed 2 adaptive; literal 3, 4; physical 5, 6";
    p.x.ticks = {0, 1, 2, 3, 4, 5, 6};
    p.x.tick_format = "%.0f";
    for (std::size_t k = 0; k < 3; ++k) {
      ChartSeries s;
      s.label = std::string(to_string(kRules[k]));
      s.color = cols[k];
      s.line_px = 0;
      std::vector<std::string> names{"traditional " + s.label};
      for (const char* ob : kAblationObReadings)
        for (const char* w : {"fixed", "adaptive"}) names.push_back("improved " + s.label + " Ob=" + ob + " w=" + w);
      for (std::size_t i = 0; i < names.size(); ++i) {
        const MeanCi m = sweep_mean(ab.sweep, names[i], get);
        s.x.push_back(static_cast<double>(i));
        s.y.push_back(m.mean);
        s.y_lo.push_back(m.lo);
        s.y_hi.push_back(m.hi);
      }
      p.series.push_back(std::move(s));
    }
    c.panels.push_back(std::move(p));
  }
  render_chart(c, stem + ".png");
  render_chart(c, stem + ".svg");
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

}  // namespace

std::string astar_ablation_report(const ReportContext& ctx, const AblationResults& ab) {
  std::ostringstream s;
  const SweepConfig& c = ab.sweep.config;
  s << "## Ablation: which part of the improved A* does what\n\n"
    << "Improved A* with each combination of the corner rule (allow: a diagonal may graze an obstacle's corner; "
       "need_one: one side cell free; need_both: both side cells free, i.e. no corner cutting), Ob (off: lambda = 0; "
       "literal Eq. 3 in F; the physical-units reading of docs/search.md) and the weights (fixed w1 = w2 = 1, "
       "i.e. delta_w = 0; adaptive Eq. 5-8), beside traditional A* and the shortest path (Dijkstra) under each "
       "corner rule. Everything else is the paper's literal configuration (Manhattan H). The reproduction's "
       "improved planner is `improved need_both Ob=literal w=adaptive`. NB: `improved <rule> Ob=off w=fixed` is "
       "F = G + H, i.e. traditional A* with that rule: its rows must equal the traditional ones.\n\n";
  s << paper_map_tables(ab);
  s << "### Ablation over a sweep (" << c.maps_per_cell << " maps per cell, sizes";
  for (int z : c.sizes) s << " " << z;
  s << ", densities";
  for (double d : c.densities) s << " " << fmt(d, 1);
  s << ")\n\nSeeded random maps as in the sweep below (master seed " << c.seed
    << "); means over every map with 95 % t intervals; length ratio against the shortest 8-connected path with "
       "corners allowed.\n\n";
  Table t({"variant", "maps", "found", "length ratio", "min safe dist m", "CR %", "collision-free", "expanded"});
  for (const SweepPlanner& p : c.planners) {
    std::size_t n = 0, found = 0, free = 0;
    for (const SweepMapRow& r : ab.sweep.maps) {
      if (r.planner != p.name) continue;
      ++n;
      found += r.found ? 1 : 0;
      free += r.found && r.collision_free ? 1 : 0;
    }
    t.row({p.name, std::to_string(n), rate_ci(wilson_ci(found, n)),
           mean_pm(sweep_mean(ab.sweep, p.name, [](const SweepMapRow& r) { return r.length_ratio; }), 3),
           mean_pm(sweep_mean(ab.sweep, p.name, [](const SweepMapRow& r) { return r.min_clearance_m; }), 3),
           mean_pm(sweep_mean(ab.sweep, p.name, [](const SweepMapRow& r) { return 100 * r.collision_rate; }), 2),
           rate_ci(wilson_ci(free, found)),
           mean_pm(sweep_mean(ab.sweep, p.name, [](const SweepMapRow& r) { return double(r.expanded); }), 0)});
  }
  s << t.markdown() << "\n";
  draw_chart(ab, (fs::path(ctx.fig_dir) / "ablation_sweep").string());
  s << "![ablation over the sweep](figures/ablation_sweep.png)\n\n";
  s << ablation_findings(ab) << "\n";
  return s.str();
}

}  // namespace chargenav::cli
