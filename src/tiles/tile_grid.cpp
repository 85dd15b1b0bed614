#include "tiles/tile_grid.hpp"

#include "skelgraph/tiled_build.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace skelgraph {

double tileOverlap(const TileOptions& tiles, const SkeletonParams& params) {
  return tiles.tile_overlap.value_or(params.max_ray_length);
}

std::vector<Aabb> tileBoxes(const Aabb& bounds, double tile_size) {
  const detail::TileGrid grid(bounds, tile_size);
  std::vector<Aabb> boxes;
  boxes.reserve(grid.size());
  for (std::size_t t = 0; t < grid.size(); ++t) boxes.push_back(grid.box(t));
  return boxes;
}

}  // namespace skelgraph

namespace skelgraph::detail {

namespace {

// Tiles along an axis of this extent: the fewest of at most tile_size each (a rounding
// error of the division must not add a sliver of a tile).
std::size_t tilesAlong(double extent, double tile_size) {
  const double count = std::ceil(extent / tile_size - 1e-9);
  return std::size_t(std::max(1.0, count));
}

std::size_t cellOf(double x, double origin, double width, std::size_t count) {
  const double cell = std::floor((x - origin) / width);
  if (!(cell > 0)) return 0;  // NaN too
  return std::min(count - 1, std::size_t(cell));
}

}  // namespace

TileGrid::TileGrid(const Aabb& bounds, double tile_size) : bounds_(bounds) {
  if (!bounds.isValid()) throw std::invalid_argument("tiles need bounds with some extent");
  if (!(tile_size > 0) || !std::isfinite(tile_size)) {
    throw std::invalid_argument("tile_size must be a positive number of metres");
  }
  const Vec3 extent = bounds.extent();
  columns_ = tilesAlong(extent.x(), tile_size);
  rows_ = tilesAlong(extent.y(), tile_size);
  width_ = extent.x() / double(columns_);
  height_ = extent.y() / double(rows_);
}

Aabb TileGrid::box(std::size_t index) const {
  const std::size_t i = index % columns_;
  const std::size_t j = index / columns_;
  Aabb out = bounds_;
  out.min.x() = bounds_.min.x() + width_ * double(i);
  out.min.y() = bounds_.min.y() + height_ * double(j);
  // The last tile ends exactly on the bounds, whatever the rounding of the sums.
  out.max.x() = i + 1 == columns_ ? bounds_.max.x() : bounds_.min.x() + width_ * double(i + 1);
  out.max.y() = j + 1 == rows_ ? bounds_.max.y() : bounds_.min.y() + height_ * double(j + 1);
  return out;
}

std::size_t TileGrid::owner(const Vec3& p) const {
  return cellOf(p.x(), bounds_.min.x(), width_, columns_) +
         columns_ * cellOf(p.y(), bounds_.min.y(), height_, rows_);
}

bool TileGrid::neighbours(std::size_t a, std::size_t b) const {
  const auto di = std::abs(std::ptrdiff_t(a % columns_) - std::ptrdiff_t(b % columns_));
  const auto dj = std::abs(std::ptrdiff_t(a / columns_) - std::ptrdiff_t(b / columns_));
  return a != b && di <= 1 && dj <= 1;
}

Aabb growXY(const Aabb& box, double by, const Aabb& limit) {
  Aabb out = box;
  for (int axis = 0; axis < 2; ++axis) {
    out.min[axis] = std::max(limit.min[axis], box.min[axis] - by);
    out.max[axis] = std::min(limit.max[axis], box.max[axis] + by);
  }
  return out;
}

double distanceXY(const Vec3& p, const Aabb& box) {
  const double dx = std::max({0.0, box.min.x() - p.x(), p.x() - box.max.x()});
  const double dy = std::max({0.0, box.min.y() - p.y(), p.y() - box.max.y()});
  return std::hypot(dx, dy);
}

PointCloud pointsNear(const PointCloud& cloud, const Aabb& box, double by) {
  const double x0 = box.min.x() - by, x1 = box.max.x() + by;
  const double y0 = box.min.y() - by, y1 = box.max.y() + by;
  PointCloud out;
  for (const Vec3f& p : cloud.points) {
    if (p.x() >= x0 && p.x() <= x1 && p.y() >= y0 && p.y() <= y1) out.points.push_back(p);
  }
  return out;
}

}  // namespace skelgraph::detail
