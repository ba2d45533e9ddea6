// C++20 side of core_api.hpp: NodeCore over the bridge's Navigator, and the helpers.
#include <cmath>

#include "chargenav/bridge/navigator.hpp"
#include "chargenav/grid/map_io.hpp"
#include "core_api.hpp"

namespace chargenav::ros1 {

namespace {
Pose2 to_c(const Pose& p) { return Pose2{p.x, p.y, p.yaw}; }
Pose from_c(const Pose2& p) { return Pose{p.x, p.y, p.theta}; }
State from_c(GoalState s) {
  switch (s) {
    case GoalState::pending: return State::pending;
    case GoalState::active: return State::active;
    case GoalState::succeeded: return State::succeeded;
    case GoalState::aborted: return State::aborted;
    case GoalState::preempted: return State::preempted;
  }
  return State::aborted;
}
GridData from_c(const OccupancyGridMsg& m) {
  return GridData{m.width, m.height, m.resolution, from_c(m.origin), m.data};
}
}  // namespace

const char* state_name(State s) {
  switch (s) {
    case State::pending: return "PENDING";
    case State::active: return "ACTIVE";
    case State::succeeded: return "SUCCEEDED";
    case State::aborted: return "ABORTED";
    case State::preempted: return "PREEMPTED";
  }
  return "?";
}

Pose compose(const Pose& a, const Pose& b) { return from_c(chargenav::compose(to_c(a), to_c(b))); }
Pose inverse(const Pose& a) { return from_c(chargenav::inverse(to_c(a))); }
double yaw_from_quaternion(double x, double y, double z, double w) {
  return chargenav::yaw_from_quaternion(Quaternion{x, y, z, w});
}
void quaternion_from_yaw(double yaw, double q[4]) {
  const Quaternion r = chargenav::quaternion_from_yaw(yaw);
  q[0] = r.x;
  q[1] = r.y;
  q[2] = r.z;
  q[3] = r.w;
}
Vel command_twist(double linear_x, double linear_y, double angular_z) {
  TwistMsg m;
  m.linear_x = linear_x;
  m.linear_y = linear_y;
  m.angular_z = angular_z;
  const Twist2 t = command_to_twist(m);
  return Vel{t.vx, t.vy, t.wz};
}

struct NodeCore::Impl {
  explicit Impl(NavigatorOptions o) : nav(std::move(o)) {}
  Navigator nav;
  LaserScan scan;
  bool has_scan = false;
};

namespace {
NavigatorOptions options_of(const std::vector<std::pair<std::string, std::string>>& settings) {
  NavigatorOptions o;
  apply_navigator_settings(o, settings);
  return o;
}
}  // namespace

NodeCore::NodeCore(const std::vector<std::pair<std::string, std::string>>& settings)
    : impl_(std::make_unique<Impl>(options_of(settings))) {}
NodeCore::~NodeCore() = default;

double NodeCore::control_period_s() const { return impl_->nav.options().control_period_s; }
std::string NodeCore::preset() const { return std::string(to_string(impl_->nav.options().preset)); }

GridData NodeCore::load_map_file(const std::string& path) {
  MapLoadOptions mo;
  mo.unknown = impl_->nav.options().grid.unknown;
  LoadedMap lm = load_map(path, mo);
  const GridData out = from_c(grid_to_message(lm.grid, lm.unknown));
  impl_->nav.set_map(std::move(lm.grid), std::move(lm.unknown));
  return out;
}

void NodeCore::set_map(const GridData& g) {
  OccupancyGridMsg m;
  m.width = g.width;
  m.height = g.height;
  m.resolution = g.resolution;
  m.origin = to_c(g.origin);
  m.data = g.data;
  ConvertedGrid c = grid_from_message(m, impl_->nav.options().grid);
  impl_->nav.set_map(std::move(c.grid), std::move(c.unknown));
}

void NodeCore::set_scan(const ScanData& s) {
  LaserScanMsg m;
  m.stamp = s.stamp;
  m.angle_min = s.angle_min;
  m.angle_max = s.angle_max;
  m.angle_increment = s.angle_increment;
  m.range_min = s.range_min;
  m.range_max = s.range_max;
  m.ranges = s.ranges;
  impl_->scan = scan_from_message(m);
  impl_->has_scan = true;
}

double NodeCore::scan_stamp() const { return impl_->scan.stamp; }

State NodeCore::begin_goal(double t, const Pose& goal, const Pose& pose, bool use_scan, bool* preempted) {
  const LaserScan* scan = use_scan && impl_->has_scan ? &impl_->scan : nullptr;
  return from_c(impl_->nav.begin_goal(t, to_c(goal), to_c(pose), scan, preempted));
}

bool NodeCore::cancel() { return impl_->nav.cancel(); }

CycleOut NodeCore::cycle(double t, const Pose& pose, const Vel& twist, const Pose& odom, bool use_scan,
                         const Pose& scan_pose, const Pose& scan_odom) {
  const LaserScan* scan = use_scan && impl_->has_scan ? &impl_->scan : nullptr;
  const Pose2 o = to_c(odom), sp = to_c(scan_pose), so = to_c(scan_odom);
  const NavigatorCycle c =
      impl_->nav.cycle(t, to_c(pose), Twist2{twist.vx, twist.vy, twist.wz}, scan, &o, &sp, &so);
  const TwistMsg cmd = twist_to_command(c.command);
  return CycleOut{Vel{cmd.linear_x, cmd.linear_y, cmd.angular_z}, c.active, c.ended, c.replanned};
}

State NodeCore::state() const { return from_c(impl_->nav.goal_state()); }
std::string NodeCore::message() const { return impl_->nav.goal_message(); }
std::string NodeCore::status_line() const { return impl_->nav.status_line(); }
int NodeCore::goal_count() const { return impl_->nav.goal_count(); }

std::vector<Pose> NodeCore::plan_poses() const {
  std::vector<Pose> out;
  if (const FusedController* c = impl_->nav.controller())
    for (const Pose2& p : path_poses(c->plan().path)) out.push_back(from_c(p));
  return out;
}

std::vector<Disc> NodeCore::key_points() const {
  std::vector<Disc> out;
  if (const FusedController* c = impl_->nav.controller()) {
    int id = 0;
    for (const KeyPoint& k : c->plan().key_points) {
      out.push_back(Disc{id, k.point.x, k.point.y, 0.2, id == static_cast<int>(c->key_index())});
      ++id;
    }
  }
  return out;
}

std::vector<Disc> NodeCore::tracks() const {
  std::vector<Disc> out;
  if (const FusedController* c = impl_->nav.controller())
    for (const Track& t : c->tracking().tracker().tracks())
      if (t.confirmed) out.push_back(Disc{t.id, t.position.x, t.position.y, 2.0 * t.radius + 0.1, false});
  return out;
}

}  // namespace chargenav::ros1
