#!/usr/bin/env python3
"""Quality benchmark: builds each scene with `skelgraph build` (the scene's preset and nothing
else) and evaluates the graph with `skelgraph eval --inside`: coverage and random queries
drawn from the free space the map encloses, and the fraction of vertices outside it. One row
per scene: vertices, share inside, inside coverage, inside query success, median path ratio
against grid A*, and the build's total time (median of --runs builds). The evaluation runs
with --seeds seeds (1, 2, ...): coverage and success are the shares over all their samples
and queries, the ratio the median of their medians (one seed of 300 queries moves a 97 %
success by a point either way).

With --baseline OLD_CLI, each scene is also built by that CLI and its graph evaluated by the
same (new) evaluator, so that the two columns compare graphs, not evaluators.

  python3 bench/run_quality.py                                  # all scenes
  python3 bench/run_quality.py --scenes mine_ramp_crop.pcd espeleo_cave.ply --seeds 1
  python3 bench/run_quality.py --baseline OLD/build/skelgraph --markdown quality.md
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import run_scenes  # noqa: E402  (prepare(), the scene list)

DEFAULT_SCENES = ["maze60", "office", "multistorey", "cave", "forest"] + list(run_scenes.REAL)


def build(cli, path, build_args, out, runs):
    """Builds `runs` times; returns the median total time (s) and the graph of the last run."""
    totals = []
    for _ in range(runs):
        cmd = [cli, "-q", "build", path, "-o", out] + build_args
        done = subprocess.run(cmd, capture_output=True, text=True)
        if done.returncode != 0:
            raise RuntimeError(done.stderr.strip().splitlines()[-1] if done.stderr else "failed")
        with open(out) as f:
            graph = json.load(f)
        totals.append(dict(graph["meta"]["timings_s"]).get("total", float("nan")))
    return statistics.median(totals), graph


def evaluate(cli, graph_path, path, queries, samples, seeds):
    """One `skelgraph eval --inside` report per seed."""
    reports = []
    for seed in range(1, seeds + 1):
        cmd = [cli, "-q", "eval", graph_path, "--map", path, "--inside", "--json",
               "--queries", str(queries), "--samples", str(samples), "--seed", str(seed)]
        done = subprocess.run(cmd, capture_output=True, text=True, check=True)
        reports.append(json.loads(done.stdout))
    return reports


def row(reports, total_s):
    report = reports[0]  # counts, inside and validity do not depend on the seed
    counts, free = report["counts"], report["free_space"]
    vertices = counts["nodes"] + counts["gates"]
    ratios = [r["queries"]["median_length_ratio"] for r in reports
              if r["queries"]["median_length_ratio"] is not None]
    return {
        "vertices": vertices,
        "inside": 100 * (1 - free["outside_vertex_fraction"]),
        "coverage": 100 * statistics.mean(r["coverage"]["fraction"] for r in reports),
        "success": 100 * sum(r["queries"]["found"] for r in reports) /
                   max(1, sum(r["queries"]["count"] for r in reports)),
        "ratio": statistics.median(ratios) if ratios else float("nan"),
        "valid": min(report["validity"]["valid_vertex_fraction"],
                     report["validity"]["valid_edge_fraction"]) * 100,
        "total_s": total_s,
    }


def cell(r):
    return (f"{r['vertices']} | {r['inside']:.1f} | {r['coverage']:.1f} | {r['success']:.1f} | "
            f"{r['ratio']:.3f} | {r['total_s']:.2f}")


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cli", default=os.path.join(run_scenes.ROOT, "build", "skelgraph"))
    ap.add_argument("--baseline", help="another CLI whose graphs are evaluated the same way")
    ap.add_argument("--scenes", nargs="*", default=DEFAULT_SCENES)
    ap.add_argument("--runs", type=int, default=3, help="builds per scene for the time")
    ap.add_argument("--queries", type=int, default=1000, help="per seed")
    ap.add_argument("--seeds", type=int, default=3, help="evaluations per graph, seeds 1..N")
    ap.add_argument("--samples", type=int, default=2000)
    ap.add_argument("--markdown", help="also write the table to this file")
    args = ap.parse_args()

    header = "| scene | preset | vertices | inside % | coverage % | success % | ratio | total s |"
    rule = "|---|---|---|---|---|---|---|---|"
    if args.baseline:
        header = ("| scene | preset | before: vertices / inside % / coverage % / success % / "
                  "ratio / total s | after: the same |")
        rule = "|---|---|---|---|"
    lines = [header, rule]
    with tempfile.TemporaryDirectory(prefix="skelgraph-quality-") as work:
        for name, path, build_args in run_scenes.prepared_scenes(args.cli, args.scenes, work,
                                                                  "run_quality"):
            preset = build_args[build_args.index("--preset") + 1] if "--preset" in build_args else ""
            results = []
            for cli in ([args.baseline] if args.baseline else []) + [args.cli]:
                graph_path = os.path.join(work, "g.json")
                try:
                    total_s, _ = build(cli, path, build_args, graph_path, args.runs)
                except RuntimeError as e:
                    results.append(None)
                    print(f"{name}: {cli}: {e}", file=sys.stderr)
                    continue
                reports = evaluate(args.cli, graph_path, path, args.queries, args.samples,
                                   args.seeds)
                results.append(row(reports, total_s))
            cells = [cell(r) if r else "failed" for r in results]
            if args.baseline:
                lines.append(f"| {name} | {preset} | " + " | ".join(
                    c.replace(" | ", " / ") for c in cells) + " |")
            else:
                lines.append(f"| {name} | {preset} | {cells[0]} |")
            print(lines[-1], file=sys.stderr)
    table = "\n".join(lines)
    print(table)
    if args.markdown:
        with open(args.markdown, "w") as f:
            f.write(table + "\n")


if __name__ == "__main__":
    main()
