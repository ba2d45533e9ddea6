#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "chargenav/core/error.hpp"
#include "chargenav/core/random.hpp"
#include "chargenav/grid/fields.hpp"
#include "chargenav/local/dwa.hpp"
#include "chargenav/robot/motion.hpp"
#include "local/closed_loop.hpp"
#include "local/local_test_util.hpp"

using namespace chargenav;
using namespace chargenav::testing;

namespace {

void fill_rect(GridMap& m, double x0, double x1, double y0, double y1) {
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x) {
      const Vec2 c = m.cell_center({x, y});
      if (c.x > x0 && c.x < x1 && c.y > y0 && c.y < y1) m.set_blocked({x, y});
    }
}

std::vector<Vec2> densify(const std::vector<Vec2>& v, double step) {
  std::vector<Vec2> out;
  for (std::size_t i = 0; i + 1 < v.size(); ++i) {
    const int n = std::max(1, static_cast<int>(std::ceil(distance(v[i], v[i + 1]) / step)));
    for (int k = 0; k < n; ++k) out.push_back(v[i] + (v[i + 1] - v[i]) * (static_cast<double>(k) / n));
  }
  out.push_back(v.back());
  return out;
}

DwaContext context(const Pose2& pose, const Twist2& vel, Vec2 target, const GridMap* m, const DistanceField* f,
                   std::span<const MovingObstacle> moving = {}) {
  DwaContext c;
  c.pose = pose;
  c.velocity = vel;
  c.local_target = target;
  c.obstacles = ObstacleView{m, f, moving};
  return c;
}

}  // namespace

TEST(DwaOptions, PresetsAndValidation) {
  const DwaOptions t = traditional_dwa();
  const DwaOptions i = improved_dwa();
  EXPECT_NO_THROW(t.validate());
  EXPECT_NO_THROW(i.validate());
  EXPECT_FALSE(t.dynamic_heading.enabled || t.guidance.enabled || t.predict_moving);
  EXPECT_TRUE(i.dynamic_heading.enabled && i.guidance.enabled && i.predict_moving);
  EXPECT_EQ(t.critics.goal.weight, 0.0);
  EXPECT_GT(i.critics.goal.weight, 0.0);
  DwaOptions bad = t;
  bad.rollout.horizon_s = 2.05;  // not a multiple of dt = 0.1
  EXPECT_THROW(bad.validate(), InvalidInput);
  bad = t;
  bad.critics.dist.weight = -1.0;
  try {
    bad.validate();
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("critics.dist.weight"), std::string::npos) << e.what();
  }
  bad = t;
  bad.dynamic_heading.decay_m = 0.0;
  EXPECT_THROW(DwaPlanner(default_mecanum_robot(), bad), InvalidInput);
}

// Issue 9: the validator accepted 1000 x 1000 x 1000 samples, whose pose buffer
// (21 poses each) needs 500 GB: the planner failed with bad_alloc. Sizes are checked
// before the planner allocates, naming the field and the limit (raisable).
TEST(DwaOptions, RefusesBuffersPastTheLimitsBeforeAllocating) {
  auto message = [](const DwaOptions& o) -> std::string {
    try {
      DwaPlanner p(default_mecanum_robot(), o);
    } catch (const InvalidInput& e) {
      return e.what();
    }
    return "";
  };
  DwaOptions o = improved_dwa();
  o.samples.vx = o.samples.vy = o.samples.wz = 1000;
  std::string m = message(o);
  EXPECT_EQ(m, "dwa.samples: expected at most limits.max_samples (100000) samples (vx x vy x wz + the brake sample), "
               "got 1000 x 1000 x 1000 + 1 = 1000000001");
  o = improved_dwa();
  o.rollout.horizon_s = 1000.0;  // 10000 steps: 2001 x 10001 poses
  m = message(o);
  EXPECT_EQ(m, "dwa.horizon_s: expected at most limits.max_rollout_poses (16777216) rollout poses (samples x "
               "(horizon_s / dt_s + 1)), got 2001 x 10001 = 20012001 (458 MiB)");
  // Raised, the same options are accepted.
  o.limits.max_rollout_poses = 25000000;
  EXPECT_EQ(message(o), "");
  o = improved_dwa();
  o.samples.vx = 200;
  o.samples.wz = 200;  // 200 x 5 x 200 + 1 = 200001
  EXPECT_EQ(message(o), "dwa.samples: expected at most limits.max_samples (100000) samples (vx x vy x wz + the brake "
                        "sample), got 200 x 5 x 200 + 1 = 200001");
  o.limits.max_samples = 200001;
  EXPECT_EQ(message(o), "");
  o.limits.max_samples = 0;
  EXPECT_EQ(message(o), "dwa.limits.max_samples: expected an integer >= 1, got 0");
}

// Issue 24: the built-in critic set is one list (DwaCritics): ids, names, signs, the
// planner's copy of the options' critics and the scoring all follow from it.
TEST(DwaCritics, OneListGivesIdsNamesSignsAndTheScoring) {
  std::vector<std::string> names;
  int next = 0;
  DwaCritics set;
  set.for_each([&](const auto& c) {
    EXPECT_EQ(static_cast<int>(c.kId), next++);
    EXPECT_EQ(critic_name(c.kId), c.kName);
    EXPECT_EQ(critic_is_signed(c.kId), c.kSigned);
    names.emplace_back(c.kName);
  });
  EXPECT_EQ(next, kCriticCount);
  EXPECT_EQ(names, (std::vector<std::string>{"head", "dist", "vel", "goal", "align"}));
  EXPECT_EQ(critic_name(static_cast<CriticId>(kCriticCount)), "?");
  set.for_each([](auto& c) { c.weight = 0.5; });
  for (const double w : set.weights()) EXPECT_EQ(w, 0.5);
  // The declared weights and options are the critics' own members (DwaOptions::critics).
  DwaOptions o = traditional_dwa();
  dwa_option_set().apply(o, {{"critics.head.weight", 0.3}, {"velocity_measure", std::string("forward_speed")}});  // a name and an alias
  EXPECT_EQ(o.critics.head.weight, 0.3);
  EXPECT_EQ(o.critics.vel.measure, VelocityMeasure::forward_speed);
  EXPECT_EQ(std::get<double>(dwa_option_set().value(o, "critics.head.weight")), 0.3);
  EXPECT_TRUE(critic_option_set().fields().empty());  // no critic beyond the five yet
}

