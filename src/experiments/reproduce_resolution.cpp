/// `reproduce`: the timings (every search repeated; the improved planner with and
/// without its fields) and the resolution study (one facility at 1 .. 0.05 m per
/// cell, the literal Eq. 3 against the physical-units reading).
#include <sys/utsname.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "chargenav/experiments/report_check.hpp"
#include "chargenav/grid/facility.hpp"
#include "chargenav/render/chart.hpp"
#include "reproduce_parts.hpp"

namespace chargenav::reproduce_detail {

namespace {
namespace fs = std::filesystem;

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string l; std::getline(in, l);)
    if (l.rfind("model name", 0) == 0) return l.substr(l.find(':') + 2);
  return "unknown CPU";
}

std::string timing_cell(const TimingSummary& t) {
  return fmt_g(t.median_s, 3) + " [" + fmt_g(t.min_s, 3) + ", " + fmt_g(t.max_s, 3) + "]";
}

/// The facility of the study: 50 x 36 m, four bay rows, the default seed.
FacilityOptions study_facility(double res) {
  FacilityOptions o;
  o.width_m = 50.0;
  o.height_m = 36.0;
  o.bay_rows = 4;
  o.resolution_m = res;
  return o;
}

}  // namespace

std::string machine_md() {
  utsname u{};
  uname(&u);
  std::ostringstream s;
  s << cpu_model() << ", " << std::thread::hardware_concurrency() << " hardware threads, " << u.sysname << " "
    << u.release << "; compiled by " << __VERSION__
#ifdef NDEBUG
    << " (optimised, NDEBUG)";
#else
    << " (assertions on: not a Release build, times are not representative)";
#endif
  return s.str();
}

std::string timing_report(const ReportContext& ctx, const StaticResults& st) {
  std::ostringstream s;
  s << "## Timings\n\n"
    << "Machine: " << machine_md() << ". Every search below ran " << ctx.reps
    << " times (median [min, max], seconds, steady_clock around the search loop); the paper's times are MATLAB "
       "R2022a on an i7-13620H, so only ratios between planners can be compared, and even those only loosely "
       "(MATLAB's costs are not C++'s). `improved + fields` is all the work the improved planner needs: computing "
       "Ob (Eq. 3) and E (Eq. 7) for the map, then the search; the other planners need no field. The timings "
       "change from run to run and are not checked against the committed report.\n\n";
  Table t({"map", "reference8", "traditional", "dijkstra", "improved (search only)", "improved + fields",
           "bezier (smoothing only)"});
  for (const char* m : kPaperMaps) {
    const PlannerComparison& r = st.maps.at(m);
    const PlannerRun& imp = r.found_row("improved");
    t.row({m, timing_cell(r.found_row("reference8").timing), timing_cell(r.found_row("traditional").timing),
           timing_cell(r.found_row("dijkstra").timing), timing_cell(imp.timing),
           imp.timing_with_fields ? timing_cell(*imp.timing_with_fields) : "-", timing_cell(r.found_row("bezier").timing)});
  }
  s << t.markdown() << "\n";
  return s.str();
}

std::vector<ResolutionRow> run_resolution_study(const ReportContext& ctx, Progress& progress) {
  std::vector<ResolutionRow> out;
  for (double res : {1.0, 0.5, 0.2, 0.1, 0.05}) {
    const Facility f = generate_parking_facility(study_facility(res));
    const GridMap& g = f.grid;
    const Cell start = g.world_to_cell(f.start.position()), goal = g.world_to_cell(f.goal.position());
    SearchOptions shortest = default_options(PlannerKind::dijkstra);
    shortest.corner_rule = CornerRule::need_both;
    const std::pair<const char*, SearchOptions> readings[] = {
        {"shortest", shortest}, {"literal", paper_options(PlannerKind::improved)},
        {"physical", default_options(PlannerKind::improved)}};
    const MapFields base = MapFields::compute(g, shortest);
    double optimum = 0.0;
    for (const auto& [name, opt] : readings) {
      ResolutionRow row;
      row.resolution_m = res;
      row.width = g.width();
      row.height = g.height();
      row.reading = name;
      const MapFields fields = needs_obstacle_fields(opt) ? MapFields::compute_for_search(g, opt) : MapFields{};
      Planner p(g, opt, needs_obstacle_fields(opt) ? &fields : &base);
      const PlanResult r = p.plan(start, goal);
      row.found = r.found;
      row.expanded = r.stats.expanded;
      // NB: the large maps' searches take long; --quick times them 3 times (the values are the same).
      const int reps = ctx.quick ? 3 : ctx.reps;
      row.search = time_repeated(reps, [&] { return p.plan(start, goal).stats.search_time_s; });
      row.with_fields = row.search;
      if (needs_obstacle_fields(opt)) row.with_fields = time_fields_and_search(g, opt, start, goal, reps);
      if (r.found) {
        row.length_m = r.length_m;
        if (std::string(name) == "shortest") optimum = r.length_m;
        row.ratio = optimum > 0 ? r.length_m / optimum : 0.0;
        row.min_clearance_m = measure_path(g, base.clearance, r.path, ctx.metrics.clearance_options()).min_clearance_m;
      }
      out.push_back(std::move(row));
    }
    progress.step("resolution study at " + fmt(res, 2) + " m");
  }
  return out;
}

