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

}  // namespace chargenav::detail
