// User critics (local/user_critic.hpp, DwaPlanner::add_critic): a critic from outside
// the library changes the choice, sees every rollout pose of every candidate (on the
// batch path too), is called once per cycle, and with weight 0 changes nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "chargenav/core/error.hpp"
#include "chargenav/grid/fields.hpp"
#include "chargenav/local/dwa.hpp"
#include "chargenav/local/user_critic.hpp"

using namespace chargenav;

namespace {

/// Penalises lateral speed: raw = -|vy| (signed: the sum normalisation shifts it).
struct LateralSpeed {
  void score(const CriticBatch& b, const CriticContext&, std::span<double> raw) const {
    for (std::size_t i = 0; i < b.size(); ++i) raw[i] = -std::abs(b.twists[i].vy);
  }
};

/// Records what it was given (shared with the test through the pointer).
struct Recorder {
  struct Log {
    int prepares = 0, scores = 0;
    std::vector<Pose2> poses;
    std::vector<Twist2> twists;
    int per_rollout = 0;
  };
  std::shared_ptr<Log> log = std::make_shared<Log>();
  void prepare(const CriticContext&) { ++log->prepares; }
  void score(const CriticBatch& b, const CriticContext&, std::span<double> raw) {
    ++log->scores;
    log->poses.assign(b.poses.begin(), b.poses.end());
    log->twists.assign(b.twists.begin(), b.twists.end());
    log->per_rollout = b.poses_per_rollout;
    for (double& r : raw) r = 0.0;
  }
};

/// A 10 x 6 m room at 0.05 m with a 1 m box between the robot and its target: the
/// improved DWA strafes around it (the scene of examples/custom_critic.cpp).
struct Scene {
  GridMap map{200, 120, 0.05};
  DistanceField field;
  std::vector<MovingObstacle> moving;
  Scene() {
    for (int y = 50; y < 70; ++y)
      for (int x = 80; x < 100; ++x) map.set_blocked(Cell{x, y});
    field = DistanceField::compute(map);
    MovingObstacle walker;
    walker.position = Vec2{5.5, 1.5};
    walker.velocity = Vec2{-0.4, 0.2};
    walker.size = 0.2;
    moving.push_back(walker);
  }
  DwaContext context() const {
    DwaContext ctx;
    ctx.pose = Pose2{2.8, 3.0, 0.0};
    ctx.velocity = Twist2{0.3, 0.2, 0.0};
    ctx.local_target = Vec2{8.0, 3.0};
    ctx.obstacles = ObstacleView{&map, &field, moving};
    return ctx;
  }
};

double chosen_abs_vy(const DwaResult& r) {
  EXPECT_EQ(r.status, DwaStatus::ok);
  return r.chosen >= 0 ? std::abs(r.candidates[static_cast<std::size_t>(r.chosen)].twist.vy) : -1.0;
}

}  // namespace

TEST(UserCritic, RaisingALateralSpeedPenaltyLowersTheChosenLateralSpeed) {
  const Scene scene;
  const DwaContext ctx = scene.context();
  DwaPlanner plain(default_mecanum_robot(), improved_dwa());
  const double vy_builtin = chosen_abs_vy(plain.plan(ctx));
  ASSERT_GT(vy_builtin, 0.05) << "the scene must make the built-in set strafe";
  double previous = vy_builtin;
  for (double w : {0.05, 0.2, 1.0, 5.0}) {
    DwaPlanner p(default_mecanum_robot(), improved_dwa());
    p.add_critic(UserCritic({"lateral_speed", w, true}, LateralSpeed{}));
    const double vy = chosen_abs_vy(p.plan(ctx));
    EXPECT_LE(vy, previous + 1e-12) << "weight " << w;
    previous = vy;
  }
  EXPECT_LT(previous, 0.5 * vy_builtin);
}

TEST(UserCritic, WeightZeroLeavesEveryScoreAndTheChoiceAsTheBuiltInSets) {
  const Scene scene;
  const DwaContext ctx = scene.context();
  for (Integrator integrator : {Integrator::euler, Integrator::exact}) {  // the batch path and the reference one
    DwaOptions o = improved_dwa();
    o.rollout.integrator = integrator;
    DwaPlanner plain(default_mecanum_robot(), o);
    DwaPlanner with(default_mecanum_robot(), o);
    with.add_critic(UserCritic({"lateral_speed", 0.0, true}, LateralSpeed{}));
    for (int cycle = 0; cycle < 2; ++cycle) {
      const DwaResult a = plain.plan(ctx);
      const DwaResult b = with.plan(ctx);
      EXPECT_EQ(a.chosen, b.chosen);
      EXPECT_EQ(a.command, b.command);
      ASSERT_EQ(a.candidates.size(), b.candidates.size());
      for (std::size_t i = 0; i < a.candidates.size(); ++i) {
        EXPECT_EQ(a.candidates[i].total, b.candidates[i].total) << i;
        EXPECT_EQ(a.candidates[i].raw, b.candidates[i].raw) << i;
        EXPECT_EQ(a.candidates[i].admissible, b.candidates[i].admissible) << i;
      }
      EXPECT_TRUE(a.user_raw.empty());
      EXPECT_EQ(b.user_raw.size(), b.candidates.size() - (b.escape >= 0 ? 1 : 0));
    }
  }
}

