/// SmoothOptions: the declared options and validate_smooth_options().
#include <string>

#include "core/option_member.hpp"
#include "chargenav/core/options.hpp"
#include "chargenav/smooth/smoother.hpp"

namespace chargenav {

namespace {

template <class O>
void visit_smooth(OptionVisitor& v, O& o) {
  const OptionBounds nonneg = OptionBounds::non_negative();
  const OptionBounds pos = OptionBounds::positive();
  v.real(CHARGENAV_MEMBER(o, min_turning_radius_m), pos, "minimum turning radius (m); kappa_max = 1 / radius");
  v.real(CHARGENAV_MEMBER(o, fine_grid_min_turning_radius_m), nonneg,
         "the minimum turning radius (m) on fine grids; 0 = min_turning_radius_m");
  v.real(CHARGENAV_MEMBER(o, fillet_radius_m), nonneg,
         "radius (m) of the corner fillets: 0 (= min_turning_radius_m) or >= min_turning_radius_m");
  v.real(CHARGENAV_MEMBER(o, right_angle_tol_deg), OptionBounds::closed_open(0.0, 45.0),
         "right-angle detection tolerance (deg)", {.what = "an angle in [0, 45) deg"});
  v.real(CHARGENAV_MEMBER(o, straight_tol_deg), OptionBounds::closed_open(0.0, 45.0),
         "tolerance (deg) of a straight segment's directions", {.what = "an angle in [0, 45) deg"});
  v.choice(CHARGENAV_MEMBER(o, straight_test),
           std::vector<std::pair<std::string, StraightTest>>{{"collinear", StraightTest::collinear},
                                                             {"end_directions", StraightTest::end_directions}},
           "a straight segment: every interior turn small, or only its end legs (the paper's wording)");
  v.choice(CHARGENAV_MEMBER(o, collinear_nodes),
           std::vector<std::pair<std::string, CollinearNodes>>{{"keep", CollinearNodes::keep},
                                                               {"merge", CollinearNodes::merge},
                                                               {"simplify", CollinearNodes::simplify},
                                                               {"automatic", CollinearNodes::automatic}},
           "which grid-path nodes become control points (automatic: simplify on fine grids)");
  v.real(CHARGENAV_MEMBER(o, sample_step_m), pos,
         "arc-length step (m) of the output samples and the continuous checks");
  v.real(CHARGENAV_MEMBER(o, robot_radius_m), nonneg,
         "the clearance (m) the output keeps wherever the grid path had it (a path planned for a radius keeps it)",
         {.surfaces = kOptionCli | kOptionJson});
  v.integer(CHARGENAV_MEMBER(o, max_curvature_iterations), 0, 100000,
            "iterations of the control-point adjustment per curve");
  v.integer(CHARGENAV_MEMBER(o, max_repair_iterations), 0, 100000, "verify-and-repair rounds");
  v.flag(CHARGENAV_MEMBER(o, split_on_curvature_failure), "a curve whose adjustment fails is split at its worst node");
  v.real(CHARGENAV_MEMBER(o, fine_grid_resolution_m), nonneg, "maps with cells smaller than this (m) are fine grids");
  v.real(CHARGENAV_MEMBER(o, simplify_tolerance_cells), OptionBounds::closed(0.0, 2.0),
         "near-collinear tolerance of simplify (cells)");
  v.integer(CHARGENAV_MEMBER(o, simplify_max_span), 2, 1000000,
            "simplify looks at most this many vertices ahead for one chord");
  v.real(CHARGENAV_MEMBER(o, simplify_max_leg_m), nonneg,
         "simplify keeps polygon legs at most this long (m; 0 = no limit)");
  v.integer(CHARGENAV_MEMBER(o, max_order), 0, 1000, "cap on the order of one Bezier (0 = no cap, else >= 2)",
            {.what = "0 (no cap) or an integer in 2..1000"});
  v.flag(CHARGENAV_MEMBER(o, cap_order_on_coarse_grids), "cap the order on coarse grids too");
  v.flag(CHARGENAV_MEMBER(o, clearance_push),
         "fine grids: a failing curve's control points may move away from the obstacles before it is split");
  v.choice(CHARGENAV_MEMBER(o, clearance_reference),
           std::vector<std::pair<std::string, ClearanceReference>>{{"legs", ClearanceReference::legs},
                                                                   {"stretch", ClearanceReference::stretch}},
           "where the input was closer than the radius, the output keeps the clearance of its legs or stretch");
  v.real(CHARGENAV_MEMBER(o, clearance_tol_m), nonneg, "slack (m) of every clearance comparison");
  v.choice(CHARGENAV_MEMBER(o, outside),
           std::vector<std::pair<std::string, OutsideMap>>{{"ignored", OutsideMap::ignored},
                                                           {"blocked", OutsideMap::blocked}},
           "the map edge counts as an obstacle (blocked) or not (a path planned for a radius: blocked)",
           {.surfaces = kOptionJson});
}

}  // namespace

const OptionSet<SmoothOptions>& smooth_option_set() {
  static const OptionSet<SmoothOptions> set(SmoothOptions{}, visit_smooth<SmoothOptions>,
                                            visit_smooth<const SmoothOptions>);
  return set;
}

void validate_smooth_options(const SmoothOptions& o) {
  smooth_option_set().validate(o, "smoothing");
  if (o.fillet_radius_m != 0.0 && o.fillet_radius_m < o.min_turning_radius_m)
    option_error("smoothing.fillet_radius_m", "0 or >= min_turning_radius_m (" +
                                                  format_option_number(o.min_turning_radius_m) + ")",
                 format_option_number(o.fillet_radius_m));
  if (o.max_order == 1) option_error("smoothing.max_order", "0 (no cap) or an integer in 2..1000", "1");
}

void keep_given_turning_radius(SmoothOptions& opt, bool min_given, bool fine_given) {
  if (min_given && !fine_given) opt.fine_grid_min_turning_radius_m = 0.0;
}

double effective_min_turning_radius(const SmoothOptions& opt, double resolution_m) {
  const bool fine = resolution_m < opt.fine_grid_resolution_m;
  return fine && opt.fine_grid_min_turning_radius_m > 0.0 ? opt.fine_grid_min_turning_radius_m : opt.min_turning_radius_m;
}

}  // namespace chargenav
