/// Scenarios, episodes and the fused controller (docs/python.md, "Episodes"):
/// Scenario.load, run_episode with its typed trace as numpy arrays, FusedController step
/// by step, and the robot motion helpers a hand-written loop needs.
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "chargenav/core/error.hpp"
#include "chargenav/render/viewer.hpp"
#include "chargenav/robot/motion.hpp"
#include "chargenav/sim/episode.hpp"
#include "chargenav/fusion/fused_controller.hpp"
#include "chargenav/sim/scenario.hpp"
#include "common.hpp"
#include "options.hpp"

namespace chargenav::python {

namespace {

/// The scenario's variant `p` names (None: its default); ValueError (InvalidInput)
/// naming an unknown one and listing the known ones.
const FusionVariant& variant_or_default(const Scenario& s, py::handle p) {
  return s.variant(p.is_none() ? s.default_variant : p.cast<std::string>());
}

/// rows x cols doubles filled by f(row, col).
template <class F>
py::array_t<double> table(std::size_t rows, std::size_t cols, F&& f) {
  py::array_t<double> a({static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(cols)});
  auto r = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < rows; ++i)
    for (std::size_t j = 0; j < cols; ++j) r(static_cast<py::ssize_t>(i), static_cast<py::ssize_t>(j)) = f(i, j);
  return a;
}

double pose_at(const Pose2& p, std::size_t j) { return j == 0 ? p.x : j == 1 ? p.y : p.theta; }
double twist_at(const Twist2& t, std::size_t j) { return j == 0 ? t.vx : j == 1 ? t.vy : t.wz; }

py::object plan_record(const GlobalPlan& p, double t, PlanReason reason) {
  py::dict d;
  d["t"] = t;
  d["reason"] = std::string(to_string(reason));
  d["found"] = p.found;
  d["message"] = p.message;
  d["raw"] = points_array(std::vector<Vec2>(p.raw));
  d["path"] = points_array(std::vector<Vec2>(p.path));
  d["key_points"] = table(p.key_points.size(), 2, [&](std::size_t i, std::size_t j) {
    return j == 0 ? p.key_points[i].point.x : p.key_points[i].point.y;
  });
  d["smoothed"] = p.smoothed;
  d["smooth_status"] = std::string(to_string(p.smooth_status));
  d["inflation_m"] = p.inflation_m;
  d["length_m"] = p.length_m;
  d["raw_length_m"] = p.raw_length_m;
  d["expanded"] = p.stats.expanded;
  d["plan_time_s"] = p.plan_time_s;
  return make_record(d);
}

py::array strings(const std::vector<std::string>& v) {
  return py::module_::import("numpy").attr("asarray")(py::cast(v), py::arg("dtype") = "U");
}

/// The trace's steps as arrays (one row per control cycle).
void add_trace(py::dict& d, const EpisodeTrace& tr) {
  const auto& s = tr.steps;
  const std::size_t n = s.size();
  d["t"] = table(n, 1, [&](std::size_t i, std::size_t) { return s[i].t; }).attr("reshape")(-1);
  d["poses"] = table(n, 3, [&](std::size_t i, std::size_t j) { return pose_at(s[i].pose, j); });
  d["twists"] = table(n, 3, [&](std::size_t i, std::size_t j) { return twist_at(s[i].twist, j); });
  d["commands"] = table(n, 3, [&](std::size_t i, std::size_t j) { return twist_at(s[i].command, j); });
  const std::size_t wheels = n ? s[0].wheels.size() : 0;
  d["wheels"] = table(n, wheels, [&](std::size_t i, std::size_t j) { return s[i].wheels[j]; });
  d["targets"] = table(n, 2, [&](std::size_t i, std::size_t j) { return j == 0 ? s[i].target.x : s[i].target.y; });
  d["path_s"] = table(n, 1, [&](std::size_t i, std::size_t) { return s[i].path_s; }).attr("reshape")(-1);
  d["heading_weight"] =
      table(n, 1, [&](std::size_t i, std::size_t) { return s[i].heading_weight; }).attr("reshape")(-1);
  d["cycle_time_s"] = table(n, 1, [&](std::size_t i, std::size_t) { return s[i].cycle_time_s; }).attr("reshape")(-1);
  py::array_t<std::int64_t> key(static_cast<py::ssize_t>(n)), plan(static_cast<py::ssize_t>(n));
  std::vector<std::string> modes, status;
  for (std::size_t i = 0; i < n; ++i) {
    key.mutable_at(static_cast<py::ssize_t>(i)) = static_cast<std::int64_t>(s[i].key_index);
    plan.mutable_at(static_cast<py::ssize_t>(i)) = static_cast<std::int64_t>(s[i].plan_index);
    modes.emplace_back(to_string(s[i].mode));
    status.emplace_back(to_string(s[i].dwa_status));
  }
  d["key_index"] = key;
  d["plan_index"] = plan;
  d["modes"] = strings(modes);
  d["dwa_status"] = strings(status);
  // Moving obstacles: every one at every step (a constant set: World never adds any).
  const std::size_t m = n ? s[0].moving.size() : 0;
  for (const TraceStep& st : s)
    if (st.moving.size() != m) throw std::logic_error("trace: the number of moving obstacles changed");
  py::array_t<double> pos({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(m), py::ssize_t{2}});
  py::array_t<double> vel({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(m), py::ssize_t{2}});
  py::array_t<bool> seen({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(m)});
  auto P = pos.mutable_unchecked<3>();
  auto V = vel.mutable_unchecked<3>();
  auto S = seen.mutable_unchecked<2>();
  std::vector<double> rev;
  for (std::size_t i = 0; i < n; ++i) {
    const auto k = static_cast<py::ssize_t>(i);
    for (std::size_t j = 0; j < m; ++j) {
      const auto q = static_cast<py::ssize_t>(j);
      const MovingObstacle& o = s[i].moving[j];
      P(k, q, 0) = o.position.x, P(k, q, 1) = o.position.y;
      V(k, q, 0) = o.velocity.x, V(k, q, 1) = o.velocity.y;
      S(k, q) = false;
    }
    for (int j : s[i].seen) S(k, j) = true;
    for (const Cell& c : s[i].revealed) rev.insert(rev.end(), {static_cast<double>(i), double(c.x), double(c.y)});
  }
  py::dict obs;
  obs["positions"] = pos;
  obs["velocities"] = vel;
  obs["seen"] = seen;
  std::vector<std::string> shapes;
  std::vector<double> sizes;
  for (std::size_t j = 0; j < m; ++j) {
    shapes.emplace_back(s[0].moving[j].shape == ObstacleShape::circle ? "circle" : "square");
    sizes.push_back(s[0].moving[j].size);
  }
  obs["shapes"] = strings(shapes);
  obs["sizes"] = py::array_t<double>(static_cast<py::ssize_t>(m), sizes.data());
  obs["spec"] = py::cast(tr.moving_spec);
  d["obstacles"] = make_record(obs);
  d["revealed"] = table(rev.size() / 3, 3, [&](std::size_t i, std::size_t j) { return rev[3 * i + j]; });
  py::list events;
  for (const TraceEvent& e : tr.events) {
    py::dict ev;
    ev["type"] = e.type == TraceEvent::Type::replan ? "replan" : "collision";
    ev["t"] = e.t;
    if (e.type == TraceEvent::Type::replan) {
      ev["reason"] = std::string(to_string(e.reason));
      ev["found"] = e.found;
    } else {
      ev["with_static"] = e.with_static;
      ev["active"] = e.active;
      ev["robot_closing_m"] = e.robot_closing_m;
      ev["pose"] = pose_tuple(e.pose);
      ev["twist"] = twist_tuple(e.twist);
    }
    events.append(ev);
  }
  d["events"] = events;
  py::list plans;
  for (const TracePlan& p : tr.plans) plans.append(plan_record(p.plan, p.t, p.reason));
  d["plans"] = plans;
  d["final_pose"] = pose_tuple(tr.final_pose);
  d["final_t"] = tr.final_t;
  d["inflation_radius_m"] = tr.inflation_radius_m;
  d["dwa_map_factor"] = tr.dwa_map_factor;
}

LoadedMap as_loaded(const GridMap& g, const std::string& source) {
  LoadedMap m;
  m.grid = g;
  m.source = source;
  return m;
}

/// A FusedController and what its views point to between calls.
struct PyFused {
  std::unique_ptr<FusedController> ctl;
  std::mutex busy;
};

ControllerGoal goal_of(py::handle goal, double tolerance_m, bool heading, double heading_tolerance_rad) {
  ControllerGoal g;
  g.pose = to_pose(goal, "goal");
  g.tolerance_m = tolerance_m;
  g.heading = heading;
  g.heading_tolerance_rad = heading_tolerance_rad;
  return g;
}

py::object step_record(const ControlStep& s) {
  py::dict d;
  d["command"] = twist_tuple(s.command);
  d["mode"] = std::string(to_string(s.mode));
  d["dwa_status"] = std::string(to_string(s.dwa_status));
  d["replanned"] = s.replanned;
  d["replan_reason"] = std::string(to_string(s.replan_reason));
  d["replan_found"] = s.replan_found;
  d["replan_started"] = s.replan_started;  // fusion.replan.mode next_cycle / background
  d["new_obstacle_cells"] = s.new_obstacle_cells;
  d["key_index"] = s.key_index;
  d["target"] = py::make_tuple(s.target.x, s.target.y);
  d["path_s"] = s.path_s;
  d["heading_weight"] = s.heading_weight;
  d["dwa_time_s"] = s.dwa_time_s;
  return make_record(d);
}

}  // namespace

