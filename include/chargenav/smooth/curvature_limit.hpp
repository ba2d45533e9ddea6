#pragma once
/// Iterative control-point adjustment that brings a Bezier's curvature under a
/// limit (SPEC section 2 step 3; paper section 2.3, third bullet).
///
/// Each iteration samples the curve densely, takes the samples where
/// |kappa| > kappa_target, and moves the control points that dominate there: the
/// step is the steepest descent of the penalty
///     Phi(P) = sum_j max(0, |kappa(t_j)| - kappa_target)^2,
/// whose gradient with respect to P_i is sum_j 2 (|kappa_j| - target) d|kappa_j|/dP_i,
/// and d kappa(t)/dP_i = dkappa/dB' * b'_{n,i}(t) + dkappa/dB'' * b''_{n,i}(t) is
/// carried by the Bernstein basis derivatives at t, so only the control points with
/// weight near the violation move ("local adjustment"). The step length is adapted
/// (grown on success, halved until Phi decreases).
///
/// Constraints (NB: they keep the joins G1 and the ends in place):
/// - P_0 and P_n never move;
/// - P_1 slides only along the start tangent (P_1 - P_0) and P_{n-1} only along
///   the end tangent, each keeping at least `min_end_leg_fraction` of its initial
///   leg length, so the end tangent directions are preserved exactly;
/// - a quadratic (order 2) has no free coordinate: its P_1 is the intersection of
///   both tangents. It is reported as not adjustable when it violates the limit.
#include <functional>
#include <span>
#include <vector>

#include "chargenav/core/geometry.hpp"
#include "chargenav/smooth/bezier.hpp"

namespace chargenav {

struct CurvatureLimitOptions {
  double kappa_max = 2.0;          ///< the limit (1/m), 1 / min turning radius
  int max_iterations = 200;        ///< adjustment iterations before giving up
  /// The adjustment aims at kappa_max * (1 - target_margin), so that the final,
  /// independent check (max_abs_curvature with more samples) passes with room.
  double target_margin = 1e-3;
  int samples_per_order = 16;      ///< penalty samples: clamp(samples_per_order * n, min_samples, max_samples)
  int min_samples = 128;
  int max_samples = 2048;
  double min_end_leg_fraction = 0.1;  ///< P_1 / P_{n-1} keep this share of their initial leg
};

/// Beyond the paper (fine grids): an optional clearance term in the same
/// penalty, so the adjustment can also push a curve *away* from obstacles (a grid
/// path that wraps around an obstacle at the robot radius leaves no room for a
/// curve inside its own hull):
///     Phi += weight * sum_j max(0, target - d(B(t_j)))^2,
/// with d and its gradient from `distance` (any smooth-enough approximation: the
/// caller verifies the result with exact clearances). NB: like the curvature
/// term it moves only the free coordinates, so ends and end tangents stay.
struct ClearanceTerm {
  /// d(p) (m) and its gradient (unit-ish vector pointing away from the nearest obstacle).
  std::function<double(Vec2, Vec2*)> distance;
  double target = 0.0;  ///< m: the required clearance plus a margin
  double weight = 1.0;  ///< relative to the curvature term ((1/m)^2 per m^2)
};

struct CurvatureLimitResult {
  bool ok = false;            ///< max |kappa| <= kappa_max at the end (checked independently)
  int iterations = 0;         ///< adjustment iterations used (0: the curve already met the limit)
  double max_curvature = 0.0; ///< max |kappa| of the returned control points
  double t_at_max = 0.0;
};

/// Adjusts `ctrl` in place. Throws InvalidInput for fewer than 2 control points or
/// a non-positive / non-finite kappa_max. With `clearance`, the penalty also holds
/// the clearance term and `ok` additionally means every penalty sample met its
/// target (the descent also runs when the curvature already meets the limit).
CurvatureLimitResult limit_curvature(std::vector<Vec2>& ctrl, const CurvatureLimitOptions& opt,
                                     const ClearanceTerm* clearance = nullptr);

/// The number of uniform samples used to verify a curve of order n (also used by
/// the smoother): clamp(32 n, 256, 8192).
int verification_samples(int order) noexcept;

}  // namespace chargenav
