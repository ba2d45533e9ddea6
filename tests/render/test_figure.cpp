// Tests of the Cairo figure renderer (include/chargenav/render/figure.hpp).
//
// They read the rendered raster back and check what a reader of the paper's
// figures would: obstacle cells black and free cells white at their centres, a
// path's colour along it, the start triangle and goal circle in their shapes and
// colours, a legend with every labelled colour, and files with the right magic
// bytes written atomically.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "chargenav/core/error.hpp"
#include "chargenav/core/random.hpp"
#include "chargenav/render/figure.hpp"

namespace chargenav {
namespace {

namespace fs = std::filesystem;

struct Image {
  int w = 0;
  int h = 0;
  std::vector<std::uint32_t> px;
  /// The pixel containing continuous image point p (clamped to the image).
  std::uint32_t at(Vec2 p) const {
    const int x = std::clamp(static_cast<int>(std::floor(p.x)), 0, w - 1);
    const int y = std::clamp(static_cast<int>(std::floor(p.y)), 0, h - 1);
    return px[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)];
  }
  std::uint32_t at(int x, int y) const { return at(Vec2{x + 0.5, y + 0.5}); }
};

Image render(const Figure& fig) {
  Image img;
  img.px = render_to_pixels(fig, img.w, img.h);
  return img;
}

int chan(std::uint32_t p, int shift) { return static_cast<int>((p >> shift) & 0xFFu); }

/// Largest per-channel difference between a pixel and a colour (0..255), and
/// whether the pixel is opaque.
int diff(std::uint32_t p, Rgb c) {
  const int r = static_cast<int>(std::lround(c.r * 255.0));
  const int g = static_cast<int>(std::lround(c.g * 255.0));
  const int b = static_cast<int>(std::lround(c.b * 255.0));
  return std::max({std::abs(chan(p, 16) - r), std::abs(chan(p, 8) - g), std::abs(chan(p, 0) - b),
                   255 - chan(p, 24)});
}

bool near(std::uint32_t p, Rgb c, int tol = 2) { return diff(p, c) <= tol; }

std::string describe(std::uint32_t p) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "0x%08X", p);
  return buf;
}

GridMap random_map(Rng& rng, int w, int h, double ratio, double res = 1.0, Vec2 origin = {}) {
  GridMap m(w, h, res, origin);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (rng.bernoulli(ratio)) m.set_blocked({x, y});
    }
  }
  return m;
}

/// Checks that every map cell in view shows its colour at its centre pixel.
void expect_cells(const Figure& fig, const FigureLayout& L, const Image& img, const std::string& what) {
  const GridMap& m = *fig.map;
  int bad = 0;
  for (int y = 0; y < m.height(); ++y) {
    for (int x = 0; x < m.width(); ++x) {
      const Vec2 c = m.cell_center({x, y});
      if (c.x < L.view.x0 || c.x > L.view.x1 || c.y < L.view.y0 || c.y > L.view.y1) continue;
      const std::uint32_t p = img.at(L.to_pixel(c));
      const Rgb want = m.blocked({x, y}) ? colors::black : colors::white;
      if (!near(p, want, 0) && ++bad <= 5) {
        ADD_FAILURE() << what << ": cell (" << x << "," << y << ") "
                      << (m.blocked({x, y}) ? "obstacle" : "free") << " shows " << describe(p);
      }
    }
  }
  EXPECT_EQ(bad, 0) << what;
}

TEST(Figure, ObstacleCellsBlackFreeCellsWhiteAtTheirCentres) {
  Rng rng(7);
  for (int trial = 0; trial < 12; ++trial) {
    const int w = static_cast<int>(rng.uniform_int(3, 45));
    const int h = static_cast<int>(rng.uniform_int(3, 45));
    const double res = trial % 3 == 0 ? 0.25 + rng.uniform() : 1.0;
    const Vec2 origin{rng.uniform(-20, 20), rng.uniform(-20, 20)};
    const GridMap m = random_map(rng, w, h, rng.uniform(0.1, 0.5), res, origin);
    Figure fig;
    fig.map = &m;
    fig.title = "trial " + std::to_string(trial);
    fig.opt.width_px = static_cast<int>(rng.uniform_int(300, 900));
    fig.opt.height_px = static_cast<int>(rng.uniform_int(300, 900));
    fig.opt.axis_units = trial % 2 == 0 ? AxisUnits::cells : AxisUnits::metres;
    const FigureLayout L = figure_layout(fig);
    const Image img = render(fig);
    // NB: fit_canvas (the default) crops the box to what is drawn: the layout says how.
    ASSERT_EQ(img.w, L.width_px);
    ASSERT_EQ(img.h, L.height_px);
    ASSERT_LE(img.w, fig.opt.width_px);
    ASSERT_LE(img.h, fig.opt.height_px);
    // The plot fits inside the image and the scale is isotropic with the map.
    EXPECT_GE(L.plot_x, 0.0);
    EXPECT_LE(L.plot_x + L.plot_w, img.w);
    EXPECT_NEAR(L.plot_w, w * res * L.px_per_m, 1e-9);
    EXPECT_NEAR(L.plot_h, h * res * L.px_per_m, 1e-9);
    expect_cells(fig, L, img, "trial " + std::to_string(trial));
  }
}

