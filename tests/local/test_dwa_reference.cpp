/// DwaPlanner::plan() against a straightforward reference evaluation on seeded random
/// contexts (issue 13): the planner's clearance skips poses (Lipschitz chains seeded
/// with the previous sample's argmin, the broad phase); the reference evaluates every
/// pose of every sample against every obstacle with the planner's formulas and scores,
/// normalises and selects exactly as docs/dwa.md describes. Both must agree bit for bit
/// on every sample's admissibility, safe time, raw and normalised scores and total, and
/// on the chosen command. Only min_clearance above the cap may differ (its contract:
/// exact below the cap).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <vector>

#include "chargenav/core/random.hpp"
#include "chargenav/grid/fields.hpp"
#include "chargenav/local/dwa.hpp"
#include "chargenav/robot/motion.hpp"

using namespace chargenav;

namespace {

struct RefCandidate {
  Twist2 twist{};
  std::array<double, kCriticCount> raw{};
  std::array<double, kCriticCount> normalised{};
  double total = 0.0;
  bool admissible = false;
  double safe_time = 0.0;
  double capped_min = 0.0;  ///< min(min_clearance, cap)
  std::vector<Pose2> poses;  ///< the rollout
};

struct RefResult {
  std::vector<RefCandidate> candidates;
  int chosen = -1;
};

double len(double x, double y) { return std::sqrt(x * x + y * y); }

/// The reference: every pose, every disc, every obstacle (not only the broad phase's).
/// NB: the formulas are the planner's to the last rounding: pose 0 (shared by all
/// samples) is scored as signed_distance(...) - radius, later poses as the centre
/// distance minus (obstacle radius + disc radius), as the planner's cache and chains do.
RefResult reference_plan(DwaPlanner& dwa, const DwaContext& ctx) {
  const DwaOptions& opt = dwa.options();
  const RobotModel& robot = dwa.robot();
  double s0 = 0.0;
  CriticContext cc = dwa.critic_context(ctx, s0);  // the static bound and the path window
  const std::span<const MovingObstacle> all = ctx.obstacles.moving;
  std::vector<Circle> fp(dwa.footprint_circles().begin(), dwa.footprint_circles().end());
  const bool single = fp.size() == 1 && fp[0].center == Vec2{};
  const bool predict = opt.predict_moving;
  const bool sweep = opt.safety.sweep_margin;
  const double margin = opt.safety.safety_margin_m, cap = opt.safety.clearance_cap_m;
  const double dt = opt.rollout.dt_s;
  const int steps = static_cast<int>(std::round(opt.rollout.horizon_s / dt));
  auto disc_at = [&](const Pose2& p, const Circle& d) -> Vec2 {
    if (single) return p.position();
    const double cs = std::cos(p.theta), sn = std::sin(p.theta);
    return {p.x + cs * d.center.x - sn * d.center.y, p.y + sn * d.center.x + cs * d.center.y};
  };
  auto moving_cl = [&](const MovingObstacle& o, const Circle& d, Vec2 q, int k) {
    if (k == 0) return signed_distance(o, o.position, q) - d.radius;
    const Vec2 oc = predict ? o.position_at(dt * k) : o.position;
    const double ax = std::abs(q.x - oc.x), ay = std::abs(q.y - oc.y);
    if (o.shape == ObstacleShape::circle) return std::sqrt(ax * ax + ay * ay) - (o.size + d.radius);
    const double ex = ax - o.size, ey = ay - o.size;
    if (ex <= 0.0 && ey <= 0.0) return std::max(ex, ey) - d.radius;
    const double ux = std::max(ex, 0.0), uy = std::max(ey, 0.0);
    return std::sqrt(ux * ux + uy * uy) - d.radius;
  };
  auto extra = [&](const MovingObstacle& o) {
    return (predict && sweep) ? 0.5 * len(o.velocity.x, o.velocity.y) * dt : 0.0;
  };
  // (min clearance, first unsafe pose) over poses [0, n).
  auto clearance = [&](std::span<const Pose2> poses, const Twist2& tw) {
    const int n = static_cast<int>(poses.size());
    double lo = 1e300;
    int first = n;
    const double speed = len(tw.vx, tw.vy);
    for (int k = 0; k < n; ++k)
      for (const Circle& d : fp) {
        const double move = (speed + std::abs(tw.wz) * len(d.center.x, d.center.y)) * dt;
        const double thr = margin + (sweep ? 0.5 * move : 0.0);
        const Vec2 q = disc_at(poses[static_cast<std::size_t>(k)], d);
        if (!cc.static_clearance.empty()) {
          const double cl = cc.static_clearance.lower_bound(q) - d.radius;
          lo = std::min(lo, cl);
          if (cl < thr) first = std::min(first, k);
        }
        for (const MovingObstacle& o : all) {
          const double cl = moving_cl(o, d, q, k);
          lo = std::min(lo, cl);
          if (cl < thr + extra(o)) first = std::min(first, k);
        }
      }
    return std::pair<double, int>{lo, first};
  };

  const Pose2 here = ctx.pose;
  bool unsafe_now = clearance(std::span<const Pose2>(&here, 1), Twist2{}).second == 0;
  // SafetyOptions::fine_rows: an unsafe start is tried again with the finer cover of the
  // rectangle; when that finds it safe, the whole cycle is judged with it.
  if (unsafe_now && opt.safety.fine_rows > 0 && robot.footprint.shape == FootprintShape::rectangle) {
    Footprint fine = robot.footprint;
    fine.covering_rows = opt.safety.fine_rows;
    fine.covering_circles = 0;
    const std::vector<Circle> coarse = fp;
    fp = covering_circles(fine);
    if (clearance(std::span<const Pose2>(&here, 1), Twist2{}).second == 0) fp = coarse;
    else unsafe_now = false;
  }
  cc.footprint = fp;
  const DynamicWindow w = dynamic_window(robot, ctx.velocity, opt.control_period_s);
  std::vector<Twist2> samples;
  generate_samples(robot, w, opt.samples, ctx.velocity, opt.control_period_s, samples);
  const bool use_goal = opt.guidance.enabled && cc.path != nullptr;
  const bool use_align = opt.align.enabled && robot.holonomic() && !single && cc.path != nullptr;
  const HeadingCritic head{opt.critics.head.reference};
  const VelocityCritic vel{opt.critics.vel.measure};
  const GuidanceCritic goal{opt.critics.goal.progress_weight, opt.critics.goal.deviation_weight};
  const PassageAlignCritic align{opt.critics.align.lookahead_m, opt.critics.align.step_m, opt.critics.align.cap_m};

  RefResult res;
  std::vector<Pose2> poses(static_cast<std::size_t>(steps + 1));
  for (const Twist2& tw : samples) {
    rollout(ctx.pose, tw, dt, poses, opt.rollout.integrator);
    const Trajectory tr{tw, dt, poses};
    const auto [lo, first] = clearance(poses, tw);
    RefCandidate c;
    c.twist = tw;
    c.poses = poses;
    c.safe_time = first == steps + 1 ? tr.duration() : dt * (first - 1);
    c.admissible = !unsafe_now && c.safe_time >= 0.0 &&
                   stopping_time_on_rollout(robot, tw, opt.control_period_s) <= c.safe_time + 1e-12;
    c.capped_min = std::min(lo, cap);
    c.raw = {head.score(tr, cc), std::clamp(lo, 0.0, cap), vel.score(tr, cc), use_goal ? goal.score(tr, cc) : 0.0,
             use_align ? align.score(tr, cc) : 0.0};
    res.candidates.push_back(c);
  }
  // sigma over the admissible samples (docs/dwa.md, "Normalisation"), then G.
  for (int k = 0; k < kCriticCount; ++k) {
    double lo = 1e300, hi = -1e300, sum = 0.0;
    int count = 0;
    for (const RefCandidate& c : res.candidates)
      if (c.admissible) {
        lo = std::min(lo, c.raw[k]);
        hi = std::max(hi, c.raw[k]);
        sum += c.raw[k];
        ++count;
      }
    const bool shift = opt.normalisation == Normalisation::sum && critic_is_signed(static_cast<CriticId>(k));
    if (shift && count > 0) sum -= lo * count;
    for (RefCandidate& c : res.candidates) {
      const double x = c.raw[k];
      double y = x;
      if (opt.normalisation == Normalisation::sum) y = sum > 0.0 ? (shift ? x - lo : x) / sum : 0.0;
      if (opt.normalisation == Normalisation::min_max) y = hi > lo ? (x - lo) / (hi - lo) : 0.0;
      c.normalised[k] = y;
    }
  }
  const Vec2 g = ctx.goal.value_or(ctx.local_target);
  const Vec2 ref = opt.dynamic_heading.distance_to == HeadingDistanceTo::goal ? g : ctx.local_target;
  const double alpha = heading_weight(opt.critics.head.weight, opt.dynamic_heading, distance(ctx.pose.position(), ref));
  const std::array<double, kCriticCount> weight{alpha, opt.critics.dist.weight, opt.critics.vel.weight,
                                                use_goal ? opt.critics.goal.weight : 0.0,
                                                use_align ? opt.critics.align.weight : 0.0};
  double best = -1e300;
  for (std::size_t i = 0; i < res.candidates.size(); ++i) {
    RefCandidate& c = res.candidates[i];
    double t = 0.0;
    for (int k = 0; k < kCriticCount; ++k) t += weight[k] * c.normalised[k];
    c.total = t;
    if (c.admissible && t > best) {
      best = t;
      res.chosen = static_cast<int>(i);
    }
  }
  return res;
}

void fill_rect(GridMap& m, double x0, double x1, double y0, double y1) {
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x) {
      const Vec2 c = m.cell_center({x, y});
      if (c.x > x0 && c.x < x1 && c.y > y0 && c.y < y1) m.set_blocked({x, y});
    }
}

