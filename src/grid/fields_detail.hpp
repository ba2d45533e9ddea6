#pragma once
/// Internal to the grid module (not installed): what the field sources share.
/// - fields_common.cpp: the FFTW planner mutex, lattice discs, update checks, the
///   FFT engine's cost model and the disc kernel;
/// - distance_field.cpp: DistanceField (exact EDT, local updates);
/// - obstacle_influence.cpp: ObstacleInfluence (Ob, SPEC Eq. 3);
/// - obstacle_density.cpp: ObstacleDensity (E, SPEC Eq. 7);
/// - influence_and_density.cpp: both from one forward transform.
/// docs/fields.md has the methods and their exactness.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "chargenav/grid/fields.hpp"
#include "fft_engine.hpp"

namespace chargenav {

/// Private access for the field sources' free functions (fields.hpp befriends it).
class FieldsAccess {
 public:
  static std::vector<double>& values(ObstacleInfluence& f) { return f.values_; }
  static void init(ObstacleInfluence& f, const GridMap& map, const ObstacleInfluenceOptions& o) {
    f.stride_ = map.stride();
    f.options_ = o;
  }
  static std::vector<std::uint32_t>& counts(ObstacleDensity& f) { return f.counts_; }
  static void init(ObstacleDensity& f, const GridMap& map, const DensityOptions& o, double scale) {
    f.stride_ = map.stride();
    f.options_ = o;
    f.scale_ = scale;
  }
};

namespace detail {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// Relative tolerance of the "within radius r" tests (documented in fields.hpp).
inline constexpr double kRadiusTolerance = 1e-9;

/// Largest lattice half-width accepted where the whole (unclamped) disc is summed.
inline constexpr std::int64_t kMaxFullRadiusCells = 4096;

// --- lattice discs ---
/// Exact integer square root: the largest s with s*s <= n (n >= 0).
inline std::int64_t isqrt(std::int64_t n) {
  auto s = static_cast<std::int64_t>(std::sqrt(static_cast<double>(n)));
  while (s > 0 && s * s > n) --s;
  while ((s + 1) * (s + 1) <= n) ++s;
  return s;
}

/// The largest squared lattice offset dx^2+dy^2 (in cells) inside radius r (m),
/// clamped to the largest offset the map can hold, so a huge r costs nothing extra.
inline std::int64_t radius_limit_sq(double radius_m, double res, int w, int h) {
  const auto max_sq = static_cast<std::int64_t>(w - 1) * (w - 1) + static_cast<std::int64_t>(h - 1) * (h - 1);
  const double q = radius_m / res * (1.0 + kRadiusTolerance);
  const double q2 = q * q;
  if (!(q2 < static_cast<double>(max_sq) + 1.0)) return max_sq;
  return std::min(max_sq, static_cast<std::int64_t>(std::floor(q2)));
}

/// The squared lattice radius of r (m) *without* clamping to the map.
inline std::int64_t radius_full_sq(double radius_m, double res) {
  const double q = radius_m / res * (1.0 + kRadiusTolerance);
  return static_cast<std::int64_t>(std::floor(q * q));
}

/// Half-widths of the lattice disc dx^2+dy^2 <= lim_sq: half[dy] for dy = 0..R.
std::vector<int> disc_half_widths(std::int64_t lim_sq);

/// Lattice cells in the full disc dx^2+dy^2 <= lim_sq.
std::int64_t disc_cells(std::int64_t lim_sq);

/// Number of obstacle cells (in-map only).
inline std::int64_t count_obstacles(const GridMap& map) { return static_cast<std::int64_t>(map.obstacle_count()); }

/// The padded-layout vector of a map, all zero (borders included).
std::vector<double> zero_padded(const GridMap& map);

// --- updates ---
/// The new obstacle cells of an update of field `what`, sorted and without
/// duplicates, after checking that the field's padded layout (`field_size`,
/// `field_stride`) is the map's and that every cell is in the map and blocked in
/// it; throws InvalidInput("<what>::update: ...") otherwise.
std::vector<Cell> checked_update_cells(const GridMap& map, std::size_t field_size, int field_stride,
                                       std::span<const Cell> cells, const char* what);

// --- cost model and kernels ---
/// Cost of the compact-kernel FFT path (one forward + one inverse), for `automatic`.
double engine_cost(const GridMap& map, int ex, int ey, bool single);

/// The 0/1 kernel of the lattice disc dx^2+dy^2 <= lim_sq (clamped to the map).
detail::EvenKernel disc_kernel(const GridMap& map, std::int64_t lim_sq);

// --- Ob (obstacle_influence.cpp) ---
/// Everything Ob's computation needs besides the map, derived from the options.
struct ObSetup {
  bool truncated = false;     ///< finite radius: the disc, else all offsets
  bool area = false;          ///< ObScaling::area_fraction
  bool outside = false;       ///< outside_is_obstacle
  double res = 1.0;
  std::int64_t lim_sq = 0;    ///< disc clamped to the map's extent
  std::int64_t full_sq = 0;   ///< unclamped disc (area / outside only)
  double k_min = 0.0;         ///< smallest kernel value of the full disc
  double z_full = 0.0;        ///< sum of the kernel over the full disc (area / outside)
  double kernel(std::int64_t q) const { return 1.0 / (1.0 + res * std::sqrt(static_cast<double>(q))); }
};

/// Validates the options and derives the setup; throws InvalidInput naming the option.
ObSetup ob_setup(const GridMap& map, const ObstacleInfluenceOptions& opt);

/// The final value from the raw sum S over counted cells (see ObSetup): exact 0
/// below k_min/2, and for area_fraction S/Z with exact 1 within k_min/2 of Z.
inline double ob_value(const ObSetup& s, double raw) {
  if (raw < 0.5 * s.k_min) return 0.0;
  if (!s.area) return raw;
  if (s.z_full - raw < 0.5 * s.k_min) return 1.0;
  return std::min(1.0, raw / s.z_full);
}

/// The kernel quarter of a truncated Ob for the FFT engine.
detail::EvenKernel ob_kernel(const GridMap& map, const ObSetup& s);

/// The chosen algorithm of a truncated Ob.
FieldMethod resolve_ob_method(const GridMap& map, const ObSetup& s, FieldMethod m);

// --- E (obstacle_density.cpp) ---
struct DensitySetup {
  double scale = 0.0;          ///< res^2 / (pi r^2)
  std::int64_t lim_sq = 0;     ///< disc clamped to the map
  std::int64_t full_cells = 0; ///< lattice cells of the whole disc (outside_is_obstacle)
  int r = 0;                   ///< isqrt(lim_sq)
};

/// Validates the options and derives the setup; throws InvalidInput naming the option.
DensitySetup density_setup(const GridMap& map, const DensityOptions& opt);

/// Estimate of the single-precision FFT error of a count: eps log2(P) ||a||_2 ||k||_2
/// (the root-mean-square growth of FFT round-off; a = the transformed mask minus its
/// mean, ||a||^2 = ones (1 - ones/P)). Single precision only when it is <= 0.125.
/// NB: an estimate, not a proof: on the 1.7 M-cell warehouse it is 0.05 while the
/// largest measured distance of a float result to its integer is 6e-4; the sinks
/// also check that distance (<= 0.25, else the counts are redone in double).
bool counts_fit_single(const GridMap& map, const DensitySetup& s, double ones);

/// The chosen algorithm of E.
FieldMethod resolve_density_method(const GridMap& map, const DensitySetup& s, FieldMethod m);

/// Ones of the transformed mask (obstacles, or free cells with outside_is_obstacle).
double mask_ones(const GridMap& map, bool outside);

// --- convolution sinks (templates: inlined into the row loops) ---
/// Sink writing Ob from a convolution row (obstacle or free mask).
template <class Real>
auto ob_sink(const GridMap& map, const ObSetup& s, detail::MaskKind kind, double* out) {
  return [&map, &s, kind, out](int y, const Real* row, double offset) {
    double* dst = out + static_cast<std::size_t>((y + 1) * map.stride() + 1);
    const int w = map.width();
    if (kind == detail::MaskKind::obstacles) {
      for (int x = 0; x < w; ++x) dst[x] = ob_value(s, static_cast<double>(row[x]) + offset);
    } else {
      // S = Z - (sum over free in-map cells); no free cell in range: S = Z exactly.
      for (int x = 0; x < w; ++x) {
        const auto v = static_cast<double>(row[x]) + offset;
        dst[x] = ob_value(s, v < 0.5 * s.k_min ? s.z_full : s.z_full - v);
      }
    }
  };
}

/// Sink writing the counts from a convolution row; tracks the largest distance to
/// an integer (a sanity check of the rounding).
template <class Real>
auto density_sink(const GridMap& map, const DensitySetup& s, detail::MaskKind kind, std::uint32_t* out,
                  double& max_dev) {
  return [&map, &s, kind, out, &max_dev](int y, const Real* row, double offset) {
    std::uint32_t* dst = out + static_cast<std::size_t>((y + 1) * map.stride() + 1);
    const int w = map.width();
    double dev = max_dev;
    for (int x = 0; x < w; ++x) {
      // NB: counts are >= 0, so truncating v + 1/2 rounds every relevant value
      // (no nearbyint: without SSE4.1 it is a library call).
      const double v = std::max(0.0, static_cast<double>(row[x]) + offset);
      const auto n = static_cast<std::int64_t>(v + 0.5);
      dev = std::max(dev, std::abs(v - static_cast<double>(n)));
      const std::int64_t c = kind == detail::MaskKind::obstacles ? n : s.full_cells - n;
      dst[x] = static_cast<std::uint32_t>(std::max<std::int64_t>(0, c));
    }
    max_dev = dev;
  };
}

}  // namespace detail
}  // namespace chargenav
