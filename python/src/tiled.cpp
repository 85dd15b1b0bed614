// skelgraph.TiledBuild: a tiled build in its three steps (set up, each tile, stitch), for
// tiles built in other processes (skelgraph.distributed fans them out on Dask).

#include "common.hpp"

#include "skelgraph/graph_io.hpp"
#include "skelgraph/map_pipeline.hpp"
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

}  // namespace

void bindTiled(py::module_& m) {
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
          std::vector<SkeletonGraph> graphs;
          graphs.reserve(tiles.size());
          for (const std::string& text : tiles) {
            try {
              graphs.push_back(graphFromJson(text));
            } catch (const std::runtime_error& e) {
              throw std::invalid_argument(std::string("a tile's graph: ") + e.what());
            }
          }
          result = finishTiledBuild(self.job, graphs);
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
