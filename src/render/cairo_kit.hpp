#pragma once
/// The Cairo kit of the render module: what the figure renderer (figure*.cpp) and
/// the chart renderer (chart.cpp) share. Internal: not installed, not part of the
/// API (namespace chargenav::detail).
///
/// - RAII holders for Cairo surfaces, contexts and patterns;
/// - the font, text measuring and anchored / rotated text;
/// - marker outlines (one geometry for figures, charts and their legends);
/// - tick steps (the one 1-2-5 `nice_step`) and the multiples of a step in a range;
/// - the canvas limits, ARGB32 rasters, and writing a drawing as PNG or SVG
///   atomically (core/atomic_file.hpp).
#include <cairo.h>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "chargenav/core/geometry.hpp"
#include "chargenav/render/figure.hpp"

namespace chargenav::detail {

// --- RAII ---
struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const noexcept { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const noexcept { cairo_destroy(c); }
};
struct PatternDeleter {
  void operator()(cairo_pattern_t* p) const noexcept { cairo_pattern_destroy(p); }
};
using SurfacePtr = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using ContextPtr = std::unique_ptr<cairo_t, ContextDeleter>;
using PatternPtr = std::unique_ptr<cairo_pattern_t, PatternDeleter>;

// --- shared measures (image pixels) ---
inline constexpr const char* kFontFamily = "sans";
inline constexpr double kPad = 8.0;       ///< generic spacing
inline constexpr double kTickLen = 5.0;   ///< tick mark length
inline constexpr double kSampleW = 34.0;  ///< legend sample width
inline constexpr int kMinImagePx = 32;
inline constexpr int kMaxImagePx = 16384;

/// `v` as "%g" (error messages).
std::string num(double v);

/// Throws InvalidInput("<what>: ...") when the image is outside [kMinImagePx,
/// kMaxImagePx] on a side or the font size outside [4, 200] px.
void check_canvas(const char* what, int width_px, int height_px, double font_px);

// --- colour and text ---
inline void set_rgb(cairo_t* cr, Rgb c) { cairo_set_source_rgb(cr, c.r, c.g, c.b); }
/// The kit's font (kFontFamily) at `px`, bold or normal.
void select_font(cairo_t* cr, double px, bool bold);
/// Advance width of `s` in the current font (0 for "").
double text_width(cairo_t* cr, const std::string& s);
/// Draws `s` with its baseline at y, anchored at x by `ax` (0 left, 0.5 centre, 1 right).
void draw_text(cairo_t* cr, const std::string& s, double x, double y, double ax);
/// Draws `s` turned a quarter anticlockwise (reading upwards), its baseline on the
/// vertical through x and centred at y: the captions of y axes.
void draw_vertical_text(cairo_t* cr, const std::string& s, double x, double y);
/// A context on a 1 x 1 surface (kept in `holder`) for measuring text before drawing.
ContextPtr scratch_context(SurfacePtr& holder);
/// Width of a legend box: pad, sample, pad, the widest label (`label_w`), pad.
inline double legend_box_width(double label_w) { return kPad + kSampleW + kPad + label_w + kPad; }

// --- markers ---
/// Appends the outline of a marker of overall size `size` centred at `c` to the
/// current path: circle and dot of diameter `size`, square of side 0.85 size,
/// an upward equilateral triangle of height `size` with its centroid at `c`, a
/// cross of two diagonals of half-length size / 2 (open strokes, to be stroked,
/// not filled). Styling (fill, outline) is the caller's.
void marker_path(cairo_t* cr, MarkerShape shape, Vec2 c, double size);

// --- ticks ---
/// The smallest step of the 1-2-5 series (..., 0.1, 0.2, 0.5, 1, 2, 5, 10, ...) that is
/// at least `min_step` (within a relative 1e-12, so a step equal to `min_step` up to
/// rounding is taken). NB: min_step must be positive and finite.
double nice_step(double min_step);
/// Decimals that show a multiple of `step` exactly: 0 for steps >= 1, else
/// ceil(-log10(step)) (0.5 -> 1, 0.25 -> 2).
int step_decimals(double step);
/// The multiples k * step in [lo, hi] (each end within 1e-9 steps), ascending, at
/// most `max_count` of them (the lowest).
std::vector<double> step_multiples(double lo, double hi, double step, std::size_t max_count);

// --- rasters and files ---
/// An ARGB32 image surface of width x height pixels on which `draw` has drawn
/// (flushed). Throws InvalidInput("<what>: cannot create a WxH image: ...").
SurfacePtr render_raster(const char* what, int width_px, int height_px, const std::function<void(cairo_t*)>& draw);
/// width * height pixels of an ARGB32 surface, row-major from the top row.
std::vector<std::uint32_t> surface_pixels(cairo_surface_t* surface, int width_px, int height_px);
/// The pixels of a drawing: render_raster() then surface_pixels().
std::vector<std::uint32_t> raster_pixels(const char* what, int width_px, int height_px,
                                         const std::function<void(cairo_t*)>& draw);
/// Throws InvalidInput("<what>: drawing failed: <Cairo's reason>") when `cr` is in an error state.
void check_drawing(cairo_t* cr, const char* what);
/// Writes a drawing of width x height pixels to `path` as PNG or SVG (by extension,
/// figure_format_for). Drawn in memory first, then written atomically (a temporary
/// file beside the target, renamed over it), so a failure leaves neither a partial
/// file nor the temporary; throws ParseError(path, 0, "cannot write <what>: ...").
void write_drawing(const std::string& path, const char* what, int width_px, int height_px,
                   const std::function<void(cairo_t*)>& draw);

/// The front doors of a drawable (Figure, Chart) with a layout function
/// (`make_layout`, which validates) and a drawing function draw(cr, item, layout).
/// Its pixels (setting width and height):
template <class Item, class Layout, class Draw>
std::vector<std::uint32_t> drawing_pixels(const char* what, const Item& item, Layout (*make_layout)(const Item&),
                                          Draw draw, int& width, int& height) {
  const Layout L = make_layout(item);
  width = L.width_px;
  height = L.height_px;
  return raster_pixels(what, width, height, [&](cairo_t* cr) { draw(cr, item, L); });
}
/// Its file: the extension is checked first, then the item (by its layout), then it is written.
template <class Item, class Layout, class Draw>
void drawing_file(const std::string& path, const char* what, const Item& item, Layout (*make_layout)(const Item&),
                  Draw draw) {
  (void)figure_format_for(path);
  const Layout L = make_layout(item);
  write_drawing(path, what, L.width_px, L.height_px, [&](cairo_t* cr) { draw(cr, item, L); });
}

}  // namespace chargenav::detail
