#include "skelgraph/voxel_distance_map.hpp"

#include "map/distance_transform.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace skelgraph {

namespace {

constexpr int kMaxVoxelsPerAxis = 30000;  // keeps squared voxel distances within uint32

// Grid layout for a region: padded by one voxel so that obstacles on the region's faces get
// voxels of their own.
struct GridLayout {
  Vec3 origin;
  std::array<int, 3> dims;
  std::size_t voxels;
};

GridLayout layoutFor(const Aabb& region, double resolution) {
  if (!(resolution > 0) || !std::isfinite(resolution))
    throw std::invalid_argument("voxel distance map: resolution must be positive, got " +
                                std::to_string(resolution));
  if (!region.isValid())
    throw std::invalid_argument("voxel distance map: the region is empty or inverted");
  GridLayout g;
  g.origin = region.min - Vec3::Constant(resolution);
  g.voxels = 1;
  for (int a = 0; a < 3; ++a) {
    const double cells = std::ceil(region.extent()[a] / resolution - 1e-9) + 2;
    if (cells > kMaxVoxelsPerAxis)
      throw std::invalid_argument("voxel distance map: " + std::to_string(long(cells)) +
                                  " voxels along one axis (at most " +
                                  std::to_string(kMaxVoxelsPerAxis) +
                                  "); coarsen the resolution or shrink the bounds");
    g.dims[a] = int(cells);
    g.voxels *= std::size_t(cells);
  }
  return g;
}

}  // namespace

std::size_t VoxelDistanceMap::estimateMemoryBytes(std::size_t points, const Aabb& region,
                                                  double resolution) {
  const GridLayout g = layoutFor(region, resolution);
  return g.voxels * 2 * sizeof(std::uint32_t) + points * sizeof(Vec3f);
}

VoxelDistanceMap::VoxelDistanceMap(PointCloud obstacles, const Aabb& region, double resolution,
                                   std::size_t memory_limit_bytes)
    : obstacles_(std::move(obstacles)), resolution_(resolution) {
  const GridLayout g = layoutFor(region, resolution);
  checkMemoryLimit("the voxel distance field (" + std::to_string(g.dims[0]) + " x " +
                       std::to_string(g.dims[1]) + " x " + std::to_string(g.dims[2]) +
                       " voxels at " + std::to_string(resolution) + " m)",
                   estimateMemoryBytes(obstacles_.size(), region, resolution), memory_limit_bytes);
  if (obstacles_.size() >= kNone)
    throw std::invalid_argument("voxel distance map: too many obstacle points");
  origin_ = g.origin;
  dims_ = g.dims;
  squared_.assign(g.voxels, map_detail::kInfiniteSquared);
  feature_.assign(g.voxels, kNone);
  // Rasterise; the first point of a voxel represents it. h is measured, not assumed.
  double offset_squared = 0;
  for (std::size_t n = 0; n < obstacles_.size(); ++n) {
    Vec3 projected;
    const auto [i, j, k] = voxelOf(obstacles_.points[n].cast<double>(), projected);
    const std::size_t v = index(i, j, k);
    offset_squared = std::max(offset_squared, (projected - voxelCentre(i, j, k)).squaredNorm());
    if (squared_[v] == 0) continue;
    squared_[v] = 0;
    feature_[v] = std::uint32_t(n);
  }
  // Float coordinates and the projection add rounding of about 1e-6 m; pad h by it.
  point_offset_ = std::sqrt(offset_squared) + 1e-6;
  map_detail::squaredDistanceTransform(dims_, squared_, feature_);
}

std::array<int, 3> VoxelDistanceMap::voxelOf(const Vec3& p, Vec3& projected) const {
  std::array<int, 3> ijk{};
  for (int a = 0; a < 3; ++a) {
    const double hi = origin_[a] + dims_[a] * resolution_;
    projected[a] = std::clamp(p[a], origin_[a], hi);
    const int cell = int(std::floor((projected[a] - origin_[a]) / resolution_));
    ijk[a] = std::clamp(cell, 0, dims_[a] - 1);
  }
  return ijk;
}

Vec3 VoxelDistanceMap::voxelCentre(int i, int j, int k) const {
  return origin_ + (Vec3(i, j, k) + Vec3::Constant(0.5)) * resolution_;
}

double VoxelDistanceMap::centreDistance(int i, int j, int k) const {
  const std::uint32_t s = squared_[index(i, j, k)];
  if (s == map_detail::kInfiniteSquared) return std::numeric_limits<double>::infinity();
  return std::sqrt(double(s)) * resolution_;
}

std::uint32_t VoxelDistanceMap::feature(int i, int j, int k) const {
  return feature_[index(i, j, k)];
}

std::optional<Aabb> VoxelDistanceMap::region() const {
  return Aabb{origin_, origin_ + resolution_ * Vec3(dims_[0], dims_[1], dims_[2])};
}

double VoxelDistanceMap::distance(const Vec3& p) const {
  Vec3 projected;
  const auto [i, j, k] = voxelOf(p, projected);
  const double d = centreDistance(i, j, k);
  if (!std::isfinite(d)) return d;
  // 1-Lipschitz: from the centre to p' loses at most |p' - c|; from voxel centres to the
  // points in them loses at most h.
  return std::max(0.0, d - (projected - voxelCentre(i, j, k)).norm() - point_offset_);
}

NearestObstacle VoxelDistanceMap::nearest(const Vec3& p) const {
  NearestObstacle out;
  Vec3 projected;
  const auto [i, j, k] = voxelOf(p, projected);
  const std::uint32_t f = feature_[index(i, j, k)];
  if (f == kNone) return out;
  out.distance = distance(p);
  out.point = obstacles_.points[f].cast<double>();
  return out;
}

std::size_t VoxelDistanceMap::memoryBytes() const {
  return (squared_.capacity() + feature_.capacity()) * sizeof(std::uint32_t) +
         obstacles_.points.capacity() * sizeof(Vec3f);
}

}  // namespace skelgraph
