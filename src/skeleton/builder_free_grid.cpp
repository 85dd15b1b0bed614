// Ours: the occupancy grid of one-margin cells that the re-seeding, the bridging, the cycle
// closing and the inside restriction (inside_fraction) share, and the grid-path helpers they
// use: the Voronoi partition among the vertices, the chain of cells between two vertices, its
// string pulling into checked edges.

#include "skeleton/builder.hpp"

#include "map/enclosure.hpp"
#include "map/occupancy_grid.hpp"
#include "map/seen_cells.hpp"

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

namespace skelgraph::detail {

// The grid Voronoi keeps per cell a label, a record of depth, queue place and parent's
// place (three entries), a queue entry and a visited bit.
static_assert(BuildOptions::kReseedBytesPerCell >=
              map_detail::OccupancyGrid::kOwnBytesPerCell + 5 * 4 + 1);
// Online, besides: the tracker's mask, the reach byte and queue entry, the crop's own bytes
// (its partition is counted above: online, only the crop is partitioned), and a byte for
// the bit sets (the tracker's and the builder's enclosed cells, the crop's passable and
// free cells).
static_assert(BuildOptions::kOnlineBytesPerCell >= BuildOptions::kReseedBytesPerCell + 4 + 1 + 4 +
                                                       map_detail::OccupancyGrid::kOwnBytesPerCell +
                                                       1);

void SkeletonBuilder::buildFreeGrid(std::size_t bytes_per_cell) {
  const double m = params_.search_margin;
  free_grid_.emplace(field_, field_.bounds(), m, m, std::size_t(1) << 31,
                     options_.memory_limit_bytes, bytes_per_cell);
}

void SkeletonBuilder::markInside() {
  inside_ = map_detail::enclosedCellsOfBuild(
      field_, freeGrid(), map_detail::enclosureHitsFor(params_.inside_fraction),
      params_.artificial_floor, options_.map_extent,
      map_detail::kCropEnclosureRays * params_.max_ray_length, std::size_t(1) << 31,
      options_.memory_limit_bytes);
}

void SkeletonBuilder::markSeenByOption() {
  inside_ = map_detail::cellsSeenBy(freeGrid(), options_.seen_free);
}

std::vector<std::size_t> SkeletonBuilder::markSeen(const SeenFree& seen) {
  const map_detail::OccupancyGrid& grid = *free_grid_;
  std::vector<std::size_t> newly;
  for (const SeenFree::Rays& rays : seen.scans)
    map_detail::markSeenAlongRays(grid, rays.sensor, rays.ends, inside_, newly);
  map_detail::markSeenInBoxes(grid, seen.boxes, inside_, newly);
  std::erase_if(newly, [&](std::size_t c) { return !grid.isFree(c); });
  std::sort(newly.begin(), newly.end());
  return newly;
}

bool SkeletonBuilder::cellSeen(const Vec3& p) const {
  return seen_space_ && free_grid_ && map_detail::testPointBit(*free_grid_, inside_, p);
}

std::size_t SkeletonBuilder::outsideSeenSpace(const SkeletonGraph& graph) const {
  if (!seen_space_ || !free_grid_) return graph.vertices.size() + graph.edges.size();
  std::size_t outside = 0;
  for (const Vertex& v : graph.vertices) outside += insideStructure(v.position) ? 0 : 1;
  for (const Edge& e : graph.edges) {
    const bool in =
        segmentInside(graph.vertices[e.source].position, graph.vertices[e.target].position);
    outside += in ? 0 : 1;
  }
  return outside;
}

bool SkeletonBuilder::insideStructure(const Vec3& p) const {
  if (inside_.empty()) return true;
  // A point beside a seen (enclosed) cell counts as in it: a vertex one cell from a wall, a
  // gate in a doorway, where the cell's own centre is not free or no ray crossed it.
  return map_detail::nearPointBit(*free_grid_, inside_, p);
}

bool SkeletonBuilder::segmentInside(const Vec3& a, const Vec3& b) const {
  if (inside_.empty()) return true;
  return map_detail::segmentNearBits(*free_grid_, inside_, a, b);
}

bool SkeletonBuilder::growthLinkAllowed(const Vec3& a, const Vec3& b) const {
  return segmentClearOfObstacles(a, b) && (!seenSpace() || segmentInside(a, b));
}

bool SkeletonBuilder::connectionAllowed(const Vec3& a, const Vec3& b) const {
  return segmentClearOfObstacles(a, b) && segmentInside(a, b);
}

void SkeletonBuilder::startFreeGrid() {
  if (pool_.size() < 2 || free_grid_ || free_grid_ready_.valid()) return;
  if (params_.reseed_spacing <= 0 && params_.loop_stretch <= 0) return;  // never needed
  free_grid_ready_ = pool_.runAside([this] { buildFreeGrid(); });
}

const map_detail::OccupancyGrid& SkeletonBuilder::freeGrid() {
  if (free_grid_ready_.valid()) free_grid_ready_.get();  // rethrows what the build threw
  if (!free_grid_) buildFreeGrid();
  return *free_grid_;
}

GridVoronoi SkeletonBuilder::gridVoronoi() {
  const map_detail::OccupancyGrid& grid = freeGrid();
  std::vector<std::pair<std::uint32_t, std::uint32_t>> sources;
  sources.reserve(graph_.vertices.size());
  for (std::uint32_t v = 0; v < graph_.vertices.size(); ++v) {
    if (const auto cell = grid.cellOf(graph_.vertices[v].position))
      sources.emplace_back(std::uint32_t(*cell), v);
  }
  return GridVoronoi(grid, sources, &pool_, inside_.empty() ? nullptr : &inside_);
}

std::vector<Vec3> SkeletonBuilder::gridChain(const GridVoronoi& voronoi,
                                             const map_detail::OccupancyGrid& grid,
                                             const GridVoronoi::Meeting& m) const {
  std::vector<Vec3> chain{graph_.vertices[m.a].position};
  const auto to_a = voronoi.pathToSource(m.cell_a);
  for (auto it = to_a.rbegin(); it != to_a.rend(); ++it) chain.push_back(grid.center(*it));
  for (const std::uint32_t c : voronoi.pathToSource(m.cell_b)) chain.push_back(grid.center(c));
  chain.push_back(graph_.vertices[m.b].position);
  return chain;
}

std::optional<std::vector<Vec3>> SkeletonBuilder::pullString(const std::vector<Vec3>& chain) const {
  std::vector<Vec3> route{chain.front()};
  // A corner becomes a vertex: it must lie in the bounds, which the centre of a grid's last
  // cell along an axis can overhang when the extent is no multiple of the cell.
  const auto corner_in_bounds = [&](std::size_t j) {
    return j + 1 == chain.size() || field_.bounds().contains(chain[j]);
  };
  for (std::size_t i = 0; i + 1 < chain.size();) {
    std::size_t j = chain.size() - 1;
    while (j > i + 1 && !(corner_in_bounds(j) && connectionAllowed(route.back(), chain[j]))) --j;
    if (!corner_in_bounds(j) || !connectionAllowed(route.back(), chain[j]) ||
        (j + 1 < chain.size() && !pointClear(chain[j]))) {
      return std::nullopt;
    }
    route.push_back(chain[j]);
    i = j;
  }
  return route;
}

void SkeletonBuilder::addRoute(std::uint32_t from, const std::vector<Vec3>& route,
                               std::uint32_t to) {
  std::uint32_t prev = from;
  for (std::size_t k = 1; k + 1 < route.size(); ++k) {
    const auto gate = addVertex(VertexKind::Gate, route[k]);
    ++stats_.intermediate_vertices;
    link(prev, gate);
    prev = gate;
  }
  link(prev, to);
}

}  // namespace skelgraph::detail
