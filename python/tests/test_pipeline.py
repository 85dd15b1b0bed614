"""build(path) and `skelgraph build path` run the same library pipeline: byte-identical graph
files for every map format, with no option pinned on either side; load_map reads them all."""

import json

import numpy as np
import pytest

import skelgraph
from conftest import run_cli

ROOM_RES = 0.2  # voxel and mesh-room scale (m)


def room_triangles():
    """A closed 6 x 4 x 2.4 m box room with a 0.6 m square pillar: (T, 3, 3) triangles."""
    def box(lo, hi):
        (x0, y0, z0), (x1, y1, z1) = lo, hi
        c = [(x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0),
             (x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)]
        quads = [(0, 1, 2, 3), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)]
        return [tri for a, b, cc, d in quads for tri in ((c[a], c[b], c[cc]), (c[a], c[cc], c[d]))]
    return np.array(box((0, 0, 0), (6, 4, 2.4)) + box((2.7, 1.7, 0), (3.3, 2.3, 2.4)), float)


def write_stl(path, triangles):
    lines = ["solid room"]
    for t in triangles:
        lines += ["facet normal 0 0 0", " outer loop"]
        lines += [f"  vertex {x:.6f} {y:.6f} {z:.6f}" for x, y, z in t]
        lines += [" endloop", "endfacet"]
    path.write_text("\n".join(lines + ["endsolid room", ""]))


def write_obj(path, triangles):
    lines = [f"v {x:.6f} {y:.6f} {z:.6f}" for t in triangles for x, y, z in t]
    lines += [f"f {3 * i + 1} {3 * i + 2} {3 * i + 3}" for i in range(len(triangles))]
    path.write_text("\n".join(lines) + "\n")


def write_bt(path, voxels, res):
    """An OctoMap binary file (.bt) of leaves at the finest depth: voxels maps a key triple
    (0..65535, 32768 at the origin) to True (occupied) or False (free); the rest is unknown.
    Each node is two bytes of 2-bit child codes (0 none, 1 free leaf, 2 occupied, 3 inner),
    children depth first, as liboctomap's writeBinary writes them."""
    data = bytearray()
    nodes = 1

    def write_node(items, depth):
        nonlocal nodes
        bit = 15 - depth
        children = [[] for _ in range(8)]
        for item in items:
            (kx, ky, kz), _ = item
            children[((kx >> bit) & 1) | (((ky >> bit) & 1) << 1) | (((kz >> bit) & 1) << 2)].append(
                item)
        codes = []
        for child in children:
            nodes += bool(child)
            codes.append(0 if not child else 3 if depth < 15 else 2 if child[0][1] else 1)
        data.extend([sum(c << (2 * i) for i, c in enumerate(codes[:4])),
                     sum(c << (2 * i) for i, c in enumerate(codes[4:]))])
        for child in children:
            if child and depth < 15:
                write_node(child, depth + 1)

    write_node(sorted(voxels.items()), 0)
    header = f"# Octomap OcTree binary file\nid OcTree\nsize {nodes}\nres {res}\ndata\n"
    path.write_bytes(header.encode() + bytes(data))


def room_voxels():
    """Free inside a 6 x 4 x 2.4 m room of ROOM_RES voxels, occupied walls, floor, ceiling and
    a pillar; unknown outside."""
    nx, ny, nz = 30, 20, 12
    voxels = {}
    for i in range(-1, nx + 1):
        for j in range(-1, ny + 1):
            for k in range(-1, nz + 1):
                wall = not (0 <= i < nx and 0 <= j < ny and 0 <= k < nz)
                pillar = 13 <= i < 17 and 8 <= j < 12
                voxels[(32768 + i, 32768 + j, 32768 + k)] = wall or pillar
    return voxels


@pytest.fixture(scope="module")
def maps(workdir, maze_pcd, maze_points):
    """name -> (map file, preset): one small map per format `skelgraph build` reads."""
    folder = workdir / "formats"
    folder.mkdir()
    ply = folder / "maze.ply"
    skelgraph.save_map(ply, maze_points)
    xyz = folder / "maze.xyz"
    np.savetxt(xyz, maze_points.astype(np.float64), fmt="%.9g")
    triangles = room_triangles()
    stl, obj = folder / "room.stl", folder / "room.obj"
    write_stl(stl, triangles)
    write_obj(obj, triangles)
    bt = folder / "room.bt"
    write_bt(bt, room_voxels(), ROOM_RES)
    return {
        "pcd": (maze_pcd, "maze"),
        "ply": (ply, "maze"),
        "xyz": (xyz, "maze"),
        "stl": (stl, "indoor_corridor"),
        "obj": (obj, "indoor_corridor"),
        "bt": (bt, "indoor_corridor"),
    }


FORMATS = ["pcd", "ply", "xyz", "stl", "obj", "bt"]


