#pragma once
// From a map file (any format loadMap reads) or a point cloud to a skeleton graph in one call:
// read the map, set it up (outliers, floor and ceiling, bounds), index it with a distance
// backend, add the floor a map without ground needs, and build, with the time of each step and
// the map's name and backend recorded in the graph's meta. Every front end (the CLI, the Python
// module) calls this, so the same map and options give the same graph everywhere.
// (pipeline.hpp's buildFromCloud and buildFromMap are the steps without the set-up.)

#include "skelgraph/io.hpp"
#include "skelgraph/map_backend.hpp"
#include "skelgraph/map_setup.hpp"
#include "skelgraph/skeleton.hpp"
#include "skelgraph/tiled_build.hpp"

#include <cstddef>
#include <optional>
#include <string>

namespace skelgraph {

/// How a map is read and set up, for building and for planning or evaluating on it.
struct MapSetupOptions {
  UnknownSpace unknown = UnknownSpace::Occupied;  ///< OctoMap: what unknown space counts as
  /// OctoMap: the largest enclosed pocket of unknown voxels left free (LoadOptions).
  double unknown_gap_volume = LoadOptions{}.unknown_gap_volume;
  /// removeOutliers() (8 neighbours, 2 sigma and 4 medians) before anything else looks at
  /// the points.
  bool remove_outliers = false;
  /// Cap (bytes) on what reading the map, its distance backend and the build allocate.
  std::size_t memory_limit_bytes = kDefaultMemoryLimitBytes;
};

/// A map read and set up: the points a skeleton is built on and what was found on the way.
struct PreparedMap {
  std::string name;   ///< the file's path, or the name given with the points
  PointCloud cloud;   ///< obstacle points, outliers removed when asked
  LoadReport report;  ///< what the loader found (points: only points_read)
  std::size_t outliers_removed = 0;
  FloorCeiling layers;    ///< detectFloorCeiling()
  Aabb suggested_bounds;  ///< suggestBounds() with the params' resolution as margin
  double load_s = 0;      ///< seconds reading the file (if any) and setting up
};

/// What loadMap is given for these params: meshes sampled at min(resolution, search_margin / 2)
/// (no farther apart than half the margin, so that a ray cannot slip between the samples), and
/// the setup's unknown space and memory limit.
LoadOptions loadOptionsFor(const SkeletonParams& params, const MapSetupOptions& setup = {});

/// Reads `path` (loadMap with loadOptionsFor()), then sets it up as the points below.
/// Throws std::runtime_error "<path>: <problem>" for an unreadable map, MemoryLimitError,
/// std::invalid_argument for invalid params.
PreparedMap prepareMap(const std::string& path, const SkeletonParams& params,
                       const MapSetupOptions& setup = {});

/// Sets points up: outliers removed if asked, floor and ceiling detected, bounds suggested.
/// Throws std::invalid_argument for invalid params or no points ("the map has no points",
/// after "<name>: " when named).
PreparedMap prepareMap(PointCloud cloud, const SkeletonParams& params, const MapSetupOptions& setup,
                       const std::string& name = {});

struct MapBuildOptions {
  MapSetupOptions setup;
  BackendKind backend = BackendKind::Auto;  ///< makeDistanceBackend()'s choice
  std::optional<Aabb> bounds;  ///< default: the map's suggested bounds (floor to ceiling)
  std::optional<Vec3> start;   ///< default: findStart()
  std::string map_name;        ///< meta.map; default: PreparedMap::name
  /// Threads, progress, polyhedra, tracing. Its memory_limit_bytes is replaced by the setup's
  /// (one limit for the whole build) and its map_extent by the map's bounding box.
  BuildOptions build;
  /// tile_size > 0: built in tiles and stitched (buildTiled; its limit is then each tile's,
  /// and `start` must be unset: each tile chooses its own).
  TileOptions tiles;
};

/// The built graph (meta.map, meta.backend, bounds, start, timings) with the map it was built
/// on and the backend that indexed it (a tiled build makes no index of the whole map: its
/// backend is named "tiles", with no map; the tiles' own are in meta.backend).
struct MapBuildResult : BuildResult {
  PreparedMap map;
  DistanceBackend backend;
};

/// Builds on a prepared map: bounds (given or suggested), the backend over them, the artificial
/// floor where the map has no ground (addFloorWhereNoGround, its line in notes), the skeleton.
/// meta.timings_s: "load" (PreparedMap::load_s), "index", "start_search" (when the start is
/// chosen), "expansion" and "total" (all of them), in seconds; tiled: "load", "tiles",
/// "stitch" and "total".
/// Throws std::invalid_argument for invalid params, bounds that span no volume, a start that
/// does not fit or none found ("<name>: " first when the map is named); MemoryLimitError.
MapBuildResult buildFromPrepared(PreparedMap map, const SkeletonParams& params,
                                 const MapBuildOptions& options = {});

/// prepareMap(path) and buildFromPrepared: what `skelgraph build MAP` does.
MapBuildResult buildFromFile(const std::string& path, const SkeletonParams& params,
                             const MapBuildOptions& options = {});

/// prepareMap(points) and buildFromPrepared: the same set-up and build as for a file holding
/// these points (unlike buildFromCloud, which takes the cloud's box and the k-d tree as they
/// are). `name` is PreparedMap::name (errors, and meta.map unless options.map_name is set).
MapBuildResult buildFromPoints(PointCloud cloud, const SkeletonParams& params,
                               const MapBuildOptions& options = {}, const std::string& name = {});

/// A tiled build of a prepared map set up as buildFromPrepared sets it up (the ground check,
/// the bounds), for its tiles to be built elsewhere: buildTileGraph(map.cloud, bounds, t,
/// params, tiled) for each of the `tiles` tiles, wherever, then finishTiledBuild with the
/// graphs in tile order gives buildFromPrepared's graph.
struct TiledBuildJob {
  PreparedMap map;
  SkeletonParams params;           ///< after the ground check (addFloorWhereNoGround)
  Aabb bounds;                     ///< given or suggested
  TiledBuildOptions tiled;         ///< what each tile's build and the stitch take
  std::size_t tiles = 0;           ///< in the grid (tileBoxes(bounds, tile_size).size())
  std::vector<std::string> notes;  ///< what the set-up decided on its own
};

/// Throws std::invalid_argument as buildFromPrepared does for its set-up, for tile_size <= 0,
/// a start, a negative overlap, threads outside 1..kMaxBuildThreads or workers < 1 (what
/// the tiles' builds would refuse, before any of them runs).
TiledBuildJob prepareTiledBuild(PreparedMap map, const SkeletonParams& params,
                                const MapBuildOptions& options);

/// The job's tiles stitched on the map's points (stitchTileGraphs with tilePoints):
/// buildFromPrepared's graph, byte for byte apart from meta.timings_s ("load", "stitch",
/// "total"; the tiles' own builds are not timed here). The result holds a copy of the job's map.
/// Throws std::invalid_argument when there are not job.tiles graphs.
MapBuildResult finishTiledBuild(const TiledBuildJob& job, const std::vector<SkeletonGraph>& tiles);

}  // namespace skelgraph
