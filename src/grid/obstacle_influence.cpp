/// ObstacleInfluence (grid/fields.hpp, SPEC Eq. 3): the literal untruncated sum by
/// direct summation or a zero-padded FFT convolution, the truncated one by direct
/// scatter or the compact-kernel FFT engine, and local updates.
#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <new>
#include <string>
#include <vector>

#include "chargenav/core/error.hpp"
#include "fields_detail.hpp"

namespace chargenav {

using namespace detail;

namespace {

struct FftwFree {
  void operator()(double* p) const noexcept { fftw_free(p); }
};
using FftwBuffer = std::unique_ptr<double, FftwFree>;

FftwBuffer fftw_buffer(std::size_t n) {
  auto* p = static_cast<double*>(fftw_malloc(sizeof(double) * n));
  if (p == nullptr) throw std::bad_alloc();
  return FftwBuffer(p);
}

/// RAII plan: created and destroyed under the planner mutex.
class Plan {
 public:
  template <class Make>
  explicit Plan(Make make) {
    std::lock_guard lock(detail::fftw_planner_mutex());
    plan_ = make();
  }
  ~Plan() {
    std::lock_guard lock(detail::fftw_planner_mutex());
    if (plan_ != nullptr) fftw_destroy_plan(plan_);
  }
  Plan(const Plan&) = delete;
  Plan& operator=(const Plan&) = delete;
  void execute() const {
    if (plan_ == nullptr) throw InvalidInput("FFTW could not create a plan");
    fftw_execute(plan_);
  }

 private:
  fftw_plan plan_ = nullptr;
};

/// out (padded layout, assigned here, border 0) = linear, zero-padded 2-D
/// convolution of the obstacle mask with an *even* kernel k(|dx|, |dy|):
///   out(n) = sum_o mask(o) * k(|n.x - o.x|, |n.y - o.y|).
///
/// 1. Pad to Px x Py >= (2W-1) x (2H-1), even and 7-smooth: the circular
///    convolution then equals the linear one on the map's cells (offsets in
///    (-W, W) never alias), and the even kernel is its own even extension.
/// 2. Mask spectrum: in-place r2c.
/// 3. Kernel spectrum: the DFT of a real even sequence is real and equals the
///    DCT-I (FFTW REDFT00) of its first half, so only a (Px/2+1) x (Py/2+1) real
///    array is transformed and stored.
/// 4. Multiply, c2r, scale by 1/(Px*Py).
/// Memory: Py*(Px+2) doubles (~ 4 W H) plus the larger of the kernel quarter
/// (~ W H) and the result (padded W H): about 5 * W * H * 8 bytes at the peak.
template <class Kernel>
void fft_convolve_even(const GridMap& map, Kernel kernel, std::vector<double>& out) {
  const int w = map.width();
  const int h = map.height();
  const int px = fft_even_size(2 * w - 1);
  const int py = fft_even_size(2 * h - 1);
  const int cx = px / 2 + 1;        // complex columns of the r2c output
  const int rs = 2 * cx;            // real row stride of the in-place array
  const int kx = px / 2 + 1;        // kernel quarter size (DCT-I lengths)
  const int ky = py / 2 + 1;

  // 1. Zero-padded mask.
  FftwBuffer buf = fftw_buffer(static_cast<std::size_t>(py) * static_cast<std::size_t>(rs));
  FftwBuffer kbuf = fftw_buffer(static_cast<std::size_t>(ky) * static_cast<std::size_t>(kx));
  double* a = buf.get();
  double* kq = kbuf.get();
  auto* spec = reinterpret_cast<fftw_complex*>(a);

  Plan fwd([&] { return fftw_plan_dft_r2c_2d(py, px, a, spec, FFTW_ESTIMATE); });
  Plan inv([&] { return fftw_plan_dft_c2r_2d(py, px, spec, a, FFTW_ESTIMATE); });
  Plan kdct([&] { return fftw_plan_r2r_2d(ky, kx, kq, kq, FFTW_REDFT00, FFTW_REDFT00, FFTW_ESTIMATE); });

  std::fill(a, a + static_cast<std::size_t>(py) * rs, 0.0);
  const std::uint8_t* occ = map.occupancy();
  const int ms = map.stride();
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* src = occ + static_cast<std::size_t>((y + 1) * ms + 1);
    double* dst = a + static_cast<std::size_t>(y) * rs;
    for (int x = 0; x < w; ++x) dst[x] = src[x];
  }
  // 3. Kernel quarter.
  for (int j = 0; j < ky; ++j)
    for (int i = 0; i < kx; ++i) kq[static_cast<std::size_t>(j) * kx + i] = kernel(i, j);

