#!/usr/bin/env python3
"""The skelgraph node in online mode (~online) against a real master: the scans of a simulated
exploration arrive one after another on the map topic as increments of one growing map; the
node keeps the online skeleton and publishes after the increments the same graph as
`skelgraph replay` of the same scans (vertex for vertex). With ~online_engine tiles,
increments that arrive during an update are added together by the next (the tile engine's
graph does not depend on the grouping); with the local engine, the default, each increment
is applied in turn however fast they come, each giving its graph. The node plans on the map
so far, refuses to start without the area the map will cover (~bounds), refuses a bad
engine name and an increment in another frame than the map's, and says that ~start is not
used online.
"""

import json
import os
import subprocess
import time

from ros_harness import (RosWorld, check, parse_args, read_pcd_xyz, run_test, wait_until,
                         xyz_cloud)

ARGS = parse_args()

import rospy  # noqa: E402 (after parse_args put the generated messages on the path)
from geometry_msgs.msg import PoseStamped  # noqa: E402
from nav_msgs.srv import GetPlan, GetPlanRequest  # noqa: E402
from sensor_msgs.msg import PointCloud2  # noqa: E402
from skelgraph.msg import SkeletonGraph  # noqa: E402

SCANS = 5
TILE = "8"


def vertex_set(positions):
    return sorted((round(x, 4), round(y, 4), round(z, 4)) for x, y, z in positions)


def pose(p):
    msg = PoseStamped()
    msg.header.frame_id = "map"
    msg.pose.position.x, msg.pose.position.y, msg.pose.position.z = p
    msg.pose.orientation.w = 1.0
    return msg


