#include "tiles/tile_stitch.hpp"

#include "skelgraph/clearance.hpp"

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <tuple>
#include <utility>

namespace skelgraph::detail {

namespace {

constexpr std::uint32_t kDropped = UINT32_MAX;

// Replacements tried per edge into a neighbour's box: the nearest few of its vertices, in
// case the nearest is behind a wall from the kept end.
constexpr std::size_t kReplacementTries = 4;

class UnionFind {
 public:
  explicit UnionFind(std::size_t n) : parent_(n) {
    std::iota(parent_.begin(), parent_.end(), std::uint32_t{0});
  }
  std::uint32_t find(std::uint32_t v) {
    while (parent_[v] != v) v = parent_[v] = parent_[parent_[v]];
    return v;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<std::uint32_t> parent_;
};

struct SeamPair {
  double length = 0;
  std::uint32_t a = 0;
  std::uint32_t b = 0;
};

// The stitched graph as it is put together: its vertices, each one's tile, and edges as
// (smaller id, larger id) pairs.
struct Stitching {
  SkeletonGraph graph;
  std::vector<std::size_t> tile_of;
  std::vector<std::vector<std::uint32_t>> members;  ///< per tile, stitched ids in order
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;

  const Vec3& position(std::uint32_t v) const { return graph.vertices[v].position; }
  void connect(std::uint32_t a, std::uint32_t b) {
    edges.emplace_back(std::min(a, b), std::max(a, b));
  }
};

// An edge from a vertex a tile keeps to one it drops, re-attached to a vertex the dropped
// end's tile owns (ids within the tiles).
struct Replacement {
  std::size_t tile = 0;
  std::uint32_t from = 0;
  std::size_t to_tile = 0;
  std::uint32_t to = 0;
};

// What each tile keeps, before any stitched id exists: decided on positions alone, so that
// the ids can then follow the tiles' order.
struct Selection {
  std::vector<std::vector<std::uint32_t>> owned;  ///< per tile, its ids in its own box
  std::vector<std::vector<char>> kept;            ///< per tile and id: owned or kept at a seam
  std::vector<Replacement> replacements;
};

// Ids of `candidates` (of `graph`) within `reach` of p, nearest first (ties: lower id), at
// most `limit`.
std::vector<std::uint32_t> nearestTo(const SkeletonGraph& graph,
                                     const std::vector<std::uint32_t>& candidates, const Vec3& p,
                                     double reach, std::size_t limit) {
  std::vector<std::pair<double, std::uint32_t>> near;
  for (std::uint32_t v : candidates) {
    const double d = (graph.vertices[v].position - p).norm();
    if (d <= reach) near.emplace_back(d, v);
  }
  const std::size_t count = std::min(limit, near.size());
  std::partial_sort(near.begin(), near.begin() + std::ptrdiff_t(count), near.end());
  std::vector<std::uint32_t> out;
  for (std::size_t i = 0; i < count; ++i) out.push_back(near[i].second);
  return out;
}

// A tile keeps the vertices in its own box. An edge from a kept vertex to one in a
// neighbour's box goes instead to the nearest vertex the neighbour owns around the dropped
// end that the kept end sees; where none does, the dropped end is kept too (and its own
// edges onward are treated alike), so that no connection of the tile is lost at the seam.
Selection selectVertices(const TileGrid& grid, const std::vector<SkeletonGraph>& graphs,
                         const DistanceMap& map, const StitchSettings& settings,
                         StitchCounts& counts) {
  Selection sel;
  sel.owned.resize(graphs.size());
  sel.kept.resize(graphs.size());
  for (std::size_t t = 0; t < graphs.size(); ++t) {
    sel.kept[t].assign(graphs[t].vertices.size(), 0);
    for (std::uint32_t v = 0; v < graphs[t].vertices.size(); ++v) {
      if (grid.owner(graphs[t].vertices[v].position) != t) continue;
      sel.owned[t].push_back(v);
      sel.kept[t][v] = 1;
    }
  }
  for (std::size_t t = 0; t < graphs.size(); ++t) {
    const SkeletonGraph& graph = graphs[t];
    const auto adjacency = graph.adjacency();
    std::vector<std::uint32_t> work = sel.owned[t];
    for (std::size_t i = 0; i < work.size(); ++i) {
      const std::uint32_t u = work[i];
      for (std::uint32_t w : adjacency[u]) {
        if (sel.kept[t][w]) continue;
        const Vec3& dropped = graph.vertices[w].position;
        const std::size_t neighbour = grid.owner(dropped);
        bool replaced = false;
        for (std::uint32_t c : nearestTo(graphs[neighbour], sel.owned[neighbour], dropped,
                                         settings.seam_reach, kReplacementTries)) {
          ++counts.seam_checks;
          if (segmentClear(map, graph.vertices[u].position, graphs[neighbour].vertices[c].position,
                           settings.margin)) {
            sel.replacements.push_back({t, u, neighbour, c});
            ++counts.replaced_edges;
            replaced = true;
            break;
          }
        }
        if (!replaced) {
          sel.kept[t][w] = 1;
          work.push_back(w);
          ++counts.seam_vertices_kept;
        }
      }
    }
  }
  return sel;
}

// Stitched ids in tile order, then by id within the tile; the tiles' edges between kept
// vertices and the replacements.
Stitching assemble(const std::vector<SkeletonGraph>& graphs, const Selection& sel) {
  Stitching s;
  s.members.resize(graphs.size());
  std::vector<std::vector<std::uint32_t>> id_in(graphs.size());
  for (std::size_t t = 0; t < graphs.size(); ++t) {
    id_in[t].assign(graphs[t].vertices.size(), kDropped);
    for (std::uint32_t v = 0; v < graphs[t].vertices.size(); ++v) {
      if (!sel.kept[t][v]) continue;
      const Vertex& vertex = graphs[t].vertices[v];
      id_in[t][v] = s.graph.addVertex(vertex.kind, vertex.position, vertex.clearance);
      s.members[t].push_back(id_in[t][v]);
      s.tile_of.push_back(t);
    }
    for (const Edge& e : graphs[t].edges) {
      if (sel.kept[t][e.source] && sel.kept[t][e.target])
        s.connect(id_in[t][e.source], id_in[t][e.target]);
    }
  }
  for (const Replacement& r : sel.replacements)
    s.connect(id_in[r.tile][r.from], id_in[r.to_tile][r.to]);
  return s;
}

// Pairs (a in tile t, b in a later neighbouring tile) within reach of each other and of the
// other's box, shortest first.
std::vector<SeamPair> seamPairs(const TileGrid& grid, const Stitching& s, std::size_t t,
                                double reach) {
  std::vector<SeamPair> pairs;
  const auto nearBox = [&](std::size_t tile, std::size_t other) {
    std::vector<std::uint32_t> near;
    const Aabb box = grid.box(other);
    for (std::uint32_t v : s.members[tile])
      if (distanceXY(s.position(v), box) <= reach) near.push_back(v);
    return near;
  };
  for (std::size_t u = t + 1; u < grid.size(); ++u) {
    if (!grid.neighbours(t, u)) continue;
    const std::vector<std::uint32_t> near_t = nearBox(t, u);
    const std::vector<std::uint32_t> near_u = nearBox(u, t);
    for (std::uint32_t a : near_t) {
      for (std::uint32_t b : near_u) {
        const double length = (s.position(a) - s.position(b)).norm();
        if (length <= reach) pairs.push_back({length, std::min(a, b), std::max(a, b)});
      }
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const SeamPair& x, const SeamPair& y) {
    return std::tie(x.length, x.a, x.b) < std::tie(y.length, y.a, y.b);
  });
  return pairs;
}

// Tile by tile, the pairs across its seams with later tiles nearest first: a pair is joined
// when it connects two pieces of the graph (no seam cuts a connection the tiles' pieces could
// have) or when neither end crosses a seam yet (so each seam vertex gets its nearest
// counterpart, and paths need no detour to cross). Tile by tile rather than all seams at
// once, so that the checks go through the map in tile order.
template <typename TileDone>
void joinSeams(const TileGrid& grid, const DistanceMap& map, const StitchSettings& settings,
               Stitching& s, StitchCounts& counts, TileDone&& tile_done) {
  const std::size_t n = s.graph.vertices.size();
  UnionFind pieces(n);
  std::vector<bool> crosses(n, false);
  for (const auto& [a, b] : s.edges) {
    pieces.unite(a, b);
    if (s.tile_of[a] != s.tile_of[b]) crosses[a] = crosses[b] = true;
  }
  for (std::size_t t = 0; t < grid.size(); ++t) {
    for (const SeamPair& pair : seamPairs(grid, s, t, settings.seam_reach)) {
      const bool joins_pieces = pieces.find(pair.a) != pieces.find(pair.b);
      if (!joins_pieces && (crosses[pair.a] || crosses[pair.b])) continue;
      ++counts.seam_checks;
      if (!segmentClear(map, s.position(pair.a), s.position(pair.b), settings.margin)) continue;
      s.connect(pair.a, pair.b);
      pieces.unite(pair.a, pair.b);
      crosses[pair.a] = crosses[pair.b] = true;
      ++counts.seam_edges;
    }
    tile_done(t);
  }
}

// The final pass of a single build, tile by tile as the seams are joined: each tile's vertices
// measured and the edges from them to later tiles' checked as soon as the joins have added the
// last of those edges (a join adds an edge from tile t only while tile t's seams are joined),
// so that the map is gone through once, in tile order.
class FinalCheck {
 public:
  FinalCheck(const Stitching& s, const DistanceMap& map, double margin)
      : s_(s),
        map_(map),
        margin_(margin),
        measured_(s.graph.vertices.size(), 0),
        valid_(s.graph.vertices.size(), true),
        clearance_(s.graph.vertices.size(), 0),
        by_tile_(s.members.size()) {
    for (std::size_t i = 0; i < s.edges.size(); ++i)
      by_tile_[s.tile_of[s.edges[i].first]].push_back(i);
    seen_ = s.edges.size();
  }