TEST(DwaOptions, DynamicHeadingWeightGrowsAsTheTargetGetsCloser) {
  DynamicHeadingOptions o;
  EXPECT_EQ(heading_weight(0.4, o, 0.0), 0.4);  // disabled
  o.enabled = true;
  EXPECT_NEAR(heading_weight(0.4, o, 0.0), 0.4 * (1.0 + o.gain), 1e-12);
  double prev = 1e300;
  for (double d = 0.0; d < 30.0; d += 0.25) {
    const double a = heading_weight(0.4, o, d);
    EXPECT_LT(a, prev);
    EXPECT_GE(a, 0.4);
    prev = a;
  }
  EXPECT_NEAR(heading_weight(0.4, o, 100.0), 0.4, 1e-9);
}

TEST(Dwa, BadContextThrows) {
  DwaPlanner dwa(default_mecanum_robot(), traditional_dwa());
  GridMap m(20, 20, 0.1);
  GridMap other(10, 10, 0.1);
  const DistanceField f = DistanceField::compute(other);
  EXPECT_THROW(dwa.plan(context({0.5, 0.5, 0}, {}, {1, 1}, &m, &f)), InvalidInput);  // field of another map
  EXPECT_THROW(dwa.plan(context({0.5, 0.5, 0}, {}, {1, 1}, &m, nullptr)), InvalidInput);
  EXPECT_THROW(dwa.plan(context({std::nan(""), 0.5, 0}, {}, {1, 1}, nullptr, nullptr)), InvalidInput);
}

TEST(Dwa, ScoresAreNormalisedOverTheAdmissibleSetAndBuffersAreReused) {
  GridMap m(60, 60, 0.1);
  fill_rect(m, 3.0, 3.5, 1.0, 5.0);
  const DistanceField f = DistanceField::compute(m);
  const GlobalPath path(densify({{1, 3}, {2.5, 0.6}, {5, 0.6}}, 0.1));
  for (const Normalisation norm_kind : {Normalisation::sum, Normalisation::min_max}) {
    DwaOptions o = improved_dwa();
    o.normalisation = norm_kind;
    DwaPlanner dwa(default_mecanum_robot(), o);
    DwaContext ctx = context({1, 3, 0.3}, {0.5, 0.1, 0.2}, {5.5, 3}, &m, &f);
    ctx.path = &path;
    const DwaResult r = dwa.plan(ctx);
    ASSERT_EQ(r.status, DwaStatus::ok);
    EXPECT_EQ(r.poses_per_trajectory, 21);
    for (std::size_t i = 0; i < r.candidates.size(); ++i)
      ASSERT_EQ(static_cast<int>(r.trajectory(static_cast<int>(i)).poses.size()), r.poses_per_trajectory);
    std::array<double, kCriticCount> sum{};
    for (const DwaCandidate& c : r.candidates) {
      if (!c.admissible) continue;
      EXPECT_LE(c.total, r.candidates[static_cast<std::size_t>(r.chosen)].total);
      for (int k = 0; k < kCriticCount; ++k) {
        sum[k] += c.normalised[k];
        EXPECT_GE(c.normalised[k], -1e-12);
        if (norm_kind == Normalisation::min_max) EXPECT_LE(c.normalised[k], 1.0 + 1e-12);
      }
    }
    if (norm_kind == Normalisation::sum)
      for (int k = 0; k < kCriticCount; ++k)
        if (k != static_cast<int>(CriticId::align))  // off in the preset: raw 0
          EXPECT_NEAR(sum[k], 1.0, 1e-9) << critic_name(static_cast<CriticId>(k));
    // The chosen trajectory starts at the pose, and the total is the weighted sum.
    const DwaCandidate& best = r.candidates[static_cast<std::size_t>(r.chosen)];
    EXPECT_EQ(r.trajectory(r.chosen).poses.front().x, 1.0);
    const double g = r.heading_weight * best.normalised[0] + o.critics.dist.weight * best.normalised[1] +
                     o.critics.vel.weight * best.normalised[2] + o.critics.goal.weight * best.normalised[3];
    EXPECT_NEAR(best.total, g, 1e-12);
    EXPECT_EQ(r.command, best.twist);
    // A second cycle reuses the same buffers (no per-cycle allocation of trajectories).
    const Pose2* first = r.trajectory(0).poses.data();
    const DwaCandidate* cands = r.candidates.data();
    ctx.velocity = r.command;
    const DwaResult r2 = dwa.plan(ctx);
    EXPECT_EQ(r2.trajectory(0).poses.data(), first);
    EXPECT_EQ(r2.candidates.data(), cands);
  }
}