TEST(Figure, RowZeroIsAtTheBottomOfTheImage) {
  GridMap m(6, 4);
  m.set_blocked({0, 0});
  Figure fig;
  fig.map = &m;
  const FigureLayout L = figure_layout(fig);
  const Image img = render(fig);
  const double cell = L.px_per_m;  // 1 m cells
  // Independent of to_pixel(): bottom-left of the plot box is black, top-left white.
  EXPECT_TRUE(near(img.at(Vec2{L.plot_x + 0.5 * cell, L.plot_y + L.plot_h - 0.5 * cell}), colors::black, 0));
  EXPECT_TRUE(near(img.at(Vec2{L.plot_x + 0.5 * cell, L.plot_y + 0.5 * cell}), colors::white, 0));
  EXPECT_TRUE(near(img.at(Vec2{L.plot_x + L.plot_w - 0.5 * cell, L.plot_y + L.plot_h - 0.5 * cell}),
                   colors::white, 0));
  // The transform round-trips.
  const Vec2 p{3.3, 1.7};
  const Vec2 q = L.to_world(L.to_pixel(p));
  EXPECT_NEAR(q.x, p.x, 1e-9);
  EXPECT_NEAR(q.y, p.y, 1e-9);
  EXPECT_GT(L.to_pixel({0.0, 0.0}).y, L.to_pixel({0.0, 1.0}).y);
}

TEST(Figure, RasterObstaclesMatchVectorObstacles) {
  Rng rng(11);
  // Small maps: force the raster path and compare with the vector one.
  for (int trial = 0; trial < 4; ++trial) {
    const GridMap m = random_map(rng, static_cast<int>(rng.uniform_int(5, 40)),
                                 static_cast<int>(rng.uniform_int(5, 40)), 0.35);
    Figure fig;
    fig.map = &m;
    const Image vec = render(fig);
    fig.opt.vector_cells_max = 0;
    const Image ras = render(fig);
    expect_cells(fig, figure_layout(fig), ras, "raster small");
    expect_cells(fig, figure_layout(fig), vec, "vector small");
  }
  // Big map with fractional cell size (no snapping below 4 px): raster by default.
  const GridMap big = random_map(rng, 230, 170, 0.3);
  Figure fig;
  fig.map = &big;
  fig.opt.width_px = 900;
  fig.opt.height_px = 700;
  const FigureLayout L = figure_layout(fig);
  ASSERT_LT(L.px_per_m, 4.0);
  ASSERT_GE(L.px_per_m, 2.0);
  expect_cells(fig, L, render(fig), "raster big");
}

TEST(Figure, ViewCropsTheMap) {
  Rng rng(5);
  const GridMap m = random_map(rng, 40, 30, 0.3);
  Figure fig;
  fig.map = &m;
  fig.opt.view = WorldRect{10.0, 5.0, 22.0, 17.0};
  const FigureLayout L = figure_layout(fig);
  EXPECT_NEAR(L.plot_w, 12.0 * L.px_per_m, 1e-9);
  expect_cells(fig, L, render(fig), "view");
}

GridMap free_map(int w, int h) { return GridMap(w, h); }

