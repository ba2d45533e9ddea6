#pragma once
/// Figures in the style of the paper's MATLAB grid plots, drawn with Cairo.
///
/// A `Figure` is a plain description: an optional occupancy grid (obstacles black,
/// free cells white, thin grey grid lines on small maps), an optional heat-map layer
/// under the obstacles (e.g. clearance or the obstacle influence Ob of SPEC Eq. 3),
/// paths (dashed = global plan, solid = driven path), markers (start triangle, goal
/// circle, key points as dots), moving obstacles (yellow squares) with their tracks,
/// circles (robot footprint) and arrows (heading), a title and a legend.
/// `render_figure()` writes it as PNG or SVG (by extension, atomically);
/// `render_to_pixels()` gives the ARGB32 raster for tests and viewers.
///
/// Conventions (docs/figures.md):
/// - Every coordinate in a Figure is in world metres, the frame of GridMap
///   (x right, y up, map row 0 at the *bottom*); the renderer flips y for the image.
/// - Sizes that are about legibility (line widths, marker sizes, fonts) are in
///   image pixels; sizes that are about the world (squares, circles) are in metres.
/// - Axis ticks are, by default, the paper's 1-based cell coordinates at cell
///   centres: paper cell (1,1) is GridMap cell (0,0), the bottom-left one.
///
/// NB: rendering never modifies the Figure or the map; a Figure only points at its
/// map, which must outlive the call.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "chargenav/core/geometry.hpp"
#include "chargenav/grid/grid_map.hpp"

/// Cairo's drawing context (from <cairo.h>), declared here so callers that draw
/// into their own surface need not see Cairo's headers through ours.
typedef struct _cairo cairo_t;

