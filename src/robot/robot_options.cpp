/// RobotModel: the declared options and validate().
#include <limits>
#include <string>

#include "core/option_member.hpp"
#include "chargenav/core/options.hpp"
#include "chargenav/robot/robot_model.hpp"

namespace chargenav {

namespace {

template <class O>
void visit_robot(OptionVisitor& v, O& o) {
  const OptionBounds pos = OptionBounds::positive();
  const OptionBounds nonneg = OptionBounds::non_negative();
  v.choice(CHARGENAV_MEMBER(o, kind), choice_names({DriveKind::mecanum, DriveKind::differential}),
           "the drive; starts from default_mecanum_robot() or default_diff_drive_robot() (docs/robot.md)",
           {.selects = true});
  v.choice(CHARGENAV_MEMBER(o, footprint.shape),
           std::vector<std::pair<std::string, FootprintShape>>{{"circle", FootprintShape::circle},
                                                               {"rectangle", FootprintShape::rectangle}},
           "circle (radius_m) or rectangle (length_m, width_m, covering_circles)");
  v.real(CHARGENAV_MEMBER(o, footprint.radius_m), pos, "circle: radius (m)");
  v.real(CHARGENAV_MEMBER(o, footprint.length_m), pos, "rectangle: extent along body x (m)");
  v.real(CHARGENAV_MEMBER(o, footprint.width_m), pos, "rectangle: extent along body y (m)");
  v.integer(CHARGENAV_MEMBER(o, footprint.covering_circles), 0, 64, "rectangle: covering discs (0 = automatic)");
  v.integer(CHARGENAV_MEMBER(o, footprint.covering_rows), 1, 8,
            "rectangle: rows of covering discs across the short side (robot/footprint.hpp)");
  v.real(CHARGENAV_MEMBER(o, velocity.vx_min), OptionBounds::any(), "m/s, <= 0 (negative: reversing)");
  v.real(CHARGENAV_MEMBER(o, velocity.vx_max), OptionBounds::any(), "m/s, >= 0");
  v.real(CHARGENAV_MEMBER(o, velocity.vy_max), nonneg, "m/s, |vy| <= vy_max (mecanum)");
  v.real(CHARGENAV_MEMBER(o, velocity.wz_max), nonneg, "rad/s, |wz| <= wz_max");
  v.real(CHARGENAV_MEMBER(o, accel.ax), pos, "m/s^2");
  v.real(CHARGENAV_MEMBER(o, accel.ay), pos, "m/s^2");
  v.real(CHARGENAV_MEMBER(o, accel.awz), pos, "rad/s^2");
  v.real(CHARGENAV_MEMBER(o, wheel_speed_max), pos.or_infinity(), "rad/s for every wheel; inf: no limit");
  v.real(CHARGENAV_MEMBER(o, mecanum.wheel_radius_m), pos, "r (m)");
  v.real(CHARGENAV_MEMBER(o, mecanum.half_length_m), pos, "lx: centre to the axles (m)");
  v.real(CHARGENAV_MEMBER(o, mecanum.half_width_m), pos, "ly: centre to the wheel contact line (m)");
  v.real(CHARGENAV_MEMBER(o, diff.wheel_radius_m), pos, "r (m)");
  v.real(CHARGENAV_MEMBER(o, diff.half_track_m), pos, "b: centre to each wheel (m)");
}

/// The preset (OptionSet::apply_preset): a kind selected, the robot starts from that
/// kind's default robot.
void select_robot_kind(RobotModel& r, const std::vector<OptionAssignment>& sel) {
  for (const auto& [name, v] : sel)
    if (name == "kind")
      r = std::get<std::string>(v) == "mecanum" ? default_mecanum_robot() : default_diff_drive_robot();
}

}  // namespace

const OptionSet<RobotModel>& robot_option_set() {
  static const OptionSet<RobotModel> set(default_mecanum_robot(), visit_robot<RobotModel>,
                                         visit_robot<const RobotModel>, select_robot_kind);
  return set;
}

void RobotModel::validate() const {
  robot_option_set().validate(*this, "robot");
  require_option(velocity.vx_min <= 0.0, "robot.velocity.vx_min", "<= 0 (standing still must be allowed)",
                 velocity.vx_min);
  require_option(velocity.vx_max >= 0.0, "robot.velocity.vx_max", ">= 0", velocity.vx_max);
}

}  // namespace chargenav
