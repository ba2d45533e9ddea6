/// chargenav_ros1_node: chargenav's fused planner in move_base's place (docs/ros.md).
///
/// A thin adapter: messages are copied into the middleware-free Navigator
/// (bridge/navigator.hpp, through core_api.hpp's NodeCore: this file is C++17, as ROS 1's
/// message headers need) and its results out. Subscribes /map (latched; or loads ~map and
/// publishes it), /odom, /scan; reads map -> odom -> base_link from tf2; serves the
/// move_base action and /move_base_simple/goal; publishes /cmd_vel, /plan, the key points
/// and tracked obstacles (chargenav/markers), a status line per goal (chargenav/status) and,
/// for latency measurements, chargenav/cmd_cause (the command with the stamp of the scan
/// it used). The control loop is a ros::Timer at ~control_period_s (sim time with use_sim_time).
#include <actionlib/server/simple_action_server.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TwistStamped.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <ros/ros.h>
#include <std_msgs/String.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include <cstdlib>
#include <memory>
#include <optional>
#include <string>

#include "core_api.hpp"
#include "ros_convert.hpp"

namespace chargenav::ros1 {

namespace {

using ActionServer = actionlib::SimpleActionServer<move_base_msgs::MoveBaseAction>;

/// The node's own string parameters (not declared options).
struct Frames {
  std::string map = "map", odom = "odom", base = "base_link";
};

visualization_msgs::Marker sphere_marker(const std::string& frame, const ros::Time& stamp, const std::string& ns,
                                         int id, double x, double y, double diameter, float r, float g, float b) {
  visualization_msgs::Marker m;
  m.header.frame_id = frame;
  m.header.stamp = stamp;
  m.ns = ns;
  m.id = id;
  m.type = visualization_msgs::Marker::SPHERE;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.position.x = x;
  m.pose.position.y = y;
  m.pose.orientation.w = 1.0;
  m.scale.x = m.scale.y = diameter;
  m.scale.z = 0.1;
  m.color.r = r;
  m.color.g = g;
  m.color.b = b;
  m.color.a = 0.8f;
  return m;
}

class NavNode {
 public:
  NavNode(ros::NodeHandle& nh, const std::vector<std::pair<std::string, std::string>>& settings, Frames frames,
          const std::string& map_file)
      : nh_(nh), frames_(std::move(frames)), nav_(settings), tf_listener_(tf_),
        server_(nh, "move_base", false) {
    cmd_pub_ = nh.advertise<geometry_msgs::Twist>("cmd_vel", 10);
    plan_pub_ = nh.advertise<nav_msgs::Path>("plan", 1, true);
    marker_pub_ = nh.advertise<visualization_msgs::MarkerArray>("chargenav/markers", 1);
    status_pub_ = nh.advertise<std_msgs::String>("chargenav/status", 10, true);
    cause_pub_ = nh.advertise<geometry_msgs::TwistStamped>("chargenav/cmd_cause", 10);
    map_pub_ = nh.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
    if (!map_file.empty()) load_map_file_(map_file);
    map_sub_ = nh.subscribe("map", 1, &NavNode::on_map_, this);
    odom_sub_ = nh.subscribe("odom", 10, &NavNode::on_odom_, this);
    scan_sub_ = nh.subscribe("scan", 5, &NavNode::on_scan_, this);
    simple_goal_sub_ = nh.subscribe("move_base_simple/goal", 1, &NavNode::on_simple_goal_, this);
    server_.registerGoalCallback([this] { on_action_goal_(); });
    server_.registerPreemptCallback([this] { on_action_preempt_(); });
    server_.start();
    // NB: the control timer starts just after the first scan, so that each cycle runs
    // just after a scan when the lidar's rate is the control rate (the scan's pose is then
    // a fifth of a period old); without scans it starts after one second.
    start_timer_ = nh.createTimer(ros::Duration(1.0), [this](const ros::TimerEvent&) { ensure_timer_(); }, true);
    ROS_INFO("chargenav: ready (preset %s, control period %.3f s); move_base action and /move_base_simple/goal",
             nav_.preset().c_str(), nav_.control_period_s());
  }

 private:
  void load_map_file_(const std::string& path) {
    const GridData g = nav_.load_map_file(path);
    map_pub_.publish(to_ros(g, frames_.map, ros::Time::now()));
    ROS_INFO("chargenav: map %s: %dx%d cells of %.3f m, published on /map", path.c_str(), g.width, g.height,
             g.resolution);
  }

  void on_map_(const ros::MessageEvent<nav_msgs::OccupancyGrid const>& ev) {
    if (ev.getPublisherName() == ros::this_node::getName()) return;  // our own ~map
    try {
      const GridData g = from_ros(*ev.getMessage());
      nav_.set_map(g);
      ROS_INFO("chargenav: new /map from %s: %dx%d cells of %.3f m (taken on the next plan)",
               ev.getPublisherName().c_str(), g.width, g.height, g.resolution);
    } catch (const std::exception& e) {
      ROS_ERROR("chargenav: /map from %s refused: %s", ev.getPublisherName().c_str(), e.what());
    }
  }

