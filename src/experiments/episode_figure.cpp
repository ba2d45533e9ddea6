#include "chargenav/experiments/episode_figure.hpp"

namespace chargenav {

Figure episode_figure(const EpisodeTrace& tr, const GridMap& map, const std::string& title) {
  Figure f;
  f.map = &map;
  f.title = title;
  // 1. The map: known obstacles black; unknown obstacles (in the true world, not in the
  //    planner's map; `map` has them blocked) grey over them, so the reader sees which
  //    obstacles the robot had to discover.
  f.opt.obstacle_label = "obstacle (in the map)";
  std::vector<Cell> unknown;
  if (tr.world)
    for (const Cell& c : tr.world->unknown_cells)
      if (map.in_bounds(c)) unknown.push_back(c);
  if (!unknown.empty()) f.cells.push_back({std::move(unknown), colors::unknown_grey, "unknown obstacle (not in the map)"});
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
    // The obstacle where it was last seen in the trace, as in Fig. 9, at its true size
    // and shape: the scenario's `size` is a circle's radius or a square's half side
    // (sim/world.hpp, MovingObstacleSpec), so the drawn side or diameter is twice it.
    FigureSquare sq{tracks[k].points.back(), 0.6, colors::moving_yellow, colors::orange, 1.0, ""};
    sq.disc = true;
    sq.label = "moving obstacle";
    if (tr.world && k < tr.moving_spec.size()) {
      const MovingObstacleSpec& spec = tr.world->moving.at(static_cast<std::size_t>(tr.moving_spec[k]));
      sq.side_m = 2.0 * spec.size;
      sq.disc = spec.shape == ObstacleShape::circle;
      sq.label = spec.kind == MovingKind::pedestrian ? "walker" : "moving obstacle";
    }
    f.moving.push_back(sq);
    f.tracks.push_back(tracks[k]);
  }
  // 4. Start and goal markers, axes in metres, the view.
  if (!tr.steps.empty()) f.markers.push_back(start_marker(tr.steps.front().pose.position()));
  if (!tr.plans.empty() && !tr.plans.front().plan.path.empty())
    f.markers.push_back(goal_marker(tr.plans.front().plan.path.back()));
  f.opt.axis_units = AxisUnits::metres;
  f.opt.x_label = "x [m]";
  f.opt.y_label = "y [m]";
  // The mapped area, not the unknown space around it (SLAM maps; paper maps: all of it).
  std::vector<Vec2> drawn;
  for (const PathLayer& l : f.paths) drawn.insert(drawn.end(), l.points.begin(), l.points.end());
  f.opt.view = content_view(map, drawn);
  return f;
}

}  // namespace chargenav