  // 2./3. Transforms.
  fwd.execute();
  kdct.execute();

  // 4. Pointwise product (the kernel spectrum is real), then back.
  for (int v = 0; v < py; ++v) {
    const int kv = std::min(v, py - v);
    const double* krow = kq + static_cast<std::size_t>(kv) * kx;
    fftw_complex* row = spec + static_cast<std::size_t>(v) * cx;
    for (int u = 0; u < cx; ++u) {
      row[u][0] *= krow[u];
      row[u][1] *= krow[u];
    }
  }
  kbuf.reset();  // NB: lowers the peak: the result is allocated only now
  inv.execute();
  detail::assign_zeros(out, map.padded_size());
  const double scale = 1.0 / (static_cast<double>(px) * static_cast<double>(py));
  for (int y = 0; y < h; ++y) {
    const double* src = a + static_cast<std::size_t>(y) * rs;
    double* dst = out.data() + static_cast<std::size_t>((y + 1) * ms + 1);
    for (int x = 0; x < w; ++x) dst[x] = src[x] * scale;
  }
}

/// Rough operation count of fft_convolve_even (for FieldMethod::automatic).
double fft_cost(const GridMap& map) {
  const double n = static_cast<double>(fft_even_size(2 * map.width() - 1)) *
                   static_cast<double>(fft_even_size(2 * map.height() - 1));
  return 6.0 * n * std::log2(std::max(n, 2.0)) + 4.0 * n;
}


/// Kernel rows of the clamped disc for the direct scatter: rows[dy][dx + half[dy]].
struct KernelRows {
  std::vector<int> half;
  std::vector<std::vector<double>> rows;
};

KernelRows kernel_rows(const ObSetup& s, double norm) {
  KernelRows kr;
  kr.half = disc_half_widths(s.lim_sq);
  kr.rows.resize(kr.half.size());
  for (std::size_t dy = 0; dy < kr.half.size(); ++dy) {
    const int hw = kr.half[dy];
    auto& row = kr.rows[dy];
    row.resize(static_cast<std::size_t>(2 * hw + 1));
    for (int dx = -hw; dx <= hw; ++dx)
      row[static_cast<std::size_t>(dx + hw)] =
          s.kernel(static_cast<std::int64_t>(dx) * dx + static_cast<std::int64_t>(dy * dy)) * norm;
  }
  return kr;
}

/// out (padded) += kernel disc around each cell of `cells` (clipped to the map),
/// each sum clamped to at most `cap`.
void scatter(const GridMap& map, const KernelRows& kr, std::span<const Cell> cells, double* out, double cap = kInf) {
  const int w = map.width();
  const int h = map.height();
  const int ms = map.stride();
  const int r = static_cast<int>(kr.half.size()) - 1;
  for (Cell o : cells) {
    const int y_lo = std::max(0, o.y - r);
    const int y_hi = std::min(h - 1, o.y + r);
    for (int y = y_lo; y <= y_hi; ++y) {
      const auto dy = static_cast<std::size_t>(std::abs(y - o.y));
      const int hw = kr.half[dy];
      const int x_lo = std::max(0, o.x - hw);
      const int x_hi = std::min(w - 1, o.x + hw);
      const double* k = kr.rows[dy].data() + (x_lo - o.x + hw);
      double* dst = out + static_cast<std::size_t>((y + 1) * ms + 1 + x_lo);
      const int len = x_hi - x_lo + 1;
      for (int i = 0; i < len; ++i) dst[i] = std::min(dst[i] + k[i], cap);
    }
  }
}

/// Sum of the kernel over the in-map cells of each cell's full disc that lie
/// *outside* the map, added to out for every cell whose disc leaves the map (the
/// outside_is_obstacle term of the direct method). Row prefix sums of one quadrant.
void add_outside_term(const GridMap& map, const ObSetup& s, double* out) {
  const int w = map.width();
  const int h = map.height();
  const int ms = map.stride();
  const auto r = static_cast<int>(isqrt(s.full_sq));
  const int ex = std::min(r, w - 1);
  const int ey = std::min(r, h - 1);
  // pre[dy][a] = sum_{dx = 0..a-1} k(dx, dy) over the full disc (a = 0..ex+1).
  const auto pw = static_cast<std::size_t>(ex) + 2;
  std::vector<double> pre(static_cast<std::size_t>(ey + 1) * pw, 0.0);
  std::vector<int> half(static_cast<std::size_t>(ey) + 1);
  for (int dy = 0; dy <= ey; ++dy) {
    const auto hw = static_cast<int>(isqrt(s.full_sq - static_cast<std::int64_t>(dy) * dy));
    half[static_cast<std::size_t>(dy)] = hw;
    double* p = pre.data() + static_cast<std::size_t>(dy) * pw;
    for (int a = 0; a <= ex; ++a)
      p[a + 1] = p[a] + (a <= hw ? s.kernel(static_cast<std::int64_t>(a) * a + static_cast<std::int64_t>(dy) * dy) : 0.0);
  }
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (x >= r && x + r < w && y >= r && y + r < h) {
        x = std::max(x, w - r - 1);  // the rest of the row's interior has no outside term
        continue;
      }
      // in-map part of the disc: rows y+dy in [0, h), columns [x - hw, x + hw] clipped.
      double inside = 0.0;
      for (int yy = std::max(0, y - r); yy <= std::min(h - 1, y + r); ++yy) {
        const int dy = std::abs(yy - y);
        const int hw = half[static_cast<std::size_t>(dy)];
        const double* p = pre.data() + static_cast<std::size_t>(dy) * pw;
        const int left = std::min(hw, x);           // columns x-1 .. x-left
        const int right = std::min(hw, w - 1 - x);  // columns x+1 .. x+right
        inside += p[left + 1] + p[right + 1] - p[1];
      }
      out[static_cast<std::size_t>((y + 1) * ms + 1 + x)] += s.z_full - inside;
    }
  }
}

