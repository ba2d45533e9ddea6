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

namespace {

/// Direction index 0..7 of (dx, dy) != (0, 0): the row-major 3x3 position without the centre.
constexpr int dir_index(int dx, int dy) noexcept {
  const int i = (dy + 1) * 3 + (dx + 1);
  return i > 4 ? i - 1 : i;
}

/// The jump table of JpsWorkspace::jump_: per padded cell c and direction d, walking
/// from c in d (a diagonal step needs both cardinal side cells free), the number of
/// steps to the first jump point (> 0) or minus the number of free steps before the
/// walk is blocked (<= 0). A cardinal jump point has a forced neighbour (the side
/// cell free, the side cell behind it blocked); a diagonal one is a cell from which
/// either cardinal walk of the diagonal's components finds a cardinal jump point.
/// NB: the goal is not in the table (jps_search tests it per query). O(8 W H).
void build_jump_table(const std::uint8_t* occ, int S, int H, std::vector<std::int16_t>& jump) {
  jump.assign(static_cast<std::size_t>(S) * H * 8, 0);
  std::int16_t* J = jump.data();
  auto next = [](int dn) { return static_cast<std::int16_t>(dn > 0 ? dn + 1 : dn - 1); };
  // 1. Cardinal directions, each swept against its direction so the next cell is known.
  for (int y = 1; y < H - 1; ++y) {
    for (int x = S - 2; x >= 1; --x) {  // east
      const int c = y * S + x, n = c + 1;
      const bool forced = (!occ[n + S] && occ[n - 1 + S]) || (!occ[n - S] && occ[n - 1 - S]);
      J[c * 8 + dir_index(1, 0)] = occ[n] ? 0 : forced ? 1 : next(J[n * 8 + dir_index(1, 0)]);
    }
    for (int x = 1; x < S - 1; ++x) {  // west
      const int c = y * S + x, n = c - 1;
      const bool forced = (!occ[n + S] && occ[n + 1 + S]) || (!occ[n - S] && occ[n + 1 - S]);
      J[c * 8 + dir_index(-1, 0)] = occ[n] ? 0 : forced ? 1 : next(J[n * 8 + dir_index(-1, 0)]);
    }
  }
  for (int y = H - 2; y >= 1; --y)  // +y
    for (int x = 1; x < S - 1; ++x) {
      const int c = y * S + x, n = c + S;
      const bool forced = (!occ[n + 1] && occ[n + 1 - S]) || (!occ[n - 1] && occ[n - 1 - S]);
      J[c * 8 + dir_index(0, 1)] = occ[n] ? 0 : forced ? 1 : next(J[n * 8 + dir_index(0, 1)]);
    }
  for (int y = 1; y < H - 1; ++y)  // -y
    for (int x = 1; x < S - 1; ++x) {
      const int c = y * S + x, n = c - S;
      const bool forced = (!occ[n + 1] && occ[n + 1 + S]) || (!occ[n - 1] && occ[n - 1 + S]);
      J[c * 8 + dir_index(0, -1)] = occ[n] ? 0 : forced ? 1 : next(J[n * 8 + dir_index(0, -1)]);
    }
  // 2. Diagonals, after the cardinals they stop on.
  for (int dy : {-1, 1})
    for (int dx : {-1, 1}) {
      const int d = dir_index(dx, dy), cx = dir_index(dx, 0), cy = dir_index(0, dy);
      for (int yi = 1; yi < H - 1; ++yi) {
        const int y = dy > 0 ? H - 1 - yi : yi;
        for (int xi = 1; xi < S - 1; ++xi) {
          const int x = dx > 0 ? S - 1 - xi : xi;
          const int c = y * S + x, n = c + dx + dy * S;
          std::int16_t v = 0;
          if (!(occ[c + dx] | occ[c + dy * S] | occ[n]))
            v = (J[n * 8 + cx] > 0 || J[n * 8 + cy] > 0) ? std::int16_t{1} : next(J[n * 8 + d]);
          J[c * 8 + d] = v;
        }
      }
    }
}

}  // namespace

