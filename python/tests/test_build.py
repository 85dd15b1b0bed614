"""build(): structure of the result, equality with the CLI, input conversion, the GIL."""

import json
import threading
import time

import numpy as np
import pytest

import skelgraph
from conftest import MAZE_SIZE, cli_error, run_cli


def test_load_map_is_the_generated_scene(maze_points, maze_scene):
    assert maze_points.dtype == np.float32
    assert maze_points.ndim == 2 and maze_points.shape[1] == 3
    assert np.array_equal(maze_points, maze_scene["points"])
    assert maze_scene["preset"] == "maze"
    assert maze_scene["bounds"] == ((-9.0, -9.0, 0.0), (9.0, 9.0, 2.5))


def test_graph_arrays(maze_graph):
    g = maze_graph
    n, m = g.num_vertices, g.num_edges
    assert n > 20 and m >= n - 1
    assert g.vertices.shape == (n, 3) and g.vertices.dtype == np.float64
    assert g.kinds.shape == (n,) and g.kinds.dtype == np.uint8
    assert set(np.unique(g.kinds)) == {skelgraph.NODE, skelgraph.GATE}
    assert (skelgraph.NODE, skelgraph.GATE) == (0, 1)
    assert skelgraph.KIND_NAMES == ("node", "gate")
    assert g.clearance.shape == (n,) and g.clearance.dtype == np.float64
    assert g.edges.shape == (m, 2) and g.edges.dtype == np.int64
    assert np.all(g.edges[:, 0] < g.edges[:, 1])
    assert g.edges.min() >= 0 and g.edges.max() < n
    lengths = np.linalg.norm(g.vertices[g.edges[:, 0]] - g.vertices[g.edges[:, 1]], axis=1)
    assert np.allclose(g.edge_lengths, lengths)
    # every vertex keeps the margin (clearance includes the bounds' planes)
    assert g.clearance.min() >= g.meta["params"]["search_margin"]
    count, labels = g.connected_components()
    assert count == 1 and labels.shape == (n,)


def test_meta(maze_graph, maze_pcd):
    meta = maze_graph.meta
    assert meta["map"] == str(maze_pcd)
    # the bounds `skelgraph build` takes: the map's box, floor to ceiling (as info suggests)
    info = json.loads(run_cli("info", maze_pcd, "--preset", "maze", "--json").stdout)
    assert meta["bounds"] == info["suggested_bounds"]
    assert meta["params"] == skelgraph.Params.preset("maze").to_dict()
    kinds = maze_graph.kinds
    assert meta["counts"] == {
        "nodes": int(np.sum(kinds == skelgraph.NODE)),
        "gates": int(np.sum(kinds == skelgraph.GATE)),
        "edges": maze_graph.num_edges,
    }
    assert meta["complete"] is True
    assert {"load", "index", "start_search", "expansion", "total"} <= set(meta["timings_s"])
    assert isinstance(meta["stats"], dict) and meta["stats"]
    meta["map"] = "changed"  # a new dict each time
    assert maze_graph.meta["map"] == str(maze_pcd)


def test_arrays_are_read_only(maze_graph):
    with pytest.raises(ValueError):
        maze_graph.vertices[0, 0] = 1.0
    with pytest.raises(ValueError):
        maze_graph.map[0, 0] = 1.0


def test_same_graph_file_as_cli(workdir, maze_pcd, maze_graph_file):
    # One library pipeline behind both: the CLI's bounds (floor to ceiling) and backend choice
    # are build()'s too, so nothing needs pinning for the two to agree exactly.
    cli_file = workdir / "cli_graph.json"
    py = skelgraph.Graph.load(maze_graph_file)
    run_cli("-q", "build", maze_pcd, "-o", cli_file, "--preset", "maze", "--no-timings")
    cli = skelgraph.Graph.load(cli_file)
    assert np.array_equal(cli.vertices, py.vertices)
    assert np.array_equal(cli.kinds, py.kinds)
    assert np.array_equal(cli.clearance, py.clearance)
    assert np.array_equal(cli.edges, py.edges)
    # and in fact the same bytes
    assert cli_file.read_bytes() == maze_graph_file.read_bytes()


