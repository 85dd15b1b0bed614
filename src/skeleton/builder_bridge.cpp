// Ours: bridging. Pieces of the graph that the growth and the re-seeding left apart are
// joined, by the shortest clear straight segments first, then along grid paths string-pulled
// into checked edges. It runs after the re-seeding (reseed_spacing = 0 turns both off).

#include "skeleton/builder.hpp"

#include "map/cell_bits.hpp"
#include "skeleton/vertex_buckets.hpp"

#include <algorithm>
#include <limits>
#include <memory>
#include <tuple>
#include <vector>

namespace skelgraph::detail {

// Joins components pairwise by the shortest clear segment between their vertices (within
// max_ray_length + max_expansion_ray_length), until no pair can be joined.
void SkeletonBuilder::bridgeComponents() {
  bridgeStraight();
  bridgeAlongGridPaths();
}

void SkeletonBuilder::bridgeStraight(std::uint32_t first_new) {
  const double reach = params_.max_ray_length + params_.max_expansion_ray_length;
  std::vector<std::uint32_t> component;
  const std::size_t pieces = graph_.connectedComponents(&component);
  if (pieces > 1) {
    // Pairs of vertices of different pieces within reach, found through buckets of `reach`
    // cells (linear in the vertices, where all pairs were quadratic), shortest first. Taking
    // each clear one that joins two pieces not yet joined (union-find) is the same as joining
    // the globally shortest clear pair again and again, in one pass.
    VertexBuckets buckets(reach);
    for (std::uint32_t v = 0; v < component.size(); ++v)
      buckets.add(graph_.vertices[v].position, v);
    std::vector<std::tuple<double, std::uint32_t, std::uint32_t>> pairs;
    for (std::uint32_t a = 0; a < component.size(); ++a) {
      const Vec3& pa = graph_.vertices[a].position;
      buckets.forEachNear(pa, [&](std::uint32_t z) {
        if (z <= a || z < first_new || component[a] == component[z]) return;
        const double d = (graph_.vertices[z].position - pa).norm();
        if (d <= reach) pairs.emplace_back(d, a, z);
      });
    }
    std::sort(pairs.begin(), pairs.end());
    std::vector<std::uint32_t> root(pieces);
    for (std::uint32_t k = 0; k < pieces; ++k) root[k] = k;
    const auto find = [&](std::uint32_t k) {
      while (root[k] != k) k = root[k] = root[root[k]];
      return k;
    };
    for (const auto& [d, a, z] : pairs) {
      const std::uint32_t ra = find(component[a]), rz = find(component[z]);
      if (ra == rz) continue;
      if (!connectionAllowed(graph_.vertices[a].position, graph_.vertices[z].position)) continue;
      link(a, z);
      ++stats_.bridges_added;
      root[std::max(ra, rz)] = std::min(ra, rz);
    }
  }
}

// What straight segments cannot join (a pocket behind two corners) is joined along a path
// through the re-seeding's occupancy grid: a breadth-first search from the cells of the
// first component's vertices to the nearest cell holding a vertex of another piece, then
// string-pulled. Every edge added is checked like all others. The search is one for all
// pieces: once a piece is joined, its vertices' cells become sources and the same search
// goes on (one pass over the grid, not one per piece).
void SkeletonBuilder::bridgeAlongGridPaths() {
  const map_detail::OccupancyGrid& grid = freeGrid();
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> component;
  if (graph_.connectedComponents(&component) <= 1) return;
  // The piece of the first node standing (the start, unless a growing map removed it).
  std::uint32_t first = 0;
  while (first < nodes_.size() && polyhedra_.removed(first)) ++first;
  if (first == nodes_.size()) return;
  std::uint32_t main = component[nodes_[first].vertex];
  // Visited cells, as bits: the search reads these for every neighbour (a cache-resident
  // 70 KB on the 60 m maze). Each visited cell keeps the move that reached it (kSource for
  // a source) in a byte, 0.6 MB where parent indices took 2.3 MB; the bytes of unvisited
  // cells are never read, so they are left uninitialised.
  constexpr std::uint8_t kSource = 0xff;
  const auto reached_by = std::make_unique_for_overwrite<std::uint8_t[]>(grid.cellCount());
  const auto& dims = grid.dims();
  const auto nx = std::ptrdiff_t(dims[0]), nxy = std::ptrdiff_t(dims[0] * dims[1]);
  map_detail::CellBits visited(grid.cellCount(), std::size_t(nxy + nx + 64));
  // With the inside restriction, the free cells outside the enclosed space count as visited
  // from the start: the search (and so every bridge) stays inside.
  if (!inside_.empty()) visited.setLeftOut(grid.freeBits(), inside_);
  const auto visit = [&](std::uint32_t c, std::uint8_t move) {
    reached_by[c] = move;
    visited.testAndSet(c);
  };
  // Free cell -> a vertex of another piece (the first one, as the map's emplace kept), and
  // the cells that have one: the flag is what the search reads for every cell it visits.
  std::map<std::uint32_t, std::uint32_t> target_at;
  map_detail::CellBits is_target(grid.cellCount(), std::size_t(nxy + nx + 64));
  std::vector<std::uint32_t> queue;
  // The search passes nearly every free cell (maze60: 351.6 k of 351.7 k before it meets the
  // one piece it can reach): room for all at once, not a copy at every doubling.
  queue.reserve(grid.freeCount());
  const auto add_sources_and_targets = [&] {
    for (const auto& [cell, v] : target_at) is_target.clear(cell);
    target_at.clear();
    for (std::uint32_t v = 0; v < component.size(); ++v) {
      const auto cell = grid.cellOf(graph_.vertices[v].position);
      if (!cell || !grid.isFree(*cell)) continue;
      const auto c = std::uint32_t(*cell);
      if (component[v] != main) {
        if (!visited.test(c) && target_at.emplace(c, v).second) is_target.testAndSet(c);
      } else if (!visited.test(c)) {
        visit(c, kSource);
        queue.push_back(c);
      }
    }
  };
  add_sources_and_targets();
  // A piece that cannot be joined from where the search met it stops being a target: the
  // search goes on to the others.
  const auto drop_piece = [&](std::uint32_t piece) {
    for (auto it = target_at.begin(); it != target_at.end();) {
      if (component[it->second] != piece) {
        ++it;
        continue;
      }
      is_target.clear(it->first);
      it = target_at.erase(it);
    }
  };
  std::size_t head = 0;
  const std::uint32_t* open = grid.openMovesData();
  for (;;) {
    // No piece left to meet (its vertices' cells are not free, or it could not be joined):
    // the search would pass every cell it reaches for nothing.
    if (target_at.empty()) return;
    std::uint32_t found = kNone;
    for (; head < queue.size() && found == kNone; ++head) {
      const std::uint32_t cell = queue[head];
      const auto c = std::ptrdiff_t(cell);
      // The queue jumps through memory: fetch the masks of cells a little ahead (the misses
      // were most of the search's time).
      if (head + 16 < queue.size()) __builtin_prefetch(open + queue[head + 16]);
      // The face moves (bits 4, 10, 12, 13, 15, 21: -z, -y, -x, +x, +y, +z) to cells not
      // visited yet, in move order, as forEachFaceNeighbour visits them.
      const std::uint32_t row = visited.threeAt(c);
      const std::uint32_t seen =
          std::uint32_t(visited.test(c - nxy)) << 4 | std::uint32_t(visited.test(c - nx)) << 10 |
          (row & 1u) << 12 | ((row >> 2) & 1u) << 13 | std::uint32_t(visited.test(c + nx)) << 15 |
          std::uint32_t(visited.test(c + nxy)) << 21;
      for (std::uint32_t fresh = open[cell] & map_detail::OccupancyGrid::kFaceMoveBits & ~seen;
           fresh != 0; fresh &= fresh - 1) {
        const auto move = std::countr_zero(fresh);
        const auto next = std::uint32_t(c + grid.moveOffset(std::size_t(move)));
        visit(next, std::uint8_t(move));
        queue.push_back(next);
        if (found == kNone && is_target.test(std::ptrdiff_t(next))) found = next;
      }
    }
    if (found == kNone) return;
    // Cells from the piece's vertex back to a source cell (a vertex of the main component).
    const std::uint32_t from = target_at.at(found);
    std::vector<Vec3> cells{graph_.vertices[from].position};
    std::uint32_t cell = found;
    while (reached_by[cell] != kSource) {
      cell = std::uint32_t(std::ptrdiff_t(cell) - grid.moveOffset(reached_by[cell]));
      cells.push_back(grid.center(cell));
    }
    // The nearest main-component vertex in clear view of the source cell (nearest first, so
    // that usually one segment test decides).
    std::vector<std::pair<double, std::uint32_t>> candidates;
    for (std::uint32_t v = 0; v < component.size(); ++v) {
      if (component[v] == main)
        candidates.emplace_back((graph_.vertices[v].position - cells.back()).norm(), v);
    }
    std::sort(candidates.begin(), candidates.end());
    const auto seen = std::find_if(candidates.begin(), candidates.end(), [&](const auto& c) {
      return connectionAllowed(graph_.vertices[c.second].position, cells.back());
    });
    if (seen == candidates.end()) {
      drop_piece(component[from]);
      continue;
    }
    const std::uint32_t to = seen->second;
    cells.push_back(graph_.vertices[to].position);
    const auto route = pullString(cells);
    if (!route) {  // cannot be made clear (or inside)
      drop_piece(component[from]);
      continue;
    }
    addRoute(from, *route, to);
    ++stats_.bridges_added;
    ++stats_.grid_bridges_added;
    if (graph_.connectedComponents(&component) <= 1) return;
    main = component[nodes_[first].vertex];
    add_sources_and_targets();  // the joined piece's cells search on from here
  }
}

}  // namespace skelgraph::detail
