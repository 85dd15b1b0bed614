// Node polyhedra as one mesh. Vertices are numbered across all polyhedra in ascending node
// id, so the output does not depend on the order the builder finished the nodes in.

#include "skelgraph/polyhedron_mesh.hpp"

#include "skelgraph/file_util.hpp"

#include "core/number_text.hpp"

#include <algorithm>
#include <stdexcept>

namespace skelgraph {
namespace {

std::vector<const NodePolyhedron*> byNodeId(const std::vector<NodePolyhedron>& polyhedra) {
  std::vector<const NodePolyhedron*> sorted;
  sorted.reserve(polyhedra.size());
  for (const NodePolyhedron& p : polyhedra) {
    for (const auto& facet : p.facets) {
      for (std::uint32_t corner : facet) {
        if (corner >= p.vertices.size()) {
          throw std::runtime_error("cannot write polyhedra: node " + std::to_string(p.vertex_id) +
                                   " has a facet naming no vertex");
        }
      }
    }
    for (const Vec3& v : p.vertices) {
      if (!v.allFinite()) {
        throw std::runtime_error("cannot write polyhedra: node " + std::to_string(p.vertex_id) +
                                 " has a non-finite vertex");
      }
    }
    sorted.push_back(&p);
  }
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const auto* a, const auto* b) { return a->vertex_id < b->vertex_id; });
  return sorted;
}

void appendPoint(std::string& out, const Vec3& v, bool as_float) {
  for (int axis = 0; axis < 3; ++axis) {
    if (axis > 0) out += ' ';
    if (as_float) {
      appendNumber(out, static_cast<float>(v[axis]));
    } else {
      appendNumber(out, v[axis]);
    }
  }
}

}  // namespace

MeshFormat chooseMeshFormat(const std::string& path) {
  const std::string ext = lowercaseExtension(path);
  if (ext == ".ply") return MeshFormat::Ply;
  if (ext == ".obj") return MeshFormat::Obj;
  throw std::invalid_argument(path + ": polyhedra are written as .ply or .obj meshes, not '" + ext +
                              "'");
}

std::string polyhedraToPly(const std::vector<NodePolyhedron>& polyhedra) {
  const std::vector<const NodePolyhedron*> sorted = byNodeId(polyhedra);
  std::size_t vertices = 0, faces = 0;
  for (const NodePolyhedron* p : sorted) {
    vertices += p->vertices.size();
    faces += p->facets.size();
  }
  std::string out =
      "ply\nformat ascii 1.0\ncomment skelgraph node polyhedra: " + std::to_string(sorted.size()) +
      " nodes; face property node = graph id of the node; units m\n"
      "element vertex " +
      std::to_string(vertices) +
      "\nproperty float x\nproperty float y\nproperty float z\n"
      "element face " +
      std::to_string(faces) +
      "\nproperty list uchar int vertex_indices\nproperty int node\nend_header\n";
  for (const NodePolyhedron* p : sorted) {
    for (const Vec3& v : p->vertices) {
      appendPoint(out, v, true);
      out += '\n';
    }
  }
  std::size_t offset = 0;
  for (const NodePolyhedron* p : sorted) {
    const std::string node = ' ' + std::to_string(p->vertex_id) + '\n';
    for (const auto& facet : p->facets) {
      out += "3";
      for (std::uint32_t corner : facet) {
        out += ' ';
        out += std::to_string(offset + corner);
      }
      out += node;
    }
    offset += p->vertices.size();
  }
  return out;
}

std::string polyhedraToObj(const std::vector<NodePolyhedron>& polyhedra) {
  const std::vector<const NodePolyhedron*> sorted = byNodeId(polyhedra);
  std::string out = "# skelgraph node polyhedra: " + std::to_string(sorted.size()) +
                    " nodes, one group node_<graph id> each; units m\n";
  std::size_t offset = 1;  // OBJ indices are 1-based and global
  for (const NodePolyhedron* p : sorted) {
    out += "g node_" + std::to_string(p->vertex_id) + "\n";
    for (const Vec3& v : p->vertices) {
      out += "v ";
      appendPoint(out, v, false);
      out += '\n';
    }
    for (const auto& facet : p->facets) {
      out += "f";
      for (std::uint32_t corner : facet) {
        out += ' ';
        out += std::to_string(offset + corner);
      }
      out += '\n';
    }
    offset += p->vertices.size();
  }
  return out;
}

void savePolyhedra(const std::vector<NodePolyhedron>& polyhedra, const std::string& path) {
  const MeshFormat format = chooseMeshFormat(path);
  std::string text;
  try {
    text = format == MeshFormat::Ply ? polyhedraToPly(polyhedra) : polyhedraToObj(polyhedra);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  writeFileAtomically(path, text);
}

}  // namespace skelgraph