/// Counts over the compared contexts.
struct Tally {
  int chosen_ok = 0, compared = 0, inadmissible = 0, below_cap = 0, near_threshold = 0;
};

/// One seeded context, plan() against reference_plan(). `stress` (the batch's edge
/// cases, issue 13): up to 20 obstacles, faster ones (up to 2 m/s), some placed on the
/// robot (squares around a disc centre: the inside branch), safety margins up to
/// 0.15 m, the sweep margin and the prediction switched at random, coarser windows.
void compare_trial(Rng& rng, int trial, bool stress, Tally& tally) {
  const bool improved = trial % 2 == 0;
  RobotModel robot = (trial / 2) % 3 == 2 ? default_diff_drive_robot() : default_mecanum_robot();
  if ((trial / 2) % 3 == 1) {
    robot.footprint.shape = FootprintShape::rectangle;
    robot.footprint.length_m = 0.7;
    robot.footprint.width_m = 0.45;
  }
  DwaOptions opt = improved ? improved_dwa() : traditional_dwa();
  if (trial % 3 == 0) opt.safety.safety_margin_m = 0.05;
  if (stress) {
    opt.safety.safety_margin_m = rng.uniform(0.0, 0.15);
    opt.safety.sweep_margin = rng.bernoulli(0.7);
    opt.predict_moving = rng.bernoulli(0.5);
    if (rng.bernoulli(0.5)) {
      opt.samples.vx = static_cast<int>(rng.uniform_int(1, 12));
      opt.samples.vy = static_cast<int>(rng.uniform_int(1, 6));
      opt.samples.wz = static_cast<int>(rng.uniform_int(1, 12));
    }
  }
  DwaPlanner dwa(robot, opt);

  GridMap m(100, 100, 0.1);
  const int n_rect = trial % 4 == 1 ? 0 : 12;  // none: clearances above the cap too
  for (int r = 0; r < n_rect; ++r) {
    const double x0 = rng.uniform(0, 9.5), y0 = rng.uniform(0, 9.5);
    fill_rect(m, x0, x0 + rng.uniform(0.1, 1.2), y0, y0 + rng.uniform(0.1, 1.2));
  }
  const DistanceField f = DistanceField::compute(m);
  Pose2 pose;
  for (int attempt = 0;; ++attempt) {
    pose = {rng.uniform(3, 7), rng.uniform(3, 7), rng.uniform(-3, 3)};
    if (f.clearance(m.world_to_cell(pose.position())) > 0.6) break;
    ASSERT_LT(attempt, 10000);
  }
  std::vector<MovingObstacle> moving;
  const int n_moving = static_cast<int>(rng.uniform_int(0, stress ? 20 : 12));
  const double v_max = stress ? 2.0 : 1.2;
  for (int i = 0; i < n_moving; ++i) {
    const double a = rng.uniform(0, 2 * std::numbers::pi), d = rng.uniform(stress ? 0.25 : 0.6, 4.0);
    const Vec2 at = rng.bernoulli(0.85) ? Vec2{pose.x + d * std::cos(a), pose.y + d * std::sin(a)}
                                        : Vec2{rng.uniform(0, 10), rng.uniform(0, 10)};
    moving.push_back({at, {rng.uniform(-v_max, v_max), rng.uniform(-v_max, v_max)},
                      rng.bernoulli(0.5) ? ObstacleShape::circle : ObstacleShape::square, rng.uniform(0.1, 0.4)});
  }
  Twist2 v;
  do {
    v = {rng.uniform(robot.velocity.vx_min, robot.velocity.vx_max), robot.holonomic() ? rng.uniform(-0.6, 0.6) : 0.0,
         rng.uniform(-1.5, 1.5)};
  } while (!robot.feasible(v));
  const Vec2 goal{rng.uniform(0, 10), rng.uniform(0, 10)};
  std::vector<Vec2> pts;
  for (int k = 0; k <= 60; ++k) pts.push_back(pose.position() + (goal - pose.position()) * (k / 60.0));
  const GlobalPath path(pts);

  DwaContext ctx;
  ctx.pose = pose;
  ctx.velocity = v;
  ctx.local_target = goal;
  ctx.goal = goal;
  ctx.path = &path;
  ctx.obstacles = ObstacleView{&m, &f, moving};
  const DwaResult r = dwa.plan(ctx);
  const RefResult ref = reference_plan(dwa, ctx);

  const std::size_t n = ref.candidates.size();
  ASSERT_GE(r.candidates.size(), n) << "trial " << trial;
  for (std::size_t i = 0; i < n; ++i) {
    const DwaCandidate& c = r.candidates[i];
    const RefCandidate& e = ref.candidates[i];
    ASSERT_EQ(c.twist, e.twist) << "trial " << trial << " sample " << i;
    EXPECT_EQ(c.admissible, e.admissible) << "trial " << trial << " sample " << i;
    EXPECT_EQ(c.safe_time, e.safe_time) << "trial " << trial << " sample " << i;
    EXPECT_EQ(std::min(c.min_clearance, opt.safety.clearance_cap_m), e.capped_min) << "trial " << trial << " sample " << i;
    for (int k = 0; k < kCriticCount; ++k) {
      EXPECT_EQ(c.raw[k], e.raw[k]) << "trial " << trial << " sample " << i << " critic " << k;
      EXPECT_EQ(c.normalised[k], e.normalised[k]) << "trial " << trial << " sample " << i << " critic " << k;
    }
    EXPECT_EQ(c.total, e.total) << "trial " << trial << " sample " << i;
    // The rollout a tool draws (rolled out again on request) is the one judged.
    const Trajectory tr = r.trajectory(static_cast<int>(i));
    ASSERT_EQ(tr.poses.size(), e.poses.size()) << "trial " << trial << " sample " << i;
    for (std::size_t k = 0; k < e.poses.size(); ++k)
      ASSERT_TRUE(tr.poses[k].x == e.poses[k].x && tr.poses[k].y == e.poses[k].y &&
                  tr.poses[k].theta == e.poses[k].theta)
          << "trial " << trial << " sample " << i << " pose " << k;
    ++tally.compared;
    tally.inadmissible += e.admissible ? 0 : 1;
    tally.below_cap += e.capped_min < opt.safety.clearance_cap_m ? 1 : 0;
    tally.near_threshold += (e.safe_time >= 0.0 && e.safe_time < opt.rollout.horizon_s) ? 1 : 0;
  }
  // Beyond the samples only the escape manoeuvre may follow.
  for (std::size_t i = n; i < r.candidates.size(); ++i) EXPECT_TRUE(r.candidates[i].escape_manoeuvre);
  EXPECT_EQ(r.chosen, ref.chosen) << "trial " << trial;
  if (ref.chosen >= 0) {
    ++tally.chosen_ok;
    EXPECT_EQ(r.status, DwaStatus::ok);
    EXPECT_EQ(r.command, ref.candidates[static_cast<std::size_t>(ref.chosen)].twist) << "trial " << trial;
  } else {
    EXPECT_NE(r.status, DwaStatus::ok);
  }
}

