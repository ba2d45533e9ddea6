// The FusedController outside the simulator: a hand-written loop (its own sensing of
// the unknown cells, its own physics, the moving obstacles the episode saw) drives the
// same controller as run_episode() and must get exactly the episode's commands; the
// known map's add_obstacles() independent of order and repeats; the controller's errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <vector>

#include "chargenav/core/error.hpp"
#include "chargenav/core/random.hpp"
#include "chargenav/robot/motion.hpp"
#include "chargenav/sim/episode.hpp"
#include "chargenav/fusion/fused_controller.hpp"
#include "chargenav/fusion/sensing.hpp"
#include "sim_test_util.hpp"

namespace chargenav {
namespace {

/// Counts what the controller shows its observer.
struct CountingObserver : FusedControllerObserver {
  int plans = 0, steps = 0;
  std::vector<Twist2> commands;
  void on_plan(double, PlanReason, const GlobalPlan&) override { ++plans; }
  void on_step(double, const Pose2&, const Twist2&, const ControlStep& s, const DwaResult& d) override {
    ++steps;
    commands.push_back(s.command);
    EXPECT_EQ(s.command.vx, d.command.vx);
  }
};

/// A 12 x 8 m room at 0.25 m with a wall, a rectangular Mecanum robot and a goal with a
/// heading (so the final approach and the rotation in place run too).
Scenario room_with_heading() {
  Scenario sc;
  sc.name = "room_with_heading";
  WorldSpec w;
  w.known = GridMap(48, 32, 0.25);
  for (int y = 8; y < 24; ++y) w.known.set_blocked(Cell{24, y}, true);
  for (int x = 30; x < 34; ++x) w.unknown_cells.push_back(Cell{x, 16});
  sc.set_world(std::move(w));
  sc.robot = default_mecanum_robot();
  sc.task = Task{Pose2{1.5, 4.0, 0.0}, Pose2{10.5, 6.0, 1.2}, /*goal_heading=*/true};
  sc.episode.time_limit_s = 60.0;
  return sc;
}

/// Drives a FusedController over the episode `tr` recorded: sensing by hand (every
/// unknown cell within range, cell_in_range), the moving obstacles the episode saw,
/// the physics by hand (accelerate_toward, integrate_twist). Checks every step's pose
/// and command against the episode's, exactly.
void replay_by_hand(const Scenario& sc, const FusionOptions& opt_in, const EpisodeTrace& tr, const std::string& what) {
  const EpisodeOptions& eo = sc.episode;
  FusionOptions opt = opt_in;
  opt.dwa.control_period_s = eo.control_period_s;
  FusedController ctl(sc.robot, opt, sc.world->known,
                      ControllerGoal{sc.task.goal, sc.task.goal_heading, eo.goal_tolerance_m, eo.goal_heading_tolerance_rad},
                      ControllerSetup{.control_period_s = eo.control_period_s, .dwa_map = eo.dwa_map});
  CountingObserver counter;
  ctl.set_observer(&counter);
  std::vector<Cell> pending(sc.world->unknown_cells.begin(), sc.world->unknown_cells.end());
  auto sense = [&](Vec2 at) {
    std::vector<Cell> seen, keep;
    for (const Cell& c : pending) (cell_in_range(sc.world->known, c, at, eo.sensor.range_m) ? seen : keep).push_back(c);
    pending = keep;
    // The episode's sensor reports cells in row-major order; the controller must not care.
    std::sort(seen.begin(), seen.end(), [](Cell a, Cell b) { return a.y != b.y ? a.y < b.y : a.x < b.x; });
    return seen;
  };
  Pose2 pose = sc.task.start;
  Twist2 twist{};
  double t = 0.0;
  const std::vector<Cell> first = sense(pose.position());
  ASSERT_TRUE(ctl.start(0.0, pose, Perception{first, {}})) << what;
  const double T = eo.control_period_s, h = T / eo.physics_substeps;
  std::size_t i = 0;
  for (; i < tr.steps.size(); ++i) {
    const TraceStep& ref = tr.steps[i];
    ASSERT_FALSE(ctl.goal_reached(pose)) << what << " step " << i;
    ASSERT_EQ(pose.x, ref.pose.x) << what << " step " << i;
    ASSERT_EQ(pose.y, ref.pose.y) << what << " step " << i;
    ASSERT_EQ(pose.theta, ref.pose.theta) << what << " step " << i;
    const std::vector<Cell> cells = sense(pose.position());
    std::vector<MovingObstacle> seen;
    for (const int k : ref.seen) seen.push_back(ref.moving[static_cast<std::size_t>(k)]);
    const ControlStep s = ctl.step(t, pose, twist, Perception{cells, seen});
    ASSERT_EQ(s.command.vx, ref.command.vx) << what << " step " << i;
    ASSERT_EQ(s.command.vy, ref.command.vy) << what << " step " << i;
    ASSERT_EQ(s.command.wz, ref.command.wz) << what << " step " << i;
    EXPECT_EQ(s.mode, ref.mode) << what << " step " << i;
    EXPECT_EQ(s.key_index, ref.key_index) << what << " step " << i;
    for (int k = 0; k < eo.physics_substeps; ++k) {
      if (eo.actuation == Actuation::ramp) twist = accelerate_toward(sc.robot, twist, s.command, h);
      else if (k == 0) twist = accelerate_toward(sc.robot, twist, s.command, T);
      if (!sc.robot.holonomic()) twist.vy = 0.0;
      pose = integrate_twist(pose, twist, h);
      t += h;
      if (ctl.goal_reached(pose)) break;
    }
  }
  EXPECT_EQ(counter.steps, static_cast<int>(tr.steps.size())) << what;
  EXPECT_EQ(counter.plans, static_cast<int>(tr.plans.size())) << what;
  if (tr.result.outcome == Outcome::goal) {
    EXPECT_TRUE(ctl.goal_reached(pose)) << what;
    EXPECT_EQ(pose.x, tr.final_pose.x) << what;
    EXPECT_EQ(pose.y, tr.final_pose.y) << what;
  }
}

/// Runs the episode of `sc` under each preset of `presets`, replays it by hand, and
/// returns the episodes' results.
std::vector<EpisodeResult> episode_and_replay(const Scenario& sc, std::initializer_list<Preset> presets,
                                              int* moving_seen = nullptr) {
  std::vector<EpisodeResult> out;
  for (const Preset p : presets) {
    EpisodeTrace tr;
    out.push_back(run_episode(sc, sc.options(p), sc.seed, &tr));
    EXPECT_EQ(static_cast<int>(tr.steps.size()), out.back().cycles);
    if (moving_seen != nullptr)
      for (const TraceStep& s : tr.steps) *moving_seen += static_cast<int>(s.seen.size());
    replay_by_hand(sc, sc.options(p), tr, sc.name + "/" + std::string(to_string(p)));
  }
  return out;
}

TEST(FusedController, AHandWrittenLoopGetsTheEpisodesCommandsWithUnknownObstacles) {
  // paper_unknown: unknown cells revealed on the way force re-plans (blocked); the
  // traditional preset then makes no progress and re-plans for that too, until stuck.
  int blocked = 0, no_progress = 0;
  for (const EpisodeResult& r :
       episode_and_replay(test::load_shipped("paper_unknown.yaml"), {Preset::traditional, Preset::improved})) {
    blocked += r.replans_blocked;
    no_progress += r.replans_no_progress;
  }
  EXPECT_GT(blocked, 0);
  EXPECT_GT(no_progress, 0);
}

TEST(FusedController, AHandWrittenLoopGetsTheEpisodesCommandsWithMovingObstacles) {
  // paper_moving: the moving obstacles the episode's sensor saw reach the DWA.
  int seen = 0;
  (void)episode_and_replay(test::load_shipped("paper_moving.yaml"), {Preset::improved}, &seen);
  EXPECT_GT(seen, 0);
}

TEST(FusedController, AHandWrittenLoopGetsTheEpisodesCommandsInTheFinalApproach) {
  // A goal with a heading: the straight approach and the rotation in place drive too.
  int approach = 0, rotate = 0;
  for (const EpisodeResult& r : episode_and_replay(room_with_heading(), {Preset::traditional, Preset::improved})) {
    EXPECT_EQ(r.outcome, Outcome::goal) << r.message;
    approach += r.approach_cycles;
    rotate += r.rotate_cycles;
  }
  EXPECT_GT(approach, 0);
  EXPECT_GT(rotate, 0);
}

TEST(FusedController, AnObserverDoesNotChangeTheCommands) {
  const Scenario sc = test::load_shipped("paper_unknown.yaml");
  FusionOptions opt = sc.options(Preset::improved);
  opt.dwa.control_period_s = sc.episode.control_period_s;
  const ControllerGoal goal{sc.task.goal, false, sc.episode.goal_tolerance_m, sc.episode.goal_heading_tolerance_rad};
  auto drive = [&](FusedControllerObserver* obs) {
    FusedController ctl(sc.robot, opt, sc.truth(), goal, ControllerSetup{.control_period_s = opt.dwa.control_period_s, .dwa_factor = 1});  // the whole map known: no sensing
    ctl.set_observer(obs);
    EXPECT_TRUE(ctl.start(0.0, sc.task.start));
    std::vector<Twist2> out;
    Pose2 pose = sc.task.start;
    Twist2 twist{};
    for (int i = 0; i < 60 && !ctl.goal_reached(pose); ++i) {
      const ControlStep s = ctl.step(0.1 * i, pose, twist);
      out.push_back(s.command);
      twist = accelerate_toward(sc.robot, twist, s.command, 0.1);
      pose = integrate_twist(pose, twist, 0.1);
    }
    return out;
  };
  CountingObserver counter;
  const std::vector<Twist2> plain = drive(nullptr), observed = drive(&counter);
  ASSERT_EQ(plain.size(), observed.size());
  ASSERT_EQ(counter.commands.size(), plain.size());
  for (std::size_t i = 0; i < plain.size(); ++i) {
    EXPECT_EQ(plain[i].vx, observed[i].vx);
    EXPECT_EQ(plain[i].wz, observed[i].wz);
    EXPECT_EQ(counter.commands[i].vx, plain[i].vx);
  }
  EXPECT_EQ(counter.plans, 1);
}

TEST(FusedController, AddObstaclesDoesNotDependOnOrderOrRepeats) {
  // 200 seeded random maps: a KnownMap fed the cells the ideal sensor reveals in a
  // shuffled order, with repeats, equals one fed them as revealed, fields included.
  Rng rng(11);
  for (int m = 0; m < 200; ++m) {
    const int w = 8 + static_cast<int>(rng.uniform_int(0, 20)), hgt = 8 + static_cast<int>(rng.uniform_int(0, 20));
    const GridMap truth = test::random_map(rng, w, hgt, 0.5, 0.2);
    GridMap known = truth;
    for (int y = 0; y < hgt; ++y)
      for (int x = 0; x < w; ++x)
        if (rng.bernoulli(0.5)) known.set_blocked(Cell{x, y}, false);
    const int k = m % 3 + 1;
    KnownMap a(known, k), b(known, k);
    UnknownObstacleSensor sensor(known, truth);
    std::size_t unknown = 0;
    for (int y = 0; y < hgt; ++y)
      for (int x = 0; x < w; ++x) unknown += truth.blocked(Cell{x, y}) && known.is_free(Cell{x, y});
    ASSERT_EQ(sensor.pending(), unknown) << "map " << m;
    std::size_t revealed = 0;
    for (int s = 0; s < 4; ++s) {
      const Vec2 at{rng.uniform(0.0, w * 0.5), rng.uniform(0.0, hgt * 0.5)};
      const double range = rng.uniform(0.5, 4.0);
      std::vector<Cell> cells;
      for (const Cell& c : sensor.sense(at, range)) cells.push_back(c);
      revealed += cells.size();
      const auto ra = a.add_obstacles(cells);
      ASSERT_EQ(std::vector<Cell>(ra.begin(), ra.end()), cells) << "map " << m;  // all were free
      std::vector<Cell> fed = cells;
      if (!fed.empty()) fed.push_back(fed.front());  // a repeat is skipped
      for (std::size_t i = fed.size(); i > 1; --i) std::swap(fed[i - 1], fed[static_cast<std::size_t>(rng.uniform_int(0, static_cast<std::int64_t>(i) - 1))]);
      const auto rb = b.add_obstacles(fed);
      ASSERT_EQ(rb.size(), cells.size()) << "map " << m;
      ASSERT_TRUE(a.grid() == b.grid()) << "map " << m;
      ASSERT_EQ(a.version(), b.version()) << "map " << m;
      ASSERT_TRUE(a.dwa_grid() == b.dwa_grid()) << "map " << m;
      ASSERT_EQ(a.dwa_field().values(), b.dwa_field().values()) << "map " << m;
      if (s % 2 == 1) ASSERT_EQ(a.update_field().values(), b.update_field().values()) << "map " << m;
    }
    EXPECT_EQ(sensor.pending(), unknown - revealed) << "map " << m;
  }
}

TEST(FusedController, RefusesBadUseWithClearErrors) {
  const Scenario sc = room_with_heading();
  FusionOptions opt = sc.options(Preset::improved);
  const ControllerGoal goal{sc.task.goal, true, 0.3, 0.2};
  const ControllerSetup setup{.control_period_s = opt.dwa.control_period_s, .dwa_factor = 1};
  FusedController ctl(sc.robot, opt, sc.world->known, goal, setup);
  EXPECT_THROW((void)ctl.step(0.0, sc.task.start, Twist2{}), std::logic_error);  // no plan yet
  const Cell off[] = {Cell{48, 3}};
  try {
    (void)ctl.start(0.0, sc.task.start, Perception{off, {}});
    ADD_FAILURE() << "an obstacle cell off the map was accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("(48, 3)"), std::string::npos) << e.what();
  }
  // A walled-in goal: start() finds no path and says so; step() still refuses.
  GridMap closed = sc.world->known;
  for (int y = 0; y < closed.height(); ++y) closed.set_blocked(Cell{36, y}, true);
  FusedController shut(sc.robot, opt, closed, goal, setup);
  EXPECT_FALSE(shut.start(0.0, sc.task.start));
  EXPECT_FALSE(shut.plan().message.empty());
  EXPECT_THROW((void)shut.step(0.0, sc.task.start, Twist2{}), std::logic_error);
  ControllerGoal bad = goal;
  bad.tolerance_m = 0.0;
  EXPECT_THROW(FusedController(sc.robot, opt, sc.world->known, bad, setup), InvalidInput);
  bad = goal;
  bad.pose.x = std::nan("");
  EXPECT_THROW(FusedController(sc.robot, opt, sc.world->known, bad, setup), InvalidInput);
}

}  // namespace
}  // namespace chargenav
