#pragma once
/// One closed-loop episode drawn from its typed trace (sim/episode.hpp's
/// EpisodeTrace): the paper's Figures 8 and 9, and `chargenav simulate --figure`.
#include <string>

#include "chargenav/grid/grid_map.hpp"
#include "chargenav/render/figure.hpp"
#include "chargenav/sim/episode.hpp"

namespace chargenav {

/// The episode on `map` (usually the scenario's true map, Scenario::truth()): the
/// global paths dashed (the first blue, re-plans cyan), the driven path solid red,
/// the unknown obstacles marked with red crosses, each moving obstacle's track in
/// orange with a yellow square where it was last traced, a start triangle at the
/// first traced pose and a goal circle at the end of the first global path. The view
/// is the mapped area around what is drawn (content_view). The figure points at
/// `map`, which must outlive it.
Figure episode_figure(const EpisodeTrace& trace, const GridMap& map, const std::string& title);

}  // namespace chargenav
