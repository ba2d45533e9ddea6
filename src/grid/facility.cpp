/// The parking-facility generator (grid/facility.hpp, docs/facility.md).
#include "chargenav/grid/facility.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "chargenav/core/error.hpp"
#include "chargenav/core/options.hpp"
#include "chargenav/core/random.hpp"

namespace chargenav {
namespace {

/// Overlaps smaller than this share of a cell do not count (lattice round-off).
constexpr double kCellEps = 1e-9;

std::string num(double v) {
  std::string s = std::to_string(v);
  while (s.size() > 1 && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

[[noreturn]] void bad(const std::string& field, const std::string& expected, const std::string& got) {
  option_error("facility." + field, expected, got);
}

void check_positive(const std::string& field, double v) { require_positive(v, "facility." + field); }

double snap(double v, double lattice) {
  return lattice > 0.0 ? std::round(v / lattice) * lattice : v;
}
/// The lower-left corner and the size snapped (at least one lattice step), so a
/// lattice-sized rectangle keeps its size wherever it lies.
AxisRect snap(const AxisRect& r, double lattice) {
  if (lattice <= 0.0) return r;
  const double x0 = snap(r.x0, lattice), y0 = snap(r.y0, lattice);
  const double w = std::max(lattice, snap(r.width(), lattice)), h = std::max(lattice, snap(r.height(), lattice));
  return {x0, y0, x0 + w, y0 + h};
}
/// Nearest centre of the 0.05 m lattice (k * 0.05 + 0.025): strictly inside one cell
/// at 0.2, 0.1 and 0.05 m.
double snap_pose(double v) { return (std::floor(v / 0.05) + 0.5) * 0.05; }

/// The cell count along an axis; the length must be a whole number of cells.
int cells_along(double length_m, double res, const char* field) {
  const double n = length_m / res;
  const double r = std::round(n);
  if (std::abs(n - r) > 1e-6 * std::max(1.0, r) || r < 1.0) {
    bad(field, "a positive multiple of resolution_m (" + num(res) + " m)", num(length_m));
  }
  return static_cast<int>(r);
}

}  // namespace

std::string_view to_string(FacilitySide s) noexcept { return s == FacilitySide::west ? "west" : "east"; }

FacilitySide parse_facility_side(std::string_view name) {
  if (name == "west") return FacilitySide::west;
  if (name == "east") return FacilitySide::east;
  throw InvalidInput("entrance side must be 'west' or 'east', got '" + std::string(name) + "'");
}

void FacilityOptions::validate() const {
  check_positive("width_m", width_m);
  check_positive("height_m", height_m);
  check_positive("resolution_m", resolution_m);
  if (!(std::isfinite(margin_m) && margin_m >= 0.0)) bad("margin_m", "a finite number >= 0 (m)", num(margin_m));
  check_positive("wall_thickness_m", wall_thickness_m);
  if (!(std::isfinite(lane_width_m) && lane_width_m >= 5.0)) {
    bad("lane_width_m", "a finite number >= 5 (m; two-way aisles)", num(lane_width_m));
  }
  check_positive("bay_width_m", bay_width_m);
  check_positive("bay_depth_m", bay_depth_m);
  if (bay_rows < 2 || bay_rows % 2 != 0) bad("bay_rows", "an even number >= 2", std::to_string(bay_rows));
  if (bays_per_group < 2) bad("bays_per_group", "an integer >= 2", std::to_string(bays_per_group));
  check_positive("pillar_size_m", pillar_size_m);
  if (!(std::isfinite(pillar_gap_m) && pillar_gap_m >= pillar_size_m)) {
    bad("pillar_gap_m", "a finite number >= pillar_size_m (" + num(pillar_size_m) + " m)", num(pillar_gap_m));
  }
  check_positive("car_width_m", car_width_m);
  check_positive("car_length_m", car_length_m);
  if (car_width_m > bay_width_m - 0.2) {
    bad("car_width_m", "at most bay_width_m - 0.2 (" + num(bay_width_m - 0.2) + " m)", num(car_width_m));
  }
  if (car_length_m > bay_depth_m - 0.2) {
    bad("car_length_m", "at most bay_depth_m - 0.2 (" + num(bay_depth_m - 0.2) + " m)", num(car_length_m));
  }
  if (!(fill_ratio >= 0.0 && fill_ratio <= 1.0)) bad("fill_ratio", "in [0, 1]", num(fill_ratio));
  if (!(std::isfinite(car_jitter_m) && car_jitter_m >= 0.0)) {
    bad("car_jitter_m", "a finite number >= 0 (m)", num(car_jitter_m));
  }
  check_positive("charge_gap_m", charge_gap_m);
  check_positive("robot_half_length_m", robot_half_length_m);
  if (charge_gap_m + robot_half_length_m > bay_width_m - 0.5) {
    bad("charge_gap_m", "such that charge_gap_m + robot_half_length_m <= bay_width_m - 0.5 (the goal must "
                        "lie inside the free bay)", num(charge_gap_m));
  }
  check_positive("port_offset_m", port_offset_m);
  if (port_offset_m > car_length_m) {
    bad("port_offset_m", "at most car_length_m (" + num(car_length_m) + " m)", num(port_offset_m));
  }
  if (!(std::isfinite(snap_m) && snap_m >= 0.0)) bad("snap_m", "a finite number >= 0 (m)", num(snap_m));
  if (entrances.empty()) bad("entrances", "a list of at least one entrance", "an empty list");
  const int aisles = bay_rows / 2;
  for (std::size_t k = 0; k < entrances.size(); ++k) {
    const FacilityEntrance& e = entrances[k];
    const std::string f = "entrances[" + std::to_string(k) + "]";
    if (e.aisle < 0 || e.aisle >= aisles) {
      bad(f + ".aisle", "in [0, " + std::to_string(aisles - 1) + "] (bay_rows / 2 main aisles)",
          std::to_string(e.aisle));
    }
    if (!(std::isfinite(e.width_m) && e.width_m >= 0.0)) {
      bad(f + ".width_m", "a finite number >= 0 (0 = the aisle's width)", num(e.width_m));
    }
    if (e.width_m > 0.0 && e.width_m < 1.0) bad(f + ".width_m", "0 or >= 1 (m)", num(e.width_m));
  }
  cells_along(width_m, resolution_m, "width_m");
  cells_along(height_m, resolution_m, "height_m");
}

CellRange cells_overlapping(const GridMap& map, const AxisRect& r) {
  const double res = map.resolution();
  const Vec2 o = map.origin();
  // Cell i overlaps the open interval (a, b) iff i*res < b and (i+1)*res > a.
  const auto first = [&](double a) { return static_cast<int>(std::floor(a / res + kCellEps)); };
  const auto last = [&](double b) { return static_cast<int>(std::ceil(b / res - kCellEps)) - 1; };
  CellRange c;
  c.x0 = std::max(0, first(r.x0 - o.x));
  c.y0 = std::max(0, first(r.y0 - o.y));
  c.x1 = std::min(map.width() - 1, last(r.x1 - o.x));
  c.y1 = std::min(map.height() - 1, last(r.y1 - o.y));
  return c;
}

Facility generate_parking_facility(const FacilityOptions& opt) {
  opt.validate();
  Facility f;
  f.options = opt;
  const double s = opt.snap_m;
  const double m = opt.margin_m;
  const double t = opt.wall_thickness_m;
  const double D = opt.bay_depth_m;
  const double bw = opt.bay_width_m;
  const int n_rows = opt.bay_rows;
  const int n_aisles = n_rows / 2;

  // 1. The building, its interior, and the vertical layout (rows and main aisles).
  f.building = {m, m, opt.width_m - m, opt.height_m - m};
  const AxisRect in{m + t, m + t, opt.width_m - m - t, opt.height_m - m - t};
  if (in.width() <= 0.0 || in.height() <= 0.0) {
    throw InvalidInput("generate_parking_facility: margin_m and wall_thickness_m leave no interior in a " +
                       num(opt.width_m) + " x " + num(opt.height_m) + " m map");
  }
  const double need_h = n_rows * D + n_aisles * opt.lane_width_m;
  if (need_h > in.height() + 1e-9) {
    throw InvalidInput("FacilityOptions::height_m must be at least " + num(need_h + 2.0 * (m + t)) +
                       " m for " + std::to_string(n_rows) + " bay rows of " + num(D) + " m and " +
                       std::to_string(n_aisles) + " aisles of " + num(opt.lane_width_m) + " m, got " +
                       num(opt.height_m));
  }
  // NB: the height left over widens every main aisle equally (snapped to the lattice).
  const double aisle_w = opt.lane_width_m + (in.height() - need_h) / n_aisles;
  struct RowBand {
    double y0, y1;
    bool faces_up;
  };
  std::vector<RowBand> rows;
  std::vector<std::pair<double, double>> aisle_y;  // main aisles, bottom to top
  {
    double y = in.y0;
    rows.push_back({y, y + D, true});
    y += D;
    for (int k = 0; k < n_aisles; ++k) {
      const double ya = snap(y, s);
      const double yb = k + 1 == n_aisles ? snap(in.y1 - D, s) : snap(y + aisle_w, s);
      aisle_y.emplace_back(ya, yb);
      y = yb;
      if (k + 1 < n_aisles) {
        rows.push_back({y, y + D, false});
        rows.push_back({y + D, y + 2 * D, true});
        y += 2 * D;
      }
    }
    rows.push_back({y, y + D, false});
  }

  // 2. The horizontal layout: cross aisles at both ends, groups of bays between
  //    pillar gaps (a gap at each end too).
  const double group_w = opt.bays_per_group * bw;
  const double pg = opt.pillar_gap_m;
  const int n_groups = static_cast<int>(std::floor((in.width() - 2.0 * opt.lane_width_m - pg) / (group_w + pg)));
  if (n_groups < 1) {
    throw InvalidInput("FacilityOptions::width_m must be at least " +
                       num(2.0 * opt.lane_width_m + group_w + 2.0 * pg + 2.0 * (m + t)) +
                       " m for one group of " + std::to_string(opt.bays_per_group) + " bays between two " +
                       num(opt.lane_width_m) + " m cross aisles, got " + num(opt.width_m));
  }
  const double rows_w = n_groups * group_w + (n_groups + 1) * pg;
  const double cross_w = snap((in.width() - rows_w) / 2.0, s);
  const double rows_x0 = in.x0 + cross_w;
  const double rows_x1 = rows_x0 + rows_w;

  // 3. Aisles and their centre lines.
  const double xc_w = in.x0 + cross_w / 2.0;
  const double xc_e = rows_x1 + (in.x1 - rows_x1) / 2.0;
  for (const auto& [ya, yb] : aisle_y) {
    const double yc = 0.5 * (ya + yb);
    f.aisles.push_back({{in.x0, ya, in.x1, yb}, {{xc_w, yc}, {xc_e, yc}}, false});
  }
  const double yc_first = 0.5 * (aisle_y.front().first + aisle_y.front().second);
  const double yc_last = 0.5 * (aisle_y.back().first + aisle_y.back().second);
  f.aisles.push_back({{in.x0, in.y0, rows_x0, in.y1}, {{xc_w, yc_first}, {xc_w, yc_last}}, true});
  f.aisles.push_back({{rows_x1, in.y0, in.x1, in.y1}, {{xc_e, yc_first}, {xc_e, yc_last}}, true});

  // 4. Bays and pillars (pillars in every gap of every row, flush with the row's aisle end).
  for (int r = 0; r < n_rows; ++r) {
    const RowBand& rb = rows[static_cast<std::size_t>(r)];
    for (int g = 0; g < n_groups; ++g) {
      const double gx = rows_x0 + pg + g * (group_w + pg);
      for (int b = 0; b < opt.bays_per_group; ++b) {
        FacilityBay bay;
        bay.area = {gx + b * bw, rb.y0, gx + (b + 1) * bw, rb.y1};
        bay.row = r;
        bay.index = g * opt.bays_per_group + b;
        bay.faces_up = rb.faces_up;
        f.bays.push_back(bay);
      }
    }
    const double ps = opt.pillar_size_m;
    for (int g = 0; g <= n_groups; ++g) {
      const double cx = rows_x0 + pg / 2.0 + g * (group_w + pg);
      const double py0 = rb.faces_up ? rb.y1 - ps : rb.y0;
      f.pillars.push_back(snap(AxisRect{cx - ps / 2.0, py0, cx + ps / 2.0, py0 + ps}, s));
    }
  }

  // 5. The goal pair first (a target bay and a free neighbour in the same group, far
  //    enough from the first entrance), then the parked cars.
  Rng rng(opt.seed);
  const FacilityEntrance& e0 = opt.entrances.front();
  const FacilityAisle& entry_aisle = f.aisles[static_cast<std::size_t>(e0.aisle)];
  const double start_y = entry_aisle.centre_line.front().y;
  const double start_x = e0.side == FacilitySide::west ? xc_w + cross_w / 4.0 : xc_e - (in.x1 - rows_x1) / 4.0;
  f.start = {snap_pose(start_x), snap_pose(start_y), e0.side == FacilitySide::west ? 0.0 : std::numbers::pi};
  struct Pair {
    int target, free;
  };
  std::vector<Pair> pairs;
  const double min_goal_dist = std::min(30.0, 0.5 * in.width());
  for (int i = 0; i < static_cast<int>(f.bays.size()); ++i) {
    const FacilityBay& a = f.bays[static_cast<std::size_t>(i)];
    if (distance(a.area.center(), f.start.position()) < min_goal_dist) continue;
    const int b_in_group = a.index % opt.bays_per_group;
    if (b_in_group > 0) pairs.push_back({i, i - 1});
    if (b_in_group + 1 < opt.bays_per_group) pairs.push_back({i, i + 1});
  }
  if (pairs.empty()) {
    for (int i = 0; i < static_cast<int>(f.bays.size()); ++i) {
      const int b_in_group = f.bays[static_cast<std::size_t>(i)].index % opt.bays_per_group;
      if (b_in_group + 1 < opt.bays_per_group) pairs.push_back({i, i + 1});
    }
  }
  const Pair goal_pair = pairs[static_cast<std::size_t>(rng.uniform_int(0, static_cast<std::int64_t>(pairs.size()) - 1))];
  const double max_dx = std::max(0.0, std::min(opt.car_jitter_m, (bw - opt.car_width_m) / 2.0 - 0.1));
  const double max_dy = std::max(0.0, std::min(opt.car_jitter_m, (D - opt.car_length_m) / 2.0 - 0.1));
  for (int i = 0; i < static_cast<int>(f.bays.size()); ++i) {
    FacilityBay& bay = f.bays[static_cast<std::size_t>(i)];
    // NB: three draws per bay whatever the outcome, so one bay's result never shifts
    // another's.
    const bool parked = rng.bernoulli(opt.fill_ratio);
    const double dx = rng.uniform(-max_dx, max_dx);
    const double dy = rng.uniform(-max_dy, max_dy);
    const bool occupied = i == goal_pair.target || (i != goal_pair.free && parked);
    if (!occupied) continue;
    const Vec2 c = bay.area.center() + Vec2{dx, dy};
    const AxisRect car{c.x - opt.car_width_m / 2.0, c.y - opt.car_length_m / 2.0, c.x + opt.car_width_m / 2.0,
                       c.y + opt.car_length_m / 2.0};
    bay.car = static_cast<int>(f.cars.size());
    f.cars.push_back(snap(car, s));
  }
  f.goal_bay = goal_pair.free;
  const FacilityBay& tb = f.bays[static_cast<std::size_t>(goal_pair.target)];
  f.target_car = tb.car;
  const AxisRect& tc = f.cars[static_cast<std::size_t>(tb.car)];
  const bool free_is_east = goal_pair.free > goal_pair.target;
  const double port_y = tb.faces_up ? tc.y1 - opt.port_offset_m : tc.y0 + opt.port_offset_m;
  f.charging_port = {free_is_east ? tc.x1 : tc.x0, port_y};
  const double gx = free_is_east ? tc.x1 + opt.charge_gap_m + opt.robot_half_length_m
                                 : tc.x0 - opt.charge_gap_m - opt.robot_half_length_m;
  // Facing the car: west (pi) when the free bay is east of it.
  f.goal = {snap_pose(gx), snap_pose(port_y), free_is_east ? std::numbers::pi : 0.0};

  // 6. Walls with the entrance gaps cut out, and the ramps through the margin.
  std::vector<std::pair<double, double>> gaps_w, gaps_e;
  for (const FacilityEntrance& e : opt.entrances) {
    const auto& [ya, yb] = aisle_y[static_cast<std::size_t>(e.aisle)];
    const double w = e.width_m > 0.0 ? std::min(e.width_m, yb - ya) : yb - ya;
    const double yc = 0.5 * (ya + yb);
    const double g0 = snap(yc - w / 2.0, s), g1 = snap(yc + w / 2.0, s);
    (e.side == FacilitySide::west ? gaps_w : gaps_e).emplace_back(g0, g1);
    f.entrance_gaps.push_back(e.side == FacilitySide::west ? AxisRect{0.0, g0, m + t, g1}
                                                           : AxisRect{opt.width_m - m - t, g0, opt.width_m, g1});
  }
  f.walls.push_back({m, m, opt.width_m - m, m + t});                            // south
  f.walls.push_back({m, opt.height_m - m - t, opt.width_m - m, opt.height_m - m});  // north
  const auto side_wall = [&](double x0, double x1, std::vector<std::pair<double, double>> gaps) {
    std::sort(gaps.begin(), gaps.end());
    double y = in.y0;
    for (const auto& [g0, g1] : gaps) {
      if (g0 > y) f.walls.push_back({x0, y, x1, g0});
      y = std::max(y, g1);
    }
    if (y < in.y1) f.walls.push_back({x0, y, x1, in.y1});
  };
  side_wall(m, m + t, gaps_w);
  side_wall(opt.width_m - m - t, opt.width_m - m, gaps_e);
  for (AxisRect& w : f.walls) w = snap(w, s);

  // 7. Rasterise: unknown = cell centre outside the building and outside every ramp;
  //    blocked = unknown, or the cell overlaps a wall, pillar or car.
  const double res = opt.resolution_m;
  const int W = cells_along(opt.width_m, res, "width_m");
  const int H = cells_along(opt.height_m, res, "height_m");
  f.grid = GridMap(W, H, res);
  f.unknown.assign(static_cast<std::size_t>(W) * static_cast<std::size_t>(H), 0);
  const AxisRect bld = snap(f.building, s);
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      const Vec2 c = f.grid.cell_center({x, y});
      if (c.x > bld.x0 && c.x < bld.x1 && c.y > bld.y0 && c.y < bld.y1) continue;
      bool ramp = false;
      for (const AxisRect& g : f.entrance_gaps) ramp = ramp || (c.x > g.x0 && c.x < g.x1 && c.y > g.y0 && c.y < g.y1);
      if (ramp) continue;
      f.unknown[static_cast<std::size_t>(y) * static_cast<std::size_t>(W) + static_cast<std::size_t>(x)] = 1;
      f.grid.set_blocked({x, y});
    }
  }
  const auto fill = [&](const AxisRect& r) {
    const CellRange cr = cells_overlapping(f.grid, r);
    for (int y = cr.y0; y <= cr.y1; ++y)
      for (int x = cr.x0; x <= cr.x1; ++x) f.grid.set_blocked({x, y});
  };
  for (const AxisRect& r : f.walls) fill(r);
  for (const AxisRect& r : f.pillars) fill(r);
  for (const AxisRect& r : f.cars) fill(r);
  return f;
}

}  // namespace chargenav