bool JpsWorkspace::bind(const GridMap& grid) {
  const std::size_t n = grid.padded_size();
  const std::uint8_t* occ = grid.occupancy();
  if (bound_width_ == grid.width() && bound_height_ == grid.height() && occ_copy_.size() == n &&
      std::memcmp(occ_copy_.data(), occ, n) == 0) {
    // NB: the second query on unchanged bytes builds the jump table (a one-shot query
    // on a map never pays for it); maps too large for it keep the bit-row scans.
    if (!table_ready_ && n <= kMaxTableCells && grid.stride() < 32767 && grid.height() + 2 < 32767) {
      build_jump_table(occ, grid.stride(), grid.height() + 2, jump_);
      table_ready_ = true;
    }
    return table_ready_;
  }
  // NB: O(W*H) once per map (or per edit of it); the memcmp above is what a query pays.
  occ_copy_.assign(occ, occ + n);
  table_ready_ = false;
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
  return false;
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
/// cardinal side cells free (no corner cutting); stops at a cell from which a
/// cardinal jump along DX or DY finds a jump point, or at the first cell on the
/// goal's column or row with the goal ahead (a target jump point, the goal itself
/// included: the jump table's rule, so both give the same jump points). -1 when
/// blocked first.
template <int DX, int DY>
int jump_d(const Grids& k, int c, int x, int y) noexcept {
  const std::uint8_t* o = k.occ;
  const int step = DY * k.stride;
  for (int n = c;;) {
    if (o[n + DX] | o[n + step] | o[n + DX + step]) return -1;
    n += DX + step;
    x += DX;
    y += DY;
    // NB: rows.goal_p / rows.goal_r are the goal's padded x / y.
    if ((x == k.rows.goal_p && (k.rows.goal_r - y) * DY >= 0) || (y == k.rows.goal_r && (k.rows.goal_p - x) * DX >= 0))
      return n;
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
  const bool table = ws.bind(grid);
  const std::int16_t* J = ws.jump_.data();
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
    // 2. Jump in each and relax the jump points found. With the table: one read, and
    //    the goal where the jump passes it (cardinal) or first meets its row or column
    //    (diagonal: a "target jump point"; its own jumps reach the goal).
    const int ddx = gx - ux, ddy = gy - uy;
    const int adx = std::abs(ddx), ady = std::abs(ddy), sdx = sign(ddx), sdy = sign(ddy);
    auto jump_table = [&](int dx, int dy) {
      const int D = J[static_cast<std::size_t>(u) * 8 + static_cast<std::size_t>(dir_index(dx, dy))];
      const int reach = D > 0 ? D : -D;
      const int step = dx + dy * S;
      if (dy == 0) {
        if (ddy == 0 && sdx == dx && adx <= reach) return g_idx;
      } else if (dx == 0) {
        if (ddx == 0 && sdy == dy && ady <= reach) return g_idx;
      } else if (sdx == dx && sdy == dy) {
        const int m = std::min(adx, ady);
        if (m <= reach) return u + m * step;
      }
      return D > 0 ? u + D * step : -1;
    };
    for (int i = 0; i < nd; ++i) {
      const int v = table ? jump_table(dirs[i][0], dirs[i][1]) : jump(k, u, ux, uy, dirs[i][0], dirs[i][1]);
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
    cells.resize(count);  // NB: one allocation for the whole path, written in place
    Cell* out_cell = cells.data();
    Cell a = grid.cell_of(chain.back());
    *out_cell++ = a;
    for (std::size_t j = chain.size() - 1; j > 0; --j) {
      const Cell b = grid.cell_of(chain[j - 1]);
      const int dx = sign(b.x - a.x), dy = sign(b.y - a.y);
      const int n = std::max(std::abs(b.x - a.x), std::abs(b.y - a.y));
      for (int t = 1; t <= n; ++t) *out_cell++ = Cell{a.x + t * dx, a.y + t * dy};
      a = b;
    }
  }
  out.stats.expanded = expanded;
  out.stats.generated = generated;
  out.stats.search_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace chargenav