/// `contexts` seeded trials of compare_trial, with their counts printed.
Tally run_trials(std::uint64_t seed, int contexts, bool stress) {
  Rng rng(seed);
  Tally t;
  for (int trial = 0; trial < contexts; ++trial) compare_trial(rng, trial, stress, t);
  std::cout << "[ info ] " << t.chosen_ok << " of " << contexts << " contexts chose a sample; " << t.compared
            << " samples compared, " << t.inadmissible << " inadmissible, " << t.below_cap << " below the cap, "
            << t.near_threshold << " unsafe within the horizon\n";
  return t;
}

}  // namespace

/// 160 seeded contexts: both presets; the default Mecanum disc, a 0.7 x 0.45 m
/// rectangle (three discs) and a differential drive; 0-12 moving obstacles (discs and
/// squares) mostly within 4 m of the robot; a static map of random rectangles; a safety
/// margin in a third of them; the full 2001-sample window.
TEST(DwaReference, PlanMatchesAnEveryPoseReferenceOnRandomContexts) {
  const Tally t = run_trials(1313, 160, false);
  // The contexts must exercise both outcomes and clearances below the cap.
  EXPECT_GT(t.chosen_ok, 100);
  EXPECT_GT(t.inadmissible, 1000);
  EXPECT_GT(t.below_cap, t.compared / 4);
  EXPECT_LT(t.below_cap, t.compared);
}

/// The batch evaluation of plan() (local/clearance_batch.hpp: structure-of-arrays
/// rollouts per turn rate, squared-distance prefilters, rows skipped by their box
/// bound; the guidance projection pruned by blocks) against the every-pose reference
/// on 240 more seeded contexts chosen for its edge cases (compare_trial's `stress`).
TEST(DwaReference, BatchMatchesTheReferenceOnStressContexts) {
  const Tally t = run_trials(2027, 240, true);
  // Both outcomes, and many samples unsafe within the horizon (the prefilters fire).
  EXPECT_GT(t.chosen_ok, 40);
  EXPECT_GT(t.inadmissible, 1000);
  EXPECT_GT(t.near_threshold, t.compared / 10);
  EXPECT_GT(t.below_cap, t.compared / 4);
}