  void on_odom_(const nav_msgs::Odometry::ConstPtr& m) { twist_ = twist_from_ros(*m); }

  void ensure_timer_() {
    if (!timer_.isValid()) timer_ = nh_.createTimer(ros::Duration(nav_.control_period_s()), &NavNode::on_timer_, this);
  }

  void on_scan_(const sensor_msgs::LaserScan::ConstPtr& m) {
    // NB: a fifth of a period after the first scan, so that a tick never races the
    // scan of its own instant (the clock and the scan arrive on two connections).
    if (!timer_.isValid() && !phase_timer_.isValid())
      phase_timer_ = nh_.createTimer(ros::Duration(0.2 * nav_.control_period_s()),
                                     [this](const ros::TimerEvent&) { ensure_timer_(); }, true);
    try {
      nav_.set_scan(from_ros(*m));
      fresh_scan_ = true;
    } catch (const std::exception& e) {
      ROS_ERROR_THROTTLE(5.0, "chargenav: /scan refused: %s", e.what());
    }
  }

  /// A goal pose in the map frame (through tf when it is given in another frame).
  std::optional<Pose> goal_in_map_(const geometry_msgs::PoseStamped& g) {
    const Pose p = pose_from_ros(g.pose);
    if (g.header.frame_id.empty() || g.header.frame_id == frames_.map) return p;
    try {
      const auto t = tf_.lookupTransform(frames_.map, g.header.frame_id, ros::Time(0));
      return compose(pose_from_ros(t.transform), p);
    } catch (const tf2::TransformException& e) {
      ROS_WARN("chargenav: goal in frame %s, no transform %s -> %s: %s", g.header.frame_id.c_str(),
               frames_.map.c_str(), g.header.frame_id.c_str(), e.what());
      return std::nullopt;
    }
  }

  void on_simple_goal_(const geometry_msgs::PoseStamped::ConstPtr& g) {
    if (server_.isActive()) {
      move_base_msgs::MoveBaseResult r;
      server_.setPreempted(r, "preempted by a goal on /move_base_simple/goal");
    }
    from_action_ = false;
    queue_goal_(*g);
  }

  void on_action_goal_() {
    const auto goal = server_.acceptNewGoal();  // NB: sets a previous action goal PREEMPTED
    from_action_ = true;
    queue_goal_(goal->target_pose);
  }

  void on_action_preempt_() {
    if (server_.isNewGoalAvailable()) return;  // a new goal preempts: on_action_goal_ follows
    pending_goal_.reset();
    if (nav_.cancel()) report_();
    stop_();  // zero twist at once, and again on the next cycle
    move_base_msgs::MoveBaseResult r;
    server_.setPreempted(r, "cancelled");
  }

  void queue_goal_(const geometry_msgs::PoseStamped& g) {
    const std::optional<Pose> p = goal_in_map_(g);
    if (!p) {
      finish_action_(State::aborted, "no transform from the goal's frame " + g.header.frame_id + " to " + frames_.map);
      return;
    }
    pending_goal_ = *p;  // begun on the next cycle with a pose (the node may be waiting for tf)
  }

  /// The robot's pose in the map and odom frames from tf2 at `stamp` (0: the latest);
  /// warns (throttled) naming the transform it waits for.
  bool lookup_pose_(const ros::Time& stamp, Pose& map_pose, Pose& odom_pose) {
    const std::pair<const std::string*, const std::string*> links[2] = {{&frames_.map, &frames_.odom},
                                                                       {&frames_.odom, &frames_.base}};
    Pose t[2];
    for (int i = 0; i < 2; ++i) {
      try {
        t[i] = pose_from_ros(tf_.lookupTransform(*links[i].first, *links[i].second, stamp).transform);
      } catch (const tf2::TransformException& e) {
        ROS_WARN_THROTTLE(2.0, "chargenav: waiting for the transform %s -> %s (%s)", links[i].first->c_str(),
                          links[i].second->c_str(), e.what());
        return false;
      }
    }
    odom_pose = t[1];
    map_pose = compose(t[0], t[1]);
    return true;
  }

