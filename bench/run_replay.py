#!/usr/bin/env python3
"""Online benchmark: for each generated scene, a simulated exploration (`skelgraph gen SCENE
--scans N`) replayed on the online skeleton (`skelgraph replay --compare --inside`), which at
every step also builds the accumulated map in one batch and evaluates both. Reports, per
scene, the median and worst update time against the batch time at the same step, the final
map's quality (coverage, query success, median path ratio, vertices) online and batch, and
the peak memory (RSS) of a replay with --no-check (the updates alone, no evaluation of each
step) against a `skelgraph build` of the final map, as a Markdown table. Each step's update
and batch times are the least of --repeat replays (default 3).

  python3 bench/run_replay.py                          # maze60, office, multistorey, cave
  python3 bench/run_replay.py --engine tiles --repeat 1  # the tile engine, one replay a scene
  python3 bench/run_replay.py --scenes maze120 --scans 100 --markdown bench/replay.md
  python3 bench/run_replay.py --scenes office --scans 240 --step 0.6 --repeat 1  # dense
  python3 bench/run_replay.py --observed   # kept to the space the rays saw (replay --observed)

With --observed the batch build at each step keeps to the same seen space (replay --compare
does that); the peak-memory batch build is `skelgraph build` of the final map without it.
"""

import argparse
import json
import os
import shlex
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# name -> (gen scene, size in metres or 0 for the default)
SCENES = {
    "maze60": ("maze", 60), "maze120": ("maze", 120), "office": ("office", 0),
    "multistorey": ("multistorey", 0), "cave": ("cave", 0),
}


def run(cmd):
    """Runs cmd; returns its peak RSS in MB. Raises on failure."""
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    _, status, usage = os.wait4(proc.pid, 0)
    err = proc.stderr.read()
    if status != 0:
        raise RuntimeError(f"{shlex.join(cmd)} failed:\n{err}")
    return usage.ru_maxrss / 1024.0


def bench_scene(cli, name, args, work):
    scene, size = SCENES[name]
    scans = os.path.join(work, name + "-scans")
    gen = [cli, "gen", scene, "-o", scans, "--scans", str(args.scans),
           "--sensor-range", str(args.sensor_range), "--seed", str(args.seed)]
    if size:
        gen += ["--size", str(size)]
    if args.step:
        gen += ["--step", str(args.step)]
    run(gen)
    with open(os.path.join(scans, "sequence.json")) as f:
        sequence = json.load(f)
    observed = ["--observed"] if args.observed else []
    # Each step's update and batch times are the least of --repeat replays (the graphs are the
    # same every time): a machine shared with others slows single runs by a third at times.
    report = None
    for k in range(args.repeat):
        compared = os.path.join(work, f"{name}-compare-{k}")
        run([cli, "replay", scans, "-o", compared, "--compare", "--inside", "--queries",
             str(args.queries), "--every", str(args.scans), "--threads", str(args.threads),
             "--engine", args.engine] + observed)
        with open(os.path.join(compared, "report.json")) as f:
            again = json.load(f)
        if report is None:
            report = again
            continue
        for step, other in zip(report["steps"], again["steps"]):
            for key in ("update_s", "batch_s"):
                if step.get(key) is not None and other.get(key) is not None:
                    step[key] = min(step[key], other[key])
    plain = os.path.join(work, name + "-plain")
    replay_rss = run([cli, "replay", scans, "-o", plain, "--every", str(args.scans), "--no-check",
                      "--threads", str(args.threads), "--engine", args.engine] + observed)
    b = sequence["bounds"]
    bounds = ",".join(str(v) for v in b["min"] + b["max"])
    batch_rss = run([cli, "build", os.path.join(plain, "map.pcd"), "-o",
                     os.path.join(work, name + "-batch.json"), "--preset", sequence["preset"],
                     "--bounds", bounds, "--threads", str(args.threads)])

    steps = report["steps"]
    timed = [s for s in steps if s.get("batch_s")]
    ratios = [s["update_s"] / s["batch_s"] for s in timed]
    # The speed target's steps: those that add at most 5 % new points (not the first).
    small = [s["update_s"] / s["batch_s"] for s in timed[1:]
             if s["points"] and s["points_added"] <= 0.05 * s["points"]]
    last = steps[-1]
    added = [s["points_added"] / s["points"] for s in steps[1:] if s["points"]]
    return {
        "scene": name, "steps": len(steps), "points": last["points"],
        "median_added": statistics.median(added) if added else float("nan"),
        "update_median": statistics.median(s["update_s"] for s in steps),
        "update_max": max(s["update_s"] for s in steps),
        "batch_median": statistics.median(s["batch_s"] for s in timed),
        "ratio_median": statistics.median(ratios), "ratio_max": max(ratios),
        "small_steps": len(small),
        "small_median": statistics.median(small) if small else None,
        "small_max": max(small) if small else None,
        "tiles": last["tiles"],
        "rebuilt_median": statistics.median(s["tiles_rebuilt"] for s in steps),
        "valid": min((s["valid_fraction"] for s in steps if "valid_fraction" in s), default=None),
        "outside_seen": max((s["outside_seen"] for s in steps if "outside_seen" in s),
                            default=None),
        "vertices": last["vertices"], "batch_vertices": last.get("batch_vertices"),
        "coverage": last.get("coverage"), "batch_coverage": last.get("batch_coverage"),
        "success": last.get("success_rate"), "batch_success": last.get("batch_success_rate"),
        "path_ratio": last.get("median_length_ratio"),
        "batch_path_ratio": last.get("batch_median_length_ratio"),
        "replay_rss": replay_rss, "batch_rss": batch_rss,
        "tile_size": report["tile_size_m"],
    }


