// The build from a prepared map (bounds, backend, ground check, skeleton, timings), and the
// one-call forms for a file and for points.

#include "skelgraph/map_pipeline.hpp"

#include "io/tiles_backend.hpp"
#include "skelgraph/pipeline.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace skelgraph {

namespace {

std::string corners(const Aabb& box) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(2) << box.min.x() << "," << box.min.y() << "," << box.min.z()
    << " to " << box.max.x() << "," << box.max.y() << "," << box.max.z();
  return s.str();
}

// A build that found no start on a map sampled more coarsely than the margin closes: free
// cells then lie in the gaps between a wall's points (a point amid four on a square of side
// s is s / sqrt 2 from them), so free space leaks through the walls and the inside test
// sees out. The line says so, and what margin closes the gaps.
std::string startHint(const std::string& error, const PointCloud& cloud, double margin) {
  if (error.find("no free start point") == std::string::npos) return "";
  const double spacing = estimateResolution(cloud);
  const double closing = spacing / std::sqrt(2.0);
  if (!(margin < closing)) return "";
  std::ostringstream s;
  s << std::setprecision(2) << " (the map's points are about " << spacing
    << " m apart, too far for search_margin " << margin
    << " m: free space leaks between them, through the walls; a search_margin of at least "
    << std::ceil(closing * 100) / 100 << " m closes the gaps)";
  return s.str();
}

// "load" and "index" go before the build's own timings, and into its "total" (index first:
// the same sum, to the last bit, as buildFromCloud's total plus a load).
void addSetupTimings(GraphMeta& meta, double load_s, double index_s) {
  auto& timings = meta.timings_s;
  timings.insert(timings.begin(), {{"load", load_s}, {"index", index_s}});
  for (auto& [name, value] : timings)
    if (name == "total") value = value + index_s + load_s;
}

// "load" before a tiled build's own timings, and into its "total".
void addLoadTiming(GraphMeta& meta, double load_s) {
  auto& timings = meta.timings_s;
  timings.insert(timings.begin(), {"load", load_s});
  for (auto& [name, value] : timings)
    if (name == "total") value = value + load_s;
}

// The ground check and the bounds, as every build of a prepared map starts.
Aabb boundsFor(const PreparedMap& map, const MapBuildOptions& options, const std::string& prefix) {
  const Aabb bounds = options.bounds.value_or(map.suggested_bounds);
  if (!options.bounds && !bounds.isValid()) {
    throw std::invalid_argument(prefix + "the points span no volume (bounds " + corners(bounds) +
                                "); give bounds with some extent on every axis");
  }
  return bounds;
}

std::string prefixOf(const PreparedMap& map) {
  return map.name.empty() ? "" : map.name + ": ";
}

}  // namespace

TiledBuildJob prepareTiledBuild(PreparedMap map, const SkeletonParams& params,
                                const MapBuildOptions& options) {
  params.validate();
  const std::string prefix = prefixOf(map);
  if (!(options.tiles.tile_size > 0)) {
    throw std::invalid_argument("a tiled build needs a tile size above 0");
  }
  TiledBuildJob job;
  job.params = params;
  if (const std::optional<std::string> note =
          addFloorWhereNoGround(job.params, map.cloud, &map.layers)) {
    job.notes.push_back(*note);
  }
  job.bounds = boundsFor(map, options, prefix);
  if (options.start) {
    throw std::invalid_argument(prefix +
                                "a tiled build chooses each tile's start itself: give no start");
  }
  job.tiled.tiles = options.tiles;
  job.tiled.backend = options.backend;
  job.tiled.map_name = options.map_name.empty() ? map.name : options.map_name;
  job.tiled.build.threads = options.build.threads;
  job.tiled.build.memory_limit_bytes = options.setup.memory_limit_bytes;
  job.tiled.build.map_extent = boundingBox(map.cloud);
  job.tiled.build.seen_free = options.build.seen_free;  // refused below: tiles cannot keep to it
  // What the tiles' builds would refuse, refused before any of them runs.
  try {
    checkTiledBuildOptions(job.tiled, job.params);
    job.tiles = tileBoxes(job.bounds, options.tiles.tile_size).size();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(prefix + e.what());
  }
  job.map = std::move(map);
  return job;
}

