#pragma once
/// Jump Point Search (D. Harabor and A. Grastien, "Online Graph Pruning for
/// Pathfinding on Grid Maps", AAAI 2011) for the uniform-cost 8-connected grid
/// without corner cutting (CornerRule::need_both: a diagonal move needs both
/// cardinal side cells free), the MovingAI benchmark rule.
///
/// What it computes: the same optimal length as A* (octile H, need_both) on the
/// same grid, expanding only jump points. The rules, for the no-corner-cutting
/// grid (Harabor and Grastien, "Improving Jump Point Search", ICAPS 2014, Sec. 2):
/// - a diagonal move has no forced neighbours; a diagonal jump stops at a cell
///   from which one of its two cardinal jumps finds a jump point (or the goal);
/// - a cardinal move east at x has a forced neighbour up when (x, y+1) is free
///   and (x-1, y+1) is blocked (the same down, and for every direction): then
///   (x, y+1) and (x+1, y+1) are its extra successors.
/// Refinement: block-based scanning (ICAPS 2014): every cardinal scan tests 64
/// cells per step, on bit rows of the occupancy (blocked cells and forced
/// neighbours of 64 cells from three 64-bit words); columns are scanned as the bit
/// rows of the transposed occupancy. The workspace keeps both per map, checks them
/// against the map at every query (its GridMap::revision() in O(1), and when that
/// differs one memcmp of the padded grid) and rebuilds them when the bytes differ,
/// so a map edited between queries (the configuration space's escape zones) is
/// never read stale.
///
/// Refinement 2: precomputed jump distances (JPS+, S. Rabin, "JPS+: Over 100x
/// Faster than A*", GDC 2015, with the goal handled as in Harabor & Grastien's
/// "target jump points"): per cell and direction the number of steps to the next
/// jump point (> 0) or minus the free steps before an obstacle (<= 0), so that one
/// jump is one table read plus the goal test. The table (16 bytes a cell) is built
/// on the second query that finds the map's bytes unchanged, so a one-shot query
/// pays only the bit rows, and a map edited between queries falls back to the
/// scans until it is queried twice again. Maps over 4 Mi padded cells or 32 766
/// cells a side keep the scans.
///
/// The result is the full cell sequence start..goal (jump points interpolated),
/// so every path check, metric and smoother works on it unchanged.
/// Self-contained: its own node records and open list (not search/engine.hpp).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "chargenav/grid/grid_map.hpp"
#include "chargenav/search/planner.hpp"

namespace chargenav {

/// Options of one JPS query. Defaults: optimal search without limits.
struct JpsOptions {
  /// w on the octile H (1: optimal; > 1 trades length for speed, like heuristic_weight).
  double heuristic_weight = 1.0;
  std::uint64_t max_expansions = 0;  ///< stop after this many jump points expanded (0 = unlimited)
  double timeout_s = 0.0;            ///< stop after this much wall time (s; 0 = unlimited)
  bool measure_time = true;          ///< fill search_time_s (SearchOptions::measure_time)
};

/// How a JPS query ended.
struct JpsOutcome {
  bool found = false;
  PlanStatus status = PlanStatus::no_path;
  double cost = 0.0;  ///< path length in metres (cells times the resolution)
  /// The same length summed per move in path order (res or res * sqrt 2 each), as
  /// the Planner sums A*'s paths (PlanResult::length_m); 0 when not found.
  double length_m = 0.0;
  /// expanded = jump points expanded, generated = jump points pushed;
  /// search_time_s = the whole query (scans and path building included).
  SearchStats stats;
};

/// Per-query state of JPS (node records per padded cell, reset by a generation
/// counter, the open list, the jump-point chain), reused across queries and maps:
/// after the first query on the largest map nothing is allocated.
class JpsWorkspace;
namespace detail {
/// jps_search without its checks, for a caller that made them (the Planner: its
/// options validated once, the endpoints per query): `opt` valid, start and goal
/// free cells of `grid`.
JpsOutcome jps_search_unchecked(const GridMap& grid, Cell start, Cell goal, JpsWorkspace& ws, const JpsOptions& opt,
                                std::vector<Cell>& cells);
}  // namespace detail

class JpsWorkspace {
 public:
  JpsWorkspace() = default;
  /// Grows the node records to `padded_size` cells now (idempotent).
  void reserve(std::size_t padded_size);
  /// Queries run with this workspace.
  std::uint64_t queries() const noexcept { return queries_; }
  /// The jump table is built for the map last queried (else its queries scan bit rows).
  bool has_jump_table() const noexcept { return table_ready_; }

  /// One node per padded cell: g (m), parent jump point (padded index, -1 none),
  /// stamp (== gen: open, gen + 1: closed, else unseen).
  struct Node {
    double g;
    std::int32_t parent;
    std::uint32_t stamp;
  };
  /// An open-list entry (lazy deletion: stale when g differs from the node's).
  struct Entry {
    double f;
    double g;
    std::int32_t index;
    std::int32_t dir;  ///< direction index (jps.cpp) the node was reached by; 8 for the start
  };

 private:
  friend JpsOutcome detail::jps_search_unchecked(const GridMap&, Cell, Cell, JpsWorkspace&, const JpsOptions&,
                                                 std::vector<Cell>&);
  void begin(std::size_t padded_size);
  /// Makes the bit rows those of `grid` (rebuilt when grid's bytes differ from
  /// occ_copy_, the bytes they were built from); true when the jump table is valid
  /// for them (built here on the second query with the same bytes).
  bool bind(const GridMap& grid);
  static constexpr std::size_t kMaxTableCells = std::size_t{1} << 22;  ///< 64 MiB of table
  std::vector<Node> nodes_;
  std::vector<Entry> heap_;
  std::vector<Cell> chain_;  ///< jump points goal..start (padded coordinates) while building the path
  std::vector<std::uint8_t> occ_copy_;  ///< the padded occupancy the bit rows were built from
  std::vector<std::uint64_t> row_bits_;  ///< per padded row y: bit 64 + x = (x, y) blocked
  std::vector<std::uint64_t> col_bits_;  ///< per padded column x: bit 64 + y = (x, y) blocked
  /// Jump distances [padded cell * 8 + direction] (jps.cpp, build_jump_table); valid when table_ready_.
  std::vector<std::int16_t> jump_;
  /// Per padded cell, bit d set when jump_[cell * 8 + d] > 0 (a jump point ahead in d).
  std::vector<std::uint8_t> jump_mask_;
  int row_words_ = 0, col_words_ = 0;    ///< words per bit row
  int bound_width_ = -1, bound_height_ = -1;
  GridMap::Revision bound_revision_{};   ///< grid.revision() when occ_copy_ was last found equal to its bytes
  bool table_ready_ = false;
  std::uint32_t gen_ = 0;
  std::uint64_t queries_ = 0;
};

/// Plans from start to goal on `grid` (8-connected, no corner cutting, uniform
/// cost: a cardinal move costs res, a diagonal res * sqrt 2). `cells` receives the
/// full path start..goal (empty when not found). start == goal gives
/// the one-cell path at cost 0. Throws InvalidInput when start or goal is off the
/// map or blocked, or for a negative / non-finite heuristic_weight or timeout_s.
JpsOutcome jps_search(const GridMap& grid, Cell start, Cell goal, JpsWorkspace& ws, const JpsOptions& opt,
                      std::vector<Cell>& cells);

namespace detail {
/// Throws jps_search's InvalidInput when start or goal is off `grid` or blocked.
void jps_check_endpoints(const GridMap& grid, Cell start, Cell goal);
}  // namespace detail

}  // namespace chargenav
