/// Cairo renderer of chargenav::Figure (include/chargenav/render/figure.hpp).
///
/// One drawing routine (draw_figure) serves every output: an ARGB32 image surface
/// for PNG and for render_to_pixels(), an SVG surface for SVG. The layout (where the
/// plot box, legend and colour bar go, and the world -> pixel scale) is computed once
/// by figure_layout() from text extents measured with the same font.
#include "chargenav/render/figure.hpp"

#include <cairo-svg.h>
#include <cairo.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <system_error>
#include <utility>

#include "chargenav/core/atomic_file.hpp"
#include "chargenav/core/error.hpp"
#include "chargenav/core/format.hpp"

namespace chargenav {

namespace detail {
namespace {

constexpr const char* kFontFamily = "sans";
constexpr double kPad = 8.0;        // generic spacing (px)
constexpr double kTickLen = 5.0;    // tick mark length (px)
constexpr double kSampleW = 34.0;   // legend sample width (px)
constexpr double kBarW = 16.0;      // colour bar width (px)
constexpr int kMinImagePx = 32;
constexpr int kMaxImagePx = 16384;

// --- small RAII holders for Cairo objects ---
struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const noexcept { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const noexcept { cairo_destroy(c); }
};
using SurfacePtr = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using ContextPtr = std::unique_ptr<cairo_t, ContextDeleter>;

std::string num(double v) { return fmt_g(v); }  // the one number formatter: core/format.hpp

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

void set_rgb(cairo_t* cr, Rgb c) { cairo_set_source_rgb(cr, c.r, c.g, c.b); }

void select_font(cairo_t* cr, double px, bool bold) {
  cairo_select_font_face(cr, kFontFamily, CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, px);
}

double text_width(cairo_t* cr, const std::string& s) {
  if (s.empty()) return 0.0;
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  return e.x_advance;
}

/// Draws `s` with its baseline at y, anchored at x by `ax` (0 left, 0.5 centre, 1 right).
void draw_text(cairo_t* cr, const std::string& s, double x, double y, double ax) {
  if (s.empty()) return;
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  cairo_move_to(cr, x - ax * e.x_advance, y);
  cairo_show_text(cr, s.c_str());
}

// --- legend entries ---
enum class EntryKind { line, marker, square, circle, arrow };
struct LegendEntry {
  EntryKind kind;
  std::size_t index;  // into the figure's vector of that kind (line: paths then tracks)
  bool track;         // line entries: from fig.tracks
  const std::string* label;
};

std::vector<LegendEntry> legend_entries(const Figure& fig) {
  std::vector<LegendEntry> out;
  auto seen = [&](EntryKind k, const std::string& l) {
    for (const auto& e : out) {
      if (e.kind == k && *e.label == l) return true;
    }
    return false;
  };
  for (std::size_t i = 0; i < fig.paths.size(); ++i) {
    if (!fig.paths[i].label.empty()) out.push_back({EntryKind::line, i, false, &fig.paths[i].label});
  }
  for (std::size_t i = 0; i < fig.tracks.size(); ++i) {
    const auto& l = fig.tracks[i].label;
    if (!l.empty() && !seen(EntryKind::line, l)) out.push_back({EntryKind::line, i, true, &l});
  }
  for (std::size_t i = 0; i < fig.moving.size(); ++i) {
    const auto& l = fig.moving[i].label;
    if (!l.empty() && !seen(EntryKind::square, l)) out.push_back({EntryKind::square, i, false, &l});
  }
  for (std::size_t i = 0; i < fig.circles.size(); ++i) {
    const auto& l = fig.circles[i].label;
    if (!l.empty() && !seen(EntryKind::circle, l)) out.push_back({EntryKind::circle, i, false, &l});
  }
  for (std::size_t i = 0; i < fig.arrows.size(); ++i) {
    const auto& l = fig.arrows[i].label;
    if (!l.empty() && !seen(EntryKind::arrow, l)) out.push_back({EntryKind::arrow, i, false, &l});
  }
  for (std::size_t i = 0; i < fig.markers.size(); ++i) {
    const auto& l = fig.markers[i].label;
    if (!l.empty() && !seen(EntryKind::marker, l)) out.push_back({EntryKind::marker, i, false, &l});
  }
  return out;
}

// --- heat layer ---
struct HeatRange {
  double lo = 0.0;
  double hi = 1.0;
};

/// The heat value of in-bounds cell c (either layout, see HeatLayer::values).
double heat_value(const HeatLayer& h, const GridMap& m, Cell c) noexcept {
  if (h.values.size() == m.padded_size()) return h.values[static_cast<std::size_t>(m.index(c))];
  return h.values[static_cast<std::size_t>(c.y) * static_cast<std::size_t>(m.width()) +
                  static_cast<std::size_t>(c.x)];
}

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
  char buf[64];
  if (std::fabs(v) >= 1e5 || (std::fabs(v) < 1e-3 && v != 0.0)) {
    std::snprintf(buf, sizeof buf, "%.2e", v);
  } else {
    std::snprintf(buf, sizeof buf, "%.3g", v);
  }
  return buf;
}

// --- ticks ---
struct Tick {
  double world;  // position along the axis (world metres)
  std::string label;
};

/// 1, 2, 5, 10, 20, 50, ... : the smallest with step * spacing_px >= need_px.
double nice_step(double spacing_px_per_unit, double need_px, double base) {
  double step = base;
  for (int k = 0; k < 60; ++k) {
    for (double mult : {1.0, 2.0, 5.0}) {
      const double s = step * mult;
      if (s * spacing_px_per_unit >= need_px) return s;
    }
    step *= 10.0;
  }
  return step;
}

/// Ticks along one axis. `cells` = count of map cells along it (0 = metres mode),
/// origin/res = the map's along this axis, [v0, v1] the view's range.
std::vector<Tick> axis_ticks(bool cell_units, int cells, double origin, double res, double v0,
                             double v1, double px_per_m, double need_px) {
  std::vector<Tick> out;
  if (cell_units) {
    const double cell_px = res * px_per_m;
    const int step = static_cast<int>(nice_step(cell_px, need_px, 1.0));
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
  const double min_step = need_px / px_per_m;
  const double base = std::pow(10.0, std::floor(std::log10(min_step)));
  const double step = nice_step(px_per_m, need_px * (1.0 - 1e-12), base);
  const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  const double k0 = std::ceil(v0 / step - 1e-9);
  const double k1 = std::floor(v1 / step + 1e-9);
  if (k1 - k0 > 1000) return out;  // cannot happen with need_px > 0; guard anyway
  for (double k = k0; k <= k1; k += 1.0) {
    const double w = k * step;
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, std::fabs(w) < step * 1e-6 ? 0.0 : w);
    out.push_back({w, buf});
  }
  return out;
}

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
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, w);
    if (std::string(buf).size() > best.size()) best = buf;
  }
  return best;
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
  if (o.width_px < kMinImagePx || o.width_px > kMaxImagePx || o.height_px < kMinImagePx ||
      o.height_px > kMaxImagePx) {
    throw InvalidInput("figure: image size " + std::to_string(o.width_px) + "x" +
                       std::to_string(o.height_px) + " px is outside [" +
                       std::to_string(kMinImagePx) + ", " + std::to_string(kMaxImagePx) + "]");
  }
  if (!(std::isfinite(o.font_px) && o.font_px >= 4.0 && o.font_px <= 200.0)) {
    throw InvalidInput("figure: font_px must be in [4, 200], got " + num(o.font_px));
  }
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

