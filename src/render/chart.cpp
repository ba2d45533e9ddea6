/// Cairo renderer of chargenav::Chart (include/chargenav/render/chart.hpp).
///
/// As in figure.cpp, one drawing routine serves every output (an ARGB32 image
/// surface for PNG and render_chart_to_pixels(), an SVG surface for SVG), and the
/// layout is computed once from text extents measured with the same font.
#include "chargenav/render/chart.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>

#include "cairo_kit.hpp"
#include "chargenav/core/format.hpp"
#include "chargenav/core/error.hpp"

namespace chargenav {

namespace detail {
namespace {

/// True when `f` is a printf format with exactly one floating conversion
/// (%[flags][width][.precision](f|e|g|F|E|G)) and otherwise only literal text and %%.
bool valid_tick_format(const std::string& f) {
  int conversions = 0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (f[i] != '%') continue;
    ++i;
    if (i < f.size() && f[i] == '%') continue;
    while (i < f.size() && std::strchr("-+ #0", f[i]) != nullptr) ++i;
    while (i < f.size() && std::isdigit(static_cast<unsigned char>(f[i]))) ++i;
    if (i < f.size() && f[i] == '.') {
      ++i;
      while (i < f.size() && std::isdigit(static_cast<unsigned char>(f[i]))) ++i;
    }
    if (i >= f.size() || std::strchr("feEgGF", f[i]) == nullptr) return false;
    ++conversions;
  }
  return conversions == 1;
}

std::string tick_label(double v, double step, const std::string& format) {
  char buf[96];
  if (std::fabs(v) < step * 1e-9) v = 0.0;  // no "-0"
  if (!format.empty()) {
    std::snprintf(buf, sizeof buf, format.c_str(), v);  // NB: validated by valid_tick_format
    return buf;
  }
  if (std::fabs(v) >= 1e6 || (step < 1e-4 && v != 0.0)) return fmt_g(v, 3);
  return fmt(v, std::min(step_decimals(step), 12));
}

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool empty() const { return !(lo <= hi); }
};

/// The shown range of an axis: explicit ends, else the data with a 5 % margin.
void axis_range(const ChartAxis& ax, Range data, double& lo, double& hi) {
  for (double t : ax.ticks) data.add(t);
  if (ax.include_zero) data.add(0.0);
  if (data.empty()) {
    data.lo = 0.0;
    data.hi = 1.0;
  }
  double a = data.lo, b = data.hi;
  if (!(b > a)) {
    const double h = a == 0.0 ? 0.5 : 0.1 * std::fabs(a);
    a -= h;
    b += h;
  }
  const double m = 0.05 * (b - a);
  const bool zero_floor = ax.include_zero && data.lo >= 0.0 && a >= 0.0;
  const bool zero_ceil = ax.include_zero && data.hi <= 0.0 && b <= 0.0;
  a = zero_floor ? 0.0 : a - m;
  b = zero_ceil ? 0.0 : b + m;
  lo = std::isnan(ax.min) ? a : ax.min;
  hi = std::isnan(ax.max) ? b : ax.max;
  if (!(hi > lo)) hi = lo + 1.0;  // only when one end is given and lies beyond the data
}

void axis_ticks(const ChartAxis& ax, double lo, double hi, double target, std::vector<double>& pos,
                std::vector<std::string>& labels) {
  pos.clear();
  labels.clear();
  if (!ax.ticks.empty()) {
    double step = hi - lo;
    std::vector<double> t;
    for (double v : ax.ticks) {
      if (std::isfinite(v) && v >= lo - 1e-12 * (hi - lo) && v <= hi + 1e-12 * (hi - lo)) t.push_back(v);
    }
    std::sort(t.begin(), t.end());
    for (std::size_t i = 1; i < t.size(); ++i) step = std::min(step, t[i] - t[i - 1]);
    for (double v : t) {
      pos.push_back(v);
      labels.push_back(tick_label(v, step > 0 ? step : 1.0, ax.tick_format));
    }
    return;
  }
  // A 1-2-5 step giving about `target` intervals.
  const double step = nice_step((hi - lo) / std::max(target, 1.0));
  pos = step_multiples(lo, hi, step, 200);
  for (double v : pos) labels.push_back(tick_label(v, step, ax.tick_format));
}

struct LegendEntry {
  const ChartSeries* series;
};

std::vector<LegendEntry> legend_entries(const Chart& c) {
  std::vector<LegendEntry> out;
  for (const auto& p : c.panels) {
    for (const auto& s : p.series) {
      if (s.label.empty()) continue;
      const bool seen = std::any_of(out.begin(), out.end(), [&](const LegendEntry& e) { return e.series->label == s.label; });
      if (!seen) out.push_back({&s});
    }
  }
  return out;
}

void validate(const Chart& c) {
  const auto& o = c.opt;
  check_canvas("chart", o.width_px, o.height_px, o.font_px);
  if (o.columns < 0) throw InvalidInput("chart: columns must be >= 0, got " + std::to_string(o.columns));
  if (!(std::isfinite(o.error_cap_px) && o.error_cap_px >= 0.0)) {
    throw InvalidInput("chart: error_cap_px must be a non-negative number, got " + num(o.error_cap_px));
  }
  if (!(std::isfinite(o.dodge_px) && o.dodge_px >= 0.0)) {
    throw InvalidInput("chart: dodge_px must be a non-negative number, got " + num(o.dodge_px));
  }
  if (o.legend != LegendPlacement::outside_right && o.legend != LegendPlacement::none &&
      o.legend != LegendPlacement::inside_top_left && o.legend != LegendPlacement::inside_top_right &&
      o.legend != LegendPlacement::inside_bottom_left && o.legend != LegendPlacement::inside_bottom_right) {
    throw InvalidInput("chart: unknown legend placement");
  }
  if (c.panels.empty()) throw InvalidInput("chart: no panels to draw");
  for (std::size_t p = 0; p < c.panels.size(); ++p) {
    const auto& panel = c.panels[p];
    const std::string where = "chart: panel " + std::to_string(p);
    for (const ChartAxis* ax : {&panel.x, &panel.y}) {
      const char* name = ax == &panel.x ? "x" : "y";
      if (!std::isnan(ax->min) && !std::isnan(ax->max) && !(ax->min < ax->max)) {
        throw InvalidInput(where + " " + name + " axis: min " + num(ax->min) + " must be below max " + num(ax->max));
      }
      if ((!std::isnan(ax->min) && !std::isfinite(ax->min)) || (!std::isnan(ax->max) && !std::isfinite(ax->max))) {
        throw InvalidInput(where + " " + name + " axis: min/max must be finite or NaN (automatic)");
      }
      if (!ax->tick_format.empty() && !valid_tick_format(ax->tick_format)) {
        throw InvalidInput(where + " " + name + " axis: tick_format '" + ax->tick_format +
                           "' must hold exactly one %f/%e/%g conversion");
      }
    }
    for (std::size_t s = 0; s < panel.series.size(); ++s) {
      const auto& se = panel.series[s];
      const std::string sw = where + " series " + std::to_string(s) + " ('" + se.label + "')";
      if (se.x.size() != se.y.size()) {
        throw InvalidInput(sw + ": x has " + std::to_string(se.x.size()) + " values but y has " +
                           std::to_string(se.y.size()));
      }
      if (se.y_lo.size() != se.y_hi.size() || (!se.y_lo.empty() && se.y_lo.size() != se.x.size())) {
        throw InvalidInput(sw + ": y_lo and y_hi must both be empty or have one value per point (" +
                           std::to_string(se.x.size()) + ")");
      }
      for (double w : {se.line_px, se.marker_px, se.error_px}) {
        if (!(std::isfinite(w) && w >= 0.0)) throw InvalidInput(sw + ": widths and sizes must be >= 0, got " + num(w));
      }
    }
  }
}

/// Dodge offset (px) of series s of n.
double dodge(double dodge_px, std::size_t s, std::size_t n) {
  return dodge_px * (static_cast<double>(s) - 0.5 * static_cast<double>(n - 1));
}

/// The kit's marker size (cairo_kit.hpp: marker_path) that draws a chart marker of
/// `marker_px`: every shape inside the circle of diameter marker_px (a triangle
/// inscribed in it, a dot of 0.6 and a cross of 0.7 times its diameter).
double kit_marker_size(MarkerShape shape, double marker_px) {
  switch (shape) {
    case MarkerShape::triangle: return 0.75 * marker_px;  // height 3/4 d: circumradius d/2
    case MarkerShape::dot: return 0.6 * marker_px;
    case MarkerShape::cross: return 0.7 * marker_px;
    case MarkerShape::circle:
    case MarkerShape::square: break;
  }
  return marker_px;
}

void draw_marker(cairo_t* cr, const ChartSeries& s, double x, double y) {
  if (s.marker_px <= 0.0) return;
  marker_path(cr, s.marker, {x, y}, kit_marker_size(s.marker, s.marker_px));
  set_rgb(cr, s.color);
  if (s.marker == MarkerShape::cross) {
    cairo_set_line_width(cr, std::max(1.5, 0.2 * s.marker_px));
    cairo_stroke(cr);
    return;
  }
  if (s.marker == MarkerShape::dot) {
    cairo_fill(cr);
    return;
  }
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.6 * s.color.r, 0.6 * s.color.g, 0.6 * s.color.b);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
}

