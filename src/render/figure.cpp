/// Cairo renderer of chargenav::Figure (include/chargenav/render/figure.hpp).
///
/// One drawing routine (draw_figure) serves every output: an ARGB32 image surface
/// for PNG and for render_to_pixels(), an SVG surface for SVG. The layout (where the
/// plot box, legend and colour bar go, and the world -> pixel scale) is computed once
/// by figure_layout() from text extents measured with the same font. This file holds
/// validation, the view, the layout and the outputs; the drawing of each part is in
/// figure_map.cpp, figure_layers.cpp, figure_axes.cpp and figure_legend.cpp
/// (figure_parts.hpp), the Cairo primitives in cairo_kit.hpp.
#include "chargenav/render/figure.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "cairo_kit.hpp"
#include "chargenav/core/error.hpp"
#include "figure_parts.hpp"

namespace chargenav {

namespace detail {
namespace {

bool finite(Vec2 p) noexcept { return std::isfinite(p.x) && std::isfinite(p.y); }

void require_point(Vec2 p, const char* layer, std::size_t i, std::size_t j) {
  if (!finite(p)) {
    throw InvalidInput(std::string("figure: ") + layer + "[" + std::to_string(i) + "] point " +
                       std::to_string(j) + " is not finite (" + num(p.x) + ", " + num(p.y) + ")");
  }
}

void require_positive(double v, const char* what, std::size_t i) {
  if (!(std::isfinite(v) && v > 0.0)) {
    throw InvalidInput(std::string("figure: ") + what + " of item " + std::to_string(i) +
                       " must be a positive number, got " + num(v));
  }
}

void require_non_negative(double v, const char* what, std::size_t i) {
  if (!(std::isfinite(v) && v >= 0.0)) {
    throw InvalidInput(std::string("figure: ") + what + " of item " + std::to_string(i) +
                       " must be a non-negative number, got " + num(v));
  }
}

// --- content bounds (figures without a map) ---
struct Bounds {
  double x0 = std::numeric_limits<double>::infinity();
  double y0 = std::numeric_limits<double>::infinity();
  double x1 = -std::numeric_limits<double>::infinity();
  double y1 = -std::numeric_limits<double>::infinity();
  void add(Vec2 p, double r = 0.0) noexcept {
    x0 = std::min(x0, p.x - r);
    y0 = std::min(y0, p.y - r);
    x1 = std::max(x1, p.x + r);
    y1 = std::max(y1, p.y + r);
  }
  bool empty() const noexcept { return !(x0 <= x1 && y0 <= y1); }
};

Bounds content_bounds(const Figure& fig) {
  Bounds b;
  for (const auto& p : fig.paths) for (Vec2 q : p.points) b.add(q);
  for (const auto& p : fig.tracks) for (Vec2 q : p.points) b.add(q);
  for (const auto& m : fig.markers) b.add(m.at);
  for (const auto& s : fig.moving) b.add(s.center, 0.5 * s.side_m);
  for (const auto& c : fig.circles) b.add(c.center, c.radius_m);
  for (const auto& a : fig.arrows) {
    b.add(a.tail);
    b.add(a.head);
  }
  return b;
}

void validate(const Figure& fig) {
  const auto& o = fig.opt;
  check_canvas("figure", o.width_px, o.height_px, o.font_px);
  if (!(std::isfinite(o.grid_line_px) && o.grid_line_px >= 0.0)) {
    throw InvalidInput("figure: grid_line_px must be a non-negative number, got " + num(o.grid_line_px));
  }
  if (o.grid_lines_max_cells < 0) {
    throw InvalidInput("figure: grid_lines_max_cells must be >= 0, got " +
                       std::to_string(o.grid_lines_max_cells));
  }
  if (!(std::isfinite(o.snap_cells_from_px) && o.snap_cells_from_px >= 0.0)) {
    throw InvalidInput("figure: snap_cells_from_px must be a non-negative number, got " +
                       num(o.snap_cells_from_px));
  }
  if (o.view) {
    const auto& v = *o.view;
    if (!(std::isfinite(v.x0) && std::isfinite(v.x1) && std::isfinite(v.y0) && std::isfinite(v.y1) &&
          v.x1 > v.x0 && v.y1 > v.y0)) {
      throw InvalidInput("figure: view must be a finite rectangle with x1 > x0 and y1 > y0, got [" +
                         num(v.x0) + ", " + num(v.x1) + "] x [" + num(v.y0) + ", " + num(v.y1) + "]");
    }
  }
  auto check_lines = [](const std::vector<PathLayer>& ls, const char* name) {
    for (std::size_t i = 0; i < ls.size(); ++i) {
      require_positive(ls[i].width_px, (std::string(name) + " width_px").c_str(), i);
      for (std::size_t j = 0; j < ls[i].points.size(); ++j) require_point(ls[i].points[j], name, i, j);
    }
  };
  check_lines(fig.paths, "paths");
  check_lines(fig.tracks, "tracks");
  for (std::size_t i = 0; i < fig.cells.size(); ++i) {
    if (fig.cells[i].cells.empty()) continue;
    if (fig.map == nullptr) throw InvalidInput("figure: cells[" + std::to_string(i) + "] needs the figure's map");
    for (std::size_t j = 0; j < fig.cells[i].cells.size(); ++j) {
      const Cell c = fig.cells[i].cells[j];
      if (!fig.map->in_bounds(c))
        throw InvalidInput("figure: cells[" + std::to_string(i) + "] cell " + std::to_string(j) + " (" +
                           std::to_string(c.x) + ", " + std::to_string(c.y) + ") is off the " +
                           std::to_string(fig.map->width()) + "x" + std::to_string(fig.map->height()) + " map");
    }
  }
  for (std::size_t i = 0; i < fig.markers.size(); ++i) {
    require_point(fig.markers[i].at, "markers", i, 0);
    require_positive(fig.markers[i].size_px, "marker size_px", i);
    require_non_negative(fig.markers[i].outline_px, "marker outline_px", i);
  }
  for (std::size_t i = 0; i < fig.moving.size(); ++i) {
    require_point(fig.moving[i].center, "moving", i, 0);
    require_positive(fig.moving[i].side_m, "moving square side_m", i);
    require_non_negative(fig.moving[i].outline_px, "moving square outline_px", i);
  }
  for (std::size_t i = 0; i < fig.circles.size(); ++i) {
    require_point(fig.circles[i].center, "circles", i, 0);
    require_positive(fig.circles[i].radius_m, "circle radius_m", i);
    require_non_negative(fig.circles[i].width_px, "circle width_px", i);
    const double a = fig.circles[i].fill_alpha;
    if (!(a >= 0.0 && a <= 1.0)) {
      throw InvalidInput("figure: circle fill_alpha of item " + std::to_string(i) +
                         " must be in [0, 1], got " + num(a));
    }
  }
  for (std::size_t i = 0; i < fig.arrows.size(); ++i) {
    require_point(fig.arrows[i].tail, "arrows", i, 0);
    require_point(fig.arrows[i].head, "arrows", i, 1);
    require_positive(fig.arrows[i].width_px, "arrow width_px", i);
    require_non_negative(fig.arrows[i].head_px, "arrow head_px", i);
  }
  if (fig.heat) {
    if (fig.map == nullptr || fig.map->empty()) {
      throw InvalidInput("figure: a heat layer needs a map");
    }
    const auto n = fig.heat->values.size();
    if (n != fig.map->padded_size() && n != fig.map->cell_count()) {
      throw InvalidInput("figure: heat layer has " + std::to_string(n) + " values; expected " +
                         std::to_string(fig.map->cell_count()) + " (one per cell) or " +
                         std::to_string(fig.map->padded_size()) + " (the padded layout) for the " +
                         std::to_string(fig.map->width()) + "x" + std::to_string(fig.map->height()) +
                         " map");
    }
    const double a = fig.heat->alpha;
    if (!(a >= 0.0 && a <= 1.0)) {
      throw InvalidInput("figure: heat alpha must be in [0, 1], got " + num(a));
    }
    if (std::isinf(fig.heat->lo) || std::isinf(fig.heat->hi)) {
      throw InvalidInput("figure: heat lo/hi must be finite or NaN (automatic)");
    }
    if (!std::isnan(fig.heat->lo) && !std::isnan(fig.heat->hi) && !(fig.heat->hi > fig.heat->lo)) {
      throw InvalidInput("figure: heat range needs hi > lo, got lo = " + num(fig.heat->lo) +
                         ", hi = " + num(fig.heat->hi));
    }
  }
}

WorldRect choose_view(const Figure& fig) {
  if (fig.opt.view) return *fig.opt.view;
  if (fig.map != nullptr && !fig.map->empty()) {
    const auto& m = *fig.map;
    const Vec2 o = m.origin();
    return {o.x, o.y, o.x + m.width() * m.resolution(), o.y + m.height() * m.resolution()};
  }
  Bounds b = content_bounds(fig);
  if (b.empty()) {
    throw InvalidInput("figure: nothing to draw (no map, no layers and no view)");
  }
  double w = b.x1 - b.x0;
  double h = b.y1 - b.y0;
  const double m = std::max({0.05 * std::max(w, h), 0.5});
  return {b.x0 - m, b.y0 - m, b.x1 + m, b.y1 + m};
}

}  // namespace
}  // namespace detail

FigureLayout figure_layout(const Figure& fig) {
  using namespace detail;
  validate(fig);
  const auto& o = fig.opt;
  FigureLayout L;
  L.width_px = o.width_px;
  L.height_px = o.height_px;
  L.view = choose_view(fig);
  const WorldRect& v = L.view;

  SurfacePtr scratch;
  ContextPtr cr = scratch_context(scratch);

  // 1. Margins from text extents.
  const double title_px = 1.25 * o.font_px;
  const double top = fig.title.empty() ? kPad + 0.5 * o.font_px : kPad + 1.9 * title_px;
  double left = kPad;
  double bottom = kPad;
  if (o.axis_units != AxisUnits::none) {
    select_font(cr.get(), o.font_px, false);
    left += 1.0 + kTickLen + 0.25 * kPad + text_width(cr.get(), widest_tick_label(fig, true, v));
    bottom += 1.0 + kTickLen + 0.25 * kPad + 1.3 * o.font_px;
  }
  if (!o.y_label.empty()) left += 1.5 * o.font_px;
  if (!o.x_label.empty()) bottom += 1.5 * o.font_px;
  left = std::max(left, 0.5 * o.font_px + kPad);  // room for the last x tick label

  double lw = 0.0, lh = 0.0;
  legend_size(cr.get(), fig, lw, lh);
  const bool legend_outside = lw > 0.0 && o.legend == LegendPlacement::outside_right;
  double scale_col = 0.0;
  if (fig.heat && fig.heat->show_scale) {
    select_font(cr.get(), o.font_px, false);
    const HeatRange range = heat_range(*fig.heat, *fig.map);
    const double tw = std::max(text_width(cr.get(), scale_label(range.lo)),
                               text_width(cr.get(), scale_label(range.hi)));
    scale_col = std::max(kBarW + 0.5 * kPad + tw, text_width(cr.get(), fig.heat->label));
  }
  const double column = std::max(legend_outside ? lw : 0.0, scale_col);
  const double right = column > 0.0 ? kPad + column + kPad : kPad + 0.5 * o.font_px;

  // 2. Scale: the view fits the remaining box; whole-pixel cells when big enough.
  const double aw = o.width_px - left - right;
  const double ah = o.height_px - top - bottom;
  if (aw < 16.0 || ah < 16.0) {
    throw InvalidInput("figure: image of " + std::to_string(o.width_px) + "x" +
                       std::to_string(o.height_px) +
                       " px leaves no room for the plot after the title, ticks and legend");
  }
  double s = std::min(aw / v.width(), ah / v.height());
  if (fig.map != nullptr && !fig.map->empty() && o.snap_cells_from_px > 0.0) {
    const double res = fig.map->resolution();
    const double cell_px = s * res;
    if (cell_px >= o.snap_cells_from_px) s = std::floor(cell_px) / res;
  }
  L.px_per_m = s;
  L.plot_w = v.width() * s;
  L.plot_h = v.height() * s;

  // 3. Place the plot (centred with its margins), then the legend and colour bar.
  const double group_w = left + L.plot_w + right;
  L.plot_x = std::round(std::max(0.0, 0.5 * (o.width_px - group_w)) + left);
  const double group_h = top + L.plot_h + bottom;
  L.plot_y = std::round(std::max(0.0, 0.5 * (o.height_px - group_h)) + top);
  if (!fig.title.empty()) L.title_baseline = L.plot_y - top + kPad + 1.25 * title_px;

  double col_y = L.plot_y;
  const double col_x = L.plot_x + L.plot_w + kPad;
  if (lw > 0.0) {
    L.legend_w = lw;
    L.legend_h = lh;
    const double inset = 6.0;
    switch (o.legend) {
      case LegendPlacement::outside_right:
        L.legend_x = col_x;
        L.legend_y = L.plot_y;
        col_y += lh + 2.5 * o.font_px;
        break;
      case LegendPlacement::inside_top_right:
        L.legend_x = L.plot_x + L.plot_w - inset - lw;
        L.legend_y = L.plot_y + inset;
        break;
      case LegendPlacement::inside_top_left:
        L.legend_x = L.plot_x + inset;
        L.legend_y = L.plot_y + inset;
        break;
      case LegendPlacement::inside_bottom_right:
        L.legend_x = L.plot_x + L.plot_w - inset - lw;
        L.legend_y = L.plot_y + L.plot_h - inset - lh;
        break;
      case LegendPlacement::inside_bottom_left:
        L.legend_x = L.plot_x + inset;
        L.legend_y = L.plot_y + L.plot_h - inset - lh;
        break;
      case LegendPlacement::none:
        L.legend_w = L.legend_h = 0.0;
        break;
    }
  }
  if (scale_col > 0.0) {
    if (col_y == L.plot_y) col_y += 1.5 * o.font_px;  // room for the caption
    L.scale_x = col_x;
    L.scale_y = col_y;
    L.scale_w = kBarW;
    L.scale_h = std::max(0.0, std::min(0.6 * L.plot_h, L.plot_y + L.plot_h - col_y));
    if (L.scale_h < 2.0 * o.font_px) L.scale_w = L.scale_h = 0.0;  // no room: no bar
  }

  // 4. Crop the canvas to the drawn group (FigureOptions::fit_canvas): the plot with
  // its margins, the title, the legend and the colour bar keep their places
  // relative to each other, and the blank bands of the centring go.
  if (o.fit_canvas) {
    double x0 = L.plot_x - left, y0 = L.plot_y - top;
    double x1 = L.plot_x + L.plot_w + right, y1 = L.plot_y + L.plot_h + bottom;
    if (!fig.title.empty()) {
      select_font(cr.get(), 1.25 * o.font_px, true);
      const double half = 0.5 * text_width(cr.get(), fig.title) + kPad;
      // NB: draw_figure shifts a title that would start left of the canvas to the right:
      // the canvas then needs room for its whole width from the left edge.
      const double t0 = std::max(0.0, L.plot_x + 0.5 * L.plot_w - half);
      x0 = std::min(x0, t0);
      x1 = std::max(x1, t0 + 2.0 * half);
    }
    if (L.legend_w > 0.0) y1 = std::max(y1, L.legend_y + L.legend_h + kPad);
    if (L.scale_h > 0.0) y1 = std::max(y1, L.scale_y + L.scale_h + o.font_px + kPad);
    const double dx = std::max(0.0, std::floor(x0)), dy = std::max(0.0, std::floor(y0));
    L.width_px = std::clamp(static_cast<int>(std::ceil(x1 - dx)), kMinImagePx, o.width_px);
    L.height_px = std::clamp(static_cast<int>(std::ceil(y1 - dy)), kMinImagePx, o.height_px);
    L.plot_x -= dx;
    L.plot_y -= dy;
    L.legend_x -= dx;
    L.legend_y -= dy;
    L.scale_x -= dx;
    L.scale_y -= dy;
    if (!fig.title.empty()) L.title_baseline -= dy;
  }
  return L;
}

void draw_figure(cairo_t* cr, const Figure& fig, const FigureLayout& L) {
  using namespace detail;
  const auto& o = fig.opt;
  cairo_save(cr);
  cairo_set_operator(cr, CAIRO_OPERATOR_OVER);
  set_rgb(cr, o.background);
  cairo_paint(cr);

  // 1. The plot box, clipped: free cells, heat, obstacles, grid lines, layers.
  cairo_save(cr);
  cairo_new_path(cr);
  cairo_rectangle(cr, L.plot_x, L.plot_y, L.plot_w, L.plot_h);
  cairo_clip(cr);
  set_rgb(cr, o.free_color);
  cairo_paint(cr);
  const bool has_map = fig.map != nullptr && !fig.map->empty();
  if (has_map && fig.heat) draw_heat(cr, fig, L);
  if (has_map) draw_obstacles(cr, fig, L);
  if (has_map)
    for (const CellLayer& c : fig.cells) draw_cell_layer(cr, L, *fig.map, c);
  if (grid_lines_wanted(fig, L)) draw_grid_lines(cr, fig, L);
  for (const auto& t : fig.tracks) draw_polyline(cr, L, t);
  for (const auto& c : fig.circles) draw_circle(cr, L, c);
  for (const auto& p : fig.paths) draw_polyline(cr, L, p);
  for (const auto& s : fig.moving) draw_square(cr, L, s);
  for (const auto& a : fig.arrows) {
    draw_arrow_px(cr, L.to_pixel(a.tail), L.to_pixel(a.head), a.color, a.width_px, a.head_px);
  }
  for (const auto& m : fig.markers) {
    draw_marker_shape(cr, m.shape, L.to_pixel(m.at), m.size_px, m.color, m.outline, m.outline_px);
  }
  cairo_restore(cr);

  // 2. Axes, title, legend, colour bar (outside the clip).
  draw_axes(cr, fig, L);
  if (!fig.title.empty()) {
    select_font(cr, 1.25 * o.font_px, true);
    set_rgb(cr, colors::black);
    // NB: centred over the plot, but never past the image's edges (a long title over a
    // narrow plot with a wide legend: shifted right rather than cut).
    const double half = 0.5 * text_width(cr, fig.title) + kPad;
    const double cx = std::max(half, std::min(L.plot_x + 0.5 * L.plot_w, static_cast<double>(L.width_px) - half));
    draw_text(cr, fig.title, cx, L.title_baseline, 0.5);
  }
  draw_legend(cr, fig, L);
  draw_scale(cr, fig, L);
  cairo_restore(cr);
  check_drawing(cr, "figure");
}

std::vector<std::uint32_t> render_to_pixels(const Figure& fig, int& width, int& height) {
  return detail::drawing_pixels("figure", fig, &figure_layout, &draw_figure, width, height);
}

void render_figure(const Figure& fig, const std::string& path) {
  detail::drawing_file(path, "figure", fig, &figure_layout, &draw_figure);
}

}  // namespace chargenav
