// skelgraph.TiledBuild: a tiled build in its three steps (set up, each tile, stitch), for
// tiles built in other processes (skelgraph.distributed fans them out on Dask); and
// skelgraph.TileStore, the same steps on a folder of tiles (skelgraph tile), whose workers
// read only their tiles' files.

#include "common.hpp"

#include "skelgraph/graph_io.hpp"
#include "skelgraph/map_pipeline.hpp"
#include "skelgraph/tile_store.hpp"
#include "skelgraph/tiled_build.hpp"

#include <pybind11/stl.h>

#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace skelgraph::python {

namespace {

struct PyTiledBuild {
  TiledBuildJob job;
};

std::string backendName(BackendKind kind) {
  switch (kind) {
    case BackendKind::KdTree:
      return "kdtree";
    case BackendKind::Grid:
      return "grid";
    case BackendKind::Auto:
      break;
  }
  return "auto";
}

// What a worker needs of the job to build a tile, and the driver to stitch: the set-up map's
// points and name, the parameters after the ground check, the bounds and the options.
py::tuple stateOf(const PyTiledBuild& self) {
  const TiledBuildJob& job = self.job;
  const TiledBuildOptions& o = job.tiled;
  return py::make_tuple(
      cloudCopy(job.map.cloud), job.map.name, PyParams{job.params}, boundsTuple(job.bounds),
      o.tiles.tile_size, o.tiles.tile_overlap ? py::cast(*o.tiles.tile_overlap) : py::none(),
      backendName(o.backend), o.map_name, o.build.threads, o.build.memory_limit_bytes,
      boundsTuple(*o.build.map_extent), job.tiles, job.notes);
}

PyTiledBuild fromState(const py::tuple& state) {
  if (state.size() != 13) throw py::value_error("not a TiledBuild's state");
  PyTiledBuild self;
  TiledBuildJob& job = self.job;
  job.map.cloud = cloudFromArray(state[0], "points");
  job.map.name = state[1].cast<std::string>();
  job.params = state[2].cast<PyParams>().value;
  job.bounds = boundsFromObject(state[3]);
  TiledBuildOptions& o = job.tiled;
  o.tiles.tile_size = state[4].cast<double>();
  if (!state[5].is_none()) o.tiles.tile_overlap = state[5].cast<double>();
  o.backend = parseBackend(state[6].cast<std::string>());
  o.map_name = state[7].cast<std::string>();
  o.build.threads = state[8].cast<int>();
  o.build.memory_limit_bytes = state[9].cast<std::size_t>();
  o.build.map_extent = boundsFromObject(state[10]);
  job.tiles = state[11].cast<std::size_t>();
  job.notes = state[12].cast<std::vector<std::string>>();
  return self;
}

struct PyTileStore {
  TileStore store;
  StoreBuildOptions options;
};

// A worker opens the folder itself: only its path and the build options travel.
py::tuple storeState(const PyTileStore& self) {
  return py::make_tuple(self.store.folder, self.options.threads, self.options.memory_limit_bytes,
                        backendName(self.options.backend));
}

PyTileStore storeFromState(const py::tuple& state) {
  if (state.size() != 4) throw py::value_error("not a TileStore's state");
  PyTileStore self;
  self.store = openTileStore(state[0].cast<std::string>());
  self.options.threads = state[1].cast<int>();
  self.options.memory_limit_bytes = state[2].cast<std::size_t>();
  self.options.backend = parseBackend(state[3].cast<std::string>());
  return self;
}

std::vector<SkeletonGraph> tileGraphs(const std::vector<std::string>& tiles) {
  std::vector<SkeletonGraph> graphs;
  graphs.reserve(tiles.size());
  for (const std::string& text : tiles) {
    try {
      graphs.push_back(graphFromJson(text));
    } catch (const std::runtime_error& e) {
      throw std::invalid_argument(std::string("a tile's graph: ") + e.what());
    }
  }
  return graphs;
}

void bindTileStore(py::module_& m) {
  py::class_<PyTileStore> cls(m, "TileStore", R"doc(
A folder of tiles (`skelgraph tile MAP -o FOLDER --tile-size T`, or cut_tiles()), built as
`skelgraph build FOLDER` builds it: build() in one call, or build_tile(t) for each of `tiles`
tiles (anywhere the folder can be read: each reads only its tile's file) and finish(texts).
The graph is the tiled build of the map, byte for byte (apart from the timings); it has no map
(plan with one loaded from the original file). A TileStore pickles as its folder's path.

    store = skelgraph.TileStore("campus_tiles")
    graph = store.finish([store.build_tile(t) for t in range(store.tiles)])
)doc");
  cls.def(py::init([](const std::string& folder, int threads, double memory_limit_mb,
                      const std::string& backend) {
            if (threads < 1) throw py::value_error("threads: must be 1 or more");
            if (!(memory_limit_mb > 0)) throw py::value_error("memory_limit_mb: must be above 0");
            PyTileStore self;
            self.store = openTileStore(folder);
            self.options.threads = threads;
            self.options.memory_limit_bytes = std::size_t(memory_limit_mb * 1024 * 1024);
            self.options.backend = parseBackend(backend);
            return self;
          }),
          py::arg("folder"), py::kw_only(), py::arg("threads") = 1,
          py::arg("memory_limit_mb") = double(kDefaultMemoryLimitBytes >> 20),
          py::arg("backend") = "auto", R"doc(
Opens the folder's tiles.json. threads: each tile build's threads (build(workers=...) builds
tiles side by side); memory_limit_mb caps each tile's grids and indices. RuntimeError for a
folder without a tile index, or with a tile file missing.
)doc");
  cls.def_property_readonly(
      "tiles", [](const PyTileStore& self) { return self.store.size(); },
      "How many tiles the folder holds (build_tile takes 0 .. tiles - 1).");
  cls.def_property_readonly(
      "folder", [](const PyTileStore& self) { return self.store.folder; }, "The folder.");
  cls.def_property_readonly(
      "map", [](const PyTileStore& self) { return self.store.map; },
      "The map the tiles were cut from (the graph's meta map).");
  cls.def_property_readonly(
      "bounds", [](const PyTileStore& self) { return boundsTuple(self.store.bounds); },
      "((xmin, ymin, zmin), (xmax, ymax, zmax)): the bounds the cut chose.");
  cls.def_property_readonly(
      "params", [](const PyTileStore& self) { return PyParams{self.store.params}; },
      "The parameters the cut set up (the ground check's floor included).");
  cls.def_property_readonly(
      "notes", [](const PyTileStore& self) { return self.store.notes; },
      "What the cut's set-up decided on its own, a line each.");
  cls.def(
      "build_tile",
      [](const PyTileStore& self, std::size_t tile) {
        py::gil_scoped_release release;
        return graphToJson(buildStoreTile(self.store, tile, self.options), false);
      },
      py::arg("tile"), R"doc(
Builds tile `tile` from its file with the GIL released; returns its graph as graph-file (JSON)
text, for finish(). ValueError for a tile beyond the folder's.
)doc");
  cls.def(
      "finish",
      [](const PyTileStore& self, const std::vector<std::string>& tiles) {
        SkeletonGraph graph;
        {
          py::gil_scoped_release release;
          graph = finishTileStore(self.store, tileGraphs(tiles), self.options).graph;
        }
        return graphObject(std::move(graph));
      },
      py::arg("tiles"), R"doc(
Stitches the tiles' graphs (build_tile's texts, in tile order) on the folder's files into one
Graph. ValueError when there are not `tiles` texts, or one is not a graph file.
)doc");
  cls.def(
      "build",
      [](const PyTileStore& self, int workers) {
        if (workers < 1) throw py::value_error("workers: must be 1 or more");
        StoreBuildOptions options = self.options;
        options.workers = workers;
        SkeletonGraph graph;
        {
          py::gil_scoped_release release;
          graph = buildFromTileStore(self.store, options).graph;
        }
        return graphObject(std::move(graph));
      },
      py::kw_only(), py::arg("workers") = 1, R"doc(
Every tile (`workers` at once, in threads here) and the stitch: `skelgraph build FOLDER`.
)doc");
  cls.def(py::pickle([](const PyTileStore& self) { return storeState(self); },
                     [](const py::tuple& state) { return storeFromState(state); }));

  m.def(
      "cut_tiles",
      [](const py::object& points, const std::string& folder, const py::object& params,
         const py::object& bounds, const std::optional<std::string>& preset_name, double tile_size,
         std::optional<double> tile_overlap, const std::optional<std::string>& map_name,
         double memory_limit_mb, const std::string& unknown, bool remove_outliers) {
        if (!(tile_size > 0)) throw py::value_error("tile_size: must be above 0 m");
        const SkeletonParams p = paramsOrPreset(params, preset_name);
        const MapBuildOptions options =
            buildOptions(bounds, py::none(), map_name, 1, memory_limit_mb, "auto", unknown,
                         remove_outliers, tile_size, tile_overlap);
        PreparedMap prepared = preparedMap(points, p, options, map_name);
        PyTileStore self;
        {
          py::gil_scoped_release release;
          self.store = writeTileStore(prepareTiledBuild(std::move(prepared), p, options), folder);
        }
        return self;
      },
      py::arg("points"), py::arg("folder"), py::arg("params") = py::none(),
      py::arg("bounds") = py::none(), py::kw_only(), py::arg("preset") = py::none(),
      py::arg("tile_size"), py::arg("tile_overlap") = py::none(), py::arg("map_name") = py::none(),
      py::arg("memory_limit_mb") = double(kDefaultMemoryLimitBytes >> 20),
      py::arg("unknown") = "occupied", py::arg("remove_outliers") = false, R"doc(
Cuts a map (a file or an (N, 3) array, set up as build() sets it up) into `folder`, as
`skelgraph tile` does, and returns its TileStore. RuntimeError for a folder that is not empty
and holds no earlier cut; ValueError and OSError as build() raises them.
)doc");
}

}  // namespace