// DwaResult::trajectory() rolls a batch candidate out again: out of range it throws
// (naming the index and the count) instead of reading past the buffer, a result no
// planner made says so, and a check()'s one candidate is the twist it was given.
TEST(Dwa, TrajectoryOfAResultChecksItsIndexAndItsSource) {
  GridMap m(60, 60, 0.1);
  fill_rect(m, 3.0, 3.5, 1.0, 5.0);
  const DistanceField f = DistanceField::compute(m);
  DwaPlanner dwa(default_mecanum_robot(), improved_dwa());
  const DwaContext ctx = context({1, 3, 0.3}, {0.5, 0.1, 0.2}, {5.5, 3}, &m, &f);
  const DwaResult r = dwa.plan(ctx);
  const int n = static_cast<int>(r.candidates.size());
  ASSERT_GT(n, 0);
  for (const int bad : {-1, n}) {
    try {
      (void)r.trajectory(bad);
      ADD_FAILURE() << "no exception for candidate " << bad;
    } catch (const std::out_of_range& e) {
      EXPECT_NE(std::string(e.what()).find("candidate " + std::to_string(bad) + " of " + std::to_string(n)),
                std::string::npos)
          << e.what();
    }
  }
  EXPECT_EQ(r.trajectory(n - 1).poses.front().x, 1.0);
  EXPECT_THROW((void)DwaResult{}.trajectory(0), std::logic_error);
  const Twist2 tw{0.2, 0.0, 0.1};
  const DwaResult c = dwa.check(ctx, tw);
  ASSERT_EQ(c.candidates.size(), 1u);
  const Trajectory t = c.trajectory(0);
  EXPECT_EQ(t.twist, tw);
  ASSERT_EQ(static_cast<int>(t.poses.size()), c.poses_per_trajectory);
  EXPECT_GT(t.poses.back().x, 1.0);  // it drove forward along +x (heading 0.3)
}

TEST(Dwa, DiffDriveNeverCommandsOrSamplesStrafing) {
  GridMap m(60, 60, 0.1);
  fill_rect(m, 3.0, 3.5, 1.0, 5.0);
  const DistanceField f = DistanceField::compute(m);
  Rng rng(51);
  for (const DwaOptions& o : {traditional_dwa(), improved_dwa()}) {
    DwaPlanner dwa(default_diff_drive_robot(), o);
    for (int i = 0; i < 10; ++i) {
      const DwaResult r = dwa.plan(context({rng.uniform(0.6, 2.5), rng.uniform(0.6, 5.4), rng.uniform(-3, 3)},
                                           {rng.uniform(0, 1), 0.0, rng.uniform(-1, 1)}, {5.5, 3}, &m, &f));
      EXPECT_EQ(r.command.vy, 0.0);
      for (const DwaCandidate& c : r.candidates) EXPECT_EQ(c.twist.vy, 0.0);
      // ... and no rollout moves sideways in the body frame: each Euler step goes
      // along the heading it starts from, each step of the escape manoeuvre (exact
      // arcs) along the mean of its two headings.
      for (std::size_t i = 0; i < r.candidates.size(); ++i) {
        const Trajectory tr = r.trajectory(static_cast<int>(i));
        const bool arcs = r.candidates[i].escape_manoeuvre;
        for (std::size_t k = 1; k < tr.poses.size(); ++k) {
          const Pose2& a = tr.poses[k - 1];
          const double h = arcs ? a.theta + 0.5 * wrap_angle(tr.poses[k].theta - a.theta) : a.theta;
          const Vec2 d = tr.poses[k].position() - a.position();
          ASSERT_NEAR(cross(Vec2{std::cos(h), std::sin(h)}, d), 0.0, 1e-12)
              << "candidate " << i << " of " << r.candidates.size() << ", escape " << r.escape;
        }
      }
    }
  }
}

TEST(Dwa, NoAdmissibleTrajectoryBrakesWithAClearStatus) {
  // A wall 0.3 m in front of a robot driving at 1 m/s: no sample can stop in time.
  GridMap m(60, 60, 0.1);
  fill_rect(m, 3.0, 3.5, 0.0, 6.0);
  const DistanceField f = DistanceField::compute(m);
  const RobotModel robot = default_mecanum_robot();
  for (const DwaOptions& o : {traditional_dwa(), improved_dwa()}) {
    DwaPlanner dwa(robot, o);
    const Twist2 v{1.0, 0.0, 0.0};
    const DwaResult r = dwa.plan(context({3.0 - 0.45 - 0.3, 3.0, 0.0}, v, {5.5, 3}, &m, &f));
    EXPECT_EQ(r.status, DwaStatus::no_admissible);
    EXPECT_EQ(r.chosen, -1);
    EXPECT_EQ(r.command, brake_proportional(robot, v, o.control_period_s));
    EXPECT_FALSE(r.candidates.empty());
    for (const DwaCandidate& c : r.candidates) EXPECT_FALSE(c.admissible);
    // Standing at the same spot, stopping is admissible (and the best choice is safe).
    const DwaResult s = dwa.plan(context({3.0 - 0.45 - 0.3, 3.0, 0.0}, {}, {5.5, 3}, &m, &f));
    EXPECT_EQ(s.status, DwaStatus::ok);
    // Overlapping the wall: start_in_collision, braking.
    const DwaResult c = dwa.plan(context({3.0 - 0.2, 3.0, 0.0}, {0.4, 0.0, 0.0}, {5.5, 3}, &m, &f));
    EXPECT_EQ(c.status, DwaStatus::start_in_collision);
    EXPECT_EQ(c.command, brake_proportional(robot, {0.4, 0.0, 0.0}, o.control_period_s));
  }
  DwaOptions per_axis = traditional_dwa();
  per_axis.stop_mode = StopMode::per_axis;
  DwaPlanner dwa(robot, per_axis);
  const Twist2 v{1.0, 0.0, 1.0};
  const DwaResult r = dwa.plan(context({3.0 - 0.45 - 0.2, 3.0, 0.0}, v, {5.5, 3}, &m, &f));
  ASSERT_NE(r.status, DwaStatus::ok);
  EXPECT_EQ(r.command, brake_per_axis(robot, v, per_axis.control_period_s));
}

