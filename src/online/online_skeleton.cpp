// OnlineSkeleton: the tiles of a tiled build, each rebuilt when its inputs change. A tile's
// build depends only on the points within max_ray_length of its build bounds (in the cloud's
// order, which only grows at the end): its sides are open for the inside test, since the
// map's box holds space no scan has seen yet, and everything else it sees is fixed at
// construction. So a tile without new points within reach would build the same graph again,
// and the update skips it.

#include "skelgraph/online_skeleton.hpp"

#include "map/growing_point_index.hpp"
#include "map/occupancy_grid.hpp"
#include "online/voxel_set.hpp"
#include "skeleton/builder.hpp"
#include "tiles/tile_build.hpp"
#include "tiles/tile_grid.hpp"
#include "tiles/tile_point_index.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <exception>
#include <stdexcept>
#include <string>
#include <utility>

namespace skelgraph {

namespace {

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The online tiles' sides are open for the inside test (online_skeleton.hpp), so a cell of a
// tile's own box must lie farther from them than in a tiled build for the directions it
// looks along to meet the walls beyond.
double chooseOverlap(const OnlineOptions& options, const SkeletonParams& params) {
  constexpr double kOverlapPerRay = 1.5;
  return options.tile_overlap.value_or(kOverlapPerRay * params.max_ray_length);
}

double chooseTileSize(const OnlineOptions& options, const SkeletonParams& params, double overlap) {
  if (options.tile_size > 0) return options.tile_size;
  if (options.tile_size < 0 || !std::isfinite(options.tile_size)) {
    throw std::invalid_argument("tile_size must be a positive number of metres (or 0: chosen)");
  }
  // Smaller tiles would spend most of their build in the overlaps, larger ones rebuild more
  // than an update's points reach.
  constexpr double kLeastTile = 8;
  return std::max(kLeastTile, 2 * (params.max_ray_length + overlap));
}

}  // namespace

struct OnlineSkeleton::State {
  SkeletonParams params;
  OnlineOptions options;
  double overlap = 0;
  double tile_size = 0;
  detail::TileGrid grid;
  detail::TileBuildSettings settings;
  detail::TilePointIndex index;           ///< the tile engine's
  map_detail::GrowingPointIndex growing;  ///< the local engine's
  PointCloud cloud;
  detail::VoxelSet voxels;
  std::vector<detail::TileOutcome> outcomes;
  std::vector<char> dirty;        ///< points within its reach added since the tile was last built
  bool outcomes_changed = false;  ///< a tile was rebuilt since the last stitch
  SkeletonGraph graph;
  std::size_t updates = 0;
  std::unique_ptr<detail::SkeletonBuilder> local;  ///< OnlineEngine::Local's skeleton
  /// observed space the skeleton has not taken yet: given while the map had no point, or by
  /// an update that threw
  detail::SeenFree seen_pending;
  std::vector<std::uint64_t> seen_cells_kept;  ///< a failed skeleton's seen cells, for the next

  State(const SkeletonParams& p, const Aabb& bounds, OnlineOptions o, double ov, double size)
      : params(p),
        options(std::move(o)),
        overlap(ov),
        tile_size(size),
        grid(bounds, size),
        index(grid, bounds),
        outcomes(grid.size()),
        dirty(grid.size(), 0) {
    settings.bounds = bounds;
    settings.overlap = overlap;
    settings.backend = options.backend;
    settings.threads = options.build.threads;
    settings.memory_limit_bytes = options.build.memory_limit_bytes;
  }

  // Same grid cell of voxel_size as a point already in: nothing new. Cells beyond the
  // range of the integer key (points a billion cells out) are always new.
  bool isNew(const Vec3f& p) {
    if (!(options.voxel_size > 0)) return true;
    constexpr double kLargestCell = 1e15;
    detail::VoxelSet::Key key{};
    for (int axis = 0; axis < 3; ++axis) {
      const double cell = std::floor(double(p[axis]) / options.voxel_size);
      if (!(std::fabs(cell) < kLargestCell)) return true;
      key[std::size_t(axis)] = std::int64_t(cell);
    }
    return voxels.insert(key);
  }

