# A realistic parking facility (docs/scenarios.md, "Parking facility"): the mobile
# charging robot drives from the entrance lane to the empty bay beside the vehicle
# it must charge, among parked cars and pillars, past a trolley left in the lane
# (unknown to the map), two cars circulating on the one-way loop and two pedestrians.
name: parking_garage
description: >
  40.0 x 27.6 m garage at 0.2 m per cell (maps/parking_garage.txt, made by
  maps/make_parking.py): three rows of 2.5 x 5 m bays, 6 m lanes, pillars, parked
  cars. Mecanum robot 0.6 x 0.5 m; goal beside the vehicle in row A, bay 5.
map: maps/parking_garage.txt
start: {x: 5.0, y: 9.8, theta_deg: 0}
goal: {x: 21.75, y: 3.4, theta_deg: -90}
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
dwa_map: {resolution_m: 0.1}   # the DWA reads the map split into 0.1 m cells
time_limit_s: 150
goal_tolerance_m: 0.2
on_collision: stop
seed: 7
unknown_obstacles:
  - {name: trolley, box: [13.6, 6.1, 14.4, 6.9]}
moving_obstacles:
  # Cars on the one-way loop along the lanes' centres (lane 1 eastbound, lane 2 westbound),
  # each a train of three 1.8 m squares 1.4 m apart (a 1.8 x 4.6 m car).
  - {name: car1, shape: square, size: 0.9, motion: loop, speed: [0.7, 1.0], phase: random,
     train: {count: 3, spacing_m: 1.4},
     waypoints: [[3.0, 8.3], [36.9, 8.3], [36.9, 24.3], [3.0, 24.3]]}
  - {name: car2, shape: square, size: 0.9, motion: loop, speed: [0.7, 1.0], phase: random,
     train: {count: 3, spacing_m: 1.4},
     waypoints: [[3.0, 8.3], [36.9, 8.3], [36.9, 24.3], [3.0, 24.3]]}
  # A driver walking from an empty bay in row A across lane 1 to an empty bay in row B.
  - {name: pedestrian1, kind: pedestrian, shape: circle, size: 0.3, motion: ping_pong, speed: [0.5, 0.9], phase: random,
     waypoints: [[12.55, 2.5], [12.55, 9.0], [10.05, 10.5], [10.05, 14.0]]}
  # Someone walking along lane 1's north side.
  - {name: pedestrian2, kind: pedestrian, shape: circle, size: 0.3, motion: ping_pong, speed: [0.5, 0.8], phase: random,
     waypoints: [[8.0, 10.6], [32.0, 10.6]]}
overrides:
  common:
    # 7 x 5 x 7 velocity samples (245) instead of 20 x 5 x 20: a 0.033 m/s, 0.05 m/s,
    # 0.067 rad/s grid over the 0.1 s window, at an eighth of the cycle time.
    dwa: {samples: {vx: 7, vy: 5, wz: 7}}
  improved:
    # NB: the improved planner's default is the physical-units reading of Eq. 3-8
    # (docs/search.md): the literal Eq. 3 sums 25 (0.2 m) to 100 (0.1 m) obstacle cells
    # per square metre, so Ob would dwarf G and H on these cells.
    # Control points at the grid path's turning nodes only: a fine grid path has
    # hundreds of collinear nodes, which as Bezier control points cost seconds.
    smoothing: {collinear_nodes: merge}
    # Do not stand still while a progressing sample is admissible (docs/dwa.md, as on
    # the TurtleBot3 sandbox): under realistic the robot stopped in the 1.1 m gap between
    # the trolley and a wall, turning, and from there the recovery gave up (seeds
    # 1001-1200: 193 -> 199/200, no active contact; ideal seeds 1-50: 50/50 either way).
    dwa: {stand_still: {only_when_blocked: true}}
