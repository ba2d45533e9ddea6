// The fused loop on the ROS maps of data/third_party (data/scenarios/ros/,
// docs/scenarios.md "ROS maps"): the parking robot reaches the charging pose, position
// and heading, without a contact on 20 seeds with the improved preset; the traditional
// preset is printed beside it. Episodes of a scenario run on two threads.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "chargenav/sim/episode.hpp"
#include "chargenav/fusion/sensing.hpp"
#include "sim_test_util.hpp"

namespace chargenav {
namespace {

/// Runs `fn(seed, i)` for every seed of [first, first + n) on two threads.
template <class F>
void on_two_threads(std::uint64_t first, int n, F&& fn) {
  std::atomic<int> next{0};
  auto work = [&] {
    for (int i; (i = next++) < n;) fn(first + static_cast<std::uint64_t>(i), i);
  };
  std::thread a(work), b(work);
  a.join();
  b.join();
}

struct Tally {
  int goal = 0, collisions = 0;
  double sim_s = 0.0, wall_s = 0.0, plan_s = 0.0, max_heading_err = 0.0, max_goal_dist = 0.0;
};

Tally run_seeds(const Scenario& sc, Preset p, int n, std::vector<EpisodeResult>& out) {
  out.assign(static_cast<std::size_t>(n), EpisodeResult{});
  on_two_threads(1, n, [&](std::uint64_t seed, int i) { out[static_cast<std::size_t>(i)] = run_episode(sc, sc.options(p), seed); });
  Tally t;
  for (const EpisodeResult& r : out) {
    t.goal += r.success;
    t.collisions += r.collisions;
    t.sim_s += r.travel_time_s;
    t.wall_s += r.wall_time_s;
    t.plan_s = std::max(t.plan_s, r.initial_plan_time_s);
    if (r.success) {
      t.max_heading_err = std::max(t.max_heading_err, r.final_heading_error_rad);
      t.max_goal_dist = std::max(t.max_goal_dist, r.final_goal_distance_m);
    }
  }
  return t;
}

void print(const char* name, const char* preset, const Tally& t, int n) {
  std::printf("[ ros/%s, seeds 1..%d ] %s: %d/%d at the goal pose, %d collisions, worst final %.3f m / %.2f deg, "
              "simulated %.1f s in %.2f s wall (%.0fx real time), initial plan <= %.3f s\n",
              name, n, preset, t.goal, n, t.collisions, t.max_goal_dist, t.max_heading_err * 180.0 / 3.14159265358979,
              t.sim_s, t.wall_s, t.wall_s > 0 ? t.sim_s / t.wall_s : 0.0, t.plan_s);
}

class RosScenario : public ::testing::TestWithParam<const char*> {};

TEST_P(RosScenario, ImprovedReachesTheGoalPoseWithoutContactOn20Seeds) {
  ASSERT_FALSE(test::shared_data_or_fail().empty());
  const std::string name = GetParam();
  const Scenario sc = test::load_shipped("ros/" + name + ".yaml");
  // The scenario is what the task asks for: a 0.05 m ROS map read natively by the DWA,
  // the parking robot, moving obstacles, one unknown obstacle, a goal heading.
  EXPECT_NEAR(sc.world->known.resolution(), 0.05, 1e-12);
  EXPECT_EQ(dwa_map_factor(sc.world->known, sc.episode.dwa_map), 1);
  EXPECT_EQ(sc.robot.kind, DriveKind::mecanum);
  EXPECT_GE(sc.world->moving.size(), 2u);
  EXPECT_LE(sc.world->moving.size(), 4u);
  EXPECT_FALSE(sc.world->unknown_cells.empty());
  EXPECT_TRUE(sc.task.goal_heading);
  constexpr int n = 20;
  std::vector<EpisodeResult> imp, trad;
  const Tally ti = run_seeds(sc, Preset::improved, n, imp);
  const Tally tt = run_seeds(sc, Preset::traditional, n, trad);
  print(name.c_str(), "improved", ti, n);
  print(name.c_str(), "traditional", tt, n);
  for (const EpisodeResult& r : imp) {
    EXPECT_TRUE(r.success) << name << " improved, seed " << r.seed << ": " << r.message;
    EXPECT_EQ(r.collisions, 0) << name << " improved, seed " << r.seed;
    if (r.success) {
      EXPECT_LE(r.final_goal_distance_m, sc.episode.goal_tolerance_m);
      EXPECT_LE(r.final_heading_error_rad, sc.episode.goal_heading_tolerance_rad);
    }
  }
  RecordProperty("improved_goal", ti.goal);
  RecordProperty("traditional_goal", tt.goal);
}

// One seed of each preset: the episode path on a 0.05 m ROS map, cheap enough for the
// sanitizer run (scripts/sanitize.sh leaves the 20-seed batch above to the Release suite).
TEST_P(RosScenario, OneSeedOfEachPreset) {
  ASSERT_FALSE(test::shared_data_or_fail().empty());
  const Scenario sc = test::load_shipped(std::string("ros/") + GetParam() + ".yaml");
  const EpisodeResult imp = run_episode(sc, sc.options(Preset::improved), 1);
  EXPECT_TRUE(imp.success) << imp.message;
  EXPECT_EQ(imp.collisions, 0);
  EXPECT_GT(imp.travel_time_s, 0.0);
  const EpisodeResult trad = run_episode(sc, sc.options(Preset::traditional), 1);
  EXPECT_TRUE(std::isfinite(trad.travel_time_s));
  EXPECT_GE(trad.collisions, 0);
}

INSTANTIATE_TEST_SUITE_P(Maps, RosScenario, ::testing::Values("depot", "smoothers_world", "map_circular", "tb3_sandbox"));

}  // namespace
}  // namespace chargenav
