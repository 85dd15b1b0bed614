// Ours: re-seeding. Where growth stopped short of free space the map encloses (rooms behind
// narrow doors, a deck, a pocket between unknown voxels), new roots are seeded and grown,
// block by block of the one-margin grid. reseed_spacing = 0 turns it (and the bridging that
// follows it) off.

#include "skeleton/builder.hpp"

#include "skeleton/floor_check.hpp"
#include "skeleton/vertex_buckets.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>
#include <utility>
#include <vector>

namespace skelgraph::detail {

// The node's cell, or where its centre is within a margin of the map (a node on open ground
// sits a margin above it, low in its cell), the free cells around it whose centres are less
// than two margins from the node: the fill must start, and a surface between two points at
// least a margin from it puts them two margins apart, so none of these lies behind a wall.
void addSeedCells(const map_detail::OccupancyGrid& grid, const Vec3& node,
                  std::vector<std::size_t>& seeds) {
  const std::optional<std::size_t> own = grid.cellOf(node);
  if (!own) return;
  const std::size_t cell = *own;
  if (grid.isFree(cell)) {
    seeds.push_back(cell);
    return;
  }
  const auto [x, y, z] = grid.coords(cell);
  const auto& dims = grid.dims();
  for (std::ptrdiff_t dz = -1; dz <= 1; ++dz)
    for (std::ptrdiff_t dy = -1; dy <= 1; ++dy)
      for (std::ptrdiff_t dx = -1; dx <= 1; ++dx) {
        const auto nx = std::ptrdiff_t(x) + dx, ny = std::ptrdiff_t(y) + dy,
                   nz = std::ptrdiff_t(z) + dz;
        if (nx < 0 || ny < 0 || nz < 0 || nx >= std::ptrdiff_t(dims[0]) ||
            ny >= std::ptrdiff_t(dims[1]) || nz >= std::ptrdiff_t(dims[2]))
          continue;
        const std::size_t n = grid.index(std::size_t(nx), std::size_t(ny), std::size_t(nz));
        if (grid.isFree(n) && (grid.center(n) - node).norm() < 2 * grid.margin())
          seeds.push_back(n);
      }
}

// Candidates are free points connected to the graph through free space: a flood fill over
// an occupancy grid with cells of one margin, from the cells of the nodes (with the inside
// restriction, through the enclosed cells only). Cells that small cannot straddle a wall
// (two centres a diagonal apart cannot both be a margin from a surface between them), so
// the space behind a wall is never seeded. The grid is cut into blocks of k cells a side
// (k = reseed_spacing / margin), and a block's candidate is its reached cell farthest from
// the occupied cells that no polyhedron holds yet (the middle of whatever room or passage
// the block holds, where a fixed lattice point missed rooms it did not fall into).
//
// Two passes. The first takes candidates with clearance of at least 2 margins, the middle
// of rooms and corridors, in order of decreasing clearance. The second takes what is left
// down to 1.05 margins, but only where no vertex is in clear view within max_ray_length:
// the narrow pieces of free space that no vertex serves (an OctoMap's free space between
// unknown voxels, a niche behind a door), not the crannies beside a vertex.
//
// The first pass skips cells within 2 margins of a polyhedron; the second only those a
// polyhedron holds: a cranny beside a polyhedron that no vertex sees (behind furniture, up
// under a cluttered ceiling) is what it is for, and its own view test is the filter.
bool SkeletonBuilder::seesAVertex(VertexView& view, const Vec3& p) const {
  for (; view.bucketed < graph_.vertices.size(); ++view.bucketed)
    view.buckets.add(graph_.vertices[view.bucketed].position, std::uint32_t(view.bucketed));
  const double reach = params_.max_ray_length;
  std::vector<std::pair<double, std::uint32_t>> near;
  view.buckets.forEachNear(p, [&](std::uint32_t v) {
    const double d = (graph_.vertices[v].position - p).norm();
    if (d <= reach) near.emplace_back(d, v);
  });
  std::sort(near.begin(), near.end());
  for (const auto& [d, v] : near)
    if (segmentClearOfObstacles(p, graph_.vertices[v].position)) return true;
  return false;
}

std::vector<std::size_t> SkeletonBuilder::nodeSeedCells(
    const map_detail::OccupancyGrid& grid) const {
  std::vector<std::size_t> seeds;
  for (std::uint32_t i = 0; i < nodes_.size(); ++i) {
    if (!polyhedra_.removed(i)) addSeedCells(grid, nodes_[i].position, seeds);
  }
  return seeds;
}

bool SkeletonBuilder::reseedUncovered() {
  const map_detail::OccupancyGrid& grid = freeGrid();
  const std::vector<std::size_t> seeds = nodeSeedCells(grid);
  // Only through the enclosed cells, with the restriction on: what lies beyond an open
  // scan's mouth is not seeded.
  const map_detail::CellBytes reached =
      inside_.empty() ? grid.reachableFrom(seeds) : grid.reachableWithin(seeds, inside_);
  // Face steps to the occupied cells: one step (a face neighbour is occupied) leaves less
  // than a margin and a half at the centre, two about two margins.
  const map_detail::CellBytes depth = grid.stepsToOccupied();
  const std::size_t stride = reseedStride();
  if (!reseedPass(grid, reached, depth, stride, wideReseedRule())) return false;
  return reseedPass(grid, reached, depth, stride, narrowReseedRule());
}

std::size_t SkeletonBuilder::reseedStride() const {
  return std::size_t(std::max(1.0, std::round(params_.reseed_spacing / params_.search_margin)));
}

SkeletonBuilder::ReseedRule SkeletonBuilder::wideReseedRule() const {
  const double m = params_.search_margin;
  return ReseedRule{2, 2 * m, 2 * m, kReseedTriesPerBlock, false};
}

SkeletonBuilder::ReseedRule SkeletonBuilder::narrowReseedRule() const {
  const double m = params_.search_margin;
  return ReseedRule{1, kNarrowReseedClearance * m, 0.0, kNarrowReseedTriesPerBlock, true};
}

std::optional<std::pair<double, std::size_t>> SkeletonBuilder::blockCandidate(
    const map_detail::OccupancyGrid& grid, std::vector<std::pair<std::uint8_t, std::size_t>>& open,
    const ReseedRule& rule, VertexView& view, std::set<std::size_t>* waiting) const {
  std::erase_if(open, [&](const auto& o) { return o.first < rule.min_depth; });
  // Deepest first (ties: the lower cell). Most blocks lie in polyhedra already built, and
  // the tries skip those (the store only grows): a block split by walls (rooms seen
  // through a door) still seeds the part no polyhedron reached. A few tries per block bound
  // the cost.
  const auto tries = std::min(open.size(), rule.max_tries);
  std::partial_sort(open.begin(), open.begin() + std::ptrdiff_t(tries), open.end(),
                    [](const auto& a, const auto& b) {
                      return a.first > b.first || (a.first == b.first && a.second < b.second);
                    });
  for (std::size_t k = 0; k < tries; ++k) {
    const Vec3 p = grid.center(open[k].second);
    if (polyhedra_.near(p, rule.served)) continue;
    // Beyond max_ray_length (the middle of a hall larger than a node sees) the next cell of
    // the block may still do.
    const double clearance = field_.distanceUpTo(p, params_.max_ray_length);
    if (clearance >= params_.max_ray_length && waiting) waiting->insert(open[k].second);
    if (clearance < rule.min_clearance || clearance >= params_.max_ray_length) continue;
    // The second pass looks on past the cells a vertex sees (a block split by walls into
    // pieces one of which a vertex serves); the costliest test, so the last.
    if (rule.only_unseen && seesAVertex(view, p)) continue;
    return std::make_pair(clearance, open[k].second);
  }
  return std::nullopt;
}

bool SkeletonBuilder::seedCandidates(const map_detail::OccupancyGrid& grid,
                                     std::vector<std::pair<double, std::size_t>>& candidates,
                                     const ReseedRule& rule, bool skip_seen, VertexView& view,
                                     std::set<std::size_t>* waiting) {
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  for (const auto& [clearance, cell] : candidates) {
    const Vec3 p = grid.center(cell);
    if (polyhedra_.near(p, rule.served) || (skip_seen && seesAVertex(view, p))) continue;
    if (params_.floor_check && !floorHeightBelow(field_, p, params_.max_ray_length)) {
      if (waiting) waiting->insert(cell);
      continue;
    }
    ++stats_.reseeds_tried;
    if (!expandNode(p, std::nullopt)) continue;
    ++stats_.reseeds_grown;
    if (!grow()) return false;
  }
  return true;
}

bool SkeletonBuilder::reseedPass(const map_detail::OccupancyGrid& grid,
                                 const map_detail::CellBytes& reached,
                                 const map_detail::CellBytes& depth, std::size_t stride,
                                 const ReseedRule& rule) {
  const auto& dims = grid.dims();
  // Vertices in buckets, for "a vertex in clear view"; those added by the pass go in as
  // they come.
  VertexView view(params_.max_ray_length);
  std::vector<std::pair<double, std::size_t>> candidates;
  std::vector<std::pair<std::uint8_t, std::size_t>> open;  // (depth, cell) of one block
  for (std::size_t bz = 0; bz < dims[2]; bz += stride) {
    for (std::size_t by = 0; by < dims[1]; by += stride) {
      for (std::size_t bx = 0; bx < dims[0]; bx += stride) {
        open.clear();
        for (std::size_t z = bz; z < std::min(dims[2], bz + stride); ++z)
          for (std::size_t y = by; y < std::min(dims[1], by + stride); ++y)
            for (std::size_t x = bx; x < std::min(dims[0], bx + stride); ++x) {
              const std::size_t cell = grid.index(x, y, z);
              if (depth[cell] >= rule.min_depth && reached[cell])
                open.emplace_back(depth[cell], cell);
            }
        if (const auto candidate = blockCandidate(grid, open, rule, view, nullptr))
          candidates.push_back(*candidate);
      }
    }
  }
  return seedCandidates(grid, candidates, rule, rule.only_unseen, view, nullptr);
}

}  // namespace skelgraph::detail