namespace chargenav {

/// A colour, each channel in [0, 1].
struct Rgb {
  double r = 0.0;
  double g = 0.0;
  double b = 0.0;
  constexpr bool operator==(const Rgb&) const noexcept = default;
};

/// Named colours. The defaults follow the paper's figures: traditional A* yellow,
/// improved A* purple (Sec. 4, Fig. 4-6), moving obstacles yellow squares (Fig. 9).
/// Yellow and purple are MATLAB's default-colour-order shades, which read well on white.
namespace colors {
inline constexpr Rgb black{0.0, 0.0, 0.0};
inline constexpr Rgb white{1.0, 1.0, 1.0};
inline constexpr Rgb grid_grey{0.70, 0.70, 0.70};
inline constexpr Rgb yellow{0.929, 0.694, 0.125};  ///< traditional A* (MATLAB order #3)
inline constexpr Rgb purple{0.494, 0.184, 0.556};  ///< improved A* (MATLAB order #4)
inline constexpr Rgb red{0.850, 0.100, 0.100};     ///< Bezier-smoothed path
inline constexpr Rgb blue{0.000, 0.447, 0.741};    ///< MATLAB order #1
inline constexpr Rgb orange{0.850, 0.325, 0.098};  ///< MATLAB order #2; moving-obstacle tracks
inline constexpr Rgb green{0.466, 0.674, 0.188};   ///< MATLAB order #5; start marker
inline constexpr Rgb cyan{0.301, 0.745, 0.933};    ///< MATLAB order #6
inline constexpr Rgb crimson{0.635, 0.078, 0.184}; ///< MATLAB order #7
inline constexpr Rgb moving_yellow{1.0, 0.90, 0.0};  ///< moving-obstacle squares (Fig. 9)
/// Cells blocked in the world but not in the planner's map (unknown obstacles): a mid
/// grey, distinct from the black of known obstacles and from the white of free cells.
inline constexpr Rgb unknown_grey{0.55, 0.55, 0.55};
/// Cells a map file marks as unknown space (ROS maps: neither free nor occupied): a
/// slate blue, distinct from the black of occupied cells and from unknown obstacles.
inline constexpr Rgb unknown_space{0.34, 0.42, 0.60};
}  // namespace colors

/// The i-th of a cycle of distinct colours (blue, orange, yellow, purple, green,
/// cyan, crimson, red, then darker variants), for layers the caller does not colour.
Rgb distinct_color(std::size_t i) noexcept;

/// Colour ramps of the heat-map layer.
enum class ColorRamp {
  viridis,  ///< perceptually uniform, dark blue -> yellow (default)
  parula,   ///< MATLAB's default colormap (piecewise-linear approximation)
  greys,    ///< light grey -> dark grey
};
/// The ramp's colour at t in [0, 1] (clamped; NaN gives the ramp's 0 colour).
Rgb ramp_color(ColorRamp ramp, double t) noexcept;

/// A polyline: a path (global plan, smoothed path, driven trajectory) or a
/// moving obstacle's track.
struct PathLayer {
  std::vector<Vec2> points;  ///< world metres; a single point is drawn as a dot
  Rgb color = colors::blue;
  double width_px = 2.0;     ///< line width (pixels), > 0
  bool dashed = false;       ///< dashed = global path, solid = driven path (Fig. 8, 9)
  std::string label;         ///< legend text; empty = not in the legend
};

enum class MarkerShape {
  triangle,  ///< upward triangle (start, as MATLAB '^')
  circle,    ///< circle (goal)
  dot,       ///< small filled circle without outline (key points)
  cross,     ///< an 'x' (no fill)
  square,
};

struct Marker {
  Vec2 at;
  MarkerShape shape = MarkerShape::dot;
  Rgb color = colors::black;      ///< fill colour (line colour for a cross)
  double size_px = 12.0;          ///< overall size (pixels), > 0
  Rgb outline = colors::black;    ///< outline of triangle / circle / square
  double outline_px = 1.2;        ///< outline width; 0 = none
  std::string label;              ///< legend text; empty = not in the legend
};

/// A square obstacle, e.g. a moving obstacle at one instant (Fig. 9: yellow squares),
/// or with `disc` a round one (a walker) of diameter `side_m`.
struct FigureSquare {
  Vec2 center;
  double side_m = 1.0;              ///< side, or with `disc` diameter (world metres), > 0
  Rgb fill = colors::moving_yellow;
  Rgb outline = colors::orange;
  double outline_px = 1.0;
  std::string label;                ///< legend text; equal labels (and shapes) share one entry
  bool disc = false;                ///< a disc of diameter side_m instead of a square (walkers)
};

/// A circle of world radius, e.g. the robot footprint.
struct FigureCircle {
  Vec2 center;
  double radius_m = 0.5;  ///< world metres, > 0
  Rgb color = colors::blue;
  double width_px = 1.5;  ///< outline width; 0 = no outline
  double fill_alpha = 0.0;  ///< 0 = no fill, up to 1 = opaque fill in `color`
  std::string label;
};

/// An arrow from `tail` to `head` (world metres), e.g. a heading.
struct FigureArrow {
  Vec2 tail;
  Vec2 head;
  Rgb color = colors::black;
  double width_px = 1.5;
  double head_px = 9.0;  ///< length of the arrow head (pixels)
  std::string label;
};
/// The arrow of length `length_m` along a pose's heading.
FigureArrow heading_arrow(Pose2 pose, double length_m, Rgb color = colors::black);

/// Map cells filled in one colour over the obstacles, e.g. the unknown obstacles of an
/// episode (in the world, not in the planner's map) in grey. Needs the figure's map;
/// every cell must lie on it.
struct CellLayer {
  std::vector<Cell> cells;
  Rgb color = colors::unknown_grey;
  std::string label;  ///< legend text; empty = not in the legend
};

/// A scalar field drawn per cell as a colour ramp under the obstacles, e.g. the
/// clearance of grid/fields.hpp or the obstacle influence Ob (SPEC Eq. 3).
struct HeatLayer {
  /// Either the map's padded layout (size GridMap::padded_size(), as the fields of
  /// grid/fields.hpp store it) or one value per cell row-major from row 0 = bottom
  /// (size GridMap::cell_count()). NaN cells are left in the free colour;
  /// +-infinity clamps to the range's ends.
  std::vector<double> values;
  /// Value range mapped to the ramp's ends. NaN = taken from the finite values of
  /// free cells (obstacle cells are drawn black over the heat map anyway).
  double lo = std::numeric_limits<double>::quiet_NaN();
  double hi = std::numeric_limits<double>::quiet_NaN();
  ColorRamp ramp = ColorRamp::viridis;
  double alpha = 1.0;       ///< opacity over the free colour, in [0, 1]
  bool show_scale = true;   ///< a colour bar with the range at the right
  std::string label;        ///< colour-bar caption
  /// Legend text for a layer without a colour bar (e.g. the no-go band: one value shaded
  /// grey): an entry whose swatch is the ramp's top colour at `alpha` over the free
  /// colour. Empty = not in the legend.
  std::string legend;
};

/// Axis tick units.
enum class AxisUnits {
  cells,   ///< the paper's 1-based cell coordinates at cell centres (default; needs a map)
  metres,  ///< world coordinates at round values
  none,    ///< no ticks
};

enum class LegendPlacement {
  outside_right,  ///< a column right of the plot, never hides the map (default)
  inside_top_right,
  inside_top_left,
  inside_bottom_right,
  inside_bottom_left,
  none,
};

/// A world rectangle [x0, x1] x [y0, y1] (metres).
struct WorldRect {
  double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;
  double width() const noexcept { return x1 - x0; }
  double height() const noexcept { return y1 - y0; }
};

/// Figure-wide options; the defaults reproduce the paper's look.
struct FigureOptions {
  int width_px = 800;   ///< image size (pixels), in [32, 16384]
  int height_px = 800;  ///< the map's cell size is chosen to fit the plot area
  /// The world region shown. Unset: the map's rectangle, or (no map) the bounding
  /// box of everything drawn plus a 5 % margin.
  std::optional<WorldRect> view;
  AxisUnits axis_units = AxisUnits::cells;
  std::string x_label;  ///< axis captions; empty = none
  std::string y_label;
  /// Grid lines on cell borders when the map's larger side has at most this many
  /// cells (the paper's figures: 10x10 .. 45x45 all show them) and cells are at
  /// least 4 px; 0 = never.
  int grid_lines_max_cells = 64;
  Rgb grid_line_color = colors::grid_grey;
  double grid_line_px = 1.0;
  Rgb free_color = colors::white;
  Rgb obstacle_color = colors::black;
  /// Legend text for the map's obstacles (a swatch of obstacle_color); empty = none.
  std::string obstacle_label;
  Rgb background = colors::white;
  /// Obstacles are drawn as vector rectangles (crisp in SVG) up to this many map
  /// cells in view, above it as one raster image scaled with nearest-neighbour
  /// filtering (fast on 512x512 maps); both give the same pixels at cell centres.
  std::size_t vector_cells_max = 16384;
  /// Snap the cell size to whole pixels when cells are at least this many pixels
  /// (crisp grid lines); 0 = never snap.
  double snap_cells_from_px = 4.0;
  LegendPlacement legend = LegendPlacement::outside_right;
  /// Crop the image to what is drawn: width_px x height_px is then the largest the
  /// image may be, and a map whose aspect differs from the box's (a 30 x 15 m hall in
  /// an 800 x 800 box) gets no blank bands above and below. false: exactly
  /// width_px x height_px with the plot centred (a viewer's fixed window surface).
  bool fit_canvas = true;
  double font_px = 14.0;  ///< tick and legend font size; the title is 1.25x, bold
};

/// What to draw. Layers are drawn in this order, bottom to top: free cells, heat,
/// obstacles, cell layers, grid lines, tracks, circles, paths, squares, arrows, markers.
struct Figure {
  const GridMap* map = nullptr;  ///< optional; must outlive rendering
  std::optional<HeatLayer> heat; ///< needs `map`
  std::vector<CellLayer> cells;  ///< needs `map`
  std::string title;
  std::vector<PathLayer> paths;
  std::vector<Marker> markers;
  std::vector<FigureSquare> moving;  ///< moving obstacles (one square per instant shown)
  std::vector<PathLayer> tracks;     ///< moving-obstacle tracks, drawn under the paths
  std::vector<FigureCircle> circles;
  std::vector<FigureArrow> arrows;
  FigureOptions opt;
};

/// Where everything goes in the image: the world -> pixel transform and the boxes.
/// Computed by figure_layout(); render_*() use the same one.
struct FigureLayout {
  int width_px = 0;
  int height_px = 0;
  WorldRect view;            ///< the world region in the plot box
  double plot_x = 0.0;       ///< plot box, image pixels (y down)
  double plot_y = 0.0;
  double plot_w = 0.0;
  double plot_h = 0.0;
  double px_per_m = 0.0;     ///< scale (equal in x and y)
  double legend_x = 0.0, legend_y = 0.0, legend_w = 0.0, legend_h = 0.0;  ///< 0 size = none
  double scale_x = 0.0, scale_y = 0.0, scale_w = 0.0, scale_h = 0.0;      ///< colour bar, 0 = none
  double title_baseline = 0.0;  ///< y of the title's baseline (0 = no title)