/// The safety property on seeded random contexts, against an exact brute force that
/// shares nothing with the planner (no DistanceField, no bounds):
///  - every trajectory flagged admissible is exactly safe at each pose up to where it
///    can stop, with the same margins;
///  - the chosen one is also safe at 10 points between consecutive poses;
///  - when some sample is safe even with the static bound's slack (one cell diagonal),
///    the planner must find an admissible one (status ok).
TEST(Dwa, NeverPicksACollidingTrajectoryWhileASafeOneIsAmongTheSamples) {
  Rng rng(2025);
  int ok = 0, not_ok = 0, checked = 0, robust_count = 0;
  for (int trial = 0; trial < 96; ++trial) {
    const bool mecanum = trial % 2 == 0;
    const bool improved = (trial / 2) % 2 == 0;
    RobotModel robot = mecanum ? default_mecanum_robot() : default_diff_drive_robot();
    if (trial % 8 >= 4) {  // rectangles too
      robot.footprint.shape = FootprintShape::rectangle;
      robot.footprint.length_m = 0.7;
      robot.footprint.width_m = 0.45;
    }
    DwaOptions opt = improved ? improved_dwa() : traditional_dwa();
    opt.samples.vx = 9;  // keep the brute force cheap
    opt.samples.vy = 3;
    opt.samples.wz = 9;
    if (trial % 3 == 0) opt.safety.safety_margin_m = 0.05;
    DwaPlanner dwa(robot, opt);
    const std::vector<Circle> discs = covering_circles(robot.footprint);

    GridMap m(50, 50, 0.1);
    for (int r = 0; r < 7; ++r) {
      const double x0 = rng.uniform(0, 4.5), y0 = rng.uniform(0, 4.5);
      fill_rect(m, x0, x0 + rng.uniform(0.1, 1.0), y0, y0 + rng.uniform(0.1, 1.0));
    }
    const DistanceField f = DistanceField::compute(m);
    const std::vector<Box> boxes = obstacle_boxes(m);
    std::vector<MovingObstacle> moving;
    const int n_moving = static_cast<int>(rng.uniform_int(0, 4));
    for (int i = 0; i < n_moving; ++i)
      moving.push_back({{rng.uniform(0, 5), rng.uniform(0, 5)}, {rng.uniform(-1, 1), rng.uniform(-1, 1)},
                        rng.bernoulli(0.5) ? ObstacleShape::circle : ObstacleShape::square, rng.uniform(0.1, 0.3)});
    // A start pose that is exactly collision-free (but may be close to something).
    Pose2 pose;
    std::vector<Vec2> now;
    for (const MovingObstacle& o : moving) now.push_back(o.position);
    for (int attempt = 0;; ++attempt) {
      pose = {rng.uniform(0.5, 4.5), rng.uniform(0.5, 4.5), rng.uniform(-3, 3)};
      // Mostly close to something, where a wrong bound would show.
      const double e = exact_footprint_clearance(&m, boxes, true, discs, pose, moving, now);
      if (e > 0.02 && (trial % 4 == 3 || e < 0.3)) break;
      ASSERT_LT(attempt, 10000);
    }
    Twist2 vel;
    do {
      vel = {rng.uniform(robot.velocity.vx_min, robot.velocity.vx_max),
             mecanum ? rng.uniform(-0.6, 0.6) : 0.0, rng.uniform(-1.5, 1.5)};
    } while (!robot.feasible(vel));
    const DwaResult res = dwa.plan(context(pose, vel, {rng.uniform(0, 5), rng.uniform(0, 5)}, &m, &f, moving));

    // Exact clearance of candidate i at pose k, with the planner's obstacle model.
    std::vector<Vec2> at;
    auto exact_at = [&](const Pose2& p, double t) {
      at.clear();
      for (const MovingObstacle& o : moving) at.push_back(opt.predict_moving ? o.position_at(t) : o.position);
      return exact_footprint_clearance(&m, boxes, true, discs, p, moving, at);
    };
    const double dt = res.dt;
    auto threshold = [&](const DwaCandidate& c, const Circle& d) {
      return 0.5 * (std::hypot(c.twist.vx, c.twist.vy) + std::abs(c.twist.wz) * norm(d.center)) * dt;
    };
    double max_threshold_extra = 0.0;  // the largest disc sweep margin + predicted-obstacle sweep
    for (const MovingObstacle& o : moving) max_threshold_extra = std::max(max_threshold_extra, 0.5 * norm(o.velocity) * dt);
    bool robust_exists = false;
    for (std::size_t i = 0; i < res.candidates.size(); ++i) {
      const DwaCandidate& c = res.candidates[i];
      if (c.escape_manoeuvre) {  // not a sample: the escape (never admissible)
        EXPECT_FALSE(c.admissible);
        EXPECT_EQ(static_cast<int>(i), res.escape);
        continue;
      }
      const Trajectory tr = res.trajectory(static_cast<int>(i));
      const int last = std::min(static_cast<int>(tr.poses.size()) - 1,
                                static_cast<int>(std::ceil(c.stop_time / dt - 1e-9)));
      double sweep = 0.0;
      for (const Circle& d : discs) sweep = std::max(sweep, threshold(c, d));
      bool robust = c.stop_time <= tr.duration() + 1e-12;
      for (int k = 0; k <= last; ++k) {
        const double e = exact_at(tr.poses[static_cast<std::size_t>(k)], dt * k);
        if (c.admissible) {
          ++checked;
          EXPECT_GE(e, opt.safety.safety_margin_m - 1e-9) << "trial " << trial << " candidate " << i << " pose " << k;
        }
        // Safe with every slack the planner may add: the static bound (<= one cell
        // diagonal), the sweep margins (discs and predicted obstacles).
        robust &= e >= opt.safety.safety_margin_m + 0.1 * std::numbers::sqrt2 + sweep + max_threshold_extra + 1e-9;
      }
      robust_exists |= robust;
    }
    robust_count += robust_exists ? 1 : 0;
    if (robust_exists) EXPECT_EQ(res.status, DwaStatus::ok) << "trial " << trial;
    if (res.status == DwaStatus::ok) {
      ++ok;
      const DwaCandidate& c = res.candidates[static_cast<std::size_t>(res.chosen)];
      EXPECT_TRUE(c.admissible);
      const Trajectory tr = res.trajectory(res.chosen);
      const int last = std::min(static_cast<int>(tr.poses.size()) - 1, static_cast<int>(std::ceil(c.stop_time / dt - 1e-9)));
      for (int k = 0; k < last; ++k) {
        const Pose2 a = tr.poses[static_cast<std::size_t>(k)], b = tr.poses[static_cast<std::size_t>(k + 1)];
        for (int j = 0; j <= 10; ++j) {
          const double u = j / 10.0;
          const Pose2 p{a.x + (b.x - a.x) * u, a.y + (b.y - a.y) * u, a.theta + wrap_angle(b.theta - a.theta) * u};
          EXPECT_GE(exact_at(p, dt * (k + u)), -1e-9) << "trial " << trial << " between poses " << k << ", " << k + 1;
        }
      }
    } else {
      ++not_ok;
    }
  }
  std::cout << "[ info ] random contexts: " << ok << " ok, " << not_ok << " braking; " << checked
            << " admissible poses checked exactly; " << robust_count << " had a sample safe with all slack\n";
  EXPECT_GT(ok, 30);
  EXPECT_GT(checked, 10000);
}

