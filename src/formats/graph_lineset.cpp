// The graph as a line set for mesh and point-cloud tools: PLY (vertex and edge elements, as
// in the PLY format's own example) and Wavefront OBJ (v and l records). Both ASCII, so the
// files are deterministic and diff-able.

#include "skelgraph/graph_formats.hpp"

#include "core/number_text.hpp"
#include "formats/finite_vertices.hpp"

#include <stdexcept>

namespace skelgraph {
namespace {

void checkWritable(const SkeletonGraph& graph) {
  detail::checkFiniteVertices(graph);
  const std::size_t n = graph.vertices.size();
  for (std::size_t i = 0; i < graph.edges.size(); ++i) {
    const Edge& e = graph.edges[i];
    if (e.source >= n || e.target >= n || e.source == e.target) {
      throw std::runtime_error("cannot write graph: edge " + std::to_string(i) +
                               " is a self loop or names no vertex");
    }
  }
  // PLY's int and OBJ's indices are read as 32-bit signed by most tools.
  if (n > 0x7fffffffu) throw std::runtime_error("cannot write graph: too many vertices");
}

}  // namespace

std::string graphToPly(const SkeletonGraph& graph) {
  checkWritable(graph);
  const GraphCounts counts = graph.counts();
  std::string out =
      "ply\nformat ascii 1.0\n"
      "comment skelgraph skeleton graph: " +
      std::to_string(counts.nodes) + " nodes, " + std::to_string(counts.gates) +
      " gates; kind 0 = node, 1 = gate; units m\n"
      "element vertex " +
      std::to_string(graph.vertices.size()) +
      "\nproperty float x\nproperty float y\nproperty float z\nproperty float clearance\n"
      "property uchar kind\n"
      "element edge " +
      std::to_string(graph.edges.size()) +
      "\nproperty int vertex1\nproperty int vertex2\nend_header\n";
  for (const Vertex& v : graph.vertices) {
    for (int axis = 0; axis < 3; ++axis) {
      appendNumber(out, static_cast<float>(v.position[axis]));
      out += ' ';
    }
    appendNumber(out, static_cast<float>(v.clearance));
    out += v.kind == VertexKind::Node ? " 0\n" : " 1\n";
  }
  for (const Edge& e : graph.edges) {
    out += std::to_string(e.source) + " " + std::to_string(e.target) + "\n";
  }
  return out;
}

std::string graphToObj(const SkeletonGraph& graph) {
  checkWritable(graph);
  const GraphCounts counts = graph.counts();
  std::string out = "# skelgraph skeleton graph: " + std::to_string(counts.nodes) + " nodes, " +
                    std::to_string(counts.gates) + " gates, " + std::to_string(counts.edges) +
                    " edges; units m\no skeleton\n";
  for (const Vertex& v : graph.vertices) {
    out += "v";
    for (int axis = 0; axis < 3; ++axis) {
      out += ' ';
      appendNumber(out, v.position[axis]);
    }
    out += '\n';
  }
  for (const Edge& e : graph.edges) {
    out += "l " + std::to_string(e.source + 1ull) + " " + std::to_string(e.target + 1ull) + "\n";
  }
  return out;
}

}  // namespace skelgraph
