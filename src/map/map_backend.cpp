#include "skelgraph/map_backend.hpp"

#include "skelgraph/kdtree_map.hpp"
#include "skelgraph/map_setup.hpp"
#include "skelgraph/voxel_distance_map.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace skelgraph {

namespace {

// The rule for auto: the point index (exact sphere casts, capsule tests and splatting in
// one traversal each; src/map/point_bvh.hpp) unless its memory would exceed the limit, then
// the grid. Measured with `skelgraph build --backend X --preset P`, 2-core machine,
// seconds (index / expansion / total), after the point index landed:
//   maze 60 m (maze)                 kdtree 0.27 / 0.40 / 0.87, 1 component
//                                    grid   0.28 / 0.33 / 0.72, 3 components: its lower
//                                    bounds close the narrowest passages
//   geb079.pcd (indoor_corridor)     kdtree 0.03 / 0.17 / 0.23   grid 0.50 / 0.20 / 0.71
//   fr_078_tidyup.bt (indoor_corr.)  kdtree 0.11 / 0.06 / 0.74   grid 0.25 / 0.03 / 0.83
// The grid's O(1) look-ups make growth faster, but its index costs more and its distances,
// lower bounds off voxel centres, lose connections; exact wins. (Before the point index,
// with nanoflann and sphere tracing, the grid won on long builds: mine_ramp 10.3 s against
// 15.9 s.)
Aabb gridRegion(const Aabb& bounds, const SkeletonParams& params) {
  return {bounds.min - Vec3::Constant(2 * params.search_margin),
          bounds.max + Vec3::Constant(2 * params.search_margin)};
}

}  // namespace

BackendKind parseBackend(const std::string& text) {
  if (text == "auto") return BackendKind::Auto;
  if (text == "kdtree") return BackendKind::KdTree;
  if (text == "grid") return BackendKind::Grid;
  throw std::invalid_argument("backend must be auto, kdtree or grid, got '" + text + "'");
}

double gridResolution(const SkeletonParams& params) {
  return 0.5 * std::min(params.resolution, params.search_margin);
}

DistanceBackend makeDistanceBackend(const PointCloud& cloud, const Aabb& bounds,
                                    const SkeletonParams& params, BackendKind kind,
                                    std::size_t memory_limit_bytes) {
  const Aabb region = gridRegion(bounds, params);
  const double voxel = gridResolution(params);
  DistanceBackend out;
  if (kind == BackendKind::Auto) {
    // The index holds the points (12 bytes), their order (4) and about one node per 4
    // points (32 bytes per node).
    const std::size_t bytes = cloud.size() * (sizeof(Vec3f) + 4 + 8);
    if (bytes > memory_limit_bytes) {
      kind = BackendKind::Grid;
      out.reason = "auto: the point index would need " + MemoryLimitError::megabytes(bytes);
    } else {
      kind = BackendKind::KdTree;
      out.reason = "auto: exact point index";
    }
  } else {
    out.reason = "asked for";
  }
  const auto t0 = std::chrono::steady_clock::now();
  if (kind == BackendKind::Grid) {
    auto grid = std::make_unique<VoxelDistanceMap>(cloud, region, voxel, memory_limit_bytes);
    out.memory_bytes = grid->memoryBytes();
    out.map = std::move(grid);
    out.name = "grid";
    out.points_indexed = cloud.size();
  } else {
    // Every point is indexed, however dense the cloud: the point index builds in linear
    // time and its queries stay exact (thinning first, as we did with nanoflann's slower
    // k-d tree, lowered every distance by the thinning error and cost a hash pass).
    out.points_indexed = cloud.size();
    out.memory_bytes = cloud.size() * (sizeof(Vec3f) + 4 + 8);
    checkMemoryLimit("the point index", out.memory_bytes, memory_limit_bytes);
    auto tree = std::make_unique<KdTreeMap>(cloud);
    out.memory_bytes = tree->memoryBytes();
    out.map = std::move(tree);
    out.name = "kdtree";
  }
  out.index_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace skelgraph
