"""A missing transform makes the node wait and say what it waits for: without the
simulator's map -> odom, a goal is accepted, no command is sent and the node logs
"waiting for the transform map -> odom"; once the test publishes map -> odom itself, the
robot drives. Arguments: SOURCE BUILD."""
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ros1_harness as h  # noqa: E402


def run(source_dir, build_dir):
    with h.Ros("missing_transform", source_dir, build_dir, "data/scenarios/ros/tb3_sandbox.yaml",
               "ros1/params/tb3_sandbox.yaml", rate_factor=2, publish_map_odom=False) as r:
        import rospy
        from geometry_msgs.msg import TransformStamped, Twist
        from rosgraph_msgs.msg import Log
        from tf2_msgs.msg import TFMessage

        logs = h.Latest("/rosout", Log)
        cmds = h.Latest("/cmd_vel", Twist)
        c = h.client(r)
        gx, gy, gyaw = r.wait_for("the simulator's ~goal", lambda: rospy.get_param("/chargenav_sim/goal", None), 30)
        c.send_goal(h.goal_msg(gx, gy, gyaw))
        said = r.wait_for("the node to say it waits for map -> odom",
                          lambda: [m.msg for _, _, m in logs.msgs if "waiting for the transform map -> odom" in m.msg], 30)
        time.sleep(1.0)
        assert c.get_state() in (0, 1), "the goal ended while waiting: %s" % h.state_name(c.get_state())
        assert not cmds.msgs, "a command was sent without the transform"
        print("node said:", said[0])
        # The localisation arrives: map -> odom (the odom frame starts at the start pose).
        sx, sy, syaw = rospy.get_param("/chargenav_sim/start")
        import math

        pub = rospy.Publisher("/tf_static", TFMessage, queue_size=1, latch=True)
        t = TransformStamped()
        t.header.stamp = rospy.get_rostime()
        t.header.frame_id, t.child_frame_id = "map", "odom"
        t.transform.translation.x, t.transform.translation.y = sx, sy
        t.transform.rotation.z, t.transform.rotation.w = math.sin(syaw / 2), math.cos(syaw / 2)
        pub.publish(TFMessage([t]))
        r.wait_for("the robot to drive once map -> odom is there",
                   lambda: any(abs(m.linear.x) + abs(m.linear.y) + abs(m.angular.z) > 0 for _, _, m in cmds.msgs), 30)
        c.cancel_goal()


h.main(run)
