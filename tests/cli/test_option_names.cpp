// Issue 24 item 5: every declared name is its member path (OptionSpec::path, recorded by
// the visitor from CHARGENAV_MEMBER), except the exceptions listed here, each with an NB
// beside its declaration saying why. A new field whose name and member differ fails
// until it is listed (and explained). The old names are aliases (OptionSpec::alias):
// every alias sets what its name sets, and giving both is an error naming both.
#include <gtest/gtest.h>

#include <iterator>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "chargenav/core/error.hpp"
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
      // A name in another unit than its member: a conversion, not a rename (the name says
      // the file's unit; the member keeps the library's radians).
      {"realism:pose_noise_deg", "pose_noise_rad"},
      {"realism:drift_deg_per_m", "drift_rad_per_m"},
      {"realism:lidar.fov_deg", "lidar.fov_rad"},
      {"episode:goal_heading_tolerance_deg", "goal_heading_tolerance_rad"},
      // FusionOptions::smoothing, the flag: `smoothing` is the group of smooth's options
      // in the override block, so the flag is that group's `enabled`.
      {"fusion:smoothing.enabled", "smoothing"},
  };
  EXPECT_EQ(got, expected);
  for (const auto& [name, path] : got)
    if (!expected.count(name)) ADD_FAILURE() << "not listed: {\"" << name << "\", \"" << path << "\"}";
}

/// A value of `f` other than `v` that `f` accepts.
OptionValue another_value(const OptionSpec& f, const OptionValue& v) {
  switch (f.kind) {
    case OptionKind::boolean: return !std::get<bool>(v);
    case OptionKind::choice:
      for (const std::string& c : f.choices)
        if (c != std::get<std::string>(v)) return c;
      break;
    case OptionKind::integer: {
      const long long i = std::get<long long>(v);
      return f.bounds.contains(static_cast<double>(i + 1)) ? i + 1 : i - 1;
    }
    case OptionKind::real: {
      const double d = std::get<double>(v);
      for (const double c : {d + 1.0, 0.5 * d, 0.5 * (f.bounds.lo + f.bounds.hi), 1.0, 0.5, 0.25})
        if (c != d && f.bounds.contains(c)) return c;
      break;
    }
  }
  ADD_FAILURE() << f.name << ": no other value";
  return v;
}

/// For every alias of `set`: the alias sets exactly what the name sets (and something
/// other than the reference), and the two together are an error naming both.
template <class T>
int check_aliases(const OptionSet<T>& set) {
  int n = 0;
  const std::vector<std::optional<OptionValue>> ref = set.values(set.reference());
  for (std::size_t i = 0; i < set.fields().size(); ++i) {
    const OptionSpec& f = set.fields()[i];
    if (f.alias.empty()) continue;
    ++n;
    if (!(f.has_member && ref[i])) {
      ADD_FAILURE() << f.name << ": an alias without a member";
      continue;
    }
    EXPECT_EQ(set.find(f.alias), &f) << f.alias;
    const OptionValue v = another_value(f, *ref[i]);
    T by_name = set.reference(), by_alias = set.reference();
    set.apply(by_name, {{f.name, v}});
    set.apply(by_alias, {{f.alias, v}});
    EXPECT_NE(set.values(by_name), ref) << f.name << " changed nothing";
    EXPECT_EQ(set.values(by_alias), set.values(by_name)) << f.alias << " is not " << f.name;
    EXPECT_EQ(set.value(by_alias, f.name), v) << f.name;
    T both = set.reference();
    try {
      set.apply(both, {{f.name, v}, {f.alias, v}}, "x");
      ADD_FAILURE() << f.name << " and " << f.alias << " together: no error";
    } catch (const InvalidInput& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("x." + f.name), std::string::npos) << what;
      EXPECT_NE(what.find("x." + f.alias), std::string::npos) << what;
    }
  }
  return n;
}

TEST(OptionNames, EveryAliasSetsWhatItsNameSetsAndBothTogetherAreAnError) {
  // NB: every set with aliases, and the sets that include them (the aliases under the
  // group prefixes: dwa.weights.alpha, global.guideline_weight, fusion.key_turn_deg, ...).
  EXPECT_GT(check_aliases(dwa_option_set()), 0);
  EXPECT_GT(check_aliases(search_option_set()), 0);
  EXPECT_GT(check_aliases(realism_option_set()), 0);
  EXPECT_GT(check_aliases(episode_option_set()), 0);
  EXPECT_GT(check_aliases(fusion_option_set()), 0);
  EXPECT_EQ(check_aliases(smooth_option_set()) + check_aliases(robot_option_set()) +
                check_aliases(recovery_option_set()) + check_aliases(tracking_option_set()) +
                check_aliases(goal_approach_option_set()),
            0);
}

TEST(OptionNames, TheOldNamesOfIssue24AreTheAliases) {
  EXPECT_EQ(dwa_option_set().find("weights.alpha")->name, "critics.head.weight");
  EXPECT_EQ(dwa_option_set().find("horizon_s")->name, "rollout.horizon_s");
  EXPECT_EQ(fusion_option_set().find("fusion.inflation_radius_m")->name, "fusion.inflation.radius_m");
  EXPECT_EQ(fusion_option_set().find("fusion.key_turn_deg")->name, "fusion.key_points.turn_deg");
  EXPECT_EQ(fusion_option_set().find("fusion.carve_endpoints")->name, "fusion.inflation.carve_endpoints");
  EXPECT_EQ(fusion_option_set().find("global.improved.ob_radius_m")->name, "global.improved.ob.truncation_radius_m");
  EXPECT_EQ(realism_option_set().find("slip.scale_vx")->name, "slip_scale_vx");
  EXPECT_EQ(episode_option_set().find("stuck.time_s")->name, "stuck_time_s");
  EXPECT_EQ(episode_option_set().find("dwa_map_max_cells")->name, "dwa_map.max_cells");
  // The CLI flags and Python's short keywords keep their spelling.
  EXPECT_EQ(search_option_set().find("improved.ob.truncation_radius_m")->cli_flag(""), "--ob-radius-m");
  EXPECT_EQ(search_option_set().find("reference8.guideline_weight")->cli_flag(""), "--guideline-weight");
}

TEST(OptionNames, TheGeneratedDocsListEachAliasBesideItsName) {
  const std::string dwa = options_markdown(dwa_option_set(), kOptionYaml, "dwa");
  EXPECT_NE(dwa.find("| `dwa.critics.head.weight` (also: `dwa.weights.alpha`) |"), std::string::npos) << dwa;
  const std::string fusion = options_markdown(fusion_option_set(), kOptionYaml, "");
  for (const OptionSpec& f : fusion_option_set().fields())
    if (!f.alias.empty() && f.on(kOptionYaml))
      EXPECT_NE(fusion.find("| `" + f.name + "` (also: `" + f.alias + "`) |"), std::string::npos) << f.name;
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
