// skelgraph.Graph (a built or loaded skeleton graph with the map it plans in), build() and
// evaluate(). Long calls (build, indexing, planning, evaluation) release the GIL.

#include "common.hpp"

#include "skelgraph/convex_corridor.hpp"
#include "skelgraph/eval_report_json.hpp"
#include "skelgraph/evaluate.hpp"
#include "skelgraph/graph_formats.hpp"
#include "skelgraph/graph_io.hpp"
#include "skelgraph/kdtree_map.hpp"
#include "skelgraph/map_pipeline.hpp"
#include "skelgraph/memory_limit.hpp"
#include "skelgraph/meta_params.hpp"
#include "skelgraph/planner.hpp"

#include <pybind11/stl.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

namespace skelgraph::python {

namespace {

/// The map a graph plans in: its points and, from the first query on, their k-d tree.
struct MapData {
  PointCloud cloud;
  std::unique_ptr<KdTreeMap> index;
};

struct PlannerKey {
  bool shortcut = true;
  std::optional<double> margin;
  double clearance_weight = 0;
  bool operator==(const PlannerKey&) const = default;
};

/// What Python holds. The graph itself never changes after construction; the map may be
/// replaced (Graph.map = points). `mutex` guards the map's index and the cached planner,
/// which are used with the GIL released.
struct PyGraph {
  SkeletonGraph graph;
  std::shared_ptr<MapData> map;
  std::mutex mutex;
  std::unique_ptr<GraphPlanner> planner;
  PlannerKey planner_key;
  // Read-only numpy arrays, made on first access (GIL held).
  py::object vertices, kinds, clearance, edges, edge_lengths;
};

struct PlanningErrorTag {};
// skelgraph.PlanningError, set in bindGraph; a strong reference that is never released (a
// static py::object would be destroyed after the interpreter).
PyObject* planningError = nullptr;

// Must be called with `g.mutex` held.
const KdTreeMap& indexOf(MapData& map) {
  if (!map.index) map.index = std::make_unique<KdTreeMap>(map.cloud);
  return *map.index;
}

// A map file is read as the CLI's eval and plan read it for this graph: meshes sampled at
// the spacing of the graph's parameters, an OctoMap's unknown space occupied.
std::shared_ptr<MapData> mapFromObject(const py::handle& value, const SkeletonGraph& graph) {
  auto data = std::make_shared<MapData>();
  std::string path;
  if (asPath(value, path)) {
    const SkeletonParams params = paramsFromMeta(graph.meta.params).params;
    data->cloud = python::loadMap(path, loadOptionsFor(params, MapSetupOptions{}));
  } else {
    data->cloud = cloudFromArray(value, "map");
  }
  if (data->cloud.empty()) throw py::value_error("map: the map has no points");
  return data;
}

void setMap(PyGraph& g, std::shared_ptr<MapData> map) {
  py::gil_scoped_release release;  // a plan in another thread may hold the mutex
  const std::lock_guard<std::mutex> lock(g.mutex);
  g.map = std::move(map);
  g.planner.reset();
}

[[noreturn]] void throwNoMap() {
  throw std::runtime_error(
      "the graph has no map to check collisions against: build() keeps the points it was "
      "given; after Graph.load() or from_json() pass map= (points or a map file), or set "
      "graph.map");
}

// Plans with the GIL released; throws (C++) for a missing map or invalid options.
PlanResult planOnce(PyGraph& g, const Vec3& start, const Vec3& goal, const PlannerKey& key) {
  py::gil_scoped_release release;
  const std::lock_guard<std::mutex> lock(g.mutex);
  if (!g.map) throwNoMap();
  if (!g.planner || !(g.planner_key == key)) {
    GraphPlannerOptions options;
    options.shortcut = key.shortcut;
    options.margin = key.margin;
    options.clearance_weight = key.clearance_weight;
    g.planner.reset();
    g.planner = std::make_unique<GraphPlanner>(g.graph, indexOf(*g.map), options);
    g.planner_key = key;
  }
  return g.planner->plan(start, goal);
}

py::array waypointsArray(const std::vector<Vec3>& waypoints) {
  const auto n = static_cast<py::ssize_t>(waypoints.size());
  py::array_t<double> out({n, py::ssize_t{3}});
  double* d = out.mutable_data();
  for (const Vec3& w : waypoints) {
    for (int k = 0; k < 3; ++k) *d++ = w[k];
  }
  return out;
}

py::object jsonTextValue(const std::string& text) {
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_boolean()) return py::bool_(j.get<bool>());
  if (j.is_number_integer()) return py::int_(j.get<long long>());
  if (j.is_number()) return py::float_(j.get<double>());
  if (j.is_string()) return py::str(j.get<std::string>());
  return py::str(text);
}

py::list listOf(const Vec3& v) {
  py::list out;
  for (int k = 0; k < 3; ++k) out.append(v[k]);
  return out;
}

template <typename Pairs>
py::dict dictOf(const Pairs& pairs) {
  py::dict out;
  for (const auto& [name, value] : pairs) out[py::str(name)] = value;
  return out;
}

// The graph file's "meta" object as a dict (with the timings).
py::dict metaDict(const SkeletonGraph& graph) {
  const GraphMeta& meta = graph.meta;
  py::dict out;
  out["map"] = meta.map;
  out["backend"] = meta.backend;
  py::dict bounds;
  bounds["min"] = listOf(meta.bounds.min);
  bounds["max"] = listOf(meta.bounds.max);
  out["bounds"] = std::move(bounds);
  out["start"] = listOf(meta.start);
  py::dict params;
  for (const auto& [name, text] : meta.params) params[py::str(name)] = jsonTextValue(text);
  out["params"] = std::move(params);
  const GraphCounts counts = graph.counts();
  py::dict c;
  c["nodes"] = counts.nodes;
  c["gates"] = counts.gates;
  c["edges"] = counts.edges;
  out["counts"] = std::move(c);
  out["timings_s"] = dictOf(meta.timings_s);
  out["stats"] = dictOf(meta.stats);
  out["complete"] = meta.complete;
  out["version"] = meta.version;
  return out;
}

std::unique_ptr<PyGraph> makeGraph(SkeletonGraph graph, std::shared_ptr<MapData> map) {
  auto g = std::make_unique<PyGraph>();
  g->graph = std::move(graph);
  g->map = std::move(map);
  return g;
}

std::unique_ptr<PyGraph> loadGraphFile(const std::string& path, const py::object& map) {
  SkeletonGraph graph;
  withFileErrors(path, true, [&] {
    py::gil_scoped_release release;
    graph = loadGraph(path);
  });
  std::shared_ptr<MapData> data = map.is_none() ? nullptr : mapFromObject(map, graph);
  return makeGraph(std::move(graph), std::move(data));
}

py::array cachedArray(py::object& slot, const std::function<py::array()>& make) {
  if (!slot) slot = readOnly(make());
  return py::reinterpret_borrow<py::array>(slot);
}

py::object toNetworkx(const PyGraph& g) {
  py::module_ nx;
  try {
    nx = py::module_::import("networkx");
  } catch (py::error_already_set& e) {
    if (!e.matches(PyExc_ImportError)) throw;
    throw py::import_error(
        "Graph.to_networkx() needs networkx (Debian: apt-get install python3-networkx)");
  }
  py::object out = nx.attr("Graph")();
  out.attr("graph")["meta"] = metaDict(g.graph);
  py::list nodes;
  for (std::size_t i = 0; i < g.graph.vertices.size(); ++i) {
    const Vertex& v = g.graph.vertices[i];
    py::dict attrs;
    attrs["position"] = py::make_tuple(v.position.x(), v.position.y(), v.position.z());
    attrs["kind"] = toString(v.kind);
    attrs["clearance"] = v.clearance;
    nodes.append(py::make_tuple(i, std::move(attrs)));
  }
  out.attr("add_nodes_from")(nodes);
  py::list edges;
  for (const Edge& e : g.graph.edges) {
    py::dict attrs;
    attrs["length"] = e.length;
    edges.append(py::make_tuple(e.source, e.target, std::move(attrs)));
  }
  out.attr("add_edges_from")(edges);
  return out;
}

py::dict planDict(const PlanResult& r) {
  py::dict out;
  out["found"] = r.found;
  out["reason"] = toString(r.reason);
  out["message"] = r.message;
  out["waypoints"] = waypointsArray(r.waypoints);
  out["length_m"] = r.length_m;
  out["raw_length_m"] = r.raw_length_m;
  out["time_us"] = r.time_us;
  return out;
}

// JSON as Python values: objects as dicts (in document order), arrays as lists, and null
// as NaN (the report's undefined fractions and medians, NaN in Python as in C++).
py::object pythonOf(const nlohmann::ordered_json& j) {
  switch (j.type()) {
    case nlohmann::ordered_json::value_t::object: {
      py::dict out;
      for (const auto& [key, value] : j.items()) out[py::str(key)] = pythonOf(value);
      return out;
    }
    case nlohmann::ordered_json::value_t::array: {
      py::list out;
      for (const auto& value : j) out.append(pythonOf(value));
      return out;
    }
    case nlohmann::ordered_json::value_t::string:
      return py::str(j.get<std::string>());
    case nlohmann::ordered_json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case nlohmann::ordered_json::value_t::number_integer:
      return py::int_(j.get<long long>());
    case nlohmann::ordered_json::value_t::number_unsigned:
      return py::int_(j.get<unsigned long long>());
    case nlohmann::ordered_json::value_t::number_float:
      return py::float_(j.get<double>());
    default:
      return py::float_(std::nan(""));
  }
}

// The report of `skelgraph eval --json`, from the same serialisation.
py::dict reportDict(const EvalReport& r) {
  return pythonOf(nlohmann::ordered_json::parse(evalReportToJson(r, -1)));
}

std::string reprOf(const PyGraph& g) {
  const GraphCounts c = g.graph.counts();
  std::string out = "<skelgraph.Graph: " + std::to_string(g.graph.vertices.size()) + " vertices (" +
                    std::to_string(c.nodes) + " nodes, " + std::to_string(c.gates) + " gates), " +
                    std::to_string(c.edges) + " edges";
  if (!g.graph.meta.complete) out += ", incomplete";
  out += g.map ? ", map of " + std::to_string(g.map->cloud.size()) + " points>" : ", no map>";
  return out;
}

}  // namespace

