#pragma once
/// Segmented, dynamic-order Bezier smoothing of a grid path with a guaranteed
/// curvature limit, G1 joins and clearance preservation (SPEC section 2; paper
/// section 2.3). The algorithm, every option and every status are described in
/// docs/smoothing.md; the short version:
///
/// 1. Segmentation (smooth/segmentation.hpp): right-angle points split the path;
///    collinear segments stay straight lines, every other segment's nodes become
///    the control points of one Bezier (order = node count - 1).
/// 2. Beyond the paper, for safety: every input leg whose clearance is below
///    robot_radius_m becomes its own straight segment, so a curve never replaces
///    a stretch where the input was already too close (see "Safety" below).
/// 3. Corners: at every split node where the path turns, a circular fillet of
///    radius >= min_turning_radius_m, tangent to both neighbours, replaces the
///    corner; the neighbouring pieces are trimmed to its tangent points (a Bezier
///    keeps its end tangent because its end control point only slides along its
///    last control leg), so every join is G1.
/// 4. Curvature: each Bezier is adjusted (smooth/curvature_limit.hpp) until
///    max |kappa| <= 1 / min_turning_radius_m.
/// 5. Safety and repair: every piece is checked on its continuous curve against
///    its required clearance; failing curves are split at their worst node,
///    failing fillets shrunk, in bounded rounds; if nothing safe is found the
///    input is returned with status fallback_input.
/// 6. The merged path is sampled uniformly in arc length and verified again.
///
/// Fine grids (resolution < fine_grid_resolution_m, e.g. 0.05 m SLAM maps), beyond
/// the paper: the path is first reduced to its vertices (exact and near-collinear
/// runs merged, every kept node a grid node), each Bezier's order is capped
/// (max_order, 12) by splitting at control-leg midpoints (G1 by construction),
/// failing curves get a clearance-aware adjustment before they are split, so the
/// cost grows about linearly with the path (docs/smoothing.md, "Fine grids").
///
/// Safety contract (NB: checked, never assumed): every piece p records the
/// stretch [input_s_begin, input_s_end] of the input polyline (arc length from
/// the start) that it replaces; the stretches tile the input in order. Its
/// required clearance is min(robot_radius_m, reference), where the reference is
/// (ClearanceReference) the exact clearance of the input legs that stretch lies
/// on (default) or of the stretch itself (stricter). Its continuous curve, and
/// every chord of it up to sample_step_m long (so the returned polyline too),
/// keeps at least that much from every obstacle square. So wherever the input
/// kept >= robot_radius_m, the output does too.
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "chargenav/core/geometry.hpp"
#include "chargenav/core/options.hpp"
#include "chargenav/core/result_fields.hpp"
#include "chargenav/grid/clearance.hpp"
#include "chargenav/grid/fields.hpp"
#include "chargenav/grid/grid_map.hpp"
#include "chargenav/smooth/bezier.hpp"
#include "chargenav/smooth/segmentation.hpp"

