#!/usr/bin/env python3
"""Large maps: a maze built once whole and once in tiles, and a campus cut into a folder of
tiles (`skelgraph tile`) and built from it (`skelgraph build FOLDER`), each step's wall time,
CPU time and peak memory (RSS) measured, every graph evaluated with its queries split by
whether their shortest path crosses a seam of the tiles. Prints Markdown tables (and writes
them with --markdown).

  python3 bench/run_city.py                                  # maze240 and campus1000
  python3 bench/run_city.py --maze-size 120 --campus-size 240 --tile-size 60

The per-vertex time compares the campus's tiled build with a single build of one of its tiles
(the middle one, on its file's points, over its own box): CPU seconds of the whole command
(reading, set-up, tiles, stitch) per vertex of its graph.
"""

import argparse
import json
import os
import shlex
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(cmd, out=None):
    """Runs cmd; returns (wall s, CPU s, peak RSS MB, stdout). Raises on failure."""
    started = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - started
    stdout, err = proc.stdout.read(), proc.stderr.read()
    if status != 0:
        raise RuntimeError(f"{shlex.join(cmd)} failed:\n{err}")
    print(f"  {wall:7.1f} s  {usage.ru_maxrss / 1024:7.0f} MB  {shlex.join(cmd)}",
          file=sys.stderr, flush=True)
    return wall, usage.ru_utime + usage.ru_stime, usage.ru_maxrss / 1024.0, stdout


def evaluate(cli, graph, mapfile, args, seam_tile):
    """The eval report (JSON) with the queries split by seams of `seam_tile` m."""
    cmd = [cli, "eval", graph, "--map", mapfile, "--queries", str(args.queries), "--samples",
           str(args.samples), "--seam-tile-size", str(seam_tile), "--json"]
    if args.eval_grid:
        cmd += ["--grid", str(args.eval_grid)]
    if args.eval_memory:
        cmd += ["--memory-limit", str(args.eval_memory)]
    return json.loads(run(cmd)[3])


def graph_counts(path):
    with open(path) as f:
        g = json.load(f)
    return len(g["vertices"]), len(g["edges"]), dict(g["meta"].get("timings_s", {}))


def pct(v):
    return "n/a" if v is None else f"{100 * v:.2f} %"


def ratio(v):
    return "n/a" if v is None else f"{v:.3f}"


def quality_cells(report):
    q = report["queries"]
    seams = q.get("seams", {})
    return [pct(report["coverage"]["fraction"]), pct(q["success_rate"]), ratio(q["median_length_ratio"]),
            f"{seams.get('count', 0)}: {pct(seams.get('success_rate'))}",
            pct(seams.get("within_tile_success_rate"))]


def bench_maze(cli, args, work):
    mapfile = os.path.join(work, f"maze{args.maze_size}.pcd")
    run([cli, "gen", "maze", "-o", mapfile, "--size", str(args.maze_size)])
    rows = []
    for label, extra in (("single", []), (f"{args.maze_tile:g} m tiles",
                                          ["--tile-size", str(args.maze_tile)])):
        graph = os.path.join(work, f"maze-{len(rows)}.json")
        wall, cpu, rss, _ = run([cli, "build", mapfile, "-o", graph, "--preset", "maze",
                                 "--threads", str(args.threads)] + extra)
        vertices, edges, _ = graph_counts(graph)
        report = evaluate(cli, graph, mapfile, args, args.maze_tile)
        rows.append([f"maze{args.maze_size}", label, str(vertices), str(edges),
                     str(report["counts"]["components"]),
                     pct(report["validity"]["valid_vertex_fraction"])] + quality_cells(report) +
                    [f"{wall:.1f}", f"{rss:.0f}"])
    return rows


