#pragma once
/// Per-map fields, computed once and shared read-only by every query.
///
/// All fields are stored in the map's *padded* layout (GridMap::index()), so the
/// search loop reads them with the same index it uses for occupancy. Border
/// entries hold the value documented per field. Methods, complexity and
/// exactness: docs/fields.md.
///
/// NB: every compute() is safe to call from several threads at once (FFTW plan
/// creation, which is not thread-safe, is serialised behind an internal mutex).
#include <cstddef>
#include <cstdint>
#include <limits>
#include <mutex>
#include <span>
#include <vector>

#include "chargenav/grid/grid_map.hpp"

namespace chargenav {

/// How a field that has both a direct and an FFT algorithm is computed. Both give
/// the same values (to round-off); `automatic` picks the cheaper by a cost model.
enum class FieldMethod {
  automatic,  ///< the cheaper of the two (default)
  direct,     ///< direct summation / counting
  fft,        ///< zero-padded (linear) FFT convolution with FFTW
};

/// Exact clearance of every cell centre: the Euclidean distance, in metres, from
/// the cell's centre to the nearest point of any obstacle cell's square (0 for
/// obstacle cells). Cells outside the map are *not* obstacles for this field
/// (the map edge is handled by the caller's bounds rules); a map with no
/// obstacles has +infinity everywhere.
///
/// NB: computed exactly with a separable squared EDT (Felzenszwalb & Huttenlocher
/// 2012) on the cell lattice: with integer offsets (dx, dy) to an obstacle cell,
/// 4 (d/res)^2 = (2|dx|-1)_+^2 + (2|dy|-1)_+^2, so each row is the min of the cell's
/// own column term and the lower envelope of the W+1 cell-edge parabolas, in exact
/// int64 arithmetic (no division). O(W*H) time, no memory beyond the result and O(W)
/// scratch; the only rounding is the final sqrt and the scaling by res/2.
class DistanceField {
 public:
  DistanceField() = default;
  static DistanceField compute(const GridMap& map);

  /// Clearance (m) of an in-bounds cell.
  double clearance(Cell c) const noexcept { return values_[static_cast<std::size_t>(index_of(c))]; }
  double at_index(int padded_idx) const noexcept { return values_[static_cast<std::size_t>(padded_idx)]; }
  /// Padded values; border entries are 0.
  const std::vector<double>& values() const noexcept { return values_; }
  int stride() const noexcept { return stride_; }
  /// False when the map had no obstacle cell (every value is then +infinity).
  bool has_obstacles() const noexcept { return has_obstacles_; }

  /// Local update after `new_obstacles` became obstacle cells of `map` (`map` is the
  /// map *after* the change; the field must have been computed for a map of the same
  /// size). Afterwards every value below `cap_m` is exact (bit-identical to a full
  /// compute()); values >= cap_m may be stale (too large) but stay >= cap_m.
  /// cap_m = +infinity gives an exact field at O(W*H) per cell. Touches only the cells
  /// within cap_m of each new cell (pi (cap_m/res)^2 cells each, no allocation per cell).
  /// NB: only additions (free -> obstacle); for cells that became free see update_freed().
  /// Throws InvalidInput for a cap that is NaN or <= 0, a cell off the map or not
  /// blocked in `map`, or a field of another map size.
  void update(const GridMap& map, std::span<const Cell> new_obstacles, double cap_m);

  /// Local update after `freed` cells stopped being obstacles of `map` (`map` is the
  /// map *after* the change; the field must be exact below cap_m for the map before,
  /// e.g. from compute() or update() with the same cap). Afterwards every value below
  /// cap_m is exact (bit-identical to a full compute()); values >= cap_m may be stale
  /// but stay >= cap_m, and their truth is >= cap_m too (a freed cell can leave a value
  /// too small there, never below cap_m).
  /// How: every value within cap_m of a freed cell (the freed cells' bounding box
  /// grown by R = ceil(cap_m / res) + 1 cells) is recomputed by the exact EDT of
  /// compute() run on the box grown by 2 R, which holds every obstacle within cap_m of
  /// those cells; the values elsewhere cannot change below cap_m (distance to a set
  /// only grows when cells leave it, and their nearest obstacle there is not freed).
  /// A full compute() is run instead when that box covers half the map or more, or
  /// for cap_m = +infinity. The map may also have gained obstacles in the same change
  /// (they are seen inside the box); call update() with them afterwards for the rest.
  /// NB: cost O(box cells), one allocation of the box's scratch per call. Throws
  /// InvalidInput for a cap that is NaN or <= 0, a cell off the map or not free in
  /// `map`, or a field of another map size.
  void update_freed(const GridMap& map, std::span<const Cell> freed, double cap_m);

