// Issue 24: every declared name is its member path (OptionSpec::path, recorded by the
// visitor from CHARGENAV_MEMBER), except the exceptions listed here, each with an NB
// beside its declaration saying why. A new field whose name and member differ fails
// until it is listed (and explained).
#include <gtest/gtest.h>

#include <iterator>
#include <map>
#include <string>

#include "chargenav/fusion/fusion.hpp"
#include "chargenav/fusion/obstacle_tracking.hpp"
#include "chargenav/fusion/recovery.hpp"
#include "chargenav/local/dwa.hpp"
#include "chargenav/sim/realism.hpp"
#include "chargenav/sim/scenario.hpp"
#include "chargenav/smooth/smoother.hpp"
#include "chargenav/search/planner.hpp"

namespace chargenav {
namespace {

/// A group included under another name than its member ("global" for FusionOptions::search).
struct Rename {
  std::string name_prefix, path_prefix;
};

/// name -> member path of every field of `set` whose two differ (after the group
/// renames), `label` in front.
template <class T>
void mismatches(const OptionSet<T>& set, const std::string& label, std::map<std::string, std::string>& out,
                const std::vector<Rename>& renames = {}) {
  for (const OptionSpec& f : set.fields()) {
    if (!f.has_member) {
      EXPECT_TRUE(f.selector) << label << f.name << ": only a selector may have no member";
      continue;
    }
    EXPECT_FALSE(f.path.empty()) << label << f.name;
    std::string name = f.name;
    for (const Rename& r : renames)
      if (name.rfind(r.name_prefix, 0) == 0) {
        name = r.path_prefix + name.substr(r.name_prefix.size());
        break;
      }
    if (name != f.path) out[label + f.name] = f.path;
  }
}

TEST(OptionNames, EveryDeclaredNameIsItsMemberPathButTheListedExceptions) {
  std::map<std::string, std::string> got;
  mismatches(dwa_option_set(), "dwa:", got);
  mismatches(search_option_set(), "search:", got);
  mismatches(smooth_option_set(), "smooth:", got);
  mismatches(robot_option_set(), "robot:", got);
  mismatches(realism_option_set(), "realism:", got);
  mismatches(recovery_option_set(), "recovery:", got);
  mismatches(tracking_option_set(), "tracking:", got);
  mismatches(goal_approach_option_set(), "approach:", got);
  // The included sets are checked above on their own; here only their prefixes and
  // the episode's and FusionOptions' own fields.
  mismatches(episode_option_set(), "episode:", got, {{"realism.", "realism."}});
  mismatches(fusion_option_set(), "fusion:", got, {{"global.", "search."}, {"smoothing.", "smooth."}, {"fusion.", ""}});
  for (auto it = got.begin(); it != got.end();) {
    // NB: an included set's own exceptions show again under its prefix.
    const bool repeated = it->first.rfind("episode:realism.", 0) == 0 || it->first.rfind("fusion:global.", 0) == 0 ||
                          it->first.rfind("fusion:dwa.", 0) == 0 ||
                          (it->first.rfind("fusion:smoothing.", 0) == 0 && it->first != "fusion:smoothing.enabled") ||
                          it->first.rfind("fusion:fusion.approach.", 0) == 0 ||
                          it->first.rfind("fusion:fusion.recovery.", 0) == 0 ||
                          it->first.rfind("fusion:fusion.tracking.", 0) == 0;
    it = repeated ? got.erase(it) : std::next(it);
  }
  const std::map<std::string, std::string> expected = {
      // DwaOptions (src/local/local_options.cpp): the rollout's and safety options' flat names.
      {"dwa:horizon_s", "rollout.horizon_s"},
      {"dwa:dt_s", "rollout.dt_s"},
      {"dwa:integrator", "rollout.integrator"},
      {"dwa:clearance_cap_m", "safety.clearance_cap_m"},
      {"dwa:safety_margin_m", "safety.safety_margin_m"},
      {"dwa:sweep_margin", "safety.sweep_margin"},
      {"dwa:outside_map_blocked", "safety.outside_map_blocked"},
      {"dwa:static_bound", "safety.static_bound"},
      // ... and the five critics' weights and options under their names of issue 11.
      {"dwa:weights.alpha", "critics.head.weight"},
      {"dwa:weights.beta", "critics.dist.weight"},
      {"dwa:weights.gamma", "critics.vel.weight"},
      {"dwa:weights.delta", "critics.goal.weight"},
      {"dwa:weights.epsilon", "critics.align.weight"},
      {"dwa:heading_reference", "critics.head.reference"},
      {"dwa:velocity_measure", "critics.vel.measure"},
      {"dwa:guidance.progress_weight", "critics.goal.progress_weight"},
      {"dwa:guidance.deviation_weight", "critics.goal.deviation_weight"},
      {"dwa:align.lookahead_m", "critics.align.lookahead_m"},
      {"dwa:align.step_m", "critics.align.step_m"},
      {"dwa:align.cap_m", "critics.align.cap_m"},
      // SearchOptions (src/search/search_options.cpp): Ob's options and reference8's weight.
      {"search:guideline_weight", "reference8.guideline_weight"},
      {"search:improved.ob_radius_m", "improved.ob.truncation_radius_m"},
      {"search:improved.ob_scaling", "improved.ob.scaling"},
      {"search:improved.ob_outside_is_obstacle", "improved.ob.outside_is_obstacle"},
      // RealismOptions (src/sim/realism.cpp): angles in deg over members in rad; slip's group.
      {"realism:pose_noise_deg", "pose_noise_rad"},
      {"realism:drift_deg_per_m", "drift_rad_per_m"},
      {"realism:lidar.fov_deg", "lidar.fov_rad"},
      {"realism:slip.scale_vx", "slip_scale_vx"},
      {"realism:slip.scale_vy", "slip_scale_vy"},
      {"realism:slip.scale_wz", "slip_scale_wz"},
      {"realism:slip.noise_mps", "slip_noise_mps"},
      {"realism:slip.noise_radps", "slip_noise_radps"},
      // EpisodeOptions (src/sim/sim_options.cpp).
      {"episode:goal_heading_tolerance_deg", "goal_heading_tolerance_rad"},
      {"episode:stuck.time_s", "stuck_time_s"},
      {"episode:stuck.min_progress_m", "stuck_min_progress_m"},
      {"episode:dwa_map_resolution_m", "dwa_map.resolution_m"},
      {"episode:dwa_map_native_below_m", "dwa_map.native_below_m"},
      {"episode:dwa_map_max_cells", "dwa_map.max_cells"},
      // FusionOptions (src/fusion/fusion_options.cpp): the override block's flat keys.
      {"fusion:smoothing.enabled", "smoothing"},
      {"fusion:fusion.key_turn_deg", "key_points.turn_deg"},
      {"fusion:fusion.key_spacing_m", "key_points.spacing_m"},
      {"fusion:fusion.inflation_radius_m", "inflation.radius_m"},
      {"fusion:fusion.inflation_margin_m", "inflation.margin_m"},
      {"fusion:fusion.inflation_fallback", "inflation.fallback"},
      {"fusion:fusion.carve_endpoints", "inflation.carve_endpoints"},
  };
  EXPECT_EQ(got, expected);
  for (const auto& [name, path] : got)
    if (!expected.count(name)) ADD_FAILURE() << "not listed: {\"" << name << "\", \"" << path << "\"}";
}

TEST(OptionNames, TheDwaNamesOfIssue24AreTheirMembers) {
  // The names local_options.cpp declared over other members before issue 24.
  for (const char* n : {"samples.vx", "samples.vy", "samples.wz", "samples.snap_zero", "samples.include_brake_sample",
                        "escape.targets.vx", "escape.targets.vy", "escape.targets.wz", "predict_moving"}) {
    const OptionSpec* f = dwa_option_set().find(n);
    ASSERT_NE(f, nullptr) << n;
    EXPECT_EQ(f->path, n);
  }
  DwaOptions o = improved_dwa();
  dwa_option_set().apply(o, {{"samples.vx", 7LL}, {"escape.targets.wz", 5LL}, {"predict_moving", false}});
  EXPECT_EQ(o.samples.vx, 7);
  EXPECT_EQ(o.escape.targets.wz, 5);
  EXPECT_FALSE(o.predict_moving);
}

}  // namespace
}  // namespace chargenav
