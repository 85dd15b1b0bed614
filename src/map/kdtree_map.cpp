#include "skelgraph/kdtree_map.hpp"

#include <nanoflann.hpp>

#include <cmath>
#include <limits>

namespace skelgraph {

Aabb boundingBox(const PointCloud& cloud) {
  Aabb box;
  box.min = Vec3::Constant(std::numeric_limits<double>::infinity());
  box.max = Vec3::Constant(-std::numeric_limits<double>::infinity());
  for (const Vec3f& p : cloud.points) {
    box.min = box.min.cwiseMin(p.cast<double>());
    box.max = box.max.cwiseMax(p.cast<double>());
  }
  return box;
}

namespace {

// nanoflann's dataset adaptor: three methods over our point vector.
struct CloudAdaptor {
  const PointCloud* cloud;
  std::size_t kdtree_get_point_count() const { return cloud->points.size(); }
  float kdtree_get_pt(std::size_t i, std::size_t dim) const { return cloud->points[i][int(dim)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, CloudAdaptor>,
                                                 CloudAdaptor, 3, std::uint32_t>;

}  // namespace

struct KdTreeMap::Index {
  PointCloud cloud;
  CloudAdaptor adaptor;
  Tree tree;
  explicit Index(PointCloud c)
      : cloud(std::move(c)),
        adaptor{&cloud},
        tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16)) {
    if (!cloud.empty()) tree.buildIndex();
  }
};

KdTreeMap::KdTreeMap(PointCloud cloud) : index_(std::make_unique<Index>(std::move(cloud))) {}
KdTreeMap::~KdTreeMap() = default;
KdTreeMap::KdTreeMap(KdTreeMap&&) noexcept = default;
KdTreeMap& KdTreeMap::operator=(KdTreeMap&&) noexcept = default;

const PointCloud& KdTreeMap::cloud() const {
  return index_->cloud;
}

NearestObstacle KdTreeMap::nearest(const Vec3& p) const {
  NearestObstacle out;
  if (index_->cloud.empty()) return out;
  const float query[3] = {float(p.x()), float(p.y()), float(p.z())};
  std::uint32_t idx = 0;
  float dist_sq = 0;
  nanoflann::KNNResultSet<float, std::uint32_t> result(1);
  result.init(&idx, &dist_sq);
  index_->tree.findNeighbors(result, query, nanoflann::SearchParams(0, 0.0f, false));
  const Vec3 q = index_->cloud.points[idx].cast<double>();
  out.point = q;
  out.distance = (p - q).norm();  // recomputed in double: the float sum loses precision
  return out;
}

}  // namespace skelgraph