 private:
  int index_of(Cell c) const noexcept { return (c.y + 1) * stride_ + (c.x + 1); }
  std::vector<double> values_;
  int stride_ = 0;
  bool has_obstacles_ = false;
};

/// How each obstacle cell enters Ob (SPEC Eq. 3).
enum class ObScaling {
  /// The literal Eq. 3 (default): every obstacle cell adds 1/(1+d), d in metres.
  /// NB: so Ob grows as 1/res^2 per m^2 of obstacle, grows with the map extent
  /// (untruncated) and does not see the map edge.
  per_cell,
  /// The physical-units reading: Ob(n) = (1/Z) sum over obstacle cells c within the
  /// truncation radius r_t of res^2/(1+d), with Z the same sum over *every* lattice
  /// cell within r_t (a cell fully surrounded by obstacles has Ob = 1). Ob is in
  /// [0, 1], the inverse-distance-weighted obstacle share of the disc, and means the
  /// same at any resolution. Needs a finite truncation_radius_m > 0.
  area_fraction,
};

/// Options of the obstacle-influence field Ob (SPEC Eq. 3).
struct ObstacleInfluenceOptions {
  /// 0 (default): the literal Eq. 3, summed over *all* obstacle cells of the map.
  /// > 0: only obstacle cells whose centre lies within this distance (m), i.e.
  /// res*hypot(dx,dy) <= truncation_radius_m * (1 + 1e-9) (the relative 1e-9
  /// keeps lattice distances that equal the radius, e.g. 3 * 0.15 m vs 0.45 m).
  /// +infinity is the same as 0. Negative or NaN: InvalidInput.
  double truncation_radius_m = 0.0;
  /// Direct summation or FFT; `automatic` picks by cost (direct for small radii).
  FieldMethod method = FieldMethod::automatic;
  /// per_cell (default, the literal Eq. 3) or area_fraction (normalised to [0, 1]).
  ObScaling scaling = ObScaling::per_cell;
  /// false (default): only obstacle cells of the map count. true: every cell of the
  /// infinite lattice outside the map counts as an obstacle cell too (the map edge
  /// repels like a wall). Needs a finite truncation_radius_m > 0. (Unknown cells are
  /// already blocked by the loaders' default, so they count as obstacles anyway.)
  bool outside_is_obstacle = false;
};

/// Options of the density E (SPEC Eq. 7).
struct DensityOptions {
  /// r of Eq. 7 in m: required, positive and finite (the default 0 is rejected).
  double radius_m = 0.0;
  /// Direct counting or FFT; `automatic` picks by cost.
  FieldMethod method = FieldMethod::automatic;
  /// As ObstacleInfluenceOptions::outside_is_obstacle: cells outside the map count.
  bool outside_is_obstacle = false;
};

/// Ob(n) = sum_i 1 / (1 + dist(n, O_i)) over obstacle cell centres O_i (SPEC Eq. 3),
/// dist in metres between cell centres (an obstacle cell counts itself with 1), or
/// its area_fraction reading (ObScaling). The exact field is the linear convolution
/// of the obstacle mask with the kernel 1/(1+r), computed with FFTW in O(N log N).
/// Border entries are 0. Stored as doubles (8 bytes per padded cell).
///
/// NB: per_cell: FFT round-off ~1e-14 relative (double FFT); area_fraction by FFT
/// runs in single precision: |Ob - exact| <= 1e-6 (absolute, Ob in [0, 1]); its
/// direct method is exact to double round-off. With either, values that are exactly
/// 0 (no obstacle within the truncation radius) are returned as exactly 0, and with
/// area_fraction a cell whose whole disc is obstacles gets exactly 1.
class ObstacleInfluence {
 public:
  ObstacleInfluence() = default;
  /// Throws InvalidInput for a negative or NaN truncation radius, and for
  /// area_fraction or outside_is_obstacle without a finite radius > 0.
  static ObstacleInfluence compute(const GridMap& map, const ObstacleInfluenceOptions& opt = {});

  double at(Cell c) const noexcept { return values_[static_cast<std::size_t>((c.y + 1) * stride_ + c.x + 1)]; }
  double at_index(int padded_idx) const noexcept { return values_[static_cast<std::size_t>(padded_idx)]; }
  const std::vector<double>& values() const noexcept { return values_; }
  std::size_t size() const noexcept { return values_.size(); }
  int stride() const noexcept { return stride_; }
  /// The options it was computed with.
  const ObstacleInfluenceOptions& options() const noexcept { return options_; }

  /// Local update after `new_obstacles` became obstacle cells of `map` (the map after
  /// the change, same size as the one computed for). Truncated Ob: adds each new
  /// cell's kernel disc (O(pi (r_t/res)^2) per cell, exact to double round-off, so
  /// the result equals compute() within the field's documented tolerance). The
  /// literal untruncated Ob falls back to a full compute(). Duplicates in the list
  /// are ignored. NB: every listed cell must have been free before (a cell that was
  /// already an obstacle would be counted twice). Throws InvalidInput for a cell off
  /// the map or not blocked in `map`, or a field of another map size.
  void update(const GridMap& map, std::span<const Cell> new_obstacles);

