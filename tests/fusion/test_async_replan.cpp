// Re-planning off the control cycle (ReplanOptions::mode, fusion.hpp ReplanMode;
// issue 24, "re-planning runs synchronously inside step"): next_cycle is deterministic
// and reaches the goal as often as sync on paper_moving; under next_cycle and background
// the step that triggers a re-plan returns while the planner is still running (a planner
// that blocks until the test releases it); destruction during a running plan joins it.
#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "chargenav/core/result_fields.hpp"
#include "chargenav/fusion/fused_controller.hpp"
#include "chargenav/fusion/global_planner.hpp"
#include "chargenav/robot/motion.hpp"
#include "chargenav/sim/episode.hpp"
#include "chargenav/sim/scenario.hpp"

namespace chargenav {
namespace {

/// A 12 x 8 m empty room; start (1, 4), goal (11, 4).
GridMap room() { return GridMap(120, 80, 0.1); }

ControllerGoal room_goal() {
  ControllerGoal g;
  g.pose = Pose2{11.0, 4.0, 0.0};
  g.tolerance_m = 0.2;
  return g;
}

/// A 0.6 x 0.6 m box of cells centred on (x, y): on the straight path, it blocks it.
std::vector<Cell> box_at(const GridMap& g, double x, double y) {
  std::vector<Cell> cells;
  const Cell lo = g.world_to_cell(Vec2{x - 0.3, y - 0.3}), hi = g.world_to_cell(Vec2{x + 0.3, y + 0.3});
  for (int cy = lo.y; cy <= hi.y; ++cy)
    for (int cx = lo.x; cx <= hi.x; ++cx) cells.push_back(Cell{cx, cy});
  return cells;
}

/// The built-in planner, except that every call after the first waits until the test
/// releases it (a latch), recording what happened in order.
class LatchPlanner final : public GlobalPlanner {
 public:
  GlobalPlan plan(const GlobalPlanRequest& r) override {
    std::unique_lock lk(m_);
    if (calls_++ > 0) {
      entered_ = true;
      cv_.notify_all();
      // NB: a safety bound so a controller that waits for its planner fails the test
      // instead of hanging it; the test releases the latch long before.
      released_in_time_ = cv_.wait_for(lk, std::chrono::seconds(60), [&] { return released_; });
    }
    lk.unlock();
    GlobalPlan gp = builtin_.plan(r);
    note("plan returned");
    return gp;
  }
  void wait_entered() {
    std::unique_lock lk(m_);
    cv_.wait(lk, [&] { return entered_; });
  }
  void release() {
    const std::lock_guard lk(m_);
    released_ = true;
    cv_.notify_all();
  }
  bool released() {
    const std::lock_guard lk(m_);
    return released_;
  }
  void note(const std::string& what) {
    const std::lock_guard lk(log_m_);
    log_.push_back(what);
  }
  std::vector<std::string> log() {
    const std::lock_guard lk(log_m_);
    return log_;
  }
  bool released_in_time() {
    const std::lock_guard lk(m_);
    return released_in_time_;
  }

