#pragma once
/// Internal to the grid module (src/grid/fields.cpp): zero-padded linear
/// convolution of a map's mask with compact even kernels by FFTW, in single or
/// double precision, sharing one forward transform between several kernels.
/// docs/fields.md ("FFT engine") has the derivation.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "chargenav/core/memory.hpp"
#include "chargenav/grid/grid_map.hpp"

namespace chargenav::detail {

/// An even kernel k(|dx|, |dy|), tabulated on the quadrant dx <= ex, dy <= ey
/// (offsets beyond the map's extent never matter): value(dx, dy) = table[dy * (ex + 1) + dx].
struct EvenKernel {
  int ex = 0;
  int ey = 0;
  std::vector<double> table;  ///< (ex + 1) * (ey + 1) entries
  double value(int dx, int dy) const noexcept {
    return table[static_cast<std::size_t>(dy) * static_cast<std::size_t>(ex + 1) + static_cast<std::size_t>(dx)];
  }
};

/// Which 0/1 mask of the map is transformed.
enum class MaskKind { obstacles, free_cells };

/// Smallest n' >= n that is even and 2^a 3^b 5^c 7^d (FFTW's fast sizes).
int fft_even_size(int n);

/// The spectrum of a map's mask, zero-padded to Px x Py >= (W + reach_x) x (H + reach_y),
/// so that a kernel with ex <= reach_x, ey <= reach_y convolves linearly on the map's
/// cells (reach_x <= W - 1, reach_y <= H - 1).
/// Real = float (fftwf) or double (fftw). NB: plans are cached per size (creation
/// under detail::fftw_planner_mutex(), execution via the thread-safe new-array API),
/// so only the first transform of a size pays the planning.
template <class Real>
class MaskSpectrum {
 public:
  MaskSpectrum(const GridMap& map, MaskKind kind, int reach_x, int reach_y);
  ~MaskSpectrum();
  MaskSpectrum(const MaskSpectrum&) = delete;
  MaskSpectrum& operator=(const MaskSpectrum&) = delete;

  /// Convolves the mask with `k` and calls sink(y, row, offset) for every map row y:
  /// row[x] + offset = the convolution at (x, y). NB: the transformed mask is
  /// mask - mu (mu = its mean over the padded array, so the spectrum has no DC term
  /// and the round-off is ~sqrt(1 - mu) smaller); offset = mu * sum(k) restores it. `last` = true lets
  /// the spectrum be consumed in place (no second buffer); afterwards the object is
  /// spent. NB: k.ex <= reach_x, k.ey <= reach_y.
  template <class Sink>
  void convolve(const EvenKernel& k, bool last, Sink&& sink);

  int px() const noexcept { return px_; }
  int py() const noexcept { return py_; }
  /// Padded cells Px * Py (the cost model's P).
  static double padded_cells(const GridMap& map, int reach_x, int reach_y);

 private:
  void multiply_into(const EvenKernel& k, Real* dst);  // dst = spectrum * K (dst may be a_)
  void inverse(Real* buf);
  Real* second_buffer();
  const GridMap* map_;
  int px_, py_, cx_, rs_;
  Real* a_ = nullptr;  ///< in-place r2c array, Py x rs_
  Real* b_ = nullptr;  ///< second buffer (allocated on demand)
  double mu_ = 0.0;     ///< the mean subtracted from the mask (as rounded to Real)
  double offset_ = 0.0; ///< mu * sum of the last kernel
  bool spent_ = false;
};

extern template class MaskSpectrum<float>;
extern template class MaskSpectrum<double>;

template <class Real>
template <class Sink>
void MaskSpectrum<Real>::convolve(const EvenKernel& k, bool last, Sink&& sink) {
  Real* dst = last ? a_ : second_buffer();
  multiply_into(k, dst);
  inverse(dst);
  if (last) spent_ = true;
  const int h = map_->height();
  for (int y = 0; y < h; ++y) sink(y, dst + static_cast<std::size_t>(y) * static_cast<std::size_t>(rs_), offset_);
}

}  // namespace chargenav::detail
