#!/usr/bin/env python3
"""The ways a user starts the node: `roslaunch skelgraph skelgraph_headless.launch` and
`rosrun skelgraph skelgraph_node` with the built package on ROS_PACKAGE_PATH, each building a
generated maze; skelgraph.launch (with RViz) is checked to parse and to name both nodes.
"""

import subprocess
import time

from ros_harness import RosWorld, check, generate_maze, parse_args, run_test, wait_until

ARGS = parse_args()

import rospy  # noqa: E402
from skelgraph.msg import SkeletonGraph  # noqa: E402


def wait_for_graph(topic):
    graphs = []
    subscriber = rospy.Subscriber(topic, SkeletonGraph, graphs.append)
    wait_until(lambda: graphs, 60, "the latched graph on " + topic)
    subscriber.unregister()
    return graphs[-1]


def main():
    started = time.monotonic()
    with RosWorld() as world:
        package_path = {"ROS_PACKAGE_PATH": ARGS.package_dir}
        world.env.update(package_path)
        nodes = subprocess.run(["roslaunch", "--nodes", "skelgraph", "skelgraph.launch"],
                               env=world.env, check=True, capture_output=True, text=True)
        check(nodes.stdout.split() == ["/skelgraph", "/rviz"],
              "skelgraph.launch starts %r" % nodes.stdout.split())

        map_path = world.path("maze.pcd")
        generate_maze(ARGS.cli, map_path, size=12)
        world.start(["roslaunch", "skelgraph", "skelgraph_headless.launch",
                     "map_file:=" + map_path, "preset:=maze"], "roslaunch.log")
        rospy.init_node("skelgraph_launch_test", anonymous=True, disable_signals=True)
        launched = wait_for_graph("/skelgraph/graph")
        check(launched.stats.nodes > 0 and launched.stats.preset == "maze", str(launched.stats))

        world.start(["rosrun", "skelgraph", "skelgraph_node", "__name:=by_rosrun",
                     "_map_file:=" + map_path, "_preset:=maze"], "rosrun.log")
        by_rosrun = wait_for_graph("/by_rosrun/graph")
        check(len(by_rosrun.vertices) == len(launched.vertices),
              "rosrun and roslaunch built different graphs")
        print("roslaunch and rosrun: %d vertices each" % len(launched.vertices))
    print("ros_launch test passed in %.1f s" % (time.monotonic() - started))


if __name__ == "__main__":
    run_test(main)
