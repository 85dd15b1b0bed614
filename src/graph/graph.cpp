// SkeletonGraph's own operations: building it up and asking about its structure.

#include "skelgraph/graph.hpp"

#include <algorithm>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <unordered_set>

namespace skelgraph {
namespace {

std::uint64_t edgeKey(const Edge& e) {
  return (static_cast<std::uint64_t>(e.source) << 32) | e.target;
}

// The struct is public, so edges may have been pushed by hand; catch bad ids here rather
// than index out of bounds later.
void checkEdgeIds(const SkeletonGraph& graph) {
  const std::size_t n = graph.vertices.size();
  for (std::size_t i = 0; i < graph.edges.size(); ++i) {
    const Edge& e = graph.edges[i];
    if (e.source >= n || e.target >= n) {
      throw std::invalid_argument("edge " + std::to_string(i) + " {" + std::to_string(e.source) +
                                  ", " + std::to_string(e.target) + "} names a vertex beyond " +
                                  std::to_string(n) + " vertices");
    }
  }
}

}  // namespace

const char* toString(VertexKind kind) {
  switch (kind) {
    case VertexKind::Node:
      return "node";
    case VertexKind::Gate:
      return "gate";
  }
  return "unknown";
}

GraphCounts SkeletonGraph::counts() const {
  GraphCounts c;
  for (const Vertex& v : vertices) {
    if (v.kind == VertexKind::Node) {
      ++c.nodes;
    } else {
      ++c.gates;
    }
  }
  c.edges = edges.size();
  return c;
}

std::uint32_t SkeletonGraph::addVertex(VertexKind kind, const Vec3& position, double clearance) {
  if (vertices.size() >= std::numeric_limits<std::uint32_t>::max()) {
    throw std::length_error("SkeletonGraph: too many vertices for 32-bit ids");
  }
  const auto id = static_cast<std::uint32_t>(vertices.size());
  vertices.push_back(Vertex{kind, position, clearance});
  return id;
}

void SkeletonGraph::addEdge(std::uint32_t a, std::uint32_t b) {
  if (a == b) {
    throw std::invalid_argument("addEdge: self loop on vertex " + std::to_string(a));
  }
  if (a >= vertices.size() || b >= vertices.size()) {
    throw std::invalid_argument("addEdge: {" + std::to_string(a) + ", " + std::to_string(b) +
                                "} names a vertex beyond " + std::to_string(vertices.size()) +
                                " vertices");
  }
  const std::uint32_t source = std::min(a, b);
  const std::uint32_t target = std::max(a, b);
  const double length = (vertices[source].position - vertices[target].position).norm();
  edges.push_back(Edge{source, target, length});
}

std::size_t SkeletonGraph::deduplicateEdges() {
  std::unordered_set<std::uint64_t> seen;
  seen.reserve(edges.size());
  const std::size_t before = edges.size();
  // Normalise hand-made edges first so {b, a} counts as a repeat of {a, b}.
  for (Edge& e : edges) {
    if (e.source > e.target) std::swap(e.source, e.target);
  }
  const auto end = std::remove_if(edges.begin(), edges.end(),
                                  [&](const Edge& e) { return !seen.insert(edgeKey(e)).second; });
  edges.erase(end, edges.end());
  return before - edges.size();
}

std::vector<std::vector<std::uint32_t>> SkeletonGraph::adjacency() const {
  checkEdgeIds(*this);
  std::vector<std::vector<std::uint32_t>> neighbours(vertices.size());
  for (const Edge& e : edges) {
    neighbours[e.source].push_back(e.target);
    neighbours[e.target].push_back(e.source);
  }
  for (auto& list : neighbours) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  return neighbours;
}

std::size_t SkeletonGraph::connectedComponents(std::vector<std::uint32_t>* component_of) const {
  checkEdgeIds(*this);
  // Union-find with path halving: near-linear and no adjacency lists to build.
  std::vector<std::uint32_t> parent(vertices.size());
  std::iota(parent.begin(), parent.end(), 0u);
  const auto find = [&](std::uint32_t v) {
    while (parent[v] != v) {
      parent[v] = parent[parent[v]];
      v = parent[v];
    }
    return v;
  };
  for (const Edge& e : edges) {
    const std::uint32_t a = find(e.source);
    const std::uint32_t b = find(e.target);
    // Linking the larger root under the smaller keeps each root the component's lowest id.
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
  // Number components by their lowest vertex id, so the answer does not depend on edge order.
  constexpr auto kUnset = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> label(vertices.size(), kUnset);
  std::uint32_t count = 0;
  for (std::uint32_t v = 0; v < vertices.size(); ++v) {
    const std::uint32_t root = find(v);
    if (label[root] == kUnset) label[root] = count++;
    label[v] = label[root];
  }
  if (component_of != nullptr) *component_of = std::move(label);
  return count;
}

}  // namespace skelgraph