  // Tile t's vertices and its edges (those whose lower end it holds: ids follow the tiles).
  void tile(std::size_t t) {
    for (std::uint32_t v : s_.members[t]) measure(v);
    for (std::size_t i : by_tile_[t]) check(i);
    for (; seen_ < s_.edges.size(); ++seen_) check(seen_);
  }

  // The stitched graph: vertices below the margin, edges not clear and then vertices without
  // edges dropped, ids renumbered in order; edges sorted.
  SkeletonGraph finish(FinalCheckCounts& counts) {
    counts.invalid_vertices = std::size_t(std::count(valid_.begin(), valid_.end(), false));
    std::vector<std::size_t> order(s_.edges.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t x, std::size_t y) { return s_.edges[x] < s_.edges[y]; });
    order.erase(
        std::unique(order.begin(), order.end(),
                    [&](std::size_t x, std::size_t y) { return s_.edges[x] == s_.edges[y]; }),
        order.end());
    std::vector<std::pair<std::uint32_t, std::uint32_t>> kept;
    std::vector<std::uint32_t> degree(s_.graph.vertices.size(), 0);
    for (std::size_t i : order) {
      if (!clear_.at(i)) {
        ++counts.invalid_edges;
        continue;
      }
      kept.push_back(s_.edges[i]);
      ++degree[kept.back().first];
      ++degree[kept.back().second];
    }
    // As in a single build, a vertex without edges helps no query; an invalid one goes anyway.
    SkeletonGraph out;
    std::vector<std::uint32_t> new_id(s_.graph.vertices.size(), kDropped);
    const bool keep_lone = s_.graph.vertices.size() == 1 && valid_[0];
    for (std::size_t v = 0; v < s_.graph.vertices.size(); ++v) {
      if (valid_[v] && (degree[v] > 0 || keep_lone)) {
        const Vertex& vertex = s_.graph.vertices[v];
        new_id[v] = out.addVertex(vertex.kind, vertex.position, clearance_[v]);
      } else if (valid_[v]) {
        ++counts.isolated_vertices;
      }
    }
    for (const auto& [a, b] : kept) out.addEdge(new_id[a], new_id[b]);
    return out;
  }

