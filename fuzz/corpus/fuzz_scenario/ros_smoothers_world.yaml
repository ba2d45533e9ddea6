# The parking robot on Nav2's smoothers_world (data/third_party/ros/smoothers_world.yaml:
# a 15 x 15 m walled world at 0.05 m per cell with wall segments, a U-shaped room,
# an ellipse and crosses, ROS map_server format): from the south-west corridor round
# the long wall into the north-east bay, past a crate that is not in the map, with
# two people walking in the open middle (docs/scenarios.md, "ROS maps").
name: ros_smoothers_world
description: >
  Nav2 smoothers_world (300 x 300 cells of 0.05 m). Mecanum robot 0.6 x 0.5 m from
  (3.5, 1.2) facing east to (13.9, 11.2) facing east in the bay behind the east wall
  segments; an unknown 1 x 1 m crate in the middle; two people crossing the route.
map: ${CHARGENAV_SHARED_DATA}/ros/smoothers_world.yaml
start: {x: 3.5, y: 1.2, theta_deg: 0}
goal: {x: 13.9, y: 11.2, theta_deg: 0}
robot:
  kind: mecanum
  footprint: {shape: rectangle, length_m: 0.6, width_m: 0.5}
  velocity: {vx_min: -0.5, vx_max: 1.0, vy_max: 0.6, wz_max: 1.5}
  accel: {ax: 1.0, ay: 1.0, awz: 2.0}
  mecanum: {wheel_radius_m: 0.076, half_length_m: 0.25, half_width_m: 0.22}
  wheel_speed_max: 15
preset: improved
sensor: {range_m: 5.0}
control_period_s: 0.1
time_limit_s: 120
goal_tolerance_m: 0.1
goal_heading_tolerance_deg: 5
on_collision: stop
seed: 1
unknown_obstacles:
  - {name: crate, box: [9.5, 5.5, 10.5, 6.5]}
moving_obstacles:
  # NB: every line is crossed by the route near its middle, never near an end: an
  # obstacle that turns round at its end straight into the robot defeats the DWA's
  # constant-velocity prediction (docs/simulation.md, "Known limitations").
  - {name: walker1, shape: circle, size: 0.3, motion: ping_pong, speed: [0.3, 0.5], phase: random,
     waypoints: [[7.0, 7.0], [13.5, 7.0]]}
  - {name: walker2, shape: circle, size: 0.3, motion: ping_pong, speed: [0.3, 0.5], phase: random,
     waypoints: [[8.5, 9.4], [13.8, 9.4]]}
overrides:
  common:
    # 7 x 5 x 7 velocity samples, as the parking scenario (docs/scenarios.md).
    dwa: {samples: {vx: 7, vy: 5, wz: 7}}
  improved:
    # NB: the improved planner plans with its default, the physical-units reading of
    # Eq. 3-8 (docs/search.md; the literal Eq. 3 would sum 400 obstacle cells per square
    # metre here). Control points at the grid path's turning nodes only, as on the
    # parking facility.
    smoothing: {collinear_nodes: merge}
