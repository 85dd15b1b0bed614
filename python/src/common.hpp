#pragma once
// Pieces shared by the binding's translation units: conversions between numpy arrays and the
// library's types, and the translation of file errors into OSError.

#include "skelgraph/graph.hpp"
#include "skelgraph/io.hpp"
#include "skelgraph/map_pipeline.hpp"
#include "skelgraph/params.hpp"
#include "skelgraph/types.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <functional>
#include <optional>
#include <string>

namespace skelgraph::python {

namespace py = pybind11;

/// An (N, 3) array of any real dtype as a point cloud (float32). A C-contiguous float32 array
/// is read in place (numpy makes no converted copy); the one copy is into the PointCloud the
/// library takes. Raises TypeError for non-numeric input and ValueError for a wrong shape,
/// NaN/inf or coordinates beyond 1e6 m (as the map loaders refuse them). An empty array is
/// passed on (the library's "the map has no points").
PointCloud cloudFromArray(const py::handle& points, const char* what);

/// Three finite numbers (any sequence or array of shape (3,)). Raises ValueError.
Vec3 vec3FromObject(const py::handle& value, const char* what, bool require_finite = true);

/// ((xmin, ymin, zmin), (xmax, ymax, zmax)) or six numbers. Raises ValueError.
Aabb boundsFromObject(const py::handle& value);

/// The cloud as a read-only (N, 3) float32 view whose memory `owner` keeps alive.
py::array cloudView(const PointCloud& cloud, py::handle owner);

/// A new (N, 3) float32 array (copied).
py::array cloudCopy(const PointCloud& cloud);

/// ((xmin, ymin, zmin), (xmax, ymax, zmax)), as bounds are given.
py::tuple boundsTuple(const Aabb& box);

/// A new float64 array of shape (3,).
py::array vec3Array(const Vec3& v);

/// Marks an array read-only and returns it.
py::array readOnly(py::array array);

/// True for str and os.PathLike; the path as text in `out`.
bool asPath(const py::handle& value, std::string& out);

/// Runs `load_or_save` (which reads or writes `path` through the library) and turns its
/// std::runtime_error into FileNotFoundError when the file does not exist, else OSError,
/// with the library's message (a MemoryLimitError stays what it is).
void withFileErrors(const std::string& path, bool reading, const std::function<void()>& work);

/// Loads a map in any format the library reads (skelgraph::loadMap) with the GIL released;
/// file errors as above.
PointCloud loadMap(const std::string& path, const LoadOptions& options = {});

/// How build() and load_map() read a map, from their keywords: unknown ("occupied" or
/// "free"), remove_outliers, memory_limit_mb (> 0). Raises ValueError.
MapSetupOptions setupOptions(const std::string& unknown, bool remove_outliers,
                             double memory_limit_mb);

/// The Params object held by Python (a thin wrapper so that the class can grow).
struct PyParams {
  SkeletonParams value;
};

/// params argument of build(): None (defaults), a Params, or a preset name.
SkeletonParams paramsFromObject(const py::handle& params);

/// build()'s params and preset keywords: one of them (ValueError for both).
SkeletonParams paramsOrPreset(const py::object& params,
                              const std::optional<std::string>& preset_name);

/// build()'s keywords as the library's options (ValueError for invalid ones).
MapBuildOptions buildOptions(const py::object& bounds, const py::object& start,
                             const std::optional<std::string>& map_name, int threads,
                             double memory_limit_mb, const std::string& backend,
                             const std::string& unknown, bool remove_outliers, double tile_size,
                             std::optional<double> tile_overlap);

/// build()'s map: a file in any format (read with the GIL released; OSError for what keeps
/// it from being read) or an (N, 3) array, set up (prepareMap).
PreparedMap preparedMap(const py::object& points, const SkeletonParams& params,
                        const MapBuildOptions& options, const std::optional<std::string>& name);

/// A skelgraph.Graph holding `graph`, planning in `map` (its points).
py::object graphObject(SkeletonGraph graph, PointCloud map);
/// A skelgraph.Graph holding `graph` without a map (as one loaded from a file).
py::object graphObject(SkeletonGraph graph);

void bindParams(py::module_& m);
void bindGraph(py::module_& m);
void bindOnline(py::module_& m);
void bindTiled(py::module_& m);

}  // namespace skelgraph::python