 private:
  friend class FieldsAccess;
  std::vector<double> values_;
  int stride_ = 0;
  ObstacleInfluenceOptions options_{};
};

/// Read-only view of E's padded values as doubles: v[i] = N_obs[i] * res^2 / (pi r^2),
/// the same double as if it were stored (E itself stores the exact integer counts).
class DensityValues {
 public:
  DensityValues(const std::uint32_t* counts, std::size_t n, double scale) noexcept
      : counts_(counts), n_(n), scale_(scale) {}
  std::size_t size() const noexcept { return n_; }
  bool empty() const noexcept { return n_ == 0; }
  double operator[](std::size_t i) const noexcept { return static_cast<double>(counts_[i]) * scale_; }
  /// A copy as a vector<double> (tests, output).
  std::vector<double> to_vector() const;

 private:
  const std::uint32_t* counts_;
  std::size_t n_;
  double scale_;
};

/// The local obstacle density E of SPEC Eq. 7 for a radius r (m):
/// E(n) = N_obs(n, r) * res^2 / (pi r^2), where N_obs counts obstacle cells whose
/// centre lies within r of n's centre (res*hypot(dx,dy) <= r * (1 + 1e-9), the
/// same tolerance as ObstacleInfluenceOptions; the cell itself counts when it is
/// an obstacle; with outside_is_obstacle every lattice cell outside the map counts
/// too). With the paper's 1 m cells this is exactly N_obs / (pi r^2); the
/// res^2 factor makes it the obstacle *area* share of the disc, so E means the
/// same on any resolution. Border entries are 0.
///
/// NB: stored as the exact integer counts N_obs (uint32, 4 bytes per padded cell);
/// at_index() / values()[i] return N_obs * res^2 / (pi r^2) as a double. The
/// counts are exact with either method (the FFT result, single precision when its
/// error bound allows, is rounded to the nearest integer, exact while its error
/// stays far below 0.5).
class ObstacleDensity {
 public:
  ObstacleDensity() = default;
  /// Throws InvalidInput unless radius_m is positive and finite.
  static ObstacleDensity compute(const GridMap& map, double radius_m);
  /// The same with a chosen algorithm (tests, benchmarks).
  static ObstacleDensity compute(const GridMap& map, double radius_m, FieldMethod method);
  /// The same with every option (DensityOptions).
  static ObstacleDensity compute(const GridMap& map, const DensityOptions& opt);

  double at(Cell c) const noexcept { return at_index((c.y + 1) * stride_ + c.x + 1); }
  double at_index(int padded_idx) const noexcept {
    return static_cast<double>(counts_[static_cast<std::size_t>(padded_idx)]) * scale_;
  }
  /// The exact count N_obs at a padded index.
  std::uint32_t count_at_index(int padded_idx) const noexcept { return counts_[static_cast<std::size_t>(padded_idx)]; }
  /// Padded values as doubles (a view; see DensityValues).
  DensityValues values() const noexcept { return {counts_.data(), counts_.size(), scale_}; }
  /// Padded exact counts N_obs (border entries 0).
  const std::vector<std::uint32_t>& counts() const noexcept { return counts_; }
  std::size_t size() const noexcept { return counts_.size(); }
  int stride() const noexcept { return stride_; }
  double radius_m() const noexcept { return options_.radius_m; }
  /// res^2 / (pi r^2): E = N_obs * scale().
  double scale() const noexcept { return scale_; }
  const DensityOptions& options() const noexcept { return options_; }

  /// Local update after `new_obstacles` became obstacle cells of `map` (the map after
  /// the change): +1 on every count within r of each new cell (exact). Duplicates
  /// in the list are ignored. NB: every listed cell must have been free before.
  /// Throws InvalidInput as ObstacleInfluence::update.
  void update(const GridMap& map, std::span<const Cell> new_obstacles);

 private:
  friend class FieldsAccess;
  std::vector<std::uint32_t> counts_;
  int stride_ = 0;
  double scale_ = 0.0;
  DensityOptions options_{};
};

/// Ob and E of one map, computed together.
struct InfluenceAndDensity {
  ObstacleInfluence influence;
  ObstacleDensity density;
};

/// Ob (Eq. 3) and E (Eq. 7) of `map` in one pass: when both use the FFT with the
/// same outside_is_obstacle (and the same precision), the padded mask is
/// transformed once and multiplied by both kernel spectra. The values equal
/// ObstacleInfluence::compute(map, ob) and ObstacleDensity::compute(map, density)
/// within their documented tolerances (E counts exactly; the literal untruncated
/// per_cell Ob is the very same computation, bit for bit). Throws as those.
InfluenceAndDensity compute_influence_and_density(const GridMap& map, const ObstacleInfluenceOptions& ob,
                                                  const DensityOptions& density);

namespace detail {
/// The one mutex guarding FFTW's planner (fftw_plan_* / fftw_destroy_plan are not
/// thread-safe; fftw_execute is). Any other code in the process that plans FFTW
/// transforms must hold it too.
std::mutex& fftw_planner_mutex();
}  // namespace detail

}  // namespace chargenav