SkeletonParams paramsOrPreset(const py::object& params,
                              const std::optional<std::string>& preset_name) {
  if (preset_name && !params.is_none()) throw py::value_error("give params or preset, not both");
  return preset_name ? preset(*preset_name) : paramsFromObject(params);
}

MapBuildOptions buildOptions(const py::object& bounds, const py::object& start,
                             const std::optional<std::string>& map_name, int threads,
                             double memory_limit_mb, const std::string& backend,
                             const std::string& unknown, bool remove_outliers, double tile_size,
                             std::optional<double> tile_overlap) {
  MapBuildOptions options;
  options.setup = setupOptions(unknown, remove_outliers, memory_limit_mb);
  options.backend = parseBackend(backend);
  if (threads < 1) throw py::value_error("threads: must be 1 or more");
  options.build.threads = threads;  // the upper limit is the library's to check
  if (!bounds.is_none()) options.bounds = boundsFromObject(bounds);
  if (!start.is_none()) options.start = vec3FromObject(start, "start");
  if (map_name) options.map_name = *map_name;
  if (!(tile_size >= 0)) throw py::value_error("tile_size: must be 0 (one build) or more");
  if (tile_size > 0) {
    // As the CLI: tiles side by side use the threads better than rays cast in parallel.
    options.tiles.tile_size = tile_size;
    options.tiles.tile_overlap = tile_overlap;
    options.tiles.workers = threads;
    options.build.threads = 1;
  }
  return options;
}