TEST(Figure, PathColourAppearsAlongThePath) {
  GridMap m = free_map(20, 20);
  m.set_blocked({19, 0});
  Figure fig;
  fig.map = &m;
  PathLayer p;
  p.points = {{1.5, 1.5}, {6.5, 6.5}, {6.5, 14.5}, {15.5, 18.5}, {18.5, 3.5}};
  p.color = colors::purple;
  p.width_px = 4.0;
  p.label = "improved A*";
  fig.paths.push_back(p);
  const FigureLayout L = figure_layout(fig);
  const Image img = render(fig);
  int checked = 0;
  for (std::size_t k = 0; k + 1 < p.points.size(); ++k) {
    for (int s = 1; s < 10; ++s) {
      const double t = s / 10.0;
      const Vec2 w = p.points[k] + (p.points[k + 1] - p.points[k]) * t;
      const std::uint32_t px = img.at(L.to_pixel(w));
      EXPECT_TRUE(near(px, colors::purple)) << "segment " << k << " t=" << t << ": " << describe(px);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 36);
  // Away from the path the map stays white, and the obstacle stays black.
  EXPECT_TRUE(near(img.at(L.to_pixel({1.5, 18.5})), colors::white, 0));
  EXPECT_TRUE(near(img.at(L.to_pixel({19.5, 0.5})), colors::black, 0));
}

TEST(Figure, DashedPathHasGapsSolidPathHasNone) {
  GridMap m = free_map(30, 6);
  for (bool dashed : {false, true}) {
    Figure fig;
    fig.map = &m;
    PathLayer p;
    p.points = {{1.0, 3.5}, {29.0, 3.5}};
    p.color = colors::blue;
    p.width_px = 3.0;
    p.dashed = dashed;
    fig.paths.push_back(p);
    const FigureLayout L = figure_layout(fig);
    const Image img = render(fig);
    const Vec2 a = L.to_pixel(p.points[0]);
    const Vec2 b = L.to_pixel(p.points[1]);
    int on = 0, n = 0;
    for (int x = static_cast<int>(a.x) + 3; x < static_cast<int>(b.x) - 3; ++x) {
      ++n;
      if (near(img.at(Vec2{x + 0.5, a.y}), colors::blue, 8)) ++on;
    }
    ASSERT_GT(n, 200);
    if (dashed) {
      EXPECT_GT(on, n / 3) << "dashes";
      EXPECT_LT(on, n * 9 / 10) << "gaps";
    } else {
      EXPECT_EQ(on, n);
    }
  }
}

TEST(Figure, StartTriangleAndGoalCircleAtTheirCells) {
  GridMap m = free_map(10, 10);
  m.set_blocked({4, 4});
  Figure fig;
  fig.map = &m;
  const Vec2 s = m.cell_center({0, 9});  // the paper's (1,10)
  const Vec2 g = m.cell_center({9, 0});  // the paper's (10,1)
  Marker sm = start_marker(s);
  sm.size_px = 30.0;
  Marker gm = goal_marker(g);
  gm.size_px = 30.0;
  fig.markers = {sm, gm};
  const FigureLayout L = figure_layout(fig);
  const Image img = render(fig);
  // Independently of to_pixel: paper (1,10) is the top-left cell, (10,1) the bottom-right.
  const double cell = L.px_per_m;
  const Vec2 sp{L.plot_x + 0.5 * cell, L.plot_y + 0.5 * cell};
  const Vec2 gp{L.plot_x + L.plot_w - 0.5 * cell, L.plot_y + L.plot_h - 0.5 * cell};
  EXPECT_NEAR(L.to_pixel(s).x, sp.x, 1e-9);
  EXPECT_NEAR(L.to_pixel(g).y, gp.y, 1e-9);
  const double h = sm.size_px;
  EXPECT_TRUE(near(img.at(sp), sm.color)) << describe(img.at(sp));
  // Triangle pointing up: wide near its base, empty beside its apex.
  EXPECT_TRUE(near(img.at(sp + Vec2{-0.4 * h, 0.25 * h}), sm.color));
  EXPECT_TRUE(near(img.at(sp + Vec2{0.4 * h, 0.25 * h}), sm.color));
  EXPECT_TRUE(near(img.at(sp + Vec2{0.0, -0.5 * h}), sm.color));
  EXPECT_FALSE(near(img.at(sp + Vec2{-0.45 * h, -0.45 * h}), sm.color, 40));
  EXPECT_FALSE(near(img.at(sp + Vec2{0.45 * h, -0.45 * h}), sm.color, 40));
  // Circle: filled inside its radius, empty at its bounding square's corners.
  const double r = 0.5 * gm.size_px;
  EXPECT_TRUE(near(img.at(gp), gm.color)) << describe(img.at(gp));
  for (Vec2 d : {Vec2{0.6, 0.6}, Vec2{-0.6, 0.6}, Vec2{0.6, -0.6}, Vec2{-0.6, -0.6}, Vec2{0.0, 0.8}}) {
    EXPECT_TRUE(near(img.at(gp + d * r), gm.color)) << d.x << "," << d.y;
  }
  for (Vec2 d : {Vec2{0.85, 0.85}, Vec2{-0.85, -0.85}}) {
    EXPECT_FALSE(near(img.at(gp + d * r), gm.color, 40));
  }
  // Both are outlined: a dark pixel just inside the circle's rim on the right.
  bool dark = false;
  for (int dx = -2; dx <= 1; ++dx) {
    if (diff(img.at(gp + Vec2{r + dx, 0.0}), colors::black) < 90) dark = true;
  }
  EXPECT_TRUE(dark);
}

int count_near(const Image& img, double x0, double y0, double w, double h, Rgb c, int tol = 2) {
  int n = 0;
  for (int y = static_cast<int>(y0); y < static_cast<int>(y0 + h); ++y) {
    for (int x = static_cast<int>(x0); x < static_cast<int>(x0 + w); ++x) {
      if (near(img.at(x, y), c, tol)) ++n;
    }
  }
  return n;
}

TEST(Figure, LegendShowsEveryLabelledLayerAndOnlyThose) {
  GridMap m = free_map(15, 15);
  const Rgb cs[] = {colors::yellow, colors::purple, colors::red};
  const char* labels[] = {"traditional A*", "improved A*", "Bezier"};
  for (LegendPlacement place :
       {LegendPlacement::outside_right, LegendPlacement::inside_top_right, LegendPlacement::inside_bottom_left}) {
    Figure fig;
    fig.map = &m;
    fig.opt.legend = place;
    for (int k = 0; k < 3; ++k) {
      PathLayer p;
      p.points = {{0.5 + k, 0.5}, {0.5 + k, 3.5}};
      p.color = cs[k];
      p.width_px = 3.0;
      p.dashed = k == 0;
      p.label = labels[k];
      fig.paths.push_back(p);
    }
    PathLayer unlabelled;
    unlabelled.points = {{10.5, 0.5}, {10.5, 3.5}};
    unlabelled.color = colors::cyan;
    fig.paths.push_back(unlabelled);
    const FigureLayout L = figure_layout(fig);
    ASSERT_GT(L.legend_w, 0.0);
    ASSERT_GT(L.legend_h, 0.0);
    if (place == LegendPlacement::outside_right) {
      EXPECT_GE(L.legend_x, L.plot_x + L.plot_w);
      EXPECT_LE(L.legend_x + L.legend_w, fig.opt.width_px);
    } else {
      EXPECT_GE(L.legend_x, L.plot_x);
      EXPECT_LE(L.legend_x + L.legend_w, L.plot_x + L.plot_w);
      EXPECT_GE(L.legend_y, L.plot_y);
      EXPECT_LE(L.legend_y + L.legend_h, L.plot_y + L.plot_h);
    }
    const Image img = render(fig);
    for (int k = 0; k < 3; ++k) {
      EXPECT_GT(count_near(img, L.legend_x, L.legend_y, L.legend_w, L.legend_h, cs[k]), 15) << labels[k];
    }
    EXPECT_EQ(count_near(img, L.legend_x, L.legend_y, L.legend_w, L.legend_h, colors::cyan, 20), 0);
    // Legend text is drawn: dark pixels right of the samples.
    EXPECT_GT(count_near(img, L.legend_x + 50, L.legend_y + 3, L.legend_w - 55, L.legend_h - 6,
                         colors::black, 120),
              30);
  }
  // No labels, or legend off: no legend box.
  Figure none;
  none.map = &m;
  none.paths.push_back(PathLayer{{{0.5, 0.5}, {3.5, 3.5}}, colors::red, 2.0, false, ""});
  EXPECT_EQ(figure_layout(none).legend_w, 0.0);
  none.paths[0].label = "x";
  none.opt.legend = LegendPlacement::none;
  EXPECT_EQ(figure_layout(none).legend_w, 0.0);
}

TEST(Figure, TitleAndTickLabelsRenderText) {
  GridMap m = free_map(10, 10);
  Figure fig;
  fig.map = &m;
  fig.opt.axis_units = AxisUnits::none;
  {
    const FigureLayout L = figure_layout(fig);
    const Image img = render(fig);
    EXPECT_EQ(count_near(img, 0, 0, img.w, L.plot_y - 1, colors::white, 0), img.w * static_cast<int>(L.plot_y - 1));
    EXPECT_EQ(count_near(img, 0, L.plot_y, L.plot_x - 1, L.plot_h, colors::white, 0),
              static_cast<int>(L.plot_x - 1) * static_cast<int>(L.plot_h));
  }
  fig.title = "Fig. 4a: 10 x 10 grid";
  fig.opt.axis_units = AxisUnits::cells;
  const FigureLayout L = figure_layout(fig);
  const Image img = render(fig);
  const int band = static_cast<int>(L.plot_y) - 1;
  const int title_dark = band * img.w - count_near(img, 0, 0, img.w, band, colors::white, 60);
  EXPECT_GT(title_dark, 100) << "title glyphs";
  const int tick_dark = count_near(img, 0, L.plot_y, L.plot_x - 1, L.plot_h, colors::black, 120);
  EXPECT_GT(tick_dark, 20) << "y tick labels";
}

TEST(Figure, HeatLayerColoursFreeCellsUnderBlackObstacles) {
  Rng rng(3);
  const GridMap m = random_map(rng, 12, 9, 0.25);
  std::vector<double> flat(m.cell_count());
  std::vector<double> padded(m.padded_size(), -1e9);  // border junk must be ignored
  for (int y = 0; y < m.height(); ++y) {
    for (int x = 0; x < m.width(); ++x) {
      const double v = 0.5 * x + 2.0 * y;
      flat[static_cast<std::size_t>(y * m.width() + x)] = v;
      padded[static_cast<std::size_t>(m.index({x, y}))] = v;
    }
  }
  double lo = 1e300, hi = -1e300;
  for (int y = 0; y < m.height(); ++y) {
    for (int x = 0; x < m.width(); ++x) {
      if (m.blocked({x, y})) continue;
      lo = std::min(lo, 0.5 * x + 2.0 * y);
      hi = std::max(hi, 0.5 * x + 2.0 * y);
    }
  }
  Figure fig;
  fig.map = &m;
  fig.heat = HeatLayer{};
  fig.heat->values = flat;
  fig.heat->label = "test field";
  const FigureLayout L = figure_layout(fig);
  const Image a = render(fig);
  fig.heat->values = padded;
  const Image b = render(fig);
  EXPECT_EQ(a.px, b.px) << "padded and per-cell layouts draw the same";
  for (int y = 0; y < m.height(); ++y) {
    for (int x = 0; x < m.width(); ++x) {
      const std::uint32_t p = a.at(L.to_pixel(m.cell_center({x, y})));
      const Rgb want = m.blocked({x, y}) ? colors::black
                                         : ramp_color(ColorRamp::viridis, (0.5 * x + 2.0 * y - lo) / (hi - lo));
      EXPECT_TRUE(near(p, want, 2)) << x << "," << y << ": " << describe(p);
    }
  }
  // The colour bar: the ramp's top colour near its top, bottom colour near its bottom.
  ASSERT_GT(L.scale_w, 0.0);
  EXPECT_GE(L.scale_x, L.plot_x + L.plot_w);
  const Vec2 top{L.scale_x + 0.5 * L.scale_w, L.scale_y + 3.0};
  const Vec2 bot{L.scale_x + 0.5 * L.scale_w, L.scale_y + L.scale_h - 3.0};
  EXPECT_LT(diff(a.at(top), ramp_color(ColorRamp::viridis, 1.0)), 20) << describe(a.at(top));
  EXPECT_LT(diff(a.at(bot), ramp_color(ColorRamp::viridis, 0.0)), 20) << describe(a.at(bot));
  // Explicit range: values above hi clamp to the ramp's end.
  fig.heat->lo = 0.0;
  fig.heat->hi = 1.0;
  fig.heat->ramp = ColorRamp::greys;
  const FigureLayout L2 = figure_layout(fig);
  const Image c = render(fig);
  for (int y = 0; y < m.height(); ++y) {
    for (int x = 0; x < m.width(); ++x) {
      if (m.blocked({x, y}) || 0.5 * x + 2.0 * y < 1.0) continue;
      EXPECT_TRUE(near(c.at(L2.to_pixel(m.cell_center({x, y}))), ramp_color(ColorRamp::greys, 1.0)));
    }
  }
  fig.heat->hi = 0.0;
  EXPECT_THROW(figure_layout(fig), InvalidInput);
  fig.heat->hi = 1.0;
  // Wrong size.
  fig.heat->values.resize(5);
  EXPECT_THROW(figure_layout(fig), InvalidInput);
}

TEST(Figure, MovingSquaresTracksCirclesAndArrows) {
  GridMap m = free_map(20, 20);
  Figure fig;
  fig.map = &m;
  fig.tracks.push_back(PathLayer{{{2.0, 15.0}, {10.0, 15.0}, {10.0, 5.0}}, colors::orange, 3.0, false,
                                 "obstacle track"});
  fig.moving.push_back(FigureSquare{{10.0, 5.0}, 1.0, colors::moving_yellow, colors::orange, 1.0,
                                    "moving obstacle"});
  fig.moving.push_back(FigureSquare{{2.0, 15.0}, 1.0, colors::moving_yellow, colors::orange, 1.0,
                                    "moving obstacle"});
  FigureCircle c;
  c.center = {15.0, 10.0};
  c.radius_m = 2.0;
  c.color = colors::blue;
  c.width_px = 3.0;
  c.label = "footprint";
  fig.circles.push_back(c);
  FigureArrow a = heading_arrow(Pose2{15.0, 10.0, std::numbers::pi / 2}, 1.5, colors::crimson);
  a.width_px = 3.0;
  a.label = "heading";
  fig.arrows.push_back(a);
  const FigureLayout L = figure_layout(fig);
  const Image img = render(fig);
  EXPECT_TRUE(near(img.at(L.to_pixel({10.0, 5.0})), colors::moving_yellow));
  EXPECT_TRUE(near(img.at(L.to_pixel({10.3, 5.3})), colors::moving_yellow));
  EXPECT_TRUE(near(img.at(L.to_pixel({6.0, 15.0})), colors::orange));
  EXPECT_TRUE(near(img.at(L.to_pixel({10.0, 10.0})), colors::orange));
  EXPECT_TRUE(near(img.at(L.to_pixel({17.0, 10.0})), colors::blue, 10));  // circle rim, right
  EXPECT_TRUE(near(img.at(L.to_pixel({15.0, 8.0})), colors::blue, 10));   // circle rim, bottom
  EXPECT_TRUE(near(img.at(L.to_pixel({16.5, 11.5})), colors::white, 0));  // inside, not filled
  EXPECT_TRUE(near(img.at(L.to_pixel({15.0, 10.5})), colors::crimson));   // shaft
  const Vec2 tip = L.to_pixel({15.0, 11.5});
  EXPECT_TRUE(near(img.at(tip + Vec2{0.0, 0.6 * a.head_px}), colors::crimson, 10));  // head
  EXPECT_FALSE(near(img.at(tip + Vec2{0.0, -3.0}), colors::crimson, 60));  // nothing past the tip
  // Two squares with one label share one legend entry: 4 entries in all.
  EXPECT_NEAR(L.legend_h, figure_layout([&] {
                Figure f2 = fig;
                f2.moving.pop_back();
                return f2;
              }()).legend_h, 1e-9);
  EXPECT_GT(count_near(img, L.legend_x, L.legend_y, L.legend_w, L.legend_h, colors::moving_yellow), 20);
  EXPECT_GT(count_near(img, L.legend_x, L.legend_y, L.legend_w, L.legend_h, colors::crimson), 5);
}

// Discs (walkers), cell layers over the obstacles and the legend entries of the map, the
// cell layer and a heat layer without a colour bar (figure_legend, issue 23).
TEST(Figure, DiscsCellLayersAndTheirLegendEntries) {
  GridMap m = free_map(20, 20);
  m.set_blocked({3, 3});
  m.set_blocked({4, 3});
  Figure fig;
  fig.map = &m;
  fig.opt.obstacle_label = "obstacle";
  fig.cells.push_back({{{4, 3}, {10, 10}}, colors::unknown_grey, "unknown obstacle"});
  FigureSquare walker{{15.0, 5.0}, 3.0, colors::moving_yellow, colors::orange, 1.0, "walker"};
  walker.disc = true;
  fig.moving.push_back(walker);
  fig.moving.push_back(FigureSquare{{5.0, 15.0}, 3.0, colors::moving_yellow, colors::orange, 1.0, "cart"});
  HeatLayer h;
  h.values.assign(m.cell_count(), std::numeric_limits<double>::quiet_NaN());
  h.values[0] = 1.0;
  h.lo = 0.0;
  h.hi = 1.0;
  h.ramp = ColorRamp::greys;
  h.alpha = 0.35;
  h.show_scale = false;
  h.legend = "no-go";
  fig.heat = h;
  const FigureLayout L = figure_layout(fig);
  const Image img = render(fig);
  EXPECT_TRUE(near(img.at(L.to_pixel(m.cell_center({3, 3}))), colors::black, 0));
  EXPECT_TRUE(near(img.at(L.to_pixel(m.cell_center({4, 3}))), colors::unknown_grey, 1));  // over the obstacle
  EXPECT_TRUE(near(img.at(L.to_pixel(m.cell_center({10, 10}))), colors::unknown_grey, 1));
  // The disc: filled 1.3 m from its centre along the axes, not at its bounding square's corner.
  EXPECT_TRUE(near(img.at(L.to_pixel({16.3, 5.0})), colors::moving_yellow));
  EXPECT_FALSE(near(img.at(L.to_pixel({16.3, 6.3})), colors::moving_yellow, 60));
  EXPECT_TRUE(near(img.at(L.to_pixel({6.3, 16.3})), colors::moving_yellow));  // the square's corner
  const std::vector<LegendEntry> legend = figure_legend(fig);
  ASSERT_EQ(legend.size(), 5u);
  const char* kinds[] = {"obstacles", "cells", "heat", "disc", "square"};
  const char* labels[] = {"obstacle", "unknown obstacle", "no-go", "walker", "cart"};
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(legend[i].kind, kinds[i]);
    EXPECT_EQ(legend[i].label, labels[i]);
  }
  // The heat swatch is the shade the band has in the map (cell (0, 0)).
  EXPECT_TRUE(near(img.at(L.to_pixel(m.cell_center({0, 0}))), legend[2].color, 2));
  EXPECT_GT(count_near(img, L.legend_x, L.legend_y, L.legend_w, L.legend_h, colors::unknown_grey), 20);
  // A cell layer needs the map and cells on it.
  Figure bad = fig;
  bad.cells[0].cells.push_back({20, 0});
  EXPECT_THROW(figure_layout(bad), InvalidInput);
  bad.map = nullptr;
  bad.heat.reset();
  EXPECT_THROW(figure_layout(bad), InvalidInput);
  fig.opt.legend = LegendPlacement::none;
  EXPECT_TRUE(figure_legend(fig).empty());
}