void bind_sim(py::module_& m) {
  // The replay viewer (docs/viewer.md); chargenav.write_viewer (__init__.py) takes a path
  // or a parsed trace and calls this with one of the two.
  m.def(
      "_write_viewer",
      [](py::object trace_path, py::object trace_json, const std::string& out_path, const std::string& title,
         int step, double speed, bool autoplay) {
        ViewerOptions o;
        o.title = title;
        o.initial_step = step;
        o.speed = speed;
        o.autoplay = autoplay;
        if (!trace_path.is_none()) {
          const std::string path = py::str(trace_path);
          py::gil_scoped_release nogil;
          write_viewer_file(path, out_path, o);
        } else {
          const std::string text = py::str(trace_json);
          py::gil_scoped_release nogil;
          write_viewer(std::string_view(text), out_path, o);
        }
      },
      py::arg("trace_path"), py::arg("trace_json"), py::arg("out_path"), py::arg("title") = "",
      py::arg("step") = 0, py::arg("speed") = 1.0, py::arg("autoplay") = false,
      "Internal: chargenav.write_viewer with a trace file path or the trace's JSON text.");
  py::class_<Scenario> sc(m, "Scenario", R"doc(
A simulation scenario (docs/scenarios.md): its world (the known map, the unknown obstacle
cells, the moving obstacles), its task (start and goal), the robot, the episode options
and its fusion variants ('traditional', 'improved' and the file's own; `variants`).
Scenario.load(path) reads a YAML file.
)doc");
  sc.def_static(
      "load",
      [](const std::string& path, const std::string& shared_data_dir, std::optional<std::string> realism,
         std::optional<std::vector<std::string>> settings) {
        ScenarioLoadOptions o;
        o.shared_data_dir = shared_data_dir;
        // NB: as simulate: the level first, so a realism.* setting after it overrides one of its fields.
        if (realism) o.settings.push_back("realism.level=" + *realism);
        if (settings) o.settings.insert(o.settings.end(), settings->begin(), settings->end());
        py::gil_scoped_release nogil;
        return load_scenario(path, o);
      },
      py::arg("path"), py::arg("shared_data_dir") = "", py::kw_only(), py::arg("realism") = py::none(),
      py::arg("settings") = py::none(),
      "Reads a scenario YAML file. shared_data_dir replaces ${CHARGENAV_SHARED_DATA} (default: the environment "
      "variable, else A/data/third_party for the nearest ancestor A of the file that has one). "
      "realism='realistic' and settings=['NAME=VALUE', ...] are `chargenav simulate`'s --realism and --set (the level first). FileNotFoundError for a missing file, "
      "chargenav.ParseError ('FILE:LINE: field ...') for a bad one or a bad setting.");
  sc.def_property_readonly("realism", [](const Scenario& s) { return std::string(to_string(s.episode.realism.level)); },
                           "The realism level the scenario's episodes start from ('ideal', 'realistic', 'harsh').");
  sc.def_property_readonly("name", [](const Scenario& s) { return s.name; });
  sc.def_property_readonly("description", [](const Scenario& s) { return s.description; });
  sc.def_property_readonly("source", [](const Scenario& s) { return s.source; });
  sc.def_property_readonly("map_source", [](const Scenario& s) { return s.world->map_source; });
  sc.def_property_readonly("known", [](const Scenario& s) { return as_loaded(s.world->known, s.world->map_source); },
                           "The map the robot knows at the start (a copy, as a GridMap).");
  sc.def("truth", [](const Scenario& s) { return as_loaded(s.truth(), s.world->map_source); },
         "The true static map: known plus the unknown cells.");
  sc.def_property_readonly("unknown_cells", [](const Scenario& s) { return cells_array(s.world->unknown_cells); });
  sc.def_property_readonly("moving_count", [](const Scenario& s) { return s.world->moving.size(); },
                           "Moving obstacle specs (a train counts once).");
  sc.def_property_readonly("robot", [](const Scenario& s) { return s.robot; });
  sc.def_property_readonly("start", [](const Scenario& s) { return pose_tuple(s.task.start); });
  sc.def_property_readonly("goal", [](const Scenario& s) { return pose_tuple(s.task.goal); });
  sc.def_property_readonly("goal_heading", [](const Scenario& s) { return s.task.goal_heading; });
  sc.def_property_readonly("seed", [](const Scenario& s) { return s.seed; });
  sc.def_property_readonly("preset", [](const Scenario& s) { return s.default_variant; },
                           "The name of the variant run when none is given.");
  sc.def_property_readonly(
      "variants",
      [](const Scenario& s) {
        std::vector<std::string> names;
        for (const FusionVariant& v : s.variants) names.push_back(v.name);
        return names;
      },
      "The names of the scenario's fusion variants, in order: 'traditional', 'improved', then the file's own.");
  sc.def_property_readonly("control_period_s", [](const Scenario& s) { return s.episode.control_period_s; });
  sc.def_property_readonly("time_limit_s", [](const Scenario& s) { return s.episode.time_limit_s; });
  sc.def_property_readonly("sensor_range_m", [](const Scenario& s) { return s.episode.sensor.range_m; });
  sc.def_property_readonly("goal_tolerance_m", [](const Scenario& s) { return s.episode.goal_tolerance_m; });
  sc.def("__repr__", [](const Scenario& s) {
    const WorldSpec& w = *s.world;
    return "Scenario('" + s.name + "', " + std::to_string(w.known.width()) + "x" + std::to_string(w.known.height()) +
           " cells, " + std::to_string(w.unknown_cells.size()) + " unknown cells, " + std::to_string(w.moving.size()) +
           " moving, preset " + s.default_variant + ", seed " + std::to_string(s.seed) + ")";
  });

  m.def(
      "run_episode",
      [](const Scenario& s, py::object preset, std::optional<std::uint64_t> seed, bool trace, int max_candidates,
         int pose_stride, py::object realism, py::kwargs kwargs) {
        const FusionVariant& v = variant_or_default(s, preset);
        EpisodeTrace tr;
        TraceOptions topt;
        topt.max_candidates = max_candidates;
        topt.pose_stride = pose_stride;
        Kwargs kw(kwargs, "run_episode");
        const RealismOptions ro = realism_options(s.episode.realism, realism, kw);
        kw.finish();
        // NB: a copy only when the realism changes (cheap: the copy shares the world).
        std::optional<Scenario> with;
        if (!realism.is_none() || !kwargs.empty()) {
          with.emplace(s);
          with->episode.realism = ro;
        }
        const Scenario& run = with ? *with : s;
        EpisodeResult r;
        {
          py::gil_scoped_release nogil;
          r = run_episode(run, v, seed.value_or(run.seed), trace ? &tr : nullptr, topt);
        }
        py::dict d;
        d["outcome"] = std::string(to_string(r.outcome));
        d["success"] = r.success;
        d["message"] = r.message;
        d["preset"] = v.name;
        d["seed"] = r.seed;
        d["realism"] = std::string(to_string(ro.level));
        d["result"] = from_json(episode_result_json_text(r));
        if (trace) add_trace(d, tr);
        return make_record(d);
      },
      py::arg("scenario"), py::arg("preset") = py::none(), py::arg("seed") = py::none(), py::kw_only(),
      py::arg("trace") = true, py::arg("max_candidates") = 0, py::arg("pose_stride") = TraceOptions{}.pose_stride,
      py::arg("realism") = py::none(),
      R"doc(
run_episode(scenario, preset=None, seed=None, *, trace=True, realism=None, **realism_options) -> Record

One closed-loop episode (docs/simulation.md) with the options of the scenario's variant
`preset` ('traditional', 'improved' or one of the file's own, Scenario.variants; None: the
scenario's; ValueError listing the variants for an unknown one) and seed (None: the
scenario's). The GIL is released.
realism: 'ideal', 'realistic' or 'harsh' (docs/simulation.md, "Realism"; None: the
scenario's realism); it resets every realism option to the level's, as `simulate --realism`.
realism_options: the declared realism.* options with '_' for '.' (pose_noise_m,
latency_cycles, perception='lidar', slip_scale_vx, lidar_beams, recovery, ...) on top of
the level (or of the scenario's realism). ValueError for an unknown level or a bad value
(naming the field), TypeError for an unknown keyword.
Returns outcome, success, message, realism (the level run), `result` (the keys of
`chargenav simulate --json`) and,
with trace=True, the typed trace as arrays: t (S,), poses, twists, commands (S, 3), wheels,
targets, path_s, key_index, plan_index, modes, dwa_status, cycle_time_s; obstacles
(positions and velocities (S, M, 2), seen (S, M), shapes, sizes); revealed (R, 3: step, x,
y); events (replans, collisions); plans (every global plan: raw, path, key_points).
)doc");

  py::class_<PyFused> fc(m, "FusedController", R"doc(
FusedController(robot, known_map, goal, preset='improved', control_period_s=0.1, *,
                tolerance_m=0.3, heading=False, heading_tolerance_rad=10 deg, dwa_factor=0)

The fused planner as a controller your robot loop calls (docs/embedding.md): start() plans,
step() gives the command of one control period. FusedController.from_scenario(scenario,
preset) builds the one run_episode() drives. dwa_factor: how many times finer the DWA's
copy of the map is; 0 derives it from the map as run_episode() does (dwa_map_factor()).
Not thread-safe: one per thread.
)doc");
  fc.def(py::init([](const RobotModel& robot, const LoadedMap& known, py::object goal, const std::string& preset,
                     double period, double tol, bool heading, double heading_tol, int dwa_factor) {
           auto p = std::make_unique<PyFused>();
           p->ctl = std::make_unique<FusedController>(robot, fusion_preset(parse_preset(preset), period), known.grid,
                                                      goal_of(goal, tol, heading, heading_tol),
                                                      ControllerSetup{.control_period_s = period, .dwa_factor = dwa_factor});
           return p;
         }),
         py::arg("robot"), py::arg("known_map"), py::arg("goal"), py::arg("preset") = "improved",
         py::arg("control_period_s") = 0.1, py::kw_only(), py::arg("tolerance_m") = ControllerGoal{}.tolerance_m,
         py::arg("heading") = false, py::arg("heading_tolerance_rad") = ControllerGoal{}.heading_tolerance_rad,
         py::arg("dwa_factor") = 0);
  fc.def_static(
      "from_scenario",
      [](const Scenario& s, py::object preset) {
        const FusionOptions& opt = variant_or_default(s, preset).options;
        const EpisodeOptions& eo = s.episode;
        auto p = std::make_unique<PyFused>();
        p->ctl = std::make_unique<FusedController>(
            s.robot, opt, s.world->known,
            ControllerGoal{s.task.goal, s.task.goal_heading, eo.goal_tolerance_m, eo.goal_heading_tolerance_rad},
            ControllerSetup{.control_period_s = eo.control_period_s, .dwa_map = eo.dwa_map});
        return p;
      },
      py::arg("scenario"), py::arg("preset") = py::none(),
      "The controller run_episode() builds for this scenario and variant (its options, goal and DWA map factor).");
  fc.def(
      "start",
      [](PyFused& self, double t, py::object pose, py::object obstacle_cells) {
        const std::vector<Cell> cells = obstacle_cells.is_none() ? std::vector<Cell>{}
                                                                 : to_cells(obstacle_cells, "obstacle_cells");
        const Pose2 p = to_pose(pose, "pose");
        BusyGuard guard(self.busy, "this FusedController");
        py::gil_scoped_release nogil;
        return self.ctl->start(t, p, Perception{cells, {}});
      },
      py::arg("t"), py::arg("pose"), py::arg("obstacle_cells") = py::none(),
      "Takes the perceived obstacle cells ((N, 2) column, row) into the known map and plans from `pose`; returns "
      "whether a path was found (see `plan`).");
  fc.def(
      "step",
      [](PyFused& self, double t, py::object pose, py::object twist, py::object obstacle_cells, py::object moving) {
        const std::vector<Cell> cells = obstacle_cells.is_none() ? std::vector<Cell>{}
                                                                 : to_cells(obstacle_cells, "obstacle_cells");
        const std::vector<MovingObstacle> mv = to_moving(moving);
        const Pose2 p = to_pose(pose, "pose");
        const Twist2 v = to_twist(twist, "twist");
        BusyGuard guard(self.busy, "this FusedController");
        ControlStep s;
        {
          py::gil_scoped_release nogil;
          s = self.ctl->step(t, p, v, Perception{cells, mv});
        }
        return step_record(s);
      },
      py::arg("t"), py::arg("pose"), py::arg("twist"), py::arg("obstacle_cells") = py::none(),
      py::arg("moving") = py::none(),
      R"doc(
One control cycle at time t (s, non-decreasing), the robot at `pose` (x, y, theta) with
body twist `twist`; obstacle_cells: cells newly seen blocked; moving: the moving
obstacles seen now. Returns a Record: command (vx, vy, wz), mode, dwa_status, replanned,
replan_reason, replan_found, replan_started (a re-plan handed to the worker thread under
fusion.replan.mode next_cycle or background; a later step adopts it), key_index, target,
path_s, heading_weight, dwa_time_s.
RuntimeError before a successful start().
)doc");
  fc.def(
      "goal_reached", [](const PyFused& self, py::object pose) { return self.ctl->goal_reached(to_pose(pose, "pose")); },
      py::arg("pose"));
  fc.def_property_readonly("plan", [](const PyFused& self) {
    return plan_record(self.ctl->plan(), 0.0, PlanReason::initial);
  }, "The current global plan (raw grid path, tracked path, key points).");
  fc.def_property_readonly("key_index", [](const PyFused& self) { return self.ctl->key_index(); });
  fc.def_property_readonly("inflation_radius_m", [](const PyFused& self) { return self.ctl->inflation_radius_m(); });
  fc.def("__repr__", [](const PyFused& self) {
    const auto& g = self.ctl->goal().pose;
    return "FusedController(" + std::string(to_string(self.ctl->options().preset)) + ", goal (" + fmt(g.x) + ", " +
           fmt(g.y) + "), " + (self.ctl->has_plan() ? "planned" : "not planned") + ")";
  });

  m.def(
      "accelerate_toward",
      [](const RobotModel& r, py::object current, py::object command, double dt) {
        return twist_tuple(accelerate_toward(r, to_twist(current, "current"), to_twist(command, "command"), dt));
      },
      py::arg("robot"), py::arg("current"), py::arg("command"), py::arg("dt"),
      "The twist after moving from `current` toward `command` for dt seconds under the acceleration limits.");
  m.def(
      "integrate_twist",
      [](py::object pose, py::object twist, double dt) {
        return pose_tuple(integrate_twist(to_pose(pose, "pose"), to_twist(twist, "twist"), dt));
      },
      py::arg("pose"), py::arg("twist"), py::arg("dt"), "The pose after driving the body twist for dt seconds (exact arc).");
}

}  // namespace chargenav::python
