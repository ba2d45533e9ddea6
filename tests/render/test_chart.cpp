// Tests of the chart renderer (include/chargenav/render/chart.hpp).
//
// They read the raster back (an ARGB32 Cairo image surface) and check what a
// reader checks: each series' markers, lines and error bars in its colour where
// the layout says they are, a gap where a value is missing, both colours in the
// legend, facets side by side, and files with the right magic written atomically.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "chargenav/core/error.hpp"
#include "chargenav/render/chart.hpp"

namespace chargenav {
namespace {

namespace fs = std::filesystem;

struct Raster {
  int w = 0, h = 0;
  std::vector<std::uint32_t> px;
  std::uint32_t at(Vec2 p) const {
    const int x = std::clamp(static_cast<int>(std::floor(p.x)), 0, w - 1);
    const int y = std::clamp(static_cast<int>(std::floor(p.y)), 0, h - 1);
    return px[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)];
  }
};

Raster raster(const Chart& c) {
  Raster r;
  r.px = render_chart_to_pixels(c, r.w, r.h);
  return r;
}

bool near_color(std::uint32_t argb, Rgb c, int tol = 3) {
  const int r = static_cast<int>((argb >> 16) & 0xff), g = static_cast<int>((argb >> 8) & 0xff),
            b = static_cast<int>(argb & 0xff);
  return std::abs(r - static_cast<int>(std::lround(c.r * 255))) <= tol &&
         std::abs(g - static_cast<int>(std::lround(c.g * 255))) <= tol &&
         std::abs(b - static_cast<int>(std::lround(c.b * 255))) <= tol;
}

Chart two_series_chart() {
  Chart c;
  c.title = "test chart";
  c.opt.width_px = 700;
  c.opt.height_px = 450;
  c.opt.grid_lines = false;
  c.opt.dodge_px = 6.0;
  ChartPanel p;
  p.x.label = "density (%)";
  p.y.label = "metric";
  p.x.ticks = {10, 20, 30, 40};
  p.x.tick_format = "%.0f";
  ChartSeries a;
  a.label = "improved";
  a.color = colors::purple;
  a.x = {10, 20, 30, 40};
  a.y = {1.0, 2.0, 1.5, 3.0};
  a.y_lo = {0.5, 1.5, 1.0, 2.5};
  a.y_hi = {1.5, 2.5, 2.0, 3.5};
  a.line_px = 3.0;
  a.error_px = 3.0;
  a.marker_px = 10.0;
  ChartSeries b = a;
  b.label = "traditional";
  b.color = colors::yellow;
  b.y = {4.0, 4.5, std::numeric_limits<double>::quiet_NaN(), 5.0};  // a missing value at x = 30
  b.y_lo = {3.8, 4.3, std::numeric_limits<double>::quiet_NaN(), 4.8};
  b.y_hi = {4.2, 4.7, std::numeric_limits<double>::quiet_NaN(), 5.2};
  b.marker = MarkerShape::square;
  p.series = {a, b};
  c.panels = {p};
  return c;
}

TEST(Chart, MarkersLinesAndErrorBarsAreDrawnInTheSeriesColours) {
  const Chart c = two_series_chart();
  const ChartLayout L = chart_layout(c);
  const Raster img = raster(c);
  ASSERT_EQ(img.w, 700);
  ASSERT_EQ(img.h, 450);
  const Rgb col[2] = {colors::purple, colors::yellow};
  for (std::size_t s = 0; s < 2; ++s) {
    const auto& se = c.panels[0].series[s];
    for (std::size_t i = 0; i < se.x.size(); ++i) {
      if (std::isnan(se.y[i])) continue;
      // 1. Marker centre.
      const Vec2 q = L.series_pixel(c, 0, s, i);
      EXPECT_TRUE(near_color(img.at(q), col[s])) << "series " << s << " point " << i;
      // Inside the plot box (the automatic range includes every bar end).
      const auto& P = L.panels[0];
      EXPECT_GT(q.x, P.plot_x);
      EXPECT_LT(q.x, P.plot_x + P.plot_w);
      EXPECT_GT(q.y, P.plot_y);
      EXPECT_LT(q.y, P.plot_y + P.plot_h);
      // 2. Error bar: half-way between the marker's edge and the bar's upper end.
      const Vec2 top = P.to_pixel(se.x[i], se.y_hi[i]);
      const Vec2 mid{q.x, 0.5 * (top.y + (q.y - 0.5 * se.marker_px))};
      if (q.y - top.y > se.marker_px) EXPECT_TRUE(near_color(img.at(mid), col[s])) << "bar " << s << " " << i;
    }
    // 3. Line: the middle of the first segment.
    const Vec2 a = L.series_pixel(c, 0, s, 0), b = L.series_pixel(c, 0, s, 1);
    EXPECT_TRUE(near_color(img.at({0.5 * (a.x + b.x), 0.5 * (a.y + b.y)}), col[s])) << "line " << s;
  }
  // 4. The missing value breaks the yellow line: nothing between points 1 and 3
  // at the height of their mean (the purple line passes far below).
  const Vec2 p1 = L.series_pixel(c, 0, 1, 1), p3 = L.series_pixel(c, 0, 1, 3);
  EXPECT_TRUE(near_color(img.at({0.5 * (p1.x + p3.x), 0.5 * (p1.y + p3.y)}), colors::white));
  // 5. The legend shows both colours.
  ASSERT_GT(L.legend_w, 0.0);
  for (std::size_t s = 0; s < 2; ++s) {
    bool seen = false;
    for (int y = static_cast<int>(L.legend_y); y < static_cast<int>(L.legend_y + L.legend_h) && !seen; ++y)
      for (int x = static_cast<int>(L.legend_x); x < static_cast<int>(L.legend_x + L.legend_w) && !seen; ++x)
        seen = near_color(img.at({x + 0.5, y + 0.5}), col[s], 2);
    EXPECT_TRUE(seen) << "legend colour of series " << s;
  }
  // 6. The legend lies right of the plot, which it does not cover.
  EXPECT_GT(L.legend_x, L.panels[0].plot_x + L.panels[0].plot_w);
}

TEST(Chart, DodgeShiftsSeriesApartAndTicksFollowTheRequest) {
  const Chart c = two_series_chart();
  const ChartLayout L = chart_layout(c);
  const Vec2 a = L.series_pixel(c, 0, 0, 0), b = L.series_pixel(c, 0, 1, 0);
  EXPECT_NEAR(b.x - a.x, 6.0, 1e-9);
  const auto& P = L.panels[0];
  ASSERT_EQ(P.x_ticks.size(), 4u);
  EXPECT_EQ(P.x_tick_labels[2], "30");
  // Automatic y ticks: increasing, inside the range, 1-2-5 spaced.
  ASSERT_GE(P.y_ticks.size(), 3u);
  for (std::size_t i = 1; i < P.y_ticks.size(); ++i) {
    EXPECT_GT(P.y_ticks[i], P.y_ticks[i - 1]);
    EXPECT_NEAR(P.y_ticks[i] - P.y_ticks[i - 1], P.y_ticks[1] - P.y_ticks[0], 1e-9);
  }
  EXPECT_GE(P.y_ticks.front(), P.y0);
  EXPECT_LE(P.y_ticks.back(), P.y1);
}

TEST(Chart, FacetsAreLaidOutInAGrid) {
  Chart c = two_series_chart();
  c.panels.push_back(c.panels[0]);
  c.panels.push_back(c.panels[0]);
  c.panels[1].title = "second";
  c.opt.width_px = 1200;
  c.opt.height_px = 800;
  c.opt.columns = 2;
  const ChartLayout L = chart_layout(c);
  ASSERT_EQ(L.panels.size(), 3u);
  EXPECT_GT(L.panels[1].plot_x, L.panels[0].plot_x + L.panels[0].plot_w);  // side by side
  EXPECT_GT(L.panels[2].plot_y, L.panels[0].plot_y + L.panels[0].plot_h);  // next row
  const Raster img = raster(c);
  EXPECT_TRUE(near_color(img.at(L.series_pixel(c, 2, 0, 3)), colors::purple));
}

TEST(Chart, WritesPngAndSvgAtomically) {
  const fs::path dir = fs::temp_directory_path() / ("chargenav_chart_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const Chart c = two_series_chart();
  render_chart(c, (dir / "c.png").string());
  render_chart(c, (dir / "c.SVG").string());
  std::ifstream png(dir / "c.png", std::ios::binary);
  unsigned char magic[8] = {};
  png.read(reinterpret_cast<char*>(magic), 8);
  const unsigned char want[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  EXPECT_TRUE(std::equal(magic, magic + 8, want));
  std::ifstream svg(dir / "c.SVG");
  std::string text((std::istreambuf_iterator<char>(svg)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("<svg"), std::string::npos);
  for (const auto& e : fs::directory_iterator(dir)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();  // no temporary left
  }
  EXPECT_THROW(render_chart(c, (dir / "c.jpg").string()), InvalidInput);
  EXPECT_THROW(render_chart(c, (dir / "missing" / "c.png").string()), ParseError);
  EXPECT_FALSE(fs::exists(dir / "missing"));
  fs::remove_all(dir);
}

TEST(Chart, RejectsBadCharts) {
  Chart c = two_series_chart();
  {
    Chart d = c;
    d.panels.clear();
    EXPECT_THROW(chart_layout(d), InvalidInput);
  }
  {
    Chart d = c;
    d.panels[0].series[0].y.pop_back();
    EXPECT_THROW(chart_layout(d), InvalidInput);
  }
  {
    Chart d = c;
    d.panels[0].series[0].y_hi.clear();
    EXPECT_THROW(chart_layout(d), InvalidInput);
  }
  {
    Chart d = c;
    d.panels[0].x.tick_format = "%s";
    EXPECT_THROW(chart_layout(d), InvalidInput);
  }
  {
    Chart d = c;
    d.panels[0].y.min = 2.0;
    d.panels[0].y.max = 1.0;
    EXPECT_THROW(chart_layout(d), InvalidInput);
  }
  {
    Chart d = c;
    d.opt.width_px = 10;
    EXPECT_THROW(chart_layout(d), InvalidInput);
  }
  // An empty panel (no series) is valid: axes only.
  Chart e = c;
  e.panels[0].series.clear();
  EXPECT_NO_THROW(raster(e));
}

}  // namespace
}  // namespace chargenav