TEST(Figure, FigureWithoutMapFitsItsContent) {
  Figure fig;
  PathLayer p;
  p.points = {{-3.0, 2.0}, {4.0, 9.0}, {8.0, -1.0}};
  p.color = colors::red;
  p.width_px = 4.0;
  fig.paths.push_back(p);
  fig.markers.push_back(start_marker(p.points.front()));
  fig.markers.push_back(goal_marker(p.points.back()));
  const FigureLayout L = figure_layout(fig);
  EXPECT_LT(L.view.x0, -3.0);
  EXPECT_GT(L.view.x1, 8.0);
  EXPECT_LT(L.view.y0, -1.0);
  EXPECT_GT(L.view.y1, 9.0);
  const Image img = render(fig);
  EXPECT_TRUE(near(img.at(L.to_pixel({0.5, 5.5})), colors::red));
  EXPECT_EQ(render(fig).px, img.px) << "deterministic";
  EXPECT_THROW(figure_layout(Figure{}), InvalidInput);
}

TEST(Figure, BadInputThrowsPreciseErrors) {
  GridMap m = free_map(5, 5);
  Figure fig;
  fig.map = &m;
  fig.paths.push_back(PathLayer{{{0.5, 0.5}, {std::nan(""), 1.0}}, colors::red, 2.0, false, ""});
  try {
    figure_layout(fig);
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("paths[0] point 1"), std::string::npos) << e.what();
  }
  fig.paths.clear();
  fig.opt.width_px = 10;
  EXPECT_THROW(figure_layout(fig), InvalidInput);
  fig.opt.width_px = 800;
  fig.markers.push_back(start_marker({1.0, 1.0}));
  fig.markers.back().size_px = -1.0;
  EXPECT_THROW(figure_layout(fig), InvalidInput);
  fig.markers.clear();
  fig.opt.view = WorldRect{1.0, 1.0, 1.0, 2.0};
  EXPECT_THROW(figure_layout(fig), InvalidInput);
  fig.opt.view.reset();
  Figure heat_only;
  heat_only.heat = HeatLayer{};
  heat_only.opt.view = WorldRect{0, 0, 1, 1};
  EXPECT_THROW(figure_layout(heat_only), InvalidInput);
  EXPECT_NO_THROW(figure_layout(fig));
}

