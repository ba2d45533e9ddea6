#pragma once
/// The one A* loop every planner runs (docs/search.md, "Engine").
///
/// `run_search<Moves, Heur, Cost, Eval>` is a template over four compile-time
/// policies; a planner picks its instantiation once per query (its registry row,
/// src/search/planner_rows.cpp), so the loop itself has no virtual call, no
/// allocation once the workspace has grown, and no bounds check (the padded map
/// has a blocked border).
///
/// - Moves: connectivity and corner rule (FourMoves, EightMoves<CornerRule>).
/// - Heur: H(n) in metres (ManhattanH, OctileH, EuclideanH, ChebyshevH, ZeroH).
/// - Cost: the G increment of a move (LengthCost, or ObstacleCost for Ob along G).
/// - Eval: F from G and H (PlainEval F = G + wH, ImprovedEval Eq. 4-8, GuidelineEval).
///
/// Open list: a 4-ary min-heap (docs/search.md "Performance" compares binary)
/// with decrease-key: every open node has exactly
/// one entry, whose position the node record holds, and an improved G moves that
/// entry up in place (no stale entries: on the 0.05 m facility lazy deletion
/// popped 2.2 entries per expansion). Closed nodes are never reopened (with a
/// consistent heuristic this keeps A* optimal; with an inconsistent one, e.g.
/// Manhattan on an 8-connected grid or the improved F, the path is whatever that
/// A* returns).
///
/// Tie-breaking (NB: part of the engine's contract, see docs/search.md): the heap
/// orders by a *quantised* F, key = round(F / q) with q = res * 2^-34, then by
/// larger G (deeper nodes first; G compared as a float), then by smaller padded
/// index: a strict total order, so the result never depends on the heap's
/// internal history. Quantising merges F values that differ only by floating-point
/// rounding of different move sums, so "equal F" really means equal and the
/// larger-G rule works; the price is that A* may return a path up to ~q per
/// closed node longer than optimal (1e-11 m on 1 m cells: far below any tolerance).
#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <new>
#include <numbers>
#include <utility>
#include <vector>

#include "chargenav/core/memory.hpp"
#include "chargenav/grid/grid_map.hpp"
#include "chargenav/search/planner.hpp"
#include "chargenav/search/workspace.hpp"

namespace chargenav {

namespace detail {

/// Quantisation step of the heap key, relative to the resolution (see the file comment).
inline constexpr double kKeyQuantum = 0x1p-34;

/// round(f * inv_q) by the 1.5*2^52 trick: monotone non-decreasing in f for
/// every finite f >= 0, exact for f * inv_q < 2^51, and inlined without SSE4.1.
/// NB: relies on strict IEEE evaluation: without -ffast-math (-fassociative-math)
/// the compiler may not fold (x + M) - M into x.
inline double quantize_key(double f, double inv_q) noexcept {
  constexpr double kMagic = 0x1.8p52;
  return (f * inv_q + kMagic) - kMagic;
}

}  // namespace detail

namespace detail {

// ---------------------------------------------------------------- moves ---

/// A neighbour of a cell: its padded offset, the move length (m) and, for a
/// diagonal, the offsets of the two cardinal cells it passes between.
struct Move {
  int dx, dy;
  int offset;
  double length;
  int side_a, side_b;  ///< offsets of (dx, 0) and (0, dy); 0 for cardinal moves
};

/// The move table of a map: cardinals E, N, W, S first, then diagonals NE, NW,
/// SW, SE. NB: the order is part of the deterministic tie-breaking.
inline constexpr int kMoveDir[8][2] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}, {1, 1}, {-1, 1}, {-1, -1}, {1, -1}};

struct MoveTable {
  Move m[8];
  MoveTable(int stride, double res) {
    const auto& d = kMoveDir;
    for (int k = 0; k < 8; ++k) {
      const int dx = d[k][0], dy = d[k][1];
      const bool diag = k >= 4;
      m[k] = Move{dx, dy, dy * stride + dx, diag ? res * std::numbers::sqrt2 : res,
                  diag ? dx : 0, diag ? dy * stride : 0};
    }
  }
};

