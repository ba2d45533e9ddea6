#pragma once
/// The pieces of the figure renderer (render/figure.hpp), one file per concern.
/// Internal: not installed (namespace chargenav::detail).
///
/// - figure.cpp: validation, the view, the layout, draw_figure and the outputs;
/// - figure_map.cpp: the map raster (heat layer, obstacles, grid lines), the colour
///   bar and content_view();
/// - figure_layers.cpp: paths, tracks, markers, squares, circles and arrows, the
///   colours, and the conveniences that build layers;
/// - figure_axes.cpp: ticks (paper cells or metres) and the axes;
/// - figure_legend.cpp: legend entries, their box and the legend.
/// The Cairo primitives they share with the charts are in cairo_kit.hpp.
#include <cairo.h>

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "chargenav/render/figure.hpp"

namespace chargenav::detail {

inline constexpr double kBarW = 16.0;  ///< colour bar width (px)

/// A crisp coordinate for a line of width w: centred on a pixel for odd widths.
inline double crisp(double v, double w) {
  const long iw = std::lround(w);
  return (iw % 2 == 1) ? std::floor(v) + 0.5 : std::round(v);
}

// --- figure_map.cpp ---
struct HeatRange {
  double lo = 0.0;
  double hi = 1.0;
};
/// The range the heat layer maps to the ramp (HeatLayer::lo/hi, NaN ends from the
/// finite values of free cells; hi > lo always).
HeatRange heat_range(const HeatLayer& h, const GridMap& m);
/// A colour-bar label: 3 significant digits, exponent form for very large or small values.
std::string scale_label(double v);
void draw_heat(cairo_t* cr, const Figure& fig, const FigureLayout& L);
void draw_obstacles(cairo_t* cr, const Figure& fig, const FigureLayout& L);
/// The cells of `layer` filled in its colour (whole cells, as the obstacles).
void draw_cell_layer(cairo_t* cr, const FigureLayout& L, const GridMap& m, const CellLayer& layer);
/// Grid lines are drawn on small maps (FigureOptions::grid_lines_max_cells) whose cells are >= 4 px.
bool grid_lines_wanted(const Figure& fig, const FigureLayout& L);
void draw_grid_lines(cairo_t* cr, const Figure& fig, const FigureLayout& L);
/// The colour bar of the heat layer (none when the layout has no room for it).
void draw_scale(cairo_t* cr, const Figure& fig, const FigureLayout& L);

// --- figure_layers.cpp ---
/// The dash pattern of a dashed layer of width `width_px`, or none.
void dash_for(cairo_t* cr, bool dashed, double width_px);
/// A marker (cairo_kit.hpp's outline) filled in `fill` with an `outline_px` outline
/// (none for dots); a cross is stroked in `fill`.
void draw_marker_shape(cairo_t* cr, MarkerShape shape, Vec2 c, double size, Rgb fill, Rgb outline,
                       double outline_px);
/// An arrow between two image points, its head `head_px` long (at most the arrow).
void draw_arrow_px(cairo_t* cr, Vec2 t, Vec2 h, Rgb color, double width_px, double head_px);
/// A path or track; a single point is a dot.
void draw_polyline(cairo_t* cr, const FigureLayout& L, const PathLayer& p);
void draw_circle(cairo_t* cr, const FigureLayout& L, const FigureCircle& c);
void draw_square(cairo_t* cr, const FigureLayout& L, const FigureSquare& s);

// --- figure_axes.cpp ---
/// Ticks in the paper's cell coordinates (AxisUnits::cells with a map).
bool use_cell_units(const Figure& fig) noexcept;
/// The widest tick label of an axis, estimated before the scale is known.
std::string widest_tick_label(const Figure& fig, bool y_axis, const WorldRect& v);
/// The frame of the plot box, the ticks and their labels, the axis captions.
void draw_axes(cairo_t* cr, const Figure& fig, const FigureLayout& L);

// --- figure_legend.cpp ---
/// Legend box size for the figure's labelled layers (0 x 0 when there are none).
void legend_size(cairo_t* cr, const Figure& fig, double& w, double& h);
void draw_legend(cairo_t* cr, const Figure& fig, const FigureLayout& L);

}  // namespace chargenav::detail
