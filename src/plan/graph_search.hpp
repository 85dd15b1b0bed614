#pragma once
// Exact A* on a graph stored in compressed sparse row form.

#include "skelgraph/graph.hpp"

#include <cstdint>
#include <vector>

namespace skelgraph::plan {

/// The graph laid out for search: the neighbours of v are targets[offsets[v] ..
/// offsets[v + 1]), with the cost of stepping to each.
struct CsrGraph {
  std::vector<Vec3> positions;
  std::vector<std::uint32_t> offsets;
  std::vector<std::uint32_t> targets;
  std::vector<double> costs;

  std::size_t vertexCount() const { return positions.size(); }
};

/// Both directions of every edge of `graph`, edge i costing edge_costs[i].
/// Precondition: every edge names existing vertices.
CsrGraph toCsr(const SkeletonGraph& graph, const std::vector<double>& edge_costs);

/// Least costs between all pairs of vertices (a Dijkstra run from each), stored as floats
/// rounded down: a lower bound on every cost, which makes A* go almost straight down its
/// path. n^2 floats.
class DistanceTable {
 public:
  DistanceTable() = default;
  explicit DistanceTable(const CsrGraph& graph);

  bool empty() const { return n_ == 0; }
  /// Costs from every vertex to `to` (infinity: unreachable), rounded down. Precondition:
  /// !empty(), to < vertex count.
  const float* to(std::uint32_t to) const { return costs_.data() + std::size_t(to) * n_; }
  std::size_t bytes() const { return costs_.size() * sizeof(float); }

 private:
  std::size_t n_ = 0;
  std::vector<float> costs_;  // row t: costs from each vertex to t (the graph is undirected)
};

/// A* whose heuristic is the Euclidean distance to the target, so it is exact whenever every
/// edge costs at least its Euclidean length; with a DistanceTable, the table's cost (less a
/// relative 1e-12 against rounding), which is exact for any non-negative costs. Stale heap entries
/// are skipped rather than decreased (lazy deletion); a vertex reached again more cheaply is pushed
/// again, so the answer stays exact even if rounding makes the heuristic slightly inconsistent.
/// Buffers live between runs; one instance serves one graph at a time.
class AStar {
 public:
  /// Least-cost path from -> to into `path` (from first). False, with `path` empty, when
  /// `to` cannot be reached.
  bool run(const CsrGraph& graph, std::uint32_t from, std::uint32_t to,
           std::vector<std::uint32_t>& path, double& cost, const DistanceTable* table = nullptr);

 private:
  struct Entry {
    double f;
    double g;
    std::uint32_t vertex;
  };
  std::vector<double> g_;
  std::vector<std::uint32_t> parent_;
  std::vector<std::uint32_t> stamp_;  // g_/parent_ of v are valid when stamp_[v] == query_
  std::uint32_t query_ = 0;
  std::vector<Entry> heap_;
};

}  // namespace skelgraph::plan
