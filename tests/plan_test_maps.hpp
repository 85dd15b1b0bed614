#pragma once
// Small synthetic maps for the planner and evaluation tests, built from points directly.

#include "skelgraph/distance_map.hpp"
#include "skelgraph/types.hpp"

#include <cmath>
#include <limits>

namespace skelgraph::plan_test {

/// Points on a regular lattice of spacing ~`spacing` filling the box [lo, hi] (a wall when
/// one side has zero extent, a column when two have).
inline void addBlock(PointCloud& cloud, const Vec3& lo, const Vec3& hi, double spacing) {
  int n[3];
  for (int a = 0; a < 3; ++a) n[a] = std::max(0, int(std::lround((hi[a] - lo[a]) / spacing)));
  for (int i = 0; i <= n[0]; ++i) {
    for (int j = 0; j <= n[1]; ++j) {
      for (int k = 0; k <= n[2]; ++k) {
        const Vec3 t(n[0] ? double(i) / n[0] : 0, n[1] ? double(j) / n[1] : 0,
                     n[2] ? double(k) / n[2] : 0);
        cloud.points.push_back((lo + (hi - lo).cwiseProduct(t)).cast<float>());
      }
    }
  }
}

/// The six faces of the box [lo, hi].
inline void addBoxWalls(PointCloud& cloud, const Vec3& lo, const Vec3& hi, double spacing) {
  for (int a = 0; a < 3; ++a) {
    Vec3 face_hi = hi;
    face_hi[a] = lo[a];
    addBlock(cloud, lo, face_hi, spacing);
    Vec3 face_lo = lo;
    face_lo[a] = hi[a];
    addBlock(cloud, face_lo, hi, spacing);
  }
}

/// A map with no obstacles: every distance is infinite.
class EmptyMap final : public DistanceMap {
 public:
  NearestObstacle nearest(const Vec3&) const override { return {}; }
};

/// Distance to the plane z = floor_z, so that clearance grows with height.
class FloorMap final : public DistanceMap {
 public:
  explicit FloorMap(double floor_z) : floor_z_(floor_z) {}
  NearestObstacle nearest(const Vec3& p) const override {
    return {std::abs(p.z() - floor_z_), Vec3(p.x(), p.y(), floor_z_)};
  }

 private:
  double floor_z_;
};

}  // namespace skelgraph::plan_test