  /// Image pixel coordinates (continuous; pixel (i, j) covers [i, i+1) x [j, j+1))
  /// of a world point. NB: y is flipped: world y up, image y down.
  Vec2 to_pixel(Vec2 world) const noexcept {
    return {plot_x + (world.x - view.x0) * px_per_m, plot_y + (view.y1 - world.y) * px_per_m};
  }
  Vec2 to_world(Vec2 pixel) const noexcept {
    return {view.x0 + (pixel.x - plot_x) / px_per_m, view.y1 - (pixel.y - plot_y) / px_per_m};
  }
};

/// One entry of a figure's legend, in the order drawn (top to bottom).
struct LegendEntry {
  /// What its sample shows: "line" (paths, tracks), "marker", "square", "disc" (moving
  /// obstacles), "circle", "arrow", "cells" (a cell layer), "heat" (HeatLayer::legend),
  /// "obstacles" (FigureOptions::obstacle_label).
  std::string kind;
  std::string label;
  Rgb color;  ///< the layer's colour (fill for squares, discs and markers)
};
/// The legend entries the figure draws: one per distinct (kind, label) of its labelled
/// layers (none with LegendPlacement::none), so a caller or test can check that every
/// layer drawn is explained.
std::vector<LegendEntry> figure_legend(const Figure& fig);

/// Validates the figure and computes its layout. Throws InvalidInput for a bad
/// option (image size, widths, sizes), a non-finite coordinate (naming the layer
/// and point), a heat layer without a map or of the wrong size, or a figure with
/// neither a map nor anything to draw and no view.
FigureLayout figure_layout(const Figure& fig);

/// Draws the figure into a Cairo context whose user space is image pixels of a
/// `layout.width_px` x `layout.height_px` surface (e.g. a viewer's window surface).
/// Throws InvalidInput when the context is in an error state after drawing.
void draw_figure(cairo_t* cr, const Figure& fig, const FigureLayout& layout);

/// Renders to a raster: returns width*height pixels, row-major from the top row,
/// each 0xAARRGGBB (Cairo ARGB32; fully opaque here, so not affected by premultiplication).
std::vector<std::uint32_t> render_to_pixels(const Figure& fig, int& width, int& height);

enum class FigureFormat { png, svg };
/// The format named by a path's extension (.png / .svg, any case); throws
/// InvalidInput naming the path otherwise.
FigureFormat figure_format_for(const std::string& path);

/// Writes the figure as PNG or SVG, chosen by the extension. Writes a temporary
/// file beside the target and renames it, so a failure never leaves a partial
/// file under the target's name (nor a temporary one). Throws InvalidInput for a
/// bad figure or extension, ParseError(path, 0, why) when the file cannot be
/// written (e.g. its directory does not exist).
void render_figure(const Figure& fig, const std::string& path);

/// The part of `map` worth drawing: the bounding box of its free cells and of
/// `points` (paths, markers), grown by 5 % of its larger side (at least two cells)
/// and kept inside the map. nullopt when that box covers most of the map (>= 60 % of
/// its area) or nothing is free: SLAM maps are mostly unknown space around a small
/// mapped area (the TurtleBot3 sandbox: 5.5 m of arena in a 19.2 m image).
std::optional<WorldRect> content_view(const GridMap& map, const std::vector<Vec2>& points = {});

// --- conveniences for building figures ---

/// World cell centres of a cell path (e.g. PlanResult::cells).
std::vector<Vec2> cell_centers(const GridMap& map, const std::vector<Cell>& cells);
/// The paper's start marker: a filled upward triangle (Fig. 8: "the triangle marks the starting point").
Marker start_marker(Vec2 at, std::string label = "start", Rgb color = colors::green);
/// The paper's goal marker: a filled circle ("the circle indicates the end point").
Marker goal_marker(Vec2 at, std::string label = "goal", Rgb color = colors::red);
/// Key points (e.g. the DWA's local targets) as small dots, one legend entry.
std::vector<Marker> dot_markers(const std::vector<Vec2>& points, Rgb color, double size_px = 6.0,
                                std::string label = {});

}  // namespace chargenav
