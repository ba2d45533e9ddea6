#include "reproduce_parts.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>

#include "chargenav/core/error.hpp"
#include "chargenav/experiments/sweep_report.hpp"
#include "chargenav/sim/scenario.hpp"

namespace chargenav::cli {

namespace {
namespace fs = std::filesystem;

const char* kMaps[] = {"10x10", "15x15", "20x20", "45x45"};

/// The paper's reported values (Zhu & Chen 2025, Tables 1-5; SPEC.md section 5).
/// Quoted for comparison only; nothing below is computed from them.
struct PaperRow {
  double time_s, length_m, nodes, msd_m, cr_pct;  // NaN where the paper gives none
};
constexpr double NA = std::numeric_limits<double>::quiet_NaN();
const std::map<std::string, PaperRow> kTable1 = {{"reference8", {0.033, 27.38, 72, 0, 37.5}},
                                                 {"traditional", {0.018, 25.97, 126, 0, 30}},
                                                 {"improved", {0.025, 28.31, 106, 0.5, 10}}};
// Table 2: [planner][map] = {length, time}
const std::map<std::string, std::map<std::string, std::pair<double, double>>> kTable2 = {
    {"traditional", {{"10x10", {14.48, 0.02}}, {"15x15", {15.9, 0.02}}, {"20x20", {25.38, 0.03}}}},
    {"improved", {{"10x10", {17.41, 0.06}}, {"15x15", {16.48, 0.07}}, {"20x20", {25.97, 0.07}}}},
    {"bezier", {{"10x10", {16.4, 0.07}}, {"15x15", {15.76, 0.08}}, {"20x20", {24.81, 0.08}}}}};
const std::map<std::string, std::map<std::string, double>> kTable3 = {
    {"traditional", {{"10x10", 45}, {"15x15", 35}, {"20x20", 22}}},
    {"improved", {{"10x10", 30}, {"15x15", 16}, {"20x20", 11.76}}}};
const std::map<std::string, PaperRow> kTable4 = {{"traditional", {0.047, 46.9, NA, NA, 7.89}},
                                                 {"reference8", {0.044, 56.21, NA, NA, 27.45}},
                                                 {"improved", {0.131, 51.04, NA, NA, 0}},
                                                 {"bezier", {NA, 48.69, NA, NA, NA}}};
const std::map<std::string, std::pair<double, double>> kTable5 = {{"traditional", {40.46, 260.23}},
                                                                  {"improved", {34.88, 178.48}}};

std::string p(double v, int prec) { return std::isnan(v) ? "-" : fmt(v, prec); }
std::string yes_no(bool b) { return b ? "**yes**" : "**no**"; }

const RunRow& row_of(const MapRuns& r, const std::string& name) {
  const RunRow* x = r.find(name);
  if (!x || !x->found) throw InvalidInput(r.map.source + ": planner " + name + " found no path");
  return *x;
}
}  // namespace

StaticResults run_static_experiments(const ReportContext& ctx, Progress& progress) {
  StaticResults st;
  for (const char* m : kMaps) {
    const std::string path = (fs::path(ctx.data_dir) / "maps" / ("paper_" + std::string(m) + ".txt")).string();
    st.maps.emplace(m, run_all_planners(load_map(path), ctx.planner, ctx.metrics, ctx.smooth));
    progress.step(std::string("planners on the ") + m + " paper map");
  }
  return st;
}

std::string static_report(const ReportContext& ctx, const StaticResults& st) {
  std::ostringstream s;
  const MapRuns& m20 = st.maps.at("20x20");
  s << "## Global planning on the paper maps (Tables 1-4)\n\n"
    << "Minimum safe distance: exact distance from the continuous path to the nearest obstacle square, for a disc of "
    << ctx.metrics.robot_radius << " m (0 = the path line). Collision rate (CR): share of path samples every "
    << fmt(effective_sample_step(m20.map.grid, ctx.metrics.options()), 2) << " m whose disc of "
    << fmt(ctx.metrics.collision_options(m20.map.grid).robot_radius_m, 2)
    << " m (a quarter cell) touches an obstacle. Search times are chargenav's C++ on this machine; the paper's are "
       "MATLAB on an i7-13620H, so only their ratios are comparable.\n\n";

  s << "### Table 1: evaluation functions on the 20x20 map\n\n";
  {
    Table t({"function", "search time s", "(paper)", "length m", "(paper)", "searched nodes", "(paper)",
             "min safe dist m", "(paper)", "CR %", "(paper)"});
    for (const char* n : {"reference8", "traditional", "improved"}) {
      const RunRow& r = row_of(m20, n);
      const PaperRow& pr = kTable1.at(n);
      t.row({n, fmt_time(r.time_s), p(pr.time_s, 3), fmt(r.metrics.length_m, 2), p(pr.length_m, 2),
             std::to_string(r.expanded), p(pr.nodes, 0), fmt(r.metrics.min_clearance_m, 3), p(pr.msd_m, 1),
             fmt(100 * r.metrics.collision_rate, 2), p(pr.cr_pct, 2)});
    }
    s << t.markdown() << "\n";
  }
  s << "### Table 2: length m / time s before and after the improvement\n\n";
  {
    Table t({"algorithm", "10x10", "(paper)", "15x15", "(paper)", "20x20", "(paper)"});
    for (const char* n : {"traditional", "improved", "bezier"}) {
      std::vector<std::string> cells{n};
      for (const char* m : {"10x10", "15x15", "20x20"}) {
        const RunRow& r = row_of(st.maps.at(m), n);
        const auto& pr = kTable2.at(n).at(m);
        cells.push_back(fmt(r.metrics.length_m, 2) + " / " + fmt_time(r.time_s));
        cells.push_back(p(pr.first, 2) + " / " + p(pr.second, 2));
      }
      t.row(cells);
    }
    s << t.markdown() << "\n";
  }
  s << "### Table 3: collision rate %\n\n";
  {
    Table t({"algorithm", "10x10", "(paper)", "15x15", "(paper)", "20x20", "(paper)"});
    for (const char* n : {"traditional", "improved", "bezier"}) {
      std::vector<std::string> cells{n};
      for (const char* m : {"10x10", "15x15", "20x20"}) {
        const RunRow& r = row_of(st.maps.at(m), n);
        cells.push_back(fmt(100 * r.metrics.collision_rate, 2));
        const auto it = kTable3.find(n);
        cells.push_back(it == kTable3.end() ? "-" : p(it->second.at(m), 2));
      }
      t.row(cells);
    }
    s << t.markdown() << "\n";
  }
  s << "### Table 4: the 45x45 map\n\n";
  {
    const MapRuns& m45 = st.maps.at("45x45");
    Table t({"algorithm", "search time s", "(paper)", "length m", "(paper)", "CR %", "(paper)", "min safe dist m",
             "searched nodes"});
    for (const char* n : {"traditional", "reference8", "improved", "bezier"}) {
      const RunRow& r = row_of(m45, n);
      const PaperRow& pr = kTable4.at(n);
      t.row({n, fmt_time(r.time_s), p(pr.time_s, 3), fmt(r.metrics.length_m, 2), p(pr.length_m, 2),
             fmt(100 * r.metrics.collision_rate, 2), p(pr.cr_pct, 2), fmt(r.metrics.min_clearance_m, 3),
             std::string(n) == "bezier" ? "-" : std::to_string(r.expanded)});
    }
    s << t.markdown() << "\n";
  }
  return s.str();
}

void draw_static_figures(const ReportContext& ctx, const StaticResults& st) {
  const fs::path d = ctx.fig_dir;
  const MapRuns& m20 = st.maps.at("20x20");
  render_png_svg(paths_figure(m20, {"reference8"}, "Fig. 2a: Reference [8] (20x20)"), (d / "fig2a").string());
  render_png_svg(paths_figure(m20, {"traditional"}, "Fig. 2b: traditional A* (20x20)"), (d / "fig2b").string());
  render_png_svg(paths_figure(m20, {"improved"}, "Fig. 2c: improved A* (20x20)"), (d / "fig2c").string());
  const std::pair<const char*, const char*> figs[] = {{"10x10", "4"}, {"15x15", "5"}, {"20x20", "6"}};
  for (const auto& [m, n] : figs) {
    const MapRuns& r = st.maps.at(m);
    const std::string cov = fmt(100 * r.map.grid.obstacle_ratio(), 0);
    render_png_svg(paths_figure(r, {"traditional", "improved"},
                                std::string("Fig. ") + n + "a: " + m + " (" + cov + " %): traditional vs improved A*"),
                   (d / (std::string("fig") + n + "a")).string());
    render_png_svg(paths_figure(r, {"improved", "bezier"},
                                std::string("Fig. ") + n + "b: " + m + ": improved A* and its Bezier smoothing"),
                   (d / (std::string("fig") + n + "b")).string());
  }
  const MapRuns& m45 = st.maps.at("45x45");
  render_png_svg(paths_figure(m45, {"traditional"}, "Fig. 7a: traditional A* (45x45)"), (d / "fig7a").string());
  render_png_svg(paths_figure(m45, {"improved"}, "Fig. 7b: improved A* (45x45)"), (d / "fig7b").string());
  render_png_svg(paths_figure(m45, {"reference8"}, "Fig. 7c: Reference [8] (45x45)"), (d / "fig7c").string());
  render_png_svg(paths_figure(m45, {"improved", "bezier"}, "Fig. 7d: Bezier smoothing (45x45)"),
                 (d / "fig7d").string());
}

std::string static_figures_md(const ReportContext&) {
  std::ostringstream s;
  s << "### Figures 2 and 4-7\n\n";
  const std::pair<const char*, const char*> figs[] = {
      {"fig2a", "Fig. 2a Reference [8], 20x20"}, {"fig2b", "Fig. 2b traditional, 20x20"},
      {"fig2c", "Fig. 2c improved, 20x20"},      {"fig4a", "Fig. 4a 10x10 traditional vs improved"},
      {"fig4b", "Fig. 4b 10x10 Bezier"},         {"fig5a", "Fig. 5a 15x15 traditional vs improved"},
      {"fig5b", "Fig. 5b 15x15 Bezier"},         {"fig6a", "Fig. 6a 20x20 traditional vs improved"},
      {"fig6b", "Fig. 6b 20x20 Bezier"},         {"fig7a", "Fig. 7a 45x45 traditional"},
      {"fig7b", "Fig. 7b 45x45 improved"},       {"fig7c", "Fig. 7c 45x45 Reference [8]"},
      {"fig7d", "Fig. 7d 45x45 Bezier"}};
  for (const auto& [f, cap] : figs) s << "![" << cap << "](figures/" << f << ".png)\n";
  s << "\n";
  return s.str();
}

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

SimResults run_sim_experiments(const ReportContext& ctx, Progress& progress) {
  SimResults out;
  const std::pair<const char*, const char*> exps[] = {{"unknown", "paper_unknown.yaml"}, {"moving", "paper_moving.yaml"}};
  for (const auto& [name, file] : exps) {
    const std::string path = (fs::path(ctx.data_dir) / "scenarios" / file).string();
    out.scenario_files[name] = path;
    const Scenario sc = load_scenario(path);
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
    progress.step(std::string("fused planner, ") + what);
  }
  return out;
}

std::string sim_report(const ReportContext&, const SimResults& sim) {
  std::ostringstream s;
  s << "## The fused planner (Table 5, Figures 8-9)\n\n"
    << "Closed-loop episodes in chargenav's simulator (docs/simulation.md): travel length is the robot centre's "
       "driven path; travel time is *simulated* seconds from start to goal. The paper does not say what its "
       "178-260 s count (they are far longer than a 35-40 m drive at the speeds a DWA uses), so compare ratios.\n\n";
  for (const auto& [exp, runs] : sim.runs) {
    s << "### " << (exp == "moving" ? "Table 5: moving obstacles" : "Unknown static obstacles (Figure 8)") << " ("
      << sim.scenario_files.at(exp) << ")\n\n";
    Table t({"algorithm", "travel length m", "(paper)", "travel time s", "(paper)", "success", "collisions",
             "min clearance m", "replans", "cycle mean ms", "cycle max ms"});
    for (const char* pr : {"traditional", "improved"}) {
      const EpisodeResult& r = runs.at(pr).result;
      const bool t5 = exp == "moving";
      t.row({std::string(pr) + " A*&DWA", fmt(r.travel_length_m, 2), t5 ? fmt(kTable5.at(pr).first, 2) : "-",
             fmt(r.travel_time_s, 2), t5 ? fmt(kTable5.at(pr).second, 2) : "-", r.success ? "yes" : "no",
             std::to_string(r.collisions), fmt(r.min_clearance_m, 3), std::to_string(r.replans),
             fmt(1e3 * r.cycle_time_mean_s, 3), fmt(1e3 * r.cycle_time_max_s, 3)});
    }
    s << t.markdown() << "\n";
  }
  s << "![Fig. 8a](figures/fig8a.png)\n![Fig. 8b](figures/fig8b.png)\n"
    << "![Fig. 9a](figures/fig9a.png)\n![Fig. 9b](figures/fig9b.png)\n\n";
  return s.str();
}

SweepSummary run_moderate_sweep(const ReportContext& ctx, Progress& progress) {
  SweepConfig cfg = moderate_sweep_config();
  cfg.comparisons.push_back({"bezier", "improved"});
  const std::string moving = (fs::path(ctx.data_dir) / "scenarios" / "paper_moving.yaml").string();
  if (cfg.episodes_per_scenario > 0 && cfg.scenarios.empty()) cfg.scenarios.push_back(load_scenario(moving));
  SweepResult r = run_sweep(cfg);
  write_sweep_outputs(r, (fs::path(ctx.out_dir) / "sweep").string());
  progress.step("sweep beyond the paper");
  return r;
}

std::string sweep_report(const ReportContext&, const SweepSummary& sw) {
  std::ostringstream s;
  s << "## Beyond the paper: a sweep over seeded random maps\n\n"
    << "The paper draws each conclusion from one map per size. This sweep runs every planner on "
    << sw.config.maps_per_cell << " seeded random maps for each size and obstacle density (master seed "
    << sw.config.seed << "; " << sw.threads_used << " threads; " << fmt(sw.wall_time_s, 1)
    << " s), and reports means with 95 % confidence intervals (Student t; Wilson for proportions). "
       "Per-map rows: `sweep/sweep_maps.csv`; docs/sweep.md defines everything.\n\n"
    << sweep_summary_markdown(sw) << "\n";
  for (const char* m : {"length_ratio", "min_clearance", "collision_rate", "search_time"})
    s << "![" << m << "](sweep/sweep_" << m << "_vs_density.png)\n";
  s << "\n";
  return s.str();
}

std::string claims_report(const ReportContext&, const StaticResults& st, const SimResults* sim,
                          const SweepSummary* sweep) {
  std::ostringstream s;
  s << "## The paper's claims, checked\n\n";
  Table t({"claim (source)", "paper maps", "sweep"});
  // Paired proportions pooled over the sweep (size 0 rows), if present.
  auto pooled = [&](const std::string& a, const std::string& b) -> const SweepPairedRow* {
    if (!sweep) return nullptr;
    for (const auto& r : sweep->paired)
      if (r.size == 0 && r.a == a && r.b == b) return &r;
    return nullptr;
  };
  auto pct = [](const ProportionCi& c) {
    return fmt(100 * c.p, 1) + " % of maps (95 % CI " + fmt(100 * c.lo, 1) + "-" + fmt(100 * c.hi, 1) + ")";
  };
  bool msd = true, cr = true, longer = true, bez = true, half = true;
  double cr_t = 0, cr_i = 0;
  for (const char* m : kMaps) {
    const MapRuns& r = st.maps.at(m);
    const PathMetrics& tr = row_of(r, "traditional").metrics;
    const PathMetrics& im = row_of(r, "improved").metrics;
    msd &= im.min_clearance_m >= tr.min_clearance_m - 1e-9;
    cr &= im.collision_rate <= tr.collision_rate + 1e-12;
    longer &= tr.length_m <= im.length_m + 1e-9;
    bez &= row_of(r, "bezier").metrics.length_m < im.length_m;
    half &= im.min_clearance_m >= 0.5 - 1e-9;
    cr_t += tr.collision_rate;
    cr_i += im.collision_rate;
  }
  const SweepPairedRow* it = pooled("improved", "traditional");
  const SweepPairedRow* bi = pooled("bezier", "improved");
  // Share of the sweep's improved paths keeping >= 0.5 m (the abstract's figure).
  std::string half_sweep = "-";
  if (sweep) {
    std::size_t n = 0, k = 0;
    for (const SweepMapRow& r : sweep->maps) {
      if (r.planner != "improved" || !r.found) continue;
      ++n;
      k += r.min_clearance_m >= 0.5 - 1e-9 ? 1 : 0;
    }
    if (n > 0) half_sweep = std::to_string(k) + " of " + std::to_string(n) + " improved paths";
  }
  t.row({"improved A* keeps a larger minimum safety distance than traditional (Table 1)", yes_no(msd),
         it ? pct(it->clearance_ge) + " have >=" : "-"});
  t.row({"improved A* has a lower collision rate (Tables 1, 3, 4)", yes_no(cr),
         it ? pct(it->collision_le) + " have <=" : "-"});
  const double red = cr_t > 0 ? 100 * (cr_t - cr_i) / cr_t : 0.0;
  t.row({"collision rate reduced by 66.7 % (abstract; Table 1 30 % -> 10 %)",
         "mean reduction " + fmt(red, 1) + " % " + yes_no(red >= 66.7 - 1e-9),
         it ? "mean paired CR difference " + fmt(100 * it->d_collision_rate.mean, 2) + " points" : "-"});
  t.row({"improved A* keeps >= 0.5 m from obstacles (abstract, Table 1)", yes_no(half),
         half_sweep});
  t.row({"traditional A* paths are shorter than improved ones (Table 2)", yes_no(longer),
         it ? pct(it->shorter_or_equal) + " improved <= traditional" : "-"});
  t.row({"Bezier smoothing shortens the improved path (Tables 2, 4)", yes_no(bez),
         bi ? pct(bi->shorter_or_equal) + " Bezier <= improved" : "-"});
  const MapRuns& m20 = st.maps.at("20x20");
  const bool fewest = row_of(m20, "reference8").expanded <= row_of(m20, "traditional").expanded &&
                      row_of(m20, "reference8").expanded <= row_of(m20, "improved").expanded;
  t.row({"Reference [8] searches the fewest nodes (Table 1)", yes_no(fewest), "-"});
  if (sim) {
    const auto& mv = sim->runs.at("moving");
    const EpisodeResult& a = mv.at("traditional").result;
    const EpisodeResult& b = mv.at("improved").result;
    t.row({"fused improved drives a shorter path in less time (Table 5)",
           yes_no(b.success && b.travel_length_m < a.travel_length_m && b.travel_time_s < a.travel_time_s), "-"});
    t.row({"improved DWA avoids the moving obstacles (Fig. 9)", yes_no(b.collisions == 0), [&] {
             if (!sweep) return std::string("-");
             for (const auto& e : sweep->episode_summary)
               if (e.preset == Preset::improved)
                 return "collided in " + fmt(100 * e.collided.p, 1) + " % of " + std::to_string(e.n) + " seeds";
             return std::string("-");
           }()});
  }
  s << t.markdown() << "\n";
  return s.str();
}

std::string settings_md(const ReportContext& ctx) {
  std::ostringstream s;
  s << "planners " << options_json(ctx.planner.options_for(PlannerKind::improved)).dump() << "; smoothing kappa_max "
    << fmt(1.0 / ctx.smooth.opt.min_turning_radius_m, 2) << " 1/m, clearance " << ctx.smooth.opt.robot_radius_m
    << " m.";
  return s.str();
}

}  // namespace chargenav::cli
