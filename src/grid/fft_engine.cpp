#include "fft_engine.hpp"

#include <fftw3.h>
#if defined(__linux__)
#include <sys/mman.h>
#endif

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <new>
#include <numbers>
#include <tuple>

#include "chargenav/core/error.hpp"
#include "chargenav/grid/fields.hpp"

namespace chargenav::detail {

int fft_even_size(int n) {
  n = std::max(n, 2);
  for (int m = n + (n & 1);; m += 2) {
    int r = m;
    for (int p : {2, 3, 5, 7})
      while (r % p == 0) r /= p;
    if (r == 1) return m;
  }
}

namespace {

/// FFTW's float and double APIs behind one name.
template <class Real>
struct Fftw;

template <>
struct Fftw<float> {
  using plan = fftwf_plan;
  using cpx = fftwf_complex;
  static void* alloc(std::size_t bytes) { return fftwf_malloc(bytes); }
  static void release(void* p) { fftwf_free(p); }
  static plan make_r2c(int py, int px, float* a) {
    return fftwf_plan_dft_r2c_2d(py, px, a, reinterpret_cast<cpx*>(a), FFTW_ESTIMATE);
  }
  static plan make_c2r(int py, int px, float* a) {
    return fftwf_plan_dft_c2r_2d(py, px, reinterpret_cast<cpx*>(a), a, FFTW_ESTIMATE);
  }
  static plan make_dct(int ky, int kx, float* q) {
    return fftwf_plan_r2r_2d(ky, kx, q, q, FFTW_REDFT00, FFTW_REDFT00, FFTW_ESTIMATE);
  }
  static void run_r2c(plan p, float* a) { fftwf_execute_dft_r2c(p, a, reinterpret_cast<cpx*>(a)); }
  static void run_c2r(plan p, float* a) { fftwf_execute_dft_c2r(p, reinterpret_cast<cpx*>(a), a); }
  static void run_r2r(plan p, float* q) { fftwf_execute_r2r(p, q, q); }
};

template <>
struct Fftw<double> {
  using plan = fftw_plan;
  using cpx = fftw_complex;
  static void* alloc(std::size_t bytes) { return fftw_malloc(bytes); }
  static void release(void* p) { fftw_free(p); }
  static plan make_r2c(int py, int px, double* a) {
    return fftw_plan_dft_r2c_2d(py, px, a, reinterpret_cast<cpx*>(a), FFTW_ESTIMATE);
  }
  static plan make_c2r(int py, int px, double* a) {
    return fftw_plan_dft_c2r_2d(py, px, reinterpret_cast<cpx*>(a), a, FFTW_ESTIMATE);
  }
  static plan make_dct(int ky, int kx, double* q) {
    return fftw_plan_r2r_2d(ky, kx, q, q, FFTW_REDFT00, FFTW_REDFT00, FFTW_ESTIMATE);
  }
  static void run_r2c(plan p, double* a) { fftw_execute_dft_r2c(p, a, reinterpret_cast<cpx*>(a)); }
  static void run_c2r(plan p, double* a) { fftw_execute_dft_c2r(p, reinterpret_cast<cpx*>(a), a); }
  static void run_r2r(plan p, double* q) { fftw_execute_r2r(p, q, q); }
};

enum class PlanKind { r2c, c2r, dct };

/// A process-wide cache of FFTW_ESTIMATE plans per (kind, size), so repeated
/// computes on maps of one size pay the planning once. NB: plans are only created
/// under fftw_planner_mutex() and never destroyed (at most kMaxPlans are kept; beyond
/// that a plan is created and destroyed per use). `buf` must be an in-place,
/// FFTW-allocated array of the plan's layout; every later buffer is too, so the
/// new-array execute functions (thread-safe) apply.
constexpr std::size_t kMaxPlans = 48;

template <class Real>
class PlanCache {
 public:
  using plan = typename Fftw<Real>::plan;
  /// Runs the plan for (kind, n0, n1) on buf.
  static void run(PlanKind kind, int n0, int n1, Real* buf) {
    plan p = nullptr;
    bool owned = false;
    {
      std::lock_guard lock(fftw_planner_mutex());
      auto& cache = instance();
      const auto key = std::make_tuple(static_cast<int>(kind), n0, n1);
      auto it = cache.find(key);
      if (it != cache.end()) {
        p = it->second;
      } else {
        p = make(kind, n0, n1, buf);
        if (p == nullptr) throw InvalidInput("FFTW could not create a plan");
        if (cache.size() < kMaxPlans) {
          cache.emplace(key, p);
        } else {
          owned = true;
        }
      }
    }
    switch (kind) {
      case PlanKind::r2c: Fftw<Real>::run_r2c(p, buf); break;
      case PlanKind::c2r: Fftw<Real>::run_c2r(p, buf); break;
      case PlanKind::dct: Fftw<Real>::run_r2r(p, buf); break;
    }
    if (owned) {
      std::lock_guard lock(fftw_planner_mutex());
      destroy(p);
    }
  }