void set_line(cairo_t* cr, const ChartSeries& s) {
  set_rgb(cr, s.color);
  cairo_set_line_width(cr, s.line_px);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  if (s.dashed) {
    const double d[2] = {3.0 * s.line_px + 2.0, 2.0 * s.line_px + 2.0};
    cairo_set_dash(cr, d, 2, 0.0);
  } else {
    cairo_set_dash(cr, nullptr, 0, 0.0);
  }
}

}  // namespace
}  // namespace detail

Vec2 ChartLayout::series_pixel(const Chart& chart, std::size_t p, std::size_t s, std::size_t i) const {
  const auto& panel = chart.panels.at(p);
  const auto& se = panel.series.at(s);
  Vec2 q = panels.at(p).to_pixel(se.x.at(i), se.y.at(i));
  q.x += detail::dodge(dodge_px, s, panel.series.size());
  return q;
}

ChartLayout chart_layout(const Chart& c) {
  using namespace detail;
  validate(c);
  const auto& o = c.opt;
  ChartLayout L;
  L.width_px = o.width_px;
  L.height_px = o.height_px;
  L.dodge_px = o.dodge_px;
  // Text is measured on a scratch surface with the font used for drawing.
  SurfacePtr scratch;
  ContextPtr cr = scratch_context(scratch);
  const double f = o.font_px;
  const double tf = 1.2 * f;

  // 1. Title band.
  double top = kPad;
  if (!c.title.empty()) {
    L.title_baseline = kPad + tf;
    top = L.title_baseline + 0.6 * tf;
  }
  // 2. Legend column (outside right) or box (inside the first panel).
  const auto entries = legend_entries(c);
  double right = o.width_px - kPad;
  if (!entries.empty() && o.legend != LegendPlacement::none) {
    select_font(cr.get(), f, false);
    double tw = 0.0;
    for (const auto& e : entries) tw = std::max(tw, text_width(cr.get(), e.series->label));
    L.legend_w = legend_box_width(tw);
    L.legend_h = kPad + static_cast<double>(entries.size()) * 1.5 * f + kPad * 0.5;
    if (o.legend == LegendPlacement::outside_right) {
      L.legend_x = o.width_px - kPad - L.legend_w;
      L.legend_y = top + kPad;
      right = L.legend_x - kPad;
    }
  }
  // 3. The panel grid.
  const std::size_t n = c.panels.size();
  const std::size_t cols = o.columns > 0 ? std::min<std::size_t>(static_cast<std::size_t>(o.columns), n) : n;
  const std::size_t rows = (n + cols - 1) / cols;
  const double cell_w = std::max(1.0, (right - kPad) / static_cast<double>(cols));
  const double cell_h = std::max(1.0, (o.height_px - kPad - top) / static_cast<double>(rows));
  for (std::size_t p = 0; p < n; ++p) {
    const auto& panel = c.panels[p];
    ChartPanelLayout P;
    const double cx = kPad + static_cast<double>(p % cols) * cell_w;
    const double cy = top + static_cast<double>(p / cols) * cell_h;
    // 3a. Data ranges.
    Range xr, yr;
    for (const auto& s : panel.series) {
      for (std::size_t i = 0; i < s.x.size(); ++i) {
        if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
        xr.add(s.x[i]);
        yr.add(s.y[i]);
        if (!s.y_lo.empty()) {
          yr.add(s.y_lo[i]);
          yr.add(s.y_hi[i]);
        }
      }
    }
    axis_range(panel.x, xr, P.x0, P.x1);
    axis_range(panel.y, yr, P.y0, P.y1);
    // 3b. Vertical budget: panel title, plot, tick labels, x caption.
    const double title_h = panel.title.empty() ? 0.0 : 1.6 * tf;
    const double bottom_h = kTickLen + 1.5 * f + (panel.x.label.empty() ? 0.0 : 1.5 * f) + kPad * 0.5;
    P.plot_y = cy + title_h + kPad;
    P.plot_h = std::max(10.0, cell_h - title_h - kPad - bottom_h);
    axis_ticks(panel.y, P.y0, P.y1, std::max(2.0, P.plot_h / (3.0 * f)), P.y_ticks, P.y_tick_labels);
    // 3c. Horizontal budget: y caption, widest y tick label.
    select_font(cr.get(), f, false);
    double yw = 0.0;
    for (const auto& s : P.y_tick_labels) yw = std::max(yw, text_width(cr.get(), s));
    const double left_w = (panel.y.label.empty() ? 0.0 : 1.6 * f) + yw + kTickLen + kPad * 0.5;
    P.plot_x = cx + left_w;
    P.plot_w = std::max(10.0, cell_w - left_w - 2.0 * kPad);
    axis_ticks(panel.x, P.x0, P.x1, std::max(2.0, P.plot_w / (7.0 * f)), P.x_ticks, P.x_tick_labels);
    L.panels.push_back(std::move(P));
  }
  if (L.legend_w > 0.0 && o.legend != LegendPlacement::outside_right) {
    const auto& P = L.panels.front();
    const bool is_left = o.legend == LegendPlacement::inside_top_left || o.legend == LegendPlacement::inside_bottom_left;
    const bool is_top = o.legend == LegendPlacement::inside_top_left || o.legend == LegendPlacement::inside_top_right;
    L.legend_x = is_left ? P.plot_x + kPad : P.plot_x + P.plot_w - kPad - L.legend_w;
    L.legend_y = is_top ? P.plot_y + kPad : P.plot_y + P.plot_h - kPad - L.legend_h;
  }
  return L;
}

