#pragma once
// Choosing the distance backend behind DistanceMap for a map: a k-d tree over the points or
// a voxel distance field, or the faster of the two for the map (auto).

#include "skelgraph/distance_map.hpp"
#include "skelgraph/memory_limit.hpp"
#include "skelgraph/params.hpp"

#include <memory>
#include <string>

namespace skelgraph {

enum class BackendKind { Auto, KdTree, Grid };

/// "auto", "kdtree" or "grid"; throws std::invalid_argument otherwise.
BackendKind parseBackend(const std::string& text);

struct DistanceBackend {
  std::unique_ptr<DistanceMap> map;
  std::string name;                ///< "kdtree" or "grid"
  std::string reason;              ///< why (auto's rule, or "asked for")
  double index_s = 0;              ///< seconds to build it
  std::size_t points_indexed = 0;  ///< obstacle points behind it
  std::size_t memory_bytes = 0;
};

/// Voxel size of the grid backend for these params: half the smaller of resolution and
/// search_margin, so that its lower bound (at most one voxel diagonal below the truth)
/// costs rays less than half the margin.
double gridResolution(const SkeletonParams& params);

/// Builds the backend over `bounds` (the grid covers them padded by 2 x search_margin;
/// obstacles beyond are projected onto its faces, which keeps distances lower bounds).
/// Auto takes the exact point index (every point, no thinning) unless it would exceed the
/// memory limit, else the grid (see map_backend.cpp for the measurements behind the rule).
/// Throws MemoryLimitError when the chosen backend does not fit in the memory limit.
DistanceBackend makeDistanceBackend(const PointCloud& cloud, const Aabb& bounds,
                                    const SkeletonParams& params, BackendKind kind,
                                    std::size_t memory_limit_bytes = kDefaultMemoryLimitBytes);

}  // namespace skelgraph