std::string resolution_report(const ReportContext& ctx, const std::vector<ResolutionRow>& rows) {
  std::ostringstream s;
  const FacilityOptions fo = study_facility(1.0);
  s << "## Resolution study: the same facility at 1 to 0.05 m per cell\n\n"
    << "One generated parking facility (`chargenav facility`, " << fmt(fo.width_m, 0) << " x " << fmt(fo.height_m, 0)
    << " m, " << fo.bay_rows << " bay rows, seed " << fo.seed
    << "; docs/facility.md: the same geometry at every resolution that divides 0.2 m, obstacles grown by < 1 cell "
       "at 0.5 and 1 m), from its entrance to its charging bay, for a point robot. `literal`: the paper's Eq. 3-8 as "
       "written (Ob summed over every obstacle cell, per cell, in F: its scale grows with the number of cells); "
       "`physical`: the physical-units reading (docs/search.md), the CLI's default. Length ratio against the "
       "shortest 8-connected path without corner cutting (Dijkstra, need_both). Times: median [min, max] of "
    << (ctx.quick ? 3 : ctx.reps) << " runs.\n\n";
  Table t({"m per cell", "cells", "reading", "length m", "length / shortest", "min safe dist m", "expanded",
           "search s", "fields + search s"});
  for (const ResolutionRow& r : rows) {
    t.row({fmt(r.resolution_m, 2), std::to_string(r.width) + " x " + std::to_string(r.height), r.reading,
           r.found ? fmt(r.length_m, 2) : "no path", r.found ? fmt(r.ratio, 3) : "-",
           r.found ? fmt(r.min_clearance_m, 3) : "-", std::to_string(r.expanded), timing_cell(r.search),
           timing_cell(r.with_fields)});
  }
  // NB: one table, rows keyed by resolution (first cell) repeat; the checker numbers repeats.
  s << checked_table(t, {"cells", "reading", "length m", "length / shortest", "min safe dist m", "expanded"}) << "\n";
  // The finding, from the rows: the worst ratio of each reading, and where.
  double worst_ratio[2] = {0.0, 0.0};
  int ri = 0;
  for (const char* reading : {"literal", "physical"}) {
    const ResolutionRow* worst = nullptr;
    for (const ResolutionRow& r : rows)
      if (r.reading == reading && r.found && (!worst || r.ratio > worst->ratio)) worst = &r;
    if (worst)
      s << "- `" << reading << "`: longest relative to the shortest path at " << fmt(worst->resolution_m, 2)
        << " m per cell, " << fmt(worst->ratio, 2) << "x, keeping " << fmt(worst->min_clearance_m, 3) << " m.\n";
    worst_ratio[ri++] = worst ? worst->ratio : 0.0;
  }
  if (worst_ratio[0] < worst_ratio[1] + 0.1)
    s << "\nAt these resolutions the two readings stay close to each other.\n\n";
  else
    s << "\nWhat a user of the paper's method needs to know: the literal Eq. 3 sums 1/(1 + d) over every obstacle "
       "*cell*, so on a finer grid of the same facility Ob grows with the cell count while G and H stay in metres; "
       "the balance Eq. 4 was tuned for on 1 m cells is lost, and the planner's behaviour depends on the map's "
       "resolution rather than on the facility. The physical-units reading (area fraction within a fixed radius, "
       "in the cost) behaves the same at every resolution.\n\n";
  Chart c;
  c.title = "Resolution study: length / shortest and expanded nodes";
  c.opt.columns = 2;
  c.opt.width_px = 1200;
  for (const char* what : {"length / shortest", "expanded nodes"}) {
    ChartPanel p;
    p.x.label = "log10(m per cell)";
    p.y.label = what;
    for (const auto& [name, col] : {std::pair{"literal", colors::red}, std::pair{"physical", colors::blue}}) {
      ChartSeries se;
      se.label = name;
      se.color = col;
      for (const ResolutionRow& r : rows)
        if (r.reading == name && r.found) {
          se.x.push_back(std::log10(r.resolution_m));
          se.y.push_back(std::string(what) == "expanded nodes" ? std::log10(double(r.expanded)) : r.ratio);
        }
      p.series.push_back(std::move(se));
    }
    if (std::string(what) == "expanded nodes") p.y.label = "log10(expanded nodes)";
    c.panels.push_back(std::move(p));
  }
  render_chart(c, (fs::path(ctx.fig_dir) / "resolution.png").string());
  render_chart(c, (fs::path(ctx.fig_dir) / "resolution.svg").string());
  s << "![resolution study](figures/resolution.png)\n\n";
  return s.str();
}

}  // namespace chargenav::reproduce_detail
