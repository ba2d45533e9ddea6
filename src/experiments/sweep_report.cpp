/// The sweep's CSV, Markdown and chart outputs (include/chargenav/experiments/sweep_report.hpp).
#include "chargenav/experiments/sweep_report.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "chargenav/core/atomic_file.hpp"
#include "chargenav/core/error.hpp"
#include "chargenav/core/format.hpp"
#include "chargenav/core/table.hpp"

namespace chargenav {

namespace detail {
namespace {

// --- CSV ---

/// The shortest text that reads back as exactly `v` (std::to_chars), or with
/// `digits` significant digits for wall-clock figures (whose noise needs no more).
std::string csv_num(double v, int digits = 0) {
  if (std::isnan(v)) return "";
  return digits > 0 ? fmt_g(v, digits) : fmt_shortest(v);
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) {
    if (ch == '"') q += '"';
    q += ch;
  }
  return q + "\"";
}

class Csv {
 public:
  explicit Csv(const std::vector<std::string>& header) : cols_(header.size()) { row(header); }
  void row(const std::vector<std::string>& cells) {
    // NB: every row has the header's width; a mismatch is a bug of this file.
    if (cells.size() != cols_) throw std::logic_error("csv row width " + std::to_string(cells.size()));
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (i) out_ << ',';
      out_ << csv_field(cells[i]);
    }
    out_ << '\n';
  }
  std::string str() const { return out_.str(); }

 private:
  std::size_t cols_;
  std::ostringstream out_;
};

/// One cell of a row's field (visit_fields): numbers as the shortest exact text,
/// wall-clock figures with 6 digits, flags 0/1, enums by name.
std::string csv_cell(const std::string& v) { return v; }
std::string csv_cell(double v) { return csv_num(v); }
std::string csv_cell(bool v) { return v ? "1" : "0"; }
std::string csv_cell(Preset v) { return std::string(to_string(v)); }
std::string csv_cell(Outcome v) { return std::string(to_string(v)); }
template <class D>
std::string csv_cell(const WallClock<D>& v) {
  return csv_num(v.value, 6);
}
template <class I>
  requires std::is_integral_v<I>
std::string csv_cell(I v) {
  return std::to_string(v);
}

/// The CSV of `rows`: the header and each row from the row type's field list.
template <class Row>
std::string rows_csv(const std::vector<Row>& rows) {
  std::vector<std::string> header;
  const Row empty{};
  visit_fields(empty, [&](std::string_view name, const auto&) { header.emplace_back(name); });
  Csv csv(header);
  std::vector<std::string> cells;
  for (const Row& row : rows) {
    cells.clear();
    visit_fields(row, [&](std::string_view, const auto& v) { cells.push_back(csv_cell(v)); });
    csv.row(cells);
  }
  return csv.str();
}

void add_ci_header(std::vector<std::string>& h, const std::string& m) {
  for (const char* s : {"_n", "_mean", "_sd", "_lo", "_hi"}) h.push_back(m + s);
}
void add_ci(std::vector<std::string>& row, const MeanCi& c) {
  row.push_back(std::to_string(c.n));
  row.push_back(csv_num(c.mean));
  row.push_back(csv_num(c.stddev));
  row.push_back(csv_num(c.lo));
  row.push_back(csv_num(c.hi));
}
void add_prop_header(std::vector<std::string>& h, const std::string& m) {
  for (const char* s : {"", "_lo", "_hi"}) h.push_back(m + s);
}
void add_prop(std::vector<std::string>& row, const ProportionCi& p) {
  row.push_back(csv_num(p.p));
  row.push_back(csv_num(p.lo));
  row.push_back(csv_num(p.hi));
}

// --- Markdown ---

std::string md_num(double v, int prec) { return std::isnan(v) ? "-" : fmt(v, prec); }

/// "mean ± half-width" (scaled), or just the mean when there is no interval.
std::string md_ci(const MeanCi& c, int prec, double scale = 1.0) {
  if (c.n == 0) return "-";
  std::string s = md_num(c.mean * scale, prec);
  if (std::isfinite(c.half_width)) s += " ± " + md_num(c.half_width * scale, prec);
  return s;
}

/// "87.5 % [73.2, 94.5]"
std::string md_prop(const ProportionCi& p) {
  if (p.n == 0) return "-";
  return md_num(100.0 * p.p, 1) + " % [" + md_num(100.0 * p.lo, 1) + ", " + md_num(100.0 * p.hi, 1) + "]";
}



// --- charts ---

struct MetricView {
  const char* title;
  const char* y_label;
  double scale;
  bool include_zero;
};

MetricView metric_view(SweepMetric m) {
  switch (m) {
    case SweepMetric::length_ratio: return {"Path length / Dijkstra optimum", "length ratio", 1.0, false};
    case SweepMetric::length: return {"Path length", "length (m)", 1.0, true};
    case SweepMetric::min_clearance: return {"Minimum clearance of the path", "min clearance (m)", 1.0, true};
    case SweepMetric::collision_rate: return {"Collision rate", "collision rate (%)", 100.0, true};
    case SweepMetric::search_time: return {"Search time", "search time (ms)", 1000.0, true};
    case SweepMetric::expanded: return {"Expanded nodes", "expanded nodes", 1.0, true};
    case SweepMetric::turning_points: return {"Turning points", "turning points", 1.0, true};
    case SweepMetric::max_curvature: return {"Maximum curvature", "max curvature (1/m)", 1.0, true};
    case SweepMetric::found_rate: return {"Paths found", "found (%)", 100.0, true};
  }
  return {"?", "?", 1.0, false};
}

const MeanCi* metric_ci(const SweepSummaryRow& s, SweepMetric m) {
  switch (m) {
    case SweepMetric::length_ratio: return &s.length_ratio;
    case SweepMetric::length: return &s.length_m;
    case SweepMetric::min_clearance: return &s.min_clearance_m;
    case SweepMetric::collision_rate: return &s.collision_rate;
    case SweepMetric::search_time: return &s.search_time_s;
    case SweepMetric::expanded: return &s.expanded;
    case SweepMetric::turning_points: return &s.turning_points;
    case SweepMetric::max_curvature: return &s.max_curvature;
    case SweepMetric::found_rate: return nullptr;
  }
  return nullptr;
}

}  // namespace
}  // namespace detail

