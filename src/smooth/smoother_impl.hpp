#pragma once
/// Private: the segmented Bezier smoother's implementation (smooth/smoother.hpp),
/// shared by smoother.cpp (the run: steps 1-6), smoother_build.cpp (the polygon,
/// segmentation, order caps, lines and fillets) and smoother_check.cpp (the curves
/// and the continuous clearance checks).
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <utility>
#include <vector>

#include "chargenav/smooth/curvature_limit.hpp"
#include "chargenav/smooth/smoother.hpp"

namespace chargenav::smoother_detail {


inline constexpr double kInf = std::numeric_limits<double>::infinity();
/// Turns below this (rad) are "no turn": the legs are collinear and the join is
/// G1 without a fillet (a Bezier's end tangent is along its last control leg).
inline constexpr double kNoTurn = 1e-9;
/// Turns above pi - this are reversals: no fillet exists.
inline constexpr double kReversal = 1e-9;
/// The smallest fillet shrink factor tried before giving up on a corner.
inline constexpr double kMinShrink = 1.0 / 1024.0;
/// Iterations of the clearance-aware adjustment (push_from_obstacles) per curve.
inline constexpr int kPushIterations = 60;
/// Each repair round multiplies a failing fillet's tangent length by this.
inline constexpr double kShrinkStep = 0.8;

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

inline Vec2 left_normal(Vec2 d) noexcept { return {-d.y, d.x}; }

/// Distance from p to the segment [a, b].
inline double point_segment_distance(Vec2 p, Vec2 a, Vec2 b) noexcept {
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
    const double turn = effective_min_turning_radius(opt, res_);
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


/// Largest distance between a curve of curvature <= k and its chord over an arc of
/// length h: (1 - cos(k h / 2)) / k (h / 2 when k h > pi or k is not finite).
double sagitta(double k, double h) noexcept;

}  // namespace chargenav::smoother_detail
