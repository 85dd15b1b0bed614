#!/usr/bin/env python3
"""A/B comparison of two builds of skelgraph on a machine whose speed drifts.

On a shared or virtual machine the same binary can run 1.5x slower from one minute to the
next, so two tables measured minutes apart do not compare. This script runs the two builds
alternately, flipping which goes first every round, and reports per scene the medians of
each and the median of the per-round ratios B/A: the drift then hits both alike.

  # two CLIs on scenes (phases from meta.timings_s; also checks the graphs are the same)
  python3 bench/compare_builds.py scenes OLD/skelgraph NEW/skelgraph --runs 5 --scenes maze60 office
  # two Google Benchmark binaries on one benchmark
  python3 bench/compare_builds.py bench OLD/bench/skelgraph_bench_skeleton \\
      NEW/bench/skelgraph_bench_skeleton --filter BM_Expansion/1/real_time --runs 10

  # where the time goes: perf's sample shares per function, A and B alternately
  python3 bench/compare_builds.py perf OLD/bench/skelgraph_bench_skeleton \\
      NEW/bench/skelgraph_bench_skeleton --runs 6 --symbols 'GridVoronoi::GridVoronoi$' 'castRay$'

`scenes` also says whether A and B built the same graph (vertices and edges equal), which
is how every speed step in BENCHMARK.md was checked to leave the graphs alone.

`perf` is for steps of a few percent, which the VM's drift hides in any timing: within one
run the drift slows every function alike, so a function's share of the samples moves only
with its own cost (compare a share against one of a function the step does not touch).
It needs Linux `perf`, and reports each symbol pattern's mean share and its spread.
"""

import argparse
import json
import os
import re
import shlex
import shutil
import statistics
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import run_scenes  # noqa: E402  (prepare(), the scene list)

PHASES = ["expansion", "total"]


def alternate(runs):
    """Round i's order: A then B on even rounds, B then A on odd ones."""
    for i in range(runs):
        yield i, ("a", "b") if i % 2 == 0 else ("b", "a")


def ratio_summary(pairs):
    """Median, min and max of b / a over the rounds."""
    ratios = [b / a for a, b in pairs if a > 0]
    if not ratios:
        return "-"
    return f"{statistics.median(ratios):.3f} ({min(ratios):.3f}-{max(ratios):.3f})"


def build_once(cli, path, build_args, extra, out):
    cmd = [cli, "-q", "build", path, "-o", out] + build_args + shlex.split(extra)
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        last = done.stderr.strip().splitlines()[-1] if done.stderr.strip() else f"exit {done.returncode}"
        raise RuntimeError(f"{cli}: {last}")
    with open(out) as f:
        return json.load(f)


def compare_scenes(args):
    lines = [
        f"A = {args.a}, B = {args.b}; {args.runs} alternating rounds per scene; times in ms "
        "(medians); ratio = median of per-round B/A (min-max).",
        "",
        "| scene | expansion A | expansion B | ratio | total A | total B | ratio | same graph |",
        "|---|---|---|---|---|---|---|---|",
    ]
    different = 0
    with tempfile.TemporaryDirectory(prefix="skelgraph-compare-") as work:
        for name, path, build_args in run_scenes.prepared_scenes(args.a, args.scenes, work,
                                                                  "compare_builds"):
            times = {side: {p: [] for p in PHASES} for side in ("a", "b")}
            graphs = {}
            for _, order in alternate(args.runs):
                for side in order:
                    g = build_once(getattr(args, side), path, build_args, args.extra,
                                   os.path.join(work, f"{side}.json"))
                    for p in PHASES:
                        times[side][p].append(1000 * g["meta"]["timings_s"][p])
                    graphs[side] = (g["vertices"], g["edges"])
            same = graphs["a"] == graphs["b"]
            different += not same
            cells = [name]
            for p in PHASES:
                a, b = times["a"][p], times["b"][p]
                cells += [f"{statistics.median(a):.1f}", f"{statistics.median(b):.1f}",
                          ratio_summary(zip(a, b))]
            cells.append("yes" if same else
                         f"no ({len(graphs['a'][0])}/{len(graphs['a'][1])} vs "
                         f"{len(graphs['b'][0])}/{len(graphs['b'][1])} vertices/edges)")
            lines.append("| " + " | ".join(cells) + " |")
            print(f"{name}: done", file=sys.stderr)
    print("\n".join(lines))
    return 1 if different and args.require_same else 0


