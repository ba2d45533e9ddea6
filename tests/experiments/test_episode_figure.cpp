// Episode figures from the typed trace (include/chargenav/experiments/episode_figure.hpp),
// cross-checked against the same episode's JSON trace (what the figures were drawn
// from before: docs/simulation.md, "Trace schema").
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "chargenav/experiments/episode_figure.hpp"
#include "chargenav/sim/scenario.hpp"
#include "render/cairo_kit.hpp"
#include "sim/sim_json.hpp"

using namespace chargenav;

namespace {

Scenario paper_scenario(const std::string& name) {
  return load_scenario(std::string(CHARGENAV_SOURCE_DIR) + "/data/scenarios/" + name);
}

/// |a - b| within the JSON's rounding (TraceOptions::decimals = 4).
void expect_near_json(Vec2 a, const nlohmann::json& b, const std::string& what) {
  EXPECT_NEAR(a.x, b[0].get<double>(), 0.51e-4) << what;
  EXPECT_NEAR(a.y, b[1].get<double>(), 0.51e-4) << what;
}

struct Episode {
  Scenario sc;
  EpisodeTrace trace;
  nlohmann::json json;
  GridMap truth;
  explicit Episode(const std::string& file, void (*edit)(Scenario&) = nullptr) : sc(paper_scenario(file)) {
    if (edit) edit(sc);
    run_episode(sc, sc.options(Preset::improved), sc.seed, &trace);
    json = trace_json(trace);
    truth = sc.truth();
  }
};

}  // namespace

TEST(EpisodeFigure, DrawsWhatTheJsonTraceHolds) {
  for (const char* file : {"paper_unknown.yaml", "paper_moving.yaml"}) {
    SCOPED_TRACE(file);
    const Episode e(file);
    const Figure f = episode_figure(e.trace, e.truth, "t");
    const nlohmann::json& j = e.json;
    EXPECT_EQ(f.map, &e.truth);
    // Global plans dashed, then the driven path: every step's pose and the final one.
    const auto& plans = j.at("global_paths");
    ASSERT_EQ(f.paths.size(), plans.size() + 1);
    for (std::size_t i = 0; i < plans.size(); ++i) {
      EXPECT_TRUE(f.paths[i].dashed);
      const auto& pts = plans[i].at("path");
      ASSERT_EQ(f.paths[i].points.size(), pts.size());
      for (std::size_t k = 0; k < pts.size(); ++k) expect_near_json(f.paths[i].points[k], pts[k], "plan point");
    }
    const PathLayer& driven = f.paths.back();
    EXPECT_FALSE(driven.dashed);
    const auto& steps = j.at("steps");
    ASSERT_EQ(driven.points.size(), steps.size() + 1);
    for (std::size_t k = 0; k < steps.size(); ++k) expect_near_json(driven.points[k], steps[k].at("pose"), "pose");
    expect_near_json(driven.points.back(), j.at("final").at("pose"), "final pose");
    // Unknown obstacles as one grey cell layer over the map, start and goal marked.
    const auto& unknown = j.at("unknown_cells");
    if (unknown.empty()) {
      EXPECT_TRUE(f.cells.empty());
    } else {
      ASSERT_EQ(f.cells.size(), 1u);
      EXPECT_EQ(f.cells[0].color, colors::unknown_grey);
      ASSERT_EQ(f.cells[0].cells.size(), unknown.size());
      for (std::size_t k = 0; k < unknown.size(); ++k)
        EXPECT_EQ(f.cells[0].cells[k], (Cell{unknown[k][0].get<int>(), unknown[k][1].get<int>()}));
    }
    ASSERT_EQ(f.markers.size(), 2u);
    expect_near_json(f.markers[0].at, steps.at(0).at("pose"), "start");
    expect_near_json(f.markers.back().at, plans.at(0).at("path").back(), "goal");
    // One track and one shape per moving obstacle where it was last traced, its side or
    // diameter twice the scenario's size (a half side or a radius).
    const auto& specs = j.at("moving_obstacles");
    ASSERT_EQ(f.tracks.size(), specs.size());
    ASSERT_EQ(f.moving.size(), specs.size());
    for (std::size_t k = 0; k < specs.size(); ++k) {
      ASSERT_EQ(f.tracks[k].points.size(), steps.size());
      expect_near_json(f.moving[k].center, steps.back().at("moving")[k], "moving obstacle");
      EXPECT_DOUBLE_EQ(f.moving[k].side_m, 2.0 * specs[k].at("size").get<double>());
      EXPECT_EQ(f.moving[k].disc, specs[k].at("shape") == "circle");
    }
    EXPECT_EQ(f.opt.x_label, "x [m]");
    EXPECT_EQ(f.opt.y_label, "y [m]");
    EXPECT_EQ(f.opt.axis_units, AxisUnits::metres);
    EXPECT_NO_THROW(figure_layout(f));
  }
}