 private:
  static std::map<std::tuple<int, int, int>, plan>& instance() {
    // NB: never destroyed, like the plans: a static map would be destroyed at exit
    // and leave the plans unreachable, which LeakSanitizer reports as leaks.
    static auto* m = new std::map<std::tuple<int, int, int>, plan>();
    return *m;
  }
  static plan make(PlanKind kind, int n0, int n1, Real* buf) {
    switch (kind) {
      case PlanKind::r2c: return Fftw<Real>::make_r2c(n0, n1, buf);
      case PlanKind::c2r: return Fftw<Real>::make_c2r(n0, n1, buf);
      case PlanKind::dct: return Fftw<Real>::make_dct(n0, n1, buf);
    }
    return nullptr;
  }
  static void destroy(plan p) {
    if constexpr (std::is_same_v<Real, float>) {
      fftwf_destroy_plan(p);
    } else {
      fftw_destroy_plan(p);
    }
  }
};

template <class Real>
Real* fft_alloc(std::size_t n) {
  auto* p = static_cast<Real*>(Fftw<Real>::alloc(sizeof(Real) * n));
  if (p == nullptr) throw std::bad_alloc();
  advise_huge_pages(p, sizeof(Real) * n);
  return p;
}

/// cos(2 pi m / n) for m in [0, n): exact index reduction keeps every angle accurate.
std::vector<double> cos_table(int n) {
  std::vector<double> c(static_cast<std::size_t>(n));
  for (int m = 0; m < n; ++m) c[static_cast<std::size_t>(m)] = std::cos(2.0 * std::numbers::pi * m / n);
  return c;
}

/// out[u] = sum_j c[j] * t[j * n + u], u < n (the kernel spectrum's rows: the hot
/// loop of the compact-kernel product). An AVX2+FMA build is picked at run time
/// when the CPU has it (the project compiles for baseline x86-64).
template <class Real>
void combine_rows_generic(Real* out, const Real* t, const Real* c, int nc, int n) {
  std::fill(out, out + n, Real(0));
  for (int j = 0; j < nc; ++j) {
    const Real cj = c[j];
    const Real* row = t + static_cast<std::size_t>(j) * static_cast<std::size_t>(n);
    for (int u = 0; u < n; ++u) out[u] += cj * row[u];
  }
}

#if defined(__GNUC__) && defined(__x86_64__)
template <class Real>
__attribute__((target("avx2,fma"))) void combine_rows_avx2(Real* out, const Real* t, const Real* c, int nc, int n) {
  std::fill(out, out + n, Real(0));
  for (int j = 0; j < nc; ++j) {
    const Real cj = c[j];
    const Real* row = t + static_cast<std::size_t>(j) * static_cast<std::size_t>(n);
    for (int u = 0; u < n; ++u) out[u] += cj * row[u];
  }
}
#endif

template <class Real>
void combine_rows(Real* out, const Real* t, const Real* c, int nc, int n) {
#if defined(__GNUC__) && defined(__x86_64__)
  static const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  if (avx2) {
    combine_rows_avx2(out, t, c, nc, n);
    return;
  }
#endif
  combine_rows_generic(out, t, c, nc, n);
}

}  // namespace

template <class Real>
double MaskSpectrum<Real>::padded_cells(const GridMap& map, int reach_x, int reach_y) {
  return static_cast<double>(fft_even_size(map.width() + reach_x)) *
         static_cast<double>(fft_even_size(map.height() + reach_y));
}

template <class Real>
MaskSpectrum<Real>::MaskSpectrum(const GridMap& map, MaskKind kind, int reach_x, int reach_y)
    : map_(&map),
      px_(fft_even_size(map.width() + reach_x)),
      py_(fft_even_size(map.height() + reach_y)),
      cx_(px_ / 2 + 1),
      rs_(2 * cx_) {
  // NB: P >= W + reach: a kernel of half-width <= reach convolves circularly as
  // linearly on the map's cells (offsets up to W-1 never alias, docs/fields.md).
  const std::size_t n = static_cast<std::size_t>(py_) * static_cast<std::size_t>(rs_);
  a_ = fft_alloc<Real>(n);
  const int w = map.width();
  const int h = map.height();
  const int ms = map.stride();
  const std::uint8_t* occ = map.occupancy();
  const bool count_blocked = kind == MaskKind::obstacles;
  std::int64_t ones = 0;
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* src = occ + static_cast<std::size_t>((y + 1) * ms + 1);
    for (int x = 0; x < w; ++x) ones += (src[x] != 0) == count_blocked ? 1 : 0;
  }
  const auto mu = static_cast<Real>(static_cast<double>(ones) / (static_cast<double>(px_) * static_cast<double>(py_)));
  mu_ = static_cast<double>(mu);
  const Real on = Real(1) - mu;
  const Real off = -mu;
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* src = occ + static_cast<std::size_t>((y + 1) * ms + 1);
    Real* dst = a_ + static_cast<std::size_t>(y) * static_cast<std::size_t>(rs_);
    for (int x = 0; x < w; ++x) dst[x] = (src[x] != 0) == count_blocked ? on : off;
    std::fill(dst + w, dst + rs_, off);
  }
  std::fill(a_ + static_cast<std::size_t>(h) * static_cast<std::size_t>(rs_), a_ + n, off);
  PlanCache<Real>::run(PlanKind::r2c, py_, px_, a_);
}

