/// The map raster of a figure (figure_parts.hpp): the heat layer, the obstacles
/// (vector runs or one nearest-neighbour image), the grid lines, the colour bar, and
/// content_view() (the part of a map worth drawing).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "chargenav/core/format.hpp"
#include "cairo_kit.hpp"
#include "chargenav/core/error.hpp"
#include "figure_parts.hpp"

namespace chargenav {

namespace detail {
namespace {

/// The heat value of in-bounds cell c (either layout, see HeatLayer::values).
double heat_value(const HeatLayer& h, const GridMap& m, Cell c) noexcept {
  if (h.values.size() == m.padded_size()) return h.values[static_cast<std::size_t>(m.index(c))];
  return h.values[static_cast<std::size_t>(c.y) * static_cast<std::size_t>(m.width()) +
                  static_cast<std::size_t>(c.x)];
}

/// The map cells in the view: [i0, i1] x [j0, j1] (inclusive); false if none.
bool cells_in_view(const GridMap& m, const WorldRect& v, int& i0, int& i1, int& j0, int& j1) {
  const double r = m.resolution();
  const Vec2 o = m.origin();
  i0 = std::max(0, static_cast<int>(std::floor((v.x0 - o.x) / r)));
  j0 = std::max(0, static_cast<int>(std::floor((v.y0 - o.y) / r)));
  i1 = std::min(m.width() - 1, static_cast<int>(std::ceil((v.x1 - o.x) / r)) - 1);
  j1 = std::min(m.height() - 1, static_cast<int>(std::ceil((v.y1 - o.y) / r)) - 1);
  return i0 <= i1 && j0 <= j1;
}

/// Paints an (i1-i0+1) x (j1-j0+1) premultiplied ARGB32 cell image over the cells,
/// one image pixel per cell, scaled with nearest-neighbour filtering.
template <class CellColor>
void paint_cell_raster(cairo_t* cr, const FigureLayout& L, const GridMap& m, int i0, int i1, int j0,
                       int j1, CellColor&& argb_of) {
  const int nw = i1 - i0 + 1;
  const int nh = j1 - j0 + 1;
  SurfacePtr img(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, nw, nh));
  if (cairo_surface_status(img.get()) != CAIRO_STATUS_SUCCESS) {
    throw InvalidInput(std::string("figure: cannot allocate a cell image: ") +
                       cairo_status_to_string(cairo_surface_status(img.get())));
  }
  cairo_surface_flush(img.get());
  unsigned char* data = cairo_image_surface_get_data(img.get());
  const int stride = cairo_image_surface_get_stride(img.get());
  for (int r = 0; r < nh; ++r) {
    // NB: image row 0 is the top, i.e. the highest map row in view.
    const int y = j1 - r;
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(r) * stride);
    for (int c = 0; c < nw; ++c) row[c] = argb_of(Cell{i0 + c, y});
  }
  cairo_surface_mark_dirty(img.get());
  const double res = m.resolution();
  const Vec2 tl = L.to_pixel({m.origin().x + i0 * res, m.origin().y + (j1 + 1) * res});
  const double cell_px = res * L.px_per_m;
  cairo_save(cr);
  cairo_translate(cr, tl.x, tl.y);
  cairo_scale(cr, cell_px, cell_px);
  cairo_set_source_surface(cr, img.get(), 0.0, 0.0);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
  cairo_new_path(cr);
  cairo_rectangle(cr, 0.0, 0.0, nw, nh);
  cairo_fill(cr);
  cairo_restore(cr);
}

std::uint32_t premultiplied(Rgb c, double alpha) noexcept {
  auto ch = [](double v) {
    return static_cast<std::uint32_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0));
  };
  const double a = std::clamp(alpha, 0.0, 1.0);
  return (ch(a) << 24) | (ch(c.r * a) << 16) | (ch(c.g * a) << 8) | ch(c.b * a);
}

}  // namespace

HeatRange heat_range(const HeatLayer& h, const GridMap& m) {
  HeatRange r;
  double lo = h.lo;
  double hi = h.hi;
  if (std::isnan(lo) || std::isnan(hi)) {
    double mn = std::numeric_limits<double>::infinity();
    double mx = -mn;
    for (int y = 0; y < m.height(); ++y) {
      for (int x = 0; x < m.width(); ++x) {
        const Cell c{x, y};
        if (m.blocked(c)) continue;
        const double v = heat_value(h, m, c);
        if (!std::isfinite(v)) continue;
        mn = std::min(mn, v);
        mx = std::max(mx, v);
      }
    }
    if (!(mn <= mx)) {
      mn = 0.0;
      mx = 1.0;
    }
    if (std::isnan(lo)) lo = mn;
    if (std::isnan(hi)) hi = mx;
  }
  if (!(hi > lo)) hi = lo + 1.0;
  r.lo = lo;
  r.hi = hi;
  return r;
}

