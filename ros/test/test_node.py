#!/usr/bin/env python3
"""The skelgraph node against a real master, with real messages: builds a generated maze from
its file (same vertex count as the library's build of that file), plans on it, refuses what it
cannot answer and keeps running, rebuilds from a PointCloud2 on the map topic, saves, answers
from the last graph while a new one builds; a second node refuses a map beyond its memory
limit and still answers.
"""

import json
import os
import struct
import subprocess
import sys
import time

from ros_harness import RosWorld, generate_maze, parse_args, read_pcd_xyz, wait_until

ARGS = parse_args()

import rospy  # noqa: E402 (after parse_args put the generated messages on the path)
from geometry_msgs.msg import Point  # noqa: E402
from nav_msgs.srv import GetPlan, GetPlanRequest  # noqa: E402
from sensor_msgs.msg import PointCloud2, PointField  # noqa: E402
from skelgraph.msg import SkeletonGraph  # noqa: E402
from std_srvs.srv import Trigger  # noqa: E402
from visualization_msgs.msg import MarkerArray  # noqa: E402

PRESET = "maze"


def check(condition, message):
    if not condition:
        raise AssertionError(message)


def reference_vertex_count(world, map_path):
    """What the library builds from the same file with the same preset (the CLI's build)."""
    out = world.path("reference.json")
    subprocess.run([ARGS.cli, "build", map_path, "-o", out, "--preset", PRESET, "--no-timings"],
                   check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(out) as f:
        return len(json.load(f)["vertices"])


def check_graph(graph, expected_vertices):
    s = graph.stats
    check(s.nodes > 0 and s.edges > 0, "empty graph: %s" % s)
    check(len(graph.vertices) == s.nodes + s.gates, "vertex counts disagree")
    check(len(graph.edges) == s.edges, "edge counts disagree")
    check(len(graph.vertices) == expected_vertices,
          "%d vertices, the library's build of the same map has %d"
          % (len(graph.vertices), expected_vertices))
    check(all(e.source < e.target < len(graph.vertices) for e in graph.edges),
          "an edge names no vertex")
    check(s.map_points > 0 and s.build_time_s > 0, "no map points or build time: %s" % s)
    check(graph.header.frame_id == "map", "frame %r" % graph.header.frame_id)


def components(graph):
    parent = list(range(len(graph.vertices)))

    def root(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for e in graph.edges:
        parent[root(e.source)] = root(e.target)
    return [root(i) for i in range(len(graph.vertices))]


def far_apart_vertices(graph):
    """Two nodes of the largest component, far apart: a query with a real path."""
    comp = components(graph)
    largest = max(set(comp), key=comp.count)
    ids = [i for i, v in enumerate(graph.vertices)
           if comp[i] == largest and v.kind == v.NODE]
    a = ids[0]
    pa = graph.vertices[a].position

    def dist(i):
        p = graph.vertices[i].position
        return (p.x - pa.x) ** 2 + (p.y - pa.y) ** 2 + (p.z - pa.z) ** 2

    return pa, graph.vertices[max(ids, key=dist)].position


def request(start, goal):
    req = GetPlanRequest()
    for pose, p in ((req.start, start), (req.goal, goal)):
        pose.header.frame_id = "map"
        pose.pose.position.x, pose.pose.position.y, pose.pose.position.z = p.x, p.y, p.z
        pose.pose.orientation.w = 1
    return req


def same_point(pose, p):
    q = pose.pose.position
    return abs(q.x - p.x) < 1e-6 and abs(q.y - p.y) < 1e-6 and abs(q.z - p.z) < 1e-6


def obstacle_point(points, graph):
    """A map point inside the graph's bounds, halfway up: the start of a plan in collision."""
    lo, hi = graph.stats.bounds_min, graph.stats.bounds_max
    mid_z = 0.5 * (lo.z + hi.z)
    for x, y, z in points:
        if lo.x < x < hi.x and lo.y < y < hi.y and abs(z - mid_z) < 0.3:
            return Point(float(x), float(y), float(z))
    raise AssertionError("no map point halfway up inside the bounds")


def organised_cloud(points, frame_id):
    """The points as an organised cloud of another layout than the file's: rows of 64 with
    NaN holes, an intensity field after x/y/z, x/y/z out of their usual order."""
    fields = [PointField("intensity", 0, PointField.FLOAT32, 1),
              PointField("z", 4, PointField.FLOAT32, 1),
              PointField("x", 8, PointField.FLOAT32, 1),
              PointField("y", 12, PointField.FLOAT32, 1)]
    width = 64
    nan = float("nan")
    cells = []
    for i, (x, y, z) in enumerate(points):
        cells.append(struct.pack("<4f", 1.0, z, x, y))
        if i % 7 == 0:  # a hole every few points
            cells.append(struct.pack("<4f", 0.0, nan, nan, nan))
    while len(cells) % width:
        cells.append(struct.pack("<4f", 0.0, nan, nan, nan))
    msg = PointCloud2()
    msg.header.frame_id = frame_id
    msg.header.stamp = rospy.Time.now()
    msg.height = len(cells) // width
    msg.width = width
    msg.fields = fields
    msg.is_bigendian = False
    msg.point_step = 16
    msg.row_step = 16 * width
    msg.is_dense = False
    msg.data = b"".join(cells)
    return msg


def xyz_cloud(points, frame_id):
    """An unorganised float32 x/y/z cloud (the common layout), built with numpy."""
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


def main():
    started = time.monotonic()
    with RosWorld() as world:
        map_path = world.path("maze.pcd")
        generate_maze(ARGS.cli, map_path)
        expected = reference_vertex_count(world, map_path)
        save_path = world.path("saved.graphml")
        node = world.start([ARGS.node, "__name:=skelgraph", "_map_file:=" + map_path,
                            "_preset:=" + PRESET, "_save_path:=" + save_path],
                           "node.log")
        rospy.init_node("skelgraph_test", anonymous=True, disable_signals=True)

        graphs = []
        rospy.Subscriber("/skelgraph/graph", SkeletonGraph, graphs.append)
        wait_until(lambda: graphs, 60, "the latched graph on /skelgraph/graph")
        graph = graphs[-1]
        check_graph(graph, expected)
        check(graph.stats.map == map_path and graph.stats.preset == PRESET, str(graph.stats))
        markers = rospy.wait_for_message("/skelgraph/markers", MarkerArray, timeout=10)
        check([m.ns for m in markers.markers] == ["nodes", "gates", "edges"], "marker names")
        check(len(markers.markers[0].points) == graph.stats.nodes, "node markers")
        check(len(markers.markers[2].points) == 2 * graph.stats.edges, "edge markers")
        wait_until(lambda: "map points, built in" in world.log(node), 5,
                   "the build's line in the node's log")
        print("graph: %d vertices (library: %d), %d edges"
              % (len(graph.vertices), expected, len(graph.edges)))

        rospy.wait_for_service("/skelgraph/plan", timeout=10)
        plan = rospy.ServiceProxy("/skelgraph/plan", GetPlan)
        start, goal = far_apart_vertices(graph)
        path = plan(request(start, goal)).plan
        check(len(path.poses) >= 2, "no path between two vertices of one component")
        check(same_point(path.poses[0], start) and same_point(path.poses[-1], goal),
              "the path's ends are not the start and the goal")
        check(path.header.frame_id == "map", "path frame %r" % path.header.frame_id)
        print("plan: %d waypoints" % len(path.poses))

        points = read_pcd_xyz(map_path)
        blocked = obstacle_point(points, graph)
        path = plan(request(blocked, goal)).plan
        check(len(path.poses) == 0, "a path from inside an obstacle")
        check("start_in_obstacle" in world.log(node), "no log line saying why")
        path = plan(request(start, goal)).plan
        check(len(path.poses) >= 2 and node.poll() is None, "the node stopped answering")

        map_pub = rospy.Publisher("/map", PointCloud2, queue_size=1, latch=True)
        empty = organised_cloud([], "map")
        map_pub.publish(empty)
        wait_until(lambda: "the map has no points" in world.log(node), 10,
                   "the node's refusal of an empty map")
        check(len(plan(request(start, goal)).plan.poses) >= 2, "no answer after a refused map")

        count = len(graphs)
        map_pub.publish(organised_cloud(points, "map"))
        wait_until(lambda: len(graphs) > count, 60, "a graph of the map from /map")
        rebuilt = graphs[-1]
        check(rebuilt.stats.map == "/map", "the new graph's map is %r" % rebuilt.stats.map)
        # The same points through buildFromPoints: the same set-up and build as the file.
        check_graph(rebuilt, expected)
        check(rebuilt.stats.map_points == graph.stats.map_points == len(points),
              "points lost, or NaNs kept")
        print("rebuilt from /map: %d vertices" % len(rebuilt.vertices))

        rospy.wait_for_service("/skelgraph/save", timeout=10)
        saved = rospy.ServiceProxy("/skelgraph/save", Trigger)()
        check(saved.success, "save failed: " + saved.message)
        with open(save_path) as f:
            text = f.read()
        check(text.count("<node id=") == len(rebuilt.vertices), "the saved GraphML's vertices")
        check(node.poll() is None, "the node exited")

        # A larger map (about a second to build): plans asked while it builds are answered
        # from the last complete graph.
        big_path = world.path("maze60.pcd")
        generate_maze(ARGS.cli, big_path, size=60)
        count = len(graphs)
        map_pub.publish(xyz_cloud(read_pcd_xyz(big_path), "map"))
        wait_until(lambda: world.log(node).count("building") >= 2, 30,
                   "the node to start building the larger map")
        path = plan(request(start, goal)).plan
        during_build = len(graphs) == count
        check(len(path.poses) >= 2 and same_point(path.poses[0], start)
              and same_point(path.poses[-1], goal), "no answer from the last graph")
        wait_until(lambda: len(graphs) > count, 60, "the graph of the larger map")
        check(graphs[-1].stats.map_points > rebuilt.stats.map_points, "the larger map's graph")
        print("plan while building: answered %s the new graph arrived"
              % ("before" if during_build else "after (the build was quicker than the call)"))

        # A second node whose memory limit the map exceeds: one line saying so, no graph,
        # and its plans answered (empty) all the same.
        limited = world.start([ARGS.node, "__name:=limited", "_map_file:=" + map_path,
                               "_preset:=" + PRESET, "_memory_limit_mb:=1",
                               "_map_topic:=unused"], "limited.log")
        wait_until(lambda: "refused" in world.log(limited), 30, "the refusal of a map too big")
        check("memory limit" in world.log(limited) and "~memory_limit_mb" in world.log(limited),
              "the refusal does not name the memory limit: " + world.log(limited))
        rospy.wait_for_service("/limited/plan", timeout=10)
        path = rospy.ServiceProxy("/limited/plan", GetPlan)(request(start, goal)).plan
        check(len(path.poses) == 0 and "no graph yet" in world.log(limited), "plan without graph")
        check(limited.poll() is None, "the node with no graph exited")
        print("limited: " + next(line for line in world.log(limited).splitlines()
                                 if "refused" in line))
    print("ros_node test passed in %.1f s" % (time.monotonic() - started))


if __name__ == "__main__":
    try:
        main()
    except AssertionError as e:
        print("FAILED: %s" % e)
        sys.exit(1)