 private:
  void measure(std::uint32_t v) {
    if (measured_[v]) return;
    measured_[v] = 1;
    clearance_[v] = map_.distance(s_.position(v));
    valid_[v] = clearance_[v] >= margin_;
  }

  void check(std::size_t i) {
    const auto [a, b] = s_.edges[i];
    measure(a);
    measure(b);
    if (clear_.size() <= i) clear_.resize(i + 1, 0);
    clear_[i] =
        valid_[a] && valid_[b] && segmentClear(map_, s_.position(a), s_.position(b), margin_, 0.0);
  }

  const Stitching& s_;
  const DistanceMap& map_;
  double margin_;
  std::vector<char> measured_;
  std::vector<bool> valid_;
  std::vector<double> clearance_;
  std::vector<char> clear_;
  std::vector<std::vector<std::size_t>> by_tile_;  ///< per tile, its edges before the joins
  std::size_t seen_ = 0;                           ///< edges checked up to here, joins' included
};

}  // namespace

SkeletonGraph stitchTiles(const TileGrid& grid, const std::vector<SkeletonGraph>& graphs,
                          const DistanceMap& map, const StitchSettings& settings,
                          StitchCounts& counts, FinalCheckCounts& final_counts) {
  Stitching s = assemble(graphs, selectVertices(grid, graphs, map, settings, counts));
  FinalCheck check(s, map, settings.margin);
  joinSeams(grid, map, settings, s, counts, [&](std::size_t t) { check.tile(t); });
  return check.finish(final_counts);
}

}  // namespace skelgraph::detail
