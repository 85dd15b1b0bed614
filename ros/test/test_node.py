#!/usr/bin/env python3
"""The skelgraph node against a real master, with real messages: builds a generated maze from
its file (same vertex count as the library's build of that file), plans on it, answers 30
seeded queries exactly as `skelgraph plan` does on the graph it saves, with collision-free
paths, refuses what it cannot answer (a start or goal in a wall, clouds without x/y/z, clouds
of NaNs, an empty cloud) and keeps running and publishing only built graphs, rebuilds from a
PointCloud2 on the map topic, saves, answers from the last graph while a new one builds and
builds the newest of the maps that arrive meanwhile; a second node refuses a map beyond its
memory limit and still answers; a third, with no map at all, answers and refuses to save.
Prints the node's build time of the maze and the plan service's latency.
"""

import json
import os
import re
import struct
import subprocess
import time

from map_geometry import MapPoints, free_queries
from ros_harness import (RosWorld, check, generate_maze, parse_args, read_pcd_xyz, run_test,
                         wait_until, xyz_cloud)

ARGS = parse_args()

import numpy as np  # noqa: E402
import rospy  # noqa: E402 (after parse_args put the generated messages on the path)
from geometry_msgs.msg import Point  # noqa: E402
from nav_msgs.srv import GetPlan, GetPlanRequest  # noqa: E402
from sensor_msgs.msg import PointCloud2, PointField  # noqa: E402
from skelgraph.msg import SkeletonGraph  # noqa: E402
from std_srvs.srv import Trigger  # noqa: E402
from visualization_msgs.msg import MarkerArray  # noqa: E402

PRESET = "maze"
QUERIES = 30
SEED = 20261223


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


def log_line(world, process, fragment):
    """The last line of the process's log holding fragment, from the node's "skelgraph:" on."""
    lines = [line for line in world.log(process).splitlines() if fragment in line]
    check(lines, "no line with %r in the log" % fragment)
    line = re.sub(r"\x1b\[[0-9;]*m", "", lines[-1])
    return line[line.find("skelgraph:"):]


def query_text(start, goal):
    """The node's words for a query in its log lines (formatPoint: two decimals)."""
    return "plan (%.2f, %.2f, %.2f) -> (%.2f, %.2f, %.2f)" % (tuple(start) + tuple(goal))


def as_point(p):
    return Point(float(p[0]), float(p[1]), float(p[2]))


def pose_xyz(path):
    return [(q.pose.position.x, q.pose.position.y, q.pose.position.z) for q in path.poses]


