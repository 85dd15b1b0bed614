"""Graph formats read back by other tools' readers: GraphML with networkx (nodes, edges,
positions and attributes equal the JSON graph), and the convex corridors against brute
force over the map points."""

import json

import networkx as nx
import numpy as np
import pytest

import skelgraph
from conftest import read_json, run_cli


def json_graph(path):
    data = read_json(path)
    return data["vertices"], data["edges"], data["meta"]


def test_graphml_reads_back_in_networkx_equal_to_json(maze_graph, workdir):
    json_path = workdir / "formats.json"
    graphml_path = workdir / "formats.graphml"
    maze_graph.save(json_path)
    maze_graph.save(graphml_path)
    vertices, edges, meta = json_graph(json_path)
    G = nx.read_graphml(graphml_path)
    assert not G.is_directed()
    assert G.number_of_nodes() == len(vertices)
    assert G.number_of_edges() == len(edges)
    for v in vertices:
        node = G.nodes[f"n{v['id']}"]
        # Shortest round-trip numbers: exactly the JSON doubles.
        assert (node["x"], node["y"], node["z"]) == tuple(v["position"])
        assert node["kind"] == v["kind"]
        assert node["clearance"] == v["clearance"]
    for e in edges:
        data = G.edges[f"n{e['source']}", f"n{e['target']}"]
        assert data["length"] == e["length"]
    assert G.graph["map"] == meta["map"]
    assert G.graph["complete"] is meta["complete"]
    assert json.loads(G.graph["meta"]) == meta


def test_graphml_escapes_awkward_map_names(maze_graph, workdir):
    text = maze_graph.to_json(timings=False)
    data = json.loads(text)
    data["meta"]["map"] = "a & b <c> \"d\" 'e' \u00e9\u6f22\x01"
    graph = skelgraph.Graph.from_json(json.dumps(data))
    path = workdir / "awkward.graphml"
    graph.save(path)
    G = nx.read_graphml(path)
    # XML 1.0 has no control characters: \x01 becomes U+FFFD.
    assert G.graph["map"] == "a & b <c> \"d\" 'e' \u00e9\u6f22\ufffd"


def test_save_picks_the_format_like_the_cli(maze_graph, maze_graph_file, workdir):
    for fmt in ("graphml", "ply", "obj", "json"):
        by_ext = workdir / f"py_graph.{fmt}"
        by_name = workdir / f"py_graph_{fmt}.txt"
        maze_graph.save(by_ext, timings=False)
        maze_graph.save(by_name, timings=False, format=fmt.upper())
        assert by_ext.read_bytes() == by_name.read_bytes()
        cli_out = workdir / f"cli_graph.{fmt}"
        run_cli("-q", "export", maze_graph_file, "-o", cli_out, "--no-timings")
        assert cli_out.read_bytes() == by_ext.read_bytes()
    with pytest.raises(ValueError, match="json, graphml, ply, obj"):
        maze_graph.save(workdir / "graph.pcd")
    with pytest.raises(ValueError, match="dot"):
        maze_graph.save(workdir / "graph.json", format="dot")
    assert not (workdir / "graph.pcd").exists()


def test_convex_corridors_hold_no_map_point(maze_graph, maze_points):
    corridors = skelgraph.convex_corridors(maze_points, maze_graph)
    nodes = np.flatnonzero(maze_graph.kinds == skelgraph.NODE)
    assert [c["id"] for c in corridors] == list(nodes)
    points = maze_points.astype(np.float64)
    for c in corridors:
        A, b = c["A"], c["b"]
        assert A.shape == (len(b), 3) and A.dtype == np.float64
        np.testing.assert_allclose(np.linalg.norm(A, axis=1), 1.0, rtol=1e-12)
        assert np.all(A @ c["center"] < b)
        np.testing.assert_array_equal(c["center"], maze_graph.vertices[c["id"]])
        # Brute force: every map point satisfies some row with equality or beyond.
        worst = (points @ A.T - b).max(axis=1)
        assert worst.min() >= -1e-9
        # The clearance ball lies inside the obstacle planes.
        k = c["obstacle_planes"]
        gap = b[:k] - A[:k] @ c["center"]
        assert np.all(gap >= maze_graph.clearance[c["id"]] - 1e-9)
    # The graph's own map is the default; radius caps the box at radius / sqrt(3) (or the
    # clearance, where larger) from the centre.
    capped = skelgraph.convex_corridors(None, maze_graph, radius=1.0)
    assert len(capped) == len(corridors)
    for c in capped:
        half = max(1.0 / np.sqrt(3.0), maze_graph.clearance[c["id"]])
        box_b, box_A = c["b"][-6:], c["A"][-6:]
        np.testing.assert_array_equal(np.abs(box_A).sum(axis=1), 1.0)
        assert np.all(box_b - box_A @ c["center"] <= half + 1e-12)


def test_convex_corridors_match_the_cli(maze_graph_file, maze_pcd, workdir):
    out = workdir / "corridors.json"
    run_cli("-q", "export", maze_graph_file, "--map", maze_pcd, "--corridors", out)
    from_cli = read_json(out)["corridors"]
    graph = skelgraph.Graph.load(maze_graph_file)
    from_python = skelgraph.convex_corridors(maze_pcd, graph)
    assert len(from_cli) == len(from_python)
    for a, c in zip(from_cli, from_python):
        assert a["id"] == c["id"]
        np.testing.assert_array_equal(np.array(a["A"]), c["A"])
        np.testing.assert_array_equal(np.array(a["b"]), c["b"])
