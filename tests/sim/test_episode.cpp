// Closed-loop episodes: determinism, outcomes, the trace, and the done-when results on
// the shipped scenarios (moving obstacles over 50 seeds, BARN, parking, unknown obstacles).
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>
#include <vector>

#include "chargenav/core/error.hpp"
#include "chargenav/grid/clearance.hpp"
#include "chargenav/sim/episode.hpp"
#include "chargenav/fusion/sensing.hpp"
#include "sim/sim_json.hpp"
#include "sim_test_util.hpp"

namespace chargenav {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

using test::small_room;

/// Runs `fn(seed)` for every seed of [first, first + n) on two threads.
template <class F>
void parallel_seeds(std::uint64_t first, int n, F&& fn) {
  std::atomic<int> next{0};
  auto work = [&] {
    for (int i; (i = next++) < n;) fn(first + static_cast<std::uint64_t>(i), i);
  };
  std::thread a(work), b(work);
  a.join();
  b.join();
}

TEST(Episode, ReachesTheGoalInAnOpenRoom) {
  const Scenario sc = small_room();
  for (const Preset p : {Preset::traditional, Preset::improved}) {
    const EpisodeResult r = run_episode(sc, sc.options(p), 1);
    EXPECT_TRUE(r.success) << to_string(p) << ": " << r.message;
    EXPECT_EQ(r.collisions, 0);
    EXPECT_LE(r.final_goal_distance_m, sc.episode.goal_tolerance_m);
    EXPECT_GT(r.travel_length_m, 9.0 - 1e-9);  // at least the straight-line distance minus the tolerance
    EXPECT_GT(r.min_clearance_m, 0.0);
    EXPECT_GT(r.cycles, 0);
    EXPECT_NEAR(r.travel_time_s, r.cycles * sc.episode.control_period_s, 1e-6 + sc.episode.control_period_s);
  }
}

TEST(Episode, SameSeedGivesTheIdenticalEpisode) {
  const Scenario sc = test::load_shipped("paper_moving.yaml");
  json t1, t2, t3;
  const EpisodeResult a = run_episode(sc, sc.options(Preset::improved), 5, &t1);
  const EpisodeResult b = run_episode(sc, sc.options(Preset::improved), 5, &t2);
  const EpisodeResult c = run_episode(sc, sc.options(Preset::improved), 6, &t3);
  EXPECT_EQ(a.travel_length_m, b.travel_length_m);
  EXPECT_EQ(a.travel_time_s, b.travel_time_s);
  EXPECT_EQ(a.min_clearance_m, b.min_clearance_m);
  EXPECT_EQ(a.replans, b.replans);
  EXPECT_EQ(a.cycles, b.cycles);
  ASSERT_EQ(t1["steps"].size(), t2["steps"].size());
  for (std::size_t i = 0; i < t1["steps"].size(); ++i) {
    json s1 = t1["steps"][i], s2 = t2["steps"][i];
    s1.erase("cycle_time_s");
    s2.erase("cycle_time_s");
    ASSERT_EQ(s1, s2) << "step " << i;
  }
  // Another seed moves the obstacles differently.
  EXPECT_NE(t1["steps"][10]["moving"], t3["steps"][10]["moving"]);
}

TEST(Episode, MovingObstaclesImprovedHasNoCollisionOver50Seeds) {
  const Scenario sc = test::load_shipped("paper_moving.yaml");
  for (const MovingObstacleSpec& m : sc.world->moving) ASSERT_LT(m.speed_max, sc.robot.velocity.vx_max);
  constexpr int n = 50;
  std::vector<EpisodeResult> imp(n), trad(n);
  parallel_seeds(1, n, [&](std::uint64_t seed, int i) {
    imp[static_cast<std::size_t>(i)] = run_episode(sc, sc.options(Preset::improved), seed);
    trad[static_cast<std::size_t>(i)] = run_episode(sc, sc.options(Preset::traditional), seed);
  });
  int ic = 0, tc = 0, ig = 0, tg = 0;
  for (int i = 0; i < n; ++i) {
    ic += imp[i].collisions;
    tc += trad[i].collisions;
    ig += imp[i].outcome == Outcome::goal;
    tg += trad[i].outcome == Outcome::goal;
    EXPECT_EQ(imp[i].collisions, 0) << "improved, seed " << imp[i].seed << ": " << imp[i].message;
  }
  std::printf("[ paper_moving, seeds 1..%d ] improved: %d collisions, %d/%d at the goal; "
              "traditional: %d collisions, %d/%d at the goal\n",
              n, ic, ig, n, tc, tg, n);
  RecordProperty("improved_collisions", ic);
  RecordProperty("traditional_collisions", tc);
  EXPECT_EQ(ic, 0);
}

TEST(Episode, UnknownObstaclesAreSensedAndForceAReplan) {
  const Scenario sc = test::load_shipped("paper_unknown.yaml");
  json trace;
  const EpisodeResult r = run_episode(sc, sc.options(Preset::improved), sc.seed, &trace);
  EXPECT_TRUE(r.success) << r.message;
  EXPECT_GE(r.replans_blocked, 1);
  EXPECT_GT(r.revealed_cells, 0);
  // Every cell revealed at a step was within sensor range of the robot at that step,
  // and only unknown cells are ever revealed.
  const GridMap& m = sc.world->known;
  for (const json& s : trace["steps"]) {
    if (!s.contains("revealed")) continue;
    const Vec2 p{s["pose"][0].get<double>(), s["pose"][1].get<double>()};
    for (const json& c : s["revealed"]) {
      const Cell cell{c[0].get<int>(), c[1].get<int>()};
      EXPECT_TRUE(m.is_free(cell));
      EXPECT_TRUE(cell_in_range(m, cell, p, sc.episode.sensor.range_m + 1e-3));
    }
  }
}

TEST(Episode, BarnImprovedReachesAtLeastNineOfTen) {
  ASSERT_FALSE(test::shared_data_or_fail().empty());
  int ok = 0;
  std::vector<EpisodeResult> rs(10);
  const int ids[10] = {0, 15, 30, 45, 60, 75, 90, 105, 120, 135};
  parallel_seeds(0, 10, [&](std::uint64_t, int i) {
    char b[64];
    std::snprintf(b, sizeof b, "barn/barn_%03d.yaml", ids[i]);
    const Scenario sc = test::load_shipped(b);
    rs[static_cast<std::size_t>(i)] = run_episode(sc, Preset::improved);
  });
  for (int i = 0; i < 10; ++i) {
    ok += rs[i].success;
    std::printf("[ barn_%03d ] improved: %s, %.2f m, %.2f s, min clearance %.3f m\n", ids[i],
                std::string(to_string(rs[i].outcome)).c_str(), rs[i].travel_length_m, rs[i].travel_time_s,
                rs[i].min_clearance_m);
  }
  EXPECT_GE(ok, 9);
}

TEST(Episode, ParkingFacilityImprovedReachesTheChargingSpot) {
  const Scenario sc = test::load_shipped("parking_garage.yaml");
  const EpisodeResult r = run_episode(sc, Preset::improved);
  EXPECT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.collisions, 0);
  EXPECT_LE(r.final_goal_distance_m, sc.episode.goal_tolerance_m);
}

