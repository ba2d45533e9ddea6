"""A new goal while driving preempts the old one (PREEMPTED, the new one ACTIVE and
planned); a cancel stops the robot: a zero /cmd_vel within one control cycle, and no
other command after it. Arguments: SOURCE BUILD."""
import math
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ros1_harness as h  # noqa: E402

PERIOD = 0.1  # ros1/params/tb3_sandbox.yaml control_period_s


def moving(cmds):
    m = cmds.last
    return m is not None and abs(m.linear.x) + abs(m.linear.y) + abs(m.angular.z) > 0.05


def run(source_dir, build_dir):
    with h.Ros("preempt_cancel", source_dir, build_dir, "data/scenarios/ros/tb3_sandbox.yaml",
               "ros1/params/tb3_sandbox.yaml", rate_factor=2) as r:
        import rospy
        from geometry_msgs.msg import Twist
        from nav_msgs.msg import Path

        cmds = h.Latest("/cmd_vel", Twist)
        plans = h.Latest("/plan", Path)
        c1 = h.client(r)
        gx, gy, gyaw = r.wait_for("the simulator's ~goal", lambda: rospy.get_param("/chargenav_sim/goal", None), 30)
        sx, sy, _ = rospy.get_param("/chargenav_sim/start")
        c1.send_goal(h.goal_msg(gx, gy, gyaw))
        r.wait_for("the robot to drive to goal 1", lambda: moving(cmds), 30)
        # A second client's goal: actionlib preempts the first.
        c2 = h.client(r)
        n_plans = len(plans.msgs)
        c2.send_goal(h.goal_msg(sx, sy + 0.5, 0.0))
        r.wait_for("goal 1 to be preempted", lambda: c1.get_state() == 2, 20)  # PREEMPTED
        r.wait_for("goal 2 to be active with its own plan",
                   lambda: c2.get_state() == 1 and len(plans.msgs) > n_plans, 20)
        last = plans.last.poses[-1].pose.position
        assert math.hypot(last.x - sx, last.y - sy - 0.5) < 1e-6, "the new plan ends at (%.3f, %.3f)" % (last.x, last.y)
        r.wait_for("the robot to drive to goal 2", lambda: moving(cmds), 30)
        # Cancel: zero twist within one cycle, and nothing else after it.
        t_cancel = rospy.get_rostime().to_sec()
        n_before = len(cmds.msgs)
        c2.cancel_goal()
        r.wait_for("goal 2 to be preempted by the cancel", lambda: c2.get_state() == 2, 20)
        time.sleep(1.0)
        after = cmds.msgs[n_before:]
        assert after, "no /cmd_vel after the cancel"
        def is_zero(m):
            return m.linear.x == 0.0 and m.linear.y == 0.0 and m.angular.z == 0.0

        # NB: by arrival order, not by stamp: the simulated clock advances in steps, so
        # the last drive command before the cancel can arrive at the same simulated
        # instant as the zero twist that follows it on the same connection.
        first = next((i for i, (_, _, m) in enumerate(after) if is_zero(m)), None)
        assert first is not None, "no zero twist after the cancel"
        t_zero = after[first][0]
        assert t_zero - t_cancel <= PERIOD + 0.05, "the first zero twist came %.3f s after the cancel" % (t_zero - t_cancel)
        for t, _, m in after[first:]:
            assert is_zero(m), "a command %.3f s after the stop: %s" % (t - t_zero, m)
        print("preempted goal 1, cancel -> zero twist after %.3f s (simulated)" % (t_zero - t_cancel))


h.main(run)
