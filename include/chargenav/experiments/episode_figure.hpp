#pragma once
/// One closed-loop episode drawn from its typed trace (sim/episode.hpp's
/// EpisodeTrace): the paper's Figures 8 and 9, and `chargenav simulate --figure`.
#include <string>

#include "chargenav/grid/grid_map.hpp"
#include "chargenav/render/figure.hpp"
#include "chargenav/sim/episode.hpp"

namespace chargenav {

/// The episode on `map` (usually the scenario's true map, Scenario::truth()): known
/// obstacles black, the unknown obstacles (blocked in `map`, not in the planner's map)
/// grey, the global paths dashed (the first blue, re-plans cyan), the driven path solid
/// red, each moving obstacle's track in orange with its shape where it was last traced
/// at its true size (a square of side 2 * size, a circle of diameter 2 * size: the
/// scenario's size is a half side or a radius; pedestrians labelled "walker"), a start
/// triangle at the first traced pose and a goal circle at the end of the first global
/// path, every layer in the legend, metre axes captioned "x [m]" / "y [m]". The view is
/// the mapped area around what is drawn (content_view). The figure points at `map`,
/// which must outlive it.
Figure episode_figure(const EpisodeTrace& trace, const GridMap& map, const std::string& title);

}  // namespace chargenav
