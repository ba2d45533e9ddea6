#include "chargenav/sim/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <numbers>
#include <set>
#include <sstream>
#include <string>

#include "chargenav/core/error.hpp"
#include "chargenav/core/format.hpp"
#include "chargenav/grid/clearance.hpp"
#include "chargenav/grid/map_io.hpp"

namespace chargenav {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------
// Scenario basics

std::string_view to_string(CollisionPolicy p) noexcept { return p == CollisionPolicy::stop ? "stop" : "count"; }
std::string_view to_string(Actuation a) noexcept { return a == Actuation::ramp ? "ramp" : "immediate"; }

void EpisodeOptions::validate() const {
  auto bad = [](const std::string& f, const std::string& want, double v) {
    throw InvalidInput("episode." + f + ": expected " + want + ", got " + std::to_string(v));
  };
  if (!(std::isfinite(control_period_s) && control_period_s >= kMinControlPeriod && control_period_s <= 10.0))
    throw InvalidInput("episode.control_period_s: expected a period in [" + fmt_g(kMinControlPeriod) +
                       ", 10] s (the limit: " + fmt_g(kMinControlPeriod) + " s), got " + fmt_g(control_period_s));
  if (physics_substeps < 1 || physics_substeps > 1000) bad("physics_substeps", "1..1000", physics_substeps);
  if (!(std::isfinite(time_limit_s) && time_limit_s > 0.0)) bad("time_limit_s", "a positive time (s)", time_limit_s);
  if (limits.max_cycles < 1) bad("limits.max_cycles", ">= 1", static_cast<double>(limits.max_cycles));
  if (limits.max_physics_steps < 1)
    bad("limits.max_physics_steps", ">= 1", static_cast<double>(limits.max_physics_steps));
  // NB: the episode's length before it runs (double: no overflow whatever the values).
  const double cycles = max_cycle_count();
  if (cycles > static_cast<double>(limits.max_cycles))
    throw InvalidInput("episode.time_limit_s: " + fmt_g(time_limit_s) + " s / control_period_s " +
                       fmt_g(control_period_s) + " s = " + fmt_g(cycles) +
                       " control cycles is more than the limit of " + std::to_string(limits.max_cycles) +
                       " cycles (limits.max_cycles)");
  if (cycles * physics_substeps > static_cast<double>(limits.max_physics_steps))
    throw InvalidInput("episode.physics_substeps: " + fmt_g(cycles) + " cycles x " +
                       std::to_string(physics_substeps) + " physics_substeps = " + fmt_g(cycles * physics_substeps) +
                       " physics steps is more than the limit of " + std::to_string(limits.max_physics_steps) +
                       " steps (limits.max_physics_steps)");
  if (!(std::isfinite(goal_tolerance_m) && goal_tolerance_m > 0.0))
    bad("goal_tolerance_m", "a positive distance (m)", goal_tolerance_m);
  if (!(std::isfinite(stuck_time_s) && stuck_time_s > 0.0)) bad("stuck.time_s", "a positive time (s)", stuck_time_s);
  if (!(std::isfinite(stuck_min_progress_m) && stuck_min_progress_m >= 0.0))
    bad("stuck.min_progress_m", "a non-negative distance (m)", stuck_min_progress_m);
  if (!(std::isfinite(contact_tolerance_m) && contact_tolerance_m >= 0.0))
    bad("contact_tolerance_m", "a non-negative distance (m)", contact_tolerance_m);
  if (!(std::isfinite(goal_heading_tolerance_rad) && goal_heading_tolerance_rad > 0.0 &&
        goal_heading_tolerance_rad <= std::numbers::pi))
    bad("goal_heading_tolerance_rad", "an angle in (0, pi]", goal_heading_tolerance_rad);
  sensor.validate();
  try {
    dwa_map.validate();
  } catch (const InvalidInput& e) {
    throw InvalidInput(std::string("episode.") + e.what());
  }
  if (!(std::isfinite(world.clearance_cap_m) && world.clearance_cap_m > 0.0))
    bad("world.clearance_cap_m", "a positive distance (m)", world.clearance_cap_m);
}

double EpisodeOptions::max_cycle_count() const noexcept {
  return std::ceil(time_limit_s / control_period_s - 1e-9);
}

GridMap Scenario::truth() const {
  GridMap t = known;
  for (const Cell& c : unknown_cells) t.set_blocked(c, true);
  return t;
}

void Scenario::validate(bool check_start_footprint) const {
  if (known.empty()) throw InvalidInput("scenario: the map is empty");
  robot.validate();
  episode.validate();
  traditional.validate();
  improved.validate();
  for (const Cell& c : unknown_cells)
    if (!known.in_bounds(c))
      throw InvalidInput("scenario: unknown obstacle cell (" + std::to_string(c.x) + "," + std::to_string(c.y) +
                         ") is off the map");
  for (const MovingObstacleSpec& m : moving) m.validate();
  const GridMap t = truth();
  auto check_pose = [&](const Pose2& p, const char* what) {
    if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta)))
      throw InvalidInput(std::string("scenario: the ") + what + " pose is not finite");
    const Cell c = t.world_to_cell(p.position());
    if (!t.in_bounds(c)) throw InvalidInput(std::string("scenario: the ") + what + " lies off the map");
    if (t.blocked(c)) throw InvalidInput(std::string("scenario: the ") + what + " lies in an obstacle cell");
  };
  check_pose(start, "start");
  check_pose(goal, "goal");
  if (!check_start_footprint) return;
  const DistanceField f = DistanceField::compute(t);
  const ClearanceQuery q(t, f, episode.world.outside);
  const PlacedFootprint fp = place_footprint(robot.footprint, start);
  if (footprint_static_distance(q, t, fp, 1.0) <= episode.contact_tolerance_m)
    throw InvalidInput("scenario: the robot's footprint at the start touches an obstacle or the map edge");
}

// ---------------------------------------------------------------------------
// YAML reading with precise errors

