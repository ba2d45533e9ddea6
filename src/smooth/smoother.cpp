#include "chargenav/smooth/smoother.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <sstream>
#include <utility>

#include "chargenav/core/error.hpp"
#include "chargenav/smooth/curvature_limit.hpp"

namespace chargenav {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// Turns below this (rad) are "no turn": the legs are collinear and the join is
/// G1 without a fillet (a Bezier's end tangent is along its last control leg).
constexpr double kNoTurn = 1e-9;
/// Turns above pi - this are reversals: no fillet exists.
constexpr double kReversal = 1e-9;
/// The smallest fillet shrink factor tried before giving up on a corner.
constexpr double kMinShrink = 1.0 / 1024.0;
/// Iterations of the clearance-aware adjustment (push_from_obstacles) per curve.
constexpr int kPushIterations = 60;
/// Each repair round multiplies a failing fillet's tangent length by this.
constexpr double kShrinkStep = 0.8;

struct Chunk {
  int first = 0;
  int last = 0;
  bool curve = false;
};

/// The Bezier of a curve piece with its arc-length table (the table points into
/// the curve, so the pair lives on the heap and never moves).
struct CurveGeom {
  explicit CurveGeom(std::vector<Vec2> ctrl) : bez(std::move(ctrl)) {}
  /// The arc-length table, built on first use (only pieces that are kept need it).
  const ArcLengthTable& table() const {
    if (!table_) table_ = std::make_unique<ArcLengthTable>(bez);
    return *table_;
  }
  Bezier bez;

 private:
  mutable std::unique_ptr<ArcLengthTable> table_;
};

struct Piece {
  SmoothPiece pub;
  std::shared_ptr<const CurveGeom> geom;  // bezier only (shared with the adjustment cache)
  std::vector<int> ctrl_nodes;            // bezier: the input node of every control point
  bool safe = true;
  bool too_long = false;  // fine grids: a curve longer than the input stretch it replaces (split like a failure)
  double worst_u = 0.5;  // where to split (bezier: t of the worst clearance, else of the curvature peak)
};

/// A finished curve piece, cached so unchanged curves are not adjusted again.
struct CurveCacheEntry {
  std::vector<Vec2> input;
  Piece piece;
};

Vec2 left_normal(Vec2 d) noexcept { return {-d.y, d.x}; }

/// Distance from p to the segment [a, b].
double point_segment_distance(Vec2 p, Vec2 a, Vec2 b) noexcept {
  const Vec2 d = b - a;
  const double l2 = dot(d, d);
  const double t = l2 > 0.0 ? std::clamp(dot(p - a, d) / l2, 0.0, 1.0) : 0.0;
  return distance(p, a + d * t);
}

class Smoother {
 public:
  Smoother(const GridMap& map, const DistanceField& field, const SmoothOptions& opt)
      : cq_(map, field, opt.outside), opt_(opt), map_(&map), field_(&field) {
    R_ = opt.robot_radius_m;
    res_ = map.resolution();
    fine_ = res_ < opt.fine_grid_resolution_m;
    const double turn = fine_ && opt.fine_grid_min_turning_radius_m > 0.0 ? opt.fine_grid_min_turning_radius_m
                                                                          : opt.min_turning_radius_m;
    kappa_max_ = 1.0 / turn;
    fillet_r_ = opt.fillet_radius_m > 0.0 ? std::max(opt.fillet_radius_m, turn) : turn;
    mode_ = opt.collinear_nodes;
    if (mode_ == CollinearNodes::automatic) mode_ = fine_ ? CollinearNodes::simplify : CollinearNodes::keep;
    cap_ = (opt.max_order >= 2 && (fine_ || opt.cap_order_on_coarse_grids)) ? opt.max_order : 0;
    cap_m_ = R_ + std::max(2.0 * res_, opt.sample_step_m);
  }

  SmoothResult run(std::span<const Vec2> grid_path);

