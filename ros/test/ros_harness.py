"""A real ROS master on a free port and the real skelgraph node, for the tests in this folder.

Each test script gets its own master (rosmaster --core -p <free port>), its own ROS_HOME and
log folder in a temporary directory, and kills everything it started when it ends, so tests
can run side by side and leave nothing behind.
"""

import argparse
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time


def parse_args():
    parser = argparse.ArgumentParser()
    parser.add_argument("--node", required=True, help="the skelgraph_node binary")
    parser.add_argument("--cli", required=True, help="the skelgraph command-line tool")
    parser.add_argument("--messages", required=True,
                        help="folder holding the generated Python package skelgraph.msg")
    parser.add_argument("--package-dir", required=True,
                        help="the built ROS package (package.xml, launch/, the node)")
    args = parser.parse_args()
    sys.path.insert(0, args.messages)
    return args


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def check(condition, message):
    if not condition:
        raise AssertionError(message)


def run_test(main):
    """Runs a test script's main: a failed check prints one line and exits 1."""
    try:
        main()
    except AssertionError as e:
        print("FAILED: %s" % e)
        sys.exit(1)


def wait_until(condition, timeout, what):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if condition():
            return
        time.sleep(0.1)
    raise AssertionError("timed out after %.0f s waiting for %s" % (timeout, what))


def stop(process, timeout=10):
    """SIGINT first (roscpp and roslaunch shut down cleanly on it), then SIGKILL."""
    if process is None or process.poll() is not None:
        return
    os.killpg(process.pid, signal.SIGINT)
    try:
        process.wait(timeout)
    except subprocess.TimeoutExpired:
        os.killpg(process.pid, signal.SIGKILL)
        process.wait()


class RosWorld:
    """A temporary folder, a master, and the processes started in them (stopped on exit)."""

    def __enter__(self):
        self.dir = tempfile.mkdtemp(prefix="skelgraph_ros_test_")
        port = free_port()
        self.env = dict(os.environ)
        self.env.update({
            "ROS_MASTER_URI": "http://127.0.0.1:%d" % port,
            "ROS_HOSTNAME": "127.0.0.1",
            "ROS_HOME": os.path.join(self.dir, "ros_home"),
            "ROS_LOG_DIR": os.path.join(self.dir, "log"),
        })
        # rospy in this process reads the same variables.
        os.environ.update({k: self.env[k] for k in
                           ("ROS_MASTER_URI", "ROS_HOSTNAME", "ROS_HOME", "ROS_LOG_DIR")})
        self.processes = []
        self.master = self.start(["rosmaster", "--core", "-p", str(port)], "master.log")
        import rosgraph
        wait_until(lambda: rosgraph.is_master_online(), 20, "the master on port %d" % port)
        return self

    def start(self, command, log_name, extra_env=None):
        env = dict(self.env)
        env.update(extra_env or {})
        log = open(os.path.join(self.dir, log_name), "w")
        process = subprocess.Popen(command, env=env, stdout=log, stderr=subprocess.STDOUT,
                                   start_new_session=True)
        process.log_path = log.name
        self.processes.append(process)
        return process

    def log(self, process):
        with open(process.log_path) as f:
            return f.read()

    def path(self, name):
        return os.path.join(self.dir, name)

    def __exit__(self, kind, value, traceback):
        if kind is not None:
            for process in self.processes[1:]:
                print("---- %s ----\n%s" % (process.args[0], self.log(process)[-4000:]))
        try:
            import rospy
            rospy.signal_shutdown("test done")
        except Exception:
            pass
        for process in reversed(self.processes):
            stop(process)
        shutil.rmtree(self.dir, ignore_errors=True)
        return False


def generate_maze(cli, path, size=20):
    subprocess.run([cli, "gen", "maze", "--size", str(size), "-o", path], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def read_pcd_xyz(path):
    """The points of a binary x/y/z float PCD as the CLI writes it (savePcd)."""
    import numpy as np
    with open(path, "rb") as f:
        data = f.read()
    marker = b"DATA binary\n"
    start = data.index(marker) + len(marker)
    return np.frombuffer(data[start:], dtype="<f4").reshape(-1, 3)


def xyz_cloud(points, frame_id):
    """An unorganised float32 x/y/z sensor_msgs/PointCloud2 (the common layout) of an (N, 3)
    numpy array."""
    import rospy
    from sensor_msgs.msg import PointCloud2, PointField
    msg = PointCloud2()
    msg.header.frame_id = frame_id
    msg.header.stamp = rospy.Time.now()
    msg.height, msg.width = 1, len(points)
    msg.fields = [PointField(name, 4 * i, PointField.FLOAT32, 1)
                  for i, name in enumerate("xyz")]
    msg.is_bigendian = False
    msg.point_step = 12
    msg.row_step = 12 * len(points)
    msg.is_dense = True
    msg.data = points.astype("<f4").tobytes()
    return msg
