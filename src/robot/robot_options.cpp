/// RobotModel: the declared options and validate().
#include <limits>
#include <string>

#include "chargenav/core/options.hpp"
#include "chargenav/robot/robot_model.hpp"

namespace chargenav {

const OptionSet<RobotModel>& robot_option_set() {
  static const OptionSet<RobotModel> set = [] {
    const OptionBounds pos = OptionBounds::positive();
    const OptionBounds nonneg = OptionBounds::non_negative();
    OptionSet<RobotModel> d(default_mecanum_robot());
    d.choice("kind", [](auto& o) -> auto& { return o.kind; },
             choice_names({DriveKind::mecanum, DriveKind::differential}),
             "the drive; starts from default_mecanum_robot() or default_diff_drive_robot() (docs/robot.md)")
        .selects();
    d.choice("footprint.shape", [](auto& o) -> auto& { return o.footprint.shape; },
             std::vector<std::pair<std::string, FootprintShape>>{{"circle", FootprintShape::circle},
                                                                 {"rectangle", FootprintShape::rectangle}},
             "circle (radius_m) or rectangle (length_m, width_m, covering_circles)");
    d.real("footprint.radius_m", [](auto& o) -> auto& { return o.footprint.radius_m; }, pos,
           "circle: radius (m)");
    d.real("footprint.length_m", [](auto& o) -> auto& { return o.footprint.length_m; }, pos,
           "rectangle: extent along body x (m)");
    d.real("footprint.width_m", [](auto& o) -> auto& { return o.footprint.width_m; }, pos,
           "rectangle: extent along body y (m)");
    d.integer("footprint.covering_circles", [](auto& o) -> auto& { return o.footprint.covering_circles; }, 0, 64,
              "rectangle: covering discs (0 = automatic)");
    d.real("velocity.vx_min", [](auto& o) -> auto& { return o.velocity.vx_min; }, OptionBounds::any(),
           "m/s, <= 0 (negative: reversing)");
    d.real("velocity.vx_max", [](auto& o) -> auto& { return o.velocity.vx_max; }, OptionBounds::any(), "m/s, >= 0");
    d.real("velocity.vy_max", [](auto& o) -> auto& { return o.velocity.vy_max; }, nonneg,
           "m/s, |vy| <= vy_max (mecanum)");
    d.real("velocity.wz_max", [](auto& o) -> auto& { return o.velocity.wz_max; }, nonneg, "rad/s, |wz| <= wz_max");
    d.real("accel.ax", [](auto& o) -> auto& { return o.accel.ax; }, pos, "m/s^2");
    d.real("accel.ay", [](auto& o) -> auto& { return o.accel.ay; }, pos, "m/s^2");
    d.real("accel.awz", [](auto& o) -> auto& { return o.accel.awz; }, pos, "rad/s^2");
    d.real("wheel_speed_max", [](auto& o) -> auto& { return o.wheel_speed_max; }, pos.or_infinity(),
           "rad/s for every wheel; inf: no limit");
    d.real("mecanum.wheel_radius_m", [](auto& o) -> auto& { return o.mecanum.wheel_radius_m; }, pos, "r (m)");
    d.real("mecanum.half_length_m", [](auto& o) -> auto& { return o.mecanum.half_length_m; }, pos,
           "lx: centre to the axles (m)");
    d.real("mecanum.half_width_m", [](auto& o) -> auto& { return o.mecanum.half_width_m; }, pos,
           "ly: centre to the wheel contact line (m)");
    d.real("diff.wheel_radius_m", [](auto& o) -> auto& { return o.diff.wheel_radius_m; }, pos, "r (m)");
    d.real("diff.half_track_m", [](auto& o) -> auto& { return o.diff.half_track_m; }, pos,
           "b: centre to each wheel (m)");
    d.on_select([](RobotModel& r, const std::vector<OptionAssignment>& sel) {
      for (const auto& [name, v] : sel)
        if (name == "kind")
          r = std::get<std::string>(v) == "mecanum" ? default_mecanum_robot() : default_diff_drive_robot();
    });
    return d;
  }();
  return set;
}

void RobotModel::validate() const {
  robot_option_set().validate(*this, "robot");
  require_option(velocity.vx_min <= 0.0, "robot.velocity.vx_min", "<= 0 (standing still must be allowed)",
                 velocity.vx_min);
  require_option(velocity.vx_max >= 0.0, "robot.velocity.vx_max", ">= 0", velocity.vx_max);
}

}  // namespace chargenav
