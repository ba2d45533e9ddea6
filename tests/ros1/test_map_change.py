"""A changed /map is taken on the next plan: a goal's plan crosses some cells; a new
/map with those cells blocked is published (latched, by the test); the next goal's plan
avoids them. Arguments: SOURCE BUILD."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ros1_harness as h  # noqa: E402


def run(source_dir, build_dir):
    with h.Ros("map_change", source_dir, build_dir, "data/scenarios/paper_moving.yaml", "ros1/params/paper_moving.yaml",
               rate_factor=2) as r:
        import rospy
        from nav_msgs.msg import OccupancyGrid, Path
        from rosgraph_msgs.msg import Log

        logs = h.Latest("/rosout", Log)
        plans = h.Latest("/plan", Path)
        m = rospy.wait_for_message("/map", OccupancyGrid, timeout=30)
        w, res, o = m.info.width, m.info.resolution, m.info.origin.position
        cell = lambda x, y: (int((x - o.x) // res), int((y - o.y) // res))  # noqa: E731
        c = h.client(r)
        gx, gy, gyaw = r.wait_for("the simulator's ~goal", lambda: rospy.get_param("/chargenav_sim/goal", None), 30)
        c.send_goal(h.goal_msg(gx, gy, gyaw))
        r.wait_for("the first plan", lambda: plans.msgs, 20)
        p1 = [(q.pose.position.x, q.pose.position.y) for q in plans.last.poses]
        c.cancel_goal()
        r.wait_for("the cancel", lambda: c.get_state() == 2, 20)
        # Block the cells of the first plan's middle third (and their neighbours across it).
        n = len(p1)
        blocked = set()
        for x, y in p1[n // 3: 2 * n // 3]:
            cx, cy = cell(x, y)
            blocked |= {(cx, cy)}
        new = OccupancyGrid()
        new.header.frame_id, new.info = "map", m.info
        data = list(m.data)
        for cx, cy in blocked:
            data[cy * w + cx] = 100
        new.data = data
        n_logs = len(logs.msgs)
        pub = rospy.Publisher("/map", OccupancyGrid, queue_size=1, latch=True)
        pub.publish(new)
        r.wait_for("the node to take the new /map",
                   lambda: any("new /map from /chargenav_test" in x.msg for _, _, x in logs.msgs[n_logs:]), 20)
        n_plans = len(plans.msgs)
        c.send_goal(h.goal_msg(gx, gy, gyaw))
        r.wait_for("the second plan", lambda: len(plans.msgs) > n_plans, 20)
        p2 = [(q.pose.position.x, q.pose.position.y) for q in plans.last.poses]
        crossing = [p for p in p2 if cell(*p) in blocked]
        assert not crossing, "the plan after the new /map still crosses %d of its blocked cells, e.g. %s" % (
            len(crossing), crossing[:3])
        print("first plan: %d points through %d cells, blocked in the new /map; second plan: %d points, none in them"
              % (n, len(blocked), len(p2)))
        c.cancel_goal()


h.main(run)
