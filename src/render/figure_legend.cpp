/// The legend of a figure (figure_parts.hpp): one entry per distinct label and
/// layer kind, sized from the text extents, drawn in a box with a sample of each
/// layer's style.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "cairo_kit.hpp"
#include "figure_parts.hpp"

namespace chargenav::detail {

namespace {

enum class EntryKind { line, marker, square, circle, arrow, cells, heat, obstacles };
struct Entry {
  EntryKind kind;
  std::size_t index;  // into the figure's vector of that kind (line: paths then tracks)
  bool track;         // line entries: from fig.tracks
  const std::string* label;
};

/// The heat layer's legend swatch: its top colour at its alpha over the free colour.
Rgb heat_swatch(const Figure& fig) {
  const HeatLayer& h = *fig.heat;
  const Rgb top = ramp_color(h.ramp, 1.0), f = fig.opt.free_color;
  const double a = h.alpha;
  return {a * top.r + (1.0 - a) * f.r, a * top.g + (1.0 - a) * f.g, a * top.b + (1.0 - a) * f.b};
}

std::vector<Entry> legend_entries(const Figure& fig) {
  std::vector<Entry> out;
  auto seen = [&](EntryKind k, const std::string& l, bool disc = false) {
    for (const auto& e : out) {
      if (e.kind == k && *e.label == l && (k != EntryKind::square || fig.moving[e.index].disc == disc)) return true;
    }
    return false;
  };
  // The map's layers first (what the background means), then the drawn layers.
  if (fig.map != nullptr && !fig.opt.obstacle_label.empty())
    out.push_back({EntryKind::obstacles, 0, false, &fig.opt.obstacle_label});
  for (std::size_t i = 0; i < fig.cells.size(); ++i) {
    const auto& l = fig.cells[i].label;
    if (!l.empty() && !fig.cells[i].cells.empty() && !seen(EntryKind::cells, l)) out.push_back({EntryKind::cells, i, false, &l});
  }
  if (fig.heat && !fig.heat->legend.empty()) out.push_back({EntryKind::heat, 0, false, &fig.heat->legend});
  for (std::size_t i = 0; i < fig.paths.size(); ++i) {
    if (!fig.paths[i].label.empty()) out.push_back({EntryKind::line, i, false, &fig.paths[i].label});
  }
  for (std::size_t i = 0; i < fig.tracks.size(); ++i) {
    const auto& l = fig.tracks[i].label;
    if (!l.empty() && !seen(EntryKind::line, l)) out.push_back({EntryKind::line, i, true, &l});
  }
  for (std::size_t i = 0; i < fig.moving.size(); ++i) {
    const auto& l = fig.moving[i].label;
    if (!l.empty() && !seen(EntryKind::square, l, fig.moving[i].disc)) out.push_back({EntryKind::square, i, false, &l});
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

/// A filled square swatch of the legend, outlined in `outline` when outline_px > 0.
void swatch(cairo_t* cr, Vec2 c, double side, Rgb fill, Rgb outline, double outline_px) {
  cairo_new_path(cr);
  cairo_rectangle(cr, c.x - 0.5 * side, c.y - 0.5 * side, side, side);
  set_rgb(cr, fill);
  if (outline_px > 0.0) {
    cairo_fill_preserve(cr);
    set_rgb(cr, outline);
    cairo_set_line_width(cr, outline_px);
    cairo_set_dash(cr, nullptr, 0, 0.0);
    cairo_stroke(cr);
  } else {
    cairo_fill(cr);
  }
}

double legend_row_h(const FigureOptions& o) { return 1.55 * o.font_px; }

}  // namespace

void legend_size(cairo_t* cr, const Figure& fig, double& w, double& h) {
  const auto entries = legend_entries(fig);
  w = h = 0.0;
  if (entries.empty() || fig.opt.legend == LegendPlacement::none) return;
  select_font(cr, fig.opt.font_px, false);
  double tw = 0.0;
  for (const auto& e : entries) tw = std::max(tw, text_width(cr, *e.label));
  w = legend_box_width(tw);
  h = kPad + static_cast<double>(entries.size()) * legend_row_h(fig.opt);
}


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
        if (!s.disc) {
          swatch(cr, sc, side, s.fill, s.outline, s.outline_px);
          break;
        }
        cairo_new_path(cr);
        cairo_arc(cr, sc.x, sc.y, 0.5 * side, 0.0, 2.0 * std::numbers::pi);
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
      case EntryKind::cells:
        swatch(cr, sc, 0.7 * row, fig.cells[e.index].color, colors::black, 0.0);
        break;
      case EntryKind::heat:
        swatch(cr, sc, 0.7 * row, heat_swatch(fig), colors::grid_grey, 1.0);
        break;
      case EntryKind::obstacles:
        swatch(cr, sc, 0.7 * row, o.obstacle_color, colors::black, 0.0);
        break;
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

}  // namespace chargenav::detail

namespace chargenav {

std::vector<LegendEntry> figure_legend(const Figure& fig) {
  std::vector<LegendEntry> out;
  if (fig.opt.legend == LegendPlacement::none) return out;
  using detail::EntryKind;
  for (const auto& e : detail::legend_entries(fig)) {
    LegendEntry r;
    r.label = *e.label;
    switch (e.kind) {
      case EntryKind::line: {
        const PathLayer& p = e.track ? fig.tracks[e.index] : fig.paths[e.index];
        r.kind = "line";
        r.color = p.color;
        break;
      }
      case EntryKind::marker: r.kind = "marker"; r.color = fig.markers[e.index].color; break;
      case EntryKind::square:
        r.kind = fig.moving[e.index].disc ? "disc" : "square";
        r.color = fig.moving[e.index].fill;
        break;
      case EntryKind::circle: r.kind = "circle"; r.color = fig.circles[e.index].color; break;
      case EntryKind::arrow: r.kind = "arrow"; r.color = fig.arrows[e.index].color; break;
      case EntryKind::cells: r.kind = "cells"; r.color = fig.cells[e.index].color; break;
      case EntryKind::heat: r.kind = "heat"; r.color = detail::heat_swatch(fig); break;
      case EntryKind::obstacles: r.kind = "obstacles"; r.color = fig.opt.obstacle_color; break;
    }
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace chargenav