 private:
  PipelineGlobalPlanner builtin_;
  std::mutex m_, log_m_;
  std::condition_variable cv_;
  int calls_ = 0;
  bool entered_ = false, released_ = false, released_in_time_ = true;
  std::vector<std::string> log_;
};

FusionOptions with_mode(ReplanMode m) {
  FusionOptions o = fusion_preset(Preset::improved, 0.1);
  o.replan.mode = m;
  return o;
}

/// The robot of the room, moved by the commands exactly.
struct Robot {
  Pose2 pose{1.0, 4.0, 0.0};
  Twist2 twist{};
  double t = 0.0;
  Pose2 stepped{};  ///< the pose of the last step
  ControlStep step(FusedController& ctl, const Perception& p = {}) {
    stepped = pose;
    const ControlStep s = ctl.step(t, pose, twist, p);
    twist = accelerate_toward(ctl.robot(), twist, s.command, 0.1);
    pose = integrate_twist(pose, twist, 0.1);
    t += 0.1;
    return s;
  }
};

TEST(AsyncReplan, TheTriggeringStepReturnsBeforeThePlanIsDone) {
  for (const ReplanMode mode : {ReplanMode::next_cycle, ReplanMode::background}) {
    SCOPED_TRACE(std::string(to_string(mode)));
    LatchPlanner planner;
    FusedController ctl(default_mecanum_robot(), with_mode(mode), room(), room_goal(), {.control_period_s = 0.1});
    ctl.set_global_planner(&planner);
    Robot r;
    ASSERT_TRUE(ctl.start(0.0, r.pose));
    for (int i = 0; i < 5; ++i) r.step(ctl);
    const std::vector<Cell> box = box_at(ctl.known_map().grid(), 9.0, 4.0);
    const Pose2 at_trigger = r.pose;
    const ControlStep s = r.step(ctl, Perception{.obstacle_cells = box});
    // The planner is blocked on the latch, and step() has returned.
    EXPECT_FALSE(planner.released());
    EXPECT_TRUE(s.replan_started);
    EXPECT_FALSE(s.replanned);
    EXPECT_EQ(s.replan_reason, PlanReason::blocked);
    EXPECT_TRUE(ctl.replan_pending());
    EXPECT_TRUE(ctl.plan().path.back().y == 4.0);  // still the old plan
    planner.wait_entered();
    if (mode == ReplanMode::background) {
      // Steps go on on the old path while the plan runs: the robot drives on, > 2 m,
      // further than the path tracking's own search window reaches.
      for (int i = 0; i < 35; ++i) {
        const ControlStep b = r.step(ctl);
        EXPECT_FALSE(b.replanned);
        EXPECT_FALSE(b.replan_started);
      }
    }
    planner.release();
    bool adopted = false;
    ControlStep a;
    for (int i = 0; i < 2000 && !adopted; ++i) {
      a = r.step(ctl);
      adopted = a.replanned;
      if (!adopted) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    ASSERT_TRUE(adopted);
    // The plan started where the robot was at the trigger; the adopting step tracks it
    // from where the robot is now (its projection, the key point ahead of it).
    EXPECT_LT(distance(ctl.path().point_at(a.path_s), r.stepped.position()), 0.3);
    EXPECT_GE(ctl.plan().key_points[a.key_index].s, a.path_s - 1e-9);
    if (mode == ReplanMode::background) EXPECT_GT(distance(at_trigger.position(), r.stepped.position()), 2.5);
    if (mode == ReplanMode::next_cycle) EXPECT_EQ(planner.log().size(), 2u);  // the start's, the re-plan's
    EXPECT_TRUE(planner.released_in_time());
    EXPECT_FALSE(ctl.replan_pending());
    // The new path goes round the box.
    double off = 0.0;
    for (const Vec2& q : ctl.plan().path) off = std::max(off, std::abs(q.y - 4.0));
    EXPECT_GT(off, 0.5);
    // ... and the robot gets to the goal on it.
    for (int i = 0; i < 600 && !ctl.goal_reached(r.pose); ++i) r.step(ctl);
    EXPECT_TRUE(ctl.goal_reached(r.pose));
  }
}

TEST(AsyncReplan, DestructionDuringARunningPlanJoinsIt) {
  LatchPlanner planner;
  auto ctl = std::make_unique<FusedController>(default_mecanum_robot(), with_mode(ReplanMode::background), room(),
                                               room_goal(), ControllerSetup{.control_period_s = 0.1});
  ctl->set_global_planner(&planner);
  Robot r;
  ASSERT_TRUE(ctl->start(0.0, r.pose));
  r.step(*ctl);
  const std::vector<Cell> box = box_at(ctl->known_map().grid(), 4.0, 4.0);
  ASSERT_TRUE(r.step(*ctl, Perception{.obstacle_cells = box}).replan_started);
  planner.wait_entered();
  std::thread destroy([&] {
    ctl.reset();
    planner.note("destroyed");
  });
  // NB: no timing is asserted: the pause only gives a destructor that does not wait
  // for the plan the chance to finish first and fail the order below.
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  planner.release();
  destroy.join();
  EXPECT_EQ(planner.log(), (std::vector<std::string>{"plan returned", "plan returned", "destroyed"}));  // start's, the re-plan's);
}

TEST(AsyncReplan, APlannerErrorIsThrownByTheStepThatAdoptsIt) {
  struct Throws final : GlobalPlanner {
    PipelineGlobalPlanner builtin;
    int calls = 0;
    GlobalPlan plan(const GlobalPlanRequest& r) override {
      if (calls++ > 0) throw std::runtime_error("planner broke");
      return builtin.plan(r);
    }
  } planner;
  FusedController ctl(default_mecanum_robot(), with_mode(ReplanMode::next_cycle), room(), room_goal(),
                      {.control_period_s = 0.1});
  ctl.set_global_planner(&planner);
  Robot r;
  ASSERT_TRUE(ctl.start(0.0, r.pose));
  const std::vector<Cell> box = box_at(ctl.known_map().grid(), 4.0, 4.0);
  EXPECT_TRUE(r.step(ctl, Perception{.obstacle_cells = box}).replan_started);
  EXPECT_THROW(r.step(ctl), std::runtime_error);
  EXPECT_FALSE(ctl.replan_pending());
}

/// Every reported field of an episode except the wall-clock ones, as text.
std::string deterministic_fields(const EpisodeResult& e) {
  std::string out;
  for_each_field(e, [&](std::string_view name, const auto& v) {
    if (name.find("time_mean") != std::string_view::npos || name.find("time_max") != std::string_view::npos ||
        name.find("plan_time") != std::string_view::npos || name == "wall_time_s" || name == "realtime_factor")
      return;
    out += std::string(name) + "=";
    using V = std::decay_t<decltype(v)>;
    if constexpr (std::is_same_v<V, OrNull>) out += std::to_string(v.value);
    else if constexpr (std::is_same_v<V, std::string_view>) out += std::string(v);
    else out += std::to_string(v);
    out += ";";
  });
  return out;
}

/// Over 20 seeds of `file`: how often sync and next_cycle reach the goal, next_cycle's
/// re-plans, and whether next_cycle gave the same episode twice for the first 3 seeds.
struct Outcomes {
  int ok_sync = 0, ok_next = 0, replans_next = 0;
};
Outcomes outcomes(const std::string& file) {
  const Scenario sc = load_scenario(std::string(CHARGENAV_SOURCE_DIR) + "/data/scenarios/" + file);
  const FusionOptions sync = sc.options(Preset::improved);
  FusionOptions next = sync;
  next.replan.mode = ReplanMode::next_cycle;
  Outcomes o;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const EpisodeResult a = run_episode(sc, sync, seed);
    const EpisodeResult b = run_episode(sc, next, seed);
    o.ok_sync += a.success;
    o.ok_next += b.success;
    o.replans_next += b.replans;
    if (seed <= 3) {  // the same seed again: the same episode, field by field
      const EpisodeResult c = run_episode(sc, next, seed);
      EXPECT_EQ(deterministic_fields(b), deterministic_fields(c)) << file << " seed " << seed;
    }
  }
  return o;
}

TEST(AsyncReplan, NextCycleIsDeterministicAndReachesTheGoalAsOftenAsSync) {
  // paper_moving (moving obstacles, nothing unknown: no re-plan there) and
  // paper_unknown (unknown static obstacles: re-plans, which next_cycle adopts a cycle late).
  const Outcomes moving = outcomes("paper_moving.yaml");
  EXPECT_EQ(moving.ok_next, moving.ok_sync);
  EXPECT_GE(moving.ok_sync, 18);
  const Outcomes unknown = outcomes("paper_unknown.yaml");
  EXPECT_GT(unknown.replans_next, 0);  // the mode was exercised
  EXPECT_EQ(unknown.ok_next, unknown.ok_sync);
  EXPECT_GE(unknown.ok_sync, 18);
}

}  // namespace
}  // namespace chargenav
