/// The smoother's construction: segmentation into chunks, corners and fillets, lines,
/// the (simplified) polygon, its legs and the order caps (smoother_impl.hpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <utility>

#include "chargenav/core/error.hpp"
#include "smoother_impl.hpp"

namespace chargenav::smoother_detail {

void Smoother::add_chunks(int a, int b, bool straight, std::vector<Chunk>& out) const {
  if (b - a == 1 || collinear(a, b)) {
    out.push_back({a, b, false});
    return;
  }
  if (!straight) {
    out.push_back({a, b, true});
    return;
  }
  // A "straight" segment that is not exactly collinear (StraightTest::end_directions,
  // or small turns within straight_tol): kept as its polygon, one line per
  // collinear run, filleted at each turning node.
  int s = a;
  for (int k = a + 1; k < b; ++k)
    if (turn_at(k) > kNoTurn) {
      out.push_back({s, k, false});
      s = k;
    }
  out.push_back({s, b, false});
}

std::vector<Chunk> Smoother::initial_chunks() const {
  const int n = static_cast<int>(nodes_.size());
  // 1. The paper's segments, 2. cut again around every leg that is closer than the
  //    robot radius (it stays the input's own straight leg).
  std::vector<char> cut(static_cast<std::size_t>(n), 0);
  for (int leg = 0; leg + 1 < n; ++leg)
    if (leg_ref_[static_cast<std::size_t>(leg)] < R_ - opt_.clearance_tol_m) {
      cut[static_cast<std::size_t>(leg)] = 1;
      cut[static_cast<std::size_t>(leg) + 1] = 1;
    }
  SegmentationOptions so{opt_.right_angle_tol_deg, opt_.straight_tol_deg, opt_.straight_test};
  Segmentation seg = segment_path(nodes_, so);
  if (mode_ == CollinearNodes::simplify && seg.segments.size() > 1) {
    // Fine grids: a right-angle point splits only where its fillet fits (tangent
    // length r tan(turn/2) <= half of each neighbouring leg); elsewhere (a short
    // jog of the simplified staircase) it stays a control point of the curve
    // through it, whose curvature the adjustment then limits.
    std::vector<GridPathSegment> merged{seg.segments.front()};
    for (std::size_t j = 1; j < seg.segments.size(); ++j) {
      const int k = seg.segments[j].first;
      const double u = fillet_r_ * std::tan(0.5 * turn_at(k));
      const bool fits = u <= 0.5 * std::min(leg_len_[static_cast<std::size_t>(k) - 1], leg_len_[static_cast<std::size_t>(k)]);
      if (fits) merged.push_back(seg.segments[j]);
      else merged.back().last = seg.segments[j].last;
    }
    seg.segments = std::move(merged);
  }
  std::vector<Chunk> out;
  for (const GridPathSegment& s : seg.segments) {
    int a = s.first;
    for (int k = s.first + 1; k <= s.last; ++k) {
      if (k == s.last || cut[static_cast<std::size_t>(k)]) {
        // A sub-range cut out of a segment is classified again, by the same test.
        add_chunks(a, k, is_straight(nodes_, a, k, so), out);
        a = k;
      }
    }
  }
  return out;
}

void Smoother::build_corners(const std::vector<Chunk>& chunks) {
  const int n = static_cast<int>(nodes_.size());
  u_.assign(static_cast<std::size_t>(n), 0.0);
  turn_.assign(static_cast<std::size_t>(n), 0.0);
  reversal_.assign(static_cast<std::size_t>(n), 0);
  std::vector<double> want(static_cast<std::size_t>(n), 0.0);
  for (std::size_t j = 0; j + 1 < chunks.size(); ++j) {
    const int k = chunks[j].last;
    const double th = turn_at(k);
    turn_[static_cast<std::size_t>(k)] = th;
    if (th <= kNoTurn) continue;
    if (th >= std::numbers::pi - kReversal) {
      reversal_[static_cast<std::size_t>(k)] = 1;
      continue;
    }
    want[static_cast<std::size_t>(k)] = fillet_r_ * std::tan(0.5 * th) * shrink_[static_cast<std::size_t>(k)];
  }
  // Room on each side: a line shares its length with the corner at its other end
  // (which gets at least half); a curve lends half of its end leg.
  auto room = [&](const Chunk& c, bool at_end) {
    if (c.curve) return 0.5 * leg_len_[static_cast<std::size_t>(at_end ? c.last - 1 : c.first)];
    const double len = cum_s_[static_cast<std::size_t>(c.last)] - cum_s_[static_cast<std::size_t>(c.first)];
    const double other = want[static_cast<std::size_t>(at_end ? c.first : c.last)];
    return len - std::min(other, 0.5 * len);
  };
  for (std::size_t j = 0; j + 1 < chunks.size(); ++j) {
    const int k = chunks[j].last;
    const double w = want[static_cast<std::size_t>(k)];
    if (w <= 0.0) continue;
    u_[static_cast<std::size_t>(k)] = std::min({w, room(chunks[j], true), room(chunks[j + 1], false)});
  }
}

Piece Smoother::make_line(const Chunk& c) const {
  Piece p;
  p.pub.kind = PieceKind::line;
  p.pub.first_node = c.first;
  p.pub.last_node = c.last;
  p.pub.control = {start_of(c.first), end_of(c.last)};
  p.pub.input_s_begin = s_after(c.first, u_[static_cast<std::size_t>(c.first)]);
  p.pub.input_s_end = s_before(c.last, u_[static_cast<std::size_t>(c.last)]);
  p.pub.length_m = distance(p.pub.control[0], p.pub.control[1]);
  p.pub.max_curvature = 0.0;
  p.pub.curvature_ok = true;
  return p;
}

Piece Smoother::make_fillet(int k) const {
  Piece p;
  p.pub.kind = PieceKind::fillet;
  p.pub.first_node = p.pub.last_node = k;
  const double u = u_[static_cast<std::size_t>(k)], th = turn_[static_cast<std::size_t>(k)];
  const Vec2 din = dir(k - 1), dout = dir(k);
  const Vec2 tin = node(k) - din * u, tout = node(k) + dout * u;
  p.pub.control = {tin, node(k), tout};
  const double r = u / std::tan(0.5 * th);
  const double side = cross(din, dout) > 0.0 ? 1.0 : -1.0;  // left turn: centre on the left
  p.pub.radius = r;
  p.pub.center = tin + left_normal(din) * (side * r);
  const Vec2 rel = tin - p.pub.center;
  p.pub.start_angle = std::atan2(rel.y, rel.x);
  p.pub.sweep = side * th;
  p.pub.length_m = r * th;
  p.pub.max_curvature = r > 0.0 ? 1.0 / r : kInf;
  p.pub.curvature_ok = p.pub.max_curvature <= kappa_max_ * (1.0 + 1e-9);
  p.pub.input_s_begin = s_before(k, u);
  p.pub.input_s_end = s_after(k, u);
  return p;
}


void Smoother::build_polygon(bool simplify) {
  const int n = static_cast<int>(in_.size());
  std::vector<int> keep;
  auto unsafe = [&](int leg) { return in_clear_[static_cast<std::size_t>(leg)] < R_ - opt_.clearance_tol_m; };
  if (!simplify) {
    keep.resize(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) keep[static_cast<std::size_t>(i)] = i;
  } else {
    // 1. The vertices: the ends, every turning node, and both ends of every
    //    unsafe input leg (it must stay a polygon leg of its own, see initial_chunks).
    //    Runs longer than simplify_max_leg_m keep a node every <= that length (the
    //    paper's collinear control points, which pull a curve toward the run).
    const double max_leg = opt_.simplify_max_leg_m > 0.0 ? opt_.simplify_max_leg_m : kInf;
    std::vector<int> v{0};
    for (int k = 1; k < n; ++k) {
      const bool vertex = k + 1 == n || unsafe(k - 1) || unsafe(k) ||
                          turn_angle(in_[static_cast<std::size_t>(k) - 1], in_[static_cast<std::size_t>(k)],
                                     in_[static_cast<std::size_t>(k) + 1]) > kNoTurn;
      if (!vertex) continue;
      const double run = in_cum_[static_cast<std::size_t>(k)] - in_cum_[static_cast<std::size_t>(v.back())];
      if (run > max_leg) {
        const int pieces = static_cast<int>(std::ceil(run / max_leg));
        const double s0 = in_cum_[static_cast<std::size_t>(v.back())];
        for (int j = v.back() + 1, q = 1; j < k && q < pieces; ++j)
          if (in_cum_[static_cast<std::size_t>(j) + 1] - s0 > run * q / pieces) {
            v.push_back(j);
            ++q;
          }
      }
      v.push_back(k);
    }
    // 2. Near-collinear runs: greedy chords from each kept vertex, as far as every
    //    skipped vertex stays within tol of the chord (at most simplify_max_span
    //    vertices), then backed off until the chord keeps the radius.
    // NB: a chord only covers safe input legs (>= R), and it must keep >= R
    // itself, so every sub-stretch of it meets min(R, reference) of the input.
    const double tol = opt_.simplify_tolerance_cells * res_;
    const auto vpt = [&](std::size_t j) { return in_[static_cast<std::size_t>(v[j])]; };
    const auto leg_unsafe = [&](std::size_t j) {  // polygon leg v[j] -> v[j+1]: one collinear run
      for (int l = v[j]; l < v[j + 1]; ++l)
        if (unsafe(l)) return true;
      return false;
    };
    keep.push_back(v[0]);
    std::size_t a = 0;
    while (a + 1 < v.size()) {
      std::size_t best = a + 1;
      if (tol > 0.0 && !leg_unsafe(a)) {
        std::size_t far = a + 1;
        for (std::size_t b = a + 2; b < v.size() && b - a <= static_cast<std::size_t>(opt_.simplify_max_span); ++b) {
          if (leg_unsafe(b - 1) || distance(vpt(a), vpt(b)) > max_leg) break;
          bool within = true;
          for (std::size_t j = a + 1; j < b && within; ++j) within = point_segment_distance(vpt(j), vpt(a), vpt(b)) <= tol;
          if (!within) break;
          far = b;
        }
        for (std::size_t b = far; b > a + 1; --b)
          if (seg_clear(vpt(a), vpt(b)) >= R_) {
            best = b;
            break;
          }
      }
      keep.push_back(v[best]);
      a = best;
    }
  }
  const std::size_t m = keep.size();
  nodes_.resize(m);
  node_in_ = keep;
  node_s_.resize(m);
  leg_ref_.assign(m - 1, kInf);
  for (std::size_t j = 0; j < m; ++j) {
    nodes_[j] = in_[static_cast<std::size_t>(keep[j])];
    node_s_[j] = in_cum_[static_cast<std::size_t>(keep[j])];
    if (j + 1 < m)
      for (int l = keep[j]; l < keep[j + 1]; ++l) leg_ref_[j] = std::min(leg_ref_[j], in_clear_[static_cast<std::size_t>(l)]);
  }
  compute_legs();
}

void Smoother::compute_legs(bool ratios) {
  const std::size_t m = nodes_.size();
  dirs_.resize(m - 1);
  leg_ratio_.resize(m - 1);
  leg_len_.resize(m - 1);
  leg_clear_.resize(m - 1);
  cum_s_.assign(m, 0.0);
  for (std::size_t i = 0; i + 1 < m; ++i) {
    const Vec2 d = nodes_[i + 1] - nodes_[i];
    leg_len_[i] = norm(d);
    dirs_[i] = d / leg_len_[i];
    // A polygon leg that is one input leg has its clearance already.
    const bool same = node_in_[i] >= 0 && node_in_[i + 1] == node_in_[i] + 1;
    leg_clear_[i] = same ? in_clear_[static_cast<std::size_t>(node_in_[i])] : seg_clear(nodes_[i], nodes_[i + 1]);
    cum_s_[i + 1] = cum_s_[i] + leg_len_[i];
    if (!ratios) continue;
    // One input leg: the ratio is 1 exactly (then s_after/s_before shift by u).
    leg_ratio_[i] = same ? 1.0 : (node_s_[i + 1] - node_s_[i]) / leg_len_[i];
  }
}

void Smoother::cap_orders(std::vector<Chunk>& chunks) {
  if (cap_ < 2) return;
  // 1. Split requests: (polygon leg, distance from its first node) per split point.
  struct Split {
    int leg;
    double x;
  };
  std::vector<Split> splits;
  std::vector<std::vector<std::size_t>> chunk_splits(chunks.size());  // indices into splits
  for (std::size_t ci = 0; ci < chunks.size(); ++ci) {
    const Chunk& c = chunks[ci];
    if (!c.curve) continue;
    std::vector<int> ctrl{c.first};
    for (int k = c.first + 1; k < c.last; ++k)
      if (!mergeable(k)) ctrl.push_back(k);
    ctrl.push_back(c.last);
    const int order = static_cast<int>(ctrl.size()) - 1;
    if (order <= cap_) continue;
    // NB: parts = ceil(N / (cap - 1)) and split control legs l_j = floor(j N / parts)
    // give every part at most cap control legs (the split legs count half on each side).
    const int parts = (order + cap_ - 2) / (cap_ - 1);
    for (int j = 1; j < parts; ++j) {
      const int l = static_cast<int>((static_cast<long long>(j) * order) / parts);
      const int a = ctrl[static_cast<std::size_t>(l)], b = ctrl[static_cast<std::size_t>(l) + 1];
      // The control leg's midpoint, on the polygon leg that holds it (merge: the
      // control leg may span several collinear polygon legs).
      const double half = 0.5 * (cum_s_[static_cast<std::size_t>(b)] - cum_s_[static_cast<std::size_t>(a)]);
      int leg = a;
      while (leg + 1 < b && cum_s_[static_cast<std::size_t>(leg) + 1] - cum_s_[static_cast<std::size_t>(a)] < half) ++leg;
      chunk_splits[ci].push_back(splits.size());
      splits.push_back({leg, half - (cum_s_[static_cast<std::size_t>(leg)] - cum_s_[static_cast<std::size_t>(a)])});
    }
  }
  if (splits.empty()) return;
  // 2. The new polygon (splits are in leg order: chunks are, and so is each chunk's list).
  const std::size_t m = nodes_.size();
  std::vector<Vec2> nn;
  std::vector<int> nin;
  std::vector<double> ns, nref, nratio;
  std::vector<int> new_index(m);
  std::vector<int> split_node(splits.size());
  std::size_t si = 0;
  for (std::size_t i = 0; i < m; ++i) {
    new_index[i] = static_cast<int>(nn.size());
    nn.push_back(nodes_[i]);
    nin.push_back(node_in_[i]);
    ns.push_back(node_s_[i]);
    if (i + 1 == m) break;
    nref.push_back(leg_ref_[i]);
    nratio.push_back(leg_ratio_[i]);
    for (; si < splits.size() && splits[si].leg == static_cast<int>(i); ++si) {
      const double x = std::clamp(splits[si].x, 0.0, leg_len_[i]);
      split_node[si] = static_cast<int>(nn.size());
      // NB: the exact midpoint of a control leg when it is one polygon leg (so the
      // turn there is 0 up to rounding, far below kNoTurn).
      nn.push_back(x == 0.5 * leg_len_[i] ? (nodes_[i] + nodes_[i + 1]) * 0.5 : nodes_[i] + dirs_[i] * x);
      nin.push_back(-1);
      ns.push_back(s_after(static_cast<int>(i), x));
      nref.push_back(leg_ref_[i]);  // both halves replace (part of) the same input legs
      nratio.push_back(leg_ratio_[i]);
    }
  }
  // 3. The chunks in the new numbering; capped curves cut at their split points.
  std::vector<Chunk> out;
  for (std::size_t ci = 0; ci < chunks.size(); ++ci) {
    const Chunk& c = chunks[ci];
    int a = new_index[static_cast<std::size_t>(c.first)];
    for (std::size_t k : chunk_splits[ci]) {
      out.push_back({a, split_node[k], true});
      a = split_node[k];
    }
    out.push_back({a, new_index[static_cast<std::size_t>(c.last)], c.curve});
  }
  nodes_ = std::move(nn);
  node_in_ = std::move(nin);
  node_s_ = std::move(ns);
  leg_ref_ = std::move(nref);
  leg_ratio_ = std::move(nratio);
  compute_legs(false);
  // A part whose nodes are collinear is a line (add_chunks decides as for any chunk).
  chunks.clear();
  for (const Chunk& c : out) {
    if (c.curve) add_chunks(c.first, c.last, false, chunks);
    else chunks.push_back(c);
  }
}



}  // namespace chargenav::smoother_detail
