#pragma once
/// Internal to the libraries (not installed; reached as "core/segment_clip.hpp"):
/// the one Liang-Barsky clip of a segment to an axis-aligned box, shared by
/// grid/clearance.cpp (segment_box_distance: does the segment meet a cell square?)
/// and metrics/path_metrics.cpp (the exact t-intervals of a segment in a box and in
/// a box grown by a radius). Cross-checked against dense sampling in
/// tests/core/test_segment_clip.cpp.
#include <algorithm>

#include "chargenav/core/geometry.hpp"

namespace chargenav::detail {

/// Liang-Barsky (Y.-D. Liang and B. A. Barsky, "A New Concept and Method for Line
/// Clipping", ACM TOG 1984): the interval [t0, t1] of t in [0, 1] where a + t d lies
/// in the closed box [lo.x, hi.x] x [lo.y, hi.y]. Returns false when there is none
/// (t0 and t1 are then meaningless).
///
/// Each of the four half-planes is the set of t with p * t <= q: p = 0 (the segment
/// is parallel to that side) keeps every t or none; otherwise t = q / p bounds the
/// interval from below (p < 0) or above (p > 0). A degenerate segment (d = 0) gives
/// [0, 1] when a lies in the box. NB: the four sides are clipped in this order
/// (x low, x high, y low, y high) and the comparisons are exact, so both callers get
/// bit-for-bit the results they had before this header existed.
inline bool clip_segment_to_box(Vec2 a, Vec2 d, Vec2 lo, Vec2 hi, double& t0, double& t1) noexcept {
  t0 = 0.0;
  t1 = 1.0;
  const auto clip = [&](double p, double q) {
    if (p == 0.0) return q >= 0.0;
    const double r = q / p;
    if (p < 0.0) {
      if (r > t1) return false;
      t0 = std::max(t0, r);
    } else {
      if (r < t0) return false;
      t1 = std::min(t1, r);
    }
    return true;
  };
  return clip(-d.x, a.x - lo.x) && clip(d.x, hi.x - a.x) && clip(-d.y, a.y - lo.y) && clip(d.y, hi.y - a.y) &&
         t0 <= t1;
}

}  // namespace chargenav::detail