ContextPtr scratch_context(SurfacePtr& holder) {
  holder.reset(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 1, 1));
  return ContextPtr(cairo_create(holder.get()));
}

// --- primitives shared by the plot and the legend ---
void dash_for(cairo_t* cr, bool dashed, double width_px) {
  if (dashed) {
    const std::array<double, 2> d{3.0 * width_px + 4.0, 2.0 * width_px + 3.0};
    cairo_set_dash(cr, d.data(), 2, 0.0);
  } else {
    cairo_set_dash(cr, nullptr, 0, 0.0);
  }
}

void draw_marker_shape(cairo_t* cr, MarkerShape shape, Vec2 c, double size, Rgb fill, Rgb outline,
                       double outline_px) {
  cairo_new_path(cr);
  cairo_set_dash(cr, nullptr, 0, 0.0);
  switch (shape) {
    case MarkerShape::triangle: {
      // Equilateral, pointing up, centroid at c, height = size.
      const double h = size;
      const double half = h / std::sqrt(3.0);
      cairo_move_to(cr, c.x, c.y - 2.0 * h / 3.0);
      cairo_line_to(cr, c.x + half, c.y + h / 3.0);
      cairo_line_to(cr, c.x - half, c.y + h / 3.0);
      cairo_close_path(cr);
      break;
    }
    case MarkerShape::circle:
    case MarkerShape::dot:
      cairo_arc(cr, c.x, c.y, 0.5 * size, 0.0, 2.0 * std::numbers::pi);
      cairo_close_path(cr);
      break;
    case MarkerShape::square: {
      const double s = 0.85 * size;
      cairo_rectangle(cr, c.x - 0.5 * s, c.y - 0.5 * s, s, s);
      break;
    }
    case MarkerShape::cross: {
      const double r = 0.5 * size;
      cairo_move_to(cr, c.x - r, c.y - r);
      cairo_line_to(cr, c.x + r, c.y + r);
      cairo_move_to(cr, c.x - r, c.y + r);
      cairo_line_to(cr, c.x + r, c.y - r);
      set_rgb(cr, fill);
      cairo_set_line_width(cr, std::max(1.5, size / 6.0));
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
      cairo_stroke(cr);
      return;
    }
  }
  set_rgb(cr, fill);
  const bool outlined = shape != MarkerShape::dot && outline_px > 0.0;
  if (outlined) {
    cairo_fill_preserve(cr);
    set_rgb(cr, outline);
    cairo_set_line_width(cr, outline_px);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_MITER);
    cairo_stroke(cr);
  } else {
    cairo_fill(cr);
  }
}

