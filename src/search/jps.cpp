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
#include "jps_open_list.hpp"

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
  // NB: the map's revision (O(1)) says "the same bytes" when it equals the one last
  // bound; another revision may still hold the same bytes (a copy, or cells blocked
  // and freed again: the configuration space's escape zones), hence the memcmp then.
  const GridMap::Revision rev = grid.revision();
  const bool same_shape = bound_width_ == grid.width() && bound_height_ == grid.height() && occ_copy_.size() == n;
  if (same_shape && (rev == bound_revision_ || std::memcmp(occ_copy_.data(), occ, n) == 0)) {
    bound_revision_ = rev;
    // NB: the second query on unchanged bytes builds the jump table (a one-shot query
    // on a map never pays for it); maps too large for it keep the bit-row scans.
    if (!table_ready_ && n <= kMaxTableCells && grid.stride() < 32767 && grid.height() + 2 < 32767) {
      build_jump_table(occ, grid.stride(), grid.height() + 2, jump_);
      jump_mask_.resize(n);
      for (std::size_t c = 0; c < n; ++c) {
        unsigned m = 0;
        for (unsigned d = 0; d < 8; ++d) m |= static_cast<unsigned>(jump_[c * 8 + d] > 0) << d;
        jump_mask_[c] = static_cast<std::uint8_t>(m);
      }
      table_ready_ = true;
    }
    return table_ready_;
  }
  // NB: O(W*H) once per map (or per edit of it); a query pays the revision test above
  // (and the memcmp only when the revision changed).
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
  bound_revision_ = rev;
  return false;
}

