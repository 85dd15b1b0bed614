// The build from a prepared map (bounds, backend, ground check, skeleton, timings), and the
// one-call forms for a file and for points.

#include "skelgraph/map_pipeline.hpp"

#include "skelgraph/pipeline.hpp"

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

// "load" and "index" go before the build's own timings, and into its "total" (index first:
// the same sum, to the last bit, as buildFromCloud's total plus a load).
void addSetupTimings(GraphMeta& meta, double load_s, double index_s) {
  auto& timings = meta.timings_s;
  timings.insert(timings.begin(), {{"load", load_s}, {"index", index_s}});
  for (auto& [name, value] : timings)
    if (name == "total") value = value + index_s + load_s;
}

// The tiled build: the tiles index their own points; the whole map gets the exact index that
// the seams and the final check need (no grid over the whole bounds).
BuildResult buildTiledOn(const PreparedMap& map, const Aabb& bounds, const SkeletonParams& params,
                         const MapBuildOptions& options, DistanceBackend& whole) {
  if (options.start) {
    throw std::invalid_argument("a tiled build chooses each tile's start itself: give no start");
  }
  whole = makeDistanceBackend(map.cloud, bounds, params, BackendKind::KdTree,
                              options.setup.memory_limit_bytes);
  whole.reason = "the whole map, for the seams and the final check (tiles: their own)";
  TiledBuildOptions tiled;
  tiled.tiles = options.tiles;
  tiled.backend = options.backend;
  tiled.map_name = options.map_name.empty() ? map.name : options.map_name;
  tiled.build.threads = options.build.threads;
  tiled.build.memory_limit_bytes = options.setup.memory_limit_bytes;
  tiled.build.map_extent = boundingBox(map.cloud);
  return buildTiled(map.cloud, *whole.map, bounds, params, tiled);
}

}  // namespace

MapBuildResult buildFromPrepared(PreparedMap map, const SkeletonParams& given_params,
                                 const MapBuildOptions& options) {
  given_params.validate();
  // Errors about this map's points say which map; nameless points (an array) have no prefix.
  const std::string prefix = map.name.empty() ? "" : map.name + ": ";
  SkeletonParams params = given_params;
  const std::optional<std::string> floor_note =
      addFloorWhereNoGround(params, map.cloud, &map.layers);
  const Aabb bounds = options.bounds.value_or(map.suggested_bounds);
  if (!options.bounds && !bounds.isValid()) {
    throw std::invalid_argument(prefix + "the points span no volume (bounds " + corners(bounds) +
                                "); give bounds with some extent on every axis");
  }
  if (options.tiles.tile_size > 0) {
    MapBuildResult out;
    try {
      static_cast<BuildResult&>(out) = buildTiledOn(map, bounds, params, options, out.backend);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(prefix + e.what());
    }
    addSetupTimings(out.graph.meta, map.load_s, out.backend.index_s);
    if (floor_note) out.notes.push_back(*floor_note);
    out.map = std::move(map);
    return out;
  }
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
    throw std::invalid_argument(prefix + e.what());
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