/// A moving obstacle crossing the straight line to the goal, timed to meet the robot:
/// the traditional DWA sees it only where it is now and is hit; the improved one
/// predicts it along the horizon and lets it pass.
TEST(Dwa, PredictionAvoidsACrossingObstacleThatTraditionalWalksInto) {
  const GridMap open(120, 80, 0.1);
  for (double meet_s : {4.0, 4.4, 4.8}) {
    const MovingObstacle crossing{{5.0, 4.0 - 1.0 * meet_s}, {0.0, 1.0}, ObstacleShape::circle, 0.3};
    DwaPlanner traditional(default_mecanum_robot(), traditional_dwa());
    DwaPlanner improved(default_mecanum_robot(), improved_dwa());
    const LoopResult t = run_loop(traditional, open, {1.0, 4.0, 0.0}, {10.0, 4.0}, nullptr, {crossing}, 400, 0.5);
    const LoopResult i = run_loop(improved, open, {1.0, 4.0, 0.0}, {10.0, 4.0}, nullptr, {crossing}, 400, 0.5);
    std::cout << "[ info ] crossing (meet at " << meet_s << " s): traditional min clearance " << t.min_clearance
              << " m, improved " << i.min_clearance << " m, reached in " << i.steps << " steps\n";
    EXPECT_LT(t.min_clearance, 0.0);
    EXPECT_GT(i.min_clearance, 0.0);
    EXPECT_TRUE(i.reached);
  }
  // Ablation: prediction is the improvement that matters here.
  DwaOptions no_predict = improved_dwa();
  no_predict.predict_moving = false;
  DwaPlanner ablated(default_mecanum_robot(), no_predict);
  const MovingObstacle crossing{{5.0, 4.0 - 4.4}, {0.0, 1.0}, ObstacleShape::circle, 0.3};
  const LoopResult a = run_loop(ablated, open, {1.0, 4.0, 0.0}, {10.0, 4.0}, nullptr, {crossing}, 400, 0.5);
  std::cout << "[ info ] crossing, improved without prediction: min clearance " << a.min_clearance << " m\n";
}

/// A U-shaped trap opening toward the robot in front of the goal, and a global path
/// around it. The improved DWA (global guidance) follows the path out and reaches the
/// goal; the traditional one (aiming straight at the goal) is reported, not asserted.
TEST(Dwa, GlobalGuidanceGetsOutOfAUTrap) {
  GridMap m(120, 80, 0.1);
  fill_rect(m, 7.0, 7.3, 2.2, 5.8);  // back wall
  fill_rect(m, 4.5, 7.3, 2.2, 2.5);  // sides
  fill_rect(m, 4.5, 7.3, 5.5, 5.8);
  const GlobalPath path(densify({{1.5, 4.0}, {3.5, 1.2}, {8.5, 1.2}, {10.5, 4.0}}, 0.1));
  const Pose2 start{1.5, 4.0, 0.0};
  const Vec2 goal{10.5, 4.0};
  for (const RobotModel& robot : {default_mecanum_robot(), default_diff_drive_robot()}) {
    DwaPlanner improved(robot, improved_dwa());
    const LoopResult i = run_loop(improved, m, start, goal, &path, {}, 600, 0.5);
    DwaPlanner traditional(robot, traditional_dwa());
    const LoopResult t = run_loop(traditional, m, start, goal, nullptr, {}, 600, 0.5);
    std::cout << "[ info ] U trap, " << to_string(robot.kind) << ": improved reached=" << i.reached << " in "
              << i.steps << " steps (min clearance " << i.min_clearance << " m); traditional reached=" << t.reached
              << ", ended at (" << t.trace.back().x << ", " << t.trace.back().y << ")\n";
    EXPECT_TRUE(i.reached) << to_string(robot.kind);
    EXPECT_GT(i.min_clearance, 0.0);
  }
  // Ablation (reported): the improved preset without the guidance term.
  DwaOptions no_guidance = improved_dwa();
  no_guidance.guidance.enabled = false;
  DwaPlanner ablated(default_mecanum_robot(), no_guidance);
  const LoopResult a = run_loop(ablated, m, start, goal, &path, {}, 600, 0.5);
  std::cout << "[ info ] U trap, improved without guidance: reached=" << a.reached << ", ended at ("
            << a.trace.back().x << ", " << a.trace.back().y << ")\n";
}

