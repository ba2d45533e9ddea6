#include "chargenav/fusion/fusion.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <string>

#include "chargenav/core/error.hpp"
#include "chargenav/pipeline/plan_pipeline.hpp"
#include "chargenav/robot/footprint.hpp"

namespace chargenav {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

std::string_view to_string(Preset p) noexcept {
  return p == Preset::traditional ? "traditional" : "improved";
}

Preset parse_preset(std::string_view s) {
  if (s == "traditional") return Preset::traditional;
  if (s == "improved") return Preset::improved;
  throw InvalidInput("preset: expected traditional or improved, got '" + std::string(s) + "'");
}

FusionOptions fusion_preset(Preset p, double control_period_s) {
  FusionOptions o;
  o.preset = p;
  if (p == Preset::traditional) {
    o.search = default_options(PlannerKind::traditional);
    o.smoothing = false;
    o.dwa = traditional_dwa();
  } else {
    o.search = default_options(PlannerKind::improved);
    o.smoothing = true;
    o.dwa = improved_dwa();
  }
  o.dwa.control_period_s = control_period_s;
  return o;
}

std::vector<KeyPoint> extract_key_points(std::span<const Vec2> path, const KeyPointOptions& opt) {
  opt.validate();
  std::vector<KeyPoint> out;
  if (path.empty()) return out;
  // De-duplicated vertex indices (a zero-length step has no direction).
  std::vector<std::size_t> idx{0};
  for (std::size_t i = 1; i < path.size(); ++i)
    if (distance(path[i], path[idx.back()]) > 1e-12) idx.push_back(i);
  if (idx.back() != path.size() - 1) idx.back() = path.size() - 1;  // keep the exact goal
  const double turn = opt.turn_deg * std::numbers::pi / 180.0;
  auto dir = [&](std::size_t k) {
    const Vec2 d = path[idx[k + 1]] - path[idx[k]];
    return d / norm(d);
  };
  double s = 0.0, last_s = 0.0;
  if (idx.size() >= 2) {
    Vec2 last_dir = dir(0);
    for (std::size_t k = 1; k + 1 < idx.size(); ++k) {
      s += distance(path[idx[k - 1]], path[idx[k]]);
      const Vec2 d = dir(k);
      const double ang = std::atan2(std::abs(cross(last_dir, d)), dot(last_dir, d));
      const bool by_turn = ang > turn;
      const bool by_spacing = opt.spacing_m > 0.0 && s - last_s >= opt.spacing_m;
      if (by_turn || by_spacing) {
        out.push_back(KeyPoint{path[idx[k]], s, idx[k]});
        last_dir = d;
        last_s = s;
      }
    }
    s += distance(path[idx[idx.size() - 2]], path[idx.back()]);
  }
  out.push_back(KeyPoint{path[idx.back()], s, idx.back()});
  return out;
}

double inflation_radius(const RobotModel& robot, const InflationOptions& opt) {
  opt.validate();
  if (opt.radius_m >= 0.0) return opt.radius_m;
  // NB: one row's slice discs (they bound the half width), however many rows the DWA's cover has.
  Footprint one_row = robot.footprint;
  one_row.covering_rows = 1;
  double r = 0.0;
  for (const Circle& c : covering_circles(one_row)) r = std::max(r, c.radius);
  return r + opt.margin_m;
}

GridMap inflate_map(const GridMap& known, const DistanceField& field, double radius_m, std::span<const Vec2> keep,
                    double carve_radius_m) {
  if (!(std::isfinite(radius_m) && radius_m >= 0.0)) throw InvalidInput("inflate_map: radius must be >= 0");
  GridMap out = known;
  const double res = known.resolution();
  for (int y = 0; y < known.height(); ++y) {
    for (int x = 0; x < known.width(); ++x) {
      const Cell c{x, y};
      if (known.blocked(c)) continue;
      const double edge = res * (std::min(std::min(x, known.width() - 1 - x), std::min(y, known.height() - 1 - y)) + 0.5);
      if (std::min(field.clearance(c), edge) < radius_m) out.set_blocked(c, true);
    }
  }
  for (const Vec2& p : keep) {
    const int reach = static_cast<int>(std::ceil(carve_radius_m / res)) + 1;
    const Cell pc = known.world_to_cell(p);
    for (int y = pc.y - reach; y <= pc.y + reach; ++y)
      for (int x = pc.x - reach; x <= pc.x + reach; ++x) {
        const Cell c{x, y};
        if (!known.in_bounds(c) || known.blocked(c)) continue;
        if (distance(known.cell_center(c), p) <= carve_radius_m) out.set_blocked(c, false);
      }
  }
  return out;
}

GlobalPlan plan_global(const GridMap& known, const DistanceField& field, Vec2 start, Vec2 goal,
                       const RobotModel& robot, const FusionOptions& opt) {
  PlanPipeline pipeline;
  return plan_global(pipeline, known, field, start, goal, robot, opt);
}

GlobalPlan plan_global(PlanPipeline& pipeline, const GridMap& known, const DistanceField& field, Vec2 start,
                       Vec2 goal, const RobotModel& robot, const FusionOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  GlobalPlan gp;
  const Cell sc = known.world_to_cell(start), gc = known.world_to_cell(goal);
  if (!known.in_bounds(sc) || known.blocked(sc)) {
    gp.message = "the start " + point_and_cell(start, sc) + (known.in_bounds(sc) ? " lies in a known obstacle" : " lies off the map");
    gp.plan_time_s = seconds_since(t0);
    return gp;
  }
  if (!known.in_bounds(gc) || known.blocked(gc)) {
    gp.message = "the goal " + point_and_cell(goal, gc) + (known.in_bounds(gc) ? " lies in a known obstacle" : " lies off the map");
    gp.plan_time_s = seconds_since(t0);
    return gp;
  }
  const double r = inflation_radius(robot, opt.inflation);
  std::vector<double> ladder{r};
  if (opt.inflation.fallback && r > 0.0) {
    ladder.push_back(0.5 * r);
    ladder.push_back(0.0);
  }
  // NB: the search plans on the configuration space of a disc of the inflation radius
  // (SearchOptions::robot_radius_m: cell centres keep >= R from every known obstacle
  // and the map edge, diagonals need both side cells), leaving a tight start or goal
  // the way Nav2 does (EndpointPolicy::escape). The pipeline computes Ob and E
  // (improved) once per call on the known map, shares them and its workspace between
  // the radii of the ladder, and reads `field` in place.
  SearchOptions so = opt.search;
  so.endpoints = opt.inflation.carve_endpoints ? EndpointPolicy::escape : EndpointPolicy::reject;
  pipeline.bind(known, field);
  PipelineResult pr;
  for (const double radius : ladder) {
    so.robot_radius_m = radius;
    // reject policy: an endpoint that keeps less than the radius (status
    // endpoint_rejected) tries the next, smaller radius like a radius without a path.
    pipeline.search(sc, gc, so, pr.plan);
    gp.stats.expanded += pr.plan.stats.expanded;
    gp.stats.generated += pr.plan.stats.generated;
    gp.stats.search_time_s += pr.plan.stats.search_time_s;
    if (pr.plan.found) {
      gp.inflation_m = radius;
      break;
    }
  }
  if (!pr.plan.found) {
    gp.message = pr.plan.message.empty() ? "no path on the inflated known map" : pr.plan.message;
    gp.plan_time_s = seconds_since(t0);
    return gp;
  }
  // 3. The raw path from the exact start to the exact goal, and its smoothing (the
  //    clearance the smoother preserves is the inflation radius).
  PipelineSteps steps;
  steps.exact_ends = {start, goal};
  if (opt.smoothing) {
    steps.smooth = opt.smooth;
    steps.smooth->robot_radius_m = std::max(gp.inflation_m, 1e-3);
  }
  pipeline.complete(pr, steps);
  gp.raw = std::move(pr.grid_path);
  for (std::size_t i = 1; i < gp.raw.size(); ++i) gp.raw_length_m += distance(gp.raw[i - 1], gp.raw[i]);
  // 4. The path to track: the smoothed one unless the smoother gave the input back.
  gp.path = gp.raw;
  if (pr.smoothing) {
    const SmoothResult& sr = *pr.smoothing;
    gp.smooth_status = sr.status;
    gp.smooth_message = sr.message;
    if (sr.status != SmoothStatus::fallback_input && sr.path.size() >= 2) {
      gp.path = sr.path;
      gp.smoothed = true;
    }
  }
  for (std::size_t i = 1; i < gp.path.size(); ++i) gp.length_m += distance(gp.path[i - 1], gp.path[i]);
  // 5. Key points.
  gp.key_points = extract_key_points(gp.path, opt.key_points);
  gp.found = true;
  gp.plan_time_s = seconds_since(t0);
  return gp;
}

}  // namespace chargenav
