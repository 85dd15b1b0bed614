#pragma once
// Stitching the tiles' graphs into one (the rule is tiled_build.hpp's, buildTiled).

#include "skelgraph/distance_map.hpp"
#include "skelgraph/graph.hpp"
#include "tiles/tile_grid.hpp"

#include <cstddef>
#include <vector>

namespace skelgraph::detail {

struct StitchCounts {
  std::size_t replaced_edges = 0;      ///< edges into a neighbour's box re-attached there
  std::size_t seam_vertices_kept = 0;  ///< vertices in a neighbour's box kept for an edge
  std::size_t seam_edges = 0;          ///< pairs across a seam joined
  std::size_t seam_checks = 0;         ///< segments checked for the joins
};

struct StitchSettings {
  /// m, how far from a seam (and how long) a join may reach.
  double seam_reach = 0;
  double margin = 0;  ///< required clearance of the new edges
};

/// What the final pass dropped: vertices below the margin, edges not clear at it, and vertices
/// left without edges.
struct FinalCheckCounts {
  std::size_t invalid_vertices = 0;
  std::size_t invalid_edges = 0;
  std::size_t isolated_vertices = 0;
};

/// One graph from the tiles' graphs (graphs[t] built for grid.box(t) grown by the overlap;
/// empty for a tile that built nothing): the vertices each tile owns and those it keeps at a
/// seam, in tile order then by id, the edges between them, the replaced edges and the seam
/// joins, every new edge clear at the margin in `map`; then the final pass of a single build:
/// clearances measured in `map`, vertices below the margin and edges not clear at it dropped,
/// then vertices without edges (ids renumbered in order, edges sorted). The map is gone
/// through in tile order: once for the replaced edges, once for the joins and the final pass.
SkeletonGraph stitchTiles(const TileGrid& grid, const std::vector<SkeletonGraph>& graphs,
                          const DistanceMap& map, const StitchSettings& settings,
                          StitchCounts& counts, FinalCheckCounts& final_counts);

}  // namespace skelgraph::detail
