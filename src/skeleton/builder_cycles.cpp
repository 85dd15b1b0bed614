// Ours: cycle closing along grid paths. Where the graph joins two neighbouring regions of
// free space only by a long detour, the string-pulled grid path between them becomes a chain
// of edges. loop_stretch = 0 turns it off.

#include "skeleton/builder.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <queue>
#include <vector>

namespace skelgraph::detail {

// Cycle closing skips detours shorter than one ray length: in cluttered 3D space (caves)
// nearly every pair of close vertices is joined by a path a little longer than stretch
// times their distance, and closing all of those makes the graph dense (espeleo_cave: 47k
// edges for 4.5k vertices) without shortening any long path by much.
double SkeletonBuilder::minimumDetour() const {
  return params_.max_ray_length;
}

void SkeletonBuilder::graphDistancesWithin(std::uint32_t source, double limit,
                                           std::vector<double>& dist,
                                           std::vector<std::uint32_t>& touched) const {
  for (auto t : touched) dist[t] = HUGE_VAL;
  touched.clear();
  if (dist.size() < graph_.vertices.size()) dist.resize(graph_.vertices.size(), HUGE_VAL);
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  dist[source] = 0;
  touched.push_back(source);
  open.emplace(0.0, source);
  while (!open.empty()) {
    const auto [d, u] = open.top();
    open.pop();
    if (d > dist[u] || d > limit) continue;
    for (auto w : adjacency_[u]) {
      const double nd = d + (graph_.vertices[u].position - graph_.vertices[w].position).norm();
      if (nd < dist[w] && nd <= limit) {
        if (dist[w] == HUGE_VAL) touched.push_back(w);
        dist[w] = nd;
        open.emplace(nd, w);
      }
    }
  }
}

// Cycles that no straight segment closes (a door beside which the skeleton passed, a
// corridor around a corner) are found on the grid's Voronoi partition of the vertices:
// where two regions touch, their vertices are neighbours in free space; when the graph
// joins them only by a path longer than loop_stretch times the string-pulled grid path
// between them, that path becomes a chain of edges. Candidates are taken shortest first,
// and graph distances see the edges added. The partition takes 26-connected steps. Face
// steps only (city-block regions) gave better query ratios on the generated scenes (maze
// worst 1.40 -> 1.32), but their fewer meetings cost coverage on the real maps (hku_hall
// 90.5 -> 88.3 %, geb079.bt 88.5 -> 87.0 %), and a query that finds no path is worse than
// a longer one.
void SkeletonBuilder::closeGridCycles(const GridVoronoi& voronoi,
                                      const map_detail::OccupancyGrid& grid) {
  const double stretch = params_.loop_stretch;
  const double min_detour = minimumDetour();
  const double longest_step = std::sqrt(3.0) * grid.resolution();
  std::vector<double> dist;
  std::vector<std::uint32_t> touched;
  for (const GridVoronoi::Meeting& m : voronoi.meetings()) {
    const std::uint32_t a = m.a, b = m.b;
    if (linked(a, b)) continue;
    const Vec3& pa = graph_.vertices[a].position;
    const Vec3& pb = graph_.vertices[b].position;
    // The pulled path is at least |pa - pb| and at most steps * longest_step (plus the
    // ends), so the graph distance decides most pairs before any path is built.
    const double upper = (double(m.steps) + 2) * longest_step;
    graphDistancesWithin(a, std::max(stretch * upper, upper + min_detour), dist, touched);
    const double direct = (pa - pb).norm();
    if (dist[b] <= std::max(stretch * direct, direct + min_detour)) continue;
    const auto route = pullString(gridChain(voronoi, grid, m));
    if (!route) continue;
    double length = 0;
    for (std::size_t k = 1; k < route->size(); ++k)
      length += ((*route)[k] - (*route)[k - 1]).norm();
    if (dist[b] <= std::max(stretch * length, length + min_detour)) continue;
    addRoute(a, *route, b);
    ++stats_.grid_cycles_added;
  }
}

}  // namespace skelgraph::detail
