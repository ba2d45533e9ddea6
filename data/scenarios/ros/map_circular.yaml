# The parking robot on Nav2's map_circular (data/third_party/ros/map_circular.yaml: the
# same hexagonal arena as the TurtleBot3 sandbox, 0.05 m cells, ROS map_server
# format), the other way round: from the south wall to the west corner, facing west,
# past a box that is not in the map, with three small robots in the aisles
# (docs/scenarios.md, "ROS maps").
name: ros_map_circular
description: >
  Nav2 map_circular (384 x 384 cells of 0.05 m; the arena is the free hexagon around
  the origin). Mecanum robot 0.6 x 0.5 m from (0.58, -1.9) facing east to (-2.0, 0.03)
  facing west; an unknown 0.3 m box in the south-west ring; three 0.1 m robots in
  the aisles between the posts.
map: ../../third_party/ros/map_circular.yaml
start: {x: 0.58, y: -1.9, theta_deg: 0}
goal: {x: -2.0, y: 0.03, theta_deg: 180}
robot:
  kind: mecanum
  # Three rows of covering discs (12; docs/robot.md, "Footprint"): one row treats the
  # body as 0.88 m long (0.14 m beyond each end), in cells between the posts of 0.75-0.8 m.
  # Chosen on seeds 51-150 (improved; success with 1 / 2 / 3 / 4 rows): ideal 95 / 93 /
  # 98 / 98, realistic 33 / 57 / 65 / 27 (docs/simulation.md, "map_circular").
  footprint: {shape: rectangle, length_m: 0.6, width_m: 0.5, covering_rows: 3}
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
  - {name: box, box: [-1.3, -1.95, -1.0, -1.65]}
moving_obstacles:
  # Three small robots shuttling in the aisles between the posts. NB: they turn round
  # in the middle of the cells at the block's edge, and the route crosses robot_c's
  # southern cell: its body reaches y = -0.55 there, and the route passes at y ~ -0.5.
  - {name: robot_a, shape: circle, size: 0.1, motion: ping_pong, speed: [0.1, 0.25], phase: random,
     waypoints: [[0.55, -0.45], [0.55, 0.45]]}
  - {name: robot_b, shape: circle, size: 0.1, motion: ping_pong, speed: [0.1, 0.25], phase: random,
     waypoints: [[-0.45, 0.55], [0.45, 0.55]]}
  - {name: robot_c, shape: circle, size: 0.1, motion: ping_pong, speed: [0.1, 0.2], phase: random,
     waypoints: [[-0.55, -0.45], [-0.55, 0.45]]}
overrides:
  common:
    # 7 x 5 x 7 velocity samples, as the parking scenario (docs/scenarios.md).
    # In the tight arena the sum-normalised clearance term makes standing still win
    # (docs/simulation.md, "Known limitations"): half its weight, twice the guidance's.
    dwa: {samples: {vx: 7, vy: 5, wz: 7}, critics: {dist: {weight: 0.1}, goal: {weight: 0.4}}}
    # The aisles between the posts are 0.75 m wide: plan with 0.4 m where it fits; the
    # fallback ladder's 0.2 m leads through the wider diagonal gaps between the posts.
    fusion: {inflation: {radius_m: 0.4}}
  improved:
    # NB: the improved planner plans with its default, the physical-units reading of
    # Eq. 3-8 (docs/search.md; the literal Eq. 3 would sum 400 obstacle cells per square
    # metre here). Control points at the grid path's turning nodes only, as on the
    # parking facility.
    smoothing: {collinear_nodes: merge}