std::string scale_label(double v) {
  if (std::fabs(v) >= 1e5 || (std::fabs(v) < 1e-3 && v != 0.0)) return format_number(v, Notation::scientific, 2);
  return fmt_g(v, 3);
}

void draw_heat(cairo_t* cr, const Figure& fig, const FigureLayout& L) {
  const GridMap& m = *fig.map;
  const HeatLayer& h = *fig.heat;
  int i0, i1, j0, j1;
  if (!cells_in_view(m, L.view, i0, i1, j0, j1)) return;
  const HeatRange range = heat_range(h, m);
  const double inv = 1.0 / (range.hi - range.lo);
  paint_cell_raster(cr, L, m, i0, i1, j0, j1, [&](Cell c) -> std::uint32_t {
    if (m.blocked(c)) return 0u;
    const double v = heat_value(h, m, c);
    if (std::isnan(v)) return 0u;
    return premultiplied(ramp_color(h.ramp, (v - range.lo) * inv), h.alpha);
  });
}

void draw_obstacles(cairo_t* cr, const Figure& fig, const FigureLayout& L) {
  const GridMap& m = *fig.map;
  int i0, i1, j0, j1;
  if (!cells_in_view(m, L.view, i0, i1, j0, j1)) return;
  const std::size_t n = static_cast<std::size_t>(i1 - i0 + 1) * static_cast<std::size_t>(j1 - j0 + 1);
  if (n > fig.opt.vector_cells_max) {
    const std::uint32_t ob = premultiplied(fig.opt.obstacle_color, 1.0);
    paint_cell_raster(cr, L, m, i0, i1, j0, j1,
                      [&](Cell c) -> std::uint32_t { return m.blocked(c) ? ob : 0u; });
    return;
  }
  // Vector: one rectangle per horizontal run of obstacle cells, all in one path
  // filled once (nonzero winding), so adjacent runs show no seams.
  const double res = m.resolution();
  const Vec2 o = m.origin();
  cairo_new_path(cr);
  for (int y = j0; y <= j1; ++y) {
    int x = i0;
    while (x <= i1) {
      if (!m.blocked(Cell{x, y})) {
        ++x;
        continue;
      }
      const int start = x;
      while (x <= i1 && m.blocked(Cell{x, y})) ++x;
      const Vec2 a = L.to_pixel({o.x + start * res, o.y + (y + 1) * res});
      const Vec2 b = L.to_pixel({o.x + x * res, o.y + y * res});
      cairo_rectangle(cr, a.x, a.y, b.x - a.x, b.y - a.y);
    }
  }
  set_rgb(cr, fig.opt.obstacle_color);
  cairo_set_fill_rule(cr, CAIRO_FILL_RULE_WINDING);
  cairo_fill(cr);
}

void draw_cell_layer(cairo_t* cr, const FigureLayout& L, const GridMap& m, const CellLayer& layer) {
  if (layer.cells.empty()) return;
  const double res = m.resolution();
  const Vec2 o = m.origin();
  cairo_new_path(cr);
  for (const Cell c : layer.cells) {
    const Vec2 a = L.to_pixel({o.x + c.x * res, o.y + (c.y + 1) * res});
    const Vec2 b = L.to_pixel({o.x + (c.x + 1) * res, o.y + c.y * res});
    cairo_rectangle(cr, a.x, a.y, b.x - a.x, b.y - a.y);
  }
  set_rgb(cr, layer.color);
  cairo_set_fill_rule(cr, CAIRO_FILL_RULE_WINDING);
  cairo_fill(cr);
}

bool grid_lines_wanted(const Figure& fig, const FigureLayout& L) {
  if (fig.map == nullptr || fig.map->empty() || fig.opt.grid_line_px <= 0.0) return false;
  const int big = std::max(fig.map->width(), fig.map->height());
  return big <= fig.opt.grid_lines_max_cells && fig.map->resolution() * L.px_per_m >= 4.0;
}