namespace {

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}
  const std::string& file() const { return file_; }

  static int line_of(const YAML::Node& n) {
    if (!n.IsDefined()) return 0;
    const YAML::Mark m = n.Mark();
    return m.line >= 0 ? m.line + 1 : 0;
  }
  [[noreturn]] void fail(const YAML::Node& n, const std::string& field, const std::string& what) const {
    throw ParseError(file_, line_of(n), "field '" + field + "': " + what);
  }
  [[noreturn]] void fail_line(int line, const std::string& field, const std::string& what) const {
    throw ParseError(file_, line, "field '" + field + "': " + what);
  }

  /// `n` must be a map whose keys are all in `allowed`, each at most once.
  void keys(const YAML::Node& n, const std::string& path, std::initializer_list<const char*> allowed) const {
    if (!n.IsMap()) fail(n, path, "expected a mapping (key: value lines)");
    std::set<std::string> seen;
    for (auto it = n.begin(); it != n.end(); ++it) {
      const YAML::Node k = it->first;
      if (!k.IsScalar()) fail(k, path, "keys must be plain names");
      const std::string key = k.Scalar();
      const std::string full = path.empty() ? key : path + "." + key;
      bool ok = false;
      for (const char* a : allowed) ok = ok || key == a;
      if (!ok) {
        std::string list;
        for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        fail(k, full, "unknown field; expected one of: " + list);
      }
      if (!seen.insert(key).second) fail(k, full, "given twice");
    }
  }

  std::string scalar(const YAML::Node& n, const std::string& path, const char* what) const {
    if (!n.IsDefined() || n.IsNull()) fail(n, path, std::string("expected ") + what + ", got nothing");
    if (!n.IsScalar()) fail(n, path, std::string("expected ") + what + ", got a list or mapping");
    return n.Scalar();
  }
  double number(const YAML::Node& n, const std::string& path) const {
    const std::string s = scalar(n, path, "a number");
    double v = 0.0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, path, "expected a number, got '" + s + "'");
    }
    if (!std::isfinite(v)) fail(n, path, "expected a finite number, got '" + s + "'");
    return v;
  }
  double number_in(const YAML::Node& n, const std::string& path, double lo, double hi, const char* desc) const {
    const double v = number(n, path);
    if (!(v >= lo && v <= hi)) {
      std::ostringstream os;
      os << "expected " << desc << ", got " << v;
      fail(n, path, os.str());
    }
    return v;
  }
  double positive(const YAML::Node& n, const std::string& path) const {
    const double v = number(n, path);
    if (!(v > 0.0)) fail(n, path, "expected a positive number, got " + n.Scalar());
    return v;
  }
  double non_negative(const YAML::Node& n, const std::string& path) const {
    const double v = number(n, path);
    if (!(v >= 0.0)) fail(n, path, "expected a non-negative number, got " + n.Scalar());
    return v;
  }
  long long integer(const YAML::Node& n, const std::string& path, long long lo, long long hi) const {
    const std::string s = scalar(n, path, "an integer");
    long long v = 0;
    try {
      v = n.as<long long>();
    } catch (const YAML::Exception&) {
      fail(n, path, "expected an integer, got '" + s + "'");
    }
    if (v < lo || v > hi) fail(n, path, "expected an integer in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got " + s);
    return v;
  }
  bool boolean(const YAML::Node& n, const std::string& path) const {
    const std::string s = scalar(n, path, "true or false");
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(n, path, "expected true or false, got '" + s + "'");
    }
  }
  std::string string(const YAML::Node& n, const std::string& path) const { return scalar(n, path, "a string"); }
  std::string choice(const YAML::Node& n, const std::string& path, std::initializer_list<const char*> options) const {
    const std::string s = scalar(n, path, "a name");
    std::string list;
    for (const char* o : options) {
      if (s == o) return s;
      list += (list.empty() ? "" : ", ") + std::string(o);
    }
    fail(n, path, "expected one of " + list + ", got '" + s + "'");
  }
  /// A list of exactly `count` numbers.
  std::vector<double> numbers(const YAML::Node& n, const std::string& path, std::size_t count) const {
    if (!n.IsSequence() || n.size() != count)
      fail(n, path, "expected a list of " + std::to_string(count) + " numbers, e.g. [" +
                        std::string(count == 2 ? "1.0, 2.0" : "1.0, 2.0, 3.0, 4.0") + "]");
    std::vector<double> v;
    for (std::size_t i = 0; i < count; ++i) v.push_back(number(n[i], path + "[" + std::to_string(i) + "]"));
    return v;
  }
  Vec2 xy(const YAML::Node& n, const std::string& path) const {
    const auto v = numbers(n, path, 2);
    return {v[0], v[1]};
  }

 private:
  std::string file_;
};

std::string join(const std::string& a, const std::string& b) { return a.empty() ? b : a + "." + b; }

/// Wraps a library validation (InvalidInput) into a ParseError at `n`'s line.
template <class F>
void checked(const Reader& rd, const YAML::Node& n, const std::string& field, F&& f) {
  try {
    f();
  } catch (const InvalidInput& e) {
    rd.fail(n, field, e.what());
  }
}

// --- planner overrides -----------------------------------------------------

void read_global(const Reader& rd, const YAML::Node& n, const std::string& p, SearchOptions& o) {
  rd.keys(n, p, {"planner", "reading", "heuristic", "connectivity", "corner_rule", "heuristic_weight", "improved",
                 "guideline_weight"});
  // NB: choosing a planner or a reading starts from that planner's defaults
  // (default_options: physical units; paper_options: the paper's literal Eq. 3-8);
  // the other keys apply on top. The robot radius and cut-offs are kept.
  const bool paper = n["reading"] && rd.choice(n["reading"], join(p, "reading"), {"physical", "paper"}) == "paper";
  if (n["planner"] || n["reading"]) {
    const PlannerKind k = n["planner"] ? parse_planner_kind(rd.choice(n["planner"], join(p, "planner"),
                                                                     {"traditional", "improved", "dijkstra", "reference8"}))
                                       : o.planner;
    const SearchOptions keep = o;
    o = paper ? paper_options(k) : default_options(k);
    o.robot_radius_m = keep.robot_radius_m;
    o.endpoints = keep.endpoints;
    o.max_expansions = keep.max_expansions;
    o.timeout_s = keep.timeout_s;
  }
  if (n["heuristic"])
    o.heuristic = parse_heuristic(rd.choice(n["heuristic"], join(p, "heuristic"),
                                            {"manhattan", "octile", "euclidean", "chebyshev", "zero"}));
  if (n["connectivity"])
    o.connectivity = parse_connectivity(rd.choice(n["connectivity"], join(p, "connectivity"), {"4", "8", "four", "eight"}));
  if (n["corner_rule"])
    o.corner_rule = parse_corner_rule(rd.choice(n["corner_rule"], join(p, "corner_rule"), {"allow", "need_both", "need_one"}));
  if (n["heuristic_weight"]) o.heuristic_weight = rd.non_negative(n["heuristic_weight"], join(p, "heuristic_weight"));
  if (n["guideline_weight"]) o.reference8.guideline_weight = rd.non_negative(n["guideline_weight"], join(p, "guideline_weight"));
  if (const YAML::Node im = n["improved"]) {
    const std::string q = join(p, "improved");
    rd.keys(im, q, {"w_base1", "w_base2", "delta_w", "w1_min", "w1_max", "w2_min", "w2_max", "density_radius_m",
                    "ob_radius_m", "ob_placement", "progress", "ob_scale", "ob_scaling", "ob_outside_is_obstacle"});
    ImprovedOptions& i = o.improved;
    if (im["w_base1"]) i.w_base1 = rd.number(im["w_base1"], join(q, "w_base1"));
    if (im["w_base2"]) i.w_base2 = rd.number(im["w_base2"], join(q, "w_base2"));
    if (im["delta_w"]) i.delta_w = rd.number(im["delta_w"], join(q, "delta_w"));
    if (im["w1_min"]) i.w1_min = rd.number(im["w1_min"], join(q, "w1_min"));
    if (im["w1_max"]) i.w1_max = rd.number(im["w1_max"], join(q, "w1_max"));
    if (im["w2_min"]) i.w2_min = rd.number(im["w2_min"], join(q, "w2_min"));
    if (im["w2_max"]) i.w2_max = rd.number(im["w2_max"], join(q, "w2_max"));
    if (im["density_radius_m"]) i.density_radius_m = rd.positive(im["density_radius_m"], join(q, "density_radius_m"));
    if (im["ob_radius_m"]) i.ob.truncation_radius_m = rd.non_negative(im["ob_radius_m"], join(q, "ob_radius_m"));
    if (im["ob_placement"])
      i.ob_placement = parse_ob_placement(rd.choice(im["ob_placement"], join(q, "ob_placement"), {"heuristic", "cost"}));
    if (im["ob_scale"]) i.ob_scale = rd.non_negative(im["ob_scale"], join(q, "ob_scale"));
    if (im["ob_scaling"])
      i.ob.scaling = rd.choice(im["ob_scaling"], join(q, "ob_scaling"), {"per_cell", "area_fraction"}) == "per_cell"
                         ? ObScaling::per_cell
                         : ObScaling::area_fraction;
    if (im["ob_outside_is_obstacle"])
      i.ob.outside_is_obstacle = rd.boolean(im["ob_outside_is_obstacle"], join(q, "ob_outside_is_obstacle"));
    if (im["progress"])
      i.progress = parse_progress_reading(
          rd.choice(im["progress"], join(q, "progress"), {"remaining_ratio", "one_minus_remaining"}));
  }
  checked(rd, n, p, [&] { validate(o); });
}