double direct_ob_cost(const GridMap& map, const ObSetup& s) {
  const std::vector<int> half = disc_half_widths(s.lim_sq);
  double kcells = 0.0;
  for (std::size_t dy = 0; dy < half.size(); ++dy) kcells += (dy == 0 ? 1.0 : 2.0) * (2.0 * half[dy] + 1.0);
  double cost = static_cast<double>(count_obstacles(map)) * kcells;
  if (s.outside) {
    const double r = std::sqrt(static_cast<double>(s.full_sq));
    const double band = std::min(static_cast<double>(map.cell_count()), 2.0 * r * (map.width() + map.height()));
    cost += band * (2.0 * r + 1.0);
  }
  return cost;
}

void ob_direct(const GridMap& map, const ObSetup& s, std::vector<double>& values) {
  detail::assign_zeros(values, map.padded_size());
  const KernelRows kr = kernel_rows(s, 1.0);
  std::vector<Cell> obs;
  obs.reserve(static_cast<std::size_t>(count_obstacles(map)));
  for (int y = 0; y < map.height(); ++y)
    for (int x = 0; x < map.width(); ++x)
      if (map.blocked({x, y})) obs.push_back({x, y});
  scatter(map, kr, obs, values.data());
  if (s.outside) add_outside_term(map, s, values.data());
  for (int y = 0; y < map.height(); ++y) {
    double* row = values.data() + static_cast<std::size_t>((y + 1) * map.stride() + 1);
    for (int x = 0; x < map.width(); ++x) row[x] = ob_value(s, row[x]);
  }
}

}  // namespace

