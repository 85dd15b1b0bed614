#pragma once
// The grid of tiles over the bounds: which tile owns a point, how far a tile's build and its
// points reach, and the points of the map that a tile's build needs.

#include "skelgraph/types.hpp"

#include <cstddef>
#include <vector>

namespace skelgraph::detail {

class TileGrid {
 public:
  /// ceil(extent / tile_size) equal tiles per axis in x and y over `bounds`.
  TileGrid(const Aabb& bounds, double tile_size);

  std::size_t columns() const { return columns_; }
  std::size_t rows() const { return rows_; }
  std::size_t size() const { return columns_ * rows_; }
  /// Tile `index` (row-major, x fastest): its own box, the full height of the bounds.
  Aabb box(std::size_t index) const;
  /// The one tile whose own box holds p (points outside the bounds go to the nearest tile):
  /// boxes share their sides, and this decides which of them a point on a side belongs to.
  std::size_t owner(const Vec3& p) const;
  /// Whether tiles a and b touch (share a side or a corner).
  bool neighbours(std::size_t a, std::size_t b) const;

 private:
  Aabb bounds_;
  std::size_t columns_ = 1;
  std::size_t rows_ = 1;
  double width_ = 0;   ///< of a tile in x
  double height_ = 0;  ///< of a tile in y
};

/// `box` grown by `by` in x and y (not in z), and cut to `limit`.
Aabb growXY(const Aabb& box, double by, const Aabb& limit);

/// Horizontal distance from p to `box` (0 inside it).
double distanceXY(const Vec3& p, const Aabb& box);

/// The points whose x and y lie in `box` grown by `by`, at any height: the obstacles a build
/// in `box` can see within `by` of it.
PointCloud pointsNear(const PointCloud& cloud, const Aabb& box, double by);

}  // namespace skelgraph::detail
