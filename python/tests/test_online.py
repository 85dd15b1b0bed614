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


def test_observed_space_keeps_the_graph_to_what_the_rays_saw(sequence):
    online = skelgraph.OnlineSkeleton("maze", sequence["bounds"], observed_space=True)
    points_only = skelgraph.OnlineSkeleton("maze", sequence["bounds"])
    for scan in sequence["scans"]:
        online.add_scan(scan["points"], scan["sensor"])
        points_only.add_points(scan["points"])
        assert online.seen_free(scan["sensor"])
        assert online.outside_seen_space() == 0
        graph = online.graph
        assert len(graph.vertices) > 0
        report = skelgraph.evaluate(graph, online.points, queries=0, samples=0)
        assert report["validity"]["valid_vertex_fraction"] == 1.0
        assert report["validity"]["valid_edge_fraction"] == 1.0
    assert np.array_equal(online.points, points_only.points)
    # The points alone let vertices stand where no ray has been.
    unseen = [v for v in points_only.graph.vertices if not online.seen_free(v)]
    seen = [v for v in online.graph.vertices if not online.seen_free(v)]
    assert len(unseen) > len(seen)


def test_observed_free_voxels_open_space_to_the_graph():
    # A closed room 10 x 10 x 3 m; its free voxels come half by half.
    step = np.arange(0, 10.05, 0.1)
    u, v = np.meshgrid(step, step)
    floor = np.stack([u.ravel(), v.ravel(), np.zeros(u.size)], axis=1)
    s, w = np.meshgrid(step, np.arange(0, 3.05, 0.1))
    s, w = s.ravel(), w.ravel()
    walls = [np.stack(c, axis=1) for c in ((s, 0 * s, w), (s, 0 * s + 10, w),
                                           (0 * s, s, w), (0 * s + 10, s, w))]
    room = np.concatenate([floor, floor + [0, 0, 3]] + walls)
    online = skelgraph.OnlineSkeleton("machine_hall", ((-0.5, -0.5, -0.5), (10.5, 10.5, 3.5)),
                                      observed_space=True)
    online.add_observed(room, np.array([[0, 0, 0]]), np.array([[5, 10, 3]]))
    assert 0 < len(online.graph.vertices)
    assert online.graph.vertices[:, 0].max() < 6
    online.add_observed(np.zeros((0, 3)), np.array([[5, 0, 0]]), np.array([[10, 10, 3]]))
    assert online.graph.vertices[:, 0].max() > 7
    assert online.outside_seen_space() == 0
    with pytest.raises(ValueError):
        online.add_observed(room, np.zeros((2, 3)), np.zeros((1, 3)))
    with pytest.raises(ValueError, match="observed"):
        skelgraph.OnlineSkeleton("maze", ((0, 0, 0), (10, 10, 3))).add_scan(room, (1, 1, 1))
