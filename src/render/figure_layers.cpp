/// The layers of a figure (figure_parts.hpp): paths and tracks, markers, moving
/// squares, circles and arrows; the colours (distinct_color, ramp_color) and the
/// conveniences that build layers (figure.hpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "cairo_kit.hpp"
#include "figure_parts.hpp"

namespace chargenav {

namespace detail {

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
  marker_path(cr, shape, c, size);
  set_rgb(cr, fill);
  if (shape == MarkerShape::cross) {
    cairo_set_line_width(cr, std::max(1.5, size / 6.0));
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    cairo_stroke(cr);
    return;
  }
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

void draw_circle(cairo_t* cr, const FigureLayout& L, const FigureCircle& c) {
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

void draw_square(cairo_t* cr, const FigureLayout& L, const FigureSquare& s) {
  const double side = s.side_m * L.px_per_m;
  cairo_new_path(cr);
  if (s.disc) {
    const Vec2 c = L.to_pixel(s.center);
    cairo_arc(cr, c.x, c.y, 0.5 * side, 0.0, 2.0 * std::numbers::pi);
  } else {
    const Vec2 a = L.to_pixel({s.center.x - 0.5 * s.side_m, s.center.y + 0.5 * s.side_m});
    cairo_rectangle(cr, a.x, a.y, side, side);
  }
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

}  // namespace detail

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

std::vector<Vec2> cell_centers(const GridMap& map, const std::vector<Cell>& cells) {
  std::vector<Vec2> out;
  out.reserve(cells.size());
  for (Cell c : cells) out.push_back(map.cell_center(c));
  return out;
}

namespace {
Marker outlined_marker(Vec2 at, MarkerShape shape, double size_px, std::string label, Rgb color) {
  Marker m;
  m.at = at;
  m.shape = shape;
  m.color = color;
  m.size_px = size_px;
  m.label = std::move(label);
  return m;
}
}  // namespace

Marker start_marker(Vec2 at, std::string label, Rgb color) {
  return outlined_marker(at, MarkerShape::triangle, 16.0, std::move(label), color);
}

Marker goal_marker(Vec2 at, std::string label, Rgb color) {
  return outlined_marker(at, MarkerShape::circle, 14.0, std::move(label), color);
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
