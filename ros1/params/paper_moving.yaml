# chargenav_ros1_node's parameters for data/scenarios/paper_moving.yaml (docs/ros.md):
# the declared option names of the scenario file, nested as rosparam reads them
# (robot/footprint/radius_m is the scenario's robot.footprint.radius_m).
preset: improved
control_period_s: 0.1
goal_tolerance_m: 0.5
robot:
  kind: mecanum
  footprint: {shape: circle, radius_m: 0.25}
  velocity: {vx_min: -0.3, vx_max: 1.0, vy_max: 0.6, wz_max: 1.5}
  accel: {ax: 1.0, ay: 1.0, awz: 2.0}
dwa: {safety: {safety_margin_m: 0.05}}
global: {reading: paper}
time_limit_s: 150     # the scenario's
# The remedy of the realistic level (docs/simulation.md, "Realism"): the recovery behaviours.
fusion:
  recovery: {enabled: true}
  replan: {mode: background}  # the node's default, stated (docs/ros.md): a re-plan never holds up a cycle