 private:
  // --- input ---
  Vec2 node(int i) const { return nodes_[static_cast<std::size_t>(i)]; }
  Vec2 dir(int leg) const { return dirs_[static_cast<std::size_t>(leg)]; }
  double turn_at(int k) const { return turn_angle(node(k - 1), node(k), node(k + 1)); }
  bool collinear(int a, int b) const {
    for (int k = a + 1; k < b; ++k)
      if (turn_at(k) > kNoTurn) return false;
    return true;
  }
  void add_chunks(int a, int b, bool straight, std::vector<Chunk>& out) const;
  std::vector<Chunk> initial_chunks() const;
  /// The polygon: every input node, or the simplified vertices (CollinearNodes::simplify).
  void build_polygon(bool simplify);
  /// Polygon legs: directions, lengths, exact clearances, cumulative length.
  /// `ratios`: also the input-per-polygon arc-length ratios (else kept: split points).
  void compute_legs(bool ratios = true);
  /// The order cap: splits curve chunks with more than cap_ control legs at leg midpoints.
  void cap_orders(std::vector<Chunk>& chunks);
  /// Input arc length of the point u (m) after node a on leg a / before node b on leg b-1.
  /// NB: on a polygon leg that is one input leg (or part of one) the map is the
  /// identity shift s + u, so unsimplified paths get exactly the old stretches.
  double s_after(int a, double u) const {
    const std::size_t i = static_cast<std::size_t>(a);
    if (u <= 0.0) return node_s_[i];
    return leg_ratio_[i] == 1.0 ? node_s_[i] + u : node_s_[i] + u * leg_ratio_[i];
  }
  double s_before(int b, double u) const {
    const std::size_t i = static_cast<std::size_t>(b);
    if (u <= 0.0) return node_s_[i];
    return leg_ratio_[i - 1] == 1.0 ? node_s_[i] - u : node_s_[i] - u * leg_ratio_[i - 1];
  }
  /// min(R, reference clearance of the input stretch [s0, s1]) (ClearanceReference).
  double required_for(double s0, double s1) const;
  bool mergeable(int k) const { return mode_ == CollinearNodes::merge && turn_at(k) <= kNoTurn; }

  // --- construction ---
  void build_corners(const std::vector<Chunk>& chunks);
  std::vector<Piece> build_pieces(const std::vector<Chunk>& chunks);
  Piece make_line(const Chunk& c) const;
  Piece make_curve(const Chunk& c);
  Piece make_fillet(int k) const;
  /// Fine grids: the adjustment with a clearance term (may move the curve outward).
  void push_from_obstacles(const std::vector<Vec2>& ctrl, Piece& p) const;
  /// Bilinear interpolation of the DistanceField (and the map edge when blocked), with its gradient.
  double field_distance(Vec2 q, Vec2* grad) const;
  Vec2 start_of(int a) const { return u_[static_cast<std::size_t>(a)] > 0.0 ? node(a) + dir(a) * u_[static_cast<std::size_t>(a)] : node(a); }
  Vec2 end_of(int b) const { return u_[static_cast<std::size_t>(b)] > 0.0 ? node(b) - dir(b - 1) * u_[static_cast<std::size_t>(b)] : node(b); }

  // --- checks ---
  /// NB: every clearance is capped at cap_m_ = robot_radius_m + max(2 cells,
  /// sample_step_m): only comparisons with requirements <= robot_radius_m are ever
  /// made, the continuous checks subtract at most sample_step_m / 2 + 0.25 mm of
  /// sagitta (so a capped value still passes), and the cap bounds the work of each
  /// query in open space (ClearanceQuery looks no further).
  double seg_clear(Vec2 a, Vec2 b) const { return cq_.segment(a, b, cap_m_); }
  double pt_clear(Vec2 a) const { return cq_.point(a, cap_m_); }
  /// Continuous clearance lower bound of a curve sampled at uniform arc length.
  template <class PointAt>
  std::pair<double, double> curve_clearance(double length, double kappa_bound, PointAt point_at) const;
  void check_piece(Piece& p) const;
  /// Continuous clearance lower bound of a Bezier (and of the output chords on it), and the t of its worst spot.
  std::pair<double, double> bezier_clearance(const Bezier& b, double kappa_bound) const;
  ClearanceQuery cq_;
  SmoothOptions opt_;
  const GridMap* map_;
  const DistanceField* field_;
  double kappa_max_ = 2.0, fillet_r_ = 0.5, R_ = 0.3, res_ = 1.0;
  bool fine_ = false;
  CollinearNodes mode_ = CollinearNodes::keep;
  int cap_ = 0;  // order cap in force (0 = none)
  double cap_m_ = kInf;  // clearance cap (see seg_clear)

