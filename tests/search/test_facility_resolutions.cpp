/// The generated parking facility (grid/facility.hpp) at 0.2, 0.1 and 0.05 m is the
/// same geometry: the improved planner + Bezier, planned for the parking robot's
/// disc, gives lengths within 5 % of each other (the physical-units reading of
/// Eq. 3-8 does not depend on the cell size; the literal one would).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "chargenav/grid/facility.hpp"
#include "chargenav/search/planner.hpp"
#include "chargenav/smooth/smoother.hpp"
#include "robot_size_util.hpp"

namespace chargenav {
namespace {

TEST(FacilityResolutions, ImprovedPlusBezierLengthsAgreeWithin5Percent) {
  constexpr double kR = 0.39;  // the parking robot (0.6 x 0.5 m): its circumscribed disc
  double lo = 1e300, hi = 0.0;
  for (double res : {0.2, 0.1, 0.05}) {
    FacilityOptions fo;
    fo.resolution_m = res;
    const Facility f = generate_parking_facility(fo);
    SearchOptions o = default_options(PlannerKind::improved);
    o.robot_radius_m = kR;
    const MapFields fields = MapFields::compute(f.grid, o);
    Planner p(f.grid, o, &fields);
    const PlanResult r = p.plan_world(f.start.position(), f.goal.position());
    ASSERT_TRUE(r.found) << res << ": " << r.message;
    SmoothOptions so;
    so.robot_radius_m = kR;
    so.outside = OutsideMap::blocked;
    const SmoothResult sm = smooth_segmented_bezier(f.grid, fields.clearance, r.path, so);
    EXPECT_NE(sm.status, SmoothStatus::fallback_input) << res << ": " << sm.message;
    EXPECT_GE(test::brute_force_min_clearance(f.grid, sm.path, kR + 0.5), kR - 1e-6) << res;
    std::printf("facility at %.2f m (%dx%d): grid %.3f m, improved + Bezier %.3f m (%s), %llu expanded\n", res,
                f.grid.width(), f.grid.height(), r.length_m, sm.length_m, std::string(to_string(sm.status)).c_str(),
                static_cast<unsigned long long>(r.stats.expanded));
    lo = std::min(lo, sm.length_m);
    hi = std::max(hi, sm.length_m);
  }
  EXPECT_LE(hi, 1.05 * lo);
}

}  // namespace
}  // namespace chargenav
