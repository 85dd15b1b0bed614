#include "tiles/tile_build.hpp"

#include "skeleton/obstacle_field.hpp"
#include "skelgraph/pipeline.hpp"
#include "tiles/tile_pieces.hpp"
#include "tiles/tile_stitch.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>

namespace skelgraph::detail {

namespace {

// Builds of a tile beyond the first, for the pieces of its box the first does not reach
// (tile_pieces.hpp), and the starts tried for them (a point may lie outside the space the
// map encloses, or have no floor): bounds on the work a tile of scattered pockets costs.
constexpr std::size_t kMaxPieceBuilds = 8;
constexpr std::size_t kMaxPieceStarts = 16;

// The tiles' counters summed by name, in the order they first appear.
void addSummedStats(std::vector<std::pair<std::string, double>>& stats,
                    const std::vector<TileOutcome>& outcomes) {
  for (const TileOutcome& outcome : outcomes) addStats(stats, outcome.graph.meta.stats);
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

void checkOverlap(double overlap) {
  if (!(overlap >= 0) || !std::isfinite(overlap)) {
    throw std::invalid_argument("tile_overlap must be a finite number of metres, at least 0");
  }
}

void checkThreads(int threads, int workers) {
  if (threads < 1 || threads > kMaxBuildThreads) {
    throw std::invalid_argument("threads must be 1 to " + std::to_string(kMaxBuildThreads));
  }
  if (workers < 1) throw std::invalid_argument("workers must be 1 or more");
}

std::vector<TileOutcome> buildTilesOn(
    const TileGrid& grid, const std::vector<std::size_t>& tiles, int workers,
    const SkeletonParams& params, const TileBuildSettings& settings,
    const std::function<PointCloud(std::size_t tile, const Aabb& build_bounds)>& points_near) {
  std::vector<TileOutcome> outcomes(tiles.size());
  std::atomic<std::size_t> next{0};
  const auto work = [&] {
    for (std::size_t k = next++; k < tiles.size(); k = next++) {
      try {
        const Aabb own = grid.box(tiles[k]);
        outcomes[k] =
            buildTile(points_near(tiles[k], tileBuildBounds(own, settings)), own, params, settings);
      } catch (...) {
        outcomes[k].error = std::current_exception();
      }
    }
  };
  const std::size_t count = std::min(tiles.size(), std::size_t(std::max(1, workers)));
  std::vector<std::thread> threads;
  try {
    for (std::size_t w = 1; w < count; ++w) threads.emplace_back(work);
    work();
  } catch (...) {  // a thread that could not start: the others finish the list
    for (std::thread& thread : threads) thread.join();
    throw;
  }
  for (std::thread& thread : threads) thread.join();
  return outcomes;
}

Aabb tileBuildBounds(const Aabb& own, const TileBuildSettings& settings) {
  return growXY(own, settings.overlap, settings.bounds);
}

TileOutcome buildTile(const PointCloud& near, const Aabb& own, const SkeletonParams& params,
                      const TileBuildSettings& settings) {
  TileOutcome out;
  if (near.empty()) return out;
  const Aabb tile_bounds = tileBuildBounds(own, settings);
  // A tile's sides are open for the inside test, as a single build's beyond the map are: a
  // side that blocked would, around an open scan (a tunnel through an empty box), close in
  // the space outside the scan near every seam, which the tile would fill. What lies beyond
  // a side within the overlap still counts; the tile does not look past the sides of the
  // bounds that crop the map, as a single build does (its points end a ray past them). In
  // z the map's own extent: the bottom blocks where the bounds crop the map in z, and bounds
  // above the map end the test at its top, as in a single build.
  Aabb map_extent = tile_bounds;
  if (settings.map_extent) {
    map_extent.min.z() = settings.map_extent->min.z();
    map_extent.max.z() = settings.map_extent->max.z();
  }
  const DistanceBackend backend =
      makeDistanceBackend(near, tile_bounds, params, settings.backend, settings.memory_limit_bytes);
  PipelineOptions pipeline;
  pipeline.bounds = tile_bounds;
  pipeline.build.threads = settings.threads;
  pipeline.build.memory_limit_bytes = settings.memory_limit_bytes;
  pipeline.build.map_extent = map_extent;
  try {
    out.graph = buildFromMap(*backend.map, map_extent, params, pipeline).graph;
  } catch (const std::invalid_argument&) {
    // Params and bounds were checked before: what is left is a tile without a start.
    return out;
  }
  out.backend = backend.name;
  const ObstacleField field(*backend.map, tile_bounds, params);
  std::size_t pieces = 0, starts = 0;
  std::vector<Vec3> refused;
  UnseenPoints lattice(field, own, params);
  while (pieces < kMaxPieceBuilds && starts < kMaxPieceStarts) {
    std::vector<Vec3> unseen = lattice.update(out.graph);
    std::erase_if(unseen, [&](const Vec3& p) {
      return std::find(refused.begin(), refused.end(), p) != refused.end();
    });
    if (unseen.empty()) break;
    pipeline.start = unseen.front();
    ++starts;
    try {
      appendPiece(out.graph, buildFromMap(*backend.map, map_extent, params, pipeline).graph);
      ++pieces;
    } catch (const std::invalid_argument&) {
      refused.push_back(unseen.front());
    }
  }
  addStats(out.graph.meta.stats, {{"tile_piece_builds", double(pieces)},
                                  {"tile_piece_starts_refused", double(refused.size())}});
  return out;
}

BuildResult stitchOutcomes(const TileGrid& grid, const std::vector<TileOutcome>& outcomes,
                           const DistanceMap& whole_map, const SkeletonParams& params,
                           const TileBuildSettings& settings, double tile_size,
                           const std::string& map_name) {
  // The whole map as the single build's final pass sees it: with the bounds' ceiling and
  // the artificial floor.
  const ObstacleField field(whole_map, settings.bounds, params);
  std::vector<SkeletonGraph> graphs;
  graphs.reserve(outcomes.size());
  for (const TileOutcome& outcome : outcomes) graphs.push_back(outcome.graph);
  StitchSettings stitch_settings;
  stitch_settings.seam_reach = std::max(settings.overlap, params.max_ray_length);
  stitch_settings.margin = params.search_margin;
  StitchCounts stitch;
  BuildResult result;
  FinalCheckCounts final_check;
  result.graph = stitchTiles(grid, graphs, field, stitch_settings, stitch, final_check);

  GraphMeta& meta = result.graph.meta;
  meta.map = map_name;
  meta.backend = backendNames(outcomes);
  meta.bounds = settings.bounds;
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
  meta.stats = {{"tile_size_m", tile_size},
                {"tile_overlap_m", settings.overlap},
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
  return result;
}

}  // namespace skelgraph::detail
