#pragma once
// The exact distances to the points of a map that grows, for a skeleton that follows it: the
// points in a few exact indices, oldest and largest first. Each addition is an index of its
// own; when the next comes, an index at least half the size of the one before it is merged
// into that one (as a binary counter carries), so a point is indexed again a few times over
// the map's life and a query asks a few indices. Every answer is the one a single index
// over all the points gives (the nearest of the indices', a ray's first contact among
// theirs).

#include "skelgraph/distance_map.hpp"
#include "skelgraph/kdtree_map.hpp"

#include <cstddef>
#include <vector>

namespace skelgraph::map_detail {

class GrowingPointIndex final : public DistanceMap {
 public:
  /// Takes the points in (non-finite ones are the caller's to leave out).
  void add(const std::vector<Vec3f>& points);
  /// The index of the last addition's points alone (each addition is merged into the older
  /// ones only when the next comes), so the caller need not index them again; nullptr
  /// before any. An empty addition adds no index: this is then the one before's.
  const KdTreeMap* newest() const { return levels_.empty() ? nullptr : &levels_.back(); }

  std::size_t size() const { return size_; }
  /// The indices in use, largest first.
  std::size_t levels() const { return levels_.size(); }

  NearestObstacle nearest(const Vec3& p) const override;
  double distance(const Vec3& p) const override;
  double distanceUpTo(const Vec3& p, double cap) const override;
  std::optional<RayContact> castSphere(const Vec3& origin, const Vec3& dir, double max_t,
                                       double radius, double tolerance) const override;
  void castSpheres(std::span<const SphereCast> casts, double radius, double tolerance,
                   std::span<std::optional<RayContact>> out) const override;
  void classifyLattice(const Lattice& lattice, double radius,
                       std::vector<std::uint8_t>& free) const override;

 private:
  std::vector<KdTreeMap> levels_;
  std::size_t size_ = 0;
};

}  // namespace skelgraph::map_detail
