#pragma once
/// The boundary between the ROS 1 nodes and chargenav, in C++17.
///
/// NB: ROS 1's generated message headers do not compile as C++20 (they use
/// std::allocator<void>::rebind, which C++20 removed), and chargenav's headers need
/// C++20. So the nodes' ROS code (chargenav_ros1_*.cpp, ros_convert.cpp) is C++17 and sees
/// only this header: plain structs and two small classes, NodeCore (over the bridge's
/// Navigator) and SimCore (over the simulator's World and lidar), implemented in C++20
/// (node_core.cpp, sim_core.cpp). Every rule lives in the bridge (bridge/*.hpp, unit-tested).
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace chargenav::ros1 {

struct Pose {
  double x = 0.0, y = 0.0, yaw = 0.0;
};
struct Vel {
  double vx = 0.0, vy = 0.0, wz = 0.0;
};
/// nav_msgs/OccupancyGrid's content (bridge OccupancyGridMsg).
struct GridData {
  int width = 0, height = 0;
  double resolution = 0.0;
  Pose origin{};
  std::vector<std::int8_t> data;
};
/// sensor_msgs/LaserScan's content (bridge LaserScanMsg).
struct ScanData {
  double stamp = 0.0, angle_min = 0.0, angle_max = 0.0, angle_increment = 0.0, range_min = 0.0, range_max = 0.0;
  std::vector<float> ranges;
};
/// A disc to draw (key points, tracks, obstacles).
struct Disc {
  int id = 0;
  double x = 0.0, y = 0.0, diameter = 0.0;
  bool highlight = false;  ///< the key point tracked; a square obstacle
};
enum class State { pending, active, succeeded, aborted, preempted };
const char* state_name(State s);

/// Planar transforms (bridge/messages.hpp compose, inverse) and quaternions.
Pose compose(const Pose& a, const Pose& b);
Pose inverse(const Pose& a);
double yaw_from_quaternion(double x, double y, double z, double w);
/// (x, y, z, w) of the rotation by yaw about +z.
void quaternion_from_yaw(double yaw, double q[4]);
/// The body twist of a Twist message (linear.x, linear.y, angular.z; non-finite -> 0).
Vel command_twist(double linear_x, double linear_y, double angular_z);

struct CycleOut {
  Vel command{};
  bool active = false, ended = false, replanned = false;
};

/// The navigation node's logic (bridge Navigator). Errors are std::exception with the
/// bridge's message (naming the parameter or field).
class NodeCore {
 public:
  /// `settings`: name = text, by the declared option names (apply_navigator_settings).
  explicit NodeCore(const std::vector<std::pair<std::string, std::string>>& settings);
  ~NodeCore();
  NodeCore(const NodeCore&) = delete;
  NodeCore& operator=(const NodeCore&) = delete;
  double control_period_s() const;
  std::string preset() const;
  /// Loads a map file (load_map: ROS YAML, text, MovingAI, npy), takes it and returns it
  /// as the message to publish on /map.
  GridData load_map_file(const std::string& path);
  /// A /map message (throws naming the field when it is refused).
  void set_map(const GridData& g);
  /// A new scan (throws naming the field when it is refused); the next call with
  /// use_scan = true gives it to the controller.
  void set_scan(const ScanData& s);
  double scan_stamp() const;
  State begin_goal(double t, const Pose& goal, const Pose& pose, bool use_scan, bool* preempted);
  bool cancel();
  /// `pose`, `odom`: the latest; `scan_pose`, `scan_odom`: at the scan's stamp (used with use_scan).
  CycleOut cycle(double t, const Pose& pose, const Vel& twist, const Pose& odom, bool use_scan, const Pose& scan_pose,
                 const Pose& scan_odom);
  State state() const;
  std::string message() const;
  std::string status_line() const;
  int goal_count() const;
  std::vector<Pose> plan_poses() const;
  std::vector<Disc> key_points() const;
  /// Confirmed tracks (the map frame, to within the localisation's correction since the goal began).
  std::vector<Disc> tracks() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One step of the simulated robot.
struct SimStep {
  bool contact_began = false;
  bool static_contact = false;
};

/// The simulated robot (World, lidar, the robot's motors under its acceleration limits).
class SimCore {
 public:
  SimCore(const std::string& scenario, long long seed, const std::string& realism);
  ~SimCore();
  SimCore(const SimCore&) = delete;
  SimCore& operator=(const SimCore&) = delete;
  std::string name() const;
  std::uint64_t seed() const;
  double step_s() const;     ///< control period / physics sub-steps
  Pose start() const;
  Pose goal() const;  ///< the scenario's goal (a client sends it: the simulator publishes it as ~goal)
  double goal_tolerance_m() const;
  double time_limit_s() const;
  GridData known_map() const;
  /// A command received now. With the scenario's actuation `immediate` (the default) the
  /// twist moves toward it at once by at most a_i * control period and is held; with
  /// `ramp` each step moves it by a_i * step_s().
  void set_command(const Vel& body);
  /// Advances time by step_s(): the twist (ramp), the pose, the moving obstacles.
  SimStep step();
  double time() const;  ///< simulated time since the start (s)
  Pose pose() const;
  Vel twist() const;
  /// True when a scan is due now; scan() takes it.
  bool scan_due() const;
  ScanData scan();
  std::vector<Disc> obstacles() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace chargenav::ros1
