// buildTiled: the tiles built side by side by a fixed set of workers, each into its own slot,
// then stitched in tile order, so that neither the worker count nor the order in which the
// tiles finish changes a byte of the graph.

#include "skelgraph/tiled_build.hpp"

#include "tiles/tile_build.hpp"
#include "tiles/tile_grid.hpp"
#include "tiles/tile_points_map.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

namespace skelgraph {

namespace {

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Every tile, in the options' order; the outcomes back in tile order, and the first failure
// in tile order thrown, whichever failed first in time.
std::vector<detail::TileOutcome> buildTiles(const TilePointsSource& points,
                                            const detail::TileGrid& grid,
                                            const SkeletonParams& params,
                                            const detail::TileBuildSettings& settings,
                                            const TileOptions& tiles) {
  std::vector<std::size_t> order(grid.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    order[k] = tiles.reverse_order ? grid.size() - 1 - k : k;
  std::vector<detail::TileOutcome> built =
      detail::buildTilesOn(grid, order, tiles.workers, params, settings,
                           [&](std::size_t tile, const Aabb&) { return points(tile); });
  std::vector<detail::TileOutcome> outcomes(grid.size());
  for (std::size_t k = 0; k < order.size(); ++k) outcomes[order[k]] = std::move(built[k]);
  for (const detail::TileOutcome& outcome : outcomes)
    if (outcome.error) std::rethrow_exception(outcome.error);
  return outcomes;
}

// Its threads and workers, and what a tile's build cannot take: a seen space (each tile's
// build would need it cell by cell, and the stitch's checks know nothing of it).
void checkThreads(const TiledBuildOptions& options) {
  detail::checkThreads(options.build.threads, options.tiles.workers);
  if (options.build.seen_free) {
    throw std::invalid_argument(
        "a tiled build does not keep to a seen space (BuildOptions::seen_free): build it in one "
        "piece");
  }
}

double checkedOverlap(const TileOptions& tiles, const SkeletonParams& params) {
  const double overlap = tileOverlap(tiles, params);
  detail::checkOverlap(overlap);
  return overlap;
}

detail::TileBuildSettings settingsFor(const PointCloud& cloud, const Aabb& bounds, double overlap,
                                      const TiledBuildOptions& options) {
  detail::TileBuildSettings settings;
  settings.bounds = bounds;
  settings.map_extent = options.build.map_extent.value_or(boundingBox(cloud));
  settings.overlap = overlap;
  settings.backend = options.backend;
  settings.threads = options.build.threads;
  settings.memory_limit_bytes = options.build.memory_limit_bytes;
  return settings;
}

void checkTile(const detail::TileGrid& grid, std::size_t tile) {
  if (tile >= grid.size()) {
    throw std::invalid_argument("tile " + std::to_string(tile) + ": the grid has " +
                                std::to_string(grid.size()) + " tiles");
  }
}

// Tiles whose indices the stitch holds at once: it goes through the tiles in order, and a
// check near a tile's side may need the next one's.
constexpr std::size_t kStitchTilesHeld = 3;

std::unique_ptr<detail::TilePointsMap> tilesMap(const detail::TileGrid& grid, const Aabb& bounds,
                                                const SkeletonParams& params,
                                                const TileOptions& tiles, TilePointsSource points) {
  std::vector<Aabb> regions;
  regions.reserve(grid.size());
  for (std::size_t t = 0; t < grid.size(); ++t)
    regions.push_back(tilePointsRegion(bounds, t, params, tiles));
  return std::make_unique<detail::TilePointsMap>(grid, std::move(regions), std::move(points),
                                                 kStitchTilesHeld);
}

}  // namespace

Aabb tilePointsRegion(const Aabb& bounds, std::size_t tile, const SkeletonParams& params,
                      const TileOptions& tiles) {
  const detail::TileGrid grid(bounds, tiles.tile_size);
  checkTile(grid, tile);
  detail::TileBuildSettings settings;
  settings.bounds = bounds;
  settings.overlap = tileOverlap(tiles, params);
  Aabb region = detail::tileBuildBounds(grid.box(tile), settings);
  const double ray = params.max_ray_length;
  region.min.x() -= ray;
  region.min.y() -= ray;
  region.max.x() += ray;
  region.max.y() += ray;
  return region;
}

PointCloud tilePoints(const PointCloud& cloud, const Aabb& bounds, std::size_t tile,
                      const SkeletonParams& params, const TileOptions& tiles) {
  return detail::pointsNear(cloud, tilePointsRegion(bounds, tile, params, tiles), 0.0);
}

SkeletonGraph buildTileGraphOn(const PointCloud& points, const Aabb& bounds, std::size_t tile,
                               const SkeletonParams& params, const TiledBuildOptions& options) {
  params.validate();
  if (!options.build.map_extent) {
    throw std::invalid_argument("a tile's build on its own points needs the map's extent");
  }
  checkThreads(options);
  const double overlap = checkedOverlap(options.tiles, params);
  const detail::TileGrid grid(bounds, options.tiles.tile_size);
  checkTile(grid, tile);
  const detail::TileBuildSettings settings = settingsFor(points, bounds, overlap, options);
  detail::TileOutcome outcome = detail::buildTile(points, grid.box(tile), params, settings);
  outcome.graph.meta.backend = outcome.backend;
  return std::move(outcome.graph);
}

SkeletonGraph buildTileGraph(const PointCloud& cloud, const Aabb& bounds, std::size_t tile,
                             const SkeletonParams& params, const TiledBuildOptions& options) {
  params.validate();
  if (cloud.empty()) throw std::invalid_argument("the map has no points");
  TiledBuildOptions with_extent = options;
  with_extent.build.map_extent = options.build.map_extent.value_or(boundingBox(cloud));
  return buildTileGraphOn(tilePoints(cloud, bounds, tile, params, options.tiles), bounds, tile,
                          params, with_extent);
}

void checkTiledBuildOptions(const TiledBuildOptions& options, const SkeletonParams& params) {
  checkThreads(options);
  checkedOverlap(options.tiles, params);
}

BuildResult stitchTileGraphs(const std::vector<SkeletonGraph>& tiles, const DistanceMap& whole_map,
                             const Aabb& bounds, const SkeletonParams& params,
                             const TiledBuildOptions& options) {
  params.validate();
  const auto t0 = std::chrono::steady_clock::now();
  const double overlap = checkedOverlap(options.tiles, params);
  const detail::TileGrid grid(bounds, options.tiles.tile_size);
  if (tiles.size() != grid.size()) {
    throw std::invalid_argument(std::to_string(tiles.size()) + " tile graphs for a grid of " +
                                std::to_string(grid.size()) + " tiles");
  }
  std::vector<detail::TileOutcome> outcomes(tiles.size());
  for (std::size_t t = 0; t < tiles.size(); ++t) {
    outcomes[t].graph = tiles[t];
    outcomes[t].backend = tiles[t].meta.backend;
  }
  // The map extent is not used by the stitch: only the tiles' builds look at it.
  const detail::TileBuildSettings settings = settingsFor(PointCloud{}, bounds, overlap, options);
  BuildResult result = detail::stitchOutcomes(grid, outcomes, whole_map, params, settings,
                                              options.tiles.tile_size, options.map_name);
  const double stitch_s = since(t0);
  result.graph.meta.timings_s = {{"stitch", stitch_s}, {"total", stitch_s}};
  return result;
}

BuildResult stitchTileGraphs(const std::vector<SkeletonGraph>& tiles,
                             const TilePointsSource& points, const Aabb& bounds,
                             const SkeletonParams& params, const TiledBuildOptions& options) {
  params.validate();
  const detail::TileGrid grid(bounds, options.tiles.tile_size);
  checkedOverlap(options.tiles, params);
  const auto map = tilesMap(grid, bounds, params, options.tiles, points);
  return stitchTileGraphs(tiles, *map, bounds, params, options);
}

BuildResult buildTiled(const PointCloud& cloud, const Aabb& bounds, const SkeletonParams& params,
                       const TiledBuildOptions& options) {
  if (cloud.empty()) throw std::invalid_argument("the map has no points");
  TiledBuildOptions with_extent = options;
  with_extent.build.map_extent = options.build.map_extent.value_or(boundingBox(cloud));
  return buildTiledFrom(
      [&](std::size_t t) { return tilePoints(cloud, bounds, t, params, options.tiles); }, bounds,
      params, with_extent);
}

BuildResult buildTiledFrom(const TilePointsSource& points, const Aabb& bounds,
                           const SkeletonParams& params, const TiledBuildOptions& options) {
  params.validate();
  const auto t0 = std::chrono::steady_clock::now();
  if (!options.build.map_extent) {
    throw std::invalid_argument("a tiled build on the tiles' own points needs the map's extent");
  }
  checkThreads(options);
  const double overlap = checkedOverlap(options.tiles, params);
  const detail::TileGrid grid(bounds, options.tiles.tile_size);
  const detail::TileBuildSettings settings = settingsFor(PointCloud{}, bounds, overlap, options);
  const std::vector<detail::TileOutcome> outcomes =
      buildTiles(points, grid, params, settings, options.tiles);
  const double tiles_s = since(t0);

  const auto t1 = std::chrono::steady_clock::now();
  const auto map = tilesMap(grid, bounds, params, options.tiles, points);
  BuildResult result = detail::stitchOutcomes(grid, outcomes, *map, params, settings,
                                              options.tiles.tile_size, options.map_name);
  result.graph.meta.timings_s = {{"tiles", tiles_s}, {"stitch", since(t1)}, {"total", since(t0)}};
  return result;
}

BuildResult buildTiled(const PointCloud& cloud, const DistanceMap& whole_map, const Aabb& bounds,
                       const SkeletonParams& params, const TiledBuildOptions& options) {
  params.validate();
  const auto t0 = std::chrono::steady_clock::now();
  if (cloud.empty()) throw std::invalid_argument("the map has no points");
  checkThreads(options);
  const double overlap = checkedOverlap(options.tiles, params);
  const detail::TileGrid grid(bounds, options.tiles.tile_size);
  const detail::TileBuildSettings settings = settingsFor(cloud, bounds, overlap, options);
  const std::vector<detail::TileOutcome> outcomes =
      buildTiles([&](std::size_t t) { return tilePoints(cloud, bounds, t, params, options.tiles); },
                 grid, params, settings, options.tiles);
  const double tiles_s = since(t0);

  const auto t1 = std::chrono::steady_clock::now();
  BuildResult result = detail::stitchOutcomes(grid, outcomes, whole_map, params, settings,
                                              options.tiles.tile_size, options.map_name);
  result.graph.meta.timings_s = {{"tiles", tiles_s}, {"stitch", since(t1)}, {"total", since(t0)}};
  return result;
}

}  // namespace skelgraph
