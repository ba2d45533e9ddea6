#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "chargenav/core/error.hpp"
#include "chargenav/core/random.hpp"
#include "chargenav/robot/footprint.hpp"
#include "chargenav/robot/kinematics.hpp"
#include "chargenav/robot/robot_model.hpp"

using namespace chargenav;

namespace {
Twist2 random_twist(Rng& rng, double scale = 2.0) {
  return {rng.uniform(-scale, scale), rng.uniform(-scale, scale), rng.uniform(-scale, scale)};
}
MecanumGeometry random_geometry(Rng& rng) {
  return {rng.uniform(0.03, 0.2), rng.uniform(0.1, 0.6), rng.uniform(0.1, 0.6)};
}
}  // namespace

TEST(Mecanum, TwistRoundTripThroughWheels) {
  Rng rng(11);
  for (int i = 0; i < 2000; ++i) {
    const MecanumGeometry g = random_geometry(rng);
    const Twist2 t = random_twist(rng);
    const Twist2 back = mecanum_forward(g, mecanum_inverse(g, t));
    EXPECT_NEAR(back.vx, t.vx, 1e-12);
    EXPECT_NEAR(back.vy, t.vy, 1e-12);
    EXPECT_NEAR(back.wz, t.wz, 1e-12);
  }
}

TEST(Mecanum, InverseOfForwardIsAProjectionOntoConsistentWheelSpeeds) {
  // Four wheels, three body DOF: inverse(forward(w)) is the least-squares consistent
  // part of w; applying it twice changes nothing, and consistent w are fixed points.
  Rng rng(12);
  for (int i = 0; i < 500; ++i) {
    const MecanumGeometry g = random_geometry(rng);
    const MecanumWheels w{rng.uniform(-10, 10), rng.uniform(-10, 10), rng.uniform(-10, 10), rng.uniform(-10, 10)};
    const MecanumWheels p1 = mecanum_inverse(g, mecanum_forward(g, w));
    const MecanumWheels p2 = mecanum_inverse(g, mecanum_forward(g, p1));
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(p1[k], p2[k], 1e-9);
    // The removed part is a multiple of the one null mode (+1, +1, -1, -1) of the
    // forward map (front pair against rear pair: the wheels fight, the body stays).
    const double c = (w[0] - p1[0]);
    EXPECT_NEAR(w[1] - p1[1], c, 1e-9);
    EXPECT_NEAR(w[2] - p1[2], -c, 1e-9);
    EXPECT_NEAR(w[3] - p1[3], -c, 1e-9);
    const Twist2 null_twist = mecanum_forward(g, {1.0, 1.0, -1.0, -1.0});
    EXPECT_NEAR(std::abs(null_twist.vx) + std::abs(null_twist.vy) + std::abs(null_twist.wz), 0.0, 1e-12);
  }
}

TEST(Mecanum, SignConventionOfTheStandardForm) {
  const MecanumGeometry g{0.1, 0.3, 0.2};
  // Forward: all wheels forward at the same speed.
  MecanumWheels w = mecanum_inverse(g, {1.0, 0.0, 0.0});
  for (double x : w) EXPECT_NEAR(x, 10.0, 1e-12);
  // Strafe left: FL and RR backward, FR and RL forward.
  w = mecanum_inverse(g, {0.0, 1.0, 0.0});
  EXPECT_NEAR(w[front_left], -10.0, 1e-12);
  EXPECT_NEAR(w[front_right], 10.0, 1e-12);
  EXPECT_NEAR(w[rear_left], 10.0, 1e-12);
  EXPECT_NEAR(w[rear_right], -10.0, 1e-12);
  // Counter-clockwise: left wheels backward, right wheels forward, by l wz / r.
  w = mecanum_inverse(g, {0.0, 0.0, 1.0});
  EXPECT_NEAR(w[front_left], -5.0, 1e-12);
  EXPECT_NEAR(w[front_right], 5.0, 1e-12);
  EXPECT_NEAR(w[rear_left], -5.0, 1e-12);
  EXPECT_NEAR(w[rear_right], 5.0, 1e-12);
}

