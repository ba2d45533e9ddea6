# chargenav_ros1_node's parameters for data/scenarios/ros/tb3_sandbox.yaml (docs/ros.md).
preset: improved
control_period_s: 0.1
goal_tolerance_m: 0.1
goal_heading: true
goal_heading_tolerance_deg: 5
robot:
  kind: mecanum
  footprint: {shape: rectangle, length_m: 0.6, width_m: 0.5, covering_circles: 3}
  velocity: {vx_min: -0.5, vx_max: 1.0, vy_max: 0.6, wz_max: 1.5}
  accel: {ax: 1.0, ay: 1.0, awz: 2.0}
  mecanum: {wheel_radius_m: 0.076, half_length_m: 0.25, half_width_m: 0.22}
  wheel_speed_max: 15
# The scenario's overrides (common, then improved).
dwa:
  samples: {vx: 7, vy: 5, wz: 7}
  align: {enabled: true}
  critics: {align: {weight: 0.2}}
  stand_still: {only_when_blocked: true}
  escape: {enabled: true}
smoothing: {collinear_nodes: merge}
time_limit_s: 90      # the scenario's
fusion:
  inflation: {radius_m: 0.304}
  recovery: {enabled: true}
