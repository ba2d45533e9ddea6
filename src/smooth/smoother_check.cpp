/// The smoother's curves and continuous checks: clearance bounds of curves and
/// Beziers, the clearance-aware adjustment, the required clearance (smoother_impl.hpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <utility>

#include "chargenav/core/error.hpp"
#include "smoother_impl.hpp"

namespace chargenav::smoother_detail {

double sagitta(double k, double h) noexcept {
  if (!std::isfinite(k) || k * h > std::numbers::pi) return 0.5 * h;
  return k > 0.0 ? (1.0 - std::cos(0.5 * k * h)) / k : 0.0;
}

template <class PointAt>
std::pair<double, double> Smoother::curve_clearance(double length, double kappa_bound, PointAt point_at) const {
  // NB: a curve of curvature <= K over an arc of length h <= pi/K stays within
  // sagitta(K, h) = (1 - cos(K h / 2)) / K <= K h^2 / 8 of its chord, so the
  // check chords' exact clearance minus that bounds the continuous curve's
  // clearance; minus also the sagitta of the *output* chords (arc <= sample_step_m)
  // it bounds the returned polyline's clearance too. The output chords may
  // straddle a join, so their sagitta uses max(K, kappa_max): that covers every
  // join between pieces within the limit (a join next to a piece over the limit
  // is covered by the merged-path check).
  const int m = std::max(1, static_cast<int>(std::ceil(length / opt_.sample_step_m - 1e-9)));
  const double h = length / m;
  const double sag = sagitta(kappa_bound, h) + sagitta(std::max(kappa_bound, kappa_max_), opt_.sample_step_m);
  double best = kInf, worst_u = 0.5;
  Vec2 prev = point_at(0.0);
  for (int i = 1; i <= m; ++i) {
    const double s = (i == m) ? length : h * i;
    const Vec2 q = point_at(s);
    const double c = seg_clear(prev, q) - sag;
    if (c < best) {
      best = c;
      worst_u = (i - 0.5) / m;
    }
    prev = q;
  }
  return {std::max(best, 0.0), worst_u};
}

double Smoother::required_for(double s0, double s1) const {
  // NB: the same rule the tests recompute from the input polyline: `legs` takes
  // every input leg the stretch overlaps with positive length (the leg(s) holding
  // s0 for an empty stretch), `stretch` the exact clearance of the stretch.
  const std::size_t legs = in_clear_.size();
  // The first leg whose end is beyond s0 - 1e-12.
  std::size_t i = static_cast<std::size_t>(std::lower_bound(in_cum_.begin() + 1, in_cum_.end(), s0 - 1e-12) - (in_cum_.begin() + 1));
  i = std::min(i, legs - 1);
  double c = kInf;
  if (opt_.clearance_reference == ClearanceReference::legs) {
    if (s1 > s0) {
      for (std::size_t l = i; l < legs && in_cum_[l] < s1; ++l)
        if (std::min(in_cum_[l + 1], s1) - std::max(in_cum_[l], s0) > 1e-12) c = std::min(c, in_clear_[l]);
    } else {
      for (std::size_t l = i; l < legs && in_cum_[l] <= s0 + 1e-12; ++l)
        if (s0 >= in_cum_[l] - 1e-12 && s0 <= in_cum_[l + 1] + 1e-12) c = std::min(c, in_clear_[l]);
    }
    if (!std::isfinite(c)) c = in_clear_[i];
    return std::min(R_, c);
  }
  // Exact: the stretch's end points, its whole interior legs, its partial end legs.
  auto at = [&](double s) {
    std::size_t l = static_cast<std::size_t>(std::lower_bound(in_cum_.begin() + 1, in_cum_.end(), s) - (in_cum_.begin() + 1));
    l = std::min(l, legs - 1);
    const double len = in_cum_[l + 1] - in_cum_[l];
    return std::pair{l, len > 0.0 ? in_[l] + (in_[l + 1] - in_[l]) * std::clamp((s - in_cum_[l]) / len, 0.0, 1.0) : in_[l]};
  };
  const auto [l0, p0] = at(s0);
  const auto [l1, p1] = at(std::max(s0, s1));
  c = pt_clear(p0);
  if (l0 == l1) return std::min(R_, std::min(c, seg_clear(p0, p1)));
  c = std::min(c, seg_clear(p0, in_[l0 + 1]));
  for (std::size_t l = l0 + 1; l < l1; ++l) c = std::min(c, in_clear_[l]);
  c = std::min(c, seg_clear(in_[l1], p1));
  return std::min(R_, c);
}


std::pair<double, double> Smoother::bezier_clearance(const Bezier& b, double kappa_bound) const {
  // NB: sampled uniformly in t (no arc-length inversion: ~30x cheaper). On
  // [t_j, t_j + dt] a curve deviates from its chord by at most dt^2/8 max|B''|,
  // and max|B''| <= max_i |R_i| over the second hodograph's control points
  // (convex hull), so dt is chosen to make that deviation <= kChordSag. The
  // returned bound also subtracts the sagitta of the output's own chords (arc
  // <= sample_step_m, curvature <= kappa_bound), so it covers the polyline too.
  constexpr double kChordSag = 2.5e-4;
  double m2 = 0.0;
  for (const Vec2& r : b.hodograph2()) m2 = std::max(m2, norm(r));
  const int m = std::clamp(static_cast<int>(std::ceil(std::sqrt(m2 / (8.0 * kChordSag)))), 16, 1 << 20);
  const double dt = 1.0 / m, sag_t = dt * dt / 8.0 * m2;
  const double sag_out = sagitta(std::max(kappa_bound, kappa_max_), opt_.sample_step_m);
  double best = kInf, worst_t = 0.5;
  Vec2 prev = b.start();
  for (int j = 1; j <= m; ++j) {
    const double t = (j == m) ? 1.0 : dt * j;
    const Vec2 q = (j == m) ? b.end() : b.point(t);
    const double c = seg_clear(prev, q);
    if (c < best) {
      best = c;
      worst_t = t - 0.5 * dt;
    }
    prev = q;
  }
  return {std::max(best - sag_t - sag_out, 0.0), worst_t};
}

void Smoother::push_from_obstacles(const std::vector<Vec2>& ctrl, Piece& p) const {
  // Fine grids, beyond the paper: a grid path that wraps around an obstacle at
  // the robot radius leaves no curve of bounded curvature inside its own hull,
  // so the adjustment gets a clearance term and may move the interior control
  // points outward. Its distance is the bilinear interpolation of the
  // cell-centre DistanceField (cheap, smooth, within ~res of the truth), aimed at
  // the requirement plus a margin of one cell; the result is then verified with
  // the exact continuous check like any curve, and kept only if it passes.
  const double need = p.pub.required_clearance_m;
  {
    const double margin = 1.0;
    ClearanceTerm term;
    term.target = need + margin * res_;
    term.weight = std::pow(kappa_max_ / res_, 2.0);
    term.distance = [this](Vec2 q, Vec2* g) { return field_distance(q, g); };
    std::vector<Vec2> adj = ctrl;
    const CurvatureLimitResult r =
        limit_curvature(adj, {.kappa_max = kappa_max_, .max_iterations = std::min(opt_.max_curvature_iterations, kPushIterations)}, &term);
    if (!r.ok) return;
    auto geom = std::make_shared<const CurveGeom>(adj);
    const auto [cl, wt] = bezier_clearance(geom->bez, r.max_curvature);
    if (cl < need - opt_.clearance_tol_m) return;
    // Never longer than the input stretch it replaces (the push may bulge the curve).
    if (geom->table().total_length() > p.pub.input_s_end - p.pub.input_s_begin) return;
    p.geom = std::move(geom);
    p.pub.control = std::move(adj);
    p.pub.max_curvature = r.max_curvature;
    p.pub.curvature_ok = true;
    p.pub.curvature_iterations = r.iterations;
    p.pub.clearance_m = cl;
    p.worst_u = wt;
    p.safe = true;
    return;
  }
}

double Smoother::field_distance(Vec2 q, Vec2* grad) const {
  const int w = map_->width(), h = map_->height();
  const Vec2 o = map_->origin();
  double fx = std::clamp((q.x - o.x) / res_ - 0.5, 0.0, static_cast<double>(w - 1));
  double fy = std::clamp((q.y - o.y) / res_ - 0.5, 0.0, static_cast<double>(h - 1));
  const int x0 = std::min(static_cast<int>(fx), std::max(w - 2, 0)), y0 = std::min(static_cast<int>(fy), std::max(h - 2, 0));
  const int x1 = std::min(x0 + 1, w - 1), y1 = std::min(y0 + 1, h - 1);
  const double ax = fx - x0, ay = fy - y0;
  const double v00 = field_->clearance({x0, y0}), v10 = field_->clearance({x1, y0});
  const double v01 = field_->clearance({x0, y1}), v11 = field_->clearance({x1, y1});
  double d = (v00 * (1 - ax) + v10 * ax) * (1 - ay) + (v01 * (1 - ax) + v11 * ax) * ay;
  Vec2 g{((v10 - v00) * (1 - ay) + (v11 - v01) * ay) / res_, ((v01 - v00) * (1 - ax) + (v11 - v10) * ax) / res_};
  if (!std::isfinite(d)) {  // a map without obstacles
    d = 1e9;
    g = {};
  }
  if (opt_.outside == OutsideMap::blocked) {
    const double ex0 = q.x - o.x, ex1 = o.x + w * res_ - q.x, ey0 = q.y - o.y, ey1 = o.y + h * res_ - q.y;
    const double e = std::min({ex0, ex1, ey0, ey1});
    if (e < d) {
      d = e;
      g = e == ex0 ? Vec2{1, 0} : e == ex1 ? Vec2{-1, 0} : e == ey0 ? Vec2{0, 1} : Vec2{0, -1};
    }
  }
  if (grad) *grad = g;
  return d;
}

Piece Smoother::make_curve(const Chunk& c) {
  Piece p;
  p.pub.kind = PieceKind::bezier;
  p.pub.first_node = c.first;
  p.pub.last_node = c.last;
  p.pub.input_s_begin = s_after(c.first, u_[static_cast<std::size_t>(c.first)]);
  p.pub.input_s_end = s_before(c.last, u_[static_cast<std::size_t>(c.last)]);
  // 1. Control points: the (trimmed) end points and the interior nodes.
  std::vector<Vec2> ctrl{start_of(c.first)};
  p.ctrl_nodes = {c.first};
  for (int k = c.first + 1; k < c.last; ++k) {
    if (mergeable(k)) continue;
    ctrl.push_back(node(k));
    p.ctrl_nodes.push_back(k);
  }
  ctrl.push_back(end_of(c.last));
  p.ctrl_nodes.push_back(c.last);
  // 2. Cached? (the same chunk with the same trims gives the same piece)
  std::vector<CurveCacheEntry>& slot = cache_[{c.first, c.last}];
  for (const CurveCacheEntry& e : slot)
    if (e.input == ctrl) return e.piece;
  p.pub.required_clearance_m = required_for(p.pub.input_s_begin, p.pub.input_s_end);
  auto clearance_of = [&](const CurveGeom& g, double kappa_bound) { return bezier_clearance(g.bez, kappa_bound); };
  // 3. The raw curve's clearance first: an unsafe raw curve is split at once
  //    (adjusting its curvature would be wasted work).
  auto raw = std::make_shared<const CurveGeom>(ctrl);
  const CurvatureMax raw_k = max_abs_curvature(raw->bez, verification_samples(raw->bez.order()));
  const auto [raw_clear, raw_t] = clearance_of(*raw, raw_k.value);
  if (raw_clear < p.pub.required_clearance_m - opt_.clearance_tol_m) {
    p.geom = raw;
    p.pub.control = ctrl;
    p.pub.max_curvature = raw_k.value;
    p.pub.curvature_ok = raw_k.value <= kappa_max_;
    p.pub.clearance_m = raw_clear;
    p.safe = false;
    p.worst_u = raw_t;
  } else {
    // 4. The paper's iterative control-point adjustment, then the clearance again.
    std::vector<Vec2> adj = ctrl;
    const CurvatureLimitResult r =
        limit_curvature(adj, {.kappa_max = kappa_max_, .max_iterations = opt_.max_curvature_iterations});
    p.pub.max_curvature = r.max_curvature;
    p.pub.curvature_ok = r.ok;
    p.pub.curvature_iterations = r.iterations;
    if (adj == ctrl) {
      p.geom = raw;
      p.pub.clearance_m = raw_clear;
      p.worst_u = raw_t;
    } else {
      p.geom = std::make_shared<const CurveGeom>(adj);
      const auto [cl, wt] = clearance_of(*p.geom, r.max_curvature);
      p.pub.clearance_m = cl;
      p.worst_u = wt;
    }
    p.pub.control = std::move(adj);
    p.safe = p.pub.clearance_m >= p.pub.required_clearance_m - opt_.clearance_tol_m;
    if (p.safe && !r.ok) p.worst_u = r.t_at_max;  // split where the curvature peaks
  }
  if ((!p.safe || !p.pub.curvature_ok) && opt_.clearance_push && mode_ == CollinearNodes::simplify &&
      ctrl.size() >= 4)
    push_from_obstacles(ctrl, p);
  p.pub.length_m = p.geom->table().total_length();
  // Fine grids: never longer than the replaced input stretch (the curvature
  // adjustment can lengthen a curve); such a curve is split like a failing one.
  p.too_long = mode_ == CollinearNodes::simplify && p.pub.length_m > p.pub.input_s_end - p.pub.input_s_begin;
  slot.push_back({ctrl, p});
  return p;
}

std::vector<Piece> Smoother::build_pieces(const std::vector<Chunk>& chunks) {
  build_corners(chunks);
  std::vector<Piece> out;
  for (std::size_t j = 0; j < chunks.size(); ++j) {
    const Chunk& c = chunks[j];
    out.push_back(c.curve ? make_curve(c) : make_line(c));
    if (j + 1 < chunks.size() && u_[static_cast<std::size_t>(c.last)] > 0.0) out.push_back(make_fillet(c.last));
  }
  return out;
}

void Smoother::check_piece(Piece& p) const {
  SmoothPiece& q = p.pub;
  if (q.kind == PieceKind::bezier) return;  // checked (and cached) by make_curve
  // 1. The required clearance: min(radius, clearance of the replaced input stretch).
  if (q.kind == PieceKind::fillet) {
    q.required_clearance_m = required_for(q.input_s_begin, q.input_s_end);
    // 2. The arc's continuous clearance.
    const auto [c, wu] = curve_clearance(q.length_m, q.max_curvature, [&](double s) {
      return piece_point(q, q.length_m > 0.0 ? s / q.length_m : 0.0);
    });
    q.clearance_m = c;
    p.worst_u = wu;
  } else {
    // A line is the input's own (trimmed) stretch: it meets its requirement exactly.
    q.clearance_m = seg_clear(q.control[0], q.control[1]);
    q.required_clearance_m = required_for(q.input_s_begin, q.input_s_end);
    p.worst_u = 0.5;
  }
  p.safe = q.clearance_m >= q.required_clearance_m - opt_.clearance_tol_m;
}


}  // namespace chargenav::smoother_detail
