/// The simulator's ideal static sensor (include/chargenav/sim/unknown_obstacles.hpp).
#include "chargenav/sim/unknown_obstacles.hpp"

#include "chargenav/core/error.hpp"
#include "chargenav/fusion/sensing.hpp"

namespace chargenav {

namespace {
void check_same_geometry(const GridMap& known, const GridMap& truth) {
  if (known.width() != truth.width() || known.height() != truth.height() ||
      known.resolution() != truth.resolution() || !(known.origin() == truth.origin()))
    throw InvalidInput("unknown obstacles: the known map's size, resolution and origin must match the true map's");
}
}  // namespace

UnknownObstacleSensor::UnknownObstacleSensor(const GridMap& known, const GridMap& truth)
    : geometry_(known.width(), known.height(), known.resolution(), known.origin()) {
  check_same_geometry(known, truth);
  for (int y = 0; y < known.height(); ++y)
    for (int x = 0; x < known.width(); ++x)
      if (truth.blocked(Cell{x, y}) && known.is_free(Cell{x, y})) pending_.push_back(Cell{x, y});
}

std::span<const Cell> UnknownObstacleSensor::sense(Vec2 from, double range) {
  seen_.clear();
  std::size_t keep = 0;
  for (std::size_t i = 0; i < pending_.size(); ++i) {
    const Cell c = pending_[i];
    if (cell_in_range(geometry_, c, from, range)) seen_.push_back(c);
    else pending_[keep++] = c;
  }
  pending_.resize(keep);
  return seen_;
}

}  // namespace chargenav