// --- files ---

std::string read_prefix(const fs::path& p, std::size_t n) {
  std::ifstream in(p, std::ios::binary);
  std::string s(n, '\0');
  in.read(s.data(), static_cast<std::streamsize>(n));
  s.resize(static_cast<std::size_t>(in.gcount()));
  return s;
}

struct TempDir {
  fs::path dir;
  TempDir() {
    Rng rng(static_cast<std::uint64_t>(::testing::UnitTest::GetInstance()->random_seed()) + 17u);
    dir = fs::temp_directory_path() /
          ("chargenav-render-test-" + std::to_string(::getpid()) + "-" + std::to_string(rng.uniform_int(0, 1 << 30)));
    fs::create_directories(dir);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  std::vector<std::string> entries() const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
  }
};

Figure sample_figure(const GridMap& m) {
  Figure fig;
  fig.map = &m;
  fig.title = "sample";
  fig.paths.push_back(PathLayer{{{0.5, 0.5}, {4.5, 4.5}}, colors::purple, 2.0, false, "path"});
  fig.markers.push_back(start_marker({0.5, 0.5}));
  fig.markers.push_back(goal_marker({4.5, 4.5}));
  fig.opt.width_px = 300;
  fig.opt.height_px = 240;
  fig.opt.fit_canvas = false;  // NB: the file tests check the exact box
  return fig;
}

