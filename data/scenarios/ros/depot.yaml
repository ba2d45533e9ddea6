# The parking robot on Nav2's depot map (data/third_party/ros/depot.yaml: a 30.2 x 15.35 m
# warehouse at 0.05 m per cell, ROS map_server format): from the north-west corner to
# the west face of the first pallet row, past a pallet that is not in the map, with a
# forklift and two people crossing the aisles (docs/scenarios.md, "ROS maps").
name: ros_depot
description: >
  Nav2 depot map (604 x 307 cells of 0.05 m). Mecanum robot 0.6 x 0.5 m from
  (2.5, 12.5) to the charging pose (13.2, 5.7) facing east, 0.75 m from the pallet
  row; an unknown 1 x 1 m pallet on the direct route; three moving obstacles.
map: ../../third_party/ros/depot.yaml
start: {x: 2.5, y: 12.5, theta_deg: 0}
goal: {x: 13.2, y: 5.7, theta_deg: 0}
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
  - {name: pallet, box: [7.5, 8.6, 8.5, 9.6]}
moving_obstacles:
  # A forklift (0.9 m box) shuttling along the west aisle y = 7.
  - {name: forklift, shape: square, size: 0.45, motion: ping_pong, speed: [0.2, 0.4], phase: random,
     waypoints: [[4.0, 7.0], [11.5, 7.0]]}
  # Two people crossing the hall north-south and east-west.
  - {name: walker1, kind: pedestrian, shape: circle, size: 0.3, motion: ping_pong, speed: [0.3, 0.5], phase: random,
     waypoints: [[10.5, 1.5], [10.5, 13.5]]}
  - {name: walker2, kind: pedestrian, shape: circle, size: 0.3, motion: ping_pong, speed: [0.3, 0.5], phase: random,
     waypoints: [[9.0, 10.2], [20.0, 10.2]]}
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
