#include "chargenav/grid/fields.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <new>
#include <numbers>
#include <span>
#include <string>
#include <type_traits>

#include "chargenav/core/error.hpp"
#include "fft_engine.hpp"

namespace chargenav {
namespace detail {

/// NB: FFTW's planner (plan creation and destruction) is not thread-safe;
/// fftw_execute on distinct plans is. Every plan in chargenav goes through this.
std::mutex& fftw_planner_mutex() {
  static std::mutex m;
  return m;
}

}  // namespace detail

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Relative tolerance of the "within radius r" tests (documented in fields.hpp).
constexpr double kRadiusTolerance = 1e-9;

// ---------------------------------------------------------------------------
// Small helpers
// ---------------------------------------------------------------------------

/// Exact integer square root: the largest s with s*s <= n (n >= 0).
std::int64_t isqrt(std::int64_t n) {
  auto s = static_cast<std::int64_t>(std::sqrt(static_cast<double>(n)));
  while (s > 0 && s * s > n) --s;
  while ((s + 1) * (s + 1) <= n) ++s;
  return s;
}

/// The largest squared lattice offset dx^2+dy^2 (in cells) inside radius r (m),
/// clamped to the largest offset the map can hold, so a huge r costs nothing extra.
std::int64_t radius_limit_sq(double radius_m, double res, int w, int h) {
  const auto max_sq = static_cast<std::int64_t>(w - 1) * (w - 1) + static_cast<std::int64_t>(h - 1) * (h - 1);
  const double q = radius_m / res * (1.0 + kRadiusTolerance);
  const double q2 = q * q;
  if (!(q2 < static_cast<double>(max_sq) + 1.0)) return max_sq;
  return std::min(max_sq, static_cast<std::int64_t>(std::floor(q2)));
}

using detail::fft_even_size;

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

/// The padded-layout vector of a map, all zero (borders included).
std::vector<double> zero_padded(const GridMap& map) {
  std::vector<double> v;
  detail::assign_zeros(v, map.padded_size());
  return v;
}

/// Number of obstacle cells (in-map only).
std::int64_t count_obstacles(const GridMap& map) { return static_cast<std::int64_t>(map.obstacle_count()); }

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


/// Half-widths of the lattice disc dx^2+dy^2 <= lim_sq: half[dy] for dy = 0..R.
std::vector<int> disc_half_widths(std::int64_t lim_sq) {
  const auto r = static_cast<int>(isqrt(lim_sq));
  std::vector<int> half(static_cast<std::size_t>(r) + 1);
  for (int dy = 0; dy <= r; ++dy)
    half[static_cast<std::size_t>(dy)] = static_cast<int>(isqrt(lim_sq - static_cast<std::int64_t>(dy) * dy));
  return half;
}

/// The squared lattice radius of r (m) *without* clamping to the map.
std::int64_t radius_full_sq(double radius_m, double res) {
  const double q = radius_m / res * (1.0 + kRadiusTolerance);
  return static_cast<std::int64_t>(std::floor(q * q));
}

/// Largest lattice half-width accepted where the whole (unclamped) disc is summed.
constexpr std::int64_t kMaxFullRadiusCells = 4096;

/// Lattice cells in the full disc dx^2+dy^2 <= lim_sq.
std::int64_t disc_cells(std::int64_t lim_sq) {
  const std::int64_t r = isqrt(lim_sq);
  std::int64_t n = 0;
  for (std::int64_t dy = -r; dy <= r; ++dy) n += 2 * isqrt(lim_sq - dy * dy) + 1;
  return n;
}

/// Validates the padded layout of a field against a map (updates).
void check_same_size(const GridMap& map, std::size_t field_size, int field_stride, const char* what) {
  if (field_size != map.padded_size() || field_stride != map.stride())
    throw InvalidInput(std::string(what) + "::update: the field was computed for another map size (padded size " +
                       std::to_string(field_size) + ", this " + std::to_string(map.width()) + "x" +
                       std::to_string(map.height()) + " map's is " + std::to_string(map.padded_size()) + ")");
}

/// The listed cells, checked (in the map, blocked in it) and without duplicates.
std::vector<Cell> checked_new_cells(const GridMap& map, std::span<const Cell> cells, const char* what) {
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

// ---------------------------------------------------------------------------
// Lower envelope of parabolas, exact integer arithmetic (distance field rows)
// ---------------------------------------------------------------------------

constexpr std::int64_t kNone = std::numeric_limits<std::int64_t>::max();

/// Scratch of one row of the distance transform (sized once per compute).
struct EnvelopeScratch {
  std::vector<std::int64_t> g, f, zn, zd, d;
  std::vector<int> v;
  explicit EnvelopeScratch(int w)
      : g(static_cast<std::size_t>(w)),
        f(static_cast<std::size_t>(w) + 1),
        zn(static_cast<std::size_t>(w) + 2),
        zd(static_cast<std::size_t>(w) + 2),
        d(static_cast<std::size_t>(w)),
        v(static_cast<std::size_t>(w) + 1) {}
};

/// One row: d[x] = min(g[x], min_j (2x+1 - 2j)^2 + f[j]) over the W+1 cell edges j
/// (f[j] = min(g[j-1], g[j]), kNone = no obstacle). All values are in quarter
/// cells^2 (4 (distance/res)^2) and exact integers.
/// NB: breakpoints z[k] = zn/zd are kept as exact rationals (zd > 0) and compared by
/// cross-multiplication, so there is no division and no rounding (|zn| zd < 2^62
/// for maps below ~10^5 cells a side).
void envelope_row(int w, EnvelopeScratch& s) {
  std::int64_t* g = s.g.data();
  std::int64_t* f = s.f.data();
  f[0] = g[0];
  for (int j = 1; j < w; ++j) f[j] = std::min(g[j - 1], g[j]);
  f[w] = g[w - 1];
  int* v = s.v.data();
  std::int64_t* zn = s.zn.data();
  std::int64_t* zd = s.zd.data();
  int k = -1;
  for (int q = 0; q <= w; ++q) {
    if (f[q] == kNone) continue;
    const std::int64_t cq = 2 * static_cast<std::int64_t>(q);
    const std::int64_t hq = f[q] + cq * cq;
    if (k < 0) {
      k = 0;
      v[0] = q;
      continue;
    }
    std::int64_t sn = 0;
    std::int64_t sd = 1;
    for (;;) {
      const int p = v[k];
      const std::int64_t cp = 2 * static_cast<std::int64_t>(p);
      sn = hq - (f[p] + cp * cp);  // s = sn / sd, the intersection with parabola p
      sd = 2 * (cq - cp);
      if (k == 0 || sn * zd[k] > zn[k] * sd) break;  // s > z[k]: keep p
      --k;
    }
    ++k;
    v[k] = q;
    zn[k] = sn;
    zd[k] = sd;
  }
  std::int64_t* d = s.d.data();
  if (k < 0) {
    for (int x = 0; x < w; ++x) d[x] = g[x];
    return;
  }
  int j = 0;
  for (int x = 0; x < w; ++x) {
    const std::int64_t xs = 2 * static_cast<std::int64_t>(x) + 1;
    while (j < k && zn[j + 1] < xs * zd[j + 1]) ++j;
    const std::int64_t e = xs - 2 * static_cast<std::int64_t>(v[j]);
    d[x] = std::min(g[x], e * e + f[v[j]]);
  }
}

/// (2a - 1)_+^2: a cell offset's contribution in quarter cells^2.
inline std::int64_t quarter_sq(std::int64_t a) {
  const std::int64_t t = a == 0 ? 0 : 2 * a - 1;
  return t * t;
}

}  // namespace

// ---------------------------------------------------------------------------
// DistanceField
// ---------------------------------------------------------------------------

DistanceField DistanceField::compute(const GridMap& map) {
  DistanceField df;
  df.stride_ = map.stride();
  if (map.empty()) return df;
  const int w = map.width();
  const int h = map.height();
  const int ms = map.stride();
  const std::uint8_t* occ = map.occupancy();
  detail::assign_zeros(df.values_, map.padded_size());
  double* val = df.values_.data();
  auto row_of = [&](int y) { return val + static_cast<std::size_t>((y + 1) * ms + 1); };
  auto occ_row = [&](int y) { return occ + static_cast<std::size_t>((y + 1) * ms + 1); };

  // The nearest point of obstacle square (a, b) to the centre of cell (x, y) is at
  // (max(|x-a| - 1/2, 0), max(|y-b| - 1/2, 0)) cells: in quarter cells^2,
  // 4 d^2 = (2|dx| - 1)_+^2 + (2|dy| - 1)_+^2, separable (docs/fields.md).
  // 1. Columns: k = |y - nearest obstacle row| in the cell's column (cells). The
  //    downward sweep stores the distance to the nearest obstacle at or below in the
  //    output array itself (+inf: none); the upward sweep takes the min with the
  //    nearest at or above and, row by row, immediately runs step 2 on the finished
  //    row (one pass over the array less).
  {
    std::vector<int> last(static_cast<std::size_t>(w), -1);
    for (int y = 0; y < h; ++y) {
      const std::uint8_t* o = occ_row(y);
      double* r = row_of(y);
      int* l = last.data();
      for (int x = 0; x < w; ++x) {
        l[x] = o[x] ? y : l[x];
        r[x] = l[x] < 0 ? kInf : static_cast<double>(y - l[x]);
      }
    }
  }
  // 2. Rows: g(x) = (2k - 1)_+^2; the row's squared clearance is the min of g(x)
  //    (the cell's own column) and the lower envelope of the W+1 parabolas
  //    (2x+1 - 2j)^2 + min(g(j-1), g(j)) of the cell edges j, in exact integers.
  EnvelopeScratch s(w);
  std::vector<int> next(static_cast<std::size_t>(w), -1);
  const double half_res = 0.5 * map.resolution();
  bool any = false;
  for (int y = h - 1; y >= 0; --y) {
    const std::uint8_t* o = occ_row(y);
    double* r = row_of(y);
    int* nx = next.data();
    std::int64_t* g = s.g.data();
    for (int x = 0; x < w; ++x) {
      nx[x] = o[x] ? y : nx[x];
      const double k = nx[x] >= 0 ? std::min(r[x], static_cast<double>(nx[x] - y)) : r[x];
      g[x] = k == kInf ? kNone : quarter_sq(static_cast<std::int64_t>(k));
    }
    envelope_row(w, s);
    const std::int64_t* d = s.d.data();
    for (int x = 0; x < w; ++x) {
      const std::int64_t q = d[x];
      any = any || q != kNone;
      r[x] = q == kNone ? kInf : std::sqrt(static_cast<double>(q)) * half_res;
    }
  }
  df.has_obstacles_ = any;
  return df;
}

void DistanceField::update(const GridMap& map, std::span<const Cell> new_obstacles, double cap_m) {
  if (!(cap_m > 0.0))
    throw InvalidInput("DistanceField::update: cap_m must be a positive distance in m (or +inf), got " +
                       std::to_string(cap_m));
  check_same_size(map, values_.size(), stride_, "DistanceField");
  const std::vector<Cell> cells = checked_new_cells(map, new_obstacles, "DistanceField");
  if (cells.empty()) return;
  const int w = map.width();
  const int h = map.height();
  const int ms = map.stride();
  const double half_res = 0.5 * map.resolution();
  // Every cell with a value < cap_m relative to a new square lies within q_lim
  // quarter cells^2 (a superset is harmless: min() with an exact distance to an
  // obstacle square never breaks the invariant "exact below cap, >= cap otherwise").
  const std::int64_t q_max = quarter_sq(w) + quarter_sq(h);
  const double qd = std::ceil(std::pow(cap_m / half_res, 2.0)) + 1.0;
  const std::int64_t q_lim = qd < static_cast<double>(q_max) ? static_cast<std::int64_t>(qd) : q_max;
  const auto ry = static_cast<int>(std::min<std::int64_t>(h - 1, (isqrt(q_lim) + 1) / 2));
  const auto rx_max = static_cast<int>(std::min<std::int64_t>(w - 1, (isqrt(q_lim) + 1) / 2));
  // NB: every value is sqrt((double)(qx + qy)) * half_res, the very double compute()
  // produces. For a batch, distances are tabulated once on the quadrant (when it is
  // small) so the per-cell loops are plain vectorisable mins; else one row at a time.
  const auto tw = static_cast<std::size_t>(rx_max) + 1;
  const bool tabulate = cells.size() > 1 && static_cast<double>(tw) * (ry + 1) <= static_cast<double>(1 << 20);
  std::vector<double> tab;
  if (tabulate) {
    tab.assign(tw * static_cast<std::size_t>(ry + 1), kInf);
    for (int dy = 0; dy <= ry; ++dy)
      for (int a = 0; a <= rx_max; ++a)
        tab[static_cast<std::size_t>(dy) * tw + static_cast<std::size_t>(a)] =
            std::sqrt(static_cast<double>(quarter_sq(a) + quarter_sq(dy))) * half_res;
  }
  std::vector<double> row_tab(tabulate ? 0 : tw);
  double* val = values_.data();
  for (Cell c : cells) {
    for (int y = std::max(0, c.y - ry); y <= std::min(h - 1, c.y + ry); ++y) {
      const int dy = std::abs(y - c.y);
      const std::int64_t qy = quarter_sq(dy);
      if (qy > q_lim) continue;
      const auto hw = static_cast<int>(std::min<std::int64_t>(rx_max, (isqrt(q_lim - qy) + 1) / 2));
      const double* t = nullptr;
      if (tabulate) {
        t = tab.data() + static_cast<std::size_t>(dy) * tw;
      } else {
        for (int a = 0; a <= hw; ++a)
          row_tab[static_cast<std::size_t>(a)] = std::sqrt(static_cast<double>(quarter_sq(a) + qy)) * half_res;
        t = row_tab.data();
      }
      double* centre = val + static_cast<std::size_t>((y + 1) * ms + 1 + c.x);
      const int right = std::min(hw, w - 1 - c.x);  // x = c.x .. c.x + right
      for (int i = 0; i <= right; ++i) centre[i] = std::min(centre[i], t[i]);
      const int left = std::min(hw, c.x);  // x = c.x - 1 .. c.x - left
      for (int i = 1; i <= left; ++i) centre[-i] = std::min(centre[-i], t[i]);
    }
  }
  has_obstacles_ = true;
}

// ---------------------------------------------------------------------------
// ObstacleInfluence (SPEC Eq. 3)
// ---------------------------------------------------------------------------

/// Private access for the free functions of this file.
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

namespace {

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

/// The final value from the raw sum S over counted cells (see ObSetup): exact 0
/// below k_min/2, and for area_fraction S/Z with exact 1 within k_min/2 of Z.
inline double ob_value(const ObSetup& s, double raw) {
  if (raw < 0.5 * s.k_min) return 0.0;
  if (!s.area) return raw;
  if (s.z_full - raw < 0.5 * s.k_min) return 1.0;
  return std::min(1.0, raw / s.z_full);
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

/// Cost of the compact-kernel FFT path (one forward + one inverse), for `automatic`.
double engine_cost(const GridMap& map, int ex, int ey, bool single) {
  const double n = detail::MaskSpectrum<double>::padded_cells(map, ex, ey);
  return (single ? 0.6 : 1.0) * (6.0 * n * std::log2(std::max(n, 2.0)) + 4.0 * n);
}

/// The chosen algorithm of a truncated Ob.
FieldMethod resolve_ob_method(const GridMap& map, const ObSetup& s, FieldMethod m) {
  if (m != FieldMethod::automatic) return m;
  const auto r = static_cast<int>(isqrt(s.lim_sq));
  const double fft = engine_cost(map, std::min(r, map.width() - 1), std::min(r, map.height() - 1), s.area);
  return direct_ob_cost(map, s) <= fft ? FieldMethod::direct : FieldMethod::fft;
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
  check_same_size(map, values_.size(), stride_, "ObstacleInfluence");
  const std::vector<Cell> cells = checked_new_cells(map, new_obstacles, "ObstacleInfluence");
  if (cells.empty()) return;
  const ObSetup s = ob_setup(map, options_);
  if (!s.truncated) {
    *this = compute(map, options_);  // NB: the literal Eq. 3 reaches every cell
    return;
  }
  const KernelRows kr = kernel_rows(s, s.area ? 1.0 / s.z_full : 1.0);
  scatter(map, kr, cells, values_.data(), s.area ? 1.0 : kInf);
}

// ---------------------------------------------------------------------------
// ObstacleDensity (SPEC Eq. 7)
// ---------------------------------------------------------------------------

std::vector<double> DensityValues::to_vector() const {
  std::vector<double> v(n_);
  for (std::size_t i = 0; i < n_; ++i) v[i] = (*this)[i];
  return v;
}

namespace {

struct DensitySetup {
  double scale = 0.0;          ///< res^2 / (pi r^2)
  std::int64_t lim_sq = 0;     ///< disc clamped to the map
  std::int64_t full_cells = 0; ///< lattice cells of the whole disc (outside_is_obstacle)
  int r = 0;                   ///< isqrt(lim_sq)
};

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

double mask_ones(const GridMap& map, bool outside) {
  const auto obs = static_cast<double>(count_obstacles(map));
  return outside ? static_cast<double>(map.cell_count()) - obs : obs;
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
  check_same_size(map, counts_.size(), stride_, "ObstacleDensity");
  const std::vector<Cell> cells = checked_new_cells(map, new_obstacles, "ObstacleDensity");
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

// ---------------------------------------------------------------------------
// Ob and E together
// ---------------------------------------------------------------------------

InfluenceAndDensity compute_influence_and_density(const GridMap& map, const ObstacleInfluenceOptions& ob_opt,
                                                  const DensityOptions& e_opt) {
  const ObSetup os = ob_setup(map, ob_opt);
  const DensitySetup ds = density_setup(map, e_opt);
  InfluenceAndDensity out;
  if (map.empty() || !os.truncated || ob_opt.outside_is_obstacle != e_opt.outside_is_obstacle ||
      (count_obstacles(map) == 0 && !os.outside)) {
    // Nothing to share (the literal untruncated Ob keeps its own, bit-identical path;
    // different outside rules transform different masks).
    out.influence = ObstacleInfluence::compute(map, ob_opt);
    out.density = ObstacleDensity::compute(map, e_opt);
    return out;
  }
  const FieldMethod ob_m = resolve_ob_method(map, os, ob_opt.method);
  const FieldMethod e_m = resolve_density_method(map, ds, e_opt.method);
  const bool outside = e_opt.outside_is_obstacle;
  const bool single_e = counts_fit_single(map, ds, mask_ones(map, outside));
  // Share the forward transform when both are FFTs of one precision: Ob
  // per_cell needs double; E needs double when its single-precision bound fails.
  const bool share = ob_m == FieldMethod::fft && e_m == FieldMethod::fft && (os.area ? single_e : true);
  if (!share) {
    out.influence = ObstacleInfluence::compute(map, ob_opt);
    out.density = ObstacleDensity::compute(map, e_opt);
    return out;
  }
  FieldsAccess::init(out.influence, map, ob_opt);
  FieldsAccess::init(out.density, map, e_opt, ds.scale);
  std::vector<double>& ob_values = FieldsAccess::values(out.influence);
  std::vector<std::uint32_t>& counts = FieldsAccess::counts(out.density);
  const detail::EvenKernel kob = ob_kernel(map, os);
  const detail::EvenKernel ke = disc_kernel(map, ds.lim_sq);
  const auto kind = outside ? detail::MaskKind::free_cells : detail::MaskKind::obstacles;
  const int rx = std::max(kob.ex, ke.ex);
  const int ry = std::max(kob.ey, ke.ey);
  double max_dev = 0.0;
  detail::assign_zeros(ob_values, map.padded_size());
  detail::assign_zeros(counts, map.padded_size());
  if (os.area) {
    detail::MaskSpectrum<float> spec(map, kind, rx, ry);
    spec.convolve(kob, false, ob_sink<float>(map, os, kind, ob_values.data()));
    spec.convolve(ke, true, density_sink<float>(map, ds, kind, counts.data(), max_dev));
  } else {
    detail::MaskSpectrum<double> spec(map, kind, rx, ry);
    spec.convolve(kob, false, ob_sink<double>(map, os, kind, ob_values.data()));
    spec.convolve(ke, true, density_sink<double>(map, ds, kind, counts.data(), max_dev));
  }
  if (max_dev > 0.25) out.density = ObstacleDensity::compute(map, e_opt);  // NB: never seen; exactness first
  return out;
}

}  // namespace chargenav
