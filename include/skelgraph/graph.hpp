#pragma once
// The skeleton graph as a plain value: vertices (nodes and gates), undirected edges, and
// the metadata that travels with it in the graph file.

#include "skelgraph/types.hpp"

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace skelgraph {

enum class VertexKind : std::uint8_t { Node, Gate };

const char* toString(VertexKind kind);

struct Vertex {
  VertexKind kind = VertexKind::Node;
  Vec3 position = Vec3::Zero();
  double clearance = 0;  ///< m, distance to the nearest obstacle
};

/// Undirected edge, listed once, source < target.
struct Edge {
  std::uint32_t source = 0;
  std::uint32_t target = 0;
  double length = 0;  ///< m, Euclidean
};

/// Counts reported in the graph's meta and by --stats-json.
struct GraphCounts {
  std::size_t nodes = 0;
  std::size_t gates = 0;
  std::size_t edges = 0;
};

/// Everything about how the graph was made, kept in the file's "meta" object.
struct GraphMeta {
  std::string map;  ///< where the map came from (file path or scene name)
  /// Distance backend the graph was built on ("kdtree", "grid"); empty: not recorded.
  std::string backend;
  Aabb bounds;
  Vec3 start = Vec3::Zero();
  /// Parameter name -> value as JSON text ("0.25", "true"), in table order.
  std::vector<std::pair<std::string, std::string>> params;
  /// Phase name -> seconds (load, index, expansion, total, ...), in insertion order.
  std::vector<std::pair<std::string, double>> timings_s;
  /// Extra counters (repairs, rejections, ...) by name, in insertion order.
  std::vector<std::pair<std::string, double>> stats;
  bool complete = true;  ///< false when a limit stopped the build early
  std::string version;   ///< skelgraph version that wrote it
};

struct SkeletonGraph {
  std::vector<Vertex> vertices;
  std::vector<Edge> edges;
  GraphMeta meta;

  GraphCounts counts() const;
  /// Adds a vertex and returns its id.
  std::uint32_t addVertex(VertexKind kind, const Vec3& position, double clearance = 0);
  /// Adds the undirected edge {a, b} (stored with source < target) with its Euclidean length.
  /// Throws std::invalid_argument for a self loop or an id that names no vertex. It appends
  /// without looking for an existing {a, b} (a plain struct has no index to make that O(1)):
  /// builders that may add an edge twice call deduplicateEdges() once at the end.
  void addEdge(std::uint32_t a, std::uint32_t b);
  /// Drops repeated edges, keeping the first of each in order; returns how many it dropped.
  std::size_t deduplicateEdges();
  /// Adjacency lists (neighbour ids, ascending).
  std::vector<std::vector<std::uint32_t>> adjacency() const;
  /// Number of connected components and, for each vertex, its component id.
  std::size_t connectedComponents(std::vector<std::uint32_t>* component_of = nullptr) const;
};

}  // namespace skelgraph