void JpsWorkspace::begin(std::size_t padded_size) {
  reserve(padded_size);
  if (gen_ >= std::numeric_limits<std::uint32_t>::max() - 4u) {
    for (Node& n : nodes_) n.stamp = 0u;
    gen_ = 0;
  }
  gen_ += 2u;  // NB: stamp == gen_ open, gen_ + 1 closed, anything else unseen
  // NB: heap_ is not cleared: jps_search uses its size as the capacity (hn entries live).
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

/// (dx, dy) of direction index d (dir_index's inverse); kNoDir: the start's entry (no direction).
constexpr int kDirDx[8] = {-1, 0, 1, -1, 1, -1, 0, 1};
constexpr int kDirDy[8] = {-1, -1, -1, 0, 0, 1, 1, 1};
constexpr int kNoDir = 8;
constexpr unsigned kDiagonals = 1u << 0 | 1u << 2 | 1u << 5 | 1u << 7;  ///< bit set of the diagonal directions
/// The natural successors of a move in direction d (bit set of direction indices):
/// the move itself, and for a diagonal its two cardinal components.
constexpr unsigned natural_dirs(int d) {
  const int dx = kDirDx[d], dy = kDirDy[d];
  unsigned m = 1u << d;
  if (dx != 0 && dy != 0) m |= 1u << dir_index(dx, 0) | 1u << dir_index(0, dy);
  return m;
}
constexpr unsigned kNatural[8] = {natural_dirs(0), natural_dirs(1), natural_dirs(2), natural_dirs(3),
                                  natural_dirs(4), natural_dirs(5), natural_dirs(6), natural_dirs(7)};
static_assert(dir_index(kDirDx[2], kDirDy[2]) == 2 && dir_index(kDirDx[5], kDirDy[5]) == 5);

void check_endpoint(const GridMap& grid, Cell c, const char* which) {
  if (grid.in_bounds(c) && !grid.blocked(c)) return;
  std::string m = "jps: ";
  m += which;
  m += " cell (" + std::to_string(c.x) + "," + std::to_string(c.y) + ") is ";
  m += grid.in_bounds(c) ? "blocked"
                         : "outside the " + std::to_string(grid.width()) + "x" + std::to_string(grid.height()) + " map";
  throw InvalidInput(m);
}


/// Octile distance in cells between two padded coordinates.
/// NB: (max - min) + sqrt2 min is the same expression, bit for bit, as the branchy
/// form (ax > ay ? (ax - ay) + sqrt2 ay : (ay - ax) + sqrt2 ax).
inline double octile(int ax, int ay) noexcept {
  const int lo = std::min(ax, ay), hi = std::max(ax, ay);
  return (hi - lo) + std::numbers::sqrt2 * lo;
}

/// The pruned directions at padded cell u reached in direction `dir` (Harabor &
/// Grastien 2011, without corner cutting), as a bit set of direction indices; all
/// eight at the start (kNoDir).
inline unsigned pruned_directions(int dir, const std::uint8_t* o, int u, int S) noexcept {
  if (dir == kNoDir) return 0xffu;
  const int dx = kDirDx[dir], dy = kDirDy[dir];
  unsigned dirs = kNatural[dir];
  if (dx == 0) {
    for (int s : {1, -1})
      if (!o[u + s] && o[u + s - dy * S]) dirs |= 1u << dir_index(s, 0) | 1u << dir_index(s, dy);
  } else if (dy == 0) {
    for (int s : {1, -1})  // forced: the side free, the side behind blocked
      if (!o[u + s * S] && o[u - dx + s * S]) dirs |= 1u << dir_index(0, s) | 1u << dir_index(dx, s);
  }
  return dirs;
}

/// Where the goal lies from an expanded cell: the cardinal direction that passes it
/// (-1: none) and its steps, the diagonal that first meets its row or column (-1:
/// none) and its steps.
struct GoalReach {
  int card, card_n, diag, diag_n;
};

/// GoalReach of the goal at (ddx, ddy) cells from the expanded cell.
inline GoalReach goal_reach(int ddx, int ddy) noexcept {
  const int adx = std::abs(ddx), ady = std::abs(ddy), sdx = sign(ddx), sdy = sign(ddy);
  return {ddy == 0 ? dir_index(sdx, 0) : ddx == 0 ? dir_index(0, sdy) : -1,
          adx + ady,  // NB: one of them is 0 when card >= 0
          ddx != 0 && ddy != 0 ? dir_index(sdx, sdy) : -1, std::min(adx, ady)};
}

/// Relaxes jump points: the per-query constants of the expansion loop.
struct Relax {
  JpsWorkspace::Node* nodes;
  detail::JpsOpenList* open;
  std::uint32_t open_s, closed_s;  ///< the stamps of open and closed nodes
  double res, w_res;               ///< the resolution, and the weight on H times it
  /// The jump point v, n steps from the expanded u (G gu) in direction d, the goal
  /// (ddx, ddy) cells from u: pushed when new or improved (true), else left.
  bool operator()(int u, double gu, int v, int d, int n, int ddx, int ddy) const {
    JpsWorkspace::Node& vr = nodes[v];
    if (vr.stamp == closed_s) return false;
    // NB: res * octile(n |dx|, n |dy|) bit for bit: octile(n, n) = 0 + sqrt2 n, octile(n, 0) = n + 0.
    const double gv = gu + res * ((kDiagonals >> d) & 1u ? std::numbers::sqrt2 * n : static_cast<double>(n));
    if (vr.stamp == open_s && gv >= vr.g) return false;
    vr = {gv, u, open_s};
    open->push(gv + w_res * octile(std::abs(ddx - n * kDirDx[d]), std::abs(ddy - n * kDirDy[d])), gv, v, d);
    return true;
  }
};

/// The cut-offs of one query (JpsOptions::max_expansions, timeout_s).
struct StopRule {
  std::uint64_t max_exp;
  bool timed;
  std::chrono::steady_clock::time_point deadline;
  StopRule(const JpsOptions& opt, std::chrono::steady_clock::time_point t0)
      : max_exp(opt.max_expansions > 0 ? opt.max_expansions : std::numeric_limits<std::uint64_t>::max()),
        timed(opt.timeout_s > 0.0),
        deadline(t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                          std::chrono::duration<double>(timed ? opt.timeout_s : 0.0))) {}
  /// Why the search stops before expanding its `expanded`-th node (found: it goes on).
  PlanStatus check(std::uint64_t expanded) const {
    if (expanded >= max_exp) return PlanStatus::max_expansions;
    // NB: a jump point's scans cover many cells, so one clock read per 64 expansions.
    if (timed && expanded % 64 == 0 && std::chrono::steady_clock::now() >= deadline) return PlanStatus::timeout;
    return PlanStatus::found;
  }
};

