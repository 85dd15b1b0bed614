"""Tiled builds in three steps (TiledBuild) and fanned out on Dask (skelgraph.distributed):
the same graph file as `skelgraph build --tile-size`, byte for byte, at every worker count."""

import os
import pickle
import subprocess
import sys
import time

import pytest

import skelgraph
from conftest import run_cli
from skelgraph import distributed

TILE = "8"


@pytest.fixture(scope="module")
def maze(tmp_path_factory):
    folder = tmp_path_factory.mktemp("distributed")
    scene = skelgraph.generate_scene("maze", size=20, seed=4)
    path = folder / "maze.pcd"
    skelgraph.save_map(path, scene["points"])
    return folder, path


@pytest.fixture(scope="module")
def cli_graph(maze):
    folder, path = maze
    out = folder / "cli.json"
    run_cli("build", path, "-o", out, "--preset", "maze", "--tile-size", TILE, "--no-timings")
    return out.read_text()


def module_env():
    """The environment for `python3 -m skelgraph.distributed`: this skelgraph on its path."""
    env = dict(os.environ)
    here = os.path.dirname(os.path.dirname(os.path.abspath(skelgraph.__file__)))
    env["PYTHONPATH"] = os.pathsep.join(p for p in (here, env.get("PYTHONPATH")) if p)
    return env


def test_three_steps_give_the_cli_graph(maze, cli_graph):
    folder, path = maze
    job = skelgraph.TiledBuild(path, preset="maze", tile_size=float(TILE))
    assert job.tiles > 1
    texts = [job.build_tile(t) for t in reversed(range(job.tiles))][::-1]
    graph = job.finish(texts)
    out = folder / "steps.json"
    graph.save(out, timings=False)
    assert out.read_text() == cli_graph
    # build() with the same keywords, and a pickled job (what a worker gets), agree.
    built = skelgraph.build(path, preset="maze", tile_size=float(TILE), threads=2)
    assert built.to_json(timings=False) == graph.to_json(timings=False)
    again = pickle.loads(pickle.dumps(job))
    assert again.tiles == job.tiles and again.bounds == job.bounds
    assert again.build_tile(1) == texts[1]
    with pytest.raises(ValueError):
        job.build_tile(job.tiles)
    with pytest.raises(ValueError):
        job.finish(texts[:-1])
    with pytest.raises(ValueError):
        skelgraph.TiledBuild(path, preset="maze", tile_size=0.0)


def run_distributed(maze, workers):
    folder, path = maze
    out = folder / f"dask{workers}.json"
    env = module_env()
    started = time.perf_counter()
    result = subprocess.run(
        [sys.executable, "-m", "skelgraph.distributed", str(path), "-o", str(out), "--preset",
         "maze", "--tile-size", TILE, "--workers", str(workers), "--no-timings"],
        capture_output=True, text=True, env=env, timeout=300)
    assert result.returncode == 0, result.stderr
    assert "tiles on %d local workers" % workers in result.stderr
    return out.read_text(), time.perf_counter() - started


def test_dask_gives_the_cli_graph_at_every_worker_count(maze, cli_graph):
    one, one_s = run_distributed(maze, 1)
    two, two_s = run_distributed(maze, 2)
    assert one == cli_graph
    assert two == cli_graph
    print(f"dask: 1 worker {one_s:.1f} s, 2 workers {two_s:.1f} s (with the cluster's start)")