namespace detail {

ObSetup ob_setup(const GridMap& map, const ObstacleInfluenceOptions& opt) {
  const double tr = opt.truncation_radius_m;
  if (std::isnan(tr) || tr < 0.0) {
    throw InvalidInput("ObstacleInfluenceOptions.truncation_radius_m must be 0 (exact) or a positive distance in m, got " +
                       std::to_string(tr));
  }
  ObSetup s;
  s.truncated = tr > 0.0 && std::isfinite(tr);
  s.area = opt.scaling == ObScaling::area_fraction;
  s.outside = opt.outside_is_obstacle;
  s.res = map.empty() ? 1.0 : map.resolution();
  if ((s.area || s.outside) && !s.truncated) {
    throw InvalidInput(std::string("ObstacleInfluenceOptions.truncation_radius_m must be a finite distance > 0 m with ") +
                       (s.area ? "scaling = area_fraction (Z sums the whole disc)" : "outside_is_obstacle = true") +
                       ", got " + std::to_string(tr));
  }
  if (map.empty()) return s;
  const int w = map.width();
  const int h = map.height();
  const std::int64_t max_sq = static_cast<std::int64_t>(w - 1) * (w - 1) + static_cast<std::int64_t>(h - 1) * (h - 1);
  s.lim_sq = s.truncated ? radius_limit_sq(tr, s.res, w, h) : max_sq;
  if (s.area || s.outside) {
    if (tr / s.res > static_cast<double>(kMaxFullRadiusCells))
      throw InvalidInput("ObstacleInfluenceOptions.truncation_radius_m must be at most " +
                         std::to_string(kMaxFullRadiusCells) + " cells (" +
                         std::to_string(kMaxFullRadiusCells * s.res) + " m) with area_fraction or outside_is_obstacle, got " +
                         std::to_string(tr));
    s.full_sq = radius_full_sq(tr, s.res);
    const std::int64_t r = isqrt(s.full_sq);
    double z = 0.0;
    for (std::int64_t dy = -r; dy <= r; ++dy) {
      const std::int64_t hw = isqrt(s.full_sq - dy * dy);
      for (std::int64_t dx = -hw; dx <= hw; ++dx) z += s.kernel(dx * dx + dy * dy);
    }
    s.z_full = z;
    s.k_min = s.kernel(s.full_sq);
  } else {
    s.full_sq = s.lim_sq;
    s.k_min = s.kernel(s.lim_sq);
  }
  return s;
}

detail::EvenKernel ob_kernel(const GridMap& map, const ObSetup& s) {
  detail::EvenKernel k;
  const auto r = static_cast<int>(isqrt(s.lim_sq));
  k.ex = std::min(r, map.width() - 1);
  k.ey = std::min(r, map.height() - 1);
  k.table.assign(static_cast<std::size_t>(k.ex + 1) * static_cast<std::size_t>(k.ey + 1), 0.0);
  for (int dy = 0; dy <= k.ey; ++dy)
    for (int dx = 0; dx <= k.ex; ++dx) {
      const std::int64_t q = static_cast<std::int64_t>(dx) * dx + static_cast<std::int64_t>(dy) * dy;
      if (q <= s.lim_sq) k.table[static_cast<std::size_t>(dy) * static_cast<std::size_t>(k.ex + 1) + dx] = s.kernel(q);
    }
  return k;
}

FieldMethod resolve_ob_method(const GridMap& map, const ObSetup& s, FieldMethod m) {
  if (m != FieldMethod::automatic) return m;
  const auto r = static_cast<int>(isqrt(s.lim_sq));
  const double fft = engine_cost(map, std::min(r, map.width() - 1), std::min(r, map.height() - 1), s.area);
  return direct_ob_cost(map, s) <= fft ? FieldMethod::direct : FieldMethod::fft;
}

}  // namespace detail

