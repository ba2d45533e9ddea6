/// chargenav_ros1_sim: a robot in chargenav's simulated world, as a ROS 1 node (docs/ros.md).
///
/// Loads ~scenario (a scenario YAML, docs/scenarios.md) with ~seed; subscribes /cmd_vel
/// (a body twist: linear.x, linear.y, angular.z); moves the robot under the scenario's
/// acceleration limits (its `actuation`: immediate, each command reached at once as far as
/// a_i * control period allows and held; or ramp) and the moving obstacles; and
/// publishes /clock (simulated time, ~rate_factor times real time), /odom (odom frame: the
/// start pose is its origin), /tf (odom -> base_link; map -> odom on /tf_static unless
/// ~publish_map_odom is false), /scan (the simulated lidar of ~realism's level, default
/// realistic: occlusion, noise, dropout), the known map on /map (latched, unless
/// ~publish_map is false) and the ground truth on separate topics:
/// /ground_truth/odom (the true pose in the map frame) and /ground_truth/obstacles (the
/// moving obstacles as a MarkerArray). It sets ~goal and ~start ([x, y, yaw] of the scenario's),
/// ~goal_tolerance_m and ~time_limit_s for clients. A contact with an obstacle is logged (ROS_WARN).
#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>
#include <visualization_msgs/MarkerArray.h>

#include <string>
#include <vector>

#include "core_api.hpp"
#include "ros_convert.hpp"

namespace chargenav::ros1 {
namespace {

struct SimParams {
  std::string scenario;
  int seed = -1;  ///< < 0: the scenario's
  double rate_factor = 1.0;
  std::string realism = "realistic";
  bool publish_map = true;
  bool publish_map_odom = true;
  double cmd_timeout_s = 0.5;
  double start_time_s = 1.0;  ///< simulated time of the first step (ROS reads time 0 as "unset")
};

class SimNode {
 public:
  SimNode(ros::NodeHandle& nh, const SimParams& p) : p_(p), sim_(p.scenario, p.seed, p.realism) {
    clock_pub_ = nh.advertise<rosgraph_msgs::Clock>("clock", 10);
    odom_pub_ = nh.advertise<nav_msgs::Odometry>("odom", 10);
    scan_pub_ = nh.advertise<sensor_msgs::LaserScan>("scan", 5);
    truth_pub_ = nh.advertise<nav_msgs::Odometry>("ground_truth/odom", 10);
    obstacles_pub_ = nh.advertise<visualization_msgs::MarkerArray>("ground_truth/obstacles", 2);
    if (p.publish_map) map_pub_ = nh.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
    cmd_sub_ = nh.subscribe("cmd_vel", 10, &SimNode::on_cmd_, this);
    if (p.publish_map) map_pub_.publish(to_ros(sim_.known_map(), "map", stamp_()));
    if (p.publish_map_odom) {
      geometry_msgs::TransformStamped tf;
      tf.header.stamp = stamp_();
      tf.header.frame_id = "map";
      tf.child_frame_id = "odom";
      tf.transform = transform_to_ros(sim_.start());  // the odom frame starts at the start pose
      static_tf_.sendTransform(tf);
    }
    // The scenario's goal, for clients (tests, scripts): ~goal [x, y, yaw], ~goal_tolerance_m, ~time_limit_s.
    ros::NodeHandle pnh("~");
    const Pose g = sim_.goal();
    pnh.setParam("goal", std::vector<double>{g.x, g.y, g.yaw});
    const Pose s0 = sim_.start();
    pnh.setParam("start", std::vector<double>{s0.x, s0.y, s0.yaw});
    pnh.setParam("goal_tolerance_m", sim_.goal_tolerance_m());
    pnh.setParam("time_limit_s", sim_.time_limit_s());
    const Pose s = sim_.start();
    ROS_INFO("chargenav sim: scenario %s (seed %llu), robot at (%.3f, %.3f), step %.3f s, %.2fx real time",
             sim_.name().c_str(), static_cast<unsigned long long>(sim_.seed()), s.x, s.y, sim_.step_s(), p.rate_factor);
  }

