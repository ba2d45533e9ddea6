# Zhu & Chen (Electronics 2025), section 5.2, Figure 8: the fused planner meeting
# static obstacles missing from the map it planned on ("unknown obstacles").
# Reconstructed on the paper-style 20x20 map (maps/paper_fusion_20x20.txt;
# docs/scenarios.md): three unknown blocks sit across the gaps both presets' global
# paths use, so each forces a re-plan when the robot's sensor sees it.
name: paper_unknown
description: >
  Paper Fig. 8 reconstruction: 20x20 grid (1 m cells), start paper (18,19), goal
  paper (3,1), three unknown obstacle blocks on the planned routes, Mecanum robot
  (disc of radius 0.25 m), sensor range 2.5 m.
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
sensor: {range_m: 2.5}
control_period_s: 0.1
time_limit_s: 150
goal_tolerance_m: 0.5   # the goal cell (1 m cells)
on_collision: stop
seed: 1
unknown_obstacles:
  - {name: gap_north, cells: [14, 15, 15, 15]}   # the 2-cell gap both routes take first
  - {name: gap_centre, cells: [11, 9, 12, 9]}    # the improved route's corridor x = 11.5
  - {name: bar_west, cells: [3, 5, 5, 5]}        # the traditional route's leg x = 4.5
overrides:
  common:
    dwa: {safety: {safety_margin_m: 0.05}}
  improved:
    # The paper's own improved A* (the literal Eq. 3-8), as Table 5 used it; without
    # this line the preset plans with the physical-units reading (docs/search.md).
    global: {reading: paper}