void read_smoothing(const Reader& rd, const YAML::Node& n, const std::string& p, FusionOptions& f) {
  rd.keys(n, p, {"enabled", "min_turning_radius_m", "fillet_radius_m", "right_angle_tol_deg", "straight_tol_deg",
                 "sample_step_m", "collinear_nodes", "max_curvature_iterations", "max_repair_iterations"});
  SmoothOptions& s = f.smooth;
  if (n["enabled"]) f.smoothing = rd.boolean(n["enabled"], join(p, "enabled"));
  if (n["min_turning_radius_m"]) s.min_turning_radius_m = rd.positive(n["min_turning_radius_m"], join(p, "min_turning_radius_m"));
  if (n["fillet_radius_m"]) s.fillet_radius_m = rd.non_negative(n["fillet_radius_m"], join(p, "fillet_radius_m"));
  if (n["right_angle_tol_deg"]) s.right_angle_tol_deg = rd.number_in(n["right_angle_tol_deg"], join(p, "right_angle_tol_deg"), 0.0, 44.999, "an angle in [0, 45) deg");
  if (n["straight_tol_deg"]) s.straight_tol_deg = rd.number_in(n["straight_tol_deg"], join(p, "straight_tol_deg"), 0.0, 44.999, "an angle in [0, 45) deg");
  if (n["sample_step_m"]) s.sample_step_m = rd.positive(n["sample_step_m"], join(p, "sample_step_m"));
  if (n["collinear_nodes"]) {
    const std::string c =
        rd.choice(n["collinear_nodes"], join(p, "collinear_nodes"), {"keep", "merge", "simplify", "automatic"});
    s.collinear_nodes = c == "keep"       ? CollinearNodes::keep
                        : c == "merge"    ? CollinearNodes::merge
                        : c == "simplify" ? CollinearNodes::simplify
                                          : CollinearNodes::automatic;
  }
  if (n["max_curvature_iterations"])
    s.max_curvature_iterations = static_cast<int>(rd.integer(n["max_curvature_iterations"], join(p, "max_curvature_iterations"), 0, 100000));
  if (n["max_repair_iterations"])
    s.max_repair_iterations = static_cast<int>(rd.integer(n["max_repair_iterations"], join(p, "max_repair_iterations"), 0, 100000));
  checked(rd, n, p, [&] { validate_smooth_options(s); });
}

