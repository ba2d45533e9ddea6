/// DistanceField (grid/fields.hpp): the exact clearance of every cell centre by a
/// separable squared EDT in exact integer arithmetic, and its local update.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "chargenav/core/error.hpp"
#include "fields_detail.hpp"

namespace chargenav {

using namespace detail;

namespace {

// Lower envelope of parabolas, exact integer arithmetic (the rows of the transform).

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
  const std::vector<Cell> cells = checked_update_cells(map, values_.size(), stride_, new_obstacles, "DistanceField");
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

void DistanceField::update_freed(const GridMap& map, std::span<const Cell> freed, double cap_m) {
  if (!(cap_m > 0.0))
    throw InvalidInput("DistanceField::update_freed: cap_m must be a positive distance in m (or +inf), got " +
                       std::to_string(cap_m));
  if (values_.size() != map.padded_size() || stride_ != map.stride())
    throw InvalidInput("DistanceField::update_freed: the field was computed for another map size (padded size " +
                       std::to_string(values_.size()) + ", this " + std::to_string(map.width()) + "x" +
                       std::to_string(map.height()) + " map's is " + std::to_string(map.padded_size()) + ")");
  if (freed.empty()) return;
  int bx0 = map.width(), by0 = map.height(), bx1 = -1, by1 = -1;
  for (Cell c : freed) {
    if (!map.in_bounds(c) || map.blocked(c))
      throw InvalidInput("DistanceField::update_freed: freed cell (" + std::to_string(c.x) + "," +
                         std::to_string(c.y) + ") must be a free cell of the " + std::to_string(map.width()) + "x" +
                         std::to_string(map.height()) + " map after the change");
    bx0 = std::min(bx0, c.x);
    by0 = std::min(by0, c.y);
    bx1 = std::max(bx1, c.x);
    by1 = std::max(by1, c.y);
  }
  const int w = map.width();
  const int h = map.height();
  // R cells: a cell centre within cap_m of a freed square is < cap/res + 1/2 cells away.
  const double rd = std::ceil(cap_m / map.resolution()) + 1.0;
  const double big = static_cast<double>(std::max(w, h));
  const int r = rd < big ? static_cast<int>(rd) : static_cast<int>(big);
  // The inner box (values rewritten) and the window (obstacles seen), both clamped.
  const int ix0 = std::max(0, bx0 - r), iy0 = std::max(0, by0 - r);
  const int ix1 = std::min(w - 1, bx1 + r), iy1 = std::min(h - 1, by1 + r);
  const int wx0 = std::max(0, bx0 - 2 * r), wy0 = std::max(0, by0 - 2 * r);
  const int wx1 = std::min(w - 1, bx1 + 2 * r), wy1 = std::min(h - 1, by1 + 2 * r);
  const int ww = wx1 - wx0 + 1, wh = wy1 - wy0 + 1;
  if (!std::isfinite(cap_m) || 2.0 * static_cast<double>(ww) * wh >= static_cast<double>(map.cell_count())) {
    *this = compute(map);
    return;
  }
  // The EDT of compute() on the window alone (cells outside it are not obstacles).
  const std::uint8_t* occ = map.occupancy();
  const int ms = map.stride();
  auto occ_at = [&](int x, int y) { return occ[static_cast<std::size_t>((y + 1) * ms + x + 1)] != 0; };
  // 1. Columns: the distance (rows) to the nearest obstacle at or below, then at or above.
  constexpr int kNoRow = std::numeric_limits<int>::max();
  std::vector<int> col(static_cast<std::size_t>(ww) * static_cast<std::size_t>(wh), kNoRow);
  auto col_at = [&](int x, int y) -> int& {
    return col[static_cast<std::size_t>(y - wy0) * static_cast<std::size_t>(ww) + static_cast<std::size_t>(x - wx0)];
  };
  bool any = false;
  for (int x = wx0; x <= wx1; ++x) {
    int last = -1;
    for (int y = wy0; y <= wy1; ++y) {
      if (occ_at(x, y)) last = y;
      if (last >= 0) col_at(x, y) = y - last;
    }
    int next = -1;
    for (int y = wy1; y >= wy0; --y) {
      if (occ_at(x, y)) next = y;
      if (next >= 0) col_at(x, y) = std::min(col_at(x, y), next - y);
    }
    any = any || last >= 0;
  }
  // 2. Rows of the inner box: the exact lower envelope of compute().
  EnvelopeScratch s(ww);
  const double half_res = 0.5 * map.resolution();
  double* val = values_.data();
  for (int y = iy0; y <= iy1; ++y) {
    std::int64_t* g = s.g.data();
    for (int x = wx0; x <= wx1; ++x) {
      const int k = col_at(x, y);
      g[x - wx0] = k == kNoRow ? kNone : quarter_sq(k);
    }
    envelope_row(ww, s);
    const std::int64_t* d = s.d.data();
    double* row = val + static_cast<std::size_t>((y + 1) * ms + 1);
    for (int x = ix0; x <= ix1; ++x) {
      const std::int64_t q = d[x - wx0];
      row[x] = q == kNone ? kInf : std::sqrt(static_cast<double>(q)) * half_res;
    }
  }
  // NB: has_obstacles() as compute() would give it: the window saw one, or the rest of
  // the map still holds one (only scanned when the window is empty).
  if (!any && has_obstacles_) has_obstacles_ = map.obstacle_count() > 0;
}

}  // namespace chargenav
