#include "plan/graph_search.hpp"

#include <algorithm>

namespace skelgraph::plan {

CsrGraph toCsr(const SkeletonGraph& graph, const std::vector<double>& edge_costs) {
  const std::size_t n = graph.vertices.size();
  CsrGraph csr;
  csr.positions.reserve(n);
  for (const Vertex& v : graph.vertices) csr.positions.push_back(v.position);
  std::vector<std::uint32_t> degree(n + 1, 0);
  for (std::size_t i = 0; i < graph.edges.size(); ++i) {
    const Edge& e = graph.edges[i];
    ++degree[e.source];
    ++degree[e.target];
  }
  csr.offsets.assign(n + 1, 0);
  for (std::size_t v = 0; v < n; ++v) csr.offsets[v + 1] = csr.offsets[v] + degree[v];
  csr.targets.resize(csr.offsets[n]);
  csr.costs.resize(csr.offsets[n]);
  std::vector<std::uint32_t> fill(csr.offsets.begin(), csr.offsets.end() - 1);
  for (std::size_t i = 0; i < graph.edges.size(); ++i) {
    const Edge& e = graph.edges[i];
    csr.targets[fill[e.source]] = e.target;
    csr.costs[fill[e.source]++] = edge_costs[i];
    csr.targets[fill[e.target]] = e.source;
    csr.costs[fill[e.target]++] = edge_costs[i];
  }
  return csr;
}

bool AStar::run(const CsrGraph& graph, std::uint32_t from, std::uint32_t to,
                std::vector<std::uint32_t>& path, double& cost) {
  const std::size_t n = graph.vertexCount();
  path.clear();
  cost = 0;
  if (g_.size() != n) {
    g_.assign(n, 0);
    parent_.assign(n, 0);
    stamp_.assign(n, 0);
    query_ = 0;
  }
  // A new stamp invalidates every g_ at once instead of clearing the arrays per query.
  if (++query_ == 0) {
    std::fill(stamp_.begin(), stamp_.end(), 0);
    query_ = 1;
  }
  const Vec3& target = graph.positions[to];
  const auto heuristic = [&](std::uint32_t v) { return (graph.positions[v] - target).norm(); };
  const auto later = [](const Entry& a, const Entry& b) {
    // Min-heap on f; among equal f the deeper entry (larger g) first, which ends ties sooner.
    return a.f > b.f || (a.f == b.f && a.g < b.g);
  };

  heap_.clear();
  g_[from] = 0;
  parent_[from] = from;
  stamp_[from] = query_;
  heap_.push_back(Entry{heuristic(from), 0, from});
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), later);
    const Entry top = heap_.back();
    heap_.pop_back();
    if (top.g > g_[top.vertex]) continue;  // superseded by a cheaper entry
    if (top.vertex == to) {
      cost = top.g;
      for (std::uint32_t v = to; v != from; v = parent_[v]) path.push_back(v);
      path.push_back(from);
      std::reverse(path.begin(), path.end());
      return true;
    }
    for (std::uint32_t k = graph.offsets[top.vertex]; k < graph.offsets[top.vertex + 1]; ++k) {
      const std::uint32_t next = graph.targets[k];
      const double g = top.g + graph.costs[k];
      if (stamp_[next] == query_ && g >= g_[next]) continue;
      stamp_[next] = query_;
      g_[next] = g;
      parent_[next] = top.vertex;
      heap_.push_back(Entry{g + heuristic(next), g, next});
      std::push_heap(heap_.begin(), heap_.end(), later);
    }
  }
  return false;
}

}  // namespace skelgraph::plan
