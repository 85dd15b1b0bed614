#pragma once
// A node's polyhedron as a value: what the build keeps (BuildOptions::keep_polyhedra), the
// mesh writer writes and the viewer draws, without either of them depending on the build.

#include "skelgraph/types.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace skelgraph {

/// A node's star-shaped polyhedron (for export and viewing): vertex positions and
/// triangles with outward orientation.
struct NodePolyhedron {
  std::uint32_t vertex_id = 0;  ///< the node's id in the graph
  Vec3 center = Vec3::Zero();   ///< centre the polyhedron is star-shaped about
  std::vector<Vec3> vertices;
  std::vector<std::array<std::uint32_t, 3>> facets;
};

}  // namespace skelgraph
