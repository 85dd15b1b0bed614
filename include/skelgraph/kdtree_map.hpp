#pragma once
// Exact distance to a point cloud. The index is our own bounding-volume tree over the
// points in Morton order (src/map/point_bvh.hpp says why it is not nanoflann's k-d tree);
// the class keeps its name because it is the point-cloud backend (`--backend kdtree`).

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
  /// The same distance as nearest(), by the faster search of distanceUpTo.
  double distance(const Vec3& p) const override;
  double distanceUpTo(const Vec3& p, double cap) const override;
  /// Exact, in one tree traversal.
  std::optional<RayContact> castSphere(const Vec3& origin, const Vec3& dir, double max_t,
                                       double radius, double tolerance) const override;
  /// The rays of a batch cast a few at a time in turns (same answers as castSphere).
  void castSpheres(std::span<const SphereCast> casts, double radius, double tolerance,
                   std::span<std::optional<RayContact>> out) const override;
  /// Exact, by splatting every point onto the lattice.
  void classifyLattice(const Lattice& lattice, double radius,
                       std::vector<std::uint8_t>& free) const override;

  const PointCloud& cloud() const;
  /// Bytes held by the cloud and its index.
  std::size_t memoryBytes() const;

 private:
  struct Index;
  std::unique_ptr<Index> index_;
};

}  // namespace skelgraph
