#pragma once
// nanoflann's k-d tree over a PointCloud's points, for the k-nearest and radius searches
// our own point index (src/map/point_bvh.hpp) does not offer: statistical outlier removal
// and the convex corridors' nearby obstacle points.

#include "skelgraph/types.hpp"

#include <nanoflann.hpp>

#include <cstdint>

namespace skelgraph::detail {

// nanoflann's dataset adaptor: three methods over the cloud's point vector.
struct CloudAdaptor {
  const PointCloud* cloud;
  std::size_t kdtree_get_point_count() const { return cloud->points.size(); }
  float kdtree_get_pt(std::size_t i, std::size_t dim) const { return cloud->points[i][int(dim)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

using CloudKdTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, CloudAdaptor>,
                                        CloudAdaptor, 3, std::uint32_t>;

}  // namespace skelgraph::detail
