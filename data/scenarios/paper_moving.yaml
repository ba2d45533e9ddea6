# Zhu & Chen (Electronics 2025), section 5.2, Figure 9 and Table 5: the fused
# planner among moving obstacles (the paper's "yellow squares"). Reconstructed on
# a paper-style 20x20 map (maps/paper_fusion_20x20.txt; docs/scenarios.md): the
# paper publishes neither the layout nor the obstacles' motions.
# The moving obstacles are slower than the robot (<= 0.5 m/s vs 1.0 m/s).
name: paper_moving
description: >
  Paper Fig. 9 / Table 5 reconstruction: 20x20 grid (1 m cells), start paper (18,19),
  goal paper (3,1), four moving 0.6 m squares crossing the routes, Mecanum robot
  (disc of radius 0.25 m).
map: maps/paper_fusion_20x20.txt
# The grid is surrounded by one free cell of open ground, then the wall (the map edge):
# with the wall right beside the goal cell (paper (3,1) is on the bottom row), the
# traditional DWA's clearance term keeps it orbiting the goal for ever
# (docs/simulation.md, "Results").
map_options: {pad_cells: [1, 1, 1, 1]}
start: {cell: [17, 18], theta_deg: -135}
goal: {cell: [2, 0]}
robot:
  kind: mecanum
  footprint: {shape: circle, radius_m: 0.25}
  velocity: {vx_min: -0.3, vx_max: 1.0, vy_max: 0.6, wz_max: 1.5}
  accel: {ax: 1.0, ay: 1.0, awz: 2.0}
preset: improved
sensor: {range_m: 4.0}
control_period_s: 0.1
time_limit_s: 150
goal_tolerance_m: 0.5   # the goal cell (1 m cells): robot centre within 0.5 m of its centre
on_collision: stop
seed: 3   # the first seed at which the traditional preset reaches the goal (docs/simulation.md, "Results")
moving_obstacles:
  - {name: sq1, shape: square, size: 0.3, motion: ping_pong, speed: [0.2, 0.5],
     waypoints: [[10.5, 17.5], [19.5, 17.5]], phase: random}
  - {name: sq2, shape: square, size: 0.3, motion: ping_pong, speed: [0.2, 0.5],
     waypoints: [[3.5, 7.5], [19.5, 7.5]], phase: random}
  - {name: sq3, shape: square, size: 0.3, motion: ping_pong, speed: [0.2, 0.5],
     waypoints: [[5.5, 0.4], [5.5, 11.5]], phase: random}
  - {name: sq4, shape: square, size: 0.3, motion: bounce, speed: [0.2, 0.5],
     position: [17.5, 11.5], heading_deg: random}
overrides:
  common:
    dwa: {safety: {safety_margin_m: 0.05}}
  improved:
    # The paper's own improved A* (the literal Eq. 3-8), as Table 5 used it; without
    # this line the preset plans with the physical-units reading (docs/search.md).
    global: {reading: paper}
# A variant of the file's own (docs/scenarios.md, "Variants"): `simulate --preset
# improved_no_prediction` runs the improved preset (with the overrides above) without
# the DWA's moving-obstacle prediction, the "no prediction" row of the DWA ablation.
variants:
  improved_no_prediction:
    base: improved
    dwa: {predict_moving: false}
