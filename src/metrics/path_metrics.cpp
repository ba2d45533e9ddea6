#include "chargenav/metrics/path_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "chargenav/core/error.hpp"
#include "chargenav/core/options.hpp"
#include "core/segment_clip.hpp"
#include "sampling.hpp"

namespace chargenav {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------
// Exact 2-D primitives: the t-interval of a segment p(t) = a + t d, t in [0, 1],
// inside an axis-aligned box, a disc, and a box grown by a radius (rounded box).
// ---------------------------------------------------------------------------

struct Box {
  double x0, y0, x1, y1;
};

/// Liang-Barsky (core/segment_clip.hpp): the t-interval [t0, t1] of [0, 1] where a + t d
/// lies in the closed box.
bool clip_to_box(Vec2 a, Vec2 d, const Box& b, double& t0, double& t1) noexcept {
  return detail::clip_segment_to_box(a, d, {b.x0, b.y0}, {b.x1, b.y1}, t0, t1);
}

/// Exact segment-to-box distance (grid/clearance.hpp's primitive, on a Box).
double segment_box_distance(Vec2 a, Vec2 b, const Box& box) noexcept {
  return chargenav::segment_box_distance(a, b, {box.x0, box.y0}, {box.x1, box.y1});
}

/// The t-interval of [0, 1] where |a + t d - c| <= r.
bool clip_to_disc(Vec2 a, Vec2 d, Vec2 c, double r, double& t0, double& t1) noexcept {
  const Vec2 ac = a - c;
  const double qa = dot(d, d);
  const double qb = dot(d, ac);
  const double qc = dot(ac, ac) - r * r;
  if (qa == 0.0) {
    t0 = 0.0;
    t1 = 1.0;
    return qc <= 0.0;
  }
  const double disc = qb * qb - qa * qc;
  if (disc < 0.0) return false;
  const double sq = std::sqrt(disc);
  t0 = std::max((-qb - sq) / qa, 0.0);
  t1 = std::min((-qb + sq) / qa, 1.0);
  return t0 <= t1;
}

/// The t-interval where a + t d lies within `rho` of the box (the box grown by a
/// disc of radius rho: a convex rounded box, the union of two grown boxes and four
/// corner discs, so the union of their intervals is one interval).
bool clip_to_rounded_box(Vec2 a, Vec2 d, const Box& b, double rho, double& t0, double& t1) noexcept {
  double lo = kInf, hi = -kInf;
  double u0, u1;
  const auto take = [&](bool hit) {
    if (hit) {
      lo = std::min(lo, u0);
      hi = std::max(hi, u1);
    }
  };
  take(clip_to_box(a, d, {b.x0 - rho, b.y0, b.x1 + rho, b.y1}, u0, u1));
  take(clip_to_box(a, d, {b.x0, b.y0 - rho, b.x1, b.y1 + rho}, u0, u1));
  if (rho > 0.0) {
    take(clip_to_disc(a, d, {b.x0, b.y0}, rho, u0, u1));
    take(clip_to_disc(a, d, {b.x1, b.y0}, rho, u0, u1));
    take(clip_to_disc(a, d, {b.x0, b.y1}, rho, u0, u1));
    take(clip_to_disc(a, d, {b.x1, b.y1}, rho, u0, u1));
  }
  if (!(lo <= hi)) return false;
  t0 = lo;
  t1 = hi;
  return true;
}

// ---------------------------------------------------------------------------
// Checks
// ---------------------------------------------------------------------------

void check_nonneg(double v, const char* name) { require_non_negative(v, std::string("metrics.") + name); }

void check_map_field(const GridMap& map, const DistanceField& field, const char* what) {
  if (map.empty()) throw InvalidInput(std::string(what) + ": the map is empty (0x0)");
  if (field.stride() != map.stride() || field.values().size() != map.padded_size()) {
    throw InvalidInput(std::string(what) + ": the distance field does not belong to this " +
                       std::to_string(map.width()) + "x" + std::to_string(map.height()) +
                       " map; pass DistanceField::compute(map)");
  }
}

// ---------------------------------------------------------------------------
// The collision engine
// ---------------------------------------------------------------------------

struct CollisionResult {
  CollisionStats stats;
  double min_segment_distance = kInf;  ///< exact min distance path - obstacles (no radius)
  bool collision_free = true;
};

/// Computes every collision figure and the exact min distance of the path in one
/// pass. `path` is validated; `opt` is validated.
CollisionResult compute_collisions(const GridMap& map, const DistanceField& field,
                                   std::span<const Vec2> path, const MetricOptions& opt) {
  CollisionResult out;
  CollisionStats& st = out.stats;
  const ClearanceQuery query(map, field, opt.outside);
  const double res = map.resolution();
  const double rho = opt.robot_radius_m + opt.touch_tol_m;  // contact distance
  // Any cap > rho keeps collision decisions exact (capped values exceed rho).
  const double contact_cap = 2.0 * rho + res;
  st.sample_step_m = effective_sample_step(map, opt);
  if (path.empty()) return out;

  // 1. Sampled collision rate, on the path as given.
  const double length = detail::polyline_length(path);
  detail::check_sample_step(st.sample_step_m, length, "collision_rate");
  detail::for_each_arclength_sample(path, st.sample_step_m, length, [&](Vec2 p, double) {
    ++st.samples;
    if (query.point(p, contact_cap) <= rho) ++st.colliding_samples;
  });
  st.collision_rate = static_cast<double>(st.colliding_samples) / static_cast<double>(st.samples);

  // 2. Segments and straight runs, on the de-duplicated path.
  const std::vector<Vec2> q = remove_consecutive_duplicates(path, opt.duplicate_tol_m);
  const Box map_box{map.origin().x, map.origin().y, map.origin().x + map.width() * res,
                    map.origin().y + map.height() * res};
  const double delta = opt.corner_margin_m;
  struct Contact {
    int index;  ///< padded cell index
    bool touch;  ///< the path itself is within tol of the cell
    bool edge;   ///< ... and not only in a corner zone
    bool operator<(const Contact& o) const noexcept { return index < o.index; }
  };
  std::vector<Contact> contacts;
  const double tol = opt.touch_tol_m;
  std::vector<std::pair<double, double>> spans;    // colliding arc-length intervals

  // Records the contacts of piece [a, b] (arc length s0 at a) with the obstacle
  // cells near it, and its colliding arc-length intervals.
  const auto piece_contacts = [&](Vec2 a, Vec2 b, double s0) {
    const Vec2 d = b - a;
    const double plen = norm(d);
    const auto cell_range = [&](double lo, double hi, double org, int n, int& c0, int& c1) {
      // NB: one extra cell each side, so a cell at exactly rho is never missed.
      c0 = std::max(0, static_cast<int>(std::floor(std::clamp((lo - rho - org) / res, -2.0, n + 1.0))) - 1);
      c1 = std::min(n - 1, static_cast<int>(std::floor(std::clamp((hi + rho - org) / res, -2.0, n + 1.0))) + 1);
    };
    int x0, x1, y0, y1;
    cell_range(std::min(a.x, b.x), std::max(a.x, b.x), map.origin().x, map.width(), x0, x1);
    cell_range(std::min(a.y, b.y), std::max(a.y, b.y), map.origin().y, map.height(), y0, y1);
    for (int cy = y0; cy <= y1; ++cy) {
      for (int cx = x0; cx <= x1; ++cx) {
        const Cell c{cx, cy};
        if (!map.blocked(c)) continue;
        const Vec2 lo = map.cell_center(c) - Vec2{0.5 * res, 0.5 * res};
        const Box sq{lo.x, lo.y, lo.x + res, lo.y + res};
        const double dcell = segment_box_distance(a, b, sq);
        if (!(dcell <= rho)) continue;  // the disc does not reach this cell
        // The path itself (not the disc) touches the cell when within tol. It is an
        // edge touch when it comes within tol of the square without its delta-corner
        // zones (the two "slab" boxes below), else a corner touch.
        const bool touch = dcell <= tol;
        bool edge = false;
        if (touch && sq.x1 - sq.x0 > 2.0 * delta)
          edge = segment_box_distance(a, b, {sq.x0 + delta, sq.y0, sq.x1 - delta, sq.y1}) <= tol;
        if (touch && !edge && sq.y1 - sq.y0 > 2.0 * delta)
          edge = segment_box_distance(a, b, {sq.x0, sq.y0 + delta, sq.x1, sq.y1 - delta}) <= tol;
        contacts.push_back({map.index(c), touch, edge});
        double t0, t1;
        if (plen > 0.0 && clip_to_rounded_box(a, d, sq, rho, t0, t1))
          spans.emplace_back(s0 + t0 * plen, s0 + t1 * plen);
      }
    }
    // The region beyond the map's edge, when it counts as an obstacle: the piece
    // collides outside the map box shrunk by rho.
    if (opt.outside == OutsideMap::blocked && plen > 0.0) {
      const Box inner{map_box.x0 + rho, map_box.y0 + rho, map_box.x1 - rho, map_box.y1 - rho};
      double t0 = 1.0, t1 = 0.0;
      const bool in = inner.x0 <= inner.x1 && inner.y0 <= inner.y1 && clip_to_box(a, d, inner, t0, t1);
      if (!in) {
        spans.emplace_back(s0, s0 + plen);
      } else {
        if (t0 > 0.0) spans.emplace_back(s0, s0 + t0 * plen);
        if (t1 < 1.0) spans.emplace_back(s0 + t1 * plen, s0 + plen);
      }
    }
  };

  if (q.size() == 1) {
    // A single point (or a path that collapses to one).
    const double dp = query.point(q[0]);
    out.min_segment_distance = dp;
    const bool hit = dp <= rho;
    out.collision_free = !hit;
    st.collision_length_share = hit ? 1.0 : 0.0;
    if (hit) piece_contacts(q[0], q[0], 0.0);
  } else {
    const double max_piece = 4.0 * res;
    std::size_t run_index = 0;
    bool run_hit = false;
    double s = 0.0;
    for (std::size_t j = 0; j + 1 < q.size(); ++j) {
      const Vec2 a = q[j], b = q[j + 1];
      const double seg_len = distance(a, b);
      // 2a. A new straight run starts at every turning vertex.
      if (j > 0 && turn_angle(q[j - 1], a, b) > opt.turn_threshold_rad) {
        st.colliding_runs += run_hit ? 1 : 0;
        ++run_index;
        run_hit = false;
      }
      // 2b. Exact segment distance, capped where the exact value cannot matter:
      //     above the current minimum and above the contact distance.
      const double cap = std::max(out.min_segment_distance, contact_cap);
      const double dseg = query.segment(a, b, cap);
      out.min_segment_distance = std::min(out.min_segment_distance, dseg);
      ++st.segments;
      if (dseg <= rho) {
        ++st.colliding_segments;
        run_hit = true;
        // 2c. Contacts, in pieces short enough for a small cell window each.
        // NB: at most 1e7 pieces (longer pieces only widen their cell window).
        const int m = static_cast<int>(std::clamp(std::ceil(seg_len / max_piece), 1.0, 1e7));
        for (int k = 0; k < m; ++k) {
          const Vec2 pa = a + (b - a) * (static_cast<double>(k) / m);
          const Vec2 pb = k + 1 == m ? b : a + (b - a) * (static_cast<double>(k + 1) / m);
          if (m > 1 && query.segment(pa, pb, contact_cap) > rho) continue;
          piece_contacts(pa, pb, s + seg_len * (static_cast<double>(k) / m));
        }
      }
      s += seg_len;
    }
    st.colliding_runs += run_hit ? 1 : 0;
    st.runs = run_index + 1;
    out.collision_free = st.colliding_segments == 0;
    // 3. Exact colliding length: the measure of the union of the intervals.
    std::sort(spans.begin(), spans.end());
    double covered = 0.0, cur_lo = 0.0, cur_hi = -kInf;
    for (const auto& [lo, hi] : spans) {
      if (lo > cur_hi) {
        if (cur_hi > cur_lo) covered += cur_hi - cur_lo;
        cur_lo = lo;
        cur_hi = hi;
      } else {
        cur_hi = std::max(cur_hi, hi);
      }
    }
    if (cur_hi > cur_lo) covered += cur_hi - cur_lo;
    st.colliding_length_m = std::min(covered, s);
    st.collision_length_share = s > 0.0 ? st.colliding_length_m / s : 0.0;
  }
  st.segment_collision_rate =
      st.segments > 0 ? static_cast<double>(st.colliding_segments) / static_cast<double>(st.segments) : 0.0;
  st.run_collision_rate =
      st.runs > 0 ? static_cast<double>(st.colliding_runs) / static_cast<double>(st.runs) : 0.0;

  // 4. Distinct cells: reached by the disc; touched by the path; touched only at corner zones.
  std::sort(contacts.begin(), contacts.end());
  for (std::size_t i = 0; i < contacts.size();) {
    bool touch = false, edge = false;
    std::size_t j = i;
    for (; j < contacts.size() && contacts[j].index == contacts[i].index; ++j) {
      touch = touch || contacts[j].touch;
      edge = edge || (contacts[j].touch && contacts[j].edge);
    }
    ++st.footprint_cells_touched;
    if (touch) ++st.obstacle_cells_touched;
    if (touch && !edge) ++st.corner_touches;
    i = j;
  }
  return out;
}

}  // namespace