TEST(Mecanum, WheelLimitEqualsTheL1Coupling) {
  // max_i |w_i| = (|vx| + |vy| + l |wz|) / r: the four wheels carry all sign patterns.
  Rng rng(13);
  RobotModel m = default_mecanum_robot();
  for (int i = 0; i < 2000; ++i) {
    const Twist2 t = random_twist(rng);
    const double l1 = (std::abs(t.vx) + std::abs(t.vy) + m.mecanum.lever_m() * std::abs(t.wz)) /
                      m.mecanum.wheel_radius_m;
    EXPECT_NEAR(m.max_wheel_speed(t), l1, 1e-9);
  }
}

TEST(DiffDrive, RoundTripAndNoStrafing) {
  Rng rng(14);
  for (int i = 0; i < 1000; ++i) {
    const DiffDriveGeometry g{rng.uniform(0.03, 0.2), rng.uniform(0.1, 0.5)};
    const Twist2 t{rng.uniform(-2, 2), 0.0, rng.uniform(-2, 2)};
    const Twist2 back = diff_forward(g, diff_inverse(g, t));
    EXPECT_NEAR(back.vx, t.vx, 1e-12);
    EXPECT_EQ(back.vy, 0.0);
    EXPECT_NEAR(back.wz, t.wz, 1e-12);
  }
}

TEST(RobotModel, FeasibilityMatchesBoundsAndWheelSpeedsOnRandomTwists) {
  Rng rng(15);
  for (const RobotModel& m : {default_mecanum_robot(), default_diff_drive_robot()}) {
    int feasible = 0, infeasible = 0;
    for (int i = 0; i < 5000; ++i) {
      Twist2 t = random_twist(rng, 1.6);
      if (!m.holonomic() && rng.bernoulli(0.8)) t.vy = 0.0;
      const VelocityLimits& v = m.velocity;
      const bool bounds = t.vx >= v.vx_min && t.vx <= v.vx_max &&
                          std::abs(t.vy) <= (m.holonomic() ? v.vy_max : 0.0) && std::abs(t.wz) <= v.wz_max;
      bool wheels = true;
      if (m.holonomic()) {
        for (double w : mecanum_inverse(m.mecanum, t)) wheels &= std::abs(w) <= m.wheel_speed_max;
      } else {
        const DiffWheels w = diff_inverse(m.diff, t);
        wheels = std::abs(w.left) <= m.wheel_speed_max && std::abs(w.right) <= m.wheel_speed_max;
      }
      const bool expect = bounds && wheels;
      EXPECT_EQ(m.feasible(t, 0.0), expect) << to_string(m.kind) << " " << t.vx << " " << t.vy << " " << t.wz;
      (expect ? feasible : infeasible)++;
      // The wheel limit couples: some twists inside the body box are still infeasible.
    }
    EXPECT_GT(feasible, 100);
    EXPECT_GT(infeasible, 100);
  }
  // The coupling bites for the default Mecanum robot: each axis at its bound alone is
  // fine, all three together exceed r * w_max.
  const RobotModel m = default_mecanum_robot();
  EXPECT_TRUE(m.feasible({m.velocity.vx_max, 0.0, 0.0}));
  EXPECT_TRUE(m.feasible({0.0, m.velocity.vy_max, 0.0}));
  EXPECT_TRUE(m.feasible({0.0, 0.0, m.velocity.wz_max}));
  EXPECT_TRUE(m.within_velocity_limits({m.velocity.vx_max, m.velocity.vy_max, m.velocity.wz_max}));
  EXPECT_FALSE(m.feasible({m.velocity.vx_max, m.velocity.vy_max, m.velocity.wz_max}));
  // A differential drive cannot strafe.
  EXPECT_FALSE(default_diff_drive_robot().feasible({0.0, 0.1, 0.0}));
}

TEST(RobotModel, ValidateNamesTheField) {
  RobotModel m = default_mecanum_robot();
  EXPECT_NO_THROW(m.validate());
  m.accel.ay = 0.0;
  try {
    m.validate();
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("accel.ay"), std::string::npos) << e.what();
  }
  m = default_mecanum_robot();
  m.velocity.vx_max = std::nan("");
  EXPECT_THROW(m.validate(), InvalidInput);
  m = default_mecanum_robot();
  m.mecanum.wheel_radius_m = -1.0;
  EXPECT_THROW(m.validate(), InvalidInput);
  m = default_mecanum_robot();
  m.wheel_speed_max = std::numeric_limits<double>::infinity();
  EXPECT_NO_THROW(m.validate());
  EXPECT_TRUE(m.feasible({m.velocity.vx_max, m.velocity.vy_max, m.velocity.wz_max}));
  m.footprint.shape = FootprintShape::rectangle;
  m.footprint.width_m = 0.0;
  EXPECT_THROW(m.validate(), InvalidInput);
}

