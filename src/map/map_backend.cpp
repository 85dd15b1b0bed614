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

// The rule for auto: the grid whenever it fits in min(limit / 2, 512 MB). Its queries are
// one look-up against a tree search, so long builds gain most; the EDT costs about 40 ns a
// voxel up front. Measured with `skelgraph build --backend X` on the shared maps (2-core
// machine shared with other jobs; index + start search + expansion, seconds):
//   fr_078_tidyup.bt  indoor_corridor  kdtree 0.38 (12 MB)   grid 0.34 (77 MB)
//   geb079.pcd        indoor_corridor  kdtree 0.34 (5 MB)    grid 0.86 (161 MB)
//   mine_ramp_crop    cave             kdtree 15.9 (3 MB)    grid 10.3 (440 MB)
// The grid loses a fraction of a second on small builds and wins seconds on long ones.
constexpr std::size_t kAutoGridMaxBytes = std::size_t{512} << 20;

Aabb gridRegion(const Aabb& bounds, const SkeletonParams& params) {
  return {bounds.min - Vec3::Constant(2 * params.search_margin),
          bounds.max + Vec3::Constant(2 * params.search_margin)};
}

// A map answered from a downsampled cloud: every dropped point is within `slack` of a kept
// one, so the kept cloud's distance minus the slack is a lower bound to the full cloud.
class LoweredDistanceMap final : public DistanceMap {
 public:
  LoweredDistanceMap(std::unique_ptr<DistanceMap> inner, double slack)
      : inner_(std::move(inner)), slack_(slack) {}
  NearestObstacle nearest(const Vec3& p) const override {
    NearestObstacle n = inner_->nearest(p);
    n.distance = std::max(0.0, n.distance - slack_);
    return n;
  }
  double distance(const Vec3& p) const override {
    return std::max(0.0, inner_->distance(p) - slack_);
  }

 private:
  std::unique_ptr<DistanceMap> inner_;
  double slack_;
};

}  // namespace

BackendKind parseBackend(const std::string& text) {
  if (text == "auto") return BackendKind::Auto;
  if (text == "kdtree") return BackendKind::KdTree;
  if (text == "grid") return BackendKind::Grid;
  throw std::invalid_argument("--backend: expected auto, kdtree or grid, got '" + text + "'");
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
    const std::size_t bytes = VoxelDistanceMap::estimateMemoryBytes(cloud.size(), region, voxel);
    const std::size_t cap = std::min(memory_limit_bytes / 2, kAutoGridMaxBytes);
    if (bytes > cap) {
      kind = BackendKind::KdTree;
      out.reason = "auto: the grid would need " + MemoryLimitError::megabytes(bytes) + " (over " +
                   MemoryLimitError::megabytes(cap) + ")";
    } else {
      kind = BackendKind::Grid;
      out.reason = "auto: the grid fits (" + MemoryLimitError::megabytes(bytes) + ")";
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
    // Very dense clouds (several points per quarter-resolution voxel: meshes sampled
    // finely, merged scans) cost the tree time and memory for nothing; they are thinned to
    // one point per such voxel and the distances lowered by the thinning's error bound.
    const double thin_voxel = 0.5 * gridResolution(params);
    PointCloud thinned = voxelDownsample(cloud, thin_voxel);
    const bool thin = 2 * thinned.size() <= cloud.size();
    if (!thin) thinned = PointCloud{};
    const PointCloud& indexed = thin ? thinned : cloud;
    out.points_indexed = indexed.size();
    // nanoflann: the points (12 bytes) plus an index and about one node per 8 points.
    out.memory_bytes = indexed.size() * (sizeof(Vec3f) + 4 + 8);
    checkMemoryLimit("the k-d tree", out.memory_bytes, memory_limit_bytes);
    auto tree = std::make_unique<KdTreeMap>(indexed);
    if (thin) {
      out.map = std::make_unique<LoweredDistanceMap>(std::move(tree), thin_voxel * std::sqrt(3.0));
      out.reason += "; thinned " + std::to_string(cloud.size()) + " to " +
                    std::to_string(indexed.size()) + " points";
    } else {
      out.map = std::move(tree);
    }
    out.name = "kdtree";
  }
  out.index_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace skelgraph