TEST(Episode, ReportedClearanceIsTheMinimumOverTheTrajectory) {
  // Cross-check: the episode's exact minimum static clearance is <= the brute-force
  // distance at every traced pose (it also covers the sub-steps in between).
  const Scenario sc = test::load_shipped("paper_unknown.yaml");
  json trace;
  const EpisodeResult r = run_episode(sc, sc.options(Preset::improved), 1, &trace);
  const GridMap truth = sc.truth();
  const double res = truth.resolution();
  const Vec2 o = truth.origin();
  const double rad = sc.robot.footprint.radius_m;
  ASSERT_EQ(sc.robot.footprint.shape, FootprintShape::circle);
  double brute_min = 1e300;
  for (const json& s : trace["steps"]) {
    const Pose2 p{s["pose"][0].get<double>(), s["pose"][1].get<double>(), s["pose"][2].get<double>()};
    double d = std::min({p.x - o.x - rad, o.x + res * truth.width() - p.x - rad, p.y - o.y - rad,
                         o.y + res * truth.height() - p.y - rad});
    for (int y = 0; y < truth.height(); ++y)
      for (int x = 0; x < truth.width(); ++x)
        if (truth.blocked(Cell{x, y})) {
          const Vec2 lo{o.x + x * res, o.y + y * res};
          d = std::min(d, point_box_distance(p.position(), lo, lo + Vec2{res, res}) - rad);
        }
    brute_min = std::min(brute_min, std::max(0.0, d));
  }
  // The trace rounds poses to 1e-4 m.
  EXPECT_LE(r.min_static_clearance_m, brute_min + 2e-4);
  EXPECT_GE(r.min_static_clearance_m, 0.0);
}

TEST(Episode, OutcomesCollisionTimeoutNoPath) {
  // A fast square driving straight at the robot in a corridor: a collision.
  Scenario sc = small_room();
  MovingObstacleSpec ram;
  ram.shape = ObstacleShape::square;
  ram.size = 0.5;
  ram.motion = MotionKind::ping_pong;
  ram.waypoints = {{5.0, 4.0}, {0.6, 4.0}};
  ram.speed_min = ram.speed_max = 3.0;
  ram.phase = 0.0;
  WorldSpec rammed = *sc.world;
  rammed.moving = {ram};
  sc.set_world(std::move(rammed));
  sc.task.start = Pose2{1.2, 4.0, 0.0};
  const EpisodeResult stop = run_episode(sc, sc.options(Preset::improved), 1);
  EXPECT_EQ(stop.outcome, Outcome::collision);
  EXPECT_EQ(stop.collisions, 1);
  EXPECT_FALSE(stop.success);
  EXPECT_EQ(stop.min_clearance_m, 0.0);
  sc.episode.on_collision = CollisionPolicy::count;
  sc.episode.time_limit_s = 10.0;
  const EpisodeResult count = run_episode(sc, sc.options(Preset::improved), 1);
  EXPECT_GE(count.collisions, 1);
  EXPECT_GT(count.travel_time_s, stop.travel_time_s);
  EXPECT_FALSE(count.success);

  // Timeout.
  Scenario slow = small_room();
  slow.episode.time_limit_s = 2.0;
  const EpisodeResult to = run_episode(slow, slow.options(Preset::improved), 1);
  EXPECT_EQ(to.outcome, Outcome::timeout);
  EXPECT_NEAR(to.travel_time_s, 2.0, 1e-6);

  // No path: the goal walled in.
  Scenario closed = small_room();
  WorldSpec walled = *closed.world;
  for (int y = 0; y < 32; ++y) walled.known.set_blocked(Cell{36, y}, true);
  closed.set_world(std::move(walled));
  const EpisodeResult np = run_episode(closed, closed.options(Preset::improved), 1);
  EXPECT_EQ(np.outcome, Outcome::no_path);
  EXPECT_EQ(np.cycles, 0);
}