TEST(EpisodeFigure, AnEmptyTraceDrawsOnlyTheMap) {
  EpisodeTrace t;
  const GridMap m(8, 6, 0.5);
  const Figure f = episode_figure(t, m, "empty");
  ASSERT_EQ(f.paths.size(), 1u);  // the driven path: the final pose alone
  EXPECT_EQ(f.paths[0].points.size(), 1u);
  EXPECT_TRUE(f.markers.empty());
  EXPECT_TRUE(f.moving.empty());
  EXPECT_NO_THROW(figure_layout(f));
}

namespace {

/// The figure rendered (render_to_pixels) with its layout, read back by world point.
struct Rendered {
  FigureLayout L;
  int w = 0, h = 0;
  std::vector<std::uint32_t> px;
  explicit Rendered(const Figure& f) : L(figure_layout(f)) { px = render_to_pixels(f, w, h); }
  std::uint32_t at_px(Vec2 p) const {
    const int i = static_cast<int>(std::floor(p.x)), j = static_cast<int>(std::floor(p.y));
    if (i < 0 || j < 0 || i >= w || j >= h) return 0;
    return px[static_cast<std::size_t>(j) * static_cast<std::size_t>(w) + static_cast<std::size_t>(i)];
  }
  std::uint32_t at(Vec2 world) const { return at_px(L.to_pixel(world)); }
};

/// Max channel difference between a pixel and a colour (0..255).
int diff(std::uint32_t p, Rgb c) {
  const int r = static_cast<int>((p >> 16) & 0xFF), g = static_cast<int>((p >> 8) & 0xFF), b = static_cast<int>(p & 0xFF);
  const auto ch = [](double v) { return static_cast<int>(std::lround(255.0 * v)); };
  return std::max({std::abs(r - ch(c.r)), std::abs(g - ch(c.g)), std::abs(b - ch(c.b))});
}

/// paper_moving with its second obstacle a walker (a circle pedestrian of radius 0.45 m).
void with_walker(Scenario& sc) {
  WorldSpec w = *sc.world;
  ASSERT_GE(w.moving.size(), 2u);
  w.moving[1].shape = ObstacleShape::circle;
  w.moving[1].kind = MovingKind::pedestrian;
  w.moving[1].size = 0.45;
  sc.set_world(std::move(w));
}

}  // namespace

// Issue 23: figures drew a moving obstacle's `size` (a half side or a radius) as its
// side, walkers as squares. Read back from the rendered pixels: just inside the true
// outline is the obstacle's fill, just outside is not; a disc's bounding-square corner
// is not filled (a square's is).
TEST(EpisodeFigure, MovingObstaclesAtTheirTrueSizeAndShapeInThePixels) {
  const Episode e("paper_moving.yaml", &with_walker);
  Figure f = episode_figure(e.trace, e.truth, "t");
  f.opt.width_px = f.opt.height_px = 2400;  // obstacles of 0.3 m over 20+ px
  const Rendered img(f);
  ASSERT_GE(f.moving.size(), 4u);
  int discs = 0;
  for (std::size_t k = 0; k < f.moving.size(); ++k) {
    SCOPED_TRACE("moving obstacle " + std::to_string(k));
    const MovingObstacleSpec& spec = e.sc.world->moving.at(static_cast<std::size_t>(e.trace.moving_spec.at(k)));
    const Vec2 c = f.moving[k].center;
    const double r = spec.size;  // radius or half side (m)
    const double px = img.L.px_per_m;
    ASSERT_GT(r * px, 8.0) << "too small to sample";
    const double in = r - 2.5 / px, out = r + 2.5 / px;  // 2.5 px inside / outside the true outline
    for (const Vec2 d : {Vec2{1, 0}, Vec2{-1, 0}, Vec2{0, 1}, Vec2{0, -1}}) {
      EXPECT_LE(diff(img.at({c.x + in * d.x, c.y + in * d.y}), colors::moving_yellow), 3) << "inside the true outline";
      EXPECT_GT(diff(img.at({c.x + out * d.x, c.y + out * d.y}), colors::moving_yellow), 40) << "outside the true outline";
    }
    // The corner region of the bounding square: filled for a square, not for a disc.
    const double corner = 0.9 * r;
    const std::uint32_t q = img.at({c.x + corner, c.y + corner});
    if (spec.shape == ObstacleShape::circle) {
      ++discs;
      EXPECT_GT(diff(q, colors::moving_yellow), 40) << "a walker drawn as a square";
    } else {
      EXPECT_LE(diff(q, colors::moving_yellow), 3) << "a square drawn round";
    }
  }
  EXPECT_EQ(discs, 1);
  // The walker has its own legend entry, a disc.
  bool walker = false;
  for (const LegendEntry& le : figure_legend(f)) walker = walker || (le.kind == "disc" && le.label == "walker");
  EXPECT_TRUE(walker);
}

