#pragma once
// Exact squared Euclidean distance transform with feature transform on a dense 3D grid,
// by Felzenszwalb & Huttenlocher's separable algorithm (Theory of Computing 8, 2012): one
// 1D lower envelope of parabolas per grid line, axis after axis. Linear in the voxels.

#include <array>
#include <cstdint>
#include <vector>

namespace skelgraph::map_detail {

/// Marks a voxel with no obstacle (input) or no obstacle anywhere (output).
inline constexpr std::uint32_t kInfiniteSquared = 0xFFFFFFFFu;

/// On input squared[v] is 0 for occupied voxels and kInfiniteSquared elsewhere, and
/// feature[v] is the feature (any label) of each occupied voxel. On output squared[v] is the
/// squared distance, in voxel units, from voxel v to the nearest occupied voxel, and
/// feature[v] that voxel's label (kInfiniteSquared where no voxel is occupied). Index of
/// (i, j, k) is i + dims[0] * (j + dims[1] * k). Distances must fit: dims below 30000.
void squaredDistanceTransform(const std::array<int, 3>& dims, std::vector<std::uint32_t>& squared,
                              std::vector<std::uint32_t>& feature);

}  // namespace skelgraph::map_detail
