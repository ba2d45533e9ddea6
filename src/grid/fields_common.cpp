/// The field sources' shared pieces (fields_detail.hpp).
#include <algorithm>
#include <cmath>
#include <mutex>
#include <string>

#include "chargenav/core/error.hpp"
#include "fields_detail.hpp"

namespace chargenav::detail {

/// NB: FFTW's planner (plan creation and destruction) is not thread-safe;
/// fftw_execute on distinct plans is. Every plan in chargenav goes through this.
std::mutex& fftw_planner_mutex() {
  static std::mutex m;
  return m;
}

/// Half-widths of the lattice disc dx^2+dy^2 <= lim_sq: half[dy] for dy = 0..R.
std::vector<int> disc_half_widths(std::int64_t lim_sq) {
  const auto r = static_cast<int>(isqrt(lim_sq));
  std::vector<int> half(static_cast<std::size_t>(r) + 1);
  for (int dy = 0; dy <= r; ++dy)
    half[static_cast<std::size_t>(dy)] = static_cast<int>(isqrt(lim_sq - static_cast<std::int64_t>(dy) * dy));
  return half;
}

/// Lattice cells in the full disc dx^2+dy^2 <= lim_sq.
std::int64_t disc_cells(std::int64_t lim_sq) {
  const std::int64_t r = isqrt(lim_sq);
  std::int64_t n = 0;
  for (std::int64_t dy = -r; dy <= r; ++dy) n += 2 * isqrt(lim_sq - dy * dy) + 1;
  return n;
}

/// The padded-layout vector of a map, all zero (borders included).
std::vector<double> zero_padded(const GridMap& map) {
  std::vector<double> v;
  detail::assign_zeros(v, map.padded_size());
  return v;
}

std::vector<Cell> checked_update_cells(const GridMap& map, std::size_t field_size, int field_stride,
                                       std::span<const Cell> cells, const char* what) {
  // 1. The field's layout.
  if (field_size != map.padded_size() || field_stride != map.stride())
    throw InvalidInput(std::string(what) + "::update: the field was computed for another map size (padded size " +
                       std::to_string(field_size) + ", this " + std::to_string(map.width()) + "x" +
                       std::to_string(map.height()) + " map's is " + std::to_string(map.padded_size()) + ")");
  // 2. The cells: in the map, blocked, each once.
  std::vector<Cell> out(cells.begin(), cells.end());
  for (Cell c : out) {
    if (!map.in_bounds(c) || !map.blocked(c))
      throw InvalidInput(std::string(what) + "::update: new obstacle cell (" + std::to_string(c.x) + "," +
                         std::to_string(c.y) + ") must be an obstacle cell of the " + std::to_string(map.width()) +
                         "x" + std::to_string(map.height()) + " map after the change");
  }
  std::sort(out.begin(), out.end(), [](Cell a, Cell b) { return a.y != b.y ? a.y < b.y : a.x < b.x; });
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

/// Cost of the compact-kernel FFT path (one forward + one inverse), for `automatic`.
double engine_cost(const GridMap& map, int ex, int ey, bool single) {
  const double n = detail::MaskSpectrum<double>::padded_cells(map, ex, ey);
  return (single ? 0.6 : 1.0) * (6.0 * n * std::log2(std::max(n, 2.0)) + 4.0 * n);
}

detail::EvenKernel disc_kernel(const GridMap& map, std::int64_t lim_sq) {
  detail::EvenKernel k;
  const auto r = static_cast<int>(isqrt(lim_sq));
  k.ex = std::min(r, map.width() - 1);
  k.ey = std::min(r, map.height() - 1);
  k.table.assign(static_cast<std::size_t>(k.ex + 1) * static_cast<std::size_t>(k.ey + 1), 0.0);
  for (int dy = 0; dy <= k.ey; ++dy)
    for (int dx = 0; dx <= k.ex; ++dx)
      if (static_cast<std::int64_t>(dx) * dx + static_cast<std::int64_t>(dy) * dy <= lim_sq)
        k.table[static_cast<std::size_t>(dy) * static_cast<std::size_t>(k.ex + 1) + dx] = 1.0;
  return k;
}

}  // namespace chargenav::detail