  void run() {
    const ros::WallTime wall0 = ros::WallTime::now();
    publish_(true);
    while (ros::ok()) {
      ros::spinOnce();
      if (!timed_out_ && sim_.time() - cmd_t_ > p_.cmd_timeout_s) {
        timed_out_ = true;  // no command for cmd_timeout_s: stop
        sim_.set_command(Vel{});
      }
      const SimStep st = sim_.step();
      if (st.contact_began) {
        const Pose q = sim_.pose();
        ROS_WARN("chargenav sim: t = %.2f s: contact with a %s obstacle at (%.3f, %.3f)", stamp_().toSec(),
                 st.static_contact ? "static" : "moving", q.x, q.y);
      }
      publish_(false);
      const ros::WallTime due = wall0 + ros::WallDuration(sim_.time() / p_.rate_factor);
      const ros::WallDuration left = due - ros::WallTime::now();
      if (left > ros::WallDuration(0)) left.sleep();
    }
  }

 private:
  ros::Time stamp_() const { return ros::Time(p_.start_time_s + sim_.time()); }

  void on_cmd_(const geometry_msgs::Twist::ConstPtr& m) {
    sim_.set_command(command_twist(m->linear.x, m->linear.y, m->angular.z));
    cmd_t_ = sim_.time();
    timed_out_ = false;
  }

  void publish_(bool first) {
    const ros::Time now = stamp_();
    rosgraph_msgs::Clock c;
    c.clock = now;
    clock_pub_.publish(c);
    const Pose odom = compose(inverse(sim_.start()), sim_.pose());
    odom_pub_.publish(odometry_to_ros(odom, sim_.twist(), "odom", "base_link", now));
    truth_pub_.publish(odometry_to_ros(sim_.pose(), sim_.twist(), "map", "base_link", now));
    geometry_msgs::TransformStamped tf;
    tf.header.stamp = now;
    tf.header.frame_id = "odom";
    tf.child_frame_id = "base_link";
    tf.transform = transform_to_ros(odom);
    tf_.sendTransform(tf);
    if (first || sim_.scan_due()) {
      ScanData s = sim_.scan();
      scan_pub_.publish(to_ros(s, "base_link", now));
    }
    if (++obstacle_tick_ % 5 == 0) publish_obstacles_(now);
  }

  void publish_obstacles_(const ros::Time& now) {
    visualization_msgs::MarkerArray a;
    for (const Disc& o : sim_.obstacles()) {
      visualization_msgs::Marker m;
      m.header.frame_id = "map";
      m.header.stamp = now;
      m.ns = "moving";
      m.id = o.id;
      m.type = o.highlight ? visualization_msgs::Marker::CUBE : visualization_msgs::Marker::CYLINDER;
      m.pose.position.x = o.x;
      m.pose.position.y = o.y;
      m.pose.orientation.w = 1.0;
      m.scale.x = m.scale.y = o.diameter;
      m.scale.z = 0.5;
      m.color.r = 0.9f;
      m.color.a = 0.8f;
      a.markers.push_back(m);
    }
    obstacles_pub_.publish(a);
  }

  SimParams p_;
  SimCore sim_;
  double cmd_t_ = -1e9;
  bool timed_out_ = true;
  long obstacle_tick_ = 0;
  ros::Publisher clock_pub_, odom_pub_, scan_pub_, truth_pub_, obstacles_pub_, map_pub_;
  ros::Subscriber cmd_sub_;
  tf2_ros::TransformBroadcaster tf_;
  tf2_ros::StaticTransformBroadcaster static_tf_;
};

}  // namespace
}  // namespace chargenav::ros1

int main(int argc, char** argv) {
  using namespace chargenav::ros1;
  ros::init(argc, argv, "chargenav_sim");
  ros::NodeHandle nh, pnh("~");
  SimParams p;
  pnh.param<std::string>("scenario", p.scenario, "");
  pnh.param("seed", p.seed, p.seed);
  pnh.param("rate_factor", p.rate_factor, p.rate_factor);
  pnh.param<std::string>("realism", p.realism, p.realism);
  pnh.param("publish_map", p.publish_map, p.publish_map);
  pnh.param("publish_map_odom", p.publish_map_odom, p.publish_map_odom);
  pnh.param("cmd_timeout_s", p.cmd_timeout_s, p.cmd_timeout_s);
  if (p.scenario.empty()) {
    ROS_FATAL("chargenav sim: parameter ~scenario: expected the path of a scenario YAML (docs/scenarios.md)");
    return 2;
  }
  if (!(p.rate_factor > 0.0) || !(p.rate_factor < 1000.0)) {
    ROS_FATAL("chargenav sim: parameter ~rate_factor: expected a number in (0, 1000), got %g", p.rate_factor);
    return 2;
  }
  try {
    SimNode node(nh, p);
    node.run();
  } catch (const std::exception& e) {
    ROS_FATAL("chargenav sim: %s", e.what());
    return 2;
  }
  return 0;
}
