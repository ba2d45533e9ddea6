// Episode figures from the typed trace (include/chargenav/experiments/episode_figure.hpp),
// cross-checked against the same episode's JSON trace (what the figures were drawn
// from before: docs/simulation.md, "Trace schema").
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <string>

#include "chargenav/experiments/episode_figure.hpp"
#include "chargenav/sim/scenario.hpp"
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
  explicit Episode(const std::string& file) : sc(paper_scenario(file)) {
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
    // Unknown obstacles crossed, start and goal marked.
    const auto& unknown = j.at("unknown_cells");
    ASSERT_EQ(f.markers.size(), unknown.size() + 2);
    for (std::size_t k = 0; k < unknown.size(); ++k) {
      EXPECT_EQ(f.markers[k].shape, MarkerShape::cross);
      EXPECT_EQ(f.markers[k].at, e.truth.cell_center({unknown[k][0].get<int>(), unknown[k][1].get<int>()}));
    }
    expect_near_json(f.markers[unknown.size()].at, steps.at(0).at("pose"), "start");
    expect_near_json(f.markers.back().at, plans.at(0).at("path").back(), "goal");
    // One track and one square per moving obstacle, the square where it was last traced.
    const auto& specs = j.at("moving_obstacles");
    ASSERT_EQ(f.tracks.size(), specs.size());
    ASSERT_EQ(f.moving.size(), specs.size());
    for (std::size_t k = 0; k < specs.size(); ++k) {
      ASSERT_EQ(f.tracks[k].points.size(), steps.size());
      expect_near_json(f.moving[k].center, steps.back().at("moving")[k], "moving obstacle");
      EXPECT_DOUBLE_EQ(f.moving[k].side_m, specs[k].at("size").get<double>());
    }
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