std::string sweep_maps_csv(const SweepResult& r) { return detail::rows_csv(r.maps); }

std::string sweep_summary_csv(const SweepResult& r) {
  std::vector<std::string> h = {"size", "density", "planner", "maps", "maps_skipped", "found"};
  detail::add_prop_header(h, "found_rate");
  h.push_back("collision_free");
  detail::add_prop_header(h, "collision_free_rate");
  for (const char* m : {"length_m", "length_ratio", "search_time_s", "expanded", "min_clearance_m", "collision_rate",
                        "turning_points", "max_curvature"}) {
    detail::add_ci_header(h, m);
  }
  detail::Csv csv(h);
  for (const auto& s : r.summary) {
    std::vector<std::string> row = {std::to_string(s.size), detail::csv_num(s.density), s.planner,
                                    std::to_string(s.maps), std::to_string(s.maps_skipped),
                                    std::to_string(s.found.successes)};
    detail::add_prop(row, s.found);
    row.push_back(std::to_string(s.collision_free.successes));
    detail::add_prop(row, s.collision_free);
    for (const MeanCi* c : {&s.length_m, &s.length_ratio, &s.search_time_s, &s.expanded, &s.min_clearance_m,
                            &s.collision_rate, &s.turning_points, &s.max_curvature}) {
      detail::add_ci(row, *c);
    }
    csv.row(row);
  }
  return csv.str();
}

std::string sweep_paired_csv(const SweepResult& r) {
  std::vector<std::string> h = {"size", "density", "a", "b", "n"};
  for (const char* m : {"clearance_ge", "collision_le", "shorter_or_equal"}) detail::add_prop_header(h, m);
  for (const char* m : {"d_min_clearance_m", "d_collision_rate", "d_length_ratio", "d_search_time_s", "d_expanded"}) {
    detail::add_ci_header(h, m);
  }
  detail::Csv csv(h);
  for (const auto& p : r.paired) {
    std::vector<std::string> row = {p.size == 0 ? "all" : std::to_string(p.size),
                                    p.size == 0 ? "all" : detail::csv_num(p.density), p.a, p.b,
                                    std::to_string(p.n)};
    for (const ProportionCi* c : {&p.clearance_ge, &p.collision_le, &p.shorter_or_equal}) detail::add_prop(row, *c);
    for (const MeanCi* c : {&p.d_min_clearance_m, &p.d_collision_rate, &p.d_length_ratio, &p.d_search_time_s,
                            &p.d_expanded}) {
      detail::add_ci(row, *c);
    }
    csv.row(row);
  }
  return csv.str();
}

