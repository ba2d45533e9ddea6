#pragma once
/// Optimal rectangular assignment with a gate (docs/perception.md, "Assignment").
///
/// The tracker's data association: rows are tracks, columns are detections, and a
/// cost matrix (row-major) scores each pair. Pairs whose cost exceeds a gate are
/// forbidden: they never appear in the result.
///
/// What is solved, exactly: among all assignments that use only allowed pairs (each
/// row to at most one column, each column to at most one row), those with the most
/// pairs, and among those one with the least total cost. This is the standard
/// "gated pairs get a large cost, solve, unassign them" approach made exact: the
/// large cost is chosen above any difference of allowed totals, so one more allowed
/// pair always beats any saving in cost. NB: so a cheap pair may be given up for two
/// dearer ones (more pairs first); a tracker wanting pure least cost over partial
/// assignments would add a per-pair reward instead.
///
/// Method: the shortest augmenting path form of the Hungarian (Kuhn-Munkres)
/// algorithm with row and column potentials, O(k^2 l) for k = min(rows, cols) and
/// l = max(rows, cols) (the matrix is transposed internally when rows > cols).
#include <cstddef>
#include <span>
#include <vector>

namespace chargenav {

/// Scratch memory of solve_assignment(): reuse one across calls so that calls on
/// matrices no larger than an earlier one do not allocate. Not shared between threads.
class AssignmentWorkspace {
 public:
  AssignmentWorkspace() = default;

 private:
  friend std::span<const int> solve_assignment(std::span<const double> cost, int rows, int cols,
                                               double forbidden_above, AssignmentWorkspace& ws);
  std::vector<double> cost_;   ///< the shifted (and maybe transposed) costs, k x l
  std::vector<double> u_, v_;  ///< row and column potentials (1-based, entry 0 spare)
  std::vector<double> minv_;   ///< per column: least reduced cost to reach it
  std::vector<int> match_;     ///< per column (1-based): the row matched to it, 0 none
  std::vector<int> way_;       ///< per column: the previous column on the shortest path
  std::vector<char> used_;     ///< per column: in the current search tree
  std::vector<int> result_;    ///< per row of the caller's matrix: the column or -1
};

/// Solves the gated assignment problem described at the top of this file.
///
/// `cost` holds rows x cols values, row-major (cost[r * cols + c]). A pair (r, c) is
/// allowed when its cost is finite and <= forbidden_above; every other pair (above
/// the gate, +-infinity, NaN) is never assigned. Returns, per row, the assigned
/// column or -1, as a view into `ws` valid until its next use. rows or cols 0 gives
/// all -1 (or an empty view).
///
/// NB: the allowed costs should be of moderate magnitude (the internal large cost is
/// about 2 min(rows, cols) times their range); ties between equal-cost optima are
/// broken deterministically (same input, same output).
/// Throws InvalidInput for negative rows or cols, cost.size() != rows * cols, or a
/// NaN forbidden_above.
std::span<const int> solve_assignment(std::span<const double> cost, int rows, int cols, double forbidden_above,
                                      AssignmentWorkspace& ws);

/// The same with a workspace of its own (allocates; for tests and one-off calls).
std::vector<int> solve_assignment(std::span<const double> cost, int rows, int cols, double forbidden_above);

}  // namespace chargenav
