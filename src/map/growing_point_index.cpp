#include "map/growing_point_index.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace skelgraph::map_detail {

namespace {
// An index merges into the one before it once it holds this fraction of that one's points:
// at a half, a point is indexed again about log2 times over the map's life, and a query asks
// about as many indices (at a quarter, merges cost more and queries were no faster).
constexpr std::size_t kMergeRatio = 2;
}  // namespace

void GrowingPointIndex::add(const std::vector<Vec3f>& points) {
  if (points.empty()) return;
  // The merges the last addition calls for, then the new points as a level of their own.
  while (levels_.size() >= 2) {
    const KdTreeMap& young = levels_.back();
    const KdTreeMap& old = levels_[levels_.size() - 2];
    if (kMergeRatio * young.cloud().size() < old.cloud().size()) break;
    PointCloud merged = old.cloud();
    const auto& more = young.cloud().points;
    merged.points.insert(merged.points.end(), more.begin(), more.end());
    levels_.pop_back();
    levels_.back() = KdTreeMap(std::move(merged));
  }
  PointCloud cloud;
  cloud.points = points;
  levels_.emplace_back(std::move(cloud));
  size_ += points.size();
}

NearestObstacle GrowingPointIndex::nearest(const Vec3& p) const {
  NearestObstacle best;
  for (const KdTreeMap& level : levels_) {
    const NearestObstacle n = level.nearest(p);
    if (n.distance < best.distance) best = n;
  }
  return best;
}

double GrowingPointIndex::distance(const Vec3& p) const {
  return distanceUpTo(p, std::numeric_limits<double>::infinity());
}

double GrowingPointIndex::distanceUpTo(const Vec3& p, double cap) const {
  double d = cap;
  for (const KdTreeMap& level : levels_) d = std::min(d, level.distanceUpTo(p, d));
  return d;
}

std::optional<RayContact> GrowingPointIndex::castSphere(const Vec3& origin, const Vec3& dir,
                                                        double max_t, double radius,
                                                        double tolerance) const {
  // Each index is cast only as far as the first contact found so far: a contact no farther
  // is found the same with the shorter ray.
  std::optional<RayContact> best;
  for (const KdTreeMap& level : levels_) {
    const auto contact = level.castSphere(origin, dir, best ? best->t : max_t, radius, tolerance);
    if (contact && (!best || contact->t < best->t)) best = contact;
  }
  return best;
}

void GrowingPointIndex::castSpheres(std::span<const SphereCast> casts, double radius,
                                    double tolerance,
                                    std::span<std::optional<RayContact>> out) const {
  std::fill(out.begin(), out.end(), std::nullopt);
  std::vector<SphereCast> shortened(casts.begin(), casts.end());
  std::vector<std::optional<RayContact>> found(casts.size());
  for (const KdTreeMap& level : levels_) {
    for (std::size_t i = 0; i < casts.size(); ++i)
      shortened[i].max_t = out[i] ? out[i]->t : casts[i].max_t;
    level.castSpheres(shortened, radius, tolerance, found);
    for (std::size_t i = 0; i < casts.size(); ++i)
      if (found[i] && (!out[i] || found[i]->t < out[i]->t)) out[i] = found[i];
  }
}

void GrowingPointIndex::classifyLattice(const Lattice& lattice, double radius,
                                        std::vector<std::uint8_t>& free) const {
  if (levels_.empty()) {
    free.assign(lattice.size(), 1);
    return;
  }
  levels_.front().classifyLattice(lattice, radius, free);
  std::vector<std::uint8_t> more;
  for (std::size_t k = 1; k < levels_.size(); ++k) {
    levels_[k].classifyLattice(lattice, radius, more);
    for (std::size_t i = 0; i < free.size(); ++i) free[i] = free[i] != 0 && more[i] != 0;
  }
}

}  // namespace skelgraph::map_detail