namespace {

/// The parking robot (Mecanum, 0.6 x 0.5 m, the ROS scenarios' limits) and a wall
/// across x in [2.0, 2.3] with a 0.75 m gap round y = 2 on 0.05 m cells.
RobotModel parking_robot() {
  RobotModel r = default_mecanum_robot();
  r.footprint.shape = FootprintShape::rectangle;
  r.footprint.length_m = 0.6;
  r.footprint.width_m = 0.5;
  r.velocity.vx_min = -0.5;
  r.velocity.vx_max = 1.0;
  r.velocity.vy_max = 0.6;
  r.velocity.wz_max = 1.5;
  r.accel = {1.0, 1.0, 2.0};
  return r;
}

GridMap gap_map() {
  GridMap m(100, 80, 0.05);
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x) {
      const Vec2 p = m.cell_center({x, y});
      if (p.x > 2.0 && p.x < 2.3 && std::abs(p.y - 2.0) > 0.375) m.set_blocked({x, y});
    }
  return m;
}

DwaOptions parking_options() {
  DwaOptions o = improved_dwa();
  o.samples.vx = 7;
  o.samples.vy = 5;
  o.samples.wz = 7;
  return o;
}

}  // namespace

// The passage-alignment term in the planner: in front of the gap with the body 32 deg
// across the path, the improved DWA with align turns the body toward the gap's
// direction; the term is inactive for a differential drive and for a disc.
TEST(Dwa, PassageAlignTurnsTheBodyIntoLineBeforeTheGap) {
  const GridMap m = gap_map();
  const DistanceField f = DistanceField::compute(m);
  const GlobalPath path(densify({{0.5, 2.0}, {4.5, 2.0}}, 0.05));
  DwaOptions o = parking_options();
  o.align.enabled = true;
  o.critics.align.weight = 0.2;
  o.stand_still.only_when_blocked = true;  // (else it may stand in front of the gap)
  DwaPlanner with(parking_robot(), o);
  DwaContext ctx = context({1.45, 2.0, 0.5585}, {}, {2.6, 2.0}, &m, &f);
  ctx.goal = Vec2{4.5, 2.0};
  ctx.path = &path;
  const DwaResult r = with.plan(ctx);
  ASSERT_EQ(r.status, DwaStatus::ok);
  const DwaCandidate& best = r.candidates[static_cast<std::size_t>(r.chosen)];
  EXPECT_LT(best.twist.wz, 0.0);  // turning toward heading 0
  EXPECT_GT(best.raw[static_cast<int>(CriticId::align)], 0.0);
  // The weight is used; the total is the weighted sum with epsilon.
  const double g = r.heading_weight * best.normalised[0] + o.critics.dist.weight * best.normalised[1] +
                   o.critics.vel.weight * best.normalised[2] + o.critics.goal.weight * best.normalised[3] +
                   o.critics.align.weight * best.normalised[4];
  EXPECT_NEAR(best.total, g, 1e-12);
  // Closed loop on the same context (immediate actuation): with align the body is in
  // line (|theta| < 10 deg) by the time its centre reaches the gap; then it passes.
  auto drive = [&](DwaPlanner& dwa, double& theta_at_gap) {
    Pose2 p{1.45, 2.0, 0.5585};
    Twist2 v{};
    theta_at_gap = 1e9;
    for (int i = 0; i < 300 && p.x < 2.8; ++i) {
      DwaContext c = context(p, v, {std::min(4.5, p.x + 1.0), 2.0}, &m, &f);
      c.goal = Vec2{4.5, 2.0};
      c.path = &path;
      const DwaResult d = dwa.plan(c);
      v = accelerate_toward(dwa.robot(), v, d.command, 0.1);
      p = integrate_twist(p, v, 0.1);
      if (p.x >= 2.0 && theta_at_gap > 1e8) theta_at_gap = p.theta;
    }
    return p.x;
  };
  double th_with = 0.0, th_without = 0.0;
  const double x_with = drive(with, th_with);
  DwaOptions off = o;
  off.align.enabled = false;
  DwaPlanner without(parking_robot(), off);
  const double x_without = drive(without, th_without);
  std::cout << "[ gap 0.75 m, start 32 deg across ] with align: x = " << x_with << ", heading at the gap "
            << th_with << " rad; without: x = " << x_without << "\n";
  EXPECT_GE(x_with, 2.8);
  EXPECT_LT(std::abs(wrap_angle(th_with)), 10.0 * std::numbers::pi / 180.0);
  // Inactive (raw 0) for a differential drive and for a disc footprint.
  DwaPlanner diff(default_diff_drive_robot(), o);
  DwaContext dc = context({1.45, 2.0, 0.0}, {}, {2.6, 2.0}, &m, &f);
  dc.path = &path;
  for (const DwaCandidate& c : diff.plan(dc).candidates) EXPECT_EQ(c.raw[static_cast<int>(CriticId::align)], 0.0);
  RobotModel round = parking_robot();
  round.footprint = Footprint{};
  round.footprint.radius_m = 0.2;
  DwaPlanner disc(round, o);
  for (const DwaCandidate& c : disc.plan(dc).candidates) EXPECT_EQ(c.raw[static_cast<int>(CriticId::align)], 0.0);
}

