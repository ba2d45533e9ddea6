// C++20 side of core_api.hpp: SimCore over the simulator's World and lidar.
#include <algorithm>

#include "chargenav/bridge/messages.hpp"
#include "chargenav/robot/motion.hpp"
#include "chargenav/sim/lidar.hpp"
#include "chargenav/sim/realism.hpp"
#include "chargenav/sim/scenario.hpp"
#include "chargenav/sim/world.hpp"
#include "core_api.hpp"

namespace chargenav::ros1 {

struct SimCore::Impl {
  Impl(const std::string& path, long long seed_in, const std::string& realism)
      : sc(load_scenario(path)), seed(seed_in >= 0 ? static_cast<std::uint64_t>(seed_in) : sc.seed),
        world(sc.truth(), sc.world->moving, seed, sc.episode.world),
        lidar(realism_level(parse_realism_level(realism)).lidar, seed * 0x9E3779B97F4A7C15ull + 0x54),
        pose(sc.task.start), h(sc.episode.control_period_s / sc.episode.physics_substeps) {}
  Scenario sc;
  std::uint64_t seed;
  World world;
  SimulatedLidar lidar;
  LaserScan scan;
  Pose2 pose;
  Twist2 twist{}, cmd{};
  double h;
  double t = 0.0;
  bool in_contact = false;
};

SimCore::SimCore(const std::string& scenario, long long seed, const std::string& realism)
    : impl_(std::make_unique<Impl>(scenario, seed, realism)) {}
SimCore::~SimCore() = default;

std::string SimCore::name() const { return impl_->sc.name; }
std::uint64_t SimCore::seed() const { return impl_->seed; }
double SimCore::step_s() const { return impl_->h; }
Pose SimCore::start() const { return Pose{impl_->sc.task.start.x, impl_->sc.task.start.y, impl_->sc.task.start.theta}; }

Pose SimCore::goal() const { return Pose{impl_->sc.task.goal.x, impl_->sc.task.goal.y, impl_->sc.task.goal.theta}; }
double SimCore::goal_tolerance_m() const { return impl_->sc.episode.goal_tolerance_m; }
double SimCore::time_limit_s() const { return impl_->sc.episode.time_limit_s; }

GridData SimCore::known_map() const {
  const OccupancyGridMsg m = grid_to_message(impl_->sc.world->known);
  return GridData{m.width, m.height, m.resolution, Pose{m.origin.x, m.origin.y, m.origin.theta}, m.data};
}

void SimCore::set_command(const Vel& body) {
  Impl& s = *impl_;
  s.cmd = Twist2{body.vx, body.vy, body.wz};
  if (s.sc.episode.actuation == Actuation::immediate)
    s.twist = accelerate_toward(s.sc.robot, s.twist, s.cmd, s.sc.episode.control_period_s);
}

SimStep SimCore::step() {
  Impl& s = *impl_;
  // The motors ramp toward the command under the acceleration limits (Actuation::ramp).
  if (s.sc.episode.actuation == Actuation::ramp) s.twist = accelerate_toward(s.sc.robot, s.twist, s.cmd, s.h);
  if (!s.sc.robot.holonomic()) s.twist.vy = 0.0;
  s.pose = integrate_twist(s.pose, s.twist, s.h);
  s.world.step(s.h);
  s.t += s.h;
  const PlacedFootprint fp = place_footprint(s.sc.robot.footprint, s.pose);
  const double tol = s.sc.episode.contact_tolerance_m;
  const double ds = s.world.static_distance(fp), dm = s.world.moving_distance(fp);
  const bool contact = std::min(ds, dm) <= tol;
  SimStep out{contact && !s.in_contact, ds <= tol};
  s.in_contact = contact;
  return out;
}

double SimCore::time() const { return impl_->t; }
Pose SimCore::pose() const { return Pose{impl_->pose.x, impl_->pose.y, impl_->pose.theta}; }
Vel SimCore::twist() const { return Vel{impl_->twist.vx, impl_->twist.vy, impl_->twist.wz}; }
bool SimCore::scan_due() const { return impl_->lidar.due(impl_->t); }

ScanData SimCore::scan() {
  Impl& s = *impl_;
  s.lidar.scan(s.world, s.pose, s.t, s.scan);
  ScanData d;
  d.stamp = s.t;
  d.angle_min = s.scan.angle_min;
  d.angle_increment = s.scan.angle_increment;
  d.angle_max = s.scan.angle_min + static_cast<double>(s.scan.size() > 0 ? s.scan.size() - 1 : 0) * s.scan.angle_increment;
  d.range_min = s.scan.range_min;
  d.range_max = s.scan.range_max;
  d.ranges.assign(s.scan.ranges.begin(), s.scan.ranges.end());
  return d;
}

std::vector<Disc> SimCore::obstacles() const {
  std::vector<Disc> out;
  int id = 0;
  for (const MovingObstacle& o : impl_->world.moving())
    out.push_back(Disc{id++, o.position.x, o.position.y, 2.0 * o.size, o.shape == ObstacleShape::square});
  return out;
}

}  // namespace chargenav::ros1
