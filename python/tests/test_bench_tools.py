"""bench/compare_builds.py: the A/B comparison used for every speed step in BENCHMARK.md."""

import importlib.util
import os
import stat
import subprocess
import sys

from conftest import REPO, cli_path

SCRIPT = REPO / "bench" / "compare_builds.py"


def run_compare(*args):
    return subprocess.run([sys.executable, str(SCRIPT), *map(str, args)], capture_output=True,
                          text=True)


def executable(path, text):
    path.write_text(text)
    path.chmod(path.stat().st_mode | stat.S_IXUSR)
    return path


def scene_row(stdout, scene):
    rows = [line for line in stdout.splitlines() if line.startswith(f"| {scene} |")]
    assert len(rows) == 1, stdout
    return [cell.strip() for cell in rows[0].strip("|").split("|")]


def test_scenes_same_build_gives_same_graph():
    result = run_compare("scenes", cli_path(), cli_path(), "--runs", 2, "--scenes", "maze30",
                         "--require-same")
    assert result.returncode == 0, result.stderr
    row = scene_row(result.stdout, "maze30")
    assert row[-1] == "yes"
    expansion_a, expansion_b = float(row[1]), float(row[2])
    assert expansion_a > 0 and expansion_b > 0
    assert float(row[3].split()[0]) > 0  # the ratio's median


def test_scenes_reports_a_different_graph(tmp_path):
    # B builds with fewer rays per node: another graph, which the table must say.
    other = executable(tmp_path / "other-skelgraph",
                       f'#!/bin/sh\nexec "{cli_path()}" "$@" --set sampling_density=60\n')
    result = run_compare("scenes", cli_path(), other, "--runs", 1, "--scenes", "maze30")
    assert result.returncode == 0, result.stderr
    assert scene_row(result.stdout, "maze30")[-1].startswith("no (")
    strict = run_compare("scenes", cli_path(), other, "--runs", 1, "--scenes", "maze30",
                         "--require-same")
    assert strict.returncode == 1


def test_bench_ratio_of_alternating_runs(tmp_path):
    # Stand-ins for Google Benchmark binaries: A reports 120 ms, B 90 ms, as --benchmark_format=json.
    fake = ('#!{python}\nimport json, sys\n'
            'assert any(a.startswith("--benchmark_filter=") for a in sys.argv)\n'
            'print(json.dumps({{"benchmarks": [{{"name": "BM_Expansion/1", "run_type": "iteration",'
            ' "real_time": {t}, "time_unit": "ms"}}]}}))\n')
    a = executable(tmp_path / "bench_a", fake.format(python=sys.executable, t=120))
    b = executable(tmp_path / "bench_b", fake.format(python=sys.executable, t=90))
    result = run_compare("bench", a, b, "--filter", "BM_Expansion/1", "--runs", 3)
    assert result.returncode == 0, result.stderr
    assert "A median 120 ms, B median 90 ms, B/A 0.750 (0.750-0.750) over 3 rounds" in result.stdout
    assert result.stderr.count("round ") == 3


def test_unknown_scene_is_an_error():
    result = run_compare("scenes", cli_path(), cli_path(), "--scenes", "atlantis")
    assert result.returncode != 0
    assert "unknown scene atlantis" in result.stderr


def load_script():
    spec = importlib.util.spec_from_file_location("compare_builds", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_perf_shares_sum_the_matching_symbols():
    report = """# Samples: 2K of event 'cpu-clock:pppH'
#
    19.49%  [.] skelgraph::detail::PointBvh::firstContacts   -      -
    18.43%  [.] skelgraph::detail::GridVoronoi::GridVoronoi   -      -
     0.45%  [.] skelgraph::detail::GridVoronoi::GridVoronoi(skelgraph::map_detail::OccupancyGrid const&)
     8.03%  [.] skelgraph::detail::PolyhedronStore::castRay   -      -
     2.66%  [.] skelgraph::detail::PolyhedronStore::add   -      -
     0.41%  [k] exc_page_fault   -      -
"""
    shares = load_script().shares_in_report(
        report, [r"GridVoronoi::GridVoronoi$", "PolyhedronStore", "page_fault", "absent"])
    assert shares == [18.43, 8.03 + 2.66, 0.41, 0]


def test_perf_mode_without_perf_says_so(tmp_path):
    env = dict(os.environ, PATH=str(tmp_path))  # no perf on this PATH
    result = subprocess.run([sys.executable, str(SCRIPT), "perf", "a", "b", "--symbols", "x"],
                            capture_output=True, text=True, env=env)
    assert result.returncode != 0
    assert "needs Linux perf" in result.stderr
