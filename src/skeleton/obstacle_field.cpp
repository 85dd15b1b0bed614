#include "skeleton/obstacle_field.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

namespace skelgraph::detail {

namespace {
// A scanned surface counts as floor/ceiling when the direction from its nearest point to the
// hit is within 35 degrees of vertical. With points 0.1 m apart and a 0.2 m margin that
// direction is off the true normal by at most ~15 degrees, so walls never qualify.
constexpr double kHorizontalSurfaceCos = 0.819;  // cos(35 deg)
}  // namespace

ObstacleField::ObstacleField(const DistanceMap& map, const Aabb& bounds,
                             const SkeletonParams& params)
    : map_(map),
      bounds_(bounds),
      margin_(params.search_margin),
      tolerance_(0.05 * params.search_margin),
      floor_plane_(params.artificial_floor),
      detect_surfaces_(params.detect_scanned_floor) {}

double ObstacleField::withPlanes(const Vec3& p, double map_distance) const {
  double d = std::min(map_distance, bounds_.max.z() - p.z());
  if (floor_plane_) d = std::min(d, p.z() - bounds_.min.z());
  return d;
}

double ObstacleField::distance(const Vec3& p) const {
  // The planes bound the answer: a map distance beyond the nearest plane is never taken, so
  // the map may stop searching there (min(distance, cap) by contract, the same result).
  const double planes = withPlanes(p, HUGE_VAL);
  return std::min(map_.distanceUpTo(p, std::max(0.0, planes)), planes);
}

double ObstacleField::distanceUpTo(const Vec3& p, double cap) const {
  return withPlanes(p, map_.distanceUpTo(p, cap));
}

NearestObstacle ObstacleField::nearest(const Vec3& p) const {
  const Probe q = probe(p);
  switch (q.target) {
    case HitTarget::Ceiling:
      return {q.distance, Vec3(p.x(), p.y(), bounds_.max.z())};
    case HitTarget::Floor:
      return {q.distance, Vec3(p.x(), p.y(), bounds_.min.z())};
    default:
      return {q.distance, q.map_point};
  }
}

ObstacleField::Probe ObstacleField::probe(const Vec3& p) const {
  const NearestObstacle hit = map_.nearest(p);
  Probe out{hit.distance, HitTarget::Map, hit.point};
  const double to_ceiling = bounds_.max.z() - p.z();
  const double to_floor = floor_plane_ ? p.z() - bounds_.min.z() : HUGE_VAL;
  if (to_ceiling <= out.distance && to_ceiling <= to_floor) {
    out.distance = to_ceiling;
    out.target = HitTarget::Ceiling;
  } else if (to_floor <= out.distance) {
    out.distance = to_floor;
    out.target = HitTarget::Floor;
  }
  return out;
}

HitTarget ObstacleField::classify(const Vec3& p, const Probe& nearest) const {
  if (nearest.target != HitTarget::Map) return nearest.target;
  if (detect_surfaces_ && nearest.distance > 0) {
    const double up = (p.z() - nearest.map_point.z()) / nearest.distance;
    if (up > kHorizontalSurfaceCos) return HitTarget::Floor;
    if (up < -kHorizontalSurfaceCos) return HitTarget::Ceiling;
  }
  return HitTarget::Map;
}

std::pair<double, HitTarget> ObstacleField::planeContact(const Vec3& origin, const Vec3& dir,
                                                         double max_t, double radius,
                                                         double tolerance) const {
  const double reach = radius + tolerance;
  std::pair<double, HitTarget> best{HUGE_VAL, HitTarget::None};
  const auto consider = [&](double gap, double closing_speed, HitTarget target) {
    // gap: the origin's distance to the plane; it shrinks by closing_speed per metre.
    double t = HUGE_VAL;
    if (gap <= reach) {
      t = 0;
    } else if (closing_speed > 0) {
      t = (gap - reach) / closing_speed;
    }
    if (t <= max_t && t < best.first) best = {t, target};
  };
  consider(bounds_.max.z() - origin.z(), dir.z(), HitTarget::Ceiling);
  if (floor_plane_) consider(origin.z() - bounds_.min.z(), -dir.z(), HitTarget::Floor);
  return best;
}

std::optional<std::pair<RayContact, HitTarget>> ObstacleField::nearerContact(
    const Vec3& origin, const Vec3& dir, double plane_t, HitTarget plane,
    const std::optional<RayContact>& contact) const {
  if (contact && contact->t <= plane_t) return std::pair{*contact, HitTarget::Map};
  if (plane == HitTarget::None) return std::nullopt;
  const Vec3 p = origin + plane_t * dir;
  const double z = plane == HitTarget::Ceiling ? bounds_.max.z() : bounds_.min.z();
  return std::pair{RayContact{plane_t, Vec3(p.x(), p.y(), z)}, plane};
}

std::optional<std::pair<RayContact, HitTarget>> ObstacleField::firstContact(
    const Vec3& origin, const Vec3& dir, double max_t, double radius, double tolerance) const {
  const auto [plane_t, plane] = planeContact(origin, dir, max_t, radius, tolerance);
  const auto contact = map_.castSphere(origin, dir, std::min(max_t, plane_t), radius, tolerance);
  return nearerContact(origin, dir, plane_t, plane, contact);
}

std::optional<RayContact> ObstacleField::castSphere(const Vec3& origin, const Vec3& dir,
                                                    double max_t, double radius,
                                                    double tolerance) const {
  const auto contact = firstContact(origin, dir, max_t, radius, tolerance);
  if (!contact) return std::nullopt;
  return contact->first;
}

void ObstacleField::classifyLattice(const Lattice& lattice, double radius,
                                    std::vector<std::uint8_t>& free) const {
  map_.classifyLattice(lattice, radius, free);
  const std::size_t layer = lattice.dims[0] * lattice.dims[1];
  for (std::size_t k = 0; k < lattice.dims[2]; ++k) {
    const double z = lattice.origin.z() + lattice.spacing * double(k);
    const bool blocked =
        bounds_.max.z() - z < radius || (floor_plane_ && z - bounds_.min.z() < radius);
    if (blocked) std::fill_n(free.begin() + std::ptrdiff_t(k * layer), layer, std::uint8_t{0});
  }
}

ObstacleHit ObstacleField::hitOf(
    const Vec3& origin, const Vec3& dir, double max_length,
    const std::optional<std::pair<RayContact, HitTarget>>& contact) const {
  if (!contact) return {HitTarget::None, max_length};
  const auto& [at, target] = *contact;
  if (target != HitTarget::Map) return {target, at.t};
  const Vec3 p = origin + at.t * dir;
  return {classify(p, Probe{(p - at.obstacle).norm(), HitTarget::Map, at.obstacle}), at.t};
}

ObstacleHit ObstacleField::castRay(const Vec3& origin, const Vec3& dir, double max_length) const {
  return hitOf(origin, dir, max_length, firstContact(origin, dir, max_length, margin_, tolerance_));
}

void ObstacleField::castRays(const Vec3& origin, const Vec3* dirs, std::size_t count,
                             const double* max_lengths, ObstacleHit* out) const {
  // firstContact and castRay ray by ray, with the map's casts made as one batch.
  constexpr std::size_t kBatch = 128;
  std::array<SphereCast, kBatch> casts;
  std::array<std::pair<double, HitTarget>, kBatch> planes;
  std::array<std::optional<RayContact>, kBatch> contacts;
  for (std::size_t first = 0; first < count; first += kBatch) {
    const std::size_t n = std::min(kBatch, count - first);
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3& dir = dirs[first + i];
      const double max_length = max_lengths[first + i];
      planes[i] = planeContact(origin, dir, max_length, margin_, tolerance_);
      casts[i] = {origin, dir, std::min(max_length, planes[i].first)};
    }
    map_.castSpheres(std::span(casts.data(), n), margin_, tolerance_,
                     std::span(contacts.data(), n));
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3& dir = dirs[first + i];
      out[first + i] =
          hitOf(origin, dir, max_lengths[first + i],
                nearerContact(origin, dir, planes[i].first, planes[i].second, contacts[i]));
    }
  }
}

}  // namespace skelgraph::detail