TEST(Footprint, CoveringCirclesCoverTheRectangle) {
  Rng rng(16);
  for (int trial = 0; trial < 200; ++trial) {
    Footprint f;
    f.shape = FootprintShape::rectangle;
    f.length_m = rng.uniform(0.2, 2.0);
    f.width_m = rng.uniform(0.2, 2.0);
    f.covering_circles = static_cast<int>(rng.uniform_int(0, 5));
    f.covering_rows = static_cast<int>(rng.uniform_int(1, 3));
    const std::vector<Circle> cs = covering_circles(f);
    ASSERT_FALSE(cs.empty());
    if (f.covering_circles > 0) EXPECT_EQ(static_cast<int>(cs.size()), f.covering_circles * f.covering_rows);
    EXPECT_EQ(cs.size() % static_cast<std::size_t>(f.covering_rows), 0u);
    for (int i = 0; i < 500; ++i) {
      const Vec2 p{rng.uniform(-f.length_m / 2, f.length_m / 2), rng.uniform(-f.width_m / 2, f.width_m / 2)};
      const bool covered = std::any_of(cs.begin(), cs.end(), [&](const Circle& c) {
        return distance(p, c.center) <= c.radius + 1e-12;
      });
      EXPECT_TRUE(covered) << "point (" << p.x << ", " << p.y << ") of " << f.length_m << "x" << f.width_m;
    }
    // The corners are covered too, and the cover is not absurdly loose.
    const double half_diag = std::hypot(f.length_m, f.width_m) / 2.0;
    EXPECT_GE(bounding_radius(cs), half_diag - 1e-12);
    EXPECT_LE(bounding_radius(cs), half_diag + std::min(f.length_m, f.width_m));
  }
  // NB: each disc circumscribes its cell: some corner of the rectangle lies on a disc
  // of every row's outermost pair, so none is larger than it needs to be.
  Footprint r2;
  r2.shape = FootprintShape::rectangle;
  r2.length_m = 0.6;
  r2.width_m = 0.5;
  r2.covering_rows = 2;
  const std::vector<Circle> six = covering_circles(r2);
  ASSERT_EQ(six.size(), 6u);  // ceil(2 x 0.6 / 0.5) = 3 per row
  for (const Circle& d : six) EXPECT_NEAR(d.radius, std::hypot(0.1, 0.125), 1e-12);
  EXPECT_NEAR(distance(six.back().center, Vec2{0.3, 0.25}), six.back().radius, 1e-12);
  // The overhang beyond the ends: 2 rows 0.06 m, one row of 2 discs 0.14 m (footprint.hpp).
  Footprint r1 = r2;
  r1.covering_rows = 1;
  auto overhang_x = [](const std::vector<Circle>& v) {
    double o = 0.0;
    for (const Circle& d : v) o = std::max(o, d.center.x + d.radius - 0.3);
    return o;
  };
  EXPECT_NEAR(overhang_x(six), 0.2 + std::hypot(0.1, 0.125) - 0.3, 1e-12);
  EXPECT_NEAR(overhang_x(covering_circles(r1)), 0.15 + std::hypot(0.15, 0.25) - 0.3, 1e-12);
  // One row is the cover before rows existed: discs on the axis.
  for (const Circle& d : covering_circles(r1)) EXPECT_EQ(d.center.y, 0.0);
  r2.covering_rows = 0;
  EXPECT_THROW(covering_circles(r2), InvalidInput);
  r2.covering_rows = 9;
  try {
    r2.validate();
    FAIL() << "covering_rows 9 accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("footprint.covering_rows"), std::string::npos) << e.what();
  }

  Footprint c;  // default: one circle at the origin
  const auto one = covering_circles(c);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].center, (Vec2{0.0, 0.0}));
  EXPECT_EQ(one[0].radius, c.radius_m);
}
