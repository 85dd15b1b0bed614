#pragma once
// The points of a growing map, kept by tile: each tile's points in an exact index of their
// own, so that new points cost the rebuild of the indices of the tiles they fall in, not of
// the whole map's. As a DistanceMap it answers exactly (the nearest point over the tiles in
// rings around the query, stopping where no farther ring can hold a nearer one).

#include "skelgraph/distance_map.hpp"
#include "skelgraph/kdtree_map.hpp"
#include "tiles/tile_grid.hpp"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace skelgraph::detail {

class TilePointIndex final : public DistanceMap {
 public:
  TilePointIndex(const TileGrid& grid, const Aabb& bounds);

  /// Takes cloud.points[first..] in (the cloud holds every point added so far, in order) and
  /// rebuilds the indices of the tiles they fall in.
  void add(const PointCloud& cloud, std::size_t first);

  /// The points whose x and y lie in `box` grown by `by` (what pointsNear gives), in the
  /// cloud's order.
  PointCloud pointsNear(const PointCloud& cloud, const Aabb& box, double by) const;

  NearestObstacle nearest(const Vec3& p) const override;
  double distance(const Vec3& p) const override;
  double distanceUpTo(const Vec3& p, double cap) const override;

 private:
  struct Bucket {
    std::vector<std::uint32_t> indices;  ///< into the cloud, ascending
    Aabb box;                            ///< of its points
    std::unique_ptr<KdTreeMap> index;
  };
  // Calls visit(bucket) for the buckets that may hold a point nearer to p than `best()`,
  // nearest rings first, until none can.
  template <typename Visit, typename Best>
  void search(const Vec3& p, Visit&& visit, Best&& best) const;

  TileGrid grid_;
  Aabb bounds_;
  double ring_width_ = 0;  ///< the narrower side of a tile
  std::vector<Bucket> buckets_;
};

}  // namespace skelgraph::detail
