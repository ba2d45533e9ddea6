#pragma once
/// The one A* loop every planner runs (docs/search.md, "Engine").
///
/// `run_search<Moves, Heur, Cost, Eval>` is a template over four compile-time
/// policies; a planner picks its instantiation once per query (planner.cpp), so
/// the loop itself has no virtual call, no allocation once the workspace has grown,
/// and no bounds check (the padded map has a blocked border).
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

namespace chargenav {

namespace detail {

/// One open-list entry, 16 bytes, ordered lexicographically by (hi, lo) as
/// unsigned integers: hi = the bit pattern of the quantised F (a double >= 0,
/// whose bits order like its value), lo = (~bits of float(G)) << 32 | padded
/// index. So entries order by quantised F, then larger G, then smaller index:
/// a strict total order, which makes the pop order (and the path) independent
/// of the heap's history.
struct OpenEntry {
  std::uint64_t lo;
  std::uint64_t hi;

  static OpenEntry make(double key, float g, std::uint32_t idx) noexcept {
    std::uint64_t kb;
    std::uint32_t gb;
    std::memcpy(&kb, &key, sizeof kb);
    std::memcpy(&gb, &g, sizeof gb);
    return {(static_cast<std::uint64_t>(~gb) << 32) | idx, kb};
  }
  std::uint32_t idx() const noexcept { return static_cast<std::uint32_t>(lo); }
  double key() const noexcept {
    double k;
    std::memcpy(&k, &hi, sizeof k);
    return k;
  }
  float g() const noexcept {
    const std::uint32_t gb = ~static_cast<std::uint32_t>(lo >> 32);
    float g;
    std::memcpy(&g, &gb, sizeof g);
    return g;
  }
};

#if defined(__SIZEOF_INT128__)
__extension__ using OpenU128 = unsigned __int128;
#endif

/// True when a must come out of the heap before b. NB: written as one 128-bit
/// comparison (cmp + sbb) where the compiler has it, so selecting the smallest
/// child is branch-free (a mispredicted branch per level dominated the pop).
inline bool open_before(const OpenEntry& a, const OpenEntry& b) noexcept {
#if defined(__SIZEOF_INT128__)
  return ((static_cast<OpenU128>(a.hi) << 64) | a.lo) < ((static_cast<OpenU128>(b.hi) << 64) | b.lo);
#else
  return (a.hi < b.hi) | ((a.hi == b.hi) & (a.lo < b.lo));
#endif
}

/// Per-cell search state, 16 bytes: G, the heap position while open, and a tag
/// = (generation stamp << 3) | the move that reached the node (its parent is
/// the cell that move came from). NB: the stamp says whether G is valid for this
/// query: stamp == gen open, gen + 1 closed, anything smaller unseen (stamps only
/// grow, so "closed" is one compare: tag >= (gen + 1) << 3).
struct NodeRecord {
  double g;
  std::uint32_t heap_pos;  ///< position of its entry in the heap while open
  std::uint32_t tag;       ///< (stamp << 3) | parent move (MoveTable order)
};

/// The heaps' position callback when nobody tracks positions (a plain priority queue).
struct NoTrack {
  void operator()(const OpenEntry&, std::uint32_t) const noexcept {}
};

/// Writes each entry's heap position into its node's record (decrease-key).
struct NodeTrack {
  NodeRecord* nodes;
  [[gnu::always_inline]] void operator()(const OpenEntry& e, std::uint32_t pos) const noexcept {
    nodes[e.idx()].heap_pos = pos;
  }
};

/// A d-ary min-heap over OpenEntry (Arity 2 = binary heap). The storage is
/// 64-byte aligned and offset so that the Arity children of a node share one
/// cache line when Arity = 4. Pop uses Floyd's bottom-up sift (walk the hole to
/// a leaf along the smallest children, then sift the last entry up), which saves
/// one comparison per level. Storage is kept between queries (clear() keeps it).
template <int Arity>
class DaryHeap {
  static_assert(Arity >= 2);
  /// Position p of the heap lives at buf_[p + kOffset]; children of p are
  /// Arity p + 1 .. Arity p + Arity, i.e. buf_[Arity (p + 1) ..] (cache-line aligned).
  static constexpr std::size_t kOffset = Arity - 1;

 public:
  DaryHeap() = default;
  DaryHeap(const DaryHeap& o) : n_(0) { reserve(o.n_); for (std::size_t i = 0; i < o.n_; ++i) push(o.at(i)); }
  DaryHeap& operator=(const DaryHeap& o) {
    if (this != &o) { clear(); reserve(o.n_); for (std::size_t i = 0; i < o.n_; ++i) push(o.at(i)); }
    return *this;
  }
  /// NB: the moved-from heap is empty with no storage (a defaulted move would keep
  /// its capacity, and its next push would write through the moved-away buffer).
  DaryHeap(DaryHeap&& o) noexcept
      : buf_(std::move(o.buf_)), cap_(std::exchange(o.cap_, 0)), n_(std::exchange(o.n_, 0)) {}
  DaryHeap& operator=(DaryHeap&& o) noexcept {
    if (this != &o) {
      buf_ = std::move(o.buf_);
      cap_ = std::exchange(o.cap_, 0);
      n_ = std::exchange(o.n_, 0);
    }
    return *this;
  }

