#include "reproduce_parts.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>

#include "chargenav/core/error.hpp"
#include "chargenav/experiments/report_check.hpp"
#include "chargenav/grid/map_io.hpp"
#include "paper_values.hpp"

namespace chargenav::reproduce_detail {

namespace {
namespace fs = std::filesystem;


using namespace paper;

std::string p(double v, int prec) { return std::isnan(v) ? "-" : fmt(v, prec); }

}  // namespace

const SearchOptions& planner_options(const ReportContext& ctx, PlannerKind kind) {
  for (const SearchOptions& o : ctx.comparison.planners)
    if (o.planner == kind) return o;
  throw InvalidInput("reproduction: the comparison has no " + std::string(to_string(kind)) + " planner");
}

void render_png_svg(const Figure& fig, const std::string& stem) {
  render_figure(fig, stem + ".png");
  render_figure(fig, stem + ".svg");
}

std::string checked_table(const Table& t, const std::vector<std::string>& columns) {
  return drift_marker(columns) + "\n" + t.markdown();
}

std::string mean_pm(const MeanCi& m, int prec) {
  if (m.n == 0) return "-";
  if (m.n < 2 || std::isnan(m.half_width)) return fmt(m.mean, prec);
  return fmt(m.mean, prec) + " ± " + fmt(m.half_width, prec);
}

StaticResults run_static_experiments(const ReportContext& ctx, Progress& progress) {
  StaticResults st;
  for (const char* m : kPaperMaps) {
    const std::string path = (fs::path(ctx.data_dir) / "maps" / ("paper_" + std::string(m) + ".txt")).string();
    st.maps.emplace(m, run_planner_comparison(load_map(path), ctx.comparison));
    progress.step(std::string("planners on the ") + m + " paper map");
  }
  return st;
}

std::string static_report(const ReportContext& ctx, const StaticResults& st) {
  std::ostringstream s;
  const PlannerComparison& m20 = st.maps.at("20x20");
  s << "## Global planning on the paper maps (Tables 1-4)\n\n"
    << "Minimum safe distance: exact distance from the continuous path to the nearest obstacle square, for a disc of "
    << ctx.metrics.clearance_radius_m << " m (0 = the path line). Collision rate (CR): share of path samples every "
    << fmt(effective_sample_step(m20.map.grid, ctx.metrics.clearance_options()), 2) << " m whose disc of "
    << fmt(ctx.metrics.collision_radius(m20.map.grid), 2)
    << " m (a quarter cell) touches an obstacle; `segment CR %` is the paper-like k/N over grid segments "
       "(docs/metrics.md). Search times are the median of " << ctx.reps
    << " runs of chargenav's C++ on this machine (min and max: section \"Timings\"); the paper's are MATLAB on an "
       "i7-13620H, so only their ratios are comparable. The improved planner's search time excludes computing Ob and "
       "E; the Timings section gives it with them.\n\n";

  s << "### Table 1: evaluation functions on the 20x20 map\n\n";
  {
    Table t({"function", "search time s", "(paper)", "length m", "(paper)", "searched nodes", "(paper)",
             "min safe dist m", "(paper)", "CR %", "(paper)", "segment CR %"});
    for (const char* n : {"reference8", "traditional", "improved"}) {
      const PlannerRun& r = m20.found_row(n);
      const Row& pr = kTable1.at(n);
      t.row({n, fmt_g(r.time_s, 3), p(pr.time_s, 3), fmt(r.metrics.length_m, 2), p(pr.length_m, 2),
             std::to_string(r.expanded), p(pr.nodes, 0), fmt(r.metrics.min_clearance_m, 3), p(pr.msd_m, 1),
             fmt(100 * r.metrics.collision_rate, 2), p(pr.cr_pct, 2), fmt(100 * r.metrics.segment_collision_rate, 2)});
    }
    s << checked_table(t, {"length m", "searched nodes", "min safe dist m", "CR %", "segment CR %"}) << "\n";
  }
  s << "### Table 2: length m and search time s before and after the improvement\n\n";
  {
    std::vector<std::string> head{"algorithm"};
    std::vector<std::string> checked;
    for (const char* m : {"10x10", "15x15", "20x20"}) {
      head.insert(head.end(), {std::string(m) + " length m", "(paper)"});
      checked.push_back(std::string(m) + " length m");
    }
    for (const char* m : {"10x10", "15x15", "20x20"}) head.insert(head.end(), {std::string(m) + " time s", "(paper)"});
    Table t(head);
    for (const char* n : {"traditional", "improved", "bezier"}) {
      std::vector<std::string> cells{n};
      for (const char* m : {"10x10", "15x15", "20x20"})
        cells.insert(cells.end(), {fmt(st.maps.at(m).found_row(n).metrics.length_m, 2), p(kTable2.at(n).at(m).first, 2)});
      for (const char* m : {"10x10", "15x15", "20x20"})
        cells.insert(cells.end(), {fmt_g(st.maps.at(m).found_row(n).time_s, 3), p(kTable2.at(n).at(m).second, 2)});
      t.row(cells);
    }
    s << checked_table(t, checked) << "\n";
  }
  s << "### Table 3: collision rate %\n\n";
  {
    Table t({"algorithm", "10x10", "(paper)", "15x15", "(paper)", "20x20", "(paper)", "10x10 segment CR",
             "15x15 segment CR", "20x20 segment CR"});
    for (const char* n : {"traditional", "improved", "bezier"}) {
      std::vector<std::string> cells{n};
      for (const char* m : {"10x10", "15x15", "20x20"}) {
        const PlannerRun& r = st.maps.at(m).found_row(n);
        cells.push_back(fmt(100 * r.metrics.collision_rate, 2));
        const auto it = kTable3.find(n);
        cells.push_back(it == kTable3.end() ? "-" : p(it->second.at(m), 2));
      }
      for (const char* m : {"10x10", "15x15", "20x20"})
        cells.push_back(fmt(100 * st.maps.at(m).found_row(n).metrics.segment_collision_rate, 2));
      t.row(cells);
    }
    s << checked_table(t, {"10x10", "15x15", "20x20", "10x10 segment CR", "15x15 segment CR", "20x20 segment CR"})
      << "\n";
  }
  s << "### Table 4: the 45x45 map\n\n";
  {
    const PlannerComparison& m45 = st.maps.at("45x45");
    Table t({"algorithm", "search time s", "(paper)", "length m", "(paper)", "CR %", "(paper)", "segment CR %",
             "min safe dist m", "searched nodes"});
    for (const char* n : {"traditional", "reference8", "improved", "bezier"}) {
      const PlannerRun& r = m45.found_row(n);
      const Row& pr = kTable4.at(n);
      t.row({n, fmt_g(r.time_s, 3), p(pr.time_s, 3), fmt(r.metrics.length_m, 2), p(pr.length_m, 2),
             fmt(100 * r.metrics.collision_rate, 2), p(pr.cr_pct, 2), fmt(100 * r.metrics.segment_collision_rate, 2),
             fmt(r.metrics.min_clearance_m, 3), std::string(n) == "bezier" ? "-" : std::to_string(r.expanded)});
    }
    s << checked_table(t, {"length m", "CR %", "segment CR %", "min safe dist m", "searched nodes"}) << "\n";
  }
  return s.str();
}

void draw_static_figures(const ReportContext& ctx, const StaticResults& st) {
  const fs::path d = ctx.fig_dir;
  const PlannerComparison& m20 = st.maps.at("20x20");
  render_png_svg(comparison_figure(m20, {"reference8"}, "Fig. 2a: Reference [8] (20x20)"), (d / "fig2a").string());
  render_png_svg(comparison_figure(m20, {"traditional"}, "Fig. 2b: traditional A* (20x20)"), (d / "fig2b").string());
  render_png_svg(comparison_figure(m20, {"improved"}, "Fig. 2c: improved A* (20x20)"), (d / "fig2c").string());
  const std::pair<const char*, const char*> figs[] = {{"10x10", "4"}, {"15x15", "5"}, {"20x20", "6"}};
  for (const auto& [m, n] : figs) {
    const PlannerComparison& r = st.maps.at(m);
    const std::string cov = fmt(100 * r.map.grid.obstacle_ratio(), 0);
    render_png_svg(comparison_figure(r, {"traditional", "improved"},
                                std::string("Fig. ") + n + "a: " + m + " (" + cov + " %): traditional vs improved A*"),
                   (d / (std::string("fig") + n + "a")).string());
    render_png_svg(comparison_figure(r, {"improved", "bezier"},
                                std::string("Fig. ") + n + "b: " + m + ": improved A* and its Bezier smoothing"),
                   (d / (std::string("fig") + n + "b")).string());
  }
  const PlannerComparison& m45 = st.maps.at("45x45");
  render_png_svg(comparison_figure(m45, {"traditional"}, "Fig. 7a: traditional A* (45x45)"), (d / "fig7a").string());
  render_png_svg(comparison_figure(m45, {"improved"}, "Fig. 7b: improved A* (45x45)"), (d / "fig7b").string());
  render_png_svg(comparison_figure(m45, {"reference8"}, "Fig. 7c: Reference [8] (45x45)"), (d / "fig7c").string());
  render_png_svg(comparison_figure(m45, {"improved", "bezier"}, "Fig. 7d: Bezier smoothing (45x45)"),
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

}  // namespace chargenav::reproduce_detail
