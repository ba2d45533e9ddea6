"""Shared set-up of the ROS 1 integration tests (CTest label ros1; docs/ros.md).

Each test is one script: it starts `roscore -p PORT` on a free port of 127.0.0.1 with a
private ROS_HOME and ROS_LOG_DIR under the build folder, then the simulator and the
navigation node through the launch file (ros1/launch/chargenav.launch, simulated time at
a rate factor), talks to them with rospy and actionlib, and kills every process it
started at the end, also on failure (each runs in its own process group).
"""
import contextlib
import math
import os
import shutil
import signal
import socket
import subprocess
import sys
import time


def descendants(pid):
    """Every process below `pid` (roslaunch starts its nodes in sessions of their own)."""
    children = {}
    for d in os.listdir("/proc"):
        if d.isdigit():
            try:
                with open("/proc/%s/stat" % d) as f:
                    ppid = int(f.read().rsplit(")", 1)[1].split()[1])
            except (OSError, ValueError, IndexError):
                continue
            children.setdefault(ppid, []).append(int(d))
    out, todo = [], [pid]
    while todo:
        for c in children.get(todo.pop(), []):
            out.append(c)
            todo.append(c)
    return out


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Ros:
    """roscore and the launch file; `with Ros(...) as r:` kills everything on exit."""

    def __init__(self, name, source_dir, build_dir, scenario, params, **launch_args):
        self.source_dir = source_dir
        self.work = os.path.join(build_dir, "ros1_tests", name)
        shutil.rmtree(self.work, ignore_errors=True)
        os.makedirs(self.work)
        self.port = free_port()
        self.env = dict(os.environ)
        self.env.update(
            ROS_MASTER_URI="http://127.0.0.1:%d" % self.port,
            ROS_HOSTNAME="127.0.0.1",
            ROS_HOME=os.path.join(self.work, "ros_home"),
            ROS_LOG_DIR=os.path.join(self.work, "log"),
            ROS_PACKAGE_PATH=os.path.join(build_dir, "ros1") + ":/usr/share",
        )
        os.environ.update({k: self.env[k] for k in ("ROS_MASTER_URI", "ROS_HOSTNAME", "ROS_HOME", "ROS_LOG_DIR")})
        self.args = dict(scenario=os.path.join(source_dir, scenario), params=os.path.join(source_dir, params))
        self.args.update({k: str(v).lower() if isinstance(v, bool) else str(v) for k, v in launch_args.items()})
        self.procs = []

    def _start(self, argv, log):
        f = open(os.path.join(self.work, log), "w")
        p = subprocess.Popen(argv, env=self.env, stdout=f, stderr=subprocess.STDOUT, start_new_session=True)
        self.procs.append((p, f))
        return p

    def log(self, name):
        with open(os.path.join(self.work, name)) as f:
            return f.read()

    def __enter__(self):
        self._start(["roscore", "-p", str(self.port)], "roscore.log")
        import rosgraph

        deadline = time.time() + 30
        while not rosgraph.is_master_online(self.env["ROS_MASTER_URI"]):
            if time.time() > deadline:
                raise RuntimeError("roscore did not come up on port %d:\n%s" % (self.port, self.log("roscore.log")))
            time.sleep(0.2)
        # NB: before rospy.init_node, which reads it once: the test's clock is the simulator's.
        rosgraph.Master("/chargenav_test").setParam("/use_sim_time", True)
        launch = os.path.join(self.source_dir, "ros1", "launch", "chargenav.launch")
        self._start(["roslaunch", launch] + ["%s:=%s" % kv for kv in self.args.items()], "launch.log")
        import rospy

        rospy.init_node("chargenav_test", anonymous=True, disable_signals=True)
        return self

    def __exit__(self, *exc):
        # NB: SIGINT first (roslaunch stops its nodes and rosbag closes its bag), then
        # SIGKILL to every process group that is left.
        with contextlib.suppress(Exception):
            import rospy

            rospy.signal_shutdown("test done")
        below = []
        for p, _ in reversed(self.procs):
            below += descendants(p.pid)
            with contextlib.suppress(ProcessLookupError):
                os.killpg(p.pid, signal.SIGINT)
            with contextlib.suppress(subprocess.TimeoutExpired):
                p.wait(15)
        for p, f in reversed(self.procs):
            with contextlib.suppress(ProcessLookupError):
                os.killpg(p.pid, signal.SIGKILL)
            p.wait()
            f.close()
        for pid in below:  # anything roslaunch or roscore left behind
            with contextlib.suppress(ProcessLookupError, PermissionError):
                os.kill(pid, signal.SIGKILL)
        return False

    def wait_for(self, what, predicate, timeout_wall_s):
        """Polls `predicate` until true (returns its value) or fails naming `what`."""
        deadline = time.time() + timeout_wall_s
        while time.time() < deadline:
            v = predicate()
            if v:
                return v
            time.sleep(0.05)
        raise AssertionError("timed out (%.0f s) waiting for %s; launch log:\n%s" % (timeout_wall_s, what, self.log("launch.log")[-4000:]))


def subscribed(topic, node):
    """True when `node` subscribes `topic` (the master's system state)."""
    import rosgraph

    _, subs, _ = rosgraph.Master("/chargenav_test").getSystemState()
    return any(t == topic and node in nodes for t, nodes in subs)


def goal_msg(x, y, yaw=0.0):
    from move_base_msgs.msg import MoveBaseGoal

    g = MoveBaseGoal()
    g.target_pose.header.frame_id = "map"
    g.target_pose.pose.position.x = x
    g.target_pose.pose.position.y = y
    g.target_pose.pose.orientation.z = math.sin(yaw / 2)
    g.target_pose.pose.orientation.w = math.cos(yaw / 2)
    return g


def client(r, timeout_wall_s=30):
    import actionlib
    from move_base_msgs.msg import MoveBaseAction

    c = actionlib.SimpleActionClient("move_base", MoveBaseAction)
    r.wait_for("the move_base action server", lambda: c.wait_for_server(rospy_duration(0.5)), timeout_wall_s)
    return c


def rospy_duration(s):
    import rospy

    return rospy.Duration(s)


class Latest:
    """Subscribes `topic` and keeps every message with the simulated time it arrived."""

    def __init__(self, topic, cls):
        import rospy

        self.msgs = []
        self.sub = rospy.Subscriber(topic, cls, self._cb, queue_size=100)

    def _cb(self, m):
        import rospy

        self.msgs.append((rospy.get_rostime().to_sec(), time.time(), m))

    @property
    def last(self):
        return self.msgs[-1][2] if self.msgs else None


def state_name(s):
    from actionlib_msgs.msg import GoalStatus

    for k, v in GoalStatus.__dict__.items():
        if k.isupper() and v == s:
            return k
    return str(s)


def main(test):
    """Runs `test(source_dir, build_dir)`; exit 0 on success, 1 with the reason."""
    source_dir, build_dir = sys.argv[1], sys.argv[2]
    try:
        test(source_dir, build_dir)
    except AssertionError as e:
        print("FAIL:", e)
        sys.exit(1)
    print("PASS")