void draw_grid_lines(cairo_t* cr, const Figure& fig, const FigureLayout& L) {
  const GridMap& m = *fig.map;
  const double res = m.resolution();
  const Vec2 o = m.origin();
  const double w = fig.opt.grid_line_px;
  cairo_new_path(cr);
  for (int i = 0; i <= m.width(); ++i) {
    const double wx = o.x + i * res;
    if (wx < L.view.x0 - 1e-9 || wx > L.view.x1 + 1e-9) continue;
    const double px = crisp(L.to_pixel({wx, 0.0}).x, w);
    cairo_move_to(cr, px, L.plot_y);
    cairo_line_to(cr, px, L.plot_y + L.plot_h);
  }
  for (int j = 0; j <= m.height(); ++j) {
    const double wy = o.y + j * res;
    if (wy < L.view.y0 - 1e-9 || wy > L.view.y1 + 1e-9) continue;
    const double py = crisp(L.to_pixel({0.0, wy}).y, w);
    cairo_move_to(cr, L.plot_x, py);
    cairo_line_to(cr, L.plot_x + L.plot_w, py);
  }
  set_rgb(cr, fig.opt.grid_line_color);
  cairo_set_line_width(cr, w);
  cairo_set_dash(cr, nullptr, 0, 0.0);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  cairo_stroke(cr);
}

void draw_scale(cairo_t* cr, const Figure& fig, const FigureLayout& L) {
  if (L.scale_w <= 0.0 || !fig.heat) return;
  const HeatLayer& h = *fig.heat;
  const HeatRange range = heat_range(h, *fig.map);
  const auto& o = fig.opt;
  const double x = std::round(L.scale_x);
  const double y = std::round(L.scale_y);
  const double bh = std::round(L.scale_h);
  // Gradient, ramp 1 at the top.
  const PatternPtr g(cairo_pattern_create_linear(0.0, y + bh, 0.0, y));
  constexpr int kStops = 24;
  for (int k = 0; k <= kStops; ++k) {
    const double t = static_cast<double>(k) / kStops;
    const Rgb c = ramp_color(h.ramp, t);
    cairo_pattern_add_color_stop_rgb(g.get(), t, c.r, c.g, c.b);
  }
  cairo_new_path(cr);
  cairo_rectangle(cr, x, y, kBarW, bh);
  cairo_set_source(cr, g.get());
  cairo_fill(cr);
  cairo_new_path(cr);
  cairo_rectangle(cr, x + 0.5, y + 0.5, kBarW - 1.0, bh - 1.0);
  set_rgb(cr, colors::black);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
  select_font(cr, o.font_px, false);
  draw_text(cr, scale_label(range.hi), x + kBarW + 0.5 * kPad, y + 0.72 * o.font_px, 0.0);
  draw_text(cr, scale_label(range.lo), x + kBarW + 0.5 * kPad, y + bh, 0.0);
  draw_text(cr, h.label, x, y - 0.5 * o.font_px, 0.0);
}

}  // namespace detail

std::optional<WorldRect> content_view(const GridMap& map, const std::vector<Vec2>& points) {
  if (map.empty()) return std::nullopt;
  int x0 = map.width(), y0 = map.height(), x1 = -1, y1 = -1;
  for (int y = 0; y < map.height(); ++y)
    for (int x = 0; x < map.width(); ++x)
      if (map.is_free({x, y})) {
        x0 = std::min(x0, x);
        x1 = std::max(x1, x);
        y0 = std::min(y0, y);
        y1 = std::max(y1, y);
      }
  if (x1 < 0) return std::nullopt;
  const double res = map.resolution();
  WorldRect r{map.origin().x + x0 * res, map.origin().y + y0 * res, map.origin().x + (x1 + 1) * res,
              map.origin().y + (y1 + 1) * res};
  for (const Vec2& p : points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
    r.x0 = std::min(r.x0, p.x);
    r.x1 = std::max(r.x1, p.x);
    r.y0 = std::min(r.y0, p.y);
    r.y1 = std::max(r.y1, p.y);
  }
  const double mw = map.width() * res, mh = map.height() * res;
  const double margin = std::max(0.05 * std::max(r.width(), r.height()), 2.0 * res);
  r.x0 = std::max(map.origin().x, r.x0 - margin);
  r.y0 = std::max(map.origin().y, r.y0 - margin);
  r.x1 = std::min(map.origin().x + mw, r.x1 + margin);
  r.y1 = std::min(map.origin().y + mh, r.y1 + margin);
  if (r.width() * r.height() >= 0.6 * mw * mh) return std::nullopt;
  return r;
}

}  // namespace chargenav
