#pragma once
// A map cut into tiles once, on disk, for tiled builds that hold only the points of the tiles
// at work: `skelgraph tile MAP -o FOLDER --tile-size T`, then `skelgraph build FOLDER`. The
// folder holds one binary PCD per tile with the points that tile needs (tilePoints: its build
// and its seams; a point near a seam is in every tile that needs it) and tiles.json, what the
// cut decided (the parameters after the ground check, the bounds, the grid, the map's box).
// A build from the folder is the tiled build of the map, byte for byte, in memory that depends
// on the tile size and not on the map's.

#include "skelgraph/map_pipeline.hpp"
#include "skelgraph/memory_limit.hpp"
#include "skelgraph/tiled_build.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace skelgraph {

/// The index file of a tile folder.
inline constexpr const char* kTileIndexName = "tiles.json";

/// A tile folder's index (tiles.json).
struct TileStore {
  std::string folder;
  std::string map;             ///< the map the tiles were cut from (meta.map of the graph)
  std::size_t map_points = 0;  ///< its points, outliers removed when asked
  std::size_t outliers_removed = 0;
  SkeletonParams params;  ///< as the cut set them up (the ground check's floor included)
  Aabb bounds;
  Aabb map_extent;    ///< the map's box
  TileOptions tiles;  ///< tile_size and tile_overlap (always set)
  FloorCeiling layers;
  std::vector<std::string> notes;        ///< what the set-up decided on its own
  std::vector<std::string> files;        ///< per tile, its file's name within the folder
  std::vector<std::size_t> tile_points;  ///< per tile, the points in its file

  std::size_t size() const { return files.size(); }
  /// The path of tile t's file.
  std::string tilePath(std::size_t tile) const;
};

/// Whether `path` is a folder holding a tiles.json.
bool isTileStore(const std::string& path);

/// Cuts the job's map into `folder` (created if need be): each tile's points, then tiles.json
/// (written last, so a folder whose cut failed half-way has none and is refused). A folder
/// that exists must be empty, an earlier cut (its index and the files it lists are replaced)
/// or what a failed cut left (tile files without an index). Goes through the
/// map once per row of tiles, holding one row's points at a time. Throws std::runtime_error
/// "<folder>: <problem>" for a folder it may not use or cannot write.
TileStore writeTileStore(const TiledBuildJob& job, const std::string& folder);

/// Reads folder/tiles.json. Throws std::runtime_error "<folder>: <problem>" for a folder
/// without one, one of another format or version, parameters this version cannot read, or a
/// tile file that is missing.
TileStore openTileStore(const std::string& folder);

/// Tile t's points, from its file. Throws MemoryLimitError when they would need more than
/// memory_limit_bytes, std::runtime_error for a file that does not hold them.
PointCloud loadStoreTile(const TileStore& store, std::size_t tile,
                         std::size_t memory_limit_bytes = kDefaultMemoryLimitBytes);

/// How the tiles of a folder are built (the rest the cut decided).
struct StoreBuildOptions {
  int workers = 1;  ///< tiles built at once
  int threads = 1;  ///< each tile's build
  BackendKind backend = BackendKind::Auto;
  std::size_t memory_limit_bytes = kDefaultMemoryLimitBytes;  ///< per tile
  bool reverse_order = false;                                 ///< the graph is the same
};

/// The options of the tiled build the folder stands for (map name, extent, tiles).
TiledBuildOptions tiledOptions(const TileStore& store, const StoreBuildOptions& options);

/// Tile t's graph: buildTileGraphOn on its file's points.
SkeletonGraph buildStoreTile(const TileStore& store, std::size_t tile,
                             const StoreBuildOptions& options = {});

/// Every tile built from its file and the tiles stitched on their files: the graph of
/// `skelgraph build MAP --tile-size T` with the parameters and options of the cut, byte for
/// byte (without timings). meta.timings_s: "tiles", "stitch", "total". The result's map holds
/// the name, the layers and the point count but no points; its backend is "tiles", with no
/// map. Throws as buildTiled does; std::runtime_error for a tile file that cannot be read.
MapBuildResult buildFromTileStore(const TileStore& store, const StoreBuildOptions& options = {});

/// The tiles' graphs (buildStoreTile's, in tile order, built wherever) stitched on the
/// folder's files: buildFromTileStore's graph. Throws std::invalid_argument when there are not
/// as many graphs as tiles.
MapBuildResult finishTileStore(const TileStore& store, const std::vector<SkeletonGraph>& tiles,
                               const StoreBuildOptions& options = {});

}  // namespace skelgraph
