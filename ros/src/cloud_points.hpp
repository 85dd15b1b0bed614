#pragma once
// A sensor_msgs/PointCloud2 map as the library's PointCloud.

#include "skelgraph/types.hpp"

#include <sensor_msgs/PointCloud2.h>

#include <cstddef>

namespace skelgraph::ros_node {

struct CloudPoints {
  PointCloud cloud;
  std::size_t skipped = 0;  ///< points with a NaN or infinite coordinate (organised clouds' holes)
};

/// The x, y, z of every point of `msg`, in any field layout (float32 or float64 fields at any
/// offset, padded rows, organised or not), without the points that have a non-finite
/// coordinate. Throws std::invalid_argument for a cloud without float x, y and z fields,
/// with fields beyond the point step, of the other byte order, with less data than its
/// dimensions need, or with a coordinate beyond 1e6 m (as the library's loaders).
CloudPoints cloudPoints(const sensor_msgs::PointCloud2& msg);

}  // namespace skelgraph::ros_node
