#pragma once
// The whole map as a tiled build's seams and final check see it, without an index of the whole
// map: each query is answered by the exact index of one tile's points (the points a tile's
// build is given, loaded when first needed and kept for the next few queries). A tile's points
// are all the map's points within its region, so an answer that cannot reach beyond the
// region is exact; one that could is cut to a lower bound, as DistanceMap allows. Queries are
// answered by a tile already loaded wherever its region leaves room for an exact answer (any
// such tile gives the same one), so that a stitch going through the tiles in order loads each
// about once per pass.

#include "skelgraph/distance_map.hpp"
#include "skelgraph/kdtree_map.hpp"
#include "tiles/tile_grid.hpp"

#include <cstddef>
#include <functional>
#include <initializer_list>
#include <list>
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

namespace skelgraph::detail {

class TilePointsMap final : public DistanceMap {
 public:
  /// `points(t)`: every point of the map whose x and y lie in regions[t] (in any order); at
  /// most `cached` tiles' indices are held at once (the least recently used goes first).
  TilePointsMap(TileGrid grid, std::vector<Aabb> regions,
                std::function<PointCloud(std::size_t tile)> points, std::size_t cached);

  NearestObstacle nearest(const Vec3& p) const override;
  double distance(const Vec3& p) const override;
  double distanceUpTo(const Vec3& p, double cap) const override;
  /// Exact when the ray, grown by radius + tolerance, stays within the region of the tile
  /// of either end (every ray of a stitch no longer than a tile's reach); otherwise traced
  /// with nearest(), whatever tiles are loaded.
  std::optional<RayContact> castSphere(const Vec3& origin, const Vec3& dir, double max_t,
                                       double radius, double tolerance) const override;

  /// Tiles whose points were loaded so far (a tile loaded again after it was dropped counts
  /// again).
  std::size_t loads() const;

 private:
  using Index = std::shared_ptr<const KdTreeMap>;
  Index index(std::size_t tile) const;
  /// A loaded tile whose region leaves at least `room` around every point of `points`.
  Index loadedWithRoom(std::initializer_list<Vec3> points, double room) const;
  /// How far p may search within tile t's region in x and y before leaving it (<= 0 outside).
  double room(const Vec3& p, std::size_t tile) const;

  TileGrid grid_;
  std::vector<Aabb> regions_;
  std::function<PointCloud(std::size_t)> points_;
  std::size_t cached_;
  mutable std::mutex mutex_;
  mutable std::list<std::pair<std::size_t, Index>> recent_;  ///< most recently used first
  mutable std::size_t loads_ = 0;
};

}  // namespace skelgraph::detail