void validate_metric_options(const MetricOptions& opt) {
  check_nonneg(opt.robot_radius_m, "robot_radius_m");
  check_nonneg(opt.sample_step_m, "sample_step_m");
  check_nonneg(opt.turn_threshold_rad, "turn_threshold_rad");
  require_bounds(opt.turn_threshold_rad, OptionBounds::closed(0.0, std::numbers::pi), "metrics.turn_threshold_rad",
                 "an angle in [0, pi] rad");
  check_nonneg(opt.min_turn_rad, "min_turn_rad");
  require_bounds(opt.min_turn_rad, OptionBounds::closed(0.0, std::numbers::pi), "metrics.min_turn_rad",
                 "an angle in [0, pi] rad");
  check_nonneg(opt.corner_rad, "corner_rad");
  require_bounds(opt.corner_rad, OptionBounds::closed(0.0, std::numbers::pi), "metrics.corner_rad",
                 "an angle in [0, pi] rad");
  check_nonneg(opt.touch_tol_m, "touch_tol_m");
  check_nonneg(opt.duplicate_tol_m, "duplicate_tol_m");
  check_nonneg(opt.corner_margin_m, "corner_margin_m");
  if (opt.curvature != CurvatureFormula::menger && opt.curvature != CurvatureFormula::bench_mr_equal_arms)
    option_error("metrics.curvature", "menger or bench_mr_equal_arms", "an invalid value");
  if (opt.outside != OutsideMap::ignored && opt.outside != OutsideMap::blocked)
    option_error("metrics.outside", "ignored or blocked", "an invalid value");
}

