#pragma once
// The skeleton of a map that grows, update by update, in one of two ways (OnlineEngine).
// Local, the default: one skeleton over the bounds, changed where the new points change it
// (docs/algorithm.md, "Online updates"), so that an update costs a fraction of a batch
// build; its graph depends on the order of the updates. Tiles: the bounds are cut into tiles
// as a tiled build cuts them (tiled_build.hpp); an update rebuilds only the tiles whose input
// the new points change (the points within reach of the tile's build) and stitches the tiles
// again. So after every update the graph is the one that a single update with all the points
// so far would give, byte for byte apart from meta.timings_s (unless a time limit,
// time_limit_s, cut a tile's build short), at the cost of rebuilding whole tiles (more than
// a batch build of a partly explored map). Either way each vertex and edge keeps the margin
// against the map as it is after the update, and the same sequence of updates gives the same
// graph at every worker and thread count.

#include "skelgraph/distance_map.hpp"
#include "skelgraph/map_backend.hpp"
#include "skelgraph/skeleton.hpp"

#include <cstddef>
#include <memory>
#include <optional>
#include <string>

namespace skelgraph {

namespace detail {
struct SeenFree;
}

/// How an update brings the graph up to date.
enum class OnlineEngine {
  /// One skeleton over the bounds, changed where the new points change it (see
  /// OnlineSkeleton): the cost of an update follows the change, not the map. The default.
  Local,
  /// The tiles of a tiled build, each rebuilt whole when points within its reach arrive:
  /// the graph a single update with all the points would give, byte for byte.
  Tiles,
};

/// "local" or "tiles"; throws std::invalid_argument otherwise.
OnlineEngine parseOnlineEngine(const std::string& text);

struct OnlineOptions {
  OnlineEngine engine = OnlineEngine::Local;
  /// Tiles: m, side of the tiles; 0: twice the sum of max_ray_length and the overlap, at least
  /// 8 m. Smaller tiles rebuild less per update, and spend more of it in the overlaps.
  double tile_size = 0;
  /// Tiles: m, how far each tile's build reaches into its neighbours; unset: 1.5
  /// max_ray_length.
  /// Its sides are open for the inside test (the map's box holds space no scan has seen
  /// yet), so its own box keeps this far from them.
  std::optional<double> tile_overlap;
  /// m, a point in the same cell of a grid of this spacing as one already in the map adds
  /// nothing: a surface seen again does not grow the map. 0 keeps every point; else at
  /// least 0.1 mm.
  double voxel_size = 0.05;
  BackendKind backend = BackendKind::Auto;  ///< each tile's distance backend
  /// Tiles: tiles rebuilt at once; the graph is the same for every count.
  int workers = 1;
  /// Local engine: keep the graph to the space the sensor has seen free, as addScan's rays
  /// and addObserved's free voxels (an OctoMap's) tell it, in place of the space the points
  /// enclose (inside_fraction is then not used): a vertex stands in or beside (one of the 26
  /// neighbours of its cell) a cell of the grid (one search_margin) seen free, and every point
  /// of an edge so; so nothing stands more than about a cell from space a ray crossed,
  /// however open the space beyond. A cell counts as seen when a ray crossed any part of it:
  /// a wall no scan has returned yet can stand within the margin of a vertex, as with points
  /// alone (every vertex and edge keeps the margin from the points so far). Off: the map is
  /// its points alone.
  bool observed_space = false;
  /// Each tile's build, or the local skeleton's: its threads (1..kMaxBuildThreads) and
  /// memory limit are used, the other fields not.
  BuildOptions build;

