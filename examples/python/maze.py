#!/usr/bin/env python3
"""Skeleton of a generated maze, a planned path, and a top view of both as a PNG.

    PYTHONPATH=build/python python3 examples/python/maze.py [OUT.png] [--size 30] [--seed 1]

The maze comes from skelgraph.generate_scene as a numpy array (any (N, 3) array of obstacle
points works the same way: a scan, a mesh's vertices, ...).
"""

import argparse
import time

import matplotlib

matplotlib.use("Agg")  # files only, no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402

import skelgraph  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("output", nargs="?", default="maze.png", help="PNG to write")
    parser.add_argument("--size", type=float, default=30.0, help="maze width in m")
    parser.add_argument("--seed", type=int, default=1, help="maze seed")
    args = parser.parse_args()

    scene = skelgraph.generate_scene("maze", seed=args.seed, size=args.size)
    points = scene["points"]  # (N, 3) float32
    params = skelgraph.Params.preset(scene["preset"])

    t0 = time.perf_counter()
    graph = skelgraph.build(points, params, bounds=scene["bounds"])
    build_s = time.perf_counter() - t0
    print(f"{len(points)} points -> {graph} in {build_s:.2f} s")

    # Plan between the two maze cells farthest apart.
    probes = scene["probes"]
    d = np.linalg.norm(probes[:, None, :] - probes[None, :, :], axis=2)
    i, j = np.unravel_index(np.argmax(d), d.shape)
    start, goal = probes[i], probes[j]
    path = graph.plan(start, goal)
    length = np.linalg.norm(np.diff(path, axis=0), axis=1).sum()
    print(f"path {start.round(2)} -> {goal.round(2)}: {len(path)} waypoints, {length:.1f} m")

    fig, ax = plt.subplots(figsize=(9, 9))
    walls = points[(points[:, 2] > 0.3) & (points[:, 2] < 2.0)]  # no floor, no wall tops
    ax.scatter(walls[:, 0], walls[:, 1], s=1.5, c="0.2", linewidths=0, label="map (0.3-2 m)")
    v = graph.vertices
    ax.add_collection(LineCollection(v[graph.edges][:, :, :2], colors="tab:blue", linewidths=1.0,
                                     label="skeleton edges"))
    for kind, colour, size in ((skelgraph.NODE, "tab:blue", 22), (skelgraph.GATE, "tab:orange", 10)):
        mask = graph.kinds == kind
        ax.scatter(v[mask, 0], v[mask, 1], s=size, c=colour, zorder=3,
                   label=f"{skelgraph.KIND_NAMES[kind]}s ({mask.sum()})")
    ax.plot(path[:, 0], path[:, 1], c="tab:red", lw=2.5, zorder=4, label=f"path ({length:.1f} m)")
    ax.scatter(*start[:2], marker="o", s=80, c="tab:green", zorder=5, label="start")
    ax.scatter(*goal[:2], marker="*", s=160, c="tab:red", zorder=5, label="goal")
    (xmin, ymin, _), (xmax, ymax, _) = scene["bounds"]
    ax.set_xlim(xmin - 0.5, xmax + 0.5)
    ax.set_ylim(ymin - 0.5, ymax + 0.5)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"skelgraph: {args.size:g} m maze, {graph.num_vertices} vertices, "
                 f"{graph.num_edges} edges, built in {build_s:.2f} s")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    fig.savefig(args.output, dpi=120, bbox_inches="tight")
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