def test_dask_errors_are_one_line(maze):
    folder, path = maze

    def fails(*args, says):
        result = subprocess.run(
            [sys.executable, "-m", "skelgraph.distributed", *map(str, args), "--tile-size",
             TILE, "--workers", "1"], capture_output=True, text=True, env=module_env(),
            timeout=120)
        assert result.returncode == 2, result.stderr
        lines = result.stderr.strip().splitlines()
        assert lines[-1].startswith("skelgraph.distributed: error:"), result.stderr
        assert says in lines[-1], result.stderr
        assert not (folder / "x.json").exists()

    fails(folder / "missing.pcd", "-o", folder / "x.json", says="missing.pcd")
    fails(path, "-o", folder / "x.txt", says=".json, .graphml")
    fails(path, "-o", path, says="name the graph")
    fails(path, "-o", folder / "x.json", "--set", "serch_margin=0.3", says="serch_margin")
    fails(path, "-o", folder / "x.json", "--threads", "0", says="threads")
    # Bounds that start with a minus sign, as `skelgraph build` takes them.
    result = subprocess.run(
        [sys.executable, "-m", "skelgraph.distributed", str(path), "-o", str(folder / "b.json"),
         "--tile-size", TILE, "--workers", "1", "--bounds", "-10,-10,0,10,10,2.5",
         "--no-timings", "--preset", "maze"],
        capture_output=True, text=True, env=module_env(), timeout=120)
    assert result.returncode == 0, result.stderr
    assert (folder / "b.json").exists()


def test_build_distributed_with_a_client(maze, cli_graph):
    from dask.distributed import Client, LocalCluster
    folder, path = maze
    job = skelgraph.TiledBuild(path, preset="maze", tile_size=float(TILE))
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        graph, tiles_s = distributed.build_distributed(job, client)
    assert tiles_s > 0
    assert graph.to_json(timings=False) == skelgraph.build(
        path, preset="maze", tile_size=float(TILE)).to_json(timings=False)


@pytest.fixture(scope="module")
def tiles(maze):
    folder, path = maze
    out = folder / "tiles"
    run_cli("tile", path, "-o", out, "--preset", "maze", "--tile-size", TILE)
    return out


def test_a_folder_of_tiles_gives_the_cli_graph(maze, cli_graph, tiles):
    folder, path = maze
    store = skelgraph.TileStore(str(tiles))
    assert store.tiles > 1
    assert store.map == str(path)
    texts = [store.build_tile(t) for t in range(store.tiles)]
    graph = store.finish(texts)
    out = folder / "store.json"
    graph.save(out, timings=False)
    assert out.read_text() == cli_graph
    assert store.build(workers=2).to_json(timings=False) == graph.to_json(timings=False)
    # A worker gets the folder's path and reads the tiles itself.
    again = pickle.loads(pickle.dumps(store))
    assert again.folder == store.folder and again.build_tile(1) == texts[1]
    with pytest.raises(ValueError):
        store.build_tile(store.tiles)
    with pytest.raises(ValueError):
        store.finish(texts[:-1])
    with pytest.raises(RuntimeError, match="no tiles.json"):
        skelgraph.TileStore(str(folder))

    # cut_tiles() writes what `skelgraph tile` writes.
    cut = skelgraph.cut_tiles(str(path), str(folder / "cut"), preset="maze",
                              tile_size=float(TILE))
    assert cut.tiles == store.tiles
    assert (folder / "cut" / "tiles.json").read_text() == (tiles / "tiles.json").read_text()
    with pytest.raises(RuntimeError, match="not empty"):
        skelgraph.cut_tiles(str(path), str(folder), preset="maze", tile_size=float(TILE))


def test_dask_on_a_folder_of_tiles_gives_the_cli_graph(maze, cli_graph, tiles):
    folder, _ = maze
    out = folder / "dask_tiles.json"
    result = subprocess.run(
        [sys.executable, "-m", "skelgraph.distributed", str(tiles), "-o", str(out), "--workers",
         "2", "--no-timings"], capture_output=True, text=True, env=module_env(), timeout=300)
    assert result.returncode == 0, result.stderr
    assert out.read_text() == cli_graph
    refused = subprocess.run(
        [sys.executable, "-m", "skelgraph.distributed", str(tiles), "-o", str(out), "--workers",
         "1", "--preset", "cave"], capture_output=True, text=True, env=module_env(), timeout=120)
    assert refused.returncode == 2
    assert "--preset: a folder of tiles was cut" in refused.stderr
