#!/usr/bin/python3
"""chargenav_bag_to_trace.py BAG TRACE.json: a bag of a robot's episode as a chargenav
trace that `chargenav viewer TRACE.json replay.html` replays (docs/ros.md, "Bags").

Reads /map (the last OccupancyGrid: blocked above 65, unknown -1 drawn blocked), the
robot's pose (/ground_truth/odom when the bag has it, the simulator's truth; else /odom
through the map -> odom transform of /tf_static, or as it is), /cmd_vel (each step's
command), /plan (every global plan), /move_base/goal and /move_base_simple/goal (the
goal). One step per pose message, at most every --step seconds (default 0.1 s).
With --params PARAMS.yaml (the navigation node's parameters) the robot's footprint
(`robot.footprint`, or `robot_radius_m`) is drawn; without it the viewer draws a disc.
Exit 1 with a message naming what is missing (no /map, no pose) or unreadable.
Uses Debian's python3-rosbag; no roscore needed.
"""
import argparse
import json
import math
import os
import sys
import tempfile


def yaw_of(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def map_json(m):
    w, h, res = m.info.width, m.info.height, m.info.resolution
    rows = []
    for r in range(h - 1, -1, -1):  # the trace's rows are top row first; ROS's row 0 is the bottom
        line = m.data[r * w:(r + 1) * w]
        rows.append("".join("#" if (v > 65 or v < 0) else "." for v in line))
    o = m.info.origin.position
    # NB: the message's resolution is a float32 (0.05 reads 0.05000000074505806): the
    # shortest decimal a float32 holds is the map file's own value.
    res = float("%.7g" % res)
    return {"width": w, "height": h, "resolution": res, "origin": [o.x, o.y], "rows": rows}


def read_bag(path, step_s):
    import rosbag

    grid, plans, goal, cmd, steps, start = None, [], None, [0.0, 0.0, 0.0], [], None
    with rosbag.Bag(path) as bag:
        topics = bag.get_type_and_topic_info().topics
        pose_topic = "/ground_truth/odom" if "/ground_truth/odom" in topics else "/odom"
        for topic, m, t in bag.read_messages():
            ts = t.to_sec()
            if topic == "/map":
                grid = m
            elif topic == "/plan":
                plans.append({"t": ts, "reason": "plan", "found": True,
                              "path": [[p.pose.position.x, p.pose.position.y] for p in m.poses]})
            elif topic == "/move_base/goal":
                goal = m.goal.target_pose.pose.position
            elif topic == "/move_base_simple/goal":
                goal = m.pose.position
            elif topic == "/cmd_vel":
                cmd = [m.linear.x, m.linear.y, m.angular.z]
            elif topic == pose_topic:
                ts = m.header.stamp.to_sec() or ts
                p = m.pose.pose
                pose = [p.position.x, p.position.y, yaw_of(p.orientation)]
                tw = m.twist.twist
                if start is None:
                    start = pose
                if not steps or ts - steps[-1]["t"] >= step_s - 1e-9:
                    steps.append({"t": ts, "pose": pose, "twist": [tw.linear.x, tw.linear.y, tw.angular.z],
                                  "command": list(cmd)})
    return grid, plans, goal, steps, start, pose_topic


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("bag")
    ap.add_argument("trace")
    ap.add_argument("--step", type=float, default=0.1, help="seconds between steps (default 0.1)")
    ap.add_argument("--params", help="the navigation node's parameter YAML: the robot's footprint")
    a = ap.parse_args()
    try:
        grid, plans, goal, steps, start, pose_topic = read_bag(a.bag, a.step)
    except Exception as e:  # rosbag's errors: a missing, truncated or foreign file
        print("%s: not a readable bag: %s" % (a.bag, e), file=sys.stderr)
        return 1
    if grid is None:
        print("%s: no /map in the bag (record /map: it is latched)" % a.bag, file=sys.stderr)
        return 1
    if not steps:
        print("%s: no pose in the bag (expected %s)" % (a.bag, pose_topic), file=sys.stderr)
        return 1
    steps.sort(key=lambda s: s["t"])
    t0 = steps[0]["t"]
    for s in steps:
        s["t"] -= t0
    for p in plans:
        p["t"] = max(0.0, p["t"] - t0)
    scenario = {"name": os.path.basename(a.bag), "start": start[:2]}
    if goal is not None:
        scenario["goal"] = [goal.x, goal.y]
    if a.params:
        try:
            import yaml
            with open(a.params) as f:
                params = yaml.safe_load(f) or {}
        except (OSError, yaml.YAMLError) as e:
            print("%s: not a readable parameter file: %s" % (a.params, e), file=sys.stderr)
            return 1
        footprint = (params.get("robot") or {}).get("footprint")
        if params.get("robot_radius_m", 0) > 0:
            footprint = {"shape": "circle", "radius_m": params["robot_radius_m"]}
        if isinstance(footprint, dict):
            scenario["robot"] = {"footprint": {k: v for k, v in footprint.items()
                                               if k in ("shape", "radius_m", "length_m", "width_m")}}
    trace = {"source": "rosbag " + os.path.basename(a.bag), "map": map_json(grid), "scenario": scenario,
             "global_paths": plans, "steps": steps,
             "final": {"t": steps[-1]["t"], "pose": steps[-1]["pose"], "twist": steps[-1]["twist"]}}
    # Atomically: a temporary file beside the target, then a rename.
    d = os.path.dirname(os.path.abspath(a.trace))
    fd, tmp = tempfile.mkstemp(prefix=os.path.basename(a.trace) + ".tmp.", dir=d)
    try:
        with os.fdopen(fd, "w") as f:
            json.dump(trace, f)
            f.write("\n")
        os.replace(tmp, a.trace)
    except BaseException:
        os.unlink(tmp)
        raise
    print("%s: %d steps, %d plans -> %s" % (a.bag, len(steps), len(plans), a.trace))
    return 0


if __name__ == "__main__":
    sys.exit(main())
