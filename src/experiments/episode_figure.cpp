#include "chargenav/experiments/episode_figure.hpp"

namespace chargenav {

Figure episode_figure(const EpisodeTrace& tr, const GridMap& map, const std::string& title) {
  Figure f;
  f.map = &map;
  f.title = title;
  // 1. Unknown obstacles (in the true world, not in the planning map) are drawn in
  //    the map like the others; crosses show the reader which they are.
  for (const Cell& c : tr.scenario.unknown_cells)
    f.markers.push_back({map.cell_center(c), MarkerShape::cross, colors::red, 8.0, colors::red, 1.2, ""});
  // 2. Every global plan, dashed.
  for (std::size_t i = 0; i < tr.plans.size(); ++i) {
    PathLayer l;
    l.points = tr.plans[i].plan.path;
    l.color = i == 0 ? colors::blue : colors::cyan;
    l.dashed = true;
    l.width_px = 2.0;
    l.label = i == 0 ? "global path (A*)" : (i == 1 ? "re-planned global path" : "");
    f.paths.push_back(std::move(l));
  }
  // 3. The driven path and the moving obstacles' tracks, step by step.
  PathLayer driven;
  driven.color = colors::red;
  driven.width_px = 2.5;
  driven.label = "driven path (DWA)";
  std::vector<PathLayer> tracks;
  for (const TraceStep& s : tr.steps) {
    driven.points.push_back(s.pose.position());
    if (tracks.size() < s.moving.size()) tracks.resize(s.moving.size());
    for (std::size_t k = 0; k < s.moving.size(); ++k) tracks[k].points.push_back(s.moving[k].position);
  }
  driven.points.push_back(tr.final_pose.position());
  f.paths.push_back(std::move(driven));
  for (std::size_t k = 0; k < tracks.size(); ++k) {
    tracks[k].color = colors::orange;
    tracks[k].width_px = 1.2;
    tracks[k].label = k == 0 ? "moving obstacle track" : "";
    if (tracks[k].points.empty()) continue;
    // NB: the square's side is the spec's size, as the figures have always drawn it.
    const double size =
        k < tr.moving_spec.size() ? tr.scenario.moving.at(static_cast<std::size_t>(tr.moving_spec[k])).size : 1.0;
    // The obstacle where it was last seen in the trace, as in Fig. 9.
    f.moving.push_back(
        {tracks[k].points.back(), size, colors::moving_yellow, colors::orange, 1.0, k == 0 ? "moving obstacle" : ""});
    f.tracks.push_back(tracks[k]);
  }
  // 4. Start and goal markers, axes and view.
  if (!tr.steps.empty()) f.markers.push_back(start_marker(tr.steps.front().pose.position()));
  if (!tr.plans.empty() && !tr.plans.front().plan.path.empty())
    f.markers.push_back(goal_marker(tr.plans.front().plan.path.back()));
  if (map.width() > 64 || map.height() > 64) f.opt.axis_units = AxisUnits::metres;
  // The mapped area, not the unknown space around it (SLAM maps; paper maps: all of it).
  std::vector<Vec2> drawn;
  for (const PathLayer& l : f.paths) drawn.insert(drawn.end(), l.points.begin(), l.points.end());
  f.opt.view = content_view(map, drawn);
  return f;
}

}  // namespace chargenav