PreparedMap preparedMap(const py::object& points, const SkeletonParams& params,
                        const MapBuildOptions& options, const std::optional<std::string>& name) {
  // buildFromFile in its two steps, so that only the reading's errors become OSError.
  PreparedMap prepared;
  std::string path;
  if (asPath(points, path)) {
    withFileErrors(path, true, [&] {
      py::gil_scoped_release release;
      prepared = prepareMap(path, params, options.setup);
    });
  } else {
    PointCloud cloud = cloudFromArray(points, "points");
    py::gil_scoped_release release;
    prepared = prepareMap(std::move(cloud), params, options.setup, name.value_or(""));
  }
  return prepared;
}

py::object graphObject(SkeletonGraph graph, PointCloud map) {
  auto data = std::make_shared<MapData>();
  data->cloud = std::move(map);
  return py::cast(makeGraph(std::move(graph), std::move(data)));
}

py::object graphObject(SkeletonGraph graph) {
  return py::cast(makeGraph(std::move(graph), nullptr));
}

void bindGraph(py::module_& m) {
  py::exception<PlanningErrorTag> error_type(m, "PlanningError", PyExc_RuntimeError);
  planningError = error_type.inc_ref().ptr();
  error_type.attr("__doc__") =
      "No path between the query points (a RuntimeError). Its message is the planner's; "
      "`reason` is the status name as in `skelgraph plan` (start_in_obstacle, "
      "goal_not_connected, unreachable, ...).";

  py::class_<PyGraph> cls(m, "Graph", R"doc(
A skeleton graph: vertices (nodes and gates), undirected edges, the file's metadata, and the
map it was built from (for planning). Made by build(), Graph.load() or Graph.from_json();
the graph itself is immutable.

kinds: uint8, NODE = 0 (a free-space polyhedron's centre), GATE = 1 (a vertex on a connection
between nodes); KIND_NAMES[k] is the name used in the graph file.
)doc");

  cls.def_property_readonly(
         "vertices",
         [](PyGraph& g) {
           return cachedArray(g.vertices, [&]() -> py::array {
             const auto n = static_cast<py::ssize_t>(g.graph.vertices.size());
             py::array_t<double> a({n, py::ssize_t{3}});
             double* d = a.mutable_data();
             for (const Vertex& v : g.graph.vertices) {
               for (int k = 0; k < 3; ++k) *d++ = v.position[k];
             }
             return a;
           });
         },
         "(N, 3) float64 vertex positions (read-only), in id order.")
      .def_property_readonly(
          "kinds",
          [](PyGraph& g) {
            return cachedArray(g.kinds, [&]() -> py::array {
              py::array_t<std::uint8_t> a(static_cast<py::ssize_t>(g.graph.vertices.size()));
              std::uint8_t* d = a.mutable_data();
              for (const Vertex& v : g.graph.vertices) *d++ = static_cast<std::uint8_t>(v.kind);
              return a;
            });
          },
          "(N,) uint8 vertex kinds: skelgraph.NODE = 0, skelgraph.GATE = 1.")
      .def_property_readonly(
          "clearance",
          [](PyGraph& g) {
            return cachedArray(g.clearance, [&]() -> py::array {
              py::array_t<double> a(static_cast<py::ssize_t>(g.graph.vertices.size()));
              double* d = a.mutable_data();
              for (const Vertex& v : g.graph.vertices) *d++ = v.clearance;
              return a;
            });
          },
          "(N,) float64 distance (m) from each vertex to the nearest obstacle.")
      .def_property_readonly(
          "edges",
          [](PyGraph& g) {
            return cachedArray(g.edges, [&]() -> py::array {
              const auto n = static_cast<py::ssize_t>(g.graph.edges.size());
              py::array_t<std::int64_t> a({n, py::ssize_t{2}});
              std::int64_t* d = a.mutable_data();
              for (const Edge& e : g.graph.edges) {
                *d++ = e.source;
                *d++ = e.target;
              }
              return a;
            });
          },
          "(M, 2) int64 undirected edges as vertex ids, source < target.")
      .def_property_readonly(
          "edge_lengths",
          [](PyGraph& g) {
            return cachedArray(g.edge_lengths, [&]() -> py::array {
              py::array_t<double> a(static_cast<py::ssize_t>(g.graph.edges.size()));
              double* d = a.mutable_data();
              for (const Edge& e : g.graph.edges) *d++ = e.length;
              return a;
            });
          },
          "(M,) float64 Euclidean edge lengths (m).")
      .def_property_readonly(
          "meta", [](const PyGraph& g) { return metaDict(g.graph); },
          "The graph file's meta object as a new dict: map, backend, bounds, start, params, "
          "counts, timings_s, stats, complete, version.")
      .def_property_readonly(
          "num_vertices", [](const PyGraph& g) { return g.graph.vertices.size(); },
          "Number of vertices, nodes and gates together (len(vertices)).")
      .def_property_readonly(
          "num_edges", [](const PyGraph& g) { return g.graph.edges.size(); },
          "Number of undirected edges (len(edges)).")
      .def_property(
          "map",
          [](PyGraph& g) -> py::object {
            std::shared_ptr<MapData> map;
            {
              py::gil_scoped_release release;
              const std::lock_guard<std::mutex> lock(g.mutex);
              map = g.map;
            }
            if (!map) return py::none();
            // The view keeps this MapData alive, even if the graph's map is replaced later.
            auto* keep = new std::shared_ptr<MapData>(map);
            py::capsule owner(keep,
                              [](void* p) { delete static_cast<std::shared_ptr<MapData>*>(p); });
            return cloudView(map->cloud, owner);
          },
          [](PyGraph& g, const py::object& value) {
            setMap(g, value.is_none() ? nullptr : mapFromObject(value, g.graph));
          },
          "The map points used for collision checks, (N, 3) float32 read-only, or None. Set it "
          "to points (any (N, 3) array) or a map file path.")
      .def(
          "connected_components",
          [](const PyGraph& g) {
            std::vector<std::uint32_t> component;
            const std::size_t count = g.graph.connectedComponents(&component);
            py::array_t<std::uint32_t> labels(static_cast<py::ssize_t>(component.size()));
            std::copy(component.begin(), component.end(), labels.mutable_data());
            return py::make_tuple(count, labels);
          },
          "(count, labels): the number of connected components and each vertex's component.")
      .def(
          "plan",
          [](PyGraph& g, const py::object& start, const py::object& goal, bool shortcut,
             std::optional<double> margin, double clearance_weight, const py::object& map) {
            if (!map.is_none()) setMap(g, mapFromObject(map, g.graph));
            const Vec3 s = vec3FromObject(start, "start", false);
            const Vec3 t = vec3FromObject(goal, "goal", false);
            const PlanResult r = planOnce(g, s, t, {shortcut, margin, clearance_weight});
            if (r.found) return waypointsArray(r.waypoints);
            if (r.reason == PlanStatus::InvalidPoint) throw py::value_error(r.message);
            py::object error = py::handle(planningError)(r.message);
            error.attr("reason") = toString(r.reason);
            error.attr("start") = vec3Array(s);
            error.attr("goal") = vec3Array(t);
            PyErr_SetObject(planningError, error.ptr());
            throw py::error_already_set();
          },
          py::arg("start"), py::arg("goal"), py::arg("shortcut") = true, py::kw_only(),
          py::arg("margin") = py::none(), py::arg("clearance_weight") = 0.0,
          py::arg("map") = py::none(),
          R"doc(
Path from start to goal as a (K, 3) float64 array of waypoints (start first, goal last).

Start and goal join the graph by collision-free segments, A* finds the least-cost graph path,
and with `shortcut` string pulling straightens it (only segments that keep the margin).
margin: required clearance (default: the graph's search_margin); clearance_weight: edges cost
length * (1 + w / clearance). map: points or a map file to plan in (kept as graph.map).
Raises PlanningError (a RuntimeError; .reason, .start, .goal) when there is no path, with the
planner's message, ValueError for invalid points or options, RuntimeError without a map.
)doc")
      .def(
          "plan_result",
          [](PyGraph& g, const py::object& start, const py::object& goal, bool shortcut,
             std::optional<double> margin, double clearance_weight) {
            const Vec3 s = vec3FromObject(start, "start", false);
            const Vec3 t = vec3FromObject(goal, "goal", false);
            return planDict(planOnce(g, s, t, {shortcut, margin, clearance_weight}));
          },
          py::arg("start"), py::arg("goal"), py::arg("shortcut") = true, py::kw_only(),
          py::arg("margin") = py::none(), py::arg("clearance_weight") = 0.0,
          "Like plan() but never raises for a missing path: a dict with found, reason, "
          "message, waypoints, length_m, raw_length_m, time_us (as `skelgraph plan`).")
      .def(
          "save",
          [](const PyGraph& g, const py::object& path, bool timings,
             const std::optional<std::string>& format) {
            std::string file;
            if (!asPath(path, file)) throw py::type_error("path: expected a str or os.PathLike");
            GraphFormat chosen;
            try {
              chosen = chooseGraphFormat(file, format.value_or(""));
            } catch (const std::invalid_argument& e) {
              throw py::value_error(e.what());
            }
            withFileErrors(file, false, [&] {
              py::gil_scoped_release release;
              saveGraphAs(g.graph, file, chosen, timings);
            });
          },
          py::arg("path"), py::arg("timings") = true, py::kw_only(), py::arg("format") = py::none(),
          "Writes the graph file atomically, in the format of format= (\"json\", \"graphml\", "
          "\"ply\", \"obj\") or else of the path's extension (ValueError when neither tells). "
          "timings=False leaves the timings out (JSON, GraphML), as `skelgraph build "
          "--no-timings`, so equal inputs give byte-identical files.")
      .def_static(
          "load",
          [](const py::object& path, const py::object& map) {
            std::string file;
            if (!asPath(path, file)) throw py::type_error("path: expected a str or os.PathLike");
            return loadGraphFile(file, map);
          },
          py::arg("path"), py::kw_only(), py::arg("map") = py::none(),
          "Reads a graph file; map= (points or a map file) enables plan(). OSError "
          "(FileNotFoundError when missing) with the library's message for a bad file.")
      .def(
          "to_json", [](const PyGraph& g, bool timings) { return graphToJson(g.graph, timings); },
          py::arg("timings") = true, "The graph file's text.")
      .def_static(
          "from_json",
          [](const std::string& text, const py::object& map) {
            SkeletonGraph graph = graphFromJson(text);
            std::shared_ptr<MapData> data = map.is_none() ? nullptr : mapFromObject(map, graph);
            return makeGraph(std::move(graph), std::move(data));
          },
          py::arg("text"), py::kw_only(), py::arg("map") = py::none(),
          "Parses graph file text (RuntimeError saying what is wrong).")
      .def("to_networkx", &toNetworkx, R"doc(
A networkx.Graph: node i has attributes position (x, y, z tuple), kind ("node" or "gate", as
in the graph file) and clearance; each edge has length; graph.graph["meta"] is the meta dict.
Needs networkx (ImportError otherwise).
)doc")
      .def("__repr__", &reprOf,
           "<skelgraph.Graph: counts of vertices, nodes, gates and edges, and of the map points>.");

  m.def(
      "convex_corridors",
      [](const py::object& map, PyGraph& g, std::optional<double> radius) {
        std::shared_ptr<MapData> data;
        if (map.is_none()) {
          py::gil_scoped_release release;
          const std::lock_guard<std::mutex> lock(g.mutex);
          data = g.map;
        } else {
          data = mapFromObject(map, g.graph);
        }
        if (!data) throwNoMap();
        CorridorOptions options;
        if (radius) {
          if (!(*radius > 0)) throw py::value_error("radius: must be positive metres");
          options.radius_m = *radius;
        }
        std::vector<ConvexCorridor> corridors;
        {
          py::gil_scoped_release release;
          corridors = convexCorridors(data->cloud, g.graph, options);
        }
        py::list out;
        for (const ConvexCorridor& c : corridors) {
          const auto rows = static_cast<py::ssize_t>(c.A.rows());
          py::array_t<double> a({rows, py::ssize_t{3}});
          py::array_t<double> b(rows);
          std::copy(c.A.data(), c.A.data() + c.A.size(), a.mutable_data());
          std::copy(c.b.data(), c.b.data() + c.b.size(), b.mutable_data());
          py::dict d;
          d["id"] = c.vertex_id;
          d["center"] = vec3Array(c.center);
          d["A"] = a;
          d["b"] = b;
          d["obstacle_planes"] = c.obstacle_planes;
          out.append(d);
        }
        return out;
      },
      py::arg("map"), py::arg("graph"), py::kw_only(), py::arg("radius") = py::none(),
      R"doc(
Convex corridors around the graph's nodes: a list (one per node, in id order) of dicts with
id, center (3,), A (m, 3) and b (m,) so that {x : A x <= b} holds the centre and no map point
(as `skelgraph build --corridors`). Each row of A is a unit normal; the first
obstacle_planes rows pass through map points, the last 6 are the box (bounds and radius
cap). map: points or a map file, or None for the graph's map; radius: metres the polytope
may reach from its centre (default: the graph's max_ray_length).
)doc");

  m.def(
      "build",
      [](const py::object& points, const py::object& params, const py::object& bounds,
         const py::object& start, const std::optional<std::string>& preset_name,
         const std::optional<std::string>& map_name, int threads, double memory_limit_mb,
         const std::string& backend, const std::string& unknown, bool remove_outliers,
         double tile_size, std::optional<double> tile_overlap) {
        const SkeletonParams p = paramsOrPreset(params, preset_name);
        const MapBuildOptions options =
            buildOptions(bounds, start, map_name, threads, memory_limit_mb, backend, unknown,
                         remove_outliers, tile_size, tile_overlap);
        PreparedMap prepared = preparedMap(points, p, options, map_name);
        MapBuildResult result;
        {
          py::gil_scoped_release release;
          result = buildFromPrepared(std::move(prepared), p, options);
        }
        // What the set-up decided on its own (an artificial floor under a map without
        // ground), as the CLI says it: a warning each.
        for (const std::string& note : result.notes)
          if (PyErr_WarnEx(PyExc_UserWarning, note.c_str(), 1) < 0) throw py::error_already_set();
        auto map = std::make_shared<MapData>();
        map->cloud = std::move(result.map.cloud);
        return makeGraph(std::move(result.graph), std::move(map));
      },
      py::arg("points"), py::arg("params") = py::none(), py::arg("bounds") = py::none(),
      py::arg("start") = py::none(), py::kw_only(), py::arg("preset") = py::none(),
      py::arg("map_name") = py::none(), py::arg("threads") = 1,
      py::arg("memory_limit_mb") = double(kDefaultMemoryLimitBytes >> 20),
      py::arg("backend") = "auto", py::arg("unknown") = "occupied",
      py::arg("remove_outliers") = false, py::arg("tile_size") = 0.0,
      py::arg("tile_overlap") = py::none(),
      R"doc(
Builds the skeleton graph of the free space of a map as `skelgraph build` does
(skelgraph::buildFromFile / buildFromPoints): the same map and options give the same graph
file (save(timings=False) and `skelgraph build --no-timings` are byte-identical).

points: a map file in any format `skelgraph build` reads (.pcd, .ply, .obj, .stl, .xyz/.txt,
.bt/.ot), or an (N, 3) array of obstacle points (float32 C-contiguous is read without
conversion; other real dtypes are converted), set up as a file holding them would be.
params: a Params, a preset name or None (defaults); preset= names one instead, as --preset.
bounds: ((xmin, ymin, zmin), (xmax, ymax, zmax)), default the map's box in x/y and floor to
ceiling in z (its height histogram). start: (x, y, z) of the first node, default chosen
automatically. map_name: recorded in meta.map
(default: the file path, or ""). threads: threads casting rays (the graph is the same for
every count). memory_limit_mb: cap on loading, indexing and the build's grids, as
--memory-limit. backend: "auto", "kdtree" or "grid", as --backend. unknown: what an OctoMap's
unknown space counts as, "occupied" or "free", as --unknown. remove_outliers: drop isolated
points first, as --remove-outliers. tile_size > 0: built in tiles of at most that many
metres and stitched, as --tile-size (tile_overlap: --tile-overlap, default max_ray_length;
threads then build tiles side by side, as in the CLI).
The GIL is released while loading and building; the points built on are kept in the Graph
(graph.map) for planning. What the set-up decides on its own (an artificial floor under a map
without ground) comes as a UserWarning.
Raises ValueError for invalid points, params, bounds, start or options (the library's
messages), OSError for a map file that cannot be read.
)doc");

  m.def(
      "evaluate",
      [](PyGraph& g, const py::object& points, std::optional<double> margin, std::size_t queries,
         std::uint64_t seed, std::size_t samples, double grid, double clearance_weight, bool inside,
         std::optional<double> seam_tile_size) {
        EvalOptions options;
        options.inside = inside;
        options.seam_tile_size = seam_tile_size;
        options.margin = margin;
        options.queries = queries;
        options.seed = seed;
        options.coverage_samples = samples;
        options.grid_resolution = grid;
        options.clearance_weight = clearance_weight;
        std::shared_ptr<MapData> own;
        if (!points.is_none()) own = mapFromObject(points, g.graph);
        {
          // Not waiting on a plan in another thread with the GIL held: every thread would.
          py::gil_scoped_release release;
          const std::lock_guard<std::mutex> lock(g.mutex);
          const MapData* data = own ? own.get() : g.map.get();
          if (data && !data->cloud.empty()) options.map_extent = boundingBox(data->cloud);
        }
        EvalReport report;
        {
          py::gil_scoped_release release;
          if (own) {
            report = evaluate(g.graph, indexOf(*own), options);
          } else {
            const std::lock_guard<std::mutex> lock(g.mutex);
            if (!g.map) throwNoMap();
            report = evaluate(g.graph, indexOf(*g.map), options);
          }
        }
        return reportDict(report);
      },
      py::arg("graph"), py::arg("points") = py::none(), py::arg("margin") = py::none(),
      py::arg("queries") = 100, py::arg("seed") = 1, py::kw_only(), py::arg("samples") = 2000,
      py::arg("grid") = 0.0, py::arg("clearance_weight") = 0.0, py::arg("inside") = false,
      py::arg("seam_tile_size") = py::none(), R"doc(
Quality report of a graph against its map (skelgraph::evaluate), as `skelgraph eval --json`:
a dict with margin_m, grid_resolution_m, counts, validity, free_space, coverage, queries and
timings_s (undefined fractions and medians are NaN). points: the map (an (N, 3) array or a map
file); None uses graph.map. inside: draw coverage and query points only from the free space
the map encloses, as `skelgraph eval --inside`. seam_tile_size: as --seam-tile-size (default:
a tiled graph's own tile size), which adds queries["seams"]. The GIL is released while
evaluating.
)doc");
}

}  // namespace skelgraph::python
