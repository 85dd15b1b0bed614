#include "plan/graph_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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

DistanceTable::DistanceTable(const CsrGraph& graph) : n_(graph.vertexCount()) {
  const double inf = std::numeric_limits<double>::infinity();
  costs_.resize(n_ * n_);
  std::vector<double> dist(n_, inf);
  struct Entry {
    double d;
    std::uint32_t v;
  };
  const auto later = [](const Entry& a, const Entry& b) { return a.d > b.d; };
  std::vector<Entry> heap;
  for (std::size_t source = 0; source < n_; ++source) {
    std::fill(dist.begin(), dist.end(), inf);
    dist[source] = 0;
    heap.assign(1, Entry{0, std::uint32_t(source)});
    while (!heap.empty()) {
      std::pop_heap(heap.begin(), heap.end(), later);
      const Entry top = heap.back();
      heap.pop_back();
      if (top.d > dist[top.v]) continue;
      for (std::uint32_t k = graph.offsets[top.v]; k < graph.offsets[top.v + 1]; ++k) {
        const double d = top.d + graph.costs[k];
        if (d < dist[graph.targets[k]]) {
          dist[graph.targets[k]] = d;
          heap.push_back(Entry{d, graph.targets[k]});
          std::push_heap(heap.begin(), heap.end(), later);
        }
      }
    }
    float* row = costs_.data() + source * n_;
    for (std::size_t v = 0; v < n_; ++v) {
      float f = float(dist[v]);
      if (double(f) > dist[v]) f = std::nextafter(f, 0.0f);  // a lower bound, also as a float
      row[v] = f;
    }
  }
}

bool AStar::run(const CsrGraph& graph, std::uint32_t from, std::uint32_t to,
                std::vector<std::uint32_t>& path, double& cost, const DistanceTable* table) {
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
  const float* table_row = table != nullptr && !table->empty() ? table->to(to) : nullptr;
  // The table's rounding is only downwards, but its sums were taken in another order than
  // the search's: 1e-12 keeps the bound below the search's own sums.
  constexpr double kBelow = 1 - 1e-12;
  const auto heuristic = [&](std::uint32_t v) {
    return table_row != nullptr ? double(table_row[v]) * kBelow
                                : (graph.positions[v] - target).norm();
  };
  if (table_row != nullptr && !std::isfinite(table_row[from])) return false;  // unreachable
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
      const double h = heuristic(next);
      if (!(h < std::numeric_limits<double>::infinity())) continue;  // cannot reach `to`
      stamp_[next] = query_;
      g_[next] = g;
      parent_[next] = top.vertex;
      heap_.push_back(Entry{g + h, g, next});
      std::push_heap(heap_.begin(), heap_.end(), later);
    }
  }
  return false;
}

}  // namespace skelgraph::plan
