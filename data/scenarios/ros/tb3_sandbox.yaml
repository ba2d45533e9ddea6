# The parking robot in the TurtleBot3 sandbox (shared data ros/tb3_sandbox.yaml: a
# hexagonal arena about 5.5 m across with a 3 x 3 grid of posts 1.1 m apart, 0.05 m
# cells, ROS map_server format): from the west corner to the north wall, past a box
# that is not in the map, with two small robots shuttling along the aisles between
# the posts (docs/scenarios.md, "ROS maps").
name: ros_tb3_sandbox
description: >
  TurtleBot3 sandbox map (384 x 384 cells of 0.05 m; the arena is the free hexagon
  around the origin). Mecanum robot 0.6 x 0.5 m from (-2.0, 0.03) facing east to
  (0.58, 1.9) facing east along the north wall; an unknown 0.3 m box in the west
  ring; two 0.1 m robots in the aisles x = -0.55 and y = -0.55.
map: ${CHARGENAV_SHARED_DATA}/ros/tb3_sandbox.yaml
start: {x: -2.0, y: 0.03, theta_deg: 0}
goal: {x: 0.58, y: 1.9, theta_deg: 0}
robot:
  kind: mecanum
  footprint: {shape: rectangle, length_m: 0.6, width_m: 0.5}
  velocity: {vx_min: -0.5, vx_max: 1.0, vy_max: 0.6, wz_max: 1.5}
  accel: {ax: 1.0, ay: 1.0, awz: 2.0}
  mecanum: {wheel_radius_m: 0.076, half_length_m: 0.25, half_width_m: 0.22}
  wheel_speed_max: 15
preset: improved
sensor: {range_m: 2.0}
control_period_s: 0.1
time_limit_s: 90
goal_tolerance_m: 0.1
goal_heading_tolerance_deg: 5
on_collision: stop
seed: 1
unknown_obstacles:
  - {name: box, box: [-1.9, 1.0, -1.6, 1.3]}
moving_obstacles:
  - {name: robot_a, shape: circle, size: 0.1, motion: ping_pong, speed: [0.1, 0.25], phase: random,
     waypoints: [[-0.55, -1.6], [-0.55, 1.6]]}
  - {name: robot_b, shape: circle, size: 0.1, motion: ping_pong, speed: [0.1, 0.25], phase: random,
     waypoints: [[-1.6, -0.55], [1.6, -0.55]]}
overrides:
  common:
    # 7 x 5 x 7 velocity samples, as the parking scenario (docs/scenarios.md).
    dwa: {samples: {vx: 7, vy: 5, wz: 7}}
    # The aisles between the posts are 0.75 m wide: a 0.4 m inflation keeps the
    # 0.5 m wide robot on the ring round the posts, where it can pass the small robots.
    fusion: {inflation_radius_m: 0.4}
  improved:
    # NB: the improved planner plans with its default, the physical-units reading of
    # Eq. 3-8 (docs/search.md; the literal Eq. 3 would sum 400 obstacle cells per square
    # metre here). Control points at the grid path's turning nodes only, as on the
    # parking facility.
    smoothing: {collinear_nodes: merge}