TEST(Episode, TraceHoldsEveryStepAndIsWrittenAtomically) {
  const Scenario sc = test::load_shipped("paper_moving.yaml");
  json t;
  TraceOptions to;
  to.max_candidates = 7;
  const EpisodeResult r = run_episode(sc, sc.options(Preset::improved), 2, &t, to);
  EXPECT_EQ(t["schema"], "chargenav-trace/1");
  ASSERT_EQ(static_cast<int>(t["steps"].size()), r.cycles);
  EXPECT_EQ(t["map"]["rows"].size(), static_cast<std::size_t>(sc.world->known.height()));
  EXPECT_GE(t["global_paths"].size(), 1u);
  EXPECT_EQ(t["moving_obstacles"].size(), 4u);
  for (const char* k : {"scenario", "options", "result", "events", "final", "critics"}) EXPECT_TRUE(t.contains(k)) << k;
  for (const json& s : t["steps"]) {
    for (const char* k : {"t", "pose", "twist", "command", "wheels", "target", "moving", "candidates", "dwa_status"})
      ASSERT_TRUE(s.contains(k)) << k;
    EXPECT_EQ(s["wheels"].size(), 4u);  // Mecanum
    EXPECT_LE(s["candidates"].size(), 7u);
    EXPECT_EQ(s["moving"].size(), 4u);
  }
  EXPECT_EQ(t["result"]["success"], r.success);

  const fs::path dir = fs::temp_directory_path() / ("chargenav_trace_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "t.json").string();
  write_json_atomic(path, t);
  std::ifstream in(path);
  EXPECT_EQ(json::parse(in)["steps"].size(), t["steps"].size());
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1u);  // no temporary left behind
  EXPECT_THROW(write_json_atomic((dir / "no" / "such" / "dir.json").string(), t), ParseError);
  fs::remove_all(dir);
}

TEST(Episode, TheTypedTraceAndItsJsonAgree) {
  // The JSON is written only at the edge (sim_json): it holds every typed step and plan,
  // each number the typed value rounded to the trace's decimals.
  const Scenario sc = test::load_shipped("paper_unknown.yaml");
  EpisodeTrace tr;
  const EpisodeResult r = run_episode(sc, sc.options(Preset::improved), 3, &tr);
  const json j = json::parse(episode_trace_json(tr));
  EXPECT_EQ(j, trace_json(tr));
  ASSERT_EQ(j["steps"].size(), tr.steps.size());
  ASSERT_EQ(j["global_paths"].size(), tr.plans.size());
  EXPECT_EQ(j["result"]["cycles"], r.cycles);
  EXPECT_EQ(json::parse(episode_result_json_text(r)), episode_result_json(r));
  const double scale = std::pow(10.0, tr.options.decimals);
  auto rd = [&](double v) { return std::round(v * scale) / scale; };
  for (std::size_t i = 0; i < tr.steps.size(); ++i) {
    const TraceStep& s = tr.steps[i];
    const json& js = j["steps"][i];
    EXPECT_EQ(js["command"][0].get<double>(), rd(s.command.vx));
    EXPECT_EQ(js["pose"][2].get<double>(), rd(s.pose.theta));
    EXPECT_EQ(js["plan_index"].get<std::size_t>(), s.plan_index);
    EXPECT_EQ(js["mode"], std::string(to_string(s.mode)));
    EXPECT_EQ(js["candidates"].size(), s.candidates.size());
    EXPECT_EQ(js.contains("revealed"), !s.revealed.empty());
  }
  for (std::size_t i = 0; i < tr.plans.size(); ++i)
    EXPECT_EQ(j["global_paths"][i]["path"].size(), tr.plans[i].plan.path.size());
  // The re-plans are events too.
  std::size_t replans = 0;
  for (const TraceEvent& e : tr.events) replans += e.type == TraceEvent::Type::replan;
  EXPECT_EQ(replans + 1, tr.plans.size());
}

}  // namespace
}  // namespace chargenav