def compare_bench(args):
    pairs = []
    for i, order in alternate(args.runs):
        got = {}
        for side in order:
            cmd = [getattr(args, side), f"--benchmark_filter={args.filter}",
                   f"--benchmark_min_time={args.min_time}", "--benchmark_format=json"]
            done = subprocess.run(cmd, capture_output=True, text=True)
            if done.returncode != 0:
                sys.exit(f"compare_builds: {cmd[0]} failed: {done.stderr.strip()[-300:]}")
            results = [b for b in json.loads(done.stdout)["benchmarks"]
                       if b.get("run_type", "iteration") == "iteration"]
            if not results:
                sys.exit(f"compare_builds: no benchmark matches {args.filter!r} in {cmd[0]}")
            got[side] = results[0]["real_time"]
            unit = results[0]["time_unit"]
        pairs.append((got["a"], got["b"]))
        print(f"round {i + 1}: A {got['a']:.4g} {unit}, B {got['b']:.4g} {unit}", file=sys.stderr)
    a = [p[0] for p in pairs]
    b = [p[1] for p in pairs]
    print(f"{results[0]['name']}: A median {statistics.median(a):.4g} {unit}, "
          f"B median {statistics.median(b):.4g} {unit}, B/A {ratio_summary(pairs)} over "
          f"{len(pairs)} rounds")
    return 0


def perf_shares(binary, args):
    """Per symbol pattern: the share (percent) of one perf run's samples it matches."""
    with tempfile.TemporaryDirectory(prefix="skelgraph-perf-") as work:
        data = os.path.join(work, "perf.data")
        cmd = ["perf", "record", "-q", "-F", "2000", "-o", data, binary,
               f"--benchmark_filter={args.filter}", f"--benchmark_min_time={args.min_time}"]
        done = subprocess.run(cmd, capture_output=True, text=True)
        if done.returncode != 0:
            sys.exit(f"compare_builds: {' '.join(cmd[:3])} failed: {done.stderr.strip()[-300:]}")
        report = subprocess.run(["perf", "report", "-i", data, "--no-children", "--sort", "symbol",
                                 "--stdio"], capture_output=True, text=True).stdout
    return shares_in_report(report, args.symbols)


def shares_in_report(report, patterns):
    """Per pattern: the summed share of the `perf report --sort symbol` rows it matches."""
    rows = []
    for line in report.splitlines():
        m = re.match(r"\s+([0-9.]+)%\s+\[[.k]\]\s+(\S+)", line)
        if m:
            rows.append((float(m.group(1)), m.group(2)))
    return [sum(share for share, name in rows if re.search(pattern, name)) for pattern in patterns]


def compare_perf(args):
    if shutil.which("perf") is None:
        sys.exit("compare_builds: perf mode needs Linux perf (Debian: apt install linux-perf)")
    shares = {"a": [], "b": []}
    for i, order in alternate(args.runs):
        for side in order:
            shares[side].append(perf_shares(getattr(args, side), args))
        print(f"round {i + 1} done", file=sys.stderr)
    spread = statistics.stdev if args.runs > 1 else (lambda values: 0.0)
    print(f"A = {args.a}, B = {args.b}; {args.filter}, {args.runs} alternating perf runs; "
          "mean share of the samples (standard deviation)")
    print()
    print("| symbols | A % | B % | B/A |")
    print("|---|---|---|---|")
    for k, pattern in enumerate(args.symbols):
        a = [run[k] for run in shares["a"]]
        b = [run[k] for run in shares["b"]]
        ratio = f"{statistics.mean(b) / statistics.mean(a):.3f}" if statistics.mean(a) > 0 else "-"
        print(f"| `{pattern}` | {statistics.mean(a):.2f} ({spread(a):.2f}) | "
              f"{statistics.mean(b):.2f} ({spread(b):.2f}) | {ratio} |")
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="mode", required=True)
    s = sub.add_parser("scenes", help="two skelgraph CLIs on scenes")
    s.add_argument("a", help="build A's skelgraph (the baseline)")
    s.add_argument("b", help="build B's skelgraph")
    s.add_argument("--runs", type=int, default=5)
    s.add_argument("--scenes", nargs="*", default=["maze30", "maze60", "office", "cave"])
    s.add_argument("--extra", default="", help="more build arguments for both, e.g. \"--threads 2\"")
    s.add_argument("--require-same", action="store_true",
                   help="exit with status 1 if any scene's graphs differ")
    g = sub.add_parser("bench", help="two Google Benchmark binaries on one benchmark")
    g.add_argument("a")
    g.add_argument("b")
    g.add_argument("--filter", required=True, help="a --benchmark_filter matching one benchmark")
    g.add_argument("--runs", type=int, default=8)
    g.add_argument("--min-time", default="0.3", help="--benchmark_min_time per run, seconds")
    f = sub.add_parser("perf", help="two Google Benchmark binaries: perf sample shares")
    f.add_argument("a")
    f.add_argument("b")
    f.add_argument("--symbols", nargs="+", required=True,
                   help="regular expressions over symbol names, one share each")
    f.add_argument("--filter", default="BM_Expansion/1/real_time")
    f.add_argument("--runs", type=int, default=6)
    f.add_argument("--min-time", default="3", help="--benchmark_min_time per run, seconds")
    args = ap.parse_args()
    if args.runs < 1:
        sys.exit("compare_builds: --runs must be at least 1")
    modes = {"scenes": compare_scenes, "bench": compare_bench, "perf": compare_perf}
    try:
        return modes[args.mode](args)
    except RuntimeError as e:
        sys.exit(f"compare_builds: {e}")


if __name__ == "__main__":
    sys.exit(main())