// Unknown obstacles grey, known ones black, in the pixels at the cells' centres; every
// layer drawn has a legend entry of its kind and colour, and the legend's swatches in the
// image are those colours.
TEST(EpisodeFigure, UnknownCellsGreyKnownBlackAndALegendEntryForEveryLayer) {
  for (const char* file : {"paper_unknown.yaml", "paper_moving.yaml"}) {
    SCOPED_TRACE(file);
    const Episode e(file, std::string(file) == "paper_moving.yaml" ? &with_walker : nullptr);
    const Figure f = episode_figure(e.trace, e.truth, "t");
    const Rendered img(f);
    // 1. Cells, where no path or marker covers their centre.
    auto covered = [&](Vec2 w) {
      const Vec2 p = img.L.to_pixel(w);
      for (const PathLayer& l : f.paths)
        for (Vec2 q : l.points) {
          const Vec2 s = img.L.to_pixel(q);
          if (std::hypot(s.x - p.x, s.y - p.y) < 6.0) return true;
        }
      for (const Marker& m : f.markers) {
        const Vec2 s = img.L.to_pixel(m.at);
        if (std::hypot(s.x - p.x, s.y - p.y) < m.size_px) return true;
      }
      return false;
    };
    int grey = 0, black = 0;
    for (const Cell& c : e.sc.world->unknown_cells) {
      if (covered(e.truth.cell_center(c))) continue;
      EXPECT_LE(diff(img.at(e.truth.cell_center(c)), colors::unknown_grey), 3) << "unknown cell " << c.x << "," << c.y;
      ++grey;
    }
    EXPECT_EQ(grey > 0, !e.sc.world->unknown_cells.empty());
    for (int y = 0; y < e.sc.world->known.height(); ++y)
      for (int x = 0; x < e.sc.world->known.width(); ++x) {
        const Vec2 w = e.truth.cell_center({x, y});
        if (!e.sc.world->known.blocked({x, y}) || covered(w)) continue;
        const Vec2 p = img.L.to_pixel(w);
        if (p.x < img.L.plot_x || p.y < img.L.plot_y || p.x >= img.L.plot_x + img.L.plot_w ||
            p.y >= img.L.plot_y + img.L.plot_h)
          continue;
        EXPECT_LE(diff(img.at(w), colors::black), 3) << "known obstacle " << x << "," << y;
        ++black;
      }
    EXPECT_GT(black, 10);
    // 2. A legend entry for every layer drawn: its kind and colour.
    const std::vector<LegendEntry> legend = figure_legend(f);
    auto has = [&](const std::string& kind, Rgb color) {
      for (const LegendEntry& le : legend)
        if (le.kind == kind && le.color == color && !le.label.empty()) return true;
      return false;
    };
    EXPECT_TRUE(has("obstacles", colors::black));
    for (const CellLayer& l : f.cells) EXPECT_TRUE(has("cells", l.color)) << "no legend entry for the unknown cells";
    for (const PathLayer& l : f.paths) EXPECT_TRUE(has("line", l.color)) << "a path without a legend entry";
    for (const PathLayer& l : f.tracks) EXPECT_TRUE(has("line", l.color)) << "a track without a legend entry";
    for (const FigureSquare& s : f.moving) EXPECT_TRUE(has(s.disc ? "disc" : "square", s.fill));
    for (const Marker& m : f.markers) EXPECT_TRUE(has("marker", m.color));
    // 3. The legend as drawn: each swatch of a filled kind shows its colour.
    ASSERT_GT(img.L.legend_h, 0.0);
    const double row = 1.55 * f.opt.font_px;
    for (std::size_t k = 0; k < legend.size(); ++k) {
      const LegendEntry& le = legend[k];
      if (le.kind != "obstacles" && le.kind != "cells" && le.kind != "square" && le.kind != "disc") continue;
      const Vec2 sw{img.L.legend_x + detail::kPad + 0.5 * detail::kSampleW,
                    img.L.legend_y + 0.5 * detail::kPad + (static_cast<double>(k) + 0.5) * row};
      EXPECT_LE(diff(img.at_px(sw), le.color), 3) << "legend swatch of '" << le.label << "'";
    }
  }
}