/// The steps of a jump in direction d read from the jump table entry D (0: none),
/// stopping at the goal where the jump passes it or meets its row or column (a
/// "target jump point": its own jumps reach the goal).
inline int table_steps(int D, int d, const GoalReach& goal) noexcept {
  const int reach = D > 0 ? D : -D;
  int n = D > 0 ? D : 0;
  if (d == goal.card) {
    if (goal.card_n <= reach) n = goal.card_n;
  } else if (d == goal.diag) {
    if (goal.diag_n <= reach) n = goal.diag_n;
  }
  return n;
}

/// The steps of a jump in direction d found by scanning the bit rows (0: none).
inline int scan_steps(const Grids& k, int u, int ux, int uy, int d, int S) noexcept {
  const int v = jump(k, u, ux, uy, kDirDx[d], kDirDy[d]);
  if (v < 0) return 0;
  return kDirDx[d] != 0 ? (v % S - ux) * kDirDx[d] : (v / S - uy) * kDirDy[d];
}

/// The full cell path from the jump points' parents (every jump is straight or
/// diagonal, so interpolated) into `cells`, start first; returns its length summed
/// per move in path order (as the Planner sums it for A*). `chain`: scratch.
double write_cells(std::vector<Cell>& chain, const JpsWorkspace::Node* nodes, int g_idx, int S, double res,
                   std::vector<Cell>& cells) {
  std::size_t count = 1;  // chain: padded coordinates, goal first
  for (int i = g_idx;;) {
    const int y = i / S;
    const Cell c{i - y * S, y};
    if (!chain.empty())
      count += static_cast<std::size_t>(std::max(std::abs(c.x - chain.back().x), std::abs(c.y - chain.back().y)));
    chain.push_back(c);
    i = nodes[i].parent;
    if (i < 0) break;
  }
  cells.resize(count);  // NB: one sizing for the whole path, written in place
  // NB: a cell is written as one 64-bit word y * 2^32 + x (Cell's layout: x, then
  // y, 32 bits each, little-endian), so a move is one add of dy * 2^32 + dx (exact
  // in 64 bits, x stays >= 0); a static_assert below pins the layout.
  static_assert(sizeof(Cell) == 8 && offsetof(Cell, y) == 4 && std::endian::native == std::endian::little);
  auto packed = [](int x, int y) { return static_cast<std::int64_t>(y) * (std::int64_t{1} << 32) + x; };
  Cell* out_cell = cells.data();
  Cell a{chain.back().x - 1, chain.back().y - 1};
  std::int64_t w = packed(a.x, a.y);
  std::memcpy(static_cast<void*>(out_cell++), &w, sizeof w);
  const double diag_len = res * std::numbers::sqrt2;
  double length = 0.0;
  for (std::size_t j = chain.size() - 1; j > 0; --j) {
    const Cell b{chain[j - 1].x - 1, chain[j - 1].y - 1};
    const int dx = sign(b.x - a.x), dy = sign(b.y - a.y);
    const int n = std::max(std::abs(b.x - a.x), std::abs(b.y - a.y));
    const double len = dx != 0 && dy != 0 ? diag_len : res;
    const std::int64_t delta = packed(dx, dy);
    for (Cell* const end = out_cell + n; out_cell != end; ++out_cell) {
      w += delta;
      std::memcpy(static_cast<void*>(out_cell), &w, sizeof w);
      length += len;
    }
    a = b;
  }
  return length;
}

}  // namespace

JpsOutcome jps_search(const GridMap& grid, Cell start, Cell goal, JpsWorkspace& ws, const JpsOptions& opt,
                      std::vector<Cell>& cells) {
  if (!std::isfinite(opt.heuristic_weight) || opt.heuristic_weight < 0.0)
    throw InvalidInput("jps: heuristic_weight must be a finite number >= 0, got " +
                       std::to_string(opt.heuristic_weight));
  if (!std::isfinite(opt.timeout_s) || opt.timeout_s < 0.0)
    throw InvalidInput("jps: timeout_s must be a finite number >= 0, got " + std::to_string(opt.timeout_s));
  detail::jps_check_endpoints(grid, start, goal);
  return detail::jps_search_unchecked(grid, start, goal, ws, opt, cells);
}