def plans_against_cli(world, node, graph, map_path, points, plan, save_path, blocked):
    """QUERIES seeded queries of free points through ~plan and through `skelgraph plan` on the
    graph the node saves (~save to .json): the same answers, the same waypoints (1e-6 m), each
    path clear of the map by the graph's search_margin; the latency of each service call. Two
    more queries, from and to the point blocked (in a wall), get the CLI's reason."""
    graph_path = world.path("node_graph.json")
    rospy.set_param("/skelgraph/save_path", graph_path)
    saved = rospy.ServiceProxy("/skelgraph/save", Trigger)()
    rospy.set_param("/skelgraph/save_path", save_path)
    check(saved.success, "save to .json failed: " + saved.message)
    with open(graph_path) as f:
        saved_graph = json.load(f)
    check(len(saved_graph["vertices"]) == len(graph.vertices), "the saved graph's vertices")
    margin = saved_graph["meta"]["params"]["search_margin"]

    s = graph.stats
    lo = (s.bounds_min.x, s.bounds_min.y, s.bounds_min.z)
    hi = (s.bounds_max.x, s.bounds_max.y, s.bounds_max.z)
    vertices = [(v.position.x, v.position.y, v.position.z) for v in graph.vertices]
    pairs = free_queries(points, vertices, lo, hi, margin, QUERIES, SEED)
    wall = np.array([blocked.x, blocked.y, blocked.z])
    pairs += [(wall, pairs[0][1]), (pairs[0][0], wall)]
    queries_path = world.path("queries.txt")
    with open(queries_path, "w") as f:
        f.write("# %d seeded start/goal pairs of free points\n" % len(pairs))
        for a, b in pairs:
            f.write(" ".join("%.17g" % v for v in tuple(a) + tuple(b)) + "\n")
    out_path = world.path("cli_plans.json")
    subprocess.run([ARGS.cli, "plan", graph_path, "--map", map_path, "--queries",
                    queries_path, "-o", out_path, "--quiet"],
                   check=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    with open(out_path) as f:
        cli = json.load(f)
    check(abs(cli["margin_m"] - margin) < 1e-12,
          "the CLI plans at %g m, the graph's search_margin is %g m" % (cli["margin_m"], margin))
    check(len(cli["paths"]) == len(pairs), "the CLI answered %d of %d queries"
          % (len(cli["paths"]), len(pairs)))

    latencies = []
    found = 0
    worst = float("inf")
    for i, ((a, b), ref) in enumerate(zip(pairs, cli["paths"])):
        began = time.perf_counter()
        path = plan(request(as_point(a), as_point(b))).plan
        if i < QUERIES:
            latencies.append(time.perf_counter() - began)
        got = pose_xyz(path)
        what = "query %d %s" % (i, query_text(a, b))
        check(bool(got) == ref["found"], "%s: the node %s a path, the CLI %s" % (
            what, "found" if got else "found no", "did" if ref["found"] else "did not"))
        if not ref["found"]:
            reason = "%s: no path (%s)" % (query_text(a, b), ref["reason"])
            wait_until(lambda: reason in world.log(node), 5, "the node's line '%s'" % reason)
            continue
        found += 1
        want = ref["waypoints"]
        check(len(got) == len(want), "%s: %d waypoints, the CLI's path has %d"
              % (what, len(got), len(want)))
        difference = float(np.max(np.abs(np.array(got) - np.array(want))))
        check(difference <= 1e-6, "%s: waypoints differ from the CLI's by %.3g m"
              % (what, difference))
        clearance = points.path_clearance(got, margin)
        check(clearance >= margin - 1e-6, "%s: the path comes %.4f m from the map, the margin "
              "is %.2f m" % (what, clearance, margin))
        worst = min(worst, clearance)
    check(found >= QUERIES // 2, "only %d of %d queries found a path" % (found, QUERIES))
    check([p.get("reason") for p in cli["paths"][QUERIES:]]
          == ["start_in_obstacle", "goal_in_obstacle"], "the CLI's answers from and to a wall")
    ms = 1e3 * np.array(latencies)
    print("plans: %d queries, %d found (same answers and waypoints as `skelgraph plan`), "
          "not found: %s; smallest path clearance %.3f m (margin %.2f m)"
          % (len(pairs), found, sorted(set(p.get("reason") for p in cli["paths"]
                                              if not p["found"])) or "none", worst, margin))
    print("plan latency through ~plan (client wall time, %d calls, a connection each): "
          "median %.2f ms, p90 %.2f ms, max %.2f ms"
          % (len(ms), np.median(ms), np.percentile(ms, 90), ms.max()))
    # The same calls over one persistent connection (a planner that calls often would keep
    # one): the service's own cost without the connection's set-up.
    persistent = rospy.ServiceProxy("/skelgraph/plan", GetPlan, persistent=True)
    latencies = []
    try:
        for (a, b), ref in zip(pairs[:QUERIES], cli["paths"]):
            began = time.perf_counter()
            path = persistent(request(as_point(a), as_point(b))).plan
            latencies.append(time.perf_counter() - began)
            check(len(path.poses) == (len(ref["waypoints"]) if ref["found"] else 0),
                  "another answer over the persistent connection")
    finally:
        persistent.close()
    ms = 1e3 * np.array(latencies)
    print("plan latency, one persistent connection (%d calls): median %.2f ms, p90 %.2f ms, "
          "max %.2f ms" % (len(ms), np.median(ms), np.percentile(ms, 90), ms.max()))


def bad_clouds(world, node, map_pub, graphs, plan, start, goal):
    """Clouds the node cannot build on: one line each saying why, no graph, still answering."""
    def cloud(fields, data, width, point_step):
        msg = PointCloud2()
        msg.header.frame_id = "map"
        msg.header.stamp = rospy.Time.now()
        msg.height, msg.width = 1, width
        msg.fields = fields
        msg.is_bigendian = False
        msg.point_step = point_step
        msg.row_step = point_step * width
        msg.is_dense = False
        msg.data = data
        return msg

    values = struct.pack("<%df" % (3 * 100), *([1.0, 2.0, 3.0] * 100))
    cases = [
        ("no x/y/z fields",
         cloud([PointField("intensity", 0, PointField.FLOAT32, 1),
                PointField("ring", 4, PointField.UINT16, 1)], values[:800], 100, 8),
         "refused: the cloud has no x field"),
        ("x and y but no z",
         cloud([PointField("x", 0, PointField.FLOAT32, 1),
                PointField("y", 4, PointField.FLOAT32, 1),
                PointField("intensity", 8, PointField.FLOAT32, 1)], values, 100, 12),
         "refused: the cloud has no z field"),
        ("all NaN",
         organised_cloud([(float("nan"),) * 3] * 200, "map"),
         "refused: the map has no points ("),
        # float64 beyond float32's range: refused as the library's loaders refuse it, not
        # cast to inf.
        ("a float64 coordinate of 1e39 m",
         cloud([PointField(name, 8 * i, PointField.FLOAT64, 1) for i, name in enumerate("xyz")],
               struct.pack("<%dd" % 6, 1.0, 2.0, 1.0, 1e39, 2.0, 1.0), 2, 24),
         "refused: coordinate beyond 1e6 m at point 1"),
    ]
    for name, msg, line in cases:
        count = len(graphs)
        before = world.log(node).count(line)
        map_pub.publish(msg)
        wait_until(lambda: world.log(node).count(line) > before, 10,
                   "the node's refusal of a cloud with %s ('%s')" % (name, line))
        check(len(plan(request(start, goal)).plan.poses) >= 2 and node.poll() is None,
              "no answer after a cloud with %s" % name)
        check(len(graphs) == count, "a graph was published for a cloud with %s" % name)
        print("refused a cloud with %s: %s" % (name, log_line(world, node, line)))
    nan_line = log_line(world, node, "the map has no points (")
    nan_cloud = next(msg for name, msg, _ in cases if name == "all NaN")
    nan_cells = len(nan_cloud.data) // nan_cloud.point_step
    check("(%d non-finite skipped)" % nan_cells in nan_line,
          "the %d NaN points are not counted: %s" % (nan_cells, nan_line))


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

        built = re.search(r"maze\.pcd: (\d+) map points, built in ([0-9.]+) s", world.log(node))
        check(built is not None, "no build line in the node's log")
        print("build time of the maze (%s map points): %s s in the node's log, "
              "build_time_s %.3f s in the graph's stats"
              % (built.group(1), built.group(2), graph.stats.build_time_s))

        points = read_pcd_xyz(map_path)
        blocked = obstacle_point(points, graph)
        plans_against_cli(world, node, graph, map_path, MapPoints(points), plan, save_path,
                          blocked)

        path = plan(request(blocked, goal)).plan
        check(len(path.poses) == 0, "a path from inside an obstacle")
        check(query_text((blocked.x, blocked.y, blocked.z), (goal.x, goal.y, goal.z))
              + ": no path (start_in_obstacle)" in world.log(node), "no log line saying why")
        path = plan(request(start, blocked)).plan
        check(len(path.poses) == 0, "a path to a goal inside a wall")
        line = query_text((start.x, start.y, start.z), (blocked.x, blocked.y, blocked.z)) \
            + ": no path (goal_in_obstacle)"
        wait_until(lambda: line in world.log(node), 5, "the line '%s'" % line)
        print("goal in a wall: empty path, " + log_line(world, node, line))
        path = plan(request(start, goal)).plan
        check(len(path.poses) >= 2 and node.poll() is None, "the node stopped answering")

        map_pub = rospy.Publisher("/map", PointCloud2, queue_size=1, latch=True)
        empty = organised_cloud([], "map")
        map_pub.publish(empty)
        wait_until(lambda: "the map has no points" in world.log(node), 10,
                   "the node's refusal of an empty map")
        check(len(plan(request(start, goal)).plan.poses) >= 2, "no answer after a refused map")
        bad_clouds(world, node, map_pub, graphs, plan, start, goal)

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
        # from the last complete graph; maps that arrive meanwhile wait, the newest replacing
        # an older one still waiting, and the newest is built last.
        big_path = world.path("maze60.pcd")
        generate_maze(ARGS.cli, big_path, size=60)
        big_points = read_pcd_xyz(big_path)
        count = len(graphs)

        def building_lines(n):
            return world.log(node).count("(%d points), building" % n)

        before = building_lines(len(big_points))
        map_pub.publish(xyz_cloud(big_points, "map"))
        wait_until(lambda: building_lines(len(big_points)) > before, 30,
                   "the node to start building the larger map")
        path = plan(request(start, goal)).plan
        during_build = len(graphs) == count
        check(len(path.poses) >= 2 and same_point(path.poses[0], start)
              and same_point(path.poses[-1], goal), "no answer from the last graph")
        half = points[::2]
        map_pub.publish(xyz_cloud(half, "map"))
        wait_until(lambda: building_lines(len(half)) > 0, 10, "the second map's line")
        before = building_lines(len(points))
        replaced_before = world.log(node).count("replaced one still waiting")
        map_pub.publish(xyz_cloud(points, "map"))
        wait_until(lambda: building_lines(len(points)) > before, 10, "the third map's line")
        big_done = len(graphs) > count
        wait_until(lambda: len(graphs) > count + 1 and graphs[-1].stats.map_points == len(points),
                   60, "the graph of the newest map")
        new = [g.stats.map_points for g in graphs[count:]]
        check(new[0] == len(big_points), "the first graph after the larger map is of %d points, "
              "the larger map has %d" % (new[0], len(big_points)))
        replaced = world.log(node).count("replaced one still waiting") > replaced_before
        if replaced:
            check(new == [len(big_points), len(points)],
                  "graphs of %s points: the replaced map was built" % new)
        else:
            # The larger build ended before the third map came: the second was built.
            check(new == [len(big_points), len(half), len(points)],
                  "graphs of %s points, no line saying a map was replaced" % new)
        check_graph(graphs[-1], expected)
        check(graphs[-1].stats.map == "/map", "the newest graph's map %r" % graphs[-1].stats.map)
        print("plan while building: answered %s the new graph arrived"
              % ("before" if during_build else "after (the build was quicker than the call)"))
        print("maps while building: graphs of %s points in turn; the map in between %s"
              % (new, "was replaced by the newest before its build" if replaced else
                 "was built (the larger build had ended%s)"
                 % (" before the newest map came" if big_done else "")))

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
        print("limited: " + log_line(world, limited, "refused"))

        # A parameter of the wrong type (a number with a fraction for the thread count) stops
        # the node with a line naming it, where it used to fall back to the default.
        typo = world.start([ARGS.node, "__name:=typo", "_threads:=2.5", "_map_topic:=unused"],
                           "typo.log")
        wait_until(lambda: typo.poll() is not None, 20, "the node with ~threads 2.5 to exit")
        check(typo.returncode != 0 and "~threads: expected an integer" in world.log(typo),
              "~threads 2.5 accepted:\n" + world.log(typo))
        print("wrong type: " + log_line(world, typo, "~threads"))

        # A node that has had no map at all: plans answered (empty, the reason logged), ~save
        # refused, the node running.
        no_map = world.start([ARGS.node, "__name:=no_map", "_map_topic:=no_map_topic"],
                             "no_map.log")
        rospy.wait_for_service("/no_map/plan", timeout=10)
        path = rospy.ServiceProxy("/no_map/plan", GetPlan)(request(start, goal)).plan
        check(len(path.poses) == 0, "a path from a node with no map")
        wait_until(lambda: "no path (no graph yet)" in world.log(no_map), 5,
                   "the no-map node's line for the plan")
        rospy.wait_for_service("/no_map/save", timeout=10)
        saved = rospy.ServiceProxy("/no_map/save", Trigger)()
        check(not saved.success and saved.message == "no graph yet", "save with no graph: %s"
              % saved)
        check(no_map.poll() is None, "the node with no map exited")
        print("no map yet: " + log_line(world, no_map, "no path (no graph yet)"))
    print("ros_node test passed in %.1f s" % (time.monotonic() - started))


if __name__ == "__main__":
    run_test(main)