def bench_campus(cli, args, work):
    mapfile = os.path.join(work, f"campus{args.campus_size}.pcd")
    if not os.path.exists(mapfile):
        run([cli, "gen", "campus", "-o", mapfile, "--size", str(args.campus_size)])
    steps = []
    tiles = os.path.join(work, "campus-tiles")
    wall, cpu, rss, _ = run([cli, "tile", mapfile, "-o", tiles, "--tile-size", str(args.tile_size),
                             "--preset", "outdoor"])
    with open(os.path.join(tiles, "tiles.json")) as f:
        index = json.load(f)
    count = len(index["tiles"])
    steps.append([f"campus{args.campus_size}", f"tile ({count} tiles of {args.tile_size:g} m, "
                  f"{sum(t['points'] for t in index['tiles']) / 1e6:.1f} M points written)",
                  "", f"{wall:.1f}", f"{cpu:.1f}", "", f"{rss:.0f}"])

    # The per-vertex reference: one tile in the middle built whole (a single build on its
    # file's points, over its own box).
    lo, hi = index["bounds"]["min"], index["bounds"]["max"]
    columns = max(1, -(-round((hi[0] - lo[0]) * 1e6) // round(args.tile_size * 1e6)))
    rows = max(1, count // columns)
    i, j = columns // 2, rows // 2
    width, height = (hi[0] - lo[0]) / columns, (hi[1] - lo[1]) / rows
    box = [lo[0] + i * width, lo[1] + j * height, lo[2],
           lo[0] + (i + 1) * width, lo[1] + (j + 1) * height, hi[2]]
    one = os.path.join(tiles, index["tiles"][i + columns * j]["file"])
    one_graph = os.path.join(work, "campus-one-tile.json")
    wall, cpu, rss, _ = run([cli, "build", one, "-o", one_graph, "--preset", "outdoor",
                             "--bounds", ",".join(f"{v:.3f}" for v in box)])
    one_vertices, _, _ = graph_counts(one_graph)
    steps.append([f"campus{args.campus_size}", f"one tile built whole ({args.tile_size:g} m, "
                  "1 thread)", str(one_vertices), f"{wall:.1f}", f"{cpu:.1f}",
                  f"{1e3 * cpu / max(1, one_vertices):.2f}", f"{rss:.0f}"])

    graph = os.path.join(work, "campus-tiled.json")
    wall, cpu, rss, _ = run([cli, "build", tiles, "-o", graph, "--threads", str(args.threads)])
    vertices, edges, timings = graph_counts(graph)
    steps.append([f"campus{args.campus_size}", f"build FOLDER ({args.threads} threads; tiles "
                  f"{timings.get('tiles', 0):.0f} s, stitch {timings.get('stitch', 0):.0f} s)",
                  str(vertices), f"{wall:.1f}", f"{cpu:.1f}", f"{1e3 * cpu / max(1, vertices):.2f}",
                  f"{rss:.0f}"])
    quality = []
    if not args.skip_campus_eval:
        report = evaluate(cli, graph, mapfile, args, args.tile_size)
        quality.append([f"campus{args.campus_size}", f"{args.tile_size:g} m tiles", str(vertices),
                        str(edges), str(report["counts"]["components"]),
                        pct(report["validity"]["valid_vertex_fraction"])] +
                       quality_cells(report) + ["", ""])
    return steps, quality


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--cli", default=os.path.join(ROOT, "build", "skelgraph"))
    parser.add_argument("--work", help="folder for the maps and graphs (default: a temporary one)")
    parser.add_argument("--maze-size", type=int, default=240, help="0: no maze")
    parser.add_argument("--maze-tile", type=float, default=60)
    parser.add_argument("--campus-size", type=int, default=1000, help="0: no campus")
    parser.add_argument("--tile-size", type=float, default=100, help="the campus's tiles")
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--queries", type=int, default=300)
    parser.add_argument("--samples", type=int, default=2000)
    parser.add_argument("--eval-grid", type=float, default=0,
                        help="eval's grid resolution (0: the graph's)")
    parser.add_argument("--eval-memory", type=float, default=0, help="eval's --memory-limit, MB")
    parser.add_argument("--skip-campus-eval", action="store_true")
    parser.add_argument("--markdown", help="also write the tables to this file")
    args = parser.parse_args()
    work = args.work or tempfile.mkdtemp(prefix="skelgraph-city-")
    os.makedirs(work, exist_ok=True)

    quality_header = ["map", "build", "vertices", "edges", "components", "valid", "coverage",
                      "success", "median ratio", "seam queries: success", "within one tile",
                      "wall s", "peak RSS MB"]
    quality, steps = [], []
    if args.maze_size:
        quality += bench_maze(args.cli, args, work)
    if args.campus_size:
        s, q = bench_campus(args.cli, args, work)
        steps += s
        quality += q
    out = []
    if quality:
        out.append(table(quality_header, quality))
    if steps:
        out.append(table(["map", "step", "vertices", "wall s", "CPU s", "CPU ms per vertex",
                          "peak RSS MB"], steps))
    text = "\n\n".join(out) + "\n"
    print(text)
    if args.markdown:
        with open(args.markdown, "w") as f:
            f.write(text)


if __name__ == "__main__":
    main()
