#include "chargenav/sim/facility_scenario.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <sstream>

#include "chargenav/core/atomic_file.hpp"
#include <limits>

#include "chargenav/core/error.hpp"
#include "chargenav/core/format.hpp"
#include "chargenav/core/options.hpp"
#include "chargenav/core/random.hpp"
#include "chargenav/grid/fields.hpp"
#include "chargenav/grid/map_io.hpp"
#include "chargenav/sim/scenario.hpp"

namespace chargenav {

namespace {

std::string pt(Vec2 p) {
  // NB: appended, not concatenated: GCC 12 reports a false -Wrestrict on "[" + ...
  std::string s = "[";
  s.append(fmt_trim(p.x)).append(", ").append(fmt_trim(p.y)).append("]");
  return s;
}
std::string deg(double rad) { return fmt_trim(rad * 180.0 / std::numbers::pi); }

double seg_dist(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const double l2 = dot(ab, ab);
  const double u = l2 > 0.0 ? std::clamp(dot(p - a, ab) / l2, 0.0, 1.0) : 0.0;
  return distance(p, a + ab * u);
}
double poly_dist(Vec2 p, const std::vector<Vec2>& poly, bool closed) {
  double d = 1e300;
  for (std::size_t i = 0; i + 1 < poly.size(); ++i) d = std::min(d, seg_dist(p, poly[i], poly[i + 1]));
  if (closed && poly.size() > 2) d = std::min(d, seg_dist(p, poly.back(), poly.front()));
  return d;
}

/// The resolutions of the design lattice's refinements (snap, snap/2, snap/4) that
/// divide the map's size; else only the facility's own resolution.
std::vector<double> route_resolutions(const FacilityOptions& o) {
  const auto divides = [](double len, double res) {
    const double n = len / res;
    return std::abs(n - std::round(n)) <= 1e-6 * std::max(1.0, n);
  };
  std::vector<double> r;
  if (o.snap_m > 0.0) {
    for (const double k : {1.0, 2.0, 4.0}) {
      const double res = o.snap_m / k;
      if (divides(o.width_m, res) && divides(o.height_m, res)) r.push_back(res);
    }
  }
  if (r.empty()) r.push_back(o.resolution_m);
  return r;
}

}  // namespace

void FacilityTrafficOptions::validate() const {
  require_count(cars, 0, std::numeric_limits<int>::max(), "facility_traffic.cars");
  require_count(pedestrians, 0, std::numeric_limits<int>::max(), "facility_traffic.pedestrians");
  require_bounds(trolley_at, OptionBounds::closed(0.0, 1.0), "facility_traffic.trolley_at", "a share in [0, 1]");
}

FacilityTraffic make_facility_traffic(const Facility& fac, const RobotModel& robot, const FusionOptions& fopt,
                                      const FacilityTrafficOptions& a) {
  a.validate();
  FacilityTraffic tr;
  // 1. The route the simulated robot plans first (plan_global with the scenario's own
  //    robot and options), on the facility rasterised at the lattice resolutions
  //    0.2, 0.1 and 0.05 m; the first (coarsest) also gives the clearances.
  const std::vector<double> resolutions = route_resolutions(fac.options);
  std::vector<std::vector<Vec2>> routes;
  Facility cf;
  DistanceField df;
  for (std::size_t k = 0; k < resolutions.size(); ++k) {
    FacilityOptions o = fac.options;
    o.resolution_m = resolutions[k];
    Facility f = generate_parking_facility(o);
    DistanceField d = DistanceField::compute(f.grid);
    const GlobalPlan gp = plan_global(f.grid, d, f.start.position(), f.goal.position(), robot, fopt);
    if (!gp.found) {
      throw InvalidInput("facility: the robot finds no route from the start to the goal at " +
                         fmt_trim(resolutions[k]) + " m (" + gp.message + "); change the seed or the layout options");
    }
    routes.push_back(gp.path);
    if (k == 0) {
      cf = std::move(f);
      df = std::move(d);
      tr.route_length_m = gp.length_m;
    }
  }

  // 2. Cars: one-way loops round the islands between main aisles k and k+1
  //    (right-hand traffic: eastbound on aisle k's south half, westbound on aisle k+1's
  //    north half), each car a train of three 1.8 m squares.
  std::vector<const FacilityAisle*> mains, crosses;
  for (const FacilityAisle& al : fac.aisles) (al.cross ? crosses : mains).push_back(&al);
  const double xw = crosses[0]->centre_line.front().x - crosses[0]->area.width() / 4.0;
  const double xe = crosses[1]->centre_line.front().x + crosses[1]->area.width() / 4.0;
  std::vector<std::vector<Vec2>> loops;
  for (std::size_t k = 0; k + 1 < mains.size(); ++k) {
    const double ys = mains[k]->centre_line.front().y - mains[k]->area.height() / 4.0;
    const double yn = mains[k + 1]->centre_line.front().y + mains[k + 1]->area.height() / 4.0;
    loops.push_back({{xw, ys}, {xe, ys}, {xe, yn}, {xw, yn}});
  }
  if (loops.empty()) {  // one aisle: a loop round the whole aisle
    const double yc = mains[0]->centre_line.front().y, q = mains[0]->area.height() / 4.0;
    loops.push_back({{xw, yc - q}, {xe, yc - q}, {xe, yc + q}, {xw, yc + q}});
  }

  // 3. The trolley: on the route, in an aisle, >= 1.5 m from every static obstacle,
  //    >= 8 m from the start and the goal and clear of the car loops; the route point
  //    nearest to --trolley-at of its length that qualifies.
  const std::vector<Vec2>& path = routes.front();
  std::vector<double> arc(path.size(), 0.0);
  for (std::size_t i = 1; i < path.size(); ++i) arc[i] = arc[i - 1] + distance(path[i - 1], path[i]);
  const double want = a.trolley_at * arc.back();
  std::vector<std::size_t> order(path.size());
  for (std::size_t i = 0; i < path.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t i, std::size_t j) { return std::abs(arc[i] - want) < std::abs(arc[j] - want); });
  const double tw = 0.8, th = 0.6;  // trolley footprint (m)
  const auto qualifies = [&](Vec2 p, bool on_every_route) {
    if (distance(p, cf.start.position()) < 8.0 || distance(p, cf.goal.position()) < 8.0) return false;
    if (df.clearance(cf.grid.world_to_cell(p)) < 1.5) return false;
    bool in_aisle = false;
    for (const FacilityAisle& al : fac.aisles) in_aisle = in_aisle || al.area.contains(p);
    if (!in_aisle) return false;
    for (const auto& l : loops)
      if (poly_dist(p, l, true) <= 0.9 + 0.5 + 0.3) return false;
    if (on_every_route)
      for (std::size_t k = 1; k < routes.size(); ++k)
        if (poly_dist(p, routes[k], false) > 0.25) return false;
    return true;
  };
  bool placed = false;
  // NB: preferably on the routes of every resolution (so the trolley is in the way at
  // each), else on the coarsest route only.
  for (const bool every : {true, false}) {
    for (const std::size_t i : order) {
      if (placed) break;
      const Vec2 p = path[i];
      if (!qualifies(p, every)) continue;
      const double lat = 0.2;
      const double cx = std::round(p.x / lat) * lat, cy = std::round(p.y / lat) * lat;
      tr.trolley = {cx - tw / 2.0, cy - th / 2.0, cx + tw / 2.0, cy + th / 2.0};
      placed = true;
    }
  }
  tr.has_trolley = placed;
  if (!placed) {
    throw InvalidInput(
        "facility: no place for the trolley on the route (aisle, >= 1.5 m clearance, >= 8 m "
        "from start and goal); change the seed or trolley_at");
  }
  const Vec2 tc = tr.trolley.center();