  // The de-duplicated input: nodes, cumulative arc length, exact leg clearances.
  std::vector<Vec2> in_;
  std::vector<double> in_cum_, in_clear_;
  // The polygon (what every node index below refers to): nodes, their input node
  // (-1 for a split point), their input arc length; per leg: direction, length,
  // exact clearance, reference (min clearance of the input legs it replaces).
  std::vector<Vec2> nodes_;
  std::vector<int> node_in_;
  std::vector<double> node_s_;
  std::vector<Vec2> dirs_;
  std::vector<double> leg_len_, leg_clear_, leg_ref_, cum_s_;
  std::vector<double> leg_ratio_;  // input arc length per polygon arc length (1 exactly on input legs)
  std::vector<double> shrink_;   // per node: fillet tangent-length factor (repairs)
  std::vector<double> u_;        // per node: fillet tangent length (0 = no fillet)
  std::vector<double> turn_;     // per node: turn angle at a chunk boundary
  std::vector<char> reversal_;   // per node: a reversal (cusp) at a boundary
  std::map<std::pair<int, int>, std::vector<CurveCacheEntry>> cache_;  // by chunk (first, last)
};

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

/// Largest distance between a curve of curvature <= k and its chord over an arc of
/// length h: (1 - cos(k h / 2)) / k (h / 2 when k h > pi or k is not finite).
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

/// The control index with the largest Bernstein weight at t, kept interior.
int dominant_index(int n, double t) {
  return std::clamp(static_cast<int>(std::floor((n + 1) * t)), 1, n - 1);
}

SmoothResult Smoother::run(std::span<const Vec2> grid_path) {
  const auto t0 = std::chrono::steady_clock::now();
  SmoothResult res;
  res.kappa_max = kappa_max_;
  auto finish = [&]() -> SmoothResult {
    res.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return std::move(res);
  };
  auto fallback = [&](std::string why) -> SmoothResult {
    res.status = SmoothStatus::fallback_input;
    res.message = "fallback_input: " + why + "; returning the input path unchanged";
    res.path.assign(grid_path.begin(), grid_path.end());
    res.pieces.clear();
    res.length_m = res.input_length_m;
    res.min_clearance_m = res.input_min_clearance_m;
    res.max_curvature = 0.0;
    res.max_tangent_jump_rad = 0.0;
    for (std::size_t i = 1; i + 1 < res.path.size(); ++i)
      res.max_tangent_jump_rad = std::max(res.max_tangent_jump_rad, turn_angle(res.path[i - 1], res.path[i], res.path[i + 1]));
    return finish();
  };

  // 1. Input: de-duplicated nodes, legs, their exact clearance.
  in_ = dedup_path(grid_path);
  const int n_in = static_cast<int>(in_.size());
  if (n_in < 2) {
    res.status = SmoothStatus::trivial;
    res.path = in_;
    res.min_clearance_m = pt_clear(in_.front());
    res.input_min_clearance_m = res.min_clearance_m;
    return finish();
  }
  in_clear_.resize(static_cast<std::size_t>(n_in) - 1);
  in_cum_.assign(static_cast<std::size_t>(n_in), 0.0);
  res.input_min_clearance_m = kInf;
  for (std::size_t i = 0; i + 1 < in_.size(); ++i) {
    in_clear_[i] = seg_clear(in_[i], in_[i + 1]);
    in_cum_[i + 1] = in_cum_[i] + distance(in_[i], in_[i + 1]);
    res.input_min_clearance_m = std::min(res.input_min_clearance_m, in_clear_[i]);
  }
  res.input_length_m = in_cum_.back();
  res.fine_grid = fine_;
  // 1b. The polygon (fine grids: the simplified vertex path).
  res.simplified = mode_ == CollinearNodes::simplify;
  build_polygon(res.simplified);

  // 2. Build, verify, repair (bounded rounds).
  std::vector<Chunk> chunks = initial_chunks();
  cap_orders(chunks);
  const int n = static_cast<int>(nodes_.size());
  res.segmentation = segment_path(nodes_, {opt_.right_angle_tol_deg, opt_.straight_tol_deg, opt_.straight_test});
  res.polygon = nodes_;
  res.polygon_input_node = node_in_;
  shrink_.assign(static_cast<std::size_t>(n), 1.0);
  std::vector<Piece> pieces;
  bool last_resort = false;
  for (int round = 0;; ++round) {
    res.repair_rounds = round;
    pieces = build_pieces(chunks);
    bool all_good = true;
    for (Piece& p : pieces) {
      check_piece(p);
      const bool curv_fail = p.pub.kind == PieceKind::bezier && !p.pub.curvature_ok && opt_.split_on_curvature_failure;
      if (!p.safe || curv_fail || p.too_long) all_good = false;
    }
    if (all_good) break;
    if (last_resort) {
      // Curvature failures of curves that could not be split are acceptable
      // (reported); unsafe pieces are not.
      bool unsafe = false;
      for (const Piece& p : pieces) unsafe = unsafe || !p.safe;
      if (!unsafe) break;
      for (const Piece& p : pieces)
        if (!p.safe) {
          std::ostringstream os;
          os << "piece " << to_string(p.pub.kind) << " over nodes " << p.pub.first_node << ".." << p.pub.last_node
             << " keeps only " << p.pub.clearance_m << " m of the required " << p.pub.required_clearance_m
             << " m after " << round << " repair rounds";
          return fallback(os.str());
        }
    }
    // 3. Repairs: split failing curves at their worst node, shrink failing fillets by kShrinkStep.
    const bool out_of_rounds = round >= opt_.max_repair_iterations;
    std::vector<Chunk> next;
    std::size_t pi = 0;
    bool changed = false;
    for (const Chunk& c : chunks) {
      // Find this chunk's piece (pieces are in chunk order, fillets between).
      while (pi < pieces.size() && !(pieces[pi].pub.kind != PieceKind::fillet && pieces[pi].pub.first_node == c.first)) ++pi;
      const Piece& p = pieces[pi];
      const bool fail = !p.safe || p.too_long || (c.curve && !p.pub.curvature_ok && opt_.split_on_curvature_failure);
      if (!c.curve || !fail) {
        next.push_back(c);
        continue;
      }
      changed = true;
      if (out_of_rounds) {
        add_chunks(c.first, c.last, true, next);  // last resort: the filleted polygon
        continue;
      }
      const int nn = static_cast<int>(p.ctrl_nodes.size()) - 1;
      int di = dominant_index(nn, p.worst_u);
      if (mode_ == CollinearNodes::simplify) {
        // Fine grids: the simplified polygon's legs are short, so among the
        // dominant node and its two neighbours on each side, split where the
        // fillet fits best (room / needed tangent length; a node without a turn
        // needs no fillet at all); ties go to the dominant node.
        double best = -1.0;
        int pick = di;
        for (int i = std::max(1, di - 2); i <= std::min(nn - 1, di + 2); ++i) {
          const int k = p.ctrl_nodes[static_cast<std::size_t>(i)];
          const double th = turn_at(k);
          const double need = th <= kNoTurn ? 0.0 : fillet_r_ * std::tan(0.5 * th);
          const double room = 0.5 * std::min(leg_len_[static_cast<std::size_t>(k) - 1], leg_len_[static_cast<std::size_t>(k)]);
          const double score = need > 0.0 ? room / need : kInf;
          if (score > best || (score == best && std::abs(i - di) < std::abs(pick - di))) {
            best = score;
            pick = i;
          }
        }
        di = pick;
      }
      const int k = p.ctrl_nodes[static_cast<std::size_t>(di)];
      add_chunks(c.first, k, is_straight(nodes_, c.first, k, {opt_.right_angle_tol_deg, opt_.straight_tol_deg, opt_.straight_test}), next);
      add_chunks(k, c.last, is_straight(nodes_, k, c.last, {opt_.right_angle_tol_deg, opt_.straight_tol_deg, opt_.straight_test}), next);
    }
    for (const Piece& p : pieces)
      if (p.pub.kind == PieceKind::fillet && !p.safe) {
        double& s = shrink_[static_cast<std::size_t>(p.pub.first_node)];
        if (s > kMinShrink) {
          s *= kShrinkStep;
          changed = true;
        }
      }
    for (const Piece& p : pieces)
      if (p.pub.kind == PieceKind::line && !p.safe) {
        std::ostringstream os;
        os << "the input leg stretch of nodes " << p.pub.first_node << ".." << p.pub.last_node
           << " failed its own clearance check (" << p.pub.clearance_m << " < " << p.pub.required_clearance_m << ")";
        return fallback(os.str());
      }
    chunks = std::move(next);
    if (out_of_rounds || !changed) last_resort = true;
  }

  // 4. Merge: sample the pieces uniformly in arc length over the whole path.
  std::vector<double> piece_s{0.0};
  for (const Piece& p : pieces) piece_s.push_back(piece_s.back() + p.pub.length_m);
  const double total = piece_s.back();
  const int m = std::max(1, static_cast<int>(std::ceil(total / opt_.sample_step_m - 1e-9)));
  res.sample_spacing_m = total / m;
  std::vector<Vec2> tangents;
  std::vector<int> owner;
  res.path.reserve(static_cast<std::size_t>(m) + 1);
  std::size_t cur = 0;
  for (int i = 0; i <= m; ++i) {
    const double s = (i == m) ? total : res.sample_spacing_m * i;
    // NB: zero-length pieces (a line fully used by its fillets) own no sample:
    // their tangent is undefined.
    while (cur + 1 < pieces.size() && (s > piece_s[cur + 1] || pieces[cur].pub.length_m <= 0.0)) ++cur;
    const SmoothPiece& q = pieces[cur].pub;
    const double ls = std::clamp(s - piece_s[cur], 0.0, q.length_m);
    const double u = q.length_m > 0.0 ? ls / q.length_m : 0.0;
    if (q.kind == PieceKind::bezier) {
      const CurveGeom& g = *pieces[cur].geom;
      const double t = g.table().parameter_at(ls);
      res.path.push_back(g.bez.point(t));
      tangents.push_back(g.bez.tangent(t));
    } else {
      res.path.push_back(piece_point(q, u));
      tangents.push_back(piece_tangent(q, u));
    }
    owner.push_back(static_cast<int>(cur));
  }
  res.path.front() = in_.front();
  res.path.back() = in_.back();

  // 5. Verify the merged path: clearance at every sample against its piece's
  //    requirement, the curvature of every piece, the tangent continuity.
  // NB: a chord's clearance bounds its end points' from below, so a sample's own
  //    point query is only needed when neither of its chords already meets its
  //    piece's requirement (half the queries of the old point-and-chord check).
  res.min_clearance_m = kInf;
  const std::size_t ns = res.path.size();
  std::vector<double> chord(ns, kInf);  // chord[i]: clearance of [path[i-1], path[i]]
  for (std::size_t i = 1; i < ns; ++i) {
    const double c = seg_clear(res.path[i - 1], res.path[i]);
    chord[i] = c;
    res.min_clearance_m = std::min(res.min_clearance_m, c);
    const double need = std::min(pieces[static_cast<std::size_t>(owner[i])].pub.required_clearance_m,
                                 pieces[static_cast<std::size_t>(owner[i - 1])].pub.required_clearance_m);
    if (c < need - opt_.clearance_tol_m) {
      std::ostringstream os;
      os << "merged-path verification: the chord ending at sample " << i << " keeps " << c << " m < " << need << " m";
      return fallback(os.str());
    }
  }
  for (std::size_t i = 0; i < ns; ++i) {
    const SmoothPiece& q = pieces[static_cast<std::size_t>(owner[i])].pub;
    const double need = q.required_clearance_m - opt_.clearance_tol_m;
    const bool covered = (i > 0 && chord[i] >= need) || (i + 1 < ns && chord[i + 1] >= need);
    if (!covered && pt_clear(res.path[i]) < need) {
      std::ostringstream os;
      os << "merged-path verification: sample " << i << " violates the clearance of its " << to_string(q.kind) << " piece";
      return fallback(os.str());
    }
  }
  if (res.path.size() == 1) res.min_clearance_m = pt_clear(res.path[0]);
  res.max_curvature = 0.0;
  for (const Piece& p : pieces) {
    res.max_curvature = std::max(res.max_curvature, p.pub.max_curvature);
    if (p.pub.kind == PieceKind::bezier) {
      ++res.curve_count;
      res.max_order = std::max(res.max_order, static_cast<int>(p.pub.control.size()) - 1);
    }
  }
  for (std::size_t i = 1; i < tangents.size(); ++i) {
    const double a = std::abs(std::atan2(cross(tangents[i - 1], tangents[i]), dot(tangents[i - 1], tangents[i])));
    res.max_tangent_jump_rad = std::max(res.max_tangent_jump_rad, a);
  }
  res.length_m = total;

  res.status = SmoothStatus::ok;
  for (int k = 0; k < n; ++k)
    if (reversal_[static_cast<std::size_t>(k)]) {
      res.status = SmoothStatus::curvature_limited_failed;
      res.message = "the input reverses at node " + std::to_string(k) + ": no tangent-continuous blend exists there";
      res.max_curvature = kInf;
      break;
    }
  if (res.status == SmoothStatus::ok)
    for (const Piece& p : pieces)
      if (!p.pub.curvature_ok) {
        std::ostringstream os;
        os << "curvature limit not met: " << to_string(p.pub.kind) << " piece over nodes " << p.pub.first_node << ".."
           << p.pub.last_node << " reaches " << p.pub.max_curvature << " 1/m > kappa_max " << kappa_max_;
        if (p.pub.kind == PieceKind::fillet) os << " (its corner leaves room only for radius " << p.pub.radius << " m)";
        res.status = SmoothStatus::curvature_limited_failed;
        res.message = os.str();
        break;
      }
  res.pieces.reserve(pieces.size());
  for (Piece& p : pieces) res.pieces.push_back(std::move(p.pub));
  return finish();
}

}  // namespace