  /// The one thread count a front end takes (replay's --threads, the node's ~threads): the
  /// tiles rebuilt at once with the tile engine, the skeleton's threads with the local one.
  void setThreads(int threads) {
    if (engine == OnlineEngine::Local) {
      build.threads = threads;
    } else {
      workers = threads;
    }
  }
};

/// What one update did.
struct OnlineUpdate {
  std::size_t points_given = 0;
  std::size_t points_added = 0;   ///< of those, the points new to the map
  std::size_t points_total = 0;   ///< in the map after the update
  std::size_t tiles = 0;          ///< 0 with the local engine
  std::size_t tiles_rebuilt = 0;  ///< 0 with the local engine
  double index_s = 0;             ///< taking the points into the map's index
  /// Rebuilding the tiles (their distance backends included); local: changing the skeleton.
  double tiles_s = 0;
  /// Stitching the tiles and checking the result; local: the final pass on a copy.
  double stitch_s = 0;
  double total_s = 0;
};

class OnlineSkeleton {
 public:
  /// Throws std::invalid_argument for invalid params, bounds, tile size, overlap, voxel size,
  /// workers or threads; with the local engine, MemoryLimitError when its grid (cells of one
  /// search_margin over the bounds, BuildOptions::kOnlineBytesPerCell each) would exceed
  /// options.build.memory_limit_bytes.
  OnlineSkeleton(const SkeletonParams& params, const Aabb& bounds, OnlineOptions options = {});
  ~OnlineSkeleton();
  OnlineSkeleton(OnlineSkeleton&&) noexcept;
  OnlineSkeleton& operator=(OnlineSkeleton&&) noexcept;

  /// Takes the points into the map (non-finite ones are skipped) and brings the graph up to
  /// date. Throws MemoryLimitError from a tile's build: the points are then in the map,
  /// graph() is the last complete graph, and the tiles that failed are rebuilt by the next
  /// update (which fails again unless the limit was the build's alone to meet; tiles only
  /// gain points). The local engine's grid was checked when it was constructed; should its
  /// update throw all the same (std::bad_alloc), the points are in the map, graph() is
  /// empty, and the next update builds the skeleton again from all of them. Not
  /// thread-safe: one caller at a time, and none reading meanwhile.
  OnlineUpdate addPoints(const PointCloud& points);
  /// Observed space (OnlineOptions::observed_space): one scan taken from `sensor` (map frame).
  /// Its points are taken as addPoints takes them, and the space along each ray from the
  /// sensor to one of them is seen free (the cell of the point left out). Throws
  /// std::invalid_argument without observed_space, or for a sensor not finite or beyond
  /// 1e6 m of the origin (as the loaders refuse points).
  OnlineUpdate addScan(const PointCloud& points, const Vec3& sensor);
  /// Observed space, OctoMap-style: the points of the occupied voxels newly observed, taken as
  /// addPoints takes them, and the free voxels newly observed (an OctoMap's free leaves, as
  /// boxes): the cells whose centre one holds are seen free. Throws std::invalid_argument
  /// without observed_space.
  OnlineUpdate addObserved(const PointCloud& occupied, const std::vector<Aabb>& free);
  /// Observed space: whether the cell of the skeleton's grid (one search_margin) holding p
  /// was seen free. False outside the grid (which reaches up to a cell past the bounds'
  /// upper corner), before the first update, without observed_space, and after an update
  /// that threw until the next one succeeds (the cells seen are kept for it).
  bool seenFree(const Vec3& p) const;
  /// Observed space: the vertices and edges of `graph` outside the space seen free, as the
  /// skeleton keeps to it (a vertex in no seen cell and none beside it, an edge with a point
  /// so at steps of half a cell); 0 for the graph() of every update. Without observed_space,
  /// every vertex and edge.
  std::size_t outsideSeenSpace(const SkeletonGraph& graph) const;

  /// The graph after the last update (empty before the first, and with the local engine
  /// while no root expands in the map so far); meta as a tiled build's,
  /// timings of the last update ("index", "tiles", "stitch", "total").
  const SkeletonGraph& graph() const;
  /// Every point the map holds, in the order they were added.
  const PointCloud& cloud() const;
  /// The map's exact distances (an index that takes new points tile by tile), the map that
  /// every vertex and edge is checked against.
  const DistanceMap& map() const;
  const Aabb& bounds() const;
  const SkeletonParams& params() const;
  /// The tile size and overlap in use.
  double tileSize() const;
  double tileOverlap() const;

 private:
  OnlineUpdate update(const PointCloud& points, detail::SeenFree&& seen);
  void requireObservedSpace(const char* call) const;

  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace skelgraph