def main():
    with RosWorld() as world:
        scans = world.path("scans")
        subprocess.run([ARGS.cli, "gen", "maze", "--size", "20", "--scans", str(SCANS),
                        "--sensor-range", "6", "-o", scans], check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        replay = world.path("replay")
        subprocess.run([ARGS.cli, "replay", scans, "-o", replay, "--engine", "tiles",
                        "--tile-size", TILE, "--no-timings", "--every", str(SCANS)], check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        with open(os.path.join(replay, "graph_%04d.json" % SCANS)) as f:
            expected = json.load(f)
        with open(os.path.join(replay, "report.json")) as f:
            total_points = json.load(f)["steps"][-1]["points"]
        with open(os.path.join(scans, "sequence.json")) as f:
            sequence = json.load(f)
        bounds = ",".join(str(v) for v in sequence["bounds"]["min"] + sequence["bounds"]["max"])

        # Without ~bounds the node refuses to start, saying what is missing.
        refused = world.start([ARGS.node, "__name:=skelgraph_nobounds", "_online:=true"],
                              "refused.log")
        wait_until(lambda: refused.poll() is not None, 20, "the node without ~bounds to exit")
        check(refused.returncode != 0, "the node without ~bounds kept running")
        check("~bounds" in world.log(refused), "no line naming ~bounds:\n" + world.log(refused))

        node = world.start([ARGS.node, "__name:=skelgraph", "_online:=true", "_preset:=maze",
                            "_bounds:=" + bounds, "_online_engine:=tiles",
                            "_online_tile_size:=" + TILE], "node.log")
        rospy.init_node("skelgraph_online_test", anonymous=True, disable_signals=True)
        graphs = []
        rospy.Subscriber("/skelgraph/graph", SkeletonGraph, graphs.append)
        map_pub = rospy.Publisher("/map", PointCloud2, queue_size=10)
        wait_until(lambda: map_pub.get_num_connections() > 0, 20, "the node's map subscription")

        files = sorted(f for f in os.listdir(scans) if f.endswith(".pcd"))
        check(len(files) == SCANS, "scans written: %s" % files)
        # The first scan alone, then the rest a little apart: those that arrive while an
        # update runs join one waiting; the graph after the last is the same either way.
        map_pub.publish(xyz_cloud(read_pcd_xyz(os.path.join(scans, files[0])), "map"))
        wait_until(lambda: graphs, 30, "the graph after the first scan")
        first = graphs[-1]
        check(len(first.vertices) > 0, "an empty graph after the first scan")
        for name in files[1:]:
            map_pub.publish(xyz_cloud(read_pcd_xyz(os.path.join(scans, name)), "map"))
            time.sleep(0.2)
        wait_until(lambda: graphs and graphs[-1].stats.map_points == total_points, 60,
                   "the graph of all %d points" % total_points)
        last = graphs[-1]
        got = vertex_set((v.position.x, v.position.y, v.position.z) for v in last.vertices)
        want = vertex_set(v["position"] for v in expected["vertices"])
        check(got == want, "the node's graph (%d vertices) is not replay's (%d)"
              % (len(got), len(want)))
        check(len(last.edges) == len(expected["edges"]),
              "%d edges, replay has %d" % (len(last.edges), len(expected["edges"])))
        check("online update" in world.log(node), "no update line in the node's log")
        print("online, tile engine: %d graphs for %d scans, the last with %d vertices and %d "
              "edges, as replay's" % (len(graphs), SCANS, len(got), len(last.edges)))

        rospy.wait_for_service("/skelgraph/plan", timeout=10)
        plan = rospy.ServiceProxy("/skelgraph/plan", GetPlan)
        a, b = last.vertices[0].position, last.vertices[-1].position
        request = GetPlanRequest(start=pose((a.x, a.y, a.z)), goal=pose((b.x, b.y, b.z)))
        path = plan(request).plan
        check(len(path.poses) >= 2, "no path between two vertices of the online graph")
        check(node.poll() is None, "the node exited")

        bad = world.start([ARGS.node, "__name:=skelgraph_badengine", "_online:=true",
                           "_bounds:=" + bounds, "_online_engine:=fast"], "badengine.log")
        wait_until(lambda: bad.poll() is not None, 20, "the node with a bad engine to exit")
        check(bad.returncode != 0, "the node with ~online_engine fast kept running")
        check("~online_engine" in world.log(bad), "no line naming ~online_engine:\n" +
              world.log(bad))
        local_replay = world.path("replay_local")
        subprocess.run([ARGS.cli, "replay", scans, "-o", local_replay, "--no-timings",
                        "--every", str(SCANS)], check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        with open(os.path.join(local_replay, "graph_%04d.json" % SCANS)) as f:
            expected_local = json.load(f)
        with open(os.path.join(local_replay, "report.json")) as f:
            step_points = [s["points"] for s in json.load(f)["steps"]]
        # The local engine (the default): the scans sent without waiting are applied one by
        # one, in order, each giving its graph, and the last is replay's.
        local_node = world.start([ARGS.node, "__name:=skelgraph_local", "_online:=true",
                                  "_preset:=maze", "_bounds:=" + bounds, "_map_topic:=/map_local",
                                  "_start:=1,1,1"], "local.log")
        local_graphs = []
        graph_sub = rospy.Subscriber("/skelgraph_local/graph", SkeletonGraph, local_graphs.append)
        local_pub = rospy.Publisher("/map_local", PointCloud2, queue_size=10)
        wait_until(lambda: local_pub.get_num_connections() > 0, 20,
                   "the local node's map subscription")
        # Connected before the scans go out: a latched topic gives a late subscriber only
        # the newest graph.
        wait_until(lambda: graph_sub.get_num_connections() > 0, 20,
                   "the subscription to the local node's graph")
        clouds = [xyz_cloud(read_pcd_xyz(os.path.join(scans, name)), "map") for name in files]
        for cloud in clouds:
            local_pub.publish(cloud)
        # A scan that adds no point still gives a graph: wait for one graph per scan, not for
        # the count of points.
        wait_until(lambda: len(local_graphs) >= SCANS, 60, "a local graph for each scan")
        time.sleep(0.5)  # a graph beyond one per scan would have come by now
        check(len(local_graphs) == SCANS, "%d local graphs for %d scans" % (len(local_graphs),
                                                                          SCANS))
        got_points = [g.stats.map_points for g in local_graphs]
        check(got_points == step_points, "points after each scan %s, replay has %s"
              % (got_points, step_points))
        last = local_graphs[-1]
        got = vertex_set((v.position.x, v.position.y, v.position.z) for v in last.vertices)
        want = vertex_set(v["position"] for v in expected_local["vertices"])
        check(got == want, "the local node's graph (%d vertices) is not replay --engine local's "
              "(%d)" % (len(got), len(want)))
        check(len(last.edges) == len(expected_local["edges"]),
              "%d edges, replay --engine local has %d" % (len(last.edges),
                                                          len(expected_local["edges"])))
        check("unknown parameter" not in world.log(local_node),
              "the local node warned of a parameter:\n" + world.log(local_node))
        check("local engine" in world.log(local_node), "the local node's log does not name its "
              "engine:\n" + world.log(local_node))
        check("~start is not used online" in world.log(local_node),
              "no warning that ~start is not used online:\n" + world.log(local_node))
        # An increment in another frame: refused with a line saying so, no graph (the node
        # does not transform, and one map holds one frame).
        count = len(local_graphs)
        local_pub.publish(xyz_cloud(read_pcd_xyz(os.path.join(scans, files[0])), "odom"))
        line = "refused: it is in frame 'odom', the growing map in 'map'"
        wait_until(lambda: line in world.log(local_node), 10, "the refusal of a frame")
        time.sleep(0.5)
        check(len(local_graphs) == count, "a graph after an increment in another frame")
        print("online, local engine: the last graph has %d vertices and %d edges, as replay's"
              % (len(got), len(last.edges)))


if __name__ == "__main__":
    run_test(main)
