#include "chargenav/local/global_path.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "chargenav/core/error.hpp"

namespace chargenav {

GlobalPath::GlobalPath(std::vector<Vec2> points) {
  points_.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec2 p = points[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
      throw InvalidInput("global path: point " + std::to_string(i) + " is not finite");
    if (!points_.empty() && points_.back() == p) continue;
    points_.push_back(p);
  }
  s_.resize(points_.size());
  double s = 0.0;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    if (i > 0) s += distance(points_[i - 1], points_[i]);
    s_[i] = s;
  }
}

PathProjection GlobalPath::empty_projection() noexcept {
  PathProjection none;
  none.distance = std::numeric_limits<double>::infinity();
  none.segment = -1;
  return none;
}

Vec2 GlobalPath::point_at(double s) const noexcept {
  if (points_.empty()) return {};
  if (points_.size() == 1 || s <= 0.0) return points_.front();
  if (s >= s_.back()) return points_.back();
  const auto it = std::upper_bound(s_.begin(), s_.end(), s);
  const std::size_t i = static_cast<std::size_t>(it - s_.begin()) - 1;
  const double len = s_[i + 1] - s_[i];
  const double u = len > 0.0 ? (s - s_[i]) / len : 0.0;
  return points_[i] + (points_[i + 1] - points_[i]) * u;
}

PathProjection GlobalPath::project(Vec2 p) const noexcept {
  return project(p, -1e300, 1e300);
}

PathProjection GlobalPath::project(Vec2 p, double s_lo, double s_hi) const noexcept {
  PathProjection best;
  if (points_.empty()) return empty_projection();
  if (points_.size() == 1) {
    best.point = points_[0];
    best.distance = distance(p, points_[0]);
    return best;
  }
  const double len = s_.back();
  s_lo = std::clamp(s_lo, 0.0, len);
  s_hi = std::clamp(s_hi, s_lo, len);
  // Segments overlapping [s_lo, s_hi]: first i with s_[i+1] >= s_lo, last with s_[i] <= s_hi.
  const std::size_t n_seg = points_.size() - 1;
  std::size_t i0 = static_cast<std::size_t>(std::lower_bound(s_.begin(), s_.end(), s_lo) - s_.begin());
  i0 = i0 > 0 ? i0 - 1 : 0;
  std::size_t i1 = static_cast<std::size_t>(std::upper_bound(s_.begin(), s_.end(), s_hi) - s_.begin());
  i1 = std::min(n_seg, std::max<std::size_t>(i1, 1));  // one past the last segment
  double best_d2 = 1e300;
  for (std::size_t i = i0; i < i1; ++i) {
    const Vec2 a = points_[i];
    const Vec2 ab = points_[i + 1] - a;
    const double seg_len = s_[i + 1] - s_[i];
    // Restrict the segment parameter to the part inside the window.
    const double u_lo = std::max(0.0, (s_lo - s_[i]) / seg_len);
    const double u_hi = std::min(1.0, (s_hi - s_[i]) / seg_len);
    if (u_lo > u_hi) continue;
    double u = dot(p - a, ab) / (seg_len * seg_len);
    u = std::clamp(u, u_lo, u_hi);
    const Vec2 q = a + ab * u;
    const Vec2 d = p - q;
    const double d2 = dot(d, d);
    if (d2 < best_d2) {
      best_d2 = d2;
      best.s = s_[i] + u * seg_len;
      best.point = q;
      best.segment = static_cast<int>(i);
    }
  }
  best.distance = std::sqrt(best_d2);
  return best;
}

void GlobalPath::window_segments(double s_lo, double s_hi, std::vector<PathSegment>& out) const {
  out.clear();
  if (points_.empty()) return;
  if (points_.size() == 1) {
    out.push_back(PathSegment{points_[0], {}, 0.0, 0.0, 0.0, 0});
    return;
  }
  const double len = s_.back();
  s_lo = std::clamp(s_lo, 0.0, len);
  s_hi = std::clamp(s_hi, s_lo, len);
  const std::size_t n_seg = points_.size() - 1;
  std::size_t i0 = static_cast<std::size_t>(std::lower_bound(s_.begin(), s_.end(), s_lo) - s_.begin());
  i0 = i0 > 0 ? i0 - 1 : 0;
  std::size_t i1 = static_cast<std::size_t>(std::upper_bound(s_.begin(), s_.end(), s_hi) - s_.begin());
  i1 = std::min(n_seg, std::max<std::size_t>(i1, 1));
  for (std::size_t i = i0; i < i1; ++i) {
    const double seg_len = s_[i + 1] - s_[i];
    const double u_lo = std::max(0.0, (s_lo - s_[i]) / seg_len);
    const double u_hi = std::min(1.0, (s_hi - s_[i]) / seg_len);
    if (u_lo > u_hi) continue;
    const Vec2 d = points_[i + 1] - points_[i];
    PathSegment seg;
    seg.a = points_[i] + d * u_lo;
    seg.ab = d * (u_hi - u_lo);
    seg.len = seg_len * (u_hi - u_lo);
    seg.inv_len2 = seg.len > 0.0 ? 1.0 / (seg.len * seg.len) : 0.0;
    seg.s_a = s_[i] + u_lo * seg_len;
    seg.segment = static_cast<int>(i);
    out.push_back(seg);
  }
}

