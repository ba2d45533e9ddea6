/// `chargenav facility --out DIR [--resolution R] [--seed S] [--width-m W] [--height-m H] ...`
///
/// Generates a parking facility (grid/facility.hpp, docs/facility.md) and writes
/// DIR/facility.yaml + DIR/facility.pgm (ROS map_server, unknown outside the walls)
/// and DIR/facility_scenario.yaml (docs/scenarios.md): the Mecanum charging robot
/// from the entrance to the free bay beside the vehicle to charge, a trolley left on
/// its route (not in the map), cars on one-way loops along the aisles and pedestrians
/// crossing aisles between free bays.
///
/// The scenario and its traffic are the library's (sim/facility_scenario.hpp); this
/// file parses the flags, calls it and prints.
#include <CLI/CLI.hpp>

#include <filesystem>
#include <iostream>
#include <memory>
#include <numbers>

#include "chargenav/core/error.hpp"
#include "chargenav/grid/facility.hpp"
#include "chargenav/sim/facility_scenario.hpp"
#include "cli_common.hpp"

namespace chargenav::cli {

namespace {

struct FacilityArgs {
  std::string out;
  FacilityOptions opt;
  std::vector<std::string> entrances;  ///< SIDE:AISLE
  FacilityTrafficOptions traffic;
  bool json = false;
};

std::string pt(Vec2 p) {
  // NB: appended, not concatenated: GCC 12 reports a false -Wrestrict on "[" + ...
  std::string s = "[";
  s.append(fmt_trim(p.x)).append(", ").append(fmt_trim(p.y)).append("]");
  return s;
}
std::string deg(double rad) { return fmt_trim(rad * 180.0 / std::numbers::pi); }

FacilityEntrance parse_entrance(const std::string& text) {
  const auto colon = text.find(':');
  if (colon == std::string::npos) {
    throw InvalidInput("--entrance must be SIDE:AISLE (e.g. west:0, east:2), got '" + text + "'");
  }
  FacilityEntrance e;
  e.side = parse_facility_side(text.substr(0, colon));
  const std::string a = text.substr(colon + 1);
  if (a.empty() || a.find_first_not_of("0123456789") != std::string::npos || a.size() > 6) {
    throw InvalidInput("--entrance aisle must be a non-negative integer, got '" + a + "' in '" + text + "'");
  }
  e.aisle = std::stoi(a);
  return e;
}

int run_facility(FacilityArgs& a) {
  namespace fs = std::filesystem;
  if (!a.entrances.empty()) {
    a.opt.entrances.clear();
    for (const std::string& e : a.entrances) a.opt.entrances.push_back(parse_entrance(e));
  }
  if (!(a.traffic.trolley_at >= 0.0 && a.traffic.trolley_at <= 1.0)) {
    throw InvalidInput("--trolley-at must be in [0, 1], got " + fmt_trim(a.traffic.trolley_at));
  }
  const Facility fac = generate_parking_facility(a.opt);  // validates the options
  std::error_code ec;
  fs::create_directories(a.out, ec);
  if (ec || !fs::is_directory(a.out)) {
    throw InvalidInput("--out: cannot create the directory '" + a.out + "'" + (ec ? ": " + ec.message() : ""));
  }
  const FacilityScenarioFiles files = write_facility_scenario(a.out, fac, a.traffic);
  const FacilityTraffic& tr = files.traffic;
  const std::string& scen = files.scenario_path;
  const FacilityBay& gb = fac.bays[static_cast<std::size_t>(fac.goal_bay)];
  if (a.json) {
    nlohmann::json j{{"map", files.map_path},
                     {"scenario", scen},
                     {"width_cells", fac.grid.width()},
                     {"height_cells", fac.grid.height()},
                     {"resolution_m", fac.grid.resolution()},
                     {"seed", a.opt.seed},
                     {"bays", fac.bays.size()},
                     {"cars", fac.cars.size()},
                     {"pillars", fac.pillars.size()},
                     {"obstacle_ratio", fac.grid.obstacle_ratio()},
                     {"start", {fac.start.x, fac.start.y, fac.start.theta}},
                     {"goal", {fac.goal.x, fac.goal.y, fac.goal.theta}},
                     {"goal_bay", {{"row", gb.row}, {"index", gb.index}}},
                     {"charging_port", {fac.charging_port.x, fac.charging_port.y}},
                     {"trolley", {tr.trolley.x0, tr.trolley.y0, tr.trolley.x1, tr.trolley.y1}},
                     {"moving_obstacles", tr.moving.size()},
                     {"route_length_m", tr.route_length_m}};
    std::cout << j.dump() << "\n";
  } else {
    std::cout << "map:      " << files.map_path << " (" << fac.grid.width() << " x "
              << fac.grid.height() << " cells, " << fmt_trim(fac.grid.resolution()) << " m, "
              << fmt(100.0 * fac.grid.obstacle_ratio(), 1) << " % blocked or unknown)\n"
              << "scenario: " << scen << "\n"
              << "layout:   " << fac.bays.size() << " bays, " << fac.cars.size() << " parked cars, "
              << fac.pillars.size() << " pillars, " << fac.aisles.size() << " aisles\n"
              << "start:    " << fmt_trim(fac.start.x) << ", " << fmt_trim(fac.start.y) << " heading " << deg(fac.start.theta)
              << " deg\n"
              << "goal:     " << fmt_trim(fac.goal.x) << ", " << fmt_trim(fac.goal.y) << " heading " << deg(fac.goal.theta)
              << " deg (row " << gb.row << ", bay " << gb.index << ")\n"
              << "route:    " << fmt_trim(tr.route_length_m) << " m; trolley at " << pt(tr.trolley.center()) << ", "
              << tr.moving.size() << " moving obstacles\n";
  }
  return kExitOk;
}

}  // namespace

Action add_facility_command(CLI::App& app) {
  auto a = std::make_shared<FacilityArgs>();
  CLI::App* sub = app.add_subcommand(
      "facility", "Generate a seeded parking facility (ROS YAML+PGM map) and a simulation scenario on it");
  FacilityOptions& o = a->opt;
  sub->add_option("--out", a->out, "Output folder (facility.yaml, facility.pgm, facility_scenario.yaml)")
      ->required();
  sub->add_option("--resolution", o.resolution_m, "Cell size (m); 0.2, 0.1, 0.05 give the same geometry")
      ->capture_default_str();
  sub->add_option("--seed", o.seed, "Seed of the parked cars, the goal bay and the moving obstacles")
      ->capture_default_str();
  sub->add_option("--width-m", o.width_m, "Map width (m)")->capture_default_str();
  sub->add_option("--height-m", o.height_m, "Map height (m)")->capture_default_str();
  sub->add_option("--lane-width-m", o.lane_width_m, "Minimum aisle width (m, >= 5)")->capture_default_str();
  sub->add_option("--bay-rows", o.bay_rows, "Rows of bays (even, >= 2)")->capture_default_str();
  sub->add_option("--bays-per-group", o.bays_per_group, "Bays between pillar lines (>= 2)")->capture_default_str();
  sub->add_option("--fill-ratio", o.fill_ratio, "Share of bays with a parked car, in [0, 1]")->capture_default_str();
  sub->add_option("--margin-m", o.margin_m, "Unknown band outside the walls (m)")->capture_default_str();
  sub->add_option("--wall-thickness-m", o.wall_thickness_m, "Outer wall thickness (m)")->capture_default_str();
  sub->add_option("--pillar-size-m", o.pillar_size_m, "Pillar side (m)")->capture_default_str();
  sub->add_option("--pillar-gap-m", o.pillar_gap_m, "Gap between bay groups holding the pillars (m, >= pillar side)")
      ->capture_default_str();
  sub->add_option("--entrance", a->entrances, "Entrance SIDE:AISLE (west|east, main aisle from 0 at the bottom); "
                                              "repeat for several (default west:0)");
  sub->add_option("--cars", a->traffic.cars, "Moving cars in the scenario")->check(CLI::Range(0, 8))->capture_default_str();
  sub->add_option("--pedestrians", a->traffic.pedestrians, "Pedestrians in the scenario")
      ->check(CLI::Range(0, 8))
      ->capture_default_str();
  sub->add_option("--trolley-at", a->traffic.trolley_at, "Where the trolley stands, as a share of the route length")
      ->capture_default_str();
  sub->add_flag("--json", a->json, "Print one JSON object (files, sizes, start, goal, trolley, ...)");
  return [a] { return run_facility(*a); };
}

}  // namespace chargenav::cli