void detail::jps_check_endpoints(const GridMap& grid, Cell start, Cell goal) {
  check_endpoint(grid, start, "start");
  check_endpoint(grid, goal, "goal");
}

JpsOutcome detail::jps_search_unchecked(const GridMap& grid, Cell start, Cell goal, JpsWorkspace& ws,
                                        const JpsOptions& opt, std::vector<Cell>& cells) {
  // NB: the clock is read only to time the query or to enforce a timeout.
  const bool timed = opt.timeout_s > 0.0;
  const auto t0 = opt.measure_time || timed ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point{};
  JpsOutcome out;
  ws.begin(grid.padded_size());
  const bool table = ws.bind(grid);
  const std::int16_t* J = ws.jump_.data();
  const std::uint8_t* jmask = ws.jump_mask_.data();
  const int S = grid.stride();
  const double res = grid.resolution();
  const double w_res = opt.heuristic_weight * res;
  const int s_idx = grid.index(start), g_idx = grid.index(goal);
  const int gx = goal.x + 1, gy = goal.y + 1;  // padded coordinates
  const Grids k{{ws.row_bits_.data(), ws.row_words_, gy, gx}, {ws.col_bits_.data(), ws.col_words_, gx, gy},
                grid.occupancy(), S, g_idx};
  JpsWorkspace::Node* nodes = ws.nodes_.data();
  const std::uint32_t open_s = ws.gen_, closed_s = ws.gen_ + 1u;
  detail::JpsOpenList open(ws.heap_);
  const Relax relax{nodes, &open, open_s, closed_s, res, w_res};
  nodes[s_idx] = {0.0, -1, open_s};
  open.push(w_res * octile(std::abs(start.x - goal.x), std::abs(start.y - goal.y)), 0.0, s_idx, kNoDir);
  std::uint64_t expanded = 0, generated = 0;
  const StopRule stop_rule(opt, t0);
  const std::uint8_t* o = k.occ;
  int step[8];  // padded index offset of one move in each direction
  for (int d = 0; d < 8; ++d) step[d] = kDirDx[d] + kDirDy[d] * S;
  while (!open.empty()) {
    const JpsWorkspace::Entry top = open.pop();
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
    if (const PlanStatus stop = stop_rule.check(expanded); stop != PlanStatus::found) {
      out.status = stop;
      break;
    }
    ++expanded;
    const double gu = ur.g;
    const int uy = u / S, ux = u - uy * S;
    // 1. The pruned directions (Harabor & Grastien 2011, without corner cutting), as
    //    a bit set of direction indices; NB: a live entry's direction is the one its
    //    node was reached by (a node is re-pushed only with a smaller G, which makes
    //    older entries stale), so the parent need not be read.
    unsigned dirs = pruned_directions(top.dir, o, u, S);
    // 2. Jump in each and relax the jump points found: n steps (0: none; with the
    //    table one read, stopping at the goal: table_steps).
    const int ddx = gx - ux, ddy = gy - uy;
    const GoalReach reach = goal_reach(ddx, ddy);
    // NB: J is null without a table (a null pointer plus an offset is undefined).
    const std::int16_t* Ju = table ? J + static_cast<std::size_t>(u) * 8 : nullptr;
    // NB: with the table, only the directions with a jump point ahead or the goal's.
    if (table)
      dirs &= jmask[u] | (reach.card >= 0 ? 1u << reach.card : 0u) | (reach.diag >= 0 ? 1u << reach.diag : 0u);
    for (; dirs != 0; dirs &= dirs - 1) {
      const int d = std::countr_zero(dirs);
      const int n = table ? table_steps(Ju[d], d, reach) : scan_steps(k, u, ux, uy, d, S);
      if (n <= 0) continue;
      if (relax(u, gu, u + n * step[d], d, n, ddx, ddy)) ++generated;
    }
  }
  // 3. The full cell path (write_cells).
  if (out.found) {
    out.length_m = write_cells(ws.chain_, nodes, g_idx, S, res, cells);
  } else {
    cells.clear();
  }
  out.stats.expanded = expanded;
  out.stats.generated = generated;
  if (opt.measure_time)
    out.stats.search_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace chargenav
