"""A goal inside an obstacle or off the map is ABORTED with a message naming why, and
the robot does not move. Arguments: SOURCE BUILD."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ros1_harness as h  # noqa: E402


def run(source_dir, build_dir):
    with h.Ros("abort", source_dir, build_dir, "data/scenarios/paper_moving.yaml", "ros1/params/paper_moving.yaml",
               rate_factor=2) as r:
        import rospy
        from geometry_msgs.msg import Twist
        from nav_msgs.msg import OccupancyGrid

        m = rospy.wait_for_message("/map", OccupancyGrid, timeout=30)
        w, res, o = m.info.width, m.info.resolution, m.info.origin.position
        occupied = [i for i, v in enumerate(m.data) if v == 100]
        assert occupied, "the map has no obstacle"
        i = occupied[len(occupied) // 2]
        inside = (o.x + (i % w + 0.5) * res, o.y + (i // w + 0.5) * res)
        off = (o.x - 5.0, o.y + 2.0)
        cmds = h.Latest("/cmd_vel", Twist)
        c = h.client(r)
        for point, why in ((inside, "is occupied"), (off, "is outside")):
            c.send_goal(h.goal_msg(*point))
            r.wait_for("the goal at (%.2f, %.2f) to end" % point, lambda: c.get_state() not in (0, 1), 20)
            state, text = h.state_name(c.get_state()), c.get_goal_status_text()
            assert state == "ABORTED", "goal (%.2f, %.2f): %s (%s)" % (point + (state, text))
            assert why in text and "goal (" in text, "goal (%.2f, %.2f): the message does not say why: %r" % (point + (text,))
            print("goal (%.2f, %.2f): ABORTED: %s" % (point + (text,)))
        assert all(x.linear.x == 0 and x.linear.y == 0 and x.angular.z == 0 for _, _, x in cmds.msgs), "the robot was commanded"


h.main(run)
