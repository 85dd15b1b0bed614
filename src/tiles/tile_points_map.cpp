#include "tiles/tile_points_map.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace skelgraph::detail {

TilePointsMap::TilePointsMap(TileGrid grid, std::vector<Aabb> regions,
                             std::function<PointCloud(std::size_t)> points, std::size_t cached)
    : grid_(std::move(grid)),
      regions_(std::move(regions)),
      points_(std::move(points)),
      cached_(std::max<std::size_t>(1, cached)) {
  if (regions_.size() != grid_.size())
    throw std::invalid_argument("TilePointsMap: one region per tile is needed");
}

TilePointsMap::Index TilePointsMap::index(std::size_t tile) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  for (auto it = recent_.begin(); it != recent_.end(); ++it) {
    if (it->first != tile) continue;
    recent_.splice(recent_.begin(), recent_, it);
    return recent_.front().second;
  }
  // Held by the callers that use it, so dropping it here while a query runs is safe.
  auto made = std::make_shared<const KdTreeMap>(points_(tile));
  ++loads_;
  recent_.emplace_front(tile, made);
  if (recent_.size() > cached_) recent_.pop_back();
  return made;
}

TilePointsMap::Index TilePointsMap::loadedWithRoom(std::initializer_list<Vec3> points,
                                                   double needed) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& [tile, loaded] : recent_) {
    bool fits = true;
    for (const Vec3& p : points) fits = fits && room(p, tile) >= needed;
    if (fits) return loaded;
  }
  return nullptr;
}

std::size_t TilePointsMap::loads() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return loads_;
}

double TilePointsMap::room(const Vec3& p, std::size_t tile) const {
  const Aabb& r = regions_[tile];
  return std::min({p.x() - r.min.x(), r.max.x() - p.x(), p.y() - r.min.y(), r.max.y() - p.y()});
}

NearestObstacle TilePointsMap::nearest(const Vec3& p) const {
  const std::size_t tile = grid_.owner(p);
  NearestObstacle hit = index(tile)->nearest(p);
  // A point beyond the region may be nearer than one found farther than the region reaches.
  hit.distance = std::min(hit.distance, std::max(0.0, room(p, tile)));
  return hit;
}

double TilePointsMap::distance(const Vec3& p) const {
  const std::size_t tile = grid_.owner(p);
  const double reach = std::max(0.0, room(p, tile));
  return index(tile)->distanceUpTo(p, reach);
}

double TilePointsMap::distanceUpTo(const Vec3& p, double cap) const {
  if (const Index loaded = loadedWithRoom({p}, cap)) return loaded->distanceUpTo(p, cap);
  const std::size_t tile = grid_.owner(p);
  const double reach = std::max(0.0, room(p, tile));
  return index(tile)->distanceUpTo(p, std::min(cap, reach));
}

std::optional<RayContact> TilePointsMap::castSphere(const Vec3& origin, const Vec3& dir,
                                                    double max_t, double radius,
                                                    double tolerance) const {
  const Vec3 end = origin + max_t * dir;
  const double needed = radius + tolerance;
  // Exact where the tile of either end holds the ray grown by the contact distance, from a
  // loaded tile that holds it if one does (the same answer); traced otherwise. Which of the
  // two is decided by the ends alone, never by what happens to be loaded.
  std::optional<std::size_t> holder;
  for (const Vec3& at : {origin, end}) {
    const std::size_t tile = grid_.owner(at);
    if (!holder && std::min(room(origin, tile), room(end, tile)) >= needed) holder = tile;
  }
  if (!holder) return DistanceMap::castSphere(origin, dir, max_t, radius, tolerance);
  if (const Index loaded = loadedWithRoom({origin, end}, needed))
    return loaded->castSphere(origin, dir, max_t, radius, tolerance);
  return index(*holder)->castSphere(origin, dir, max_t, radius, tolerance);
}

}  // namespace skelgraph::detail
