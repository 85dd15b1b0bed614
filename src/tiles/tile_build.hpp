#pragma once
// One tile's build, and the tiles' graphs stitched into one graph with its meta: the parts of
// a tiled build that the online skeleton (which rebuilds a few tiles per update) shares.

#include "skelgraph/distance_map.hpp"
#include "skelgraph/map_backend.hpp"
#include "skelgraph/skeleton.hpp"
#include "tiles/tile_grid.hpp"

#include <cstddef>
#include <exception>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace skelgraph::detail {

struct TileOutcome {
  SkeletonGraph graph;
  std::string backend;  ///< empty: nothing built (no points near, or no free start)
  std::exception_ptr error;
};

/// The build settings every tile shares.
struct TileBuildSettings {
  Aabb bounds;  ///< of the whole tiled build
  /// The whole map's box, whose bottom the bounds may crop (the inside test's bottom face
  /// then blocks, as in a single build). Unset (a map still being explored): the tiles'
  /// bounds. A tile's sides are open either way (tile_build.cpp).
  std::optional<Aabb> map_extent;
  double overlap = 0;
  BackendKind backend = BackendKind::Auto;
  int threads = 1;
  std::size_t memory_limit_bytes = kDefaultMemoryLimitBytes;
};

/// The bounds of the build of the tile whose own box is `own`.
Aabb tileBuildBounds(const Aabb& own, const TileBuildSettings& settings);

/// One tile's build on `near` (the points pointsNear gives for its build bounds and
/// max_ray_length), and the builds of its unreached pieces. A tile without points near it, or
/// without a free start point, builds nothing. Errors other than a missing start propagate.
TileOutcome buildTile(const PointCloud& near, const Aabb& own, const SkeletonParams& params,
                      const TileBuildSettings& settings);

/// Throws std::invalid_argument for a negative or non-finite overlap.
void checkOverlap(double overlap);

/// Throws std::invalid_argument for threads outside 1..kMaxBuildThreads or workers < 1: a
/// tile's build handed them would refuse as one without a start does, silently.
void checkThreads(int threads, int workers);

/// Builds `tiles` (grid indices) on `workers` threads, each taking the next tile of the
/// list: outcome k is tiles[k]'s, its build on the points `points_near(tile, build bounds)`
/// gives (what pointsNear gives for those bounds and max_ray_length). A build's exception is kept
/// in its outcome's `error`; the threads are joined whatever happens.
std::vector<TileOutcome> buildTilesOn(
    const TileGrid& grid, const std::vector<std::size_t>& tiles, int workers,
    const SkeletonParams& params, const TileBuildSettings& settings,
    const std::function<PointCloud(std::size_t tile, const Aabb& build_bounds)>& points_near);

/// The tiles' graphs stitched (tiled_build.hpp says how), checked against `whole_map` and
/// given their meta: map name, backends, bounds, params, start, stats (no timings).
BuildResult stitchOutcomes(const TileGrid& grid, const std::vector<TileOutcome>& outcomes,
                           const DistanceMap& whole_map, const SkeletonParams& params,
                           const TileBuildSettings& settings, double tile_size,
                           const std::string& map_name);

}  // namespace skelgraph::detail