void read_dwa(const Reader& rd, const YAML::Node& n, const std::string& p, DwaOptions& d) {
  rd.keys(n, p, {"weights", "horizon_s", "dt_s", "samples", "clearance_cap_m", "safety_margin_m", "sweep_margin",
                 "dynamic_heading", "guidance", "align", "stand_still", "escape", "predict_moving", "normalisation", "heading_reference",
                 "velocity_measure", "stop_mode", "limits"});
  if (const YAML::Node w = n["weights"]) {
    const std::string q = join(p, "weights");
    rd.keys(w, q, {"alpha", "beta", "gamma", "delta", "epsilon"});
    if (w["alpha"]) d.weights.alpha = rd.non_negative(w["alpha"], join(q, "alpha"));
    if (w["beta"]) d.weights.beta = rd.non_negative(w["beta"], join(q, "beta"));
    if (w["gamma"]) d.weights.gamma = rd.non_negative(w["gamma"], join(q, "gamma"));
    if (w["delta"]) d.weights.delta = rd.non_negative(w["delta"], join(q, "delta"));
    if (w["epsilon"]) d.weights.epsilon = rd.non_negative(w["epsilon"], join(q, "epsilon"));
  }
  if (n["horizon_s"]) d.rollout.horizon_s = rd.positive(n["horizon_s"], join(p, "horizon_s"));
  if (n["dt_s"]) d.rollout.dt_s = rd.positive(n["dt_s"], join(p, "dt_s"));
  if (const YAML::Node s = n["samples"]) {
    const std::string q = join(p, "samples");
    rd.keys(s, q, {"vx", "vy", "wz"});
    if (s["vx"]) d.sampling.vx_samples = static_cast<int>(rd.integer(s["vx"], join(q, "vx"), 1, 1000));
    if (s["vy"]) d.sampling.vy_samples = static_cast<int>(rd.integer(s["vy"], join(q, "vy"), 1, 1000));
    if (s["wz"]) d.sampling.wz_samples = static_cast<int>(rd.integer(s["wz"], join(q, "wz"), 1, 1000));
  }
  if (n["clearance_cap_m"]) d.safety.clearance_cap_m = rd.positive(n["clearance_cap_m"], join(p, "clearance_cap_m"));
  if (n["safety_margin_m"]) d.safety.safety_margin_m = rd.non_negative(n["safety_margin_m"], join(p, "safety_margin_m"));
  if (n["sweep_margin"]) d.safety.sweep_margin = rd.boolean(n["sweep_margin"], join(p, "sweep_margin"));
  if (const YAML::Node h = n["dynamic_heading"]) {
    const std::string q = join(p, "dynamic_heading");
    rd.keys(h, q, {"enabled", "gain", "decay_m", "distance_to"});
    if (h["enabled"]) d.dynamic_heading.enabled = rd.boolean(h["enabled"], join(q, "enabled"));
    if (h["gain"]) d.dynamic_heading.gain = rd.non_negative(h["gain"], join(q, "gain"));
    if (h["decay_m"]) d.dynamic_heading.decay_m = rd.positive(h["decay_m"], join(q, "decay_m"));
    if (h["distance_to"])
      d.dynamic_heading.distance_to = rd.choice(h["distance_to"], join(q, "distance_to"), {"goal", "local_target"}) == "goal"
                                          ? HeadingDistanceTo::goal
                                          : HeadingDistanceTo::local_target;
  }
  if (const YAML::Node g = n["guidance"]) {
    const std::string q = join(p, "guidance");
    rd.keys(g, q, {"enabled", "progress_weight", "deviation_weight", "lookback_m", "lookahead_margin_m", "hint_window_m"});
    if (g["enabled"]) d.guidance.enabled = rd.boolean(g["enabled"], join(q, "enabled"));
    if (g["progress_weight"]) d.guidance.progress_weight = rd.non_negative(g["progress_weight"], join(q, "progress_weight"));
    if (g["deviation_weight"]) d.guidance.deviation_weight = rd.non_negative(g["deviation_weight"], join(q, "deviation_weight"));
    if (g["lookback_m"]) d.guidance.lookback_m = rd.non_negative(g["lookback_m"], join(q, "lookback_m"));
    if (g["lookahead_margin_m"]) d.guidance.lookahead_margin_m = rd.non_negative(g["lookahead_margin_m"], join(q, "lookahead_margin_m"));
    if (g["hint_window_m"]) d.guidance.hint_window_m = rd.positive(g["hint_window_m"], join(q, "hint_window_m"));
  }
  if (const YAML::Node a = n["align"]) {
    const std::string q = join(p, "align");
    rd.keys(a, q, {"enabled", "lookahead_m", "step_m", "cap_m"});
    if (a["enabled"]) d.align.enabled = rd.boolean(a["enabled"], join(q, "enabled"));
    if (a["lookahead_m"]) d.align.lookahead_m = rd.non_negative(a["lookahead_m"], join(q, "lookahead_m"));
    if (a["step_m"]) d.align.step_m = rd.positive(a["step_m"], join(q, "step_m"));
    if (a["cap_m"]) d.align.cap_m = rd.positive(a["cap_m"], join(q, "cap_m"));
  }
  if (const YAML::Node a = n["stand_still"]) {
    const std::string q = join(p, "stand_still");
    rd.keys(a, q, {"only_when_blocked", "min_progress_m"});
    if (a["only_when_blocked"]) d.stand_still.only_when_blocked = rd.boolean(a["only_when_blocked"], join(q, "only_when_blocked"));
    if (a["min_progress_m"]) d.stand_still.min_progress_m = rd.non_negative(a["min_progress_m"], join(q, "min_progress_m"));
  }
  if (const YAML::Node a = n["escape"]) {
    const std::string q = join(p, "escape");
    rd.keys(a, q, {"enabled", "steps", "targets"});
    if (a["enabled"]) d.escape.enabled = rd.boolean(a["enabled"], join(q, "enabled"));
    if (a["steps"]) d.escape.steps = static_cast<int>(rd.integer(a["steps"], join(q, "steps"), 1, 10000));
    if (const YAML::Node t = a["targets"]) {
      const std::string qt = join(q, "targets");
      rd.keys(t, qt, {"vx", "vy", "wz"});
      if (t["vx"]) d.escape.vx_targets = static_cast<int>(rd.integer(t["vx"], join(qt, "vx"), 1, 100));
      if (t["vy"]) d.escape.vy_targets = static_cast<int>(rd.integer(t["vy"], join(qt, "vy"), 1, 100));
      if (t["wz"]) d.escape.wz_targets = static_cast<int>(rd.integer(t["wz"], join(qt, "wz"), 1, 100));
    }
  }
  if (const YAML::Node a = n["limits"]) {
    const std::string q = join(p, "limits");
    rd.keys(a, q, {"max_samples", "max_rollout_poses"});
    constexpr long long kMax = std::numeric_limits<long long>::max();
    if (a["max_samples"]) d.limits.max_samples = rd.integer(a["max_samples"], join(q, "max_samples"), 1, kMax);
    if (a["max_rollout_poses"])
      d.limits.max_rollout_poses = rd.integer(a["max_rollout_poses"], join(q, "max_rollout_poses"), 1, kMax);
  }
  if (n["predict_moving"]) d.predict_moving_obstacles = rd.boolean(n["predict_moving"], join(p, "predict_moving"));
  if (n["normalisation"]) {
    const std::string s = rd.choice(n["normalisation"], join(p, "normalisation"), {"sum", "min_max", "none"});
    d.normalisation = s == "sum" ? Normalisation::sum : s == "min_max" ? Normalisation::min_max : Normalisation::none;
  }
  if (n["heading_reference"])
    d.heading_reference = rd.choice(n["heading_reference"], join(p, "heading_reference"),
                                    {"velocity_direction", "body_heading"}) == "velocity_direction"
                              ? HeadingReference::velocity_direction
                              : HeadingReference::body_heading;
  if (n["velocity_measure"])
    d.velocity_measure = rd.choice(n["velocity_measure"], join(p, "velocity_measure"),
                                   {"translational_speed", "forward_speed"}) == "translational_speed"
                             ? VelocityMeasure::translational_speed
                             : VelocityMeasure::forward_speed;
  if (n["stop_mode"])
    d.stop_mode = rd.choice(n["stop_mode"], join(p, "stop_mode"), {"proportional", "per_axis"}) == "proportional"
                      ? StopMode::proportional
                      : StopMode::per_axis;
  checked(rd, n, p, [&] { d.validate(); });
}

void read_fusion(const Reader& rd, const YAML::Node& n, const std::string& p, FusionOptions& f) {
  rd.keys(n, p, {"key_turn_deg", "key_spacing_m", "reach_radius_m", "inflation_radius_m", "inflation_margin_m",
                 "inflation_fallback", "carve_endpoints", "replan", "approach"});
  if (const YAML::Node a = n["approach"]) {
    const std::string q = join(p, "approach");
    rd.keys(a, q, {"enabled", "distance_m", "settle_share"});
    if (a["enabled"]) f.approach.enabled = rd.boolean(a["enabled"], join(q, "enabled"));
    if (a["distance_m"]) f.approach.distance_m = rd.non_negative(a["distance_m"], join(q, "distance_m"));
    if (a["settle_share"])
      f.approach.settle_share = rd.number_in(a["settle_share"], join(q, "settle_share"), 1e-9, 1.0, "a share in (0, 1]");
  }
  if (n["key_turn_deg"]) f.key_points.turn_deg = rd.number_in(n["key_turn_deg"], join(p, "key_turn_deg"), 1e-9, 180.0, "an angle in (0, 180] deg");
  if (n["key_spacing_m"]) f.key_points.spacing_m = rd.non_negative(n["key_spacing_m"], join(p, "key_spacing_m"));
  if (n["reach_radius_m"]) f.reach_radius_m = rd.non_negative(n["reach_radius_m"], join(p, "reach_radius_m"));
  if (n["inflation_radius_m"]) f.inflation.radius_m = rd.non_negative(n["inflation_radius_m"], join(p, "inflation_radius_m"));
  if (n["inflation_margin_m"]) f.inflation.margin_m = rd.non_negative(n["inflation_margin_m"], join(p, "inflation_margin_m"));
  if (n["inflation_fallback"]) f.inflation.fallback = rd.boolean(n["inflation_fallback"], join(p, "inflation_fallback"));
  if (n["carve_endpoints"]) f.inflation.carve_endpoints = rd.boolean(n["carve_endpoints"], join(p, "carve_endpoints"));
  if (const YAML::Node r = n["replan"]) {
    const std::string q = join(p, "replan");
    rd.keys(r, q, {"on_blocked", "no_admissible_cycles", "no_progress_s", "progress_min_m", "min_interval_s"});
    if (r["on_blocked"]) f.replan.on_blocked = rd.boolean(r["on_blocked"], join(q, "on_blocked"));
    if (r["no_admissible_cycles"])
      f.replan.no_admissible_cycles = static_cast<int>(rd.integer(r["no_admissible_cycles"], join(q, "no_admissible_cycles"), 0, 1000000));
    if (r["no_progress_s"]) f.replan.no_progress_s = rd.non_negative(r["no_progress_s"], join(q, "no_progress_s"));
    if (r["progress_min_m"]) f.replan.progress_min_m = rd.non_negative(r["progress_min_m"], join(q, "progress_min_m"));
    if (r["min_interval_s"]) f.replan.min_interval_s = rd.non_negative(r["min_interval_s"], join(q, "min_interval_s"));
  }
}

