#include "chargenav/search/jps.hpp"

#include <algorithm>
#include <bit>
#include <cstddef>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <string>

#include "chargenav/core/error.hpp"
#include "chargenav/core/memory.hpp"

namespace chargenav {

void JpsWorkspace::reserve(std::size_t padded_size) {
  if (nodes_.size() < padded_size) {
    detail::assign_filled(nodes_, padded_size, Node{0.0, -1, 0u});
    gen_ = 0;
  }
}

void JpsWorkspace::bind(const GridMap& grid) {
  const std::size_t n = grid.padded_size();
  const std::uint8_t* occ = grid.occupancy();
  if (bound_width_ == grid.width() && bound_height_ == grid.height() && occ_copy_.size() == n &&
      std::memcmp(occ_copy_.data(), occ, n) == 0)
    return;
  // NB: O(W*H) once per map (or per edit of it); the memcmp above is what a query pays.
  occ_copy_.assign(occ, occ + n);
  const int S = grid.stride(), H = grid.height() + 2;
  // Bit rows with 64 blocked bits of padding on each side (BitRows in jps.cpp).
  auto build = [&](std::vector<std::uint64_t>& bits, int& words, int rows, int len, auto blocked) {
    words = (len + 63) / 64 + 2;
    bits.assign(static_cast<std::size_t>(rows) * words, ~std::uint64_t{0});
    for (int r = 0; r < rows; ++r) {
      std::uint64_t* row = bits.data() + static_cast<std::size_t>(r) * words;
      for (int p = 0; p < len; ++p)
        if (!blocked(r, p)) row[(p + 64) >> 6] &= ~(std::uint64_t{1} << ((p + 64) & 63));
    }
  };
  auto at = [&](int x, int y) { return occ[static_cast<std::size_t>(y) * S + x] != 0; };
  build(row_bits_, row_words_, H, S, [&](int r, int p) { return at(p, r); });
  build(col_bits_, col_words_, S, H, [&](int r, int p) { return at(r, p); });
  bound_width_ = grid.width();
  bound_height_ = grid.height();
}

void JpsWorkspace::begin(std::size_t padded_size) {
  reserve(padded_size);
  if (gen_ >= std::numeric_limits<std::uint32_t>::max() - 4u) {
    for (Node& n : nodes_) n.stamp = 0u;
    gen_ = 0;
  }
  gen_ += 2u;  // NB: stamp == gen_ open, gen_ + 1 closed, anything else unseen
  heap_.clear();
  chain_.clear();
  ++queries_;
}

namespace {

/// Bit rows of blocked cells: bit (p + 64) of row r is position p (p in [0, len));
/// every bit outside that range is set (blocked), so a scan always stops inside
/// the row, and a 64-bit window may start anywhere in [-64, len).
struct BitRows {
  const std::uint64_t* bits;
  int words;   ///< words per row
  int goal_r;  ///< the goal's row
  int goal_p;  ///< the goal's position in that row
  const std::uint64_t* row(int r) const noexcept { return bits + static_cast<std::ptrdiff_t>(r) * words; }
};

/// The 64 positions p..p+63 of a row as one word (bit j = position p + j).
std::uint64_t window(const std::uint64_t* row, int p) noexcept {
  const int b = p + 64, i = b >> 6, off = b & 63;
  const std::uint64_t lo = row[i] >> off;
  return off == 0 ? lo : lo | (row[i + 1] << (64 - off));
}

/// Cardinal jump along row r from position p (free) towards +p (D = 1) or -p
/// (D = -1), 64 cells per step: the first position that is the goal or has a
/// forced neighbour (its side cell free and the side cell behind it blocked), or
/// -1 when an obstacle comes first. The rows r - 1 and r + 1 are the sides.
template <int D>
int scan(const BitRows& k, int r, int p) noexcept {
  const std::uint64_t *R = k.row(r), *U = k.row(r + 1), *L = k.row(r - 1);
  if constexpr (D > 0) {
    const int g = (k.goal_r == r && k.goal_p > p) ? k.goal_p : std::numeric_limits<int>::max();
    for (int n = p + 1;; n += 64) {
      // NB: `behind & ~side` is set where the behind cell is blocked and the side cell free.
      const std::uint64_t b = window(R, n);
      const std::uint64_t stop = b | (window(U, n - 1) & ~window(U, n)) | (window(L, n - 1) & ~window(L, n));
      if (stop != 0) {
        const int j = std::countr_zero(stop);
        if (g <= n + j) return g;  // the goal comes first (it is free, so g == n + j is a jump point too)
        return (b >> j) & 1u ? -1 : n + j;
      }
      if (g < n + 64) return g;
    }
  } else {
    const int g = (k.goal_r == r && k.goal_p < p) ? k.goal_p : std::numeric_limits<int>::min();
    for (int n = p - 64;; n -= 64) {  // the window n..n+63, scanned from its top bit down
      const std::uint64_t b = window(R, n);
      const std::uint64_t stop = b | (window(U, n + 1) & ~window(U, n)) | (window(L, n + 1) & ~window(L, n));
      if (stop != 0) {
        const int j = 63 - std::countl_zero(stop);
        if (g >= n + j) return g;
        return (b >> j) & 1u ? -1 : n + j;
      }
      if (g >= n) return g;
    }
  }
}

/// The map's rows (position = padded x, row = padded y) and columns (position =
/// padded y, row = padded x) as bit rows, and the byte occupancy for single steps.
struct Grids {
  BitRows rows;
  BitRows cols;
  const std::uint8_t* occ;
  int stride;
  int goal;  ///< padded index
};

/// Diagonal jump from c (padded index, column x, row y): each step needs both
/// cardinal side cells free (no corner cutting); stops at the goal or at a cell
/// from which a cardinal jump along DX or DY finds a jump point. -1 when blocked first.
template <int DX, int DY>
int jump_d(const Grids& k, int c, int x, int y) noexcept {
  const std::uint8_t* o = k.occ;
  const int step = DY * k.stride;
  for (int n = c;;) {
    if (o[n + DX] | o[n + step] | o[n + DX + step]) return -1;
    n += DX + step;
    x += DX;
    y += DY;
    if (n == k.goal) return n;
    if (scan<DX>(k.rows, y, x) >= 0 || scan<DY>(k.cols, x, y) >= 0) return n;
  }
}

int jump(const Grids& k, int c, int x, int y, int dx, int dy) noexcept {
  const int row0 = y * k.stride;
  auto along_row = [&](int p) { return p < 0 ? -1 : row0 + p; };
  auto along_col = [&](int p) { return p < 0 ? -1 : p * k.stride + x; };
  switch ((dy + 1) * 3 + (dx + 1)) {
    case 0: return jump_d<-1, -1>(k, c, x, y);
    case 1: return along_col(scan<-1>(k.cols, x, y));
    case 2: return jump_d<1, -1>(k, c, x, y);
    case 3: return along_row(scan<-1>(k.rows, y, x));
    case 5: return along_row(scan<1>(k.rows, y, x));
    case 6: return jump_d<-1, 1>(k, c, x, y);
    case 7: return along_col(scan<1>(k.cols, x, y));
    case 8: return jump_d<1, 1>(k, c, x, y);
    default: return -1;
  }
}

int sign(int v) noexcept { return (v > 0) - (v < 0); }

void check_endpoint(const GridMap& grid, Cell c, const char* which) {
  if (grid.in_bounds(c) && !grid.blocked(c)) return;
  std::string m = "jps: ";
  m += which;
  m += " cell (" + std::to_string(c.x) + "," + std::to_string(c.y) + ") is ";
  m += grid.in_bounds(c) ? "blocked"
                         : "outside the " + std::to_string(grid.width()) + "x" + std::to_string(grid.height()) + " map";
  throw InvalidInput(m);
}

}  // namespace

JpsOutcome jps_search(const GridMap& grid, Cell start, Cell goal, JpsWorkspace& ws, const JpsOptions& opt,
                      std::vector<Cell>& cells) {
  if (!std::isfinite(opt.heuristic_weight) || opt.heuristic_weight < 0.0)
    throw InvalidInput("jps: heuristic_weight must be a finite number >= 0, got " +
                       std::to_string(opt.heuristic_weight));
  if (!std::isfinite(opt.timeout_s) || opt.timeout_s < 0.0)
    throw InvalidInput("jps: timeout_s must be a finite number >= 0, got " + std::to_string(opt.timeout_s));
  check_endpoint(grid, start, "start");
  check_endpoint(grid, goal, "goal");
  const auto t0 = std::chrono::steady_clock::now();
  cells.clear();
  JpsOutcome out;
  ws.begin(grid.padded_size());
  ws.bind(grid);
  const int S = grid.stride();
  const double res = grid.resolution();
  const double w_res = opt.heuristic_weight * res;
  const int s_idx = grid.index(start), g_idx = grid.index(goal);
  const int gx = g_idx % S, gy = g_idx / S;
  const Grids k{{ws.row_bits_.data(), ws.row_words_, gy, gx}, {ws.col_bits_.data(), ws.col_words_, gx, gy},
                grid.occupancy(), S, g_idx};
  JpsWorkspace::Node* nodes = ws.nodes_.data();
  std::vector<JpsWorkspace::Entry>& heap = ws.heap_;
  const std::uint32_t open_s = ws.gen_, closed_s = ws.gen_ + 1u;
  // Octile distance in cells between two padded coordinates.
  auto octile = [](int ax, int ay) {
    return ax > ay ? (ax - ay) + std::numbers::sqrt2 * ay : (ay - ax) + std::numbers::sqrt2 * ax;
  };
  // Priority: lower F first, then higher G (deeper nodes first on an F plateau).
  auto worse = [](const JpsWorkspace::Entry& a, const JpsWorkspace::Entry& b) {
    return a.f > b.f || (a.f == b.f && a.g < b.g);
  };
  auto push = [&](double f, double g, int idx) {
    heap.push_back({f, g, idx});
    std::push_heap(heap.begin(), heap.end(), worse);
  };

  nodes[s_idx] = {0.0, -1, open_s};
  push(w_res * octile(std::abs(s_idx % S - gx), std::abs(s_idx / S - gy)), 0.0, s_idx);
  std::uint64_t expanded = 0, generated = 0;
  const std::uint64_t max_exp = opt.max_expansions > 0 ? opt.max_expansions : std::numeric_limits<std::uint64_t>::max();
  const bool timed = opt.timeout_s > 0.0;
  const auto deadline = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                 std::chrono::duration<double>(timed ? opt.timeout_s : 0.0));
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), worse);
    const JpsWorkspace::Entry top = heap.back();
    heap.pop_back();
    const int u = top.index;
    JpsWorkspace::Node& ur = nodes[u];
    if (ur.stamp == closed_s || top.g != ur.g) continue;  // stale
    ur.stamp = closed_s;
    if (u == g_idx) {
      out.found = true;
      out.status = PlanStatus::found;
      out.cost = ur.g;
      break;
    }
    if (expanded >= max_exp) {
      out.status = PlanStatus::max_expansions;
      break;
    }
    // NB: a jump point's scans cover many cells, so one clock read per 64 expansions.
    if (timed && expanded % 64 == 0 && std::chrono::steady_clock::now() >= deadline) {
      out.status = PlanStatus::timeout;
      break;
    }
    ++expanded;
    const double gu = ur.g;
    const int ux = u % S, uy = u / S;
    // 1. The pruned directions (Harabor & Grastien 2011, without corner cutting).
    int dirs[8][2];
    int nd = 0;
    auto add = [&](int dx, int dy) {
      dirs[nd][0] = dx;
      dirs[nd][1] = dy;
      ++nd;
    };
    const std::uint8_t* o = k.occ;
    if (ur.parent < 0) {
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          if (dx != 0 || dy != 0) add(dx, dy);
    } else {
      const int dx = sign(ux - ur.parent % S), dy = sign(uy - ur.parent / S);
      if (dx != 0 && dy != 0) {
        add(dx, 0);
        add(0, dy);
        add(dx, dy);
      } else if (dx != 0) {
        add(dx, 0);
        for (int s : {1, -1})
          if (!o[u + s * S] && o[u - dx + s * S]) {  // forced: the side free, the side behind blocked
            add(0, s);
            add(dx, s);
          }
      } else {
        add(0, dy);
        for (int s : {1, -1})
          if (!o[u + s] && o[u + s - dy * S]) {
            add(s, 0);
            add(s, dy);
          }
      }
    }
    // 2. Jump in each and relax the jump points found.
    for (int i = 0; i < nd; ++i) {
      const int v = jump(k, u, ux, uy, dirs[i][0], dirs[i][1]);
      if (v < 0) continue;
      JpsWorkspace::Node& vr = nodes[v];
      if (vr.stamp == closed_s) continue;
      const int vx = v % S, vy = v / S;
      const double gv = gu + res * octile(std::abs(vx - ux), std::abs(vy - uy));
      if (vr.stamp == open_s && gv >= vr.g) continue;
      vr = {gv, u, open_s};
      push(gv + w_res * octile(std::abs(vx - gx), std::abs(vy - gy)), gv, v);
      ++generated;
    }
  }
  // 3. The full cell path: every jump is straight or diagonal, so interpolate.
  if (out.found) {
    std::vector<std::int32_t>& chain = ws.chain_;
    std::size_t count = 1;
    for (int i = g_idx; i >= 0; i = nodes[i].parent) {
      chain.push_back(i);
      const int p = nodes[i].parent;
      if (p >= 0) count += static_cast<std::size_t>(std::max(std::abs(i % S - p % S), std::abs(i / S - p / S)));
    }
    cells.reserve(count);  // NB: one allocation for the whole path
    cells.push_back(grid.cell_of(chain.back()));
    for (std::size_t j = chain.size() - 1; j > 0; --j) {
      const Cell a = grid.cell_of(chain[j]), b = grid.cell_of(chain[j - 1]);
      const int dx = sign(b.x - a.x), dy = sign(b.y - a.y);
      const int n = std::max(std::abs(b.x - a.x), std::abs(b.y - a.y));
      for (int t = 1; t <= n; ++t) cells.push_back({a.x + t * dx, a.y + t * dy});
    }
  }
  out.stats.expanded = expanded;
  out.stats.generated = generated;
  out.stats.search_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace chargenav