def test_build_from_a_file_path(workdir, maze_pcd, maze_graph_file):
    g = skelgraph.build(maze_pcd, "maze")
    assert g.meta["map"] == str(maze_pcd)
    assert "load" in g.meta["timings_s"]
    out = workdir / "from_path.json"
    g.save(out, timings=False)
    assert out.read_bytes() == maze_graph_file.read_bytes()


@pytest.mark.parametrize(
    "convert",
    [
        lambda p: p.astype(np.float64),
        lambda p: np.asfortranarray(p),
        lambda p: np.concatenate([p, np.zeros((len(p), 1), np.float32)], axis=1)[:, :3],
    ],
    ids=["float64", "fortran-order", "strided"],
)
def test_other_layouts_give_the_same_graph(maze_points, maze_graph, convert):
    g = skelgraph.build(convert(maze_points), skelgraph.Params.preset("maze"))
    assert np.array_equal(g.vertices, maze_graph.vertices)
    assert np.array_equal(g.edges, maze_graph.edges)


def test_bounds_and_start(maze_points, maze_scene):
    start = maze_scene["start"]
    g = skelgraph.build(maze_points, "maze", bounds=maze_scene["bounds"], start=start)
    assert g.meta["bounds"] == {"min": [-9.0, -9.0, 0.0], "max": [9.0, 9.0, 2.5]}
    assert np.allclose(g.meta["start"], start)
    flat = skelgraph.build(maze_points, "maze", bounds=[-9, -9, 0, 9, 9, 2.5], start=tuple(start))
    assert np.array_equal(flat.vertices, g.vertices)


def test_limits_mark_the_graph_incomplete(maze_points):
    g = skelgraph.build(maze_points, skelgraph.Params("maze", max_nodes=3))
    assert g.meta["complete"] is False
    assert np.sum(g.kinds == skelgraph.NODE) <= 3


# ------------------------------------------------------------------ bad input


@pytest.mark.parametrize(
    "points, match",
    [
        (np.zeros((10, 2), np.float32), r"points: expected an \(N, 3\) array .* got shape \(10, 2\)"),
        (np.zeros(30, np.float32), r"got shape \(30,\)"),
        (np.zeros((2, 3, 3), np.float32), r"got shape \(2, 3, 3\)"),
        (np.array([[0, 0, 0], [1, np.nan, 0]], np.float64), "points: row 1 has a non-finite"),
        (np.array([[0, 0, np.inf]], np.float32), "points: row 0 has a non-finite"),
        (np.array([[0, 0, 2e6]]), "beyond 1e6 m"),
        (np.zeros((0, 3), np.float32), "^the map has no points$"),
    ],
    ids=["n-by-2", "flat", "3d", "nan", "inf", "huge", "empty"],
)
def test_bad_points_raise_value_error(points, match):
    with pytest.raises(ValueError, match=match):
        skelgraph.build(points)


def test_non_numeric_points_raise_type_error():
    with pytest.raises(TypeError, match="points: expected an"):
        skelgraph.build([["a", "b", "c"]])
    with pytest.raises(TypeError):
        skelgraph.build(None)


def test_bad_params_argument(maze_points):
    with pytest.raises(ValueError, match="unknown preset|nope"):
        skelgraph.build(maze_points, "nope")
    with pytest.raises(TypeError, match="params: expected a skelgraph.Params"):
        skelgraph.build(maze_points, 3)


def test_invalid_params_are_checked_by_build(maze_points, maze_pcd, workdir):
    p = skelgraph.Params(search_margin=3.0)  # each field in range, the pair is not
    with pytest.raises(ValueError) as e:
        skelgraph.build(maze_points, p)
    expected = cli_error("build", maze_pcd, "-o", workdir / "x.json", "--set", "search_margin=3")
    assert str(e.value) == expected


