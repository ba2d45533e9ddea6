# Recovery on Nav2's depot map (data/third_party/ros/depot.yaml, 0.05 m cells;
# docs/simulation.md, "Recovery"): the parking robot drives from the open hall south
# through the 1.6 m gap between the first two pallet racks of the north row
# (x 16.2 .. 17.8, the racks y 4.8 .. 6.2) to a charging pose in the aisle between the
# rows. A pallet that is not in the map stands in the gap and leaves 0.45 m of it, less
# than the 0.5 m wide footprint needs; the short-range sensor (1.2 m) sees it only from
# inside the gap. Another way exists: around the west end of the row.
#
# NB: the planner inflates by 0.2 m only (fusion.inflation.radius_m; the automatic
# radius is 0.34 m), as a tuning that threads tight gaps would: it then takes the
# pallet gap, and after seeing the pallet the next rack gap east, which the rectangle
# cannot get through either. The DWA stops there and the re-plans return to the same
# gap; without recovery the episode ends stuck (no progress for 30 s). With recovery
# (fusion.recovery.enabled: the one option) the robot backs away, turns, blocks that
# gap in the planner's copy of the map and re-plans around the west end of the row:
#   chargenav simulate data/scenarios/ros/depot_doorway_blocked.yaml --trace t.json --figure f.png
# reaches the goal after one recovery (improved preset; without it: stuck).
name: ros_depot_doorway_blocked
description: >
  Nav2 depot map. Mecanum robot 0.6 x 0.5 m from (17.0, 9.0) facing south to
  (17.0, 4.2) facing east in the aisle; an unknown pallet (x 16.2 .. 17.35) narrows
  the rack gap to 0.45 m; sensor range 1.2 m; inflation 0.2 m; recovery on.
map: ../../third_party/ros/depot.yaml
start: {x: 17.0, y: 9.0, theta_deg: -90}
goal: {x: 17.0, y: 4.2, theta_deg: 0}
robot:
  kind: mecanum
  footprint: {shape: rectangle, length_m: 0.6, width_m: 0.5}
  velocity: {vx_min: -0.5, vx_max: 1.0, vy_max: 0.6, wz_max: 1.5}
  accel: {ax: 1.0, ay: 1.0, awz: 2.0}
  mecanum: {wheel_radius_m: 0.076, half_length_m: 0.25, half_width_m: 0.22}
  wheel_speed_max: 15
preset: improved
sensor: {range_m: 1.2}
control_period_s: 0.1
time_limit_s: 150
goal_tolerance_m: 0.1
goal_heading_tolerance_deg: 5
on_collision: stop
seed: 1
unknown_obstacles:
  - {name: pallet, box: [16.2, 4.9, 17.35, 6.1]}
overrides:
  common:
    dwa: {samples: {vx: 7, vy: 5, wz: 7}}
    fusion: {inflation: {radius_m: 0.2}, recovery: {enabled: true}}
  improved:
    smoothing: {collinear_nodes: merge}
