"""A tiled build fanned out on Dask: `skelgraph build MAP --tile-size T` with the tiles built
by the workers of a dask.distributed cluster, and stitched here by the library.

    python3 -m skelgraph.distributed MAP -o GRAPH --preset P --tile-size T [--workers N]
    python3 -m skelgraph.distributed MAP -o GRAPH --tile-size T --scheduler tcp://host:8786
    python3 -m skelgraph.distributed FOLDER -o GRAPH [--workers N]

With --workers N (default 2) a LocalCluster of N worker processes runs here; --scheduler
names a running cluster's scheduler instead. The graph is the one `skelgraph build` writes
with the same options, byte for byte with --no-timings, whatever the number of workers.
Given a folder of tiles (`skelgraph tile MAP -o FOLDER --tile-size T`) instead of a map, the
workers read only their tiles' files (the folder must be readable where they run) and nothing
of the map is sent to them; the graph is then `skelgraph build FOLDER`'s.
In Python: build_distributed(job, client) with a TiledBuild or a TileStore and a
dask.distributed Client.
"""

import argparse
import os
import sys
import time

import skelgraph


def _build_tile(job, tile):
    """On a worker: tile `tile` of the job, as graph-file text."""
    return job.build_tile(tile)


def build_distributed(job, client):
    """The graph of a TiledBuild or a TileStore, its tiles built by the client's workers (the
    job is sent to each worker once: a TiledBuild with the map's points, a TileStore as its
    folder's path) and stitched here. Returns (graph, seconds building the tiles)."""
    started = time.perf_counter()
    shared = client.scatter(job, broadcast=True)
    futures = [client.submit(_build_tile, shared, t, pure=False) for t in range(job.tiles)]
    texts = client.gather(futures)
    tiles_s = time.perf_counter() - started
    return job.finish(texts), tiles_s


GRAPH_FORMATS = (".json", ".graphml", ".ply", ".obj")


def parse_args(argv):
    """The command line as `skelgraph build` takes it (a --bounds value may start with '-')."""
    argv = list(argv)
    for i, arg in enumerate(argv[:-1]):
        if arg == "--bounds":
            argv[i:i + 2] = ["--bounds=" + argv[i + 1]]
            break
    parser = argparse.ArgumentParser(
        prog="python3 -m skelgraph.distributed",
        description="A tiled build (skelgraph build --tile-size) with its tiles built on a "
                    "Dask cluster.")
    parser.add_argument("map", help="map file (any format skelgraph build reads), or a folder "
                                    "of tiles written by skelgraph tile")
    parser.add_argument("-o", "--output", required=True,
                        help="graph file (.json, .graphml, .ply, .obj)")
    parser.add_argument("--preset", help="parameter preset (default: maze values)")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="override one parameter (repeatable)")
    parser.add_argument("--tile-size", type=float,
                        help="m, above 0 (required for a map; a folder has its own)")
    parser.add_argument("--tile-overlap", type=float, help="m (default: max_ray_length)")
    parser.add_argument("--bounds", help="xmin,ymin,zmin,xmax,ymax,zmax (default: suggested)")
    parser.add_argument("--threads", type=int, default=1, help="threads of each tile's build")
    parser.add_argument("--memory-limit", type=float, default=4096, metavar="MB",
                        help="cap on each tile's grids and indices (default 4096)")
    parser.add_argument("--backend", default="auto", choices=["auto", "kdtree", "grid"])
    parser.add_argument("--unknown", choices=["occupied", "free"],
                        help="OctoMap unknown space (default occupied)")
    parser.add_argument("--remove-outliers", action="store_true")
    parser.add_argument("--no-timings", action="store_true",
                        help="leave timings out, so equal inputs give byte-identical files")
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, default=2,
                       help="worker processes of a local cluster (default 2)")
    where.add_argument("--scheduler", help="address of a running cluster's scheduler")
    return parser.parse_args(argv)