  Rng rng(fac.options.seed * 0x9E3779B97F4A7C15ULL + 17u);
  for (int c = 0; c < a.cars; ++c) {
    const auto& loop = loops[static_cast<std::size_t>(c) % loops.size()];
    std::string wp = "[";
    for (std::size_t i = 0; i < loop.size(); ++i) wp += (i ? ", " : "") + pt(loop[i]);
    wp += "]";
    tr.moving.push_back(
        "{name: car" + std::to_string(c + 1) + ", shape: square, size: 0.9, motion: loop, speed: [0.7, 1.0], phase: " +
        fmt_trim(rng.uniform(0.0, 1.0)) + ", train: {count: 3, spacing_m: 1.4}, waypoints: " + wp + "}");
  }

  // 4. Pedestrians: a driver walking from a free bay across a main aisle to a free bay
  //    of the opposite row and back (not the goal bay, away from the start, the
  //    trolley and the goal).
  std::vector<std::pair<int, int>> crossings;  // (bay below the aisle, bay above)
  const auto& bays = fac.bays;
  for (std::size_t i = 0; i < bays.size(); ++i) {
    const FacilityBay& lo = bays[i];
    if (lo.car >= 0 || !lo.faces_up || static_cast<int>(i) == fac.goal_bay) continue;
    for (std::size_t j = 0; j < bays.size(); ++j) {
      const FacilityBay& hi = bays[j];
      if (hi.car >= 0 || hi.faces_up || hi.row != lo.row + 1 || static_cast<int>(j) == fac.goal_bay) continue;
      if (std::abs(hi.index - lo.index) > 2) continue;
      const Vec2 mid = (lo.area.center() + hi.area.center()) * 0.5;
      if (distance(mid, fac.start.position()) < 10.0 || distance(mid, tc) < 4.0 ||
          distance(mid, fac.goal.position()) < 4.0)
        continue;
      crossings.emplace_back(static_cast<int>(i), static_cast<int>(j));
    }
  }
  for (int p = 0; p < a.pedestrians && !crossings.empty(); ++p) {
    const std::size_t k = static_cast<std::size_t>(rng.uniform_int(0, static_cast<std::int64_t>(crossings.size()) - 1));
    const int i = crossings[k].first, j = crossings[k].second;
    const FacilityBay& lo = bays[static_cast<std::size_t>(i)];
    const FacilityBay& hi = bays[static_cast<std::size_t>(j)];
    const Vec2 a0 = lo.area.center(), a3 = hi.area.center();
    const Vec2 a1{a0.x, lo.area.y1 + 0.8}, a2{a3.x, hi.area.y0 - 0.8};
    tr.moving.push_back(
        "{name: pedestrian" + std::to_string(p + 1) +
        ", kind: pedestrian, shape: circle, size: 0.3, motion: ping_pong, speed: [0.5, 0.9], phase: " + fmt_trim(rng.uniform(0.0, 1.0)) +
        ", waypoints: [" + pt(a0) + ", " + pt(a1) + ", " + pt(a2) + ", " + pt(a3) + "]}");
    // Neither the same bays twice.
    crossings.erase(std::remove_if(crossings.begin(), crossings.end(),
                                   [&](const auto& c) { return c.first == i || c.second == j; }),
                    crossings.end());
  }
  return tr;
}

