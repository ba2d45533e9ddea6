/// SmoothOptions: the declared options and validate_smooth_options().
#include <string>

#include "chargenav/core/options.hpp"
#include "chargenav/smooth/smoother.hpp"

namespace chargenav {

const OptionSet<SmoothOptions>& smooth_option_set() {
  static const OptionSet<SmoothOptions> set = [] {
    const OptionBounds nonneg = OptionBounds::non_negative();
    const OptionBounds pos = OptionBounds::positive();
    OptionSet<SmoothOptions> d;
    d.real("min_turning_radius_m", [](auto& o) -> auto& { return o.min_turning_radius_m; }, pos,
           "minimum turning radius (m); kappa_max = 1 / radius");
    d.real("fine_grid_min_turning_radius_m", [](auto& o) -> auto& { return o.fine_grid_min_turning_radius_m; },
           nonneg, "the minimum turning radius (m) on fine grids; 0 = min_turning_radius_m");
    d.real("fillet_radius_m", [](auto& o) -> auto& { return o.fillet_radius_m; }, nonneg,
           "radius (m) of the corner fillets: 0 (= min_turning_radius_m) or >= min_turning_radius_m");
    d.real("right_angle_tol_deg", [](auto& o) -> auto& { return o.right_angle_tol_deg; },
           OptionBounds::closed_open(0.0, 45.0), "right-angle detection tolerance (deg)")
        .what("an angle in [0, 45) deg");
    d.real("straight_tol_deg", [](auto& o) -> auto& { return o.straight_tol_deg; },
           OptionBounds::closed_open(0.0, 45.0), "tolerance (deg) of a straight segment's directions")
        .what("an angle in [0, 45) deg");
    d.choice("straight_test", [](auto& o) -> auto& { return o.straight_test; },
             std::vector<std::pair<std::string, StraightTest>>{{"collinear", StraightTest::collinear},
                                                               {"end_directions", StraightTest::end_directions}},
             "a straight segment: every interior turn small, or only its end legs (the paper's wording)");
    d.choice("collinear_nodes", [](auto& o) -> auto& { return o.collinear_nodes; },
             std::vector<std::pair<std::string, CollinearNodes>>{{"keep", CollinearNodes::keep},
                                                                 {"merge", CollinearNodes::merge},
                                                                 {"simplify", CollinearNodes::simplify},
                                                                 {"automatic", CollinearNodes::automatic}},
             "which grid-path nodes become control points (automatic: simplify on fine grids)");
    d.real("sample_step_m", [](auto& o) -> auto& { return o.sample_step_m; }, pos,
           "arc-length step (m) of the output samples and the continuous checks");
    d.real("robot_radius_m", [](auto& o) -> auto& { return o.robot_radius_m; }, nonneg,
           "the clearance (m) the output keeps wherever the grid path had it (a path planned for a radius keeps it)")
        .only(kOptionCli | kOptionJson);
    d.integer("max_curvature_iterations", [](auto& o) -> auto& { return o.max_curvature_iterations; }, 0, 100000,
              "iterations of the control-point adjustment per curve");
    d.integer("max_repair_iterations", [](auto& o) -> auto& { return o.max_repair_iterations; }, 0, 100000,
              "verify-and-repair rounds");
    d.flag("split_on_curvature_failure", [](auto& o) -> auto& { return o.split_on_curvature_failure; },
           "a curve whose adjustment fails is split at its worst node");
    d.real("fine_grid_resolution_m", [](auto& o) -> auto& { return o.fine_grid_resolution_m; }, nonneg,
           "maps with cells smaller than this (m) are fine grids");
    d.real("simplify_tolerance_cells", [](auto& o) -> auto& { return o.simplify_tolerance_cells; },
           OptionBounds::closed(0.0, 2.0), "near-collinear tolerance of simplify (cells)");
    d.integer("simplify_max_span", [](auto& o) -> auto& { return o.simplify_max_span; }, 2, 1000000,
              "simplify looks at most this many vertices ahead for one chord");
    d.real("simplify_max_leg_m", [](auto& o) -> auto& { return o.simplify_max_leg_m; }, nonneg,
           "simplify keeps polygon legs at most this long (m; 0 = no limit)");
    d.integer("max_order", [](auto& o) -> auto& { return o.max_order; }, 0, 1000,
              "cap on the order of one Bezier (0 = no cap, else >= 2)")
        .what("0 (no cap) or an integer in 2..1000");
    d.flag("cap_order_on_coarse_grids", [](auto& o) -> auto& { return o.cap_order_on_coarse_grids; },
           "cap the order on coarse grids too");
    d.flag("clearance_push", [](auto& o) -> auto& { return o.clearance_push; },
           "fine grids: a failing curve's control points may move away from the obstacles before it is split");
    d.choice("clearance_reference", [](auto& o) -> auto& { return o.clearance_reference; },
             std::vector<std::pair<std::string, ClearanceReference>>{{"legs", ClearanceReference::legs},
                                                                     {"stretch", ClearanceReference::stretch}},
             "where the input was closer than the radius, the output keeps the clearance of its legs or stretch");
    d.real("clearance_tol_m", [](auto& o) -> auto& { return o.clearance_tol_m; }, nonneg,
           "slack (m) of every clearance comparison");
    d.choice("outside", [](auto& o) -> auto& { return o.outside; },
             std::vector<std::pair<std::string, OutsideMap>>{{"ignored", OutsideMap::ignored},
                                                             {"blocked", OutsideMap::blocked}},
             "the map edge counts as an obstacle (blocked) or not (a path planned for a radius: blocked)")
        .only(kOptionJson);
    return d;
  }();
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