  // The tiles whose build sees p: p within max_ray_length of their build bounds in x and y.
  // The candidates reach one tile beyond the owners of p -/+ the reach, so that a point on
  // a tile's edge (which belongs to the higher tile) or a rounding of the sums misses none;
  // the exact test, pointsNear's, decides.
  void markTilesSeeing(const Vec3f& p) {
    const double reach = overlap + params.max_ray_length;
    const std::size_t a = grid.owner(Vec3(p.x() - reach, p.y() - reach, 0));
    const std::size_t b = grid.owner(Vec3(p.x() + reach, p.y() + reach, 0));
    const std::size_t columns = grid.columns(), rows = grid.rows();
    const std::size_t i0 = a % columns > 0 ? a % columns - 1 : 0;
    const std::size_t j0 = a / columns > 0 ? a / columns - 1 : 0;
    const std::size_t i1 = std::min(columns - 1, b % columns + 1);
    const std::size_t j1 = std::min(rows - 1, b / columns + 1);
    for (std::size_t j = j0; j <= j1; ++j) {
      for (std::size_t i = i0; i <= i1; ++i) {
        const std::size_t t = i + columns * j;
        if (dirty[t]) continue;
        const Aabb box = detail::tileBuildBounds(grid.box(t), settings);
        const double by = params.max_ray_length;
        if (p.x() >= box.min.x() - by && p.x() <= box.max.x() + by && p.y() >= box.min.y() - by &&
            p.y() <= box.max.y() + by) {
          dirty[t] = 1;
        }
      }
    }
  }

