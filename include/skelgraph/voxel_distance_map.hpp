#pragma once
// Distance to obstacle points through a voxel distance field: the exact Euclidean distance
// transform of the occupied voxels (Felzenszwalb & Huttenlocher's separable algorithm) with
// a feature transform, so that a query is one array look-up instead of a tree search.

#include "skelgraph/distance_map.hpp"
#include "skelgraph/memory_limit.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace skelgraph {

class VoxelDistanceMap final : public DistanceMap {
 public:
  /// Voxelises `obstacles` on a grid of cubes of side `resolution` covering `region` (padded
  /// by one voxel) and computes the field. Points outside the grid are projected onto it,
  /// which keeps every answer a lower bound (projection onto a box never lengthens a
  /// distance). The memory (memoryBytes()) is computed first and checked against
  /// `memory_limit_bytes`: MemoryLimitError. Throws std::invalid_argument for a resolution
  /// <= 0, an invalid region, or more than 30000 voxels along one axis.
  VoxelDistanceMap(PointCloud obstacles, const Aabb& region, double resolution,
                   std::size_t memory_limit_bytes = kDefaultMemoryLimitBytes);

  /// Bytes the map would hold for this many points over this region and resolution.
  static std::size_t estimateMemoryBytes(std::size_t points, const Aabb& region, double resolution);

  /// Lower bound on the distance from p to the obstacle points:
  ///   max(0, D(c) - |p' - c| - h)
  /// with p' the projection of p onto the grid, c the centre of p's voxel, D(c) the exact
  /// distance from c to the nearest occupied voxel centre, and h the largest distance of an
  /// obstacle point from its voxel's centre (at most the half diagonal; 0 when the points
  /// are voxel centres, as for OctoMaps at their own resolution, which makes the answer exact
  /// at voxel centres). `point` is a real obstacle point: one in the nearest occupied voxel.
  NearestObstacle nearest(const Vec3& p) const override;
  double distance(const Vec3& p) const override;
  /// The grid's box: beyond it the points are projected onto it.
  std::optional<Aabb> region() const override;

  /// D(c) of voxel (i, j, k) (exact, m; infinity if there is no obstacle).
  double centreDistance(int i, int j, int k) const;
  /// Index of the obstacle point in voxel (i, j, k)'s nearest occupied voxel (the feature
  /// transform), or kNone without obstacles.
  std::uint32_t feature(int i, int j, int k) const;
  Vec3 voxelCentre(int i, int j, int k) const;

  const std::array<int, 3>& dims() const { return dims_; }
  const Vec3& origin() const { return origin_; }
  double resolution() const { return resolution_; }
  /// h above.
  double pointOffset() const { return point_offset_; }
  const PointCloud& obstacles() const { return obstacles_; }
  std::size_t memoryBytes() const;

  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;

 private:
  std::size_t index(int i, int j, int k) const {
    return std::size_t(i) + std::size_t(dims_[0]) * (std::size_t(j) + std::size_t(dims_[1]) * k);
  }
  /// Voxel of p after projection onto the grid, and the projected point.
  std::array<int, 3> voxelOf(const Vec3& p, Vec3& projected) const;

  PointCloud obstacles_;
  Vec3 origin_ = Vec3::Zero();  ///< min corner of voxel (0, 0, 0)
  double resolution_ = 0;
  std::array<int, 3> dims_{0, 0, 0};
  double point_offset_ = 0;
  std::vector<std::uint32_t> squared_;  ///< D(c)^2 in voxel units
  std::vector<std::uint32_t> feature_;  ///< obstacle point index per voxel
};

}  // namespace skelgraph
