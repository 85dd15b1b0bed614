#pragma once
// The nodes' star-shaped polyhedra as one triangle mesh, for mesh tools (MeshLab,
// CloudCompare, Blender): every polyhedron keeps its node's id.

#include "skelgraph/node_polyhedron.hpp"

#include <string>
#include <vector>

namespace skelgraph {

enum class MeshFormat { Ply, Obj };

/// By extension: .ply or .obj (case-insensitive); std::invalid_argument otherwise.
MeshFormat chooseMeshFormat(const std::string& path);

/// ASCII PLY: element vertex (float x, y, z), element face (list uchar int vertex_indices,
/// int node: the graph id of the polyhedron's node). Polyhedra in ascending node id.
std::string polyhedraToPly(const std::vector<NodePolyhedron>& polyhedra);

/// Wavefront OBJ: one group `g node_<id>` per polyhedron with its `v` and `f` records.
std::string polyhedraToObj(const std::vector<NodePolyhedron>& polyhedra);

/// Writes the mesh in the format of the path's extension, atomically.
void savePolyhedra(const std::vector<NodePolyhedron>& polyhedra, const std::string& path);

}  // namespace skelgraph
