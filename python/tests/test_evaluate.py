"""evaluate(): the report of `skelgraph eval --json`, as a dict."""

import json
import math

import pytest

import skelgraph
from conftest import run_cli


def without_times(report):
    out = json.loads(json.dumps(report))  # plain lists, NaN kept
    out.pop("timings_s")
    for key in ("median_time_us", "median_grid_time_us"):
        out["queries"].pop(key)
    return out


def test_report(maze_graph, maze_points):
    r = skelgraph.evaluate(maze_graph, maze_points, queries=30, seed=3)
    assert set(r) == {"margin_m", "grid_resolution_m", "counts", "validity", "free_space",
                      "coverage", "queries", "timings_s"}
    assert r["margin_m"] == maze_graph.meta["params"]["search_margin"]
    counts = maze_graph.meta["counts"]
    assert r["counts"]["nodes"] == counts["nodes"] and r["counts"]["edges"] == counts["edges"]
    assert r["counts"]["components"] == 1
    assert r["validity"]["valid_vertex_fraction"] == 1.0
    assert r["validity"]["valid_edge_fraction"] == 1.0
    assert r["validity"]["invalid_edges"] == 0
    assert r["coverage"]["fraction"] > 0.9
    assert r["queries"]["count"] == 30
    assert r["queries"]["success_rate"] > 0.9


def test_same_numbers_as_cli(maze_graph, maze_graph_file, maze_pcd):
    r = skelgraph.evaluate(maze_graph, maze_pcd, queries=20, seed=5)  # a map file works too
    cli = json.loads(run_cli("eval", maze_graph_file, "--map", maze_pcd, "--queries", 20,
                             "--seed", 5, "--json").stdout)
    assert without_times(r) == without_times(cli)


def test_defaults_and_stored_map(maze_graph):
    r = skelgraph.evaluate(maze_graph, queries=0)  # graph.map
    assert r["queries"]["count"] == 0 and math.isnan(r["queries"]["success_rate"])
    r = skelgraph.evaluate(maze_graph, margin=0.2, queries=5, seed=2, samples=100)
    assert r["margin_m"] == 0.2 and r["coverage"]["samples"] == 100


def test_errors(maze_graph_file, maze_points):
    g = skelgraph.Graph.load(maze_graph_file)
    with pytest.raises(RuntimeError, match="no map"):
        skelgraph.evaluate(g)
    with pytest.raises(ValueError, match="map: expected an"):
        skelgraph.evaluate(g, maze_points[:, :2])


def test_inside_mode_same_numbers_as_cli(maze_graph, maze_graph_file, maze_pcd):
    r = skelgraph.evaluate(maze_graph, maze_pcd, queries=10, seed=2, inside=True)
    cli = json.loads(run_cli("eval", maze_graph_file, "--map", maze_pcd, "--queries", 10,
                             "--seed", 2, "--inside", "--json").stdout)
    assert without_times(r) == without_times(cli)
    assert r["free_space"]["inside_mode"] is True
    assert r["free_space"]["vertices_outside"] == 0  # a walled maze is all inside
    assert r["free_space"]["inside_cells"] > 0
