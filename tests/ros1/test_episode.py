"""A MoveBaseGoal sent through actionlib ends SUCCEEDED within the scenario's time limit;
the bag holds /cmd_vel and /plan and turns into a trace the viewer accepts; the robot's
final pose in the simulator is within the goal tolerance; the scan -> /cmd_vel latency is
measured (printed, not asserted). Arguments: SOURCE BUILD SCENARIO PARAMS RATE_FACTOR CLI
[MAP]: with MAP, the simulator publishes no /map and the navigation node loads MAP (~map)
and publishes it itself."""
import math
import os
import statistics
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ros1_harness as h  # noqa: E402


def run(source_dir, build_dir):
    scenario, params, rate, cli = sys.argv[3], sys.argv[4], float(sys.argv[5]), sys.argv[6]
    map_file = os.path.join(source_dir, sys.argv[7]) if len(sys.argv) > 7 else None
    name = os.path.splitext(os.path.basename(scenario))[0]
    bag = os.path.join(build_dir, "ros1_tests", "episode_" + name, "episode.bag")
    extra = dict(sim_map=False, map=map_file) if map_file else {}
    with h.Ros("episode_" + name, source_dir, build_dir, scenario, params, rate_factor=rate, bag=bag, **extra) as r:
        import rospy
        from geometry_msgs.msg import TwistStamped
        from nav_msgs.msg import Odometry
        from sensor_msgs.msg import LaserScan

        truth = h.Latest("/ground_truth/odom", Odometry)
        scans = h.Latest("/scan", LaserScan)
        causes = h.Latest("/chargenav/cmd_cause", TwistStamped)
        c = h.client(r)
        if map_file:
            import rosgraph

            pubs, _, _ = rosgraph.Master("/chargenav_test").getSystemState()
            map_pubs = [n for t, n in pubs if t == "/map"]
            assert map_pubs and map_pubs[0] == ["/chargenav"], "/map publishers: %s (expected the node, from ~map)" % map_pubs
        r.wait_for("the recorder to subscribe /plan and /cmd_vel",
                   lambda: h.subscribed("/plan", "/chargenav_record") and h.subscribed("/cmd_vel", "/chargenav_record"), 30)
        gx, gy, yaw = r.wait_for("the simulator's ~goal", lambda: rospy.get_param("/chargenav_sim/goal", None), 30)
        limit = float(rospy.get_param("/chargenav_sim/time_limit_s"))
        tol = float(rospy.get_param("/chargenav_sim/goal_tolerance_m"))
        t0 = rospy.get_rostime().to_sec()
        c.send_goal(h.goal_msg(gx, gy, yaw))
        r.wait_for("the goal to end", lambda: c.get_state() >= 2 and c.get_state() != 7, limit / rate * 1.5 + 30)
        t1 = rospy.get_rostime().to_sec()
        state, text = c.get_state(), c.get_goal_status_text()
        assert h.state_name(state) == "SUCCEEDED", "goal ended %s: %s" % (h.state_name(state), text)
        assert t1 - t0 <= limit, "took %.1f s of simulated time, over the limit %.0f s" % (t1 - t0, limit)
        time.sleep(0.5)
        p = truth.last.pose.pose.position
        d = math.hypot(p.x - gx, p.y - gy)
        assert d <= tol, "final simulated pose (%.3f, %.3f) is %.3f m from the goal, tolerance %.2f" % (p.x, p.y, d, tol)
        # Latency: the stamp of each scan -> the arrival of the command computed from it
        # (chargenav/cmd_cause carries the scan's stamp), in simulated time, and the wall
        # time from the scan's arrival to the command's.
        arrival = {round(m.header.stamp.to_sec(), 6): w for _, w, m in scans.msgs}
        sim_ms, wall_ms = [], []
        for ts, w, m in causes.msgs:
            s = round(m.header.stamp.to_sec(), 6)
            sim_ms.append(1000.0 * (ts - s))
            if s in arrival:
                wall_ms.append(1000.0 * (w - arrival[s]))
        print("%s: SUCCEEDED in %.1f s simulated (%s), final distance %.3f m" % (name, t1 - t0, text, d))
        for label, v in (("sim", sim_ms), ("wall", wall_ms)):
            if v:
                v.sort()
                print("latency scan stamp -> cmd_vel (%s time, ms, rate factor %.1f): median %.1f, p99 %.1f, n %d" % (
                    label, rate, statistics.median(v), v[min(len(v) - 1, int(0.99 * len(v)))], len(v)))
    # After the recorder closed the bag (SIGINT in the harness).
    import rosbag

    topics = {}
    with rosbag.Bag(bag) as b:
        for t, info in b.get_type_and_topic_info().topics.items():
            topics[t] = info.message_count
    for t in ("/cmd_vel", "/plan"):
        assert topics.get(t, 0) > 0, "the bag holds no %s (topics: %s)" % (t, topics)
    trace = bag[:-4] + ".trace.json"
    subprocess.run([sys.executable, os.path.join(source_dir, "ros1", "scripts", "chargenav_bag_to_trace.py"), bag, trace,
                    "--params", os.path.join(source_dir, params)], check=True)
    import json

    with open(trace) as f:
        t = json.load(f)
    import yaml

    with open(os.path.join(source_dir, params)) as f:
        want = yaml.safe_load(f)["robot"]["footprint"]
    fp = t["scenario"]["robot"]["footprint"]  # the params' footprint, drawn as the robot
    for k in ("shape", "radius_m", "length_m", "width_m"):
        assert fp.get(k) == want.get(k), (k, fp, want)
    # The message's float32 resolution back as the map file's decimal.
    assert t["map"]["resolution"] in (0.05, 0.1, 1.0), t["map"]["resolution"]
    html = bag[:-4] + ".html"
    out = subprocess.run([cli, "viewer", trace, html], capture_output=True, text=True)
    assert out.returncode == 0, "chargenav viewer refused the bag's trace: " + out.stderr
    assert os.path.getsize(html) > 1000


h.main(run)