double effective_sample_step(const GridMap& map, const MetricOptions& opt) {
  return opt.sample_step_m > 0.0 ? opt.sample_step_m : map.resolution() / 10.0;
}

double min_clearance(const GridMap& map, const DistanceField& field, std::span<const Vec2> path,
                     const MetricOptions& opt) {
  validate_metric_options(opt);
  check_map_field(map, field, "min_clearance");
  validate_path(path, "min_clearance");
  if (path.empty()) return kInf;
  // NB: on the de-duplicated path, exactly like measure_path().
  const std::vector<Vec2> q = remove_consecutive_duplicates(path, opt.duplicate_tol_m);
  const ClearanceQuery query(map, field, opt.outside);
  if (q.size() == 1) return query.point(q[0]) - opt.robot_radius_m;
  double best = kInf;
  for (std::size_t i = 0; i + 1 < q.size(); ++i)
    best = std::min(best, query.segment(q[i], q[i + 1], best));
  return best - opt.robot_radius_m;
}

double min_clearance_vertices(const GridMap& map, const DistanceField& field,
                              std::span<const Vec2> path, const MetricOptions& opt) {
  validate_metric_options(opt);
  check_map_field(map, field, "min_clearance_vertices");
  validate_path(path, "min_clearance_vertices");
  const ClearanceQuery query(map, field, opt.outside);
  double best = kInf;
  for (const Vec2 p : path) best = std::min(best, query.point(p, best));
  return best - opt.robot_radius_m;
}

