/// `reproduce`: the fused planner (Table 5, Figures 8-9): the single-seed runs drawn
/// as the figures, every seed of Table 5 with each preset and the improved DWA's
/// ablation, and where each preset keeps its minimum clearance.
#include <cmath>
#include <filesystem>
#include <sstream>

#include "chargenav/experiments/episode_figure.hpp"
#include "chargenav/experiments/report_check.hpp"
#include "chargenav/render/chart.hpp"
#include "chargenav/sim/scenario.hpp"
#include "paper_values.hpp"
#include "reproduce_parts.hpp"

namespace chargenav::reproduce_detail {

namespace fs = std::filesystem;

const BatchSummary* find_batch(const SimResults& sim, const std::string& exp, const std::string& variant) {
  const auto it = sim.batches.find(exp);
  if (it == sim.batches.end()) return nullptr;
  for (const BatchSummary& b : it->second)
    if (b.variant == variant) return &b;
  return nullptr;
}

namespace {

/// Histogram of the per-episode minimum clearance of each preset (bins of 0.05 m).
void draw_clearance_histogram(const SimResults& sim, const std::string& path) {
  Chart c;
  c.title = "Table 5 over seeds: minimum clearance per episode";
  ChartPanel panel;
  panel.x.label = "episode minimum clearance (m), bins of 0.05 m";
  panel.y.label = "episodes";
  panel.y.include_zero = true;
  const std::pair<const char*, Rgb> presets[] = {{"traditional", colors::yellow}, {"improved", colors::purple}};
  for (const auto& [name, color] : presets) {
    const BatchSummary* b = find_batch(sim, "moving", name);
    if (!b) continue;
    ChartSeries s;
    s.label = name;
    s.color = color;
    constexpr double kBin = 0.05;
    constexpr int kBins = 12;
    for (int i = 0; i < kBins; ++i) {
      s.x.push_back((i + 0.5) * kBin);
      s.y.push_back(0.0);
    }
    for (double v : b->min_clearances) s.y[static_cast<std::size_t>(std::clamp(int(v / kBin), 0, kBins - 1))] += 1;
    panel.series.push_back(std::move(s));
  }
  c.panels.push_back(std::move(panel));
  render_chart(c, path + ".png");
  render_chart(c, path + ".svg");
}

}  // namespace

SimResults run_sim_experiments(const ReportContext& ctx, Progress& progress) {
  SimResults out;
  const std::pair<const char*, const char*> exps[] = {{"unknown", "paper_unknown.yaml"}, {"moving", "paper_moving.yaml"}};
  for (const auto& [name, file] : exps) {
    const std::string path = (fs::path(ctx.data_dir) / "scenarios" / file).string();
    out.scenario_files[name] = path;
    const Scenario sc = load_scenario(path);
    out.seeds[name] = sc.seed;
    for (Preset pr : {Preset::traditional, Preset::improved}) {
      SimRun run;
      run.result = run_episode(sc, sc.options(pr), sc.seed, &run.trace);
      out.runs[name][std::string(to_string(pr))] = std::move(run);
    }
    const GridMap truth = sc.truth();
    const std::string fig = std::string(name) == "unknown" ? "fig8" : "fig9";
    const std::string what = std::string(name) == "unknown" ? "unknown obstacles" : "moving obstacles";
    render_png_svg(episode_figure(out.runs[name]["traditional"].trace, truth,
                                  "Fig. " + fig.substr(3) + "a: traditional A* & DWA, " + what),
                   (fs::path(ctx.fig_dir) / (fig + "a")).string());
    render_png_svg(episode_figure(out.runs[name]["improved"].trace, truth,
                                  "Fig. " + fig.substr(3) + "b: improved A* & DWA, " + what),
                   (fs::path(ctx.fig_dir) / (fig + "b")).string());
    // Over seeds: the seed draws the moving obstacles' speeds and phases. Figure 8's
    // scenario has none, so its episodes are the same at every seed (3 seeds show it;
    // 2 with --quick).
    std::vector<EpisodeVariant> variants = std::string(name) == "moving"
                                               ? dwa_ablation_variants(sc)
                                               : std::vector<EpisodeVariant>{sc.variant("traditional"),
                                                                             sc.variant("improved")};
    if (std::string(name) == "moving") {
      // Not a DWA addition: the improved preset tracking the raw grid path (where its
      // clearance goes, see the report's Table 5 section).
      EpisodeVariant raw{"no smoothing", sc.options(Preset::improved)};
      raw.options.smoothing = false;
      variants.push_back(raw);
    }
    const int seeds = std::string(name) == "moving" ? ctx.seeds : (ctx.quick ? 2 : 3);
    out.batches[name] = summarize_batch(run_episode_batch(sc, variants, 1, seeds));
    progress.step(std::string("fused planner, ") + what);
  }
  draw_clearance_histogram(out, (fs::path(ctx.fig_dir) / "table5_clearance").string());
  return out;
}

}  // namespace chargenav::reproduce_detail