TEST(Figure, FitCanvasCropsTheBlankBandsOfAWideMapAndKeepsThePicture) {
  // A 60 x 15 m hall in an 800 x 800 box: centred, it leaves bands above and below.
  GridMap m = free_map(60, 15);
  for (int x = 10; x < 50; ++x) m.set_blocked({x, 7});
  Figure fig;
  fig.map = &m;
  fig.title = "hall";
  fig.paths.push_back(PathLayer{{{0.5, 0.5}, {59.5, 14.5}}, colors::purple, 2.0, false, "path"});
  fig.markers.push_back(start_marker({0.5, 0.5}));
  fig.opt.width_px = 800;
  fig.opt.height_px = 800;
  fig.opt.fit_canvas = false;
  const FigureLayout box = figure_layout(fig);
  const Image full = render(fig);
  fig.opt.fit_canvas = true;
  const FigureLayout fit = figure_layout(fig);
  const Image crop = render(fig);
  EXPECT_EQ(full.w, 800);
  EXPECT_EQ(full.h, 800);
  EXPECT_EQ(crop.w, fit.width_px);
  EXPECT_EQ(crop.h, fit.height_px);
  EXPECT_LT(crop.h, 400);  // the plot is about 190 px high
  EXPECT_LE(crop.w, 800);
  // The same scale and plot size; only the offset changes.
  EXPECT_EQ(fit.px_per_m, box.px_per_m);
  EXPECT_EQ(fit.plot_w, box.plot_w);
  EXPECT_EQ(fit.plot_h, box.plot_h);
  const double dx = box.plot_x - fit.plot_x, dy = box.plot_y - fit.plot_y;
  EXPECT_GT(dy, 200.0);
  EXPECT_EQ(box.legend_x - fit.legend_x, dx);
  EXPECT_EQ(box.title_baseline - fit.title_baseline, dy);
  // Every pixel of the cropped image is the full image's pixel at the shifted place.
  std::size_t differ = 0;
  for (int y = 0; y < crop.h; ++y)
    for (int x = 0; x < crop.w; ++x)
      if (crop.at(x, y) != full.at(x + static_cast<int>(dx), y + static_cast<int>(dy))) ++differ;
  EXPECT_EQ(differ, 0u);
  // Nothing drawn was cut: the full image is blank outside the cropped window.
  std::size_t outside = 0;
  for (int y = 0; y < full.h; ++y)
    for (int x = 0; x < full.w; ++x) {
      const bool in = x >= dx && x < dx + crop.w && y >= dy && y < dy + crop.h;
      if (!in && diff(full.at(x, y), colors::white) > 0) ++outside;
    }
  EXPECT_EQ(outside, 0u);
}