def pct(v):
    return "-" if v is None else f"{100 * v:.1f} %"


def num(v, digits=3):
    return "-" if v is None else f"{v:.{digits}f}"


def tiles(r):
    return f"{r['rebuilt_median']:g} ({r['tiles']})" if r["tiles"] else "-"


def valid(r):
    if r["outside_seen"] is None:
        return pct(r["valid"])
    return f"{pct(r['valid'])}, {r['outside_seen']} outside the seen space"


def markdown(rows, args):
    lines = [
        f"Engine {args.engine}" + (", observed space" if args.observed else "") + ". "
        f"Scans: {args.scans} per scene, sensor range {args.sensor_range} m, "
        + (f"{args.step} m apart, " if args.step else "")
        + f"seed {args.seed}; "
        f"each step's times the least of {args.repeat} replays; "
        f"evaluation inside the {'seen space' if args.observed else 'scanned structure'}, "
        f"{args.queries} queries per step; "
        f"threads {args.threads}.",
        "",
        "| scene | steps | points (final) | new points per step, median | tiles rebuilt, median "
        "(of) | update s, median / max | batch s, median | update / batch per step, median / max "
        "| same, steps adding at most 5 % (count) | valid, worst step |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['scene']} | {r['steps']} | {r['points']} | {pct(r['median_added'])} | "
            f"{tiles(r)} | {num(r['update_median'])} / "
            f"{num(r['update_max'])} | {num(r['batch_median'])} | {num(r['ratio_median'], 2)} / "
            f"{num(r['ratio_max'], 2)} | {num(r['small_median'], 2)} / {num(r['small_max'], 2)} "
            f"({r['small_steps']}) | {valid(r)} |")
    lines += [
        "",
        "| scene | vertices, online / batch | coverage, online / batch | success, online / batch "
        "| path ratio, online / batch | peak RSS MB, replay / batch build |",
        "|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['scene']} | {r['vertices']} / {r['batch_vertices']} | {pct(r['coverage'])} / "
            f"{pct(r['batch_coverage'])} | {pct(r['success'])} / {pct(r['batch_success'])} | "
            f"{num(r['path_ratio'])} / {num(r['batch_path_ratio'])} | {r['replay_rss']:.0f} / "
            f"{r['batch_rss']:.0f} |")
    return "\n".join(lines) + "\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--cli", default=os.path.join(ROOT, "build", "skelgraph"))
    parser.add_argument("--scenes", nargs="+", default=["maze60", "office", "multistorey", "cave"],
                        choices=sorted(SCENES))
    parser.add_argument("--scans", type=int, default=30)
    parser.add_argument("--sensor-range", type=float, default=8.0)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--step", type=float, default=0,
                        help="m the sensor moves between scans (0: gen's default, a fifth of the range)")
    parser.add_argument("--queries", type=int, default=200)
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--engine", choices=["local", "tiles"], default="local")
    parser.add_argument("--repeat", type=int, default=3,
                        help="replays per scene; each step's times are the least of them")
    parser.add_argument("--observed", action="store_true",
                        help="replay --observed: the graph kept to the space the rays saw free")
    parser.add_argument("--markdown", help="also write the table to this file")
    args = parser.parse_args()
    if not os.path.exists(args.cli):
        sys.exit(f"{args.cli}: build the CLI first (cmake --build build)")
    rows = []
    with tempfile.TemporaryDirectory(prefix="skelgraph-replay-") as work:
        for name in args.scenes:
            print(f"{name} ...", file=sys.stderr, flush=True)
            rows.append(bench_scene(args.cli, name, args, work))
    text = markdown(rows, args)
    print(text)
    if args.markdown:
        with open(args.markdown, "w") as f:
            f.write(text)


if __name__ == "__main__":
    main()