template <class Real>
MaskSpectrum<Real>::~MaskSpectrum() {
  if (a_ != nullptr) Fftw<Real>::release(a_);
  if (b_ != nullptr) Fftw<Real>::release(b_);
}

template <class Real>
Real* MaskSpectrum<Real>::second_buffer() {
  if (b_ == nullptr) b_ = fft_alloc<Real>(static_cast<std::size_t>(py_) * static_cast<std::size_t>(rs_));
  return b_;
}

template <class Real>
void MaskSpectrum<Real>::inverse(Real* buf) {
  PlanCache<Real>::run(PlanKind::c2r, py_, px_, buf);
}

template <class Real>
void MaskSpectrum<Real>::multiply_into(const EvenKernel& k, Real* dst) {
  if (spent_) throw InvalidInput("MaskSpectrum used after its last convolution");
  // The kernel's spectrum is real and even: K(u, v) = sum_{dy, dx} c_dy c_dx k(dx, dy)
  // cos(2 pi u dx / Px) cos(2 pi v dy / Py), c_0 = 1, c_{>0} = 2, over dx <= ex, dy <= ey
  // (offsets beyond the map's extent never matter; NB: ex, ey < P/2, so the even
  // extension does not overlap). 1/(Px Py) is folded in.
  const int ex = k.ex;
  const int ey = k.ey;
  if (ex >= px_ - map_->width() + 1 || ey >= py_ - map_->height() + 1)
    throw InvalidInput("MaskSpectrum: kernel reach exceeds the padding");
  const double scale = 1.0 / (static_cast<double>(px_) * static_cast<double>(py_));
  const int hv = py_ / 2;  // rows v and Py - v share K's row
  double ksum = 0.0;  // the periodic kernel's sum (its DC coefficient)
  for (int dy = 0; dy <= ey; ++dy)
    for (int dx = 0; dx <= ex; ++dx) ksum += (dx == 0 ? 1.0 : 2.0) * (dy == 0 ? 1.0 : 2.0) * k.value(dx, dy);
  offset_ = mu_ * ksum;
  std::vector<Real> krow(static_cast<std::size_t>(cx_));
  auto apply = [&](int v, const Real* kr) {
    const Real* src = a_ + static_cast<std::size_t>(v) * static_cast<std::size_t>(rs_);
    Real* out = dst + static_cast<std::size_t>(v) * static_cast<std::size_t>(rs_);
    for (int u = 0; u < cx_; ++u) {
      out[2 * u] = src[2 * u] * kr[u];
      out[2 * u + 1] = src[2 * u + 1] * kr[u];
    }
  };
  const double logp = std::log2(static_cast<double>(px_) * py_ / 4.0 + 2.0);
  if (ey + 1 <= 6.0 * logp) {
    // Cosine sums: T(u, dy) = sum_dx c_dx k(dx, dy) cos(2 pi u dx / Px), then per row
    // K(u, v) = sum_dy c_dy cos(2 pi v dy / Py) T(u, dy): (ey+1) axpys of length Px/2+1.
    const std::vector<double> cu = cos_table(px_);
    const std::vector<double> cv = cos_table(py_);
    std::vector<Real> t(static_cast<std::size_t>(ey + 1) * static_cast<std::size_t>(cx_));
    std::vector<Real> coef(static_cast<std::size_t>(ey + 1));
    std::vector<double> kd(static_cast<std::size_t>(ex) + 1);
    for (int dy = 0; dy <= ey; ++dy) {
      for (int dx = 0; dx <= ex; ++dx)
        kd[static_cast<std::size_t>(dx)] = (dx == 0 ? 1.0 : 2.0) * (dy == 0 ? 1.0 : 2.0) * k.value(dx, dy) * scale;
      Real* trow = t.data() + static_cast<std::size_t>(dy) * static_cast<std::size_t>(cx_);
      for (int u = 0; u < cx_; ++u) {
        double s = 0.0;
        std::int64_t m = 0;  // u * dx mod Px
        for (int dx = 0; dx <= ex; ++dx) {
          s += kd[static_cast<std::size_t>(dx)] * cu[static_cast<std::size_t>(m)];
          m += u;
          if (m >= px_) m -= px_;
        }
        trow[u] = static_cast<Real>(s);
      }
    }
    for (int v = 0; v <= hv; ++v) {
      std::int64_t m = 0;  // v * dy mod Py
      for (int dy = 0; dy <= ey; ++dy) {
        coef[static_cast<std::size_t>(dy)] = static_cast<Real>(cv[static_cast<std::size_t>(m)]);
        m += v;
        if (m >= py_) m -= py_;
      }
      combine_rows(krow.data(), t.data(), coef.data(), ey + 1, cx_);
      apply(v, krow.data());
      if (v != 0 && v != py_ - v) apply(py_ - v, krow.data());
    }
    return;
  }
  // Large kernels: the real quarter by a 2-D DCT-I (REDFT00), which equals the same
  // cosine sums.
  const int kx = px_ / 2 + 1;
  const int ky = py_ / 2 + 1;
  Real* q = fft_alloc<Real>(static_cast<std::size_t>(kx) * static_cast<std::size_t>(ky));
  std::fill(q, q + static_cast<std::size_t>(kx) * static_cast<std::size_t>(ky), Real(0));
  for (int dy = 0; dy <= ey; ++dy)
    for (int dx = 0; dx <= ex; ++dx)
      q[static_cast<std::size_t>(dy) * static_cast<std::size_t>(kx) + static_cast<std::size_t>(dx)] =
          static_cast<Real>(k.value(dx, dy) * scale);
  try {
    PlanCache<Real>::run(PlanKind::dct, ky, kx, q);
  } catch (...) {
    Fftw<Real>::release(q);
    throw;
  }
  for (int v = 0; v <= hv; ++v) {
    const Real* kr = q + static_cast<std::size_t>(v) * static_cast<std::size_t>(kx);
    apply(v, kr);
    if (v != 0 && v != py_ - v) apply(py_ - v, kr);
  }
  Fftw<Real>::release(q);
}

template class MaskSpectrum<float>;
template class MaskSpectrum<double>;

}  // namespace chargenav::detail