void draw_chart(cairo_t* cr, const Chart& c, const ChartLayout& L) {
  using namespace detail;
  const auto& o = c.opt;
  const double f = o.font_px;
  cairo_save(cr);
  // 1. Background and title.
  set_rgb(cr, o.background);
  cairo_paint(cr);
  if (!c.title.empty()) {
    select_font(cr, 1.2 * f, true);
    set_rgb(cr, o.axis_color);
    draw_text(cr, c.title, 0.5 * L.width_px, L.title_baseline, 0.5);
  }
  // 2. Panels.
  for (std::size_t p = 0; p < c.panels.size(); ++p) {
    const auto& panel = c.panels[p];
    const auto& P = L.panels[p];
    // 2a. Grid lines.
    if (o.grid_lines) {
      set_rgb(cr, o.grid_color);
      cairo_set_line_width(cr, 1.0);
      for (double t : P.x_ticks) {
        const double x = std::round(P.to_pixel(t, P.y0).x) + 0.5;
        cairo_move_to(cr, x, P.plot_y);
        cairo_line_to(cr, x, P.plot_y + P.plot_h);
      }
      for (double t : P.y_ticks) {
        const double y = std::round(P.to_pixel(P.x0, t).y) + 0.5;
        cairo_move_to(cr, P.plot_x, y);
        cairo_line_to(cr, P.plot_x + P.plot_w, y);
      }
      cairo_stroke(cr);
    }
    // 2b. Series, clipped to the plot box: bars, lines, markers.
    cairo_save(cr);
    cairo_rectangle(cr, P.plot_x, P.plot_y, P.plot_w, P.plot_h);
    cairo_clip(cr);
    const std::size_t ns = panel.series.size();
    for (std::size_t s = 0; s < ns; ++s) {
      const auto& se = panel.series[s];
      const double dx = dodge(o.dodge_px, s, ns);
      if (!se.y_lo.empty() && se.error_px > 0.0) {
        set_rgb(cr, se.color);
        cairo_set_dash(cr, nullptr, 0, 0.0);
        cairo_set_line_width(cr, se.error_px);
        cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
        for (std::size_t i = 0; i < se.x.size(); ++i) {
          if (!std::isfinite(se.x[i]) || !std::isfinite(se.y[i]) || !std::isfinite(se.y_lo[i]) ||
              !std::isfinite(se.y_hi[i])) {
            continue;
          }
          const Vec2 a = P.to_pixel(se.x[i], se.y_lo[i]);
          const Vec2 b = P.to_pixel(se.x[i], se.y_hi[i]);
          const double x = a.x + dx;
          cairo_move_to(cr, x, a.y);
          cairo_line_to(cr, x, b.y);
          if (o.error_cap_px > 0.0) {
            const double h = 0.5 * o.error_cap_px;
            cairo_move_to(cr, x - h, a.y);
            cairo_line_to(cr, x + h, a.y);
            cairo_move_to(cr, x - h, b.y);
            cairo_line_to(cr, x + h, b.y);
          }
        }
        cairo_stroke(cr);
      }
      if (se.line_px > 0.0) {
        set_line(cr, se);
        bool pen = false;
        for (std::size_t i = 0; i < se.x.size(); ++i) {
          if (!std::isfinite(se.x[i]) || !std::isfinite(se.y[i])) {
            pen = false;  // a missing value breaks the line
            continue;
          }
          const Vec2 q = P.to_pixel(se.x[i], se.y[i]);
          if (pen) {
            cairo_line_to(cr, q.x + dx, q.y);
          } else {
            cairo_move_to(cr, q.x + dx, q.y);
          }
          pen = true;
        }
        cairo_stroke(cr);
        cairo_set_dash(cr, nullptr, 0, 0.0);
      }
      for (std::size_t i = 0; i < se.x.size(); ++i) {
        if (!std::isfinite(se.x[i]) || !std::isfinite(se.y[i])) continue;
        const Vec2 q = P.to_pixel(se.x[i], se.y[i]);
        draw_marker(cr, se, q.x + dx, q.y);
      }
    }
    cairo_restore(cr);
    // 2c. Frame, ticks, labels.
    set_rgb(cr, o.axis_color);
    cairo_set_line_width(cr, 1.0);
    cairo_set_dash(cr, nullptr, 0, 0.0);
    cairo_rectangle(cr, std::round(P.plot_x) + 0.5, std::round(P.plot_y) + 0.5, std::round(P.plot_w),
                    std::round(P.plot_h));
    cairo_stroke(cr);
    select_font(cr, f, false);
    const double base = P.plot_y + P.plot_h;
    for (std::size_t i = 0; i < P.x_ticks.size(); ++i) {
      const double x = std::round(P.to_pixel(P.x_ticks[i], P.y0).x) + 0.5;
      cairo_move_to(cr, x, base);
      cairo_line_to(cr, x, base + kTickLen);
      cairo_stroke(cr);
      draw_text(cr, P.x_tick_labels[i], x, base + kTickLen + 1.1 * f, 0.5);
    }
    for (std::size_t i = 0; i < P.y_ticks.size(); ++i) {
      const double y = std::round(P.to_pixel(P.x0, P.y_ticks[i]).y) + 0.5;
      cairo_move_to(cr, P.plot_x - kTickLen, y);
      cairo_line_to(cr, P.plot_x, y);
      cairo_stroke(cr);
      draw_text(cr, P.y_tick_labels[i], P.plot_x - kTickLen - 3.0, y + 0.35 * f, 1.0);
    }
    if (!panel.x.label.empty()) {
      draw_text(cr, panel.x.label, P.plot_x + 0.5 * P.plot_w, base + kTickLen + 2.6 * f, 0.5);
    }
    if (!panel.y.label.empty()) {
      double yw = 0.0;
      for (const auto& s : P.y_tick_labels) yw = std::max(yw, text_width(cr, s));
      draw_vertical_text(cr, panel.y.label, P.plot_x - kTickLen - 3.0 - yw - 0.6 * f, P.plot_y + 0.5 * P.plot_h);
    }
    if (!panel.title.empty()) {
      select_font(cr, 1.2 * f, true);
      draw_text(cr, panel.title, P.plot_x + 0.5 * P.plot_w, P.plot_y - kPad - 0.3 * f, 0.5);
    }
  }
  // 3. Legend.
  const auto entries = legend_entries(c);
  if (L.legend_w > 0.0 && !entries.empty()) {
    set_rgb(cr, colors::white);
    cairo_rectangle(cr, L.legend_x, L.legend_y, L.legend_w, L.legend_h);
    cairo_fill_preserve(cr);
    set_rgb(cr, colors::grid_grey);
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
    select_font(cr, f, false);
    for (std::size_t k = 0; k < entries.size(); ++k) {
      const ChartSeries& se = *entries[k].series;
      const double cy = L.legend_y + kPad + (static_cast<double>(k) + 0.5) * 1.5 * f;
      const double x0 = L.legend_x + kPad;
      if (se.line_px > 0.0) {
        set_line(cr, se);
        cairo_move_to(cr, x0, cy);
        cairo_line_to(cr, x0 + kSampleW, cy);
        cairo_stroke(cr);
        cairo_set_dash(cr, nullptr, 0, 0.0);
      }
      draw_marker(cr, se, x0 + 0.5 * kSampleW, cy);
      set_rgb(cr, o.axis_color);
      draw_text(cr, se.label, x0 + kSampleW + kPad, cy + 0.35 * f, 0.0);
    }
  }
  cairo_restore(cr);
  check_drawing(cr, "chart");
}

std::vector<std::uint32_t> render_chart_to_pixels(const Chart& chart, int& width, int& height) {
  return detail::drawing_pixels("chart", chart, &chart_layout, &draw_chart, width, height);
}

void render_chart(const Chart& chart, const std::string& path) {
  detail::drawing_file(path, "chart", chart, &chart_layout, &draw_chart);
}

}  // namespace chargenav