def params_of(args):
    """--preset, then each --set, as `skelgraph build` applies them (ValueError names the
    parameter)."""
    params = skelgraph.Params(args.preset) if args.preset else skelgraph.Params()
    for item in args.set:
        key, sep, value = item.partition("=")
        if not sep:
            raise ValueError(f"--set {item}: expected KEY=VALUE")
        key = key.strip()
        if key not in params.to_dict():
            raise ValueError(f"--set {item}: no parameter named '{key}'")
        setattr(params, key, value.strip())
    return params


def is_tile_folder(path):
    """Whether `path` is a folder of tiles (it holds a tiles.json)."""
    return os.path.isdir(path) and os.path.exists(os.path.join(path, "tiles.json"))


def job_of(args):
    """The TileStore of a folder of tiles, or the TiledBuild of a map, from the options."""
    if is_tile_folder(args.map):
        fixed = [name for name, given in (
            ("--preset", args.preset), ("--set", args.set), ("--tile-size", args.tile_size),
            ("--tile-overlap", args.tile_overlap is not None), ("--bounds", args.bounds),
            ("--unknown", args.unknown), ("--remove-outliers", args.remove_outliers)) if given]
        if fixed:
            raise ValueError(f"{fixed[0]}: a folder of tiles was cut with its parameters, "
                             "bounds and tiles (see its tiles.json); cut the map again to "
                             "change them")
        return skelgraph.TileStore(args.map, threads=args.threads,
                                   memory_limit_mb=args.memory_limit, backend=args.backend)
    if args.tile_size is None:
        raise ValueError("--tile-size: required for a map (a folder of tiles has its own)")
    bounds = None
    if args.bounds:
        b = [float(v) for v in args.bounds.split(",")]
        if len(b) != 6:
            raise ValueError("--bounds: expected six numbers")
        bounds = (tuple(b[:3]), tuple(b[3:]))
    return skelgraph.TiledBuild(
        args.map, params_of(args), bounds, tile_size=args.tile_size,
        tile_overlap=args.tile_overlap, threads=args.threads,
        memory_limit_mb=args.memory_limit, backend=args.backend,
        unknown=args.unknown or "occupied", remove_outliers=args.remove_outliers)


def check_output(args):
    """Refuses, before any work, an output that would overwrite the map or whose format is
    unknown."""
    if os.path.splitext(args.output)[1].lower() not in GRAPH_FORMATS:
        raise ValueError(f"-o {args.output}: name the graph .json, .graphml, .ply or .obj")
    if os.path.exists(args.output) and os.path.exists(args.map) and \
            os.path.samefile(args.output, args.map):
        raise ValueError(f"-o {args.output}: that is the map; name another file")


def main(argv=None):
    """python3 -m skelgraph.distributed: exits 0 with the graph written, else 2 with one
    line saying why (nothing written)."""
    args = parse_args(sys.argv[1:] if argv is None else argv)
    try:
        from dask.distributed import Client, LocalCluster
    except ImportError:
        sys.exit("skelgraph.distributed needs dask.distributed (Debian: python3-distributed)")
    try:
        check_output(args)
        job = job_of(args)
        for note in job.notes:
            print("note: " + note, file=sys.stderr)
        if args.scheduler:
            with Client(args.scheduler) as client:
                graph, tiles_s = build_distributed(job, client)
            where = args.scheduler
        else:
            if args.workers < 1:
                raise ValueError("--workers: must be 1 or more")
            with LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True,
                              dashboard_address=None) as cluster, Client(cluster) as client:
                graph, tiles_s = build_distributed(job, client)
            where = f"{args.workers} local workers"
        graph.save(args.output, timings=not args.no_timings)
    except Exception as error:  # one line, as the CLI, whatever failed (workers included)
        print(f"skelgraph.distributed: error: {error}", file=sys.stderr)
        sys.exit(2)
    print(f"wrote {args.output}: {len(graph.vertices)} vertices, {len(graph.edges)} edges; "
          f"{job.tiles} tiles on {where} in {tiles_s:.2f} s", file=sys.stderr)


if __name__ == "__main__":
    main()
