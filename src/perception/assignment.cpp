#include "chargenav/perception/assignment.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "chargenav/core/error.hpp"

namespace chargenav {

namespace {

bool allowed(double c, double gate) noexcept { return std::isfinite(c) && c <= gate; }

}  // namespace

std::span<const int> solve_assignment(std::span<const double> cost, int rows, int cols, double forbidden_above,
                                      AssignmentWorkspace& ws) {
  if (rows < 0 || cols < 0)
    throw InvalidInput("solve_assignment: expected rows, cols >= 0, got " + std::to_string(rows) + " x " +
                       std::to_string(cols));
  const std::size_t nr = static_cast<std::size_t>(rows), nc = static_cast<std::size_t>(cols);
  if (cost.size() != nr * nc)
    throw InvalidInput("solve_assignment: expected " + std::to_string(nr * nc) + " costs for " +
                       std::to_string(rows) + " x " + std::to_string(cols) + ", got " + std::to_string(cost.size()));
  if (std::isnan(forbidden_above)) throw InvalidInput("solve_assignment: forbidden_above: expected a number, got nan");

  ws.result_.assign(nr, -1);
  // The range of the allowed costs: they are shifted to [0, range].
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double c : cost)
    if (allowed(c, forbidden_above)) {
      lo = std::min(lo, c);
      hi = std::max(hi, c);
    }
  if (!(lo <= hi)) return ws.result_;  // empty, or nothing allowed

  // Solve with k <= l: k "rows" of the solver, l "columns"; transpose when rows > cols.
  const bool transpose = rows > cols;
  const int k = transpose ? cols : rows, l = transpose ? rows : cols;
  const std::size_t sk = static_cast<std::size_t>(k), sl = static_cast<std::size_t>(l);
  // NB: every full assignment has k pairs; its allowed pairs cost at most k * range in
  // total (after the shift), so a gated pair costing more than that makes any
  // assignment with fewer gated pairs cheaper: the solver maximises the allowed pairs
  // first, then minimises their cost. The factor 2 and the +1 leave room for round-off.
  const double range = hi - lo;
  const double big = 2.0 * static_cast<double>(k) * range + 1.0;
  ws.cost_.resize(sk * sl);
  for (std::size_t i = 0; i < sk; ++i)
    for (std::size_t j = 0; j < sl; ++j) {
      const double c = transpose ? cost[j * nc + i] : cost[i * nc + j];
      ws.cost_[i * sl + j] = allowed(c, forbidden_above) ? c - lo : big;
    }

  // Shortest augmenting paths with potentials (1-based; column 0 is the virtual start).
  constexpr double inf = std::numeric_limits<double>::infinity();
  ws.u_.assign(sk + 1, 0.0);
  ws.v_.assign(sl + 1, 0.0);
  ws.match_.assign(sl + 1, 0);
  ws.way_.assign(sl + 1, 0);
  ws.minv_.resize(sl + 1);
  ws.used_.resize(sl + 1);
  double* u = ws.u_.data();
  double* v = ws.v_.data();
  int* p = ws.match_.data();
  int* way = ws.way_.data();
  double* minv = ws.minv_.data();
  char* used = ws.used_.data();
  const double* a = ws.cost_.data();
  for (int i = 1; i <= k; ++i) {
    p[0] = i;
    int j0 = 0;
    std::fill(minv, minv + sl + 1, inf);
    std::fill(used, used + sl + 1, char{0});
    do {
      used[j0] = 1;
      const int i0 = p[j0];
      const double* row = a + static_cast<std::size_t>(i0 - 1) * sl;
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= l; ++j) {
        if (used[j]) continue;
        const double cur = row[j - 1] - u[i0] - v[j];
        if (cur < minv[j]) {
          minv[j] = cur;
          way[j] = j0;
        }
        if (minv[j] < delta) {
          delta = minv[j];
          j1 = j;
        }
      }
      for (int j = 0; j <= l; ++j) {
        if (used[j]) {
          u[p[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (p[j0] != 0);
    do {
      const int j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0 != 0);
  }

  for (int j = 1; j <= l; ++j) {
    if (p[j] == 0) continue;
    const int r = transpose ? j - 1 : p[j] - 1;
    const int c = transpose ? p[j] - 1 : j - 1;
    // Gated pairs the solver had to use are unassigned again (tested on the original cost).
    if (allowed(cost[static_cast<std::size_t>(r) * nc + static_cast<std::size_t>(c)], forbidden_above))
      ws.result_[static_cast<std::size_t>(r)] = c;
  }
  return ws.result_;
}

std::vector<int> solve_assignment(std::span<const double> cost, int rows, int cols, double forbidden_above) {
  AssignmentWorkspace ws;
  const auto r = solve_assignment(cost, rows, cols, forbidden_above, ws);
  return {r.begin(), r.end()};
}

}  // namespace chargenav
