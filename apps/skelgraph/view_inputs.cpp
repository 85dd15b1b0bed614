#include "view_inputs.hpp"

#include "skelgraph/graph_io.hpp"
#include "skelgraph/kdtree_map.hpp"
#include "skelgraph/map_backend.hpp"
#include "skelgraph/meta_params.hpp"
#include "skelgraph/pipeline.hpp"
#include "skelgraph/planner.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace skelgraph::view {

std::vector<Vec3> loadPathWaypoints(const std::string& file, std::size_t index) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error("--path " + file + ": cannot open the file");
  std::stringstream text;
  text << in.rdbuf();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text.str());
  } catch (const std::exception& e) {
    throw std::runtime_error("--path " + file + ": not JSON (" + e.what() + ")");
  }
  const std::string where = "--path " + file + ": ";
  if (!j.is_object() || !j.contains("paths") || !j["paths"].is_array()) {
    throw std::runtime_error(where + "expected {\"paths\": [...]} as written by skelgraph plan");
  }
  const auto& paths = j["paths"];
  if (index >= paths.size()) {
    throw std::runtime_error(where + "has " + std::to_string(paths.size()) + " paths, no paths[" +
                             std::to_string(index) + "]");
  }
  const auto& p = paths[index];
  const std::string name = "paths[" + std::to_string(index) + "]";
  if (p.is_object() && p.contains("found") && p["found"].is_boolean() && !p["found"].get<bool>()) {
    std::string reason = p.contains("reason") && p["reason"].is_string()
                             ? p["reason"].get<std::string>()
                             : std::string("no reason given");
    throw std::runtime_error(where + name + " has no path (" + reason + ")");
  }
  if (!p.is_object() || !p.contains("waypoints") || !p["waypoints"].is_array()) {
    throw std::runtime_error(where + name + " has no \"waypoints\" array");
  }
  std::vector<Vec3> waypoints;
  for (const auto& w : p["waypoints"]) {
    if (!w.is_array() || w.size() != 3 || !w[0].is_number() || !w[1].is_number() ||
        !w[2].is_number()) {
      throw std::runtime_error(where + name + ".waypoints: expected [x, y, z] numbers");
    }
    const Vec3 v{w[0].get<double>(), w[1].get<double>(), w[2].get<double>()};
    if (!v.allFinite()) throw std::runtime_error(where + name + ".waypoints: non-finite value");
    waypoints.push_back(v);
  }
  if (waypoints.empty()) throw std::runtime_error(where + name + ".waypoints is empty");
  return waypoints;
}

namespace {

std::int64_t mmKey(double v) {
  return std::llround(v * 1000.0);
}

struct KeyHash {
  std::size_t operator()(const std::array<std::int64_t, 3>& k) const {
    std::uint64_t h = 1469598103934665603ULL;
    for (std::int64_t v : k) h = (h ^ std::uint64_t(v)) * 1099511628211ULL;
    return std::size_t(h);
  }
};

std::array<std::int64_t, 3> key(const Vec3& p) {
  return {mmKey(p.x()), mmKey(p.y()), mmKey(p.z())};
}

}  // namespace

RebuiltPolyhedra rebuildPolyhedra(const SkeletonGraph& graph, const PointCloud& cloud) {
  // Unknown or unreadable entries are left out: the rebuild may then differ, which the
  // matching of rebuilt nodes to the graph's shows.
  const SkeletonParams params = paramsFromMeta(graph.meta.params).params;
  PipelineOptions options;
  if (graph.meta.bounds.isValid()) options.bounds = graph.meta.bounds;
  options.start = graph.meta.start;
  options.map_name = graph.meta.map;
  options.build.keep_polyhedra = true;
  // The backend the graph was built with (older graphs: the k-d tree), so that the rebuild
  // sees the same distances and makes the same graph.
  const BackendKind kind =
      graph.meta.backend.empty() ? BackendKind::KdTree : parseBackend(graph.meta.backend);
  const Aabb extent = boundingBox(cloud);
  const DistanceBackend backend =
      makeDistanceBackend(cloud, options.bounds ? *options.bounds : extent, params, kind);
  BuildResult rebuilt = buildFromMap(*backend.map, extent, params, options);

  std::unordered_map<std::array<std::int64_t, 3>, std::uint32_t, KeyHash> nodes;
  RebuiltPolyhedra out;
  for (std::uint32_t i = 0; i < graph.vertices.size(); ++i) {
    if (graph.vertices[i].kind != VertexKind::Node) continue;
    nodes.emplace(key(graph.vertices[i].position), i);
    ++out.graph_nodes;
  }
  out.rebuilt_nodes = rebuilt.graph.counts().nodes;
  for (NodePolyhedron& p : rebuilt.polyhedra) {
    if (p.vertex_id >= rebuilt.graph.vertices.size()) continue;
    const auto it = nodes.find(key(rebuilt.graph.vertices[p.vertex_id].position));
    if (it == nodes.end()) continue;
    p.vertex_id = it->second;
    out.polyhedra.push_back(std::move(p));
  }
  return out;
}

std::vector<Vec3> demoPath(const SkeletonGraph& graph, const PointCloud& cloud) {
  if (graph.vertices.size() < 2) return {};
  std::vector<std::uint32_t> component;
  const std::size_t n = graph.connectedComponents(&component);
  std::vector<std::size_t> size(n, 0);
  for (std::uint32_t c : component) ++size[c];
  std::uint32_t largest = 0;
  for (std::uint32_t c = 1; c < n; ++c)
    if (size[c] > size[largest]) largest = c;
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = -lo;
  for (std::uint32_t i = 0; i < graph.vertices.size(); ++i) {
    if (component[i] != largest) continue;
    lo = lo.cwiseMin(graph.vertices[i].position);
    hi = hi.cwiseMax(graph.vertices[i].position);
  }
  auto nearest = [&](const Vec3& corner) {
    std::uint32_t best = 0;
    double best_d = std::numeric_limits<double>::infinity();
    for (std::uint32_t i = 0; i < graph.vertices.size(); ++i) {
      if (component[i] != largest) continue;
      const Vec3 d = graph.vertices[i].position - corner;
      const double dist = d.head<2>().norm() + 0.1 * std::abs(d.z());
      if (dist < best_d) {
        best_d = dist;
        best = i;
      }
    }
    return best;
  };
  const std::uint32_t a = nearest({lo.x(), lo.y(), lo.z()});
  const std::uint32_t b = nearest({hi.x(), hi.y(), lo.z()});
  if (a == b) return {};
  const KdTreeMap map(cloud);
  GraphPlanner planner(graph, map);
  PlanResult result = planner.plan(graph.vertices[a].position, graph.vertices[b].position);
  if (!result.found) return {};
  return result.waypoints;
}

void writeViewHtml(const std::string& file, const ViewInput& input) {
  writeFileAtomically(file, makeViewHtml(input));
}

std::array<int, 2> writeRenderPng(const std::string& file, const render::RenderScene& scene,
                                  const render::RenderOptions& options) {
  const render::RenderOutput out = render::renderScene(scene, options);
  writeFileAtomically(file, render::encodePng(out.image));
  return {out.image.width, out.image.height};
}

}  // namespace skelgraph::view
