#pragma once
/// A simulation scenario on a generated parking facility (grid/facility.hpp,
/// docs/facility.md): the Mecanum charging robot from the entrance to the free bay
/// beside the vehicle to charge, a trolley left on its route (not in the map), cars
/// on one-way loops along the aisles and pedestrians crossing aisles between free
/// bays. `chargenav facility` writes it; data/scenarios/facility/ ships three.
///
/// NB: the scenario does not depend on the facility's resolution: the trolley is
/// placed on the robot's own first route (plan_global with the scenario's robot and
/// options) on the facility rasterised at the design lattice's refinements (0.2, 0.1
/// and 0.05 m), and the moving obstacles are drawn from the seed and the layout only.
#include <string>
#include <vector>

#include "chargenav/grid/facility.hpp"
#include "chargenav/robot/robot_model.hpp"
#include "chargenav/fusion/fusion.hpp"

namespace chargenav {

/// What moves and stands in the facility besides the parked cars.
struct FacilityTrafficOptions {
  int cars = 3;             ///< moving cars (trains of three squares), >= 0
  int pedestrians = 3;      ///< pedestrians crossing aisles, >= 0
  double trolley_at = 0.5;  ///< where the trolley stands, as a share of the route length, in [0, 1]
  /// Throws InvalidInput naming the first bad field.
  void validate() const;
};

/// The scenario's obstacles, from the layout and the seed only.
struct FacilityTraffic {
  bool has_trolley = false;
  AxisRect trolley;                 ///< 0.8 x 0.6 m, on the 0.2 m lattice
  std::vector<std::string> moving;  ///< one YAML flow mapping per moving obstacle (docs/scenarios.md)
  double route_length_m = 0.0;      ///< of the robot's first route at the coarsest resolution
};

/// Places the trolley on the route `robot` plans with `fusion` (the scenario's own)
/// and draws the cars and pedestrians from the facility's seed. Throws InvalidInput
/// when the robot finds no route at some resolution or no place qualifies for the
/// trolley (an aisle, >= 1.5 m clearance, >= 8 m from the start and the goal).
FacilityTraffic make_facility_traffic(const Facility& fac, const RobotModel& robot, const FusionOptions& fusion,
                                      const FacilityTrafficOptions& opt);

/// The scenario YAML (docs/scenarios.md) on the map `facility.yaml` beside it;
/// `traffic` default-constructed gives the scenario without obstacles.
std::string facility_scenario_yaml(const Facility& fac, const FacilityTraffic& traffic);

/// What write_facility_scenario() wrote.
struct FacilityScenarioFiles {
  FacilityTraffic traffic;
  std::string map_path;       ///< DIR/facility.yaml (and DIR/facility.pgm beside it)
  std::string scenario_path;  ///< DIR/facility_scenario.yaml
};

/// Writes into the existing folder `dir` the facility's ROS map (facility.yaml +
/// facility.pgm, unknown outside the walls) and the scenario facility_scenario.yaml,
/// each atomically. The scenario without obstacles is read back first for the robot
/// and the planner options the simulation will use; the trolley goes on the route
/// they plan. Throws InvalidInput for bad options or traffic that does not fit
/// (make_facility_traffic), ParseError(path, 0, why) when a file cannot be written.
FacilityScenarioFiles write_facility_scenario(const std::string& dir, const Facility& facility,
                                              const FacilityTrafficOptions& traffic);

}  // namespace chargenav
