/// `reproduce`: the fused planner (Table 5, Figures 8-9): the single-seed runs drawn
/// as the figures, every seed of Table 5 with each preset and the improved DWA's
/// ablation, and where each preset keeps its minimum clearance.
#include <cmath>
#include <filesystem>
#include <sstream>

#include "chargenav/experiments/report_check.hpp"
#include "chargenav/render/chart.hpp"
#include "chargenav/sim/scenario.hpp"
#include "paper_values.hpp"
#include "reproduce_parts.hpp"

namespace chargenav::cli {

namespace fs = std::filesystem;

GridMap map_from_trace(const nlohmann::json& tr) {
  const auto& m = tr.at("map");
  GridMap g(m.at("width").get<int>(), m.at("height").get<int>(), m.at("resolution").get<double>(),
            {m.at("origin")[0].get<double>(), m.at("origin")[1].get<double>()});
  const auto& rows = m.at("rows");
  for (int r = 0; r < g.height(); ++r) {
    const std::string row = rows[static_cast<std::size_t>(r)].get<std::string>();
    for (int x = 0; x < g.width(); ++x)
      if (row[static_cast<std::size_t>(x)] == '#') g.set_blocked({x, g.height() - 1 - r});
  }
  for (const auto& c : tr.at("unknown_cells")) g.set_blocked({c[0].get<int>(), c[1].get<int>()});
  return g;
}

Figure episode_figure(const nlohmann::json& tr, const GridMap& map, const std::string& title) {
  Figure f;
  f.map = &map;
  f.title = title;
  // Unknown obstacles (in the true world, not in the planning map) are drawn in the
  // map like the others; mark them with crosses so the reader sees which they are.
  for (const auto& c : tr.at("unknown_cells")) {
    const Vec2 at = map.cell_center({c[0].get<int>(), c[1].get<int>()});
    f.markers.push_back({at, MarkerShape::cross, colors::red, 8.0, colors::red, 1.2, ""});
  }
  const auto& plans = tr.at("global_paths");
  for (std::size_t i = 0; i < plans.size(); ++i) {
    PathLayer l;
    for (const auto& q : plans[i].at("path")) l.points.push_back({q[0].get<double>(), q[1].get<double>()});
    l.color = i == 0 ? colors::blue : colors::cyan;
    l.dashed = true;
    l.width_px = 2.0;
    l.label = i == 0 ? "global path (A*)" : (i == 1 ? "re-planned global path" : "");
    f.paths.push_back(std::move(l));
  }
  PathLayer driven;
  driven.color = colors::red;
  driven.width_px = 2.5;
  driven.label = "driven path (DWA)";
  std::vector<PathLayer> tracks;
  const auto& steps = tr.at("steps");
  for (const auto& s : steps) {
    driven.points.push_back({s.at("pose")[0].get<double>(), s.at("pose")[1].get<double>()});
    const auto& mv = s.at("moving");
    if (tracks.size() < mv.size()) tracks.resize(mv.size());
    for (std::size_t k = 0; k < mv.size(); ++k) tracks[k].points.push_back({mv[k][0].get<double>(), mv[k][1].get<double>()});
  }
  const auto& fin = tr.at("final").at("pose");
  driven.points.push_back({fin[0].get<double>(), fin[1].get<double>()});
  f.paths.push_back(std::move(driven));
  const auto& specs = tr.at("moving_obstacles");
  for (std::size_t k = 0; k < tracks.size(); ++k) {
    tracks[k].color = colors::orange;
    tracks[k].width_px = 1.2;
    tracks[k].label = k == 0 ? "moving obstacle track" : "";
    if (tracks[k].points.empty()) continue;
    const double size = k < specs.size() ? specs[k].value("size", 1.0) : 1.0;
    // The obstacle where it was last seen in the trace, as in Fig. 9.
    f.moving.push_back({tracks[k].points.back(), size, colors::moving_yellow, colors::orange, 1.0,
                        k == 0 ? "moving obstacle" : ""});
    f.tracks.push_back(tracks[k]);
  }
  const auto& sc = tr.at("scenario");
  (void)sc;
  if (!steps.empty()) {
    const auto& p0 = steps[0].at("pose");
    f.markers.push_back(start_marker({p0[0].get<double>(), p0[1].get<double>()}));
  }
  const auto& plans0 = plans.empty() ? nlohmann::json() : plans[0].at("path");
  if (!plans0.is_null() && !plans0.empty()) {
    const auto& g = plans0.back();
    f.markers.push_back(goal_marker({g[0].get<double>(), g[1].get<double>()}));
  }
  if (map.width() > 64 || map.height() > 64) f.opt.axis_units = AxisUnits::metres;
  // The mapped area, not the unknown space around it (SLAM maps; paper maps: all of it).
  std::vector<Vec2> drawn;
  for (const PathLayer& l : f.paths) drawn.insert(drawn.end(), l.points.begin(), l.points.end());
  f.opt.view = content_view(map, drawn);
  return f;
}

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
                                               : std::vector<EpisodeVariant>{{"traditional", sc.traditional},
                                                                             {"improved", sc.improved}};
    if (std::string(name) == "moving") {
      // Not a DWA addition: the improved preset tracking the raw grid path (where its
      // clearance goes, see the report's Table 5 section).
      EpisodeVariant raw{"no smoothing", sc.improved};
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

}  // namespace chargenav::cli