void draw_arrow_px(cairo_t* cr, Vec2 t, Vec2 h, Rgb color, double width_px, double head_px) {
  const Vec2 d = h - t;
  const double len = norm(d);
  if (!(len > 1e-9)) return;
  const Vec2 u = d / len;
  const Vec2 n{-u.y, u.x};
  const double hl = std::min(head_px, len);
  const Vec2 base = h - u * hl;
  set_rgb(cr, color);
  cairo_set_dash(cr, nullptr, 0, 0.0);
  if (len - hl > 1e-9) {
    cairo_new_path(cr);
    cairo_move_to(cr, t.x, t.y);
    cairo_line_to(cr, base.x + u.x * 0.5, base.y + u.y * 0.5);
    cairo_set_line_width(cr, width_px);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
    cairo_stroke(cr);
  }
  if (hl > 0.0) {
    const double hw = 0.45 * hl;
    cairo_new_path(cr);
    cairo_move_to(cr, h.x, h.y);
    cairo_line_to(cr, base.x + n.x * hw, base.y + n.y * hw);
    cairo_line_to(cr, base.x - n.x * hw, base.y - n.y * hw);
    cairo_close_path(cr);
    cairo_fill(cr);
  }
}

void draw_polyline(cairo_t* cr, const FigureLayout& L, const PathLayer& p) {
  if (p.points.empty()) return;
  set_rgb(cr, p.color);
  if (p.points.size() == 1) {
    const Vec2 c = L.to_pixel(p.points[0]);
    cairo_new_path(cr);
    cairo_arc(cr, c.x, c.y, std::max(1.5, p.width_px), 0.0, 2.0 * std::numbers::pi);
    cairo_fill(cr);
    return;
  }
  cairo_new_path(cr);
  for (std::size_t i = 0; i < p.points.size(); ++i) {
    const Vec2 q = L.to_pixel(p.points[i]);
    if (i == 0) cairo_move_to(cr, q.x, q.y); else cairo_line_to(cr, q.x, q.y);
  }
  cairo_set_line_width(cr, p.width_px);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, p.dashed ? CAIRO_LINE_CAP_BUTT : CAIRO_LINE_CAP_ROUND);
  dash_for(cr, p.dashed, p.width_px);
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0.0);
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