CollisionStats collision_stats(const GridMap& map, const DistanceField& field,
                               std::span<const Vec2> path, const MetricOptions& opt) {
  validate_metric_options(opt);
  check_map_field(map, field, "collision_stats");
  validate_path(path, "collision_stats");
  return compute_collisions(map, field, path, opt).stats;
}

double collision_rate(const GridMap& map, const DistanceField& field, std::span<const Vec2> path,
                      const MetricOptions& opt) {
  return collision_stats(map, field, path, opt).collision_rate;
}

double segment_collision_rate(const GridMap& map, const DistanceField& field,
                              std::span<const Vec2> path, const MetricOptions& opt) {
  return collision_stats(map, field, path, opt).segment_collision_rate;
}

PathMetrics measure_path(const GridMap& map, const DistanceField& field, std::span<const Vec2> path,
                         const MetricOptions& opt) {
  validate_metric_options(opt);
  check_map_field(map, field, "measure_path");
  validate_path(path, "measure_path");
  PathMetrics m;
  m.vertices = path.size();
  m.robot_radius_m = opt.robot_radius_m;
  // 1. Geometry.
  const std::vector<Vec2> q = remove_consecutive_duplicates(path, opt.duplicate_tol_m);
  m.length_m = detail::polyline_length(path);
  m.turning_points = count_turns(q, opt.min_turn_rad, opt.corner_rad, opt.turn_threshold_rad, 0.0);
  m.max_curvature = max_curvature(q, opt.curvature, opt.duplicate_tol_m);
  m.smoothness = ompl_smoothness(q);
  m.max_tangent_jump_rad = max_tangent_jump(q, 0.0);
  // 2. Clearance and collisions.
  const CollisionResult c = compute_collisions(map, field, path, opt);
  m.collisions = c.stats;
  m.min_clearance_m = c.min_segment_distance - opt.robot_radius_m;
  m.min_clearance_vertices_m = min_clearance_vertices(map, field, path, opt);
  m.mean_clearance_m = path.empty() ? std::numeric_limits<double>::infinity() : mean_clearance(map, field, path, opt);
  m.collision_rate = c.stats.collision_rate;
  m.segment_collision_rate = c.stats.segment_collision_rate;
  m.corner_touches = c.stats.corner_touches;
  m.obstacle_cells_touched = c.stats.obstacle_cells_touched;
  m.collision_free = c.collision_free;
  return m;
}