  void rebuildDirty(std::size_t& rebuilt) {
    std::vector<std::size_t> todo;
    for (std::size_t t = 0; t < grid.size(); ++t)
      if (dirty[t]) todo.push_back(t);
    std::vector<detail::TileOutcome> fresh = detail::buildTilesOn(
        grid, todo, options.workers, params, settings, [&](std::size_t, const Aabb& build_bounds) {
          return index.pointsNear(cloud, build_bounds, params.max_ray_length);
        });
    // Tiles that failed stay dirty (the next update tries them again); the first failure in
    // tile order is thrown after the others are kept.
    std::exception_ptr error;
    for (std::size_t k = 0; k < todo.size(); ++k) {
      const std::size_t t = todo[k];
      if (fresh[k].error) {
        if (!error) error = fresh[k].error;
        continue;
      }
      outcomes[t] = std::move(fresh[k]);
      outcomes_changed = true;
      dirty[t] = 0;
      ++rebuilt;
    }
    if (error) std::rethrow_exception(error);
  }
};

OnlineEngine parseOnlineEngine(const std::string& text) {
  if (text == "local") return OnlineEngine::Local;
  if (text == "tiles") return OnlineEngine::Tiles;
  throw std::invalid_argument("engine must be local or tiles, got '" + text + "'");
}

OnlineSkeleton::OnlineSkeleton(const SkeletonParams& params, const Aabb& bounds,
                               OnlineOptions options) {
  params.validate();
  if (!bounds.isValid())
    throw std::invalid_argument("the online skeleton needs bounds with some extent");
  const double overlap = chooseOverlap(options, params);
  detail::checkOverlap(overlap);
  constexpr double kLeastVoxel = 1e-4;
  if (!(options.voxel_size == 0 ||
        (options.voxel_size >= kLeastVoxel && std::isfinite(options.voxel_size)))) {
    throw std::invalid_argument("voxel_size must be 0 (keep every point) or at least 0.1 mm");
  }
  detail::checkThreads(options.build.threads, options.workers);
  if (options.observed_space && options.engine != OnlineEngine::Local) {
    throw std::invalid_argument(
        "observed space needs the local engine: a tile's rebuild would need every ray that "
        "crossed it");
  }
  if (options.engine == OnlineEngine::Local) {
    // Its grid depends on the bounds alone: refused once, it would be refused at every update.
    // The tile engine needs a tile's grids at a time: the way out for bounds this large.
    map_detail::OccupancyGrid::checkMemory(
        "the local engine's occupancy grid (engine tiles holds one tile's grids at a time)", bounds,
        params.search_margin, BuildOptions::kOnlineBytesPerCell, options.build.memory_limit_bytes);
  }
  const double tile_size = chooseTileSize(options, params, overlap);
  state_ = std::make_unique<State>(params, bounds, std::move(options), overlap, tile_size);
}

OnlineSkeleton::~OnlineSkeleton() = default;
OnlineSkeleton::OnlineSkeleton(OnlineSkeleton&&) noexcept = default;
OnlineSkeleton& OnlineSkeleton::operator=(OnlineSkeleton&&) noexcept = default;

OnlineUpdate OnlineSkeleton::addPoints(const PointCloud& points) {
  return update(points, detail::SeenFree{});
}

OnlineUpdate OnlineSkeleton::addScan(const PointCloud& points, const Vec3& sensor) {
  requireObservedSpace("addScan");
  // As the loaders refuse points: beyond, float coordinates (and the walk of a ray) lose
  // the centimetres.
  constexpr double kFarthestSensor = 1e6;
  if (!sensor.allFinite() || sensor.cwiseAbs().maxCoeff() > kFarthestSensor)
    throw std::invalid_argument(
        "addScan: the sensor position must be finite and within 1e6 m of the origin");
  detail::SeenFree seen;
  detail::SeenFree::Rays& rays = seen.scans.emplace_back();
  rays.sensor = sensor;
  rays.ends.reserve(points.points.size());
  for (const Vec3f& p : points.points)
    if (p.allFinite()) rays.ends.push_back(p.cast<double>());
  return update(points, std::move(seen));
}

OnlineUpdate OnlineSkeleton::addObserved(const PointCloud& occupied,
                                         const std::vector<Aabb>& free) {
  requireObservedSpace("addObserved");
  detail::SeenFree seen;
  seen.boxes = free;
  return update(occupied, std::move(seen));
}

bool OnlineSkeleton::seenFree(const Vec3& p) const {
  return state_->local && state_->local->cellSeen(p);
}

std::size_t OnlineSkeleton::outsideSeenSpace(const SkeletonGraph& graph) const {
  if (!state_->local) return graph.vertices.size() + graph.edges.size();
  return state_->local->outsideSeenSpace(graph);
}

void OnlineSkeleton::requireObservedSpace(const char* call) const {
  if (!state_->options.observed_space) {
    throw std::invalid_argument(std::string(call) +
                                " needs observed space (OnlineOptions::observed_space); "
                                "addPoints takes points alone");
  }
}

OnlineUpdate OnlineSkeleton::update(const PointCloud& points, detail::SeenFree&& seen) {
  State& s = *state_;
  const auto t0 = std::chrono::steady_clock::now();
  // Taken before anything can throw: what a failed update saw is seen by the next.
  s.seen_pending.append(std::move(seen));
  OnlineUpdate update;
  update.points_given = points.points.size();
  const std::size_t first = s.cloud.points.size();
  for (const Vec3f& p : points.points) {
    if (!p.allFinite() || !s.isNew(p)) continue;
    s.cloud.points.push_back(p);
  }
  update.points_added = s.cloud.points.size() - first;
  update.points_total = s.cloud.points.size();
  if (s.options.engine == OnlineEngine::Local) {
    s.growing.add(
        std::vector<Vec3f>(s.cloud.points.begin() + std::ptrdiff_t(first), s.cloud.points.end()));
  } else {
    s.index.add(s.cloud, first);
  }
  update.index_s = since(t0);

  if (s.options.engine == OnlineEngine::Local) {
    const auto t1 = std::chrono::steady_clock::now();
    if (!s.local) {
      BuildOptions build;
      build.threads = s.options.build.threads;
      build.memory_limit_bytes = s.options.build.memory_limit_bytes;
      s.local =
          std::make_unique<detail::SkeletonBuilder>(s.growing, s.settings.bounds, s.params, build);
      if (s.options.observed_space) s.local->keepToSeenSpace(s.seen_cells_kept);
    }
    std::vector<Vec3> added;
    added.reserve(update.points_added);
    for (std::size_t i = first; i < s.cloud.points.size(); ++i)
      added.push_back(s.cloud.points[i].cast<double>());
    // The growing index's newest level is the new points alone, the update's own index.
    std::optional<KdTreeMap> none;
    if (update.points_added == 0) none.emplace(PointCloud{});
    const KdTreeMap& fresh = none ? *none : *s.growing.newest();
    bool rooted = false;
    try {
      // Space seen before the map has a point waits for the first one, which starts the
      // skeleton (its grid and the distances need a map).
      if (!s.cloud.empty()) {
        rooted = s.local->updateOnline(added, fresh, s.seen_pending);
        s.seen_pending = {};
        s.seen_cells_kept = {};  // the skeleton holds them
      }
    } catch (...) {
      // The skeleton stopped part-way, and these points will not be offered to it again:
      // the next update starts it over from every point of the map, and until then there
      // is no graph (the last one was not checked against them).
      // The space seen so far stays seen: the next skeleton's grid has the same cells (none
      // yet where it threw before its first update set them: the kept ones stay), and what
      // this update saw is offered again.
      if (s.options.observed_space && s.local && !s.local->seenCells().empty())
        s.seen_cells_kept = s.local->seenCells();
      s.local.reset();
      s.graph = SkeletonGraph{};
      throw;
    }
    update.tiles_s = since(t1);
    const auto t2 = std::chrono::steady_clock::now();
    // Without a root (no start expands in the map so far, or the points removed every vertex
    // and none expands again) the graph is empty, not the last one: that one was not checked
    // against these points.
    if (!s.cloud.empty()) s.graph = rooted ? s.local->onlineResult().graph : SkeletonGraph{};
    update.stitch_s = since(t2);
  } else {
    const auto t1 = std::chrono::steady_clock::now();
    for (std::size_t i = first; i < s.cloud.points.size(); ++i) {
      s.markTilesSeeing(s.cloud.points[i]);
    }
    update.tiles = s.grid.size();
    if (!s.cloud.empty()) s.rebuildDirty(update.tiles_rebuilt);
    update.tiles_s = since(t1);

    const auto t2 = std::chrono::steady_clock::now();
    // Tiles unchanged since the last stitch (the new points reach none): the same graph.
    if (s.outcomes_changed) {
      BuildResult stitched = detail::stitchOutcomes(s.grid, s.outcomes, s.index, s.params,
                                                    s.settings, s.tile_size, "");
      s.graph = std::move(stitched.graph);
      s.outcomes_changed = false;
    }
    update.stitch_s = since(t2);
  }
  ++s.updates;
  update.total_s = since(t0);
  s.graph.meta.timings_s = {{"index", update.index_s},
                            {"tiles", update.tiles_s},
                            {"stitch", update.stitch_s},
                            {"total", update.total_s}};
  return update;
}

const SkeletonGraph& OnlineSkeleton::graph() const {
  return state_->graph;
}
const PointCloud& OnlineSkeleton::cloud() const {
  return state_->cloud;
}
const DistanceMap& OnlineSkeleton::map() const {
  if (state_->options.engine == OnlineEngine::Local) return state_->growing;
  return state_->index;
}
const Aabb& OnlineSkeleton::bounds() const {
  return state_->settings.bounds;
}
const SkeletonParams& OnlineSkeleton::params() const {
  return state_->params;
}
double OnlineSkeleton::tileSize() const {
  return state_->tile_size;
}
double OnlineSkeleton::tileOverlap() const {
  return state_->overlap;
}

}  // namespace skelgraph
