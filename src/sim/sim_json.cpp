#include "sim_json.hpp"

#include <type_traits>
#include <cmath>
#include <string>

#include "chargenav/core/atomic_file.hpp"
#include "chargenav/core/error.hpp"
#include "chargenav/local/critics.hpp"
#include "chargenav/robot/kinematics.hpp"
#include "option_json.hpp"

namespace chargenav {

namespace {

using json = nlohmann::json;

/// Rounds for the trace (keeps it a few MB).
struct Rounder {
  double scale = 1e4;
  double operator()(double v) const {
    if (!std::isfinite(v)) return v;
    return std::round(v * scale) / scale;
  }
};

json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json xy(Vec2 p, const Rounder& r) { return json::array({r(p.x), r(p.y)}); }
json pose_json(const Pose2& p, const Rounder& r) { return json::array({r(p.x), r(p.y), r(p.theta)}); }
json twist_json(const Twist2& t, const Rounder& r) { return json::array({r(t.vx), r(t.vy), r(t.wz)}); }

json points_json(std::span<const Vec2> pts, const Rounder& r) {
  json a = json::array();
  for (const Vec2& p : pts) a.push_back(xy(p, r));
  return a;
}

json plan_json(const TracePlan& tp, const Rounder& r) {
  const GlobalPlan& gp = tp.plan;
  json j;
  j["t"] = r(tp.t);
  j["reason"] = std::string(to_string(tp.reason));
  j["found"] = gp.found;
  j["message"] = gp.message;
  j["inflation_m"] = gp.inflation_m;
  j["smoothed"] = gp.smoothed;
  j["smooth_status"] = std::string(to_string(gp.smooth_status));
  j["smooth_message"] = gp.smooth_message;
  j["length_m"] = r(gp.length_m);
  j["raw_length_m"] = r(gp.raw_length_m);
  j["plan_time_s"] = gp.plan_time_s;
  j["expanded"] = gp.stats.expanded;
  j["raw"] = points_json(gp.raw, r);
  j["path"] = points_json(gp.path, r);
  json k = json::array();
  for (const KeyPoint& kp : gp.key_points) k.push_back(json::array({r(kp.point.x), r(kp.point.y), r(kp.s)}));
  j["key_points"] = k;
  return j;
}

json map_json(const GridMap& m) {
  json j;
  j["width"] = m.width();
  j["height"] = m.height();
  j["resolution"] = m.resolution();
  j["origin"] = json::array({m.origin().x, m.origin().y});
  json rows = json::array();
  for (int y = m.height() - 1; y >= 0; --y) {
    std::string row(static_cast<std::size_t>(m.width()), '.');
    for (int x = 0; x < m.width(); ++x)
      if (m.blocked(Cell{x, y})) row[static_cast<std::size_t>(x)] = '#';
    rows.push_back(row);
  }
  j["rows"] = rows;
  return j;
}

json event_json(const TraceEvent& e, const Rounder& r) {
  if (e.type == TraceEvent::Type::recovery) {
    const RecoveryEvent& rv = e.recovery;
    json j = {{"t", r(e.t)},
              {"type", "recovery"},
              {"action", std::string(to_string(rv.action))},
              {"reason", std::string(to_string(rv.trigger))},
              {"attempt", rv.attempt},
              {"ran", rv.ran},
              {"pose", pose_json(rv.pose, r)}};
    if (rv.action == RecoveryAction::back_up && rv.ran) j["direction"] = xy(rv.where, r);
    if (rv.action == RecoveryAction::replan) {
      j["blocked_at"] = xy(rv.where, r);
      j["found"] = rv.found;
    }
    return j;
  }
  if (e.type == TraceEvent::Type::replan)
    return {{"t", r(e.t)}, {"type", "replan"}, {"reason", std::string(to_string(e.reason))}, {"found", e.found}};
  return {{"t", r(e.t)},
          {"type", "collision"},
          {"with", e.with_static ? "static" : "moving"},
          {"kind", e.active ? "active" : "passive"},
          {"robot_closing_m", r(e.robot_closing_m)},
          {"twist", twist_json(e.twist, r)},
          {"pose", pose_json(e.pose, r)}};
}

json step_json(const TraceStep& st, const Rounder& r) {
  json s;
  s["t"] = r(st.t);
  s["pose"] = pose_json(st.pose, r);
  if (st.estimate) s["estimate"] = pose_json(*st.estimate, r);
  s["twist"] = twist_json(st.twist, r);
  s["command"] = twist_json(st.command, r);
  json w = json::array();
  for (const double v : st.wheels) w.push_back(r(v));
  s["wheels"] = std::move(w);
  s["target"] = xy(st.target, r);
  s["key_index"] = st.key_index;
  s["plan_index"] = st.plan_index;
  s["path_s"] = r(st.path_s);
  s["dwa_status"] = std::string(to_string(st.dwa_status));
  s["mode"] = std::string(to_string(st.mode));
  if (st.mode == ControlMode::recovery) s["recovery"] = std::string(to_string(st.recovery_action));
  s["heading_error"] = r(st.heading_error);
  s["heading_weight"] = r(st.heading_weight);
  json mv = json::array();
  for (const MovingObstacle& o : st.moving)
    mv.push_back(json::array({r(o.position.x), r(o.position.y), r(o.velocity.x), r(o.velocity.y)}));
  s["moving"] = mv;
  s["seen"] = st.seen;
  if (!st.tracked.empty()) {
    json tr = json::array();
    for (const MovingObstacle& o : st.tracked)
      tr.push_back(json::array({r(o.position.x), r(o.position.y), r(o.velocity.x), r(o.velocity.y), r(o.size),
                                r(o.growth_mps)}));
    s["tracked"] = std::move(tr);
  }
  if (!st.revealed.empty()) {
    json rc = json::array();
    for (const Cell& c : st.revealed) rc.push_back(json::array({c.x, c.y}));
    s["revealed"] = rc;
  }
  if (!st.marks.empty()) {
    json mk = json::array();
    for (const MarkChange& m : st.marks) mk.push_back(json::array({m.cell.x, m.cell.y, m.marked ? 1 : 0}));
    s["marks"] = std::move(mk);
  }
  s["chosen"] = st.chosen ? points_json(*st.chosen, r) : json(nullptr);
  json cands = json::array();
  for (const TraceCandidate& c : st.candidates) {
    json raw = json::array(), nrm = json::array();
    for (int k = 0; k < kCriticCount; ++k) {
      raw.push_back(r(c.raw[static_cast<std::size_t>(k)]));
      nrm.push_back(r(c.normalised[static_cast<std::size_t>(k)]));
    }
    cands.push_back({{"twist", twist_json(c.twist, r)},
                     {"total", r(c.total)},
                     {"admissible", c.admissible},
                     {"raw", std::move(raw)},
                     {"normalised", std::move(nrm)},
                     {"clearance", num(r(std::min(c.min_clearance, 1e6)))},
                     {"poses", points_json(c.poses, r)}});
  }
  s["candidates"] = cands;
  s["candidate_count"] = st.candidate_count;
  s["cycle_time_s"] = st.cycle_time_s;
  return s;
}

}  // namespace

// ---------------------------------------------------------------------------
// JSON echo

json fusion_options_json(const FusionOptions& o) { return options_to_json(fusion_option_set(), o); }

namespace {

/// What the `scenario` block of a trace is written from: a Scenario's parts, or those an
/// EpisodeTrace kept.
struct ScenarioParts {
  const std::string &name, &description, &source;
  const WorldSpec& world;
  const Task& task;
  const RobotModel& robot;
  const EpisodeOptions& episode;
  std::uint64_t seed;
  const std::string& default_variant;
};

json moving_spec_json(const MovingObstacleSpec& m) {
  json o = {{"name", m.name},
            {"shape", m.shape == ObstacleShape::circle ? "circle" : "square"},
            {"size", m.size},
            {"motion", std::string(to_string(m.motion))},
            {"kind", std::string(to_string(m.kind))},
            {"speed", {m.speed_min, m.speed_max}}};
  if (m.motion == MotionKind::bounce) {
    o["position"] = {m.position.x, m.position.y};
    o["heading_rad"] = m.heading_rad ? json(*m.heading_rad) : json("random");
  } else {
    json w = json::array();
    for (const Vec2& p : m.waypoints) w.push_back({p.x, p.y});
    o["waypoints"] = w;
    o["phase"] = m.phase ? json(*m.phase) : json("random");
    o["train"] = {{"count", m.train_count}, {"spacing_m", m.train_spacing_m}};
  }
  return o;
}

json scenario_parts_json(const ScenarioParts& p) {
  json j;
  j["name"] = p.name;
  j["description"] = p.description;
  j["source"] = p.source;
  j["map_source"] = p.world.map_source;
  j["start"] = {p.task.start.x, p.task.start.y, p.task.start.theta};
  j["goal"] = {p.task.goal.x, p.task.goal.y, p.task.goal.theta};
  j["robot"] = options_to_json(robot_option_set(), p.robot);
  j["episode"] = options_to_json(episode_option_set(), p.episode);
  j["goal_heading"] = p.task.goal_heading;
  j["seed"] = p.seed;
  j["preset"] = p.default_variant;
  json mv = json::array();
  for (const MovingObstacleSpec& m : p.world.moving) mv.push_back(moving_spec_json(m));
  j["moving_obstacles"] = mv;
  j["unknown_cell_count"] = p.world.unknown_cells.size();
  return j;
}

}  // namespace

json scenario_json(const Scenario& sc) {
  return scenario_parts_json(
      {sc.name, sc.description, sc.source, *sc.world, sc.task, sc.robot, sc.episode, sc.seed, sc.default_variant});
}

json episode_result_json(const EpisodeResult& r) {
  // NB: the one field list (sim/episode.hpp, core/result_fields.hpp).
  json j = json::object();
  for_each_field(r, [&](std::string_view name, const auto& v) {
    using T = std::decay_t<decltype(v)>;
    if constexpr (std::is_same_v<T, OrNull>) j[std::string(name)] = v.finite() ? json(v.value) : json(nullptr);
    else if constexpr (std::is_same_v<T, std::string_view>) j[std::string(name)] = std::string(v);
    else j[std::string(name)] = v;
  });
  return j;
}

json trace_json(const EpisodeTrace& tr) {
  const Rounder rd{std::pow(10.0, tr.options.decimals)};
  if (!tr.world) throw InvalidInput("trace: no world (EpisodeTrace::world is null: not filled by run_episode)");
  const WorldSpec& world = *tr.world;
  const EpisodeOptions& eo = tr.episode;
  json j = json::object();
  j["schema"] = "chargenav-trace/1";
  j["scenario"] = scenario_parts_json({tr.scenario_name, tr.scenario_description, tr.scenario_source, world, tr.task,
                                       tr.robot, eo, tr.scenario_seed, tr.scenario_default_variant});
  j["preset"] = tr.variant;
  j["seed"] = tr.seed;
  j["options"] = fusion_options_json(tr.fusion);
  j["trace_options"] = {{"max_candidates", tr.options.max_candidates},
                        {"pose_stride", tr.options.pose_stride},
                        {"decimals", tr.options.decimals}};
  json critic_names = json::array();
  for (int k = 0; k < kCriticCount; ++k) critic_names.push_back(std::string(critic_name(static_cast<CriticId>(k))));
  j["critics"] = std::move(critic_names);
  j["map"] = map_json(world.known);
  json uc = json::array();
  for (const Cell& c : world.unknown_cells) uc.push_back(json::array({c.x, c.y}));
  j["unknown_cells"] = uc;
  json mo = json::array();
  for (const int spec : tr.moving_spec) {
    const MovingObstacleSpec& sp = world.moving[static_cast<std::size_t>(spec)];
    mo.push_back({{"name", sp.name},
                  {"spec", spec},
                  {"shape", sp.shape == ObstacleShape::circle ? "circle" : "square"},
                  {"size", sp.size},
                  {"motion", std::string(to_string(sp.motion))}});
  }
  j["moving_obstacles"] = mo;
  j["control_period_s"] = eo.control_period_s;
  j["inflation_radius_m"] = tr.inflation_radius_m;
  j["reach_radius_m"] = tr.reach_radius_m;
  j["dwa_map_factor"] = tr.dwa_map_factor;
  j["goal_tolerance_m"] = eo.goal_tolerance_m;
  j["goal_heading"] = tr.task.goal_heading;
  j["goal_heading_tolerance_rad"] = eo.goal_heading_tolerance_rad;
  json plans = json::array(), events = json::array(), steps = json::array();
  for (const TracePlan& p : tr.plans) plans.push_back(plan_json(p, rd));
  for (const TraceEvent& e : tr.events) events.push_back(event_json(e, rd));
  for (const TraceStep& s : tr.steps) steps.push_back(step_json(s, rd));
  j["global_paths"] = std::move(plans);
  j["events"] = std::move(events);
  j["steps"] = std::move(steps);
  j["final"] = {{"t", rd(tr.final_t)}, {"pose", pose_json(tr.final_pose, rd)}, {"twist", twist_json(tr.final_twist, rd)}};
  j["result"] = episode_result_json(tr.result);
  return j;
}

void write_json_atomic(const std::string& path, const json& j) { write_file_atomic(path, j.dump() + "\n"); }

EpisodeResult run_episode(const Scenario& sc, const FusionOptions& opt, std::uint64_t seed, json* trace,
                          const TraceOptions& trace_opt) {
  if (trace == nullptr) return run_episode(sc, opt, seed, static_cast<EpisodeTrace*>(nullptr), trace_opt);
  EpisodeTrace typed;
  const EpisodeResult r = run_episode(sc, opt, seed, &typed, trace_opt);
  *trace = trace_json(typed);
  return r;
}

std::string episode_trace_json(const EpisodeTrace& trace) { return trace_json(trace).dump(); }

std::string episode_result_json_text(const EpisodeResult& result) { return episode_result_json(result).dump(); }

void write_episode_trace(const std::string& path, const EpisodeTrace& trace) {
  write_json_atomic(path, trace_json(trace));
}

}  // namespace chargenav