// stand_still.only_when_blocked: while some admissible sample translates and makes
// progress along the path, the chosen one does too (no standing or turning on the spot
// in front of a passage narrower than the robot's surroundings).
TEST(Dwa, StandStillOnlyWhenBlocked) {
  const GridMap m = gap_map();
  const DistanceField f = DistanceField::compute(m);
  const GlobalPath path(densify({{0.5, 2.0}, {4.5, 2.0}}, 0.05));
  DwaOptions o = parking_options();
  auto goal_raw = [](const DwaResult& r) {
    return r.candidates[static_cast<std::size_t>(r.chosen)].raw[static_cast<int>(CriticId::goal)];
  };
  int stood_without = 0, checked = 0;
  for (double x = 1.2; x <= 1.65; x += 0.05) {
    DwaContext ctx = context({x, 2.0, 0.5585}, {}, {2.6, 2.0}, &m, &f);
    ctx.goal = Vec2{4.5, 2.0};
    ctx.path = &path;
    o.stand_still.only_when_blocked = false;
    DwaPlanner plain(parking_robot(), o);
    const DwaResult a = plain.plan(ctx);
    ASSERT_EQ(a.status, DwaStatus::ok);
    stood_without += goal_raw(a) <= o.stand_still.min_progress_m;
    o.stand_still.only_when_blocked = true;
    DwaPlanner rule(parking_robot(), o);
    const DwaResult b = rule.plan(ctx);
    ASSERT_EQ(b.status, DwaStatus::ok);
    bool some = false;
    for (const DwaCandidate& c : b.candidates)
      some = some || (c.admissible && std::hypot(c.twist.vx, c.twist.vy) > 0 &&
                      c.raw[static_cast<int>(CriticId::goal)] > o.stand_still.min_progress_m);
    if (!some) continue;
    ++checked;
    EXPECT_GT(goal_raw(b), o.stand_still.min_progress_m) << x;
    EXPECT_GT(std::hypot(b.command.vx, b.command.vy), 0.0) << x;
  }
  std::cout << "[ in front of a 0.75 m gap ] without the rule the DWA stood (no progress) at " << stood_without
            << " of 10 poses; with it, progressed at all " << checked << " where it could\n";
  EXPECT_GE(checked, 5);
}

// escape: the pose is already unsafe (a robot-size obstacle coming at 0.3 m/s is inside
// the safety margin): braking keeps the robot in its way; with escape it moves away.
TEST(Dwa, EscapeMovesAwayWhenNothingIsAdmissible) {
  DwaOptions o = parking_options();
  o.safety.safety_margin_m = 0.1;
  // NB: the escape of the robot's own cover: the fine one (2 rows, 0.06 m beyond the
  // front) finds this start safe and plans (DwaFineCover.*).
  o.safety.fine_rows = 0;
  EXPECT_TRUE(o.escape.enabled);  // the improved preset's default
  o.escape.enabled = false;
  // 0.05 m from the front disc (the robot's covering discs reach 0.44 m ahead).
  const MovingObstacle ob{{1.0 + 0.15 + std::hypot(0.15, 0.25) + 0.05 + 0.2, 1.0}, {-0.3, 0.0}, ObstacleShape::circle, 0.2};
  const std::vector<MovingObstacle> moving{ob};
  DwaContext ctx = context({1.0, 1.0, 0.0}, {}, {3.0, 1.0}, nullptr, nullptr, moving);
  DwaPlanner brake(parking_robot(), o);
  const DwaResult a = brake.plan(ctx);
  EXPECT_EQ(a.status, DwaStatus::start_in_collision);
  EXPECT_EQ(a.escape, -1);
  EXPECT_EQ(a.command, Twist2{});
  o.escape.enabled = true;
  DwaPlanner esc(parking_robot(), o);
  const DwaResult b = esc.plan(ctx);
  EXPECT_EQ(b.status, DwaStatus::start_in_collision);
  EXPECT_EQ(b.chosen, -1);
  ASSERT_GE(b.escape, 0);
  EXPECT_EQ(b.command, b.candidates[static_cast<std::size_t>(b.escape)].twist);
  EXPECT_LT(b.command.vx, 0.0);  // backs away from the obstacle ahead
  // Closed loop: braking is hit, escaping is not (within 3 s).
  auto run = [&](DwaPlanner& dwa) {
    Pose2 p{1.0, 1.0, 0.0};
    Twist2 v{};
    MovingObstacle o2 = ob;
    double worst = 1e9;
    const auto discs = covering_circles(dwa.robot().footprint);
    for (int i = 0; i < 30; ++i) {
      const std::vector<MovingObstacle> mv{o2};
      const DwaResult d = dwa.plan(context(p, v, {3.0, 1.0}, nullptr, nullptr, mv));
      v = accelerate_toward(dwa.robot(), v, d.command, 0.1);
      p = integrate_twist(p, v, 0.1);
      o2.position = o2.position_at(0.1);
      worst = std::min(worst, exact_footprint_clearance(nullptr, {}, false, discs, p, mv, std::vector<Vec2>{o2.position}));
    }
    return worst;
  };
  const double hit = run(brake), away = run(esc);
  std::cout << "[ obstacle coming at 0.3 m/s ] worst disc clearance: braking " << hit << " m, escaping " << away << " m\n";
  EXPECT_LT(hit, 0.0);
  EXPECT_GT(away, 0.0);
}