  bool empty() const noexcept { return n_ == 0; }
  std::size_t size() const noexcept { return n_; }
  void clear() noexcept { n_ = 0; }
  void reserve(std::size_t n) {
    if (n + kOffset <= cap_) return;
    std::size_t cap = std::max<std::size_t>(64, cap_ * 2);
    while (cap < n + kOffset) cap *= 2;
    Storage nb(static_cast<OpenEntry*>(::operator new[](cap * sizeof(OpenEntry), std::align_val_t{64})));
    if (n_ > 0) std::memcpy(nb.get() + kOffset, buf_.get() + kOffset, n_ * sizeof(OpenEntry));
    buf_ = std::move(nb);
    cap_ = cap;
  }

  void push(OpenEntry e) { push(e, NoTrack{}); }
  /// Inserts e; `track(entry, pos)` is told every position an entry moves to.
  template <class Track>
  void push(OpenEntry e, const Track& track) {
    if (n_ + kOffset >= cap_) reserve(n_ + 1);
    sift_up(n_++, e, track);
  }

  /// Replaces the entry at position `pos` by e. In the search e comes before the
  /// old entry (decrease-key: a smaller G); when only the tie-break made it later
  /// (an equal quantised F with a G smaller by rounding), it moves down.
  template <class Track>
  void update(std::size_t pos, OpenEntry e, const Track& track) noexcept {
    OpenEntry* a = buf_.get() + kOffset;
    if (open_before(a[pos], e)) {
      sift_down(pos, e, track);
    } else {
      sift_up(pos, e, track);
    }
  }

  /// The first entry. NB: the heap must not be empty.
  const OpenEntry& top() const noexcept { return buf_[kOffset]; }
  /// Removes and returns the first entry. NB: the heap must not be empty.
  OpenEntry pop() noexcept { return pop(NoTrack{}); }
  template <class Track>
  OpenEntry pop(const Track& track) noexcept {
    OpenEntry* a = buf_.get() + kOffset;
    const OpenEntry top = a[0];
    const std::size_t n = --n_;
    if (n > 0) sift_down(0, a[n], track);
    return top;
  }

 private:
  /// Puts e at position i or below (e must not come before i's parent): walks the
  /// hole at i down to a leaf along the smallest children, then sifts e up from
  /// there (Floyd's bottom-up sift: one comparison per level fewer).
  template <class Track>
  void sift_down(std::size_t i, OpenEntry e, const Track& track) noexcept {
    OpenEntry* a = buf_.get() + kOffset;
    const std::size_t n = n_;
    // 1. Walk the hole down to a leaf along the smallest child.
    for (;;) {
      const std::size_t c0 = i * Arity + 1;
      if (c0 + Arity <= n) {
        if constexpr (Arity == 4) {
          // Tournament of the four children, one cache line; then prefetch the
          // winner's children (the next level) while the entry moves up.
          // NB: index arithmetic on the comparison bits, not ?:, so that GCC
          // cannot turn the selections into (mispredicted) branches.
          const std::size_t b01 = c0 + static_cast<std::size_t>(open_before(a[c0 + 1], a[c0]));
          const std::size_t b23 = c0 + 2 + static_cast<std::size_t>(open_before(a[c0 + 3], a[c0 + 2]));
          const std::size_t take23 = 0 - static_cast<std::size_t>(open_before(a[b23], a[b01]));
          const std::size_t best = b01 ^ ((b01 ^ b23) & take23);
          __builtin_prefetch(a + best * Arity + 1);
          a[i] = a[best];
          track(a[i], static_cast<std::uint32_t>(i));
          i = best;
        } else {
          std::size_t best = c0;
          for (std::size_t c = c0 + 1; c < c0 + Arity; ++c) best = open_before(a[c], a[best]) ? c : best;
          a[i] = a[best];
          track(a[i], static_cast<std::uint32_t>(i));
          i = best;
        }
      } else {
        if (c0 < n) {
          std::size_t best = c0;
          for (std::size_t c = c0 + 1; c < n; ++c) best = open_before(a[c], a[best]) ? c : best;
          a[i] = a[best];
          track(a[i], static_cast<std::uint32_t>(i));
          i = best;
        }
        break;
      }
    }
    // 2. Sift e up from the hole.
    sift_up(i, e, track);
  }

  /// Puts e at position i or above, moving parents down while e comes before them.
  template <class Track>
  void sift_up(std::size_t i, OpenEntry e, const Track& track) noexcept {
    OpenEntry* a = buf_.get() + kOffset;
    while (i > 0) {
      const std::size_t p = (i - 1) / Arity;
      if (!open_before(e, a[p])) break;
      a[i] = a[p];
      track(a[i], static_cast<std::uint32_t>(i));
      i = p;
    }
    a[i] = e;
    track(e, static_cast<std::uint32_t>(i));
  }

