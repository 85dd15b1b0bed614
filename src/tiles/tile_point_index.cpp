#include "tiles/tile_point_index.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace skelgraph::detail {

TilePointIndex::TilePointIndex(const TileGrid& grid, const Aabb& bounds)
    : grid_(grid), bounds_(bounds), buckets_(grid.size()) {
  const Aabb first = grid.box(0);
  // A hair narrower: the last tile of a row ends on the bounds, whatever the rounding.
  ring_width_ = std::min(first.extent().x(), first.extent().y()) * (1 - 1e-9);
}

void TilePointIndex::add(const PointCloud& cloud, std::size_t first) {
  std::vector<char> touched(buckets_.size(), 0);
  for (std::size_t i = first; i < cloud.points.size(); ++i) {
    const Vec3 p = cloud.points[i].cast<double>();
    const std::size_t t = grid_.owner(p);
    Bucket& bucket = buckets_[t];
    if (bucket.indices.empty()) {
      bucket.box = Aabb{p, p};
    } else {
      bucket.box.min = bucket.box.min.cwiseMin(p);
      bucket.box.max = bucket.box.max.cwiseMax(p);
    }
    bucket.indices.push_back(std::uint32_t(i));
    touched[t] = 1;
  }
  for (std::size_t t = 0; t < buckets_.size(); ++t) {
    if (!touched[t]) continue;
    PointCloud points;
    points.points.reserve(buckets_[t].indices.size());
    for (std::uint32_t i : buckets_[t].indices) points.points.push_back(cloud.points[i]);
    buckets_[t].index = std::make_unique<KdTreeMap>(std::move(points));
  }
}

PointCloud TilePointIndex::pointsNear(const PointCloud& cloud, const Aabb& box, double by) const {
  const double x0 = box.min.x() - by, x1 = box.max.x() + by;
  const double y0 = box.min.y() - by, y1 = box.max.y() + by;
  // Points beyond the bounds belong to the tiles at the edge, so the owners of the corners
  // span every bucket that can hold one of these points.
  const std::size_t a = grid_.owner(Vec3(x0, y0, 0)), b = grid_.owner(Vec3(x1, y1, 0));
  const std::size_t columns = grid_.columns();
  std::vector<std::uint32_t> indices;
  for (std::size_t j = a / columns; j <= b / columns; ++j) {
    for (std::size_t i = a % columns; i <= b % columns; ++i) {
      for (std::uint32_t k : buckets_[i + columns * j].indices) {
        const Vec3f& p = cloud.points[k];
        if (p.x() >= x0 && p.x() <= x1 && p.y() >= y0 && p.y() <= y1) indices.push_back(k);
      }
    }
  }
  std::sort(indices.begin(), indices.end());
  PointCloud out;
  out.points.reserve(indices.size());
  for (std::uint32_t k : indices) out.points.push_back(cloud.points[k]);
  return out;
}

template <typename Visit, typename Best>
void TilePointIndex::search(const Vec3& p, Visit&& visit, Best&& best) const {
  const auto consider = [&](std::size_t t) {
    const Bucket& bucket = buckets_[t];
    if (bucket.index && bucket.box.distanceTo(p) < best()) visit(*bucket.index);
  };
  const bool inside = p.x() >= bounds_.min.x() && p.x() <= bounds_.max.x() &&
                      p.y() >= bounds_.min.y() && p.y() <= bounds_.max.y();
  if (!inside) {
    // Outside the bounds the rings give no bound (the edge tiles hold the points beyond).
    for (std::size_t t = 0; t < buckets_.size(); ++t) consider(t);
    return;
  }
  const std::size_t columns = grid_.columns(), rows = grid_.rows();
  const std::size_t owner = grid_.owner(p);
  const std::ptrdiff_t ci = std::ptrdiff_t(owner % columns), cj = std::ptrdiff_t(owner / columns);
  const std::ptrdiff_t rings = std::ptrdiff_t(std::max(columns, rows));
  for (std::ptrdiff_t r = 0; r <= rings; ++r) {
    // Every point of ring r lies at least r - 1 whole tiles away in x or in y (points beyond
    // the bounds lie beyond their edge tile).
    if (r >= 2 && double(r - 1) * ring_width_ >= best()) return;
    for (std::ptrdiff_t j = cj - r; j <= cj + r; ++j) {
      if (j < 0 || j >= std::ptrdiff_t(rows)) continue;
      const bool edge_row = j == cj - r || j == cj + r;
      for (std::ptrdiff_t i = ci - r; i <= ci + r; i += (edge_row || r == 0) ? 1 : 2 * r) {
        if (i < 0 || i >= std::ptrdiff_t(columns)) continue;
        consider(std::size_t(i) + columns * std::size_t(j));
      }
    }
  }
}

NearestObstacle TilePointIndex::nearest(const Vec3& p) const {
  NearestObstacle best;
  search(
      p,
      [&](const KdTreeMap& index) {
        const NearestObstacle found = index.nearest(p);
        if (found.distance < best.distance) best = found;
      },
      [&] { return best.distance; });
  return best;
}

double TilePointIndex::distance(const Vec3& p) const {
  return distanceUpTo(p, std::numeric_limits<double>::infinity());
}

double TilePointIndex::distanceUpTo(const Vec3& p, double cap) const {
  double best = cap;
  search(
      p, [&](const KdTreeMap& index) { best = std::min(best, index.distanceUpTo(p, best)); },
      [&] { return best; });
  return best;
}

}  // namespace skelgraph::detail
