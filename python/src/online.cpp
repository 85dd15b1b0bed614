// skelgraph.OnlineSkeleton and skelgraph.simulate_scans: the library's online skeleton and its
// simulated explorations.

#include "common.hpp"

#include "skelgraph/online_skeleton.hpp"
#include "skelgraph/scan_sequence.hpp"
#include "skelgraph/scenes.hpp"

#include <pybind11/stl.h>

#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>

namespace skelgraph::python {

namespace {

py::dict updateDict(const OnlineUpdate& u) {
  py::dict d;
  d["points_given"] = u.points_given;
  d["points_added"] = u.points_added;
  d["points_total"] = u.points_total;
  d["tiles"] = u.tiles;
  d["tiles_rebuilt"] = u.tiles_rebuilt;
  d["index_s"] = u.index_s;
  d["tiles_s"] = u.tiles_s;
  d["stitch_s"] = u.stitch_s;
  d["total_s"] = u.total_s;
  return d;
}

/// What Python holds: the skeleton and the lock that lets an update run with the GIL
/// released while other threads wait to read it.
struct PyOnline {
  explicit PyOnline(OnlineSkeleton skeleton) : online(std::move(skeleton)) {}
  OnlineSkeleton online;
  std::mutex mutex;
};

}  // namespace

void bindOnline(py::module_& m) {
  py::class_<PyOnline> cls(m, "OnlineSkeleton", R"doc(
The skeleton of a map that grows, update by update (the library's OnlineSkeleton, which
`skelgraph replay` drives). add_points() takes new points into the map and changes the
skeleton where they change it (the local engine, the default: an update costs a fraction of
a batch build), or rebuilds the tiles they reach (engine="tiles": after every update the
graph a single update with all the points so far gives). Either way the vertices and edges
are clear of the map as it is after the update.

    online = skelgraph.OnlineSkeleton("maze", bounds)
    for scan in scans:                     # (N, 3) arrays in the map frame
        online.add_points(scan)
    graph = online.graph                   # a Graph that plans in the map so far
)doc");
  cls.def(py::init([](const py::object& params, const py::object& bounds, const std::string& engine,
                      double tile_size, std::optional<double> tile_overlap, double voxel_size,
                      int workers, int threads, bool observed_space) {
            OnlineOptions options;
            options.observed_space = observed_space;
            options.engine = parseOnlineEngine(engine);  // std::invalid_argument: ValueError
            options.tile_size = tile_size;
            options.tile_overlap = tile_overlap;
            options.voxel_size = voxel_size;
            options.workers = workers;
            options.build.threads = threads;
            return std::make_unique<PyOnline>(
                OnlineSkeleton(paramsFromObject(params), boundsFromObject(bounds), options));
          }),
          py::arg("params"), py::arg("bounds"), py::kw_only(), py::arg("engine") = "local",
          py::arg("tile_size") = 0.0, py::arg("tile_overlap") = py::none(),
          py::arg("voxel_size") = 0.05, py::arg("workers") = 1, py::arg("threads") = 1,
          py::arg("observed_space") = false, R"doc(
params: a Params, a preset name or None; bounds: ((xmin, ymin, zmin), (xmax, ymax, zmax)),
the area the map will cover. engine: "local" (the default: one skeleton changed where the new
points change it; an update costs what it changes, and the graph depends on the order of the
updates; the tile settings do nothing) or "tiles" (each update rebuilds the tiles its points
reach: the graph of one update with all the points). voxel_size: points within a cell of
this grid of one already in the map add nothing (0 keeps all); threads: the local skeleton's
threads, or each tile build's (the graph is the same for every count). With "tiles":
tile_size 0: chosen from the ray length; tile_overlap None: 1.5 max_ray_length; workers:
tiles rebuilt at once. observed_space (local engine): the graph keeps to the space the
sensor saw free, as add_scan()'s rays and add_observed()'s free voxels tell it, in place of
the space the points enclose. ValueError for invalid values.
)doc");
  cls.def(
      "add_points",
      [](PyOnline& self, const py::object& points) {
        const PointCloud cloud = cloudFromArray(points, "points");
        OnlineUpdate update;
        {
          py::gil_scoped_release release;
          const std::lock_guard<std::mutex> lock(self.mutex);
          update = self.online.addPoints(cloud);
        }
        return updateDict(update);
      },
      py::arg("points"), R"doc(
Takes an (N, 3) array of obstacle points (map frame; NaN/inf raise ValueError) into the map
and brings the graph up to date, with the GIL released (other threads reading this object
wait for the update). Returns what the update did: points_given, points_added (new to the
map), points_total, tiles, tiles_rebuilt, and index_s, tiles_s, stitch_s, total_s (seconds).
)doc");
  cls.def(
      "add_scan",
      [](PyOnline& self, const py::object& points, const py::object& sensor) {
        const PointCloud cloud = cloudFromArray(points, "points");
        const Vec3 origin = vec3FromObject(sensor, "sensor");
        OnlineUpdate update;
        {
          py::gil_scoped_release release;
          const std::lock_guard<std::mutex> lock(self.mutex);
          update = self.online.addScan(cloud, origin);
        }
        return updateDict(update);
      },
      py::arg("points"), py::arg("sensor"), R"doc(
With observed_space: one scan, an (N, 3) array of points, taken from `sensor` (x, y, z), both
in the map frame. The points are taken as add_points() takes them, and the space along each
ray from the sensor to a point is seen free. ValueError without observed_space. Returns what
add_points() returns.
)doc");
  cls.def(
      "add_observed",
      [](PyOnline& self, const py::object& occupied, const py::object& free_min,
         const py::object& free_max) {
        const PointCloud cloud = cloudFromArray(occupied, "occupied");
        const PointCloud lo = cloudFromArray(free_min, "free_min");
        const PointCloud hi = cloudFromArray(free_max, "free_max");
        if (lo.size() != hi.size())
          throw py::value_error("free_min and free_max must have the same number of rows");
        std::vector<Aabb> boxes;
        boxes.reserve(lo.size());
        for (std::size_t i = 0; i < lo.size(); ++i)
          boxes.push_back(Aabb{lo.points[i].cast<double>(), hi.points[i].cast<double>()});
        OnlineUpdate update;
        {
          py::gil_scoped_release release;
          const std::lock_guard<std::mutex> lock(self.mutex);
          update = self.online.addObserved(cloud, boxes);
        }
        return updateDict(update);
      },
      py::arg("occupied"), py::arg("free_min"), py::arg("free_max"), R"doc(
With observed_space, OctoMap-style: the points of the occupied voxels newly observed (an
(N, 3) array, taken as add_points() takes them) and the free voxels newly observed, as two
(M, 3) arrays of their lower and upper corners (an OctoMap's free leaves): the cells of the
skeleton's grid whose centre one holds are seen free. ValueError without observed_space.
)doc");
  cls.def(
      "seen_free",
      [](PyOnline& self, const py::object& point) {
        const Vec3 p = vec3FromObject(point, "point");
        py::gil_scoped_release release;
        const std::lock_guard<std::mutex> lock(self.mutex);
        return self.online.seenFree(p);
      },
      py::arg("point"),
      "With observed_space: whether the cell of the skeleton's grid (one search_margin) holding "
      "point was seen free.");
  cls.def(
      "outside_seen_space",
      [](PyOnline& self) {
        py::gil_scoped_release release;
        const std::lock_guard<std::mutex> lock(self.mutex);
        return self.online.outsideSeenSpace(self.online.graph());
      },
      "With observed_space: the vertices and edges of the graph outside the space seen free "
      "(0 after every update).");
  cls.def_property_readonly(
      "graph",
      [](PyOnline& self) {
        SkeletonGraph graph;
        PointCloud cloud;
        {
          py::gil_scoped_release release;
          const std::lock_guard<std::mutex> lock(self.mutex);
          graph = self.online.graph();
          cloud = self.online.cloud();
        }
        return graphObject(std::move(graph), std::move(cloud));
      },
      "The graph after the last update (a new Graph, planning in the map so far; empty before "
      "the first).");
  cls.def_property_readonly(
      "points",
      [](PyOnline& self) {
        PointCloud cloud;
        {
          py::gil_scoped_release release;
          const std::lock_guard<std::mutex> lock(self.mutex);
          cloud = self.online.cloud();
        }
        return cloudCopy(cloud);
      },
      "Every point the map holds, in the order they were added ((N, 3) float32, a copy).");
  cls.def_property_readonly(
      "bounds", [](PyOnline& self) { return boundsTuple(self.online.bounds()); },
      "((xmin, ymin, zmin), (xmax, ymax, zmax)) as given.");
  cls.def_property_readonly(
      "tile_size", [](PyOnline& self) { return self.online.tileSize(); }, "The tiles' side (m).");
  cls.def_property_readonly(
      "tile_overlap", [](PyOnline& self) { return self.online.tileOverlap(); },
      "How far each tile's build reaches into its neighbours (m).");

  m.def(
      "simulate_scans",
      [](const std::string& scene_name, std::size_t scans, double sensor_range, double step,
         double clearance, std::uint64_t seed, double size) {
        SceneOptions scene_options;
        scene_options.seed = seed;
        scene_options.size = size;
        ScanOptions options;
        options.scans = scans;
        options.sensor_range = sensor_range;
        options.step = step;
        options.clearance = clearance;
        options.seed = seed;
        Scene scene;
        std::vector<Scan> result;
        {
          py::gil_scoped_release release;
          scene = generateScene(scene_name, scene_options);
          result = simulateScans(scene, options);
        }
        py::list out;
        for (const Scan& scan : result) {
          py::dict d;
          d["sensor"] = vec3Array(scan.sensor);
          d["points"] = cloudCopy(scan.cloud);
          out.append(d);
        }
        py::dict sequence;
        sequence["scans"] = out;
        sequence["bounds"] = boundsTuple(scene.bounds);
        sequence["preset"] = scene.preset;
        return sequence;
      },
      py::arg("scene"), py::kw_only(), py::arg("scans") = 20, py::arg("sensor_range") = 8.0,
      py::arg("step") = 0.0, py::arg("clearance") = 0.5, py::arg("seed") = 1, py::arg("size") = 0.0,
      R"doc(
A simulated exploration of a generated scene, as `skelgraph gen SCENE --scans N` writes it: a
range sensor driven through the free space from the scene's start, each scan keeping the
scene's points it sees. Returns a dict with scans (a list of dicts: sensor (3,), points
(N, 3) float32), bounds and preset (the scene's). step 0: a fifth of the range; clearance: how
far the path keeps from the scene; size 0: the scene's default.
)doc");
}

}  // namespace skelgraph::python
