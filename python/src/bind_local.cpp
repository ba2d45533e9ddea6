/// Robots and the DWA (docs/python.md, "Robots and the DWA"): RobotModel (Mecanum and
/// differential drive, their kinematics), MovingObstacle, and DwaPlanner for one cycle
/// with a hand-made context, the command and every scored candidate as arrays.
#include <cmath>

#include "chargenav/core/error.hpp"
#include "chargenav/grid/fields.hpp"
#include "chargenav/local/dwa.hpp"
#include "chargenav/robot/robot_model.hpp"
#include "chargenav/fusion/fusion.hpp"
#include "common.hpp"
#include "options.hpp"

namespace chargenav::python {

namespace {

/// The kind's default robot with the keyword options on top (validated): the declared
/// RobotModel names with '_' for '.' (velocity_vx_max, footprint_radius_m,
/// mecanum_wheel_radius_m, ...), the shorter spellings of before (vx_max, ax,
/// wheel_radius_m and half_length_m / half_track_m of the kind's own wheels, ...) and
/// footprint=(L, W) for a rectangle.
RobotModel make_robot(const std::string& kind, const py::kwargs& kwargs) {
  if (kind != "mecanum" && kind != "differential")
    throw InvalidInput("kind: expected 'mecanum' or 'differential', got '" + kind + "'");
  Kwargs kw(kwargs, kind == "mecanum" ? "Mecanum" : "DiffDrive");
  KeywordAliases aliases = {{"vx_min", "velocity.vx_min"}, {"vx_max", "velocity.vx_max"},
                            {"vy_max", "velocity.vy_max"}, {"wz_max", "velocity.wz_max"},
                            {"ax", "accel.ax"},           {"ay", "accel.ay"},
                            {"awz", "accel.awz"},         {"covering_circles", "footprint.covering_circles"},
                            {"covering_rows", "footprint.covering_rows"}};
  if (kind == "mecanum")
    aliases.insert(aliases.end(), {{"wheel_radius_m", "mecanum.wheel_radius_m"},
                                   {"half_length_m", "mecanum.half_length_m"},
                                   {"half_width_m", "mecanum.half_width_m"}});
  else
    aliases.insert(aliases.end(), {{"wheel_radius_m", "diff.wheel_radius_m"}, {"half_track_m", "diff.half_track_m"}});
  std::vector<OptionAssignment> given = {{"kind", kind}};
  for (OptionAssignment& a : keyword_options(robot_option_set().fields(), kOptionYaml, kw, aliases, {"kind"}))
    given.push_back(std::move(a));
  if (kw.has("footprint")) {
    const Vec2 lw = to_vec2(kw.raw("footprint"), "footprint");
    given.insert(given.end(), {{"footprint.shape", std::string("rectangle")},
                               {"footprint.length_m", lw.x},
                               {"footprint.width_m", lw.y}});
  }
  kw.finish();
  RobotModel r;
  robot_option_set().apply_preset(r, given, "robot");
  robot_option_set().apply(r, given, "robot");
  r.validate();
  return r;
}

/// The preset's DWA options with the keyword options on top (validated): the declared
/// DwaOptions names and their old names with '_' for '.'
/// (critics_head_weight or weights_alpha, samples_vx, horizon_s,
/// dynamic_heading_gain, escape_targets_wz, ...) and the shorter spellings of before.
DwaOptions make_dwa_options(const std::string& preset, double period, const py::kwargs& kwargs) {
  DwaOptions o = parse_preset(preset) == Preset::improved ? improved_dwa() : traditional_dwa();
  o.control_period_s = period;
  Kwargs kw(kwargs, "DwaPlanner");
  const KeywordAliases aliases = {{"alpha", "critics.head.weight"},
                                  {"beta", "critics.dist.weight"},
                                  {"gamma", "critics.vel.weight"},
                                  {"delta", "critics.goal.weight"},
                                  {"epsilon", "critics.align.weight"},
                                  {"vx_samples", "samples.vx"},
                                  {"vy_samples", "samples.vy"},
                                  {"wz_samples", "samples.wz"},
                                  {"dynamic_heading", "dynamic_heading.enabled"},
                                  {"guidance", "guidance.enabled"},
                                  {"escape", "escape.enabled"},
                                  {"predict_moving_obstacles", "predict_moving"}};
  const std::vector<OptionAssignment> given = keyword_options(dwa_option_set().fields(), kOptionYaml, kw, aliases);
  kw.finish();
  dwa_option_set().apply_preset(o, given, "dwa");
  dwa_option_set().apply(o, given, "dwa");
  o.validate();
  return o;
}

/// `reps` of `n` rows of `cols` doubles.
py::array_t<double> matrix(std::size_t n, std::size_t cols) {
  return py::array_t<double>({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(cols)});
}

py::object step_record(const DwaResult& r) {
  const std::size_t n = r.candidates.size();
  auto twists = matrix(n, 3), raw = matrix(n, kCriticCount), normalised = matrix(n, kCriticCount);
  py::array_t<double> total(static_cast<py::ssize_t>(n)), clearance(static_cast<py::ssize_t>(n)),
      safe_time(static_cast<py::ssize_t>(n)), stop_time(static_cast<py::ssize_t>(n));
  py::array_t<bool> admissible(static_cast<py::ssize_t>(n)), brake(static_cast<py::ssize_t>(n));
  const auto P = static_cast<py::ssize_t>(r.poses_per_trajectory);
  py::array_t<double> poses({static_cast<py::ssize_t>(n), P, py::ssize_t{3}});
  auto tw = twists.mutable_unchecked<2>();
  auto rw = raw.mutable_unchecked<2>();
  auto nm = normalised.mutable_unchecked<2>();
  auto ps = poses.mutable_unchecked<3>();
  for (std::size_t i = 0; i < n; ++i) {
    const DwaCandidate& c = r.candidates[i];
    const auto k = static_cast<py::ssize_t>(i);
    tw(k, 0) = c.twist.vx, tw(k, 1) = c.twist.vy, tw(k, 2) = c.twist.wz;
    for (int j = 0; j < kCriticCount; ++j) rw(k, j) = c.raw[static_cast<std::size_t>(j)];
    for (int j = 0; j < kCriticCount; ++j) nm(k, j) = c.normalised[static_cast<std::size_t>(j)];
    total.mutable_at(k) = c.total;
    clearance.mutable_at(k) = c.min_clearance;
    safe_time.mutable_at(k) = c.safe_time;
    stop_time.mutable_at(k) = c.stop_time;
    admissible.mutable_at(k) = c.admissible;
    brake.mutable_at(k) = c.brake_sample;
    const Trajectory t = r.trajectory(static_cast<int>(i));
    for (py::ssize_t q = 0; q < P; ++q) {
      const Pose2& p = t.poses[static_cast<std::size_t>(q)];
      ps(k, q, 0) = p.x, ps(k, q, 1) = p.y, ps(k, q, 2) = p.theta;
    }
  }
  py::list critics;
  for (int j = 0; j < kCriticCount; ++j) critics.append(std::string(critic_name(static_cast<CriticId>(j))));
  py::dict d;
  d["status"] = std::string(to_string(r.status));
  d["command"] = twist_tuple(r.command);
  d["chosen"] = r.chosen;
  d["escape"] = r.escape;
  d["heading_weight"] = r.heading_weight;
  d["path_s0"] = r.path_s0;
  d["dt"] = r.dt;
  d["critics"] = critics;
  d["twists"] = twists;
  d["raw"] = raw;
  d["normalised"] = normalised;
  d["total"] = total;
  d["admissible"] = admissible;
  d["brake_sample"] = brake;
  d["min_clearance"] = clearance;
  d["safe_time"] = safe_time;
  d["stop_time"] = stop_time;
  d["poses"] = poses;
  return make_record(d);
}

struct PyDwa {
  DwaPlanner dwa;
  std::mutex busy;
};

}  // namespace

std::vector<MovingObstacle> to_moving(py::handle obj) {
  std::vector<MovingObstacle> out;
  if (obj.is_none()) return out;
  if (py::isinstance<py::array>(obj)) {
    auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
    if (a.ndim() != 2 || a.shape(1) != 5)
      throw py::value_error("moving: expected MovingObstacle objects or an (M, 5) array of x, y, vx, vy, radius");
    auto r = a.unchecked<2>();
    for (py::ssize_t i = 0; i < a.shape(0); ++i)
      out.push_back(MovingObstacle{{r(i, 0), r(i, 1)}, {r(i, 2), r(i, 3)}, ObstacleShape::circle, r(i, 4)});
    return out;
  }
  for (py::handle h : obj) out.push_back(h.cast<MovingObstacle>());
  return out;
}

void bind_local(py::module_& m) {
  py::class_<RobotModel> rm(m, "RobotModel", R"doc(
A robot: drive kind, velocity and acceleration limits, wheel-speed limit and footprint
(docs/robot.md). Build one with Mecanum(...) or DiffDrive(...) (the library's reference
robots with the given fields changed), or RobotModel(kind, **fields).
Fields: wheel_radius_m, half_length_m, half_width_m (Mecanum) or half_track_m
(differential), vx_min, vx_max, vy_max, wz_max, ax, ay, awz, wheel_speed_max,
footprint_radius_m (a disc) or footprint=(length, width) (a rectangle), covering_circles,
covering_rows.
)doc");
  rm.def(py::init(&make_robot), py::arg("kind") = "mecanum");
  rm.def_property_readonly("kind", [](const RobotModel& r) { return to_string(r.kind); });
  rm.def_property_readonly("holonomic", &RobotModel::holonomic);
  rm.def_property_readonly("velocity_limits", [](const RobotModel& r) {
    return py::dict(py::arg("vx_min") = r.velocity.vx_min, py::arg("vx_max") = r.velocity.vx_max,
                    py::arg("vy_max") = r.velocity.vy_max, py::arg("wz_max") = r.velocity.wz_max);
  });
  rm.def_property_readonly("accel_limits", [](const RobotModel& r) {
    return py::dict(py::arg("ax") = r.accel.ax, py::arg("ay") = r.accel.ay, py::arg("awz") = r.accel.awz);
  });
  rm.def_property_readonly("wheel_speed_max", [](const RobotModel& r) { return r.wheel_speed_max; });
  rm.def_property_readonly("footprint", [](const RobotModel& r) {
    if (r.footprint.shape == FootprintShape::circle)
      return py::dict(py::arg("shape") = "circle", py::arg("radius_m") = r.footprint.radius_m);
    return py::dict(py::arg("shape") = "rectangle", py::arg("length_m") = r.footprint.length_m,
                    py::arg("width_m") = r.footprint.width_m);
  });
  rm.def(
      "inverse",
      [](const RobotModel& r, py::object twist) {
        const Twist2 t = to_twist(twist, "twist");
        if (r.kind == DriveKind::mecanum) {
          const MecanumWheels w = mecanum_inverse(r.mecanum, t);
          return py::array_t<double>(4, w.data());
        }
        const DiffWheels w = diff_inverse(r.diff, t);
        const double lr[2] = {w.left, w.right};
        return py::array_t<double>(2, lr);
      },
      py::arg("twist"),
      "Wheel speeds (rad/s) for a body twist (vx, vy, wz): Mecanum front-left, front-right, rear-left, "
      "rear-right (SPEC section 3); differential left, right.");
  rm.def(
      "forward",
      [](const RobotModel& r, std::vector<double> w) {
        if (r.kind == DriveKind::mecanum) {
          if (w.size() != 4) throw py::value_error("wheels: a Mecanum robot has 4 wheel speeds");
          return twist_tuple(mecanum_forward(r.mecanum, MecanumWheels{w[0], w[1], w[2], w[3]}));
        }
        if (w.size() != 2) throw py::value_error("wheels: a differential drive has 2 wheel speeds (left, right)");
        return twist_tuple(diff_forward(r.diff, DiffWheels{w[0], w[1]}));
      },
      py::arg("wheels"), "The body twist (vx, vy, wz) of the given wheel speeds (rad/s): inverse's inverse.");
  rm.def(
      "feasible", [](const RobotModel& r, py::object t) { return r.feasible(to_twist(t, "twist")); },
      py::arg("twist"), "Within the body bounds and the wheel-speed limit.");
  rm.def(
      "max_wheel_speed", [](const RobotModel& r, py::object t) { return r.max_wheel_speed(to_twist(t, "twist")); },
      py::arg("twist"));
  rm.def("__repr__", [](const RobotModel& r) {
    return std::string(r.kind == DriveKind::mecanum ? "Mecanum" : "DiffDrive") + "(vx in [" +
           fmt(r.velocity.vx_min) + ", " + fmt(r.velocity.vx_max) + "] m/s, |vy| <= " +
           fmt(r.kind == DriveKind::mecanum ? r.velocity.vy_max : 0.0) + " m/s, |wz| <= " + fmt(r.velocity.wz_max) +
           " rad/s, wheels <= " + fmt(r.wheel_speed_max) + " rad/s, footprint " +
           (r.footprint.shape == FootprintShape::circle
                ? "disc " + fmt(r.footprint.radius_m) + " m"
                : fmt(r.footprint.length_m) + " x " + fmt(r.footprint.width_m) + " m") +
           ")";
  });

  py::class_<MovingObstacle> mo(m, "MovingObstacle",
                                "A moving obstacle with a constant velocity: a circle (size = radius) or an "
                                "axis-aligned square (size = half side), world frame.");
  mo.def(py::init([](py::object position, py::object velocity, const std::string& shape, double size) {
           if (shape != "circle" && shape != "square")
             throw InvalidInput("shape: expected 'circle' or 'square', got '" + shape + "'");
           if (!(size > 0.0 && std::isfinite(size))) throw InvalidInput("size: expected a positive size in metres");
           return MovingObstacle{to_vec2(position, "position"), to_vec2(velocity, "velocity"),
                                 shape == "circle" ? ObstacleShape::circle : ObstacleShape::square, size};
         }),
         py::arg("position"), py::arg("velocity") = py::make_tuple(0.0, 0.0), py::arg("shape") = "circle",
         py::arg("size") = 0.3);
  mo.def_property_readonly("position", [](const MovingObstacle& o) { return py::make_tuple(o.position.x, o.position.y); });
  mo.def_property_readonly("velocity", [](const MovingObstacle& o) { return py::make_tuple(o.velocity.x, o.velocity.y); });
  mo.def_property_readonly("shape", [](const MovingObstacle& o) { return o.shape == ObstacleShape::circle ? "circle" : "square"; });
  mo.def_property_readonly("size", [](const MovingObstacle& o) { return o.size; });
  mo.def("__repr__", [](const MovingObstacle& o) {
    return "MovingObstacle(position=(" + fmt(o.position.x) + ", " + fmt(o.position.y) + "), velocity=(" +
           fmt(o.velocity.x) + ", " + fmt(o.velocity.y) + "), shape='" +
           (o.shape == ObstacleShape::circle ? "circle" : "square") + "', size=" + fmt(o.size) + ")";
  });

  py::class_<PyDwa> dwa(m, "DwaPlanner", R"doc(
DwaPlanner(robot, preset='improved', control_period_s=0.1, **options)

The Dynamic Window Approach (docs/dwa.md): preset 'traditional' (G = alpha head + beta
dist + gamma vel) or 'improved' (alpha(d), global guidance, moving-obstacle prediction).
Options: the declared DWA options (docs/scenarios.md, dwa.*) with '_' for '.'
(weights_alpha, samples_vx, horizon_s, clearance_cap_m, guidance_enabled,
dynamic_heading_gain, escape_targets_wz, predict_moving, normalisation, ...), or the
shorter alpha, beta, gamma, delta, epsilon, vx_samples, vy_samples, wz_samples,
dynamic_heading, guidance, escape, predict_moving_obstacles (the preset's values when
omitted); any other keyword is a TypeError.
Not thread-safe: one DwaPlanner per thread.
)doc");
  dwa.def(py::init([](const RobotModel& robot, const std::string& preset, double period, py::kwargs kw) {
            return std::unique_ptr<PyDwa>(new PyDwa{DwaPlanner(robot, make_dwa_options(preset, period, kw)), {}});
          }),
          py::arg("robot"), py::arg("preset") = "improved", py::arg("control_period_s") = 0.1);
  dwa.def(
      "step",
      [](PyDwa& self, const LoadedMap& map, py::object pose, py::object velocity, py::object target,
         py::object goal, py::object path, double path_hint_s, py::object moving, py::object field) {
        DwaContext ctx;
        ctx.pose = to_pose(pose, "pose");
        ctx.velocity = to_twist(velocity, "velocity");
        ctx.local_target = to_vec2(target, "target");
        if (!goal.is_none()) ctx.goal = to_vec2(goal, "goal");
        std::optional<GlobalPath> gp;
        if (!path.is_none()) gp.emplace(to_points(path, "path"));
        ctx.path = gp ? &*gp : nullptr;
        ctx.path_hint_s = path_hint_s;
        const std::vector<MovingObstacle> mv = to_moving(moving);
        const DistanceField* f = field.is_none() ? nullptr : &field.cast<const DistanceField&>();
        BusyGuard guard(self.busy, "this DwaPlanner");
        std::optional<DistanceField> own;
        DwaResult r;
        {
          py::gil_scoped_release nogil;
          if (!f) f = &own.emplace(DistanceField::compute(map.grid));
          ctx.obstacles = ObstacleView{&map.grid, f, mv};
          r = self.dwa.plan(ctx);
        }
        return step_record(r);
      },
      py::arg("map"), py::arg("pose"), py::arg("velocity"), py::arg("target"), py::kw_only(),
      py::arg("goal") = py::none(), py::arg("path") = py::none(), py::arg("path_hint_s") = -1.0,
      py::arg("moving") = py::none(), py::arg("field") = py::none(),
      R"doc(
One DWA cycle with a hand-made context: the robot at `pose` (x, y, theta) with body twist
`velocity` (vx, vy, wz), aiming at `target` (x, y); goal: the final goal for alpha(d);
path: the global path ((N, 2)) for the guidance term; moving: MovingObstacle objects or an
(M, 5) array of x, y, vx, vy, radius; field: the map's DistanceField (computed when None).
Returns a Record: status, command (vx, vy, wz), chosen (index, -1 when braking), the
heading weight, and per candidate: twists (K, 3), raw and normalised critic scores (K, 5,
columns `critics`), total (K,), admissible (K,), min_clearance, safe_time, stop_time and
the rollouts `poses` (K, P, 3). The GIL is released while it plans.
)doc");
  dwa.def("__repr__", [](const PyDwa& self) {
    const DwaOptions& o = self.dwa.options();
    return "DwaPlanner(" + std::string(o.guidance.enabled ? "improved" : "traditional") + ", alpha " +
           fmt(o.critics.head.weight) + ", beta " + fmt(o.critics.dist.weight) + ", gamma " + fmt(o.critics.vel.weight) + ", delta " +
           fmt(o.critics.goal.weight) + ", horizon " + fmt(o.rollout.horizon_s) + " s)";
  });
}

}  // namespace chargenav::python