void validate_smooth_options(const SmoothOptions& o) {
  auto bad = [](const std::string& field, const std::string& want, double v) {
    std::ostringstream os;
    os << "SmoothOptions." << field << " must be " << want << ", got " << v;
    throw InvalidInput(os.str());
  };
  auto tol = [&](const char* f, double v) {
    if (!std::isfinite(v) || v < 0.0 || v >= 45.0) bad(f, "in [0, 45) deg", v);
  };
  tol("right_angle_tol_deg", o.right_angle_tol_deg);
  tol("straight_tol_deg", o.straight_tol_deg);
  if (!std::isfinite(o.min_turning_radius_m) || o.min_turning_radius_m <= 0.0)
    bad("min_turning_radius_m", "positive and finite (m)", o.min_turning_radius_m);
  if (!std::isfinite(o.fillet_radius_m) || (o.fillet_radius_m != 0.0 && o.fillet_radius_m < o.min_turning_radius_m))
    bad("fillet_radius_m", "0 or >= min_turning_radius_m (m)", o.fillet_radius_m);
  if (!std::isfinite(o.robot_radius_m) || o.robot_radius_m < 0.0) bad("robot_radius_m", ">= 0 and finite (m)", o.robot_radius_m);
  if (o.max_curvature_iterations < 0) bad("max_curvature_iterations", ">= 0", o.max_curvature_iterations);
  if (o.max_repair_iterations < 0) bad("max_repair_iterations", ">= 0", o.max_repair_iterations);
  if (!std::isfinite(o.sample_step_m) || o.sample_step_m <= 0.0) bad("sample_step_m", "positive and finite (m)", o.sample_step_m);
  if (!std::isfinite(o.clearance_tol_m) || o.clearance_tol_m < 0.0) bad("clearance_tol_m", ">= 0 and finite (m)", o.clearance_tol_m);
  if (!std::isfinite(o.fine_grid_min_turning_radius_m) || o.fine_grid_min_turning_radius_m < 0.0)
    bad("fine_grid_min_turning_radius_m", "0 or a positive finite radius (m)", o.fine_grid_min_turning_radius_m);
  if (!std::isfinite(o.fine_grid_resolution_m) || o.fine_grid_resolution_m < 0.0)
    bad("fine_grid_resolution_m", ">= 0 and finite (m)", o.fine_grid_resolution_m);
  if (!std::isfinite(o.simplify_tolerance_cells) || o.simplify_tolerance_cells < 0.0 || o.simplify_tolerance_cells > 2.0)
    bad("simplify_tolerance_cells", "in [0, 2] (cells)", o.simplify_tolerance_cells);
  if (o.simplify_max_span < 2) bad("simplify_max_span", ">= 2", o.simplify_max_span);
  if (o.max_order != 0 && o.max_order < 2) bad("max_order", "0 (no cap) or >= 2", o.max_order);
  if (!std::isfinite(o.simplify_max_leg_m) || o.simplify_max_leg_m < 0.0)
    bad("simplify_max_leg_m", ">= 0 and finite (m)", o.simplify_max_leg_m);
}

