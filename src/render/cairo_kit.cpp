/// The render module's Cairo kit (cairo_kit.hpp).
#include "cairo_kit.hpp"

#include <cairo-svg.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>

#include "chargenav/core/atomic_file.hpp"
#include "chargenav/core/error.hpp"
#include "chargenav/core/format.hpp"

namespace chargenav {

namespace detail {

std::string num(double v) { return fmt_g(v); }  // the one number formatter: core/format.hpp

void check_canvas(const char* what, int width_px, int height_px, double font_px) {
  if (width_px < kMinImagePx || width_px > kMaxImagePx || height_px < kMinImagePx || height_px > kMaxImagePx) {
    throw InvalidInput(std::string(what) + ": image size " + std::to_string(width_px) + "x" +
                       std::to_string(height_px) + " px is outside [" + std::to_string(kMinImagePx) + ", " +
                       std::to_string(kMaxImagePx) + "]");
  }
  if (!(std::isfinite(font_px) && font_px >= 4.0 && font_px <= 200.0)) {
    throw InvalidInput(std::string(what) + ": font_px must be in [4, 200], got " + num(font_px));
  }
}

void select_font(cairo_t* cr, double px, bool bold) {
  cairo_select_font_face(cr, kFontFamily, CAIRO_FONT_SLANT_NORMAL, bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, px);
}

double text_width(cairo_t* cr, const std::string& s) {
  if (s.empty()) return 0.0;
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  return e.x_advance;
}

void draw_text(cairo_t* cr, const std::string& s, double x, double y, double ax) {
  if (s.empty()) return;
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  cairo_move_to(cr, x - ax * e.x_advance, y);
  cairo_show_text(cr, s.c_str());
}

void draw_vertical_text(cairo_t* cr, const std::string& s, double x, double y) {
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, -0.5 * std::numbers::pi);
  draw_text(cr, s, 0.0, 0.0, 0.5);
  cairo_restore(cr);
}

ContextPtr scratch_context(SurfacePtr& holder) {
  holder.reset(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 1, 1));
  return ContextPtr(cairo_create(holder.get()));
}

void marker_path(cairo_t* cr, MarkerShape shape, Vec2 c, double size) {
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
      cairo_new_sub_path(cr);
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
      break;
    }
  }
}

double nice_step(double min_step) {
  const double base = std::pow(10.0, std::floor(std::log10(min_step)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (base * m >= min_step * (1.0 - 1e-12)) return base * m;
  }
  return base * 10.0;
}

int step_decimals(double step) {
  return step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
}

std::vector<double> step_multiples(double lo, double hi, double step, std::size_t max_count) {
  std::vector<double> out;
  const double k0 = std::ceil(lo / step - 1e-9);
  const double k1 = std::floor(hi / step + 1e-9);
  for (double k = k0; k <= k1 && out.size() < max_count; k += 1.0) out.push_back(k * step);
  return out;
}

SurfacePtr render_raster(const char* what, int width_px, int height_px, const std::function<void(cairo_t*)>& draw) {
  SurfacePtr surf(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width_px, height_px));
  if (cairo_surface_status(surf.get()) != CAIRO_STATUS_SUCCESS) {
    throw InvalidInput(std::string(what) + ": cannot create a " + std::to_string(width_px) + "x" +
                       std::to_string(height_px) + " image: " + cairo_status_to_string(cairo_surface_status(surf.get())));
  }
  {
    ContextPtr cr(cairo_create(surf.get()));
    draw(cr.get());
  }
  cairo_surface_flush(surf.get());
  return surf;
}

std::vector<std::uint32_t> surface_pixels(cairo_surface_t* surface, int width_px, int height_px) {
  const unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  std::vector<std::uint32_t> out(static_cast<std::size_t>(width_px) * static_cast<std::size_t>(height_px));
  for (int y = 0; y < height_px; ++y) {
    const auto* row = reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    std::copy(row, row + width_px, out.begin() + static_cast<std::ptrdiff_t>(y) * width_px);
  }
  return out;
}

std::vector<std::uint32_t> raster_pixels(const char* what, int width_px, int height_px,
                                         const std::function<void(cairo_t*)>& draw) {
  const SurfacePtr surf = render_raster(what, width_px, height_px, draw);
  return surface_pixels(surf.get(), width_px, height_px);
}

void check_drawing(cairo_t* cr, const char* what) {
  if (cairo_status(cr) != CAIRO_STATUS_SUCCESS) {
    throw InvalidInput(std::string(what) + ": drawing failed: " + cairo_status_to_string(cairo_status(cr)));
  }
}

void write_drawing(const std::string& path, const char* what, int width_px, int height_px,
                   const std::function<void(cairo_t*)>& draw) {
  const FigureFormat format = figure_format_for(path);
  const std::string prefix = std::string("cannot write ") + what + ": ";

  // 1. The drawing, in memory (a failure here touches no file).
  std::string bytes;
  const auto sink = [](void* closure, const unsigned char* data, unsigned int length) -> cairo_status_t {
    static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
    return CAIRO_STATUS_SUCCESS;
  };
  if (format == FigureFormat::png) {
    const SurfacePtr surf = render_raster(what, width_px, height_px, draw);
    const cairo_status_t st = cairo_surface_write_to_png_stream(surf.get(), sink, &bytes);
    if (st != CAIRO_STATUS_SUCCESS) throw ParseError(path, 0, prefix + cairo_status_to_string(st));
  } else {
    SurfacePtr surf(cairo_svg_surface_create_for_stream(sink, &bytes, width_px, height_px));
    if (cairo_surface_status(surf.get()) != CAIRO_STATUS_SUCCESS) {
      throw ParseError(path, 0, prefix + cairo_status_to_string(cairo_surface_status(surf.get())));
    }
    cairo_svg_surface_set_document_unit(surf.get(), CAIRO_SVG_UNIT_PX);
    {
      ContextPtr cr(cairo_create(surf.get()));
      draw(cr.get());
    }
    cairo_surface_finish(surf.get());
    if (cairo_surface_status(surf.get()) != CAIRO_STATUS_SUCCESS) {
      throw ParseError(path, 0, prefix + cairo_status_to_string(cairo_surface_status(surf.get())));
    }
  }
  // 2. All or nothing on disk.
  write_file_atomic(path, bytes);
}

}  // namespace detail

FigureFormat figure_format_for(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (ext == ".png") return FigureFormat::png;
  if (ext == ".svg") return FigureFormat::svg;
  throw InvalidInput("figure file '" + path + "': unsupported extension '" + ext + "' (expected .png or .svg)");
}

}  // namespace chargenav