TEST(FigureFiles, PngAndSvgHaveTheirMagicBytes) {
  TempDir t;
  GridMap m = free_map(6, 6);
  m.set_blocked({2, 3});
  const Figure fig = sample_figure(m);
  const fs::path png = t.dir / "a.png";
  const fs::path svg = t.dir / "b.svg";
  const fs::path upper = t.dir / "c.PNG";
  render_figure(fig, png.string());
  render_figure(fig, svg.string());
  render_figure(fig, upper.string());
  EXPECT_EQ(read_prefix(png, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(read_prefix(upper, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  const std::string head = read_prefix(svg, 5);
  EXPECT_TRUE(head == "<?xml" || head.rfind("<svg", 0) == 0) << head;
  const std::string whole = read_prefix(svg, 1 << 20);
  EXPECT_NE(whole.find("</svg>"), std::string::npos) << "complete SVG";
  EXPECT_NE(whole.find("width=\"300"), std::string::npos);
  // Only the targets remain: no temporary files.
  EXPECT_EQ(t.entries(), (std::vector<std::string>{"a.png", "b.svg", "c.PNG"}));
  // Overwriting replaces the file.
  Figure bigger = fig;
  bigger.opt.width_px = 600;
  const auto before = fs::file_size(png);
  render_figure(bigger, png.string());
  EXPECT_NE(fs::file_size(png), before);
  EXPECT_EQ(t.entries().size(), 3u);
}

TEST(FigureFiles, MissingDirectoryThrowsNamingThePathAndLeavesNoFile) {
  TempDir t;
  GridMap m = free_map(6, 6);
  const Figure fig = sample_figure(m);
  for (const char* name : {"no/such/dir/fig.png", "missing/fig.svg"}) {
    const fs::path target = t.dir / name;
    try {
      render_figure(fig, target.string());
      FAIL() << "expected an error for " << target;
    } catch (const ParseError& e) {
      EXPECT_NE(std::string(e.what()).find(target.string()), std::string::npos) << e.what();
      EXPECT_EQ(e.file(), target.string());
    }
    EXPECT_FALSE(fs::exists(target));
  }
  EXPECT_TRUE(t.entries().empty());
  // Unsupported extension: InvalidInput, nothing written.
  const fs::path jpg = t.dir / "fig.jpg";
  try {
    render_figure(fig, jpg.string());
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find(jpg.string()), std::string::npos) << e.what();
  }
  // A bad figure: nothing written either (validation comes first).
  Figure bad = fig;
  bad.opt.width_px = 1;
  EXPECT_THROW(render_figure(bad, (t.dir / "bad.png").string()), InvalidInput);
  // The target is an existing directory.
  fs::create_directories(t.dir / "d.png");
  EXPECT_THROW(render_figure(fig, (t.dir / "d.png").string()), ParseError);
  EXPECT_EQ(t.entries(), (std::vector<std::string>{"d.png"}));
}

TEST(FigureFiles, PngRoundTripsTheRaster) {
  // The PNG holds the same picture as render_to_pixels: check its IHDR size.
  TempDir t;
  GridMap m = free_map(7, 5);
  const Figure fig = sample_figure(m);
  const fs::path png = t.dir / "x.png";
  render_figure(fig, png.string());
  const std::string head = read_prefix(png, 24);
  ASSERT_EQ(head.size(), 24u);
  auto be32 = [&](std::size_t o) {
    return (static_cast<unsigned>(static_cast<unsigned char>(head[o])) << 24) |
           (static_cast<unsigned>(static_cast<unsigned char>(head[o + 1])) << 16) |
           (static_cast<unsigned>(static_cast<unsigned char>(head[o + 2])) << 8) |
           static_cast<unsigned>(static_cast<unsigned char>(head[o + 3]));
  };
  EXPECT_EQ(head.substr(12, 4), "IHDR");
  EXPECT_EQ(be32(16), 300u);
  EXPECT_EQ(be32(20), 240u);
}

TEST(Figure, DistinctColoursAndRamps) {
  for (std::size_t i = 0; i < 16; ++i) {
    for (std::size_t j = i + 1; j < 16; ++j) {
      EXPECT_FALSE(distinct_color(i) == distinct_color(j)) << i << " " << j;
    }
  }
  for (ColorRamp r : {ColorRamp::viridis, ColorRamp::parula, ColorRamp::greys}) {
    EXPECT_EQ(ramp_color(r, -1.0), ramp_color(r, 0.0));
    EXPECT_EQ(ramp_color(r, 2.0), ramp_color(r, 1.0));
    EXPECT_EQ(ramp_color(r, std::nan("")), ramp_color(r, 0.0));
    // Continuous: small steps in t give small steps in colour.
    for (int k = 0; k < 100; ++k) {
      const Rgb a = ramp_color(r, k / 100.0);
      const Rgb b = ramp_color(r, (k + 1) / 100.0);
      EXPECT_LT(std::fabs(a.r - b.r) + std::fabs(a.g - b.g) + std::fabs(a.b - b.b), 0.1);
    }
  }
}

}  // namespace
}  // namespace chargenav

namespace chargenav {
namespace {

// content_view: the free cells' box (plus the drawn points) grown by a margin, inside
// the map; nothing when that is most of the map.
TEST(ContentView, CropsTheMappedAreaOfAMostlyUnknownMap) {
  GridMap m(200, 100, 0.1, {-5.0, 2.0});
  for (int y = 0; y < 100; ++y)
    for (int x = 0; x < 200; ++x) m.set_blocked({x, y}, !(x >= 50 && x < 70 && y >= 40 && y < 60));
  const auto v = content_view(m);
  ASSERT_TRUE(v.has_value());
  // Every free cell is inside, with a margin of max(5 % of 2 m, 2 cells) = 0.2 m.
  EXPECT_NEAR(v->x0, -5.0 + 5.0 - 0.2, 1e-9);
  EXPECT_NEAR(v->x1, -5.0 + 7.0 + 0.2, 1e-9);
  EXPECT_NEAR(v->y0, 2.0 + 4.0 - 0.2, 1e-9);
  EXPECT_NEAR(v->y1, 2.0 + 6.0 + 0.2, 1e-9);
  // A drawn point outside the free box extends it; the map's edge clips it.
  const auto w = content_view(m, {Vec2{-20.0, 5.0}});
  ASSERT_TRUE(w.has_value());
  EXPECT_DOUBLE_EQ(w->x0, -5.0);
  // A mostly free map, or one with nothing free, is drawn whole.
  EXPECT_FALSE(content_view(GridMap(50, 50)).has_value());
  GridMap full(10, 10);
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 10; ++x) full.set_blocked({x, y});
  EXPECT_FALSE(content_view(full).has_value());
  EXPECT_FALSE(content_view(GridMap()).has_value());
}

}  // namespace

TEST(Figure, ALongTitleOverANarrowPlotStaysInsideTheImage) {
  // A tall narrow map with a legend: the title centred over the plot alone would start
  // left of the image (it was cut: "_sandbox.yaml: ..."). Its ink must stay off the
  // image's left and right columns, and the whole title band must hold ink.
  GridMap m(10, 60, 0.1);
  Figure fig;
  fig.map = &m;
  fig.title = "a_rather_long_map_name.yaml: improved A* + Bezier, R 0.20 m (grey: no-go)";
  fig.paths.push_back({{{0.1, 0.1}, {0.9, 5.9}}, colors::purple, 2.5, false, "improved A*"});
  const FigureLayout L = figure_layout(fig);
  const Image img = render(fig);
  const int band_top = std::max(0, static_cast<int>(L.title_baseline - 1.5 * fig.opt.font_px));
  const int band_bottom = std::min(img.h, static_cast<int>(L.title_baseline + 0.5 * fig.opt.font_px));
  int ink = 0;
  for (int y = band_top; y < band_bottom; ++y) {
    EXPECT_TRUE(near(img.at(0, y), colors::white, 40)) << "title ink at the left edge, row " << y;
    EXPECT_TRUE(near(img.at(img.w - 1, y), colors::white, 40)) << "title ink at the right edge, row " << y;
    for (int x = 0; x < img.w; ++x) ink += diff(img.at(x, y), colors::white) > 128 ? 1 : 0;
  }
  EXPECT_GT(ink, 100);
}

}  // namespace chargenav
