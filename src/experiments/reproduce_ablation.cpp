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

namespace chargenav::reproduce_detail {

namespace {
namespace fs = std::filesystem;

constexpr CornerRule kRules[] = {CornerRule::allow, CornerRule::need_one, CornerRule::need_both};

std::vector<AblationVariant> with_shortest(std::vector<AblationVariant> v) {
  for (CornerRule r : kRules) v.push_back(shortest_variant(r));
  return v;
}

}  // namespace

AblationResults run_astar_ablation(const ReportContext& ctx, const StaticResults& st, Progress& progress) {
  AblationResults ab;
  ab.variants = astar_ablation_variants();
  const std::vector<AblationVariant> all = with_shortest(ab.variants);
  for (const char* m : kPaperMaps) {
    const PlannerComparison& r = st.maps.at(m);
    const GridMap& g = r.map.grid;
    ab.maps[m] = run_ablation(g, r.start, r.goal, all, ctx.metrics.clearance_options(), ctx.metrics.collision_options(g));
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
    t.row({p.name, std::to_string(n), rate_ci_text(wilson_ci(found, n)),
           mean_pm(sweep_mean(ab.sweep, p.name, [](const SweepMapRow& r) { return r.length_ratio; }), 3),
           mean_pm(sweep_mean(ab.sweep, p.name, [](const SweepMapRow& r) { return r.min_clearance_m; }), 3),
           mean_pm(sweep_mean(ab.sweep, p.name, [](const SweepMapRow& r) { return 100 * r.collision_rate; }), 2),
           rate_ci_text(wilson_ci(free, found)),
           mean_pm(sweep_mean(ab.sweep, p.name, [](const SweepMapRow& r) { return double(r.expanded); }), 0)});
  }
  s << t.markdown() << "\n";
  draw_chart(ab, (fs::path(ctx.fig_dir) / "ablation_sweep").string());
  s << "![ablation over the sweep](figures/ablation_sweep.png)\n\n";
  s << ablation_findings(ab) << "\n";
  return s.str();
}

}  // namespace chargenav::reproduce_detail
