#pragma once
/// The search workspace: the per-query scratch state a planner reuses across
/// queries and maps (docs/search.md, "Workspace"), and the open list it holds.
///
/// SearchWorkspace holds one 16-byte NodeRecord per padded cell (G, heap position,
/// generation stamp and parent move), the 4-ary open list with decrease-key, and,
/// for PlannerKind::jps, a JpsWorkspace. Create one per thread and pass it to
/// plan_with_workspace() (or give it to a Planner with set_workspace()); after the
/// first query on the largest map nothing is allocated. The A* loop that uses it is
/// in search/engine.hpp.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <new>
#include <utility>
#include <vector>

#include "chargenav/core/memory.hpp"
#include "chargenav/search/jps.hpp"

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
  /// The state of PlannerKind::jps queries (search/jps.hpp: its own node records
  /// and open list), owned here so plan_with_workspace() and a Planner keep it
  /// between queries like the A* state.
  JpsWorkspace& jps() noexcept { return jps_; }

 private:
  /// The stamp lives in the tag's 29 high bits.
  static constexpr std::uint32_t kMaxGeneration = (1u << 29) - 4u;
  std::vector<detail::NodeRecord> nodes_;
  detail::OpenList<detail::kHeapArity> heap_;
  std::uint32_t gen_ = 0;
  std::uint64_t queries_ = 0;
  JpsWorkspace jps_;
};

}  // namespace chargenav