std::string sweep_episodes_csv(const SweepResult& r) { return detail::rows_csv(r.episodes); }

std::string sweep_episode_summary_csv(const SweepResult& r) {
  std::vector<std::string> h = {"scenario", "preset", "n", "successes"};
  detail::add_prop_header(h, "success_rate");
  h.push_back("collided");
  detail::add_prop_header(h, "collided_rate");
  for (const char* m : {"collisions", "travel_length_m", "travel_time_s", "min_clearance_m"}) {
    detail::add_ci_header(h, m);
  }
  detail::Csv csv(h);
  for (const auto& s : r.episode_summary) {
    std::vector<std::string> row = {s.scenario, std::string(to_string(s.preset)), std::to_string(s.n),
                                    std::to_string(s.success.successes)};
    detail::add_prop(row, s.success);
    row.push_back(std::to_string(s.collided.successes));
    detail::add_prop(row, s.collided);
    for (const MeanCi* c : {&s.collisions, &s.travel_length_m, &s.travel_time_s, &s.min_clearance_m}) {
      detail::add_ci(row, *c);
    }
    csv.row(row);
  }
  return csv.str();
}

std::string sweep_summary_markdown(const SweepResult& r) {
  using detail::md_ci;
  using detail::md_num;
  using detail::md_prop;
  const SweepConfig& c = r.config;
  const int level = static_cast<int>(std::lround(100.0 * c.confidence));
  std::ostringstream s;
  s << "# Sweep summary\n\n";
  // 1. Configuration.
  if (c.maps_per_cell > 0) {
    s << "- maps: sizes";
    for (std::size_t i = 0; i < c.sizes.size(); ++i) s << (i ? ", " : " ") << c.sizes[i] << "x" << c.sizes[i];
    s << "; obstacle densities";
    for (std::size_t i = 0; i < c.densities.size(); ++i) s << (i ? ", " : " ") << md_num(c.densities[i], 2);
    s << "; " << c.maps_per_cell << " maps per (size, density); master seed " << c.seed << "; "
      << md_num(c.resolution_m, 2) << " m cells\n";
    s << "- start/goal: a 4-connected pair at least " << md_num(100.0 * c.min_pair_share, 0)
      << " % of the largest Manhattan distance apart\n";
    s << "- planners:";
    for (std::size_t i = 0; i < c.planners.size(); ++i) {
      s << (i ? ", " : " ") << c.planners[i].name << (c.planners[i].smooth ? " (+ Bezier smoothing)" : "");
    }
    s << "; length ratio against " << to_string(c.reference.planner) << "\n";
    s << "- min clearance of the path for a disc of " << md_num(c.metrics.robot_radius_m, 2)
      << " m; collision rate for a disc of "
      << (c.collision_radius_m >= 0.0 ? md_num(c.collision_radius_m, 3) + " m" : std::string("a quarter cell"))
      << " (docs/metrics.md)\n";
  }
  if (!r.episodes.empty()) {
    s << "- episodes: " << c.episodes_per_scenario << " seeds per scenario and preset over " << c.scenarios.size()
      << " scenario(s)\n";
  }
  s << "- intervals: " << level << " % (means: Student t; rates: Wilson score)\n";
  s << "- " << r.threads_used << " threads, " << md_num(r.wall_time_s, 1) << " s wall time\n\n";

  // 2. Paired comparisons, pooled.
  auto paired_table = [&](bool pooled) {
    Table t({pooled ? "a vs b" : "size, density, a vs b", "maps", "a clearance >= b", "a CR <= b",
                       "a length <= b", "mean d clearance (m)", "mean d CR (%)", "mean d length ratio",
                       "mean d expanded"});
    for (const auto& p : r.paired) {
      if ((p.size == 0) != pooled) continue;
      std::string head = p.a + " vs " + p.b;
      if (!pooled) head = std::to_string(p.size) + ", " + md_num(p.density, 2) + ", " + head;
      t.row({head, std::to_string(p.n), md_prop(p.clearance_ge), md_prop(p.collision_le), md_prop(p.shorter_or_equal),
             md_ci(p.d_min_clearance_m, 3), md_ci(p.d_collision_rate, 2, 100.0), md_ci(p.d_length_ratio, 3),
             md_ci(p.d_expanded, 0)});
    }
    return t.markdown();
  };
  if (!r.paired.empty()) {
    s << "## Paired comparisons over every map\n\n"
      << "Per map, planner a against planner b on the same map and start/goal: the share of maps where a keeps at "
         "least b's minimum clearance, has at most b's collision rate, and is at most as long (Wilson "
      << level << " % intervals), and the mean paired difference a - b (t " << level << " % half-width).\n\n"
      << paired_table(true) << "\n";
  }
  // 3. Per size: every planner's means.
  for (int size : c.maps_per_cell > 0 ? c.sizes : std::vector<int>{}) {
    s << "## " << size << " x " << size << " maps\n\n";
    Table t({"density", "planner", "maps", "found", "length ratio", "min clearance (m)", "CR (%)",
                       "collision-free", "search time (ms)", "expanded", "turning points", "max curvature (1/m)"});
    for (const auto& row : r.summary) {
      if (row.size != size) continue;
      t.row({md_num(row.density, 2), row.planner, std::to_string(row.maps), md_prop(row.found),
             md_ci(row.length_ratio, 3), md_ci(row.min_clearance_m, 3), md_ci(row.collision_rate, 2, 100.0),
             md_prop(row.collision_free), md_ci(row.search_time_s, 3, 1000.0), md_ci(row.expanded, 0),
             md_ci(row.turning_points, 1), md_ci(row.max_curvature, 3)});
    }
    s << t.markdown() << "\n";
  }
  if (!r.paired.empty()) s << "## Paired comparisons per cell\n\n" << paired_table(false) << "\n";
  // 4. Episodes.
  if (!r.episode_summary.empty()) {
    s << "## Fused presets in the moving-obstacle scenarios\n\n";
    Table t({"scenario", "preset", "episodes", "success", "collided", "collisions / episode",
                       "travel length (m)", "travel time (s)", "min clearance (m)"});
    for (const auto& e : r.episode_summary) {
      t.row({e.scenario, std::string(to_string(e.preset)), std::to_string(e.n), md_prop(e.success),
             md_prop(e.collided), md_ci(e.collisions, 2), md_ci(e.travel_length_m, 2), md_ci(e.travel_time_s, 2),
             md_ci(e.min_clearance_m, 3)});
    }
    s << t.markdown() << "\nTravel length and time: successful episodes only.\n\n";
  }
  if (!r.warnings.empty()) {
    s << "## Warnings\n\n";
    for (const auto& w : r.warnings) s << "- " << w << "\n";
    s << "\n";
  }
  return s.str();
}