double mean_clearance(const GridMap& map, const DistanceField& field, std::span<const Vec2> path,
                      const MetricOptions& opt) {
  validate_metric_options(opt);
  check_map_field(map, field, "mean_clearance");
  validate_path(path, "mean_clearance");
  if (path.empty()) return std::numeric_limits<double>::quiet_NaN();
  const ClearanceQuery q(map, field, opt.outside);
  const double length = detail::polyline_length(path);
  // NB: half a cell, not effective_sample_step() (a tenth): the clearance is
  // 1-Lipschitz, so the trapezoid rule errs by far less than a cell either way, and
  // each exact query costs O(clearance / res) cells.
  const double step = std::max(effective_sample_step(map, opt), 0.5 * map.resolution());
  detail::check_sample_step(step, length, "mean_clearance");
  if (!(length > 0.0)) return q.point(path.front()) - opt.robot_radius_m;
  // Trapezoid rule over consecutive samples (s_k, c_k).
  double sum = 0.0, prev_s = 0.0, prev_c = 0.0;
  bool first = true;
  detail::for_each_arclength_sample(path, step, length, [&](Vec2 p, double s) {
    const double c = q.point(p);
    if (!first) sum += 0.5 * (prev_c + c) * (s - prev_s);
    first = false;
    prev_s = s;
    prev_c = c;
  });
  // NB: minus the radius, like every *_clearance_m (the free space beyond the robot's disc).
  return sum / length - opt.robot_radius_m;
}