/// The padded index of the cell from which the search reached node i (the move
/// stored in its record, undone). NB: meaningless for the start.
inline int parent_index(const NodeRecord& r, int i, int stride) noexcept {
  const auto& d = kMoveDir[r.tag & 7u];
  return i - (d[1] * stride + d[0]);
}

/// Bit k of the result: move k of the table leads to a free cell. NB: the
/// blocked border makes every neighbour of an in-map cell a valid index.
template <int Count>
inline unsigned free_mask(const std::uint8_t* occ, int u, const MoveTable& t) noexcept {
  unsigned m = 0;
  for (int k = 0; k < Count; ++k) m |= static_cast<unsigned>(occ[u + t.m[k].offset] == 0) << k;
  return m;
}

/// 4-connected moves.
struct FourMoves {
  static constexpr int kCount = 4;
  /// Bit k: move k is legal (target free).
  static unsigned legal(const std::uint8_t* occ, int u, const MoveTable& t) noexcept {
    return free_mask<4>(occ, u, t);
  }
};

/// 8-connected moves with a corner rule (CornerRule) for the diagonals.
template <CornerRule Rule>
struct EightMoves {
  static constexpr int kCount = 8;
  /// Bit k: move k is legal. Bits 0-3 are the cardinals E, N, W, S; diagonal
  /// 4 + i (NE, NW, SW, SE) lies between cardinals i and (i + 1) mod 4, so the
  /// corner rule is one rotate and one and/or of the cardinal bits, branch-free.
  static unsigned legal(const std::uint8_t* occ, int u, const MoveTable& t) noexcept {
    const unsigned f = free_mask<8>(occ, u, t);
    const unsigned c = f & 0xFu;
    const unsigned next = ((c >> 1) | (c << 3)) & 0xFu;  // bit i = cardinal (i + 1) mod 4
    unsigned corner;
    if constexpr (Rule == CornerRule::allow) {
      corner = 0xFu;
    } else if constexpr (Rule == CornerRule::need_both) {
      corner = c & next;
    } else {
      corner = c | next;
    }
    return c | (f & (corner << 4));
  }
};

// ----------------------------------------------------------- heuristics ---
// Each holds the goal (cell coordinates) and the resolution; operator() takes a
// cell's (x, y) and returns H in metres.

struct ZeroH {
  ZeroH(Cell, double) {}
  [[gnu::always_inline]] double operator()(int, int) const noexcept { return 0.0; }
};
struct ManhattanH {
  int gx, gy;
  double res;
  ManhattanH(Cell g, double r) : gx(g.x), gy(g.y), res(r) {}
  [[gnu::always_inline]] double operator()(int x, int y) const noexcept {
    return res * static_cast<double>(std::abs(x - gx) + std::abs(y - gy));
  }
};
struct OctileH {
  int gx, gy;
  double res, diag_extra;
  OctileH(Cell g, double r) : gx(g.x), gy(g.y), res(r), diag_extra(r * (std::numbers::sqrt2 - 1.0)) {}
  [[gnu::always_inline]] double operator()(int x, int y) const noexcept {
    const int dx = std::abs(x - gx), dy = std::abs(y - gy);
    const int lo = std::min(dx, dy), hi = std::max(dx, dy);
    return res * static_cast<double>(hi) + diag_extra * static_cast<double>(lo);
  }
};
struct EuclideanH {
  int gx, gy;
  double res;
  EuclideanH(Cell g, double r) : gx(g.x), gy(g.y), res(r) {}
  [[gnu::always_inline]] double operator()(int x, int y) const noexcept {
    const double dx = x - gx, dy = y - gy;
    return res * std::sqrt(dx * dx + dy * dy);
  }
};
struct ChebyshevH {
  int gx, gy;
  double res;
  ChebyshevH(Cell g, double r) : gx(g.x), gy(g.y), res(r) {}
  [[gnu::always_inline]] double operator()(int x, int y) const noexcept {
    return res * static_cast<double>(std::max(std::abs(x - gx), std::abs(y - gy)));
  }
};

// -------------------------------------------------- improved weights (Eq. 5-8) ---