std::string_view to_string(SweepMetric m) noexcept {
  switch (m) {
    case SweepMetric::length_ratio: return "length_ratio";
    case SweepMetric::length: return "length";
    case SweepMetric::min_clearance: return "min_clearance";
    case SweepMetric::collision_rate: return "collision_rate";
    case SweepMetric::search_time: return "search_time";
    case SweepMetric::expanded: return "expanded";
    case SweepMetric::turning_points: return "turning_points";
    case SweepMetric::max_curvature: return "max_curvature";
    case SweepMetric::found_rate: return "found_rate";
  }
  return "?";
}

SweepMetric parse_sweep_metric(std::string_view name) {
  for (SweepMetric m : {SweepMetric::length_ratio, SweepMetric::length, SweepMetric::min_clearance,
                        SweepMetric::collision_rate, SweepMetric::search_time, SweepMetric::expanded,
                        SweepMetric::turning_points, SweepMetric::max_curvature, SweepMetric::found_rate}) {
    if (to_string(m) == name) return m;
  }
  throw InvalidInput("unknown sweep metric '" + std::string(name) +
                     "' (expected length_ratio, length, min_clearance, collision_rate, search_time, expanded, "
                     "turning_points, max_curvature or found_rate)");
}

Rgb sweep_planner_color(std::string_view planner, std::size_t index) {
  if (planner == "traditional") return colors::yellow;
  if (planner == "improved") return colors::purple;
  if (planner == "bezier") return colors::red;
  if (planner == "dijkstra") return colors::blue;
  if (planner == "reference8") return colors::green;
  return distinct_color(index + 5);  // past the five above in the cycle
}

