#pragma once
/// The DWA's clearance to moving obstacles for many rollouts at once (internal to
/// local/; DwaPlanner::plan() uses it, issue 13). Rollouts of one turn rate from one
/// pose share their headings pose by pose, so their footprint discs sit at the same
/// offsets from their body origins: a group of them is stored as structure-of-arrays
/// rows (the origins' x and y at pose k, one entry per rollout) and every moving
/// obstacle is tested against a whole row in one vectorisable loop, on squared
/// distances (one sqrt per rollout, obstacle and disc at the end).
///
/// Pruning, exact: the group is cut into tiles of kBatchTile consecutive members (a few
/// vx values x every vy: neighbours in the window, so their rows are small). A tile's
/// row whose bounding box is farther from the obstacle than max(min(C0, cap), the
/// tile's largest pose threshold) is skipped, where C0 is the smallest clearance of
/// the shared start pose (an upper bound of every rollout's minimum): such a row can
/// neither lower a rollout's capped clearance nor make a pose unsafe.
///
/// What it gives, per rollout: the smallest moving-obstacle clearance over its poses
/// (exact below the cap; values above the cap are only guaranteed >= cap) and its
/// first unsafe pose for the moving obstacles, both by the formulas of
/// ClearanceCritic::evaluate (pose 0 from CriticContext::start_cache). Then the static
/// obstacles' part (static_clearance_batch): ClearanceCritic::evaluate's static pass
/// per rollout, reading the rows, seeded with the moving obstacles' minimum.
#include <span>
#include <vector>

#include "chargenav/local/critics.hpp"

namespace chargenav::detail {

/// Members per tile of moving_clearance_batch (its vectorised loops have this trip count).
inline constexpr int kBatchTile = 20;

/// The stride of a group of `count` rollouts: count rounded up to whole tiles.
constexpr int batch_stride(int count) noexcept { return (count + kBatchTile - 1) / kBatchTile * kBatchTile; }

/// One group of rollouts sharing their headings (theta_k for k = 0..poses-1).
/// NB: the rows are padded to `stride` = batch_stride(count) entries with copies of the
/// last member (so a tile's box and largest speed are its members').
struct HeadingGroup {
  int count = 0;             ///< rollouts in the group
  int stride = 0;            ///< batch_stride(count): entries per row
  int poses = 0;             ///< poses per rollout (n)
  const double* x = nullptr;  ///< [k * stride + m]: body origin x of rollout m at pose k
  const double* y = nullptr;
  const double* cos_k = nullptr;  ///< cos/sin of theta_k (the footprint's rotation)
  const double* sin_k = nullptr;
  const double* speed = nullptr;  ///< [m < stride]: |(vx, vy)| of rollout m's twist (padded too)
  const double* vxdt = nullptr;   ///< [m < stride]: vx dt, vy dt of rollout m's twist
  const double* vydt = nullptr;
  /// [k = 1..poses-1]: the heading's (cos, sin) the rollout advanced with from pose k-1
  /// to pose k: x_k = x_k-1 + (vxdt rot_c - vydt rot_s), y_k = y_k-1 + (vxdt rot_s + vydt rot_c).
  const double* rot_c = nullptr;
  const double* rot_s = nullptr;
  double abs_wz = 0.0;            ///< |wz| shared by the group
  double dt = 0.1;
};

/// One moving obstacle as moving_clearance_batch's rows see it (per disc; x, y per row).
struct BatchObstacle {
  double x = 0.0, y = 0.0;  ///< position at the current row's time
  double half = 0.0;        ///< half side (squares), 0 (discs)
  double reach = 0.0;       ///< radii subtracted from the centre-to-shape distance
  double extra = 0.0;       ///< its sweep margin
  bool circle = true;
};

/// Scratch of moving_clearance_batch (reused; no allocation once grown).
struct BatchScratch {
  std::vector<BatchObstacle> ob;
  std::vector<double> qx, qy, lo_a, thr, best, tile_thr, tile_v, box;
  std::vector<int> first;
  std::vector<char> touched;  ///< [obstacle * tiles + tile]: some row of it was evaluated
  std::vector<int> fire;  ///< [obstacle * tiles + tile]: the first row its box came within its threshold
};

/// DwaPlanner::plan()'s buffers for the batch: sample -> turn group, the groups'
/// members and structure-of-arrays rows, the per-sample results.
struct BatchBuffers {
  std::vector<int> turn_of;       ///< [sample]: index of its turn rate
  std::vector<int> group_start;   ///< [turn]: first entry of its members (size turns + 1)
  std::vector<int> members;       ///< sample indices, grouped by turn rate, in sample order
  std::vector<double> x, y;       ///< one group's rows [k * stride + m]
  std::vector<double> cos_k, sin_k, theta, speed, rot_c, rot_s;
  std::vector<double> vxdt, vydt, step2;  ///< one group's per-member rollout terms
  std::vector<double> group_min;                 ///< one group's results
  std::vector<int> group_first;
  BatchScratch scratch;
};

/// Fills min_out[m] and first_out[m] (poses when none is unsafe) for every rollout of
/// `g` from the moving obstacles of `c` (needs c.start_cache valid for pose 0).
void moving_clearance_batch(const CriticContext& c, const HeadingGroup& g, BatchScratch& scratch,
                            std::span<double> min_out, std::span<int> first_out);

/// Adds the static obstacles to min_io[m] / first_io[m] (moving_clearance_batch's
/// results) for every rollout of `g`: ClearanceCritic::evaluate's static pass (the
/// Lipschitz skipping limited by the smallest clearance so far), the same values below
/// the cap. max_step2[m] bounds rollout m's squared pose step, max_turn its heading
/// step (the skipping's step); pose 0 from c.start_cache.
void static_clearance_batch(const CriticContext& c, const HeadingGroup& g, std::span<const double> max_step2,
                            double max_turn, std::span<double> min_io, std::span<int> first_io);

}  // namespace chargenav::detail