MapBuildResult finishTiledBuild(const TiledBuildJob& job, const std::vector<SkeletonGraph>& tiles) {
  if (tiles.size() != job.tiles) {
    throw std::invalid_argument(prefixOf(job.map) + std::to_string(tiles.size()) +
                                " tile graphs for a grid of " + std::to_string(job.tiles) +
                                " tiles");
  }
  MapBuildResult out;
  out.backend = io_detail::tilesBackend(job.map.cloud.size());
  try {
    static_cast<BuildResult&>(out) = stitchTileGraphs(
        tiles,
        [&](std::size_t t) {
          return tilePoints(job.map.cloud, job.bounds, t, job.params, job.tiled.tiles);
        },
        job.bounds, job.params, job.tiled);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(prefixOf(job.map) + e.what());
  }
  addLoadTiming(out.graph.meta, job.map.load_s);
  out.notes = job.notes;
  out.map = job.map;
  return out;
}

MapBuildResult buildFromPrepared(PreparedMap map, const SkeletonParams& given_params,
                                 const MapBuildOptions& options) {
  given_params.validate();
  // Errors about this map's points say which map; nameless points (an array) have no prefix.
  const std::string prefix = prefixOf(map);
  if (options.tiles.tile_size > 0) {
    TiledBuildJob job = prepareTiledBuild(std::move(map), given_params, options);
    MapBuildResult out;
    out.backend = io_detail::tilesBackend(job.map.cloud.size());
    try {
      static_cast<BuildResult&>(out) = buildTiled(job.map.cloud, job.bounds, job.params, job.tiled);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(prefix + e.what());
    }
    addLoadTiming(out.graph.meta, job.map.load_s);
    out.notes = std::move(job.notes);
    out.map = std::move(job.map);
    return out;
  }
  SkeletonParams params = given_params;
  const std::optional<std::string> floor_note =
      addFloorWhereNoGround(params, map.cloud, &map.layers);
  const Aabb bounds = boundsFor(map, options, prefix);
  DistanceBackend backend = makeDistanceBackend(map.cloud, bounds, params, options.backend,
                                                options.setup.memory_limit_bytes);

  PipelineOptions pipeline;
  pipeline.bounds = bounds;
  pipeline.start = options.start;
  pipeline.map_name = options.map_name.empty() ? map.name : options.map_name;
  pipeline.backend = backend.name;
  pipeline.build = options.build;
  pipeline.build.memory_limit_bytes = options.setup.memory_limit_bytes;
  pipeline.build.map_extent.reset();  // buildFromMap takes the map's box
  MapBuildResult out;
  try {
    static_cast<BuildResult&>(out) =
        buildFromMap(*backend.map, boundingBox(map.cloud), params, pipeline);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(prefix + e.what() +
                                startHint(e.what(), map.cloud, params.search_margin));
  }
  addSetupTimings(out.graph.meta, map.load_s, backend.index_s);
  if (floor_note) out.notes.push_back(*floor_note);
  if (!options.bounds && !map.layers.ceiling && map.layers.canopy) {
    std::ostringstream s;
    s << std::fixed << std::setprecision(2) << "a canopy's underside at z = " << *map.layers.canopy
      << " m: the bounds stop below it, at " << bounds.max.z()
      << " m (give bounds to plan in or above it)";
    out.notes.push_back(s.str());
  }
  out.map = std::move(map);
  out.backend = std::move(backend);
  return out;
}

MapBuildResult buildFromFile(const std::string& path, const SkeletonParams& params,
                             const MapBuildOptions& options) {
  return buildFromPrepared(prepareMap(path, params, options.setup), params, options);
}

MapBuildResult buildFromPoints(PointCloud cloud, const SkeletonParams& params,
                               const MapBuildOptions& options, const std::string& name) {
  return buildFromPrepared(prepareMap(std::move(cloud), params, options.setup, name), params,
                           options);
}

}  // namespace skelgraph