bool grid_lines_wanted(const Figure& fig, const FigureLayout& L) {
  if (fig.map == nullptr || fig.map->empty() || fig.opt.grid_line_px <= 0.0) return false;
  const int big = std::max(fig.map->width(), fig.map->height());
  return big <= fig.opt.grid_lines_max_cells && fig.map->resolution() * L.px_per_m >= 4.0;
}

/// A crisp coordinate for a line of width w: centred on a pixel for odd widths.
double crisp(double v, double w) {
  const long iw = std::lround(w);
  return (iw % 2 == 1) ? std::floor(v) + 0.5 : std::round(v);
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
      cairo_save(cr);
      cairo_translate(cr, xl - 1.0 - kTickLen - 0.25 * kPad - widest - 0.6 * o.font_px, L.plot_y + 0.5 * L.plot_h);
      cairo_rotate(cr, -0.5 * std::numbers::pi);
      draw_text(cr, o.y_label, 0.0, 0.0, 0.5);
      cairo_restore(cr);
    }
  }
}

double legend_row_h(const FigureOptions& o) { return 1.55 * o.font_px; }

void draw_legend(cairo_t* cr, const Figure& fig, const FigureLayout& L) {
  if (L.legend_w <= 0.0) return;
  const auto entries = legend_entries(fig);
  const auto& o = fig.opt;
  cairo_new_path(cr);
  cairo_rectangle(cr, std::floor(L.legend_x) + 0.5, std::floor(L.legend_y) + 0.5, std::round(L.legend_w),
                  std::round(L.legend_h));
  set_rgb(cr, colors::white);
  cairo_fill_preserve(cr);
  set_rgb(cr, colors::black);
  cairo_set_line_width(cr, 1.0);
  cairo_set_dash(cr, nullptr, 0, 0.0);
  cairo_stroke(cr);
  const double row = legend_row_h(o);
  select_font(cr, o.font_px, false);
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const auto& e = entries[k];
    const double cy = L.legend_y + 0.5 * kPad + (static_cast<double>(k) + 0.5) * row;
    const double sx0 = L.legend_x + kPad;
    const double sx1 = sx0 + kSampleW;
    const Vec2 sc{0.5 * (sx0 + sx1), cy};
    switch (e.kind) {
      case EntryKind::line: {
        const PathLayer& p = e.track ? fig.tracks[e.index] : fig.paths[e.index];
        const double w = std::clamp(p.width_px, 1.5, 0.4 * row);
        cairo_new_path(cr);
        cairo_move_to(cr, sx0, cy);
        cairo_line_to(cr, sx1, cy);
        set_rgb(cr, p.color);
        cairo_set_line_width(cr, w);
        cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
        dash_for(cr, p.dashed, std::min(w, 2.0));
        cairo_stroke(cr);
        cairo_set_dash(cr, nullptr, 0, 0.0);
        break;
      }
      case EntryKind::marker: {
        const Marker& m = fig.markers[e.index];
        draw_marker_shape(cr, m.shape, sc, std::min(m.size_px, 0.85 * row), m.color, m.outline,
                          m.outline_px);
        break;
      }
      case EntryKind::square: {
        const FigureSquare& s = fig.moving[e.index];
        const double side = 0.7 * row;
        cairo_new_path(cr);
        cairo_rectangle(cr, sc.x - 0.5 * side, sc.y - 0.5 * side, side, side);
        set_rgb(cr, s.fill);
        if (s.outline_px > 0.0) {
          cairo_fill_preserve(cr);
          set_rgb(cr, s.outline);
          cairo_set_line_width(cr, s.outline_px);
          cairo_stroke(cr);
        } else {
          cairo_fill(cr);
        }
        break;
      }
      case EntryKind::circle: {
        const FigureCircle& c = fig.circles[e.index];
        cairo_new_path(cr);
        cairo_arc(cr, sc.x, sc.y, 0.35 * row, 0.0, 2.0 * std::numbers::pi);
        if (c.fill_alpha > 0.0) {
          cairo_set_source_rgba(cr, c.color.r, c.color.g, c.color.b, c.fill_alpha);
          cairo_fill_preserve(cr);
        }
        set_rgb(cr, c.color);
        cairo_set_line_width(cr, std::max(1.0, c.width_px));
        cairo_stroke(cr);
        break;
      }
      case EntryKind::arrow: {
        const FigureArrow& a = fig.arrows[e.index];
        draw_arrow_px(cr, {sx0, cy}, {sx1, cy}, a.color, std::min(a.width_px, 0.3 * row),
                      std::min(a.head_px, 0.6 * row));
        break;
      }
    }
    set_rgb(cr, colors::black);
    draw_text(cr, *e.label, sx1 + kPad, cy + 0.36 * o.font_px, 0.0);
  }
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
  cairo_pattern_t* g = cairo_pattern_create_linear(0.0, y + bh, 0.0, y);
  constexpr int kStops = 24;
  for (int k = 0; k <= kStops; ++k) {
    const double t = static_cast<double>(k) / kStops;
    const Rgb c = ramp_color(h.ramp, t);
    cairo_pattern_add_color_stop_rgb(g, t, c.r, c.g, c.b);
  }
  cairo_new_path(cr);
  cairo_rectangle(cr, x, y, kBarW, bh);
  cairo_set_source(cr, g);
  cairo_fill(cr);
  cairo_pattern_destroy(g);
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