// escape.exit_first: standing with the covering discs 2 cm into a wall (the rectangle
// itself 2 cm clear), every manoeuvre's first pose is unsafe, so the time to the first
// unsafe pose cannot tell them apart. Ranked by how soon they are safe for good, the
// robot moves off the wall and the DWA has admissible samples again within a few cycles.
TEST(Dwa, EscapeExitFirstLeavesAWallItsDiscsOverlap) {
  GridMap m(80, 60, 0.05);
  fill_rect(m, 0.0, 4.0, 0.0, 0.5);  // the wall: y < 0.5
  const DistanceField f = DistanceField::compute(m);
  auto cycles_to_ok = [&](bool exit_first, Twist2* first_command) -> int {
    DwaOptions o = parking_options();
    EXPECT_TRUE(o.escape.enabled);
    o.escape.exit_first = exit_first;
    DwaPlanner dwa(parking_robot(), o);
    Pose2 p{2.0, 0.5 + 0.25 + 0.02, 0.0};
    Twist2 v{};
    for (int i = 0; i < 30; ++i) {
      const DwaResult d = dwa.plan(context(p, v, {3.5, p.y}, &m, &f));
      if (i == 0) {
        EXPECT_EQ(d.status, DwaStatus::start_in_collision);
        *first_command = d.command;
      }
      if (d.status == DwaStatus::ok) return i;
      v = accelerate_toward(dwa.robot(), v, d.command, 0.1);
      p = integrate_twist(p, v, 0.1);
    }
    return 30;
  };
  Twist2 with_cmd, without_cmd;
  const int with = cycles_to_ok(true, &with_cmd), without = cycles_to_ok(false, &without_cmd);
  std::cout << "[ discs 2 cm into a wall ] cycles until admissible: exit_first " << with << ", without " << without
            << "; first command vy " << with_cmd.vy << " / " << without_cmd.vy << "\n";
  EXPECT_GT(with_cmd.vy, 0.0);  // off the wall (body +y is world +y at heading 0)
  EXPECT_LE(with, 5);
  EXPECT_LT(with, without);
}

// SafetyOptions::fine_rows: a 0.6 x 0.5 m rectangle whose front faces a wall 0.13 m away.
// One row of two discs overhangs the front by 0.14 m, so its cover overlaps the wall
// and the start is "in collision"; two rows overhang by 0.06 m and find it safe. The
// cycle is then judged with the fine cover: every admissible sample keeps every fine
// disc (so the rectangle) clear of the wall at every pose up to its safe time (the
// robot can stop before any later pose: DWA admissibility), checked exactly.
TEST(DwaFineCover, AStartTheCoarseCoverCallsUnsafeIsJudgedWithTheFineOne) {
  GridMap m(60, 40, 0.05);
  fill_rect(m, 2.0, 3.0, -1.0, 3.0);  // the wall: every cell centre east of x = 2
  const DistanceField f = DistanceField::compute(m);
  RobotModel robot = default_mecanum_robot();
  robot.footprint.shape = FootprintShape::rectangle;
  robot.footprint.length_m = 0.6;
  robot.footprint.width_m = 0.5;
  const Pose2 start{2.0 - 0.3 - 0.13, 1.0, 0.0};
  // NB: the wall is the half-plane x > 2 on the map: its face column holds the nearest
  // square to every point west of it, so the exact distances below need no others.
  std::vector<Box> boxes;
  for (const Box& b : obstacle_boxes(m))
    if (b.lo.x < 2.0 + 0.5 * m.resolution()) boxes.push_back(b);
  ASSERT_EQ(boxes.size(), static_cast<std::size_t>(m.height()));
  // NB: the premise: the coarse discs overlap the wall, the rectangle does not.
  ASSERT_LT(exact_footprint_clearance(&m, boxes, true, covering_circles(robot.footprint), start, {}, {}), 0.0);
  Footprint fine_fp = robot.footprint;
  fine_fp.covering_rows = 2;
  const std::vector<Circle> fine = covering_circles(fine_fp);
  ASSERT_GT(exact_footprint_clearance(&m, boxes, true, fine, start, {}, {}), 0.0);

  const DwaContext ctx = context(start, {}, Vec2{0.5, 1.6}, &m, &f);
  DwaOptions coarse_only = parking_options();  // the improved preset, the parking scenario's grid
  coarse_only.safety.fine_rows = 0;
  DwaPlanner coarse(robot, coarse_only);
  const DwaResult rc = coarse.plan(ctx);
  EXPECT_EQ(rc.status, DwaStatus::start_in_collision);
  EXPECT_FALSE(rc.fine_cover);

  ASSERT_EQ(improved_dwa().safety.fine_rows, 2);
  DwaPlanner dwa(robot, parking_options());
  const DwaResult r = dwa.plan(ctx);
  EXPECT_EQ(r.status, DwaStatus::ok);
  EXPECT_TRUE(r.fine_cover);
  ASSERT_GE(r.chosen, 0);
  int admissible = 0;
  for (std::size_t i = 0; i < r.candidates.size(); ++i) {
    if (!r.candidates[i].admissible) continue;
    ++admissible;
    const Trajectory tr = r.trajectory(static_cast<int>(i));
    for (std::size_t k = 0; k < tr.poses.size() && k * tr.dt <= r.candidates[i].safe_time + 1e-9; ++k)
      ASSERT_GE(exact_footprint_clearance(&m, boxes, true, fine, tr.poses[k], {}, {}), 0.0) << "sample " << i << " pose " << k;
  }
  EXPECT_GT(admissible, 0);
  // The chosen command does not drive the front into the wall.
  EXPECT_LE(r.command.vx, 1e-9);
}