void read_override(const Reader& rd, const YAML::Node& n, const std::string& p, FusionOptions& f) {
  rd.keys(n, p, {"global", "smoothing", "dwa", "fusion"});
  if (n["global"]) read_global(rd, n["global"], join(p, "global"), f.search);
  if (n["smoothing"]) read_smoothing(rd, n["smoothing"], join(p, "smoothing"), f);
  if (n["dwa"]) read_dwa(rd, n["dwa"], join(p, "dwa"), f.dwa);
  if (n["fusion"]) read_fusion(rd, n["fusion"], join(p, "fusion"), f);
  checked(rd, n, p, [&] { f.validate(); });
}

// --- robot -----------------------------------------------------------------

RobotModel read_robot(const Reader& rd, const YAML::Node& n) {
  const std::string p = "robot";
  if (!n) throw ParseError(rd.file(), 0, "field 'robot': required (kind, footprint, limits)");
  rd.keys(n, p, {"kind", "footprint", "velocity", "accel", "wheel_speed_max", "mecanum", "diff"});
  if (!n["kind"]) rd.fail(n, "robot.kind", "required: mecanum or differential");
  const std::string kind = rd.choice(n["kind"], "robot.kind", {"mecanum", "differential"});
  RobotModel r = kind == "mecanum" ? default_mecanum_robot() : default_diff_drive_robot();
  if (const YAML::Node f = n["footprint"]) {
    const std::string q = "robot.footprint";
    rd.keys(f, q, {"shape", "radius_m", "length_m", "width_m", "covering_circles"});
    if (!f["shape"]) rd.fail(f, q + ".shape", "required: circle or rectangle");
    const std::string shape = rd.choice(f["shape"], q + ".shape", {"circle", "rectangle"});
    r.footprint.shape = shape == "circle" ? FootprintShape::circle : FootprintShape::rectangle;
    if (shape == "circle") {
      if (!f["radius_m"]) rd.fail(f, q + ".radius_m", "required for a circle footprint");
      if (f["length_m"] || f["width_m"]) rd.fail(f, q, "a circle footprint takes radius_m only");
      r.footprint.radius_m = rd.positive(f["radius_m"], q + ".radius_m");
    } else {
      if (!f["length_m"] || !f["width_m"]) rd.fail(f, q, "a rectangle footprint needs length_m and width_m");
      if (f["radius_m"]) rd.fail(f["radius_m"], q + ".radius_m", "a rectangle footprint takes length_m and width_m");
      r.footprint.length_m = rd.positive(f["length_m"], q + ".length_m");
      r.footprint.width_m = rd.positive(f["width_m"], q + ".width_m");
      if (f["covering_circles"])
        r.footprint.covering_circles = static_cast<int>(rd.integer(f["covering_circles"], q + ".covering_circles", 0, 64));
    }
  }
  if (const YAML::Node v = n["velocity"]) {
    const std::string q = "robot.velocity";
    rd.keys(v, q, {"vx_min", "vx_max", "vy_max", "wz_max"});
    if (v["vx_min"]) r.velocity.vx_min = rd.number(v["vx_min"], q + ".vx_min");
    if (v["vx_max"]) r.velocity.vx_max = rd.number(v["vx_max"], q + ".vx_max");
    if (v["vy_max"]) r.velocity.vy_max = rd.non_negative(v["vy_max"], q + ".vy_max");
    if (v["wz_max"]) r.velocity.wz_max = rd.positive(v["wz_max"], q + ".wz_max");
  }
  if (const YAML::Node a = n["accel"]) {
    const std::string q = "robot.accel";
    rd.keys(a, q, {"ax", "ay", "awz"});
    if (a["ax"]) r.accel.ax = rd.positive(a["ax"], q + ".ax");
    if (a["ay"]) r.accel.ay = rd.positive(a["ay"], q + ".ay");
    if (a["awz"]) r.accel.awz = rd.positive(a["awz"], q + ".awz");
  }
  if (const YAML::Node w = n["wheel_speed_max"]) {
    const std::string s = rd.scalar(w, "robot.wheel_speed_max", "a number or inf");
    r.wheel_speed_max = (s == "inf" || s == ".inf") ? std::numeric_limits<double>::infinity()
                                                    : rd.positive(w, "robot.wheel_speed_max");
  }
  if (const YAML::Node m = n["mecanum"]) {
    const std::string q = "robot.mecanum";
    if (kind != "mecanum") rd.fail(m, q, "only for kind: mecanum");
    rd.keys(m, q, {"wheel_radius_m", "half_length_m", "half_width_m"});
    if (m["wheel_radius_m"]) r.mecanum.wheel_radius_m = rd.positive(m["wheel_radius_m"], q + ".wheel_radius_m");
    if (m["half_length_m"]) r.mecanum.half_length_m = rd.positive(m["half_length_m"], q + ".half_length_m");
    if (m["half_width_m"]) r.mecanum.half_width_m = rd.positive(m["half_width_m"], q + ".half_width_m");
  }
  if (const YAML::Node d = n["diff"]) {
    const std::string q = "robot.diff";
    if (kind != "differential") rd.fail(d, q, "only for kind: differential");
    rd.keys(d, q, {"wheel_radius_m", "half_track_m"});
    if (d["wheel_radius_m"]) r.diff.wheel_radius_m = rd.positive(d["wheel_radius_m"], q + ".wheel_radius_m");
    if (d["half_track_m"]) r.diff.half_track_m = rd.positive(d["half_track_m"], q + ".half_track_m");
  }
  checked(rd, n, p, [&] { r.validate(); });
  return r;
}

// --- paths -----------------------------------------------------------------

std::string shared_data_dir(const ScenarioLoadOptions& opt, const std::string& base_dir) {
  if (!opt.shared_data_dir.empty()) return opt.shared_data_dir;
  if (const char* e = std::getenv("CHARGENAV_SHARED_DATA"); e != nullptr && *e != '\0') return e;
  std::error_code ec;
  fs::path d = fs::absolute(base_dir.empty() ? fs::path(".") : fs::path(base_dir), ec);
  for (; !d.empty(); d = d.parent_path()) {
    if (fs::is_directory(d / "shared" / "data", ec)) return (d / "shared" / "data").string();
    if (d == d.parent_path()) break;
  }
  return {};
}

std::string resolve_path(const Reader& rd, const YAML::Node& n, const std::string& field, const std::string& base_dir,
                         const ScenarioLoadOptions& opt) {
  std::string s = rd.string(n, field);
  const std::string var = "${CHARGENAV_SHARED_DATA}";
  if (const auto pos = s.find(var); pos != std::string::npos) {
    const std::string dir = shared_data_dir(opt, base_dir);
    if (dir.empty())
      rd.fail(n, field, "cannot resolve ${CHARGENAV_SHARED_DATA}: set the environment variable CHARGENAV_SHARED_DATA "
                        "(the folder holding barn/ and movingai/)");
    s.replace(pos, var.size(), dir);
  }
  fs::path p(s);
  if (p.is_relative() && !base_dir.empty()) p = fs::path(base_dir) / p;
  return p.lexically_normal().string();
}