namespace {
/// Squared distance from p to seg and the projection parameter (project_onto's step).
inline double segment_d2(const PathSegment& seg, Vec2 p, double& u) noexcept {
  const Vec2 ap = p - seg.a;
  u = std::clamp(dot(ap, seg.ab) * seg.inv_len2, 0.0, 1.0);
  const double dx = ap.x - seg.ab.x * u, dy = ap.y - seg.ab.y * u;
  return dx * dx + dy * dy;
}
/// One step of the nearest-segment loop: seg (index i) replaces the best when strictly nearer.
inline void consider(const PathSegment& seg, int i, Vec2 p, double& best_d2, int& best_i, PathProjection& best) noexcept {
  double u;
  const double d2 = segment_d2(seg, p, u);
  if (d2 < best_d2) {
    best_d2 = d2;
    best.s = seg.s_a + u * seg.len;
    best.point = seg.a + seg.ab * u;
    best.segment = seg.segment;
    best_i = i;
  }
}
}  // namespace

PathProjection GlobalPath::project_onto(std::span<const PathSegment> segments, Vec2 p) noexcept {
  if (segments.empty()) return empty_projection();
  PathProjection best;
  double best_d2 = 1e300;
  int best_i = 0;
  for (std::size_t i = 0; i < segments.size(); ++i) consider(segments[i], static_cast<int>(i), p, best_d2, best_i, best);
  best.distance = std::sqrt(best_d2);
  return best;
}

void GlobalPath::block_segments(std::span<const PathSegment> segments, int per_block, std::vector<PathBlock>& out) {
  out.clear();
  const int n = static_cast<int>(segments.size());
  for (int b = 0; b < n; b += per_block) {
    PathBlock blk;
    blk.begin = b;
    blk.end = std::min(n, b + per_block);
    const PathSegment& last = segments[static_cast<std::size_t>(blk.end - 1)];
    blk.origin = segments[static_cast<std::size_t>(b)].a;
    const Vec2 chord = last.a + last.ab - blk.origin;
    const double l = std::sqrt(dot(chord, chord));
    if (l > 0.0) blk.u = chord * (1.0 / l);
    blk.t0 = blk.w0 = 1e300;
    blk.t1 = blk.w1 = -1e300;
    for (int i = blk.begin; i < blk.end; ++i) {
      const PathSegment& seg = segments[static_cast<std::size_t>(i)];
      for (const Vec2 q : {seg.a - blk.origin, seg.a + seg.ab - blk.origin}) {
        const double t = dot(q, blk.u), w = cross(blk.u, q);
        blk.t0 = std::min(blk.t0, t);
        blk.t1 = std::max(blk.t1, t);
        blk.w0 = std::min(blk.w0, w);
        blk.w1 = std::max(blk.w1, w);
      }
    }
    out.push_back(blk);
  }
}

PathProjection GlobalPath::project_onto(std::span<const PathSegment> segments, std::span<const PathBlock> blocks,
                                        Vec2 p, int& hint) noexcept {
  if (segments.empty()) return empty_projection();
  // The hint's distance bounds the nearest; a block whose rectangle is farther (with a margin
  // far above the round-off of the computed distances) holds no nearest segment.
  double bound = 1e300;
  if (hint >= 0 && static_cast<std::size_t>(hint) < segments.size()) {
    double u;
    bound = segment_d2(segments[static_cast<std::size_t>(hint)], p, u);
    bound += 1e-9 * (1.0 + bound + p.x * p.x + p.y * p.y);
  }
  PathProjection best;
  double best_d2 = 1e300;
  int best_i = 0;
  for (const PathBlock& blk : blocks) {
    // NB: the rectangle holds the run's points, so its distance bounds theirs (u is
    // unit up to round-off, which the margin in `bound` covers).
    const Vec2 q = p - blk.origin;
    const double t = dot(q, blk.u), w = cross(blk.u, q);
    const double gt = std::max({0.0, blk.t0 - t, t - blk.t1}), gw = std::max({0.0, blk.w0 - w, w - blk.w1});
    if (gt * gt + gw * gw > bound) continue;
    for (int i = blk.begin; i < blk.end; ++i) consider(segments[static_cast<std::size_t>(i)], i, p, best_d2, best_i, best);
  }
  hint = best_i;
  best.distance = std::sqrt(best_d2);
  return best;
}

}  // namespace chargenav
