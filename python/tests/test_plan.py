"""Graph.plan(): paths from start to goal with every segment clear, errors as the CLI's."""

import json

import numpy as np
import pytest

import skelgraph
from conftest import min_distance, run_cli


def far_pair(probes):
    d = np.linalg.norm(probes[:, None, :] - probes[None, :, :], axis=2)
    i, j = np.unravel_index(np.argmax(d), d.shape)
    return probes[i], probes[j]


def assert_clear(path, points, margin, step=0.02):
    for a, b in zip(path[:-1], path[1:]):
        n = max(2, int(np.ceil(np.linalg.norm(b - a) / step)) + 1)
        samples = a + np.linspace(0.0, 1.0, n)[:, None] * (b - a)
        assert min_distance(points, samples) >= margin, (a, b)


def cli_plan(graph_file, map_file, start, goal, *extra):
    out = run_cli("-q", "plan", graph_file, "--map", map_file,
                  "--from", ",".join(map(repr, map(float, start))),
                  "--to", ",".join(map(repr, map(float, goal))), *extra).stdout
    return json.loads(out)["paths"][0]


def test_path_between_far_probes(maze_graph, maze_scene, maze_points):
    start, goal = far_pair(maze_scene["probes"])
    path = maze_graph.plan(start, goal)
    assert path.dtype == np.float64 and path.ndim == 2 and path.shape[1] == 3
    assert len(path) >= 3
    assert np.array_equal(path[0], start) and np.array_equal(path[-1], goal)
    assert_clear(path, maze_points, maze_graph.meta["params"]["search_margin"])


def test_every_probe_pair_from_the_start(maze_graph, maze_scene, maze_points):
    probes = maze_scene["probes"]
    margin = maze_graph.meta["params"]["search_margin"]
    for goal in probes[1:]:
        path = maze_graph.plan(probes[0], goal)
        assert np.array_equal(path[-1], goal)
        assert_clear(path, maze_points, margin)


def test_same_path_as_cli(maze_graph, maze_graph_file, maze_pcd, maze_scene):
    start, goal = far_pair(maze_scene["probes"])
    for shortcut, extra in ((True, ()), (False, ("--no-shortcut",))):
        path = maze_graph.plan(start, goal, shortcut=shortcut)
        cli = cli_plan(maze_graph_file, maze_pcd, start, goal, *extra)
        assert cli["found"]
        assert np.array_equal(path, np.array(cli["waypoints"]))
    result = maze_graph.plan_result(start, goal)
    assert result["found"] and result["reason"] == "found" and result["message"] == ""
    assert result["length_m"] <= result["raw_length_m"] + 1e-9
    assert np.array_equal(result["waypoints"], maze_graph.plan(start, goal))


def test_no_shortcut_is_not_shorter(maze_graph, maze_scene):
    start, goal = far_pair(maze_scene["probes"])
    length = lambda p: float(np.linalg.norm(np.diff(p, axis=0), axis=1).sum())
    assert length(maze_graph.plan(start, goal, shortcut=False)) >= length(
        maze_graph.plan(start, goal)) - 1e-9


@pytest.mark.parametrize(
    "which, reason",
    [("goal_in_wall", "goal_in_obstacle"), ("start_outside", "start_outside_bounds")],
)
def test_no_path_raises_with_the_planners_message(
        maze_graph, maze_graph_file, maze_pcd, maze_scene, maze_points, which, reason):
    probe = maze_scene["probes"][0]
    if which == "goal_in_wall":
        start, goal = probe, maze_points[len(maze_points) // 3].astype(float)
    else:
        start, goal = np.array([50.0, 0.0, 1.0]), probe
    with pytest.raises(skelgraph.PlanningError) as e:
        maze_graph.plan(start, goal)
    assert isinstance(e.value, RuntimeError)
    assert e.value.reason == reason
    assert np.array_equal(e.value.goal, goal)
    cli = cli_plan(maze_graph_file, maze_pcd, start, goal)
    assert not cli["found"] and cli["reason"] == reason
    assert str(e.value) == cli["message"]
    result = maze_graph.plan_result(start, goal)
    assert not result["found"] and result["message"] == cli["message"]
    assert result["waypoints"].shape[1:] == (3,)


def test_bad_query_points(maze_graph):
    with pytest.raises(ValueError, match="start: expected three numbers"):
        maze_graph.plan((1.0, 2.0), (1.0, 2.0, 3.0))
    with pytest.raises(ValueError):
        maze_graph.plan((np.nan, 0.0, 1.0), (1.0, 2.0, 1.0))
    with pytest.raises(TypeError):
        maze_graph.plan("here", (1.0, 2.0, 1.0))
    with pytest.raises(ValueError):
        maze_graph.plan((0, 0, 1), (1, 1, 1), margin=-1.0)


def test_loaded_graph_needs_a_map(maze_graph_file, maze_pcd, maze_points, maze_graph, maze_scene):
    start, goal = far_pair(maze_scene["probes"])
    expected = maze_graph.plan(start, goal)
    g = skelgraph.Graph.load(maze_graph_file)
    assert g.map is None
    with pytest.raises(RuntimeError, match="no map"):
        g.plan(start, goal)
    assert np.array_equal(g.plan(start, goal, map=maze_points), expected)
    assert g.map is not None and g.map.shape == maze_points.shape
    g2 = skelgraph.Graph.load(maze_graph_file, map=maze_pcd)  # a map file
    assert np.array_equal(g2.plan(start, goal), expected)
    g2.map = None
    with pytest.raises(RuntimeError, match="no map"):
        g2.plan(start, goal)
    g2.map = maze_points.astype(np.float64)
    assert np.array_equal(g2.plan(start, goal), expected)


def test_map_view_outlives_a_replaced_map(maze_graph_file, maze_points):
    g = skelgraph.Graph.load(maze_graph_file, map=maze_points)
    view = g.map
    g.map = maze_points[:100]
    del g
    assert np.array_equal(view, maze_points)