def test_bad_bounds_and_start(maze_points, maze_pcd, workdir):
    with pytest.raises(ValueError, match="bounds: expected"):
        skelgraph.build(maze_points, bounds=(0, 0, 0))
    with pytest.raises(ValueError, match="bounds: values must be finite"):
        skelgraph.build(maze_points, bounds=((0, 0, np.nan), (1, 1, 1)))
    with pytest.raises(ValueError, match="^bounds are empty or inverted"):  # the library's
        skelgraph.build(maze_points, bounds=((9, -9, 0), (-9, 9, 2.5)))
    with pytest.raises(ValueError, match="start: expected three numbers"):
        skelgraph.build(maze_points, start=(1, 2))
    with pytest.raises(ValueError, match="start: values must be finite"):
        skelgraph.build(maze_points, start=(1, np.nan, 2))
    # inside a wall: the library's message, as the CLI prints it after the map's name
    wall = maze_points[len(maze_points) // 2].astype(float)
    with pytest.raises(ValueError) as e:
        skelgraph.build(maze_points, "maze", start=wall)
    assert cli_error(
        "build", maze_pcd, "-o", workdir / "x.json", "--preset", "maze",
        "--start", ",".join(repr(float(c)) for c in wall)) == f"{maze_pcd}: {e.value}"
    assert "inside an obstacle" in str(e.value)


# ------------------------------------------------------------------ the GIL


def test_build_releases_the_gil():
    """A second Python thread keeps running while a build runs (in C++, GIL released)."""
    points = skelgraph.generate_scene("maze", seed=2, size=MAZE_SIZE)["points"]
    stamps = []
    stop = threading.Event()

    def count():
        n = 0
        while not stop.is_set():
            n += 1
            if n % 200 == 0:
                stamps.append(time.perf_counter())

    thread = threading.Thread(target=count)
    thread.start()
    # One build may take only tens of milliseconds on a fast machine, so build repeatedly until
    # the builds together last long enough for the count to be meaningful.
    intervals = []
    try:
        time.sleep(0.05)
        while sum(t1 - t0 for t0, t1 in intervals) < 0.5 and len(intervals) < 100:
            t0 = time.perf_counter()
            graph = skelgraph.build(points, "maze")
            intervals.append((t0, time.perf_counter()))
            assert graph.num_vertices > 20
    finally:
        stop.set()
        thread.join()
    # Progress strictly inside a build: with the GIL held the counter could not run at all
    # between a build's first and last moments.
    inside = 0
    for t0, t1 in intervals:
        margin = 0.1 * (t1 - t0)
        inside += sum(1 for t in stamps if t0 + margin < t < t1 - margin)
    total = sum(t1 - t0 for t0, t1 in intervals)
    assert total > 0.05
    assert inside >= 20 * len(intervals), (inside, len(intervals), total)


def test_threads_give_the_same_graph_and_limits_are_checked(maze_points, workdir):
    for threads in (1, 2):
        skelgraph.build(maze_points, "maze", threads=threads).save(
            workdir / f"t{threads}.json", timings=False)
    assert (workdir / "t1.json").read_bytes() == (workdir / "t2.json").read_bytes()
    with pytest.raises(ValueError, match="threads"):
        skelgraph.build(maze_points, "maze", threads=0)
    with pytest.raises((ValueError, RuntimeError), match="memory limit"):
        skelgraph.build(maze_points, "maze", memory_limit_mb=0.01)


def test_a_map_without_ground_gets_the_artificial_floor_with_a_warning(workdir):
    path = workdir / "forest_without_ground.pcd"
    run_cli("-q", "gen", "forest", "--no-floor", "--size", 12, "-o", path)
    with pytest.warns(UserWarning, match="artificial_floor=true"):
        graph = skelgraph.build(str(path), "outdoor")
    assert graph.meta["params"]["artificial_floor"] is True
    # near the ground: the floor checks keep it within max_ray_length of the artificial floor
    assert graph.meta["start"][2] < graph.meta["params"]["max_ray_length"]
