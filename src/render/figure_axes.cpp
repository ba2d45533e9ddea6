/// The axes of a figure (figure_parts.hpp): the plot frame, ticks in the paper's
/// 1-based cell coordinates or at round metres (the kit's 1-2-5 nice_step), their
/// labels and the captions.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "chargenav/core/format.hpp"
#include "cairo_kit.hpp"
#include "figure_parts.hpp"

namespace chargenav::detail {

namespace {

struct Tick {
  double world;  // position along the axis (world metres)
  std::string label;
};

/// Ticks along one axis. `cells` = count of map cells along it (0 = metres mode),
/// origin/res = the map's along this axis, [v0, v1] the view's range.
std::vector<Tick> axis_ticks(bool cell_units, int cells, double origin, double res, double v0,
                             double v1, double px_per_m, double need_px) {
  std::vector<Tick> out;
  if (cell_units) {
    const double cell_px = res * px_per_m;
    // 1, 2, 5, 10, 20, ... cells: the smallest at least need_px apart.
    const int step = static_cast<int>(std::max(1.0, nice_step(need_px / cell_px)));
    for (int i = 0; i < cells; ++i) {
      const double w = origin + (i + 0.5) * res;
      if (w < v0 || w > v1) continue;
      const int v = i + 1;  // the paper's 1-based cell coordinate
      const bool show = (v % step == 0) || (v == 1 && (step - 1) * cell_px >= need_px);
      if (show) out.push_back({w, std::to_string(v)});
    }
    return out;
  }
  // Metres: multiples of a 1-2-5 step at least need_px apart.
  const double step = nice_step(need_px / px_per_m);
  const int decimals = step_decimals(step);
  for (const double w : step_multiples(v0, v1, step, 1001)) {  // NB: at most ~ plot / need_px of them
    out.push_back({w, fmt(std::fabs(w) < step * 1e-6 ? 0.0 : w, decimals)});
  }
  return out;
}

}  // namespace

bool use_cell_units(const Figure& fig) noexcept {
  return fig.opt.axis_units == AxisUnits::cells && fig.map != nullptr && !fig.map->empty();
}

/// The widest tick label of an axis, estimated before the scale is known.
std::string widest_tick_label(const Figure& fig, bool y_axis, const WorldRect& v) {
  if (use_cell_units(fig)) {
    return std::to_string(y_axis ? fig.map->height() : fig.map->width());
  }
  const double a = y_axis ? v.y0 : v.x0;
  const double b = y_axis ? v.y1 : v.x1;
  const double span = b - a;
  const int decimals = span >= 10.0 ? 0 : span >= 1.0 ? 1 : static_cast<int>(std::ceil(-std::log10(span))) + 1;
  std::string best;
  for (double w : {a, b}) {
    std::string label = fmt(w, decimals);
    if (label.size() > best.size()) best = std::move(label);
  }
  return best;
}

void draw_axes(cairo_t* cr, const Figure& fig, const FigureLayout& L) {
  const auto& o = fig.opt;
  // Box.
  cairo_new_path(cr);
  // NB: just outside the plot box, so it hides no cell of the map.
  cairo_rectangle(cr, std::round(L.plot_x) - 0.5, std::round(L.plot_y) - 0.5,
                  std::round(L.plot_x + L.plot_w) - std::round(L.plot_x) + 1.0,
                  std::round(L.plot_y + L.plot_h) - std::round(L.plot_y) + 1.0);
  set_rgb(cr, colors::black);
  cairo_set_line_width(cr, 1.0);
  cairo_set_dash(cr, nullptr, 0, 0.0);
  cairo_stroke(cr);
  if (o.axis_units == AxisUnits::none) return;

  select_font(cr, o.font_px, false);
  const bool cells = use_cell_units(fig);
  const GridMap* m = fig.map;
  const double res = cells ? m->resolution() : 1.0;
  // x axis.
  {
    const double need = text_width(cr, widest_tick_label(fig, false, L.view)) + 0.8 * o.font_px;
    const auto ticks = axis_ticks(cells, cells ? m->width() : 0, cells ? m->origin().x : 0.0, res,
                                  L.view.x0, L.view.x1, L.px_per_m, need);
    const double yb = L.plot_y + L.plot_h;
    cairo_new_path(cr);
    for (const auto& t : ticks) {
      const double px = crisp(L.to_pixel({t.world, 0.0}).x, 1.0);
      // NB: ticks point outwards, so they hide no cell of the map.
      cairo_move_to(cr, px, yb + 1.0);
      cairo_line_to(cr, px, yb + 1.0 + kTickLen);
    }
    cairo_stroke(cr);
    for (const auto& t : ticks) {
      draw_text(cr, t.label, L.to_pixel({t.world, 0.0}).x, yb + 1.0 + kTickLen + 0.25 * kPad + o.font_px, 0.5);
    }
    if (!o.x_label.empty()) {
      draw_text(cr, o.x_label, L.plot_x + 0.5 * L.plot_w, yb + 1.0 + kTickLen + 0.25 * kPad + 2.4 * o.font_px, 0.5);
    }
  }
  // y axis.
  {
    const double need = 1.3 * o.font_px;
    const auto ticks = axis_ticks(cells, cells ? m->height() : 0, cells ? m->origin().y : 0.0, res,
                                  L.view.y0, L.view.y1, L.px_per_m, need);
    const double xl = L.plot_x;
    cairo_new_path(cr);
    for (const auto& t : ticks) {
      const double py = crisp(L.to_pixel({0.0, t.world}).y, 1.0);
      cairo_move_to(cr, xl - 1.0, py);
      cairo_line_to(cr, xl - 1.0 - kTickLen, py);
    }
    cairo_stroke(cr);
    double widest = 0.0;
    for (const auto& t : ticks) {
      draw_text(cr, t.label, xl - 1.0 - kTickLen - 0.25 * kPad, L.to_pixel({0.0, t.world}).y + 0.36 * o.font_px, 1.0);
      widest = std::max(widest, text_width(cr, t.label));
    }
    if (!o.y_label.empty()) {
      draw_vertical_text(cr, o.y_label, xl - 1.0 - kTickLen - 0.25 * kPad - widest - 0.6 * o.font_px,
                         L.plot_y + 0.5 * L.plot_h);
    }
  }
}

}  // namespace chargenav::detail
