/// ObstacleDensity (grid/fields.hpp, SPEC Eq. 7): exact obstacle counts by direct
/// row-prefix counting or the FFT engine (single precision when its error bound
/// allows, checked), and local updates.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <numbers>
#include <string>
#include <vector>

#include "chargenav/core/error.hpp"
#include "fields_detail.hpp"

namespace chargenav {

using namespace detail;

std::vector<double> DensityValues::to_vector() const {
  std::vector<double> v(n_);
  for (std::size_t i = 0; i < n_; ++i) v[i] = (*this)[i];
  return v;
}

namespace detail {

DensitySetup density_setup(const GridMap& map, const DensityOptions& opt) {
  const double radius_m = opt.radius_m;
  if (!(std::isfinite(radius_m) && radius_m > 0.0)) {
    throw InvalidInput("obstacle density radius (DensityOptions.radius_m / density_radius_m, SPEC Eq. 7) must be a "
                       "positive finite distance in m, got " +
                       std::to_string(radius_m));
  }
  DensitySetup s;
  if (map.empty()) return s;
  const double res = map.resolution();
  s.scale = res * res / (std::numbers::pi * radius_m * radius_m);
  s.lim_sq = radius_limit_sq(radius_m, res, map.width(), map.height());
  s.r = static_cast<int>(isqrt(s.lim_sq));
  if (opt.outside_is_obstacle) {
    if (radius_m / res > static_cast<double>(kMaxFullRadiusCells))
      throw InvalidInput("DensityOptions.radius_m must be at most " + std::to_string(kMaxFullRadiusCells) +
                         " cells with outside_is_obstacle, got " + std::to_string(radius_m));
    s.full_cells = disc_cells(radius_full_sq(radius_m, res));
  }
  return s;
}

/// Estimate of the single-precision FFT error of a count: eps log2(P) ||a||_2 ||k||_2
/// (the root-mean-square growth of FFT round-off; a = the transformed mask minus its
/// mean, ||a||^2 = ones (1 - ones/P)). Single precision only when it is <= 0.125.
/// NB: an estimate, not a proof: on the 1.7 M-cell warehouse it is 0.05 while the
/// largest measured distance of a float result to its integer is 6e-4; the sinks
/// also check that distance (<= 0.25, else the counts are redone in double).
bool counts_fit_single(const GridMap& map, const DensitySetup& s, double ones) {
  const detail::EvenKernel k = disc_kernel(map, s.lim_sq);
  double kc = 0.0;
  for (std::size_t i = 0; i < k.table.size(); ++i) {
    const std::size_t dx = i % static_cast<std::size_t>(k.ex + 1);
    const std::size_t dy = i / static_cast<std::size_t>(k.ex + 1);
    kc += (dx == 0 ? 1.0 : 2.0) * (dy == 0 ? 1.0 : 2.0) * k.table[i];
  }
  const double p = detail::MaskSpectrum<float>::padded_cells(map, k.ex, k.ey);
  const double a2 = std::max(ones, 1.0) * std::max(1.0 - ones / p, 1e-3);
  const double estimate = 6e-8 * std::log2(p) * std::sqrt(a2 * kc);
  return estimate <= 0.125;
}

FieldMethod resolve_density_method(const GridMap& map, const DensitySetup& s, FieldMethod m) {
  if (m != FieldMethod::automatic) return m;
  const double direct_cost = 3.0 * static_cast<double>(map.width()) * map.height() * (2.0 * s.r + 1.0);
  const double fft = engine_cost(map, std::min(s.r, map.width() - 1), std::min(s.r, map.height() - 1), true);
  return direct_cost <= fft ? FieldMethod::direct : FieldMethod::fft;
}

double mask_ones(const GridMap& map, bool outside) {
  const auto obs = static_cast<double>(count_obstacles(map));
  return outside ? static_cast<double>(map.cell_count()) - obs : obs;
}

}  // namespace detail

namespace {

void density_direct(const GridMap& map, const DensitySetup& s, bool outside, std::uint32_t* out) {
  const int w = map.width();
  const int h = map.height();
  const int ms = map.stride();
  const std::vector<int> half = disc_half_widths(s.lim_sq);
  const int r = s.r;
  // Exact integer counts from per-row prefix sums over the disc's row spans. The
  // prefix rows of the 2R+1 source rows around the current output row live in a
  // ring buffer (O(R*W) memory instead of O(W*H)). outside: count = (cells of the
  // full disc) - (free in-map cells of the disc).
  const int nrows = std::min(2 * r + 1, h);
  const auto pw = static_cast<std::size_t>(w) + 1;
  std::vector<std::int32_t> ring(static_cast<std::size_t>(nrows) * pw);
  std::vector<int> slot_row(static_cast<std::size_t>(nrows), -1);
  const std::uint8_t* occ = map.occupancy();
  auto prefix_of = [&](int row) -> const std::int32_t* {
    const auto slot = static_cast<std::size_t>(row % nrows);
    std::int32_t* p = ring.data() + slot * pw;
    if (slot_row[slot] != row) {
      const std::uint8_t* o = occ + static_cast<std::size_t>((row + 1) * ms + 1);
      p[0] = 0;
      for (int i = 0; i < w; ++i) p[i + 1] = p[i] + (o[i] != 0 ? 1 : 0);
      slot_row[slot] = row;
    }
    return p;
  };
  std::vector<std::int64_t> count(static_cast<std::size_t>(w));
  for (int y = 0; y < h; ++y) {
    std::fill(count.begin(), count.end(), 0);
    const int s_lo = std::max(0, y - r);
    const int s_hi = std::min(h - 1, y + r);
    for (int sr = s_lo; sr <= s_hi; ++sr) {
      const std::int32_t* p = prefix_of(sr);
      const int hw = half[static_cast<std::size_t>(std::abs(sr - y))];
      for (int x = 0; x < w; ++x) {
        const int a = std::max(0, x - hw);
        const int b = std::min(w, x + hw + 1);
        const std::int32_t obs = p[b] - p[a];
        count[static_cast<std::size_t>(x)] += outside ? (b - a) - obs : obs;
      }
    }
    std::uint32_t* row = out + static_cast<std::size_t>((y + 1) * ms + 1);
    for (int x = 0; x < w; ++x) {
      const std::int64_t c = count[static_cast<std::size_t>(x)];
      row[x] = static_cast<std::uint32_t>(outside ? s.full_cells - c : c);
    }
  }
}

/// FFT counts in the given precision; false when the rounding check failed.
template <class Real>
bool density_fft(const GridMap& map, const DensitySetup& s, bool outside, std::uint32_t* out) {
  const detail::EvenKernel k = disc_kernel(map, s.lim_sq);
  const auto kind = outside ? detail::MaskKind::free_cells : detail::MaskKind::obstacles;
  detail::MaskSpectrum<Real> spec(map, kind, k.ex, k.ey);
  double max_dev = 0.0;
  spec.convolve(k, true, density_sink<Real>(map, s, kind, out, max_dev));
  return max_dev <= 0.25;
}

}  // namespace

ObstacleDensity ObstacleDensity::compute(const GridMap& map, double radius_m) {
  return compute(map, DensityOptions{radius_m, FieldMethod::automatic, false});
}

ObstacleDensity ObstacleDensity::compute(const GridMap& map, double radius_m, FieldMethod method) {
  return compute(map, DensityOptions{radius_m, method, false});
}

ObstacleDensity ObstacleDensity::compute(const GridMap& map, const DensityOptions& opt) {
  const DensitySetup s = density_setup(map, opt);
  ObstacleDensity od;
  od.stride_ = map.stride();
  od.options_ = opt;
  od.scale_ = s.scale;
  if (map.empty()) return od;
  detail::assign_zeros(od.counts_, map.padded_size());
  const FieldMethod method = resolve_density_method(map, s, opt.method);
  if (method == FieldMethod::direct) {
    density_direct(map, s, opt.outside_is_obstacle, od.counts_.data());
    return od;
  }
  const bool single = counts_fit_single(map, s, mask_ones(map, opt.outside_is_obstacle));
  if (single && density_fft<float>(map, s, opt.outside_is_obstacle, od.counts_.data())) return od;
  if (!density_fft<double>(map, s, opt.outside_is_obstacle, od.counts_.data()))
    density_direct(map, s, opt.outside_is_obstacle, od.counts_.data());
  return od;
}

void ObstacleDensity::update(const GridMap& map, std::span<const Cell> new_obstacles) {
  const std::vector<Cell> cells = checked_update_cells(map, counts_.size(), stride_, new_obstacles, "ObstacleDensity");
  if (cells.empty()) return;
  const DensitySetup s = density_setup(map, options_);
  const std::vector<int> half = disc_half_widths(s.lim_sq);
  const int w = map.width();
  const int h = map.height();
  const int ms = map.stride();
  const int r = s.r;
  for (Cell o : cells) {
    for (int y = std::max(0, o.y - r); y <= std::min(h - 1, o.y + r); ++y) {
      const int hw = half[static_cast<std::size_t>(std::abs(y - o.y))];
      const int x_lo = std::max(0, o.x - hw);
      const int x_hi = std::min(w - 1, o.x + hw);
      std::uint32_t* dst = counts_.data() + static_cast<std::size_t>((y + 1) * ms + 1);
      for (int x = x_lo; x <= x_hi; ++x) ++dst[x];
    }
  }
}

}  // namespace chargenav