double min_footprint_clearance(const GridMap& map, const DistanceField& field, std::span<const Vec2> path,
                               const RectFootprint& fp, const MetricOptions& opt) {
  validate_metric_options(opt);
  check_map_field(map, field, "min_footprint_clearance");
  validate_path(path, "min_footprint_clearance");
  if (!(std::isfinite(fp.length_m) && fp.length_m > 0.0 && std::isfinite(fp.width_m) && fp.width_m > 0.0))
    throw InvalidInput("min_footprint_clearance: footprint length and width must be positive finite metres");
  const double inf = std::numeric_limits<double>::infinity();
  if (path.empty()) return inf;
  const ClearanceQuery q(map, field, opt.outside);
  const double length = detail::polyline_length(path);
  const double step = effective_sample_step(map, opt);
  detail::check_sample_step(step, length, "min_footprint_clearance");
  const double hl = 0.5 * fp.length_m, hw = 0.5 * fp.width_m;
  double best = inf;
  // The direction of the segment a sample lies on (the first one for s = 0).
  std::size_t seg = 0;
  double seg_end = path.size() > 1 ? distance(path[0], path[1]) : 0.0;
  double cum = 0.0;
  Vec2 dir{1.0, 0.0};
  auto set_dir = [&](std::size_t i) {
    const Vec2 d = path[i + 1] - path[i];
    const double n = std::hypot(d.x, d.y);
    if (n > 0.0) dir = d * (1.0 / n);
  };
  if (path.size() > 1) set_dir(0);
  detail::for_each_arclength_sample(path, step, length, [&](Vec2 p, double s) {
    while (seg + 2 < path.size() && s > cum + seg_end) {
      cum += seg_end;
      ++seg;
      seg_end = distance(path[seg], path[seg + 1]);
      set_dir(seg);
    }
    const Vec2 u = dir, v{-dir.y, dir.x};
    const Vec2 c[4] = {p + u * hl + v * hw, p - u * hl + v * hw, p - u * hl - v * hw, p + u * hl - v * hw};
    double d = inf;
    for (int k = 0; k < 4; ++k) d = std::min(d, q.segment(c[k], c[(k + 1) % 4], best));
    if (d > 0.0) {
      // An obstacle square wholly inside the rectangle touches none of its edges:
      // look for obstacle cell centres inside it.
      const double rx = std::abs(u.x) * hl + std::abs(v.x) * hw, ry = std::abs(u.y) * hl + std::abs(v.y) * hw;
      const Cell lo = map.world_to_cell({p.x - rx, p.y - ry}), hi = map.world_to_cell({p.x + rx, p.y + ry});
      for (int y = std::max(lo.y, 0); y <= std::min(hi.y, map.height() - 1) && d > 0.0; ++y)
        for (int x = std::max(lo.x, 0); x <= std::min(hi.x, map.width() - 1); ++x) {
          if (!map.blocked({x, y})) continue;
          const Vec2 w = map.cell_center({x, y}) - p;
          if (std::abs(dot(w, u)) <= hl && std::abs(dot(w, v)) <= hw) {
            d = 0.0;
            break;
          }
        }
    }
    best = std::min(best, d);
  });
  return best;
}

}  // namespace chargenav