/// Legend box size for the entries (0 x 0 when there are none).
void legend_size(cairo_t* cr, const Figure& fig, double& w, double& h) {
  const auto entries = legend_entries(fig);
  w = h = 0.0;
  if (entries.empty() || fig.opt.legend == LegendPlacement::none) return;
  select_font(cr, fig.opt.font_px, false);
  double tw = 0.0;
  for (const auto& e : entries) tw = std::max(tw, text_width(cr, *e.label));
  w = kPad + kSampleW + kPad + tw + kPad;
  h = kPad + static_cast<double>(entries.size()) * legend_row_h(fig.opt);
}

}  // namespace
}  // namespace detail

// ---------------------------------------------------------------------------

Rgb distinct_color(std::size_t i) noexcept {
  static constexpr std::array<Rgb, 8> base{colors::blue,   colors::orange, colors::yellow,
                                           colors::purple, colors::green,  colors::cyan,
                                           colors::crimson, colors::red};
  const Rgb c = base[i % base.size()];
  const double f = (i / base.size()) % 2 == 1 ? 0.6 : 1.0;  // darker on the second lap
  return {c.r * f, c.g * f, c.b * f};
}

Rgb ramp_color(ColorRamp ramp, double t) noexcept {
  struct Stop {
    double t;
    Rgb c;
  };
  static constexpr std::array<Stop, 9> viridis{{{0.000, {0.267, 0.005, 0.329}},
                                                {0.125, {0.283, 0.141, 0.458}},
                                                {0.250, {0.254, 0.265, 0.530}},
                                                {0.375, {0.207, 0.372, 0.553}},
                                                {0.500, {0.164, 0.471, 0.558}},
                                                {0.625, {0.128, 0.567, 0.551}},
                                                {0.750, {0.135, 0.659, 0.518}},
                                                {0.875, {0.478, 0.821, 0.318}},
                                                {1.000, {0.993, 0.906, 0.144}}}};
  static constexpr std::array<Stop, 8> parula{{{0.000, {0.2422, 0.1504, 0.6603}},
                                               {0.143, {0.2810, 0.3228, 0.9579}},
                                               {0.286, {0.1786, 0.5289, 0.9682}},
                                               {0.429, {0.0689, 0.6948, 0.8394}},
                                               {0.571, {0.2161, 0.7843, 0.5923}},
                                               {0.714, {0.6720, 0.7793, 0.2227}},
                                               {0.857, {0.9970, 0.7659, 0.2199}},
                                               {1.000, {0.9769, 0.9839, 0.0805}}}};
  static constexpr std::array<Stop, 2> greys{{{0.0, {0.92, 0.92, 0.92}}, {1.0, {0.25, 0.25, 0.25}}}};
  if (std::isnan(t)) t = 0.0;
  t = std::clamp(t, 0.0, 1.0);
  auto interp = [t](const auto& stops) {
    for (std::size_t k = 1; k < stops.size(); ++k) {
      if (t <= stops[k].t) {
        const auto& a = stops[k - 1];
        const auto& b = stops[k];
        const double u = (t - a.t) / (b.t - a.t);
        return Rgb{a.c.r + u * (b.c.r - a.c.r), a.c.g + u * (b.c.g - a.c.g),
                   a.c.b + u * (b.c.b - a.c.b)};
      }
    }
    return stops.back().c;
  };
  switch (ramp) {
    case ColorRamp::viridis: return interp(viridis);
    case ColorRamp::parula: return interp(parula);
    case ColorRamp::greys: return interp(greys);
  }
  return interp(viridis);
}

