// buildTiled: the tiles built side by side by a fixed set of workers, each into its own slot,
// then stitched in tile order, so that neither the worker count nor the order in which the
// tiles finish changes a byte of the graph.

#include "skelgraph/tiled_build.hpp"

#include "skeleton/obstacle_field.hpp"
#include "skelgraph/pipeline.hpp"
#include "tiles/tile_grid.hpp"
#include "tiles/tile_pieces.hpp"
#include "tiles/tile_stitch.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>

namespace skelgraph {

namespace {

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct TileOutcome {
  SkeletonGraph graph;
  std::string backend;  ///< empty: nothing built (no points near, or no free start)
  std::exception_ptr error;
};

// Builds of a tile beyond the first, for the pieces of its box the first does not reach
// (tile_pieces.hpp), and the starts tried for them (a point may lie outside the space the
// map encloses, or have no floor): bounds on the work a tile of scattered pockets costs.
constexpr std::size_t kMaxPieceBuilds = 8;
constexpr std::size_t kMaxPieceStarts = 16;

// One tile's build on the points near it, and the builds of its unreached pieces. A tile
// without points near it, or without a free start point, builds nothing: there is no free
// space in it that a build could reach.
TileOutcome buildTile(const PointCloud& cloud, const Aabb& own, const Aabb& bounds,
                      const Aabb& map_extent, double overlap, const SkeletonParams& params,
                      const TiledBuildOptions& options) {
  TileOutcome out;
  const Aabb tile_bounds = detail::growXY(own, overlap, bounds);
  const PointCloud near = detail::pointsNear(cloud, tile_bounds, params.max_ray_length);
  if (near.empty()) return out;
  const DistanceBackend backend = makeDistanceBackend(near, tile_bounds, params, options.backend,
                                                      options.build.memory_limit_bytes);
  PipelineOptions pipeline;
  pipeline.bounds = tile_bounds;
  pipeline.build.threads = options.build.threads;
  pipeline.build.memory_limit_bytes = options.build.memory_limit_bytes;
  pipeline.build.map_extent = map_extent;
  try {
    out.graph = buildFromMap(*backend.map, map_extent, params, pipeline).graph;
  } catch (const std::invalid_argument&) {
    // Params and bounds were checked before: what is left is a tile without a start.
    return out;
  }
  out.backend = backend.name;
  const detail::ObstacleField field(*backend.map, tile_bounds, params);
  std::size_t pieces = 0, starts = 0;
  std::vector<Vec3> refused;
  while (pieces < kMaxPieceBuilds && starts < kMaxPieceStarts) {
    std::vector<Vec3> unseen = detail::unseenPoints(field, own, out.graph, params);
    std::erase_if(unseen, [&](const Vec3& p) {
      return std::find(refused.begin(), refused.end(), p) != refused.end();
    });
    if (unseen.empty()) break;
    pipeline.start = unseen.front();
    ++starts;
    try {
      detail::appendPiece(out.graph,
                          buildFromMap(*backend.map, map_extent, params, pipeline).graph);
      ++pieces;
    } catch (const std::invalid_argument&) {
      refused.push_back(unseen.front());
    }
  }
  detail::addStats(out.graph.meta.stats, {{"tile_piece_builds", double(pieces)},
                                          {"tile_piece_starts_refused", double(refused.size())}});
  return out;
}

std::vector<TileOutcome> buildTiles(const PointCloud& cloud, const detail::TileGrid& grid,
                                    const Aabb& bounds, const Aabb& map_extent, double overlap,
                                    const SkeletonParams& params,
                                    const TiledBuildOptions& options) {
  std::vector<TileOutcome> outcomes(grid.size());
  std::atomic<std::size_t> next{0};
  const auto work = [&] {
    for (std::size_t k = next++; k < grid.size(); k = next++) {
      const std::size_t t = options.tiles.reverse_order ? grid.size() - 1 - k : k;
      try {
        outcomes[t] = buildTile(cloud, grid.box(t), bounds, map_extent, overlap, params, options);
      } catch (...) {
        outcomes[t].error = std::current_exception();
      }
    }
  };
  const std::size_t workers =
      std::min(grid.size(), std::size_t(std::max(1, options.tiles.workers)));
  std::vector<std::thread> threads;
  for (std::size_t w = 1; w < workers; ++w) threads.emplace_back(work);
  work();
  for (std::thread& thread : threads) thread.join();
  // The first failure in tile order, whichever failed first in time.
  for (const TileOutcome& outcome : outcomes)
    if (outcome.error) std::rethrow_exception(outcome.error);
  return outcomes;
}

// The tiles' counters summed by name, in the order they first appear.
void addSummedStats(std::vector<std::pair<std::string, double>>& stats,
                    const std::vector<TileOutcome>& outcomes) {
  for (const TileOutcome& outcome : outcomes) detail::addStats(stats, outcome.graph.meta.stats);
}

// "kdtree", "grid", or both ("grid+kdtree") when the tiles chose differently.
std::string backendNames(const std::vector<TileOutcome>& outcomes) {
  std::vector<std::string> names;
  for (const TileOutcome& outcome : outcomes)
    if (!outcome.backend.empty()) names.push_back(outcome.backend);
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  std::string joined;
  for (const std::string& name : names) joined += (joined.empty() ? "" : "+") + name;
  return joined;
}

}  // namespace

BuildResult buildTiled(const PointCloud& cloud, const DistanceMap& whole_map, const Aabb& bounds,
                       const SkeletonParams& params, const TiledBuildOptions& options) {
  params.validate();
  const auto t0 = std::chrono::steady_clock::now();
  if (cloud.empty()) throw std::invalid_argument("the map has no points");
  const double overlap = tileOverlap(options.tiles, params);
  if (!(overlap >= 0) || !std::isfinite(overlap)) {
    throw std::invalid_argument("tile_overlap must be a finite number of metres, at least 0");
  }
  const detail::TileGrid grid(bounds, options.tiles.tile_size);
  const Aabb map_extent = options.build.map_extent.value_or(boundingBox(cloud));
  const std::vector<TileOutcome> outcomes =
      buildTiles(cloud, grid, bounds, map_extent, overlap, params, options);
  const double tiles_s = since(t0);

  const auto t1 = std::chrono::steady_clock::now();
  // The whole map as the single build's final pass sees it: with the bounds' ceiling and
  // the artificial floor.
  const detail::ObstacleField field(whole_map, bounds, params);
  std::vector<SkeletonGraph> graphs;
  graphs.reserve(outcomes.size());
  for (const TileOutcome& outcome : outcomes) graphs.push_back(outcome.graph);
  detail::StitchSettings settings;
  settings.seam_reach = std::max(overlap, params.max_ray_length);
  settings.margin = params.search_margin;
  detail::StitchCounts stitch;
  BuildResult result;
  result.graph = detail::stitchTiles(grid, graphs, field, settings, stitch);
  const detail::FinalCheckCounts final_check =
      detail::finishStitched(result.graph, field, params.search_margin);

  GraphMeta& meta = result.graph.meta;
  meta.map = options.map_name;
  meta.backend = backendNames(outcomes);
  meta.bounds = bounds;
  meta.params = paramValuesJson(params);
  std::size_t empty = 0;
  bool start_set = false;
  for (const TileOutcome& outcome : outcomes) {
    if (outcome.backend.empty()) {
      ++empty;
      continue;
    }
    meta.complete = meta.complete && outcome.graph.meta.complete;
    if (!start_set) {
      meta.start = outcome.graph.meta.start;
      meta.version = outcome.graph.meta.version;
      start_set = true;
    }
  }
  meta.stats = {{"tile_size_m", options.tiles.tile_size},
                {"tile_overlap_m", overlap},
                {"tiles", double(grid.size())},
                {"tiles_empty", double(empty)},
                {"tile_edges_replaced", double(stitch.replaced_edges)},
                {"tile_seam_vertices_kept", double(stitch.seam_vertices_kept)},
                {"tile_seam_edges", double(stitch.seam_edges)},
                {"tile_seam_checks", double(stitch.seam_checks)},
                {"tile_final_vertices_invalid", double(final_check.invalid_vertices)},
                {"tile_final_edges_removed", double(final_check.invalid_edges)},
                {"tile_final_isolated_dropped", double(final_check.isolated_vertices)}};
  addSummedStats(meta.stats, outcomes);
  meta.timings_s = {{"tiles", tiles_s}, {"stitch", since(t1)}, {"total", since(t0)}};
  return result;
}

}  // namespace skelgraph