/// w1, w2 of SPEC Eq. 5 at a node: s = exp(-E^2) / (1 + P) (Eq. 6), P the progress
/// of Eq. 8 from the node's Euclidean distance to the goal over the start's.
/// NB: P is clamped to [0, 1] in both readings (a node farther from the goal than
/// the start counts as P = 1 / P = 0), so 1 + P > 0 and s stays in [0, 1].
struct ImprovedWeights {
  const MapFields::ImprovedTerms* terms = nullptr;  ///< padded exp(-E^2) and Ob
  int gx = 0, gy = 0;
  double inv_d0 = 0.0;  ///< 1 / d(start, goal) in cells (0 when start == goal)
  bool one_minus = false;
  double w_base1 = 1.0, w_base2 = 1.0, dw = 0.2;
  double w1_min = 0.0, w1_max = 0.0, w2_min = 0.0, w2_max = 0.0;

  /// s(E, P) at padded index v, cell (x, y).
  [[gnu::always_inline]] double s(int v, int x, int y) const noexcept {
    const double dx = x - gx, dy = y - gy;
    double p = std::sqrt(dx * dx + dy * dy) * inv_d0;
    p = p > 1.0 ? 1.0 : p;
    if (one_minus) p = 1.0 - p;
    return terms[v].exp_neg_e2 / (1.0 + p);
  }
  double ob(int v) const noexcept { return terms[v].ob; }
  /// Prefetches the terms of u's 3x3 block (expansion start), so their misses
  /// overlap with the candidate mask instead of stalling each successor.
  [[gnu::always_inline]] void prefetch(int u, int stride) const noexcept {
    for (int r = -1; r <= 1; ++r) {
      __builtin_prefetch(terms + u + r * stride - 1);
      __builtin_prefetch(terms + u + r * stride + 1);
    }
  }
  double w1(double s_) const noexcept { return std::clamp(w_base1 + dw * s_, w1_min, w1_max); }
  double w2(double s_) const noexcept { return std::clamp(w_base2 - dw * s_, w2_min, w2_max); }
};

// ---------------------------------------------------------------- costs ---

/// G increment = the move length (every planner but improved with ObPlacement::cost).
struct LengthCost {
  static constexpr bool kLengthOnly = true;
  void prefetch(int, int) const noexcept {}
  double operator()(int, int, int, double length) const noexcept { return length; }
};

/// G increment for ObPlacement::cost: a move of length l into v costs
/// l * (1 + w2(v) * Ob(v)), i.e. G = integral of (1 + w2 Ob) ds: the obstacle
/// term accumulated along the path like a costmap inflation. On the paper's 1 m
/// cells a cardinal move adds exactly w2 * Ob(successor) to the plain length.
struct ObstacleCost {
  static constexpr bool kLengthOnly = false;
  ImprovedWeights w;
  /// s(E, P) of the last successor costed, when last_s_valid: ImprovedCostEval reads
  /// it instead of computing it again (one sqrt and one division per successor saved).
  /// NB: the loop evaluates F right after costing the same successor.
  mutable double last_s = 0.0;
  /// False when the last successor had Ob = 0: its cost is then the length whatever s
  /// is (bit for bit), so s is left to ImprovedCostEval, which needs it only when G
  /// improved (most successors of an expansion do not improve, and on a facility
  /// most cells keep more than the truncation radius from every obstacle).
  mutable bool last_s_valid = false;
  void prefetch(int u, int stride) const noexcept { w.prefetch(u, stride); }
  [[gnu::always_inline]] double operator()(int v, int x, int y, double length) const noexcept {
    const double ob = w.ob(v);
    if (ob == 0.0) {
      last_s_valid = false;
      return length;
    }
    last_s = w.s(v, x, y);
    last_s_valid = true;
    return length * (1.0 + w.w2(last_s) * ob);
  }
};

// ----------------------------------------------------------- evaluations ---
// F from G, H and the node; F must grow with G for a fixed node (decrease-key
// relies on it: a smaller G never moves a node's entry later, tie-breaks aside).

/// F = G + w H (SPEC Eq. 1 with w = 1).
struct PlainEval {
  double w = 1.0;
  void prefetch(int, int) const noexcept {}
  double operator()(double g, double h, int, int, int) const noexcept { return g + w * h; }
};

