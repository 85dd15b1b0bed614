#!/usr/bin/env python3
"""Scene benchmark: builds each scene N times with `skelgraph build` and reports min / median /
max of the load, index, start search, expansion and total times, the peak memory (RSS) of
the build process, and the graph's size, as a Markdown table.

Generated scenes come from `skelgraph gen` (with the bounds and preset it suggests); the
real maps are read from the sample maps' folder (SKELGRAPH_SAMPLE_MAPS, else ../shared/maps
beside the repository) when present. Every build is its own process, so the
peak RSS is that build's alone (os.wait4).

  python3 bench/run_scenes.py                       # all scenes, 3 runs each
  python3 bench/run_scenes.py --runs 5 --scenes maze60 office --threads 2
  python3 bench/run_scenes.py --markdown bench/latest.md
"""

import argparse
import json
import os
import platform
import re
import shlex
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def sample_maps_dir():
    """The folder of the shared sample maps: $SKELGRAPH_SAMPLE_MAPS, else ../shared/maps
    beside the repository (the tests look in the same place)."""
    return os.environ.get("SKELGRAPH_SAMPLE_MAPS") or os.path.normpath(
        os.path.join(ROOT, "..", "shared", "maps"))


# name -> (gen scene, size in metres or 0 for the default)
GENERATED = {
    "maze30": ("maze", 30), "maze60": ("maze", 60), "maze120": ("maze", 120),
    "maze240": ("maze", 240), "office": ("office", 0), "multistorey": ("multistorey", 0),
    "cave": ("cave", 0), "forest": ("forest", 0),
}
# name -> (file in sample_maps_dir(), preset)
REAL = {
    "geb079.pcd": ("geb079.pcd", "machine_hall"), "geb079.bt": ("geb079.bt", "machine_hall"),
    "fr_078_tidyup.bt": ("fr_078_tidyup.bt", "machine_hall"),
    "hku_hall.pcd": ("hku_hall.pcd", "multi_floor_hall"),
    "mine_ramp_crop.pcd": ("mine_ramp_crop.pcd", "cave"),
    "willow_office.stl": ("willow_office.stl", "machine_hall"),
    "espeleo_cave.ply": ("espeleo_cave.ply", "cave"),
}
PHASES = ["load", "index", "start_search", "expansion", "total"]


def run_measured(cmd):
    """Runs cmd; returns (exit code, stderr, peak RSS in MB)."""
    with tempfile.TemporaryFile() as err:
        proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=err)
        _, status, usage = os.wait4(proc.pid, 0)
        err.seek(0)
        return os.waitstatus_to_exitcode(status), err.read().decode(errors="replace"), \
            usage.ru_maxrss / 1024.0


def prepare(cli, name, workdir):
    """Returns (map path, build arguments) for a scene, or None if it is not available."""
    if name in GENERATED:
        scene, size = GENERATED[name]
        path = os.path.join(workdir, name + ".pcd")
        cmd = [cli, "gen", scene, "-o", path] + (["--size", str(size)] if size else [])
        out = subprocess.run(cmd, capture_output=True, text=True, check=True)
        m = re.search(r"suggested: skelgraph build \S+ -o \S+ (.*)", out.stderr)
        return path, shlex.split(m.group(1)) if m else []
    file, preset = REAL[name]
    path = os.path.join(sample_maps_dir(), file)
    if not os.path.exists(path):
        return None
    return path, ["--preset", preset]


def prepared_scenes(cli, names, workdir, tool):
    """Yields (name, map path, build arguments) for each scene in turn; exits on an unknown
    name (`tool` names the script in the message), skips a real map that is absent."""
    for name in names:
        if name not in GENERATED and name not in REAL:
            sys.exit(f"{tool}: unknown scene {name}; known: {', '.join(list(GENERATED) + list(REAL))}")
        prepared = prepare(cli, name, workdir)
        if prepared is None:
            print(f"{name}: skipped (map not found in {sample_maps_dir()}; "
                  "SKELGRAPH_SAMPLE_MAPS names the folder)", file=sys.stderr)
            continue
        yield (name, *prepared)


def fmt(values, digits=3):
    if not values:
        return "-"
    return "/".join(f"{v:.{digits}f}" for v in (min(values), statistics.median(values), max(values)))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cli", default=os.path.join(ROOT, "build", "skelgraph"))
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--scenes", nargs="*", default=list(GENERATED) + list(REAL))
    ap.add_argument("--threads", type=int, default=0, help="pass --threads N to build (0: not given)")
    ap.add_argument("--extra", default="", help="more build arguments, e.g. \"--set reseed_spacing=0\"")
    ap.add_argument("--markdown", help="also write the table to this file")
    args = ap.parse_args()

    rows = []
    with tempfile.TemporaryDirectory(prefix="skelgraph-bench-") as work:
        for name, path, build_args in prepared_scenes(args.cli, args.scenes, work, "run_scenes"):
            times = {p: [] for p in PHASES}
            rss, counts, failure = [], None, None
            for _ in range(args.runs):
                out, stats = os.path.join(work, "g.json"), os.path.join(work, "s.json")
                cmd = [args.cli, "-q", "build", path, "-o", out, "--stats-json", stats] + build_args
                if args.threads:
                    cmd += ["--threads", str(args.threads)]
                cmd += shlex.split(args.extra)
                code, err, peak = run_measured(cmd)
                if code != 0:
                    failure = err.strip().splitlines()[-1] if err.strip() else f"exit {code}"
                    break
                with open(stats) as f:
                    s = json.load(f)
                for p in PHASES:
                    if p in s["timings_s"]:
                        times[p].append(s["timings_s"][p])
                rss.append(peak)
                counts = s["counts"]
            rows.append((name, build_args, times, rss, counts, failure))
            print(f"{name}: " + (failure or f"expansion {fmt(times['expansion'])} s"), file=sys.stderr)

    cpu = "unknown CPU"
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next(l.split(":", 1)[1].strip() for l in f if l.startswith("model name"))
    except (OSError, StopIteration):
        pass
    lines = [
        f"Measured {time.strftime('%Y-%m-%d')} on {cpu}, {os.cpu_count()} cores, "
        f"{platform.system()} {platform.release()}; load average before the run "
        f"{os.getloadavg()[0]:.2f}; {args.runs} runs per scene"
        + (f", --threads {args.threads}" if args.threads else "") + ". Times in seconds as min/median/max.",
        "",
        "| scene | args | load | index | start | expansion | total | peak RSS MB | vertices | edges | expansion per vertex (us) |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for name, build_args, times, rss, counts, failure in rows:
        a = " ".join(a for a in build_args if not a.startswith("-") or a == "--preset").replace("--preset ", "")
        if failure:
            lines.append(f"| {name} | {a} | failed: {failure} |||||||||")
            continue
        vertices = counts["nodes"] + counts["gates"]
        per_vertex = statistics.median(times["expansion"]) / max(1, vertices) * 1e6
        lines.append(
            f"| {name} | {a} | {fmt(times['load'])} | {fmt(times['index'])} | {fmt(times['start_search'])} | "
            f"{fmt(times['expansion'])} | {fmt(times['total'])} | {max(rss):.0f} | {vertices} | "
            f"{counts['edges']} | {per_vertex:.0f} |")
    table = "\n".join(lines) + "\n"
    print(table)
    if args.markdown:
        with open(args.markdown, "w") as f:
            f.write(table)


if __name__ == "__main__":
    main()