  void on_timer_(const ros::TimerEvent&) {
    if (stop_cycles_ > 0) {
      --stop_cycles_;
      cmd_pub_.publish(geometry_msgs::Twist{});
    }
    if (!pending_goal_ && !(nav_.state() == State::active)) return;
    // NB: a scan is integrated through the pose it was taken at (tf at its stamp), so on
    // a cycle with a new scan the controller works from that pose, at most a period old;
    // without one, from the latest pose. The goal is checked at the latest.
    Pose pose, odom, scan_pose, scan_odom;
    if (!lookup_pose_(ros::Time(0), pose, odom)) return;
    const double scan_stamp = nav_.scan_stamp();
    const bool scan = fresh_scan_ && tf_.canTransform(frames_.map, frames_.base, ros::Time(scan_stamp)) &&
                      lookup_pose_(ros::Time(scan_stamp), scan_pose, scan_odom);
    fresh_scan_ = false;
    const double t = ros::Time::now().toSec();
    if (pending_goal_) {
      begin_goal_(t, *pending_goal_, scan ? scan_pose : pose, scan);
      pending_goal_.reset();
      return;
    }
    const CycleOut c = nav_.cycle(t, pose, twist_, odom, scan, scan_pose, scan_odom);
    const geometry_msgs::Twist cmd = twist_to_ros(c.command);
    cmd_pub_.publish(cmd);
    if (scan) {
      geometry_msgs::TwistStamped cause;
      cause.header.stamp = ros::Time(scan_stamp);
      cause.header.frame_id = frames_.base;
      cause.twist = cmd;
      cause_pub_.publish(cause);
    }
    if (c.replanned) publish_plan_();
    publish_markers_();
    if (c.ended) {
      report_();
      finish_action_(nav_.state(), nav_.message());
      stop_();
    } else if (from_action_ && server_.isActive()) {
      move_base_msgs::MoveBaseFeedback fb;
      fb.base_position.header.frame_id = frames_.map;
      fb.base_position.header.stamp = ros::Time::now();
      fb.base_position.pose = pose_to_ros(pose);
      server_.publishFeedback(fb);
    }
  }

  void begin_goal_(double t, const Pose& goal, const Pose& pose, bool scan) {
    bool preempted = false;
    const State s = nav_.begin_goal(t, goal, pose, scan, &preempted);
    ROS_INFO("chargenav: goal %d (%.3f, %.3f, %.1f deg): %s", nav_.goal_count(), goal.x, goal.y,
             goal.yaw * 57.29577951308232, state_name(s));
    if (s == State::active) {
      publish_plan_();
      return;
    }
    report_();
    finish_action_(s, nav_.message());
    stop_();
  }

  void finish_action_(State s, const std::string& text) {
    if (!from_action_ || !server_.isActive()) return;
    move_base_msgs::MoveBaseResult r;
    if (s == State::succeeded) server_.setSucceeded(r, text);
    else if (s == State::preempted) server_.setPreempted(r, text);
    else server_.setAborted(r, text);
  }

  void stop_() {
    cmd_pub_.publish(geometry_msgs::Twist{});
    stop_cycles_ = 1;
  }

  void report_() {
    std_msgs::String s;
    s.data = nav_.status_line();
    status_pub_.publish(s);
    if (nav_.state() == State::succeeded) ROS_INFO("chargenav: %s", s.data.c_str());
    else ROS_WARN("chargenav: %s", s.data.c_str());
  }

  void publish_plan_() {
    plan_pub_.publish(path_to_ros(nav_.plan_poses(), frames_.map, ros::Time::now()));
  }

  void publish_markers_() {
    if (marker_pub_.getNumSubscribers() == 0) return;
    const ros::Time now = ros::Time::now();
    visualization_msgs::MarkerArray a;
    visualization_msgs::Marker clear;
    clear.action = visualization_msgs::Marker::DELETEALL;
    a.markers.push_back(clear);
    for (const Disc& k : nav_.key_points())
      a.markers.push_back(
          sphere_marker(frames_.map, now, "key_points", k.id, k.x, k.y, k.diameter, k.highlight ? 1.0f : 0.2f, 0.6f, 1.0f));
    // NB: the tracks live in the odom frame anchored to the map at the goal's start
    // (bridge Navigator::cycle): the map frame, to within the localisation's correction since.
    for (const Disc& d : nav_.tracks())
      a.markers.push_back(sphere_marker(frames_.map, now, "tracks", d.id, d.x, d.y, d.diameter, 1.0f, 0.3f, 0.1f));
    marker_pub_.publish(a);
  }

  ros::NodeHandle nh_;
  Frames frames_;
  NodeCore nav_;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener tf_listener_;
  ActionServer server_;
  ros::Publisher cmd_pub_, plan_pub_, marker_pub_, status_pub_, cause_pub_, map_pub_;
  ros::Subscriber map_sub_, odom_sub_, scan_sub_, simple_goal_sub_;
  ros::Timer timer_, start_timer_, phase_timer_;
  Vel twist_{};
  bool fresh_scan_ = false;
  std::optional<Pose> pending_goal_;
  bool from_action_ = false;
  int stop_cycles_ = 0;
};

}  // namespace
}  // namespace chargenav::ros1

int main(int argc, char** argv) {
  using namespace chargenav::ros1;
  ros::init(argc, argv, "chargenav");
  ros::NodeHandle nh, pnh("~");
  Frames frames;
  std::string map_file;
  pnh.param<std::string>("map", map_file, "");
  pnh.param<std::string>("map_frame", frames.map, frames.map);
  pnh.param<std::string>("odom_frame", frames.odom, frames.odom);
  pnh.param<std::string>("base_frame", frames.base, frames.base);
  try {
    NavNode node(nh, private_settings({"map", "map_frame", "odom_frame", "base_frame"}), frames, map_file);
    ros::spin();
  } catch (const std::exception& e) {
    // NB: the parameter names are the declared options' (dots); ROS spells them with '/'.
    ROS_FATAL("chargenav: parameter or map error: %s", e.what());
    ros::shutdown();
    return 2;
  }
  return 0;
}