std::string facility_scenario_yaml(const Facility& fac, const FacilityTraffic& tr) {
  const FacilityOptions& o = fac.options;
  const AxisRect& t = tr.trolley;
  const FacilityBay& gb = fac.bays[static_cast<std::size_t>(fac.goal_bay)];
  std::ostringstream y;
  y << "# Generated by `chargenav facility` (docs/facility.md): the mobile charging robot drives\n"
    << "# from the entrance to the free bay beside the vehicle it must charge, among parked\n"
    << "# cars and pillars, past a trolley left on its route (not in the map), cars on\n"
    << "# one-way loops along the aisles and pedestrians crossing them.\n"
    << "name: facility_" << fmt_trim(o.resolution_m) << "\n"
    << "description: >\n"
    << "  " << fmt_trim(o.width_m) << " x " << fmt_trim(o.height_m) << " m parking facility at "
    << fmt_trim(o.resolution_m) << " m per cell (seed " << o.seed << "; " << fac.bays.size() << " bays, "
    << fac.cars.size() << " parked cars, " << fac.pillars.size() << " pillars). Mecanum robot 0.6 x 0.5 m; goal in row "
    << gb.row << ", bay " << gb.index << ", facing the charging port of the car beside it.\n"
    << "map: facility.yaml\n"
    << "start: {x: " << fmt_trim(fac.start.x) << ", y: " << fmt_trim(fac.start.y)
    << ", theta_deg: " << deg(fac.start.theta) << "}\n"
    << "goal: {x: " << fmt_trim(fac.goal.x) << ", y: " << fmt_trim(fac.goal.y) << ", theta_deg: " << deg(fac.goal.theta)
    << "}\n"
    << "robot:\n"
    << "  kind: mecanum\n"
    << "  footprint: {shape: rectangle, length_m: 0.6, width_m: 0.5}\n"
    << "  velocity: {vx_min: -0.5, vx_max: 1.0, vy_max: 0.6, wz_max: 1.5}\n"
    << "  accel: {ax: 1.0, ay: 1.0, awz: 2.0}\n"
    << "  mecanum: {wheel_radius_m: 0.076, half_length_m: 0.25, half_width_m: 0.22}\n"
    << "  wheel_speed_max: 15\n"
    << "preset: improved\n"
    << "sensor: {range_m: 5.0}\n"
    << "control_period_s: 0.1\n"
    << "dwa_map: {resolution_m: 0.1}\n"
    << "time_limit_s: " << fmt_trim(std::max(150.0, std::ceil(tr.route_length_m * 3.0 / 10.0) * 10.0)) << "\n"
    << "goal_tolerance_m: 0.2\n"
    << "on_collision: stop\n"
    << "seed: " << o.seed << "\n";
  if (tr.has_trolley) {
    y << "unknown_obstacles:\n"
      << "  - {name: trolley, box: [" << fmt_trim(t.x0) << ", " << fmt_trim(t.y0) << ", " << fmt_trim(t.x1) << ", "
      << fmt_trim(t.y1) << "]}\n";
  }
  if (!tr.moving.empty()) {
    y << "moving_obstacles:\n";
    for (const std::string& m : tr.moving) y << "  - " << m << "\n";
  }
  y << "overrides:\n"
    << "  common:\n"
    << "    dwa: {samples: {vx: 7, vy: 5, wz: 7}}\n"
    << "  improved:\n"
    << "    global:\n"
    << "      improved: {ob: {truncation_radius_m: 1.0}, ob_placement: cost}\n"
    << "    smoothing: {collinear_nodes: merge}\n";
  return y.str();
}

FacilityScenarioFiles write_facility_scenario(const std::string& dir, const Facility& fac,
                                              const FacilityTrafficOptions& traffic) {
  namespace fs = std::filesystem;
  traffic.validate();
  FacilityScenarioFiles out;
  out.map_path = (fs::path(dir) / "facility.yaml").string();
  out.scenario_path = (fs::path(dir) / "facility_scenario.yaml").string();
  write_ros_map(out.map_path, fac.grid, fac.unknown);
  // The scenario without obstacles first, read back for the robot and the planner
  // options the simulation will use; the trolley goes on the route they plan.
  const Scenario bare = parse_scenario(facility_scenario_yaml(fac, FacilityTraffic{}), out.scenario_path, dir);
  out.traffic = make_facility_traffic(fac, bare.robot, bare.variant(bare.default_variant).options, traffic);
  write_file_atomic(out.scenario_path, facility_scenario_yaml(fac, out.traffic));
  return out;
}

}  // namespace chargenav
