"""Files: graph save/load round trip, JSON text, maps, networkx, and file errors."""

import os

import numpy as np
import pytest

import skelgraph
from conftest import cli_error, read_json, sample_map


def assert_same_graph(a, b):
    assert np.array_equal(a.vertices, b.vertices)
    assert np.array_equal(a.kinds, b.kinds)
    assert np.array_equal(a.clearance, b.clearance)
    assert np.array_equal(a.edges, b.edges)
    assert np.array_equal(a.edge_lengths, b.edge_lengths)


def test_save_load_round_trip(maze_graph, workdir):
    path = workdir / "round_trip.json"
    maze_graph.save(path)
    loaded = skelgraph.Graph.load(path)
    assert_same_graph(loaded, maze_graph)
    assert loaded.meta == maze_graph.meta  # timings included by default
    again = workdir / "round_trip_2.json"
    loaded.save(str(again))
    assert again.read_bytes() == path.read_bytes()
    data = read_json(path)
    assert data["format"] == "skelgraph" and len(data["vertices"]) == maze_graph.num_vertices
    assert [v["kind"] for v in data["vertices"]] == [
        skelgraph.KIND_NAMES[k] for k in maze_graph.kinds]


def test_save_without_timings(maze_graph, maze_graph_file):
    assert "timings_s" not in read_json(maze_graph_file)["meta"]
    assert maze_graph.to_json(timings=False) == maze_graph_file.read_text()


def test_json_text_round_trip(maze_graph):
    text = maze_graph.to_json()
    g = skelgraph.Graph.from_json(text)
    assert_same_graph(g, maze_graph)
    assert g.to_json() == text
    with pytest.raises(RuntimeError, match="invalid JSON"):
        skelgraph.Graph.from_json("{")
    with pytest.raises(RuntimeError, match="not a skelgraph graph file"):
        skelgraph.Graph.from_json('{"format": "other"}')


def test_graph_file_errors(workdir, maze_pcd):
    missing = workdir / "missing.json"
    with pytest.raises(FileNotFoundError) as e:
        skelgraph.Graph.load(missing)
    assert str(missing) in str(e.value)
    bad = workdir / "bad.json"
    bad.write_text('{"format": "skelgraph", "version": 1, "vertices": [{"id": 3}]}')
    with pytest.raises(OSError) as e:
        skelgraph.Graph.load(bad)
    assert str(e.value) == cli_error("eval", bad, "--map", maze_pcd)
    with pytest.raises(OSError, match="cannot write"):
        skelgraph.Graph.load(workdir / "python_graph.json").save(workdir / "no_dir" / "g.json")
    with pytest.raises(TypeError):
        skelgraph.Graph.load(3)


def test_map_files(workdir, maze_points):
    for ext in (".pcd", ".ply"):
        path = workdir / ("map" + ext)
        skelgraph.save_map(path, maze_points)
        assert np.array_equal(skelgraph.load_map(path), maze_points)
    with pytest.raises(ValueError, match="use a .pcd or .ply"):
        skelgraph.save_map(workdir / "map.txt", maze_points)


def test_map_file_errors(workdir, maze_pcd):
    missing = workdir / "missing.pcd"
    with pytest.raises(FileNotFoundError) as e:
        skelgraph.load_map(missing)
    assert str(e.value) == cli_error("build", missing, "-o", workdir / "x.json")
    empty = workdir / "empty.pcd"
    empty.write_bytes(b"")
    with pytest.raises(OSError) as e:
        skelgraph.load_map(empty)
    assert str(e.value) == cli_error("build", empty, "-o", workdir / "x.json")
    with pytest.raises(OSError, match="is a directory"):
        skelgraph.load_map(workdir)
    with pytest.raises(FileNotFoundError):
        skelgraph.build(missing)


def test_pathlike_and_str_paths(maze_pcd):
    assert np.array_equal(skelgraph.load_map(maze_pcd), skelgraph.load_map(os.fspath(maze_pcd)))


def test_to_networkx(maze_graph):
    nx = pytest.importorskip("networkx")
    G = maze_graph.to_networkx()
    assert isinstance(G, nx.Graph)
    assert G.number_of_nodes() == maze_graph.num_vertices
    assert G.number_of_edges() == maze_graph.num_edges
    for i in (0, maze_graph.num_vertices - 1):
        node = G.nodes[i]
        assert node["position"] == tuple(maze_graph.vertices[i])
        assert node["kind"] == skelgraph.KIND_NAMES[maze_graph.kinds[i]]
        assert node["clearance"] == maze_graph.clearance[i]
    (s, t), length = maze_graph.edges[0], maze_graph.edge_lengths[0]
    assert G.edges[int(s), int(t)]["length"] == length
    assert G.graph["meta"]["counts"]["edges"] == maze_graph.num_edges
    assert nx.number_connected_components(G) == maze_graph.connected_components()[0]
    path = nx.shortest_path(G, 0, maze_graph.num_vertices - 1, weight="length")
    assert path[0] == 0


def test_scene_generation():
    assert "maze" in skelgraph.scene_names()
    scene = skelgraph.generate_scene("office", seed=3, size=12)
    assert scene["points"].dtype == np.float32 and scene["points"].shape[1] == 3
    assert scene["probes"].shape[1] == 3
    with pytest.raises(ValueError, match="maze"):
        skelgraph.generate_scene("castle")


def test_loads_a_shared_sample_map():
    points = skelgraph.load_map(sample_map("geb079.pcd"))
    assert points.shape == (185673, 3)  # as the maps' README says
