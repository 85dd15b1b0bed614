"""Shared fixtures: the built module, the CLI beside it, an 18 m maze built once, and the
shared sample maps ($SKELGRAPH_SAMPLE_MAPS, else ../shared/maps beside the repository).

scripts/test.sh runs these with PYTHONPATH=<build>/python. Run by hand, they look for the
module in $SKELGRAPH_BUILD_DIR/python (default build/python); the CLI is $SKELGRAPH_CLI or
the `skelgraph` executable in the module's build folder.
"""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]

try:
    import skelgraph  # noqa: F401
except ImportError:
    build_dir = Path(os.environ.get("SKELGRAPH_BUILD_DIR", REPO / "build"))
    sys.path.insert(0, str(build_dir / "python"))
    import skelgraph  # noqa: F401

MAZE_SIZE = 18


def cli_path():
    path = os.environ.get("SKELGRAPH_CLI")
    if path:
        return Path(path)
    # The package is <build>/python/skelgraph/, the CLI <build>/skelgraph.
    return Path(skelgraph.__file__).resolve().parents[2] / "skelgraph"


def run_cli(*args, check=True):
    """Runs the CLI; returns the CompletedProcess (text)."""
    cli = cli_path()
    if not cli.exists():
        pytest.fail(f"the skelgraph CLI is not at {cli} (set SKELGRAPH_CLI)")
    result = subprocess.run([str(cli), *map(str, args)], capture_output=True, text=True)
    if check and result.returncode != 0:
        pytest.fail(f"skelgraph {' '.join(map(str, args))} failed: {result.stderr}")
    return result


def sample_maps_dir():
    """The folder of the shared sample maps (real scans, never copied into the repository)."""
    return Path(os.environ.get("SKELGRAPH_SAMPLE_MAPS") or REPO.parent / "shared" / "maps")


def sample_map(name):
    """The sample map `name`; skips the calling test, saying where it looked, when absent."""
    path = sample_maps_dir() / name
    if not path.exists():
        pytest.skip(f"{path} is absent (SKELGRAPH_SAMPLE_MAPS names the sample maps' folder)")
    return path


def cli_error(*args):
    """The message the CLI prints for a failing command (after 'skelgraph: error: ')."""
    result = run_cli(*args, check=False)
    assert result.returncode == 2, result.stderr
    line = result.stderr.strip().splitlines()[-1]
    prefix = "skelgraph: error: "
    assert line.startswith(prefix), result.stderr
    return line[len(prefix):]


@pytest.fixture(scope="session")
def workdir(tmp_path_factory):
    return tmp_path_factory.mktemp("skelgraph")


@pytest.fixture(scope="session")
def maze_pcd(workdir):
    path = workdir / "maze.pcd"
    run_cli("-q", "gen", "maze", "-o", path, "--size", MAZE_SIZE)
    return path


@pytest.fixture(scope="session")
def maze_points(maze_pcd):
    return skelgraph.load_map(maze_pcd)


@pytest.fixture(scope="session")
def maze_scene():
    return skelgraph.generate_scene("maze", seed=1, size=MAZE_SIZE)


@pytest.fixture(scope="session")
def maze_graph(maze_points, maze_pcd):
    return skelgraph.build(maze_points, skelgraph.Params.preset("maze"), map_name=str(maze_pcd))


@pytest.fixture(scope="session")
def maze_graph_file(workdir, maze_graph):
    path = workdir / "python_graph.json"
    maze_graph.save(path, timings=False)
    return path


def read_json(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def min_distance(points, samples):
    """Smallest distance from any sample to any point (brute force over nearby points)."""
    lo = samples.min(axis=0) - 1.0
    hi = samples.max(axis=0) + 1.0
    near = points[np.all((points >= lo) & (points <= hi), axis=1)].astype(np.float64)
    if len(near) == 0:
        return np.inf
    best = np.inf
    for chunk in np.array_split(samples, max(1, len(samples) // 64)):
        d2 = ((chunk[:, None, :] - near[None, :, :]) ** 2).sum(axis=2)
        best = min(best, float(np.sqrt(d2.min())))
    return best
