#include "chargenav/bridge/navigator.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string_view>

#include "core/option_member.hpp"
#include "chargenav/core/error.hpp"

namespace chargenav {

namespace {

/// The node's own options (the rest are fusion_option_set()'s and robot_option_set()'s).
template <class O>
void visit_navigator(OptionVisitor& v, O& o) {
  v.choice(CHARGENAV_MEMBER(o, preset), choice_names({Preset::traditional, Preset::improved}),
           "the preset the fusion options start from (fusion_preset); set before the others", {.selects = true});
  v.real(CHARGENAV_MEMBER(o, control_period_s), OptionBounds::closed(1e-3, 10.0),
         "period of the control loop (s): the node's timer and the controller's");
  v.real(CHARGENAV_MEMBER(o, goal_tolerance_m), OptionBounds::positive(),
         "success: the robot's centre within this distance of the goal (m)");
  v.flag(CHARGENAV_MEMBER(o, goal_heading),
         "the goal's orientation is a goal condition (within goal_heading_tolerance_deg)");
  // NB: the member in rad, the parameter in deg (as the scenarios' goal_heading_tolerance_deg).
  v.real(CHARGENAV_MEMBER(o, goal_heading_tolerance_rad), OptionBounds::open_closed(0.0, 180.0),
         "heading tolerance at the goal (deg), with goal_heading",
         {.scale_num = 180.0, .scale_den = std::numbers::pi, .name = "goal_heading_tolerance_deg"});
  v.real(CHARGENAV_MEMBER(o, goal_stopped_speed_mps), OptionBounds::non_negative(),
         "success also needs the measured linear speed at most this (m/s); 0: not");
  v.real(CHARGENAV_MEMBER(o, time_limit_s), OptionBounds::non_negative(),
         "a goal not reached after this long (s) is aborted; 0: no limit");
  v.real(CHARGENAV_MEMBER(o, robot_radius_m), OptionBounds::non_negative(),
         "> 0: the robot is a disc of this radius (m), instead of robot.footprint");
  v.real(CHARGENAV_MEMBER(o, grid.occupied_thresh), OptionBounds::closed(0.0, 1.0),
         "an occupancy above this (value / 100) is an obstacle (map_server's 0.65)");
  v.real(CHARGENAV_MEMBER(o, grid.free_thresh), OptionBounds::closed(0.0, 1.0),
         "an occupancy below this is free (map_server's 0.196); in between, and -1, is unknown");
  v.choice(CHARGENAV_MEMBER(o, grid.unknown),
           std::vector<std::pair<std::string, UnknownCells>>{{"blocked", UnknownCells::blocked},
                                                             {"free", UnknownCells::free}},
           "how unknown cells are planned: blocked or free");
}

/// The preset selector: the fusion options start from the chosen preset.
void navigator_preset(NavigatorOptions& o, const std::vector<OptionAssignment>& given) {
  for (const auto& [n, v] : given)
    if (n == "preset") {
      o.preset = parse_preset(std::get<std::string>(v));
      o.fusion = navigator_fusion_preset(o.preset, o.control_period_s);
    }
}

const OptionSet<NavigatorOptions>& own_option_set() {
  static const OptionSet<NavigatorOptions> set(NavigatorOptions{}, visit_navigator<NavigatorOptions>,
                                               visit_navigator<const NavigatorOptions>, navigator_preset);
  return set;
}

/// The declaration of `name` among the three sets, and which set it is in (0 own, 1
/// robot, 2 fusion); null when no set declares it on the files' surface.
const OptionSpec* find_setting(const std::string& name, int& which) {
  if (const auto* f = own_option_set().find(name)) {
    which = 0;
    return f;
  }
  if (name.rfind("robot.", 0) == 0)
    if (const auto* f = robot_option_set().find(name.substr(6)); f != nullptr && f->on(kOptionYaml)) {
      which = 1;
      return f;
    }
  if (const auto* f = fusion_option_set().find(name); f != nullptr && f->on(kOptionYaml)) {
    which = 2;
    return f;
  }
  return nullptr;
}

}  // namespace

const OptionSet<NavigatorOptions>& navigator_option_set() { return own_option_set(); }

FusionOptions navigator_fusion_preset(Preset p, double control_period_s) {
  FusionOptions f = fusion_preset(p, control_period_s);
  f.replan.mode = ReplanMode::background;
  return f;
}

RobotModel NavigatorOptions::effective_robot() const {
  RobotModel r = robot;
  if (robot_radius_m > 0.0) {
    r.footprint.shape = FootprintShape::circle;
    r.footprint.radius_m = robot_radius_m;
  }
  return r;
}

FusionOptions NavigatorOptions::effective_fusion() const {
  FusionOptions f = fusion;
  f.preset = preset;
  f.dwa.control_period_s = control_period_s;
  return f;
}

void NavigatorOptions::validate() const {
  own_option_set().validate(*this, "");
  grid.validate();
  effective_robot().validate();
  effective_fusion().validate();
}

void apply_navigator_settings(NavigatorOptions& o, const std::vector<std::pair<std::string, std::string>>& settings) {
  std::vector<OptionAssignment> given[3];
  for (const auto& [name, text] : settings) {
    int which = 0;
    const OptionSpec* spec = find_setting(name, which);
    if (spec == nullptr)
      option_error(name, "a declared option (docs/ros.md: the node's own, robot.*, or a scenario override name)",
                   "an unknown name");
    given[which].emplace_back(which == 1 ? name.substr(6) : name, spec->parse(text, name));
  }
  // NB: the presets first (the node's preset resets the fusion options, a robot kind
  // the robot), in plain sight, then every other value on top.
  own_option_set().apply_preset(o, given[0]);
  robot_option_set().apply_preset(o.robot, given[1], "robot");
  fusion_option_set().apply_preset(o.fusion, given[2]);
  own_option_set().apply(o, given[0]);
  robot_option_set().apply(o.robot, given[1], "robot");
  fusion_option_set().apply(o.fusion, given[2]);
}

Navigator::Navigator(NavigatorOptions options) : opt_(std::move(options)) {
  opt_.validate();
  robot_ = opt_.effective_robot();
  fusion_ = opt_.effective_fusion();
}

void Navigator::set_map(GridMap grid, std::vector<std::uint8_t> unknown) {
  if (!unknown.empty() && unknown.size() != grid.cell_count())
    throw InvalidInput("map: unknown has " + std::to_string(unknown.size()) + " bytes, expected one per cell (" +
                       std::to_string(grid.cell_count()) + ")");
  LoadedMap m;
  m.grid = std::move(grid);
  m.unknown = std::move(unknown);
  m.source = "/map";
  pending_ = std::move(m);
  rebuild_ = goal_active();
}

namespace {
/// What is wrong with `goal` on `map` ("" when nothing).
std::string goal_problem(const LoadedMap& map, const Pose2& goal) {
  if (!std::isfinite(goal.x) || !std::isfinite(goal.y) || !std::isfinite(goal.theta))
    return "goal is not a finite pose";
  const Cell c = map.grid.world_to_cell(goal.position());
  const std::string p = endpoint_cell_problem(map, c);
  if (p.empty()) return {};
  return "goal " + point_and_cell(goal.position(), c) + " " + p;
}
}  // namespace

GoalState Navigator::begin_goal(double t, const Pose2& goal, const Pose2& pose, const LaserScan* scan,
                                bool* preempted_previous) {
  if (preempted_previous != nullptr) *preempted_previous = false;
  if (goal_active()) {
    goal_.preempt();
    message_ = "preempted by a new goal";
    if (preempted_previous != nullptr) *preempted_previous = true;
  }
  goal_ = GoalStateMachine{};
  message_.clear();
  ++goals_;
  plans_ = 0;
  goal_pose_ = goal;
  goal_t0_ = goal_t_end_ = t;
  rebuild_ = false;
  if (pending_) {
    map_ = std::move(pending_);
    pending_.reset();
  }
  if (!map_) {
    message_ = "no map yet (waiting for /map, or give ~map)";
    goal_.reject(message_);
    return goal_.state();
  }
  std::string why = goal_problem(*map_, goal);
  if (why.empty() && !map_->grid.contains(pose.position()))
    why = "the robot's pose " + point_and_cell(pose.position(), map_->grid.world_to_cell(pose.position())) +
          " is outside the map";
  if (!why.empty()) {
    message_ = why;
    goal_.reject(why);
    return goal_.state();
  }
  goal_.accept();
  build_controller_();
  plan_(t, pose, scan, nullptr);
  return goal_.state();
}

void Navigator::build_controller_() {
  odom_anchor_.reset();
  ctl_ = std::make_unique<FusedController>(
      robot_, fusion_, map_->grid,
      ControllerGoal{goal_pose_, opt_.goal_heading, opt_.goal_tolerance_m, opt_.goal_heading_tolerance_rad},
      ControllerSetup{.control_period_s = opt_.control_period_s});
  tracks_in_odom_ = false;
}

void Navigator::abort_(double t, std::string why) {
  message_ = why;
  goal_t_end_ = t;
  goal_.abort(std::move(why));
}

bool Navigator::plan_(double t, const Pose2& pose, const LaserScan* scan, const Pose2* odom_pose) {
  Perception p;
  p.scan = scan;
  Pose2 odom{};
  if (odom_pose != nullptr) {
    odom_anchor_ = compose(pose, inverse(*odom_pose));
    odom = compose(*odom_anchor_, *odom_pose);  // = pose
    p.odom_pose = &odom;
  }
  const bool found = ctl_->start(t, pose, p);
  ++plans_;
  if (!found) abort_(t, "no path to the goal: " + ctl_->plan().message);
  return found;
}

bool Navigator::cancel() {
  if (!goal_active()) return false;
  goal_.preempt();
  message_ = "cancelled";
  return true;
}

NavigatorCycle Navigator::cycle(double t, const Pose2& pose, const Twist2& twist, const LaserScan* scan,
                                const Pose2* odom_pose, const Pose2* scan_pose, const Pose2* scan_odom_pose) {
  NavigatorCycle out;
  if (!goal_active()) return out;
  goal_t_end_ = t;
  const auto end = [&](NavigatorCycle& o) -> NavigatorCycle& {
    o.ended = true;
    o.active = false;
    o.command = Twist2{};
    return o;
  };
  if (rebuild_) {  // the map changed: the next plan is now, on it
    rebuild_ = false;
    map_ = std::move(pending_);
    pending_.reset();
    if (std::string why = goal_problem(*map_, goal_pose_); !why.empty()) {
      abort_(t, "the new map: " + why);
      return end(out);
    }
    build_controller_();
    out.replanned = true;
    if (!plan_(t, pose, scan, odom_pose)) return end(out);
    scan = nullptr;  // taken by the plan
  }
  const bool stopped = !(opt_.goal_stopped_speed_mps > 0.0) || std::hypot(twist.vx, twist.vy) <= opt_.goal_stopped_speed_mps;
  if (ctl_->goal_reached(pose) && stopped) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "reached the goal (%.3f m from it)", distance(pose.position(), goal_pose_.position()));
    message_ = buf;
    goal_t_end_ = t;
    goal_.succeed();
    return end(out);
  }
  if (opt_.time_limit_s > 0.0 && t - goal_t0_ > opt_.time_limit_s) {
    abort_(t, "time limit of " + format_option_number(opt_.time_limit_s) + " s reached");
    return end(out);
  }
  // NB: with a scan, the step works from the poses it was taken at.
  const Pose2& at = scan != nullptr && scan_pose != nullptr ? *scan_pose : pose;
  const Pose2* at_odom = scan != nullptr && scan_odom_pose != nullptr ? scan_odom_pose : odom_pose;
  Perception p;
  p.scan = scan;
  Pose2 odom{};
  if (at_odom != nullptr) {
    if (!odom_anchor_) odom_anchor_ = compose(at, inverse(*at_odom));
    odom = compose(*odom_anchor_, *at_odom);
    p.odom_pose = &odom;
    tracks_in_odom_ = true;
  }
  const ControlStep s = ctl_->step(t, at, twist, p);
  if (s.replanned) {
    ++plans_;
    out.replanned = true;
  }
  out.step = s;
  if (s.recovery_gave_up) {
    abort_(t, ctl_->recovery_message());
    return end(out);
  }
  out.active = true;
  out.command = s.command;
  return out;
}

std::string Navigator::status_line() const {
  char buf[160];
  const double dt = goal_t_end_ - goal_t0_;
  std::snprintf(buf, sizeof buf, "goal %d (%.3f, %.3f): %s after %.1f s, %d plan%s", goals_, goal_pose_.x, goal_pose_.y,
                std::string(to_string(goal_.state())).c_str(), dt, plans_, plans_ == 1 ? "" : "s");
  std::string s = buf;
  if (!message_.empty()) s += ": " + message_;
  return s;
}

}  // namespace chargenav
