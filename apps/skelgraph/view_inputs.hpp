#pragma once
// What `skelgraph view`, `skelgraph render` and `skelgraph demo` feed the page and the
// picture: a planned path read from `skelgraph plan` output, the node polyhedra (rebuilt,
// since graph files do not store them), a showcase path for the demo, and the file writers.

#include "render_image.hpp"
#include "view_html.hpp"

#include "skelgraph/graph.hpp"
#include "skelgraph/skeleton.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace skelgraph::view {

/// paths[index].waypoints of a `skelgraph plan` output file
/// ({"paths": [{"waypoints": [[x, y, z], ...], ...}]}). Throws std::runtime_error naming the
/// file when it cannot be read, is not such JSON, or that path was not found.
std::vector<Vec3> loadPathWaypoints(const std::string& file, std::size_t index = 0);

struct RebuiltPolyhedra {
  std::vector<NodePolyhedron> polyhedra;  ///< vertex_id: ids in the given graph
  std::size_t graph_nodes = 0;            ///< nodes in the given graph
  std::size_t rebuilt_nodes = 0;          ///< nodes the rebuild made
};

/// Builds the skeleton again from `cloud` with the parameters, bounds and start recorded in
/// the graph's meta, keeping the polyhedra, and returns those whose node lies where one of
/// `graph`'s nodes lies (within 1 mm), numbered by `graph`'s ids. The build is deterministic,
/// so for the map the graph was built from every node gets its polyhedron (unless a time
/// limit stopped the original build at a different point).
RebuiltPolyhedra rebuildPolyhedra(const SkeletonGraph& graph, const PointCloud& cloud);

/// A path for the demo's pictures: from the vertex nearest one corner of the largest
/// component's bounding box to the vertex nearest the opposite corner, planned on the graph
/// and shortcut. Empty when the graph has fewer than two vertices or no path is found.
std::vector<Vec3> demoPath(const SkeletonGraph& graph, const PointCloud& cloud);

/// makeViewHtml() written atomically.
void writeViewHtml(const std::string& file, const ViewInput& input);

/// render::renderScene() as PNG, written atomically; returns the image size.
std::array<int, 2> writeRenderPng(const std::string& file, const render::RenderScene& scene,
                                  const render::RenderOptions& options);

}  // namespace skelgraph::view