namespace chargenav {

/// Which nodes of the grid path become the smoother's polygon (its control points).
enum class CollinearNodes {
  /// Every node (the paper: "its nodes are extracted as the control points").
  keep,
  /// Curves use only the segment's ends and its turning nodes (interior nodes
  /// with turn > 1e-9 rad); the segmentation still sees every node.
  merge,
  /// Fine grids: the path is first reduced to its *vertices*: exactly collinear
  /// runs are merged to their turning nodes, then the staircase ("jaggies") of
  /// short cardinal and diagonal runs an 8-connected path makes along a slanted
  /// line is merged too: a vertex is dropped when it lies within
  /// simplify_tolerance_cells * resolution (default one cell) of the chord joining its kept
  /// neighbours AND that chord keeps min(robot_radius_m, clearance of the input
  /// legs it replaces) (exact ClearanceQuery::segment). Every kept node is a
  /// node of the grid path, so the paper's rule "the nodes are the control
  /// points" holds for the path's vertices. Segmentation, curves and lines are
  /// then made on the reduced polygon (docs/smoothing.md, "Fine grids").
  simplify,
  /// `simplify` on fine grids (resolution < fine_grid_resolution_m), `keep`
  /// otherwise: the paper's behaviour on its 1 m grids is unchanged. Default.
  automatic,
};

/// What the output's clearance is compared with where the input itself came
/// closer than the robot radius (where it did not, both require the radius).
enum class ClearanceReference {
  /// The input *legs* (grid-path segments) a piece's stretch lies on, each leg
  /// measured whole with ClearanceQuery (the "per segment"). Default.
  legs,
  /// The exact stretch a piece replaces: the output is nowhere closer to an
  /// obstacle than the input was at that spot. Stricter: corner fillets next to
  /// legs that graze an obstacle must then shrink below the turning radius.
  stretch,
};

struct SmoothOptions {
  /// Right-angle detection tolerance (deg): paper "90 deg, error +-5 deg".
  double right_angle_tol_deg = 5.0;
  /// Tolerance (deg) of "same direction (0 or 180 deg)" for straight segments.
  double straight_tol_deg = 5.0;
  /// How a segment is classified straight (segmentation.hpp); default collinear.
  StraightTest straight_test = StraightTest::collinear;
  /// Which nodes become control points (see CollinearNodes); default automatic.
  CollinearNodes collinear_nodes = CollinearNodes::automatic;
  /// A map whose resolution is below this (m per cell) is a *fine* grid: there
  /// `automatic` simplifies the path and max_order applies. Default 0.5 m: the
  /// paper's maps (1 m cells) and the random test maps are coarse, SLAM maps
  /// (0.03-0.1 m) are fine.
  double fine_grid_resolution_m = 0.5;
  /// Near-collinear tolerance of `simplify`, in cells. Default 1: the nodes of an
  /// 8-connected digital straight line lie within a strip one cell wide (each is
  /// within half a cell of the true line, so up to one cell from a chord between
  /// two of them); half a cell merged only ~45 % of a slanted line's vertices in
  /// the tests. The chord must still keep the radius. 0 merges exact runs only.
  double simplify_tolerance_cells = 1.0;
  /// `simplify` looks at most this many vertices ahead for one chord (bounds
  /// its cost at O(N * span) for N nodes); default 64.
  int simplify_max_span = 64;
  /// `simplify` keeps polygon legs at most this long (m; 0 = no limit): a long
  /// run keeps a grid node every <= this length, so a Bezier over it stays near
  /// the path (the role the paper's collinear control points play). Default 1 m
  /// (twice the default turning radius).
  double simplify_max_leg_m = 1.0;
  /// Cap on the order of one Bezier (>= 2; 0 = no cap, the paper's unlimited
  /// dynamic order). A curve segment with more control legs is split at the
  /// midpoints of evenly spaced control legs into ceil(n / (max_order - 1))
  /// parts; the split point becomes the end control point of both parts, so
  /// both end tangents lie along that leg (G1 by construction, no fillet).
  /// Default 12. Applies on fine grids, or everywhere with cap_order_on_coarse_grids.
  int max_order = 12;
  /// Also cap the order on coarse grids (default false: the paper maps keep
  /// their dynamic orders, up to 15 on 45x45, and identical results).
  bool cap_order_on_coarse_grids = false;
  /// Fine grids (simplified polygons): a curve that fails its clearance or
  /// curvature check gets a second adjustment whose penalty also holds a
  /// clearance term, so its interior control points may move away from the
  /// obstacles (curvature_limit.hpp, ClearanceTerm), before it is split. Kept
  /// only when the exact checks pass. Default true.
  bool clearance_push = true;
  /// Minimum turning radius (m); kappa_max = 1 / min_turning_radius_m. Default
  /// 0.5 m (kappa_max = 2 1/m): the largest radius whose 90 deg fillet fits
  /// between two unit legs of a 1 m grid (tangent length r tan 45 deg = half a
  /// leg), so every 4-connected staircase of the paper's maps can be blended
  /// without breaking the limit. Any positive value is allowed.
  double min_turning_radius_m = 0.5;
  /// The minimum turning radius (m) on fine grids (resolution < fine_grid_resolution_m);
  /// 0 = min_turning_radius_m. Default 0.25 m (kappa_max = 4 1/m): the 0.5 m above is
  /// a property of 1 m cells; a path planned for a 0.3 m disc between Nav2's
  /// TurtleBot3 pillars (0.9 m apart) has 3-7 cm of slack, where no 0.5 m fillet fits
  /// (status ok on 2/20 of tb3_sandbox's seeded pairs) and a 0.25 m one does (19/20;
  /// docs/smoothing.md). A Mecanum base follows such a curve by translating; for a
  /// differential drive the DWA's speed limits keep the yaw rate feasible.
  double fine_grid_min_turning_radius_m = 0.25;
  /// Radius (m) of the corner fillets; 0 = min_turning_radius_m. Must be 0 or
  /// >= min_turning_radius_m. A fillet that does not fit its legs is made as
  /// large as fits (it then may break the curvature limit: reported per piece).
  double fillet_radius_m = 0.0;
  /// Radius (m) of the disc robot: the clearance the output must keep wherever
  /// the input had it. Default 0.3 m: below the 0.5 m every cell-centre path on
  /// a 1 m grid keeps in a one-cell corridor, so a "safe" grid path exists in
  /// every corridor a 1 m grid can represent.
  double robot_radius_m = 0.3;
  /// Iterations of the control-point adjustment per curve (curvature_limit.hpp).
  int max_curvature_iterations = 200;
  /// Verify-and-repair rounds (each splits every failing curve once and shrinks
  /// every failing fillet by 20 %). When they run out, failing curves are replaced by
  /// their filleted polygon, then the input is returned if that fails too.
  int max_repair_iterations = 64;
  /// Beyond the paper: a curve whose adjustment fails is split at its worst node
  /// (like a clearance failure) instead of being kept over the limit.
  bool split_on_curvature_failure = true;
  /// Arc-length step (m) of the output samples and of the continuous checks.
  double sample_step_m = 0.05;
  ClearanceReference clearance_reference = ClearanceReference::legs;
  /// Slack (m) of every clearance comparison (rounding only).
  double clearance_tol_m = 1e-9;
  /// What lies beyond the map edge for the clearance checks. With
  /// OutsideMap::blocked the map's outer edge counts as an obstacle in every
  /// check (input legs, curves, merged path), so the output keeps
  /// robot_radius_m from the edge wherever the input did. Default ignored.
  OutsideMap outside = OutsideMap::ignored;
};

/// The declared options of SmoothOptions (core/options.hpp): the scenario files'
/// `smoothing:` keys, the CLI's `--smooth-*` flags (`--smooth-sample-step-m`) and the
/// JSON key `smoothing`; defaults from SmoothOptions{}.
const OptionSet<SmoothOptions>& smooth_option_set();

/// Throws InvalidInput naming the first invalid field
/// ("smoothing.sample_step_m: expected a positive number, got 0").
void validate_smooth_options(const SmoothOptions& opt);

/// A user's explicit min_turning_radius_m is never replaced on fine grids: when it
/// was given (`min_given`) and fine_grid_min_turning_radius_m was not
/// (`fine_given`), the latter becomes 0 (= min_turning_radius_m on every grid).
/// Callers that parse user options (the CLI's --smooth-* flags, Python's
/// smooth_options) call it after applying them.
void keep_given_turning_radius(SmoothOptions& opt, bool min_given, bool fine_given);

/// The minimum turning radius (m) the smoother uses on `map`'s resolution:
/// fine_grid_min_turning_radius_m on fine grids when it is > 0, else
/// min_turning_radius_m (1 / SmoothResult::kappa_max).
double effective_min_turning_radius(const SmoothOptions& opt, double resolution_m);

enum class SmoothStatus {
  /// The path is G1, every piece keeps max |kappa| <= kappa_max, and the safety
  /// contract holds.
  ok,
  /// Safe and G1, but at least one piece could not be brought under kappa_max
  /// (a fillet that does not fit its legs, a reversal, or a curve that failed
  /// and could not be split); `message` names the first such piece.
  curvature_limited_failed,
  /// No smoothed path satisfying the safety contract was found within the
  /// repair budget: `path` is the input, exactly as given; `message` says why.
  fallback_input,
  /// The input has fewer than two distinct points: `path` is that point
  /// (nothing to smooth); not a failure.
  trivial,
};
std::string_view to_string(SmoothStatus s);

enum class PieceKind { line, bezier, fillet };
std::string_view to_string(PieceKind k);

/// One piece of the merged path, in path order (for drawing and inspection).
struct SmoothPiece {
  PieceKind kind = PieceKind::line;
  /// line: {start, end}; bezier: its control points (after adjustment);
  /// fillet: {tangent point in, corner node, tangent point out} (its triangle).
  std::vector<Vec2> control;
  // Fillet geometry (kind == fillet): the arc from `control[0]` to `control[2]`.
  Vec2 center{};
  double radius = 0.0;        ///< m
  double start_angle = 0.0;   ///< rad, of control[0] around center
  double sweep = 0.0;         ///< rad, signed (positive = counter-clockwise)
  /// Polygon nodes it came from (indices into SmoothResult::polygon, which is
  /// the de-duplicated input unless simplified or split for the order cap):
  /// line/bezier: nodes first..last; fillet: the corner node (first == last).
  int first_node = 0;
  int last_node = 0;
  double input_s_begin = 0.0;  ///< arc length of the input where the replaced stretch starts
  double input_s_end = 0.0;
  double length_m = 0.0;
  double max_curvature = 0.0;  ///< max |kappa| (1/m)
  bool curvature_ok = true;    ///< max_curvature <= kappa_max (+1e-9)
  int curvature_iterations = 0;  ///< adjustment iterations (bezier)
  /// Lower bound (m) of the clearance of the continuous piece and of any chord of
  /// it up to sample_step_m long (line: exact).
  double clearance_m = 0.0;
  /// min(robot radius, reference clearance of the replaced stretch) (m).
  double required_clearance_m = 0.0;
};

/// Point at parameter u in [0, 1] of a piece (bezier: t; line/fillet: length share).
Vec2 piece_point(const SmoothPiece& piece, double u);
/// Unit tangent at u (the direction of travel).
Vec2 piece_tangent(const SmoothPiece& piece, double u);

struct SmoothResult {
  SmoothStatus status = SmoothStatus::ok;
  std::string message;  ///< empty for ok/trivial; otherwise what failed and where
  /// Dense samples, uniform in arc length at a spacing <= sample_step_m, with the
  /// exact start and goal; the input (as given) for fallback_input.
  std::vector<Vec2> path;
  std::vector<SmoothPiece> pieces;  ///< empty for fallback_input / trivial
  /// The paper's segmentation of `polygon` (split points have turn 0: they never split).
  Segmentation segmentation;
  /// The polygon the smoother worked on: the de-duplicated input (keep, merge),
  /// or its kept vertices (simplify), plus the order-cap split points.
  std::vector<Vec2> polygon;
  /// For each polygon node, its index in the de-duplicated input; -1 for an
  /// order-cap split point (the midpoint of a polygon leg).
  std::vector<int> polygon_input_node;
  bool fine_grid = false;           ///< resolution < fine_grid_resolution_m
  bool simplified = false;          ///< the polygon is the simplified vertex path
  /// Arc length (m) of the continuous smoothed curve (the sum of the pieces'
  /// exact lengths). The polyline `path` is shorter by the chords' sagittas:
  /// relatively about (kappa h)^2 / 24, under 0.05 % at the defaults.
  double length_m = 0.0;
  double input_length_m = 0.0;
  /// max |kappa| over all pieces (each refined to its peak, so >= the value at any sample).
  double max_curvature = 0.0;
  /// Largest difference between the analytic tangent directions of consecutive
  /// samples (rad). For a G1 path with curvature <= k and spacing h it is <= k h.
  double max_tangent_jump_rad = 0.0;
  /// Exact distance (m) from the output's polyline (its sample segments) to the
  /// nearest obstacle square, from the robot's centre: min over the sample segments
  /// of ClearanceQuery::segment.
  double min_centre_distance_m = 0.0;
  /// The same for the input path (m).
  double input_min_centre_distance_m = 0.0;
  /// The radius (m) the output keeps clearance for (SmoothOptions::robot_radius_m).
  double robot_radius_m = 0.0;
  /// min_centre_distance_m - robot_radius_m: the free space (m) between the robot's
  /// disc and the nearest obstacle, the convention of every *_clearance_m
  /// (PathMetrics::min_clearance_m, docs/metrics.md).
  double min_clearance_m = 0.0;
  double kappa_max = 0.0;           ///< the limit used (1 / min_turning_radius_m)
  double sample_spacing_m = 0.0;    ///< the actual spacing of `path` (<= sample_step_m)
  int repair_rounds = 0;            ///< verify-and-repair rounds used
  int curve_count = 0;              ///< Bezier pieces in the result
  int max_order = 0;                ///< highest Bezier order in the result
  double time_s = 0.0;              ///< wall time of the whole call
};

/// The reported fields of `r` (core/result_fields.hpp): the CLI's `plan --json`
/// `smoothing`, Python's `smooth` dict.
template <class V>
void for_each_field(const SmoothResult& r, V&& v) {
  v("status", to_string(r.status));
  v("message", std::string_view(r.message));
  v("input_length_m", r.input_length_m);
  v("length_m", r.length_m);
  v("kappa_max", r.kappa_max);
  v("min_turning_radius_m", r.kappa_max > 0.0 ? 1.0 / r.kappa_max : 0.0);
  v("fine_grid", r.fine_grid);
  v("max_curvature", r.max_curvature);
  v("max_tangent_jump_rad", r.max_tangent_jump_rad);
  v("min_clearance_m", OrNull{r.min_clearance_m});
  v("min_centre_distance_m", OrNull{r.min_centre_distance_m});
  v("robot_radius_m", r.robot_radius_m);
  v("curves", r.curve_count);
  v("max_order", r.max_order);
  v("time_s", r.time_s);
}

/// Smooths `grid_path` (world points, e.g. PlanResult::path). `field` must be
/// DistanceField::compute(map). Throws InvalidInput for invalid options, an empty
/// path or a non-finite point. Never returns a path that breaks the safety
/// contract with a status other than fallback_input (whose path is the input).
SmoothResult smooth_segmented_bezier(const GridMap& map, const DistanceField& field,
                                     std::span<const Vec2> grid_path, const SmoothOptions& opt = {});

}  // namespace chargenav