ObstacleInfluence ObstacleInfluence::compute(const GridMap& map, const ObstacleInfluenceOptions& opt) {
  const ObSetup s = ob_setup(map, opt);
  ObstacleInfluence ob;
  ob.stride_ = map.stride();
  ob.options_ = opt;
  if (map.empty()) return ob;
  const int w = map.width();
  const int h = map.height();
  const int ms = map.stride();
  const double res = map.resolution();
  const std::int64_t m_obs = count_obstacles(map);
  if (m_obs == 0 && !s.outside) {
    ob.values_ = zero_padded(map);
    return ob;
  }

  if (s.truncated) {
    const FieldMethod method = resolve_ob_method(map, s, opt.method);
    if (method == FieldMethod::direct) {
      ob_direct(map, s, ob.values_);
      return ob;
    }
    // Compact kernel: padded to W + r only; single precision for area_fraction.
    ob.values_ = zero_padded(map);
    const detail::EvenKernel k = ob_kernel(map, s);
    const auto kind = s.outside ? detail::MaskKind::free_cells : detail::MaskKind::obstacles;
    if (s.area) {
      detail::MaskSpectrum<float> spec(map, kind, k.ex, k.ey);
      spec.convolve(k, true, ob_sink<float>(map, s, kind, ob.values_.data()));
    } else {
      detail::MaskSpectrum<double> spec(map, kind, k.ex, k.ey);
      spec.convolve(k, true, ob_sink<double>(map, s, kind, ob.values_.data()));
    }
    return ob;
  }

  // The literal untruncated Eq. 3 (per_cell): every offset of the map.
  const std::int64_t lim_sq = s.lim_sq;
  auto kernel = [res, lim_sq](int dx, int dy) {
    const std::int64_t q = static_cast<std::int64_t>(dx) * dx + static_cast<std::int64_t>(dy) * dy;
    return q <= lim_sq ? 1.0 / (1.0 + res * std::sqrt(static_cast<double>(q))) : 0.0;
  };

  // Choose the algorithm. Direct = scatter every obstacle's disc (or, exact, the
  // whole kernel window): m_obs * (kernel cells) multiply-adds.
  FieldMethod method = opt.method;
  if (method == FieldMethod::automatic) method = direct_ob_cost(map, s) <= fft_cost(map) ? FieldMethod::direct : FieldMethod::fft;

  if (method == FieldMethod::direct) {
    ob_direct(map, s, ob.values_);
    return ob;
  }

  fft_convolve_even(map, kernel, ob.values_);
  double* out = ob.values_.data();
  // Every nonzero term is >= k_min, so a value below k_min/2 is FFT noise on an
  // exact 0 (no obstacle in range): make it exactly 0. NB: keeps Ob >= 0.
  const double k_min = 1.0 / (1.0 + res * std::sqrt(static_cast<double>(lim_sq)));
  for (int y = 0; y < h; ++y) {
    double* row = out + static_cast<std::size_t>((y + 1) * ms + 1);
    for (int x = 0; x < w; ++x)
      if (row[x] < 0.5 * k_min) row[x] = 0.0;
  }
  return ob;
}

void ObstacleInfluence::update(const GridMap& map, std::span<const Cell> new_obstacles) {
  const std::vector<Cell> cells = checked_update_cells(map, values_.size(), stride_, new_obstacles, "ObstacleInfluence");
  if (cells.empty()) return;
  const ObSetup s = ob_setup(map, options_);
  if (!s.truncated) {
    *this = compute(map, options_);  // NB: the literal Eq. 3 reaches every cell
    return;
  }
  const KernelRows kr = kernel_rows(s, s.area ? 1.0 / s.z_full : 1.0);
  scatter(map, kr, cells, values_.data(), s.area ? 1.0 : kInf);
}

}  // namespace chargenav
