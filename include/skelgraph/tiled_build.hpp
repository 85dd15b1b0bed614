#pragma once
// Large maps built in tiles: the bounds cut into a grid of tiles in x and y (full height),
// each tile's skeleton built on its own (only the points near the tile indexed, so the grids
// of one tile are all a build holds at a time), and the pieces stitched into one graph whose
// vertices and edges all keep the margin against the whole map.

#include "skelgraph/distance_map.hpp"
#include "skelgraph/map_backend.hpp"
#include "skelgraph/skeleton.hpp"

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace skelgraph {

struct TileOptions {
  /// m, side of the tiles in x and y (the bounds are cut into equal tiles no larger than
  /// this); 0 = one build over the whole bounds.
  double tile_size = 0;
  /// m, how far each tile's build reaches into its neighbours (its bounds are the tile
  /// grown by this); unset: max_ray_length, so that a node at a seam sees as far as it would
  /// in one build. Its points reach max_ray_length farther, so rays meet what lies beyond.
  std::optional<double> tile_overlap;
  /// Tiles built at once (each with BuildOptions::threads of its own). The graph is the same
  /// for every count.
  int workers = 1;
  /// Start the tiles last to first; the graph is the same either way (a check on the
  /// stitching's independence of the order in which tiles finish).
  bool reverse_order = false;
};

/// The overlap the options give for these params (tile_overlap, else max_ray_length).
double tileOverlap(const TileOptions& tiles, const SkeletonParams& params);

/// The tiles' own boxes over `bounds`, row-major (x fastest): ceil(extent / tile_size) equal
/// tiles per axis in x and y, each the full height. They cover the bounds without overlap.
std::vector<Aabb> tileBoxes(const Aabb& bounds, double tile_size);

struct TiledBuildOptions {
  TileOptions tiles;
  BackendKind backend = BackendKind::Auto;  ///< each tile's distance backend
  std::string map_name;                     ///< meta.map
  /// Each tile's build: threads, memory limit (per tile build). Progress, traces and
  /// polyhedra are not passed on (tiles run side by side). map_extent: the map's box, unset
  /// = the cloud's.
  BuildOptions build;
};

/// Builds `bounds` tile by tile on `cloud` (each tile by buildFromMap on a backend over the
/// points within its bounds grown by max_ray_length, start chosen automatically; a tile
/// without a free start contributes nothing; points of the tile's own box that no vertex
/// sees, where its free space falls apart into pieces joined only outside it, start further
/// builds, a few at most) and stitches them:
/// - a tile keeps the vertices in its own box (each point of the bounds in exactly one box:
///   the overlaps' duplicates go) and the edges between them;
/// - an edge from a kept vertex to one dropped into a neighbour's box is replaced by a
///   straight edge to the nearest vertex the neighbour owns around the dropped end (of the
///   few nearest, the first that the kept end sees); where none is seen, the dropped end is
///   kept as well, and its edges onward are treated alike;
/// - across each seam, pairs of vertices within the overlap of it, nearest first, are joined
///   where that joins two pieces of the graph, and each seam vertex to its nearest
///   counterpart, so that the seams cut no connection;
/// - every vertex and edge is checked at search_margin against `whole_map` (the whole map,
///   with the bounds' ceiling and artificial floor, as a single build's final pass); what
///   fails is dropped, then vertices left without edges.
/// Ids: vertices by tile (row-major), then by their id in the tile; edges sorted. The graph
/// is byte-identical for every worker count and tile order. meta.stats gets tile_size_m,
/// tile_overlap_m, tiles, tiles_empty, the seam and piece counts; meta.timings_s "tiles", "stitch"
/// and "total". `params` are used as given (decide the artificial floor for the whole map
/// first: addFloorWhereNoGround). Throws std::invalid_argument for invalid params, bounds,
/// tile_size <= 0, a negative overlap, threads outside 1..kMaxBuildThreads or workers < 1;
/// MemoryLimitError from a tile.
BuildResult buildTiled(const PointCloud& cloud, const DistanceMap& whole_map, const Aabb& bounds,
                       const SkeletonParams& params, const TiledBuildOptions& options);

/// What buildTiled refuses in the options before any tile builds: throws
/// std::invalid_argument for a negative or non-finite overlap, threads outside
/// 1..kMaxBuildThreads or workers < 1.
void checkTiledBuildOptions(const TiledBuildOptions& options, const SkeletonParams& params);

/// The region whose points tile `tile`'s build takes (x and y; the full height of the map):
/// the tile's box grown by the overlap (within `bounds`), then by max_ray_length. Its points
/// are also all that the seams and the final check of the tile need.
Aabb tilePointsRegion(const Aabb& bounds, std::size_t tile, const SkeletonParams& params,
                      const TileOptions& tiles);

/// The points of `cloud` in tilePointsRegion, in the cloud's order.
PointCloud tilePoints(const PointCloud& cloud, const Aabb& bounds, std::size_t tile,
                      const SkeletonParams& params, const TileOptions& tiles);

/// The points of tile `tile` (tilePoints), wherever they come from: a cloud in memory, a file
/// per tile.
using TilePointsSource = std::function<PointCloud(std::size_t tile)>;

/// buildTiled with the seams and the final check answered from the tiles' own points (each
/// tile's exact index, made again when needed: at most a few at a time) instead of an index
/// of the whole map. The same checks, so the same graph wherever a check's answer lies within
/// a tile's region (every one, unless a vertex is farther than a tile's reach from every
/// obstacle and from the bounds' planes; then its clearance is cut to that reach).
BuildResult buildTiled(const PointCloud& cloud, const Aabb& bounds, const SkeletonParams& params,
                       const TiledBuildOptions& options);

/// The same build with each tile's points from `points` (called from the workers at once, so
/// it must be safe to call from several threads; a tile's points are asked for again by the
/// stitch): no point of the map need be in memory but those of the tiles at work.
/// options.build.map_extent (the whole map's box) must be given. Throws as buildTiled does,
/// and std::invalid_argument without the map's extent.
BuildResult buildTiledFrom(const TilePointsSource& points, const Aabb& bounds,
                           const SkeletonParams& params, const TiledBuildOptions& options);

/// The two halves of buildTiled, for tiles built elsewhere (other processes, other machines):
/// the graph of tile `tile` (row-major, as tileBoxes numbers them) built as buildTiled builds
/// it, on the whole `cloud` (only the points near the tile are indexed; give
/// options.build.map_extent when `cloud` holds fewer points than the map). meta.backend names
/// the tile's backend, "" when the tile built nothing. Throws std::invalid_argument for a
/// tile beyond the grid, and as buildTiled does.
SkeletonGraph buildTileGraph(const PointCloud& cloud, const Aabb& bounds, std::size_t tile,
                             const SkeletonParams& params, const TiledBuildOptions& options);

/// buildTileGraph on the tile's points alone (`points`: tilePoints of the map, e.g. read
/// from a tile file): the same graph. options.build.map_extent (the whole map's box) must be
/// given. Throws std::invalid_argument without it, and as buildTileGraph does.
SkeletonGraph buildTileGraphOn(const PointCloud& points, const Aabb& bounds, std::size_t tile,
                               const SkeletonParams& params, const TiledBuildOptions& options);

/// The tiles' graphs (buildTileGraph of every tile, in tile order, read back from the graph
/// file format if need be) stitched as buildTiled stitches them: the same graph as
/// buildTiled's with the same arguments, apart from meta.timings_s ("stitch", "total").
/// Throws std::invalid_argument when there are not as many graphs as tiles.
BuildResult stitchTileGraphs(const std::vector<SkeletonGraph>& tiles, const DistanceMap& whole_map,
                             const Aabb& bounds, const SkeletonParams& params,
                             const TiledBuildOptions& options);

/// stitchTileGraphs with the seams and the final check on the tiles' points, as the
/// buildTiled without a whole map does: its graph.
BuildResult stitchTileGraphs(const std::vector<SkeletonGraph>& tiles,
                             const TilePointsSource& points, const Aabb& bounds,
                             const SkeletonParams& params, const TiledBuildOptions& options);

}  // namespace skelgraph