/// Pads `g` with free cells; the origin moves so world coordinates are unchanged.
GridMap pad_map(const GridMap& g, int l, int r, int b, int t) {
  const double res = g.resolution();
  GridMap out(g.width() + l + r, g.height() + b + t, res, Vec2{g.origin().x - l * res, g.origin().y - b * res});
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x)
      if (g.blocked(Cell{x, y})) out.set_blocked(Cell{x + l, y + b}, true);
  return out;
}

}  // namespace

// ---------------------------------------------------------------------------

namespace {
/// Byte offset of the first byte that is not part of valid UTF-8 (RFC 3629: no
/// overlong forms, surrogates or code points above U+10FFFF), or npos.
std::size_t first_invalid_utf8(const std::string& s) {
  const auto* p = reinterpret_cast<const unsigned char*>(s.data());
  const std::size_t n = s.size();
  std::size_t i = 0;
  while (i < n) {
    const unsigned c = p[i];
    std::size_t len = 0;
    unsigned lo = 0x80, hi = 0xBF;  // allowed range of the second byte
    if (c < 0x80) len = 1;
    else if (c >= 0xC2 && c <= 0xDF) len = 2;
    else if (c >= 0xE0 && c <= 0xEF) { len = 3; if (c == 0xE0) lo = 0xA0; if (c == 0xED) hi = 0x9F; }
    else if (c >= 0xF0 && c <= 0xF4) { len = 4; if (c == 0xF0) lo = 0x90; if (c == 0xF4) hi = 0x8F; }
    else return i;
    if (len > n - i) return i;
    for (std::size_t k = 1; k < len; ++k) {
      const unsigned b = p[i + k];
      if (k == 1 ? (b < lo || b > hi) : (b < 0x80 || b > 0xBF)) return i;
    }
    i += len;
  }
  return std::string::npos;
}
}  // namespace