std::string_view to_string(SmoothStatus s) {
  switch (s) {
    case SmoothStatus::ok: return "ok";
    case SmoothStatus::curvature_limited_failed: return "curvature_limited_failed";
    case SmoothStatus::fallback_input: return "fallback_input";
    case SmoothStatus::trivial: return "trivial";
  }
  return "?";
}

std::string_view to_string(PieceKind k) {
  switch (k) {
    case PieceKind::line: return "line";
    case PieceKind::bezier: return "bezier";
    case PieceKind::fillet: return "fillet";
  }
  return "?";
}

Vec2 piece_point(const SmoothPiece& p, double u) {
  u = std::clamp(u, 0.0, 1.0);
  switch (p.kind) {
    case PieceKind::line: return p.control[0] + (p.control[1] - p.control[0]) * u;
    case PieceKind::fillet: {
      if (u <= 0.0) return p.control[0];
      if (u >= 1.0) return p.control[2];
      const double a = p.start_angle + p.sweep * u;
      return p.center + Vec2{std::cos(a), std::sin(a)} * p.radius;
    }
    case PieceKind::bezier: return u >= 1.0 ? p.control.back() : (u <= 0.0 ? p.control.front() : detail::de_casteljau(p.control, u));
  }
  return {};
}

Vec2 piece_tangent(const SmoothPiece& p, double u) {
  u = std::clamp(u, 0.0, 1.0);
  switch (p.kind) {
    case PieceKind::line: {
      const Vec2 d = p.control[1] - p.control[0];
      const double l = norm(d);
      return l > 0.0 ? d / l : Vec2{1.0, 0.0};
    }
    case PieceKind::fillet: {
      const double a = p.start_angle + p.sweep * u, s = p.sweep >= 0.0 ? 1.0 : -1.0;
      return Vec2{-std::sin(a), std::cos(a)} * s;
    }
    case PieceKind::bezier: return Bezier(p.control).tangent(u);
  }
  return {1.0, 0.0};
}

SmoothResult smooth_segmented_bezier(const GridMap& map, const DistanceField& field, std::span<const Vec2> grid_path,
                                     const SmoothOptions& opt) {
  validate_smooth_options(opt);
  if (grid_path.empty()) throw InvalidInput("smooth_segmented_bezier: the input path is empty");
  for (std::size_t i = 0; i < grid_path.size(); ++i)
    if (!std::isfinite(grid_path[i].x) || !std::isfinite(grid_path[i].y))
      throw InvalidInput("smooth_segmented_bezier: input point " + std::to_string(i) + " is not finite");
  Smoother s(map, field, opt);
  return s.run(grid_path);
}

}  // namespace chargenav
