# The parking robot in the TurtleBot3 sandbox (data/third_party/ros/tb3_sandbox.yaml: a
# hexagonal arena about 5.5 m across with a 3 x 3 grid of posts 1.1 m apart, 0.05 m
# cells, ROS map_server format): from the west corner to the north wall, past a box
# that is not in the map, with two small robots shuttling in aisles beside the route
# (docs/scenarios.md, "ROS maps").
#
# NB: every passage here is one robot wide (0.75 m gaps between the posts, the ring
# closes to ~0.4 m at the corner posts), so a shuttle that crosses or shares a gap on
# the route leaves the robot nowhere to wait: with the shuttles across the route
# (x = -1.5 from y = -0.6 to 0.8 and x = 0 from y = 1.45 to 2.2) the improved preset
# collides in 9 of 20 seeds (docs/simulation.md, "Known limitations"). Here they run
# beside the route instead: robot_a in the east aisle x = 0.55 up to the post row below
# the goal, robot_b in the south aisle y = -0.55.
name: ros_tb3_sandbox
description: >
  TurtleBot3 sandbox map (384 x 384 cells of 0.05 m; the arena is the free hexagon
  around the origin). Mecanum robot 0.6 x 0.5 m from (-2.0, 0.03) facing east to
  (0.58, 1.9) facing east along the north wall; an unknown 0.3 m box in the west
  ring; two 0.1 m robots in the aisles x = 0.55 (up to y = 1.2) and y = -0.55.
map: ../../third_party/ros/tb3_sandbox.yaml
start: {x: -2.0, y: 0.03, theta_deg: 0}
goal: {x: 0.58, y: 1.9, theta_deg: 0}
robot:
  kind: mecanum
  # NB: the same 0.6 x 0.5 m rectangle; three covering discs (radius 0.27 m) instead of
  # two (0.29 m) model it tightly enough for the DWA to see that it fits a 0.75 m gap.
  footprint: {shape: rectangle, length_m: 0.6, width_m: 0.5, covering_circles: 3}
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
     waypoints: [[0.55, -1.6], [0.55, 1.2]]}
  - {name: robot_b, shape: circle, size: 0.1, motion: ping_pong, speed: [0.1, 0.25], phase: random,
     waypoints: [[-1.6, -0.55], [1.6, -0.55]]}
overrides:
  common:
    # 7 x 5 x 7 velocity samples, as the parking scenario (docs/scenarios.md).
    dwa: {samples: {vx: 7, vy: 5, wz: 7}}
    # The gaps between the posts are 0.75 m wide (cell-centre clearance 0.325 m): the
    # circumscribed disc (0.39 m) fits nowhere, so the route is planned for 0.304 m,
    # just above what the DWA's covering discs need (0.27 m + half a cell).
    fusion: {inflation: {radius_m: 0.304}}
  improved:
    # NB: the improved planner plans with its default, the physical-units reading of
    # Eq. 3-8 (docs/search.md; the literal Eq. 3 would sum 400 obstacle cells per square
    # metre here). Control points at the grid path's turning nodes only, as on the
    # parking facility.
    smoothing: {collinear_nodes: merge}
    # The narrow-passage options of the DWA (docs/dwa.md): turn the body into line
    # with the gap ahead, do not stand still while a progressing sample is admissible,
    # and when nothing is admissible take the sample that keeps the most clearance.
    dwa:
      align: {enabled: true}
      critics: {align: {weight: 0.2}}
      stand_still: {only_when_blocked: true}
      escape: {enabled: true}
