#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "chargenav/core/error.hpp"
#include "chargenav/core/random.hpp"
#include "chargenav/perception/assignment.hpp"

namespace chargenav {
namespace {

bool allowed(double c, double gate) { return std::isfinite(c) && c <= gate; }

/// The definition, by enumeration: most allowed pairs first, then least total cost.
struct Best {
  int pairs = -1;
  double cost = 0.0;
};
void brute(const std::vector<double>& c, int rows, int cols, double gate, int r, std::vector<char>& used, int pairs,
           double sum, Best& best) {
  if (r == rows) {
    if (pairs > best.pairs || (pairs == best.pairs && sum < best.cost)) best = {pairs, sum};
    return;
  }
  brute(c, rows, cols, gate, r + 1, used, pairs, sum, best);  // row r unassigned
  for (int j = 0; j < cols; ++j) {
    const double v = c[static_cast<std::size_t>(r * cols + j)];
    if (used[static_cast<std::size_t>(j)] || !allowed(v, gate)) continue;
    used[static_cast<std::size_t>(j)] = 1;
    brute(c, rows, cols, gate, r + 1, used, pairs + 1, sum + v, best);
    used[static_cast<std::size_t>(j)] = 0;
  }
}

TEST(Assignment, EqualsBruteForceOnRandomGatedMatrices) {
  Rng rng(20240611);
  AssignmentWorkspace ws;  // one workspace across every size: reuse must not leak state
  int checked = 0, with_gated = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const int rows = static_cast<int>(rng.uniform_int(0, 6));
    const int cols = static_cast<int>(rng.uniform_int(0, 6));
    const double gate = 5.0;
    const double p_gated = rng.uniform(0.0, 0.7);
    // Integer-valued costs on some trials (many ties), continuous on others.
    const bool integer = rng.bernoulli(0.3);
    std::vector<double> c(static_cast<std::size_t>(rows * cols));
    for (double& v : c) {
      v = integer ? static_cast<double>(rng.uniform_int(-2, 4)) : rng.uniform(-3.0, 5.0);
      if (rng.bernoulli(p_gated)) {
        const auto kind = rng.uniform_int(0, 3);
        v = kind == 0   ? rng.uniform(5.01, 100.0)
            : kind == 1 ? std::numeric_limits<double>::infinity()
            : kind == 2 ? std::numeric_limits<double>::quiet_NaN()
                        : 1e12;
        ++with_gated;
      }
    }
    const auto got = solve_assignment(c, rows, cols, gate, ws);
    ASSERT_EQ(got.size(), static_cast<std::size_t>(rows));
    // A valid assignment of allowed pairs only.
    std::vector<char> col_used(static_cast<std::size_t>(cols), 0);
    int pairs = 0;
    double sum = 0.0;
    for (int r = 0; r < rows; ++r) {
      const int j = got[static_cast<std::size_t>(r)];
      if (j < 0) {
        EXPECT_EQ(j, -1);
        continue;
      }
      ASSERT_LT(j, cols);
      EXPECT_FALSE(col_used[static_cast<std::size_t>(j)]) << "column " << j << " used twice";
      col_used[static_cast<std::size_t>(j)] = 1;
      const double v = c[static_cast<std::size_t>(r * cols + j)];
      EXPECT_TRUE(allowed(v, gate)) << "gated pair (" << r << ", " << j << ") assigned: " << v;
      ++pairs;
      sum += v;
    }
    Best best;
    std::vector<char> used(static_cast<std::size_t>(cols), 0);
    brute(c, rows, cols, gate, 0, used, 0, 0.0, best);
    EXPECT_EQ(pairs, best.pairs) << "trial " << trial << " " << rows << "x" << cols;
    EXPECT_NEAR(sum, best.cost, 1e-9) << "trial " << trial << " " << rows << "x" << cols;
    ++checked;
  }
  EXPECT_EQ(checked, 600);
  EXPECT_GT(with_gated, 1000);
}

TEST(Assignment, EmptyAndDegenerateShapes) {
  AssignmentWorkspace ws;
  EXPECT_TRUE(solve_assignment({}, 0, 0, 1.0, ws).empty());
  EXPECT_TRUE(solve_assignment({}, 0, 4, 1.0, ws).empty());
  const auto r = solve_assignment({}, 3, 0, 1.0, ws);
  ASSERT_EQ(r.size(), 3u);
  for (int j : r) EXPECT_EQ(j, -1);
  // Everything gated: nobody is assigned.
  const std::vector<double> c{9, 9, 9, 9};
  for (int j : solve_assignment(c, 2, 2, 1.0, ws)) EXPECT_EQ(j, -1);
}

TEST(Assignment, MorePairsBeatLowerCost) {
  // (0,0) alone costs 0; (0,1) + (1,0) cost 2 in total but assign both rows.
  const std::vector<double> c{0.0, 1.0, 1.0, 99.0};
  const auto r = solve_assignment(c, 2, 2, 10.0);
  EXPECT_EQ(r, (std::vector<int>{1, 0}));
}

TEST(Assignment, DeterministicAndRepeatable) {
  Rng rng(7);
  std::vector<double> c(5 * 7);
  for (double& v : c) v = static_cast<double>(rng.uniform_int(0, 2));  // many ties
  AssignmentWorkspace ws;
  const auto a = solve_assignment(c, 5, 7, 1.5);
  const auto s = solve_assignment(c, 5, 7, 1.5, ws);
  EXPECT_EQ(a, std::vector<int>(s.begin(), s.end()));
  EXPECT_EQ(a, solve_assignment(c, 5, 7, 1.5));
}

TEST(Assignment, RejectsBadShapes) {
  const std::vector<double> c{1, 2, 3};
  EXPECT_THROW(solve_assignment(c, 2, 2, 1.0), InvalidInput);
  EXPECT_THROW(solve_assignment(c, -1, 3, 1.0), InvalidInput);
  EXPECT_THROW(solve_assignment(c, 1, 3, std::nan("")), InvalidInput);
}

}  // namespace
}  // namespace chargenav