@pytest.mark.parametrize("name", FORMATS)
def test_python_and_cli_write_the_same_graph_file(maps, workdir, name):
    path, preset = maps[name]
    cli_file = workdir / f"cli_{name}.json"
    run_cli("-q", "build", path, "-o", cli_file, "--preset", preset, "--no-timings")
    graph = skelgraph.build(path, preset=preset)
    py_file = workdir / f"python_{name}.json"
    graph.save(py_file, timings=False)
    assert py_file.read_bytes() == cli_file.read_bytes()
    assert graph.to_json(timings=False) == cli_file.read_text()
    assert graph.num_vertices > 2
    meta = graph.meta
    assert meta["map"] == str(path)
    assert meta["backend"] == json.loads(cli_file.read_text())["meta"]["backend"]
    phases = [name for name in meta["timings_s"] if "." not in name]  # not expansion's parts
    assert phases == ["load", "index", "start_search", "expansion", "total"]


@pytest.mark.parametrize("name", FORMATS)
def test_load_map_reads_what_build_builds_on(maps, name):
    path, preset = maps[name]
    points = skelgraph.load_map(path, preset)
    assert points.dtype == np.float32 and points.ndim == 2 and points.shape[1] == 3
    info = json.loads(run_cli("info", path, "--preset", preset, "--json").stdout)
    assert len(points) == info["points"]
    graph = skelgraph.build(path, preset)
    assert np.array_equal(graph.map, points)
    # and the same points as an array: the same set-up, the same graph
    again = skelgraph.build(points, preset, map_name=str(path))
    assert again.to_json(timings=False) == graph.to_json(timings=False)


def test_load_map_options(maps):
    path, _ = maps["bt"]
    occupied = skelgraph.load_map(path)
    free = skelgraph.load_map(path, unknown="free")
    assert len(free) <= len(occupied)
    with pytest.raises(ValueError, match="unknown space must be occupied or free, got 'maybe'"):
        skelgraph.load_map(path, unknown="maybe")
    with pytest.raises(ValueError, match="memory_limit_mb"):
        skelgraph.load_map(path, memory_limit_mb=0)
    with pytest.raises(RuntimeError, match="memory limit"):
        skelgraph.load_map(maps["stl"][0], "indoor_corridor", memory_limit_mb=0.001)


def test_build_options_match_the_cli_flags(maps, workdir):
    path, preset = maps["pcd"]
    for flags, kwargs in [
        (["--backend", "grid"], {"backend": "grid"}),
        (["--remove-outliers"], {"remove_outliers": True}),
    ]:
        cli_file = workdir / "cli_options.json"
        run_cli("-q", "build", path, "-o", cli_file, "--preset", preset, "--no-timings", *flags)
        graph = skelgraph.build(path, preset, **kwargs)
        assert graph.to_json(timings=False) == cli_file.read_text(), flags
    with pytest.raises(ValueError, match="backend must be auto, kdtree or grid, got 'fast'"):
        skelgraph.build(path, preset, backend="fast")
    with pytest.raises(ValueError, match="params or preset, not both"):
        skelgraph.build(path, preset, preset=preset)


def test_a_map_file_given_to_a_graph_is_read_for_the_graph_s_parameters(maps, workdir):
    """Graph.load(map=FILE) and graph.map = FILE read a mesh as the CLI's eval and plan read
    it for that graph: sampled at the spacing of the graph's parameters."""
    path, preset = maps["obj"]
    params = skelgraph.Params(preset)
    params.search_margin = 0.1  # samples 0.05 m apart
    graph = skelgraph.build(path, params)
    saved = workdir / "fine_room.json"
    graph.save(saved)
    expected = skelgraph.load_map(path, params)
    assert len(expected) != len(skelgraph.load_map(path))  # the premise: the spacing matters
    loaded = skelgraph.Graph.load(saved, map=path)
    assert np.array_equal(loaded.map, expected)
    loaded.map = None
    loaded.map = path
    assert np.array_equal(loaded.map, expected)


def test_octomap_snapshots_feed_the_observed_online_skeleton(workdir):
    # The room with every wall observed, its free space first for x < 3 m only, then whole.
    voxels = room_voxels()
    half = {key: occupied for key, occupied in voxels.items()
            if occupied or key[0] - 32768 < 15}
    first, second = workdir / "room_half.bt", workdir / "room_whole.bt"
    write_bt(first, half, ROOM_RES)
    write_bt(second, voxels, ROOM_RES)
    occupied, free_min, free_max = skelgraph.load_octomap_observation(first)
    assert occupied.shape[1] == 3 and len(occupied) > 0
    assert free_min.shape == free_max.shape and (free_max > free_min).all()
    assert free_max[:, 0].max() <= 3.0 + 1e-4
    online = skelgraph.OnlineSkeleton("indoor_corridor", ((-0.4, -0.4, -0.4), (6.4, 4.4, 2.8)),
                                      observed_space=True)
    online.add_observed(occupied, free_min, free_max)
    assert len(online.graph.vertices) > 0
    assert online.graph.vertices[:, 0].max() < 3.5
    online.add_observed(*skelgraph.load_octomap_observation(second))
    assert online.graph.vertices[:, 0].max() > 4.0
    assert online.outside_seen_space() == 0
    with pytest.raises(OSError):
        skelgraph.load_octomap_observation(workdir / "missing.bt")