  struct AlignedDelete {
    void operator()(OpenEntry* p) const noexcept { ::operator delete[](p, std::align_val_t{64}); }
  };
  using Storage = std::unique_ptr<OpenEntry[], AlignedDelete>;
  const OpenEntry& at(std::size_t i) const noexcept { return buf_[i + kOffset]; }
  Storage buf_;
  std::size_t cap_ = 0;
  std::size_t n_ = 0;
};

/// The heap arity the engine uses: 4 (binary measured equal within noise, with more
/// branch mispredicts and L1 misses: docs/search.md "Performance").
inline constexpr int kHeapArity = 4;

/// The open list: the d-ary heap with decrease-key. NB: it had a one-entry "next"
/// slot in front of the heap for the successor that ties the best F; with
/// decrease-key it served 0.5-3 % of the pops and was removed (docs/search.md).
template <int Arity>
class OpenList {
 public:
  bool empty() const noexcept { return heap_.empty(); }
  std::size_t size() const noexcept { return heap_.size(); }
  void clear() noexcept { heap_.clear(); }
  void push(OpenEntry e) { heap_.push(e); }
  /// Inserts e; `track(entry, pos)` is told every heap position an entry moves to.
  template <class Track>
  void push(OpenEntry e, const Track& track) {
    heap_.push(e, track);
  }
  /// Decrease-key: replaces the entry at `pos` (as `track` reported it) by e, a
  /// better entry for the same node (or one that only a tie-break made later).
  template <class Track>
  void decrease(std::uint32_t pos, OpenEntry e, const Track& track) noexcept {
    heap_.update(pos, e, track);
  }
  /// The padded index of the first entry, or -1: the node popped next (the loop
  /// prefetches its neighbourhood).
  int heap_top_index() const noexcept { return heap_.empty() ? -1 : static_cast<int>(heap_.top().idx()); }
  /// NB: must not be empty.
  OpenEntry pop() noexcept { return heap_.pop(); }
  template <class Track>
  OpenEntry pop(const Track& track) noexcept {
    return heap_.pop(track);
  }

 private:
  DaryHeap<Arity> heap_;
};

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

/// Per-query scratch state, reused across queries and across maps: node records
/// (G, heap position, stamp and parent move) for every padded cell, the open list and a generation
/// counter. Starting a query costs O(1): it bumps the generation, so no per-query
/// clearing (the records are rewritten only when the counter wraps or the map grows).
class SearchWorkspace {
 public:
  SearchWorkspace() = default;

  /// Grows the node records to `padded_size` cells now, so the first query does not
  /// pay for it (a caller may do this on another thread while the fields are computed:
  /// populating 16 B x 2.4 M cells costs ~30 ms on the VMs measured). Idempotent.
  void reserve(std::size_t padded_size) {
    if (nodes_.size() < padded_size) {
      // NB: huge pages, populated at once: first-touching 16 B x 2.4 M cells page by
      // page costs ~150 ms on VMs (core/memory.hpp), more than a long query.
      detail::assign_filled(nodes_, padded_size, detail::NodeRecord{0.0, 0u, 0u});
      gen_ = 0;
    }
  }

  /// Prepares a query on a map with `padded_size` cells.
  void begin(std::size_t padded_size) {
    reserve(padded_size);
    if (gen_ >= kMaxGeneration) {
      for (auto& n : nodes_) n.tag = 0u;
      gen_ = 0;
    }
    gen_ += 2u;  // NB: stamp == gen_ means open, gen_ + 1 closed, anything smaller unseen
    heap_.clear();
    ++queries_;
  }
  /// NodeRecord::tag of a node open in this query, without its parent move.
  std::uint32_t open_tag() const noexcept { return gen_ << 3; }
  /// Tags at or above this: closed in this query.
  std::uint32_t closed_tag() const noexcept { return (gen_ + 1u) << 3; }
  detail::NodeRecord* nodes() noexcept { return nodes_.data(); }
  const detail::NodeRecord* nodes() const noexcept { return nodes_.data(); }
  detail::OpenList<detail::kHeapArity>& open_list() noexcept { return heap_; }
  /// Number of queries begun on this workspace.
  std::uint64_t queries() const noexcept { return queries_; }
  /// Bytes held (node records + heap capacity are not counted separately).
  std::size_t node_capacity() const noexcept { return nodes_.size(); }

 private:
  /// The stamp lives in the tag's 29 high bits.
  static constexpr std::uint32_t kMaxGeneration = (1u << 29) - 4u;
  std::vector<detail::NodeRecord> nodes_;
  detail::OpenList<detail::kHeapArity> heap_;
  std::uint32_t gen_ = 0;
  std::uint64_t queries_ = 0;
};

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

  const auto t0 = std::chrono::steady_clock::now();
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
  const bool timed = limits.timeout_s > 0.0;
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
  const auto t1 = std::chrono::steady_clock::now();
  out.stats.expanded = expanded;
  out.stats.generated = generated;
  out.stats.search_time_s = std::chrono::duration<double>(t1 - t0).count();
  return out;
}

}  // namespace detail
}  // namespace chargenav
