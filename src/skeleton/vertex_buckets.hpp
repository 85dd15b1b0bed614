#pragma once
// A spatial hash of vertex ids, for "which vertices lie within a distance" in the re-seeding
// and the bridging.

#include "skelgraph/types.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <vector>

namespace skelgraph::detail {

// Vertex ids in cubic buckets of `side` m: every vertex within `side` of a point lies in the
// 27 buckets around the point's own (visited in a fixed order, ids in the order added).
class VertexBuckets {
 public:
  explicit VertexBuckets(double side) : side_(side) {}
  void add(const Vec3& p, std::uint32_t id) { buckets_[key(p)].push_back(id); }
  template <class Visit>
  void forEachNear(const Vec3& p, Visit&& visit) const {
    const auto c = key(p);
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          const auto it = buckets_.find({c[0] + dx, c[1] + dy, c[2] + dz});
          if (it == buckets_.end()) continue;
          for (const std::uint32_t id : it->second) visit(id);
        }
  }

 private:
  std::array<std::int64_t, 3> key(const Vec3& p) const {
    return {std::int64_t(std::floor(p.x() / side_)), std::int64_t(std::floor(p.y() / side_)),
            std::int64_t(std::floor(p.z() / side_))};
  }
  double side_;
  std::map<std::array<std::int64_t, 3>, std::vector<std::uint32_t>> buckets_;
};

}  // namespace skelgraph::detail
