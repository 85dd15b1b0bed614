"""OnlineSkeleton and simulate_scans: the skeleton of a map that grows, update by update."""

import numpy as np
import pytest

import skelgraph


@pytest.fixture(scope="module")
def sequence():
    return skelgraph.simulate_scans("maze", scans=6, sensor_range=6.0, size=24)


def test_scans_come_from_a_clear_path(sequence):
    scans = sequence["scans"]
    assert len(scans) == 6
    assert sequence["preset"] == "maze"
    for scan in scans:
        assert scan["points"].dtype == np.float32 and scan["points"].shape[1] == 3
        assert len(scan["points"]) > 100
        reach = np.linalg.norm(scan["points"] - scan["sensor"].astype(np.float32), axis=1)
        assert reach.max() <= 6.0 + 1e-4
    again = skelgraph.simulate_scans("maze", scans=6, sensor_range=6.0, size=24)
    for a, b in zip(scans, again["scans"]):
        assert np.array_equal(a["points"], b["points"])


def test_every_update_is_valid_and_the_same_as_one_update_with_everything(sequence):
    online = skelgraph.OnlineSkeleton("maze", sequence["bounds"], engine="tiles", tile_size=8.0)
    assert online.tile_size == 8.0
    assert online.tile_overlap == pytest.approx(1.5 * 4.5)
    total = 0
    for scan in sequence["scans"]:
        update = online.add_points(scan["points"])
        total += update["points_added"]
        assert update["points_total"] == total == len(online.points)
        assert 0 <= update["tiles_rebuilt"] <= update["tiles"]
        graph = online.graph
        assert len(graph.vertices) > 0
        report = skelgraph.evaluate(graph, online.points, queries=0, samples=0)
        assert report["validity"]["valid_vertex_fraction"] == 1.0
        assert report["validity"]["valid_edge_fraction"] == 1.0
    at_once = skelgraph.OnlineSkeleton("maze", sequence["bounds"], engine="tiles", tile_size=8.0,
                                       workers=2)
    at_once.add_points(online.points)
    assert at_once.graph.to_json(timings=False) == online.graph.to_json(timings=False)
    # The graph plans in the map so far.
    v = online.graph.vertices
    path = online.graph.plan(v[0], v[-1])
    assert path.shape[1] == 3


def test_the_local_engine_is_the_default_valid_at_every_step_and_deterministic(sequence):
    online = skelgraph.OnlineSkeleton("maze", sequence["bounds"])
    again = skelgraph.OnlineSkeleton("maze", sequence["bounds"], engine="local", threads=2)
    for scan in sequence["scans"]:
        update = online.add_points(scan["points"])
        again.add_points(scan["points"])
        assert update["tiles"] == 0
        graph = online.graph
        assert len(graph.vertices) > 0
        report = skelgraph.evaluate(graph, online.points, queries=0, samples=0)
        assert report["validity"]["valid_vertex_fraction"] == 1.0
        assert report["validity"]["valid_edge_fraction"] == 1.0
        assert again.graph.to_json(timings=False) == graph.to_json(timings=False)


def test_points_already_in_the_map_add_nothing(sequence):
    online = skelgraph.OnlineSkeleton("maze", sequence["bounds"], engine="tiles", tile_size=8.0)
    first = sequence["scans"][0]["points"]
    online.add_points(first)
    again = online.add_points(first)
    assert again["points_added"] == 0 and again["tiles_rebuilt"] == 0
    assert online.add_points(np.zeros((0, 3)))["points_added"] == 0


def test_bad_arguments():
    bounds = ((0, 0, 0), (10, 10, 3))
    with pytest.raises(ValueError):
        skelgraph.OnlineSkeleton("maze", ((0, 0, 0), (10, 10, 0)))
    with pytest.raises(ValueError):
        skelgraph.OnlineSkeleton("maze", bounds, engine="tiles", tile_size=-1.0)
    with pytest.raises(ValueError):
        skelgraph.OnlineSkeleton("maze", bounds, engine="tiles", workers=0)
    with pytest.raises(ValueError, match="engine"):
        skelgraph.OnlineSkeleton("maze", bounds, engine="fast")
    with pytest.raises(ValueError):
        skelgraph.OnlineSkeleton("maze", bounds, threads=1000)
    online = skelgraph.OnlineSkeleton("maze", bounds)
    with pytest.raises(ValueError):
        online.add_points(np.zeros((5, 2)))
    with pytest.raises(ValueError):
        skelgraph.simulate_scans("maze", sensor_range=0.0)
