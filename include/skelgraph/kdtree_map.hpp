#pragma once
// Exact distance to a point cloud through a k-d tree (nanoflann).

#include "skelgraph/distance_map.hpp"

#include <memory>

namespace skelgraph {

class KdTreeMap final : public DistanceMap {
 public:
  /// Indexes the cloud (copied in). An empty cloud gives infinite distances.
  explicit KdTreeMap(PointCloud cloud);
  ~KdTreeMap() override;
  KdTreeMap(KdTreeMap&&) noexcept;
  KdTreeMap& operator=(KdTreeMap&&) noexcept;

  NearestObstacle nearest(const Vec3& p) const override;
  const PointCloud& cloud() const;

 private:
  struct Index;
  std::unique_ptr<Index> index_;
};

}  // namespace skelgraph