FigureArrow heading_arrow(Pose2 pose, double length_m, Rgb color) {
  FigureArrow a;
  a.tail = pose.position();
  a.head = {pose.x + length_m * std::cos(pose.theta), pose.y + length_m * std::sin(pose.theta)};
  a.color = color;
  return a;
}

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
  if (grid_lines_wanted(fig, L)) draw_grid_lines(cr, fig, L);
  for (const auto& t : fig.tracks) draw_polyline(cr, L, t);
  for (const auto& c : fig.circles) {
    const Vec2 p = L.to_pixel(c.center);
    cairo_new_path(cr);
    cairo_arc(cr, p.x, p.y, c.radius_m * L.px_per_m, 0.0, 2.0 * std::numbers::pi);
    if (c.fill_alpha > 0.0) {
      cairo_set_source_rgba(cr, c.color.r, c.color.g, c.color.b, c.fill_alpha);
      cairo_fill_preserve(cr);
    }
    if (c.width_px > 0.0) {
      set_rgb(cr, c.color);
      cairo_set_line_width(cr, c.width_px);
      cairo_set_dash(cr, nullptr, 0, 0.0);
      cairo_stroke(cr);
    }
    cairo_new_path(cr);
  }
  for (const auto& p : fig.paths) draw_polyline(cr, L, p);
  for (const auto& s : fig.moving) {
    const Vec2 a = L.to_pixel({s.center.x - 0.5 * s.side_m, s.center.y + 0.5 * s.side_m});
    const double side = s.side_m * L.px_per_m;
    cairo_new_path(cr);
    cairo_rectangle(cr, a.x, a.y, side, side);
    set_rgb(cr, s.fill);
    if (s.outline_px > 0.0) {
      cairo_fill_preserve(cr);
      set_rgb(cr, s.outline);
      cairo_set_line_width(cr, s.outline_px);
      cairo_set_dash(cr, nullptr, 0, 0.0);
      cairo_stroke(cr);
    } else {
      cairo_fill(cr);
    }
  }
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
    draw_text(cr, fig.title, L.plot_x + 0.5 * L.plot_w, L.title_baseline, 0.5);
  }
  draw_legend(cr, fig, L);
  draw_scale(cr, fig, L);
  cairo_restore(cr);
  if (cairo_status(cr) != CAIRO_STATUS_SUCCESS) {
    throw InvalidInput(std::string("figure: drawing failed: ") + cairo_status_to_string(cairo_status(cr)));
  }
}

namespace {

detail::SurfacePtr render_image(const Figure& fig, const FigureLayout& L) {
  detail::SurfacePtr surf(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, L.width_px, L.height_px));
  if (cairo_surface_status(surf.get()) != CAIRO_STATUS_SUCCESS) {
    throw InvalidInput(std::string("figure: cannot create a ") + std::to_string(L.width_px) + "x" +
                       std::to_string(L.height_px) + " image: " +
                       cairo_status_to_string(cairo_surface_status(surf.get())));
  }
  detail::ContextPtr cr(cairo_create(surf.get()));
  draw_figure(cr.get(), fig, L);
  cairo_surface_flush(surf.get());
  return surf;
}

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return ext;
}


}  // namespace

std::vector<std::uint32_t> render_to_pixels(const Figure& fig, int& width, int& height) {
  const FigureLayout L = figure_layout(fig);
  auto surf = render_image(fig, L);
  width = L.width_px;
  height = L.height_px;
  const unsigned char* data = cairo_image_surface_get_data(surf.get());
  const int stride = cairo_image_surface_get_stride(surf.get());
  std::vector<std::uint32_t> out(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  for (int y = 0; y < height; ++y) {
    const auto* row = reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    std::copy(row, row + width, out.begin() + static_cast<std::ptrdiff_t>(y) * width);
  }
  return out;
}

FigureFormat figure_format_for(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext == ".png") return FigureFormat::png;
  if (ext == ".svg") return FigureFormat::svg;
  throw InvalidInput("figure file '" + path + "': unsupported extension '" + ext +
                     "' (expected .png or .svg)");
}