TEST(UserCritic, SeesEveryRolloutPoseOfEveryCandidateOncePerCycle) {
  const Scene scene;
  const DwaContext ctx = scene.context();
  for (Integrator integrator : {Integrator::euler, Integrator::exact}) {
    DwaOptions o = improved_dwa();
    o.rollout.integrator = integrator;
    DwaPlanner p(default_mecanum_robot(), o);
    DwaPlanner plain(default_mecanum_robot(), o);  // keeps no rollouts on the batch path
    Recorder rec;
    const auto log = rec.log;
    p.add_critic(UserCritic({"recorder", 1.0, false}, rec));
    for (int cycle = 1; cycle <= 3; ++cycle) {
      const DwaResult r = p.plan(ctx);
      const DwaResult q = plain.plan(ctx);
      EXPECT_EQ(log->prepares, cycle);
      EXPECT_EQ(log->scores, cycle);
      ASSERT_EQ(log->per_rollout, r.poses_per_trajectory);
      ASSERT_EQ(log->twists.size(), r.candidates.size() - (r.escape >= 0 ? 1 : 0));
      ASSERT_EQ(log->poses.size(), log->twists.size() * static_cast<std::size_t>(log->per_rollout));
      // Each candidate's rollout, pose for pose, is the one the planner judged (and
      // draws): DwaResult::trajectory() of a planner without user critics, which on the
      // batch path rolls the candidate out again; its poses differ along a moving rollout.
      ASSERT_EQ(q.candidates.size(), r.candidates.size());
      for (std::size_t i = 0; i < log->twists.size(); i += 97) {
        const Trajectory t = q.trajectory(static_cast<int>(i));
        EXPECT_EQ(log->twists[i], t.twist);
        ASSERT_EQ(t.poses.size(), static_cast<std::size_t>(log->per_rollout));
        for (std::size_t k = 0; k < t.poses.size(); ++k) {
          const Pose2& seen = log->poses[i * t.poses.size() + k];
          EXPECT_EQ(seen.x, t.poses[k].x) << i << " " << k;
          EXPECT_EQ(seen.y, t.poses[k].y) << i << " " << k;
          EXPECT_EQ(seen.theta, t.poses[k].theta) << i << " " << k;
        }
        if (std::hypot(t.twist.vx, t.twist.vy) > 0.05) {
          const Pose2& first = log->poses[i * t.poses.size()];
          const Pose2& last = log->poses[(i + 1) * t.poses.size() - 1];
          EXPECT_GT(std::hypot(last.x - first.x, last.y - first.y), 0.05 * o.rollout.horizon_s) << i;
          EXPECT_EQ(first.x, ctx.pose.x);
          EXPECT_EQ(first.y, ctx.pose.y);
        }
      }
    }
  }
}

TEST(UserCritic, ScoresAreNormalisedOverTheAdmissibleSamples) {
  const Scene scene;
  DwaPlanner p(default_mecanum_robot(), improved_dwa());
  p.add_critic(UserCritic({"lateral_speed", 1.0, true}, LateralSpeed{}));
  const DwaResult r = p.plan(scene.context());
  ASSERT_EQ(r.user_normalised.size(), r.user_raw.size());
  // The sum normalisation of a signed critic (docs/dwa.md): (x - min) / sum (x - min)
  // over the admissible samples, computed here independently.
  double lo = 1e300, shifted_sum = 0.0, sum = 0.0;
  for (std::size_t i = 0; i < r.user_raw.size(); ++i)
    if (r.candidates[i].admissible) lo = std::min(lo, r.user_raw[i]);
  for (std::size_t i = 0; i < r.user_raw.size(); ++i)
    if (r.candidates[i].admissible) shifted_sum += r.user_raw[i] - lo;
  ASSERT_GT(shifted_sum, 0.0);
  for (std::size_t i = 0; i < r.user_raw.size(); ++i) {
    if (!r.candidates[i].admissible) continue;
    EXPECT_NEAR(r.user_normalised[i], (r.user_raw[i] - lo) / shifted_sum, 1e-12) << i;
    sum += r.user_normalised[i];
  }
  EXPECT_NEAR(sum, 1.0, 1e-9);
}

TEST(UserCritic, BadCriticsAreRefusedWithTheirName) {
  DwaPlanner p(default_mecanum_robot(), improved_dwa());
  EXPECT_THROW(p.add_critic(UserCritic({"", 1.0, false}, LateralSpeed{})), InvalidInput);
  EXPECT_THROW(p.add_critic(UserCritic({"neg", -1.0, false}, LateralSpeed{})), InvalidInput);
  EXPECT_THROW(p.add_critic(UserCritic({"nan", std::numeric_limits<double>::quiet_NaN(), false}, LateralSpeed{})),
               InvalidInput);
  struct NotFinite {
    void score(const CriticBatch&, const CriticContext&, std::span<double> raw) const {
      raw[raw.size() / 2] = std::numeric_limits<double>::infinity();
    }
  };
  p.add_critic(UserCritic({"broken", 1.0, false}, NotFinite{}));
  const Scene scene;
  try {
    p.plan(scene.context());
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("'broken'"), std::string::npos) << e.what();
  }
}