Scenario parse_scenario(const std::string& yaml_text, const std::string& name, const std::string& base_dir,
                        const ScenarioLoadOptions& opt) {
  const Reader rd(name);
  // NB: YAML text is Unicode; invalid UTF-8 in a name would otherwise reach the
  // JSON of traces and --json output, whose writer refuses it (found by fuzz_scenario).
  if (const std::size_t bad = first_invalid_utf8(yaml_text); bad != std::string::npos) {
    const int line = 1 + static_cast<int>(std::count(yaml_text.begin(), yaml_text.begin() + static_cast<std::ptrdiff_t>(bad), '\n'));
    char byte[8];
    std::snprintf(byte, sizeof byte, "0x%02X", static_cast<unsigned char>(yaml_text[bad]));
    throw ParseError(name, line, std::string("invalid UTF-8 (byte ") + byte + "): scenario files must be UTF-8 text");
  }
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw ParseError(name, e.mark.line >= 0 ? e.mark.line + 1 : 0, "YAML syntax error: " + e.msg);
  }
  if (!root || root.IsNull()) throw ParseError(name, 0, "empty scenario file");
  rd.keys(root, "", {"name", "description", "map", "map_options", "barn_path", "start", "goal", "robot", "preset",
                     "overrides", "sensor", "control_period_s", "physics_substeps", "time_limit_s", "goal_tolerance_m",
                     "on_collision", "stuck", "seed", "unknown_obstacles", "moving_obstacles",
                     "dwa_map_resolution_m", "dwa_map_native_below_m", "dwa_map_max_cells", "actuation",
                     "goal_heading_tolerance_deg", "limits"});
  Scenario sc;
  sc.source = name;
  sc.name = root["name"] ? rd.string(root["name"], "name") : fs::path(name).stem().string();
  if (root["description"]) sc.description = rd.string(root["description"], "description");

  // 1. The map (as loaded), then padding.
  if (!root["map"]) throw ParseError(name, 0, "field 'map': required (the map file, relative to the scenario)");
  MapLoadOptions mlo;
  int pad[4] = {0, 0, 0, 0};
  if (const YAML::Node mo = root["map_options"]) {
    rd.keys(mo, "map_options", {"npy_resolution_m", "unknown", "pad_cells"});
    if (mo["npy_resolution_m"]) mlo.npy_resolution_m = rd.positive(mo["npy_resolution_m"], "map_options.npy_resolution_m");
    if (mo["unknown"])
      mlo.unknown = rd.choice(mo["unknown"], "map_options.unknown", {"blocked", "free"}) == "free" ? UnknownCells::free
                                                                                                   : UnknownCells::blocked;
    if (const YAML::Node pc = mo["pad_cells"]) {
      if (!pc.IsSequence() || pc.size() != 4)
        rd.fail(pc, "map_options.pad_cells", "expected [left, right, bottom, top] (free cells added on each side)");
      for (std::size_t i = 0; i < 4; ++i)
        pad[i] = static_cast<int>(rd.integer(pc[i], "map_options.pad_cells[" + std::to_string(i) + "]", 0, 10000));
    }
  }
  sc.map_source = resolve_path(rd, root["map"], "map", base_dir, opt);
  LoadedMap lm;
  try {
    lm = load_map(sc.map_source, mlo);
  } catch (const ParseError& e) {
    rd.fail(root["map"], "map", std::string("cannot load the map: ") + e.what());
  } catch (const InvalidInput& e) {
    rd.fail(root["map"], "map", std::string("cannot load the map: ") + e.what());
  }
  const GridMap loaded = lm.grid;
  sc.known = pad_map(loaded, pad[0], pad[1], pad[2], pad[3]);
  // Cells in the scenario file refer to the map as loaded (before padding).
  auto cell_to_padded = [&](Cell c) { return Cell{c.x + pad[0], c.y + pad[2]}; };
  auto loaded_cell_ok = [&](Cell c) { return loaded.in_bounds(c); };

  // 2. Start and goal.
  std::optional<Cell> barn_start, barn_goal;
  if (const YAML::Node bp = root["barn_path"]) {
    const std::string file = resolve_path(rd, bp, "barn_path", base_dir, opt);
    std::vector<Cell> cells;
    try {
      cells = load_barn_path(file, loaded.height());
    } catch (const std::exception& e) {
      rd.fail(bp, "barn_path", std::string("cannot load the BARN path: ") + e.what());
    }
    if (cells.empty()) rd.fail(bp, "barn_path", "the path file holds no cell");
    for (const Cell& c : {cells.front(), cells.back()})
      if (!loaded_cell_ok(c)) rd.fail(bp, "barn_path", "the path's end cells lie off the map");
    barn_start = cells.front();
    barn_goal = cells.back();
  }
  auto read_pose = [&](const char* field, const std::optional<Cell>& from_barn, const std::optional<Cell>& from_map) {
    Pose2 p;
    const YAML::Node n = root[field];
    std::optional<Cell> cell;
    bool have_xy = false;
    if (n) {
      rd.keys(n, field, {"x", "y", "cell", "theta_deg"});
      if (n["cell"] && (n["x"] || n["y"])) rd.fail(n, field, "give either x and y (metres) or cell, not both");
      if (n["x"] || n["y"]) {
        if (!n["x"] || !n["y"]) rd.fail(n, field, "needs both x and y (metres)");
        p.x = rd.number(n["x"], std::string(field) + ".x");
        p.y = rd.number(n["y"], std::string(field) + ".y");
        have_xy = true;
      } else if (const YAML::Node c = n["cell"]) {
        if (!c.IsSequence() || c.size() != 2) rd.fail(c, std::string(field) + ".cell", "expected [column, row] (row 0 = bottom)");
        const Cell cc{static_cast<int>(rd.integer(c[0], std::string(field) + ".cell[0]", -1000000000, 1000000000)),
                      static_cast<int>(rd.integer(c[1], std::string(field) + ".cell[1]", -1000000000, 1000000000))};
        if (!loaded_cell_ok(cc)) rd.fail(c, std::string(field) + ".cell", "lies off the map");
        cell = cc;
      }
      if (n["theta_deg"]) {
        p.theta = wrap_angle(rd.number(n["theta_deg"], std::string(field) + ".theta_deg") * std::numbers::pi / 180.0);
        if (std::string(field) == "goal") sc.goal_heading = true;
      }
    }
    if (!have_xy && !cell) cell = from_barn ? from_barn : from_map;
    if (!have_xy) {
      if (!cell)
        throw ParseError(name, n ? Reader::line_of(n) : 0,
                         std::string("field '") + field + "': required (x/y or cell), and neither barn_path nor the map gives one");
      const Vec2 c = sc.known.cell_center(cell_to_padded(*cell));
      p.x = c.x;
      p.y = c.y;
    }
    return p;
  };
  sc.start = read_pose("start", barn_start, lm.start);
  sc.goal = read_pose("goal", barn_goal, lm.goal);

  // 3. Robot and episode settings.
  sc.robot = read_robot(rd, root["robot"]);
  EpisodeOptions& eo = sc.episode;
  if (root["control_period_s"])
    eo.control_period_s = rd.number_in(root["control_period_s"], "control_period_s", EpisodeOptions::kMinControlPeriod,
                                       10.0, "a period in [0.0001, 10] s (the limit: 0.0001 s)");
  if (root["physics_substeps"]) eo.physics_substeps = static_cast<int>(rd.integer(root["physics_substeps"], "physics_substeps", 1, 1000));
  if (root["time_limit_s"]) eo.time_limit_s = rd.positive(root["time_limit_s"], "time_limit_s");
  if (root["goal_tolerance_m"]) eo.goal_tolerance_m = rd.positive(root["goal_tolerance_m"], "goal_tolerance_m");
  if (root["goal_heading_tolerance_deg"])
    eo.goal_heading_tolerance_rad = rd.number_in(root["goal_heading_tolerance_deg"], "goal_heading_tolerance_deg",
                                                 1e-9, 180.0, "an angle in (0, 180] deg") *
                                    std::numbers::pi / 180.0;
  if (root["on_collision"])
    eo.on_collision = rd.choice(root["on_collision"], "on_collision", {"stop", "count"}) == "stop" ? CollisionPolicy::stop
                                                                                                 : CollisionPolicy::count;
  if (root["actuation"])
    eo.actuation = rd.choice(root["actuation"], "actuation", {"ramp", "immediate"}) == "ramp" ? Actuation::ramp
                                                                                         : Actuation::immediate;
  if (root["dwa_map_resolution_m"])
    eo.dwa_map.resolution_m = rd.non_negative(root["dwa_map_resolution_m"], "dwa_map_resolution_m");
  if (root["dwa_map_native_below_m"])
    eo.dwa_map.native_below_m = rd.non_negative(root["dwa_map_native_below_m"], "dwa_map_native_below_m");
  if (root["dwa_map_max_cells"])
    eo.dwa_map.max_cells = static_cast<std::size_t>(rd.integer(root["dwa_map_max_cells"], "dwa_map_max_cells", 1, 1LL << 30));
  if (const YAML::Node st = root["stuck"]) {
    rd.keys(st, "stuck", {"time_s", "min_progress_m"});
    if (st["time_s"]) eo.stuck_time_s = rd.positive(st["time_s"], "stuck.time_s");
    if (st["min_progress_m"]) eo.stuck_min_progress_m = rd.non_negative(st["min_progress_m"], "stuck.min_progress_m");
  }
  if (const YAML::Node se = root["sensor"]) {
    rd.keys(se, "sensor", {"range_m"});
    if (se["range_m"]) eo.sensor.range_m = rd.positive(se["range_m"], "sensor.range_m");
  }
  if (const YAML::Node li = root["limits"]) {
    rd.keys(li, "limits", {"max_cycles", "max_physics_steps"});
    constexpr long long kMax = std::numeric_limits<long long>::max();
    if (li["max_cycles"]) eo.limits.max_cycles = rd.integer(li["max_cycles"], "limits.max_cycles", 1, kMax);
    if (li["max_physics_steps"])
      eo.limits.max_physics_steps = rd.integer(li["max_physics_steps"], "limits.max_physics_steps", 1, kMax);
  }
  // NB: the episode's length (cycles, physics steps) is checked here, before anything
  // is planned or allocated for it, at the line of the field that is out of bounds.
  try {
    eo.validate();
  } catch (const InvalidInput& e) {
    const std::string m = e.what();
    const std::size_t colon = m.find(": ");
    if (m.rfind("episode.", 0) != 0 || colon == std::string::npos) throw ParseError(name, 0, m);
    const std::string field = m.substr(8, colon - 8);
    const YAML::Node at = root[field.substr(0, field.find('.'))];
    throw ParseError(name, Reader::line_of(at), "field '" + field + "': " + m.substr(colon + 2));
  }
  if (root["seed"]) sc.seed = static_cast<std::uint64_t>(rd.integer(root["seed"], "seed", 0, std::numeric_limits<long long>::max()));

  // 4. Presets and overrides (common first, then the preset's own).
  if (root["preset"]) sc.preset = parse_preset(rd.choice(root["preset"], "preset", {"traditional", "improved"}));
  sc.traditional = fusion_preset(Preset::traditional, eo.control_period_s);
  sc.improved = fusion_preset(Preset::improved, eo.control_period_s);
  if (const YAML::Node ov = root["overrides"]) {
    rd.keys(ov, "overrides", {"common", "traditional", "improved"});
    if (ov["common"]) {
      read_override(rd, ov["common"], "overrides.common", sc.traditional);
      read_override(rd, ov["common"], "overrides.common", sc.improved);
    }
    if (ov["traditional"]) read_override(rd, ov["traditional"], "overrides.traditional", sc.traditional);
    if (ov["improved"]) read_override(rd, ov["improved"], "overrides.improved", sc.improved);
  }
  sc.traditional.dwa.control_period_s = eo.control_period_s;
  sc.improved.dwa.control_period_s = eo.control_period_s;

  // 5. Unknown obstacles.
  if (const YAML::Node uo = root["unknown_obstacles"]) {
    if (!uo.IsSequence()) rd.fail(uo, "unknown_obstacles", "expected a list of {cells: [c0, r0, c1, r1]} or {box: [x0, y0, x1, y1]}");
    std::set<std::pair<int, int>> added;
    for (std::size_t i = 0; i < uo.size(); ++i) {
      const YAML::Node e = uo[i];
      const std::string q = "unknown_obstacles[" + std::to_string(i) + "]";
      rd.keys(e, q, {"cells", "box", "name"});
      if (static_cast<bool>(e["cells"]) == static_cast<bool>(e["box"])) rd.fail(e, q, "give exactly one of cells or box");
      std::vector<Cell> cells;
      if (e["cells"]) {
        const auto v = rd.numbers(e["cells"], q + ".cells", 4);
        for (double d : v)
          if (d != std::floor(d)) rd.fail(e["cells"], q + ".cells", "cell indices must be integers");
        const Cell a{static_cast<int>(std::min(v[0], v[2])), static_cast<int>(std::min(v[1], v[3]))};
        const Cell b{static_cast<int>(std::max(v[0], v[2])), static_cast<int>(std::max(v[1], v[3]))};
        if (!loaded_cell_ok(a) || !loaded_cell_ok(b)) rd.fail(e["cells"], q + ".cells", "the rectangle leaves the map");
        for (int y = a.y; y <= b.y; ++y)
          for (int x = a.x; x <= b.x; ++x) cells.push_back(cell_to_padded(Cell{x, y}));
      } else {
        const auto v = rd.numbers(e["box"], q + ".box", 4);
        const Vec2 lo{std::min(v[0], v[2]), std::min(v[1], v[3])}, hi{std::max(v[0], v[2]), std::max(v[1], v[3])};
        if (!(hi.x > lo.x && hi.y > lo.y)) rd.fail(e["box"], q + ".box", "the box has no area");
        const GridMap& g = sc.known;
        const double res = g.resolution();
        bool any = false;
        for (int y = 0; y < g.height(); ++y)
          for (int x = 0; x < g.width(); ++x) {
            const Vec2 clo{g.origin().x + x * res, g.origin().y + y * res};
            if (clo.x < hi.x - 1e-9 && clo.x + res > lo.x + 1e-9 && clo.y < hi.y - 1e-9 && clo.y + res > lo.y + 1e-9) {
              cells.push_back(Cell{x, y});
              any = true;
            }
          }
        if (!any) rd.fail(e["box"], q + ".box", "covers no cell of the map");
      }
      for (const Cell& c : cells) {
        if (sc.known.blocked(c)) continue;  // already a known obstacle
        if (added.insert({c.x, c.y}).second) sc.unknown_cells.push_back(c);
      }
    }
  }

  // 6. Moving obstacles.
  if (const YAML::Node mv = root["moving_obstacles"]) {
    if (!mv.IsSequence()) rd.fail(mv, "moving_obstacles", "expected a list of obstacles");
    for (std::size_t i = 0; i < mv.size(); ++i) {
      const YAML::Node e = mv[i];
      const std::string q = "moving_obstacles[" + std::to_string(i) + "]";
      rd.keys(e, q, {"name", "shape", "size", "motion", "speed", "position", "heading_deg", "waypoints", "phase", "train"});
      MovingObstacleSpec s;
      if (e["name"]) s.name = rd.string(e["name"], q + ".name");
      if (!e["shape"]) rd.fail(e, q + ".shape", "required: circle or square");
      s.shape = rd.choice(e["shape"], q + ".shape", {"circle", "square"}) == "circle" ? ObstacleShape::circle : ObstacleShape::square;
      if (!e["size"]) rd.fail(e, q + ".size", "required: radius (circle) or half side (square), m");
      s.size = rd.positive(e["size"], q + ".size");
      if (!e["motion"]) rd.fail(e, q + ".motion", "required: bounce, ping_pong or loop");
      s.motion = parse_motion_kind(rd.choice(e["motion"], q + ".motion", {"bounce", "ping_pong", "loop"}));
      if (!e["speed"]) rd.fail(e, q + ".speed", "required: m/s, or [min, max] drawn per seed");
      if (e["speed"].IsSequence()) {
        const auto v = rd.numbers(e["speed"], q + ".speed", 2);
        if (!(v[0] >= 0.0 && v[1] >= v[0])) rd.fail(e["speed"], q + ".speed", "expected [min, max] with 0 <= min <= max");
        s.speed_min = v[0];
        s.speed_max = v[1];
      } else {
        s.speed_min = s.speed_max = rd.non_negative(e["speed"], q + ".speed");
      }
      if (s.motion == MotionKind::bounce) {
        if (!e["position"]) rd.fail(e, q + ".position", "required for motion: bounce");
        if (e["waypoints"] || e["phase"] || e["train"]) rd.fail(e, q, "waypoints, phase and train are for ping_pong/loop motions");
        s.position = rd.xy(e["position"], q + ".position");
        if (const YAML::Node hd = e["heading_deg"]) {
          if (hd.IsScalar() && hd.Scalar() == "random") s.heading_rad.reset();
          else s.heading_rad = rd.number(hd, q + ".heading_deg") * std::numbers::pi / 180.0;
        }
      } else {
        if (e["position"] || e["heading_deg"]) rd.fail(e, q, "position and heading_deg are for motion: bounce");
        const YAML::Node w = e["waypoints"];
        if (!w) rd.fail(e, q + ".waypoints", "required for ping_pong/loop: [[x, y], ...]");
        if (!w.IsSequence() || w.size() < 2) rd.fail(w, q + ".waypoints", "expected at least 2 points [[x, y], ...]");
        for (std::size_t k = 0; k < w.size(); ++k) s.waypoints.push_back(rd.xy(w[k], q + ".waypoints[" + std::to_string(k) + "]"));
        if (const YAML::Node ph = e["phase"]) {
          if (ph.IsScalar() && ph.Scalar() == "random") s.phase.reset();
          else s.phase = rd.number_in(ph, q + ".phase", 0.0, std::nextafter(1.0, 0.0), "a share in [0, 1) or random");
        } else {
          s.phase = 0.0;
        }
        if (const YAML::Node tr = e["train"]) {
          rd.keys(tr, q + ".train", {"count", "spacing_m"});
          if (tr["count"]) s.train_count = static_cast<int>(rd.integer(tr["count"], q + ".train.count", 1, 100));
          if (tr["spacing_m"]) s.train_spacing_m = rd.non_negative(tr["spacing_m"], q + ".train.spacing_m");
        }
      }
      checked(rd, e, q, [&] { s.validate(); });
      // A bounce obstacle must start clear of the true static obstacles.
      if (s.motion == MotionKind::bounce) checked(rd, e, q, [&] { const World w(sc.truth(), {s}, sc.seed, eo.world); });
      sc.moving.push_back(std::move(s));
    }
  }

  // 7. The whole scenario (start and goal free, footprint clear, ...).
  try {
    sc.validate();
  } catch (const InvalidInput& e) {
    throw ParseError(name, 0, e.what());
  }
  return sc;
}

Scenario load_scenario(const std::string& path, const ScenarioLoadOptions& opt) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParseError(path, 0, "cannot open the scenario file");
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string base = fs::path(path).parent_path().string();
  return parse_scenario(ss.str(), path, base, opt);
}

}  // namespace chargenav
