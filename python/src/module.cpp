// The Python module `skelgraph`: a thin binding of the library (see python/README.md).

#include "common.hpp"

#include "skelgraph/file_util.hpp"
#include "skelgraph/graph.hpp"
#include "skelgraph/io.hpp"
#include "skelgraph/scenes.hpp"

#include <pybind11/stl.h>

#include <exception>
#include <string>

namespace skelgraph::python {
namespace {

std::string pathArgument(const py::handle& value) {
  std::string path;
  if (!asPath(value, path)) throw py::type_error("path: expected a str or os.PathLike");
  return path;
}

py::array pointsArray(const std::vector<Vec3>& points) {
  const auto n = static_cast<py::ssize_t>(points.size());
  py::array_t<double> out({n, py::ssize_t{3}});
  double* d = out.mutable_data();
  for (const Vec3& p : points) {
    for (int k = 0; k < 3; ++k) *d++ = p[k];
  }
  return out;
}

py::dict sceneDict(Scene& scene) {
  py::dict out;
  out["name"] = scene.name;
  out["points"] = cloudCopy(scene.cloud);
  out["bounds"] = py::make_tuple(
      py::make_tuple(scene.bounds.min.x(), scene.bounds.min.y(), scene.bounds.min.z()),
      py::make_tuple(scene.bounds.max.x(), scene.bounds.max.y(), scene.bounds.max.z()));
  out["preset"] = scene.preset;
  out["start"] = vec3Array(scene.start);
  out["probes"] = pointsArray(scene.probes);
  out["loops"] = scene.loops;
  out["storey_floors"] = scene.storey_floors;
  return out;
}

}  // namespace
}  // namespace skelgraph::python

PYBIND11_MODULE(_core, m) {
  namespace sp = skelgraph::python;
  namespace py = pybind11;
  m.doc() = R"doc(
skelgraph: sparse topological skeleton graphs of 3D free space, and planning on them.

    import skelgraph
    points = skelgraph.load_map("maze.pcd")               # (N, 3) float32
    graph = skelgraph.build(points, skelgraph.Params.preset("maze"))
    path = graph.plan((1.5, 1.5, 1.0), (16.5, 16.5, 1.0))  # (K, 3) float64
    graph.save("graph.json")

Errors raise ValueError (invalid arguments), OSError (files) or RuntimeError, with the
library's messages (those `skelgraph` prints after "error:").
)doc";
  m.attr("__version__") = SKELGRAPH_VERSION;
  // The library's memory errors say what to change; Python's name for the limit is added.
  py::register_exception_translator([](std::exception_ptr error) {
    try {
      if (error) std::rethrow_exception(error);
    } catch (const skelgraph::MemoryLimitError& e) {
      PyErr_SetString(PyExc_RuntimeError, (std::string(e.what()) + " (memory_limit_mb)").c_str());
    }
  });
  m.attr("NODE") = static_cast<int>(skelgraph::VertexKind::Node);
  m.attr("GATE") = static_cast<int>(skelgraph::VertexKind::Gate);
  m.attr("KIND_NAMES") = py::make_tuple(skelgraph::toString(skelgraph::VertexKind::Node),
                                        skelgraph::toString(skelgraph::VertexKind::Gate));

  m.def(
      "load_map",
      [](const py::object& path, const py::object& params, const std::string& unknown,
         double memory_limit_mb) {
        const skelgraph::SkeletonParams p = sp::paramsFromObject(params);
        p.validate();
        const skelgraph::LoadOptions options =
            skelgraph::loadOptionsFor(p, sp::setupOptions(unknown, false, memory_limit_mb));
        return sp::cloudCopy(sp::loadMap(sp::pathArgument(path), options));
      },
      py::arg("path"), py::arg("params") = py::none(), py::kw_only(),
      py::arg("unknown") = "occupied",
      py::arg("memory_limit_mb") = double(skelgraph::kDefaultMemoryLimitBytes >> 20),
      R"doc(
Loads a map as an (N, 3) float32 array of obstacle points, read as build() and `skelgraph
build` read it: any of their formats (.pcd, .ply, .obj, .stl, .xyz/.txt, .bt/.ot; NaN/inf
points skipped), meshes sampled at the spacing of params (a Params, a preset name or None:
min(resolution, search_margin / 2)), an OctoMap's unknown space "occupied" or "free"
(unknown), memory_limit_mb capping what a mesh or an octree expands to. OSError
(FileNotFoundError when missing) with the library's message.
)doc");

  m.def(
      "load_octomap_observation",
      [](const py::object& path) {
        const std::string file = sp::pathArgument(path);
        skelgraph::OctomapObservation seen;
        sp::withFileErrors(file, true, [&] {
          py::gil_scoped_release release;
          seen = skelgraph::loadOctomapObservation(file);
        });
        skelgraph::PointCloud lo, hi;
        for (const skelgraph::Aabb& box : seen.free) {
          lo.points.push_back(box.min.cast<float>());
          hi.points.push_back(box.max.cast<float>());
        }
        return py::make_tuple(sp::cloudCopy(seen.occupied), sp::cloudCopy(lo), sp::cloudCopy(hi));
      },
      py::arg("path"), R"doc(
What a .bt or .ot OctoMap observed, for OnlineSkeleton.add_observed(): (occupied, free_min,
free_max), the occupied leaves as an (N, 3) float32 array of obstacle points and the free
leaves as two (M, 3) arrays of their lower and upper corners. OSError as load_map().
)doc");

  m.def(
      "save_map",
      [](const py::object& path, const py::object& points) {
        const std::string file = sp::pathArgument(path);
        const skelgraph::PointCloud cloud = sp::cloudFromArray(points, "points");
        const std::string ext = skelgraph::lowercaseExtension(file);
        if (ext != ".pcd" && ext != ".ply") {
          throw py::value_error(file + ": use a .pcd or .ply file name");
        }
        sp::withFileErrors(file, false, [&] {
          py::gil_scoped_release release;
          if (ext == ".pcd") {
            skelgraph::savePcd(cloud, file);
          } else {
            skelgraph::savePly(cloud, file);
          }
        });
      },
      py::arg("path"), py::arg("points"),
      "Writes an (N, 3) array as a binary .pcd or .ply map (x y z float32), atomically.");

  m.def("scene_names", &skelgraph::sceneNames, "Names accepted by generate_scene().");
  m.def(
      "generate_scene",
      [](const std::string& name, std::uint64_t seed, double size, bool with_floor,
         double point_spacing) {
        skelgraph::SceneOptions options;
        options.seed = seed;
        options.size = size;
        options.with_floor = with_floor;
        options.point_spacing = point_spacing;
        skelgraph::Scene scene;
        {
          py::gil_scoped_release release;
          scene = skelgraph::generateScene(name, options);
        }
        return sp::sceneDict(scene);
      },
      py::arg("name"), py::arg("seed") = 1, py::arg("size") = 0.0, py::kw_only(),
      py::arg("with_floor") = true, py::arg("point_spacing") = 0.1,
      R"doc(
A procedural scene, as `skelgraph gen` writes it (same seed, same points): a dict with
name, points ((N, 3) float32), bounds (((xmin, ymin, zmin), (xmax, ymax, zmax)), for build()),
preset (the Params preset that suits it), start, probes ((P, 3) free points a complete
skeleton reaches), loops and storey_floors. size 0: the scene's default.
)doc");

  sp::bindParams(m);
  sp::bindGraph(m);
  sp::bindOnline(m);
  sp::bindTiled(m);
}