void bindTiled(py::module_& m) {
  bindTileStore(m);
  py::class_<PyTiledBuild> cls(m, "TiledBuild", R"doc(
A tiled build (`skelgraph build --tile-size`) in three steps, so that the tiles can be built
anywhere, in any order: the map set up as build() sets it up, then build_tile(t) for each of
`tiles` tiles (each returns its graph as graph-file text), then finish(texts) stitches them
into the graph build(..., tile_size=...) gives, byte for byte (apart from the timings). A
TiledBuild pickles (its points, parameters and options), so that workers can build tiles.

    job = skelgraph.TiledBuild("city.pcd", preset="outdoor", tile_size=100)
    graph = job.finish([job.build_tile(t) for t in range(job.tiles)])
)doc");
  cls.def(
      py::init([](const py::object& points, const py::object& params, const py::object& bounds,
                  const std::optional<std::string>& preset_name, double tile_size,
                  std::optional<double> tile_overlap, const std::optional<std::string>& map_name,
                  int threads, double memory_limit_mb, const std::string& backend,
                  const std::string& unknown, bool remove_outliers) {
        if (!(tile_size > 0)) throw py::value_error("tile_size: must be above 0 m");
        const SkeletonParams p = paramsOrPreset(params, preset_name);
        MapBuildOptions options =
            buildOptions(bounds, py::none(), map_name, threads, memory_limit_mb, backend, unknown,
                         remove_outliers, tile_size, tile_overlap);
        // Each tile's build takes the threads (tiles are spread over workers instead).
        options.build.threads = threads;
        PreparedMap prepared = preparedMap(points, p, options, map_name);
        PyTiledBuild self;
        py::gil_scoped_release release;
        self.job = prepareTiledBuild(std::move(prepared), p, options);
        return self;
      }),
      py::arg("points"), py::arg("params") = py::none(), py::arg("bounds") = py::none(),
      py::kw_only(), py::arg("preset") = py::none(), py::arg("tile_size"),
      py::arg("tile_overlap") = py::none(), py::arg("map_name") = py::none(),
      py::arg("threads") = 1, py::arg("memory_limit_mb") = double(kDefaultMemoryLimitBytes >> 20),
      py::arg("backend") = "auto", py::arg("unknown") = "occupied",
      py::arg("remove_outliers") = false, R"doc(
points, params, bounds and the keywords as for build() (tile_size required, above 0);
threads: each tile build's threads. Reads and sets up the map; ValueError and OSError as
build() raises them.
)doc");
  cls.def_property_readonly(
      "tiles", [](const PyTiledBuild& self) { return self.job.tiles; },
      "How many tiles the bounds are cut into (build_tile takes 0 .. tiles - 1).");
  cls.def_property_readonly(
      "bounds", [](const PyTiledBuild& self) { return boundsTuple(self.job.bounds); },
      "((xmin, ymin, zmin), (xmax, ymax, zmax)): the bounds, given or suggested.");
  cls.def_property_readonly(
      "notes", [](const PyTiledBuild& self) { return self.job.notes; },
      "What the set-up decided on its own (an artificial floor), a line each.");
  cls.def(
      "build_tile",
      [](const PyTiledBuild& self, std::size_t tile) {
        std::string text;
        {
          py::gil_scoped_release release;
          const TiledBuildJob& job = self.job;
          text = graphToJson(buildTileGraph(job.map.cloud, job.bounds, tile, job.params, job.tiled),
                             false);
        }
        return text;
      },
      py::arg("tile"), R"doc(
Builds tile `tile` (row-major) with the GIL released and returns its graph as graph-file
(JSON) text, for finish(). ValueError for a tile beyond the grid.
)doc");
  cls.def(
      "finish",
      [](const PyTiledBuild& self, const std::vector<std::string>& tiles) {
        MapBuildResult result;
        {
          py::gil_scoped_release release;
          result = finishTiledBuild(self.job, tileGraphs(tiles));
        }
        return graphObject(std::move(result.graph), std::move(result.map.cloud));
      },
      py::arg("tiles"), R"doc(
Stitches the tiles' graphs (build_tile's texts, in tile order) against the whole map into
one Graph: the graph build(..., tile_size=...) gives. ValueError when there are not `tiles`
texts, or one is not a graph file.
)doc");
  cls.def(py::pickle([](const PyTiledBuild& self) { return stateOf(self); },
                     [](const py::tuple& state) { return fromState(state); }));
}

}  // namespace skelgraph::python
