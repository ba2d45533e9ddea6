#include "chargenav/grid/grid_map.hpp"

#include "chargenav/core/memory.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "chargenav/core/error.hpp"

namespace chargenav {

GridMap::GridMap(int width, int height, double resolution, Vec2 origin)
    : width_(width), height_(height), resolution_(resolution), origin_(origin) {
  if (width <= 0 || height <= 0) {
    throw InvalidInput("map size must be positive, got " + std::to_string(width) + "x" +
                       std::to_string(height));
  }
  if (!(std::isfinite(resolution) && resolution > 0.0)) {
    throw InvalidInput("map resolution must be a positive number of metres per cell, got " +
                       std::to_string(resolution));
  }
  if (!std::isfinite(origin.x) || !std::isfinite(origin.y)) {
    throw InvalidInput("map origin must be finite");
  }
  constexpr long long kMaxCells = 1LL << 30;
  // NB: in 64 bits before anything else: width + 2 overflows int for width > INT_MAX - 2.
  if ((static_cast<long long>(width) + 2) * (static_cast<long long>(height) + 2) > kMaxCells) {
    throw InvalidInput("map of " + std::to_string(width) + "x" + std::to_string(height) +
                       " cells is larger than the supported 2^30 cells");
  }
  detail::assign_zeros(occ_, static_cast<std::size_t>(width + 2) * static_cast<std::size_t>(height + 2));
  const int s = stride();
  for (int x = 0; x < s; ++x) {
    occ_[static_cast<std::size_t>(x)] = 1;
    occ_[static_cast<std::size_t>((height + 1) * s + x)] = 1;
  }
  for (int y = 0; y < height + 2; ++y) {
    occ_[static_cast<std::size_t>(y * s)] = 1;
    occ_[static_cast<std::size_t>(y * s + width + 1)] = 1;
  }
}

std::uint64_t GridMap::next_id() noexcept {
  static std::atomic<std::uint64_t> counter{0};
  return counter.fetch_add(1, std::memory_order_relaxed) + 1;
}

GridMap::GridMap(const GridMap& o)
    : width_(o.width_), height_(o.height_), resolution_(o.resolution_), origin_(o.origin_), occ_(o.occ_) {}

GridMap& GridMap::operator=(const GridMap& o) {
  if (this == &o) return *this;
  width_ = o.width_;
  height_ = o.height_;
  resolution_ = o.resolution_;
  origin_ = o.origin_;
  occ_ = o.occ_;
  id_ = next_id();
  edits_ = 0;
  return *this;
}

GridMap::GridMap(GridMap&& o) noexcept
    : width_(o.width_), height_(o.height_), resolution_(o.resolution_), origin_(o.origin_),
      occ_(std::move(o.occ_)), id_(o.id_), edits_(o.edits_) {
  o.id_ = next_id();
  o.edits_ = 0;
}

GridMap& GridMap::operator=(GridMap&& o) noexcept {
  if (this == &o) return *this;
  width_ = o.width_;
  height_ = o.height_;
  resolution_ = o.resolution_;
  origin_ = o.origin_;
  occ_ = std::move(o.occ_);
  id_ = o.id_;
  edits_ = o.edits_;
  o.id_ = next_id();
  o.edits_ = 0;
  return *this;
}

bool GridMap::operator==(const GridMap& o) const noexcept {
  return width_ == o.width_ && height_ == o.height_ && resolution_ == o.resolution_ && origin_ == o.origin_ &&
         occ_ == o.occ_;
}

void GridMap::set_blocked(Cell c, bool blocked) {
  if (!in_bounds(c)) {
    throw InvalidInput("cell (" + std::to_string(c.x) + "," + std::to_string(c.y) +
                       ") is outside the " + std::to_string(width_) + "x" +
                       std::to_string(height_) + " map");
  }
  occ_[static_cast<std::size_t>(index(c))] = blocked ? 1 : 0;
  ++edits_;
}

Cell GridMap::world_to_cell(Vec2 p) const noexcept {
  const double fx = std::floor((p.x - origin_.x) / resolution_);
  const double fy = std::floor((p.y - origin_.y) / resolution_);
  // Clamp to a safe int range; anything far outside stays out of bounds.
  // NB: NaN is not ordered, so std::clamp would pass it through and the int cast
  // would be undefined behaviour: a NaN coordinate maps to a cell far off the map.
  const auto clampi = [](double v) {
    if (std::isnan(v)) return -1'000'000'000;
    return static_cast<int>(std::clamp(v, -1.0e9, 1.0e9));
  };
  return {clampi(fx), clampi(fy)};
}

std::uint64_t GridMap::fingerprint() const noexcept {
  // FNV-1a style mixing of 8-byte words (a multiply per word), then a final avalanche.
  constexpr std::uint64_t kPrime = 0x100000001b3ULL;
  std::uint64_t h = 0xcbf29ce484222325ULL;
  const auto mix = [&](std::uint64_t w) { h = (h ^ w) * kPrime; };
  std::uint64_t rb = 0, ox = 0, oy = 0;
  std::memcpy(&rb, &resolution_, sizeof rb);
  std::memcpy(&ox, &origin_.x, sizeof ox);
  std::memcpy(&oy, &origin_.y, sizeof oy);
  mix(static_cast<std::uint64_t>(static_cast<std::uint32_t>(width_)) << 32 | static_cast<std::uint32_t>(height_));
  mix(rb);
  mix(ox);
  mix(oy);
  const std::uint8_t* d = occ_.data();
  const std::size_t n = occ_.size();
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    std::uint64_t w;
    std::memcpy(&w, d + i, sizeof w);
    mix(w);
  }
  std::uint64_t tail = 0;
  if (n > i) std::memcpy(&tail, d + i, n - i);
  mix(tail ^ (static_cast<std::uint64_t>(n - i) << 56));
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdULL;
  h ^= h >> 33;
  return h;
}

bool GridMap::contains(Vec2 p) const noexcept {
  const double lx = p.x - origin_.x;
  const double ly = p.y - origin_.y;
  return lx >= 0.0 && ly >= 0.0 && lx < width_ * resolution_ && ly < height_ * resolution_;
}

std::size_t GridMap::obstacle_count() const noexcept {
  std::size_t n = 0;
  for (int y = 0; y < height_; ++y)
    for (int x = 0; x < width_; ++x) n += occ_[static_cast<std::size_t>(index({x, y}))];
  return n;
}

double GridMap::obstacle_ratio() const noexcept {
  return empty() ? 0.0 : static_cast<double>(obstacle_count()) / static_cast<double>(cell_count());
}

std::string endpoint_cell_problem(const LoadedMap& map, Cell c) {
  const GridMap& g = map.grid;
  if (!g.in_bounds(c)) return "is outside the " + std::to_string(g.width()) + "x" + std::to_string(g.height()) + "-cell map";
  if (!g.blocked(c)) return {};
  return map.is_unknown(c) ? "is unknown space (unexplored in the map file; loaded as blocked)" : "is occupied";
}

std::string point_and_cell(Vec2 p, Cell c) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "(%.3f, %.3f) m = cell (%d, %d)", p.x, p.y, c.x, c.y);
  return buf;
}

}  // namespace chargenav