void detail::write_drawing(const std::string& path, const char* what, int width_px, int height_px,
                           const std::function<void(cairo_t*)>& draw) {
  namespace fs = std::filesystem;
  const FigureFormat format = figure_format_for(path);
  const std::string prefix = std::string("cannot write ") + what + ": ";

  // 1. The drawing, in memory (a failure here touches no file).
  std::string bytes;
  const auto sink = [](void* closure, const unsigned char* data, unsigned int length) -> cairo_status_t {
    static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
    return CAIRO_STATUS_SUCCESS;
  };
  if (format == FigureFormat::png) {
    detail::SurfacePtr surf(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width_px, height_px));
    if (cairo_surface_status(surf.get()) != CAIRO_STATUS_SUCCESS) {
      throw InvalidInput(std::string(what) + ": cannot create a " + std::to_string(width_px) + "x" +
                         std::to_string(height_px) + " image: " +
                         cairo_status_to_string(cairo_surface_status(surf.get())));
    }
    {
      detail::ContextPtr cr(cairo_create(surf.get()));
      draw(cr.get());
    }
    cairo_surface_flush(surf.get());
    const cairo_status_t st = cairo_surface_write_to_png_stream(surf.get(), sink, &bytes);
    if (st != CAIRO_STATUS_SUCCESS) throw ParseError(path, 0, prefix + cairo_status_to_string(st));
  } else {
    detail::SurfacePtr surf(cairo_svg_surface_create_for_stream(sink, &bytes, width_px, height_px));
    if (cairo_surface_status(surf.get()) != CAIRO_STATUS_SUCCESS) {
      throw ParseError(path, 0, prefix + cairo_status_to_string(cairo_surface_status(surf.get())));
    }
    cairo_svg_surface_set_document_unit(surf.get(), CAIRO_SVG_UNIT_PX);
    {
      detail::ContextPtr cr(cairo_create(surf.get()));
      draw(cr.get());
    }
    cairo_surface_finish(surf.get());
    if (cairo_surface_status(surf.get()) != CAIRO_STATUS_SUCCESS) {
      throw ParseError(path, 0, prefix + cairo_status_to_string(cairo_surface_status(surf.get())));
    }
  }
  // 2. All or nothing on disk (core/atomic_file.hpp).
  write_file_atomic(path, bytes);
}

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

void render_figure(const Figure& fig, const std::string& path) {
  (void)figure_format_for(path);              // an unsupported extension fails first
  const FigureLayout L = figure_layout(fig);  // validates before touching the disk
  detail::write_drawing(path, "figure", L.width_px, L.height_px,
                        [&](cairo_t* cr) { draw_figure(cr, fig, L); });
}

std::vector<Vec2> cell_centers(const GridMap& map, const std::vector<Cell>& cells) {
  std::vector<Vec2> out;
  out.reserve(cells.size());
  for (Cell c : cells) out.push_back(map.cell_center(c));
  return out;
}

Marker start_marker(Vec2 at, std::string label, Rgb color) {
  Marker m;
  m.at = at;
  m.shape = MarkerShape::triangle;
  m.color = color;
  m.size_px = 16.0;
  m.label = std::move(label);
  return m;
}

Marker goal_marker(Vec2 at, std::string label, Rgb color) {
  Marker m;
  m.at = at;
  m.shape = MarkerShape::circle;
  m.color = color;
  m.size_px = 14.0;
  m.label = std::move(label);
  return m;
}

std::vector<Marker> dot_markers(const std::vector<Vec2>& points, Rgb color, double size_px,
                                std::string label) {
  std::vector<Marker> out;
  out.reserve(points.size());
  for (Vec2 p : points) {
    Marker m;
    m.at = p;
    m.shape = MarkerShape::dot;
    m.color = color;
    m.size_px = size_px;
    m.outline_px = 0.0;
    m.label = label;  // equal labels share one legend entry
    out.push_back(std::move(m));
  }
  return out;
}

}  // namespace chargenav