/// SPEC Eq. 4 with Ob in F: F = G + w1 H + w2 Ob.
struct ImprovedEval {
  ImprovedWeights w;
  void prefetch(int u, int stride) const noexcept { w.prefetch(u, stride); }
  [[gnu::always_inline]] double operator()(double g, double h, int v, int x, int y) const noexcept {
    const double s = w.s(v, x, y);
    return g + w.w1(s) * h + w.w2(s) * w.ob(v);
  }
};

/// SPEC Eq. 4 with Ob along G (ObstacleCost): F = G + w1 H. `cost` (optional) is
/// the ObstacleCost of the same search: its s of the successor just costed is reused.
struct ImprovedCostEval {
  ImprovedWeights w;
  const ObstacleCost* cost = nullptr;
  void prefetch(int, int) const noexcept {}  // ObstacleCost prefetches
  [[gnu::always_inline]] double operator()(double g, double h, int v, int x, int y) const noexcept {
    // NB: the start is evaluated before any successor is costed.
    const double s = cost != nullptr && g > 0.0 && cost->last_s_valid ? cost->last_s : w.s(v, x, y);
    return g + w.w1(s) * h;
  }
};

/// One guideline segment in cell coordinates (cell centres at integers).
struct GuideSegment {
  double ax, ay, ux, uy, inv_len2;  ///< start, direction (b - a), 1/|b - a|^2 (0 if degenerate)
};

/// reference8 (Erke et al. 2020): F = G + w H + k D, D the distance (m) from the
/// node's centre to the guideline polyline.
struct GuidelineEval {
  void prefetch(int, int) const noexcept {}
  double w = 1.0;
  double k_res = 1.0;  ///< k * res: D is computed in cells
  const GuideSegment* seg = nullptr;
  int nseg = 0;
  [[gnu::always_inline]] double operator()(double g, double h, int, int x, int y) const noexcept {
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i < nseg; ++i) {
      const GuideSegment& s = seg[i];
      const double px = x - s.ax, py = y - s.ay;
      double t = (px * s.ux + py * s.uy) * s.inv_len2;
      t = std::clamp(t, 0.0, 1.0);
      const double ex = px - t * s.ux, ey = py - t * s.uy;
      best = std::min(best, ex * ex + ey * ey);
    }
    return g + w * h + k_res * std::sqrt(best);
  }
};

// --------------------------------------------------------------- the loop ---

/// What the loop returns; the path is read from the workspace's parents.
struct SearchOutcome {
  bool found = false;
  PlanStatus status = PlanStatus::no_path;
  double goal_g = 0.0;
  SearchStats stats;
};

/// Cut-offs of one search (SearchOptions::max_expansions, timeout_s).
struct SearchLimits {
  std::uint64_t max_expansions = 0;  ///< 0 = unlimited
  double timeout_s = 0.0;            ///< 0 = unlimited
  bool measure_time = true;          ///< fill SearchStats::search_time_s (SearchOptions::measure_time)
};

/// Expansions between two reads of the clock when a timeout is set (a clock read
/// costs ~20 ns, an expansion ~100 ns: 1/4096 of the reads keeps the check free).
inline constexpr std::uint64_t kClockCheckInterval = 4096;

/// Prefetch the neighbourhood of the heap's first entry at each expansion.
inline constexpr bool kPrefetchNext = true;