Chart sweep_metric_chart(const SweepResult& r, SweepMetric metric, int size) {
  const SweepConfig& c = r.config;
  if (r.summary.empty()) throw InvalidInput("sweep chart: the sweep has no map rows");
  if (size > 0 && std::find(c.sizes.begin(), c.sizes.end(), size) == c.sizes.end()) {
    throw InvalidInput("sweep chart: size " + std::to_string(size) + " is not one of the sweep's sizes");
  }
  const detail::MetricView v = detail::metric_view(metric);
  Chart chart;
  chart.title = std::string(v.title) + " vs obstacle density (mean, " +
                std::to_string(std::lround(100.0 * c.confidence)) + " % CI)";
  chart.opt.dodge_px = 4.0;
  std::vector<int> sizes = size > 0 ? std::vector<int>{size} : c.sizes;
  // One row up to 3 sizes, 2 x 2 for 4, then rows of 3.
  const std::size_t cols = sizes.size() <= 3 ? sizes.size() : sizes.size() == 4 ? 2 : 3;
  const std::size_t rows = (sizes.size() + cols - 1) / cols;
  chart.opt.columns = static_cast<int>(cols);
  chart.opt.width_px = static_cast<int>(200 + 420 * cols);
  chart.opt.height_px = static_cast<int>(90 + 380 * rows);
  std::vector<double> ticks;
  for (double d : c.densities) ticks.push_back(100.0 * d);
  for (int sz : sizes) {
    ChartPanel panel;
    panel.title = std::to_string(sz) + " x " + std::to_string(sz);
    panel.x.label = "obstacle density (%)";
    panel.x.ticks = ticks;
    panel.x.tick_format = "%.0f";
    panel.y.label = v.y_label;
    panel.y.include_zero = v.include_zero;
    for (std::size_t k = 0; k < c.planners.size(); ++k) {
      ChartSeries se;
      se.label = c.planners[k].name;
      se.color = sweep_planner_color(se.label, k);
      se.marker = k % 2 == 0 ? MarkerShape::circle : MarkerShape::square;
      for (double d : c.densities) {
        const auto it = std::find_if(r.summary.begin(), r.summary.end(), [&](const SweepSummaryRow& s) {
          return s.size == sz && s.density == d && s.planner == se.label;
        });
        double y = std::numeric_limits<double>::quiet_NaN(), lo = y, hi = y;
        if (it != r.summary.end()) {
          if (metric == SweepMetric::found_rate) {
            y = it->found.p;
            lo = it->found.lo;
            hi = it->found.hi;
          } else {
            const MeanCi* ci = detail::metric_ci(*it, metric);
            y = ci->mean;
            lo = ci->lo;
            hi = ci->hi;
          }
        }
        se.x.push_back(100.0 * d);
        se.y.push_back(y * v.scale);
        se.y_lo.push_back(lo * v.scale);
        se.y_hi.push_back(hi * v.scale);
      }
      panel.series.push_back(std::move(se));
    }
    chart.panels.push_back(std::move(panel));
  }
  return chart;
}

std::vector<std::string> write_sweep_outputs(const SweepResult& r, const std::string& dir,
                                             const SweepOutputOptions& opt) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) {
    throw ParseError(dir, 0, "cannot create the output directory" + (ec ? ": " + ec.message() : std::string()));
  }
  // 1. Everything in memory first (a failure here writes nothing).
  const std::vector<std::pair<std::string, std::string>> texts = {
      {"sweep_maps.csv", sweep_maps_csv(r)},
      {"sweep_summary.csv", sweep_summary_csv(r)},
      {"sweep_paired.csv", sweep_paired_csv(r)},
      {"sweep_episodes.csv", sweep_episodes_csv(r)},
      {"sweep_episode_summary.csv", sweep_episode_summary_csv(r)},
      {"sweep_summary.md", sweep_summary_markdown(r)}};
  std::vector<std::pair<std::string, Chart>> charts;
  if (!r.summary.empty()) {
    for (SweepMetric m : opt.charts) {
      charts.emplace_back("sweep_" + std::string(to_string(m)) + "_vs_density", sweep_metric_chart(r, m, opt.chart_size));
    }
  }
  for (const auto& [name, chart] : charts) chart_layout(chart);  // validates every chart before writing
  // 2. Each file atomically.
  std::vector<std::string> written;
  for (const auto& [name, text] : texts) {
    const std::string path = (fs::path(dir) / name).string();
    write_file_atomic(path, text);
    written.push_back(path);
  }
  for (const auto& [name, chart] : charts) {
    for (const char* ext : {".png", ".svg"}) {
      if ((ext[1] == 'p' && !opt.png) || (ext[1] == 's' && !opt.svg)) continue;
      const std::string path = (fs::path(dir) / (name + ext)).string();
      render_chart(chart, path);
      written.push_back(path);
    }
  }
  return written;
}

}  // namespace chargenav