/// The A* loop. NB: start and goal must be free in-bounds cells (the caller
/// checks); `ws.begin()` must have been called for this map.
template <class Moves, class Heur, class Cost, class Eval>
SearchOutcome run_search(const GridMap& map, Cell start, Cell goal, SearchWorkspace& ws,
                         const Heur& heur, const Cost& cost, const Eval& eval, const SearchLimits& limits = {}) {
  SearchOutcome out;
  const std::uint8_t* occ = map.occupancy();
  const int stride = map.stride();
  const MoveTable table(stride, map.resolution());
  const double inv_q = 1.0 / (kKeyQuantum * map.resolution());
  NodeRecord* nodes = ws.nodes();
  auto& open = ws.open_list();
  const NodeTrack track{nodes};
  const std::uint32_t open_t = ws.open_tag();
  const std::uint32_t closed_t = ws.closed_tag();
  const int s_idx = map.index(start);
  const int g_idx = map.index(goal);

  // NB: the clock is read only to time the query or to enforce a timeout.
  const bool timed = limits.timeout_s > 0.0;
  const auto t0 = limits.measure_time || timed ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point{};
  // 1. Seed the open list with the start.
  nodes[s_idx] = NodeRecord{0.0, 0u, open_t};
  open.push(OpenEntry::make(quantize_key(eval(0.0, heur(start.x, start.y), s_idx, start.x, start.y), inv_q),
                            0.0f, static_cast<std::uint32_t>(s_idx)),
            track);
  std::uint64_t expanded = 0, generated = 0;
  // NB: one unsigned compare per expansion for both cut-offs: the next expansion
  // count at which to stop or to read the clock (UINT64_MAX when neither is set).
  const std::uint64_t max_exp = limits.max_expansions > 0 ? limits.max_expansions
                                                          : std::numeric_limits<std::uint64_t>::max();
  const auto deadline = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                 std::chrono::duration<double>(timed ? limits.timeout_s : 0.0));
  std::uint64_t next_check = timed ? std::min(max_exp, kClockCheckInterval) : max_exp;
  while (!open.empty()) {
    // 2. Pop the best entry and close its node. NB: decrease-key keeps one entry
    //    per open node, so every popped entry is live.
    const OpenEntry top = open.pop(track);
    const int u = static_cast<int>(top.idx());
    NodeRecord& ur = nodes[u];
    ur.tag = closed_t | (ur.tag & 7u);
    // 3. The goal is final once popped (not when generated): that keeps A* optimal.
    if (u == g_idx) {
      out.found = true;
      out.status = PlanStatus::found;
      out.goal_g = ur.g;
      break;
    }
    if (expanded >= next_check) [[unlikely]] {
      if (expanded >= max_exp) {
        out.status = PlanStatus::max_expansions;
        break;
      }
      if (std::chrono::steady_clock::now() >= deadline) {
        out.status = PlanStatus::timeout;
        break;
      }
      next_check = std::min(max_exp, expanded + kClockCheckInterval);
    }
    ++expanded;
    const double gu = ur.g;
    const int ux = u % stride - 1;
    const int uy = u / stride - 1;
    // 4. Relax every legal move whose target is not closed. The candidates are a
    //    bit mask built without branches (free, corner rule, not closed), so the
    //    only data-dependent branches per successor are "seen?" and "G improved?".
    //    NB: the blocked border makes every neighbour index of an in-map cell valid.
    cost.prefetch(u, stride);
    eval.prefetch(u, stride);
    if constexpr (kPrefetchNext) {
      const int nx = open.heap_top_index();
      if (nx >= 0) {
        for (int r = -1; r <= 1; ++r) {
          __builtin_prefetch(nodes + nx + r * stride - 1);
          __builtin_prefetch(nodes + nx + r * stride + 1);
          __builtin_prefetch(occ + nx + r * stride);
        }
        cost.prefetch(nx, stride);
      }
    }
    unsigned cand = Moves::legal(occ, u, table);
    for (int k = 0; k < Moves::kCount; ++k)
      cand &= ~(static_cast<unsigned>(nodes[u + table.m[k].offset].tag >= closed_t) << k);
    while (cand != 0) {
      const int k = std::countr_zero(cand);
      cand &= cand - 1;
      const Move& mv = table.m[k];
      const int v = u + mv.offset;
      NodeRecord& vr = nodes[v];
      const int vx = ux + mv.dx, vy = uy + mv.dy;
      const double gv = gu + cost(v, vx, vy, mv.length);
      const bool seen = vr.tag >= open_t;  // NB: open (closed ones are not candidates)
      if (seen && gv >= vr.g) continue;
      vr.g = gv;
      vr.tag = open_t | static_cast<std::uint32_t>(k);
      // 5. Insert the node, or move its entry up to its new F (decrease-key).
      const double f = eval(gv, heur(vx, vy), v, vx, vy);
      const OpenEntry e =
          OpenEntry::make(quantize_key(f, inv_q), static_cast<float>(gv), static_cast<std::uint32_t>(v));
      if (seen) {
        open.decrease(vr.heap_pos, e, track);
      } else {
        open.push(e, track);
      }
      ++generated;
    }
  }
  out.stats.expanded = expanded;
  out.stats.generated = generated;
  if (limits.measure_time) out.stats.search_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace detail
}  // namespace chargenav
